#pragma once

#include <vector>

#include "camsync/types.h"

namespace camsync {

// Fundamental matrix + time shift from 9 correspondences as the generalized eigenvalue problem
// (M1 + beta M2) f = 0 of Albl et al. (CVPR 2017, sec. 4.2). Arguments as f_beta_8pt; uses the
// first 9 entries; up to 6 solutions.
// The 9x9 pencil has 3 infinite eigenvalues (F's third row carries no beta); eliminating that row
// leaves a 6x6 pencil A + beta B. Its eigenvalues are the real roots of the characteristic
// polynomial det(A + beta B) (degree 6, exact minors, Sturm root finder: the default and fastest),
// or come from shift-and-invert as a standard eigenproblem (Eigen's real Schur form, kept as the
// reference the benchmark compares with). The eigenvector is the cofactor vector of the
// polynomial expansion, or the null vector of A + beta B from the data. F is the exact solution
// of the 9 linear equations, in general not of rank 2; with enforce_rank2 its nearest rank-2
// matrix is returned instead.
enum class PencilEigenvalues { kCharacteristicPolynomial, kShiftAndInvert };

int f_beta_9pt(const Points2D &x1, const Points2D &x2, const Points2D &v, std::vector<Matrix3> *models,
               std::vector<double> *betas, bool enforce_rank2 = false,
               PencilEigenvalues method = PencilEigenvalues::kCharacteristicPolynomial);

}  // namespace camsync
