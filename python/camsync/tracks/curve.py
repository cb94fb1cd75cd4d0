"""Camera 2's track curves: samples interpolated inside runs, never across a long gap; its
points, velocities and correspondences with camera 1's tracks at mapped frames."""

from __future__ import annotations

import numpy as np

from .. import native
from .container import Tracks
from .correspondences import Correspondences, row_picker
from .spline import runs_spline

INTERPOLATIONS = ("linear", "cubic")
MAX_GAP = 2.0  # frames of camera 2: the longest gap of samples interpolated across, by default
VELOCITY_STEP = 1e-3  # frames: the slope of a linear curve from points this far on either side


class TrackCurve:
    """Camera 2's curve s'(j) of one track, interpolated inside runs of samples whose
    frame gaps are at most `max_gap`, never across a longer gap."""

    def __init__(self, track: np.ndarray, interpolation: str = "linear", max_gap: float = MAX_GAP):
        if interpolation not in INTERPOLATIONS:
            raise ValueError(f"interpolation must be one of {INTERPOLATIONS}, got {interpolation!r}")
        self.frames = np.ascontiguousarray(track[:, 0], dtype=np.float64)
        self.points = np.ascontiguousarray(track[:, 1:3], dtype=np.float64)
        self.max_gap = max_gap
        self.interpolation = interpolation
        self.spline = runs_spline(self.frames, self.points, max_gap) if interpolation == "cubic" else None
        self._spline_derivative = None

    def __call__(self, j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Points at real frames j, shape (m, 2), and a mask of the frames inside a run."""
        j = np.ascontiguousarray(j, dtype=np.float64).reshape(-1)
        # The runs (and the linear interpolation, the hot path) in the C++ core.
        points, valid = native.interpolate_linear(self.frames, self.points, j, self.max_gap)
        if self.spline is not None and valid.any():
            points[valid] = self.spline(j[valid])
        return points, valid

    def velocity(self, j: np.ndarray) -> np.ndarray:
        """ds'/dj at real frames j, px per frame, shape (m, 2) (where __call__ says valid): the
        spline's derivative, or for linear interpolation the slope of the segment."""
        j = np.ascontiguousarray(j, dtype=np.float64).reshape(-1)
        if self.spline is not None:
            if self._spline_derivative is None:
                self._spline_derivative = self.spline.derivative()
            out = self._spline_derivative(j)
            return np.nan_to_num(out, nan=0.0)
        step = VELOCITY_STEP
        ahead, ok_ahead = self(j + step)
        back, ok_back = self(j - step)
        # At a run's ends one side is missing: the one-sided slope.
        here, _ = self(j)
        ahead = np.where(ok_ahead[:, None], ahead, here)
        back = np.where(ok_back[:, None], back, here)
        span = step * (ok_ahead.astype(float) + ok_back.astype(float))
        return (ahead - back) / np.where(span > 0, span, 1.0)[:, None]

    def correspondences(self, track: np.ndarray, beta0: float, rho: float, d: float, central: bool):
        """(x1, u, v, frames) of camera 1's track against this curve: see `correspondences`."""
        if self.spline is None:  # linear: one pass in the C++ core
            return native.linear_correspondences(self.frames, self.points, self.max_gap, track, beta0, rho, d, central)
        return sampled_correspondences(self, track, beta0, rho, d, central)


def sampled_correspondences(curve: TrackCurve, track: np.ndarray, beta0: float, rho: float, d: float,
                            central: bool):
    """TrackCurve.correspondences from the curve's points at the frames it needs, for any
    interpolation."""
    j0 = rho * track[:, 0] + beta0
    u, ok = curve(j0)
    back, ahead = (-d / 2, d / 2) if central else (0.0, d)
    ub, ok_back = curve(j0 + back) if central else (u, ok)
    ua, ok_ahead = curve(j0 + ahead)
    pick = row_picker(ok & ok_back & ok_ahead)
    return np.ascontiguousarray(pick(track[:, 1:3])), pick(u), (pick(ua) - pick(ub)) / d, pick(track[:, 0])


def rows_by_track(track_ids: np.ndarray, count: int) -> list[np.ndarray]:
    """The rows of each track 0..count-1 in track_ids: one sort, not one pass per track (a
    matching's tracks number dozens)."""
    order = np.argsort(track_ids, kind="stable")
    bounds = np.searchsorted(track_ids[order], np.arange(count + 1))
    return [order[bounds[k]:bounds[k + 1]] for k in range(count)]


def curve_points(curves: list[TrackCurve], track_ids: np.ndarray, j: np.ndarray):
    """Camera 2's points at frames j, one per sample of track track_ids[k]: ((m, 2) points, valid mask)."""
    if len(curves) == 1:  # the common case, without selecting rows
        return curves[0](j)
    points, valid = np.zeros((len(j), 2)), np.zeros(len(j), bool)
    for t, rows in zip(curves, rows_by_track(track_ids, len(curves))):
        if len(rows):
            points[rows], valid[rows] = t(j[rows])
    return points, valid


def measured_points(cam2: Tracks, curves: list[TrackCurve], track_ids: np.ndarray, j: np.ndarray):
    """Camera 2's sample nearest to each frame j of track track_ids[k], moved to j along the
    curve's velocity: the point at j with all the noise of one measurement (a smoothing
    curve keeps only part of it). ((m, 2) points, valid: a sample within a frame of j and j
    on the curve)."""
    points, valid = curve_points(curves, track_ids, j)
    velocity = curve_velocities(curves, track_ids, j)
    for track, mine in zip(cam2, rows_by_track(track_ids, len(cam2))):
        rows = mine[valid[mine]]
        if len(track) < 2 or not len(rows):
            valid[mine] = False
            continue
        frames = track[:, 0]
        after = np.clip(np.searchsorted(frames, j[rows]), 1, len(frames) - 1)
        near = np.where(j[rows] - frames[after - 1] < frames[after] - j[rows], after - 1, after)
        offset = j[rows] - frames[near]
        points[rows] = track[near, 1:3] + velocity[rows] * offset[:, None]
        valid[rows] = np.abs(offset) <= 1.0
    return points, valid


def curve_velocities(curves: list[TrackCurve], track_ids: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Camera 2's velocities ds'/dj at frames j, one per sample of track track_ids[k]: (m, 2)."""
    if len(curves) == 1:
        return curves[0].velocity(j)
    out = np.zeros((len(j), 2))
    for t, rows in zip(curves, rows_by_track(track_ids, len(curves))):
        if len(rows):
            out[rows] = t.velocity(j[rows])
    return out


def track_curves(cam2: Tracks, interpolation: str = "linear", max_gap: float = MAX_GAP) -> list[TrackCurve]:
    return [TrackCurve(t, interpolation, max_gap) for t in cam2]


def correspondences(cam1: Tracks, curves: list[TrackCurve], beta0: float, rho: float, d: float,
                    central: bool = False) -> Correspondences:
    """Every camera-1 sample whose j0 and j0 + d fall inside a run of camera 2's track curves.

    central=True takes the velocity from j0 - d/2 to j0 + d/2 instead: a tangent that reaches
    shifts of either sign equally far (the global search uses it)."""
    if d == 0:
        raise ValueError("interpolation distance d must be non-zero")
    parts = [t.correspondences(track, beta0, rho, d, central) for track, t in zip(cam1, curves)]
    if len(parts) == 1:  # the common case, without copies
        x1, u, v, frames = parts[0]
        return Correspondences(x1, u, v, frames, np.zeros(len(frames), int))
    x1, u, v, frames = (np.concatenate([p[m] for p in parts]) if parts else np.zeros((0, 2)) for m in range(4))
    track = np.concatenate([np.full(len(p[3]), k) for k, p in enumerate(parts)]) if parts else np.zeros(0)
    return Correspondences(x1.reshape(-1, 2), u.reshape(-1, 2), v.reshape(-1, 2), frames.reshape(-1),
                           track.astype(int))
