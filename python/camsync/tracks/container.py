"""One camera's tracks of moving points: the container and its checks.

A camera's data is one or more tracks; a track is an array of rows ``[frame, x, y]`` with frames
strictly increasing (gaps allowed), and optionally each sample's time in seconds on the camera's
own clock (a video's presentation timestamps). Track k of camera 1 and track k of camera 2 see the
same moving point. Frames are the ones of the input files (docs/CONVENTIONS.md).
"""

from __future__ import annotations

import numpy as np

from ..validate import check_positive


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
    caveats : sequence of str, optional
        Why the positions may not hold (a moving camera's tracking that lost the camera's motion,
        or saw it translate): every result synchronized from these tracks says so, unreliable.

    Raises
    ------
    ValueError
        Naming the track and row: wrong shapes, empty tracks, non-finite values, frames or times
        that do not increase, a bad fps.
    """

    def __init__(self, tracks, name: str = "tracks", times=None, fps: float | None = None, caveats=()):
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
        self.caveats = tuple(str(c) for c in caveats)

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
        return Tracks([t[::stride] for t in self.tracks], self.name, times, self.fps, self.caveats)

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
    return Tracks([rows], tracks.name, times, tracks.fps, tracks.caveats)
