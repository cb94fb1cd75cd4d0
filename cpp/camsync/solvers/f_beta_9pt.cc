#include "camsync/solvers/f_beta_9pt.h"

#include <Eigen/Dense>

#include "camsync/solvers/solutions.h"
#include "camsync/util/normalization.h"
#include "camsync/util/rank2.h"
#include "camsync/util/null_vector.h"
#include "camsync/util/pencil.h"
#include "camsync/util/polynomial.h"
#include "camsync/util/time_shift_system.h"

namespace camsync {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

// The real eigenvalues beta of (A + beta B) g = 0 as the real roots of det(A + beta B), expanded
// along its last row; the cofactors of that row (degree 5) are the eigenvector at each root.
int characteristic_roots(const Matrix6 &A, const Matrix6 &B, double *eigenvalues, double cofactors[6][6]) {
    using Rows = Eigen::Matrix<double, 5, 6>;
    pencil_minors<5, 6>(Rows(A.topRows<5>()), Rows(B.topRows<5>()), &cofactors[0][0]);
    double determinant[7] = {};
    for (int c = 0; c < 6; ++c)
        for (int k = 0; k <= 5; ++k) {
            determinant[k] += A(5, c) * cofactors[c][k];
            determinant[k + 1] += B(5, c) * cofactors[c][k];
        }
    return real_roots(determinant, 6, eigenvalues);
}

// The same by shift-and-invert: with beta = shift + t, (A + shift B)^-1 B g = mu g, t = -1 / mu.
// The shift is an arbitrary value unlikely to be a solution; a second one covers that case.
int shift_and_invert_eigenvalues(const Matrix6 &A, const Matrix6 &B, double *eigenvalues) {
    for (const double shift : {0.3183098861837907, -0.7071067811865476}) {
        const Eigen::PartialPivLU<Matrix6> lu(A + shift * B);
        if (!(lu.rcond() > 1e-12)) continue;
        const Eigen::EigenSolver<Matrix6> eig(lu.solve(B), false);
        if (eig.info() != Eigen::Success) return 0;
        int n = 0;
        for (int k = 0; k < 6; ++k) {
            const std::complex<double> mu = eig.eigenvalues()(k);
            if (std::abs(mu.imag()) > 1e-8 * std::abs(mu) || std::abs(mu.real()) < 1e-12) continue;
            eigenvalues[n++] = shift - 1.0 / mu.real();
        }
        return n;
    }
    return 0;
}

}  // namespace

int f_beta_9pt(const Points2D &x1, const Points2D &x2, const Points2D &v, std::vector<Matrix3> *models,
               std::vector<double> *betas, bool enforce_rank2, PencilEigenvalues method) {
    TimeShiftSystem<9> system;
    if (!time_shift_system(x1, x2, v, &system)) return 0;
    const Matrix6 &A = system.P0, &B = system.P1;

    double eigenvalues[6], cofactors[6][6];
    const int n_eigenvalues = method == PencilEigenvalues::kCharacteristicPolynomial
                                  ? characteristic_roots(A, B, eigenvalues, cofactors)
                                  : shift_and_invert_eigenvalues(A, B, eigenvalues);
    int n_solutions = 0;
    for (int k = 0; k < n_eigenvalues; ++k) {
        const double beta = eigenvalues[k];
        // The eigenvector: the cofactors of A + beta B along its last row, or its null vector from
        // the data after shift-and-invert (both cheaper than Eigen's eigenvectors).
        Eigen::Matrix<double, 6, 1> g;
        if (method == PencilEigenvalues::kCharacteristicPolynomial) {
            for (int c = 0; c < 6; ++c) g(c) = evaluate_polynomial(cofactors[c], 5, beta);
        } else {
            g = unit_null_vector<6, 6>(Matrix6(A + beta * B));
        }
        Matrix3 Fn = system.fundamental(beta, g);
        if (enforce_rank2) Fn = nearest_rank2(Fn);
        n_solutions += append_solution(denormalize_fundamental(Fn, system.n1, system.n2), beta / system.v_scale, models, betas);
    }
    return n_solutions;
}

}  // namespace camsync
