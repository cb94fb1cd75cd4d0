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

// F or H, with or without time shift, for the generic RANSAC: the solver's models of a sample,
// scored by the metric's error at the shifted points (F: Sampson or symmetric epipolar; H:
// symmetric transfer, no inliers for a singular H); refine is the non-minimal refit (8-point F,
// DLT H) on the shifted inliers, then the refiner over the model and beta.
class TimedModelEstimator {
   public:
    TimedModelEstimator(const Correspondences &data, const SolverInfo &solver, ErrorMetric metric,
                        const RansacOptions &options);
    using Model = TimedModel;
    int sample_size() const { return solver_.sample_size(); }
    size_t num_data() const { return data_.x1.size(); }
    void score_first(const std::vector<int> &subset);
    void generate(const std::vector<int> &sample, std::vector<TimedModel> *models);
    double score(const TimedModel &model, double squared_threshold, double bail_out, int best_inliers,
                 int *inliers) const;
    void inliers(const TimedModel &model, double squared_threshold, std::vector<char> *mask) const;
    void refine(const std::vector<int> &inliers, TimedModel *model) const;

   private:
    // visit(error) with the metric's scalar error for the matrix (see errors.h), or none() when
    // it has no error (a singular H).
    template <class Visit, class None>
    auto with_error(const Matrix3 &M, const Visit &visit, const None &none) const;
    const Correspondences &data_;
    ScoringLayout layout_;  // built by score_first
    SampleSolver solver_;
    Geometry geometry_;
    ErrorMetric metric_;
    RansacOptions options_;
};

// One RANSAC of the given solver on the correspondences (the estimator of the solver's geometry).
RansacStats estimate_timed_model(const Correspondences &data, const SolverInfo &solver, ErrorMetric metric,
                                 const RansacOptions &options, TimedModel *model, std::vector<char> *inlier_mask);

}  // namespace camsync
