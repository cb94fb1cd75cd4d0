#pragma once

#include <vector>

#include "camsync/types.h"

namespace camsync {

// The normalized 8-point fundamental matrix (Hartley): least squares on all n >= 8 correspondences,
// then the nearest rank-2 matrix. Appends one solution (none for degenerate input).
int f_8pt(const Points2D &x1, const Points2D &x2, std::vector<Matrix3> *models);

}  // namespace camsync
