"""A 3D trajectory on its own clock: a flight log, an RTK or GNSS receiver, a motion-capture file.

Samples k are in the log's own time units (sample numbers or seconds, whatever its file holds),
points X in a metric frame. The trajectory is a cubic spline inside runs of samples whose gaps are
at most max_gap, never across a longer gap (docs/CONVENTIONS.md, "Trajectories").
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..tracks.spline import run_starts, runs_spline
from ..validate import text_lines

GAP_STEPS = 3.0  # default max_gap: this many median sample steps


class Trajectory3D:
    """samples (m,), strictly increasing; points (m, 3); max_gap in the samples' units (default
    GAP_STEPS median steps)."""

    def __init__(self, samples, points, name: str = "trajectory", max_gap: float | None = None):
        self.name = name
        samples, points = np.asarray(samples, dtype=np.float64).ravel(), np.asarray(points, dtype=np.float64)
        if points.ndim != 2 or points.shape[1] != 3 or len(points) != len(samples):
            raise ValueError(f"{name}: points must have shape (m, 3) beside m samples, got {points.shape} "
                             f"and {samples.shape}")
        if len(samples) < 4:
            raise ValueError(f"{name}: a trajectory needs at least 4 samples, got {len(samples)}")
        bad = np.flatnonzero(~(np.isfinite(samples) & np.isfinite(points).all(axis=1)))
        if len(bad):
            raise ValueError(f"{name}: row {bad[0]} has a non-finite value")
        steps = np.diff(samples)
        if (steps <= 0).any():
            row = int(np.flatnonzero(steps <= 0)[0]) + 1
            raise ValueError(f"{name}: samples must increase, row {row} has sample {samples[row]:g} after "
                             f"{samples[row - 1]:g}")
        self.samples, self.points = samples, points
        self.step = float(np.median(steps))
        self.max_gap = GAP_STEPS * self.step if max_gap is None else float(max_gap)
        if not self.max_gap > 0:
            raise ValueError(f"{name}: max_gap must be positive, got {max_gap}")
        self._spline = runs_spline(samples, points, self.max_gap)
        if self._spline is None:
            raise ValueError(f"{name}: no two samples are within max_gap = {self.max_gap:g} of each other")
        self._derivative = self._spline.derivative()

    @classmethod
    def coerce(cls, data, name: str = "trajectory") -> "Trajectory3D":
        """A Trajectory3D, a file's path, or an (m, 4) array of rows [sample, x, y, z] ((m, 3): rows
        [x, y, z] at samples 0, 1, 2, ...)."""
        if isinstance(data, Trajectory3D):
            return data
        if isinstance(data, (str, Path)):
            return read_trajectory(data)
        rows = np.asarray(data, dtype=np.float64)
        if rows.ndim != 2 or rows.shape[1] not in (3, 4):
            raise ValueError(f"{name}: expected rows [sample, x, y, z] or [x, y, z], got shape {rows.shape}")
        if rows.shape[1] == 3:
            return cls(np.arange(len(rows), dtype=np.float64), rows, name)
        return cls(rows[:, 0], rows[:, 1:4], name)

    @property
    def span(self) -> tuple[float, float]:
        return float(self.samples[0]), float(self.samples[-1])

    def runs(self, min_samples: int = 2) -> list[tuple[float, float]]:
        """(first, last) sample of each run of at least min_samples samples."""
        pieces = np.split(self.samples, run_starts(self.samples, self.max_gap))
        return [(float(p[0]), float(p[-1])) for p in pieces if len(p) >= min_samples]

    def valid(self, k) -> np.ndarray:
        """Which times k lie inside a run."""
        k = np.asarray(k, dtype=np.float64)
        index = np.searchsorted(self.samples, k, side="right") - 1
        inside = (index >= 0) & (index < len(self.samples) - 1)
        gap = np.diff(self.samples)[np.clip(index, 0, len(self.samples) - 2)]
        return (inside & (gap <= self.max_gap)) | (k == self.samples[-1])

    def position(self, k) -> tuple[np.ndarray, np.ndarray]:
        """Points at times k, (m, 3) (0 outside runs), and the mask of the times inside a run."""
        k = np.asarray(k, dtype=np.float64).ravel()
        ok = self.valid(k)
        out = np.zeros((len(k), 3))
        out[ok] = self._spline(k[ok])
        return out, ok

    def velocity(self, k) -> np.ndarray:
        """dX/dk at times k inside runs, (m, 3), per unit of the log's time (0 outside runs)."""
        k = np.asarray(k, dtype=np.float64).ravel()
        ok = self.valid(k)
        out = np.zeros((len(k), 3))
        out[ok] = self._derivative(k[ok])
        return out

    def __repr__(self) -> str:
        return f"Trajectory3D({self.name!r}, {len(self.samples)} samples over {self.span[0]:g}..{self.span[1]:g})"


def read_trajectory(path, max_gap: float | None = None) -> Trajectory3D:
    """A trajectory file.

    Parameters
    ----------
    path : str or Path
        Rows 'sample x y z' (or 'x y z': samples 0, 1, 2, ...), separated by spaces, tabs or
        commas; '#' starts a comment; a first line of column names is skipped.
    max_gap : float, optional
        The longest gap of samples interpolated across (default: 3 median steps).

    Returns
    -------
    Trajectory3D

    Raises
    ------
    ValueError
        Naming the file and line: no such file, not text, a non-number, a wrong column count, a
        non-finite value, samples that do not increase.
    """
    path = Path(path)
    lines = text_lines(path, "trajectory file")
    rows, numbers, columns = [], [], None
    for number, line in enumerate(lines, start=1):
        tokens = [t for t in re.split(r"[\s,;]+", line.split("#", 1)[0].strip()) if t]
        if not tokens:
            continue
        try:
            values = [float(t) for t in tokens]
        except ValueError:
            if not rows and columns is None:  # a header line of column names
                columns = len(tokens)
                continue
            raise ValueError(f"{path}:{number}: expected numbers 'sample x y z', got {line.strip()!r}") from None
        if len(values) not in (3, 4) or (rows and len(values) != len(rows[0])):
            raise ValueError(f"{path}:{number}: expected {len(rows[0]) if rows else '3 or 4'} numbers "
                             f"('sample x y z' or 'x y z'), got {len(values)}")
        if not np.isfinite(values).all():
            raise ValueError(f"{path}:{number}: a value is not finite")
        rows.append(values)
        numbers.append(number)
    if not rows:
        raise ValueError(f"{path}: no trajectory rows")
    data = np.array(rows)
    samples = data[:, 0] if data.shape[1] == 4 else np.arange(len(data), dtype=np.float64)
    order = np.diff(samples)
    if (order <= 0).any():
        row = int(np.flatnonzero(order <= 0)[0]) + 1
        raise ValueError(f"{path}:{numbers[row]}: sample {samples[row]:g} does not follow "
                         f"{samples[row - 1]:g}: samples must increase")
    return Trajectory3D(samples, data[:, -3:], str(path), max_gap)

