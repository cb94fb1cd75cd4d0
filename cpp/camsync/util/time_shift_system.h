// The linear constraints of the F + time-shift solvers, with F's third row eliminated.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // homogeneous()
#include <Eigen/LU>  // inverse()
#include <cmath>
#include <utility>

#include "camsync/types.h"
#include "camsync/util/normalization.h"

namespace camsync {

// (x2_i + beta v_i)^T F x1_i = 0 is linear in vec(F) (row-major): (B0 + beta B1) g + X1 h = 0,
// with g F's first two rows and h its third, which meets no beta (v is a direction). Three of the
// N equations give h from g; the other N - 3 constrain g alone:
//     (P0 + beta P1) g = 0,    h = -(W0 + beta W1) g,
// on Hartley-normalized points, with velocities divided by v_scale so that beta is O(1) (the
// shift in frames is beta / v_scale).
template <int N>
struct TimeShiftSystem {
    Normalization n1, n2;
    double v_scale = 1.0;
    Eigen::Matrix<double, N - 3, 6> P0, P1;
    Eigen::Matrix<double, 3, 6> W0, W1;

    // F (normalized) with first two rows g and the third row they imply at beta.
    Matrix3 fundamental(double beta, const Eigen::Matrix<double, 6, 1> &g) const {
        const Eigen::Vector3d h = -(W0 + beta * W1) * g;
        Matrix3 F;
        F << g(0), g(1), g(2), g(3), g(4), g(5), h(0), h(1), h(2);
        return F;
    }
};

// The system of the first N correspondences; false on degenerate data (points without spread, or
// collinear camera-1 points: then F has no unique third row).
//
// The three equations that give h are the pivot rows of Gaussian elimination on X1 with partial
// pivoting: a well-conditioned 3x3 block, and a handful of small fixed-size products where an
// orthogonal (Householder) elimination costs several times more for the same roots.
template <int N>
bool time_shift_system(const Points2D &x1, const Points2D &x2, const Points2D &v, TimeShiftSystem<N> *system) {
    static_assert(N > 3, "needs more equations than the third row's unknowns");
    if (!hartley_normalization(x1.data(), N, &system->n1) || !hartley_normalization(x2.data(), N, &system->n2))
        return false;
    const Normalization &n1 = system->n1, &n2 = system->n2;
    system->v_scale = velocity_scale(v.data(), N, n2);
    Eigen::Matrix<double, N, 6> B0, B1;
    Eigen::Matrix<double, N, 3> X1;
    for (int i = 0; i < N; ++i) {
        const Eigen::Vector3d a = n1.apply(x1[static_cast<size_t>(i)]).homogeneous();
        const Eigen::Vector2d u = n2.apply(x2[static_cast<size_t>(i)]);
        const Eigen::Vector2d w = n2.scale * v[static_cast<size_t>(i)] / system->v_scale;
        B0.row(i) << u.x() * a.transpose(), u.y() * a.transpose();
        B1.row(i) << w.x() * a.transpose(), w.y() * a.transpose();
        X1.row(i) = a.transpose();
    }

    // Pivot rows by elimination on a copy of X1; order[0..2] are the pivots.
    int order[N];
    for (int i = 0; i < N; ++i) order[i] = i;
    Eigen::Matrix<double, N, 3> U = X1;
    for (int c = 0; c < 3; ++c) {
        int pivot = c;
        for (int r = c + 1; r < N; ++r)
            if (std::abs(U(r, c)) > std::abs(U(pivot, c))) pivot = r;
        U.row(c).swap(U.row(pivot));
        std::swap(order[c], order[pivot]);
        if (U(c, c) == 0.0) return false;
        for (int r = c + 1; r < N; ++r) U.row(r).tail(2 - c) -= U(r, c) / U(c, c) * U.row(c).tail(2 - c);
    }
    if (!(std::abs(U(2, 2)) > 1e-10 * std::abs(U(0, 0)))) return false;  // collinear x1

    Eigen::Matrix3d pivots;
    Eigen::Matrix<double, 3, 6> B0_pivots, B1_pivots;
    for (int k = 0; k < 3; ++k) {
        pivots.row(k) = X1.row(order[k]);
        B0_pivots.row(k) = B0.row(order[k]);
        B1_pivots.row(k) = B1.row(order[k]);
    }
    const Eigen::Matrix3d inverse = pivots.inverse();
    system->W0 = inverse * B0_pivots;
    system->W1 = inverse * B1_pivots;
    for (int k = 3; k < N; ++k) {
        const Eigen::RowVector3d a = X1.row(order[k]);
        system->P0.row(k - 3) = B0.row(order[k]) - a * system->W0;
        system->P1.row(k - 3) = B1.row(order[k]) - a * system->W1;
    }
    return true;
}

}  // namespace camsync
