#include "camsync/robust/estimators.h"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <optional>

#include "camsync/robust/errors.h"
#include "camsync/robust/levenberg_marquardt.h"
#include "camsync/robust/ransac.h"
#include "camsync/solvers/f_7pt.h"
#include "camsync/solvers/f_8pt.h"
#include "camsync/solvers/f_beta_8pt.h"
#include "camsync/solvers/f_beta_9pt.h"
#include "camsync/solvers/h_4pt.h"
#include "camsync/solvers/h_beta_5pt.h"
#include "camsync/util/rank2.h"
#include "camsync/util/vector_clones.h"

namespace camsync {
namespace {

int minimal_sample_size(MinimalSolver solver) {
    switch (solver) {
        case MinimalSolver::kFBeta8pt: return 8;
        case MinimalSolver::kFBeta9pt: return 9;
        case MinimalSolver::kF7pt: return 7;
        case MinimalSolver::kHBeta5pt: return 5;
        case MinimalSolver::kH4pt: return 4;
    }
    return 0;
}

void gather(const Correspondences &data, const std::vector<int> &indices, Points2D *x1, Points2D *u, Points2D *v) {
    x1->clear();
    u->clear();
    v->clear();
    for (const int i : indices) {
        x1->push_back(data.x1[static_cast<size_t>(i)]);
        u->push_back(data.u[static_cast<size_t>(i)]);
        v->push_back(data.v[static_cast<size_t>(i)]);
    }
}

// Camera-1 points and camera 2's shifted points u + beta v of the given correspondences: the
// input of the non-minimal refits.
void shifted_points(const Correspondences &data, const std::vector<int> &indices, double beta, Points2D *x1,
                    Points2D *y) {
    for (const int i : indices) {
        x1->push_back(data.x1[static_cast<size_t>(i)]);
        y->push_back(data.u[static_cast<size_t>(i)] + beta * data.v[static_cast<size_t>(i)]);
    }
}

// Solver output as models; solvers without time shift leave betas empty (beta = 0).
void append_models(const std::vector<Matrix3> &matrices, const std::vector<double> &betas,
                   std::vector<TimedModel> *models) {
    for (size_t k = 0; k < matrices.size(); ++k) models->push_back({matrices[k], betas.empty() ? 0.0 : betas[k]});
}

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

// Parameters of LM: the 9 entries of the matrix (scale fixed by a penalty) and beta if estimated.
Eigen::VectorXd pack(const TimedModel &model, bool time_shift) {
    Eigen::VectorXd p(time_shift ? 10 : 9);
    for (int k = 0; k < 9; ++k) p(k) = model.matrix(k / 3, k % 3);
    if (time_shift) p(9) = model.beta;
    return p;
}

TimedModel unpack(const Eigen::VectorXd &p, bool time_shift) {
    TimedModel model;
    for (int k = 0; k < 9; ++k) model.matrix(k / 3, k % 3) = p(k);
    model.matrix /= model.matrix.norm();
    model.beta = time_shift ? p(9) : 0.0;
    return model;
}

}  // namespace

bool has_time_shift(MinimalSolver solver) {
    return solver == MinimalSolver::kFBeta8pt || solver == MinimalSolver::kFBeta9pt ||
           solver == MinimalSolver::kHBeta5pt;
}

bool is_homography(MinimalSolver solver) {
    return solver == MinimalSolver::kHBeta5pt || solver == MinimalSolver::kH4pt;
}

// ---------------------------------------------------------------------------------------------
FundamentalEstimator::FundamentalEstimator(const Correspondences &data, MinimalSolver solver, ErrorMetric metric,
                                           const RansacOptions &options)
    : data_(data), solver_(solver), metric_(metric), options_(options) {}

int FundamentalEstimator::sample_size() const { return minimal_sample_size(solver_); }

void FundamentalEstimator::score_first(const std::vector<int> &subset) { layout_ = ScoringLayout(data_, subset); }

void FundamentalEstimator::generate(const std::vector<int> &sample, std::vector<TimedModel> *models) {
    gather(data_, sample, &x1_, &u_, &v_);
    matrices_.clear();
    betas_.clear();
    if (solver_ == MinimalSolver::kFBeta8pt) f_beta_8pt(x1_, u_, v_, &matrices_, &betas_);
    else if (solver_ == MinimalSolver::kFBeta9pt) f_beta_9pt(x1_, u_, v_, &matrices_, &betas_, true);
    else f_7pt(x1_, u_, &matrices_);
    append_models(matrices_, betas_, models);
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
    const std::vector<int> subset = refinement_subset(inliers, options_.max_refinement_points);
    if (subset.size() < 9) return;
    const bool time_shift = has_time_shift(solver_);
    // Non-minimal refit at the current shift.
    Points2D x1, y;
    shifted_points(data_, subset, model->beta, &x1, &y);
    std::vector<Matrix3> refit;
    f_8pt(x1, y, &refit);
    auto subset_cost = [&](const TimedModel &m) {
        double cost = 0.0;
        for (const int i : subset) cost += squared_sampson_error(m.matrix, data_.x1[static_cast<size_t>(i)],
                                                                 data_.u[static_cast<size_t>(i)] + m.beta * data_.v[static_cast<size_t>(i)]);
        return cost;
    };
    if (!refit.empty() && subset_cost({refit[0], model->beta}) < subset_cost(*model)) model->matrix = refit[0];

    // Levenberg-Marquardt on the Sampson residuals (and beta).
    const Matrix3 start = model->matrix / model->matrix.norm();
    const auto residuals = [&](const Eigen::VectorXd &p, Eigen::VectorXd *r) {
        r->resize(static_cast<Eigen::Index>(subset.size()) + 1);
        Matrix3 F;
        for (int k = 0; k < 9; ++k) F(k / 3, k % 3) = p(k);
        const double beta = time_shift ? p(9) : 0.0;
        for (size_t k = 0; k < subset.size(); ++k) {
            const size_t i = static_cast<size_t>(subset[k]);
            const Eigen::Vector3d a = data_.x1[i].homogeneous(), b = (data_.u[i] + beta * data_.v[i]).homogeneous();
            const Eigen::Vector3d Fa = F * a, Ftb = F.transpose() * b;
            const double denominator = Fa.head<2>().squaredNorm() + Ftb.head<2>().squaredNorm();
            (*r)(static_cast<Eigen::Index>(k)) = denominator > 0.0 ? b.dot(Fa) / std::sqrt(denominator) : 0.0;
        }
        (*r)(static_cast<Eigen::Index>(subset.size())) = F.squaredNorm() - 1.0;  // fixes the scale
    };
    Eigen::VectorXd p = pack({start, model->beta}, time_shift);
    levenberg_marquardt(residuals, &p, options_.refinement_iterations);
    TimedModel refined = unpack(p, time_shift);
    refined.matrix = nearest_rank2(refined.matrix).normalized();
    if (refined.matrix.allFinite() && std::isfinite(refined.beta) && subset_cost(refined) < subset_cost(*model))
        *model = refined;
    else
        model->matrix = nearest_rank2(model->matrix).normalized();
}

// ---------------------------------------------------------------------------------------------
HomographyEstimator::HomographyEstimator(const Correspondences &data, MinimalSolver solver,
                                         const RansacOptions &options)
    : data_(data), solver_(solver), options_(options) {}

int HomographyEstimator::sample_size() const { return minimal_sample_size(solver_); }

void HomographyEstimator::score_first(const std::vector<int> &subset) { layout_ = ScoringLayout(data_, subset); }

void HomographyEstimator::generate(const std::vector<int> &sample, std::vector<TimedModel> *models) {
    gather(data_, sample, &x1_, &u_, &v_);
    matrices_.clear();
    betas_.clear();
    if (solver_ == MinimalSolver::kHBeta5pt) h_beta_5pt(x1_, u_, v_, &matrices_, &betas_);
    else h_4pt(x1_, u_, &matrices_);
    append_models(matrices_, betas_, models);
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
    const std::vector<int> subset = refinement_subset(inliers, options_.max_refinement_points);
    if (subset.size() < 5) return;
    const bool time_shift = has_time_shift(solver_);
    Points2D x1, y;
    shifted_points(data_, subset, model->beta, &x1, &y);
    const auto transfer_cost = [&](const TimedModel &m) {
        double cost = 0.0;
        for (const int i : subset) {
            const Eigen::Vector3d forward = m.matrix * data_.x1[static_cast<size_t>(i)].homogeneous();
            cost += (forward.hnormalized() - (data_.u[static_cast<size_t>(i)] + m.beta * data_.v[static_cast<size_t>(i)]))
                        .squaredNorm();
        }
        return std::isfinite(cost) ? cost : 1e300;
    };
    std::vector<Matrix3> refit;
    h_4pt(x1, y, &refit);
    if (!refit.empty() && transfer_cost({refit[0], model->beta}) < transfer_cost(*model)) model->matrix = refit[0];

    const auto residuals = [&](const Eigen::VectorXd &p, Eigen::VectorXd *r) {
        r->resize(2 * static_cast<Eigen::Index>(subset.size()) + 1);
        Matrix3 H;
        for (int k = 0; k < 9; ++k) H(k / 3, k % 3) = p(k);
        const double beta = time_shift ? p(9) : 0.0;
        for (size_t k = 0; k < subset.size(); ++k) {
            const size_t i = static_cast<size_t>(subset[k]);
            const Eigen::Vector3d forward = H * data_.x1[i].homogeneous();
            const Eigen::Vector2d e = forward.hnormalized() - (data_.u[i] + beta * data_.v[i]);
            r->segment<2>(2 * static_cast<Eigen::Index>(k)) = e;
        }
        (*r)(r->size() - 1) = H.squaredNorm() - 1.0;
    };
    Eigen::VectorXd p = pack({model->matrix / model->matrix.norm(), model->beta}, time_shift);
    levenberg_marquardt(residuals, &p, options_.refinement_iterations);
    const TimedModel refined = unpack(p, time_shift);
    if (refined.matrix.allFinite() && std::isfinite(refined.beta) && transfer_cost(refined) < transfer_cost(*model))
        *model = refined;
}

// ---------------------------------------------------------------------------------------------
RansacStats estimate_timed_model(const Correspondences &data, MinimalSolver solver, ErrorMetric metric,
                                 const RansacOptions &options, TimedModel *model, std::vector<char> *inlier_mask) {
    if (is_homography(solver)) {
        HomographyEstimator estimator(data, solver, options);
        return ransac(estimator, options, model, inlier_mask);
    }
    FundamentalEstimator estimator(data, solver, metric, options);
    return ransac(estimator, options, model, inlier_mask);
}

}  // namespace camsync
