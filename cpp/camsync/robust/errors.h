// Geometric errors in pixels, evaluated at camera 2's shifted point y = u + beta v.
//
// Each error has a scalar form on a matrix's entries held by value, in float or double, which
// loops over many points keep in registers and vectorize (RANSAC scoring, in float: twice the
// lanes, and about 1e-4 px of precision against thresholds of pixels), and an Eigen form in double
// for single points.
#pragma once

#include <Eigen/Core>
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

}  // namespace camsync
