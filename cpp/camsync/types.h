// Common types of the camsync core. Conventions: ../../docs/CONVENTIONS.md
#pragma once

#include <Eigen/Core>
#include <vector>

namespace camsync {

// Pixel points (x right, y down) or per-frame velocities of camera 2, one per correspondence.
using Points2D = std::vector<Eigen::Vector2d>;

// A 3x3 model: a fundamental matrix (x2^T F x1 = 0) or a homography (x2 ~ H x1).
using Matrix3 = Eigen::Matrix3d;

// A camera's 3x4 projection matrix: x ~ P [X; 1].
using CameraMatrix = Eigen::Matrix<double, 3, 4>;

// 3D points of a trajectory, or its velocities per unit of its time.
using Points3D = std::vector<Eigen::Vector3d>;

}  // namespace camsync
