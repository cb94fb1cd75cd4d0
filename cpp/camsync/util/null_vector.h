// Null vectors of small matrices of full row rank, by Householder reflections.
#pragma once

#include <Eigen/Core>

namespace camsync {

// The unit vector orthogonal to the first K rows of P (K = C - 1): the last column of Q in
// P[:K]^T = Q R, by K Householder reflections. For a C-column matrix of rank C - 1 whose first
// C - 1 rows are independent this is its null vector. Eigen's HouseholderQR forms all of Q, which
// is several times slower at these sizes.
template <int R, int C>
Eigen::Matrix<double, C, 1> unit_null_vector(const Eigen::Matrix<double, R, C> &P) {
    static_assert(R >= C - 1, "needs C - 1 rows");
    constexpr int K = C - 1;
    using Vector = Eigen::Matrix<double, C, 1>;
    Eigen::Matrix<double, C, K> A = P.template topRows<K>().transpose();
    Vector reflectors[K];
    for (int k = 0; k < K; ++k) {
        Vector &w = reflectors[k];
        w.setZero();
        w.tail(C - k) = A.col(k).tail(C - k);
        const double norm = w.norm();
        if (norm == 0.0) continue;
        w(k) += w(k) >= 0.0 ? norm : -norm;
        w /= w.norm();
        for (int j = k + 1; j < K; ++j) A.col(j) -= 2.0 * w.dot(A.col(j)) * w;
    }
    Vector q = Vector::Unit(C - 1);
    for (int k = K - 1; k >= 0; --k) q -= 2.0 * reflectors[k].dot(q) * reflectors[k];
    return q;
}

}  // namespace camsync
