"""Alias families: other shifts that explain the samples nearly as well as the estimate.

A path flown in closed loops (a drone circuit, a runner on a track, cars on a lap) looks the same
one period later, so camera 2's view of one lap fits camera 1's view of every lap: the shifts a
period apart form a family, and the data cannot tell them apart. The search ranks candidates by
support, which favours the family member of the largest overlap whatever the truth is. Each
camera's own track reveals such periods (it repeats itself at that lag); at each shift they imply
the model is fitted again (a RANSAC of the time-shift solver there), and camsync.assess judges
whether it explains its overlap nearly as well as the estimate explains its own.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ..assess import MIN_CORRESPONDENCES
from ..geometry.robust import ransac, ransac_options
from ..geometry.scoring import inliers_at
from ..tracks.container import Tracks
from ..tracks.curve import correspondences
from ..tracks.spikes import running_median

GRID_CELLS = 256  # a camera's self-similarity is first judged on this many cells of its span
MAX_TRACKS = 8  # the longest tracks of a camera judge its self-similarity
MAX_SAMPLES = 2000  # samples whose distance to the tracks a lag later judge that lag
# A lag repeats the track when the median distance between its samples and theirs that lag later
# is at most this share of the median distance over all lags (unrelated points of the track).
SELF_SIMILAR_SHARE = 0.15
MAX_PERIODS = 3  # lags kept per camera, the most self-similar first
SAME_SHIFT = 8.0  # frames of camera 2: shifts closer than this are one alias
REACH = 2.0  # the alias's RANSAC linearises over this many frames: its lag is known to a frame
ALIAS_ITERATIONS = 300
ALIAS_ROWS = 1000
ALIAS_SEED = 7_777_777  # alias k's RANSAC draws from seed + k * ALIAS_SEED


@dataclass(frozen=True)
class Alias:
    """Another shift and what a model refitted there explains: shift is its beta (frames of camera
    2, the estimate's rho), period the lag that proposed it (frames of camera 2), inliers of its
    overlap."""

    shift: float
    period: float
    inliers: int
    overlap: int

    @property
    def inlier_ratio(self) -> float:
        return self.inliers / self.overlap if self.overlap else 0.0

    def to_dict(self) -> dict:
        return {"shift": self.shift, "period": self.period, "support": self.inliers, "n_overlap": self.overlap}


def _median_distances(points: np.ndarray, present: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per lag (in cells) the median distance between present cells that lag apart, and the pairs
    counted (NaN and 0 where none)."""
    n = len(points)
    later = np.arange(n)[:, None] + np.arange(n)[None, :]  # [cell, lag] -> the cell lag later
    both = (later < n) & present[:, None]
    later = np.minimum(later, n - 1)
    both &= present[later]
    gaps = np.where(both, np.linalg.norm(points[later] - points[:, None, :], axis=2), np.nan)
    counts = both.sum(axis=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # lags with no pair: NaN
        return np.nanmedian(gaps, axis=0), counts


def _lag_distance(tracks, lag: float) -> float:
    """The median distance between the tracks' samples (at most MAX_SAMPLES of them, evenly) and
    the tracks themselves lag frames later (interpolated), px."""
    gaps = []
    stride = max(1, sum(len(t) for t in tracks) // MAX_SAMPLES)
    for t in tracks:
        points = running_median(t[:, 1:3])
        later = t[::stride, 0] + lag
        inside = later <= t[-1, 0]
        if inside.any():
            moved = np.column_stack([np.interp(later[inside], t[:, 0], points[:, c]) for c in (0, 1)])
            gaps.append(np.linalg.norm(moved - points[::stride][inside], axis=1))
    return float(np.median(np.concatenate(gaps))) if gaps else np.inf


def _finer(tracks, lag: float, cell: float) -> float:
    """The lag within a cell of `lag`, to a frame, where the tracks repeat best: on steps of an
    eighth of the cell, then frame by frame about the best of them."""
    best = lag
    for step, reach in ((max(1.0, cell / 8), cell), (1.0, max(1.0, cell / 8))):
        lags = np.arange(best - reach, best + reach + 0.5 * step, step)
        best = float(min(lags[lags > 0], key=lambda g: _lag_distance(tracks, g)))
    return best


def _grid_distances(tracks, cell: float, n: int) -> np.ndarray:
    """Per lag of 0..n-1 cells the median distance between the tracks' samples that lag apart
    (their running medians, weighted by each track's pairs), inf where too few pairs meet."""
    weighted, counts = np.zeros(n), np.zeros(n, int)
    for t in tracks:
        if len(t) < 2 * MIN_CORRESPONDENCES:
            continue
        index = np.minimum(np.round((t[:, 0] - t[0, 0]) / cell).astype(int), n - 1)
        points, present = np.zeros((index[-1] + 1, 2)), np.zeros(index[-1] + 1, bool)
        points[index], present[index] = running_median(t[:, 1:3]), True
        medians, pairs = _median_distances(points, present)
        weighted[:len(pairs)] += np.nan_to_num(medians) * pairs
        counts[:len(pairs)] += pairs
    valid = counts >= MIN_CORRESPONDENCES
    valid[0] = False
    return np.where(valid, weighted / np.maximum(counts, 1), np.inf)


def self_similar_lags(tracks: Tracks) -> list[float]:
    """Lags in frames at which the camera's own tracks repeat: the most self-similar local minima
    of the median distance between samples that lag apart, on a grid of GRID_CELLS cells, then to
    a frame."""
    first, last = tracks.frame_range
    cell = max(1.0, (last - first) / GRID_CELLS)
    n = int(np.ceil((last - first) / cell)) + 1
    longest = sorted(tracks, key=len, reverse=True)[:MAX_TRACKS]
    distance = _grid_distances(longest, cell, n)
    if not np.isfinite(distance).any():
        return []
    typical = float(np.median(distance[np.isfinite(distance)]))
    # Past the lags where the track is still near itself, the minima that come back near it.
    start = 1 + int(np.argmax(distance[1:] > 2 * SELF_SIMILAR_SHARE * typical))
    minima = [k for k in range(start, n) if distance[k] <= SELF_SIMILAR_SHARE * typical
              and distance[k] <= distance[k - 1] and distance[k] <= distance[min(k + 1, n - 1)]]
    minima.sort(key=lambda k: distance[k])
    return [_finer(longest, k * cell, cell) for k in minima[:MAX_PERIODS]]


def alias_shifts(pair, beta: float, rho: float) -> list[tuple[float, float]]:
    """(shift, period) in frames of camera 2 for each shift a repeat of either camera's tracks
    proposes: camera 1's lag L maps to rho * L frames of camera 2, on both sides of beta."""
    periods = [rho * lag for lag in self_similar_lags(pair.cam1)] + self_similar_lags(pair.cam2)
    return [(beta + sign * period, period) for period in periods for sign in (-1.0, 1.0)]


def find_aliases(pair, solution, options) -> list[Alias]:
    """Every shift a period proposes, with the inliers of a model refitted there over its overlap
    (those without overlap left out)."""
    if solution.matrix is None:
        return []
    cam1, curves, o = pair.cam1, pair.curves, options
    found: list[Alias] = []
    for k, (shift, period) in enumerate(alias_shifts(pair, solution.beta, solution.rho)):
        data = correspondences(cam1, curves, shift, solution.rho, REACH)
        if len(data) < MIN_CORRESPONDENCES:
            continue
        fit = ransac(data.subset(ALIAS_ROWS), solver=o.solver, beta0=shift, d=REACH, error=o.error,
                     options=ransac_options(threshold=o.threshold, seed=o.seed + (k + 1) * ALIAS_SEED,
                                            max_iterations=ALIAS_ITERATIONS))
        if fit.matrix is None:
            continue
        inliers, overlap = inliers_at(cam1, curves, fit.matrix, fit.beta, solution.rho, o.threshold, o.error)
        if overlap >= MIN_CORRESPONDENCES:
            found.append(Alias(float(fit.beta), float(period), inliers, overlap))
    return distinct(found, solution.beta)


def distinct(aliases: list[Alias], beta: float) -> list[Alias]:
    """One alias per shift (both cameras may propose it), the best explained kept, none at beta."""
    kept: list[Alias] = []
    for a in sorted(aliases, key=lambda a: -a.inlier_ratio):
        if abs(a.shift - beta) > SAME_SHIFT and all(abs(a.shift - k.shift) > SAME_SHIFT for k in kept):
            kept.append(a)
    return sorted(kept, key=lambda a: a.shift)
