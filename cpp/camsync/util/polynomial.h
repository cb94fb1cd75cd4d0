// Univariate polynomials with real coefficients, ascending order: p(x) = c[0] + c[1] x + ... + c[n] x^n.
#pragma once

namespace camsync {

// The highest degree any camsync solver produces (det F(beta) of the 8-point time-shift problem).
constexpr int kMaxPolynomialDegree = 16;

// Horner's rule; inline, because the solvers evaluate short polynomials once per solution.
inline double evaluate_polynomial(const double *c, int degree, double x) {
    double value = c[degree];
    for (int k = degree - 1; k >= 0; --k) value = value * x + c[k];
    return value;
}

// Every real root of p, in increasing order, written to roots (room for `degree` values);
// returns how many. Leading coefficients below 1e-14 of the largest one are dropped (their roots
// are huge and mean nothing here). A zero or non-finite polynomial has none.
//
// Method: one Sturm chain isolates the roots by bisection, then a bracketed Halley iteration
// converges. Roots in [-1, 1] come from p itself, the others from the
// reversed polynomial x^n p(1 / x) on [-1, 1] (the chain read through its reversed members), so
// that every evaluation stays in range and every bracket is short.
int real_roots(const double *c, int degree, double *roots);

// The same roots from the eigenvalues of the companion matrix (Eigen's real Schur form), kept as
// the reference the benchmark compares real_roots with.
int real_roots_companion(const double *c, int degree, double *roots);

enum class RootFinder { kBracketing, kCompanion };

inline int real_roots(const double *c, int degree, double *roots, RootFinder method) {
    return method == RootFinder::kCompanion ? real_roots_companion(c, degree, roots) : real_roots(c, degree, roots);
}

}  // namespace camsync
