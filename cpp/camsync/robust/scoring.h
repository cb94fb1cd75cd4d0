// RANSAC scoring over correspondences laid out for speed.
//
// A model's MSAC cost visits the correspondences in a scattered order (every index once, spread
// over the whole range from the start) so that the inlier count so far estimates the count over
// all and a hopeless model can be stopped early; the RANSAC's pretest points come first. The
// layout stores the data in that order as a structure of arrays in float: the visit becomes a
// contiguous sweep in blocks that the compiler vectorizes, cost and inlier count included: four
// points to a 128-bit register, eight where the estimators' AVX2 clones run (estimators.cc;
// errors.h says what float costs in precision).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "camsync/robust/types.h"

namespace camsync {

class ScoringLayout {
   public:
    ScoringLayout() = default;
    // first: correspondences to visit before all others (the pretest), in that order.
    explicit ScoringLayout(const Correspondences &data, const std::vector<int> &first = {});
    size_t size() const { return index.size(); }

    std::vector<float> x, y, ux, uy, vx, vy;  // camera-1 point (x, y), camera-2 point u, velocity v
    std::vector<int> index;                   // position k holds correspondence index[k]
};

// Squared errors error(x, y, yx, yy) (float) at the shifted points y = u + beta v of positions
// [begin, begin + count); error is copied so that its captures stay in registers.
template <class PointError>
void block_errors(const ScoringLayout &p, size_t begin, size_t count, float beta, const PointError &point_error,
                  float *out) {
    const PointError error = point_error;
    const float *x = p.x.data() + begin, *y = p.y.data() + begin, *ux = p.ux.data() + begin,
                *uy = p.uy.data() + begin, *vx = p.vx.data() + begin, *vy = p.vy.data() + begin;
    for (size_t t = 0; t < count; ++t) out[t] = error(x[t], y[t], ux[t] + beta * vx[t], uy[t] + beta * vy[t]);
}

// The early-rejection tests run after each block: 64 points (the pretest's size) measured 3-5 %
// faster per walk than 32, with the same success, once the block's sums were vectorized.
constexpr size_t kScoringBlock = 64;

// The truncated cost sum(min(error^2, threshold^2)) and the inliers (error^2 < threshold^2) of
// positions [begin, begin + count). The sums are reductions in float that `omp simd` lets the
// compiler split over vector lanes (a single running sum is a chain of dependent scalar
// additions, which would bound the scoring); 64 terms of at most threshold^2 lose nothing that
// matters in float.
struct BlockCost {
    float cost;
    float inliers;
};

template <class PointError>
BlockCost block_cost(const ScoringLayout &p, size_t begin, size_t count, float beta, const PointError &point_error,
                     float squared_threshold) {
    const PointError error = point_error;
    const float *x = p.x.data() + begin, *y = p.y.data() + begin, *ux = p.ux.data() + begin,
                *uy = p.uy.data() + begin, *vx = p.vx.data() + begin, *vy = p.vy.data() + begin;
    float cost = 0.0f, inliers = 0.0f;
#pragma omp simd reduction(+ : cost, inliers)
    for (size_t t = 0; t < count; ++t) {
        const float e = error(x[t], y[t], ux[t] + beta * vx[t], uy[t] + beta * vy[t]);
        // This order of min vectorizes; a NaN error makes the cost NaN, and such a model never wins.
        cost += std::min(e, squared_threshold);
        inliers += static_cast<float>(e < squared_threshold);
    }
    return {cost, inliers};
}

// When the scoring of a model stops early, returning infinity: it cannot plausibly beat the best
// model so far, and on data with few inliers this saves most of the scoring.
struct EarlyRejection {
    double bail_out;        // the cost so far exceeds this (the best cost)
    int best_inliers;       // the best model's inliers; 0 disables the two tests below
    size_t pretest_points;  // the pretest (on more than twice this many correspondences): at the
                            // block that completes this many, the inliers so far fall below half
                            // the best's share (0: no pretest)
    double sigmas;          // after every block, the inliers so far fall this many standard
                            // deviations (Poisson) below the best's share
};

// MSAC cost: sum of min(error^2, threshold^2), or infinity when rejected early. The layout's
// scattered order makes every prefix a spread sample, so the tests see a fair share of inliers.
template <class PointError>
double msac_cost(const ScoringLayout &p, double beta, const PointError &error, double squared_threshold,
                 const EarlyRejection &rejection, int *inliers) {
    const size_t n = p.size();
    const double best_share = static_cast<double>(rejection.best_inliers) / static_cast<double>(n);
    const float threshold = static_cast<float>(squared_threshold);
    double cost = 0.0;
    int count = 0;
    *inliers = 0;
    for (size_t begin = 0; begin < n; begin += kScoringBlock) {
        const size_t m = std::min(kScoringBlock, n - begin);
        const BlockCost block = block_cost(p, begin, m, static_cast<float>(beta), error, threshold);
        cost += block.cost;
        count += static_cast<int>(block.inliers);
        if (cost > rejection.bail_out) return std::numeric_limits<double>::infinity();
        if (m == kScoringBlock && rejection.best_inliers > 0) {
            const double expected = best_share * static_cast<double>(begin + m);
            const bool pretest = n > 2 * rejection.pretest_points && begin < rejection.pretest_points &&
                                 begin + m >= rejection.pretest_points;
            if (count < expected - rejection.sigmas * std::sqrt(expected) || (pretest && 2 * count < expected))
                return std::numeric_limits<double>::infinity();
        }
    }
    *inliers = count;
    return cost;
}

// mask[i] = error of correspondence i below the threshold.
template <class PointError>
void inlier_mask(const ScoringLayout &p, double beta, const PointError &error, double squared_threshold,
                 std::vector<char> *mask) {
    mask->assign(p.size(), 0);
    const float threshold = static_cast<float>(squared_threshold);
    float errors[kScoringBlock];
    for (size_t begin = 0; begin < p.size(); begin += kScoringBlock) {
        const size_t m = std::min(kScoringBlock, p.size() - begin);
        block_errors(p, begin, m, static_cast<float>(beta), error, errors);
        for (size_t t = 0; t < m; ++t) (*mask)[static_cast<size_t>(p.index[begin + t])] = errors[t] < threshold;
    }
}

}  // namespace camsync
