// The batched eigenvalues of symmetric 9x9 and 12x12 matrices against matrices built from known
// eigenvalues, and the refusal of other sizes.
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <vector>

#include "camsync/util/symmetric_eigen.h"
#include "check.h"

using namespace camsync;

namespace {

template <int N>
void check_rotated_diagonal_matrices() {
    using Matrix = Eigen::Matrix<double, N, N, Eigen::RowMajor>;
    std::vector<double> stored;
    std::vector<std::pair<double, double>> expected;
    for (int k = 0; k < 5; ++k) {
        Eigen::Matrix<double, N, 1> values;
        for (int i = 0; i < N; ++i) values(i) = 1.0 + 2.0 * ((i * 7 + k * 3) % N) + 0.1 * k;
        const Matrix Q = Eigen::HouseholderQR<Matrix>(Matrix::Random()).householderQ();
        const Matrix M = Q * values.asDiagonal() * Q.transpose();
        stored.insert(stored.end(), M.data(), M.data() + N * N);
        std::sort(values.data(), values.data() + N);
        expected.emplace_back(values(0), values(1));
    }
    std::vector<double> out(2 * expected.size());
    CHECK(smallest_eigenvalues(stored.data(), expected.size(), N, out.data()));
    for (size_t k = 0; k < expected.size(); ++k) {
        CHECK(std::abs(out[2 * k] - expected[k].first) < 1e-9);
        CHECK(std::abs(out[2 * k + 1] - expected[k].second) < 1e-9);
    }
}

}  // namespace

TEST(smallest_two_eigenvalues_of_rotated_diagonal_9x9_matrices) { check_rotated_diagonal_matrices<9>(); }

TEST(smallest_two_eigenvalues_of_rotated_diagonal_12x12_matrices) { check_rotated_diagonal_matrices<12>(); }

TEST(other_sizes_are_refused) {
    std::vector<double> matrix(100, 0.0), out(2);
    CHECK(!smallest_eigenvalues(matrix.data(), 1, 10, out.data()));
}
TEST_MAIN()
