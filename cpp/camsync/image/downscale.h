// A frame downscaled for the background: bilinear, each target pixel the blend of the four source
// pixels around its centre (pixel centres aligned, as OpenCV's INTER_LINEAR); it reads two source
// rows a target row, so a frame costs far less than one pass over it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "camsync/image/picture.h"

namespace camsync {

// Writes `picture` downscaled (or resized) to width x height bytes, row-major, into out.
void downscale(const Picture &picture, size_t width, size_t height, uint8_t *out);

}  // namespace camsync
