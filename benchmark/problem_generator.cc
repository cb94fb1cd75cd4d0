#include "benchmark/problem_generator.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace camsync::benchmark {
namespace {

struct CameraPair {
    Eigen::Matrix3d K, R;  // shared intrinsics; camera 2 maps X to R X + t
    Eigen::Vector3d t;
    double speed;  // image speed of the moving points per frame
};

CameraPair random_camera_pair(ProblemScale scale, std::mt19937_64 &rng) {
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    CameraPair pair;
    const bool pixel = scale == ProblemScale::kPixel;
    const double focal = pixel ? 1000.0 * (1.0 + 0.2 * uniform(rng)) : 1.0;
    const double center = pixel ? 500.0 : 0.0;
    pair.K << focal, 0.0, center, 0.0, focal, center, 0.0, 0.0, 1.0;
    // Camera 2 a baseline of ~1 away, turned up to ~20 degrees, both looking at depth 4-8.
    const Eigen::Vector3d axis = Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)).normalized();
    pair.R = Eigen::AngleAxisd(0.35 * uniform(rng), axis).toRotationMatrix();
    pair.t = Eigen::Vector3d(uniform(rng), uniform(rng), 0.3 * uniform(rng));
    pair.speed = (pixel ? 8.0 : 0.008) * (1.0 + 0.5 * uniform(rng));
    return pair;
}

Eigen::Vector2d project(const Eigen::Matrix3d &K, const Eigen::Vector3d &X) { return (K * X).hnormalized(); }

Eigen::Vector2d random_velocity(double speed, std::mt19937_64 &rng) {
    const double angle = std::uniform_real_distribution<double>(0.0, 2.0 * M_PI)(rng);
    return speed * Eigen::Vector2d(std::cos(angle), std::sin(angle));
}

Eigen::Matrix3d skew(const Eigen::Vector3d &t) {
    Eigen::Matrix3d S;
    S << 0.0, -t.z(), t.y(), t.z(), 0.0, -t.x(), -t.y(), t.x(), 0.0;
    return S;
}

}  // namespace

Problem random_fundamental_problem(int n, ProblemScale scale, double beta_range, std::mt19937_64 &rng) {
    const CameraPair pair = random_camera_pair(scale, rng);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    Problem problem;
    problem.beta = beta_range * uniform(rng);
    const Eigen::Matrix3d K_inverse = pair.K.inverse();
    problem.model = K_inverse.transpose() * skew(pair.t) * pair.R * K_inverse;
    problem.model /= problem.model.norm();
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d X(2.0 * uniform(rng), 2.0 * uniform(rng), 6.0 + 2.0 * uniform(rng));
        const Eigen::Vector2d v = random_velocity(pair.speed, rng);
        problem.x1.push_back(project(pair.K, X));
        problem.x2.push_back(project(pair.K, pair.R * X + pair.t) - problem.beta * v);
        problem.v.push_back(v);
    }
    return problem;
}

Problem random_homography_problem(int n, ProblemScale scale, double beta_range, std::mt19937_64 &rng) {
    const CameraPair pair = random_camera_pair(scale, rng);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    Problem problem;
    problem.beta = beta_range * uniform(rng);
    // The plane normal . X = distance, tilted up to ~30 degrees from fronto-parallel.
    const Eigen::Vector3d normal = Eigen::Vector3d(0.5 * uniform(rng), 0.5 * uniform(rng), 1.0).normalized();
    const double distance = 6.0 + uniform(rng);
    problem.model = pair.K * (pair.R + pair.t * normal.transpose() / distance) * pair.K.inverse();
    problem.model /= problem.model.norm();
    for (int i = 0; i < n; ++i) {
        // A point on the plane along a random ray of camera 1.
        const Eigen::Vector3d ray(0.3 * uniform(rng), 0.3 * uniform(rng), 1.0);
        const Eigen::Vector3d X = ray * distance / normal.dot(ray);
        const Eigen::Vector2d v = random_velocity(pair.speed, rng);
        problem.x1.push_back(project(pair.K, X));
        problem.x2.push_back(project(pair.K, pair.R * X + pair.t) - problem.beta * v);
        problem.v.push_back(v);
    }
    return problem;
}

double best_solution_error(const Problem &problem, const std::vector<Matrix3> &models,
                           const std::vector<double> &betas) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < models.size(); ++k) {
        const double model_error =
            std::min((models[k] - problem.model).norm(), (models[k] + problem.model).norm());
        const double beta_error = betas.empty() ? std::abs(problem.beta) : std::abs(betas[k] - problem.beta);
        best = std::min(best, model_error + beta_error);
    }
    return best;
}

}  // namespace camsync::benchmark
