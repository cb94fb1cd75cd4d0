"""Final refinement: Levenberg-Marquardt over (F or H, beta, rho) on the inliers.

Camera 2's trajectory is a cubic spline, so beta and rho move continuously (sub-frame). F keeps
rank 2 through its SVD, F = U diag(1, s, 0) V^T, with U and V updated by rotations; H = H0 (I + D)
with D[2, 2] = 0. The mapping is fitted about camera 1's middle frame m, j = rho (i - m) + b_m,
which decorrelates the two; standard errors come from the Gauss-Newton covariance at the optimum,
widened for the correlation of neighbouring residuals.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from .evidence import inlier_mask
from .timescale import MAX_RELATIVE_CHANGE
from .tracks import Tracks, trajectories, trajectory_points

MAX_EVALUATIONS = 60
GATHER_THRESHOLDS = 3.0


@dataclass
class Refinement:
    matrix: np.ndarray
    beta: float
    rho: float
    beta_std: float  # of beta (the shift at camera-1 frame 0)
    rho_std: float
    rms: float  # residual, px
    n_points: int
    converged: bool


def _f_from(params, U0, V0):
    U = U0 @ Rotation.from_rotvec(params[0:3]).as_matrix()
    V = V0 @ Rotation.from_rotvec(params[3:6]).as_matrix()
    return U @ np.diag([1.0, np.exp(params[6]), 0.0]) @ V.T


def _h_from(params, H0):
    D = np.append(params[:8], 0.0).reshape(3, 3)
    return H0 @ (np.eye(3) + D)


def _sampson(F, x1, x2):
    a = np.column_stack([x1, np.ones(len(x1))])
    b = np.column_stack([x2, np.ones(len(x2))])
    Fa, Ftb = a @ F.T, b @ F
    r = np.einsum("ij,ij->i", b, Fa)
    return r / np.sqrt(Fa[:, 0] ** 2 + Fa[:, 1] ** 2 + Ftb[:, 0] ** 2 + Ftb[:, 1] ** 2 + 1e-300)


def _transfer(H, x1, x2):
    forward = np.column_stack([x1, np.ones(len(x1))]) @ H.T
    backward = np.column_stack([x2, np.ones(len(x2))]) @ np.linalg.inv(H).T
    return np.concatenate([(forward[:, :2] / forward[:, 2:] - x2).ravel(), (backward[:, :2] / backward[:, 2:] - x1).ravel()])


def residual_correlation(residuals: np.ndarray, track: np.ndarray, components: int) -> float:
    """Lag-1 autocorrelation of the residuals along each track, in [0, 0.95]. residuals holds
    `components` series of one value per sample (F: the Sampson residual; H: forward x, y and
    backward x, y), track each sample's track."""
    series = residuals.reshape(components, -1) if components == 1 else np.concatenate(
        [residuals[: residuals.size // 2].reshape(-1, 2).T, residuals[residuals.size // 2:].reshape(-1, 2).T])
    same = track[1:] == track[:-1]
    products = (series[:, 1:] * series[:, :-1])[:, same].sum()
    squares = (series**2).sum()
    return float(np.clip(products / squares, 0.0, 0.95)) if squares > 0 else 0.0


def refine(cam1: Tracks, cam2: Tracks, matrix, beta: float, rho: float, inlier_frames, *, model: str,
           threshold: float, max_gap: float = 2.0, interpolation: str = "cubic", fix_rho: bool = False,
           loss: str = "soft_l1", max_evaluations: int = MAX_EVALUATIONS) -> Refinement | None:
    """Refine on the camera-1 samples at inlier_frames (one mask over the concatenated samples);
    None when too few samples stay inside camera 2's trajectory. A cubic spline through a gross
    outlier rings over its neighbours and biases beta toward whole frames: give cam2 without
    spikes (camsync.tracks.without_spikes). interpolation="linear" (the line to the next sample)
    and fix_rho=True with loss="linear" give the Noguchi-Kato baseline (camsync.baselines)."""
    splines = trajectories(cam2, interpolation, max_gap)
    x1, frames, track = cam1.points, cam1.frames, cam1.track_ids
    keep = np.asarray(inlier_frames, bool)
    x1, frames, track = x1[keep], frames[keep], track[keep]
    middle = float(np.median(frames)) if len(frames) else 0.0
    n_model = 7 if model == "F" else 8
    if len(frames) < 2 * (n_model + 2):
        return None

    matrix = np.asarray(matrix, float) / np.linalg.norm(matrix)
    if model == "F":
        U0, s, V0t = np.linalg.svd(matrix)
        U0, V0 = U0 * np.sign(np.linalg.det(U0)), V0t.T * np.sign(np.linalg.det(V0t))
        start_model = np.array([0, 0, 0, 0, 0, 0, np.log(max(s[1] / s[0], 1e-12))])
        model_of = lambda p: _f_from(p, U0, V0)  # noqa: E731
    else:
        start_model = np.zeros(8)
        model_of = lambda p: _h_from(p, matrix)  # noqa: E731

    def mapping_of(params):  # (j at the middle frame, rho)
        return params[n_model], rho if fix_rho else params[n_model + 1]

    def camera2(params):
        at_middle, scale = mapping_of(params)
        return trajectory_points(splines, track, scale * (frames - middle) + at_middle)

    def residuals(params):
        x2, valid = camera2(params)
        M = model_of(params)
        r = _sampson(M, x1, x2) if model == "F" else _transfer(M, x1, x2)
        # A sample pushed outside the trajectory costs a constant: it neither pulls nor helps.
        mask = valid if model == "F" else np.concatenate([np.repeat(valid, 2)] * 2)
        return np.where(mask, r, threshold)

    start = np.concatenate([start_model, [rho * middle + beta] if fix_rho else [rho * middle + beta, rho]])
    try:
        result = least_squares(residuals, start, method="trf", loss=loss, f_scale=threshold,
                               max_nfev=max_evaluations, x_scale="jac")
    except (ValueError, np.linalg.LinAlgError):
        return None
    if not np.all(np.isfinite(result.x)):
        return None
    J, r = result.jac, result.fun
    dof = max(len(r) - len(start), 1)
    # Neighbouring samples share camera 2's spline (and any slow drift of the detections): their
    # residuals are correlated, which leaves fewer independent samples than rows. The variance of
    # a mean of AR(1) residuals grows by (1 + c) / (1 - c).
    c = residual_correlation(r, track, 1 if model == "F" else 4)
    sigma2 = float(r @ r) / dof * (1 + c) / (1 - c)
    try:
        covariance = np.linalg.pinv(J.T @ J) * sigma2
    except np.linalg.LinAlgError:
        return None
    at_middle, rho_new = (float(v) for v in mapping_of(result.x))
    var_bm = covariance[n_model, n_model]
    var_rho, cov = (0.0, 0.0) if fix_rho else (covariance[n_model + 1, n_model + 1], covariance[n_model, n_model + 1])
    beta_new = at_middle - rho_new * middle
    var_beta = var_bm + middle**2 * var_rho - 2 * middle * cov
    M = model_of(result.x)
    return Refinement(matrix=M / np.linalg.norm(M), beta=beta_new, rho=rho_new,
                      beta_std=float(np.sqrt(max(var_beta, 0.0))), rho_std=float(np.sqrt(max(var_rho, 0.0))),
                      rms=float(np.sqrt(np.mean(r**2))),
                      n_points=len(frames), converged=bool(result.success))


def refine_mapping(cam1: Tracks, cam2: Tracks, trajectory, matrix, beta: float, rho: float, *, model: str,
                   threshold: float, max_gap: float = 2.0, rounds: int = 4) -> Refinement | None:
    """refine on the samples within GATHER_THRESHOLDS thresholds, then gather them again at the
    refined mapping and repeat while the inliers grow (a better rho brings back the ends of the
    overlap). Gathering wider than the threshold keeps the samples that a small error in beta
    pushes out, which are the very ones that tell beta; the robust loss tames the rest."""
    def gather(matrix, beta, rho):
        return inlier_mask(cam1, trajectory, matrix, beta, rho, model, GATHER_THRESHOLDS * threshold)

    inliers = inlier_mask(cam1, trajectory, matrix, beta, rho, model, threshold).sum()
    mask, best = gather(matrix, beta, rho), None
    for _ in range(rounds):
        r = refine(cam1, cam2, matrix, beta, rho, mask, model=model, threshold=threshold, max_gap=max_gap)
        if r is None or abs(r.rho / rho - 1) > MAX_RELATIVE_CHANGE:  # clocks do not drift that much
            break
        grown = inlier_mask(cam1, trajectory, r.matrix, r.beta, r.rho, model, threshold).sum()
        if grown < 0.98 * inliers:
            break
        best, matrix, beta, rho = r, r.matrix, r.beta, r.rho
        if grown <= 1.01 * inliers:
            break
        inliers, mask = grown, gather(matrix, beta, rho)
    return best
