// The error functions against hand-computed values, and their Jacobians against finite differences.
#include <Eigen/LU>
#include <cmath>

#include "camsync/robust/errors.h"
#include "check.h"

using namespace camsync;

namespace {

// A pure horizontal translation: F = [e]x with e = (1, 0, 0), epipolar lines y2 = y1.
Matrix3 horizontal_translation() {
    Matrix3 F;
    F << 0, 0, 0, 0, 0, -1, 0, 1, 0;
    return F;
}

Matrix3 some_matrix() {
    Matrix3 M;
    M << 1.1, 0.02, 3.0, -0.01, 0.95, -2.0, 1e-4, -2e-4, 1.0;
    return M;
}

}  // namespace

TEST(sampson_error_of_a_horizontal_translation_is_half_the_vertical_offset_over_root_two) {
    // r = y1 - y2, gradient terms: (F x)_12 = (0, -1), (F^T y)_12 = (0, 1): n = 2.
    const Matrix3 F = horizontal_translation();
    const Eigen::Vector2d x1(10.0, 20.0), y(50.0, 23.0);
    CHECK_NEAR(squared_sampson_error(F, x1, y), 9.0 / 2.0, 1e-12);
    CHECK_NEAR(sampson_residual(F, x1, y).r(0) * sampson_residual(F, x1, y).r(0), 9.0 / 2.0, 1e-12);
    // Symmetric epipolar: the point-to-line distance 3 in each image.
    CHECK_NEAR(squared_symmetric_epipolar_error(F, x1, y), 18.0, 1e-12);
}

TEST(transfer_error_of_a_translation_homography_counts_both_directions) {
    Matrix3 H = Matrix3::Identity();
    H(0, 2) = 5.0;  // x2 = x1 + 5
    const Eigen::Vector2d x1(1.0, 2.0), y(7.0, 2.0);  // one pixel off in x
    CHECK_NEAR(squared_transfer_error(H, Matrix3(H.inverse()), x1, y), 2.0, 1e-12);
    CHECK_NEAR(transfer_residuals(H, Matrix3(H.inverse()), x1, y).r.squaredNorm(), 2.0, 1e-12);
}

TEST(float_and_double_errors_agree) {
    const Matrix3 M = some_matrix();
    const Entries3<float> f(M);
    const double d = squared_sampson_error(M, Eigen::Vector2d(100, 200), Eigen::Vector2d(110, 190));
    const float s = squared_sampson_error(f, 100.f, 200.f, 110.f, 190.f);
    CHECK_NEAR(s, d, 1e-3 * d);
}

template <int K, class Residual>
void check_jacobian(const Residual &residual, const Matrix3 &M, const Eigen::Vector2d &x1, const Eigen::Vector2d &y) {
    const ResidualJacobian<K> at = residual(M, x1, y);
    const double h = 1e-6;
    for (int k = 0; k < 9; ++k) {
        Matrix3 plus = M, minus = M;
        plus(k / 3, k % 3) += h;
        minus(k / 3, k % 3) -= h;
        const Eigen::Matrix<double, K, 1> numeric = (residual(plus, x1, y).r - residual(minus, x1, y).r) / (2 * h);
        for (int c = 0; c < K; ++c) CHECK_NEAR(at.d_matrix(c, k), numeric(c), 1e-5 * (1 + std::abs(numeric(c))));
    }
    for (int k = 0; k < 2; ++k) {
        Eigen::Vector2d plus = y, minus = y;
        plus(k) += h;
        minus(k) -= h;
        const Eigen::Matrix<double, K, 1> numeric = (residual(M, x1, plus).r - residual(M, x1, minus).r) / (2 * h);
        for (int c = 0; c < K; ++c) CHECK_NEAR(at.d_point(c, k), numeric(c), 1e-5 * (1 + std::abs(numeric(c))));
    }
}

TEST(sampson_jacobian_matches_finite_differences) {
    check_jacobian<1>([](const Matrix3 &F, const Eigen::Vector2d &a, const Eigen::Vector2d &b) {
        return sampson_residual(F, a, b);
    }, some_matrix() * 1e-3, Eigen::Vector2d(0.3, -0.2), Eigen::Vector2d(0.5, 0.1));
}

TEST(transfer_jacobian_matches_finite_differences) {
    check_jacobian<4>([](const Matrix3 &H, const Eigen::Vector2d &a, const Eigen::Vector2d &b) {
        return transfer_residuals(H, Matrix3(H.inverse()), a, b);
    }, some_matrix(), Eigen::Vector2d(0.3, -0.2), Eigen::Vector2d(3.5, -2.1));
}

TEST(a_vanishing_epipolar_gradient_gives_no_error_and_no_nan) {
    const Matrix3 F = horizontal_translation();
    const ResidualJacobian<1> e = sampson_residual(Matrix3::Zero(), Eigen::Vector2d(1, 2), Eigen::Vector2d(3, 4));
    CHECK(e.r(0) == 0.0 && e.d_matrix.allFinite());
    CHECK(std::isfinite(squared_sampson_error(F, Eigen::Vector2d(1, 2), Eigen::Vector2d(3, 2))));
}

TEST_MAIN()
