"""One RANSAC at one interpolation distance: camsync.estimate."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _core
from .tracks import Correspondences, Tracks, correspondences, trajectories

MODELS = ("F", "H")
DEFAULT_SOLVER = {"F": "f_beta_8pt", "H": "h_beta_5pt"}
CLASSICAL_SOLVER = {"F": "f_7pt", "H": "h_4pt"}  # no time shift
SOLVERS = {"F": ("f_beta_8pt", "f_beta_9pt", "f_7pt"), "H": ("h_beta_5pt", "h_4pt")}
# Inlier thresholds in pixels: Sampson distance for F, symmetric transfer error for H.
DEFAULT_THRESHOLD = {"F": 2.0, "H": 4.0}
# Error functions: "sampson" or "symmetric_epipolar" for F, "transfer" (symmetric) for H.
DEFAULT_ERROR = {"F": "sampson", "H": "transfer"}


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
    n_correspondences: int
    iterations: int
    score: float
    d: float


def check_model(model: str) -> str:
    if model not in MODELS:
        raise ValueError(f"model must be 'F' or 'H', got {model!r}")
    return model


def check_solver(model: str, solver: str | None) -> str:
    solver = solver or DEFAULT_SOLVER[model]
    if solver not in SOLVERS[model]:
        raise ValueError(f"solver for model {model!r} must be one of {SOLVERS[model]}, got {solver!r}")
    return solver


def ransac(data: Correspondences, *, model: str, solver: str, beta0: float, d: float, threshold: float,
           seed: int, error: str | None = None, max_iterations: int = 500, confidence: float = 0.9999,
           local_optimization: bool = True, rejection_sigmas: float = 3.0) -> Estimate:
    """One RANSAC on prepared correspondences (the path every higher level takes)."""
    if len(data) == 0:
        return Estimate(None, beta0, 0.0, np.zeros(0, bool), 0, 0.0, 0, 0, np.inf, d)
    r = _core.ransac(data.x1, data.u, data.v, solver, error=error or DEFAULT_ERROR[model],
                     threshold=threshold, max_iterations=max_iterations, confidence=confidence, seed=seed,
                     local_optimization=local_optimization, rejection_sigmas=rejection_sigmas)
    return Estimate(r["matrix"], beta0 + r["beta"], r["beta"], r["inliers"], r["n_inliers"], r["inlier_ratio"],
                    len(data), r["iterations"], r["score"], d)


def errors(matrix, x1, x2, error: str) -> np.ndarray:
    """Per-point errors in pixels of (x1, x2) under F or H ("sampson", "symmetric_epipolar", "transfer")."""
    matrix = np.ascontiguousarray(matrix, dtype=np.float64)
    return _core.errors(matrix, np.ascontiguousarray(x1, dtype=np.float64),
                        np.ascontiguousarray(x2, dtype=np.float64), error)


def estimate(cam1, cam2, model: str = "F", d: float = 1, beta0: float = 0.0, rho: float = 1.0,
             solver: str | None = None, threshold: float | None = None, seed: int = 0, *,
             error: str | None = None, interpolation: str = "linear", max_gap: float = 2.0,
             max_iterations: int = 2000) -> Estimate:
    """One RANSAC of F (or H) and the time shift at one interpolation distance d.

    Camera-1 samples at frames i are matched with camera 2's trajectory at j0 = rho * i + beta0;
    the solver estimates the correction dbeta (frames of camera 2) and the model, so that
    beta = beta0 + dbeta. d > 0 looks forward, d < 0 backward. error: "sampson" (default) or
    "symmetric_epipolar" for F, "transfer" for H.
    """
    model = check_model(model)
    solver = check_solver(model, solver)
    if not rho > 0:
        raise ValueError(f"rho must be positive, got {rho}")
    cam1, cam2 = Tracks.coerce(cam1, "cam1"), Tracks.coerce(cam2, "cam2")
    if len(cam1) != len(cam2):
        raise ValueError(f"cam1 has {len(cam1)} track(s) but cam2 has {len(cam2)}: track k must see the same point")
    data = correspondences(cam1, trajectories(cam2, interpolation, max_gap), beta0, rho, d)
    return ransac(data, model=model, solver=solver, beta0=beta0, d=d,
                  threshold=threshold or DEFAULT_THRESHOLD[model], seed=seed, error=error,
                  max_iterations=max_iterations)
