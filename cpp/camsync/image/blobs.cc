#include "camsync/image/blobs.h"

#include <algorithm>
#include <cmath>

namespace camsync {
namespace {

struct Component {
    size_t left, top, right, bottom;  // its box in the labelling, right and bottom past the end
    size_t own = 0;                   // its pixels that are foreground in the mask itself
};

// The 8-connected components of the joined mask inside the box of its foreground (most frames
// have little), labelled 1, 2, ... in the raster order of their first pixels.
struct Labelling {
    size_t x0 = 0, y0 = 0, width = 0, height = 0;  // the box, in downscaled pixels
    std::vector<int> labels;                       // 0: background; row-major over the box
    std::vector<Component> components;             // component k has label k + 1

    int at(size_t row, size_t col) const { return labels[row * width + col]; }
};

bool any_set(const uint8_t *row, size_t width) {
    uint8_t any = 0;
    for (size_t c = 0; c < width; ++c) any |= row[c];  // a vector loop: no early exit
    return any != 0;
}

bool foreground_box(const Picture &joined, Labelling &out) {
    size_t left = joined.width, right = 0, top = joined.height, bottom = 0;
    for (size_t r = 0; r < joined.height; ++r) {
        const uint8_t *row = joined.row(r);
        if (!any_set(row, joined.width)) continue;
        top = std::min(top, r), bottom = r + 1;
        size_t first = 0, last = joined.width;
        while (row[first] == 0) ++first;
        while (row[last - 1] == 0) --last;
        left = std::min(left, first), right = std::max(right, last);
    }
    if (right == 0) return false;
    out.x0 = left, out.y0 = top, out.width = right - left, out.height = bottom - top;
    return true;
}

// Labels the component of (row, col) of the box by a flood fill.
void fill(const Picture &joined, const Picture &mask, size_t row, size_t col, Labelling &out,
          std::vector<size_t> &stack) {
    const int label = static_cast<int>(out.components.size()) + 1;
    Component component{col, row, col + 1, row + 1};
    out.labels[row * out.width + col] = label;
    stack.assign(1, row * out.width + col);
    while (!stack.empty()) {
        const size_t r = stack.back() / out.width, c = stack.back() % out.width;
        stack.pop_back();
        component.left = std::min(component.left, c), component.right = std::max(component.right, c + 1);
        component.top = std::min(component.top, r), component.bottom = std::max(component.bottom, r + 1);
        component.own += mask.at(out.y0 + r, out.x0 + c) != 0;
        for (size_t nr = r > 0 ? r - 1 : 0; nr <= std::min(r + 1, out.height - 1); ++nr)
            for (size_t nc = c > 0 ? c - 1 : 0; nc <= std::min(c + 1, out.width - 1); ++nc) {
                int &neighbour = out.labels[nr * out.width + nc];
                if (neighbour == 0 && joined.at(out.y0 + nr, out.x0 + nc) != 0) {
                    neighbour = label;
                    stack.push_back(nr * out.width + nc);
                }
            }
    }
    out.components.push_back(component);
}

Labelling components(const Picture &mask, const Picture &joined) {
    Labelling out;
    if (!foreground_box(joined, out)) return out;
    out.labels.assign(out.width * out.height, 0);
    std::vector<size_t> stack;
    for (size_t r = 0; r < out.height; ++r)
        for (size_t c = 0; c < out.width; ++c)
            if (out.at(r, c) == 0 && joined.at(out.y0 + r, out.x0 + c) != 0) fill(joined, mask, r, c, out, stack);
    return out;
}

// The upper median (the middle value of an odd count), reordering `values`.
float upper_median(std::vector<float> &values) {
    const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
    std::nth_element(values.begin(), middle, values.end());
    return *middle;
}

struct Box {
    size_t x0, y0, x1, y1;  // full-resolution pixels, x1 and y1 past the end
};

// A component's full-resolution box, with the margin, inside the frame.
Box full_box(const Labelling &labelling, const Component &component, const Picture &luma, const BlobOptions &o) {
    const double s = o.scale;
    const auto low = [&](size_t small) { return static_cast<size_t>(std::max(0.0, std::floor(small / s) - o.margin)); };
    const auto high = [&](size_t small, size_t limit) {
        return static_cast<size_t>(std::min(static_cast<double>(limit), std::ceil(small / s) + o.margin));
    };
    return {low(labelling.x0 + component.left), low(labelling.y0 + component.top),
            high(labelling.x0 + component.right, luma.width), high(labelling.y0 + component.bottom, luma.height)};
}

// The background level and the noise sigma (robust: median and scaled MAD, plus half a level) of
// the box's border.
std::pair<float, float> border_level(const Picture &luma, const Box &b) {
    std::vector<float> ring;
    ring.reserve(2 * (b.x1 - b.x0 + b.y1 - b.y0));
    for (size_t c = b.x0; c < b.x1; ++c) ring.push_back(luma.at(b.y0, c));
    for (size_t c = b.x0; c < b.x1; ++c) ring.push_back(luma.at(b.y1 - 1, c));
    for (size_t r = b.y0 + 1; r + 1 < b.y1; ++r) ring.push_back(luma.at(r, b.x0)), ring.push_back(luma.at(r, b.x1 - 1));
    const float level = upper_median(ring);
    for (float &value : ring) value = std::abs(value - level);
    return {level, 1.4826f * upper_median(ring) + 0.5f};
}

// The component's full-resolution pixels (row, col) are those whose centres fall on its
// downscaled pixels; the centroid of their luma's difference from the border's level beyond
// noise_sigmas of its noise, or false where none stands out.
bool refined_centre(const Picture &luma, const Labelling &labelling, int label, const Box &b, const BlobOptions &o,
                    Blob &blob) {
    if (b.x1 < b.x0 + 3 || b.y1 < b.y0 + 3) return false;  // also a box past a luma smaller than the masks say
    const auto [level, noise] = border_level(luma, b);
    const float floor_level = static_cast<float>(o.noise_sigmas) * noise;
    const auto small = [&](size_t full, size_t origin) {
        return static_cast<long>((full + 0.5) * o.scale) - static_cast<long>(origin);
    };
    std::vector<long> cols(b.x1 - b.x0);
    for (size_t c = b.x0; c < b.x1; ++c) cols[c - b.x0] = small(c, labelling.x0);
    double m00 = 0, m10 = 0, m01 = 0;
    for (size_t r = b.y0; r < b.y1; ++r) {
        const long row = small(r, labelling.y0);
        if (row < 0 || row >= static_cast<long>(labelling.height)) continue;
        for (size_t c = b.x0; c < b.x1; ++c) {
            const long col = cols[c - b.x0];
            if (col < 0 || col >= static_cast<long>(labelling.width) || labelling.at(row, col) != label) continue;
            const float weight = std::abs(luma.at(r, c) - level) - floor_level;
            if (weight <= 0) continue;
            m00 += weight, m10 += weight * (c - b.x0), m01 += weight * (r - b.y0);
        }
    }
    if (!(m00 > 0)) return false;
    blob.x = b.x0 + m10 / m00, blob.y = b.y0 + m01 / m00;
    return true;
}

}  // namespace

std::vector<Blob> find_blobs(const Picture &mask, const Picture &joined, const Picture &luma,
                             const BlobOptions &options) {
    const Labelling labelling = components(mask, joined);
    std::vector<Blob> blobs;
    for (size_t k = 0; k < labelling.components.size(); ++k) {
        const Component &component = labelling.components[k];
        Blob blob{0, 0, component.own / (options.scale * options.scale)};
        if (!(options.min_area <= blob.area && blob.area <= options.max_area)) continue;
        const Box box = full_box(labelling, component, luma, options);
        if (refined_centre(luma, labelling, static_cast<int>(k) + 1, box, options, blob)) blobs.push_back(blob);
    }
    return blobs;
}

}  // namespace camsync
