// Geometric errors in pixels, evaluated at camera 2's shifted point y = u + beta v.
//
// Each error has a scalar form on a matrix's entries held by value, which loops over many points
// keep in registers and vectorize (RANSAC scoring), and an Eigen form for single points.
#pragma once

#include <Eigen/Core>
#include <limits>

#include "camsync/robust/types.h"

namespace camsync {

// The entries of a 3x3 matrix by value, row-major: m[3 * row + column].
struct Entries3 {
    double m[9];
    explicit Entries3(const Matrix3 &M) {
        for (int k = 0; k < 9; ++k) m[k] = M(k / 3, k % 3);
    }
};

// A vanishing gradient makes a distance term 0: dividing by infinity (rather than branching
// around the division) keeps the loops over points vectorizable.
constexpr double kNoDistance = std::numeric_limits<double>::infinity();

// Squared Sampson distance of (x1, y) to x2^T F x1 = 0.
inline double squared_sampson_error(const Entries3 &F, double x, double y, double yx, double yy) {
    const double *f = F.m;
    const double a0 = f[0] * x + f[1] * y + f[2], a1 = f[3] * x + f[4] * y + f[5], a2 = f[6] * x + f[7] * y + f[8];
    const double b0 = f[0] * yx + f[3] * yy + f[6], b1 = f[1] * yx + f[4] * yy + f[7];
    const double r = yx * a0 + yy * a1 + a2;
    const double denominator = a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1;
    return r * r / (denominator > 0.0 ? denominator : kNoDistance);
}

// Squared symmetric epipolar distance: sum of the squared point-to-line distances in both images.
inline double squared_symmetric_epipolar_error(const Entries3 &F, double x, double y, double yx, double yy) {
    const double *f = F.m;
    const double a0 = f[0] * x + f[1] * y + f[2], a1 = f[3] * x + f[4] * y + f[5], a2 = f[6] * x + f[7] * y + f[8];
    const double b0 = f[0] * yx + f[3] * yy + f[6], b1 = f[1] * yx + f[4] * yy + f[7];
    const double r = yx * a0 + yy * a1 + a2, r2 = r * r;
    const double n1 = a0 * a0 + a1 * a1, n2 = b0 * b0 + b1 * b1;
    return r2 / (n1 > 0.0 ? n1 : kNoDistance) + r2 / (n2 > 0.0 ? n2 : kNoDistance);
}

// Squared symmetric transfer error: |y - H x1|^2 + |x1 - H^-1 y|^2 (1e30 at a point mapped to
// infinity).
inline double squared_transfer_error(const Entries3 &H, const Entries3 &H_inverse, double x, double y, double yx,
                                     double yy) {
    const double *h = H.m, *g = H_inverse.m;
    const double fz = h[6] * x + h[7] * y + h[8], bz = g[6] * yx + g[7] * yy + g[8];
    const double fx = (h[0] * x + h[1] * y + h[2]) / fz - yx, fy = (h[3] * x + h[4] * y + h[5]) / fz - yy;
    const double bx = (g[0] * yx + g[1] * yy + g[2]) / bz - x, by = (g[3] * yx + g[4] * yy + g[5]) / bz - y;
    return fz == 0.0 || bz == 0.0 ? 1e30 : fx * fx + fy * fy + bx * bx + by * by;
}

inline double squared_sampson_error(const Matrix3 &F, const Eigen::Vector2d &x1, const Eigen::Vector2d &y) {
    return squared_sampson_error(Entries3(F), x1.x(), x1.y(), y.x(), y.y());
}

inline double squared_symmetric_epipolar_error(const Matrix3 &F, const Eigen::Vector2d &x1, const Eigen::Vector2d &y) {
    return squared_symmetric_epipolar_error(Entries3(F), x1.x(), x1.y(), y.x(), y.y());
}

inline double squared_transfer_error(const Matrix3 &H, const Matrix3 &H_inverse, const Eigen::Vector2d &x1,
                                     const Eigen::Vector2d &y) {
    return squared_transfer_error(Entries3(H), Entries3(H_inverse), x1.x(), x1.y(), y.x(), y.y());
}

}  // namespace camsync
