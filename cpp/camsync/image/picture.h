// A picture of bytes seen in place: height rows of width bytes, row k at data + k * row_stride
// (a crop of a larger picture, or a decoder's frame with padded rows).
#pragma once

#include <cstddef>
#include <cstdint>

namespace camsync {

struct Picture {
    const uint8_t *data;
    size_t width, height;
    std::ptrdiff_t row_stride;

    const uint8_t *row(size_t k) const { return data + static_cast<std::ptrdiff_t>(k) * row_stride; }
    uint8_t at(size_t k, size_t col) const { return row(k)[col]; }
};

}  // namespace camsync
