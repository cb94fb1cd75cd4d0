"""Tracks of a video cached on disk, keyed by the file's content and the tracking settings, so that
a second run over the same file does not decode it again."""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import numpy as np

from ..tracks import Tracks

FORMAT = 1  # bump when the tracking changes what it computes for the same settings
CHUNK = 1 << 20


def default_folder() -> Path:
    """$CAMSYNC_CACHE, else $XDG_CACHE_HOME/camsync, else ~/.cache/camsync."""
    if os.environ.get("CAMSYNC_CACHE"):
        return Path(os.environ["CAMSYNC_CACHE"])
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "camsync"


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


def load(folder: Path, name: str, label: str) -> Tracks | None:
    file = Path(folder) / f"{name}.npz"
    if not file.is_file():
        return None
    try:
        with np.load(file) as data:
            ids, rows, times, fps = data["track"], data["rows"], data["time"], float(data["fps"])
    except (OSError, KeyError, ValueError):
        return None  # a damaged entry is recomputed
    groups = [ids == k for k in np.unique(ids)]
    return Tracks([rows[g] for g in groups], label, [times[g] for g in groups], fps)


def store(folder: Path, name: str, tracks: Tracks) -> None:
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    partial = folder / f"{name}.partial.npz"
    np.savez(partial, track=tracks.track_ids, rows=np.concatenate(tracks.tracks), time=tracks.sample_times,
             fps=tracks.fps)
    partial.replace(folder / f"{name}.npz")  # whole entries only, also when two runs race
