"""How a camera moved (a value type: the tracking makes it, the cache stores it, reports and
results read it): each frame's homography to the reference view, the background's residual, the
frames whose motion was lost, and the motion per second."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..assess import camera_motion_reasons


def apply(H: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(n, 2) points through a homography."""
    mapped = np.column_stack([points, np.ones(len(points))]) @ H.T
    return mapped[:, :2] / mapped[:, 2:3]


def picture_corners(H: np.ndarray, width: float, height: float) -> np.ndarray | None:
    """Where H puts the corners (0, 0), (width, 0), (0, height), (width, height) of a picture,
    (4, 2); None when one of them falls behind (the picture does not land on the plane whole)."""
    mapped = np.array([[0, 0, 1], [width, 0, 1], [0, height, 1], [width, height, 1]], float) @ H.T
    if not (mapped[:, 2] > 0).all():
        return None
    return mapped[:, :2] / mapped[:, 2:]


@dataclass
class CameraMotion:
    """How a camera moved: chosen "static" or "moving", and why; for a moving camera every
    processed frame's homography (n, 3, 3) from its displayed picture to the reference view's
    (NaN where the motion was lost), the background's residual (n,) in px (measured on every
    tenth frame against an early keyframe, NaN on the others), and the frames' times.
    The reference view is the first processed frame's picture, as displayed."""

    chosen: str
    reason: str
    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    homographies: np.ndarray = field(default_factory=lambda: np.zeros((0, 3, 3)))
    residuals: np.ndarray = field(default_factory=lambda: np.zeros(0))
    centre: tuple[float, float] = (0.0, 0.0)  # the displayed picture's centre, px

    @property
    def moving(self) -> bool:
        return self.chosen == "moving"

    @property
    def lost(self) -> np.ndarray:
        """Per frame: whether its motion could not be followed."""
        return ~np.isfinite(self.homographies).all(axis=(1, 2))

    def homography_at(self, time: float) -> np.ndarray:
        """The homography of the followed frame nearest `time` (seconds)."""
        followed = np.flatnonzero(~self.lost)
        if not len(followed):
            raise ValueError("the camera's motion was followed in no frame")
        return self.homographies[followed[np.argmin(np.abs(self.times[followed] - time))]]

    def sample_homographies(self, tracks) -> list[np.ndarray]:
        """Per track of tracks (from this camera's tracking), each sample's homography (n_k, 3, 3)
        from its frame's displayed picture to the reference view, found by the sample's time."""
        return [self.homographies[np.searchsorted(self.times, times)] for times in tracks.times]

    @property
    def parallax(self) -> float:
        """The background's residual after the homographies, px: the median over the followed frames."""
        followed = self.residuals[np.isfinite(self.residuals)]
        return float(np.median(followed)) if len(followed) else 0.0

    def caveats(self, width: int) -> list[str]:
        """Why tracks in the reference view may not hold (camsync.assess.camera_motion_reasons), for
        a picture `width` px wide."""
        if not self.moving or not len(self.times):
            return []
        return camera_motion_reasons(self.parallax, width, float(self.lost.mean()), self.lost_intervals())

    def lost_intervals(self) -> list[tuple[float, float]]:
        """The spans (first, last frame time, s) of consecutive frames whose motion was lost."""
        lost = np.concatenate([[False], self.lost, [False]]).astype(int)
        starts, ends = np.flatnonzero(np.diff(lost) == 1), np.flatnonzero(np.diff(lost) == -1) - 1
        return [(float(self.times[a]), float(self.times[b])) for a, b in zip(starts, ends)]

    def rates(self) -> dict[str, np.ndarray]:
        """Per second of the video: pan and tilt (px/s of the reference view, the picture centre's
        motion), zoom (relative change of scale per second) and roll (degrees per second)."""
        follow = ~self.lost
        if follow.sum() < 2:
            return {name: np.zeros(0) for name in ("pan", "tilt", "zoom", "roll")}
        times, pose = self.times[follow], _centre_poses(self.homographies[follow], self.centre)
        seconds = np.arange(times[0], times[-1], 1.0)
        sampled = np.column_stack([np.interp(seconds, times, pose[:, k]) for k in range(4)])
        step = np.diff(sampled, axis=0) if len(sampled) > 1 else (pose[-1:] - pose[:1]) / (times[-1] - times[0])
        return {"pan": step[:, 0], "tilt": step[:, 1], "zoom": np.expm1(step[:, 2]), "roll": np.degrees(step[:, 3])}

    def to_dict(self) -> dict:
        """JSON-able: the choice and its reason; for a moving camera its rates per second (median
        and maximum of their sizes), the background's residual and the lost spans."""
        out = {"chosen": self.chosen, "reason": self.reason}
        if not self.moving:
            return out
        residual = self.residuals[np.isfinite(self.residuals)]
        out["per_second"] = {name: _spread(values) for name, values in self.rates().items()}
        out["residual_px"] = {"median": self.parallax, "max": float(residual.max()) if len(residual) else None}
        out["lost_seconds"] = [[round(a, 3), round(b, 3)] for a, b in self.lost_intervals()]
        out["lost_frames"] = int(self.lost.sum())
        return out


def _spread(values: np.ndarray) -> dict:
    size = np.abs(values)
    return {"median": float(np.median(size)) if len(size) else 0.0, "max": float(size.max()) if len(size) else 0.0}


def _centre_poses(homographies: np.ndarray, centre) -> np.ndarray:
    """Per homography, where the picture's centre lands (x, y), the log of its local scale and
    its local rotation (radians), rotation unwrapped over the frames."""
    c = np.array([[centre[0], centre[1]], [centre[0] + 1, centre[1]], [centre[0], centre[1] + 1]])
    mapped = np.array([apply(H, c) for H in homographies])
    dx, dy = mapped[:, 1] - mapped[:, 0], mapped[:, 2] - mapped[:, 0]
    scale = np.sqrt(np.abs(dx[:, 0] * dy[:, 1] - dx[:, 1] * dy[:, 0]))
    angle = np.unwrap(np.arctan2(dx[:, 1], dx[:, 0]))
    return np.column_stack([mapped[:, 0, 0], mapped[:, 0, 1], -np.log(scale), angle])
