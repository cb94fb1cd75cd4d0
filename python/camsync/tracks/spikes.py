"""Gross detection errors: samples far from the running median of their neighbours."""

from __future__ import annotations

import numpy as np
from scipy.ndimage import median_filter

from .container import Tracks


def running_median(points: np.ndarray) -> np.ndarray:
    """(n, 2) points -> their running median over 5 samples (gross outliers say nothing of the motion)."""
    return np.column_stack([median_filter(points[:, c], size=5, mode="nearest") for c in (0, 1)])


def without_spikes(tracks: Tracks, max_deviation: float) -> Tracks:
    """Tracks without samples farther than max_deviation px from the running median of 5 samples
    (gross detection errors), or, for a track's first and last sample, from the line through the
    two samples next to it: the median's window repeats an end sample three times, so it would
    never see a spike there (and an end's error pulls the time scale most)."""
    cleaned = []
    for t in tracks:
        if len(t) < 5:
            cleaned.append(t)
            continue
        deviation = np.linalg.norm(t[:, 1:3] - running_median(t[:, 1:3]), axis=1)
        deviation[[0, -1]] = [np.linalg.norm(t[end, 1:3] - extrapolated(t[[near, next_near]], t[end, 0]))
                              for end, near, next_near in ((0, 1, 2), (-1, -2, -3))]
        keep = deviation <= max_deviation
        cleaned.append(t[keep] if keep.sum() >= 2 else t)
    return Tracks(cleaned, tracks.name)


def extrapolated(rows: np.ndarray, frame: float) -> np.ndarray:
    """The point at frame on the line through two rows [frame, x, y]."""
    (f0, *p0), (f1, *p1) = rows
    return np.asarray(p0) + (np.asarray(p0) - np.asarray(p1)) * (frame - f0) / (f0 - f1)
