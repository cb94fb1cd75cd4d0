// Estimators for the generic RANSAC: sample -> models -> score -> refine, one per geometry.
#pragma once

#include <vector>

#include "camsync/robust/scoring.h"
#include "camsync/robust/types.h"
#include "camsync/types.h"

namespace camsync {

enum class MinimalSolver { kFBeta8pt, kFBeta9pt, kF7pt, kHBeta5pt, kH4pt };

// F (with or without time shift): Sampson or symmetric epipolar error at the shifted point.
class FundamentalEstimator {
   public:
    FundamentalEstimator(const Correspondences &data, MinimalSolver solver, ErrorMetric metric,
                         const RansacOptions &options);
    int sample_size() const;
    size_t num_data() const { return data_.x1.size(); }
    void score_first(const std::vector<int> &subset);
    void generate(const std::vector<int> &sample, std::vector<TimedModel> *models);
    double score(const TimedModel &model, double squared_threshold, double bail_out, int best_inliers,
                 int *inliers) const;
    void inliers(const TimedModel &model, double squared_threshold, std::vector<char> *mask) const;
    // Refit by the normalized 8-point algorithm on the shifted inliers, then Levenberg-Marquardt
    // on the Sampson errors over F and beta; F is returned with rank 2.
    void refine(const std::vector<int> &inliers, TimedModel *model) const;

   private:
    // visit(error) with the metric's scalar error for F (see errors.h).
    template <class Visit>
    auto with_error(const Matrix3 &F, const Visit &visit) const;
    const Correspondences &data_;
    ScoringLayout layout_;  // built by score_first
    MinimalSolver solver_;
    ErrorMetric metric_;
    RansacOptions options_;
    Points2D x1_, u_, v_;  // sample buffers
    std::vector<Matrix3> matrices_;
    std::vector<double> betas_;
};

// H (with or without time shift): symmetric transfer error at the shifted point.
class HomographyEstimator {
   public:
    HomographyEstimator(const Correspondences &data, MinimalSolver solver, const RansacOptions &options);
    int sample_size() const;
    size_t num_data() const { return data_.x1.size(); }
    void score_first(const std::vector<int> &subset);
    void generate(const std::vector<int> &sample, std::vector<TimedModel> *models);
    double score(const TimedModel &model, double squared_threshold, double bail_out, int best_inliers,
                 int *inliers) const;
    void inliers(const TimedModel &model, double squared_threshold, std::vector<char> *mask) const;
    // Refit by the DLT on the shifted inliers, then Levenberg-Marquardt on the transfer errors
    // over H and beta.
    void refine(const std::vector<int> &inliers, TimedModel *model) const;

   private:
    const Correspondences &data_;
    ScoringLayout layout_;  // built by score_first
    MinimalSolver solver_;
    RansacOptions options_;
    Points2D x1_, u_, v_;
    std::vector<Matrix3> matrices_;
    std::vector<double> betas_;
};

bool has_time_shift(MinimalSolver solver);
bool is_homography(MinimalSolver solver);

// One RANSAC of the given solver on the correspondences (dispatches to the right estimator).
RansacStats estimate_timed_model(const Correspondences &data, MinimalSolver solver, ErrorMetric metric,
                                 const RansacOptions &options, TimedModel *model, std::vector<char> *inlier_mask);

}  // namespace camsync
