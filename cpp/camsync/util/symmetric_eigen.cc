#include "camsync/util/symmetric_eigen.h"

#include <Eigen/Eigenvalues>

namespace camsync {

void smallest_eigenvalues_9x9(const double *matrices, size_t n, double *out) {
    using Matrix9 = Eigen::Matrix<double, 9, 9, Eigen::RowMajor>;
    Eigen::SelfAdjointEigenSolver<Matrix9> solver;
    for (size_t k = 0; k < n; ++k) {
        solver.compute(Eigen::Map<const Matrix9>(matrices + 81 * k), Eigen::EigenvaluesOnly);
        out[2 * k] = solver.eigenvalues()(0);
        out[2 * k + 1] = solver.eigenvalues()(1);
    }
}

}  // namespace camsync
