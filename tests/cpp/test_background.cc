// The still camera's background mixture: a still picture is background, a changed pixel is
// foreground until it has held for as long as the background ratio asks, and bad sizes are refused.
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "camsync/image/background.h"
#include "check.h"

using namespace camsync;

namespace {

constexpr size_t W = 8, H = 4;

// Frame k of a still gray picture whose pixel (2, 1) turns white from frame `change` on.
std::vector<uint8_t> frame(int k, int change) {
    std::vector<uint8_t> picture(W * H, 100);
    if (k >= change) picture[1 * W + 2] = 255;
    return picture;
}

}  // namespace

TEST(a_still_picture_is_background_and_a_changed_pixel_foreground) {
    MixtureBackground model(W, H, BackgroundOptions{});
    std::vector<uint8_t> mask(W * H, 7);
    for (int k = 0; k < 400; ++k) {
        model.apply(frame(k, 400).data(), W, mask.data());
        for (const uint8_t m : mask) CHECK(m == 0);
    }
    model.apply(frame(400, 400).data(), W, mask.data());
    for (size_t k = 0; k < mask.size(); ++k) CHECK(mask[k] == (k == 1 * W + 2 ? 255 : 0));
}

TEST(a_pixel_that_stays_changed_joins_the_background_after_the_ratio_of_the_weight) {
    MixtureBackground model(W, H, BackgroundOptions{});  // history 500: rate 1 / 500 from frame 250
    std::vector<uint8_t> mask(W * H);
    int joined = -1;
    for (int k = 0; k < 500 && joined < 0; ++k) {
        model.apply(frame(k, 300).data(), W, mask.data());
        if (k > 300 && mask[1 * W + 2] == 0) joined = k - 300;
    }
    // The new mode's weight passes 1 - 0.9 after about ln(0.9) / ln(1 - 1/500) = 53 frames, a little
    // later for the complexity prior's decay.
    CHECK(joined >= 50 && joined <= 60);
}

TEST(an_empty_picture_is_refused) {
    bool refused = false;
    try {
        MixtureBackground model(0, H, BackgroundOptions{});
    } catch (const std::invalid_argument &) {
        refused = true;
    }
    CHECK(refused);
}
TEST_MAIN()
