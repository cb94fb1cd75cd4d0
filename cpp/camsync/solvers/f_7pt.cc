#include "camsync/solvers/f_7pt.h"

#include <Eigen/Dense>

#include "camsync/solvers/solutions.h"
#include "camsync/util/normalization.h"
#include "camsync/util/pencil.h"
#include "camsync/util/polynomial.h"

namespace camsync {

int f_7pt(const Points2D &x1, const Points2D &x2, std::vector<Matrix3> *models) {
    Normalization n1, n2;
    if (!hartley_normalization(x1.data(), 7, &n1) || !hartley_normalization(x2.data(), 7, &n2)) return 0;
    // Rows of x2^T F x1 = 0 in vec(F) (row-major), as columns of A^T.
    Eigen::Matrix<double, 9, 7> At;
    for (int i = 0; i < 7; ++i) {
        const Eigen::Vector3d a = n1.apply(x1[i]).homogeneous(), b = n2.apply(x2[i]).homogeneous();
        At.col(i) << b(0) * a, b(1) * a, b(2) * a;
    }
    // The last two columns of Q span the null space of A.
    const Eigen::HouseholderQR<Eigen::Matrix<double, 9, 7>> qr(At);
    const Eigen::Matrix<double, 9, 9> Q = qr.householderQ();
    const Matrix3 F1 = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(Q.col(7).data());
    const Matrix3 F2 = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(Q.col(8).data());
    // det(F2 + t (F1 - F2)) = 0 is a cubic in t.
    const Matrix3 D = F1 - F2;
    double cubic[4];
    pencil_minors<3, 3>(F2, D, cubic);
    double roots[3];
    const int n_roots = real_roots(cubic, 3, roots);
    int n_solutions = 0;
    for (int r = 0; r < n_roots; ++r)
        n_solutions += append_solution(denormalize_fundamental(F2 + roots[r] * D, n1, n2), models);
    return n_solutions;
}

}  // namespace camsync
