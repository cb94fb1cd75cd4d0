#pragma once

#include <Eigen/Core>
#include <vector>

#include "camsync/types.h"

namespace camsync {

// Minimal camera + time shift from 6 image points of a moving object and its 3D trajectory (the
// paper's linearisation with a projection in place of F): every real (P, dk) with
// x_i ~ P [X_i + dk V_i; 1], X_i the trajectory at the linearisation time of sample i and V_i its
// velocity there, dk the correction of the time shift in the trajectory's time units. Two rows of
// [x_i]x per point give (A + dk B) p = 0 for the 12 entries of P: a 12x12 generalized eigenproblem
// solved by QZ; B has three zero columns (the velocities have no homogeneous part), so at most 9
// eigenvalues are finite. Points and trajectory are normalized (Hartley, and centroid and mean
// distance sqrt(3) in 3D) first. Returns the number of solutions appended; P unit Frobenius norm.
int p_beta_6pt(const Points2D &x, const Points3D &X, const Points3D &V, std::vector<CameraMatrix> *cameras,
               std::vector<double> *shifts);

}  // namespace camsync
