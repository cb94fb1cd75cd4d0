// Bindings of the error functions and of the solver registry, the one table of every solver.
#include <nanobind/stl/string.h>

#include <Eigen/LU>  // inverse()
#include <cmath>

#include "camsync/robust/errors.h"
#include "convert.h"
#include "parse.h"

namespace camsync::bindings {

void bind_errors(nb::module_ &m) {
    m.def(
        "errors",
        [](const InputArray &matrix, const InputArray &x1, const InputArray &x2, const std::string &error_name) {
            const Matrix3 M = to_matrix3(matrix);
            const bool homography = error_name == "transfer";
            const ErrorMetric metric =
                parse_error(error_name, homography ? Geometry::kHomography : Geometry::kFundamental);
            const Points2D a = to_points(x1, "x1", 0, false), b = to_points(x2, "x2", 0, false);
            check_same_length(a, b, nullptr);
            const Matrix3 M_inverse = homography ? Matrix3(M.inverse()) : M;
            std::vector<double> errors(a.size());
            for (size_t k = 0; k < a.size(); ++k) {
                const double squared = metric == ErrorMetric::kSampson ? squared_sampson_error(M, a[k], b[k])
                                       : metric == ErrorMetric::kSymmetricEpipolar
                                           ? squared_symmetric_epipolar_error(M, a[k], b[k])
                                           : squared_transfer_error(M, M_inverse, a[k], b[k]);
                errors[k] = std::sqrt(squared);
            }
            return to_betas(errors);
        },
        nb::arg("matrix"), nb::arg("x1"), nb::arg("x2"), nb::arg("error"),
        "Per-point errors in pixels of (x1, x2) under F or H: 'sampson', 'symmetric_epipolar' or 'transfer'.");

    nb::class_<SolverInfo>(m, "SolverInfo", "One solver of the registry (solvers/registry.h).")
        .def_prop_ro("name", [](const SolverInfo &s) { return std::string(s.name); })
        .def_prop_ro("model", [](const SolverInfo &s) { return s.geometry == Geometry::kHomography ? "H" : "F"; })
        .def_ro("sample_size", &SolverInfo::sample_size)
        .def_ro("time_shift", &SolverInfo::time_shift)
        .def_ro("reference", &SolverInfo::reference);
    m.def("solver_registry", [] {
        nb::list out;
        for (const SolverInfo &solver : solver_registry()) out.append(nb::cast(solver, nb::rv_policy::reference));
        return out;
    }, "Every solver of the core (SolverInfo: name, model 'F' or 'H', sample_size, time_shift, reference).");
}

}  // namespace camsync::bindings
