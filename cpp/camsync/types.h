// Common types of the camsync core. Conventions: ../../docs/CONVENTIONS.md
#pragma once

#include <Eigen/Core>
#include <vector>

namespace camsync {

// Pixel points (x right, y down) or per-frame velocities of camera 2, one per correspondence.
using Points2D = std::vector<Eigen::Vector2d>;

// A 3x3 model: a fundamental matrix (x2^T F x1 = 0) or a homography (x2 ~ H x1).
using Matrix3 = Eigen::Matrix3d;

}  // namespace camsync
