#include "camsync/util/polynomial.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace camsync {
namespace {

// Degree after dropping negligible leading coefficients; -1 for a zero or non-finite polynomial.
int effective_degree(const double *c, int degree) {
    double largest = 0.0;
    for (int k = 0; k <= degree; ++k) {
        if (!std::isfinite(c[k])) return -1;
        largest = std::max(largest, std::abs(c[k]));
    }
    if (largest == 0.0) return -1;
    while (degree > 0 && std::abs(c[degree]) <= 1e-14 * largest) --degree;
    return degree;
}

// p and p' at x by Horner's rule.
void evaluate_with_derivative(const double *c, int degree, double x, double *p, double *dp) {
    double value = c[degree], derivative = 0.0;
    for (int k = degree - 1; k >= 0; --k) {
        derivative = derivative * x + value;
        value = value * x + c[k];
    }
    *p = value;
    *dp = derivative;
}

// The root of p in [lo, hi], where p(lo) and p(hi) differ in sign, to relative accuracy
// `tolerance`: Newton steps from the secant point, with a bisection instead whenever a step would
// leave the bracket.
double bracketed_root(const double *c, int degree, double lo, double hi, double p_lo, double p_hi,
                      double tolerance) {
    double x = lo - p_lo * (hi - lo) / (p_hi - p_lo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    for (int iteration = 0; iteration < 200; ++iteration) {
        double p, dp;
        evaluate_with_derivative(c, degree, x, &p, &dp);
        if (p == 0.0) return x;
        if ((p < 0.0) == (p_lo < 0.0)) {
            lo = x;
            p_lo = p;
        } else {
            hi = x;
        }
        double next = x - p / dp;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        const double step = std::abs(next - x);
        x = next;
        if (step <= tolerance * std::abs(x) || hi - lo <= tolerance * std::abs(x)) break;
    }
    return x;
}

// The Sturm chain p, p', -rem(p, p'), ...: the number of its sign changes drops by one at each
// distinct real root. Every member is scaled to a largest coefficient of 1, which keeps the
// remainders in range and leaves the signs alone.
struct SturmChain {
    double coefficients[kMaxPolynomialDegree + 1][kMaxPolynomialDegree + 1];
    int degrees[kMaxPolynomialDegree + 1];
    int length = 0;

    SturmChain(const double *c, int degree) {
        append(c, degree);
        double derivative[kMaxPolynomialDegree];
        for (int k = 1; k <= degree; ++k) derivative[k - 1] = k * c[k];
        append(derivative, degree - 1);
        while (degrees[length - 1] > 0) {
            // remainder of a / b, negated: a = coefficients[length - 2], b = coefficients[length - 1]
            double r[kMaxPolynomialDegree + 1];
            const double *a = coefficients[length - 2], *b = coefficients[length - 1];
            const int da = degrees[length - 2], db = degrees[length - 1];
            for (int k = 0; k <= da; ++k) r[k] = a[k];
            const double inverse_lead = 1.0 / b[db];
            for (int k = da; k >= db; --k) {
                const double q = r[k] * inverse_lead;
                for (int j = 0; j <= db; ++j) r[k - db + j] -= q * b[j];
            }
            int dr = db - 1;
            double largest = 0.0;
            for (int k = 0; k <= dr; ++k) largest = std::max(largest, std::abs(r[k]));
            // A vanishing remainder means a multiple root (b is the gcd): the chain ends here.
            if (!(largest > 1e-13)) break;
            for (int k = 0; k <= dr; ++k) r[k] = -r[k];
            append(r, dr);
        }
    }

    void append(const double *c, int degree) {
        double largest = 0.0;
        for (int k = 0; k <= degree; ++k) largest = std::max(largest, std::abs(c[k]));
        const double inverse = 1.0 / largest;
        for (int k = 0; k <= degree; ++k) coefficients[length][k] = c[k] * inverse;
        degrees[length++] = degree;
    }

    int sign_changes(double x) const {
        int changes = 0;
        bool have_previous = false, previous_negative = false;
        for (int m = 0; m < length; ++m) {
            const double value = evaluate_polynomial(coefficients[m], degrees[m], x);
            if (value == 0.0) continue;
            if (have_previous && (value < 0.0) != previous_negative) ++changes;
            previous_negative = value < 0.0;
            have_previous = true;
        }
        return changes;
    }
};

// The distinct real roots of p in (lo, hi], by bisection until each interval holds one root, then
// a bracketed Newton iteration; at most max_roots of them (rounding can make the sign counts of
// nested intervals inconsistent, and they must never overrun the caller's buffer).
int roots_in_interval(const double *c, int degree, double lo, double hi, double *roots, int max_roots) {
    const SturmChain chain(c, degree);
    struct Interval {
        double lo, hi;
        int changes_lo, changes_hi;
    };
    Interval stack[4 * kMaxPolynomialDegree + 8];
    int top = 0, n_roots = 0;
    stack[top++] = {lo, hi, chain.sign_changes(lo), chain.sign_changes(hi)};
    while (top > 0 && n_roots < max_roots) {
        const Interval interval = stack[--top];
        const int count = interval.changes_lo - interval.changes_hi;
        if (count <= 0) continue;
        if (count == 1) {
            const double p_lo = evaluate_polynomial(c, degree, interval.lo);
            const double p_hi = evaluate_polynomial(c, degree, interval.hi);
            if (p_hi == 0.0) {
                roots[n_roots++] = interval.hi;
            } else if ((p_lo < 0.0) != (p_hi < 0.0)) {
                roots[n_roots++] = bracketed_root(c, degree, interval.lo, interval.hi, p_lo, p_hi, 1e-15);
            }
            continue;
        }
        const double middle = 0.5 * (interval.lo + interval.hi);
        if (interval.hi - interval.lo < 1e-14 || top + 2 > static_cast<int>(sizeof(stack) / sizeof(stack[0]))) {
            roots[n_roots++] = middle;  // a cluster below the resolution of doubles: one root for all
            continue;
        }
        const int changes_middle = chain.sign_changes(middle);
        stack[top++] = {interval.lo, middle, interval.changes_lo, changes_middle};
        stack[top++] = {middle, interval.hi, changes_middle, interval.changes_hi};
    }
    return n_roots;
}

}  // namespace

double evaluate_polynomial(const double *c, int degree, double x) {
    double value = c[degree];
    for (int k = degree - 1; k >= 0; --k) value = value * x + c[k];
    return value;
}

int real_roots(const double *c, int degree, double *roots) {
    degree = effective_degree(c, degree);
    if (degree <= 0) return 0;
    // Roots in [-1, 1] from p, the others as 1 / y for the roots y in (-1, 1) of the reversed
    // polynomial y^n p(1 / y): both searches stay on [-1, 1], where Horner's rule is accurate and
    // brackets are short.
    int n_roots = roots_in_interval(c, degree, -1.0, 1.0, roots, degree);
    double reversed[kMaxPolynomialDegree + 1], inverse_roots[kMaxPolynomialDegree];
    for (int k = 0; k <= degree; ++k) reversed[k] = c[degree - k];
    const int reversed_degree = effective_degree(reversed, degree);
    const int n_inverse = reversed_degree > 0
                              ? roots_in_interval(reversed, reversed_degree, -1.0, 1.0, inverse_roots, reversed_degree)
                              : 0;
    for (int k = 0; k < n_inverse; ++k)
        if (std::abs(inverse_roots[k]) < 1.0 && inverse_roots[k] != 0.0 && n_roots < degree)
            roots[n_roots++] = 1.0 / inverse_roots[k];
    std::sort(roots, roots + n_roots);
    return n_roots;
}

int real_roots_companion(const double *c, int degree, double *roots) {
    degree = effective_degree(c, degree);
    if (degree <= 0) return 0;
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(degree, degree);
    for (int k = 0; k < degree; ++k) companion(0, k) = -c[degree - 1 - k] / c[degree];
    for (int k = 1; k < degree; ++k) companion(k, k - 1) = 1.0;
    Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, false);
    if (solver.info() != Eigen::Success) return 0;
    int n_roots = 0;
    for (int k = 0; k < degree; ++k) {
        const std::complex<double> lambda = solver.eigenvalues()[k];
        if (std::abs(lambda.imag()) <= 1e-8 * (1.0 + std::abs(lambda.real()))) {
            // One Newton step polishes the eigenvalue to the accuracy real_roots reaches.
            double x = lambda.real(), p, dp;
            evaluate_with_derivative(c, degree, x, &p, &dp);
            if (dp != 0.0) x -= p / dp;
            roots[n_roots++] = x;
        }
    }
    std::sort(roots, roots + n_roots);
    return n_roots;
}

}  // namespace camsync
