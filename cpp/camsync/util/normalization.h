// Hartley normalization of point sets, shared by every solver.
#pragma once

#include <Eigen/Core>

#include "camsync/types.h"

namespace camsync {

// x_normalized = scale * (x - center). Velocities are scaled only: v_normalized = scale * v.
struct Normalization {
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    double scale = 1.0;

    Eigen::Vector2d apply(const Eigen::Vector2d &x) const { return scale * (x - center); }
    // The 3x3 matrix T with [x_normalized; 1] = T [x; 1].
    Matrix3 matrix() const;
};

// The first n points: centroid to the origin, mean distance sqrt(2). Returns false (and an identity normalization)
// when the points have no spread, so that solvers can report "no solution" instead of dividing by 0.
bool hartley_normalization(const Eigen::Vector2d *points, int n, Normalization *normalization);

// 3D points: X_normalized = scale * (X - center), velocities scaled only.
struct Normalization3D {
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    double scale = 1.0;

    Eigen::Vector3d apply(const Eigen::Vector3d &X) const { return scale * (X - center); }
    // The 4x4 matrix T with [X_normalized; 1] = T [X; 1].
    Eigen::Matrix4d matrix() const;
};

// The first n 3D points: centroid to the origin, mean distance sqrt(3); false (identity) when
// they have no spread.
bool normalization_3d(const Eigen::Vector3d *points, int n, Normalization3D *normalization);

// Denormalize a fundamental matrix estimated on normalized points: F = T2^T Fn T1 (up to scale:
// the solvers hand it out through append_solution, which scales it to unit norm).
Matrix3 denormalize_fundamental(const Matrix3 &Fn, const Normalization &n1, const Normalization &n2);

// Denormalize a homography estimated on normalized points: H = T2^-1 Hn T1 (up to scale).
Matrix3 denormalize_homography(const Matrix3 &Hn, const Normalization &n1, const Normalization &n2);

}  // namespace camsync

namespace camsync {

// The mean length of the normalized velocities (normalization.scale * v), or 1 when they are all
// zero. Time-shift solvers divide velocities by it so that the shift they solve for is O(1).
double velocity_scale(const Eigen::Vector2d *v, int n, const Normalization &normalization);

}  // namespace camsync
