#include "camsync/solvers/registry.h"

#include <stdexcept>

#include "camsync/solvers/f_7pt.h"
#include "camsync/solvers/f_8pt.h"
#include "camsync/solvers/f_beta_8pt.h"
#include "camsync/solvers/f_beta_9pt.h"
#include "camsync/solvers/h_4pt.h"
#include "camsync/solvers/h_beta_5pt.h"

namespace camsync {
namespace {

using Models = std::vector<Matrix3>;
using Betas = std::vector<double>;

int f_beta_8pt_companion(const Points2D &x1, const Points2D &x2, const Points2D &v, Models *m, Betas *b) {
    return f_beta_8pt(x1, x2, v, m, b, RootFinder::kCompanion);
}
int f_beta_8pt_default(const Points2D &x1, const Points2D &x2, const Points2D &v, Models *m, Betas *b) {
    return f_beta_8pt(x1, x2, v, m, b);
}
// Inside RANSAC every F is scored as a fundamental matrix: rank 2.
int f_beta_9pt_rank2(const Points2D &x1, const Points2D &x2, const Points2D &v, Models *m, Betas *b) {
    return f_beta_9pt(x1, x2, v, m, b, true);
}
int f_beta_9pt_shift_invert(const Points2D &x1, const Points2D &x2, const Points2D &v, Models *m, Betas *b) {
    return f_beta_9pt(x1, x2, v, m, b, true, PencilEigenvalues::kShiftAndInvert);
}
int f_7pt_any(const Points2D &x1, const Points2D &x2, const Points2D &, Models *m, Betas *) { return f_7pt(x1, x2, m); }
int f_8pt_any(const Points2D &x1, const Points2D &x2, const Points2D &, Models *m, Betas *) { return f_8pt(x1, x2, m); }
int h_4pt_any(const Points2D &x1, const Points2D &x2, const Points2D &, Models *m, Betas *) { return h_4pt(x1, x2, m); }

}  // namespace

const std::vector<SolverInfo> &solver_registry() {
    static const std::vector<SolverInfo> registry = {
        {"f_beta_8pt", Geometry::kFundamental, 8, true, false, f_beta_8pt_default},
        {"h_beta_5pt", Geometry::kHomography, 5, true, false, h_beta_5pt},
        {"f_beta_9pt", Geometry::kFundamental, 9, true, false, f_beta_9pt_rank2},
        {"f_7pt", Geometry::kFundamental, 7, false, false, f_7pt_any},
        {"f_8pt", Geometry::kFundamental, 8, false, false, f_8pt_any},
        {"h_4pt", Geometry::kHomography, 4, false, false, h_4pt_any},
        {"f_beta_8pt[companion]", Geometry::kFundamental, 8, true, true, f_beta_8pt_companion},
        {"f_beta_9pt[shift-invert]", Geometry::kFundamental, 9, true, true, f_beta_9pt_shift_invert},
        {"h_beta_5pt[gep]", Geometry::kHomography, 5, true, true, h_beta_5pt_gep},
    };
    return registry;
}

const SolverInfo &find_solver(const std::string &name) {
    std::string known;
    for (const SolverInfo &solver : solver_registry()) {
        if (name == solver.name) return solver;
        known += (known.empty() ? "'" : ", '") + std::string(solver.name) + "'";
    }
    throw std::invalid_argument("solver must be one of " + known + ", got '" + name + "'");
}

}  // namespace camsync
