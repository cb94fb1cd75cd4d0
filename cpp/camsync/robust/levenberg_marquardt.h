// A small dense Levenberg-Marquardt with a forward-difference Jacobian, for local optimisation.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace camsync {

// Minimizes |r(p)|^2 from *params; residuals(p, r) fills r (its size fixed by the first call).
template <class Residuals>
void levenberg_marquardt(const Residuals &residuals, Eigen::VectorXd *params, int iterations) {
    Eigen::VectorXd r, r_trial, r_step;
    residuals(*params, &r);
    double cost = r.squaredNorm(), lambda = 1e-3;
    const Eigen::Index m = r.size(), p = params->size();
    Eigen::MatrixXd J(m, p);
    for (int iteration = 0; iteration < iterations; ++iteration) {
        for (Eigen::Index k = 0; k < p; ++k) {
            Eigen::VectorXd shifted = *params;
            const double h = 1e-7 * std::max(1.0, std::abs(shifted(k)));
            shifted(k) += h;
            residuals(shifted, &r_step);
            J.col(k) = (r_step - r) / h;
        }
        const Eigen::MatrixXd JtJ = J.transpose() * J;
        const Eigen::VectorXd gradient = J.transpose() * r;
        bool improved = false;
        for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
            Eigen::MatrixXd damped = JtJ;
            damped.diagonal() += lambda * (JtJ.diagonal().array() + 1e-12).matrix();
            const Eigen::VectorXd step = damped.ldlt().solve(-gradient);
            if (!step.allFinite()) break;
            const Eigen::VectorXd trial = *params + step;
            residuals(trial, &r_trial);
            const double trial_cost = r_trial.squaredNorm();
            if (trial_cost < cost) {
                *params = trial;
                r = r_trial;
                improved = true;
                const bool converged = cost - trial_cost <= 1e-10 * cost;
                cost = trial_cost;
                lambda = std::max(lambda / 10.0, 1e-12);
                if (converged) return;
            } else {
                lambda *= 10.0;
            }
        }
        if (!improved) return;
    }
}

}  // namespace camsync
