#include "benchmark/solver_benchmark.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

#include "camsync/camsync.h"

namespace camsync::benchmark {
namespace {

using SolverCall = std::function<void(const Problem &, std::vector<Matrix3> *, std::vector<double> *)>;

struct SolverEntry {
    int points;
    bool homography;
    bool time_shift;  // false: instances have beta = 0
    SolverCall call;
};

const std::map<std::string, SolverEntry> &solver_table() {
    static const std::map<std::string, SolverEntry> table = {
        {"f_beta_8pt", {8, false, true, [](const Problem &p, auto *m, auto *b) { f_beta_8pt(p.x1, p.x2, p.v, m, b); }}},
        {"f_beta_8pt[companion]",
         {8, false, true,
          [](const Problem &p, auto *m, auto *b) { f_beta_8pt(p.x1, p.x2, p.v, m, b, RootFinder::kCompanion); }}},
        {"f_beta_9pt", {9, false, true, [](const Problem &p, auto *m, auto *b) { f_beta_9pt(p.x1, p.x2, p.v, m, b); }}},
        {"f_beta_9pt[shift-invert]",
         {9, false, true,
          [](const Problem &p, auto *m, auto *b) {
              f_beta_9pt(p.x1, p.x2, p.v, m, b, false, PencilEigenvalues::kShiftAndInvert);
          }}},
        {"h_beta_5pt", {5, true, true, [](const Problem &p, auto *m, auto *b) { h_beta_5pt(p.x1, p.x2, p.v, m, b); }}},
        {"h_beta_5pt_gep",
         {5, true, true, [](const Problem &p, auto *m, auto *b) { h_beta_5pt_gep(p.x1, p.x2, p.v, m, b); }}},
        {"f_7pt", {7, false, false, [](const Problem &p, auto *m, auto *) { f_7pt(p.x1, p.x2, m); }}},
        {"f_8pt", {8, false, false, [](const Problem &p, auto *m, auto *) { f_8pt(p.x1, p.x2, m); }}},
        {"h_4pt", {4, true, false, [](const Problem &p, auto *m, auto *) { h_4pt(p.x1, p.x2, m); }}},
    };
    return table;
}

const SolverEntry &find_solver(const std::string &solver) {
    const auto it = solver_table().find(solver);
    if (it == solver_table().end()) throw std::invalid_argument("unknown solver '" + solver + "'");
    return it->second;
}

double quantile(std::vector<double> values, double q) {
    const size_t k = static_cast<size_t>(q * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
    return values[k];
}

}  // namespace

std::vector<std::string> benchmarked_solvers() {
    return {"f_beta_8pt", "f_beta_8pt[companion]", "f_beta_9pt", "f_beta_9pt[shift-invert]", "h_beta_5pt",
            "h_beta_5pt_gep", "f_7pt", "f_8pt", "h_4pt"};
}

std::vector<Problem> benchmark_problems(const std::string &solver, ProblemScale scale, int instances,
                                        std::uint64_t seed) {
    const SolverEntry &entry = find_solver(solver);
    std::mt19937_64 rng(seed);
    const double beta_range = entry.time_shift ? 5.0 : 0.0;
    std::vector<Problem> problems;
    problems.reserve(static_cast<size_t>(instances));
    for (int k = 0; k < instances; ++k)
        problems.push_back(entry.homography ? random_homography_problem(entry.points, scale, beta_range, rng)
                                            : random_fundamental_problem(entry.points, scale, beta_range, rng));
    return problems;
}

SolverBenchmarkRow benchmark_solver(const std::string &solver, ProblemScale scale, int instances,
                                    std::uint64_t seed) {
    if (instances < 1) throw std::invalid_argument("instances must be positive");
    const SolverEntry &entry = find_solver(solver);
    const std::vector<Problem> problems = benchmark_problems(solver, scale, instances, seed);
    std::vector<std::vector<Matrix3>> models(problems.size());
    std::vector<std::vector<double>> betas(problems.size());
    for (size_t k = 0; k < problems.size(); ++k) {
        models[k].reserve(16);
        betas[k].reserve(16);
    }
    const auto start = std::chrono::steady_clock::now();
    for (size_t k = 0; k < problems.size(); ++k) entry.call(problems[k], &models[k], &betas[k]);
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
