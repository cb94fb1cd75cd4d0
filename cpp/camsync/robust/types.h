// Plain data, option, model and statistics structs of robust estimation.
#pragma once

#include <cstdint>

#include "camsync/types.h"

namespace camsync {

// Correspondences for one linearisation (beta0, rho, d): camera-1 samples x1, camera-2 points u
// at j0 = rho * i + beta0 and camera-2 velocities v per frame (docs/CONVENTIONS.md).
struct Correspondences {
    Points2D x1, u, v;
};

// A model with its time shift: F or H, and beta (the shift correction in frames of camera 2;
// 0 for models without time shift).
struct TimedModel {
    Matrix3 matrix = Matrix3::Zero();
    double beta = 0.0;
};

enum class ErrorMetric { kSampson, kSymmetricEpipolar, kSymmetricTransfer };

struct RansacOptions {
    int max_iterations = 5000;
    int min_iterations = 50;
    double confidence = 0.9999;
    double threshold = 2.0;  // inlier threshold on the error, in pixels
    std::uint64_t seed = 0;
    bool local_optimization = true;  // refit + the refiner (refinement.h) of the best model on its inliers
    // Optimise every new best model as it is found (LO-RANSAC), so that the stopping rule sees the
    // refined inlier counts; false: only the final best model. Off by default: on the synthetic
    // pairs it costs time without gaining accuracy (`python benchmark/local_optimization.py`).
    bool optimize_each_best = false;
    int refinement_iterations = 10;
    int max_refinement_points = 2000;  // LO uses an evenly spaced subset of the inliers beyond this
    // Each model is first scored on this many random correspondences, and further only when its
    // inlier share there reaches half the best share so far (0 disables the pretest).
    int pretest_points = 64;
    // Scoring stops once a model's inliers so far fall this many standard deviations (Poisson)
    // below the best model's share: fewer waste less time on hopeless models, and keep fewer of
    // the near-ties.
    double rejection_sigmas = 3.0;
};

struct RansacStats {
    int iterations = 0;
    int inliers = 0;
    double inlier_ratio = 0.0;
    double score = 0.0;  // MSAC cost: sum of min(error^2, threshold^2), lower is better
    int models_scored = 0;
    int local_optimizations = 0;
};

}  // namespace camsync
