"""Videos in: decoding with exact timestamps (probe, frames) and the moving objects of a static
camera as timed tracks (track), which camsync.synchronize takes as they are."""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path

import cv2
import numpy as np

from ..tracks import Tracks
from ..validate import check_finite
from . import cache
from .decode import Frame, VideoError, VideoInfo, frames, presentation_times, probe
from .detect import Detector, DetectorSettings
from .orientation import coded_image, displayed_points
from .tracker import Tracker, TrackerSettings

PROGRESS_EVERY = 25  # frames between progress calls

__all__ = ["DetectorSettings", "Frame", "TrackerSettings", "VideoError", "VideoInfo", "frames", "presentation_times",
           "probe", "track", "read_mask"]


def read_mask(path, info: VideoInfo) -> np.ndarray:
    """A mask image (any format OpenCV reads) of the picture as displayed: True where it is not
    black, the regions to ignore. ValueError naming the file when it cannot be used."""
    image = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    if image is None:
        raise ValueError(f"{path}: not an image")
    if image.shape != (info.height, info.width):
        raise ValueError(f"{path}: mask is {image.shape[1]}x{image.shape[0]} px but the video displays "
                         f"{info.width}x{info.height}")
    return image > 0


def _settings_key(start, end, mask, detector: DetectorSettings, tracker: TrackerSettings) -> dict:
    mask_hash = None if mask is None else cache.content_hash(mask)
    return {"start": start, "end": end, "mask": mask_hash, "detector": asdict(detector), "tracker": asdict(tracker)}


def track(path, *, start: float | None = None, end: float | None = None, mask=None,
          detector: DetectorSettings | None = None, tracker: TrackerSettings | None = None,
          cache_folder=None, use_cache: bool = True, threads: int = 0, progress=None) -> Tracks:
    """The tracks of the moving objects seen by a static camera, with every sample's time.

    start, end: the part of the file to process, seconds on the container's clock. mask: the
    path of an image of the displayed picture, not black where nothing is to be detected.
    detector, tracker: their settings. Tracks are cached under cache_folder (default
    camsync.video.cache.default_folder()) by the file's content and these settings;
    use_cache=False neither reads nor writes the cache. progress(done, total) is called as the
    frames go by. Samples are (frame index, x, y) as displayed, pixel centres at integers, with
    times in seconds; Tracks.fps is the stream's nominal rate.

    Raises ValueError (VideoError for the file) for a file that is not a video, a bad mask or
    settings, and when no moving object is tracked."""
    detector = detector or DetectorSettings()
    tracker = tracker or TrackerSettings()
    start = None if start is None else check_finite(start, "start")
    end = None if end is None else check_finite(end, "end")
    if start is not None and end is not None and end <= start:
        raise ValueError(f"end ({end:g} s) must come after start ({start:g} s)")
    info = probe(path)
    if use_cache:
        folder = Path(cache_folder) if cache_folder is not None else cache.default_folder()
        name = cache.key(path, _settings_key(start, end, mask, detector, tracker))
        cached = cache.load(folder, name, str(path))
        if cached is not None:
            return cached
    tracks = _track_frames(path, info, start, end, mask, detector, tracker, threads, progress)
    if use_cache:
        cache.store(folder, name, tracks)
    return tracks


def _track_frames(path, info: VideoInfo, start, end, mask, detector_settings, tracker_settings, threads,
                  progress) -> Tracks:
    ignore = None if mask is None else coded_image(read_mask(mask, info), info.rotation)
    coded_shape = (info.width, info.height) if info.rotation in (90, 270) else (info.height, info.width)
    detect = Detector(detector_settings, coded_shape, ignore)
    linker = Tracker(tracker_settings)
    total = info.frame_count
    for count, frame in enumerate(frames(path, start, end, threads), start=1):
        found = detect(frame.luma)
        linker.update(frame.index, frame.time, displayed_points(found.centres, info.rotation, coded_shape))
        if progress is not None and count % PROGRESS_EVERY == 0:
            progress(frame.index + 1, total)
    found_tracks = linker.finish()
    if progress is not None:
        progress(total, total)
    if not found_tracks:
        raise VideoError(path, f"no moving object tracked (no track of {tracker_settings.min_length} or more "
                               f"samples): a static scene, or objects too small or too faint")
    return Tracks([np.column_stack([f, p]) for f, _, p in found_tracks], str(path),
                  [t for _, t, _ in found_tracks], info.fps)
