// Conversions between numpy arrays and the core's types, with the input checks every solver shares.
#pragma once

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "camsync/image/picture.h"
#include "camsync/types.h"

namespace camsync::bindings {

namespace nb = nanobind;

// A C-contiguous float64 array; the Python layer converts other inputs before calling.
using InputArray = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;

// Checks that `array` has shape (n, 2) with finite entries and n >= min_points (exactly
// min_points when exact), raising ValueError naming `name` otherwise, and copies it.
Points2D to_points(const InputArray &array, const char *name, size_t min_points, bool exact);

// Checks that x1, x2 (and v when given) have the same number of rows.
// The finite 3D rows of an (n, 3) array (exactly, or at least, `points` of them), or ValueError naming `name`.
Points3D to_points3d(const InputArray &array, const char *name, size_t points, bool exact);

void check_same_length(const Points2D &x1, const Points2D &x2, const Points2D *v);

// Any uint8 array of two dimensions whose rows are contiguous (a crop of a larger one too).
using PictureArray = nb::ndarray<const uint8_t, nb::ndim<2>, nb::device::cpu>;

// The array seen in place as a Picture, or ValueError "<name>'s rows must be contiguous".
Picture to_picture(const PictureArray &array, const char *name);

// A new numpy array of T of the given shape that owns its (uninitialised) data, with a pointer to
// that data for the core to fill.
template <class T, size_t N>
std::pair<nb::ndarray<nb::numpy, T>, T *> new_array(const size_t (&shape)[N]) {
    size_t count = 1;
    for (const size_t extent : shape) count *= extent;
    T *data = new T[count > 0 ? count : 1];
    nb::capsule owner(data, [](void *p) noexcept { delete[] static_cast<T *>(p); });
    return {nb::ndarray<nb::numpy, T>(data, N, shape, owner), data};
}

// Solutions as numpy arrays: models (k, 3, 3) and betas (k,).
nb::object to_models(const std::vector<Matrix3> &models);
nb::object to_cameras(const std::vector<CameraMatrix> &cameras);  // (k, 3, 4)
nb::object to_betas(const std::vector<double> &betas);
nb::object to_points_array(const Points2D &points);  // (n, 2)
nb::object to_mask(const std::vector<char> &mask);   // (n,) bool

// The value named `name` among `choices`, or ValueError "<what> must be 'a' or 'b', got 'x'"
// ("must be one of 'a', 'b', 'c'" for more choices).
template <class T>
T parse_choice(const std::string &name, const char *what, std::initializer_list<std::pair<const char *, T>> choices) {
    for (const auto &choice : choices)
        if (name == choice.first) return choice.second;
    std::string names;
    size_t k = 0;
    for (const auto &choice : choices) {
        if (k > 0) names += (choices.size() == 2) ? " or " : ", ";
        names += "'" + std::string(choice.first) + "'";
        ++k;
    }
    throw nb::value_error((std::string(what) + " must be " + (choices.size() > 2 ? "one of " : "") + names + ", got '" +
                           name + "'").c_str());
}

}  // namespace camsync::bindings
