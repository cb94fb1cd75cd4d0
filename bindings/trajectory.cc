// Bindings of camera 2's linear trajectory: interpolation and correspondences (the hot path of
// every walk and search step).
#include "camsync/util/trajectory.h"
#include "convert.h"

namespace camsync::bindings {
namespace {

// Any float64 array of two dimensions, strided or not (camera 1's tracks are often row slices).
using StridedArray = nb::ndarray<const double, nb::ndim<2>, nb::device::cpu>;

TrajectorySamples trajectory_samples(const InputArray &frames, const InputArray &points, double max_gap) {
    const size_t n = frames.ndim() == 1 ? frames.shape(0) : 0;
    if (frames.ndim() != 1 || points.ndim() != 2 || points.shape(0) != n || points.shape(1) != 2)
        throw nb::value_error("frames must have shape (n,) and points shape (n, 2)");
    return {frames.data(), points.data(), n, max_gap};
}

}  // namespace

void bind_trajectory(nb::module_ &m) {
    m.def(
        "interpolate_linear",
        [](const InputArray &frames, const InputArray &points, const InputArray &j, double max_gap) {
            const TrajectorySamples samples = trajectory_samples(frames, points, max_gap);
            if (j.ndim() != 1) throw nb::value_error("j must have shape (m,)");
            const size_t m_count = j.shape(0);
            const size_t xy_shape[2] = {m_count, 2};
            const size_t valid_shape[1] = {m_count};
            auto [xy, xy_data] = new_array<double>(xy_shape);
            auto [valid, valid_data] = new_array<bool>(valid_shape);
            {
                nb::gil_scoped_release release;
                interpolate_linear(samples, j.data(), m_count, xy_data, valid_data);
            }
            return nb::make_tuple(xy, valid);
        },
        nb::arg("frames"), nb::arg("points"), nb::arg("j"), nb::arg("max_gap"),
        "Camera 2's points at real frames j, linearly interpolated inside runs of samples whose gaps are "
        "at most max_gap: ((m, 2) points, 0 where invalid; (m,) valid mask).");
    m.def(
        "linear_correspondences",
        [](const InputArray &frames, const InputArray &points, double max_gap, const StridedArray &track,
           double beta0, double rho, double d, bool central) {
            const TrajectorySamples samples = trajectory_samples(frames, points, max_gap);
            if (track.shape(1) != 3) throw nb::value_error("track must have shape (n, 3) of rows [frame, x, y]");
            if (d == 0.0) throw nb::value_error("interpolation distance d must be non-zero");
            const size_t n = track.shape(0);
            const TrackRows rows{track.data(), n, track.stride(0), track.stride(1)};
            const size_t point_shape[2] = {n, 2}, frame_shape[1] = {n};
            auto [x1, x1_data] = new_array<double>(point_shape);
            auto [u, u_data] = new_array<double>(point_shape);
            auto [v, v_data] = new_array<double>(point_shape);
            auto [kept_frames, frames_data] = new_array<double>(frame_shape);
            size_t kept = 0;
            {
                nb::gil_scoped_release release;
                kept = linear_correspondences(samples, rows, beta0, rho, d, central, x1_data, u_data, v_data,
                                              frames_data);
            }
            // Views of the kept rows: the arrays' first rows.
            const nb::slice first(kept);
            const auto head = [&](const nb::ndarray<nb::numpy, double> &array) {
                return nb::object(nb::cast(array)[first]);
            };
            return nb::make_tuple(head(x1), head(u), head(v), head(kept_frames));
        },
        nb::arg("frames"), nb::arg("points"), nb::arg("max_gap"), nb::arg("track"), nb::arg("beta0"),
        nb::arg("rho"), nb::arg("d"), nb::arg("central"),
        "Correspondences of camera 1's track (rows [frame, x, y]) with camera 2's linear trajectory at "
        "j0 = rho * frame + beta0: (x1, u, v) of shape (m, 2) and the kept frames (m,), where "
        "v = (s'(j0 + d) - s'(j0)) / d, or (s'(j0 + d/2) - s'(j0 - d/2)) / d when central.");
}

}  // namespace camsync::bindings
