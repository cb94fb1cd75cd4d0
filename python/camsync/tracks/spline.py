"""Splines through camera 2's samples: the cubic through each run of samples, and the smoothing
spline whose penalty generalised cross-validation picks."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import PPoly
from scipy.linalg import solve_banded

from .container import Tracks

# The smoothing of camera 2's samples (`smoothed`): the penalties tried, a log grid (units of
# frames^3), and the stretches of samples on which generalised cross-validation picks one.
SMOOTHING_PENALTIES = np.logspace(-3, 5, 9)
SMOOTHING_STRETCHES = 4
SMOOTHING_SAMPLES = 120
MIN_GCV_SAMPLES = 10


def runs_spline(frames: np.ndarray, points: np.ndarray, max_gap: float) -> PPoly | None:
    """One piecewise cubic over the whole track (points of any dimension): a cubic spline through each run of at least 4
    samples (not-a-knot, as scipy's CubicSpline), the chords of shorter runs, and between runs the
    last sample held (a gap is never evaluated but its first breakpoint is: the end of the run).
    None when no run has 2 samples."""
    run = run_index(frames, max_gap)
    length = np.bincount(run)[run]  # each sample's run length
    kept = length >= 2
    if not kept.any():
        return None
    slopes = _run_slopes(frames, points, run, length)[kept]
    x, p, run, length = frames[kept], points[kept], run[kept], length[kept]
    dx = np.diff(x)[:, None]
    chord = np.diff(p, axis=0) / dx
    inside = run[1:] == run[:-1]  # intervals of a run; the others are gaps
    cubic, short = inside & (length[:-1] >= 4), inside & (length[:-1] < 4)
    t = (slopes[:-1] + slopes[1:] - 2 * chord) / dx
    c = np.zeros((4, len(x) - 1, p.shape[1]))
    c[0][cubic] = (t / dx)[cubic]  # the cubic Hermite form with the spline's knot slopes
    c[1][cubic] = ((chord - slopes[:-1]) / dx - t)[cubic]
    c[2][cubic] = slopes[:-1][cubic]
    c[2][short] = chord[short]
    c[3] = p[:-1]
    return PPoly(c, x, extrapolate=False)


def smoothing_penalty(tracks: Tracks, max_gap: float) -> float:
    """The penalty of camera 2's cubic smoothing spline: on each of SMOOTHING_STRETCHES stretches of
    SMOOTHING_SAMPLES samples, spread over its runs, generalised cross-validation picks one among
    SMOOTHING_PENALTIES; the smallest is kept, so that no part of the motion is smoothed more than
    it bears (a hovering stretch alone would take the largest). 0 when no run is long enough."""
    runs = [run for track in tracks for run in np.split(track, run_starts(track[:, 0], max_gap))
            if len(run) >= MIN_GCV_SAMPLES]
    if not runs:
        return 0.0
    ends = np.cumsum([len(run) for run in runs])
    picks = (np.arange(SMOOTHING_STRETCHES) + 0.5) / SMOOTHING_STRETCHES * ends[-1]
    return min(cross_validated_penalty(stretch(runs[r], int(pick - (ends[r] - len(runs[r])))))
               for pick in picks for r in [int(np.searchsorted(ends, pick, side="right"))])


def stretch(run: np.ndarray, centre: int) -> np.ndarray:
    """Up to SMOOTHING_SAMPLES rows of a run about row centre."""
    start = int(np.clip(centre - SMOOTHING_SAMPLES // 2, 0, max(len(run) - SMOOTHING_SAMPLES, 0)))
    return run[start:start + SMOOTHING_SAMPLES]


def cross_validated_penalty(samples: np.ndarray) -> float:
    """The penalty among SMOOTHING_PENALTIES whose smoothing spline of one run's rows [frame, x, y]
    has the least generalised cross-validation score n RSS / (n - trace of the hat matrix)^2. The
    hat matrix is (I + penalty K)^-1 with K = Q R^-1 Q^T (Reinsch's matrices, as in
    `smoothing_spline_values`): one eigendecomposition of K gives every penalty's score."""
    x, y, n = samples[:, 0], samples[:, 1:3], len(samples)
    h = np.diff(x)
    c = np.arange(n - 2)
    q = np.zeros((n, n - 2))
    q[c, c], q[c + 1, c], q[c + 2, c] = 1.0 / h[:-1], -1.0 / h[:-1] - 1.0 / h[1:], 1.0 / h[1:]
    r = np.diag((h[:-1] + h[1:]) / 3) + np.diag(h[1:-1] / 6, 1) + np.diag(h[1:-1] / 6, -1)
    mu, u = np.linalg.eigh(q @ np.linalg.solve(r, q.T))
    mu = np.clip(mu, 0.0, None)
    power = ((u.T @ y) ** 2).sum(axis=1)  # of the samples along each eigenvector
    kept = 1.0 / (1.0 + SMOOTHING_PENALTIES[:, None] * mu)  # the hat matrix's eigenvalues per penalty
    rss = ((1.0 - kept) ** 2 * power).sum(axis=1)
    score = n * rss / (n - kept.sum(axis=1)) ** 2
    return float(SMOOTHING_PENALTIES[int(np.argmin(score))])


def smoothed(tracks: Tracks, max_gap: float) -> Tracks:
    """The tracks with each run's points replaced by its cubic smoothing spline's values at its
    frames, with the penalty of `smoothing_penalty`. Interpolating noisy samples makes the noise of
    an interpolated point depend on where it falls between samples (least midway), so the cost of a
    refinement ripples with the fractional shift and traps it a frame or two off on slow motion;
    and the interpolant's derivative there is mostly noise, which the covariance takes for
    information."""
    penalty = smoothing_penalty(tracks, max_gap)
    if penalty == 0.0:
        return tracks
    out = []
    for track in tracks:
        values = smoothing_spline_values(track[:, 0], track[:, 1:3], run_index(track[:, 0], max_gap), penalty)
        # frames a hair apart make the system singular: such a track keeps its samples
        out.append(np.column_stack([track[:, 0], values]) if np.isfinite(values).all() else track)
    return Tracks(out, tracks.name, tracks.times, tracks.fps)


def smoothing_spline_values(frames: np.ndarray, points: np.ndarray, run: np.ndarray, penalty: float) -> np.ndarray:
    """The values at its samples of each run's cubic smoothing spline, the curve g minimising
    sum |points - g(frames)|^2 + penalty * integral |g''|^2 (scipy's make_smoothing_spline with
    lam=penalty): Reinsch's algorithm, every run in one banded solve (scipy's builds its system
    sample by sample, ten times slower). points: (n, k) of any k; run: each sample's run."""
    n = len(frames)
    same = run[1:] == run[:-1]
    interior = np.zeros(n, bool)
    interior[1:-1] = same[:-1] & same[1:]  # the knots whose second derivative is free
    k = np.flatnonzero(interior)
    h = np.diff(frames)
    # Q's column k has a, b, c at rows k-1, k, k+1; R is tridiagonal. (R + penalty Q^T Q) gamma = Q^T y.
    a, b, c = np.zeros(n), np.zeros(n), np.zeros(n)
    a[k], c[k] = 1.0 / h[k - 1], 1.0 / h[k]
    b[k] = -a[k] - c[k]
    bands = np.zeros((5, n))
    bands[2] = 1.0  # gamma = 0 at the ends of every run
    bands[2, k] = (h[k - 1] + h[k]) / 3 + penalty * (a[k] ** 2 + b[k] ** 2 + c[k] ** 2)
    k1 = k[interior[k + 1]]
    bands[1, k1 + 1] = bands[3, k1] = h[k1] / 6 + penalty * (b[k1] * a[k1 + 1] + c[k1] * b[k1 + 1])
    k2 = k[k + 2 < n]
    k2 = k2[interior[k2 + 2]]
    bands[0, k2 + 2] = bands[4, k2] = penalty * c[k2] * a[k2 + 2]
    rhs = np.zeros(points.shape)
    rhs[k] = a[k, None] * points[k - 1] + b[k, None] * points[k] + c[k, None] * points[k + 1]
    gamma = solve_banded((2, 2), bands, rhs)
    gamma[~interior] = 0.0
    q_gamma = b[:, None] * gamma
    q_gamma[1:] += c[:-1, None] * gamma[:-1]
    q_gamma[:-1] += a[1:, None] * gamma[1:]
    return points - penalty * q_gamma


def run_starts(frames: np.ndarray, max_gap: float) -> np.ndarray:
    """The rows that start a run, but the first: runs are cut where the frame gap exceeds max_gap."""
    return np.flatnonzero(np.diff(frames) > max_gap) + 1


def run_index(frames: np.ndarray, max_gap: float) -> np.ndarray:
    """Each sample's run."""
    return np.concatenate([[0], np.cumsum(np.diff(frames) > max_gap)]).astype(int)


def _run_slopes(frames: np.ndarray, points: np.ndarray, run: np.ndarray, length: np.ndarray) -> np.ndarray:
    """The knot slopes of the not-a-knot cubic spline through each run of at least 4 samples,
    every run's tridiagonal system in one banded solve: (n, dimensions), 0 outside such runs."""
    n = len(frames)
    bands, rhs = np.zeros((3, n)), np.zeros((n, points.shape[1]))  # rows: above, on and below the diagonal
    bands[1] = 1.0
    if n < 4:
        return rhs
    dx = np.diff(frames)
    chord = np.diff(points, axis=0) / dx[:, None]
    cubic = length >= 4
    start = cubic & np.concatenate([[True], run[1:] != run[:-1]])
    end = cubic & np.concatenate([run[1:] != run[:-1], [True]])
    k = np.flatnonzero(cubic & ~start & ~end)
    bands[1, k], bands[0, k + 1], bands[2, k - 1] = 2 * (dx[k - 1] + dx[k]), dx[k - 1], dx[k]
    rhs[k] = 3 * (dx[k, None] * chord[k - 1] + dx[k - 1, None] * chord[k])
    # Not-a-knot: the third derivative continuous at each run's second and second-last knots.
    a = np.flatnonzero(start)
    first = (frames[a + 2] - frames[a])[:, None]
    bands[1, a], bands[0, a + 1] = dx[a + 1], first[:, 0]
    rhs[a] = ((dx[a, None] + 2 * first) * dx[a + 1, None] * chord[a] + dx[a, None] ** 2 * chord[a + 1]) / first
    e = np.flatnonzero(end)
    last = (frames[e] - frames[e - 2])[:, None]
    bands[1, e], bands[2, e - 1] = dx[e - 2], last[:, 0]
    rhs[e] = (dx[e - 1, None] ** 2 * chord[e - 2] + (2 * last + dx[e - 1, None]) * dx[e - 2, None] * chord[e - 1]) / last
    return solve_banded((1, 1), bands, rhs)
