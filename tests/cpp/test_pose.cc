// The camera + time shift solvers (uncalibrated 6 points, calibrated 3.5 points), the P3P and the
// RANSAC on exact instances: a camera, a moving point's 3D samples and velocities, and the images
// of the points the shifted linearisation predicts.
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "camsync/robust/camera_estimator.h"
#include "camsync/solvers/p3p.h"
#include "camsync/solvers/p_beta_6pt.h"
#include "camsync/solvers/pose_beta_3p5pt.h"
#include "check.h"

using namespace camsync;

namespace {

struct Instance {
    CameraMatrix P;
    double shift;
    Points2D x;
    Points3D X, V;
};

// A 1000x1000 px camera 10-20 m from points in a 4 m box, velocities up to 1 m per time unit.
Instance make_instance(std::mt19937 &rng, double shift, int points = 6) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    Eigen::Matrix3d K;
    K << 1000.0, 0.0, 500.0, 0.0, 1000.0, 500.0, 0.0, 0.0, 1.0;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized())
                                  .toRotationMatrix();
    const Eigen::Vector3d t(unit(rng), unit(rng), 15.0 + 5.0 * unit(rng));
    Instance instance;
    instance.P << K * R, K * t;
    instance.shift = shift;
    for (int i = 0; i < points; ++i) {
        const Eigen::Vector3d X = 2.0 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        const Eigen::Vector3d V(unit(rng), unit(rng), unit(rng));
        const Eigen::Vector3d image = instance.P * (X + shift * V).homogeneous();
        instance.X.push_back(X);
        instance.V.push_back(V);
        instance.x.push_back(image.hnormalized());
    }
    return instance;
}

// The error of the best solution: |dk - dk_true| + ||P - P_true|| (both unit norm, sign matched).
double best_error(const Instance &instance, const std::vector<CameraMatrix> &cameras, const std::vector<double> &shifts) {
    const CameraMatrix truth = instance.P / instance.P.norm();
    double best = INFINITY;
    for (size_t k = 0; k < cameras.size(); ++k) {
        const double sign = (cameras[k].cwiseProduct(truth)).sum() < 0.0 ? -1.0 : 1.0;
        best = std::min(best, std::abs(shifts[k] - instance.shift) + (sign * cameras[k] - truth).norm());
    }
    return best;
}

}  // namespace

TEST(p_beta_6pt_recovers_camera_and_shift_on_exact_instances) {
    std::mt19937 rng(7);
    int failures = 0;
    for (int trial = 0; trial < 200; ++trial) {
        const Instance instance = make_instance(rng, 3.0 * std::uniform_real_distribution<double>(-1.0, 1.0)(rng));
        std::vector<CameraMatrix> cameras;
        std::vector<double> shifts;
        p_beta_6pt(instance.x, instance.X, instance.V, &cameras, &shifts);
        failures += !(best_error(instance, cameras, shifts) < 1e-6);
    }
    CHECK(failures <= 2);  // a random instance is near-degenerate now and then
}

TEST(p_beta_6pt_returns_no_solution_for_coincident_points) {
    std::mt19937 rng(3);
    Instance instance = make_instance(rng, 1.0);
    for (auto &X : instance.X) X = instance.X[0];
    std::vector<CameraMatrix> cameras;
    std::vector<double> shifts;
    CHECK(p_beta_6pt(instance.x, instance.X, instance.V, &cameras, &shifts) == 0);
    CHECK(cameras.empty() && shifts.empty());
}

// A calibrated instance: pose, shift, normalised image points of X + shift V.
struct CalibratedInstance {
    Pose pose;
    double shift;
    Points2D x;
    Points3D X, V;
};

CalibratedInstance make_calibrated(std::mt19937 &rng, double shift) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    CalibratedInstance instance;
    instance.pose.R = Eigen::AngleAxisd(3.0 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized())
                          .toRotationMatrix();
    instance.pose.t = Eigen::Vector3d(unit(rng), unit(rng), 10.0 + 3.0 * unit(rng));
    instance.shift = shift;
    for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d X = 2.0 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        const Eigen::Vector3d V(unit(rng), unit(rng), unit(rng));
        instance.X.push_back(X);
        instance.V.push_back(V);
        instance.x.push_back((instance.pose.R * (X + shift * V) + instance.pose.t).hnormalized());
    }
    return instance;
}

double pose_error(const Pose &a, const Pose &b) { return (a.R - b.R).norm() + (a.t - b.t).norm(); }

TEST(p3p_recovers_the_pose_of_exact_instances) {
    std::mt19937 rng(5);
    int failures = 0;
    for (int trial = 0; trial < 200; ++trial) {
        const CalibratedInstance instance = make_calibrated(rng, 0.0);
        Eigen::Vector3d bearings[3], points[3];
        for (int i = 0; i < 3; ++i) {
            bearings[i] = instance.x[static_cast<size_t>(i)].homogeneous().normalized();
            points[i] = instance.X[static_cast<size_t>(i)];
        }
        std::vector<Pose> poses;
        p3p(bearings, points, &poses);
        double best = INFINITY;
        for (const Pose &pose : poses) best = std::min(best, pose_error(pose, instance.pose));
        failures += !(best < 1e-6);
    }
    CHECK(failures <= 2);
}

TEST(pose_beta_3p5pt_recovers_pose_and_shift_on_exact_instances) {
    std::mt19937 rng(9);
    int failures = 0;
    for (int trial = 0; trial < 200; ++trial) {
        const CalibratedInstance instance =
            make_calibrated(rng, 2.0 * std::uniform_real_distribution<double>(-1.0, 1.0)(rng));
        std::vector<Pose> poses;
        std::vector<double> shifts;
        pose_beta_3p5pt(instance.x, instance.X, instance.V, 3.0, &poses, &shifts);
        double best = INFINITY;
        for (size_t k = 0; k < poses.size(); ++k)
            best = std::min(best, pose_error(poses[k], instance.pose) + std::abs(shifts[k] - instance.shift));
        failures += !(best < 1e-6);
    }
    // Missed: roots where P3P branches are born, and two or three roots close together (the half
    // point barely constrains the shift there); about 3 % of random instances.
    CHECK(failures <= 10);
}

TEST(pose_beta_3p5pt_has_no_solution_for_collinear_points) {
    std::mt19937 rng(13);
    CalibratedInstance instance = make_calibrated(rng, 0.5);
    for (int i = 0; i < 4; ++i) instance.X[static_cast<size_t>(i)] = Eigen::Vector3d(i, 2.0 * i, 0.0);
    for (auto &V : instance.V) V.setZero();
    std::vector<Pose> poses;
    std::vector<double> shifts;
    CHECK(pose_beta_3p5pt(instance.x, instance.X, instance.V, 3.0, &poses, &shifts) == 0);
}

TEST(ransac_finds_camera_shift_and_inliers_among_outliers) {
    std::mt19937 rng(11);
    Instance instance = make_instance(rng, 2.5, 300);
    std::uniform_real_distribution<double> pixel(0.0, 1000.0);
    std::vector<char> outlier(instance.x.size(), 0);
    for (size_t i = 0; i < instance.x.size(); i += 3) {  // a third of the points anywhere in the image
        instance.x[i] = Eigen::Vector2d(pixel(rng), pixel(rng));
        outlier[i] = 1;
    }
    RansacOptions options;
    options.threshold = 2.0;
    TimedCamera model;
    std::vector<char> mask;
    const RansacStats stats = estimate_timed_camera({instance.x, instance.X, instance.V}, options, &model, &mask);
    CHECK(std::abs(model.shift - instance.shift) < 1e-6);
    CHECK((model.P - instance.P / instance.P.norm()).norm() < 1e-6);  // oriented: the true sign
    int wrong = 0;
    for (size_t i = 0; i < mask.size(); ++i) wrong += mask[i] == outlier[i];
    CHECK(wrong <= 2);  // an outlier may land within 2 px of the truth by chance
    CHECK(stats.inliers >= 198);
}

TEST_MAIN()
