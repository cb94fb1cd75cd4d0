#include "camsync/util/normalization.h"

#include <algorithm>
#include <cmath>

namespace camsync {

Matrix3 Normalization::matrix() const {
    Matrix3 T;
    T << scale, 0.0, -scale * center.x(), 0.0, scale, -scale * center.y(), 0.0, 0.0, 1.0;
    return T;
}

bool hartley_normalization(const Eigen::Vector2d *points, int n, Normalization *normalization) {
    *normalization = Normalization();
    if (n <= 0) return false;
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    for (int i = 0; i < n; ++i) center += points[i];
    center /= n;
    double mean_distance = 0.0;
    for (int i = 0; i < n; ++i) mean_distance += (points[i] - center).norm();
    mean_distance /= n;
    // Relative test: a spread below 1e-12 of the coordinates' magnitude is numerically nothing.
    const double magnitude = center.norm() + mean_distance;
    if (!(mean_distance > 1e-12 * magnitude) || !std::isfinite(mean_distance)) return false;
    normalization->center = center;
    normalization->scale = std::sqrt(2.0) / mean_distance;
    return true;
}

Matrix3 denormalize_fundamental(const Matrix3 &Fn, const Normalization &n1, const Normalization &n2) {
    Matrix3 F = n2.matrix().transpose() * Fn * n1.matrix();
    return F / F.norm();
}

Matrix3 denormalize_homography(const Matrix3 &Hn, const Normalization &n1, const Normalization &n2) {
    // T2^-1 maps normalized back to pixels: x = center + x_n / scale.
    Matrix3 T2_inverse;
    T2_inverse << 1.0 / n2.scale, 0.0, n2.center.x(), 0.0, 1.0 / n2.scale, n2.center.y(), 0.0, 0.0, 1.0;
    Matrix3 H = T2_inverse * Hn * n1.matrix();
    return H / H.norm();
}

}  // namespace camsync

namespace camsync {

double velocity_scale(const Eigen::Vector2d *v, int n, const Normalization &normalization) {
    double mean_length = 0.0;
    for (int i = 0; i < n; ++i) mean_length += v[i].norm();
    mean_length *= normalization.scale / std::max(n, 1);
    return (mean_length > 0.0 && std::isfinite(mean_length)) ? mean_length : 1.0;
}

}  // namespace camsync
