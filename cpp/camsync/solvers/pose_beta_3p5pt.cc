#include "camsync/solvers/pose_beta_3p5pt.h"

#include <cmath>
#include <limits>

namespace camsync {

namespace {

constexpr int kShiftGrid = 65;  // shifts at which the branches are followed
constexpr int kRefinements = 60;
constexpr int kBirthBisections = 40;
constexpr int kGoldenSteps = 40;  // of the search for two roots within one grid interval  // where the number of P3P poses changes between grid shifts
constexpr double kSameBranch = 1.0;  // largest rotation change (Frobenius) between grid neighbours of a branch

struct Problem {
    Eigen::Vector3d bearings[3];
    const Points2D &x;
    const Points3D &X, &V;

    std::vector<Pose> poses_at(double dk) const {
        const Eigen::Vector3d points[3] = {X[0] + dk * V[0], X[1] + dk * V[1], X[2] + dk * V[2]};
        std::vector<Pose> poses;
        p3p(bearings, points, &poses);
        return poses;
    }

    // Point 3's x-residual in the normalised image (NaN behind the camera).
    double residual(const Pose &pose, double dk) const {
        const Eigen::Vector3d y = pose.R * (X[3] + dk * V[3]) + pose.t;
        if (!(y.z() > 0.0)) return std::numeric_limits<double>::quiet_NaN();
        return y.x() / y.z() - x[3].x();
    }
};

// The pose of `poses` nearest to `pose` (rotation distance), or -1 beyond kSameBranch.
int nearest(const std::vector<Pose> &poses, const Pose &pose) {
    int best = -1;
    double best_distance = kSameBranch;
    for (size_t k = 0; k < poses.size(); ++k) {
        const double distance = (poses[k].R - pose.R).norm();
        if (distance < best_distance) {
            best_distance = distance;
            best = static_cast<int>(k);
        }
    }
    return best;
}

// The root of the residual along the branch through `pose` between a and b (opposite signs fa,
// fb), by the Illinois variant of regula falsi; false when the branch is lost.
bool refine_root(const Problem &problem, double a, double fa, double b, double fb, Pose pose, Pose *root,
                 double *shift) {
    int side = 0;
    for (int k = 0; k < kRefinements; ++k) {
        const double c = (a * fb - b * fa) / (fb - fa);
        const std::vector<Pose> poses = problem.poses_at(c);
        const int j = nearest(poses, pose);
        if (j < 0) return false;
        pose = poses[static_cast<size_t>(j)];
        const double fc = problem.residual(pose, c);
        if (!std::isfinite(fc)) return false;
        if (fc == 0.0 || std::abs(b - a) < 1e-14 * (1.0 + std::abs(c))) {
            *root = pose;
            *shift = c;
            return true;
        }
        if ((fc > 0) == (fb > 0)) {
            b = c;
            fb = fc;
            if (side == -1) fa /= 2;
            side = -1;
        } else {
            a = c;
            fa = fc;
            if (side == 1) fb /= 2;
            side = 1;
        }
    }
    *root = pose;
    *shift = (a * fb - b * fa) / (fb - fa);
    return std::isfinite(*shift);
}

// The residual along the branch through `pose` at shift d (the pose there in *at); NaN when lost.
double branch_residual(const Problem &problem, const Pose &pose, double d, Pose *at) {
    const std::vector<Pose> poses = problem.poses_at(d);
    const int j = nearest(poses, pose);
    if (j < 0) return std::numeric_limits<double>::quiet_NaN();
    *at = poses[static_cast<size_t>(j)];
    return problem.residual(*at, d);
}

// Where the residual along the branch comes closest to zero between a and b without reaching it
// at either end (a golden-section search of sign * residual), or NaN when it turns away from
// zero at the middle (no hidden pair of roots).
double closest_approach(const Problem &problem, double a, double fa, double b, double fb, const Pose &pose,
                        Pose *at) {
    const double sign = fa > 0 ? 1.0 : -1.0;
    Pose middle_pose;
    const double middle = branch_residual(problem, pose, 0.5 * (a + b), &middle_pose);
    if (!std::isfinite(middle) || sign * middle >= std::min(sign * fa, sign * fb)) return std::numeric_limits<double>::quiet_NaN();
    const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
    double lo = a, hi = b;
    Pose current = middle_pose;
    for (int k = 0; k < kGoldenSteps; ++k) {
        const double c = hi - ratio * (hi - lo), d = lo + ratio * (hi - lo);
        Pose pc, pd;
        const double gc = sign * branch_residual(problem, current, c, &pc), gd = sign * branch_residual(problem, current, d, &pd);
        if (!std::isfinite(gc) || !std::isfinite(gd)) return std::numeric_limits<double>::quiet_NaN();
        if (gc < gd) {
            hi = d;
            current = pc;
        } else {
            lo = c;
            current = pd;
        }
    }
    *at = current;
    return 0.5 * (lo + hi);
}

}  // namespace

int pose_beta_3p5pt(const Points2D &x, const Points3D &X, const Points3D &V, double max_shift,
                    std::vector<Pose> *poses, std::vector<double> *shifts) {
    if (x.size() < 4 || X.size() < 4 || V.size() < 4 || !(max_shift > 0.0) || !std::isfinite(max_shift)) return 0;
    Problem problem{{}, x, X, V};
    for (int i = 0; i < 3; ++i) problem.bearings[i] = Eigen::Vector3d(x[i].x(), x[i].y(), 1.0).normalized();
    std::vector<std::vector<Pose>> grid(kShiftGrid);
    std::vector<double> at(kShiftGrid);
    for (int g = 0; g < kShiftGrid; ++g) {
        at[g] = -max_shift + 2.0 * max_shift * g / (kShiftGrid - 1);
        grid[g] = problem.poses_at(at[g]);
    }
    int count = 0;
    // Roots between shifts a and b along the branches through the poses at b (those at a matched
    // to them: mutually nearest, or for newborn twins at a, simply nearest).
    const auto bracket = [&](double a, const std::vector<Pose> &poses_a, double b, const std::vector<Pose> &poses_b,
                             bool mutual) {
        for (size_t j = 0; j < poses_b.size(); ++j) {
            const Pose &pose = poses_b[j];
            const int i = nearest(poses_a, pose);
            if (i < 0 || (mutual && nearest(poses_b, poses_a[static_cast<size_t>(i)]) != static_cast<int>(j))) continue;
            const double fa = problem.residual(poses_a[static_cast<size_t>(i)], a), fb = problem.residual(pose, b);
            if (!std::isfinite(fa) || !std::isfinite(fb)) continue;
            const auto add_root = [&](double lo, double flo, double hi, double fhi, const Pose &start) {
                Pose root;
                double shift = 0.0;
                if (!refine_root(problem, lo, flo, hi, fhi, start, &root, &shift)) return;
                poses->push_back(root);
                shifts->push_back(shift);
                ++count;
            };
            if ((fa > 0) != (fb > 0)) {
                add_root(a, fa, b, fb, pose);
                continue;
            }
            // No sign change, but the branch may dip through zero and back within the interval.
            Pose turn;
            const double m = closest_approach(problem, a, fa, b, fb, pose, &turn);
            if (!std::isfinite(m)) continue;
            const double fm = problem.residual(turn, m);
            if (!std::isfinite(fm) || (fm > 0) == (fa > 0)) continue;
            add_root(a, fa, m, fm, turn);
            add_root(m, fm, b, fb, turn);
        }
    };
    for (int g = 0; g + 1 < kShiftGrid; ++g) {
        if (grid[g].size() == grid[g + 1].size()) {
            bracket(at[g], grid[g], at[g + 1], grid[g + 1], true);
            continue;
        }
        // Branches are born (or end) in between: from where they start to the grid shift where
        // they exist, and over the rest of the interval for the branches on both sides.
        const bool richer_after = grid[g + 1].size() > grid[g].size();
        double poor = at[g], rich = at[g + 1];
        if (!richer_after) std::swap(poor, rich);
        const size_t poor_count = richer_after ? grid[g].size() : grid[g + 1].size();
        for (int k = 0; k < kBirthBisections; ++k) {
            const double middle = 0.5 * (poor + rich);
            (problem.poses_at(middle).size() > poor_count ? rich : poor) = middle;
        }
        const std::vector<Pose> born = problem.poses_at(rich);
        const int grid_rich = richer_after ? g + 1 : g, grid_poor = richer_after ? g : g + 1;
        bracket(rich, born, at[grid_rich], grid[grid_rich], false);
        bracket(poor, problem.poses_at(poor), at[grid_poor], grid[grid_poor], true);
    }
    return count;
}

}  // namespace camsync
