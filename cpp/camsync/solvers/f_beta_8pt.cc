#include "camsync/solvers/f_beta_8pt.h"

#include <Eigen/Dense>

#include "camsync/solvers/solutions.h"
#include "camsync/util/normalization.h"
#include "camsync/util/null_vector.h"
#include "camsync/util/pencil.h"
#include "camsync/util/time_shift_system.h"

namespace camsync {
namespace {

// c += scale * a * b for polynomials a (degree da) and b (degree db).
void multiply_add(const double *a, int da, const double *b, int db, double scale, double *c) {
    for (int i = 0; i <= da; ++i)
        for (int j = 0; j <= db; ++j) c[i + j] += scale * a[i] * b[j];
}

using Vector6 = Eigen::Matrix<double, 6, 1>;

// F(beta) straight from the data (g: the unit null vector of P(beta), oriented along
// `orientation`), more accurate than the cofactor polynomials near clustered roots.
Matrix3 fundamental_from_data(const TimeShiftSystem<8> &system, double beta, const Vector6 &orientation) {
    Vector6 g = unit_null_vector<5, 6>(Eigen::Matrix<double, 5, 6>(system.P0 + beta * system.P1));
    if (g.dot(orientation) < 0.0) g = -g;
    return system.fundamental(beta, g);
}

// F at a root of det F(beta). The polynomial's coefficients carry rounding errors that clustered
// roots amplify; where the root's condition number says so, secant steps on det F(beta) evaluated
// from the data (starting from the polynomial's slope) polish it. A root that the computed
// polynomial lacks (most likely turned complex by its rounding) cannot be polished: the remaining
// ~0.15 % failures, mostly at larger shifts; the nearest real root is then 1e-3 to 1e-1 away.
double polish_root(const TimeShiftSystem<8> &system, const double g[6][6], const double h[3][7], const double *det,
                   double beta, Matrix3 *F) {
    Vector6 orientation;
    for (int k = 0; k < 6; ++k) orientation(k) = evaluate_polynomial(g[k], 5, beta);
    double slope = 0.0, magnitude = 0.0;
    for (int k = 16; k >= 1; --k) slope = slope * beta + k * det[k];
    for (int k = 16; k >= 0; --k) magnitude = magnitude * std::abs(beta) + std::abs(det[k]);
    if (magnitude < 1e5 * std::abs(slope) * std::max(std::abs(beta), 1e-3)) {
        *F << orientation(0), orientation(1), orientation(2), orientation(3), orientation(4), orientation(5),
            evaluate_polynomial(h[0], 6, beta), evaluate_polynomial(h[1], 6, beta), evaluate_polynomial(h[2], 6, beta);
        return beta;
    }
    // Secant steps on det F(beta) from the data, starting with the polynomial's slope.
    *F = fundamental_from_data(system, beta, orientation);
    double phi = F->determinant(), residual = std::abs(phi);
    if (!(std::abs(slope) > 0.0)) return beta;
    double slope_estimate = slope / std::pow(orientation.norm(), 3);  // det of the unit-norm g rows
    for (int iteration = 0; iteration < 4; ++iteration) {
        const double next = beta - phi / slope_estimate;
        const Matrix3 F_next = fundamental_from_data(system, next, orientation);
        const double phi_next = F_next.determinant();
        if (!(std::abs(phi_next) < residual)) break;
        if (next != beta) slope_estimate = (phi_next - phi) / (next - beta);
        beta = next;
        *F = F_next;
        phi = phi_next;
        residual = std::abs(phi_next);
        if (!(std::abs(slope_estimate) > 0.0)) break;
    }
    return beta;
}

}  // namespace

int f_beta_8pt(const Points2D &x1, const Points2D &x2, const Points2D &v, std::vector<Matrix3> *models,
               std::vector<double> *betas, RootFinder root_finder) {
    TimeShiftSystem<8> system;  // (P0 + beta P1) g = 0 for F's first two rows g (5x6)
    if (!time_shift_system(x1, x2, v, &system)) return 0;
    const auto &W0 = system.W0, &W1 = system.W1;

    double g[6][6];  // F's first two rows, degree 5 each
    pencil_minors<5, 6>(system.P0, system.P1, &g[0][0]);
    double h[3][7] = {};  // F's third row, degree 6 each
    for (int m = 0; m < 3; ++m)
        for (int k = 0; k < 6; ++k) {
            for (int d = 0; d <= 5; ++d) {
                h[m][d] -= W0(m, k) * g[k][d];
                h[m][d + 1] -= W1(m, k) * g[k][d];
            }
        }
    // det F = row3 . (row1 x row2)
    double cross[3][11] = {};
    for (int m = 0; m < 3; ++m) {
        const int a = (m + 1) % 3, b = (m + 2) % 3;
        multiply_add(g[a], 5, g[3 + b], 5, 1.0, cross[m]);
        multiply_add(g[b], 5, g[3 + a], 5, -1.0, cross[m]);
    }
    double det[17] = {};
    for (int m = 0; m < 3; ++m) multiply_add(h[m], 6, cross[m], 10, 1.0, det);

    double roots[16];
    const int n_roots = real_roots(det, 16, roots, root_finder);
    int n_solutions = 0;
    for (int r = 0; r < n_roots; ++r) {
        Matrix3 Fn;
        const double beta = polish_root(system, g, h, det, roots[r], &Fn);
        n_solutions += append_solution(denormalize_fundamental(Fn, system.n1, system.n2), beta / system.v_scale, models, betas);
    }
    return n_solutions;
}

}  // namespace camsync
