// Geometric errors in pixels, evaluated at camera 2's shifted point y = u + beta v.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // homogeneous(), hnormalized()

#include "camsync/robust/types.h"

namespace camsync {

// Squared Sampson distance of (x1, y) to x2^T F x1 = 0.
inline double squared_sampson_error(const Matrix3 &F, const Eigen::Vector2d &x1, const Eigen::Vector2d &y) {
    const Eigen::Vector3d a = x1.homogeneous(), b = y.homogeneous();
    const Eigen::Vector3d Fa = F * a, Ftb = F.transpose() * b;
    const double r = b.dot(Fa);
    const double denominator = Fa.head<2>().squaredNorm() + Ftb.head<2>().squaredNorm();
    return denominator > 0.0 ? r * r / denominator : 0.0;
}

// Squared symmetric epipolar distance: sum of the squared point-to-line distances in both images.
inline double squared_symmetric_epipolar_error(const Matrix3 &F, const Eigen::Vector2d &x1, const Eigen::Vector2d &y) {
    const Eigen::Vector3d a = x1.homogeneous(), b = y.homogeneous();
    const Eigen::Vector3d Fa = F * a, Ftb = F.transpose() * b;
    const double r2 = b.dot(Fa) * b.dot(Fa);
    const double n1 = Fa.head<2>().squaredNorm(), n2 = Ftb.head<2>().squaredNorm();
    return (n1 > 0.0 ? r2 / n1 : 0.0) + (n2 > 0.0 ? r2 / n2 : 0.0);
}

// Squared symmetric transfer error: |y - H x1|^2 + |x1 - H^-1 y|^2.
inline double squared_transfer_error(const Matrix3 &H, const Matrix3 &H_inverse, const Eigen::Vector2d &x1,
                                     const Eigen::Vector2d &y) {
    const Eigen::Vector3d forward = H * x1.homogeneous(), backward = H_inverse * y.homogeneous();
    if (forward.z() == 0.0 || backward.z() == 0.0) return 1e30;
    return (forward.hnormalized() - y).squaredNorm() + (backward.hnormalized() - x1).squaredNorm();
}

}  // namespace camsync
