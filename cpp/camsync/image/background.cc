#include "camsync/image/background.h"

#include <algorithm>
#include <stdexcept>

#include "camsync/util/vector_clones.h"

namespace camsync {

MixtureBackground::MixtureBackground(size_t width, size_t height, const BackgroundOptions &options)
    : width_(width), height_(height), options_(options) {
    if (width == 0 || height == 0) throw std::invalid_argument("the background needs a picture of at least 1x1 px");
    if (options.history < 1) throw std::invalid_argument("history must be at least 1");
    const size_t n = width * height * MODES;
    mean_.assign(n, 0.0f);
    var_.assign(n, options.var_init);
    weight_.assign(n, 0.0f);
}

// A frame's every pixel, three modes each: cloned for AVX2 (util/vector_clones.h).
CAMSYNC_VECTOR_CLONES
void MixtureBackground::apply(const uint8_t *image, std::ptrdiff_t row_stride, uint8_t *mask) {
    ++frames_;
    if (frames_ == 1) return start(image, row_stride, mask);
    // As OpenCV's MOG2: fast learning over the first frames, then 1 / history.
    const float alpha = 1.0f / static_cast<float>(std::min<long long>(2 * frames_, options_.history));
    for (size_t y = 0; y < height_; ++y) {
        const uint8_t *row = image + y * row_stride;
        const size_t first = y * width_;
        fit_strongest(row, first, alpha, mask + first);
        for (size_t x = 0; x < width_; ++x)
            if (mask[first + x]) mask[first + x] = learn(first + x, row[x], alpha) ? 0 : 255;
    }
}

void MixtureBackground::start(const uint8_t *image, std::ptrdiff_t row_stride, uint8_t *mask) {
    for (size_t y = 0; y < height_; ++y)
        for (size_t x = 0; x < width_; ++x) {
            const size_t k = y * width_ + x;
            mean_[k] = image[y * row_stride + x];
            weight_[k] = 1.0f;
            mask[k] = 0;
        }
}

// The common case over a row, in vector lanes: where the value fits the strongest mode, that mode
// grows and moves toward it, the others decay (so the order holds), and the pixel is background
// (var_gen < var_threshold): mask 0. Elsewhere nothing changes and the mask is 1, for learn().
void MixtureBackground::fit_strongest(const uint8_t *row, size_t first, float alpha, uint8_t *mask) {
    static_assert(MODES == 3, "the common case is written for three modes");
    const size_t n = width_ * height_, width = width_;
    const float keep = 1.0f - alpha, prune = alpha * options_.complexity_prior, gen = options_.var_gen;
    const float var_min = options_.var_min, var_max = options_.var_max;
    float *__restrict mean = mean_.data() + first, *__restrict var = var_.data() + first;
    float *__restrict w0 = weight_.data() + first, *__restrict w1 = w0 + n, *__restrict w2 = w0 + 2 * n;
    uint8_t *__restrict out = mask;
    // No branch and no conditional store (the lanes stay together): what a lane that does not fit
    // must keep is blended back by `on`.
#pragma omp simd
    for (size_t x = 0; x < width; ++x) {
        const float d = row[x] - mean[x], d2 = d * d;
        const float on = static_cast<float>((w0[x] > 0.0f) & (d2 < gen * var[x]));
        const float strong = keep * w0[x] - prune + alpha;  // > 0
        const float second = std::max(keep * w1[x] - prune, 0.0f), third = std::max(keep * w2[x] - prune, 0.0f);
        const float rate = on * alpha / strong, scale = 1.0f / (strong + second + third);
        mean[x] += rate * d;
        var[x] = std::min(std::max(var[x] + rate * (d2 - var[x]), var_min), var_max);
        w0[x] += on * (strong * scale - w0[x]);
        w1[x] += on * (second * scale - w1[x]);
        w2[x] += on * (third * scale - w2[x]);
        out[x] = static_cast<uint8_t>(1.0f - on);
    }
}

namespace {

struct Mode {
    float mean, var, weight;
};

}  // namespace

// Any other value, one pixel: every weight decays (by the complexity prior too) and a mode whose
// weight runs out is dropped; the first mode, by weight, that fits the value grows and moves
// toward it at the rate alpha / weight; a value no mode fits starts a mode of weight alpha in
// place of the weakest. True where a background mode explains the value.
bool MixtureBackground::learn(size_t pixel, float value, float alpha) {
    const BackgroundOptions &o = options_;
    const size_t n = width_ * height_;
    const float prune = alpha * o.complexity_prior;
    Mode modes[MODES];
    int count = 0;
    for (; count < MODES && weight_[count * n + pixel] > 0.0f; ++count)
        modes[count] = Mode{mean_[count * n + pixel], var_[count * n + pixel], weight_[count * n + pixel]};
    bool background = false, fitted = false;
    float total = 0.0f;
    int live = 0;
    for (int i = 0; i < count; ++i) {
        Mode mode = modes[i];
        mode.weight = (1.0f - alpha) * mode.weight - prune;
        if (!fitted) {
            const float d = value - mode.mean, d2 = d * d;
            background = background || (total < o.background_ratio && d2 < o.var_threshold * mode.var);
            if (d2 < o.var_gen * mode.var) {
                fitted = true;
                mode.weight += alpha;
                const float rate = alpha / mode.weight;
                mode.mean += rate * d;
                mode.var = std::clamp(mode.var + rate * (d2 - mode.var), o.var_min, o.var_max);
            }
        }
        if (mode.weight <= 0.0f) continue;  // dropped
        total += mode.weight;
        // Kept in order of weight: a mode that grew moves up past the lighter ones before it.
        int j = live++;
        for (; j > 0 && modes[j - 1].weight < mode.weight; --j) modes[j] = modes[j - 1];
        modes[j] = mode;
    }
    if (fitted) {
        for (int i = 0; i < live; ++i) modes[i].weight /= total;
    } else {
        const int slot = std::min(live, MODES - 1);
        if (slot < live) total -= modes[slot].weight;
        for (int i = 0; i < slot; ++i) modes[i].weight *= (1.0f - alpha) / total;
        const float weight = slot == 0 ? 1.0f : alpha;
        int j = slot;
        for (; j > 0 && modes[j - 1].weight < weight; --j) modes[j] = modes[j - 1];
        modes[j] = Mode{value, o.var_init, weight};
        live = slot + 1;
    }
    for (int i = 0; i < MODES; ++i) {
        const Mode mode = i < live ? modes[i] : Mode{0.0f, o.var_init, 0.0f};
        mean_[i * n + pixel] = mode.mean;
        var_[i * n + pixel] = mode.var;
        weight_[i * n + pixel] = mode.weight;
    }
    return background;
}

}  // namespace camsync
