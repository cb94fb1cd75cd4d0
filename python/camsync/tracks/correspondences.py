"""Correspondences for one linearisation: camera-1 samples against camera 2's points and
velocities at the mapped frames."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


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
        pick = row_picker(rows)
        return Correspondences(np.ascontiguousarray(pick(self.x1)), np.ascontiguousarray(pick(self.u)),
                               np.ascontiguousarray(pick(self.v)), pick(self.frames), pick(self.track))

    def subset(self, max_rows: int) -> "Correspondences":
        """At most max_rows rows, evenly spaced."""
        return self if len(self) <= max_rows else self.rows(np.linspace(0, len(self) - 1, max_rows).astype(int))

    def every(self, stride: int) -> "Correspondences":
        """Every stride-th row."""
        return self if stride <= 1 else self.rows(slice(None, None, stride))


def row_picker(rows):
    """a -> a[rows]; for a boolean mask by np.compress, several times faster than a[mask] on (n, 2)
    arrays (correspondences are built and filtered thousands of times per search)."""
    if isinstance(rows, np.ndarray) and rows.dtype == bool:
        return lambda a: np.compress(rows, a, axis=0)
    return lambda a: a[rows]
