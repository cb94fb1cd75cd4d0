// camsync._benchmark: the benchmark's problem generator and solver benchmark, apart from the core.
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "benchmark/solver_benchmark.h"
#include "convert.h"

namespace camsync::bindings {

namespace {

benchmark::ProblemScale parse_scale(const std::string &scale) {
    return parse_choice<benchmark::ProblemScale>(
        scale, "scale", {{"unit", benchmark::ProblemScale::kUnit}, {"pixel", benchmark::ProblemScale::kPixel}});
}

}  // namespace

void bind_benchmark(nb::module_ &b) {
    b.def("solvers", &benchmark::benchmarked_solvers);
    b.def(
        "run",
        [](const std::string &solver, const std::string &scale, int instances, std::uint64_t seed) {
            const benchmark::SolverBenchmarkRow row = [&] {
                nb::gil_scoped_release release;
                return benchmark::benchmark_solver(solver, parse_scale(scale), instances, seed);
            }();
            nb::dict result;
            result["solver"] = row.solver;
            result["scale"] = row.scale;
            result["instances"] = row.instances;
            result["median_log10_error"] = row.median_log10_error;
            result["p99_log10_error"] = row.p99_log10_error;
            result["failure_rate"] = row.failure_rate;
            result["mean_solutions"] = row.mean_solutions;
            result["microseconds_per_call"] = row.microseconds_per_call;
            return result;
        },
        nb::arg("solver"), nb::arg("scale"), nb::arg("instances"), nb::arg("seed") = 1);
    b.def(
        "problems",
        [](const std::string &solver, const std::string &scale, int instances, std::uint64_t seed) {
            nb::list out;
            for (const benchmark::Problem &p : benchmark::benchmark_problems(solver, parse_scale(scale), instances, seed)) {
                nb::dict d;
                d["x1"] = to_points_array(p.x1);
                d["x2"] = to_points_array(p.x2);
                d["v"] = to_points_array(p.v);
                d["model"] = to_models({p.model}).attr("reshape")(3, 3);
                d["beta"] = p.beta;
                out.append(d);
            }
            return out;
        },
        nb::arg("solver"), nb::arg("scale"), nb::arg("instances"), nb::arg("seed") = 1);
}

}  // namespace camsync::bindings

NB_MODULE(_benchmark, m) {
    m.doc() = "camsync's solver benchmark: random exact instances and stability/runtime rows";
    camsync::bindings::bind_benchmark(m);
}
