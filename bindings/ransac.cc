// Binding of the generic RANSAC over the time-shift and classical estimators, and of the camera
// against a trajectory: its options and its reports as classes (GIL released while it runs).
#include <nanobind/stl/string.h>

#include <cstdint>

#include "camsync/robust/camera_estimator.h"
#include "camsync/robust/estimators.h"
#include "convert.h"
#include "parse.h"

namespace camsync::bindings {

namespace {

// A RANSAC's model (F or H and the time shift) with its inliers and statistics.
struct TimedModelFit {
    nb::object matrix;  // (3, 3), or None when nothing was found
    double beta = 0.0;  // the shift the solver found from the linearisation point
    nb::object inliers;
    RansacStats stats;
};

// A RANSAC's camera matrix against a trajectory, its time shift, inliers and statistics.
struct CameraFit {
    nb::object camera;  // (3, 4), or None
    double shift = 0.0;
    nb::object inliers;
    RansacStats stats;
};

// The options, checked: ValueError naming the option.
void check(const RansacOptions &options) {
    if (!(options.threshold > 0.0)) throw nb::value_error("threshold must be positive");
    if (options.max_iterations < 1 || options.min_iterations < 0)
        throw nb::value_error("iteration counts must be positive");
    if (!(options.confidence > 0.0 && options.confidence < 1.0)) throw nb::value_error("confidence must be in (0, 1)");
    if (!(options.rejection_sigmas > 0.0)) throw nb::value_error("rejection_sigmas must be positive");
}

void bind_types(nb::module_ &m) {
    nb::class_<RansacOptions>(m, "RansacOptions", "Options of one RANSAC (robust/types.h).")
        .def(nb::init<>())
        .def_rw("max_iterations", &RansacOptions::max_iterations)
        .def_rw("min_iterations", &RansacOptions::min_iterations)
        .def_rw("confidence", &RansacOptions::confidence)
        .def_rw("threshold", &RansacOptions::threshold, "inlier threshold on the error, in pixels")
        .def_rw("seed", &RansacOptions::seed)
        .def_rw("local_optimization", &RansacOptions::local_optimization)
        .def_rw("optimize_each_best", &RansacOptions::optimize_each_best)
        .def_rw("refinement_iterations", &RansacOptions::refinement_iterations)
        .def_rw("max_refinement_points", &RansacOptions::max_refinement_points)
        .def_rw("pretest_points", &RansacOptions::pretest_points)
        .def_rw("rejection_sigmas", &RansacOptions::rejection_sigmas);
    nb::class_<RansacStats>(m, "RansacStats", "What one RANSAC did (robust/types.h).")
        .def_ro("iterations", &RansacStats::iterations)
        .def_ro("inliers", &RansacStats::inliers)
        .def_ro("inlier_ratio", &RansacStats::inlier_ratio)
        .def_ro("score", &RansacStats::score, "MSAC cost: sum of min(error^2, threshold^2), lower is better")
        .def_ro("models_scored", &RansacStats::models_scored)
        .def_ro("local_optimizations", &RansacStats::local_optimizations);
    nb::class_<TimedModelFit>(m, "TimedModelFit", "ransac's answer: matrix (3, 3) or None, beta, inliers, stats.")
        .def_ro("matrix", &TimedModelFit::matrix)
        .def_ro("beta", &TimedModelFit::beta)
        .def_ro("inliers", &TimedModelFit::inliers)
        .def_ro("stats", &TimedModelFit::stats);
    nb::class_<CameraFit>(m, "CameraFit", "ransac_camera's answer: camera (3, 4) or None, shift, inliers, stats.")
        .def_ro("camera", &CameraFit::camera)
        .def_ro("shift", &CameraFit::shift)
        .def_ro("inliers", &CameraFit::inliers)
        .def_ro("stats", &CameraFit::stats);
}

}  // namespace

void bind_ransac(nb::module_ &m) {
    bind_types(m);
    m.def(
        "ransac",
        [](const InputArray &x1, const InputArray &u, const InputArray &v, const std::string &solver_name,
           const std::string &error_name, const RansacOptions &options) {
            const SolverInfo &solver = parse_solver(solver_name);
            const ErrorMetric metric = parse_error(error_name, solver.geometry);
            check(options);
            Correspondences data{to_points(x1, "x1", 0, false), to_points(u, "u", 0, false), to_points(v, "v", 0, false)};
            check_same_length(data.x1, data.u, &data.v);
            TimedModel model;
            std::vector<char> mask;
            TimedModelFit fit;
            {
                nb::gil_scoped_release release;
                fit.stats = estimate_timed_model(data, solver, metric, options, &model, &mask);
            }
            const bool found = fit.stats.inliers > 0;
            fit.matrix = found ? to_models({model.matrix}).attr("reshape")(3, 3) : nb::none();
            fit.beta = found ? model.beta : 0.0;
            fit.inliers = to_mask(mask);
            return fit;
        },
        nb::arg("x1"), nb::arg("u"), nb::arg("v"), nb::arg("solver"), nb::arg("error"), nb::arg("options"),
        "One RANSAC of a solver on correspondences (x1, u, v), each (n, 2): a TimedModelFit.");

    m.def(
        "ransac_camera",
        [](const InputArray &x, const InputArray &X, const InputArray &V, const RansacOptions &options) {
            check(options);
            TrajectoryCorrespondences data{to_points(x, "x", 0, false), to_points3d(X, "X", 0, false),
                                           to_points3d(V, "V", 0, false)};
            if (data.X.size() != data.x.size() || data.V.size() != data.x.size())
                throw nb::value_error("x, X and V must have the same number of rows");
            TimedCamera model;
            std::vector<char> mask;
            CameraFit fit;
            {
                nb::gil_scoped_release release;
                fit.stats = estimate_timed_camera(data, options, &model, &mask);
            }
            const bool found = fit.stats.inliers > 0;
            fit.camera = found ? to_cameras({model.P}).attr("reshape")(3, 4) : nb::none();
            fit.shift = found ? model.shift : 0.0;
            fit.inliers = to_mask(mask);
            return fit;
        },
        nb::arg("x"), nb::arg("X"), nb::arg("V"), nb::arg("options"),
        "One RANSAC of p_beta_6pt: image points x (n, 2) against the trajectory's points X and velocities V "
        "(n, 3) at their linearisation times: a CameraFit.");
}

}  // namespace camsync::bindings
