"""Partners from the timeline itself: once the timeline places a camera (or one reliable pair
joins it to a placed camera), the cameras whose recordings overlap its own there are the ones
that can share its view, a far surer guess than the co-visibility evidence. Found by one sort of
the recordings' starts: each query looks only at recordings that start within the longest one's
length before its end."""

from __future__ import annotations

import numpy as np

MIN_SHARED = 100.0  # frames of the reference two recordings must share on the timeline


def spans_on_timeline(links, rho: np.ndarray, beta: np.ndarray, spans: np.ndarray) -> np.ndarray:
    """(n, 2) each camera's recording (spans: its first and last sample frame) in frames of the
    reference: placed cameras by their clocks (rho, beta; NaN: unplaced), an unplaced camera by
    its first reliable pair with a placed one; NaN where neither."""
    n = len(spans)
    rho, beta = np.asarray(rho[:n], float), np.asarray(beta[:n], float)
    on = (spans - beta[:, None]) / rho[:, None]
    for p in links:
        if p.b >= n or not p.result.reliable or np.isnan(on[p.a, 0]) == np.isnan(on[p.b, 0]):
            continue
        known, other = (p.a, p.b) if np.isfinite(on[p.a, 0]) else (p.b, p.a)
        frames = spans[other]  # the other camera's frames in the known camera's, through the pair
        frames = (frames - p.result.beta) / p.result.rho if other == p.b else p.result.rho * frames + p.result.beta
        on[other] = np.sort((frames - beta[known]) / rho[known])
    return on


class Recordings:
    """The cameras' recordings on the timeline (spans_on_timeline), sorted by start once."""

    def __init__(self, on: np.ndarray):
        self.on = on
        known = np.flatnonzero(np.isfinite(on[:, 0]))
        self.order = known[np.argsort(on[known, 0], kind="stable")]
        self.starts = on[self.order, 0]
        self.longest = float(np.max(on[known, 1] - on[known, 0], initial=0.0))

    def partners(self, k: int, synced: set, count: int) -> list[int]:
        """Camera k's `count` partners sharing the most of its recording on the timeline (at
        least MIN_SHARED frames) whose pair is not in synced."""
        first, last = self.on[k]
        if np.isnan(first):
            return []
        near = self.order[np.searchsorted(self.starts, first - self.longest):
                          np.searchsorted(self.starts, last, side="right")]
        shared = np.minimum(self.on[near, 1], last) - np.maximum(self.on[near, 0], first)
        keep = (shared >= MIN_SHARED) & (near != k)
        near, shared = near[keep], shared[keep]
        ranked = near[np.lexsort((near, -shared))]
        return [int(j) for j in ranked if tuple(sorted((k, int(j)))) not in synced][:count]
