"""Each camera's likely partners without comparing every pair: a shift-invariant index of the
cameras' speed signals.

Every window of WINDOW grid samples of a camera's high-passed log image speed (every INDEX_STRIDE
samples) becomes a short unit vector (smoothed, every WINDOW_STEP-th sample, centred), projected
on its DIMENSIONS principal axes and stored in one KD-tree. Every QUERY_STRIDE-th window asks for
its NEIGHBOURS nearest windows of other cameras; each answer is a vote for that camera at the
shift between the two windows. One window's neighbours are mostly chance, but the windows along
a shared stretch vote for the same shift, so a pair's score is its most voted shift (with the
two next to it). Each camera keeps its CANDIDATES best scored partners: building and querying the
tree grows as W log W in the W windows, against the N^2 pairs of comparing every pair.
"""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from scipy.ndimage import gaussian_filter1d
from scipy.spatial import cKDTree

WINDOW = 256  # grid samples of a window: the speed's evidence builds up over hundreds of samples
WINDOW_STEP = 16  # grid samples between the samples a window keeps
INDEX_STRIDE = 4  # grid samples between indexed windows
QUERY_STRIDE = 16  # grid samples between the windows that ask
MIN_VALID = 0.95  # fraction of a window's samples with a valid speed
DIMENSIONS = 8  # principal axes the windows are compared on: a KD-tree stays fast in few
NEIGHBOURS = 20
APPROXIMATION = 1.0  # the KD-tree's neighbours within (1 + this) times the true distances: 5x faster at 2000 cameras
OFFSET_BIN = 8  # grid samples of the shift histogram's bins
CANDIDATES = 20  # partners each camera keeps
PCA_ROWS = 20000  # windows the principal axes are fitted on, at most


def candidate_pairs(grids: list[list[list]]) -> list[tuple[int, int]]:
    """The pairs (a < b) in which one camera is among the other's CANDIDATES best partners by the
    index's votes. grids: per camera, per track, the segments' grids (camsync.pair.prior.grid)."""
    vectors, owner, position = _windows(grids)
    if len(vectors) < 2:
        return []
    projected = _principal(vectors)
    asking = np.flatnonzero(position % QUERY_STRIDE < INDEX_STRIDE)
    count = min(NEIGHBOURS + 1, len(vectors))
    _, found = cKDTree(projected).query(projected[asking], k=count, eps=APPROXIMATION)
    a = np.repeat(owner[asking], count)
    b = owner[found.ravel()]
    shift = np.rint((position[found.ravel()] - np.repeat(position[asking], count)) / OFFSET_BIN).astype(np.int64)
    other = a != b
    return _best_partners(len(grids), a[other], b[other], shift[other])


def _windows(grids: list[list[list]]):
    """Every camera's windows as unit vectors, their camera and their first grid sample."""
    vectors, owner, position = [], [], []
    for camera, tracks in enumerate(grids):
        for segment in (g for track in tracks for g in track):
            if len(segment.speed) < WINDOW:
                continue
            speed = gaussian_filter1d(segment.speed, WINDOW_STEP / 2)
            starts = np.arange(0, len(speed) - WINDOW + 1, INDEX_STRIDE)
            valid = np.concatenate([[0.0], np.cumsum(segment.speed_valid)])
            starts = starts[valid[starts + WINDOW] - valid[starts] >= MIN_VALID * WINDOW]
            window = sliding_window_view(speed, WINDOW)[starts, ::WINDOW_STEP]
            window = window - window.mean(axis=1, keepdims=True)
            norm = np.linalg.norm(window, axis=1)
            keep = norm > 1e-9
            vectors.append(window[keep] / norm[keep, None])
            owner.append(np.full(int(keep.sum()), camera))
            position.append(segment.first + starts[keep])
    if not vectors:
        return np.zeros((0, WINDOW // WINDOW_STEP)), np.zeros(0, int), np.zeros(0, int)
    return np.concatenate(vectors), np.concatenate(owner), np.concatenate(position)


def _principal(vectors: np.ndarray) -> np.ndarray:
    """The vectors on their DIMENSIONS principal axes (fitted on an even subsample)."""
    sample = vectors[:: max(1, len(vectors) // PCA_ROWS)]
    axes = np.linalg.svd(sample - sample.mean(axis=0), full_matrices=False)[2][:DIMENSIONS]
    return vectors @ axes.T


def _best_partners(n: int, a: np.ndarray, b: np.ndarray, shift: np.ndarray) -> list[tuple[int, int]]:
    """Each pair's votes at its most voted shift (and the bins beside it), then each camera's
    CANDIDATES best partners."""
    first, second = np.minimum(a, b), np.maximum(a, b)
    shift = np.where(a < b, shift, -shift)
    span = 2 * int(np.abs(shift).max(initial=0)) + 3
    keys, votes = np.unique((first * n + second) * span + shift + span // 2, return_counts=True)
    around = votes.copy()
    for side in (-1, 1):  # a neighbouring key is the next bin of the same pair (bins never wrap)
        at = np.clip(np.searchsorted(keys, keys + side), 0, len(keys) - 1)
        around += np.where(keys[at] == keys + side, votes[at], 0)
    pair = keys // span
    order = np.lexsort((-around, pair))
    pair, score = pair[order], around[order]
    head = np.r_[True, pair[1:] != pair[:-1]]  # each pair's best shift
    pair, score = pair[head], score[head]
    cameras = np.concatenate([pair // n, pair % n])
    partners = np.concatenate([pair % n, pair // n])
    scores = np.concatenate([score, score])
    order = np.lexsort((partners, -scores, cameras))
    cameras, partners = cameras[order], partners[order]
    rank = np.arange(len(cameras)) - np.searchsorted(cameras, cameras)
    kept = rank < CANDIDATES
    return sorted({(int(min(c, p)), int(max(c, p))) for c, p in zip(cameras[kept], partners[kept])})
