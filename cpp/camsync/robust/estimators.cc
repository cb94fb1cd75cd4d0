#include "camsync/robust/estimators.h"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <optional>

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

// At most max_points of the inliers, evenly spaced, so that refinement cost stays bounded.
std::vector<int> refinement_subset(const std::vector<int> &inliers, int max_points) {
    if (static_cast<int>(inliers.size()) <= max_points) return inliers;
    std::vector<int> subset;
    const double step = static_cast<double>(inliers.size()) / max_points;
    for (int k = 0; k < max_points; ++k) subset.push_back(inliers[static_cast<size_t>(k * step)]);
    return subset;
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
FundamentalEstimator::FundamentalEstimator(const Correspondences &data, const SolverInfo &solver, ErrorMetric metric,
                                           const RansacOptions &options)
    : data_(data), solver_(solver), metric_(metric), options_(options) {}

void FundamentalEstimator::score_first(const std::vector<int> &subset) { layout_ = ScoringLayout(data_, subset); }

void FundamentalEstimator::generate(const std::vector<int> &sample, std::vector<TimedModel> *models) {
    solver_.generate(data_, sample, models);
}

template <class Visit>
auto FundamentalEstimator::with_error(const Matrix3 &F, const Visit &visit) const {
    const Entries3<float> f(F);
    if (metric_ == ErrorMetric::kSymmetricEpipolar)
        return visit([f](float x, float y, float yx, float yy) {
            return squared_symmetric_epipolar_error(f, x, y, yx, yy);
        });
    return visit([f](float x, float y, float yx, float yy) { return squared_sampson_error(f, x, y, yx, yy); });
}

// The scoring is the hot path of every RANSAC: cloned for AVX2 (util/vector_clones.h).
CAMSYNC_VECTOR_CLONES
double FundamentalEstimator::score(const TimedModel &model, double squared_threshold, double bail_out,
                                   int best_inliers, int *inliers) const {
    return with_error(model.matrix, [&](const auto &error) {
        return msac_cost(layout_, model.beta, error, squared_threshold, rejection(options_, bail_out, best_inliers),
                         inliers);
    });
}

void FundamentalEstimator::inliers(const TimedModel &model, double squared_threshold, std::vector<char> *mask) const {
    with_error(model.matrix, [&](const auto &error) { inlier_mask(layout_, model.beta, error, squared_threshold, mask); });
}

void FundamentalEstimator::refine(const std::vector<int> &inliers, TimedModel *model) const {
    refine_on_inliers(data_, inliers, Geometry::kFundamental, solver_.time_shift(), options_, model);
}

// ---------------------------------------------------------------------------------------------
HomographyEstimator::HomographyEstimator(const Correspondences &data, const SolverInfo &solver,
                                         const RansacOptions &options)
    : data_(data), solver_(solver), options_(options) {}

void HomographyEstimator::score_first(const std::vector<int> &subset) { layout_ = ScoringLayout(data_, subset); }

void HomographyEstimator::generate(const std::vector<int> &sample, std::vector<TimedModel> *models) {
    solver_.generate(data_, sample, models);
}

namespace {
// The transfer error of H at the shifted points, or none when H is singular (no inliers then).
struct TransferError {
    Entries3<float> H, H_inverse;
    float operator()(float x, float y, float yx, float yy) const {
        return squared_transfer_error(H, H_inverse, x, y, yx, yy);
    }
};

std::optional<TransferError> transfer_error(const Matrix3 &H) {
    const Eigen::FullPivLU<Matrix3> lu(H);
    if (!lu.isInvertible()) return std::nullopt;
    return TransferError{Entries3<float>(H), Entries3<float>(lu.inverse())};
}
}  // namespace

CAMSYNC_VECTOR_CLONES
double HomographyEstimator::score(const TimedModel &model, double squared_threshold, double bail_out,
                                  int best_inliers, int *inliers) const {
    const std::optional<TransferError> error = transfer_error(model.matrix);
    *inliers = 0;
    if (!error) return std::numeric_limits<double>::infinity();
    return msac_cost(layout_, model.beta, *error, squared_threshold, rejection(options_, bail_out, best_inliers),
                     inliers);
}

void HomographyEstimator::inliers(const TimedModel &model, double squared_threshold, std::vector<char> *mask) const {
    const std::optional<TransferError> error = transfer_error(model.matrix);
    if (error) inlier_mask(layout_, model.beta, *error, squared_threshold, mask);
    else mask->assign(num_data(), 0);
}

void HomographyEstimator::refine(const std::vector<int> &inliers, TimedModel *model) const {
    refine_on_inliers(data_, inliers, Geometry::kHomography, solver_.time_shift(), options_, model);
}

// ---------------------------------------------------------------------------------------------
RansacStats estimate_timed_model(const Correspondences &data, const SolverInfo &solver, ErrorMetric metric,
                                 const RansacOptions &options, TimedModel *model, std::vector<char> *inlier_mask) {
    if (solver.geometry == Geometry::kHomography) {
        HomographyEstimator estimator(data, solver, options);
        return ransac(estimator, options, model, inlier_mask);
    }
    FundamentalEstimator estimator(data, solver, metric, options);
    return ransac(estimator, options, model, inlier_mask);
}

}  // namespace camsync
