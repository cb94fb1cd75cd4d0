// camsync._core: the C++ core seen from Python.
#include <nanobind/nanobind.h>

namespace nb = nanobind;

namespace camsync::bindings {
void bind_solvers(nb::module_ &m);
void bind_ransac(nb::module_ &m);
void bind_errors(nb::module_ &m);
void bind_refinement(nb::module_ &m);
void bind_trajectory(nb::module_ &m);
void bind_prior(nb::module_ &m);
void bind_background(nb::module_ &m);
void bind_image(nb::module_ &m);
}  // namespace camsync::bindings

NB_MODULE(_core, m) {
    m.doc() = "camsync C++ core (solvers, RANSAC, refinement, interpolation, the shift prior's eigenvalues, the still background and its blobs); use the camsync package for the documented API";
    camsync::bindings::bind_solvers(m);
    camsync::bindings::bind_ransac(m);
    camsync::bindings::bind_errors(m);
    camsync::bindings::bind_refinement(m);
    camsync::bindings::bind_trajectory(m);
    camsync::bindings::bind_prior(m);
    camsync::bindings::bind_background(m);
    camsync::bindings::bind_image(m);
}
