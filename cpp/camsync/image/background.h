// A still camera's background: per pixel an adaptive mixture of up to MODES Gaussians on luma
// (Zivkovic's model, as OpenCV's MOG2), the modes ordered by weight; the strongest modes that
// hold a share TB of the weight together are the background, so an object that stops, or a pixel
// that flickers between two values, joins it. A frame costs a few operations a pixel and mode.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace camsync {

struct BackgroundOptions {
    int history = 500;               // frames: the learning rate is 1 / min(2 * frames seen, history)
    float var_threshold = 25.0f;     // squared distance in variances under which a mode explains a pixel
    float var_gen = 9.0f;            // ... and under which the pixel updates the mode (else: a new mode)
    float var_init = 15.0f;          // a new mode's variance, luma levels^2
    float var_min = 4.0f;            // bounds on every mode's variance
    float var_max = 75.0f;
    float background_ratio = 0.9f;   // the weight the background modes hold together (OpenCV's TB)
    float complexity_prior = 0.05f;  // extra decay of every weight, times the rate (OpenCV's CT)
};

class MixtureBackground {
  public:
    static constexpr int MODES = 3;  // two for a flickering pixel, one more for noise and passers-by

    MixtureBackground(size_t width, size_t height, const BackgroundOptions &options);
    // Learns the frame (height rows of width bytes, row k at image + k * row_stride) and writes
    // its foreground into mask (width * height bytes): 255 where no background mode explains the
    // pixel, 0 elsewhere. The first frame starts the model and is all background.
    void apply(const uint8_t *image, std::ptrdiff_t row_stride, uint8_t *mask);

    size_t width() const { return width_; }
    size_t height() const { return height_; }

  private:
    void start(const uint8_t *image, std::ptrdiff_t row_stride, uint8_t *mask);
    void fit_strongest(const uint8_t *row, size_t first, float alpha, uint8_t *mask);
    bool learn(size_t pixel, float value, float alpha);

    size_t width_, height_;
    BackgroundOptions options_;
    long long frames_ = 0;
    // Mode m of pixel k at [m * width * height + k] (vector lanes run over pixels); the modes by
    // weight, strongest first; weight 0: no mode.
    std::vector<float> mean_, var_, weight_;
};

}  // namespace camsync
