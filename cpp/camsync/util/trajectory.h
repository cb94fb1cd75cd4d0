// Camera 2's image trajectory s'(j) at real frames j, interpolated linearly between its samples
// inside runs whose frame gaps are at most max_gap, never across a longer gap; and the
// correspondences of camera 1's samples with it (docs/CONVENTIONS.md).
#pragma once

#include <cstddef>

namespace camsync {

// The n samples (frames[k], points[2k], points[2k + 1]) of a trajectory, frames increasing.
struct TrajectorySamples {
    const double *frames;
    const double *points;
    size_t n;
    double max_gap;
};

// Reads a trajectory at a sequence of frames. Each search starts from the previous query's
// sample, so increasing queries (camera 1's frames mapped by rho * i + beta) cost O(1) each.
class TrajectoryReader {
  public:
    explicit TrajectoryReader(const TrajectorySamples &samples) : s_(samples) {}
    // The point at frame j into xy[0], xy[1]; false (and the point 0) where j falls outside every
    // run of at least two samples.
    bool read(double j, double *xy);

  private:
    TrajectorySamples s_;
    size_t k_ = 0;  // the previous query's sample
};

// The points (xy[2i], xy[2i + 1]) at frames j[i], i < m; valid[i] as TrajectoryReader::read.
void interpolate_linear(const TrajectorySamples &samples, const double *j, size_t m, double *xy, bool *valid);

// Camera-1 samples as n rows [frame, x, y]: entry c of row i at data[i * row_stride + c * column_stride].
struct TrackRows {
    const double *data;
    size_t n;
    std::ptrdiff_t row_stride, column_stride;
};

// Correspondences of camera 1's samples with camera 2's trajectory for one linearisation: for the
// sample at frame i, j0 = rho * i + beta0, u = s'(j0) and v = (s'(j0 + ahead) - s'(j0 + back)) / d
// with (back, ahead) = (0, d), or (-d / 2, d / 2) when central. Samples where any of these frames
// is outside a run are left out. Writes each kept sample's x1, u, v (two doubles each) and frame,
// in the samples' order, and returns how many were kept (at most track.n).
size_t linear_correspondences(const TrajectorySamples &samples, const TrackRows &track, double beta0, double rho,
                              double d, bool central, double *x1, double *u, double *v, double *frames);

}  // namespace camsync
