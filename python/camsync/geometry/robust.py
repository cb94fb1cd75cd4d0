"""One RANSAC at one linearisation: camsync.estimate, and the call every higher level makes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..fields import checked, option
from ..native import RansacOptions
from ..native import ransac as native_ransac
from ..native import ransac_options as native_options
from ..tracks.container import Tracks
from ..tracks.correspondences import Correspondences
from ..tracks.curve import INTERPOLATIONS, MAX_GAP, correspondences, track_curves
from ..validate import SEED_LIMIT, check_count, check_finite, check_positive, check_seed
from .models import DEFAULT_THRESHOLD, check_error, check_model, check_solver

MAX_ITERATIONS = 10**7  # a RANSAC's iterations (the core counts them in 32 bits)
RANSAC_ITERATIONS = 500  # a RANSAC's iteration cap unless its caller sets one


def check_iterations(value, name: str) -> int:
    """A check: an iteration cap the core can count (1 to MAX_ITERATIONS)."""
    value = check_count(value, name, 1)
    if value > MAX_ITERATIONS:
        raise ValueError(f"{name} must be at most {MAX_ITERATIONS}, got {value}")
    return value


@dataclass(frozen=True)
class EstimateOptions:
    """camsync.estimate's settings beyond the model, the linearisation, the solver and the seed."""

    error: str | None = option(None, "sampson (default) or symmetric_epipolar for F, transfer for H.")
    interpolation: str = option("linear", "Camera 2's interpolation within runs of samples.",
                                choices=INTERPOLATIONS)
    max_gap: float = option(MAX_GAP, "Camera 2's longest gap interpolated across, frames of camera 2.",
                            check_positive)
    max_iterations: int = option(2000, "RANSAC's iteration cap.", check_iterations)


@dataclass
class Estimate:
    """The result of one RANSAC at the linearisation (beta0, rho, d).

    beta = beta0 + dbeta is the estimated shift in frames of camera 2; matrix is F or H
    (camera 1 -> camera 2), None when no model was found."""

    matrix: np.ndarray | None
    beta: float
    dbeta: float
    inliers: np.ndarray
    n_inliers: int
    inlier_ratio: float
    n_overlap: int
    iterations: int
    score: float
    d: float

    def __repr__(self) -> str:
        found = "no model" if self.matrix is None else f"beta {self.beta:+.3f}"
        return (f"Estimate({found}, {self.n_inliers}/{self.n_overlap} inliers, d {self.d:g}, "
                f"{self.iterations} iterations)")


def ransac_options(*, threshold: float, seed: int, max_iterations: int = RANSAC_ITERATIONS,
                   **rest) -> RansacOptions:
    """The core's RansacOptions for one RANSAC of the package (any seed wraps into the core's 64
    bits); rest: further fields of RansacOptions (confidence, local_optimization,
    optimize_each_best: local optimisation of every new best model rather than of the final one,
    docs/PERFORMANCE.md measures both; rejection_sigmas)."""
    return native_options(threshold=threshold, seed=seed % SEED_LIMIT, max_iterations=max_iterations, **rest)


def ransac(data: Correspondences, *, solver: str, error: str, beta0: float, d: float,
           options: RansacOptions) -> Estimate:
    """One RANSAC on prepared correspondences linearised at beta0 with interpolation distance d
    (the path every higher level takes; arguments already checked)."""
    if len(data) == 0:
        return Estimate(None, beta0, 0.0, np.zeros(0, bool), 0, 0.0, 0, 0, np.inf, d)
    fit = native_ransac(data.x1, data.u, data.v, solver, error, options)
    stats = fit.stats
    return Estimate(fit.matrix, beta0 + fit.beta, fit.beta, fit.inliers, stats.inliers, stats.inlier_ratio,
                    len(data), stats.iterations, stats.score, d)


def estimate(cam1, cam2, model: str = "F", d: float = 1, beta0: float = 0.0, rho: float = 1.0,
             solver: str | None = None, threshold: float | None = None, seed: int = 0, *,
             options: EstimateOptions | None = None) -> Estimate:
    """One RANSAC of F (or H) and the time shift at one interpolation distance d.

    Camera-1 samples at frames i are matched with camera 2's track curves at j0 = rho * i + beta0;
    the solver estimates the correction dbeta (frames of camera 2) and the model, so that
    beta = beta0 + dbeta.

    Parameters
    ----------
    cam1, cam2 : camsync.Tracks, (n, 3) arrays of rows [frame, x, y], or lists of them
        Track k of both cameras sees the same point.
    model : "F" or "H"
    d : float
        The interpolation distance in frames of camera 2 (> 0 forward, < 0 backward, not 0).
    beta0, rho : float
        The linearisation point j0 = rho * i + beta0.
    solver : str, optional
        A time-shift or classical solver (camsync.geometry.solvers; default f_beta_8pt or h_beta_5pt).
    threshold : float, optional
        Inlier threshold in pixels (default 2 for F, 4 for H).
    seed : int
        Random seed in [0, 2**64).
    options : camsync.EstimateOptions, optional
        The error function, camera 2's interpolation ("linear" or "cubic") inside runs with gaps of
        at most max_gap frames, and RANSAC's iteration cap.

    Returns
    -------
    Estimate
        The model, beta and dbeta, the inlier mask and counts, iterations and score.

    Raises
    ------
    ValueError
        On bad input: tracks, non-finite or out-of-range numbers, unknown names.
    """
    model = check_model(model)
    solver = check_solver(model, solver)
    if options is not None and not isinstance(options, EstimateOptions):
        raise ValueError(f"options must be a camsync.EstimateOptions, got {type(options).__name__}")
    o = checked(options or EstimateOptions())
    error = check_error(model, o.error)
    d, beta0 = check_finite(d, "d"), check_finite(beta0, "beta0")
    if d == 0:
        raise ValueError("interpolation distance d must be non-zero")
    rho = check_positive(rho, "rho")
    threshold = DEFAULT_THRESHOLD[model] if threshold is None else check_positive(threshold, "threshold")
    seed = check_seed(seed)
    cam1, cam2 = Tracks.coerce_pair(cam1, cam2)
    data = correspondences(cam1, track_curves(cam2, o.interpolation, o.max_gap), beta0, rho, d)
    return ransac(data, solver=solver, beta0=beta0, d=d, error=error,
                  options=ransac_options(threshold=threshold, seed=seed, max_iterations=o.max_iterations))
