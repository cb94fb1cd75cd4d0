// The nearest rank-2 matrix (Frobenius norm): what makes a fundamental matrix of a 3x3 estimate.
#pragma once

#include <Eigen/SVD>

#include "camsync/types.h"

namespace camsync {

inline Matrix3 nearest_rank2(const Matrix3 &F) {
    const Eigen::JacobiSVD<Matrix3> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Vector3d sigma = svd.singularValues();
    sigma(2) = 0.0;
    return svd.matrixU() * sigma.asDiagonal() * svd.matrixV().transpose();
}

}  // namespace camsync
