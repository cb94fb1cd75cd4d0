// One generic RANSAC (MSAC scoring, adaptive stopping, local optimisation of each new best model,
// or of the final one) over
// any estimator with a model type and the verbs
//   using Model = ...;  (TimedModel: F or H with beta; TimedCamera: P with a shift)
//   int sample_size() const;  size_t num_data() const;
//   void score_first(const std::vector<int> &subset);  (lays out the data for scoring, the pretest
//                                                       points first; called once, before scoring)
//   void generate(const std::vector<int> &sample, std::vector<Model> *models);
//   double score(const Model &model, double squared_threshold, double bail_out, int best_inliers,
//                int *inliers) const;
//     (MSAC cost; may stop early, returning infinity, once the model cannot plausibly beat the best
//      one: cost above bail_out, or too few inliers against best_inliers; 0 disables the latter)
//   void inliers(const Model &model, double squared_threshold, std::vector<char> *mask) const;
//   void refine(const std::vector<int> &inliers, Model *model) const;
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "camsync/robust/types.h"

namespace camsync {

// Iterations needed to draw one all-inlier sample with the given confidence.
inline int required_iterations(double inlier_ratio, int sample_size, double confidence, int max_iterations) {
    if (inlier_ratio >= 1.0) return 0;
    const double all_inliers = std::pow(inlier_ratio, sample_size);
    if (all_inliers <= std::numeric_limits<double>::min()) return max_iterations;
    const double needed = std::log(1.0 - confidence) / std::log1p(-all_inliers);
    return needed >= max_iterations ? max_iterations : static_cast<int>(std::ceil(needed));
}

template <class Estimator>
RansacStats ransac(Estimator &estimator, const RansacOptions &options, typename Estimator::Model *best_model,
                   std::vector<char> *inlier_mask) {
    using Model = typename Estimator::Model;
    RansacStats stats;
    const int n = static_cast<int>(estimator.num_data()), s = estimator.sample_size();
    inlier_mask->assign(static_cast<size_t>(std::max(n, 0)), 0);
    if (n < s) return stats;
    const double squared_threshold = options.threshold * options.threshold;
    std::mt19937_64 rng(options.seed);
    std::vector<int> indices(static_cast<size_t>(n)), sample(static_cast<size_t>(s));
    for (int i = 0; i < n; ++i) indices[static_cast<size_t>(i)] = i;
    std::vector<Model> models;
    // The pretest: a random selection, fixed for the run, that every model is scored on first.
    std::vector<int> pretest;
    if (options.pretest_points > 0 && n > 2 * options.pretest_points) {
        pretest = indices;
        std::shuffle(pretest.begin(), pretest.end(), rng);
        pretest.resize(static_cast<size_t>(options.pretest_points));
    }
    estimator.score_first(pretest);

    double best_score = std::numeric_limits<double>::infinity();
    int best_inliers = 0;
    // Local optimisation: the best model refined on its inliers, kept where it scores better.
    const auto optimize_best = [&] {
        estimator.inliers(*best_model, squared_threshold, inlier_mask);
        std::vector<int> inliers;
        for (int i = 0; i < n; ++i)
            if ((*inlier_mask)[static_cast<size_t>(i)]) inliers.push_back(i);
        Model refined = *best_model;
        estimator.refine(inliers, &refined);
        int refined_inliers = 0;
        const double refined_score =
            estimator.score(refined, squared_threshold, std::numeric_limits<double>::infinity(), 0, &refined_inliers);
        ++stats.local_optimizations;
        if (refined_score < best_score) {
            best_score = refined_score;
            best_inliers = refined_inliers;
            *best_model = refined;
        }
    };
    const bool optimize_each_best = options.local_optimization && options.optimize_each_best;
    int needed = options.max_iterations;
    for (stats.iterations = 0; stats.iterations < std::max(needed, options.min_iterations) &&
                               stats.iterations < options.max_iterations;
         ++stats.iterations) {
        // A sample of s distinct indices by a partial Fisher-Yates shuffle.
        for (int k = 0; k < s; ++k) {
            const int j = k + static_cast<int>(rng() % static_cast<std::uint64_t>(n - k));
            std::swap(indices[static_cast<size_t>(k)], indices[static_cast<size_t>(j)]);
            sample[static_cast<size_t>(k)] = indices[static_cast<size_t>(k)];
        }
        models.clear();
        estimator.generate(sample, &models);
        bool new_best = false;
        for (const Model &model : models) {
            int inliers = 0;
            const double score = estimator.score(model, squared_threshold, best_score, best_inliers, &inliers);
            ++stats.models_scored;
            if (score < best_score) {
                best_score = score;
                best_inliers = inliers;
                *best_model = model;
                new_best = true;
            }
        }
        if (!new_best) continue;
        // The stopping rule sees the refined inlier count where every new best is optimised.
        if (optimize_each_best) optimize_best();
        needed = required_iterations(static_cast<double>(best_inliers) / n, s, options.confidence,
                                     options.max_iterations);
    }
    if (!std::isfinite(best_score)) return stats;
    if (options.local_optimization && !optimize_each_best) optimize_best();
    estimator.inliers(*best_model, squared_threshold, inlier_mask);
    stats.inliers = best_inliers;
    stats.inlier_ratio = static_cast<double>(best_inliers) / n;
    stats.score = best_score;
    return stats;
}

}  // namespace camsync
