// The names and matrices the bindings read from Python, checked: ValueError naming what is wrong.
#pragma once

#include <string>

#include "camsync/robust/types.h"
#include "camsync/solvers/registry.h"
#include "convert.h"

namespace camsync::bindings {

const SolverInfo &parse_solver(const std::string &name);
ErrorMetric parse_error(const std::string &name, Geometry geometry);
Geometry parse_geometry(const std::string &model);
Matrix3 to_matrix3(const InputArray &array);  // a finite (3, 3) array

}  // namespace camsync::bindings
