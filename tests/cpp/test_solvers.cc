// Every solver of the registry recovers the true model (and shift) from exact data.
#include <cmath>

#include "benchmark/problem_generator.h"
#include "camsync/solvers/registry.h"
#include "check.h"

using namespace camsync;

namespace {

// The default solvers miss at most 1 % of exact instances, the reference variants (slower, kept to
// check the defaults against) at most 5 %.
double allowed_failures(const SolverInfo &solver) { return solver.reference ? 0.05 : 0.01; }

// The share of exact instances on which the solver's best solution misses the truth by > 1e-6.
double failure_rate(const SolverInfo &solver, benchmark::ProblemScale scale, int instances) {
    std::mt19937_64 rng(7);
    int failures = 0;
    for (int k = 0; k < instances; ++k) {
        const double beta_range = solver.time_shift ? 5.0 : 0.0;
        const benchmark::Problem p =
            solver.geometry == Geometry::kHomography
                ? benchmark::random_homography_problem(solver.sample_size, scale, beta_range, rng)
                : benchmark::random_fundamental_problem(solver.sample_size, scale, beta_range, rng);
        std::vector<Matrix3> models;
        std::vector<double> betas;
        solver.solve(p.x1, p.x2, p.v, &models, &betas);
        failures += !(benchmark::best_solution_error(p, models, betas) <= 1e-6);
        CHECK(solver.time_shift ? betas.size() == models.size() : betas.empty());
    }
    return static_cast<double>(failures) / instances;
}

}  // namespace

TEST(every_solver_recovers_exact_instances_in_unit_coordinates) {
    for (const SolverInfo &solver : solver_registry()) {
        const double rate = failure_rate(solver, benchmark::ProblemScale::kUnit, 300);
        if (!(rate <= allowed_failures(solver))) std::printf("  %s: %.1f %% failures\n", solver.name, 100 * rate);
        CHECK(rate <= allowed_failures(solver));
    }
}

TEST(every_solver_recovers_exact_instances_in_pixels) {
    for (const SolverInfo &solver : solver_registry()) {
        const double rate = failure_rate(solver, benchmark::ProblemScale::kPixel, 300);
        if (!(rate <= allowed_failures(solver))) std::printf("  %s: %.1f %% failures\n", solver.name, 100 * rate);
        CHECK(rate <= allowed_failures(solver));
    }
}

TEST(the_registry_names_each_solver_once_and_finds_it) {
    const auto &registry = solver_registry();
    for (size_t a = 0; a < registry.size(); ++a) {
        CHECK(&find_solver(registry[a].name) == &registry[a]);
        for (size_t b = a + 1; b < registry.size(); ++b) CHECK(std::string(registry[a].name) != registry[b].name);
    }
    bool threw = false;
    try {
        find_solver("f_6pt");
    } catch (const std::invalid_argument &) {
        threw = true;
    }
    CHECK(threw);
}

TEST(solvers_give_finite_solutions_or_none_on_repeated_points) {
    for (const SolverInfo &solver : solver_registry()) {
        if (solver.sample_size <= 4) continue;
        std::mt19937_64 rng(3);
        benchmark::Problem p = solver.geometry == Geometry::kHomography
                                   ? benchmark::random_homography_problem(solver.sample_size, benchmark::ProblemScale::kUnit, 1.0, rng)
                                   : benchmark::random_fundamental_problem(solver.sample_size, benchmark::ProblemScale::kUnit, 1.0, rng);
        // Repeated points: a degenerate sample gives finite solutions or none.
        for (auto &x : p.x1) x = p.x1[0];
        std::vector<Matrix3> models;
        std::vector<double> betas;
        solver.solve(p.x1, p.x2, p.v, &models, &betas);
        for (const Matrix3 &M : models) CHECK(M.allFinite());
        for (const double b : betas) CHECK(std::isfinite(b));
    }
}

TEST_MAIN()
