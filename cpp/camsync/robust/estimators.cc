#include "camsync/robust/estimators.h"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>

#include "camsync/robust/errors.h"
#include "camsync/robust/ransac.h"
#include "camsync/robust/refinement.h"
#include "camsync/solvers/f_8pt.h"
#include "camsync/solvers/h_4pt.h"
#include "camsync/util/vector_clones.h"

namespace camsync {
namespace {

EarlyRejection rejection(const RansacOptions &options, double bail_out, int best_inliers) {
    return {bail_out, best_inliers, static_cast<size_t>(std::max(options.pretest_points, 0)), options.rejection_sigmas};
}

// The squared error of a model over rows at its shifted points: Sampson for F, symmetric transfer
// for H (infinite for a singular H).
double squared_error_sum(const Correspondences &data, const std::vector<int> &rows, Geometry geometry,
                         const TimedModel &model) {
    Matrix3 inverse = Matrix3::Zero();
    if (geometry == Geometry::kHomography) {
        const Eigen::FullPivLU<Matrix3> lu(model.matrix);
        if (!lu.isInvertible()) return std::numeric_limits<double>::infinity();
        inverse = lu.inverse();
    }
    double cost = 0.0;
    for (const int r : rows) {
        const size_t i = static_cast<size_t>(r);
        const Eigen::Vector2d y = data.u[i] + model.beta * data.v[i];
        cost += geometry == Geometry::kHomography ? squared_transfer_error(model.matrix, inverse, data.x1[i], y)
                                                  : squared_sampson_error(model.matrix, data.x1[i], y);
    }
    return std::isfinite(cost) ? cost : std::numeric_limits<double>::infinity();
}

// Local optimisation of both geometries: the non-minimal refit (8-point F, DLT H) at the current
// shift where it fits better, then the refiner over the model and, with a time-shift solver, beta.
void refine_on_inliers(const Correspondences &data, const std::vector<int> &inliers, Geometry geometry,
                       bool time_shift, const RansacOptions &options, TimedModel *model) {
    const std::vector<int> subset = refinement_subset(inliers, options.max_refinement_points);
    if (subset.size() < (geometry == Geometry::kHomography ? 5u : 9u)) return;
    Points2D x1, y;
    for (const int r : subset) {
        const size_t i = static_cast<size_t>(r);
        x1.push_back(data.x1[i]);
        y.push_back(data.u[i] + model->beta * data.v[i]);
    }
    std::vector<Matrix3> refit;
    if (geometry == Geometry::kHomography) h_4pt(x1, y, &refit);
    else f_8pt(x1, y, &refit);
    if (!refit.empty() && squared_error_sum(data, subset, geometry, {refit[0], model->beta}) <
                              squared_error_sum(data, subset, geometry, *model))
        model->matrix = refit[0];
    RefinementOptions refinement;
    refinement.max_iterations = options.refinement_iterations;
    refinement.refine_beta = time_shift;
    refine_timed_model(data, subset, {}, geometry, refinement, model);
}

}  // namespace

void SampleSolver::generate(const Correspondences &data, const std::vector<int> &sample,
                            std::vector<TimedModel> *models) {
    x1_.clear();
    u_.clear();
    v_.clear();
    for (const int i : sample) {
        x1_.push_back(data.x1[static_cast<size_t>(i)]);
        u_.push_back(data.u[static_cast<size_t>(i)]);
        v_.push_back(data.v[static_cast<size_t>(i)]);
    }
    matrices_.clear();
    betas_.clear();
    solver_.solve(x1_, u_, v_, &matrices_, &betas_);
    for (size_t k = 0; k < matrices_.size(); ++k) models->push_back({matrices_[k], betas_.empty() ? 0.0 : betas_[k]});
}

// ---------------------------------------------------------------------------------------------
TimedModelEstimator::TimedModelEstimator(const Correspondences &data, const SolverInfo &solver, ErrorMetric metric,
                                         const RansacOptions &options)
    : data_(data), solver_(solver), geometry_(solver.geometry), metric_(metric), options_(options) {}

void TimedModelEstimator::score_first(const std::vector<int> &subset) { layout_ = ScoringLayout(data_, subset); }

void TimedModelEstimator::generate(const std::vector<int> &sample, std::vector<TimedModel> *models) {
    solver_.generate(data_, sample, models);
}

template <class Visit, class None>
auto TimedModelEstimator::with_error(const Matrix3 &M, const Visit &visit, const None &none) const {
    if (geometry_ == Geometry::kHomography) {
        const Eigen::FullPivLU<Matrix3> lu(M);
        if (!lu.isInvertible()) return none();
        const Entries3<float> h(M), g(Matrix3(lu.inverse()));
        return visit([h, g](float x, float y, float yx, float yy) { return squared_transfer_error(h, g, x, y, yx, yy); });
    }
    const Entries3<float> f(M);
    if (metric_ == ErrorMetric::kSymmetricEpipolar)
        return visit([f](float x, float y, float yx, float yy) {
            return squared_symmetric_epipolar_error(f, x, y, yx, yy);
        });
    return visit([f](float x, float y, float yx, float yy) { return squared_sampson_error(f, x, y, yx, yy); });
}

// The scoring is the hot path of every RANSAC: cloned for AVX2 (util/vector_clones.h).
CAMSYNC_VECTOR_CLONES
double TimedModelEstimator::score(const TimedModel &model, double squared_threshold, double bail_out,
                                  int best_inliers, int *inliers) const {
    *inliers = 0;
    return with_error(
        model.matrix,
        [&](const auto &error) {
            return msac_cost(layout_, model.beta, error, squared_threshold,
                             rejection(options_, bail_out, best_inliers), inliers);
        },
        [] { return std::numeric_limits<double>::infinity(); });
}

void TimedModelEstimator::inliers(const TimedModel &model, double squared_threshold, std::vector<char> *mask) const {
    with_error(
        model.matrix, [&](const auto &error) { inlier_mask(layout_, model.beta, error, squared_threshold, mask); },
        [&] { mask->assign(num_data(), 0); });
}

void TimedModelEstimator::refine(const std::vector<int> &inliers, TimedModel *model) const {
    refine_on_inliers(data_, inliers, geometry_, solver_.time_shift(), options_, model);
}

// ---------------------------------------------------------------------------------------------
RansacStats estimate_timed_model(const Correspondences &data, const SolverInfo &solver, ErrorMetric metric,
                                 const RansacOptions &options, TimedModel *model, std::vector<char> *inlier_mask) {
    TimedModelEstimator estimator(data, solver, metric, options);
    return ransac(estimator, options, model, inlier_mask);
}

}  // namespace camsync
