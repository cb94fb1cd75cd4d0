"""The relative pose of two calibrated cameras from a pair's fundamental matrix (essential
matrix, cheirality on the inliers)."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from ..tracks.curve import curve_points


@dataclass
class RelativePose:
    """E: x2n^T E x1n = 0 on normalised points (unit Frobenius norm); R, t: X2 = R X1 + t, |t| = 1;
    front_share: the share of the inliers triangulated in front of both cameras."""

    E: np.ndarray
    R: np.ndarray
    t: np.ndarray
    front_share: float

    def to_dict(self) -> dict:
        return {"E": self.E.tolist(), "R": self.R.tolist(), "t": self.t.tolist(), "front_share": self.front_share}


def relative_pose(result) -> RelativePose | None:
    """The relative pose of a synchronized calibrated pair.

    Parameters
    ----------
    result : SyncResult
        With model F and both cameras' calibrations.

    Returns
    -------
    RelativePose or None
        None without F or a calibration, or with fewer than 5 inliers.
    """
    pair = result.pair
    if result.model != "F" or result.matrix is None or pair.camera1 is None or pair.camera2 is None:
        return None
    inliers = result.inliers
    if inliers.sum() < 5:
        return None
    x1 = pair.cam1.points[inliers]
    x2, ok = curve_points(pair.curves, pair.cam1.track_ids[inliers], result.mapping(pair.cam1.frames[inliers]))
    x1, x2 = x1[ok], x2[ok]
    K1, K2 = pair.camera1.K, pair.camera2.K
    U, _, Vt = np.linalg.svd(K2.T @ result.matrix @ K1)
    E = U @ np.diag([1.0, 1.0, 0.0]) @ Vt  # the nearest essential matrix
    E /= np.linalg.norm(E)
    n1, n2 = (_normalised(K, x) for K, x in ((K1, x1), (K2, x2)))
    front, R, t, _ = cv2.recoverPose(E, n1, n2, np.eye(3))
    return RelativePose(E, R, t.ravel() / np.linalg.norm(t), float(front) / max(len(x1), 1))


def _normalised(K: np.ndarray, x: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(np.linalg.solve(K, np.column_stack([x, np.ones(len(x))]).T).T[:, :2])
