"""The shift prior: every time shift of a pair ranked at once, before any RANSAC.

Two scores over the shifts beta (at one time scale rho), each a sum over the samples of both
cameras at beta, computed for every beta by FFT cross-correlation in O(n log n):

- geometric: the epipolar constraint x2^T F x1 = 0 (or H's x2 x H x1 = 0) is linear in the
  model's 9 entries, and the moment matrix sum(a a^T) of its rows a(x1, x2) is a sum of products
  x1_c x1_d x2_a x2_b: 36 cross-correlations give it at every shift. Its smallest eigenvalue over
  the second smallest is near 0 where one model fits every pair of points (the algebraic 8-point
  residual, with no outlier rejection: the points are the running median of 5 samples).
- speed: the normalised cross-correlation of both cameras' log image speed, high-passed. An
  object speeds up, slows down and turns at the same instants in every view.

The samples are cut into segments where a gap is longer than the segment so far (and
SEGMENT_GAP), and segments of fewer than MIN_SEGMENT samples are dropped: a stray sample far from
the rest, or a gap of 1e9 frames, costs nothing. Camera 1 is sampled on its integer frames,
camera 2 on multiples of rho, so that every pair of segments shares one grid of shifts
(multiples of rho); a long recording is sampled every `step` frames so that the grids stay below
MAX_GRID points.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.fft import irfft, next_fast_len, rfft
from scipy.ndimage import uniform_filter1d

from .. import native
from ..tracks.spikes import running_median, without_spikes
from .prepare import PreparedPair

SEGMENT_GAP = 64.0  # frames: a shorter gap never starts a segment
MIN_SEGMENT = 30  # samples of a segment the prior keeps
MAX_GAP = 8.0  # frames: the prior interpolates across shorter gaps (or the pair's max_gap if longer)
MAX_GRID = 1 << 17  # grid points per camera; beyond, every step-th frame
HIGH_PASS = 64  # grid points: the window of the speed's moving average taken out
MIN_SPEED = 0.05  # px per frame added to the speed before its logarithm
COARSE_STRIDE = 4  # shifts of the grid between the geometric score's first evaluations
REFINED_PEAKS = 16  # the best coarse shifts whose neighbours are evaluated too
PRODUCTS = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))  # x_a x_b of homogeneous points, a <= b


@dataclass
class ShiftScores:
    """The prior at one rho: shifts (frames of camera 2) and, at each, the geometric score (minus
    the eigenvalue ratio), the speed correlation's z-score (both: higher is better) and the frames
    of camera 1 in the overlap."""

    rho: float
    beta: np.ndarray
    geometric: np.ndarray
    speed: np.ndarray
    overlap: np.ndarray

    @property
    def best(self) -> tuple[float, float]:
        """The best geometric and speed scores over every shift."""
        return float(self.geometric.max(initial=-np.inf)), float(self.speed.max(initial=-np.inf))

    def peaks(self, score: np.ndarray, separation: float, count: int) -> list[int]:
        """The indices of the `count` best scores (highest) whose shifts are `separation` apart."""
        picked: list[int] = []
        for k in np.argsort(-score, kind="stable"):
            if len(picked) == count or not np.isfinite(score[k]):
                break
            if all(abs(self.beta[k] - self.beta[j]) > separation for j in picked):
                picked.append(int(k))
        return picked


def segments(track: np.ndarray) -> list[np.ndarray]:
    """The track's rows cut at gaps longer than SEGMENT_GAP and than the segment before the gap,
    segments of fewer than MIN_SEGMENT samples dropped."""
    frames = track[:, 0]
    cuts, start = [], 0
    for k in np.flatnonzero(np.diff(frames) > SEGMENT_GAP) + 1:
        if frames[k] - frames[k - 1] > frames[k - 1] - frames[start]:
            cuts.append(k)
            start = k
    pieces = np.split(track, cuts)
    return [p for p in pieces if len(p) >= MIN_SEGMENT]


@dataclass
class Grid:
    """One segment on a uniform grid: its first index (frame = index * unit), homogeneous
    normalised points masked to 0 outside runs, and the high-passed log speed with its mask."""

    first: int
    points: np.ndarray  # (n, 3)
    valid: np.ndarray  # (n,) float 0/1
    speed: np.ndarray
    speed_valid: np.ndarray


def smoothed(segment: np.ndarray) -> np.ndarray:
    """The segment's rows [frame, x, y] with the points' running median of 5 samples: the prior
    rejects no outlier, and gross ones say nothing of the motion."""
    points = running_median(segment[:, 1:3]) if len(segment) >= 5 else segment[:, 1:3]
    return np.column_stack([segment[:, 0], points])


def grid(segment: np.ndarray, unit: float, max_gap: float, normalise) -> Grid | None:
    """The (smoothed) segment sampled at the multiples of unit inside it (None: fewer than 2 grid
    points)."""
    first, last = int(np.ceil(segment[0, 0] / unit)), int(np.floor(segment[-1, 0] / unit))
    if last - first < 2:
        return None
    at = np.arange(first, last + 1) * unit
    xy, valid = native.interpolate_linear(np.ascontiguousarray(segment[:, 0]), np.ascontiguousarray(segment[:, 1:3]),
                                         at, max(max_gap, unit))
    valid = valid.astype(float)
    points = np.column_stack([normalise(xy), np.ones(len(at))]) * valid[:, None]
    speed_valid = valid * np.roll(valid, 1) * np.roll(valid, -1)
    speed_valid[[0, -1]] = 0.0
    speed = np.log(np.linalg.norm(np.gradient(xy, axis=0), axis=1) / unit + MIN_SPEED) * speed_valid
    return Grid(first, points, valid, high_passed(speed, speed_valid), speed_valid)


def high_passed(speed: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """The (masked) speed less its moving average over HIGH_PASS valid grid points."""
    average = uniform_filter1d(speed, HIGH_PASS, mode="constant")
    weight = uniform_filter1d(valid, HIGH_PASS, mode="constant")
    return (speed - average / np.maximum(weight, 1e-9)) * valid


def normaliser(points: np.ndarray):
    """Hartley's normalisation of (n, d) points: centroid to 0, mean distance sqrt(d)."""
    centre = points.mean(axis=0)
    scale = np.sqrt(points.shape[1]) / max(float(np.mean(np.linalg.norm(points - centre, axis=1))), 1e-12)
    return lambda x: (x - centre) * scale


def speed_signals(g: Grid) -> np.ndarray:
    """The speed's signals: its mask, the speed, its square."""
    return np.stack([g.speed_valid, g.speed, g.speed**2])


def signals(g: Grid, products=PRODUCTS) -> np.ndarray:
    """The per-sample signals whose cross-correlations the scores need: the products of the
    homogeneous point's coordinates, then speed_signals."""
    p = g.points
    return np.concatenate([np.stack([p[:, a] * p[:, b] for a, b in products]), speed_signals(g)])


# The cross-correlations of speed_signals (camera 1's row, camera 2's row) that speed_z needs:
# mask.mask, speed.mask, mask.speed, speed^2.mask, mask.speed^2, speed.speed.
SPEED_PAIRS = ((0, 0), (1, 0), (0, 1), (2, 0), (0, 2), (1, 1))
# Of signals: the 36 point products (camera 1's product p, camera 2's q at 6 q + p), then the speed's.
PAIRS = [(p, q) for q in range(6) for p in range(6)] + [(6 + p, 6 + q) for p, q in SPEED_PAIRS]


def cross_sums(s1: np.ndarray, s2: np.ndarray, pairs) -> np.ndarray:
    """sum_t s1[p, t] s2[q, t + L] for each (p, q) of pairs and every lag L from -(n1 - 1) to
    n2 - 1, by FFT: (len(pairs), n1 + n2 - 1)."""
    size = s1.shape[1] + s2.shape[1] - 1
    n = next_fast_len(size, real=True)
    f1, f2 = rfft(s1[:, ::-1], n, axis=1), rfft(s2, n, axis=1)
    left, right = (np.array(side) for side in zip(*pairs))
    return irfft(f1[left] * f2[right], n, axis=1)[:, :size]


def lag_sums(g1: Grid, g2: Grid) -> tuple[int, np.ndarray]:
    """cross_sums of two segments' signals for every PAIRS entry, with the first lag's index
    (camera 2's grid index minus camera 1's)."""
    return g2.first - (g1.first + len(g1.valid) - 1), cross_sums(signals(g1), signals(g2), PAIRS)


def summed(parts: list[tuple[int, np.ndarray]]) -> list[tuple[int, np.ndarray]]:
    """The lag sums of all segment pairs added where their lags meet, as windows of consecutive
    lags (first lag index, sums): lags no pair reaches take no memory."""
    windows: list[tuple[int, int, list]] = []
    for first, sums in sorted(parts, key=lambda p: p[0]):
        if windows and first <= windows[-1][1]:
            low, high, members = windows[-1]
            windows[-1] = (low, max(high, first + sums.shape[1]), members + [(first, sums)])
        else:
            windows.append((first, first + sums.shape[1], [(first, sums)]))
    out = []
    for low, high, members in windows:
        total = np.zeros((members[0][1].shape[0], high - low))
        for first, sums in members:
            total[:, first - low:first - low + sums.shape[1]] += sums
        out.append((low, total))
    return out


def geometric_matrices(sums: np.ndarray, model: str) -> np.ndarray:
    """The 9x9 moment matrices of the constraint's rows at every lag, (lags, 9, 9)."""
    return (_MOMENT_WEIGHTS[model] @ sums[:36]).T.reshape(-1, 9, 9)


def moment_weights(model: str) -> np.ndarray:
    """(81, 36): each entry of the model's moment matrix as a weighted sum of the point products'
    lag sums (of PAIRS, camera 1's product p and camera 2's q at 6 q + p)."""
    index = {pair: k for k, pair in enumerate(PRODUCTS)}

    def column(a, b, c, d):  # sum x2_a x2_b x1_c x1_d
        return 6 * index[tuple(sorted((a, b)))] + index[tuple(sorted((c, d)))]

    # Each row of the constraint is (S_0 . x2) x1, (S_1 . x2) x1, (S_2 . x2) x1 for a selector S.
    if model == "F":
        selectors = [np.eye(3)]
    else:  # x2 x H x1 = 0: two independent rows
        selectors = [np.array([[0, 0, 0], [0, 0, -1], [0, 1, 0]]), np.array([[0, 0, 1], [0, 0, 0], [-1, 0, 0]])]
    weights = np.zeros((9, 9, 36))
    for S in selectors:
        for i in range(3):
            for j in range(3):
                for a, b in zip(*np.nonzero(np.outer(S[i], S[j]))):
                    for c in range(3):
                        for d in range(3):
                            weights[3 * i + c, 3 * j + d, column(a, b, c, d)] += S[i][a] * S[j][b]
    return weights.reshape(81, 36)


_MOMENT_WEIGHTS = {model: moment_weights(model) for model in ("F", "H")}


class ShiftPrior:
    """The prior of one prepared pair: its segments smoothed and camera 1's grids built once, the
    scores at any rho (camera 2's grid is the one part that depends on rho).

    Camera 1's samples farther than max_deviation px from their running median are dropped first,
    as the pair's camera 2 already is (camsync.pair.prepare): with 30 % gross outliers, 3 of 5 samples
    are outliers often enough (16 %) that the running median alone leaves both scores flat and
    their peaks anywhere."""

    def __init__(self, pair: PreparedPair, model: str, min_overlap: float, max_deviation: float):
        self.model, self.min_overlap = model, min_overlap
        cam1, cam2 = without_spikes(pair.cam1, max_deviation), pair.cam2
        self.pieces = [([smoothed(s) for s in segments(t1)], [smoothed(s) for s in segments(t2)])
                       for t1, t2 in zip(cam1, cam2)]
        self.span1 = sum(s[-1, 0] - s[0, 0] for p1, _ in self.pieces for s in p1)
        self.span2 = sum(s[-1, 0] - s[0, 0] for _, p2 in self.pieces for s in p2)
        self.normalise1, self.normalise2 = normaliser(cam1.points), normaliser(cam2.points)
        self.max_gap = max(pair.max_gap, MAX_GAP)
        self._grids1: dict[int, list[list[Grid]]] = {}

    def grids1(self, step: int) -> list[list[Grid]]:
        if step not in self._grids1:
            self._grids1[step] = [[g for s in p1 if (g := grid(s, step, self.max_gap * step, self.normalise1))]
                                  for p1, _ in self.pieces]
        return self._grids1[step]

    def scores(self, rho: float, min_step: int = 1) -> ShiftScores | None:
        """The scores at every shift where at least min_overlap of camera 1's frames can meet
        camera 2's (None: no pair of segments overlaps that much), on a grid of at least min_step
        frames of camera 1."""
        step = max(min_step, int(np.ceil(max(self.span1, self.span2 / rho) / MAX_GRID)))
        parts = []
        for grids1, (_, p2) in zip(self.grids1(step), self.pieces):
            grids2 = [g for s in p2 if (g := grid(s, step * rho, self.max_gap * step, self.normalise2))]
            parts += [lag_sums(g1, g2) for g1 in grids1 for g2 in grids2]
        # The lags where at least min_overlap of camera 1's frames are valid in both (the product 1 * 1).
        return scored(parts, OVERLAP, 36, step, rho, self.min_overlap, lambda sums: _geometric(sums, self.model))


OVERLAP = 6 * 5 + 5  # of the lag sums: 1 * 1, the samples valid in both


def scored(parts: list[tuple[int, np.ndarray]], overlap: int, speed: int, step: int, rho: float, min_overlap: float,
           geometric) -> ShiftScores | None:
    """The ShiftScores of segment pairs' lag sums (lag_sums-like parts) at the lags where the
    overlap row reaches min_overlap frames (None: none): the speed z-score from the rows from
    `speed` on, and geometric(sums of some lags) -> scores. The moment matrices change slowly
    with the shift (a valley of several frames around the right one): their eigenvalues are taken
    at every COARSE_STRIDE-th shift, then at every shift near the best of those."""
    kept = [(low + lags, sums[:, lags]) for low, sums in summed(parts)
            if len(lags := np.flatnonzero(sums[overlap] * step >= min_overlap))]
    if not kept:
        return None
    lags, sums = np.concatenate([k for k, _ in kept]), np.concatenate([s for _, s in kept], axis=1)
    scores = ShiftScores(rho, lags * step * rho, np.full(len(lags), -np.inf), speed_z(sums[speed:]),
                         sums[overlap] * step)
    coarse = np.arange(0, len(lags), COARSE_STRIDE)
    scores.geometric[coarse] = geometric(sums[:, coarse])
    near = [np.arange(k - COARSE_STRIDE + 1, k + COARSE_STRIDE)
            for k in scores.peaks(scores.geometric, COARSE_STRIDE * step * rho, REFINED_PEAKS)]
    fine = np.setdiff1d(np.clip(np.concatenate(near), 0, len(lags) - 1), coarse) if near else np.zeros(0, int)
    scores.geometric[fine] = geometric(sums[:, fine])
    return scores


def shift_scores(pair: PreparedPair, rho: float, model: str, min_overlap: float,
                 max_deviation: float) -> ShiftScores | None:
    """The prior's scores of one pair at one rho (ShiftPrior.scores)."""
    return ShiftPrior(pair, model, min_overlap, max_deviation).scores(rho)


def _geometric(sums: np.ndarray, model: str) -> np.ndarray:
    """Minus the smallest over the second smallest eigenvalue of the moment matrices."""
    if sums.shape[1] == 0:
        return np.zeros(0)
    matrices = geometric_matrices(sums, model) / sums[OVERLAP][:, None, None]
    eigen = native.smallest_eigenvalues(np.ascontiguousarray(matrices))
    return -eigen[:, 0] / np.maximum(eigen[:, 1], 1e-300)


def speed_z(s: np.ndarray) -> np.ndarray:
    """The speed correlation's z-score ncc * sqrt(n) from its six sums."""
    n, sa, sb, saa, sbb, sab = s
    n_safe = np.maximum(n, 1.0)
    covariance = sab - sa * sb / n_safe
    variance = np.maximum(saa - sa**2 / n_safe, 1e-12) * np.maximum(sbb - sb**2 / n_safe, 1e-12)
    return np.where(n >= 2, covariance / np.sqrt(variance) * np.sqrt(n_safe), -np.inf)
