// The solver benchmark as a plain C++ program: stability and runtime per solver and scale.
//   camsync_benchmark_solvers [instances=100000] [seed=1]
#include <cstdio>
#include <cstdlib>

#include "benchmark/solver_benchmark.h"

int main(int argc, char **argv) {
    using namespace camsync::benchmark;
    const int instances = argc > 1 ? std::atoi(argv[1]) : 100000;
    const unsigned long seed = argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 1;
    std::printf("%-22s %-6s %10s %10s %9s %9s %9s\n", "solver", "scale", "med log10", "p99 log10", "fail %",
                "mean sols", "us/call");
    for (const auto &solver : benchmarked_solvers())
        for (const ProblemScale scale : {ProblemScale::kUnit, ProblemScale::kPixel}) {
            const SolverBenchmarkRow r = benchmark_solver(solver, scale, instances, seed);
            std::printf("%-22s %-6s %10.2f %10.2f %9.3f %9.2f %9.2f\n", r.solver.c_str(), r.scale.c_str(),
                        r.median_log10_error, r.p99_log10_error, 100.0 * r.failure_rate, r.mean_solutions,
                        r.microseconds_per_call);
        }
    return 0;
}
