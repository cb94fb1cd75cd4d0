"""Videos in: decoding with exact timestamps (probe, frames) and the moving objects of a still or
moving camera as timed tracks (track), which camsync.synchronize takes as they are."""

from __future__ import annotations

from ..tracks.container import Tracks
from .camera_motion import CameraMotion
from .decode import Frame, VideoError, VideoInfo, frames, presentation_times, probe
from .detect import DetectorSettings
from .run import TrackingRun
from .tracker import TrackerSettings
from .tracking import read_mask, run_tracking

VIDEO_SUFFIXES = (".mp4", ".mov", ".m4v", ".mkv", ".avi", ".webm", ".mts", ".m2ts", ".3gp", ".ts")

__all__ = ["CameraMotion", "DetectorSettings", "Frame", "TrackerSettings", "TrackingRun", "VIDEO_SUFFIXES",
           "VideoError", "VideoInfo", "frames", "is_video", "presentation_times", "probe", "read_mask", "run_tracking", "track"]


def is_video(path) -> bool:
    """Whether a path names a video by its suffix."""
    return str(path).lower().endswith(VIDEO_SUFFIXES)


def track(path, *, start: float | None = None, end: float | None = None, mask=None,
          detector: DetectorSettings | None = None, tracker: TrackerSettings | None = None,
          cache=True, threads: int = 0, progress=None, motion: str = "auto") -> Tracks:
    """The tracks of the moving objects seen by a camera, with every sample's time.

    Parameters
    ----------
    path : str or Path
        A video file (any container and codec FFmpeg reads).
    start, end : float, optional
        The part of the file to process, seconds on the container's clock.
    mask : str or Path, optional
        An image of the displayed picture, not black where nothing is to be detected.
    detector, tracker : DetectorSettings, TrackerSettings, optional
        Background subtraction and track linking settings.
    cache : bool, str or Path
        Where tracks are cached by the file's content and these settings: True (default) in
        camsync.video.cache.default_folder(), a path in that folder, False neither reads nor
        writes a cache.
    threads : int
        Decoder threads (0: FFmpeg's choice).
    progress : callable, optional
        progress(done, total) as the frames go by.
    motion : "auto", "static" or "moving"
        "moving": the camera pans, tilts, rolls or zooms (or is held in the hand); every frame is
        mapped to a reference view (the first frame's picture, extended as a plane) and objects are
        detected and tracked there. "auto" (default) decides from the background's motion over the
        first seconds; run_tracking(...).motion says what it chose and how the camera moved.

    Returns
    -------
    Tracks
        Samples (frame index, x, y) in the picture as displayed (rotation metadata applied), or
        for a moving camera in its reference view, pixel centres at integers, with times in
        seconds; Tracks.fps is the stream's nominal rate.

    Raises
    ------
    ValueError
        A file that is not a readable video (VideoError, naming it), a bad mask or settings, bad
        start and end, and when no moving object is tracked.
    """
    return run_tracking(path, start=start, end=end, mask=mask, detector=detector, tracker=tracker,
                        cache=cache, threads=threads, progress=progress, motion=motion).require_tracks()
