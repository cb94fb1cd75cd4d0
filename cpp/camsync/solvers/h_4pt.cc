#include "camsync/solvers/h_4pt.h"

#include <Eigen/Dense>

#include "camsync/solvers/solutions.h"
#include "camsync/util/normalization.h"

namespace camsync {

int h_4pt(const Points2D &x1, const Points2D &x2, std::vector<Matrix3> *models) {
    const int n = static_cast<int>(x1.size());
    Normalization n1, n2;
    if (!hartley_normalization(x1.data(), n, &n1) || !hartley_normalization(x2.data(), n, &n2)) return 0;
    Eigen::Matrix<double, 9, 9> AtA = Eigen::Matrix<double, 9, 9>::Zero();
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d a = n1.apply(x1[i]).homogeneous();
        const Eigen::Vector2d b = n2.apply(x2[i]);
        Eigen::Matrix<double, 9, 1> row_x, row_y;  // h1.a - b_x h3.a = 0, h2.a - b_y h3.a = 0
        row_x << a, Eigen::Vector3d::Zero(), -b.x() * a;
        row_y << Eigen::Vector3d::Zero(), a, -b.y() * a;
        AtA.selfadjointView<Eigen::Lower>().rankUpdate(row_x);
        AtA.selfadjointView<Eigen::Lower>().rankUpdate(row_y);
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(AtA.selfadjointView<Eigen::Lower>());
    const Eigen::Matrix<double, 9, 1> h = eig.eigenvectors().col(0);
    const Matrix3 Hn = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(h.data());
    return append_solution(denormalize_homography(Hn, n1, n2), models);
}

}  // namespace camsync
