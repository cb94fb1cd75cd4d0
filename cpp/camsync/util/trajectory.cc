#include "camsync/util/trajectory.h"

#include <algorithm>

namespace camsync {
namespace {

// The last k with frames[k] <= j (frames[0] <= j): a few steps forward from hint when it is at or
// before j (queries advance by a few samples), then bisection; bisection before hint otherwise.
size_t last_at_or_before(const double *frames, size_t n, double j, size_t hint) {
    if (frames[hint] > j) return static_cast<size_t>(std::upper_bound(frames, frames + hint, j) - frames) - 1;
    const size_t near = std::min(hint + 8, n);
    size_t k = hint;
    while (k + 1 < near && frames[k + 1] <= j) ++k;
    if (k + 1 < near || near == n) return k;
    return static_cast<size_t>(std::upper_bound(frames + k, frames + n, j) - frames) - 1;
}

}  // namespace

bool TrajectoryReader::read(double j, double *xy) {
    const double *frames = s_.frames, *points = s_.points;
    const size_t n = s_.n;
    xy[0] = xy[1] = 0.0;
    if (n < 2 || !(j >= frames[0] && j <= frames[n - 1])) return false;
    const size_t k = k_ = last_at_or_before(frames, n, j, k_);
    if (k + 1 < n && frames[k + 1] - frames[k] <= s_.max_gap) {
        const double t = (j - frames[k]) / (frames[k + 1] - frames[k]);
        xy[0] = (1.0 - t) * points[2 * k] + t * points[2 * k + 2];
        xy[1] = (1.0 - t) * points[2 * k + 1] + t * points[2 * k + 3];
        return true;
    }
    if (j == frames[k] && k > 0 && frames[k] - frames[k - 1] <= s_.max_gap) {
        // The last sample of a run of at least two.
        xy[0] = points[2 * k];
        xy[1] = points[2 * k + 1];
        return true;
    }
    return false;
}

void interpolate_linear(const TrajectorySamples &samples, const double *j, size_t m, double *xy, bool *valid) {
    TrajectoryReader reader(samples);
    for (size_t i = 0; i < m; ++i) valid[i] = reader.read(j[i], xy + 2 * i);
}

size_t linear_correspondences(const TrajectorySamples &samples, const TrackRows &track, double beta0, double rho,
                              double d, bool central, double *x1, double *u, double *v, double *frames) {
    const double back = central ? -d / 2 : 0.0, ahead = central ? d / 2 : d;
    // One reader per offset: each sees increasing frames.
    TrajectoryReader at(samples), behind(samples), in_front(samples);
    size_t kept = 0;
    for (size_t i = 0; i < track.n; ++i) {
        const double *row = track.data + static_cast<std::ptrdiff_t>(i) * track.row_stride;
        const double j0 = rho * row[0] + beta0;
        double point[2], before[2], after[2];
        if (!at.read(j0, point) || !in_front.read(j0 + ahead, after)) continue;
        if (!central) {
            before[0] = point[0];
            before[1] = point[1];
        } else if (!behind.read(j0 + back, before)) {
            continue;
        }
        x1[2 * kept] = row[track.column_stride];
        x1[2 * kept + 1] = row[2 * track.column_stride];
        u[2 * kept] = point[0];
        u[2 * kept + 1] = point[1];
        v[2 * kept] = (after[0] - before[0]) / d;
        v[2 * kept + 1] = (after[1] - before[1]) / d;
        frames[kept] = row[0];
        ++kept;
    }
    return kept;
}

}  // namespace camsync
