// Bindings of the minimal and classical solvers, one to one with the C++ names.
#include <nanobind/stl/string.h>

#include <functional>

#include "camsync/camsync.h"
#include "convert.h"

namespace camsync::bindings {

namespace {

// A solver's sample size as the registry states it (the least points it takes).
size_t sample_size(const char *name) { return static_cast<size_t>(find_solver(name).sample_size); }

nb::tuple solve_time_shift(const InputArray &x1, const InputArray &x2, const InputArray &v, size_t points,
                           const std::function<int(const Points2D &, const Points2D &, const Points2D &,
                                                   std::vector<Matrix3> *, std::vector<double> *)> &solver) {
    const Points2D p1 = to_points(x1, "x1", points, true), p2 = to_points(x2, "x2", points, true),
                   pv = to_points(v, "v", points, true);
    std::vector<Matrix3> models;
    std::vector<double> betas;
    {
        nb::gil_scoped_release release;
        solver(p1, p2, pv, &models, &betas);
    }
    return nb::make_tuple(to_models(models), to_betas(betas));
}

nb::object solve_classical(const InputArray &x1, const InputArray &x2, size_t points, bool exact,
                           int (*solver)(const Points2D &, const Points2D &, std::vector<Matrix3> *)) {
    const Points2D p1 = to_points(x1, "x1", points, exact), p2 = to_points(x2, "x2", points, exact);
    check_same_length(p1, p2, nullptr);
    std::vector<Matrix3> models;
    {
        nb::gil_scoped_release release;
        solver(p1, p2, &models);
    }
    return to_models(models);
}

nb::tuple solve_camera_shift(const InputArray &x, const InputArray &X, const InputArray &V) {
    const Points2D image = to_points(x, "x", 6, true);
    const Points3D points = to_points3d(X, "X", 6, true), velocities = to_points3d(V, "V", 6, true);
    std::vector<CameraMatrix> cameras;
    std::vector<double> shifts;
    {
        nb::gil_scoped_release release;
        p_beta_6pt(image, points, velocities, &cameras, &shifts);
    }
    return nb::make_tuple(to_cameras(cameras), to_betas(shifts));
}

nb::tuple solve_pose_shift(const InputArray &x, const InputArray &X, const InputArray &V, double max_shift) {
    const Points2D image = to_points(x, "x", 4, true);
    const Points3D points = to_points3d(X, "X", 4, true), velocities = to_points3d(V, "V", 4, true);
    if (!(max_shift > 0.0) || !std::isfinite(max_shift)) throw nb::value_error("max_shift must be a positive number");
    std::vector<Pose> poses;
    std::vector<double> shifts;
    {
        nb::gil_scoped_release release;
        pose_beta_3p5pt(image, points, velocities, max_shift, &poses, &shifts);
    }
    std::vector<Matrix3> rotations;
    Points3D translations;
    for (const Pose &pose : poses) {
        rotations.push_back(pose.R);
        translations.push_back(pose.t);
    }
    const size_t shape[2] = {translations.size(), 3};
    auto [t, t_data] = new_array<double>(shape);
    for (size_t k = 0; k < translations.size(); ++k)
        for (int c = 0; c < 3; ++c) t_data[3 * k + c] = translations[k](c);
    return nb::make_tuple(to_models(rotations), t, to_betas(shifts));
}

}  // namespace

void bind_solvers(nb::module_ &m) {
    m.def("p_beta_6pt", &solve_camera_shift, nb::arg("x"), nb::arg("X"), nb::arg("V"));
    m.def("pose_beta_3p5pt", &solve_pose_shift, nb::arg("x"), nb::arg("X"), nb::arg("V"), nb::arg("max_shift"));
    m.def(
        "f_beta_8pt",
        [](const InputArray &x1, const InputArray &x2, const InputArray &v, const std::string &root_finder) {
            const RootFinder finder = parse_choice<RootFinder>(
                root_finder, "root_finder", {{"sturm", RootFinder::kBracketing}, {"companion", RootFinder::kCompanion}});
            return solve_time_shift(x1, x2, v, sample_size("f_beta_8pt"), [finder](auto &a, auto &b, auto &c, auto *m, auto *t) {
                return f_beta_8pt(a, b, c, m, t, finder);
            });
        },
        nb::arg("x1"), nb::arg("x2"), nb::arg("v"), nb::arg("root_finder") = "sturm");
    m.def(
        "f_beta_9pt",
        [](const InputArray &x1, const InputArray &x2, const InputArray &v, bool enforce_rank2,
           const std::string &method) {
            const PencilEigenvalues eigenvalues = parse_choice<PencilEigenvalues>(
                method, "method",
                {{"polynomial", PencilEigenvalues::kCharacteristicPolynomial},
                 {"shift-invert", PencilEigenvalues::kShiftAndInvert}});
            return solve_time_shift(x1, x2, v, sample_size("f_beta_9pt"), [=](auto &a, auto &b, auto &c, auto *m, auto *t) {
                return f_beta_9pt(a, b, c, m, t, enforce_rank2, eigenvalues);
            });
        },
        nb::arg("x1"), nb::arg("x2"), nb::arg("v"), nb::arg("enforce_rank2") = false,
        nb::arg("method") = "polynomial");
    m.def(
        "h_beta_5pt",
        [](const InputArray &x1, const InputArray &x2, const InputArray &v, const std::string &method) {
            using Solver = int (*)(const Points2D &, const Points2D &, const Points2D &, std::vector<Matrix3> *,
                                   std::vector<double> *);
            const Solver solver =
                parse_choice<Solver>(method, "method", {{"elimination", h_beta_5pt}, {"gep", h_beta_5pt_gep}});
            return solve_time_shift(x1, x2, v, sample_size("h_beta_5pt"), solver);
        },
        nb::arg("x1"), nb::arg("x2"), nb::arg("v"), nb::arg("method") = "elimination");
    m.def(
        "f_7pt", [](const InputArray &x1, const InputArray &x2) { return solve_classical(x1, x2, sample_size("f_7pt"), true, f_7pt); },
        nb::arg("x1"), nb::arg("x2"));
    m.def(
        "f_8pt", [](const InputArray &x1, const InputArray &x2) { return solve_classical(x1, x2, sample_size("f_8pt"), false, f_8pt); },
        nb::arg("x1"), nb::arg("x2"));
    m.def(
        "h_4pt", [](const InputArray &x1, const InputArray &x2) { return solve_classical(x1, x2, sample_size("h_4pt"), false, h_4pt); },
        nb::arg("x1"), nb::arg("x2"));
}

}  // namespace camsync::bindings
