// A frame's moving objects from its downscaled foreground: the joined mask's 8-connected
// components, each kept when its own foreground covers an area within bounds, its centre refined
// to sub-pixel precision on the full-resolution luma (the centroid of how much the blob's pixels
// differ from the background around it, beyond the noise there).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "camsync/image/picture.h"

namespace camsync {

struct BlobOptions {
    double scale = 1.0;         // the downscaled masks' pixels per full-resolution pixel (<= 1)
    int margin = 4;             // full-resolution px around a component's box where its centre is refined
    double min_area = 4.0;      // bounds on a blob's own foreground, full-resolution px^2
    double max_area = 20000.0;
    double noise_sigmas = 3.0;  // full-resolution pixels count toward a centre beyond this many noise sigmas
};

struct Blob {
    double x, y;  // full-resolution coded pixels, pixel centres at integers
    double area;  // full-resolution px^2
};

// The blobs of `joined` (the foreground `mask` dilated, or the mask itself; both downscaled, of
// one size, nonzero for foreground) in the raster order of their first pixels. A component whose
// area is out of bounds, whose box is under 3 px wide or high, or whose pixels do not stand out of
// the background is left out.
std::vector<Blob> find_blobs(const Picture &mask, const Picture &joined, const Picture &luma,
                             const BlobOptions &options);

}  // namespace camsync
