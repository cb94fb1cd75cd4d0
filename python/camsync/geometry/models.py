"""The models (F, H), their solvers, inlier thresholds and error functions.

The solvers and their sample sizes come from the C++ core's registry (solvers/registry.h), the one
table that RANSAC, the bindings, the benchmark and this module read.
"""

from __future__ import annotations

import numpy as np

from .. import native

MODELS = ("F", "H")
# The solvers a RANSAC may run per model (the reference variants are for the benchmark).
SOLVERS = {m: tuple(s.name for s in native.solver_registry() if s.model == m and not s.reference) for m in MODELS}
DEFAULT_SOLVER = {"F": "f_beta_8pt", "H": "h_beta_5pt"}
CLASSICAL_SOLVER = {"F": "f_7pt", "H": "h_4pt"}  # no time shift
# Inlier thresholds in pixels: Sampson distance for F, symmetric transfer error for H.
DEFAULT_THRESHOLD = {"F": 2.0, "H": 4.0}
# Error functions: "sampson" or "symmetric_epipolar" for F, "transfer" (symmetric) for H.
ERRORS = {"F": ("sampson", "symmetric_epipolar"), "H": ("transfer",)}
DEFAULT_ERROR = {"F": "sampson", "H": "transfer"}


def check_model(model) -> str:
    if model not in MODELS:
        raise ValueError(f"model must be 'F' or 'H', got {model!r}")
    return model


def check_solver(model: str, solver: str | None) -> str:
    solver = DEFAULT_SOLVER[model] if solver is None else solver
    if solver not in SOLVERS[model]:
        raise ValueError(f"solver for model {model!r} must be one of {SOLVERS[model]}, got {solver!r}")
    return solver


def check_error(model: str, error: str | None) -> str:
    error = DEFAULT_ERROR[model] if error is None else error
    if model == "H" and error != "transfer":
        raise ValueError(f"a homography uses the symmetric transfer error ('transfer'), got {error!r}")
    if error not in ERRORS[model]:
        raise ValueError(f"error must be one of {ERRORS[model]} for model {model!r}, got {error!r}")
    return error


def errors(matrix, x1, x2, error: str) -> np.ndarray:
    """Per-point errors in pixels of (x1, x2) under F or H ("sampson", "symmetric_epipolar", "transfer")."""
    matrix = np.ascontiguousarray(matrix, dtype=np.float64)
    return native.errors(matrix, np.ascontiguousarray(x1, dtype=np.float64),
                        np.ascontiguousarray(x2, dtype=np.float64), error)
