#include "camsync/util/normalization.h"

#include <algorithm>
#include <cmath>

namespace camsync {

Matrix3 Normalization::matrix() const {
    Matrix3 T;
    T << scale, 0.0, -scale * center.x(), 0.0, scale, -scale * center.y(), 0.0, 0.0, 1.0;
    return T;
}

namespace {

// Centroid of the first n points and the scale that makes their mean distance from it `target`;
// false when they have no spread (relative: below 1e-12 of the coordinates' magnitude).
template <class Vector>
bool mean_distance_scale(const Vector *points, int n, double target, Vector *center, double *scale) {
    if (n <= 0) return false;
    Vector sum = Vector::Zero();
    for (int i = 0; i < n; ++i) sum += points[i];
    sum /= n;
    double mean_distance = 0.0;
    for (int i = 0; i < n; ++i) mean_distance += (points[i] - sum).norm();
    mean_distance /= n;
    const double magnitude = sum.norm() + mean_distance;
    if (!(mean_distance > 1e-12 * magnitude) || !std::isfinite(mean_distance)) return false;
    *center = sum;
    *scale = target / mean_distance;
    return true;
}

}  // namespace

bool hartley_normalization(const Eigen::Vector2d *points, int n, Normalization *normalization) {
    *normalization = Normalization();
    return mean_distance_scale(points, n, std::sqrt(2.0), &normalization->center, &normalization->scale);
}

Eigen::Matrix4d Normalization3D::matrix() const {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() *= scale;
    T.topRightCorner<3, 1>() = -scale * center;
    return T;
}

bool normalization_3d(const Eigen::Vector3d *points, int n, Normalization3D *normalization) {
    *normalization = Normalization3D();
    return mean_distance_scale(points, n, std::sqrt(3.0), &normalization->center, &normalization->scale);
}

namespace {

// M T for T = n.matrix() = [s 0 -s cx; 0 s -s cy; 0 0 1], in closed form (these run once per
// solution of every solver).
Matrix3 times_normalization(const Matrix3 &M, const Normalization &n) {
    Matrix3 R;
    R.col(0) = n.scale * M.col(0);
    R.col(1) = n.scale * M.col(1);
    R.col(2) = M.col(2) - n.scale * (n.center.x() * M.col(0) + n.center.y() * M.col(1));
    return R;
}

}  // namespace

Matrix3 denormalize_fundamental(const Matrix3 &Fn, const Normalization &n1, const Normalization &n2) {
    // T2^T (Fn T1) = ((Fn T1)^T T2)^T.
    return times_normalization(times_normalization(Fn, n1).transpose(), n2).transpose();
}

Matrix3 denormalize_homography(const Matrix3 &Hn, const Normalization &n1, const Normalization &n2) {
    // T2^-1 maps normalized back to pixels: x = center + x_n / scale.
    const Matrix3 G = times_normalization(Hn, n1);
    Matrix3 H;
    H.row(0) = G.row(0) / n2.scale + n2.center.x() * G.row(2);
    H.row(1) = G.row(1) / n2.scale + n2.center.y() * G.row(2);
    H.row(2) = G.row(2);
    return H;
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
