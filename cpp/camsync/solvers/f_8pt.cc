#include "camsync/solvers/f_8pt.h"

#include <Eigen/Dense>

#include "camsync/solvers/solutions.h"
#include "camsync/util/normalization.h"
#include "camsync/util/rank2.h"

namespace camsync {

int f_8pt(const Points2D &x1, const Points2D &x2, std::vector<Matrix3> *models) {
    const int n = static_cast<int>(x1.size());
    Normalization n1, n2;
    if (!hartley_normalization(x1.data(), n, &n1) || !hartley_normalization(x2.data(), n, &n2)) return 0;
    Eigen::Matrix<double, 9, 9> AtA = Eigen::Matrix<double, 9, 9>::Zero();
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d a = n1.apply(x1[i]).homogeneous(), b = n2.apply(x2[i]).homogeneous();
        Eigen::Matrix<double, 9, 1> row;
        row << b(0) * a, b(1) * a, b(2) * a;
        AtA.selfadjointView<Eigen::Lower>().rankUpdate(row);
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(AtA.selfadjointView<Eigen::Lower>());
    const Eigen::Matrix<double, 9, 1> f = eig.eigenvectors().col(0);
    const Matrix3 Fn = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(f.data());
    return append_solution(denormalize_fundamental(nearest_rank2(Fn), n1, n2), models);
}

}  // namespace camsync
