// Geometric errors in pixels, evaluated at camera 2's shifted point y = u + beta v: the one source
// of every error function (RANSAC scoring, refinement, and Python through the bindings).
//
// Each error has a scalar form on a matrix's entries held by value, in float or double, which
// loops over many points keep in registers and vectorize (RANSAC scoring, in float: twice the
// lanes, and about 1e-4 px of precision against thresholds of pixels), and an Eigen form in double
// for single points.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // homogeneous(), hnormalized()
#include <cmath>
#include <limits>

#include "camsync/robust/types.h"

namespace camsync {

// The entries of a 3x3 matrix by value, row-major: m[3 * row + column].
template <class T>
struct Entries3 {
    T m[9];
    explicit Entries3(const Matrix3 &M) {
        for (int k = 0; k < 9; ++k) m[k] = static_cast<T>(M(k / 3, k % 3));
    }
};

// A vanishing gradient makes a distance term 0: dividing by infinity (rather than branching
// around the division) keeps the loops over points vectorizable.
template <class T>
constexpr T kNoDistance = std::numeric_limits<T>::infinity();

// Squared Sampson distance of (x1, y) to x2^T F x1 = 0.
template <class T>
T squared_sampson_error(const Entries3<T> &F, T x, T y, T yx, T yy) {
    const T *f = F.m;
    const T a0 = f[0] * x + f[1] * y + f[2], a1 = f[3] * x + f[4] * y + f[5], a2 = f[6] * x + f[7] * y + f[8];
    const T b0 = f[0] * yx + f[3] * yy + f[6], b1 = f[1] * yx + f[4] * yy + f[7];
    const T r = yx * a0 + yy * a1 + a2;
    const T denominator = a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1;
    return r * r / (denominator > 0 ? denominator : kNoDistance<T>);
}

// Squared symmetric epipolar distance: sum of the squared point-to-line distances in both images.
template <class T>
T squared_symmetric_epipolar_error(const Entries3<T> &F, T x, T y, T yx, T yy) {
    const T *f = F.m;
    const T a0 = f[0] * x + f[1] * y + f[2], a1 = f[3] * x + f[4] * y + f[5], a2 = f[6] * x + f[7] * y + f[8];
    const T b0 = f[0] * yx + f[3] * yy + f[6], b1 = f[1] * yx + f[4] * yy + f[7];
    const T r = yx * a0 + yy * a1 + a2, r2 = r * r;
    const T n1 = a0 * a0 + a1 * a1, n2 = b0 * b0 + b1 * b1;
    return r2 / (n1 > 0 ? n1 : kNoDistance<T>) + r2 / (n2 > 0 ? n2 : kNoDistance<T>);
}

// Squared symmetric transfer error: |y - H x1|^2 + |x1 - H^-1 y|^2 (1e30 at a point mapped to
// infinity).
template <class T>
T squared_transfer_error(const Entries3<T> &H, const Entries3<T> &H_inverse, T x, T y, T yx, T yy) {
    const T *h = H.m, *g = H_inverse.m;
    const T fz = h[6] * x + h[7] * y + h[8], bz = g[6] * yx + g[7] * yy + g[8];
    const T fx = (h[0] * x + h[1] * y + h[2]) / fz - yx, fy = (h[3] * x + h[4] * y + h[5]) / fz - yy;
    const T bx = (g[0] * yx + g[1] * yy + g[2]) / bz - x, by = (g[3] * yx + g[4] * yy + g[5]) / bz - y;
    return fz == 0 || bz == 0 ? T(1e30) : fx * fx + fy * fy + bx * bx + by * by;
}

inline double squared_sampson_error(const Matrix3 &F, const Eigen::Vector2d &x1, const Eigen::Vector2d &y) {
    return squared_sampson_error(Entries3<double>(F), x1.x(), x1.y(), y.x(), y.y());
}

inline double squared_symmetric_epipolar_error(const Matrix3 &F, const Eigen::Vector2d &x1, const Eigen::Vector2d &y) {
    return squared_symmetric_epipolar_error(Entries3<double>(F), x1.x(), x1.y(), y.x(), y.y());
}

inline double squared_transfer_error(const Matrix3 &H, const Matrix3 &H_inverse, const Eigen::Vector2d &x1,
                                     const Eigen::Vector2d &y) {
    return squared_transfer_error(Entries3<double>(H), Entries3<double>(H_inverse), x1.x(), x1.y(), y.x(), y.y());
}

// Residuals with their derivatives, for refinement: r (k values), dr/dM (k x 9, M's entries
// row-major) and dr/dy (k x 2) at camera 2's point y.
template <int K>
struct ResidualJacobian {
    Eigen::Matrix<double, K, 1> r;
    Eigen::Matrix<double, K, 9> d_matrix;
    Eigen::Matrix<double, K, 2> d_point;
};

// The signed Sampson residual, r^2 = squared_sampson_error: y^T F x / sqrt(|(F x)_12|^2 + |(F^T y)_12|^2).
inline ResidualJacobian<1> sampson_residual(const Matrix3 &F, const Eigen::Vector2d &x1, const Eigen::Vector2d &y) {
    const Eigen::Vector3d a = x1.homogeneous(), b = y.homogeneous();
    const Eigen::Vector3d Fa = F * a, Ftb = F.transpose() * b;
    const double n = Fa.head<2>().squaredNorm() + Ftb.head<2>().squaredNorm();
    ResidualJacobian<1> out;
    if (!(n > 0.0)) {
        out.r.setZero();
        out.d_matrix.setZero();
        out.d_point.setZero();
        return out;
    }
    const double s = 1.0 / std::sqrt(n), e = b.dot(Fa), r = e * s;
    out.r(0) = r;
    // dn/dF_ij = 2 a_j (Fa)_i [i < 2] + 2 b_i (F^T b)_j [j < 2]
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const double dn = (i < 2 ? 2.0 * a(j) * Fa(i) : 0.0) + (j < 2 ? 2.0 * b(i) * Ftb(j) : 0.0);
            out.d_matrix(0, 3 * i + j) = b(i) * a(j) * s - 0.5 * r / n * dn;
        }
    for (int i = 0; i < 2; ++i) {
        const double dn = 2.0 * (Ftb(0) * F(i, 0) + Ftb(1) * F(i, 1));
        out.d_point(0, i) = Fa(i) * s - 0.5 * r / n * dn;
    }
    return out;
}

// The symmetric transfer residuals (H x1 - y, H^-1 y - x1), inhomogeneous; their squared norm is
// squared_transfer_error. H_inverse must be H's inverse.
inline ResidualJacobian<4> transfer_residuals(const Matrix3 &H, const Matrix3 &H_inverse, const Eigen::Vector2d &x1,
                                              const Eigen::Vector2d &y) {
    const Eigen::Vector3d a = x1.homogeneous(), b = y.homogeneous();
    const Eigen::Vector3d p = H * a, q = H_inverse * b;
    // d(pi)/dp of the projection pi(p) = p_12 / p_3.
    const auto projection_jacobian = [](const Eigen::Vector3d &h) {
        Eigen::Matrix<double, 2, 3> D;
        D << 1.0 / h(2), 0.0, -h(0) / (h(2) * h(2)), 0.0, 1.0 / h(2), -h(1) / (h(2) * h(2));
        return D;
    };
    ResidualJacobian<4> out;
    out.r.head<2>() = p.hnormalized() - y;
    out.r.tail<2>() = q.hnormalized() - x1;
    const Eigen::Matrix<double, 2, 3> Dp = projection_jacobian(p), Dq = projection_jacobian(q);
    // Forward: d(pi(H a))/dH_ij = Dp e_i a_j. Backward: d(H^-1) = -H^-1 dH H^-1, so
    // d(H^-1 b)/dH_ij = -H^-1 e_i q_j.
    const Eigen::Matrix<double, 2, 3> DqG = Dq * H_inverse;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            out.d_matrix.block<2, 1>(0, 3 * i + j) = Dp.col(i) * a(j);
            out.d_matrix.block<2, 1>(2, 3 * i + j) = -DqG.col(i) * q(j);
        }
    out.d_point.topRows<2>() = -Eigen::Matrix2d::Identity();
    out.d_point.bottomRows<2>() = DqG.leftCols<2>();
    return out;
}

}  // namespace camsync
