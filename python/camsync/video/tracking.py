"""A video's frames through the detector and the tracker, cached by content and settings."""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path

import cv2
import numpy as np

from ..tracks.container import Tracks
from ..validate import check_finite
from . import cache
from .decode import VideoInfo, frames, inspect
from .detect import Detector, DetectorSettings
from .orientation import coded_image, displayed_points
from .run import TrackingRun
from .tracker import Tracker, TrackerSettings

PROGRESS_EVERY = 25  # frames between progress calls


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


def run_tracking(path, *, start: float | None = None, end: float | None = None, mask=None,
                 detector: DetectorSettings | None = None, tracker: TrackerSettings | None = None,
                 cache_folder=None, use_cache: bool = True, threads: int = 0, progress=None) -> TrackingRun:
    """camsync.video.track's work, with everything it saw.

    Parameters
    ----------
    path, start, end, mask, detector, tracker, cache_folder, use_cache, threads, progress
        As camsync.video.track.

    Returns
    -------
    TrackingRun
        The video's VideoInfo, the tracks (None when no moving object was tracked), every
        frame's time and every detection (for the tracking report).

    Raises
    ------
    ValueError
        As camsync.video.track, except that no track is a TrackingRun without tracks.
    """
    detector = detector or DetectorSettings()
    tracker = tracker or TrackerSettings()
    start = None if start is None else check_finite(start, "start")
    end = None if end is None else check_finite(end, "end")
    if start is not None and end is not None and end <= start:
        raise ValueError(f"end ({end:g} s) must come after start ({start:g} s)")
    info, times = inspect(path)
    mask_image = None if mask is None else read_mask(mask, info)
    if not use_cache:
        return _run(path, info, times, start, end, mask_image, detector, tracker, threads, progress)
    folder = Path(cache_folder) if cache_folder is not None else cache.default_folder()
    settings = {"start": start, "end": end, "mask": None if mask is None else cache.content_hash(mask),
                "detector": asdict(detector), "tracker": asdict(tracker)}
    name = cache.key(path, settings)
    run = cache.load(folder, name, info)
    if run is None:
        run = _run(path, info, times, start, end, mask_image, detector, tracker, threads, progress)
        cache.store(folder, name, run)
    return run


def _run(path, info: VideoInfo, presentation, start, end, mask_image, detector_settings, tracker_settings,
         threads, progress) -> TrackingRun:
    ignore = None if mask_image is None else coded_image(mask_image, info.rotation)
    coded_shape = (info.width, info.height) if info.rotation in (90, 270) else (info.height, info.width)
    detect = Detector(detector_settings, coded_shape, ignore)
    linker = Tracker(tracker_settings)
    times, counts = [], []
    for frame in frames(path, start, end, threads, presentation):
        found = detect(frame.luma)
        linker.update(frame.index, frame.time, displayed_points(found.centres, info.rotation, coded_shape))
        times.append(frame.time)
        counts.append(len(found.centres))
        if progress is not None and len(times) % PROGRESS_EVERY == 0:
            progress(frame.index + 1, info.frame_count)
    if progress is not None:
        progress(info.frame_count, info.frame_count)
    found_tracks = linker.finish()
    tracks = None if not found_tracks else Tracks(
        [np.column_stack([f, p]) for f, _, p in found_tracks], str(path), [t for _, t, _ in found_tracks], info.fps)
    return TrackingRun(info, tracks, np.array(times), np.array(counts, dtype=int))
