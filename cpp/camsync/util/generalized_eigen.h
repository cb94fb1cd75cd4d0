// The real, finite eigenpairs of a small generalized eigenproblem, as the time-shift solvers that
// are pencils (A + shift B) x = 0 need them.
#pragma once

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <utility>
#include <vector>

namespace camsync {

// (lambda, x) with A x = lambda B x, by QZ: eigenvalues whose denominator vanishes (infinite) or
// that are complex are left out; empty when QZ fails.
template <int N>
std::vector<std::pair<double, Eigen::Matrix<double, N, 1>>> real_finite_eigenpairs(const Eigen::Matrix<double, N, N> &A,
                                                                                   const Eigen::Matrix<double, N, N> &B) {
    std::vector<std::pair<double, Eigen::Matrix<double, N, 1>>> pairs;
    const Eigen::GeneralizedEigenSolver<Eigen::Matrix<double, N, N>> ges(A, B);
    if (ges.info() != Eigen::Success) return pairs;
    for (int k = 0; k < N; ++k) {
        const std::complex<double> alpha = ges.alphas()(k);
        const double denominator = ges.betas()(k);
        if (std::abs(denominator) <= 1e-12 * std::abs(alpha) || std::abs(alpha.imag()) > 1e-8 * std::abs(alpha))
            continue;
        pairs.emplace_back(alpha.real() / denominator, ges.eigenvectors().col(k).real());
    }
    return pairs;
}

}  // namespace camsync
