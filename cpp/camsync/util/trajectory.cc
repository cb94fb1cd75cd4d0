#include "camsync/util/trajectory.h"

#include <algorithm>

namespace camsync {
namespace {

// The last k with frames[k] <= j (frames[0] <= j), by galloping forward from hint when it is at
// or before j, else by bisection before it.
size_t last_at_or_before(const double *frames, size_t n, double j, size_t hint) {
    if (frames[hint] > j) return static_cast<size_t>(std::upper_bound(frames, frames + hint, j) - frames) - 1;
    size_t lo = hint, step = 1;
    while (lo + step < n && frames[lo + step] <= j) {
        lo += step;
        step *= 2;
    }
    const size_t hi = std::min(lo + step, n);
    return static_cast<size_t>(std::upper_bound(frames + lo, frames + hi, j) - frames) - 1;
}

}  // namespace

void interpolate_linear(const double *frames, const double *points, size_t n, double max_gap, const double *j,
                        size_t m, double *xy, bool *valid) {
    size_t k = 0;
    for (size_t i = 0; i < m; ++i) {
        valid[i] = false;
        xy[2 * i] = xy[2 * i + 1] = 0.0;
        if (n < 2 || !(j[i] >= frames[0] && j[i] <= frames[n - 1])) continue;
        k = last_at_or_before(frames, n, j[i], k);
        if (k + 1 < n && frames[k + 1] - frames[k] <= max_gap) {
            const double t = (j[i] - frames[k]) / (frames[k + 1] - frames[k]);
            xy[2 * i] = (1.0 - t) * points[2 * k] + t * points[2 * k + 2];
            xy[2 * i + 1] = (1.0 - t) * points[2 * k + 1] + t * points[2 * k + 3];
            valid[i] = true;
        } else if (j[i] == frames[k] && k > 0 && frames[k] - frames[k - 1] <= max_gap) {
            // The last sample of a run of at least two.
            xy[2 * i] = points[2 * k];
            xy[2 * i + 1] = points[2 * k + 1];
            valid[i] = true;
        }
    }
}

}  // namespace camsync
