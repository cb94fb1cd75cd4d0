// Random exact problem instances for the solvers: a camera pair seeing moving points, in the
// paper's setting (1000x1000 px images, ~8 px/frame) or the same scene in unit coordinates.
#pragma once

#include <random>

#include "camsync/types.h"

namespace camsync::benchmark {

enum class ProblemScale { kUnit, kPixel };

struct Problem {
    Points2D x1;    // camera-1 samples
    Points2D x2;    // camera-2 points u_i at the linearisation point
    Points2D v;     // camera-2 velocities per frame
    Matrix3 model;  // the true F or H, unit Frobenius norm
    double beta;    // the true shift correction in frames: x2 + beta v is the synchronized point
};

// n correspondences with (x2_i + beta v_i)^T F x1_i = 0 for a random camera pair and 3D points;
// beta uniform in [-beta_range, beta_range].
Problem random_fundamental_problem(int n, ProblemScale scale, double beta_range, std::mt19937_64 &rng);

// n correspondences with H x1_i ~ x2_i + beta v_i for points on a random plane.
Problem random_homography_problem(int n, ProblemScale scale, double beta_range, std::mt19937_64 &rng);

// The error of the best of the given solutions: min ||M - s M_true|| (s = +-1) + |beta - beta_true|;
// infinity when there is none. betas may be empty (solvers without time shift, beta_true = 0).
double best_solution_error(const Problem &problem, const std::vector<Matrix3> &models,
                           const std::vector<double> &betas);

}  // namespace camsync::benchmark
