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
    reference: placed cameras by their clocks (rho, beta; NaN: unplaced), and from them, one
    reliable pair at a time, the unplaced cameras that reliable pairs reach (a group left off the
    timeline for want of a second path still knows where to look for one); NaN where neither."""
    n = len(spans)
    clock = np.column_stack([rho[:n], beta[:n]]).astype(float)
    neighbours: list[list] = [[] for _ in range(n)]
    for p in links:
        if p.b < n and p.result.reliable:
            neighbours[p.a].append(p)
            neighbours[p.b].append(p)
    frontier = list(np.flatnonzero(np.isfinite(clock[:, 0])))
    while frontier:
        known = frontier.pop()
        for p in neighbours[known]:
            other = p.b if p.a == known else p.a
            if np.isnan(clock[other, 0]):
                clock[other] = _through(p, known, clock[known])
                frontier.append(other)
    return np.sort((spans - clock[:, 1:]) / clock[:, :1], axis=1)


def _through(p, known: int, clock: np.ndarray) -> np.ndarray:
    """The other camera's (rho, beta) on the timeline from the known camera's, through pair p."""
    rho, beta = clock
    if known == p.a:  # j_b = r j_a + c with j_a = rho t + beta
        return np.array([p.result.rho * rho, p.result.rho * beta + p.result.beta])
    return np.array([rho / p.result.rho, (beta - p.result.beta) / p.result.rho])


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
