"""Minimal and classical solvers, following docs/CONVENTIONS.md.

Inputs are (n, 2) arrays of pixel coordinates: ``x1`` camera-1 samples s_i, ``x2`` camera-2
points u_i at the linearisation point, ``v`` camera-2 velocities in pixels per frame. The
time-shift solvers find F (or H) and beta with

    (x2_i + beta * v_i)^T F x1_i = 0        or        H x1_i ~ x2_i + beta * v_i,

beta in frames of camera 2 (the correction to the current shift estimate). They return
``models`` of shape (k, 3, 3), unit Frobenius norm, and ``betas`` of shape (k,): every real
solution, k = 0 when there is none. Classical solvers return ``models`` only.

Bad input (wrong shapes, too few points, NaN or inf) raises ValueError. Degenerate but
well-shaped input (collinear or repeated points, zero velocities) returns zero or more finite
solutions.
"""

from __future__ import annotations

import numpy as np

from .. import native

__all__ = ["f_beta_8pt", "f_beta_9pt", "h_beta_5pt", "f_7pt", "f_8pt", "h_4pt", "p_beta_6pt", "pose_beta_3p5pt"]


def _as_float64(array, name: str) -> np.ndarray:
    """A C-contiguous float64 view or copy of `array`; ValueError when it is not numeric."""
    if type(array) is np.ndarray and array.dtype == np.float64 and array.flags.c_contiguous:
        return array  # the common case costs nothing
    try:
        return np.ascontiguousarray(array, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{name} must be a numeric array of shape (n, 2): {error}") from None


def f_beta_8pt(x1, x2, v, *, root_finder: str = "sturm") -> tuple[np.ndarray, np.ndarray]:
    """F and time shift from exactly 8 correspondences: up to 16 real solutions.

    Solves (x2_i + beta v_i)^T F x1_i = 0 with det F = 0. beta is the hidden variable: det F(beta)
    is a degree-16 polynomial whose real roots are found with Sturm sequences
    (``root_finder="sturm"``) or from the companion matrix (``"companion"``, the slower reference).

    Parameters
    ----------
    x1, x2, v : (8, 2) arrays
        Camera-1 points, camera-2 points at the linearisation point and their velocities (px per frame).
    root_finder : "sturm" or "companion"

    Returns
    -------
    models : (k, 3, 3), unit Frobenius norm
    betas : (k,), frames of camera 2

    Raises
    ------
    ValueError
        Wrong shapes or point counts, NaN or inf, unknown method names.
    """
    return native.f_beta_8pt(_as_float64(x1, "x1"), _as_float64(x2, "x2"), _as_float64(v, "v"), root_finder)


def f_beta_9pt(x1, x2, v, *, enforce_rank2: bool = False, method: str = "polynomial") -> tuple[np.ndarray, np.ndarray]:
    """F and time shift from exactly 9 correspondences as a generalized eigenproblem: up to 6.

    (M1 + beta M2) f = 0 reduced to 6x6 (three eigenvalues of the 9x9 pencil are infinite). The
    eigenvalues are the real roots of det(M1' + beta M2') (``method="polynomial"``, exact minors and
    Sturm sequences) or come from shift-and-invert and Eigen's real Schur form (``"shift-invert"``,
    the slower reference). F solves the 9 linear equations and is in general not of rank 2;
    ``enforce_rank2=True`` returns the nearest rank-2 matrix instead.

    Parameters
    ----------
    x1, x2, v : (9, 2) arrays
        As f_beta_8pt's.
    enforce_rank2 : bool
    method : "polynomial" or "shift-invert"

    Returns
    -------
    models : (k, 3, 3), unit Frobenius norm
    betas : (k,), frames of camera 2

    Raises
    ------
    ValueError
        Wrong shapes or point counts, NaN or inf, unknown method names.
    """
    return native.f_beta_9pt(_as_float64(x1, "x1"), _as_float64(x2, "x2"), _as_float64(v, "v"), enforce_rank2, method)


def h_beta_5pt(x1, x2, v, *, method: str = "elimination") -> tuple[np.ndarray, np.ndarray]:
    """H and time shift from 4.5 correspondences (pass exactly 5 points): up to 3 solutions.

    Uses both equations of points 1-4 and the x-equation of point 5. ``method="elimination"``:
    the paper's elimination to a 3x3 problem (a cubic in beta); ``"gep"``: the 9x9 generalized
    eigenvalue problem solved by QZ, the slower reference.

    Parameters
    ----------
    x1, x2, v : (5, 2) arrays
        As f_beta_8pt's; point 5 contributes its x-equation only.
    method : "elimination" or "gep"

    Returns
    -------
    models : (k, 3, 3), unit Frobenius norm
    betas : (k,), frames of camera 2

    Raises
    ------
    ValueError
        Wrong shapes or point counts, NaN or inf, unknown method names.
    """
    return native.h_beta_5pt(_as_float64(x1, "x1"), _as_float64(x2, "x2"), _as_float64(v, "v"), method)


def f_7pt(x1, x2) -> np.ndarray:
    """The classical 7-point fundamental matrix (exactly 7 points, no time shift): 1 or 3 models.

    Parameters
    ----------
    x1, x2 : (7, 2) arrays

    Returns
    -------
    models : (k, 3, 3), k = 1 or 3, unit Frobenius norm

    Raises
    ------
    ValueError
        Wrong shapes or point counts, NaN or inf.
    """
    return native.f_7pt(_as_float64(x1, "x1"), _as_float64(x2, "x2"))


def f_8pt(x1, x2) -> np.ndarray:
    """The normalized 8-point fundamental matrix, least squares on n >= 8 points, rank 2.

    Parameters
    ----------
    x1, x2 : (n, 2) arrays, n >= 8

    Returns
    -------
    models : (1, 3, 3), rank 2, unit Frobenius norm

    Raises
    ------
    ValueError
        Wrong shapes or point counts, NaN or inf.
    """
    return native.f_8pt(_as_float64(x1, "x1"), _as_float64(x2, "x2"))


def h_4pt(x1, x2) -> np.ndarray:
    """The normalized DLT homography, least squares on n >= 4 points.

    Parameters
    ----------
    x1, x2 : (n, 2) arrays, n >= 4

    Returns
    -------
    models : (1, 3, 3), unit Frobenius norm

    Raises
    ------
    ValueError
        Wrong shapes or point counts, NaN or inf.
    """
    return native.h_4pt(_as_float64(x1, "x1"), _as_float64(x2, "x2"))


def p_beta_6pt(x, X, V) -> tuple[np.ndarray, np.ndarray]:
    """A camera's projection matrix and the time shift against a 3D trajectory from exactly 6
    points: up to 9 real solutions.

    x: (6, 2) pixel points; X: (6, 3) the trajectory at each point's linearisation time; V: (6, 3)
    its velocity there, per unit of the trajectory's time. Solves x_i ~ P [X_i + dk V_i; 1] as a
    12x12 generalized eigenproblem. Returns ``cameras`` (k, 3, 4), unit Frobenius norm, and
    ``shifts`` dk (k,) in the trajectory's time units.

    Parameters
    ----------
    x : (6, 2) array
    X, V : (6, 3) arrays

    Returns
    -------
    cameras : (k, 3, 4), unit Frobenius norm
    shifts : (k,), the trajectory's time units

    Raises
    ------
    ValueError
        Wrong shapes or point counts, NaN or inf.
    """
    return native.p_beta_6pt(_as_float64(x, "x"), _as_float64(X, "X"), _as_float64(V, "V"))


def pose_beta_3p5pt(x, X, V, *, max_shift: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A calibrated camera's pose and the time shift against a 3D trajectory from 3.5 points: every
    solution with the shift in [-max_shift, max_shift].

    x: (4, 2) normalised image points (K^-1 [pixel; 1], dehomogenised); X, V: (4, 3) the trajectory
    and its velocity at each point's linearisation time. Points 0-2 are used whole, point 3 by its
    x-coordinate. Returns ``rotations`` (k, 3, 3), ``translations`` (k, 3) (X_camera = R X + t)
    and ``shifts`` (k,) in the trajectory's time units.

    Parameters
    ----------
    x : (4, 2) array of normalised points
    X, V : (4, 3) arrays
    max_shift : float > 0

    Returns
    -------
    rotations : (k, 3, 3)
    translations : (k, 3)
    shifts : (k,), the trajectory's time units

    Raises
    ------
    ValueError
        Wrong shapes or point counts, NaN or inf, or max_shift not a positive number.
    """
    return native.pose_beta_3p5pt(_as_float64(x, "x"), _as_float64(X, "X"), _as_float64(V, "V"), float(max_shift))
