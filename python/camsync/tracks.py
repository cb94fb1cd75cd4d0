"""Tracks of moving points, interpolation of camera 2's trajectory, and correspondences.

A camera's data is one or more tracks; a track is an array of rows ``[frame, x, y]`` with frames
strictly increasing (gaps allowed), and optionally each sample's time in seconds on the camera's
own clock (a video's presentation timestamps). Track k of camera 1 and track k of camera 2 see the
same moving point. Frames are the ones of the input files (docs/CONVENTIONS.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PPoly
from scipy.linalg import solve_banded
from scipy.ndimage import median_filter

from . import _core
from .validate import check_positive

INTERPOLATIONS = ("linear", "cubic")
VELOCITY_STEP = 1e-3  # frames: the slope of a linear trajectory from points this far on either side
# The smoothing of camera 2's samples (`smoothed`): the penalties tried, a log grid (units of
# frames^3), and the stretches of samples on which generalised cross-validation picks one.
SMOOTHING_PENALTIES = np.logspace(-3, 5, 9)
SMOOTHING_STRETCHES = 4
SMOOTHING_SAMPLES = 120
MIN_GCV_SAMPLES = 10


class Tracks:
    """One camera's observations.

    Parameters
    ----------
    tracks : (n, 3) array, or a list of (n_k, 3) arrays
        Rows [frame, x, y] per track, frames increasing, every value finite.
    name : str
        Named in error messages (a file's path, a camera's name).
    times : list of (n_k,) arrays, optional
        Each sample's time in seconds on the camera's clock, increasing with the frames.
    fps : float, optional
        The camera's nominal frame rate, when known.

    Raises
    ------
    ValueError
        Naming the track and row: wrong shapes, empty tracks, non-finite values, frames or times
        that do not increase, a bad fps.
    """

    def __init__(self, tracks, name: str = "tracks", times=None, fps: float | None = None):
        if isinstance(tracks, np.ndarray) and tracks.ndim == 2:
            tracks = [tracks]
        if isinstance(tracks, np.ndarray) and tracks.ndim != 3:
            raise ValueError(f"{name}: expected an array of shape (n, 3) or a list of them, got shape {tracks.shape}")
        try:
            arrays = [np.array(t, dtype=np.float64) for t in tracks]
        except (TypeError, ValueError) as error:
            raise ValueError(f"{name}: tracks must be numeric arrays of rows [frame, x, y]: {error}") from None
        if not arrays:
            raise ValueError(f"{name}: no tracks")
        for k, track in enumerate(arrays):
            where = f"{name} track {k}"
            if track.ndim != 2 or track.shape[1] != 3:
                raise ValueError(f"{where}: expected shape (n, 3) of rows [frame, x, y], got {track.shape}")
            if len(track) == 0:
                raise ValueError(f"{where}: empty")
            bad = ~np.isfinite(track).all(axis=1)
            if bad.any():
                raise ValueError(f"{where}: non-finite value in row {int(np.argmax(bad))}")
            steps = np.diff(track[:, 0])
            if (steps <= 0).any():
                row = int(np.argmax(steps <= 0)) + 1
                raise ValueError(f"{where}: frames must increase, row {row} has frame {track[row, 0]:g} "
                                 f"after {track[row - 1, 0]:g}")
        self.tracks: list[np.ndarray] = arrays
        self.name = name
        self.times: list[np.ndarray] | None = None if times is None else _checked_times(times, arrays, name)
        self.fps = fps if fps is None else check_positive(fps, f"{name} fps")

    @classmethod
    def coerce(cls, data, name: str) -> "Tracks":
        """Tracks as given, or built from an (n, 3) array or a list of them."""
        return data if isinstance(data, Tracks) else cls(data, name)

    @classmethod
    def coerce_pair(cls, cam1, cam2) -> tuple["Tracks", "Tracks"]:
        """Both cameras' tracks, matched by index: track k of both sees the same point."""
        cam1, cam2 = cls.coerce(cam1, "cam1"), cls.coerce(cam2, "cam2")
        if len(cam1) != len(cam2):
            raise ValueError(f"cam1 has {len(cam1)} track(s) but cam2 has {len(cam2)}: track k must see the same point")
        return cam1, cam2

    def __len__(self) -> int:
        return len(self.tracks)

    def __iter__(self):
        return iter(self.tracks)

    @property
    def n_samples(self) -> int:
        return sum(len(t) for t in self.tracks)

    @property
    def frame_range(self) -> tuple[float, float]:
        return min(t[0, 0] for t in self.tracks), max(t[-1, 0] for t in self.tracks)

    @property
    def frames(self) -> np.ndarray:
        """Every sample's frame, tracks concatenated."""
        return np.concatenate([t[:, 0] for t in self.tracks])

    @property
    def points(self) -> np.ndarray:
        """Every sample's (x, y), tracks concatenated."""
        return np.concatenate([t[:, 1:3] for t in self.tracks])

    @property
    def track_ids(self) -> np.ndarray:
        """Every sample's track index, tracks concatenated."""
        return np.concatenate([np.full(len(t), k) for k, t in enumerate(self.tracks)])

    @property
    def timed(self) -> bool:
        """Whether every sample carries its time in seconds."""
        return self.times is not None

    @property
    def sample_times(self) -> np.ndarray:
        """Every sample's time in seconds, tracks concatenated (timed tracks only)."""
        if self.times is None:
            raise ValueError(f"{self.name}: the tracks carry no times")
        return np.concatenate(self.times)

    def every(self, stride: int) -> "Tracks":
        """Every stride-th sample of each track."""
        if stride <= 1:
            return self
        times = None if self.times is None else [t[::stride] for t in self.times]
        return Tracks([t[::stride] for t in self.tracks], self.name, times, self.fps)

    def __repr__(self) -> str:
        first, last = self.frame_range
        return f"Tracks({self.name!r}, {len(self)} track(s), {self.n_samples} samples, frames {first:g}..{last:g})"


def _checked_times(times, tracks: list[np.ndarray], name: str) -> list[np.ndarray]:
    """One increasing, finite (n_k,) array of seconds per track, or ValueError naming the row."""
    times = [np.asarray(t, dtype=np.float64).reshape(-1) for t in times]
    if len(times) != len(tracks):
        raise ValueError(f"{name}: {len(times)} arrays of times for {len(tracks)} tracks")
    for k, (t, track) in enumerate(zip(times, tracks)):
        where = f"{name} track {k}"
        if len(t) != len(track):
            raise ValueError(f"{where}: {len(t)} times for {len(track)} samples")
        if not np.isfinite(t).all():
            raise ValueError(f"{where}: non-finite time in row {int(np.argmax(~np.isfinite(t)))}")
        if (np.diff(t) <= 0).any():
            row = int(np.argmax(np.diff(t) <= 0)) + 1
            raise ValueError(f"{where}: times must increase with the frames, row {row} has time {t[row]:g} s "
                             f"after {t[row - 1]:g} s")
    return times


class Trajectory:
    """Camera 2's image trajectory s'(j) of one track, interpolated inside runs of samples whose
    frame gaps are at most `max_gap`, never across a longer gap."""

    def __init__(self, track: np.ndarray, interpolation: str = "linear", max_gap: float = 2.0):
        if interpolation not in INTERPOLATIONS:
            raise ValueError(f"interpolation must be one of {INTERPOLATIONS}, got {interpolation!r}")
        self.frames = np.ascontiguousarray(track[:, 0], dtype=np.float64)
        self.points = np.ascontiguousarray(track[:, 1:3], dtype=np.float64)
        self.max_gap = max_gap
        self.interpolation = interpolation
        self.spline = runs_spline(self.frames, self.points, max_gap) if interpolation == "cubic" else None
        self._spline_derivative = None

    def __call__(self, j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Points at real frames j, shape (m, 2), and a mask of the frames inside a run."""
        j = np.ascontiguousarray(j, dtype=np.float64).reshape(-1)
        # The runs (and the linear interpolation, the hot path) in the C++ core.
        points, valid = _core.interpolate_linear(self.frames, self.points, j, self.max_gap)
        if self.spline is not None and valid.any():
            points[valid] = self.spline(j[valid])
        return points, valid

    def velocity(self, j: np.ndarray) -> np.ndarray:
        """ds'/dj at real frames j, px per frame, shape (m, 2) (where __call__ says valid): the
        spline's derivative, or for linear interpolation the slope of the segment."""
        j = np.ascontiguousarray(j, dtype=np.float64).reshape(-1)
        if self.spline is not None:
            if self._spline_derivative is None:
                self._spline_derivative = self.spline.derivative()
            out = self._spline_derivative(j)
            return np.nan_to_num(out, nan=0.0)
        step = VELOCITY_STEP
        ahead, ok_ahead = self(j + step)
        back, ok_back = self(j - step)
        # At a run's ends one side is missing: the one-sided slope.
        here, _ = self(j)
        ahead = np.where(ok_ahead[:, None], ahead, here)
        back = np.where(ok_back[:, None], back, here)
        span = step * (ok_ahead.astype(float) + ok_back.astype(float))
        return (ahead - back) / np.where(span > 0, span, 1.0)[:, None]

    def correspondences(self, track: np.ndarray, beta0: float, rho: float, d: float, central: bool):
        """(x1, u, v, frames) of camera 1's track against this trajectory: see `correspondences`."""
        if self.spline is None:  # linear: one pass in the C++ core
            return _core.linear_correspondences(self.frames, self.points, self.max_gap, track, beta0, rho, d, central)
        return sampled_correspondences(self, track, beta0, rho, d, central)


def sampled_correspondences(trajectory: Trajectory, track: np.ndarray, beta0: float, rho: float, d: float,
                            central: bool):
    """Trajectory.correspondences from the trajectory's points at the frames it needs, for any
    interpolation."""
    j0 = rho * track[:, 0] + beta0
    u, ok = trajectory(j0)
    back, ahead = (-d / 2, d / 2) if central else (0.0, d)
    ub, ok_back = trajectory(j0 + back) if central else (u, ok)
    ua, ok_ahead = trajectory(j0 + ahead)
    pick = _row_picker(ok & ok_back & ok_ahead)
    return np.ascontiguousarray(pick(track[:, 1:3])), pick(u), (pick(ua) - pick(ub)) / d, pick(track[:, 0])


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


@dataclass
class Correspondences:
    """Correspondences for one linearisation (beta0, rho, d): camera-1 samples x1 at frames i,
    camera-2 points u = s'(j0) at j0 = rho * i + beta0, velocities v = (s'(j0 + d) - s'(j0)) / d."""

    x1: np.ndarray
    u: np.ndarray
    v: np.ndarray
    frames: np.ndarray  # camera-1 frames i
    track: np.ndarray  # track index of every row

    def __len__(self) -> int:
        return len(self.x1)

    def rows(self, rows) -> "Correspondences":
        """The rows selected by a boolean mask, an index array or a slice."""
        pick = _row_picker(rows)
        return Correspondences(np.ascontiguousarray(pick(self.x1)), np.ascontiguousarray(pick(self.u)),
                               np.ascontiguousarray(pick(self.v)), pick(self.frames), pick(self.track))

    def subset(self, max_rows: int) -> "Correspondences":
        """At most max_rows rows, evenly spaced."""
        return self if len(self) <= max_rows else self.rows(np.linspace(0, len(self) - 1, max_rows).astype(int))

    def every(self, stride: int) -> "Correspondences":
        """Every stride-th row."""
        return self if stride <= 1 else self.rows(slice(None, None, stride))


def _row_picker(rows):
    """a -> a[rows]; for a boolean mask by np.compress, several times faster than a[mask] on (n, 2)
    arrays (correspondences are built and filtered thousands of times per search)."""
    if isinstance(rows, np.ndarray) and rows.dtype == bool:
        return lambda a: np.compress(rows, a, axis=0)
    return lambda a: a[rows]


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


def trajectory_points(trajectory: list[Trajectory], track_ids: np.ndarray, j: np.ndarray):
    """Camera 2's points at frames j, one per sample of track track_ids[k]: ((m, 2) points, valid mask)."""
    if len(trajectory) == 1:  # the common case, without selecting rows
        return trajectory[0](j)
    points, valid = np.zeros((len(j), 2)), np.zeros(len(j), bool)
    for k, t in enumerate(trajectory):
        rows = track_ids == k
        points[rows], valid[rows] = t(j[rows])
    return points, valid


def measured_points(cam2: Tracks, trajectory: list[Trajectory], track_ids: np.ndarray, j: np.ndarray):
    """Camera 2's sample nearest to each frame j of track track_ids[k], moved to j along the
    trajectory's velocity: the point at j with all the noise of one measurement (a smoothing
    trajectory keeps only part of it). ((m, 2) points, valid: a sample within a frame of j and j
    on the trajectory)."""
    points, valid = trajectory_points(trajectory, track_ids, j)
    velocity = trajectory_velocities(trajectory, track_ids, j)
    for k, track in enumerate(cam2):
        rows = np.flatnonzero((track_ids == k) & valid)
        if len(track) < 2 or not len(rows):
            valid[track_ids == k] = False
            continue
        frames = track[:, 0]
        after = np.clip(np.searchsorted(frames, j[rows]), 1, len(frames) - 1)
        near = np.where(j[rows] - frames[after - 1] < frames[after] - j[rows], after - 1, after)
        offset = j[rows] - frames[near]
        points[rows] = track[near, 1:3] + velocity[rows] * offset[:, None]
        valid[rows] = np.abs(offset) <= 1.0
    return points, valid


def trajectory_velocities(trajectory: list[Trajectory], track_ids: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Camera 2's velocities ds'/dj at frames j, one per sample of track track_ids[k]: (m, 2)."""
    if len(trajectory) == 1:
        return trajectory[0].velocity(j)
    out = np.zeros((len(j), 2))
    for k, t in enumerate(trajectory):
        rows = track_ids == k
        out[rows] = t.velocity(j[rows])
    return out


def trajectories(cam2: Tracks, interpolation: str = "linear", max_gap: float = 2.0) -> list[Trajectory]:
    return [Trajectory(t, interpolation, max_gap) for t in cam2]


def correspondences(cam1: Tracks, trajectory: list[Trajectory], beta0: float, rho: float, d: float,
                    central: bool = False) -> Correspondences:
    """Every camera-1 sample whose j0 and j0 + d fall inside a run of camera 2's trajectory.

    central=True takes the velocity from j0 - d/2 to j0 + d/2 instead: a tangent that reaches
    shifts of either sign equally far (the global search uses it)."""
    if d == 0:
        raise ValueError("interpolation distance d must be non-zero")
    parts = [t.correspondences(track, beta0, rho, d, central) for track, t in zip(cam1, trajectory)]
    if len(parts) == 1:  # the common case, without copies
        x1, u, v, frames = parts[0]
        return Correspondences(x1, u, v, frames, np.zeros(len(frames), int))
    x1, u, v, frames = (np.concatenate([p[m] for p in parts]) if parts else np.zeros((0, 2)) for m in range(4))
    track = np.concatenate([np.full(len(p[3]), k) for k, p in enumerate(parts)]) if parts else np.zeros(0)
    return Correspondences(x1.reshape(-1, 2), u.reshape(-1, 2), v.reshape(-1, 2), frames.reshape(-1),
                           track.astype(int))


def one_object(tracks: Tracks) -> Tracks:
    """The tracks of a camera that sees one moving object, joined into one track: the longest
    tracks first, each kept where it overlaps none kept before (a track that overlaps in time is
    another object, or clutter)."""
    kept = []
    for k in sorted(range(len(tracks)), key=lambda k: -len(tracks.tracks[k])):
        first, last = tracks.tracks[k][0, 0], tracks.tracks[k][-1, 0]
        if all(last < tracks.tracks[j][0, 0] or first > tracks.tracks[j][-1, 0] for j in kept):
            kept.append(k)
    kept.sort(key=lambda k: tracks.tracks[k][0, 0])
    rows = np.concatenate([tracks.tracks[k] for k in kept])
    times = None if tracks.times is None else [np.concatenate([tracks.times[k] for k in kept])]
    return Tracks([rows], tracks.name, times, tracks.fps)
