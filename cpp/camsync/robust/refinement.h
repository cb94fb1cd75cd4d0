// One refiner for every model: Levenberg-Marquardt with analytic Jacobians and a robust loss,
// over F on its rank-2 manifold (Sampson residuals) or H (symmetric transfer residuals), the time
// shift beta and, optionally, a time-scale correction.
//
// Camera 2's point of row k is the linearised trajectory y_k = u_k + (beta + rho_step * t_k) v_k:
// local optimisation inside RANSAC refines (model, beta) with t = 0; the final refinement of a
// synchronization passes t_k = camera-1 frame minus a reference frame, so that rho_step corrects
// rho (j = rho * i + beta), and relinearises its spline between calls.
//
// F = U diag(1, s, 0) V^T is updated as U exp([w_U]x), V exp([w_V]x), s + ds (7 parameters: rank
// 2 throughout); H as H (I + D) with D_33 = 0 (8 parameters). The loss is soft-L1,
// rho(r) = 2 c^2 (sqrt(1 + (r / c)^2) - 1) for a scale c (plain least squares for c = 0),
// minimised by iteratively reweighted Gauss-Newton steps with Levenberg-Marquardt damping.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "camsync/robust/types.h"
#include "camsync/solvers/registry.h"

namespace camsync {

struct RefinementOptions {
    int max_iterations = 10;
    double loss_scale = 0.0;  // c of the soft-L1 loss, pixels; 0: least squares
    bool refine_beta = true;
    bool refine_rho = false;  // needs time_offsets
};

struct RefinementReport {
    int iterations = 0;
    double initial_cost = 0.0;  // robust cost at the start and at the end
    double cost = 0.0;
    double rho_step = 0.0;  // the time-scale correction (refine_rho)
    bool converged = false;
    // (J^T W J)^-1 of the time parameters (beta, rho_step) at the end, W the loss's curvature
    // (d^2 rho / dr^2 / 2: 1 for least squares, (1 + (r/c)^2)^-3/2 for soft-L1), the model's
    // parameters marginalised; multiply by the residual variance for their covariance. Zero where
    // fixed.
    Eigen::Matrix2d time_information_inverse = Eigen::Matrix2d::Zero();
    std::vector<double> residuals;  // at the end, per row: 1 (F) or 4 (H: forward x, y, backward x, y)
};

// At most max_points of the inliers, evenly spaced, so that the cost of a local optimisation
// stays bounded.
std::vector<int> refinement_subset(const std::vector<int> &inliers, int max_points);

// Refines *model on the given rows of data (all rows when empty); time_offsets holds t per row of
// data (or is empty: t = 0). model->beta is the shift correction of the linearisation, as the
// solvers return it. The model is changed only when the robust cost decreases.
RefinementReport refine_timed_model(const Correspondences &data, const std::vector<int> &rows,
                                    const std::vector<double> &time_offsets, Geometry geometry,
                                    const RefinementOptions &options, TimedModel *model);

}  // namespace camsync
