"""The paper's iterative synchronization (Albl et al. 2017, Algorithm 1), exactly as published.

From an integer shift j, RANSAC runs with interpolation distances +d and -d, d = 2^p; the
direction with more inliers is kept. A step is accepted when the inlier count grows: j moves by
the rounded estimate. Otherwise p grows, wrapping from p_max back to p_min. The walk stops when
more than p_max steps in a row were skipped, or after k_max steps. The result is the last accepted
estimate, j + dbeta at that step (sub-frame).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .estimate import Estimate, ransac
from .tracks import Tracks, Trajectory, correspondences

# The paper's variants (Table 1). pmaxvar is our reading of the variable-p_max variant: widen as
# pmax6 does, but return to d = 2^p_min after every accepted step.
VARIANTS = {
    "pmax0": dict(p_min=0, p_max=0, reset_on_accept=False),
    "pmax6": dict(p_min=0, p_max=6, reset_on_accept=False),
    "pmaxvar": dict(p_min=0, p_max=6, reset_on_accept=True),
}

# The walk's RANSACs give an inlier count and a step, not the final model. Far from the true shift
# (5 % inliers) every one runs to its cap and scores models about as poor as the best, so the cap
# and the early-rejection test of the scoring set the walk's time. `python benchmark/walk.py` (the
# same scenes walked with each setting; 10k samples; the 9-point solver): 500 iterations at 0.9999
# confidence with 3-sigma rejection against 200 at 0.99 with 2 sigmas recover 70 against 71 % of
# 100 scenes with |shift| <= 40, 30 against 30 % of 50 with 40-50, 66 against 56 % of 50 with
# 30 % outliers, in 0.35-0.38 of the time.
WALK_ITERATIONS = 200
WALK_CONFIDENCE = 0.99
WALK_REJECTION_SIGMAS = 2.0
# The walk's default solver per model. For F the linear 9-point solver (a generalized eigenproblem:
# a degree-6 polynomial, ~4 solutions) rather than the minimal 8-point one (degree 16, ~9
# solutions): a third of the solver's time and half the models to score. `python benchmark/walk.py
# --settings 200:0.99:2 --solver f_beta_8pt f_beta_9pt`: the same success within the noise of the
# scenes (150 scenes at 40-50 frames: 37 against 39 %; 50 with 30 % outliers: 56 against 56 %) in
# 0.28-0.41 of the time. (method="auto" keeps the 8-point solver its search was tuned on.)
WALK_SOLVER = {"F": "f_beta_9pt", "H": "h_beta_5pt"}


@dataclass
class TraceStep:
    """One RANSAC of the walk."""

    step: int  # index of the walk step (two RANSACs, +d and -d, per step)
    d: float  # signed interpolation distance
    j: int  # integer shift the correspondences were built at
    inliers: int
    beta: float  # estimated shift, frames of camera 2
    chosen: bool  # this direction had more inliers at its step
    accepted: bool  # the step was accepted (j moved)


@dataclass
class IterativeResult:
    beta: float
    estimate: Estimate | None  # the last accepted RANSAC
    trace: list[TraceStep] = field(default_factory=list)
    n_ransac: int = 0
    converged: bool = False  # stopped by skipped > p_max rather than k_max


def iterative_sync(cam1: Tracks, cam2: list[Trajectory], *, model: str, solver: str, rho: float, beta0: float,
                   p_min: int, p_max: int, k_max: int, threshold: float, seed: int, error: str | None = None,
                   reset_on_accept: bool = False, max_correspondences: int = 2000,
                   max_iterations: int = WALK_ITERATIONS, confidence: float = WALK_CONFIDENCE,
                   rejection_sigmas: float = WALK_REJECTION_SIGMAS,
                   local_optimization: bool = False, progress=None) -> IterativeResult:
    """Algorithm 1 on camera 1's tracks and camera 2's interpolated trajectories.

    Each RANSAC sees every k-th sample of camera 1, k fixed for the walk so that camera 1 gives at
    most max_correspondences: inlier counts stay proportional to the overlap, as in the paper. The
    walk's RANSACs are plain (local_optimization=False), as published; synchronize refines the end."""
    if not 0 <= p_min <= p_max:
        raise ValueError(f"need 0 <= p_min <= p_max, got p_min={p_min}, p_max={p_max}")
    if k_max < 1:
        raise ValueError(f"k_max must be at least 1, got {k_max}")
    thinned = cam1.every(max(1, -(-cam1.n_samples // max_correspondences)))
    j = int(round(beta0))
    result = IterativeResult(beta=float(beta0), estimate=None)
    best_inliers, p, skipped = -1, p_min, 0
    for k in range(k_max):
        d = 2.0**p
        runs = []
        for direction in (1, -1):
            data = correspondences(thinned, cam2, j, rho, direction * d)
            runs.append(ransac(data, model=model, solver=solver, beta0=j, d=direction * d, threshold=threshold,
                               seed=seed + result.n_ransac, error=error, max_iterations=max_iterations,
                               confidence=confidence, rejection_sigmas=rejection_sigmas,
                               local_optimization=local_optimization))
            result.n_ransac += 1
        chosen = max(runs, key=lambda e: e.n_inliers)
        accepted = chosen.n_inliers > best_inliers and chosen.matrix is not None
        for run in runs:
            result.trace.append(TraceStep(k, run.d, j, run.n_inliers, run.beta, run is chosen, accepted and run is chosen))
        if progress is not None:
            progress(k, chosen)
        if accepted:
            best_inliers = chosen.n_inliers
            result.beta = chosen.beta  # j + dbeta: the sub-frame estimate of this step
            result.estimate = chosen
            j += int(round(chosen.dbeta))
            skipped = 0
            if reset_on_accept:
                p = p_min
        else:
            skipped += 1
            if skipped > p_max:
                result.converged = True
                break
            p = p + 1 if p < p_max else p_min
    return result
