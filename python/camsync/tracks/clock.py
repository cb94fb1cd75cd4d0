"""A camera's clock: how the times of its samples (seconds) and its frames relate.

Timed tracks are synchronized on clock frames, origin + fps * t: the time in units of the nominal
frame period. For a constant-rate camera these are its frames; for a variable frame rate (jittered
intervals, dropped frames) they are the frames the camera would have had at its nominal rate, so
the frame model j = rho * i + beta holds exactly where frame numbers do not (docs/CONVENTIONS.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..validate import check_positive_or_none
from .container import Tracks


def unknown_clock_cov() -> np.ndarray:
    """The covariance of a mapping nothing determined: NaN."""
    return np.full((2, 2), np.nan)


class ClockErrors:
    """The standard errors of a mapping k = rho * i + beta from clock_cov, the (2, 2) covariance
    of (rho, k(reference_frame)): the slope and the mapping at a frame i0 inside the data, where the
    two are nearly independent (NaN where nothing determined them). About frame 0 they would be
    correlated without bound for frame numbers far from 0 (timecode, epoch clocks)."""

    clock_cov: np.ndarray
    reference_frame: float = 0.0

    @property
    def rho_std(self) -> float:
        return float(np.sqrt(self.clock_cov[0, 0]))

    @property
    def beta_std(self) -> float:
        """The standard error of the intercept beta = k(0), an extrapolation where frame 0 lies
        far from the data."""
        return float(self.mapping_std(0.0))

    @property
    def reference_std(self) -> float:
        """The standard error of k at the reference frame."""
        return float(np.sqrt(self.clock_cov[1, 1]))

    def mapping_std(self, i):
        """The standard error of k at frame(s) i."""
        i = np.asarray(i, dtype=float) - self.reference_frame
        c = self.clock_cov
        return np.sqrt(np.maximum(c[0, 0] * i**2 + 2 * c[0, 1] * i + c[1, 1], 0.0))


def moved_clock_cov(cov: np.ndarray, frame: float, to_frame: float) -> np.ndarray:
    """The covariance of (rho, k(to_frame)) from that of (rho, k(frame)): k(to) = k(frame) + rho * (to - frame)."""
    jacobian = np.array([[1.0, 0.0], [to_frame - frame, 1.0]])
    return jacobian @ cov @ jacobian.T


@dataclass(frozen=True)
class Clock:
    """clock frame = origin + fps * t, t in seconds on the camera's clock."""

    fps: float
    origin: float = 0.0

    def frames(self, seconds):
        return self.origin + self.fps * np.asarray(seconds, dtype=float)

    def seconds(self, frames):
        return (np.asarray(frames, dtype=float) - self.origin) / self.fps

    @classmethod
    def of(cls, tracks: Tracks, fps: float | None = None) -> "Clock":
        """The clock of timed tracks: fps as given, else the tracks' nominal rate, else the median
        frames per second between consecutive samples; origin: the median of frame - fps * t, so
        that clock frames are the frame numbers of a constant-rate camera."""
        frames, times = tracks.frames, tracks.sample_times
        if fps is None:
            fps = tracks.fps
        if fps is None:
            steps = [np.diff(t[:, 0]) / np.diff(s) for t, s in zip(tracks, tracks.times) if len(t) > 1]
            if not steps:
                raise ValueError(f"{tracks.name}: one sample per track: give the frame rate")
            fps = float(np.median(np.concatenate(steps)))
        return cls(float(fps), float(np.median(frames - fps * times)))


def on_clock(tracks: Tracks, clock: Clock) -> Tracks:
    """The tracks with each sample's frame replaced by its clock frame."""
    rows = [np.column_stack([clock.frames(s), t[:, 1:3]]) for t, s in zip(tracks, tracks.times)]
    return Tracks(rows, tracks.name, tracks.times, clock.fps, tracks.caveats)


def pair_clocks(cam1: Tracks, cam2: Tracks, fps1: float | None, fps2: float | None):
    """Both cameras' clocks when both carry times (fps1, fps2: their nominal rates, or None),
    else None: the pair is synchronized on frames."""
    fps1, fps2 = check_positive_or_none(fps1, "fps1"), check_positive_or_none(fps2, "fps2")
    if not (cam1.timed and cam2.timed):
        return None
    return Clock.of(cam1, fps1), Clock.of(cam2, fps2)
