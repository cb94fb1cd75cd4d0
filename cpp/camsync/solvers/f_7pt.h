#pragma once

#include <vector>

#include "camsync/types.h"

namespace camsync {

// The classical 7-point fundamental matrix (x2^T F x1 = 0, det F = 0): 1 or 3 solutions.
// Uses the first 7 entries; solutions are appended; returns their number.
int f_7pt(const Points2D &x1, const Points2D &x2, std::vector<Matrix3> *models);

}  // namespace camsync
