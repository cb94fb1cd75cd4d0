"""Detections linked across frames into tracks: constant-velocity prediction, gating, optimal
assignment (scipy's linear_sum_assignment), track birth and end, a minimum length. A track that
cannot be continued unambiguously (two detections, or two tracks, about equally close: objects
crossing or merging) ends, so crossing objects never swap tracks silently."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..fields import check_fields, count_of_at_least, option
from ..validate import check_non_negative, check_positive

UNASSIGNED = 1e12  # the assignment's cost outside every gate


def check_at_least_one(value, name: str) -> float:
    value = check_positive(value, name)
    if value < 1:
        raise ValueError(f"{name} must be at least 1, got {value}")
    return value


@dataclass(frozen=True)
class TrackerSettings:
    """The tracker's options (each field: its default, check and doc)."""

    gate: float = option(40.0, "Px between a track's prediction and a detection it may take (twice that for a "
                               "track of one sample, whose velocity is unknown).", check_positive)
    ambiguity: float = option(2.0, "A rival (another detection for the track, or another track for the detection) "
                                   "closer than this many times the chosen distance (plus 1 px) ends the track.",
                              check_at_least_one)
    max_missed: int = option(3, "Frames a track coasts without a detection.", count_of_at_least(0))
    min_length: int = option(10, "Samples of a track that is kept.", count_of_at_least(2))
    min_travel: float = option(10.0, "Px its points must span (the background model's ghosts, where an object stood "
                                     "or passed, stay put).", check_non_negative)

    def __post_init__(self):
        check_fields(self, "tracker.")


@dataclass
class _Track:
    frames: list[int] = field(default_factory=list)
    times: list[float] = field(default_factory=list)
    points: list[np.ndarray] = field(default_factory=list)
    velocity: np.ndarray | None = None  # px per second
    missed: int = 0

    def add(self, frame: int, time: float, point: np.ndarray) -> None:
        if self.points:
            step = (point - self.points[-1]) / (time - self.times[-1])
            self.velocity = step if self.velocity is None else 0.7 * step + 0.3 * self.velocity
        self.frames.append(frame)
        self.times.append(time)
        self.points.append(point)
        self.missed = 0

    def predict(self, time: float) -> np.ndarray:
        if self.velocity is None:
            return self.points[-1]
        return self.points[-1] + self.velocity * (time - self.times[-1])


class Tracker:
    """Feed it each frame's detections in order (update); finish() gives the kept tracks as
    (frames, times, points) triples, in order of their first frame."""

    def __init__(self, settings: TrackerSettings):
        self.settings = settings
        self.active: list[_Track] = []
        self.done: list[_Track] = []

    def update(self, frame: int, time: float, points: np.ndarray) -> None:
        distance = self._distances(time, points)
        taken, continued = set(), set()
        if distance.size:
            rows, cols = linear_sum_assignment(np.where(np.isfinite(distance), distance, UNASSIGNED))
            for k, d in zip(rows, cols):
                if np.isfinite(distance[k, d]) and not self._ambiguous(distance, k, d):
                    self.active[k].add(frame, time, points[d])
                    taken.add(d)
                    continued.add(k)
                elif np.isfinite(distance[k, d]):
                    self._end(k)  # neither detection nor track may claim the other: end it here
        for k, track in enumerate(self.active):
            if k not in continued and track.missed >= 0:
                track.missed += 1
                if track.missed > self.settings.max_missed:
                    self._end(k)
        self.active = [t for t in self.active if t.missed >= 0]
        for d in range(len(points)):
            if d not in taken:
                track = _Track()
                track.add(frame, time, points[d])
                self.active.append(track)

    def _distances(self, time: float, points: np.ndarray) -> np.ndarray:
        """Track x detection distances from the predictions, inf outside the gate."""
        if not self.active or not len(points):
            return np.zeros((len(self.active), len(points)))
        predicted = np.array([t.predict(time) for t in self.active])
        distance = np.linalg.norm(predicted[:, None, :] - points[None, :, :], axis=2)
        gate = np.array([self.settings.gate * (2 if t.velocity is None else 1) for t in self.active])
        distance[distance > gate[:, None]] = np.inf
        return distance

    def _ambiguous(self, distance: np.ndarray, k: int, d: int) -> bool:
        if distance.shape == (1, 1):  # one track, one detection: no rival (the common case, every frame)
            return False
        reach = self.settings.ambiguity * distance[k, d] + 1.0
        rival_detection = np.delete(distance[k], d) < reach
        rival_track = np.delete(distance[:, d], k) < reach
        return bool(rival_detection.any() or rival_track.any())

    def _end(self, k: int) -> None:
        track = self.active[k]
        if len(track.frames) >= self.settings.min_length and self._travel(track) >= self.settings.min_travel:
            self.done.append(track)
        track.missed = -1  # removed from the active list after this update

    @staticmethod
    def _travel(track: _Track) -> float:
        points = np.array(track.points)
        return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))

    def finish(self) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        for k in range(len(self.active)):
            self._end(k)
        self.active = []
        tracks = sorted(self.done, key=lambda t: t.frames[0])
        return [(np.array(t.frames, dtype=float), np.array(t.times), np.array(t.points)) for t in tracks]
