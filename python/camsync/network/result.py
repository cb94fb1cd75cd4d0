"""A network's result: every camera's clock mapping to the reference camera, the links it rests
on, and its JSON."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.sparse import csr_array

from ..pair.result import JSON_SCHEMA_VERSION, finite_or_none
from ..tracks.clock import Clock
from .timeline import Link


@dataclass
class NetworkResult:
    """Camera k's frame = rho[k] * t + beta[k], t in frames of the reference camera; the nodes
    from n_cameras on are trajectories (their time = rho[k] * t + beta[k])."""

    rho: np.ndarray  # NaN for a camera the timeline does not place (see unplaced_reason)
    beta: np.ndarray
    reliable: np.ndarray  # per camera: placed, connected to the reference through reliable, consistent pairs
    reference: int
    pairs: list[Link]
    cycle_errors: list[tuple[tuple[int, int, int], float]] = field(default_factory=list)
    names: list[str] = field(default_factory=list)
    selection: str = "all"  # which pairs were synchronized: "all", "spanning" or "given"
    evidence: csr_array | None = None  # the spanning selection's co-visibility evidence: (n, n), the pairs compared
    n_cameras: int | None = None  # None: every node is a camera
    clocks: list[Clock | None] = field(default_factory=list)  # per node: frames = clock frames (None: no rate)
    reference_frame: float = 0.0  # the reference camera's median sample frame: where clocks are quoted

    def clock_mapping(self, k: int) -> tuple[float, float] | None:
        """(rate, offset_seconds) of camera k's clock against the reference camera's:
        t_k = rate * t_ref + offset_seconds, in seconds on each clock (None when unplaced or
        without both frame rates)."""
        reference = self.clocks[self.reference] if self.reference < len(self.clocks) else None
        clock = self.clocks[k] if k < len(self.clocks) else None
        if reference is None or clock is None or not self.reliable[k]:
            return None
        rate = self.rho[k] * reference.fps / clock.fps
        offset = (self.rho[k] * reference.origin + self.beta[k] - clock.origin) / clock.fps
        return float(rate), float(offset)

    @property
    def reference_time(self) -> float | None:
        """The reference camera's clock at the reference instant (its median sample frame), seconds."""
        clock = self.clocks[self.reference] if self.reference < len(self.clocks) else None
        return None if clock is None else float(clock.seconds(self.reference_frame))

    def offset_at_reference(self, k: int) -> tuple[float, float] | None:
        """(t_ref, t_k - t_ref) in seconds at the reference instant: the reference camera's clock
        there and camera k's offset from it, None when unplaced or without both frame rates
        (docs/CONVENTIONS.md)."""
        clock, t_ref = self.clock_mapping(k), self.reference_time
        if clock is None or t_ref is None:
            return None
        return t_ref, clock[0] * t_ref + clock[1] - t_ref

    def _clock_fields(self, k: int) -> dict:
        """Camera k's clock against the reference camera's at the reference instant, seconds:
        t_k = t_ref + offset_seconds there, and dt_k / dt_ref."""
        clock, at = self.clock_mapping(k), self.offset_at_reference(k)
        return {"offset_seconds": None if at is None else at[1], "rate": None if clock is None else clock[0]}

    def to_dict(self) -> dict:
        """The documented JSON object (docs/JSON.md, "network")."""
        return {
            "schema_version": JSON_SCHEMA_VERSION,
            "kind": "network",
            "reference": self.reference,
            "reference_instant": {"frame": self.reference_frame, "time": self.reference_time},
            "time_model": "camera k frame (a trajectory's time) = rho * t + beta, t in frames of the reference camera",
            "cameras": [{"name": self.name(k), "rho": finite_or_none(self.rho[k]), "beta": finite_or_none(self.beta[k]),
                         "reliable": bool(self.reliable[k]), "unplaced": self.unplaced_reason(k),
                         "trajectory": self.is_trajectory(k), **self._clock_fields(k)}
                        for k in range(len(self.rho))],
            "pairs": [dict(p.result.to_dict(), a=p.a, b=p.b, used=p.used, residual=finite_or_none(p.residual),
                           seconds=finite_or_none(p.seconds))
                      for p in self.pairs],
            "cycle_errors": [{"cameras": list(c), "frames": e} for c, e in self.cycle_errors],
            "selection": self.selection,
        }

    def is_trajectory(self, k: int) -> bool:
        return self.n_cameras is not None and k >= self.n_cameras

    def mapping(self, a: int, b: int) -> tuple[float, float]:
        """(rho, beta) with camera-a frame i <-> camera-b frame rho * i + beta."""
        rho = self.rho[b] / self.rho[a]
        return float(rho), float(self.beta[b] - rho * self.beta[a])

    def pair(self, a: int, b: int) -> Link | None:
        return next((p for p in self.pairs if (p.a, p.b) == (a, b)), None)

    def name(self, k: int) -> str:
        return self.names[k] if k < len(self.names) else f"cam{k}"

    def unplaced_reason(self, k: int) -> str | None:
        """Why camera k has no place on the timeline (None: it has one)."""
        if self.reliable[k]:
            return None
        pairs = [p for p in self.pairs if k in (p.a, p.b)]
        if not any(p.result.reliable for p in pairs):
            return f"none of its {len(pairs)} pairs is reliable"
        return ("its reliable pairs do not reach the reference camera's group, disagree with the timeline, or join "
                "it by one pair that no other path checks")

    def summary(self) -> str:
        lines = [f"reference camera {self.reference}; camera k frame = rho_k * t + beta_k"]
        for k in range(len(self.rho)):
            if self.reliable[k]:
                clock, at = self.clock_mapping(k), self.offset_at_reference(k)
                seconds = "" if clock is None else f"  offset {at[1]:+10.4f} s  rate {clock[0]:.6f}"
                lines.append(f"  {k} {self.name(k):<24} rho {self.rho[k]:.6f}  beta {self.beta[k]:+10.2f}{seconds}  reliable")
            else:
                lines.append(f"  {k} {self.name(k):<24} unplaced: {self.unplaced_reason(k)}")
        used, n = sum(p.used for p in self.pairs), len(self.rho)
        lines.append(f"pairs: {used} used of {len(self.pairs)} synchronized "
                     f"({sum(p.result.reliable for p in self.pairs)} reliable; {self.selection} of {n * (n - 1) // 2})")
        if self.cycle_errors:
            worst = max(e for _, e in self.cycle_errors)
            lines.append(f"cycle errors: {len(self.cycle_errors)} triangles, worst {worst:.2f} frames")
        return "\n".join(lines)
