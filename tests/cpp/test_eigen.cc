// The batched eigenvalues of symmetric 9x9 matrices against matrices built from known eigenvalues.
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <vector>

#include "camsync/util/symmetric_eigen.h"
#include "check.h"

using namespace camsync;

TEST(smallest_two_eigenvalues_of_rotated_diagonal_matrices) {
    using Matrix9 = Eigen::Matrix<double, 9, 9, Eigen::RowMajor>;
    std::vector<double> stored;
    std::vector<std::pair<double, double>> expected;
    for (int k = 0; k < 5; ++k) {
        Eigen::Matrix<double, 9, 1> values;
        for (int i = 0; i < 9; ++i) values(i) = 1.0 + 2.0 * ((i * 7 + k * 3) % 9) + 0.1 * k;
        const Matrix9 Q = Eigen::HouseholderQR<Matrix9>(Matrix9::Random()).householderQ();
        const Matrix9 M = Q * values.asDiagonal() * Q.transpose();
        stored.insert(stored.end(), M.data(), M.data() + 81);
        std::sort(values.data(), values.data() + 9);
        expected.emplace_back(values(0), values(1));
    }
    std::vector<double> out(2 * expected.size());
    smallest_eigenvalues_9x9(stored.data(), expected.size(), out.data());
    for (size_t k = 0; k < expected.size(); ++k) {
        CHECK(std::abs(out[2 * k] - expected[k].first) < 1e-9);
        CHECK(std::abs(out[2 * k + 1] - expected[k].second) < 1e-9);
    }
}
TEST_MAIN()
