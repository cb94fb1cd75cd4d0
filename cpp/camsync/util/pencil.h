// Maximal minors of a linear matrix pencil P(beta) = P0 + beta * P1 as polynomials in beta.
#pragma once

#include <Eigen/Core>
#include <utility>

namespace camsync {
namespace pencil_detail {

// The column subsets of C columns grouped by size, at compile time.
template <int C>
struct ColumnSubsets {
    int count[C + 1] = {};
    int masks[C + 1][20] = {};  // C(6, 3) = 20 is the largest group for C <= 6
    constexpr ColumnSubsets() {
        for (int mask = 1; mask < (1 << C); ++mask) {
            int size = 0;
            for (int c = 0; c < C; ++c) size += (mask >> c) & 1;
            masks[size][count[size]++] = mask;
        }
    }
};

template <int C>
inline constexpr ColumnSubsets<C> kColumnSubsets{};

// Column c's term of the Laplace expansion of rows 0..r on the columns of mask, along row r:
// +-P(beta)(r, c) times the minor of rows 0..r-1 on the other columns (nothing when c is not in
// mask). Everything that depends on the mask is a compile-time constant.
template <int R, int C, int r, int mask, int c>
inline void add_column_term(const Eigen::Matrix<double, R, C> &P0, const Eigen::Matrix<double, R, C> &P1,
                            const double (*minors)[R + 1], double *minor) {
    if constexpr ((mask >> c) & 1) {
        constexpr int position = __builtin_popcount(mask & ((1 << c) - 1));  // c's index in the mask
        constexpr double sign = (r + position) % 2 == 0 ? 1.0 : -1.0;
        const double a = sign * P0(r, c), b = sign * P1(r, c);
        const double *sub = minors[mask ^ (1 << c)];
        for (int k = 0; k <= r; ++k) {
            minor[k] += a * sub[k];
            minor[k + 1] += b * sub[k];
        }
    }
}

// The minor of rows 0..r on subset i of r + 1 columns (degree r + 1) from the minors of rows
// 0..r-1 on its subsets (degree r). Both sit in one table indexed by subset: subsets of size
// r + 1 never overlap those of size r.
template <int R, int C, int r, int i, int... c>
inline void expand_subset(const Eigen::Matrix<double, R, C> &P0, const Eigen::Matrix<double, R, C> &P1,
                          double (*minors)[R + 1], std::integer_sequence<int, c...>) {
    constexpr int mask = kColumnSubsets<C>.masks[r + 1][i];
    double minor[r + 2] = {};
    (add_column_term<R, C, r, mask, c>(P0, P1, minors, minor), ...);
    for (int k = 0; k <= r + 1; ++k) minors[mask][k] = minor[k];
}

// Row r of the expansion for every subset of r + 1 columns, then the rows after it. Unrolled at
// compile time down to the products: with the subsets as constants, the table stays addressed by
// constants and the compiler schedules the whole expansion as straight-line code.
template <int R, int C, int r, int... i>
inline void expand_rows(const Eigen::Matrix<double, R, C> &P0, const Eigen::Matrix<double, R, C> &P1,
                        double (*minors)[R + 1], std::integer_sequence<int, i...>) {
    (expand_subset<R, C, r, i>(P0, P1, minors, std::make_integer_sequence<int, C>{}), ...);
    if constexpr (r + 1 < R)
        expand_rows<R, C, r + 1>(P0, P1, minors,
                                 std::make_integer_sequence<int, kColumnSubsets<C>.count[r + 2]>{});
}

}  // namespace pencil_detail

// For an R x C pencil (R <= C <= 6), writes for every column k = 0..C-1 the polynomial
//   (-1)^k det(P(beta) without column k)                 (C == R + 1: the null vector of P(beta)),
// or, for C == R, the single polynomial det P(beta). Coefficients ascending, degree R, stride R + 1.
// Laplace expansion row by row over column subsets: exact polynomial arithmetic, no division;
// the subsets and loop bounds are compile-time constants, so the expansion unrolls.
template <int R, int C>
void pencil_minors(const Eigen::Matrix<double, R, C> &P0, const Eigen::Matrix<double, R, C> &P1,
                   double *out) {
    static_assert(R >= 1 && C <= 6 && (C == R || C == R + 1), "square or one extra column");
    constexpr int kStride = R + 1;
    double minors[1 << C][kStride];  // indexed by column subset
    for (int c = 0; c < C; ++c) {
        minors[1 << c][0] = P0(0, c);
        minors[1 << c][1] = P1(0, c);
    }
    pencil_detail::expand_rows<R, C, 1>(P0, P1, minors,
                                        std::make_integer_sequence<int, pencil_detail::kColumnSubsets<C>.count[2]>{});
    constexpr int full = (1 << C) - 1;
    if constexpr (C == R) {
        for (int k = 0; k <= R; ++k) out[k] = minors[full][k];
    } else {
        for (int c = 0; c < C; ++c) {
            const double sign = (c % 2 == 0) ? 1.0 : -1.0;
            for (int k = 0; k <= R; ++k) out[c * kStride + k] = sign * minors[full ^ (1 << c)][k];
        }
    }
}

}  // namespace camsync
