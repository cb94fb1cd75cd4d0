// The generic RANSAC with a mock estimator (a 1D location: the model is one number), and the real
// estimators through estimate_timed_model.
#include <Eigen/LU>  // determinant()
#include <algorithm>
#include <cmath>
#include <random>

#include "benchmark/problem_generator.h"
#include "camsync/robust/estimators.h"
#include "camsync/robust/ransac.h"
#include "check.h"

using namespace camsync;

namespace {

// Values near 3.0 (inliers) among uniform outliers; a sample is one value; the model's matrix
// holds the location in (0, 0); refine takes the inliers' mean.
class LocationEstimator {
   public:
    using Model = TimedModel;
    explicit LocationEstimator(std::vector<double> values) : values_(std::move(values)) {}
    int sample_size() const { return 1; }
    size_t num_data() const { return values_.size(); }
    void score_first(const std::vector<int> &) { ++layouts; }
    void generate(const std::vector<int> &sample, std::vector<TimedModel> *models) {
        TimedModel m;
        m.matrix(0, 0) = values_[static_cast<size_t>(sample[0])];
        models->push_back(m);
    }
    double score(const TimedModel &model, double squared_threshold, double, int, int *inliers) const {
        double cost = 0.0;
        *inliers = 0;
        for (const double v : values_) {
            const double e2 = (v - model.matrix(0, 0)) * (v - model.matrix(0, 0));
            cost += std::min(e2, squared_threshold);
            *inliers += e2 < squared_threshold;
        }
        return cost;
    }
    void inliers(const TimedModel &model, double squared_threshold, std::vector<char> *mask) const {
        mask->resize(values_.size());
        for (size_t k = 0; k < values_.size(); ++k) {
            const double e = values_[k] - model.matrix(0, 0);
            (*mask)[k] = e * e < squared_threshold;
        }
    }
    void refine(const std::vector<int> &inliers, TimedModel *model) const {
        double sum = 0.0;
        for (const int i : inliers) sum += values_[static_cast<size_t>(i)];
        if (!inliers.empty()) model->matrix(0, 0) = sum / static_cast<double>(inliers.size());
        ++refinements;
    }
    int layouts = 0;
    mutable int refinements = 0;

   private:
    std::vector<double> values_;
};

std::vector<double> location_data(int inliers, int outliers, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.01);
    std::uniform_real_distribution<double> uniform(-100.0, 100.0);
    std::vector<double> values;
    for (int k = 0; k < inliers; ++k) values.push_back(3.0 + noise(rng));
    for (int k = 0; k < outliers; ++k) values.push_back(uniform(rng));
    std::shuffle(values.begin(), values.end(), rng);
    return values;
}

}  // namespace

TEST(ransac_finds_the_inlier_majority_among_outliers) {
    LocationEstimator estimator(location_data(300, 700, 1));
    RansacOptions options;
    options.threshold = 0.05;
    TimedModel model;
    std::vector<char> mask;
    const RansacStats stats = ransac(estimator, options, &model, &mask);
    CHECK_NEAR(model.matrix(0, 0), 3.0, 0.005);
    CHECK(stats.inliers >= 295 && stats.inliers <= 310);
    CHECK(std::count(mask.begin(), mask.end(), 1) == stats.inliers);
    CHECK(estimator.layouts == 1);
    CHECK(stats.local_optimizations >= 1 && estimator.refinements == stats.local_optimizations);
}

TEST(ransac_stops_early_when_the_inlier_ratio_is_high) {
    LocationEstimator estimator(location_data(950, 50, 2));
    RansacOptions options;
    options.threshold = 0.05;
    options.min_iterations = 0;
    TimedModel model;
    std::vector<char> mask;
    const RansacStats stats = ransac(estimator, options, &model, &mask);
    CHECK(stats.iterations < 20);
}

TEST(ransac_is_repeatable_for_a_seed) {
    const std::vector<double> data = location_data(100, 900, 3);
    RansacOptions options;
    options.threshold = 0.05;
    options.local_optimization = false;
    options.seed = 11;
    TimedModel a, b;
    std::vector<char> mask;
    LocationEstimator first(data), second(data);
    ransac(first, options, &a, &mask);
    ransac(second, options, &b, &mask);
    CHECK(a.matrix(0, 0) == b.matrix(0, 0));
    CHECK(first.refinements == 0);
}

TEST(ransac_with_fewer_points_than_a_sample_finds_nothing) {
    LocationEstimator estimator({});
    TimedModel model;
    std::vector<char> mask;
    const RansacStats stats = ransac(estimator, RansacOptions(), &model, &mask);
    CHECK(stats.inliers == 0 && mask.empty());
}

// The real estimator of a solver on exact correspondences, the first `outliers` of them replaced by
// uniform points: beta to the last digits, and every other correspondence an inlier.
void check_recovery_among_outliers(const char *solver, ErrorMetric metric, benchmark::Problem p, int outliers,
                                   double threshold, std::mt19937_64 &rng) {
    std::uniform_real_distribution<double> uniform(0.0, 1000.0);
    for (int k = 0; k < outliers; ++k) p.x2[static_cast<size_t>(k)] = Eigen::Vector2d(uniform(rng), uniform(rng));
    RansacOptions options;
    options.threshold = threshold;
    TimedModel model;
    std::vector<char> mask;
    const RansacStats stats =
        estimate_timed_model({p.x1, p.x2, p.v}, find_solver(solver), metric, options, &model, &mask);
    CHECK_NEAR(model.beta, p.beta, 1e-6);
    CHECK(stats.inliers >= static_cast<int>(p.x1.size()) - outliers - 5);
}

TEST(fundamental_ransac_with_time_shift_recovers_beta_among_outliers) {
    std::mt19937_64 rng(5);
    const benchmark::Problem p = benchmark::random_fundamental_problem(400, benchmark::ProblemScale::kPixel, 3.0, rng);
    check_recovery_among_outliers("f_beta_8pt", ErrorMetric::kSampson, p, 120, 1.0, rng);
}

TEST(homography_ransac_with_time_shift_recovers_beta_among_outliers) {
    std::mt19937_64 rng(6);
    const benchmark::Problem p = benchmark::random_homography_problem(300, benchmark::ProblemScale::kPixel, 3.0, rng);
    check_recovery_among_outliers("h_beta_5pt", ErrorMetric::kSymmetricTransfer, p, 90, 2.0, rng);
}

TEST_MAIN()
