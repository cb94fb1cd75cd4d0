#pragma once

#include <vector>

#include "camsync/types.h"

namespace camsync {

// Minimal homography + time shift from 4.5 correspondences (Albl et al., CVPR 2017, sec. 4.3):
// every real (H, beta) with H x1_i ~ x2_i + beta v_i for points 1-4 and the x-equation of point 5;
// up to 3. Arguments as f_beta_8pt; uses the first 5 entries.
// Elimination: H's first two rows enter linearly without beta, so the left null vectors of their
// coefficients (3 of them, from 3x3 determinants) leave a 3x3 pencil in H's third row; its
// determinant is a cubic in beta.
int h_beta_5pt(const Points2D &x1, const Points2D &x2, const Points2D &v, std::vector<Matrix3> *models,
               std::vector<double> *betas);

// The same problem as one 9x9 generalized eigenvalue problem (A0 + beta A1) h = 0, solved by QZ;
// 6 of its eigenvalues are infinite. Slower; the reference for h_beta_5pt.
int h_beta_5pt_gep(const Points2D &x1, const Points2D &x2, const Points2D &v, std::vector<Matrix3> *models,
                   std::vector<double> *betas);

}  // namespace camsync
