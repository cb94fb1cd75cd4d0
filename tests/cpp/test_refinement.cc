// The refiner: exact recovery from a perturbed start, F kept at rank 2, the correction of rho, and
// robustness to outliers with the soft-L1 loss.
#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "benchmark/problem_generator.h"
#include "camsync/robust/refinement.h"
#include "check.h"

using namespace camsync;

namespace {

Matrix3 perturbed(const Matrix3 &M, double size, std::mt19937_64 &rng) {
    std::normal_distribution<double> noise(0.0, size);
    Matrix3 P = M;
    for (int k = 0; k < 9; ++k) P(k / 3, k % 3) += noise(rng) * M.norm();
    return P / P.norm();
}

double sign_free_distance(const Matrix3 &A, const Matrix3 &B) {
    return std::min((A / A.norm() - B / B.norm()).norm(), (A / A.norm() + B / B.norm()).norm());
}

}  // namespace

TEST(refining_f_and_beta_from_a_perturbed_start_recovers_them_exactly) {
    std::mt19937_64 rng(1);
    const benchmark::Problem p = benchmark::random_fundamental_problem(200, benchmark::ProblemScale::kUnit, 2.0, rng);
    TimedModel model{perturbed(p.model, 1e-3, rng), p.beta + 0.05};
    RefinementOptions options;
    options.max_iterations = 50;
    const RefinementReport report = refine_timed_model({p.x1, p.x2, p.v}, {}, {}, Geometry::kFundamental, options, &model);
    CHECK(report.cost < 1e-16);
    CHECK_NEAR(model.beta, p.beta, 1e-7);
    CHECK(sign_free_distance(model.matrix, p.model) < 1e-7);
    const Eigen::Vector3d s = Eigen::JacobiSVD<Matrix3>(model.matrix).singularValues();
    CHECK(s(2) < 1e-12 * s(0));
}

TEST(refining_h_and_beta_from_a_perturbed_start_recovers_them_exactly) {
    std::mt19937_64 rng(2);
    const benchmark::Problem p = benchmark::random_homography_problem(100, benchmark::ProblemScale::kPixel, 2.0, rng);
    TimedModel model{perturbed(p.model, 1e-6, rng), p.beta - 0.1};
    RefinementOptions options;
    options.max_iterations = 50;
    const RefinementReport report = refine_timed_model({p.x1, p.x2, p.v}, {}, {}, Geometry::kHomography, options, &model);
    CHECK(report.cost < 1e-12);
    CHECK_NEAR(model.beta, p.beta, 1e-6);
    CHECK(sign_free_distance(model.matrix, p.model) < 1e-7);
}

TEST(the_rate_correction_is_recovered_from_time_offsets) {
    // Camera 2's point of row k is u + (beta + rho_step t_k) v: move each u by -rate_true t_k v.
    std::mt19937_64 rng(3);
    benchmark::Problem p = benchmark::random_fundamental_problem(300, benchmark::ProblemScale::kPixel, 1.0, rng);
    std::vector<double> t;
    const double rho_step = 2e-3;
    for (size_t k = 0; k < p.x1.size(); ++k) {
        t.push_back(-150.0 + static_cast<double>(k));
        p.x2[k] -= rho_step * t.back() * p.v[k];
    }
    TimedModel model{p.model, p.beta + 0.2};
    RefinementOptions options;
    options.max_iterations = 50;
    options.refine_rho = true;
    const RefinementReport report = refine_timed_model({p.x1, p.x2, p.v}, {}, t, Geometry::kFundamental, options, &model);
    CHECK_NEAR(report.rho_step, rho_step, 1e-8);
    CHECK_NEAR(model.beta, p.beta, 1e-6);
    CHECK(report.time_information_inverse(0, 0) > 0.0 && report.time_information_inverse(1, 1) > 0.0);
}

TEST(the_time_covariance_does_not_depend_on_the_units_of_the_time_offsets) {
    // Offsets in frames or in thousands of frames describe the same fit: beta's variance must be
    // the same, the rho_step's scale by the square of the unit (a tolerance on the raw eigenvalues of
    // the normal matrix drops beta's direction when the offsets are large).
    std::mt19937_64 rng(7);
    benchmark::Problem p = benchmark::random_fundamental_problem(400, benchmark::ProblemScale::kPixel, 1.0, rng);
    std::normal_distribution<double> noise(0.0, 0.5);
    for (auto &x : p.x2) x += Eigen::Vector2d(noise(rng), noise(rng));
    std::vector<double> frames, thousands;
    for (size_t k = 0; k < p.x1.size(); ++k) {
        frames.push_back(10.0 * static_cast<double>(k) - 2000.0);
        thousands.push_back(frames.back() * 1000.0);
    }
    RefinementOptions options;
    options.refine_rho = true;
    options.loss_scale = 2.0;
    TimedModel a{p.model, p.beta}, b{p.model, p.beta};
    const Eigen::Matrix2d in_frames =
        refine_timed_model({p.x1, p.x2, p.v}, {}, frames, Geometry::kFundamental, options, &a).time_information_inverse;
    const Eigen::Matrix2d in_thousands =
        refine_timed_model({p.x1, p.x2, p.v}, {}, thousands, Geometry::kFundamental, options, &b).time_information_inverse;
    CHECK(in_frames(0, 0) > 0.0);
    CHECK_NEAR(in_thousands(0, 0) / in_frames(0, 0), 1.0, 1e-3);
    CHECK_NEAR(in_thousands(1, 1) * 1e6 / in_frames(1, 1), 1.0, 1e-3);
}

TEST(the_soft_l1_loss_keeps_beta_near_the_truth_among_outliers) {
    std::mt19937_64 rng(4);
    benchmark::Problem p = benchmark::random_fundamental_problem(400, benchmark::ProblemScale::kPixel, 2.0, rng);
    std::uniform_real_distribution<double> offset(-30.0, 30.0);
    for (size_t k = 0; k < 40; ++k) p.x2[k] += Eigen::Vector2d(offset(rng), offset(rng));
    RefinementOptions options;
    options.max_iterations = 50;
    TimedModel squares{p.model, p.beta}, robust{p.model, p.beta};
    refine_timed_model({p.x1, p.x2, p.v}, {}, {}, Geometry::kFundamental, options, &squares);
    options.loss_scale = 1.0;
    refine_timed_model({p.x1, p.x2, p.v}, {}, {}, Geometry::kFundamental, options, &robust);
    CHECK(std::abs(robust.beta - p.beta) < std::abs(squares.beta - p.beta));
    CHECK(std::abs(robust.beta - p.beta) < 0.05);
}

TEST(the_model_is_left_alone_when_no_step_lowers_the_cost) {
    std::mt19937_64 rng(5);
    const benchmark::Problem p = benchmark::random_fundamental_problem(50, benchmark::ProblemScale::kUnit, 1.0, rng);
    TimedModel model{p.model, p.beta};
    RefinementOptions options;
    const RefinementReport report = refine_timed_model({p.x1, p.x2, p.v}, {}, {}, Geometry::kFundamental, options, &model);
    CHECK(report.cost <= report.initial_cost);
    CHECK(sign_free_distance(model.matrix, p.model) < 1e-9);
}

TEST_MAIN()
