#include "camsync/solvers/p_beta_6pt.h"

#include <cmath>

#include "camsync/util/generalized_eigen.h"
#include "camsync/util/normalization.h"

namespace camsync {

namespace {
constexpr int kPoints = 6;
}  // namespace

int p_beta_6pt(const Points2D &x, const Points3D &X, const Points3D &V, std::vector<CameraMatrix> *cameras,
               std::vector<double> *shifts) {
    if (x.size() < kPoints || X.size() < kPoints || V.size() < kPoints) return 0;
    Normalization n2;
    Normalization3D n3;
    if (!hartley_normalization(x.data(), kPoints, &n2) || !normalization_3d(X.data(), kPoints, &n3)) return 0;
    double v_scale = 0.0;
    for (int i = 0; i < kPoints; ++i) v_scale += n3.scale * V[i].norm();
    v_scale = v_scale > 0.0 ? v_scale / kPoints : 1.0;
    // Rows r of [x]x (two per point): r^T P [X + dk V; 1] = 0, linear in p = vec(P) row-major.
    Eigen::Matrix<double, 12, 12> A = Eigen::Matrix<double, 12, 12>::Zero(), B = A;
    for (int i = 0; i < kPoints; ++i) {
        const Eigen::Vector2d u = n2.apply(x[i]);
        Eigen::Vector4d point;
        point << n3.apply(X[i]), 1.0;
        Eigen::Vector4d velocity;
        velocity << n3.scale * V[i] / v_scale, 0.0;
        const Eigen::Vector3d rows[2] = {Eigen::Vector3d(0.0, -1.0, u.y()), Eigen::Vector3d(1.0, 0.0, -u.x())};
        for (int r = 0; r < 2; ++r)
            for (int j = 0; j < 3; ++j) {
                A.block<1, 4>(2 * i + r, 4 * j) = rows[r](j) * point.transpose();
                B.block<1, 4>(2 * i + r, 4 * j) = rows[r](j) * velocity.transpose();
            }
    }
    // A p = dk (-B) p.
    const Eigen::Matrix3d T2_inverse = n2.matrix().inverse();
    const Eigen::Matrix4d T3 = n3.matrix();
    int count = 0;
    for (const auto &[dk, p] : real_finite_eigenpairs<12>(A, -B)) {
        const CameraMatrix Pn = Eigen::Map<const Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>(p.data());
        const CameraMatrix P = T2_inverse * Pn * T3;
        const double norm = P.norm(), shift = dk / v_scale;
        if (!(norm > 0.0) || !std::isfinite(norm) || !std::isfinite(shift)) continue;
        cameras->push_back(P / norm);
        shifts->push_back(shift);
        ++count;
    }
    return count;
}

}  // namespace camsync
