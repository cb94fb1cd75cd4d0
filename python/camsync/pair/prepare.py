"""The prepare stage: both cameras' tracks undistorted and cleaned, camera 2's track curves and its
spline built once, kept in a PreparedPair that every later stage (and the report) reads."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from ..geometry.camera import Camera
from ..tracks.container import Tracks
from ..tracks.curve import TrackCurve, track_curves
from ..tracks.spikes import without_spikes
from ..tracks.spline import smoothed
from .options import SyncOptions

SPIKE_THRESHOLDS = 5.0  # method="auto" drops camera-2 samples this many thresholds off their running median


@dataclass
class PreparedPair:
    """cam1, cam2: the tracks as the estimate saw them (undistorted with camera1/camera2 when
    given; camera 2 without gross spikes for method="auto"). curves: camera 2's interpolated
    curves per track (the options' interpolation); spline: the refinement's, a cubic spline
    through camera 2's smoothed samples (camsync.tracks.spline.smoothed)."""

    cam1: Tracks
    cam2: Tracks
    curves: list[TrackCurve]
    max_gap: float
    camera1: Camera | None = None
    camera2: Camera | None = None

    @cached_property
    def spline(self) -> list[TrackCurve]:
        return track_curves(smoothed(self.cam2, self.max_gap), "cubic", self.max_gap)

    def __repr__(self) -> str:
        return f"PreparedPair({self.cam1!r}, {self.cam2!r})"


def prepare(cam1, cam2, options: SyncOptions, camera1: Camera | None = None,
            camera2: Camera | None = None) -> PreparedPair:
    """cam1, cam2: camsync.Tracks, (n, 3) arrays of rows [frame, x, y] or lists of them (track k
    of both cameras sees the same point). ValueError on bad tracks."""
    cam1, cam2 = Tracks.coerce_pair(cam1, cam2)
    if camera1 is not None:
        cam1 = camera1.undistort(cam1)
    if camera2 is not None:
        cam2 = camera2.undistort(cam2)
    if options.method == "auto":
        # Gross detection errors in camera 2 spoil every correspondence built from them (a point
        # and a velocity: up to three samples each); the paper's walk sees the raw tracks.
        cam2 = without_spikes(cam2, SPIKE_THRESHOLDS * options.threshold)
    return PreparedPair(cam1, cam2, track_curves(cam2, options.interpolation, options.max_gap), options.max_gap,
                        camera1, camera2)
