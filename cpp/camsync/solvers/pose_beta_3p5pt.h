#pragma once

#include <vector>

#include "camsync/solvers/p3p.h"
#include "camsync/types.h"

namespace camsync {

// Minimal calibrated pose + time shift from 3.5 points of a moving object and its 3D trajectory:
// every (R, t, dk) with x_i ~ R (X_i + dk V_i) + t for points 0-2 and the x-coordinate of point
// 3, dk in [-max_shift, max_shift]. x: normalised image points (K^-1 [pixel; 1], dehomogenised),
// X_i the trajectory at the linearisation time of sample i, V_i its velocity there (per unit of
// the trajectory's time). dk is the hidden variable: at every dk the first three points give a
// P3P (up to 4 poses, each a branch continuous in dk), and the roots of point 3's x-residual
// along each branch (followed from grid shift to grid shift by mutually nearest rotations) are
// bracketed on a grid of shifts (and from where branches are born between grid shifts) and
// refined by the Illinois method. Returns the number of solutions appended.
int pose_beta_3p5pt(const Points2D &x, const Points3D &X, const Points3D &V, double max_shift,
                    std::vector<Pose> *poses, std::vector<double> *shifts);

}  // namespace camsync
