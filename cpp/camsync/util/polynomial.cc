#include "camsync/util/polynomial.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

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

// An interval (lo, hi] holding one simple root of p: p(lo) and p(hi) differ in sign.
struct Bracket {
    double lo, hi, p_lo, p_hi;
};

// One root's refinement, a step per evaluation of p: Halley steps from the secant point, a
// bisection instead whenever a step would leave the bracket or |p| fails to halve (the steps
// creep on high-degree polynomials far from a root). A root is done when |p| is down to
// its rounding error (|p| <= eps/4 sum |c_k| |x|^k), or when the step is below 1e-8 of x (after
// that last step: the convergence is quadratic or better, so the step after it would be below the
// resolution of doubles and only confirm the root), or when the bracket is below the resolution
// of x.
struct RootRefinement {
    double lo, hi, p_lo, x, previous_residual;

    static RootRefinement start(const Bracket &b) {
        double x = b.lo - b.p_lo * (b.hi - b.lo) / (b.p_hi - b.p_lo);
        if (!(x > b.lo && x < b.hi)) x = 0.5 * (b.lo + b.hi);
        return {b.lo, b.hi, b.p_lo, x, std::numeric_limits<double>::infinity()};
    }

    // Moves x on from p(x), p'(x), p''(x) / 2 and the rounding bound sum |c_k| |x|^k; true when x
    // is the root. The step is Halley's, x - p p' / (p'^2 - p p'' / 2): cubic convergence, about
    // one evaluation fewer per root than Newton's, for one more multiply-add per Horner step.
    bool step(double p, double derivative, double half_second, double bound) {
        constexpr double kEpsilon = 2.220446049250313e-16;
        const bool below = (p < 0.0) == (p_lo < 0.0);
        lo = below ? x : lo;
        p_lo = below ? p : p_lo;
        hi = below ? hi : x;
        const double halley = x - p * derivative / (derivative * derivative - p * half_second);
        const double middle = 0.5 * (lo + hi);
        const bool inside = halley > lo && halley < hi;
        const double scale = std::max(std::abs(x), 1e-2);
        if (p == 0.0 || std::abs(p) <= 0.25 * kEpsilon * bound || std::abs(halley - x) <= 1e-8 * scale) {
            x = (p != 0.0 && inside) ? halley : x;
            return true;
        }
        const double next = (inside && std::abs(p) <= 0.5 * previous_residual) ? halley : middle;
        const bool finished = std::abs(next - x) <= 1e-15 * scale || hi - lo <= 1e-15 * scale;
        previous_residual = std::abs(p);
        x = next;
        return finished;
    }
};

// Refines the root in every bracket to the accuracy of double arithmetic. For high degrees all
// brackets advance in lockstep, so that their Horner passes interleave instead of waiting on each
// other's multiply latency; for low degrees that bookkeeping costs more than the latency it hides.
void refine_roots(const double *c, int degree, const Bracket *brackets, int n, double *roots) {
    constexpr int kMaxIterations = 100;
    if (degree <= 7) {
        for (int r = 0; r < n; ++r) {
            RootRefinement root = RootRefinement::start(brackets[r]);
            for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
                // p, p', p'' / 2 and the rounding bound by one Horner pass (the lockstep loop below,
                // for one x).
                double value = c[degree], derivative = 0.0, half_second = 0.0, bound = std::abs(c[degree]);
                for (int k = degree - 1; k >= 0; --k) {
                    half_second = half_second * root.x + derivative;
                    derivative = derivative * root.x + value;
                    value = value * root.x + c[k];
                    bound = bound * std::abs(root.x) + std::abs(c[k]);
                }
                if (root.step(value, derivative, half_second, bound)) break;
            }
            roots[r] = root.x;
        }
        return;
    }
    // Slots 0..active-1 hold the brackets still refining; a finished one is replaced by the last.
    RootRefinement refining[kMaxPolynomialDegree];
    int root_index[kMaxPolynomialDegree];
    for (int r = 0; r < n; ++r) {
        refining[r] = RootRefinement::start(brackets[r]);
        root_index[r] = r;
    }
    int active = n;
    for (int iteration = 0; iteration < kMaxIterations && active > 0; ++iteration) {
        double x[kMaxPolynomialDegree], value[kMaxPolynomialDegree], derivative[kMaxPolynomialDegree];
        double bound[kMaxPolynomialDegree], half_second[kMaxPolynomialDegree];
        for (int r = 0; r < active; ++r) {
            x[r] = refining[r].x;
            value[r] = c[degree];
            derivative[r] = 0.0;
            half_second[r] = 0.0;
            bound[r] = std::abs(c[degree]);
        }
        for (int k = degree - 1; k >= 0; --k)
            for (int r = 0; r < active; ++r) {
                half_second[r] = half_second[r] * x[r] + derivative[r];
                derivative[r] = derivative[r] * x[r] + value[r];
                value[r] = value[r] * x[r] + c[k];
                bound[r] = bound[r] * std::abs(x[r]) + std::abs(c[k]);
            }
        for (int r = active - 1; r >= 0; --r) {
            if (!refining[r].step(value[r], derivative[r], half_second[r], bound[r])) continue;
            roots[root_index[r]] = refining[r].x;
            --active;
            refining[r] = refining[active];
            root_index[r] = root_index[active];
        }
    }
    for (int r = 0; r < active; ++r) roots[root_index[r]] = refining[r].x;
}

// The Sturm chain p_0 = p, p_1 = p', p_{k+1} = -rem(p_{k-1}, p_k): the number of its sign
// changes drops by one at each distinct real root. Every member is scaled to a largest
// coefficient of 1, which keeps the remainders in range and leaves the signs alone. Coefficients
// are stored by power, so that one Horner pass evaluates all members at once (the members are
// independent: the pass runs at the speed of one polynomial, not of seventeen). kMembers is the
// room for the degree + 1 members, a fixed even size so that the pass vectorizes; a chain sized
// to the degree keeps the cubics and sextics of the other solvers from paying for degree 16.
//
// Member m has degree n - m (n = deg p). Outside [-1, 1] the chain is read through its reversed
// members y^(n-m) p_m(1 / y) at y = 1 / x, which have the signs of p_m(x) up to the sign of
// y^(n-m): |y| <= 1 keeps every evaluation in range, and one chain counts the roots on the whole
// line, consistently.
template <int kMembers>
struct SturmChain {
    double by_power[kMembers][kMembers];  // rows 0..degree: a member's powers above its degree are 0
    double reversed_by_power[kMembers][kMembers];
    double odd_sign[kMembers];  // -1 for the members of odd degree: the sign of y^(n-m) for y < 0
    int degree, length = 0;

    SturmChain(const double *c, int degree_of_p) : degree(degree_of_p) {
        for (int k = 0; k <= degree; ++k)
            for (int m = 0; m < kMembers; ++m) by_power[k][m] = reversed_by_power[k][m] = 0.0;
        double buffers[2][kMaxPolynomialDegree + 1];
        double *previous = buffers[0], *current = buffers[1];
        for (int k = 0; k <= degree; ++k) previous[k] = c[k];
        append(previous, degree);
        for (int k = 1; k <= degree; ++k) current[k - 1] = k * previous[k];
        append(current, degree - 1);
        int d_previous = degree, d_current = degree - 1;
        while (d_current > 0) {
            // previous := remainder of previous / current, then the pair moves on to (current, -remainder)
            const double inverse_lead = 1.0 / current[d_current];
            for (int k = d_previous; k >= d_current; --k) {
                const double q = previous[k] * inverse_lead;
                for (int j = 0; j < d_current; ++j) previous[k - d_current + j] -= q * current[j];
            }
            const int d_remainder = d_current - 1;
            double largest = 0.0;
            for (int k = 0; k <= d_remainder; ++k) largest = std::max(largest, std::abs(previous[k]));
            // A vanishing remainder means a multiple root (current is the gcd): the chain ends here.
            if (!(largest > 1e-13)) break;
            for (int k = 0; k <= d_remainder; ++k) previous[k] = -previous[k];
            append(previous, d_remainder);
            std::swap(previous, current);
            d_previous = d_current;
            d_current = d_remainder;
        }
        for (int m = 0; m < kMembers; ++m) odd_sign[m] = (degree - m) % 2 == 1 ? -1.0 : 1.0;
    }

    // Appends the member c (degree d) scaled to a largest coefficient of 1, and scales c alike.
    void append(double *c, int d) {
        double largest = 0.0;
        for (int k = 0; k <= d; ++k) largest = std::max(largest, std::abs(c[k]));
        const double inverse = 1.0 / largest;
        for (int k = 0; k <= d; ++k) {
            c[k] *= inverse;
            by_power[k][length] = c[k];
            reversed_by_power[d - k][length] = c[k];
        }
        ++length;
    }

    // The number of sign changes along the chain at x (zeros skipped), and p(x).
    int sign_changes(double x, double *p) const {
        double values[kMembers];
        evaluate(by_power, x, values);
        *p = values[0];
        return count_changes(values);
    }

    // The number of sign changes along the chain at x = 1 / y, for y in [-1, 0) (negative) or
    // (0, 1]; y = 0 stands for x = -infinity or +infinity. Also y^n p(1 / y).
    int sign_changes_reversed(double y, bool negative, double *reversed_p) const {
        double values[kMembers];
        evaluate(reversed_by_power, y, values);
        *reversed_p = values[0];
        return count_reversed_changes(values, negative);
    }

    // The same at y = 0: x = -infinity (negative) or +infinity, where the reversed members are
    // the leading coefficients.
    int sign_changes_at_infinity(bool negative) const {
        double values[kMembers];
        for (int m = 0; m < kMembers; ++m) values[m] = reversed_by_power[0][m];
        return count_reversed_changes(values, negative);
    }

  private:
    // Sign changes of the chain from its reversed members' values: for y < 0 the members of odd
    // degree change sign (y^(n-m) < 0).
    int count_reversed_changes(double *values, bool negative) const {
        if (negative)
            for (int m = 0; m < kMembers; ++m) values[m] *= odd_sign[m];
        return count_changes(values);
    }

    void evaluate(const double (&table)[kMembers][kMembers], double x, double *values) const {
        // Fully unrolled over the members, so that the values stay in registers through the pass.
#pragma GCC unroll 32
        for (int m = 0; m < kMembers; ++m) values[m] = table[degree][m];
        for (int k = degree - 1; k >= 0; --k)
#pragma GCC unroll 32
            for (int m = 0; m < kMembers; ++m) values[m] = values[m] * x + table[k][m];
    }

    int count_changes(const double *values) const {
        // A branch-free count when no member vanishes (the usual case); zeros are skipped otherwise.
        int changes = 0;
        bool any_zero = false;
        for (int m = 0; m < length; ++m) any_zero |= values[m] == 0.0;
        if (!any_zero) {
            for (int m = 1; m < length; ++m) changes += (values[m] < 0.0) != (values[m - 1] < 0.0);
            return changes;
        }
        double last = 0.0;
        for (int m = 0; m < length; ++m) {
            if (values[m] == 0.0) continue;
            if (last != 0.0 && (values[m] < 0.0) != (last < 0.0)) ++changes;
            last = values[m];
        }
        return changes;
    }
};

// An interval of the search with the chain's sign changes and the polynomial's value at its ends.
struct Interval {
    double lo, hi, p_lo, p_hi;
    int changes_lo, changes_hi;
};

// Bisects the interval until each part holds one distinct real root of the polynomial that
// sign_changes(t, &p) evaluates: a bracket for each, or the root itself when it is hit exactly.
// The roots in (lo, hi] are changes_lo - changes_hi, or the opposite when `decreasing` (the
// reversed chain, where x = 1 / y runs backwards). At most max_roots of them: rounding can make
// the counts of nested intervals inconsistent, and they must never overrun the caller's buffer.
template <class SignChanges>
void isolate(const SignChanges &sign_changes, const Interval &initial, bool decreasing, int max_roots,
             double *roots, int *n_roots, Bracket *brackets, int *n_brackets) {
    Interval stack[4 * kMaxPolynomialDegree + 8];
    int top = 0;
    stack[top++] = initial;
    while (top > 0 && *n_roots + *n_brackets < max_roots) {
        const Interval interval = stack[--top];
        const int difference = interval.changes_lo - interval.changes_hi;
        const int count = decreasing ? -difference : difference;
        if (count <= 0) continue;
        if (count == 1) {
            if (interval.p_hi == 0.0) {
                roots[(*n_roots)++] = interval.hi;
            } else if ((interval.p_lo < 0.0) != (interval.p_hi < 0.0)) {
                brackets[(*n_brackets)++] = {interval.lo, interval.hi, interval.p_lo, interval.p_hi};
            }
            continue;
        }
        const double middle = 0.5 * (interval.lo + interval.hi);
        if (interval.hi - interval.lo < 1e-14 || top + 2 > static_cast<int>(sizeof(stack) / sizeof(stack[0]))) {
            roots[(*n_roots)++] = middle;  // a cluster below the resolution of doubles: one root for all
            continue;
        }
        double p_middle;
        const int changes_middle = sign_changes(middle, &p_middle);
        stack[top++] = {interval.lo, middle, interval.p_lo, p_middle, interval.changes_lo, changes_middle};
        stack[top++] = {middle, interval.hi, p_middle, interval.p_hi, changes_middle, interval.changes_hi};
    }
}

// Every distinct real root of p (degree n, leading coefficient nonzero), unsorted: those in
// (-1, 1] from p, the others as 1 / y for the roots y in [-1, 0) and (0, 1) of the reversed
// polynomial y^n p(1 / y). Both searches stay on [-1, 1], where Horner's rule is accurate and
// brackets are short.
template <int kMembers>
int chain_roots(const double *c, int degree, double *roots) {
    const SturmChain<kMembers> chain(c, degree);
    double p_minus, p_plus, reversed_at_zero = c[degree];
    const int changes_minus = chain.sign_changes(-1.0, &p_minus), changes_plus = chain.sign_changes(1.0, &p_plus);
    Bracket brackets[kMaxPolynomialDegree];
    int n_roots = 0, n_brackets = 0;
    isolate([&](double x, double *p) { return chain.sign_changes(x, p); },
            Interval{-1.0, 1.0, p_minus, p_plus, changes_minus, changes_plus}, false, degree, roots, &n_roots,
            brackets, &n_brackets);
    refine_roots(c, degree, brackets, n_brackets, roots + n_roots);
    n_roots += n_brackets;

    double reversed[kMaxPolynomialDegree + 1], inverse_roots[kMaxPolynomialDegree];
    for (int k = 0; k <= degree; ++k) reversed[k] = c[degree - k];
    int n_inverse = 0;
    n_brackets = 0;
    const int at_minus_infinity = chain.sign_changes_at_infinity(true);
    const int at_plus_infinity = chain.sign_changes_at_infinity(false);
    const double reversed_at_minus_one = degree % 2 == 0 ? p_minus : -p_minus;  // (-1)^n p(-1)
    isolate([&](double y, double *p) { return chain.sign_changes_reversed(y, true, p); },
            Interval{-1.0, -0.0, reversed_at_minus_one, reversed_at_zero, changes_minus, at_minus_infinity}, true,
            degree - n_roots, inverse_roots, &n_inverse, brackets, &n_brackets);
    isolate([&](double y, double *p) { return chain.sign_changes_reversed(y, false, p); },
            Interval{0.0, 1.0, reversed_at_zero, p_plus, at_plus_infinity, changes_plus}, true,
            degree - n_roots, inverse_roots, &n_inverse, brackets, &n_brackets);
    refine_roots(reversed, degree, brackets, n_brackets, inverse_roots + n_inverse);
    n_inverse += n_brackets;
    for (int k = 0; k < n_inverse; ++k)
        if (std::abs(inverse_roots[k]) < 1.0 && inverse_roots[k] != 0.0 && n_roots < degree)
            roots[n_roots++] = 1.0 / inverse_roots[k];
    return n_roots;
}

}  // namespace

int real_roots(const double *c, int degree, double *roots) {
    degree = effective_degree(c, degree);
    if (degree <= 0) return 0;
    const int n_roots = degree <= 3   ? chain_roots<4>(c, degree, roots)
                        : degree <= 7 ? chain_roots<8>(c, degree, roots)
                                      : chain_roots<kMaxPolynomialDegree + 2>(c, degree, roots);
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
            double x = lambda.real(), p = c[degree], dp = 0.0;
            for (int j = degree - 1; j >= 0; --j) {
                dp = dp * x + p;
                p = p * x + c[j];
            }
            if (dp != 0.0) x -= p / dp;
            roots[n_roots++] = x;
        }
    }
    std::sort(roots, roots + n_roots);
    return n_roots;
}

}  // namespace camsync
