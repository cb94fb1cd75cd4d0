#pragma once

#include <vector>

#include "camsync/types.h"

namespace camsync {

// The normalized DLT homography (x2 ~ H x1): least squares on all n >= 4 correspondences.
// Appends one solution (none for degenerate input).
int h_4pt(const Points2D &x1, const Points2D &x2, std::vector<Matrix3> *models);

}  // namespace camsync
