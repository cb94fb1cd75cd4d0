"""Tracking runs cached on disk, keyed by the video's content and the tracking settings, so that a
second run over the same file does not decode it again."""

from __future__ import annotations

import hashlib
import json
import os
import zipfile
from pathlib import Path

import numpy as np

from ..outputs import atomic_path
from ..tracks.container import Tracks
from .camera_motion import CameraMotion
from .run import TrackingRun

FORMAT = 3  # bump when the tracking changes what it computes for the same settings
CHUNK = 1 << 20


def default_folder() -> Path:
    """$CAMSYNC_CACHE, else $XDG_CACHE_HOME/camsync, else ~/.cache/camsync."""
    if os.environ.get("CAMSYNC_CACHE"):
        return Path(os.environ["CAMSYNC_CACHE"])
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "camsync"


def folder_of(cache) -> Path | None:
    """The folder a `cache` argument names: False for none, True (or None) for default_folder(),
    else the given path."""
    if cache is False:
        return None
    return default_folder() if cache is True or cache is None else Path(cache)


def content_hash(path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        while chunk := f.read(CHUNK):
            digest.update(chunk)
    return digest.hexdigest()


def key(path, settings: dict) -> str:
    """The cache key of tracking `path` with `settings` (a JSON-able dict)."""
    text = json.dumps({"format": FORMAT, "video": content_hash(path), "settings": settings}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def load(folder: Path, name: str, info):
    """The TrackingRun stored under name, or None (missing or damaged: it is recomputed)."""
    file = Path(folder) / f"{name}.npz"
    if not file.is_file():
        return None
    try:
        with np.load(file) as data:
            ids, rows, times = data["track"], data["rows"], data["time"]
            motion = CameraMotion(str(data["motion"]), str(data["motion_reason"]), data["motion_time"],
                                  data["homography"], data["residual"], tuple(data["centre"]))
            frame_times, detections = data["frame_time"], data["detections"]
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile):
        return None
    tracks = None
    if len(ids):
        groups = [ids == k for k in np.unique(ids)]
        tracks = Tracks([rows[g] for g in groups], info.path, [times[g] for g in groups], info.fps)
    return TrackingRun(info, tracks, frame_times, detections, motion)


def store(folder: Path, name: str, run) -> None:
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    tracks = run.tracks
    with atomic_path(folder / f"{name}.npz") as partial:  # whole entries only, also when two runs race
        np.savez(partial, track=np.zeros(0, int) if tracks is None else tracks.track_ids,
                 rows=np.zeros((0, 3)) if tracks is None else np.concatenate(tracks.tracks),
                 time=np.zeros(0) if tracks is None else tracks.sample_times, frame_time=run.frame_times,
                 detections=run.detections, motion=run.motion.chosen, motion_reason=run.motion.reason,
                 motion_time=run.motion.times, homography=run.motion.homographies, residual=run.motion.residuals,
                 centre=np.array(run.motion.centre))
