// Binding of camera 2's linear trajectory interpolation (the hot path of building correspondences).
#include "camsync/util/trajectory.h"
#include "convert.h"

namespace camsync::bindings {

void bind_trajectory(nb::module_ &m) {
    m.def(
        "interpolate_linear",
        [](const InputArray &frames, const InputArray &points, const InputArray &j, double max_gap) {
            const size_t n = frames.ndim() == 1 ? frames.shape(0) : 0;
            if (frames.ndim() != 1 || points.ndim() != 2 || points.shape(0) != n || points.shape(1) != 2)
                throw nb::value_error("frames must have shape (n,) and points shape (n, 2)");
            if (j.ndim() != 1) throw nb::value_error("j must have shape (m,)");
            const size_t m_count = j.shape(0);
            double *xy = new double[2 * m_count + 1];
            bool *valid = new bool[m_count + 1];
            {
                nb::gil_scoped_release release;
                interpolate_linear(frames.data(), points.data(), n, max_gap, j.data(), m_count, xy, valid);
            }
            nb::capsule xy_owner(xy, [](void *p) noexcept { delete[] static_cast<double *>(p); });
            nb::capsule valid_owner(valid, [](void *p) noexcept { delete[] static_cast<bool *>(p); });
            const size_t xy_shape[2] = {m_count, 2}, valid_shape[1] = {m_count};
            return nb::make_tuple(nb::ndarray<nb::numpy, double>(xy, 2, xy_shape, xy_owner),
                                  nb::ndarray<nb::numpy, bool>(valid, 1, valid_shape, valid_owner));
        },
        nb::arg("frames"), nb::arg("points"), nb::arg("j"), nb::arg("max_gap"),
        "Camera 2's points at real frames j, linearly interpolated inside runs of samples whose gaps are "
        "at most max_gap: ((m, 2) points, 0 where invalid; (m,) valid mask).");
}

}  // namespace camsync::bindings
