// The camsync C++ core: two-view geometry of unsynchronized cameras.
// Conventions (time model j = rho * i + beta, F/H direction, units): docs/CONVENTIONS.md.
#pragma once

#include "camsync/robust/camera_estimator.h"
#include "camsync/robust/estimators.h"
#include "camsync/robust/ransac.h"
#include "camsync/robust/refinement.h"
#include "camsync/solvers/f_7pt.h"
#include "camsync/solvers/f_8pt.h"
#include "camsync/solvers/f_beta_8pt.h"
#include "camsync/solvers/f_beta_9pt.h"
#include "camsync/solvers/h_4pt.h"
#include "camsync/solvers/h_beta_5pt.h"
#include "camsync/solvers/p3p.h"
#include "camsync/solvers/p_beta_6pt.h"
#include "camsync/solvers/pose_beta_3p5pt.h"
#include "camsync/solvers/registry.h"
#include "camsync/types.h"
