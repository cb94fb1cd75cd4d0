#include "convert.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace camsync::bindings {

Points2D to_points(const InputArray &array, const char *name, size_t min_points, bool exact) {
    if (array.ndim() != 2 || array.shape(1) != 2)
        throw nb::value_error((std::string(name) + " must have shape (n, 2), got " + std::to_string(array.ndim()) +
                               " dimension(s)" + (array.ndim() == 2 ? " with " + std::to_string(array.shape(1)) + " columns" : ""))
                                  .c_str());
    const size_t n = array.shape(0);
    if (exact ? n != min_points : n < min_points)
        throw nb::value_error((std::string(name) + " needs " + (exact ? "exactly " : "at least ") +
                               std::to_string(min_points) + " points, got " + std::to_string(n))
                                  .c_str());
    Points2D points(n);
    const double *data = array.data();
    for (size_t i = 0; i < n; ++i) {
        if (!std::isfinite(data[2 * i]) || !std::isfinite(data[2 * i + 1]))
            throw nb::value_error((std::string(name) + " has a non-finite value in row " + std::to_string(i)).c_str());
        points[i] = Eigen::Vector2d(data[2 * i], data[2 * i + 1]);
    }
    return points;
}

Points3D to_points3d(const InputArray &array, const char *name, size_t points, bool exact) {
    const size_t n = array.ndim() == 2 ? array.shape(0) : 0;
    if (array.ndim() != 2 || array.shape(1) != 3 || (exact ? n != points : n < points))
        throw nb::value_error((std::string(name) + " must have shape (" + (exact ? "" : "at least ") +
                               std::to_string(points) + ", 3)").c_str());
    Points3D out(n);
    const double *data = array.data();
    for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(data[3 * i + c]))
                throw nb::value_error((std::string(name) + " has a non-finite value in row " + std::to_string(i)).c_str());
        out[i] = Eigen::Vector3d(data[3 * i], data[3 * i + 1], data[3 * i + 2]);
    }
    return out;
}

void check_same_length(const Points2D &x1, const Points2D &x2, const Points2D *v) {
    if (x1.size() != x2.size() || (v && v->size() != x1.size()))
        throw nb::value_error(("x1, x2" + std::string(v ? " and v" : "") + " must have the same number of rows, got " +
                               std::to_string(x1.size()) + ", " + std::to_string(x2.size()) +
                               (v ? ", " + std::to_string(v->size()) : std::string()))
                                  .c_str());
}

namespace {

// A numpy array of T that owns a copy of values (converted to T); count is the product of shape.
template <class T, class Source, size_t N>
nb::object owned_array(const Source *values, size_t count, const size_t (&shape)[N]) {
    auto [array, data] = new_array<T>(shape);
    std::copy(values, values + count, data);
    return nb::cast(array);
}

}  // namespace

nb::object to_models(const std::vector<Matrix3> &models) {
    std::vector<double> values;
    values.reserve(9 * models.size());
    for (const Matrix3 &M : models)
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) values.push_back(M(r, c));
    const size_t shape[3] = {models.size(), 3, 3};
    return owned_array<double>(values.data(), values.size(), shape);
}

nb::object to_cameras(const std::vector<CameraMatrix> &cameras) {
    std::vector<double> values;
    values.reserve(12 * cameras.size());
    for (const CameraMatrix &P : cameras)
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) values.push_back(P(r, c));
    const size_t shape[3] = {cameras.size(), 3, 4};
    return owned_array<double>(values.data(), values.size(), shape);
}

nb::object to_betas(const std::vector<double> &betas) {
    const size_t shape[1] = {betas.size()};
    return owned_array<double>(betas.data(), betas.size(), shape);
}

nb::object to_mask(const std::vector<char> &mask) {
    const size_t shape[1] = {mask.size()};
    return owned_array<bool>(mask.data(), mask.size(), shape);
}

nb::object to_points_array(const Points2D &points) {
    std::vector<double> values;
    values.reserve(2 * points.size());
    for (const auto &p : points) values.insert(values.end(), {p.x(), p.y()});
    const size_t shape[2] = {points.size(), 2};
    return owned_array<double>(values.data(), values.size(), shape);
}

Picture to_picture(const PictureArray &array, const char *name) {
    if (array.stride(1) != 1) throw nb::value_error((std::string(name) + "'s rows must be contiguous").c_str());
    return {array.data(), array.shape(1), array.shape(0), array.stride(0)};
}

}  // namespace camsync::bindings
