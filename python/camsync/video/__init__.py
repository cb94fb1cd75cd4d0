"""Videos in: decoding with exact timestamps (probe, frames) and the moving objects of a static
camera as timed tracks (track), which camsync.synchronize takes as they are."""

from __future__ import annotations

from ..tracks import Tracks
from .decode import Frame, VideoError, VideoInfo, frames, presentation_times, probe
from .detect import DetectorSettings
from .tracker import TrackerSettings
from .tracking import TrackingRun, read_mask, run_tracking

VIDEO_SUFFIXES = (".mp4", ".mov", ".m4v", ".mkv", ".avi", ".webm", ".mts", ".m2ts", ".3gp", ".ts")

__all__ = ["DetectorSettings", "Frame", "TrackerSettings", "TrackingRun", "VIDEO_SUFFIXES", "VideoError", "VideoInfo",
           "frames", "is_video", "presentation_times", "probe", "read_mask", "run_tracking", "track"]


def is_video(path) -> bool:
    """Whether a path names a video by its suffix."""
    return str(path).lower().endswith(VIDEO_SUFFIXES)


def track(path, *, start: float | None = None, end: float | None = None, mask=None,
          detector: DetectorSettings | None = None, tracker: TrackerSettings | None = None,
          cache_folder=None, use_cache: bool = True, threads: int = 0, progress=None) -> Tracks:
    """The tracks of the moving objects seen by a static camera, with every sample's time.

    start, end: the part of the file to process, seconds on the container's clock. mask: the
    path of an image of the displayed picture, not black where nothing is to be detected.
    detector, tracker: their settings. Tracks are cached under cache_folder (default
    camsync.video.cache.default_folder()) by the file's content and these settings;
    use_cache=False neither reads nor writes the cache. threads: decoder threads (0: FFmpeg's
    choice). progress(done, total) is called as the frames go by.

    Samples are (frame index, x, y) in the picture as displayed (rotation metadata applied),
    pixel centres at integers, with times in seconds; Tracks.fps is the stream's nominal rate.

    Raises ValueError (VideoError naming the file) for a file that is not a readable video, a bad
    mask or settings, and when no moving object is tracked."""
    return run_tracking(path, start=start, end=end, mask=mask, detector=detector, tracker=tracker,
                        cache_folder=cache_folder, use_cache=use_cache, threads=threads,
                        progress=progress).require_tracks()
