"""A camera's pose and clock against a 3D trajectory, refined by Levenberg-Marquardt.

The model of one image sample x_i at camera frame i: x_i ~ K (R X(k_i) + t), k_i = rho * i + beta,
X the trajectory's spline (camsync.log3d.trajectory3d). K is the calibration, or for an uncalibrated
camera [[f, 0, cx], [0, f, cy], [0, 0, 1]] with f refined and (cx, cy) fixed. Frames are
centred (i - i0) so that rho and the shift at i0 are nearly uncorrelated; beta and its standard
error are reported at frame 0, as everywhere.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from ..tracks.clock import ClockErrors, unknown_clock_cov
from .trajectory3d import Trajectory3D

PASSES = 4  # LM runs, the inliers chosen anew at each estimate
# A refinement is run again from its own result until the mapping moves less than this many of its
# standard errors: one round of passes can stop short (on dataset4's GoPro a refit from the result
# moved the mapping by 4.7 standard errors and lowered the rms from 2.49 to 2.36 px).
CONVERGED_STD = 0.1
MAX_REFITS = 8
RHO_RANGE = 1.5  # rho stays within this factor of the candidate's
MAX_LM_POINTS = 4000  # LM uses an evenly spaced subset of the inliers beyond this


@dataclass
class CameraPose:
    """x ~ K (R X + t): K 3x3, R world-to-camera rotation, t (3,)."""

    K: np.ndarray
    R: np.ndarray
    t: np.ndarray

    @property
    def centre(self) -> np.ndarray:
        """The camera's position in the trajectory's frame."""
        return -self.R.T @ self.t

    def project(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(m, 2) pixels of points X (m, 3), and which lie in front of the camera."""
        y = (X @ self.R.T + self.t) @ self.K.T
        front = y[:, 2] > 0
        return y[:, :2] / np.where(front, y[:, 2], 1.0)[:, None], front


@dataclass
class PoseFit(ClockErrors):
    """The refined camera and clock, their standard errors (NaN where not determined) and the
    inliers over the samples."""

    pose: CameraPose
    rho: float
    beta: float
    clock_cov: np.ndarray  # (2, 2) covariance of (rho, k(reference_frame))
    focal_std: float
    inliers: np.ndarray
    rmse: float
    reference_frame: float = 0.0  # the camera's median sample frame


def pose_from_projection(P: np.ndarray, K: np.ndarray | None, principal_point) -> CameraPose | None:
    """The pose (and, without K, the focal length) of a projection matrix P ~ K [R | t]."""
    if K is None:
        K_dlt, R, centre = cv2.decomposeProjectionMatrix(P)[:3]
        K_dlt = K_dlt / K_dlt[2, 2]
        focal = 0.5 * (abs(K_dlt[0, 0]) + abs(K_dlt[1, 1]))
        cx, cy = principal_point if principal_point is not None else K_dlt[:2, 2]
        K = np.array([[focal, 0.0, cx], [0.0, focal, cy], [0.0, 0.0, 1.0]])
    M = np.linalg.solve(K, P)
    scale = np.cbrt(np.linalg.det(M[:, :3]))
    if not np.isfinite(scale) or scale == 0:
        return None
    U, _, Vt = np.linalg.svd(M[:, :3] / scale)
    R = U @ Vt
    if np.linalg.det(R) < 0:
        return None
    return CameraPose(K, R, M[:, 3] / scale)


def solved_pose(x: np.ndarray, X: np.ndarray, K: np.ndarray, start: CameraPose) -> CameraPose:
    """The pose of a calibrated camera from inlier correspondences (OpenCV's SQPnP), or start
    where SQPnP fails or fits worse."""
    try:
        ok, rvec, tvec = cv2.solvePnP(X.astype(np.float64), x.astype(np.float64), K, None, flags=cv2.SOLVEPNP_SQPNP)
    except cv2.error:  # points without spread
        ok = False
    if not ok:
        return start
    pose = CameraPose(K, cv2.Rodrigues(rvec)[0], tvec.ravel())
    return pose if _sum_squares(pose, x, X) < _sum_squares(start, x, X) else start


def _sum_squares(pose: CameraPose, x: np.ndarray, X: np.ndarray) -> float:
    u, front = pose.project(X)
    return float(np.where(front, ((u - x) ** 2).sum(axis=1), np.inf).sum())


class _Model:
    """The parameter vector [rotation vector, t, (f), rho, shift at i0] and its residuals."""

    def __init__(self, frames, points, trajectory: Trajectory3D, K: np.ndarray, free_focal: bool, threshold: float):
        self.frames, self.points, self.trajectory = frames, points, trajectory
        self.K, self.free_focal, self.threshold = K, free_focal, threshold
        self.i0 = float(np.median(frames))

    def vector(self, pose: CameraPose, rho: float, beta: float) -> np.ndarray:
        focal = [pose.K[0, 0]] if self.free_focal else []
        return np.concatenate([Rotation.from_matrix(pose.R).as_rotvec(), pose.t, focal,
                               [rho, rho * self.i0 + beta]])

    def unpack(self, p: np.ndarray) -> tuple[CameraPose, float, float]:
        K = self.K.copy()
        if self.free_focal:
            K[0, 0] = K[1, 1] = p[6]
        rho, shift = p[-2], p[-1]
        return CameraPose(K, Rotation.from_rotvec(p[:3]).as_matrix(), p[3:6]), rho, shift - rho * self.i0

    def errors(self, pose: CameraPose, rho: float, beta: float, rows=slice(None)) -> np.ndarray:
        """Reprojection errors (px) of the rows; infinite outside the trajectory or behind the camera."""
        X, ok = self.trajectory.position(rho * self.frames[rows] + beta)
        u, front = pose.project(X)
        error = np.linalg.norm(u - self.points[rows], axis=1)
        return np.where(ok & front, error, np.inf)

    def residuals(self, p: np.ndarray, rows) -> np.ndarray:
        pose, rho, beta = self.unpack(p)
        X, ok = self.trajectory.position(rho * self.frames[rows] + beta)
        u, front = pose.project(X)
        r = u - self.points[rows]
        # Samples pushed off the trajectory or behind the camera by a step cost the threshold.
        bad = ~(ok & front)
        r[bad] = self.threshold / np.sqrt(2.0)
        return r.ravel()


def refine_pose(frames: np.ndarray, points: np.ndarray, trajectory: Trajectory3D, pose: CameraPose, rho: float,
                beta: float, *, threshold: float, free_focal: bool) -> PoseFit:
    """_refined_once from its own result until it is a fixed point: the mapping at the inliers'
    centre moves by less than CONVERGED_STD standard errors (at most MAX_REFITS times), so that
    refitting the result on its own inliers moves nothing."""
    fit = _refined_once(frames, points, trajectory, pose, rho, beta, threshold=threshold, free_focal=free_focal)
    for _ in range(MAX_REFITS):
        if not fit.inliers.any():
            break
        again = _refined_once(frames, points, trajectory, fit.pose, fit.rho, fit.beta, threshold=threshold,
                              free_focal=free_focal)
        centre = fit.reference_frame
        move = abs(again.rho * centre + again.beta - (fit.rho * centre + fit.beta))
        fit = again
        if not move > CONVERGED_STD * fit.reference_std:  # NaN std: nothing to converge to
            break
    return fit


def _refined_once(frames: np.ndarray, points: np.ndarray, trajectory: Trajectory3D, pose: CameraPose, rho: float,
                  beta: float, *, threshold: float, free_focal: bool) -> PoseFit:
    """Levenberg-Marquardt over pose, (focal length,) rho and beta on the inliers, PASSES times
    with the inliers chosen anew (robust soft-L1 loss), then once more with squared loss for the
    standard errors."""
    model = _Model(frames, points, trajectory, pose.K, free_focal, threshold)
    p = model.vector(pose, rho, beta)
    bounds = _bounds(p, free_focal)
    for final in [False] * PASSES + [True]:
        inliers = model.errors(*model.unpack(p)) < threshold
        if inliers.sum() < len(p) + 1:
            break
        rows = _evenly(np.flatnonzero(inliers), MAX_LM_POINTS)
        fit = least_squares(model.residuals, p, args=(rows,), x_scale="jac", method="trf", bounds=bounds,
                            loss="linear" if final else "soft_l1", f_scale=threshold, max_nfev=200)
        if np.isfinite(fit.x).all():
            p = fit.x
    pose, rho, beta = model.unpack(p)
    errors = model.errors(pose, rho, beta)
    inliers = errors < threshold
    shift_cov, focal_std = _standard_errors(model, p, np.flatnonzero(inliers))
    rmse = float(np.sqrt(np.mean(errors[inliers] ** 2))) if inliers.any() else float("nan")
    return PoseFit(pose, float(rho), float(beta), shift_cov, focal_std, inliers, rmse, model.i0)


def _bounds(p: np.ndarray, free_focal: bool) -> tuple[np.ndarray, np.ndarray]:
    """rho within RHO_RANGE of its start (a clock runs forward), a positive focal length."""
    low, high = np.full(len(p), -np.inf), np.full(len(p), np.inf)
    low[-2], high[-2] = p[-2] / RHO_RANGE, p[-2] * RHO_RANGE
    if free_focal:
        low[6] = 1e-3 * p[6]
    return low, high


def _standard_errors(model: _Model, p: np.ndarray, rows: np.ndarray) -> tuple[np.ndarray, float]:
    """The covariance of (rho, shift at i0) and the focal length's standard error from the
    Jacobian on all inliers (NaN where singular or too few)."""
    nan = (unknown_clock_cov(), float("nan"))
    if len(rows) <= len(p):
        return nan
    r = model.residuals(p, rows)
    jac = _jacobian(model, p, rows, r)
    sigma2 = float(r @ r) / max(len(r) - len(p), 1)
    try:
        cov = np.linalg.inv(jac.T @ jac) * sigma2
    except np.linalg.LinAlgError:
        return nan
    if not np.isfinite(cov).all():
        return nan
    focal_std = float(np.sqrt(max(cov[6, 6], 0.0))) if model.free_focal else float("nan")
    return cov[-2:, -2:], focal_std


def _jacobian(model: _Model, p: np.ndarray, rows: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Forward differences of the residuals, each step relative to its parameter's size."""
    steps = 1e-7 * np.maximum(np.abs(p), 1e-3)
    return np.column_stack([(model.residuals(p + np.eye(len(p))[k] * h, rows) - r) / h
                            for k, h in enumerate(steps)])


def _evenly(rows: np.ndarray, count: int) -> np.ndarray:
    return rows if len(rows) <= count else rows[np.linspace(0, len(rows) - 1, count).astype(int)]
