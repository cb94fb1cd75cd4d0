"""The high-level API: camsync.synchronize."""

from __future__ import annotations

import secrets
from dataclasses import dataclass, field

import numpy as np

from .estimate import DEFAULT_THRESHOLD, Estimate, check_model, check_solver, ransac
from .iterative import VARIANTS, TraceStep, iterative_sync
from .tracks import Tracks, correspondences, trajectories

METHODS = ("iterative", "auto")
# Coarse search of method="auto": candidates SCAN_SPACING frames apart, each a short RANSAC with
# interpolation distance SCAN_D (a time-shift solver reaches shifts of about d).
SCAN_D = 8.0
SCAN_SPACING = 12.0
SCAN_ITERATIONS = 200
MIN_OVERLAP_SHARE = 0.2  # of camera 1's samples, for a candidate to count
SCAN_MAX_CORRESPONDENCES = 1000  # each candidate's RANSAC sees an evenly spaced subset

# Evidence below which a result is marked unreliable.
MIN_CORRESPONDENCES = 30
MIN_INLIER_RATIO = 0.3
MIN_MEDIAN_SPEED = 0.5  # px per frame: slower motion leaves the shift unobservable
# A true shift stands out: a model without time shift fits clearly more points at beta than at
# beta +- PEAK_OFFSET frames (measured on the synthetic scenes: 1.7-3.5 at the truth, below 1.2
# where the walk got lost).
PEAK_OFFSET = 3.0
MIN_PEAK_CONTRAST = 1.5
CLASSICAL_SOLVER = {"F": "f_7pt", "H": "h_4pt"}


def peak_contrast(cam1, trajectory, *, beta, rho, model, threshold, seed) -> float:
    """Inlier ratio of the classical solver at beta over the larger one at beta +- PEAK_OFFSET."""
    ratios = []
    for offset in (0.0, -PEAK_OFFSET, PEAK_OFFSET):
        data = correspondences(cam1, trajectory, beta + offset, rho, 1.0)
        ratios.append(ransac(data, model=model, solver=CLASSICAL_SOLVER[model], beta0=beta + offset, d=1.0,
                             threshold=threshold, seed=seed, local_optimization=False).inlier_ratio)
    return ratios[0] / max(ratios[1], ratios[2], 1e-3)


@dataclass
class SyncResult:
    """Camera 1's frame i corresponds to camera 2's frame j = rho * i + beta.

    beta: shift in frames of camera 2; offset_seconds = beta / fps2 when fps2 is known (positive:
    camera 2 started earlier). matrix: F (x2^T F x1 = 0) or H (x2 ~ H x1), unit norm.
    reliable is False when the evidence is too weak; reasons says why."""

    beta: float
    rho: float
    model: str
    matrix: np.ndarray | None
    inlier_ratio: float
    n_inliers: int
    n_correspondences: int
    n_ransac: int
    reliable: bool
    reasons: list[str] = field(default_factory=list)
    trace: list[TraceStep] = field(default_factory=list)
    fps1: float | None = None
    fps2: float | None = None
    median_speed: float = 0.0
    peak_contrast: float = 0.0  # see camsync.sync.peak_contrast
    scan: list[tuple[float, int]] = field(default_factory=list)  # method="auto": (candidate, inliers)
    inliers: np.ndarray | None = None  # over the final correspondences
    final: Estimate | None = None

    @property
    def offset_seconds(self) -> float | None:
        return None if self.fps2 is None else self.beta / self.fps2

    def mapping(self, i):
        """Camera-2 frame(s) j for camera-1 frame(s) i."""
        return self.rho * np.asarray(i, dtype=float) + self.beta

    def summary(self) -> str:
        lines = [f"beta    {self.beta:+.3f} frames of camera 2"]
        if self.offset_seconds is not None:
            lines.append(f"offset  {self.offset_seconds:+.4f} s (positive: camera 2 started earlier)")
        lines += [
            f"rho     {self.rho:.6f}",
            f"model   {self.model}, inliers {self.n_inliers}/{self.n_correspondences} ({100 * self.inlier_ratio:.1f} %)",
            f"RANSACs {self.n_ransac}",
            f"reliable {'yes' if self.reliable else 'no: ' + '; '.join(self.reasons)}",
        ]
        return "\n".join(lines)


def _positive_or_none(value, name):
    if value is not None and not (np.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a positive number, got {value}")
    return value


def coarse_search(cam1, trajectory, *, rho, model, solver, threshold, seed):
    """Candidate shifts over every shift that leaves enough overlap, each scored by a short RANSAC;
    returns (best shift, [(candidate, inliers)], RANSACs run)."""
    first1, last1 = cam1.frame_range
    first2 = min(t.frames[0] for t in trajectory)
    last2 = max(t.frames[-1] for t in trajectory)
    # j = rho * i + beta must map camera 1's span onto camera 2's with some overlap.
    low, high = first2 - rho * last1, last2 - rho * first1
    candidates = np.arange(low, high + SCAN_SPACING, SCAN_SPACING)
    min_overlap = MIN_OVERLAP_SHARE * cam1.n_samples
    scores, best, best_inliers = [], 0.0, -1
    for k, candidate in enumerate(candidates):
        inliers = 0
        for direction in (1.0, -1.0):
            data = correspondences(cam1, trajectory, float(candidate), rho, direction * SCAN_D)
            if len(data) < min_overlap:
                continue
            data = data.subset(SCAN_MAX_CORRESPONDENCES)
            e = ransac(data, model=model, solver=solver, beta0=float(candidate), d=direction * SCAN_D,
                       threshold=threshold, seed=seed + k, max_iterations=SCAN_ITERATIONS)
            if e.n_inliers > inliers and abs(e.dbeta) <= SCAN_SPACING:
                inliers, shift = e.n_inliers, e.beta
        scores.append((float(candidate), inliers))
        if inliers > best_inliers:
            best_inliers, best = inliers, shift if inliers > 0 else float(candidate)
    return best, scores, 2 * len(candidates)


def synchronize(cam1, cam2, *, model: str = "F", rho: float = 1.0, method: str = "iterative", beta0: float = 0.0,
                p_min: int = 0, p_max: int = 6, k_max: int = 50, threshold: float | None = None,
                seed: int | None = None, fps1: float | None = None, fps2: float | None = None,
                variant: str | None = None, solver: str | None = None, interpolation: str = "linear",
                max_gap: float = 2.0, error: str | None = None, refine: bool = True, progress=None) -> SyncResult:
    """Time shift (and the model F or H) between two cameras from their tracks.

    cam1, cam2: camsync.Tracks, an (n, 3) array of rows [frame, x, y], or a list of such arrays
    (track k of both cameras sees the same point). rho = fps2 / fps1 is the time scale.
    method="auto": a coarse search over every shift with enough overlap (beta0 is ignored), then
    Algorithm 1 from the best candidate. method="iterative": the paper's Algorithm 1 from beta0 (variant "pmax0", "pmax6" or "pmaxvar"
    sets p_min/p_max as in the paper), then, with refine=True, one more RANSAC with local
    optimisation linearised at the estimate for the sub-frame shift.
    """
    model = check_model(model)
    solver = check_solver(model, solver)
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    if rho is None or not (np.isfinite(rho) and rho > 0):
        raise ValueError(f"rho must be a positive number, got {rho}")
    if not np.isfinite(beta0):
        raise ValueError(f"beta0 must be finite, got {beta0}")
    fps1, fps2 = _positive_or_none(fps1, "fps1"), _positive_or_none(fps2, "fps2")
    reset_on_accept = False
    if variant is not None:
        if variant not in VARIANTS:
            raise ValueError(f"variant must be one of {tuple(VARIANTS)}, got {variant!r}")
        p_min, p_max, reset_on_accept = (VARIANTS[variant][k] for k in ("p_min", "p_max", "reset_on_accept"))
    cam1, cam2 = Tracks.coerce(cam1, "cam1"), Tracks.coerce(cam2, "cam2")
    if len(cam1) != len(cam2):
        raise ValueError(f"cam1 has {len(cam1)} track(s) but cam2 has {len(cam2)}: track k must see the same point")
    threshold = threshold or DEFAULT_THRESHOLD[model]
    if not threshold > 0:
        raise ValueError(f"threshold must be positive, got {threshold}")
    seed = secrets.randbits(32) if seed is None else int(seed)

    trajectory = trajectories(cam2, interpolation, max_gap)
    scan, n_scan = [], 0
    if method == "auto":
        beta0, scan, n_scan = coarse_search(cam1, trajectory, rho=rho, model=model, solver=solver,
                                            threshold=threshold, seed=seed)
    walk = iterative_sync(cam1, trajectory, model=model, solver=solver, rho=rho, beta0=beta0, p_min=p_min,
                          p_max=p_max, k_max=k_max, threshold=threshold, seed=seed, error=error,
                          reset_on_accept=reset_on_accept, progress=progress)
    beta, final, n_ransac = walk.beta, walk.estimate, walk.n_ransac + n_scan
    data = correspondences(cam1, trajectory, beta, rho, 1.0)
    if refine and final is not None:
        refined = ransac(data, model=model, solver=solver, beta0=beta, d=1.0, threshold=threshold,
                         seed=seed + n_ransac, error=error)
        n_ransac += 1
        # The refinement linearises at the estimate; a correction beyond a frame means the walk had
        # not converged, and the walk's own answer stands.
        if refined.matrix is not None and abs(refined.dbeta) < 1.0 and refined.n_inliers >= final.n_inliers * 0.9:
            beta, final = refined.beta, refined
    speeds = np.linalg.norm(data.v, axis=1)
    median_speed = float(np.median(speeds)) if len(speeds) else 0.0

    reasons = []
    if final is None:
        reasons.append("no model found")
    if len(data) < MIN_CORRESPONDENCES:
        reasons.append(f"only {len(data)} correspondences at the estimate (need {MIN_CORRESPONDENCES})")
    if median_speed < MIN_MEDIAN_SPEED:
        reasons.append(f"too little motion: median {median_speed:.2f} px/frame")
    ratio = final.inlier_ratio if final is not None else 0.0
    if ratio < MIN_INLIER_RATIO:
        reasons.append(f"inlier ratio {ratio:.2f} below {MIN_INLIER_RATIO}")
    contrast = peak_contrast(cam1, trajectory, beta=beta, rho=rho, model=model, threshold=threshold, seed=seed)
    n_ransac += 3
    if contrast < MIN_PEAK_CONTRAST:
        reasons.append(f"no clear optimum: inliers at beta only {contrast:.2f}x those {PEAK_OFFSET:g} frames away")
    if not walk.converged:
        reasons.append(f"the walk did not converge within k_max={k_max} steps")
    return SyncResult(beta=float(beta), rho=float(rho), model=model, matrix=None if final is None else final.matrix,
                      inlier_ratio=ratio, n_inliers=0 if final is None else final.n_inliers,
                      n_correspondences=0 if final is None else final.n_correspondences, n_ransac=n_ransac,
                      reliable=not reasons, reasons=reasons, trace=walk.trace, fps1=fps1, fps2=fps2,
                      median_speed=median_speed, peak_contrast=contrast, scan=scan, inliers=None if final is None else final.inliers, final=final)
