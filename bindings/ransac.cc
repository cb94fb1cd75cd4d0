// Binding of one RANSAC over the time-shift and classical estimators (GIL released).
#include <nanobind/stl/string.h>

#include <Eigen/LU>  // inverse()
#include <cmath>

#include "camsync/robust/errors.h"
#include "camsync/robust/estimators.h"
#include "convert.h"

namespace camsync::bindings {

namespace {

MinimalSolver parse_solver(const std::string &name) {
    return parse_choice<MinimalSolver>(name, "solver",
                                       {{"f_beta_8pt", MinimalSolver::kFBeta8pt},
                                        {"f_beta_9pt", MinimalSolver::kFBeta9pt},
                                        {"f_7pt", MinimalSolver::kF7pt},
                                        {"h_beta_5pt", MinimalSolver::kHBeta5pt},
                                        {"h_4pt", MinimalSolver::kH4pt}});
}

ErrorMetric parse_error(const std::string &name, MinimalSolver solver) {
    if (is_homography(solver)) {
        if (name != "transfer")
            throw nb::value_error(("a homography uses the symmetric transfer error, got '" + name + "'").c_str());
        return ErrorMetric::kSymmetricTransfer;
    }
    if (name == "sampson") return ErrorMetric::kSampson;
    if (name == "symmetric_epipolar") return ErrorMetric::kSymmetricEpipolar;
    throw nb::value_error(("error must be 'sampson' or 'symmetric_epipolar' for F, got '" + name + "'").c_str());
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

}  // namespace

void bind_ransac(nb::module_ &m) {
    m.def(
        "ransac",
        [](const InputArray &x1, const InputArray &u, const InputArray &v, const std::string &solver_name,
           const std::string &error_name, double threshold, int max_iterations, int min_iterations, double confidence,
           std::uint64_t seed, bool local_optimization, double rejection_sigmas) {
            const MinimalSolver solver = parse_solver(solver_name);
            const ErrorMetric metric = parse_error(error_name, solver);
            if (!(threshold > 0.0)) throw nb::value_error("threshold must be positive");
            if (max_iterations < 1 || min_iterations < 0) throw nb::value_error("iteration counts must be positive");
            if (!(confidence > 0.0 && confidence < 1.0)) throw nb::value_error("confidence must be in (0, 1)");
            if (!(rejection_sigmas > 0.0)) throw nb::value_error("rejection_sigmas must be positive");
            Correspondences data{to_points(x1, "x1", 0, false), to_points(u, "u", 0, false), to_points(v, "v", 0, false)};
            check_same_length(data.x1, data.u, &data.v);
            RansacOptions options;
            options.threshold = threshold;
            options.max_iterations = max_iterations;
            options.min_iterations = min_iterations;
            options.confidence = confidence;
            options.seed = seed;
            options.local_optimization = local_optimization;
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
            return result;
        },
        nb::arg("x1"), nb::arg("u"), nb::arg("v"), nb::arg("solver"), nb::arg("error"),
        nb::arg("threshold") = 2.0, nb::arg("max_iterations") = 5000, nb::arg("min_iterations") = 50,
        nb::arg("confidence") = 0.9999, nb::arg("seed") = 0, nb::arg("local_optimization") = true,
        nb::arg("rejection_sigmas") = 3.0);

    m.def(
        "errors",
        [](const InputArray &matrix, const InputArray &x1, const InputArray &x2, const std::string &error_name) {
            const Matrix3 M = to_matrix3(matrix);
            const bool homography = error_name == "transfer";
            const ErrorMetric metric = parse_error(error_name, homography ? MinimalSolver::kH4pt : MinimalSolver::kF7pt);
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
}

}  // namespace camsync::bindings
