#include "camsync/util/symmetric_eigen.h"

#include <Eigen/Eigenvalues>

namespace camsync {

namespace {

template <int N>
void smallest_eigenvalues_of(const double *matrices, size_t n, double *out) {
    using Matrix = Eigen::Matrix<double, N, N, Eigen::RowMajor>;
    Eigen::SelfAdjointEigenSolver<Matrix> solver;
    for (size_t k = 0; k < n; ++k) {
        solver.compute(Eigen::Map<const Matrix>(matrices + N * N * k), Eigen::EigenvaluesOnly);
        out[2 * k] = solver.eigenvalues()(0);
        out[2 * k + 1] = solver.eigenvalues()(1);
    }
}

}  // namespace

bool smallest_eigenvalues(const double *matrices, size_t n, int size, double *out) {
    if (size == 9) smallest_eigenvalues_of<9>(matrices, n, out);
    else if (size == 12) smallest_eigenvalues_of<12>(matrices, n, out);
    else return false;
    return true;
}

}  // namespace camsync
