// Eigenvalues of many small symmetric matrices at once: the shift priors score every candidate
// shift by the two smallest eigenvalues of a moment matrix, 9x9 for F or H between two cameras
// (camsync.prior), 12x12 for a camera against a 3D trajectory (camsync.prior3d).
#pragma once

#include <cstddef>

namespace camsync {

// The two smallest eigenvalues, ascending, of each of the n symmetric size x size matrices (size
// 9 or 12) stored row-major one after the other in `matrices`, written to out[2k], out[2k + 1].
// Returns false for another size.
bool smallest_eigenvalues(const double *matrices, size_t n, int size, double *out);

}  // namespace camsync
