#pragma once

#include <vector>

#include "camsync/types.h"
#include "camsync/util/polynomial.h"

namespace camsync {

// Minimal fundamental matrix + time shift from 8 correspondences (Albl et al., CVPR 2017, sec. 4.1):
// every real (F, beta) with (x2_i + beta v_i)^T F x1_i = 0 and det F = 0, up to 16.
//   x1: camera-1 samples s_i; x2: camera-2 points u_i at the linearisation point;
//   v: camera-2 velocities per frame; beta: correction of the shift in frames of camera 2.
// Uses the first 8 entries. Solutions are appended; returns their number.
//
// Instead of the paper's Groebner template, beta is the hidden variable: with the third row of F
// eliminated (its coefficients x1_i do not depend on beta), the first two rows are the null vector
// of a 5x6 pencil (degree-5 cofactors), the third row has degree 6, and det F(beta) is one
// polynomial of degree 16 whose real roots are the solutions (root_finder: see polynomial.h).
// Where the pencil is close to rank 4 the polynomial's roots scatter; beside a root that stays off
// after polishing, or whose condition number is above 1e10, come the solutions from the pencil's
// near-null space, refined by Newton's method on the joint system in (F, beta). Each solution is
// handed out once.
int f_beta_8pt(const Points2D &x1, const Points2D &x2, const Points2D &v, std::vector<Matrix3> *models,
               std::vector<double> *betas, RootFinder root_finder = RootFinder::kBracketing);

}  // namespace camsync
