// Camera 2's image trajectory s'(j) at real frames j, interpolated linearly between its samples
// inside runs whose frame gaps are at most max_gap, never across a longer gap.
#pragma once

#include <cstddef>

namespace camsync {

// The points (xy[2i], xy[2i + 1]) at frames j[i], i < m, of the n samples (frames[k], points[2k],
// points[2k + 1]), frames increasing; valid[i] is false (and the point 0) where j[i] falls outside
// every run of at least two samples. Each search starts from the previous query's sample, so
// increasing queries (camera 1's frames mapped by rho * i + beta) cost O(1) each.
void interpolate_linear(const double *frames, const double *points, size_t n, double max_gap, const double *j,
                        size_t m, double *xy, bool *valid);

}  // namespace camsync
