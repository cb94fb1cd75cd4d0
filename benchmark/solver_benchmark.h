// Numerical stability and runtime of every solver over random exact instances.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "benchmark/problem_generator.h"

namespace camsync::benchmark {

struct SolverBenchmarkRow {
    std::string solver;
    std::string scale;                  // "unit" or "pixel"
    int instances = 0;
    double median_log10_error = 0.0;    // of the best solution, see best_solution_error
    double p99_log10_error = 0.0;
    double failure_rate = 0.0;          // share of instances with error > 1e-6 (or no solution)
    double mean_solutions = 0.0;
    double microseconds_per_call = 0.0;
};

// The solvers measured, by name: every solver of the registry (solvers/registry.h).
std::vector<std::string> benchmarked_solvers();

// Runs one solver on `instances` random instances of one scale; the instances are generated
// beforehand so that the time is the solver's alone.
SolverBenchmarkRow benchmark_solver(const std::string &solver, ProblemScale scale, int instances,
                                    std::uint64_t seed);

// The random instances a solver is measured on (exported so that the Python benchmark times the
// bindings and OpenCV on the very same data).
std::vector<Problem> benchmark_problems(const std::string &solver, ProblemScale scale, int instances,
                                        std::uint64_t seed);

}  // namespace camsync::benchmark
