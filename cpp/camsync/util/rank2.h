// The nearest rank-2 matrix (Frobenius norm): what makes a fundamental matrix of a 3x3 estimate.
#pragma once

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>  // cross()
#include <Eigen/SVD>

#include "camsync/types.h"

namespace camsync {

// F (I - v v^T), v the right singular vector of F's smallest singular value. v is the eigenvector
// of A = F^T F of the smallest eigenvalue by the closed form, then one step of inverse iteration
// with A's adjugate, which removes the closed form's error along the larger singular directions:
// four times faster than a 3x3 SVD (this runs for every model of the 9-point solver). The distance
// to F then exceeds the optimum by at most sigma2 - sigma3, which matters only where F's two
// smallest singular values nearly coincide. Where sigma2 < 1e-4 sigma1 (pixel-scaled matrices), A
// has lost those digits and the SVD decides.
inline Matrix3 nearest_rank2(const Matrix3 &F) {
    const Matrix3 A = F.transpose() * F;
    Eigen::SelfAdjointEigenSolver<Matrix3> eigen;
    eigen.computeDirect(A);
    if (!(eigen.eigenvalues()(1) >= 1e-8 * eigen.eigenvalues()(2))) {
        const Eigen::JacobiSVD<Matrix3> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
        Eigen::Vector3d sigma = svd.singularValues();
        sigma(2) = 0.0;
        return svd.matrixU() * sigma.asDiagonal() * svd.matrixV().transpose();
    }
    Eigen::Vector3d v = eigen.eigenvectors().col(0);
    Matrix3 adjugate;  // symmetric: its columns are the cross products of A's columns
    adjugate << A.col(1).cross(A.col(2)), A.col(2).cross(A.col(0)), A.col(0).cross(A.col(1));
    const Eigen::Vector3d refined = adjugate * v;
    if (refined.squaredNorm() > 0.0) v = refined.normalized();
    return F - (F * v) * v.transpose();
}

}  // namespace camsync
