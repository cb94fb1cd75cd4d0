#include "camsync/solvers/p3p.h"

#include <Eigen/Dense>
#include <cmath>

#include "camsync/util/polynomial.h"

namespace camsync {

namespace {

// The rotation and translation with R X_i + t = Y_i for three point pairs (least squares).
bool rigid_motion(const Eigen::Vector3d X[3], const Eigen::Vector3d Y[3], Pose *pose) {
    const Eigen::Vector3d mx = (X[0] + X[1] + X[2]) / 3.0, my = (Y[0] + Y[1] + Y[2]) / 3.0;
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i) H += (X[i] - mx) * (Y[i] - my).transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    pose->R = svd.matrixV() * D * svd.matrixU().transpose();
    pose->t = my - pose->R * mx;
    return pose->R.allFinite() && pose->t.allFinite();
}

}  // namespace

int p3p(const Eigen::Vector3d bearings[3], const Eigen::Vector3d points[3], std::vector<Pose> *poses) {
    const double a2 = (points[1] - points[2]).squaredNorm(), b2 = (points[0] - points[2]).squaredNorm(),
                 c2 = (points[0] - points[1]).squaredNorm();
    const double scale = a2 + b2 + c2;
    if (!(b2 > 1e-12 * scale) || !(a2 > 1e-12 * scale) || !(c2 > 1e-12 * scale)) return 0;
    // Collinear points: no pose is determined.
    if ((points[1] - points[0]).cross(points[2] - points[0]).squaredNorm() < 1e-12 * scale * scale) return 0;
    const double ca = bearings[1].dot(bearings[2]), cb = bearings[0].dot(bearings[2]), cg = bearings[0].dot(bearings[1]);
    const double q = (a2 - c2) / b2, p = (a2 + c2) / b2;
    // Grunert's quartic in v = s3 / s1, ascending coefficients.
    double c[5];
    c[4] = (q - 1) * (q - 1) - 4 * c2 / b2 * ca * ca;
    c[3] = 4 * (q * (1 - q) * cb - (1 - p) * ca * cg + 2 * c2 / b2 * ca * ca * cb);
    c[2] = 2 * (q * q - 1 + 2 * q * q * cb * cb + 2 * (b2 - c2) / b2 * ca * ca - 4 * p * ca * cb * cg +
                2 * (b2 - a2) / b2 * cg * cg);
    c[1] = 4 * (-q * (1 + q) * cb + 2 * a2 / b2 * cg * cg * cb - (1 - p) * ca * cg);
    c[0] = (1 + q) * (1 + q) - 4 * a2 / b2 * cg * cg;
    double roots[4];
    const int n_roots = real_roots(c, 4, roots);
    int count = 0;
    for (int k = 0; k < n_roots; ++k) {
        const double v = roots[k], denominator = 2 * (cg - v * ca);
        if (std::abs(denominator) < 1e-12) continue;
        const double u = ((q - 1) * v * v - 2 * q * cb * v + 1 + q) / denominator;
        const double s1_squared = b2 / (1 + v * v - 2 * v * cb);
        if (!(s1_squared > 0.0) || !(u > 0.0) || !(v > 0.0)) continue;  // every point in front
        const double s1 = std::sqrt(s1_squared);
        const Eigen::Vector3d camera[3] = {s1 * bearings[0], u * s1 * bearings[1], v * s1 * bearings[2]};
        Pose pose;
        if (!rigid_motion(points, camera, &pose)) continue;
        poses->push_back(pose);
        ++count;
    }
    return count;
}

}  // namespace camsync
