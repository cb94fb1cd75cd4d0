#include "camsync/robust/camera_estimator.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "camsync/robust/ransac.h"
#include "camsync/robust/refinement.h"
#include "camsync/util/normalization.h"

namespace camsync {
namespace {

constexpr int kShiftSteps = 3;  // Gauss-Newton steps of the shift in refine

// The sign of P for which points in front of the camera project with a positive third coordinate.
CameraMatrix oriented(const CameraMatrix &P) { return P.leftCols<3>().determinant() < 0.0 ? CameraMatrix(-P) : P; }

// The DLT of P from points x_i ~ P [Y_i; 1] (both normalised first); false when degenerate.
bool camera_dlt(const Points2D &x, const Points3D &Y, CameraMatrix *P) {
    const int n = static_cast<int>(x.size());
    Normalization n2;
    Normalization3D n3;
    if (n < 6 || !hartley_normalization(x.data(), n, &n2) || !normalization_3d(Y.data(), n, &n3)) return false;
    Eigen::Matrix<double, 12, 12> normal = Eigen::Matrix<double, 12, 12>::Zero();
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector2d u = n2.apply(x[static_cast<size_t>(i)]);
        Eigen::Vector4d point;
        point << n3.apply(Y[static_cast<size_t>(i)]), 1.0;
        const Eigen::Vector3d rows[2] = {Eigen::Vector3d(0.0, -1.0, u.y()), Eigen::Vector3d(1.0, 0.0, -u.x())};
        for (const Eigen::Vector3d &r : rows) {
            Eigen::Matrix<double, 12, 1> a;
            for (int j = 0; j < 3; ++j) a.segment<4>(4 * j) = r(j) * point;
            normal.noalias() += a * a.transpose();
        }
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> solver(normal);
    const Eigen::Matrix<double, 12, 1> p = solver.eigenvectors().col(0);
    const CameraMatrix Pn = Eigen::Map<const Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>(p.data());
    const CameraMatrix denormalized = n2.matrix().inverse() * Pn * n3.matrix();
    const double norm = denormalized.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return false;
    *P = oriented(denormalized / norm);
    return true;
}

// Gauss-Newton steps of the shift alone on the reprojection error of the rows.
double refined_shift(const TrajectoryCorrespondences &data, const std::vector<int> &rows, const TimedCamera &camera) {
    double shift = camera.shift;
    for (int step = 0; step < kShiftSteps; ++step) {
        double jj = 0.0, jr = 0.0;
        for (const int r : rows) {
            const size_t i = static_cast<size_t>(r);
            const Eigen::Vector3d y = camera.P * (data.X[i] + shift * data.V[i]).homogeneous();
            const Eigen::Vector3d dy = camera.P.leftCols<3>() * data.V[i];
            if (!(y.z() > 0.0)) continue;
            const Eigen::Vector2d residual = y.head<2>() / y.z() - data.x[i];
            const Eigen::Vector2d jacobian = (dy.head<2>() - y.head<2>() * dy.z() / y.z()) / y.z();
            jj += jacobian.squaredNorm();
            jr += jacobian.dot(residual);
        }
        if (!(jj > 0.0)) break;
        shift -= jr / jj;
    }
    return std::isfinite(shift) ? shift : camera.shift;
}

double squared_error_sum(const TrajectoryCorrespondences &data, const std::vector<int> &rows,
                         const TimedCamera &camera) {
    double cost = 0.0;
    for (const int r : rows) {
        const size_t i = static_cast<size_t>(r);
        cost += squared_reprojection_error(camera, data.x[i], data.X[i], data.V[i]);
    }
    return std::isfinite(cost) ? cost : std::numeric_limits<double>::infinity();
}

}  // namespace

double squared_reprojection_error(const TimedCamera &camera, const Eigen::Vector2d &x, const Eigen::Vector3d &X,
                                  const Eigen::Vector3d &V) {
    const Eigen::Vector3d y = camera.P * (X + camera.shift * V).homogeneous();
    if (!(y.z() > 0.0)) return std::numeric_limits<double>::infinity();
    return (y.head<2>() / y.z() - x).squaredNorm();
}

void TimedCameraEstimator::score_first(const std::vector<int> &subset) {
    std::vector<char> first(num_data(), 0);
    order_ = subset;
    for (const int i : subset) first[static_cast<size_t>(i)] = 1;
    for (int i = 0; i < static_cast<int>(num_data()); ++i)
        if (!first[static_cast<size_t>(i)]) order_.push_back(i);
}

void TimedCameraEstimator::generate(const std::vector<int> &sample, std::vector<TimedCamera> *models) {
    x_.clear();
    X_.clear();
    V_.clear();
    for (const int i : sample) {
        x_.push_back(data_.x[static_cast<size_t>(i)]);
        X_.push_back(data_.X[static_cast<size_t>(i)]);
        V_.push_back(data_.V[static_cast<size_t>(i)]);
    }
    cameras_.clear();
    shifts_.clear();
    p_beta_6pt(x_, X_, V_, &cameras_, &shifts_);
    for (size_t k = 0; k < cameras_.size(); ++k) models->push_back({oriented(cameras_[k]), shifts_[k]});
}

double TimedCameraEstimator::score(const TimedCamera &model, double squared_threshold, double bail_out,
                                   int best_inliers, int *inliers) const {
    *inliers = 0;
    double cost = 0.0;
    const size_t pretest = std::min(order_.size(), static_cast<size_t>(std::max(options_.pretest_points, 0)));
    for (size_t n = 0; n < order_.size(); ++n) {
        const size_t i = static_cast<size_t>(order_[n]);
        const double error = squared_reprojection_error(model, data_.x[i], data_.X[i], data_.V[i]);
        if (error < squared_threshold) {
            cost += error;
            ++*inliers;
        } else {
            cost += squared_threshold;
        }
        if (cost > bail_out) return std::numeric_limits<double>::infinity();
        // The pretest: half the best model's inlier share, or no further scoring.
        if (n + 1 == pretest && pretest < order_.size() &&
            2.0 * *inliers * static_cast<double>(num_data()) < static_cast<double>(best_inliers) * pretest)
            return std::numeric_limits<double>::infinity();
    }
    return cost;
}

void TimedCameraEstimator::inliers(const TimedCamera &model, double squared_threshold, std::vector<char> *mask) const {
    mask->assign(num_data(), 0);
    for (size_t i = 0; i < num_data(); ++i)
        (*mask)[i] = squared_reprojection_error(model, data_.x[i], data_.X[i], data_.V[i]) < squared_threshold;
}

void TimedCameraEstimator::refine(const std::vector<int> &inliers, TimedCamera *model) const {
    const std::vector<int> subset = refinement_subset(inliers, options_.max_refinement_points);
    Points2D x;
    Points3D Y;
    for (const int r : subset) {
        const size_t i = static_cast<size_t>(r);
        x.push_back(data_.x[i]);
        Y.push_back(data_.X[i] + model->shift * data_.V[i]);
    }
    TimedCamera refined = *model;
    if (!camera_dlt(x, Y, &refined.P)) return;
    refined.shift = refined_shift(data_, subset, refined);
    if (squared_error_sum(data_, subset, refined) < squared_error_sum(data_, subset, *model)) *model = refined;
}

RansacStats estimate_timed_camera(const TrajectoryCorrespondences &data, const RansacOptions &options,
                                  TimedCamera *model, std::vector<char> *inlier_mask) {
    TimedCameraEstimator estimator(data, options);
    return ransac(estimator, options, model, inlier_mask);
}

}  // namespace camsync
