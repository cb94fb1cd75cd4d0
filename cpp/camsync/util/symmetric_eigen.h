// Eigenvalues of many small symmetric matrices at once: the shift prior scores every candidate
// shift of a pair by the two smallest eigenvalues of a 9x9 moment matrix (camsync.prior).
#pragma once

#include <cstddef>

namespace camsync {

// The two smallest eigenvalues, ascending, of each of the n symmetric 9x9 matrices stored
// row-major one after the other in `matrices` (81 doubles each), written to out[2k], out[2k + 1].
void smallest_eigenvalues_9x9(const double *matrices, size_t n, double *out);

}  // namespace camsync
