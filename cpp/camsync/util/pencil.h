// Maximal minors of a linear matrix pencil P(beta) = P0 + beta * P1 as polynomials in beta.
#pragma once

#include <Eigen/Core>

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

// Row r of the Laplace expansion: for every subset of r + 1 columns, the minor of rows 0..r on
// those columns (degree r + 1) from the minors of rows 0..r-1 (degree r) on its subsets. Both sit
// in one table indexed by subset: subsets of size r + 1 never overlap those of size r.
template <int R, int C, int r>
inline void expand_row(const Eigen::Matrix<double, R, C> &P0, const Eigen::Matrix<double, R, C> &P1,
                       double (*minors)[R + 1]) {
    constexpr ColumnSubsets<C> subsets{};
    for (int i = 0; i < subsets.count[r + 1]; ++i) {
        const int mask = subsets.masks[r + 1][i];
        double minor[r + 2] = {};
        int position = 0;  // index of column c among the columns of the mask
        for (int c = 0; c < C; ++c) {
            if (!(mask & (1 << c))) continue;
            const double sign = ((r + position) % 2 == 0) ? 1.0 : -1.0;
            const double a = sign * P0(r, c), b = sign * P1(r, c);
            const double *sub = minors[mask ^ (1 << c)];
            for (int k = 0; k <= r; ++k) {
                minor[k] += a * sub[k];
                minor[k + 1] += b * sub[k];
            }
            ++position;
        }
        for (int k = 0; k <= r + 1; ++k) minors[mask][k] = minor[k];
    }
}

template <int R, int C, int r>
inline void expand_rows(const Eigen::Matrix<double, R, C> &P0, const Eigen::Matrix<double, R, C> &P1,
                        double (*minors)[R + 1]) {
    if constexpr (r < R) {
        expand_row<R, C, r>(P0, P1, minors);
        expand_rows<R, C, r + 1>(P0, P1, minors);
    }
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
    pencil_detail::expand_rows<R, C, 1>(P0, P1, minors);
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
