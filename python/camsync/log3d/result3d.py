"""Sync3DResult: what camsync.synchronize_3d returns."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..pair.result import JSON_SCHEMA_VERSION, finite_or_none
from ..tracks.clock import Clock, ClockErrors, unknown_clock_cov
from .pose import CameraPose

NAN = float("nan")


@dataclass
class Candidate3D:
    """One shift the prior proposed, after its RANSAC: rho, the corrected beta, its inliers
    (support) among the samples meeting the trajectory (n_overlap), and the camera (None: none
    found)."""

    rho: float
    beta: float
    support: int
    n_overlap: int
    pose: CameraPose | None


@dataclass(repr=False)
class Sync3DResult(ClockErrors):
    """Camera frame i is the trajectory's time k = rho * i + beta (the log's own units; for timed
    tracks, i is the camera's clock frame, camsync.tracks.clock). The pose: x ~ K (R X + t), X in the
    trajectory's frame, on undistorted pixels when a calibration was given. Standard errors are
    NaN where not determined; reliable is False when the evidence is too weak, and reasons says
    why."""

    rho: float
    beta: float
    pose: CameraPose | None
    inliers: np.ndarray  # over the camera's samples, sorted by frame
    rmse: float
    reasons: list[str]
    candidates: list[Candidate3D]
    options: dict
    fps: float | None = None
    clock: Clock | None = None
    clock_cov: np.ndarray = field(default_factory=unknown_clock_cov)  # of (rho, k(reference_frame))
    reference_frame: float = 0.0  # the camera's median sample frame, where the mapping is quoted
    focal_std: float = NAN
    n_samples: int = 0
    n_overlap: int = 0
    version: str = ""
    rows: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))

    @classmethod
    def of(cls, prepared, fit, candidates, options, reasons) -> "Sync3DResult":
        from .. import __version__

        k = fit.rho * prepared.rows[:, 0] + fit.beta
        return cls(rho=fit.rho, beta=fit.beta, pose=fit.pose, inliers=fit.inliers, rmse=fit.rmse, reasons=reasons,
                   candidates=candidates, options=options, fps=prepared.fps, clock=prepared.clock,
                   clock_cov=fit.clock_cov, reference_frame=fit.reference_frame, focal_std=fit.focal_std,
                   n_samples=len(prepared.rows), n_overlap=int(prepared.trajectory.valid(k).sum()),
                   version=__version__, rows=prepared.rows)

    @classmethod
    def failed(cls, prepared, candidates, options, reason: str) -> "Sync3DResult":
        from .. import __version__

        return cls(rho=NAN, beta=NAN, pose=None, inliers=np.zeros(len(prepared.rows), bool), rmse=NAN,
                   reasons=[reason], candidates=candidates, options=options, fps=prepared.fps,
                   clock=prepared.clock, n_samples=len(prepared.rows), version=__version__, rows=prepared.rows)

    @property
    def reliable(self) -> bool:
        return not self.reasons

    @property
    def n_inliers(self) -> int:
        return int(self.inliers.sum())

    @property
    def log_rate(self) -> float | None:
        """The log's time units per second of the camera (rho * fps), None without fps."""
        return None if self.fps is None else self.rho * self.fps

    @property
    def focal(self) -> float | None:
        return None if self.pose is None else float(self.pose.K[0, 0])

    def mapping(self, i):
        """The trajectory's time at camera frame(s) i."""
        return self.rho * np.asarray(i, dtype=float) + self.beta

    def frames(self, k):
        """The camera frame(s) at the trajectory's time(s) k."""
        return (np.asarray(k, dtype=float) - self.beta) / self.rho

    @property
    def reference(self) -> dict:
        """The instant where the mapping is quoted: the camera's frame (its median sample), the log's
        time k there and its standard error (None without a fit)."""
        if self.pose is None:
            return {"frame": None, "k": None, "k_std": None}
        return {"frame": float(self.reference_frame), "k": float(self.mapping(self.reference_frame)),
                "k_std": finite_or_none(self.reference_std)}

    def time_mapping(self, seconds):
        """For timed tracks: the trajectory's time at the camera's time(s) in seconds."""
        if self.clock is None:
            raise ValueError("the tracks had no times: use mapping(frame)")
        return self.mapping(self.clock.frames(seconds))

    def to_dict(self) -> dict:
        pose = self.pose
        return {
            "schema_version": JSON_SCHEMA_VERSION,
            "kind": "camera_trajectory",
            "rho": finite_or_none(self.rho), "rho_std": finite_or_none(self.rho_std),
            "beta": finite_or_none(self.beta), "beta_std": finite_or_none(self.beta_std),
            "reference": self.reference,
            "log_rate": finite_or_none(self.log_rate), "fps": finite_or_none(self.fps),
            "clock": None if self.clock is None else {"fps": self.clock.fps, "origin": self.clock.origin},
            "K": None if pose is None else pose.K.tolist(),
            "R": None if pose is None else pose.R.tolist(),
            "t": None if pose is None else pose.t.tolist(),
            "centre": None if pose is None else pose.centre.tolist(),
            "focal_std": finite_or_none(self.focal_std),
            "rmse": finite_or_none(self.rmse),
            "n_samples": self.n_samples, "n_overlap": self.n_overlap, "n_inliers": self.n_inliers,
            "reliable": self.reliable, "reasons": list(self.reasons),
            "candidates": [{"rho": c.rho, "beta": c.beta, "support": c.support, "n_overlap": c.n_overlap}
                           for c in self.candidates],
            "options": {k: v for k, v in self.options.items()},
            "version": self.version,
        }

    def summary(self) -> str:
        if self.pose is None:
            return f"no camera found against the trajectory: {'; '.join(self.reasons)}"
        per_second = f", {self.log_rate:.6g} log units per second" if self.log_rate is not None else ""
        sign = "-" if self.beta < 0 else "+"
        ref = self.reference
        lines = [f"at camera frame {ref['frame']:.2f} the trajectory's time is {ref['k']:.4f} (std {self.reference_std:.3g})",
                 f"trajectory time k = {self.rho:.8g} * frame {sign} {abs(self.beta):.4f}  (beta std {self.beta_std:.3g}, "
                 f"rho std {self.rho_std:.2g}{per_second})",
                 f"camera at {np.array2string(self.pose.centre, precision=2)}, focal {self.focal:.1f} px; "
                 f"{self.n_inliers} of {self.n_overlap} samples within {self.options['threshold']:g} px "
                 f"(rmse {self.rmse:.2f} px)",
                 "reliable" if self.reliable else "UNRELIABLE: " + "; ".join(self.reasons)]
        return "\n".join(lines)

    def __repr__(self) -> str:
        return f"Sync3DResult(rho={self.rho:.8g}, beta={self.beta:.4f}, reliable={self.reliable})"
