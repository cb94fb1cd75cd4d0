#include "camsync/image/downscale.h"

#include <cmath>
#include <vector>

#include "camsync/util/vector_clones.h"

namespace camsync {
namespace {

constexpr uint32_t ONE = 256;  // the weights' fixed point: a blend of two rows fits 16 bits (8 vector lanes in SSE2)

// Target pixel k blends source pixels first and second: ((ONE - weight) * first + weight * second) / ONE.
struct Tap {
    uint32_t first, second;
    uint16_t weight;
};

// The taps of `target` pixels over `source` ones, clamped at the edges.
std::vector<Tap> taps(size_t source, size_t target) {
    std::vector<Tap> out(target);
    const double step = static_cast<double>(source) / static_cast<double>(target);
    for (size_t k = 0; k < target; ++k) {
        const double at = (k + 0.5) * step - 0.5;
        if (at <= 0) {
            out[k] = {0, 0, 0};
        } else if (at >= static_cast<double>(source - 1)) {
            const auto last = static_cast<uint32_t>(source - 1);
            out[k] = {last, last, 0};
        } else {
            const auto first = static_cast<uint32_t>(at);
            out[k] = {first, first + 1, static_cast<uint16_t>(std::lround((at - static_cast<double>(first)) * ONE))};
        }
    }
    return out;
}

}  // namespace

CAMSYNC_VECTOR_CLONES  // every frame's first step
void downscale(const Picture &picture, size_t width, size_t height, uint8_t *out) {
    const std::vector<Tap> cols = taps(picture.width, width), rows = taps(picture.height, height);
    std::vector<uint16_t> blended(picture.width);  // a target row's two source rows, blended: times ONE
    for (size_t r = 0; r < height; ++r) {
        const uint8_t *top = picture.row(rows[r].first), *bottom = picture.row(rows[r].second);
        const uint16_t down = rows[r].weight, up = static_cast<uint16_t>(ONE - down);
#pragma omp simd
        for (size_t c = 0; c < picture.width; ++c) blended[c] = static_cast<uint16_t>(up * top[c] + down * bottom[c]);
        for (size_t c = 0; c < width; ++c) {
            const Tap &x = cols[c];
            const uint32_t sum = (ONE - x.weight) * blended[x.first] + x.weight * blended[x.second];
            out[r * width + c] = static_cast<uint8_t>((sum + ONE * ONE / 2) / (ONE * ONE));
        }
    }
}

}  // namespace camsync
