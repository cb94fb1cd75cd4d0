"""Which pairs of a camera network to synchronize: all of them, or a spanning set with redundancy.

N cameras have N(N-1)/2 pairs: 4950 for 100 cameras. The spanning selection first ranks pairs by
cheap co-visibility evidence: the best z-score over all shifts of the correlation of both cameras'
log image speed (camsync.pair.prior, by FFT on one time grid, no RANSAC), for every pair of a
network of fewer than INDEX_FROM cameras and, in a larger one, for the pairs that a shift-invariant
index of the speed signals proposes (camsync.network.candidates), so that the evidence grows as
N log N, not N^2. It synchronizes a maximum spanning tree of that evidence and each camera's
INITIAL_PARTNERS best partners; then, in
rounds, each camera with fewer than MIN_LINKS pairs on the timeline, each camera of a pair the
timeline rejects (its cycles disagree) and each side of a bridge (a pair that is the only path
between two groups of cameras) gets its next best partners, until no camera asks for more or
MAX_ROUNDS have run.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np
from scipy.sparse import csr_array, triu
from scipy.sparse.csgraph import minimum_spanning_tree

from ..pair.prior import (
    SPEED_PAIRS,
    cross_sums,
    grid,
    segments,
    smoothed,
    speed_signals,
    speed_z,
    summed,
)
from ..tracks.container import Tracks
from .candidates import candidate_pairs
from .graph import bridge_sides
from .overlap import Recordings

SELECTIONS = ("auto", "all", "spanning")
MAX_ALL_PAIRS = 12  # cameras up to which "auto" synchronizes every pair
INITIAL_PARTNERS = 2
ADDED_PARTNERS = 2
MIN_LINKS = 2  # pairs on the timeline a camera should have: two independent paths to the others
MAX_ROUNDS = 4
MIN_EVIDENCE_OVERLAP = 30  # grid samples both cameras must share at a shift for its z-score to count
INDEX_FROM = 64  # cameras from which the index proposes the pairs whose evidence is computed


def resolve_selection(pairs, n: int) -> str | list[tuple[int, int]]:
    """The selection for n cameras: "all", "spanning", or the given pairs checked (each once, as
    (a, b) with a < b)."""
    if isinstance(pairs, str):
        if pairs not in SELECTIONS:
            raise ValueError(f"pairs must be one of {SELECTIONS} or a list of camera pairs, got {pairs!r}")
        return pairs if pairs != "auto" else ("all" if n <= MAX_ALL_PAIRS else "spanning")
    chosen = set()
    for pair in pairs:
        a, b = sorted(int(k) for k in pair)
        if a == b or not 0 <= a < b < n:
            raise ValueError(f"pair {tuple(pair)}: need two different cameras in [0, {n})")
        chosen.add((a, b))
    return sorted(chosen)


def _speed_grids(tracks: Tracks, unit: float) -> list[list]:
    """Each track's segments on the grid of `unit` frames (camsync.pair.prior.grid)."""
    return [[g for s in segments(t) if (g := grid(smoothed(s), unit, 2.0 * unit, lambda xy: xy)) is not None]
            for t in tracks]


def covisibility(cams: list[Tracks], fps, pairs: list[tuple[int, int]] | None = None) -> csr_array:
    """(n, n) sparse evidence that two cameras see the same motion: the best speed-correlation
    z-score over every shift, on one time grid (the slowest camera's frame period; frames when no
    frame rate is known), stored for every pair compared: the given pairs, else all pairs below
    INDEX_FROM cameras and the index's candidates from there. Track k of two cameras are compared
    when both have the same number of tracks, else every pair of tracks (the best counts); 0 where
    nothing overlaps."""
    n = len(cams)
    rates = [f for f in (fps or []) if f is not None]
    default = float(np.median(rates)) if rates else 1.0
    rates = [default if fps is None or fps[k] is None else float(fps[k]) for k in range(n)]
    period = 1.0 / min(rates)
    grids = [_speed_grids(c, r * period) for c, r in zip(cams, rates)]
    if pairs is None:
        pairs = list(combinations(range(n), 2)) if n < INDEX_FROM else candidate_pairs(grids)
    values = [_pair_evidence(grids[a], grids[b]) for a, b in pairs]
    first, second = (np.array(side, dtype=int) for side in zip(*pairs)) if pairs else (np.zeros(0, int),) * 2
    return csr_array((np.tile(values, 2), (np.r_[first, second], np.r_[second, first])), shape=(n, n))


def _pair_evidence(tracks1: list[list], tracks2: list[list]) -> float:
    if len(tracks1) == len(tracks2):  # track k sees the same object in both
        return _best_z([(g1, g2) for t1, t2 in zip(tracks1, tracks2) for g1 in t1 for g2 in t2])
    return max((_best_z([(g1, g2) for g1 in t1 for g2 in t2]) for t1 in tracks1 for t2 in tracks2), default=0.0)


def _best_z(segment_pairs) -> float:
    """The best z-score over the lags of the speed correlations summed over segment pairs."""
    parts = [(g2.first - (g1.first + len(g1.valid) - 1), cross_sums(speed_signals(g1), speed_signals(g2), SPEED_PAIRS))
             for g1, g2 in segment_pairs]
    best = 0.0
    for _, sums in summed(parts):
        keep = sums[0] >= MIN_EVIDENCE_OVERLAP
        if keep.any():
            best = max(best, float(speed_z(sums[:, keep]).max()))
    return best


def spanning_pairs(evidence: csr_array) -> list[tuple[int, int]]:
    """A maximum spanning tree (a forest where the compared pairs do not join every camera) of the
    evidence and each camera's INITIAL_PARTNERS best partners."""
    n = evidence.shape[0]
    # Maximum spanning tree: minimum of (largest + 1 - evidence) on every compared pair (all positive).
    cost = evidence.copy()
    cost.data = evidence.data.max(initial=0.0) + 1.0 - cost.data
    tree = minimum_spanning_tree(triu(cost, k=1)).tocoo()
    chosen = {tuple(sorted((int(a), int(b)))) for a, b in zip(tree.row, tree.col)}
    for k in range(n):
        chosen |= {tuple(sorted((k, j))) for j in _partners(evidence, k, set(), INITIAL_PARTNERS)}
    return sorted(chosen)


def _partners(evidence: csr_array, k: int, synced: set, count: int) -> list[int]:
    """Camera k's best `count` compared partners by evidence whose pair is not in synced."""
    partners, values = _row(evidence, k)
    order = [int(j) for j in partners[np.lexsort((partners, -values))]]
    return [j for j in order if j != k and tuple(sorted((k, j))) not in synced][:count]


def needed_pairs(n: int, links, evidence: csr_array,
                 recordings: Recordings | None = None) -> list[tuple[int, int]]:
    """The next pairs to synchronize after a timeline solve (links: Links with `used` set):
    partners for cameras with fewer than MIN_LINKS used pairs and for both cameras of a reliable
    pair the timeline rejected (those overlapping its recording on the timeline where it has a
    place there, camsync.network.overlap; else by evidence), and the best pair across every
    bridge of the used graph."""
    synced = {(p.a, p.b) for p in links}
    used = [(p.a, p.b) for p in links if p.used]
    degree = np.bincount([k for pair in used for k in pair], minlength=n)
    asking = {k for k in range(n) if degree[k] < MIN_LINKS}
    asking |= {k for p in links if p.result.reliable and not p.used for k in (p.a, p.b)}
    wanted = set()
    for k in asking:
        partners = recordings.partners(k, synced, ADDED_PARTNERS) if recordings is not None else []
        wanted |= {tuple(sorted((k, j))) for j in partners or _partners(evidence, k, synced, ADDED_PARTNERS)}
    for side in bridge_sides(n, used):
        across = [(value, pair) for a in side for b, value in zip(*_row(evidence, a))
                  if b not in side and (pair := tuple(sorted((a, int(b))))) not in synced]
        if across:
            wanted.add(max(across)[1])
    return sorted(wanted - synced)


def _row(evidence: csr_array, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Camera k's compared partners and their evidence."""
    row = slice(evidence.indptr[k], evidence.indptr[k + 1])
    return evidence.indices[row], evidence.data[row]
