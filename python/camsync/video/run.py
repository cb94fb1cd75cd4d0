"""What tracking a video gives (a value type: the tracker makes it, the cache stores it)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..tracks.container import Tracks
from .camera_motion import CameraMotion
from .decode import VideoError, VideoInfo


@dataclass
class TrackingRun:
    """What tracking a video gave: its tracks (None when no object was tracked), every processed
    frame's time with its number of detections, and how the camera moved (a moving camera's
    tracks are in its reference view)."""

    info: VideoInfo
    tracks: Tracks | None
    frame_times: np.ndarray
    detections: np.ndarray
    motion: CameraMotion = field(default_factory=lambda: CameraMotion("static", "asked for"))

    def __post_init__(self):
        if self.tracks is not None:
            self.tracks.caveats = tuple(self.motion.caveats(self.info.width))

    def require_tracks(self) -> Tracks:
        if not len(self.frame_times):
            first, last = self.info.start_time, self.info.start_time + self.info.duration
            raise VideoError(self.info.path, f"no frame between the start and end times asked for (the video "
                                             f"runs from {first:.3f} s to {last:.3f} s)")
        if self.tracks is None:
            caveats = "".join(f"; {c}" for c in self.motion.caveats(self.info.width))
            if not self.motion.moving and self.motion.reason != "asked for":  # motion="auto" took it as still
                caveats += f"; the camera was taken as still: {self.motion.reason}"
            raise VideoError(self.info.path, f"no moving object tracked in {len(self.frame_times)} frames "
                                             f"({int(self.detections.sum())} detections): a static scene, or "
                                             f"objects too small, too faint or too short-lived{caveats}")
        return self.tracks
