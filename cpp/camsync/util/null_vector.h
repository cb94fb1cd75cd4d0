// Null vectors of small matrices of full row rank, by Householder reflections.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace camsync {

// The unit vector orthogonal to the first K rows of P (K = C - 1): the last column of Q in
// P[:K]^T = Q R, by K Householder reflections. For a C-column matrix of rank C - 1 whose first
// C - 1 rows are independent this is its null vector. Eigen's HouseholderQR forms all of Q, which
// is several times slower at these sizes.
template <int R, int C>
Eigen::Matrix<double, C, 1> unit_null_vector(const Eigen::Matrix<double, R, C> &P) {
    static_assert(R >= C - 1, "needs C - 1 rows");
    constexpr int K = C - 1;
    // Plain arrays and fixed-length loops: the reflections run on vectors with leading zeros, so
    // every loop unrolls; one square root and one division per reflection (2 / |v|^2 in closed form).
    double a[K][C], v[K][C], tau[K];  // a[j]: row j of P, reduced in place
    for (int j = 0; j < K; ++j)
        for (int i = 0; i < C; ++i) a[j][i] = P(j, i);
    for (int k = 0; k < K; ++k) {
        double norm2 = 0.0;
        for (int i = 0; i < C; ++i) {
            v[k][i] = i < k ? 0.0 : a[k][i];
            norm2 += v[k][i] * v[k][i];
        }
        const double norm = std::sqrt(norm2), head = v[k][k];
        v[k][k] += head >= 0.0 ? norm : -norm;
        tau[k] = norm2 > 0.0 ? 1.0 / (norm2 + std::abs(head) * norm) : 0.0;  // 2 / |v|^2
        for (int j = k + 1; j < K; ++j) {
            double d = 0.0;
            for (int i = 0; i < C; ++i) d += v[k][i] * a[j][i];
            d *= tau[k];
            for (int i = 0; i < C; ++i) a[j][i] -= d * v[k][i];
        }
    }
    Eigen::Matrix<double, C, 1> q = Eigen::Matrix<double, C, 1>::Unit(C - 1);
    for (int k = K - 1; k >= 0; --k) {
        double d = 0.0;
        for (int i = 0; i < C; ++i) d += v[k][i] * q(i);
        d *= tau[k];
        for (int i = 0; i < C; ++i) q(i) -= d * v[k][i];
    }
    return q;
}

}  // namespace camsync
