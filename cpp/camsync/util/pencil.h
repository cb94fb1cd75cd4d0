// Maximal minors of a linear matrix pencil P(beta) = P0 + beta * P1 as polynomials in beta.
#pragma once

#include <Eigen/Core>

namespace camsync {

// For an R x C pencil (R <= C <= 6), writes for every column k = 0..C-1 the polynomial
//   (-1)^k det(P(beta) without column k)                 (C == R + 1: the null vector of P(beta)),
// or, for C == R, the single polynomial det P(beta). Coefficients ascending, degree R, stride R + 1.
// Laplace expansion row by row over column subsets: exact polynomial arithmetic, no division.
template <int R, int C>
void pencil_minors(const Eigen::Matrix<double, R, C> &P0, const Eigen::Matrix<double, R, C> &P1,
                   double *out) {
    static_assert(R >= 1 && C <= 6 && (C == R || C == R + 1), "square or one extra column");
    constexpr int kMasks = 1 << C, kStride = R + 1;
    constexpr int kBits[64] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4, 1, 2, 2, 3, 2, 3, 3, 4, 2, 3, 3, 4, 3, 4, 4, 5,
                               1, 2, 2, 3, 2, 3, 3, 4, 2, 3, 3, 4, 3, 4, 4, 5, 2, 3, 3, 4, 3, 4, 4, 5, 3, 4, 4, 5, 4, 5, 5, 6};
    double previous[kMasks][kStride], current[kMasks][kStride];
    for (int c = 0; c < C; ++c) {
        previous[1 << c][0] = P0(0, c);
        previous[1 << c][1] = P1(0, c);
    }
    for (int r = 1; r < R; ++r) {
        for (int mask = 0; mask < kMasks; ++mask) {
            if (kBits[mask] != r + 1) continue;
            double *minor = current[mask];
            for (int k = 0; k <= r + 1; ++k) minor[k] = 0.0;
            int position = 0;  // index of column c among the columns of the mask
            for (int c = 0; c < C; ++c) {
                if (!(mask & (1 << c))) continue;
                const double sign = ((r + position) % 2 == 0) ? 1.0 : -1.0;
                const double *sub = previous[mask ^ (1 << c)];  // degree r
                for (int k = 0; k < r + 1; ++k) {
                    minor[k] += sign * P0(r, c) * sub[k];
                    minor[k + 1] += sign * P1(r, c) * sub[k];
                }
                ++position;
            }
        }
        for (int mask = 0; mask < kMasks; ++mask)
            if (kBits[mask] == r + 1)
                for (int k = 0; k <= r + 1; ++k) previous[mask][k] = current[mask][k];
    }
    constexpr int full = kMasks - 1;
    if (C == R) {
        for (int k = 0; k <= R; ++k) out[k] = previous[full][k];
        return;
    }
    for (int c = 0; c < C; ++c) {
        const double sign = (c % 2 == 0) ? 1.0 : -1.0;
        for (int k = 0; k <= R; ++k) out[c * kStride + k] = sign * previous[full ^ (1 << c)][k];
    }
}

}  // namespace camsync
