#include "camsync/solvers/f_beta_8pt.h"

#include <Eigen/Dense>
#include <cmath>

#include "camsync/solvers/solutions.h"
#include "camsync/util/normalization.h"
#include "camsync/util/null_vector.h"
#include "camsync/util/pencil.h"
#include "camsync/util/time_shift_system.h"

namespace camsync {
namespace {

// c += scale * a * b for polynomials a (degree DA) and b (degree DB); the degrees are template
// arguments so that the products unroll.
template <int DA, int DB>
void multiply_add(const double *a, const double *b, double scale, double *c) {
    for (int i = 0; i <= DA; ++i)
        for (int j = 0; j <= DB; ++j) c[i + j] += scale * a[i] * b[j];
}

using Vector6 = Eigen::Matrix<double, 6, 1>;

// append_solution, unless the lists already hold (model, beta) to 1e-8 (model up to sign): the
// polish and the near-rank-drop recovery can reach one solution from several roots.
bool append_new_solution(const Matrix3 &model, double beta, std::vector<Matrix3> *models, std::vector<double> *betas) {
    const Matrix3 unit = model / model.norm();
    for (size_t k = 0; k < betas->size(); ++k)
        if (std::abs((*betas)[k] - beta) <= 1e-8 * (1.0 + std::abs(beta)) &&
            std::min(((*models)[k] - unit).norm(), ((*models)[k] + unit).norm()) <= 1e-8)
            return false;
    return append_solution(model, beta, models, betas);
}

// F(beta) straight from the data (g: the unit null vector of P(beta), oriented along
// `orientation`), more accurate than the cofactor polynomials near clustered roots.
Matrix3 fundamental_from_data(const TimeShiftSystem<8> &system, double beta, const Vector6 &orientation) {
    Vector6 g = unit_null_vector<5, 6>(Eigen::Matrix<double, 5, 6>(system.P0 + beta * system.P1));
    if (g.dot(orientation) < 0.0) g = -g;
    return system.fundamental(beta, g);
}

// F at a root of det F(beta). The polynomial's coefficients carry rounding errors that clustered
// roots amplify; where the root's condition number says so, secant steps on det F(beta) evaluated
// from the data (starting from the polynomial's slope) polish it. *unresolved is set where the
// polynomial may lack solutions (recover_near_rank_drop): when even the polished root leaves
// det F clearly nonzero, or when the root's condition number is above 1e10. The second catches
// clusters of solutions a fraction of a frame apart, where the polished root is one of them and
// its neighbours are missing (it fires about 0.03 times per call).
double polish_root(const TimeShiftSystem<8> &system, const double g[6][6], const double h[3][7], const double *det,
                   double beta, Matrix3 *F, bool *unresolved) {
    Vector6 orientation;
    for (int k = 0; k < 6; ++k) orientation(k) = evaluate_polynomial(g[k], 5, beta);
    double slope = 0.0, magnitude = 0.0;
    for (int k = 16; k >= 1; --k) slope = slope * beta + k * det[k];
    for (int k = 16; k >= 0; --k) magnitude = magnitude * std::abs(beta) + std::abs(det[k]);
    *unresolved = false;
    // The root's relative condition number (infinite, or NaN for a zero polynomial, where slope is 0).
    const double condition = magnitude / (std::abs(slope) * std::max(std::abs(beta), 1e-3));
    if (condition < 1e5) {
        *F << orientation(0), orientation(1), orientation(2), orientation(3), orientation(4), orientation(5),
            evaluate_polynomial(h[0], 6, beta), evaluate_polynomial(h[1], 6, beta), evaluate_polynomial(h[2], 6, beta);
        return beta;
    }
    // Secant steps on det F(beta) from the data, starting with the polynomial's slope.
    *F = fundamental_from_data(system, beta, orientation);
    double phi = F->determinant(), residual = std::abs(phi);
    double slope_estimate = slope / std::pow(orientation.norm(), 3);  // det of the unit-norm g rows
    for (int iteration = 0; iteration < 4 && std::abs(slope_estimate) > 0.0; ++iteration) {
        const double next = beta - phi / slope_estimate;
        const Matrix3 F_next = fundamental_from_data(system, next, orientation);
        const double phi_next = F_next.determinant();
        if (!(std::abs(phi_next) < residual)) break;
        if (next != beta) slope_estimate = (phi_next - phi) / (next - beta);
        beta = next;
        *F = F_next;
        phi = phi_next;
        residual = std::abs(phi_next);
    }
    *unresolved = !(residual <= 1e-13 * std::pow(F->norm(), 3)) || condition > 1e10;
    return beta;
}

// Newton's method on the joint system P(beta) g = 0, det F(beta, g) = 0, g . g_start = 1 (seven
// equations in g and beta), which stays well conditioned where the cofactor polynomials are not.
// False when it does not converge to a solution.
bool solve_jointly(const TimeShiftSystem<8> &system, double *beta, Vector6 *g) {
    using Vector7 = Eigen::Matrix<double, 7, 1>;
    const Vector6 g_start = *g;
    for (int iteration = 0; iteration < 12; ++iteration) {
        const Eigen::Matrix<double, 5, 6> P = system.P0 + *beta * system.P1;
        const Matrix3 F = system.fundamental(*beta, *g);
        Matrix3 C;  // cofactors: the gradient of det F in F's entries
        C.row(0) = F.row(1).cross(F.row(2));
        C.row(1) = F.row(2).cross(F.row(0));
        C.row(2) = F.row(0).cross(F.row(1));
        Vector7 r;
        r << P * *g, F.determinant(), g->dot(g_start) - 1.0;
        Vector6 gradient;  // of det F in g, through F's first two rows and the third row they imply
        gradient << C.row(0).transpose(), C.row(1).transpose();
        gradient -= (system.W0 + *beta * system.W1).transpose() * C.row(2).transpose();
        Eigen::Matrix<double, 7, 7> J;
        J << P, system.P1 * *g, gradient.transpose(), -C.row(2).dot(system.W1 * *g), g_start.transpose(), 0.0;
        const Vector7 step = J.partialPivLu().solve(-r);
        if (!step.allFinite()) return false;
        *g += step.head<6>();
        *beta += step(6);
        if (step.norm() <= 1e-14 * (1.0 + std::abs(*beta))) break;
    }
    const Eigen::Matrix<double, 5, 6> P = system.P0 + *beta * system.P1;
    return std::isfinite(*beta) && (P * *g).norm() <= 1e-9 * P.norm() * g->norm();
}

// Where P(beta) is close to rank 4, its cofactors g, and with them det F, nearly vanish: the
// polynomial's roots around such a beta scatter by up to 1e-2 and can miss the solution (most of
// the failures of the polynomial alone). There F is taken from P's two-dimensional near-null space
// as in the 7-point solver (the real roots of a cubic) and refined by solve_jointly. Returns the
// number of solutions added. The near-null space comes from the eigenvectors of P^T P: squaring
// the condition number costs digits that solve_jointly restores, and it is several times cheaper
// than an SVD.
int recover_near_rank_drop(const TimeShiftSystem<8> &system, double beta, std::vector<Matrix3> *models,
                           std::vector<double> *betas) {
    const Eigen::Matrix<double, 5, 6> P = system.P0 + beta * system.P1;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> gram(P.transpose() * P);
    const Vector6 a = gram.eigenvectors().col(1), b = gram.eigenvectors().col(0);
    // det F(beta, b + t (a - b)) = 0 is a cubic in t.
    const Matrix3 Fb = system.fundamental(beta, b), D = system.fundamental(beta, a) - Fb;
    double cubic[4], roots[3];
    pencil_minors<3, 3>(Fb, D, cubic);
    const int n_roots = real_roots(cubic, 3, roots);
    int added = 0;
    for (int k = 0; k < n_roots; ++k) {
        Vector6 g = (b + roots[k] * (a - b)).normalized();
        double root = beta;
        if (solve_jointly(system, &root, &g))
            added += append_new_solution(denormalize_fundamental(system.fundamental(root, g), system.n1, system.n2),
                                         root / system.v_scale, models, betas);
    }
    return added;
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
        multiply_add<5, 5>(g[a], g[3 + b], 1.0, cross[m]);
        multiply_add<5, 5>(g[b], g[3 + a], -1.0, cross[m]);
    }
    double det[17] = {};
    for (int m = 0; m < 3; ++m) multiply_add<6, 10>(h[m], cross[m], 1.0, det);

    double roots[16];
    const int n_roots = real_roots(det, 16, roots, root_finder);
    int n_solutions = 0;
    for (int r = 0; r < n_roots; ++r) {
        Matrix3 Fn;
        bool unresolved = false;
        const double beta = polish_root(system, g, h, det, roots[r], &Fn, &unresolved);
        n_solutions += append_new_solution(denormalize_fundamental(Fn, system.n1, system.n2), beta / system.v_scale,
                                           models, betas);
        if (unresolved) n_solutions += recover_near_rank_drop(system, beta, models, betas);
    }
    return n_solutions;
}

}  // namespace camsync
