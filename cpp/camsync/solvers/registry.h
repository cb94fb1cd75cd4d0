// Every solver in one table: name, geometry, sample size, whether it estimates the time shift,
// and the function. RANSAC's estimators, the bindings, the benchmark and the Python layer all read
// it, so a solver is added here once.
#pragma once

#include <string>
#include <vector>

#include "camsync/types.h"

namespace camsync {

enum class Geometry { kFundamental, kHomography };

// One signature for all: classical solvers ignore v and leave betas empty.
using SolverFunction = int (*)(const Points2D &x1, const Points2D &x2, const Points2D &v,
                               std::vector<Matrix3> *models, std::vector<double> *betas);

struct SolverInfo {
    const char *name;
    Geometry geometry;
    int sample_size;
    bool time_shift;  // estimates beta beside the model
    bool reference;   // a slower variant kept to check the default one against (benchmark)
    SolverFunction solve;
};

// Every solver, the defaults of each geometry first.
const std::vector<SolverInfo> &solver_registry();

// The solver called `name`; std::invalid_argument naming the known ones when there is none.
const SolverInfo &find_solver(const std::string &name);

}  // namespace camsync
