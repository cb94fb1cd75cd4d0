"""The shifts a search scans: the distance between scanned shifts (from how straight camera 2's
track curves run), the shifts where the cameras' sample segments overlap, and those a search window
allows."""

from __future__ import annotations

import numpy as np

from ..assess import MIN_CORRESPONDENCES, MIN_SPEED
from ..tracks.container import Tracks
from ..tracks.curve import TrackCurve
from ..tracks.spikes import running_median
from .prior import segments

# Interpolation distances tried, largest first; the scan takes the largest over which camera 2's
# track curves deviate from its chord by at most MAX_CHORD_DEVIATION px (median): measured 4-5 px at
# d = 32 on the drone recordings (30 fps), 6-10 px at d = 8 on the paper's synthetic setting.
SCAN_DISTANCES = (64.0, 32.0, 16.0, 8.0, 4.0, 2.0, 1.0)
MAX_CHORD_DEVIATION = 10.0


def chord_deviation(curves: list[TrackCurve], d: float, max_samples: int = 2000) -> float:
    """Median distance of s(j + d/2) from the chord's midpoint (s(j) + s(j + d)) / 2, in px, on
    the running median of camera 2's samples (gross outliers say nothing about the motion)."""
    deviations = []
    for t in curves:
        if len(t.frames) < 5:
            continue
        s = TrackCurve(np.column_stack([t.frames, running_median(t.points)]), "linear", t.max_gap)
        frames = t.frames[:: max(1, len(t.frames) * len(curves) // max_samples)]
        p0, ok0 = s(frames)
        p1, ok1 = s(frames + d / 2)
        p2, ok2 = s(frames + d)
        # Where the point stands still every d looks straight: judge the moving stretches.
        ok = ok0 & ok1 & ok2 & (np.linalg.norm(p2 - p0, axis=1) >= MIN_SPEED * d)
        deviations.append(np.linalg.norm(p1[ok] - (p0[ok] + p2[ok]) / 2, axis=1))
    deviations = np.concatenate(deviations) if deviations else np.zeros(0)
    return float(np.median(deviations)) if len(deviations) else np.inf


def scan_distance(curves: list[TrackCurve]) -> float:
    """The largest interpolation distance over which camera 2's track curves are nearly straight."""
    for d in SCAN_DISTANCES:
        if chord_deviation(curves, d) <= MAX_CHORD_DEVIATION:
            return d
    return SCAN_DISTANCES[-1]


def shift_intervals(cam1: Tracks, cam2: Tracks, rho: float) -> list[tuple[float, float]]:
    """The shifts beta for which j = rho * i + beta maps a segment of camera 1's samples onto one of
    camera 2's (camsync.pair.prior.segments: stray samples and long gaps dropped), merged; a pair of
    segments counts where camera 2's spans at least MIN_CORRESPONDENCES of camera 1's frames."""
    pieces = [(segments(t1), segments(t2)) for t1, t2 in zip(cam1, cam2)]
    spans = sorted((s2[0, 0] - rho * s1[-1, 0], s2[-1, 0] - rho * s1[0, 0])
                   for p1, p2 in pieces for s1 in p1 for s2 in p2 if (s2[-1, 0] - s2[0, 0]) / rho >= MIN_CORRESPONDENCES)
    merged: list[tuple[float, float]] = []
    for low, high in spans:
        if merged and low <= merged[-1][1]:
            merged[-1] = (merged[-1][0], max(merged[-1][1], high))
        else:
            merged.append((low, high))
    return merged


def window_shifts(window: tuple[float, float, float], rho: float) -> tuple[float, float]:
    """The shifts beta (at camera 1's frame 0) of the mappings j = rho * i + beta that take the
    window's frame i into its j_low..j_high."""
    i, low, high = window
    return low - rho * i, high - rho * i
