#include "camsync/solvers/h_beta_5pt.h"

#include <Eigen/Dense>

#include "camsync/solvers/solutions.h"
#include "camsync/util/generalized_eigen.h"
#include "camsync/util/normalization.h"
#include "camsync/util/pencil.h"
#include "camsync/util/polynomial.h"

namespace camsync {
namespace {

double det3(const Eigen::Vector3d &a, const Eigen::Vector3d &b, const Eigen::Vector3d &c) {
    return a.dot(b.cross(c));
}

// Coefficients n with n0 a + n1 b + n2 c + n3 d = 0 (the cofactors of the 3x4 matrix [a b c d]).
Eigen::Vector4d left_null_vector(const Eigen::Vector3d &a, const Eigen::Vector3d &b, const Eigen::Vector3d &c,
                                 const Eigen::Vector3d &d) {
    return Eigen::Vector4d(det3(b, c, d), -det3(a, c, d), det3(a, b, d), -det3(a, b, c));
}

// The problem in normalized coordinates: x homogeneous camera-1 points, u, w camera-2 points and
// scaled velocities, so that the shift solved for is beta * v_scale.
struct NormalizedHomographyProblem {
    Normalization n1, n2;
    double v_scale = 1.0;
    Eigen::Vector3d x[5];
    Eigen::Vector2d u[5], w[5];

    bool set(const Points2D &x1, const Points2D &x2, const Points2D &v) {
        if (!hartley_normalization(x1.data(), 5, &n1) || !hartley_normalization(x2.data(), 5, &n2)) return false;
        v_scale = velocity_scale(v.data(), 5, n2);
        for (int k = 0; k < 5; ++k) {
            x[k] = n1.apply(x1[k]).homogeneous();
            u[k] = n2.apply(x2[k]);
            w[k] = n2.scale * v[k] / v_scale;
        }
        return true;
    }
};

}  // namespace

int h_beta_5pt(const Points2D &x1, const Points2D &x2, const Points2D &v, std::vector<Matrix3> *models,
               std::vector<double> *betas) {
    NormalizedHomographyProblem p;
    if (!p.set(x1, x2, v)) return 0;
    const Eigen::Vector3d *x = p.x;

    // Equations: h1.x_k = (u_k + beta w_k).x * (h3.x_k) for points 1-5 and the same in y with h2 for
    // points 1-4. Combining them with null vectors of the x_k removes h1 and h2.
    const Eigen::Vector4d n = left_null_vector(x[0], x[1], x[2], x[3]);
    const Eigen::Vector4d m = left_null_vector(x[0], x[1], x[2], x[4]);
    const int m_points[4] = {0, 1, 2, 4};
    Eigen::Matrix3d P0 = Eigen::Matrix3d::Zero(), P1 = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 4; ++k) {
        P0.row(0) += n(k) * p.u[k].x() * x[k].transpose();
        P1.row(0) += n(k) * p.w[k].x() * x[k].transpose();
        const int j = m_points[k];
        P0.row(1) += m(k) * p.u[j].x() * x[j].transpose();
        P1.row(1) += m(k) * p.w[j].x() * x[j].transpose();
        P0.row(2) += n(k) * p.u[k].y() * x[k].transpose();
        P1.row(2) += n(k) * p.w[k].y() * x[k].transpose();
    }
    double cubic[4];
    pencil_minors<3, 3>(P0, P1, cubic);
    double roots[3];
    const int n_roots = real_roots(cubic, 3, roots);
    if (n_roots == 0) return 0;

    // H's first two rows from points 1-4 by least squares: X h1 = r_x, X h2 = r_y.
    Eigen::Matrix<double, 4, 3> X;
    for (int k = 0; k < 4; ++k) X.row(k) = x[k].transpose();
    const Eigen::Matrix3d normal = X.transpose() * X;
    if (!(std::abs(normal.determinant()) > 1e-12 * std::pow(normal.trace(), 3))) return 0;
    const Eigen::Matrix<double, 3, 4> solve = normal.inverse() * X.transpose();

    int n_solutions = 0;
    for (int r = 0; r < n_roots; ++r) {
        const Eigen::Matrix3d M = P0 + roots[r] * P1;
        // Null vector of M: the largest cross product of two of its rows.
        Eigen::Vector3d h3 = M.row(0).cross(M.row(1));
        for (const Eigen::Vector3d &candidate : {Eigen::Vector3d(M.row(0).cross(M.row(2))),
                                                Eigen::Vector3d(M.row(1).cross(M.row(2)))})
            if (candidate.squaredNorm() > h3.squaredNorm()) h3 = candidate;
        Eigen::Vector4d rx, ry;
        for (int k = 0; k < 4; ++k) {
            const Eigen::Vector2d shifted = p.u[k] + roots[r] * p.w[k];
            rx(k) = shifted.x() * h3.dot(x[k]);
            ry(k) = shifted.y() * h3.dot(x[k]);
        }
        Matrix3 Hn;
        Hn.row(0) = solve * rx;
        Hn.row(1) = solve * ry;
        Hn.row(2) = h3.transpose();
        n_solutions += append_solution(denormalize_homography(Hn, p.n1, p.n2), roots[r] / p.v_scale, models, betas);
    }
    return n_solutions;
}

int h_beta_5pt_gep(const Points2D &x1, const Points2D &x2, const Points2D &v, std::vector<Matrix3> *models,
                   std::vector<double> *betas) {
    NormalizedHomographyProblem p;
    if (!p.set(x1, x2, v)) return 0;
    // vec(H) row-major; rows: x-equations of points 1-5, y-equations of points 1-4.
    Eigen::Matrix<double, 9, 9> A0 = Eigen::Matrix<double, 9, 9>::Zero(), A1 = A0;
    for (int row = 0; row < 9; ++row) {
        const int k = row < 5 ? row : row - 5, axis = row < 5 ? 0 : 1;
        A0.block<1, 3>(row, 3 * axis) = -p.x[k].transpose();
        A0.block<1, 3>(row, 6) = p.u[k](axis) * p.x[k].transpose();
        A1.block<1, 3>(row, 6) = p.w[k](axis) * p.x[k].transpose();
    }
    // A0 h = beta (-A1) h.
    int n_solutions = 0;
    for (const auto &[beta, h] : real_finite_eigenpairs<9>(A0, -A1)) {
        const Matrix3 Hn = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(h.data());
        n_solutions += append_solution(denormalize_homography(Hn, p.n1, p.n2), beta / p.v_scale, models, betas);
    }
    return n_solutions;
}

}  // namespace camsync
