// Estimators for the generic RANSAC: sample -> models -> score -> refine, one per geometry. The
// solver comes from the registry (solvers/registry.h); local optimisation is the one refiner
// (robust/refinement.h).
#pragma once

#include <vector>

#include "camsync/robust/scoring.h"
#include "camsync/robust/types.h"
#include "camsync/solvers/registry.h"
#include "camsync/types.h"

namespace camsync {

// The solver's models of one minimal sample (buffers kept between samples).
class SampleSolver {
   public:
    explicit SampleSolver(const SolverInfo &solver) : solver_(solver) {}
    int sample_size() const { return solver_.sample_size; }
    bool time_shift() const { return solver_.time_shift; }
    void generate(const Correspondences &data, const std::vector<int> &sample, std::vector<TimedModel> *models);

   private:
    const SolverInfo &solver_;
    Points2D x1_, u_, v_;
    std::vector<Matrix3> matrices_;
    std::vector<double> betas_;
};

// F (with or without time shift): Sampson or symmetric epipolar error at the shifted point.
class FundamentalEstimator {
   public:
    FundamentalEstimator(const Correspondences &data, const SolverInfo &solver, ErrorMetric metric,
                         const RansacOptions &options);
    int sample_size() const { return solver_.sample_size(); }
    size_t num_data() const { return data_.x1.size(); }
    void score_first(const std::vector<int> &subset);
    void generate(const std::vector<int> &sample, std::vector<TimedModel> *models);
    double score(const TimedModel &model, double squared_threshold, double bail_out, int best_inliers,
                 int *inliers) const;
    void inliers(const TimedModel &model, double squared_threshold, std::vector<char> *mask) const;
    // Refit by the normalized 8-point algorithm on the shifted inliers, then the refiner on the
    // Sampson residuals over F (rank 2) and beta.
    void refine(const std::vector<int> &inliers, TimedModel *model) const;

   private:
    // visit(error) with the metric's scalar error for F (see errors.h).
    template <class Visit>
    auto with_error(const Matrix3 &F, const Visit &visit) const;
    const Correspondences &data_;
    ScoringLayout layout_;  // built by score_first
    SampleSolver solver_;
    ErrorMetric metric_;
    RansacOptions options_;
};

// H (with or without time shift): symmetric transfer error at the shifted point.
class HomographyEstimator {
   public:
    HomographyEstimator(const Correspondences &data, const SolverInfo &solver, const RansacOptions &options);
    int sample_size() const { return solver_.sample_size(); }
    size_t num_data() const { return data_.x1.size(); }
    void score_first(const std::vector<int> &subset);
    void generate(const std::vector<int> &sample, std::vector<TimedModel> *models);
    double score(const TimedModel &model, double squared_threshold, double bail_out, int best_inliers,
                 int *inliers) const;
    void inliers(const TimedModel &model, double squared_threshold, std::vector<char> *mask) const;
    // Refit by the DLT on the shifted inliers, then the refiner on the symmetric transfer
    // residuals over H and beta.
    void refine(const std::vector<int> &inliers, TimedModel *model) const;

   private:
    const Correspondences &data_;
    ScoringLayout layout_;  // built by score_first
    SampleSolver solver_;
    RansacOptions options_;
};

// One RANSAC of the given solver on the correspondences (the estimator of the solver's geometry).
RansacStats estimate_timed_model(const Correspondences &data, const SolverInfo &solver, ErrorMetric metric,
                                 const RansacOptions &options, TimedModel *model, std::vector<char> *inlier_mask);

}  // namespace camsync
