// Binding of one RANSAC over the time-shift and classical estimators (GIL released).
#include <nanobind/stl/string.h>

#include <Eigen/LU>  // inverse()
#include <cmath>
#include <stdexcept>

#include "camsync/robust/camera_estimator.h"
#include "camsync/robust/errors.h"
#include "camsync/robust/estimators.h"
#include "camsync/robust/refinement.h"
#include "convert.h"

namespace camsync::bindings {

namespace {

const SolverInfo &parse_solver(const std::string &name) {
    try {
        return find_solver(name);
    } catch (const std::invalid_argument &error) {
        throw nb::value_error(error.what());
    }
}

ErrorMetric parse_error(const std::string &name, Geometry geometry) {
    if (geometry == Geometry::kHomography) {
        if (name != "transfer")
            throw nb::value_error(("a homography uses the symmetric transfer error, got '" + name + "'").c_str());
        return ErrorMetric::kSymmetricTransfer;
    }
    if (name == "sampson") return ErrorMetric::kSampson;
    if (name == "symmetric_epipolar") return ErrorMetric::kSymmetricEpipolar;
    throw nb::value_error(("error must be 'sampson' or 'symmetric_epipolar' for F, got '" + name + "'").c_str());
}

Geometry parse_geometry(const std::string &model) {
    return parse_choice<Geometry>(model, "model", {{"F", Geometry::kFundamental}, {"H", Geometry::kHomography}});
}

// A 3x3 C-contiguous float64 array as a matrix.
Matrix3 to_matrix3(const InputArray &array) {
    if (array.ndim() != 2 || array.shape(0) != 3 || array.shape(1) != 3) throw nb::value_error("matrix must have shape (3, 3)");
    Matrix3 M;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) M(r, c) = array.data()[3 * r + c];
    if (!M.allFinite()) throw nb::value_error("matrix must be finite");
    return M;
}

// The options every RANSAC binding takes, checked.
RansacOptions checked_options(double threshold, int max_iterations, int min_iterations, double confidence,
                              std::uint64_t seed) {
    if (!(threshold > 0.0)) throw nb::value_error("threshold must be positive");
    if (max_iterations < 1 || min_iterations < 0) throw nb::value_error("iteration counts must be positive");
    if (!(confidence > 0.0 && confidence < 1.0)) throw nb::value_error("confidence must be in (0, 1)");
    RansacOptions options;
    options.threshold = threshold;
    options.max_iterations = max_iterations;
    options.min_iterations = min_iterations;
    options.confidence = confidence;
    options.seed = seed;
    return options;
}

}  // namespace

void bind_ransac(nb::module_ &m) {
    m.def(
        "ransac",
        [](const InputArray &x1, const InputArray &u, const InputArray &v, const std::string &solver_name,
           const std::string &error_name, double threshold, int max_iterations, int min_iterations, double confidence,
           std::uint64_t seed, bool local_optimization, bool optimize_each_best, double rejection_sigmas) {
            const SolverInfo &solver = parse_solver(solver_name);
            const ErrorMetric metric = parse_error(error_name, solver.geometry);
            RansacOptions options = checked_options(threshold, max_iterations, min_iterations, confidence, seed);
            if (!(rejection_sigmas > 0.0)) throw nb::value_error("rejection_sigmas must be positive");
            Correspondences data{to_points(x1, "x1", 0, false), to_points(u, "u", 0, false), to_points(v, "v", 0, false)};
            check_same_length(data.x1, data.u, &data.v);
            options.local_optimization = local_optimization;
            options.optimize_each_best = optimize_each_best;
            options.rejection_sigmas = rejection_sigmas;
            TimedModel model;
            std::vector<char> mask;
            RansacStats stats;
            {
                nb::gil_scoped_release release;
                stats = estimate_timed_model(data, solver, metric, options, &model, &mask);
            }
            nb::dict result;
            const bool found = stats.inliers > 0;
            result["matrix"] = found ? to_models({model.matrix}).attr("reshape")(3, 3) : nb::none();
            result["beta"] = found ? model.beta : 0.0;
            result["inliers"] = to_mask(mask);
            result["n_inliers"] = stats.inliers;
            result["inlier_ratio"] = stats.inlier_ratio;
            result["score"] = stats.score;
            result["iterations"] = stats.iterations;
            result["local_optimizations"] = stats.local_optimizations;
            return result;
        },
        nb::arg("x1"), nb::arg("u"), nb::arg("v"), nb::arg("solver"), nb::arg("error"),
        nb::arg("threshold") = 2.0, nb::arg("max_iterations") = 5000, nb::arg("min_iterations") = 50,
        nb::arg("confidence") = 0.9999, nb::arg("seed") = 0, nb::arg("local_optimization") = true,
        nb::arg("optimize_each_best") = false, nb::arg("rejection_sigmas") = 3.0);

    m.def(
        "ransac_camera",
        [](const InputArray &x, const InputArray &X, const InputArray &V, double threshold, int max_iterations,
           int min_iterations, double confidence, std::uint64_t seed) {
            const RansacOptions options = checked_options(threshold, max_iterations, min_iterations, confidence, seed);
            TrajectoryCorrespondences data{to_points(x, "x", 0, false), to_points3d(X, "X", 0, false),
                                           to_points3d(V, "V", 0, false)};
            if (data.X.size() != data.x.size() || data.V.size() != data.x.size())
                throw nb::value_error("x, X and V must have the same number of rows");
            TimedCamera model;
            std::vector<char> mask;
            RansacStats stats;
            {
                nb::gil_scoped_release release;
                stats = estimate_timed_camera(data, options, &model, &mask);
            }
            nb::dict result;
            const bool found = stats.inliers > 0;
            result["camera"] = found ? to_cameras({model.P}).attr("reshape")(3, 4) : nb::none();
            result["shift"] = found ? model.shift : 0.0;
            result["inliers"] = to_mask(mask);
            result["n_inliers"] = stats.inliers;
            result["iterations"] = stats.iterations;
            return result;
        },
        nb::arg("x"), nb::arg("X"), nb::arg("V"), nb::arg("threshold") = 4.0, nb::arg("max_iterations") = 5000,
        nb::arg("min_iterations") = 50, nb::arg("confidence") = 0.9999, nb::arg("seed") = 0,
        "One RANSAC of p_beta_6pt: image points x (n, 2) against the trajectory's points X and velocities V "
        "(n, 3) at their linearisation times; {camera (3, 4) or None, shift, inliers, n_inliers, iterations}.");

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

    m.def("solver_registry", [] {
        nb::list out;
        for (const SolverInfo &solver : solver_registry()) {
            nb::dict d;
            d["name"] = solver.name;
            d["model"] = solver.geometry == Geometry::kHomography ? "H" : "F";
            d["sample_size"] = solver.sample_size;
            d["time_shift"] = solver.time_shift;
            d["reference"] = solver.reference;
            out.append(d);
        }
        return out;
    }, "Every solver of the core: name, model ('F' or 'H'), sample_size, time_shift, reference.");

    m.def(
        "refine",
        [](const InputArray &matrix, double beta, const InputArray &x1, const InputArray &u, const InputArray &v,
           const InputArray &time_offsets, const std::string &model, int max_iterations, double loss_scale,
           bool refine_beta, bool refine_rate) {
            const Geometry geometry = parse_geometry(model);
            if (max_iterations < 0) throw nb::value_error("max_iterations must be non-negative");
            if (!(loss_scale >= 0.0) || !std::isfinite(loss_scale)) throw nb::value_error("loss_scale must be >= 0");
            if (!std::isfinite(beta)) throw nb::value_error("beta must be finite");
            Correspondences data{to_points(x1, "x1", 0, false), to_points(u, "u", 0, false), to_points(v, "v", 0, false)};
            check_same_length(data.x1, data.u, &data.v);
            std::vector<double> t(time_offsets.data(), time_offsets.data() + time_offsets.size());
            if (!t.empty() && t.size() != data.x1.size()) throw nb::value_error("time_offsets must have one value per row");
            if (refine_rate && t.empty()) throw nb::value_error("refine_rate needs time_offsets");
            RefinementOptions options;
            options.max_iterations = max_iterations;
            options.loss_scale = loss_scale;
            options.refine_beta = refine_beta;
            options.refine_rate = refine_rate;
            TimedModel timed{to_matrix3(matrix), beta};
            RefinementReport report;
            {
                nb::gil_scoped_release release;
                report = refine_timed_model(data, {}, t, geometry, options, &timed);
            }
            nb::dict result;
            result["matrix"] = to_models({timed.matrix}).attr("reshape")(3, 3);
            result["beta"] = timed.beta;
            result["rate"] = report.rate;
            result["cost"] = report.cost;
            result["initial_cost"] = report.initial_cost;
            result["iterations"] = report.iterations;
            result["converged"] = report.converged;
            result["residuals"] = to_betas(report.residuals);
            const Eigen::Matrix2d &c = report.time_information_inverse;
            result["time_information_inverse"] = to_points_array({c.row(0).transpose(), c.row(1).transpose()});
            return result;
        },
        nb::arg("matrix"), nb::arg("beta"), nb::arg("x1"), nb::arg("u"), nb::arg("v"), nb::arg("time_offsets"),
        nb::arg("model"), nb::arg("max_iterations") = 10, nb::arg("loss_scale") = 0.0, nb::arg("refine_beta") = true,
        nb::arg("refine_rate") = false,
        "The refiner (refinement.h): F (rank 2, Sampson) or H (symmetric transfer) and beta, optionally a rate\n"
        "correction, on y = u + (beta + rate * t) v; soft-L1 loss of scale loss_scale (0: least squares).");
}

}  // namespace camsync::bindings
