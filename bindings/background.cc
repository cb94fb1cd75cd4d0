// Bindings of the still camera's mixture background (the detector's per-frame hot path).
#include "camsync/image/background.h"

#include <stdexcept>

#include "convert.h"

namespace camsync::bindings {
namespace {

nb::ndarray<nb::numpy, uint8_t> apply(MixtureBackground &model, const PictureArray &image) {
    if (image.shape(0) != model.height() || image.shape(1) != model.width())
        throw nb::value_error("the picture's size differs from the background's");
    const Picture picture = to_picture(image, "the picture");
    const size_t shape[2] = {model.height(), model.width()};
    auto [mask, data] = new_array<uint8_t>(shape);
    {
        nb::gil_scoped_release release;
        model.apply(picture.data, picture.row_stride, data);
    }
    return mask;
}

}  // namespace

void bind_background(nb::module_ &m) {
    nb::class_<MixtureBackground>(m, "MixtureBackground",
                                  "A still camera's background: per pixel an adaptive mixture of up to three "
                                  "Gaussians on luma (OpenCV MOG2's model).")
        .def(
            "__init__",
            [](MixtureBackground *self, size_t width, size_t height, int history, float var_threshold) {
                BackgroundOptions options;
                options.history = history;
                options.var_threshold = var_threshold;
                try {
                    new (self) MixtureBackground(width, height, options);
                } catch (const std::invalid_argument &error) {
                    throw nb::value_error(error.what());
                }
            },
            nb::arg("width"), nb::arg("height"), nb::arg("history"), nb::arg("var_threshold"))
        .def("apply", &apply, nb::arg("image"),
             "Learns the (height, width) uint8 frame; its foreground mask (255 where no background mode "
             "explains the pixel), the first frame all background.");
}

}  // namespace camsync::bindings
