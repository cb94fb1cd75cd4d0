"""The high-level API: camsync.synchronize."""

from __future__ import annotations

import secrets
from dataclasses import dataclass, field

import numpy as np

from .camera import Camera
from .estimate import DEFAULT_THRESHOLD, check_model, check_solver, ransac
from .evidence import MIN_SPEED, Evidence, evidence, median_speed, sample_masks
from .iterative import VARIANTS, WALK_SOLVER, TraceStep, iterative_sync
from .refine import refine_mapping
from .search import Candidate, SearchResult, global_search
from .timescale import common_ratios
from .tracks import Tracks, correspondences, trajectories, without_spikes

METHODS = ("auto", "iterative")

# Evidence below which a result is marked unreliable (measured on the synthetic scenes and the
# drone recordings, docs/EVALUATION.md).
MIN_CORRESPONDENCES = 30
MIN_INLIER_RATIO = 0.3  # inliers over the overlap at the estimate
MIN_TIME_CONTRAST = 1.3  # inliers at beta over those at beta +- delta (camsync.evidence)
MIN_RUNNER_UP_CONTRAST = 1.5  # method="auto": evidence of the best over the best elsewhere
MIN_OVERLAP_SHARE = 0.25  # of the shorter recording's samples
SPIKE_THRESHOLDS = 5.0  # method="auto" drops camera-2 samples this many thresholds off their running median


@dataclass
class SyncResult:
    """Camera 1's frame i corresponds to camera 2's frame j = rho * i + beta.

    beta: shift in frames of camera 2; offset_seconds = beta / fps2 when fps2 is known (positive:
    camera 2 started earlier). matrix: F (x2^T F x1 = 0) or H (x2 ~ H x1), unit norm, on
    undistorted pixels when cameras were given. beta_std, rho_std: standard errors of the final
    refinement (NaN when there was none). reliable is False when the evidence is too weak;
    reasons says why and score() gives the numbers behind it."""

    beta: float
    rho: float
    model: str
    matrix: np.ndarray | None
    inlier_ratio: float  # inliers over the overlap at the estimate
    n_inliers: int
    n_correspondences: int  # the overlap: camera-1 samples with camera 2's trajectory at rho * i + beta
    n_ransac: int
    reliable: bool
    reasons: list[str] = field(default_factory=list)
    method: str = "auto"
    beta_std: float = float("nan")
    rho_std: float = float("nan")
    trace: list[TraceStep] = field(default_factory=list)  # method="iterative": the walk
    fps1: float | None = None
    fps2: float | None = None
    median_speed: float = 0.0
    evidence: Evidence | None = None
    runner_up_contrast: float = float("nan")  # method="auto"
    overlap_share: float = 0.0
    search: SearchResult | None = None  # method="auto"
    inliers: np.ndarray | None = None  # over camera 1's samples, tracks concatenated

    @property
    def offset_seconds(self) -> float | None:
        return None if self.fps2 is None else self.beta / self.fps2

    @property
    def scan(self) -> list[Candidate]:
        """method="auto": every candidate of the global search."""
        return [] if self.search is None else self.search.scan

    def mapping(self, i):
        """Camera-2 frame(s) j for camera-1 frame(s) i."""
        return self.rho * np.asarray(i, dtype=float) + self.beta

    def score(self) -> dict:
        """The evidence behind `reliable`."""
        return {
            "inliers": self.n_inliers,
            "overlap": self.n_correspondences,
            "overlap_share": self.overlap_share,
            "inlier_ratio": self.inlier_ratio,
            "median_speed": self.median_speed,
            "time_contrast": None if self.evidence is None else self.evidence.contrast,
            "runner_up_contrast": None if not np.isfinite(self.runner_up_contrast) else self.runner_up_contrast,
        }

    def summary(self) -> str:
        std = "" if not np.isfinite(self.beta_std) else f" +- {self.beta_std:.3f}"
        lines = [f"beta    {self.beta:+.3f}{std} frames of camera 2"]
        if self.offset_seconds is not None:
            lines.append(f"offset  {self.offset_seconds:+.4f} s (positive: camera 2 started earlier)")
        rho_std = "" if not np.isfinite(self.rho_std) else f" +- {self.rho_std:.2g}"
        lines += [
            f"rho     {self.rho:.6f}{rho_std}",
            f"model   {self.model}, inliers {self.n_inliers}/{self.n_correspondences} ({100 * self.inlier_ratio:.1f} %)",
            f"RANSACs {self.n_ransac} ({self.method})",
            f"reliable {'yes' if self.reliable else 'no: ' + '; '.join(self.reasons)}",
        ]
        return "\n".join(lines)


def _positive_or_none(value, name):
    if value is not None and not (np.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a positive number, got {value}")
    return value


def _check_camera(camera, name):
    if camera is not None and not isinstance(camera, Camera):
        raise ValueError(f"{name} must be a camsync.Camera, got {type(camera).__name__}")
    return camera


def synchronize(cam1, cam2, *, model: str = "F", rho: float | None = None, method: str = "auto",
                beta0: float = 0.0, camera1: Camera | None = None, camera2: Camera | None = None,
                p_min: int = 0, p_max: int = 6, k_max: int = 50, threshold: float | None = None,
                seed: int | None = None, fps1: float | None = None, fps2: float | None = None,
                variant: str | None = None, solver: str | None = None, interpolation: str = "linear",
                max_gap: float = 2.0, error: str | None = None, refine: bool = True, progress=None) -> SyncResult:
    """Time shift, time scale and the model F or H between two cameras from their tracks.

    cam1, cam2: camsync.Tracks, an (n, 3) array of rows [frame, x, y], or a list of such arrays
    (track k of both cameras sees the same point). camera1, camera2: optional camsync.Camera;
    points are undistorted with their K and distortion, and their fps stand in for fps1, fps2.
    rho = fps2 / fps1 is the nominal time scale (from fps1 and fps2 when not given).

    method="auto" (default): a global search over every shift with enough overlap (beta0 is
    ignored) at the nominal rho, or at every common frame-rate ratio when no rho or fps is known;
    the time scale refined from local shifts; then, with refine=True, Levenberg-Marquardt over
    (model, beta, rho) with a spline of camera 2's trajectory, giving beta_std and rho_std.
    method="iterative": the paper's Algorithm 1 from beta0 at a fixed rho (default 1; variant
    "pmax0", "pmax6" or "pmaxvar" sets p_min/p_max as in the paper), then, with refine=True, one
    more RANSAC with local optimisation linearised at the estimate for the sub-frame shift.
    solver: the time-shift solver of every RANSAC; by default f_beta_8pt for F (h_beta_5pt for H),
    except in the walk of method="iterative": camsync.iterative.WALK_SOLVER (f_beta_9pt for F).
    progress: called as progress(done, total) while the search or the walk runs.
    """
    model = check_model(model)
    walk_solver = check_solver(model, solver or WALK_SOLVER[model])
    solver = check_solver(model, solver)
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    if rho is not None and not (np.isfinite(rho) and rho > 0):
        raise ValueError(f"rho must be a positive number, got {rho}")
    if not np.isfinite(beta0):
        raise ValueError(f"beta0 must be finite, got {beta0}")
    camera1, camera2 = _check_camera(camera1, "camera1"), _check_camera(camera2, "camera2")
    fps1 = _positive_or_none(fps1 if fps1 is not None else getattr(camera1, "fps", None), "fps1")
    fps2 = _positive_or_none(fps2 if fps2 is not None else getattr(camera2, "fps", None), "fps2")
    if rho is None and fps1 is not None and fps2 is not None:
        rho = fps2 / fps1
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
    if camera1 is not None:
        cam1 = camera1.undistort(cam1)
    if camera2 is not None:
        cam2 = camera2.undistort(cam2)

    if method == "auto":
        # Gross detection errors in camera 2 spoil every correspondence built from them (a point
        # and a velocity: up to three samples each); the paper's walk sees the raw tracks.
        cam2 = without_spikes(cam2, SPIKE_THRESHOLDS * threshold)
    trajectory = trajectories(cam2, interpolation, max_gap)
    matrix, beta, beta_std, rho_std = None, float(beta0), float("nan"), float("nan")
    walk, search, reasons = None, None, []
    if method == "iterative":
        rho = 1.0 if rho is None else rho
        walk = iterative_sync(cam1, trajectory, model=model, solver=walk_solver, rho=rho, beta0=beta0, p_min=p_min,
                              p_max=p_max, k_max=k_max, threshold=threshold, seed=seed, error=error,
                              reset_on_accept=reset_on_accept,
                              progress=None if progress is None else lambda k, _: progress(k + 1, k_max))
        beta, final, n_ransac = walk.beta, walk.estimate, walk.n_ransac
        if refine and final is not None:
            refined = ransac(correspondences(cam1, trajectory, beta, rho, 1.0), model=model, solver=solver, beta0=beta,
                             d=1.0, threshold=threshold, seed=seed + n_ransac, error=error)
            n_ransac += 1
            # The refinement linearises at the estimate; a correction beyond a frame, or a tenth fewer
            # inliers, means the walk had not converged, and the walk's own answer stands. (Ratios:
            # the walk saw every k-th sample, the refinement sees them all.)
            if (refined.matrix is not None and abs(refined.dbeta) < 1.0
                    and refined.inlier_ratio >= final.inlier_ratio * 0.9):
                beta, final = refined.beta, refined
        matrix = None if final is None else final.matrix
        if not walk.converged:
            reasons.append(f"the walk did not converge within k_max={k_max} steps")
    else:
        rhos = [rho] if rho is not None else common_ratios()
        search = global_search(cam1, trajectory, rhos=rhos, model=model, solver=solver, threshold=threshold,
                               seed=seed, progress=progress)
        n_ransac = search.n_ransac
        if search.best is not None:
            matrix, beta, rho = search.best.estimate.matrix, search.best.beta, search.best.rho
            if refine:
                r = refine_mapping(cam1, cam2, trajectory, matrix, beta, rho, model=model, threshold=threshold,
                                   max_gap=max_gap)
                if r is not None:
                    matrix, beta, rho, beta_std, rho_std = r.matrix, r.beta, r.rho, r.beta_std, r.rho_std
        if search.contrast < MIN_RUNNER_UP_CONTRAST:
            reasons.append(f"no clear optimum: evidence only {search.contrast:.2f}x that of the runner-up")
    rho = 1.0 if rho is None else rho  # no model and no frame rates: report the nominal 1
    speed = median_speed(cam1, trajectory, beta, rho)
    if matrix is None:
        reasons.insert(0, "no model found")
        mask = np.zeros(cam1.n_samples, bool)
        overlap, ev = 0, None
    else:
        mask, valid = sample_masks(cam1, trajectory, matrix, beta, rho, model, threshold, error)
        ev = evidence(cam1, trajectory, matrix, beta, rho, model=model, threshold=threshold, error=error, speed=speed)
        overlap = int(valid.sum())
    n_inliers = int(mask.sum())
    ratio = n_inliers / overlap if overlap else 0.0
    shorter = min(cam1.n_samples, cam2.n_samples / rho)
    share = overlap / shorter if shorter > 0 else 0.0
    if overlap < MIN_CORRESPONDENCES:
        reasons.append(f"only {overlap} correspondences at the estimate (need {MIN_CORRESPONDENCES})")
    elif share < MIN_OVERLAP_SHARE:
        reasons.append(f"the overlap holds only {100 * share:.0f} % of the shorter recording")
    if speed < MIN_SPEED:
        reasons.append(f"too little motion: median {speed:.2f} px/frame")
    if ratio < MIN_INLIER_RATIO:
        reasons.append(f"inlier ratio {ratio:.2f} below {MIN_INLIER_RATIO}")
    if ev is not None and ev.contrast < MIN_TIME_CONTRAST:
        reasons.append(f"time does not matter: {ev.inliers} inliers at beta, {ev.shifted_inliers} "
                       f"{ev.delta:.1f} frames away")
    return SyncResult(beta=float(beta), rho=float(rho), model=model, matrix=matrix, inlier_ratio=ratio,
                      n_inliers=n_inliers, n_correspondences=overlap, n_ransac=n_ransac, reliable=not reasons,
                      reasons=reasons, method=method, beta_std=beta_std, rho_std=rho_std,
                      trace=[] if walk is None else walk.trace, fps1=fps1, fps2=fps2, median_speed=speed,
                      evidence=ev, runner_up_contrast=np.nan if search is None else search.contrast,
                      overlap_share=share, search=search, inliers=mask)

