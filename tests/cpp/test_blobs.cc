// The blob finder: a symmetric bright square's centre is its middle, a blob's area counts its own
// foreground (not its dilation), small or faint components are left out, blobs come in raster order.
#include <cmath>
#include <cstdint>
#include <vector>

#include "camsync/image/blobs.h"
#include "check.h"

using namespace camsync;

namespace {

constexpr size_t W = 64, H = 48, w = 32, h = 24;  // full resolution, and downscaled by 2

struct Scene {
    std::vector<uint8_t> luma = std::vector<uint8_t>(W * H, 50);
    std::vector<uint8_t> mask = std::vector<uint8_t>(w * h, 0);

    // A bright square of full-resolution side 2 * half at downscaled pixel (col, row), in both.
    void square(size_t col, size_t row, size_t half, uint8_t level) {
        for (size_t r = 2 * (row - half); r < 2 * (row + half); ++r)
            for (size_t c = 2 * (col - half); c < 2 * (col + half); ++c) luma[r * W + c] = level;
        for (size_t r = row - half; r < row + half; ++r)
            for (size_t c = col - half; c < col + half; ++c) mask[r * w + c] = 255;
    }
    std::vector<Blob> blobs(const BlobOptions &options) const {
        const Picture m{mask.data(), w, h, w}, l{luma.data(), W, H, W};
        return find_blobs(m, m, l, options);
    }
};

BlobOptions halved() {
    BlobOptions options;
    options.scale = 0.5;
    options.margin = 2;
    return options;
}

}  // namespace

TEST(a_square_is_centred_on_its_middle_and_blobs_come_in_raster_order) {
    Scene scene;
    scene.square(20, 16, 2, 200);  // full-resolution columns 36..43, rows 28..35: centre (39.5, 31.5)
    scene.square(8, 6, 3, 10);     // darker than the background: columns 10..21, rows 6..17
    const auto blobs = scene.blobs(halved());
    CHECK(blobs.size() == 2);
    if (blobs.size() != 2) return;
    CHECK(std::abs(blobs[0].x - 15.5) < 1e-12 && std::abs(blobs[0].y - 11.5) < 1e-12);
    CHECK(std::abs(blobs[1].x - 39.5) < 1e-12 && std::abs(blobs[1].y - 31.5) < 1e-12);
    CHECK(blobs[0].area == 144 && blobs[1].area == 64);
}

TEST(the_area_counts_the_mask_not_its_dilation) {
    Scene scene;
    scene.square(16, 12, 2, 200);
    std::vector<uint8_t> joined(scene.mask);
    for (size_t r = 9; r < 15; ++r)
        for (size_t c = 13; c < 19; ++c) joined[r * w + c] = 255;
    const Picture m{scene.mask.data(), w, h, w}, j{joined.data(), w, h, w}, l{scene.luma.data(), W, H, W};
    const auto blobs = find_blobs(m, j, l, halved());
    CHECK(blobs.size() == 1 && blobs[0].area == 64);
}

TEST(small_and_faint_components_are_left_out) {
    Scene scene;
    scene.square(20, 16, 1, 200);  // 16 px^2
    scene.square(8, 6, 2, 51);     // a level off a flat background: under 3 x (no noise + half a level)
    BlobOptions options = halved();
    options.min_area = 20;
    CHECK(scene.blobs(options).empty());
    options.min_area = 4;
    const auto blobs = scene.blobs(options);
    CHECK(blobs.size() == 1 && blobs[0].area == 16);
}

TEST(no_foreground_no_blob) {
    Scene scene;
    CHECK(scene.blobs(halved()).empty());
}

TEST_MAIN()
