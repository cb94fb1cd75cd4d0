#include "camsync/robust/scoring.h"

#include <numeric>

namespace camsync {
namespace {

// A step through 0..n-1 that visits every index once and spreads over the whole range from the
// start: coprime with n, near n / golden ratio.
size_t scattered_step(size_t n) {
    if (n < 3) return 1;
    size_t step = static_cast<size_t>(0.6180339887498949 * static_cast<double>(n));
    while (std::gcd(step, n) != 1) ++step;  // ends by n - 1 at the latest
    return step;
}

}  // namespace

ScoringLayout::ScoringLayout(const Correspondences &data, const std::vector<int> &first) {
    const size_t n = data.x1.size(), step = scattered_step(n);
    index.reserve(n);
    std::vector<char> placed(n, 0);
    for (const int i : first) {
        placed[static_cast<size_t>(i)] = 1;
        index.push_back(i);
    }
    for (size_t k = 0, i = 0; k < n; ++k) {
        if (!placed[i]) index.push_back(static_cast<int>(i));
        i += step;
        if (i >= n) i -= n;
    }
    for (auto *column : {&x, &y, &ux, &uy, &vx, &vy}) column->resize(n);
    for (size_t k = 0; k < n; ++k) {
        const size_t i = static_cast<size_t>(index[k]);
        x[k] = static_cast<float>(data.x1[i].x());
        y[k] = static_cast<float>(data.x1[i].y());
        ux[k] = static_cast<float>(data.u[i].x());
        uy[k] = static_cast<float>(data.u[i].y());
        vx[k] = static_cast<float>(data.v[i].x());
        vy[k] = static_cast<float>(data.v[i].y());
    }
}

}  // namespace camsync
