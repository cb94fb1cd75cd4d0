#pragma once

#include <Eigen/Core>
#include <vector>

#include "camsync/types.h"

namespace camsync {

// A calibrated camera's pose: X_camera = R X + t.
struct Pose {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

// The classical P3P: every pose with each of three world points X_i in front of the camera on
// the ray of its unit bearing b_i. Grunert's quartic in the ratio of two depths (Haralick et al.,
// "Review and analysis of solutions of the three point perspective pose estimation problem",
// IJCV 1994), then the rigid motion of the three points (Kabsch). Returns how many were appended
// (at most 4; none for collinear or coincident points).
int p3p(const Eigen::Vector3d bearings[3], const Eigen::Vector3d points[3], std::vector<Pose> *poses);

}  // namespace camsync
