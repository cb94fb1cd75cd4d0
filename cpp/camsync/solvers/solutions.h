// How solvers hand their solutions out: unit Frobenius norm, and only finite ones.
#pragma once

#include <cmath>
#include <vector>

#include "camsync/types.h"

namespace camsync {

inline bool append_solution(const Matrix3 &model, std::vector<Matrix3> *models) {
    const double norm = model.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return false;
    models->push_back(model / norm);
    return true;
}

inline bool append_solution(const Matrix3 &model, double beta, std::vector<Matrix3> *models,
                            std::vector<double> *betas) {
    if (!std::isfinite(beta) || !append_solution(model, models)) return false;
    betas->push_back(beta);
    return true;
}

}  // namespace camsync
