// Bindings of the detector's per-frame steps around the background: the downscaling and the blob finder.
#include "camsync/image/blobs.h"
#include "camsync/image/downscale.h"

#include "convert.h"

namespace camsync::bindings {
namespace {

nb::ndarray<nb::numpy, uint8_t> downscaled(const PictureArray &picture, size_t width, size_t height) {
    if (width == 0 || height == 0) throw nb::value_error("the downscaled size must be positive");
    if (picture.shape(0) == 0 || picture.shape(1) == 0) throw nb::value_error("the picture is empty");
    const Picture source = to_picture(picture, "the picture");
    const size_t shape[2] = {height, width};
    auto [out, data] = new_array<uint8_t>(shape);
    {
        nb::gil_scoped_release release;
        downscale(source, width, height, data);
    }
    return out;
}

nb::tuple find(const PictureArray &mask, const PictureArray &joined, const PictureArray &luma, double scale,
               int margin, double min_area, double max_area, double noise_sigmas) {
    if (mask.shape(0) != joined.shape(0) || mask.shape(1) != joined.shape(1))
        throw nb::value_error("mask and joined differ in size");
    if (!(scale > 0 && scale <= 1)) throw nb::value_error("scale must be in (0, 1]");
    if (margin < 1) throw nb::value_error("margin must be at least 1");
    BlobOptions options{scale, margin, min_area, max_area, noise_sigmas};
    std::vector<Blob> blobs;
    {
        nb::gil_scoped_release release;
        blobs = find_blobs(to_picture(mask, "mask"), to_picture(joined, "joined"), to_picture(luma, "luma"), options);
    }
    const size_t centre_shape[2] = {blobs.size(), 2}, area_shape[1] = {blobs.size()};
    auto [centres, xy] = new_array<double>(centre_shape);
    auto [areas, area] = new_array<double>(area_shape);
    for (size_t k = 0; k < blobs.size(); ++k) {
        xy[2 * k] = blobs[k].x, xy[2 * k + 1] = blobs[k].y;
        area[k] = blobs[k].area;
    }
    return nb::make_tuple(centres, areas);
}

}  // namespace

void bind_image(nb::module_ &m) {
    m.def("downscale", &downscaled, nb::arg("picture"), nb::arg("width"), nb::arg("height"),
          "The (h, w) uint8 picture resized to (height, width) uint8, bilinear, pixel centres aligned (as "
          "OpenCV's INTER_LINEAR), reading only the two source rows and columns around each target pixel.");
    m.def("find_blobs", &find, nb::arg("mask"), nb::arg("joined"), nb::arg("luma"), nb::arg("scale"),
          nb::arg("margin"), nb::arg("min_area"), nb::arg("max_area"), nb::arg("noise_sigmas"),
          "A frame's blobs from its downscaled foreground mask and that mask joined (dilated), both uint8 of one "
          "size at `scale` downscaled px per full-resolution px, and the full-resolution (height, width) uint8 "
          "luma: (centres (n, 2) in full-resolution px, areas (n,) in full-resolution px^2), each 8-connected "
          "component of `joined` whose own foreground covers [min_area, max_area] and whose pixels stand out of "
          "the background around its box (widened by `margin` px) by more than noise_sigmas of its noise, its "
          "centre their centroid weighted by how much.");
}

}  // namespace camsync::bindings
