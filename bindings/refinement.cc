// Binding of the one refiner (refinement.h): its options and its report as classes.
#include <nanobind/stl/string.h>

#include <cmath>

#include "camsync/robust/refinement.h"
#include "convert.h"
#include "parse.h"

namespace camsync::bindings {

namespace {

// The refined model and shift, with the refiner's report.
struct RefinedModel {
    nb::object matrix;  // (3, 3)
    double beta = 0.0;
    RefinementReport report;
};

void check(const RefinementOptions &options) {
    if (options.max_iterations < 0) throw nb::value_error("max_iterations must be non-negative");
    if (!(options.loss_scale >= 0.0) || !std::isfinite(options.loss_scale))
        throw nb::value_error("loss_scale must be >= 0");
}

}  // namespace

void bind_refinement(nb::module_ &m) {
    nb::class_<RefinementOptions>(m, "RefinementOptions", "Options of the refiner (robust/refinement.h).")
        .def(nb::init<>())
        .def_rw("max_iterations", &RefinementOptions::max_iterations)
        .def_rw("loss_scale", &RefinementOptions::loss_scale, "c of the soft-L1 loss, pixels; 0: least squares")
        .def_rw("refine_beta", &RefinementOptions::refine_beta)
        .def_rw("refine_rho", &RefinementOptions::refine_rho, "a time-scale correction; needs time_offsets");
    nb::class_<RefinementReport>(m, "RefinementReport", "What the refiner did (robust/refinement.h).")
        .def_ro("iterations", &RefinementReport::iterations)
        .def_ro("initial_cost", &RefinementReport::initial_cost)
        .def_ro("cost", &RefinementReport::cost)
        .def_ro("rho_step", &RefinementReport::rho_step, "the time-scale correction (refine_rho)")
        .def_ro("converged", &RefinementReport::converged)
        .def_prop_ro("time_information_inverse",
                     [](const RefinementReport &r) {
                         const Eigen::Matrix2d &c = r.time_information_inverse;
                         return to_points_array({c.row(0).transpose(), c.row(1).transpose()});
                     }, "(J^T W J)^-1 of (beta, rho_step), (2, 2): times the residual variance, their covariance")
        .def_prop_ro("residuals", [](const RefinementReport &r) { return to_betas(r.residuals); },
                     "per row: 1 (F) or 4 (H: forward x, y, backward x, y)");
    nb::class_<RefinedModel>(m, "RefinedModel", "refine's answer: matrix (3, 3), beta and the report.")
        .def_ro("matrix", &RefinedModel::matrix)
        .def_ro("beta", &RefinedModel::beta)
        .def_ro("report", &RefinedModel::report);

    m.def(
        "refine",
        [](const InputArray &matrix, double beta, const InputArray &x1, const InputArray &u, const InputArray &v,
           const InputArray &time_offsets, const std::string &model, const RefinementOptions &options) {
            const Geometry geometry = parse_geometry(model);
            check(options);
            if (!std::isfinite(beta)) throw nb::value_error("beta must be finite");
            Correspondences data{to_points(x1, "x1", 0, false), to_points(u, "u", 0, false), to_points(v, "v", 0, false)};
            check_same_length(data.x1, data.u, &data.v);
            std::vector<double> t(time_offsets.data(), time_offsets.data() + time_offsets.size());
            if (!t.empty() && t.size() != data.x1.size()) throw nb::value_error("time_offsets must have one value per row");
            if (options.refine_rho && t.empty()) throw nb::value_error("refine_rho needs time_offsets");
            TimedModel timed{to_matrix3(matrix), beta};
            RefinedModel refined;
            {
                nb::gil_scoped_release release;
                refined.report = refine_timed_model(data, {}, t, geometry, options, &timed);
            }
            refined.matrix = to_models({timed.matrix}).attr("reshape")(3, 3);
            refined.beta = timed.beta;
            return refined;
        },
        nb::arg("matrix"), nb::arg("beta"), nb::arg("x1"), nb::arg("u"), nb::arg("v"), nb::arg("time_offsets"),
        nb::arg("model"), nb::arg("options"),
        "The refiner: F (rank 2, Sampson) or H (symmetric transfer) and beta, optionally a correction of rho, on\n"
        "y = u + (beta + rho_step * t) v; soft-L1 loss of scale options.loss_scale (0: least squares).");
}

}  // namespace camsync::bindings
