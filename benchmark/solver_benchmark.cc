#include "benchmark/solver_benchmark.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "camsync/solvers/registry.h"

namespace camsync::benchmark {
namespace {

double quantile(std::vector<double> values, double q) {
    const size_t k = static_cast<size_t>(q * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
    return values[k];
}

}  // namespace

std::vector<std::string> benchmarked_solvers() {
    std::vector<std::string> names;
    for (const SolverInfo &solver : solver_registry()) names.push_back(solver.name);
    return names;
}

std::vector<Problem> benchmark_problems(const std::string &solver, ProblemScale scale, int instances,
                                        std::uint64_t seed) {
    const SolverInfo &entry = find_solver(solver);
    std::mt19937_64 rng(seed);
    const double beta_range = entry.time_shift ? 5.0 : 0.0;
    std::vector<Problem> problems;
    problems.reserve(static_cast<size_t>(instances));
    for (int k = 0; k < instances; ++k)
        problems.push_back(entry.geometry == Geometry::kHomography
                               ? random_homography_problem(entry.sample_size, scale, beta_range, rng)
                               : random_fundamental_problem(entry.sample_size, scale, beta_range, rng));
    return problems;
}

SolverBenchmarkRow benchmark_solver(const std::string &solver, ProblemScale scale, int instances,
                                    std::uint64_t seed) {
    if (instances < 1) throw std::invalid_argument("instances must be positive");
    const SolverInfo &entry = find_solver(solver);
    const std::vector<Problem> problems = benchmark_problems(solver, scale, instances, seed);
    std::vector<std::vector<Matrix3>> models(problems.size());
    std::vector<std::vector<double>> betas(problems.size());
    for (size_t k = 0; k < problems.size(); ++k) {
        models[k].reserve(16);
        betas[k].reserve(16);
    }
    const auto start = std::chrono::steady_clock::now();
    for (size_t k = 0; k < problems.size(); ++k)
        entry.solve(problems[k].x1, problems[k].x2, problems[k].v, &models[k], &betas[k]);
    const auto stop = std::chrono::steady_clock::now();

    SolverBenchmarkRow row;
    row.solver = solver;
    row.scale = scale == ProblemScale::kUnit ? "unit" : "pixel";
    row.instances = instances;
    row.microseconds_per_call = std::chrono::duration<double, std::micro>(stop - start).count() / instances;
    std::vector<double> log_errors;
    int failures = 0;
    double solutions = 0.0;
    for (size_t k = 0; k < problems.size(); ++k) {
        const double error = best_solution_error(problems[k], models[k], betas[k]);
        failures += !(error <= 1e-6);
        solutions += static_cast<double>(models[k].size());
        log_errors.push_back(std::isfinite(error) ? std::log10(std::max(error, 1e-17)) : 3.0);
    }
    row.median_log10_error = quantile(log_errors, 0.5);
    row.p99_log10_error = quantile(log_errors, 0.99);
    row.failure_rate = static_cast<double>(failures) / instances;
    row.mean_solutions = solutions / instances;
    return row;
}

}  // namespace camsync::benchmark
