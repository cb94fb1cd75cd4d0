"""Baselines the paper and camsync are compared with (Albl et al. 2017, section 5).

- classical ("T"): the 7-point F / 4-point H in RANSAC, no time shift (beta = beta0).
- nonlinear ("T_beta-lin", Noguchi & Kato 2007; "T_beta-spl", Nischt & Swaminathan 2009):
  Levenberg-Marquardt over (F or H, beta) on the inliers of the classical RANSAC, with camera 2's
  track curves taken as the line to the next sample or as a cubic spline; 100 iterations.
- nonlinear_iterative ("T_beta-new-lin-iter"): Algorithm 1 with T_beta-lin inside: restart from
  each new estimate while the residual drops.
- exhaustive_search (Stein 1999; Tresadern & Reid 2009 style): every shift on a grid over the whole
range, a classical RANSAC (no time shift) at each, the shift with the most inliers, then a local
refinement with the time-shift solver. The cost is O(range / step) RANSACs: the baseline that
method="auto" (a few dozen RANSACs on the shift prior's best peaks, O(range / d) short ones where
it falls back to the full search) has to beat.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry.models import CLASSICAL_SOLVER, DEFAULT_ERROR, DEFAULT_SOLVER, DEFAULT_THRESHOLD, check_model
from ..geometry.robust import ransac, ransac_options
from ..pair.refine import refine
from ..pair.shifts import shift_intervals
from ..tracks.container import Tracks
from ..tracks.curve import correspondences, track_curves

BASELINES = ("T", "T_beta-lin", "T_beta-spl", "T_beta-new-lin-iter", "exhaustive")


@dataclass
class BaselineResult:
    beta: float
    matrix: np.ndarray | None
    inlier_ratio: float
    cost: float = np.inf  # rms residual of the non-linear fit, px
    steps: int = 1


def _classical_ransac(cam1, cam2, model: str, rho: float, beta0: float, threshold: float, seed: int):
    """The classical solver in RANSAC on the correspondences at beta0: (cam1, cam2, data, estimate)."""
    cam1, cam2 = Tracks.coerce(cam1, "cam1"), Tracks.coerce(cam2, "cam2")
    data = correspondences(cam1, track_curves(cam2), beta0, rho, 1.0)
    e = ransac(data, solver=CLASSICAL_SOLVER[model], beta0=beta0, d=1.0, error=DEFAULT_ERROR[model],
               options=ransac_options(threshold=threshold, seed=seed, max_iterations=2000))
    return cam1, cam2, data, e


def classical(cam1, cam2, *, model: str = "F", rho: float = 1.0, beta0: float = 0.0, threshold: float | None = None,
              seed: int = 0) -> BaselineResult:
    """"T": the classical solver in RANSAC at beta0, the shift unchanged."""
    model = check_model(model)
    e = _classical_ransac(cam1, cam2, model, rho, beta0, DEFAULT_THRESHOLD[model] if threshold is None else threshold, seed)[3]
    return BaselineResult(beta0, e.matrix, e.inlier_ratio)


def _inlier_samples(cam1, data, inliers) -> np.ndarray:
    """The camera-1 samples (tracks concatenated) behind the inlier correspondences."""
    keys = set(zip(data.track[inliers].tolist(), data.frames[inliers].tolist()))
    return np.array([(k, f) in keys for k, f in zip(cam1.track_ids.tolist(), cam1.frames.tolist())])


def nonlinear(cam1, cam2, *, model: str = "F", rho: float = 1.0, beta0: float = 0.0, spline: bool = False,
              threshold: float | None = None, seed: int = 0) -> BaselineResult:
    """"T_beta-lin" (spline=False) or "T_beta-spl" (spline=True), initialised by "T" at beta0."""
    model = check_model(model)
    threshold = DEFAULT_THRESHOLD[model] if threshold is None else threshold
    cam1, cam2, data, e = _classical_ransac(cam1, cam2, model, rho, beta0, threshold, seed)
    if e.matrix is None:
        return BaselineResult(beta0, None, 0.0)
    r = refine(cam1, track_curves(cam2, "cubic" if spline else "linear"), (e.matrix, beta0, rho),
               _inlier_samples(cam1, data, e.inliers), model=model, threshold=threshold, fix_rho=True, robust=False)
    if r is None:
        return BaselineResult(beta0, e.matrix, e.inlier_ratio)
    return BaselineResult(r.beta, r.matrix, e.inlier_ratio, r.rms)


def nonlinear_iterative(cam1, cam2, *, model: str = "F", rho: float = 1.0, beta0: float = 0.0,
                        threshold: float | None = None, seed: int = 0, max_steps: int = 20) -> BaselineResult:
    """"T_beta-new-lin-iter": T_beta-lin restarted at each new estimate, accepted while its
    residual drops."""
    best = nonlinear(cam1, cam2, model=model, rho=rho, beta0=beta0, threshold=threshold, seed=seed)
    steps = 1
    while steps < max_steps:
        step = nonlinear(cam1, cam2, model=model, rho=rho, beta0=best.beta, threshold=threshold, seed=seed + steps)
        steps += 1
        if not step.cost < best.cost:
            break
        best = step
    best.steps = steps
    return best


@dataclass
class ExhaustiveResult:
    beta: float
    matrix: np.ndarray | None
    n_inliers: int
    scores: np.ndarray  # (shift, inliers) per grid point
    n_ransac: int


def exhaustive_search(cam1, cam2, *, model: str = "F", rho: float = 1.0, step: float = 1.0,
                      threshold: float | None = None, iterations: int = 200, max_correspondences: int = 1000,
                      min_overlap: int = 30, seed: int = 0) -> ExhaustiveResult:
    """Best shift on a grid of `step` frames by the inliers of a classical RANSAC, refined with d = 1."""
    model = check_model(model)
    threshold = DEFAULT_THRESHOLD[model] if threshold is None else threshold
    cam1, cam2 = Tracks.coerce(cam1, "cam1"), Tracks.coerce(cam2, "cam2")
    curves = track_curves(cam2)
    shifts = [np.arange(np.ceil(low), high, step) for low, high in shift_intervals(cam1, cam2, rho)]
    scores, best, n_ransac = [], None, 0
    for k, shift in enumerate(np.concatenate(shifts) if shifts else []):
        data = correspondences(cam1, curves, float(shift), rho, 1.0)
        if len(data) < min_overlap:
            continue
        e = ransac(data.subset(max_correspondences), solver=CLASSICAL_SOLVER[model], beta0=float(shift), d=1.0,
                   error=DEFAULT_ERROR[model],
                   options=ransac_options(threshold=threshold, seed=seed + k, max_iterations=iterations,
                                          local_optimization=False))
        n_ransac += 1
        # Inliers over the whole overlap, as the subset saw them.
        inliers = e.inlier_ratio * len(data)
        scores.append((float(shift), inliers))
        if best is None or inliers > best[1]:
            best = (float(shift), inliers)
    if best is None:
        return ExhaustiveResult(0.0, None, 0, np.zeros((0, 2)), n_ransac)
    data = correspondences(cam1, curves, best[0], rho, 1.0)
    refined = ransac(data, solver=DEFAULT_SOLVER[model], beta0=best[0], d=1.0, error=DEFAULT_ERROR[model],
                     options=ransac_options(threshold=threshold, seed=seed, max_iterations=2000))
    n_ransac += 1
    beta = refined.beta if refined.matrix is not None and abs(refined.dbeta) <= step else best[0]
    return ExhaustiveResult(beta, refined.matrix, refined.n_inliers, np.array(scores), n_ransac)
