"""SyncResult: what camsync.synchronize returns, with the options, seed, version and prepared pair
it was computed from (the report, the network and the CLI read them and recompute nothing)."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
from scipy.spatial.transform import Rotation

from ..assess import Assessment, matching_choice_reasons
from ..tracks.clock import Clock, ClockErrors, unknown_clock_cov

if TYPE_CHECKING:  # a value type: the stages' types name its fields, no stage runs from here
    from .iterative import TraceStep
    from .matching import Matching
    from .options import SyncOptions
    from .prepare import PreparedPair
    from .search_result import Candidate, SearchResult

JSON_SCHEMA_VERSION = 3


def finite_or_none(value):
    return float(value) if value is not None and np.isfinite(value) else None


EPOCH_SECONDS = 1e8  # clock readings beyond this (three years) are taken as Unix time


def clock_reading(seconds: float) -> str:
    """A clock's reading as a person reads it: 12:00:07.50 (hours, minutes, seconds), or a UTC date
    and time for Unix-epoch clocks."""
    if abs(seconds) >= EPOCH_SECONDS:
        from datetime import datetime, timezone

        moment = datetime.fromtimestamp(seconds, tz=timezone.utc)
        return moment.strftime("%Y-%m-%d %H:%M:%S.") + f"{moment.microsecond // 10000:02d} UTC"
    sign, seconds = ("-" if seconds < 0 else ""), abs(seconds)
    hours, rest = divmod(seconds, 3600.0)
    minutes, secs = divmod(rest, 60.0)
    if secs >= 59.995:  # would print as 60.00
        minutes, secs = minutes + 1, 0.0
    return f"{sign}{int(hours):d}:{int(minutes):02d}:{secs:05.2f}"


def motion_words(motion: dict) -> str:
    """A CameraMotion.to_dict() in words: still, or its motion per second and its residual."""
    if motion["chosen"] != "moving":
        return f"still ({motion['reason']})"
    rates = motion["per_second"]
    lost = f", motion lost in {motion['lost_frames']} frame(s)" if motion["lost_frames"] else ""
    return (f"moving (pan {rates['pan']['median']:.0f}, tilt {rates['tilt']['median']:.0f} px/s, zoom "
            f"{100 * rates['zoom']['median']:.1f} %/s, roll {rates['roll']['median']:.1f} deg/s as medians; "
            f"background residual {motion['residual_px']['median']:.2f} px{lost})")


@dataclass(repr=False)
class SyncResult(ClockErrors):
    """Camera 1's frame i corresponds to camera 2's frame j = rho * i + beta.

    beta: shift in frames of camera 2, the intercept at camera 1's frame 0 (an extrapolation where
    frame 0 lies far from the data: timecode, epoch clocks). The mapping is quoted where it was
    measured, at the reference instant (camera 1's inlier centre, `reference`): offset_seconds is
    t2 - t1 there (positive: camera 2's clock reads later, it started earlier), and
    t2 = time2 + rate * (t1 - time1). For timed tracks, frames are clock frames (camsync.tracks.clock) and
    clocks holds both cameras' clocks. matrix: F (x2^T F x1 = 0) or H (x2 ~ H x1), unit norm, on
    undistorted pixels when cameras were given. clock_cov: the covariance of (rho, the mapping at
    reference_frame) of the final refinement, beta_std, rho_std and mapping_std(i) its standard
    errors (NaN when there was none). reliable is False when the evidence is too weak;
    reasons says why and score() gives the numbers behind it. options (with the seed), version
    and pair (the prepared tracks and track curves) say what it was computed from."""

    beta: float
    rho: float
    model: str
    matrix: np.ndarray | None
    n_ransac: int
    assessment: Assessment
    options: SyncOptions
    pair: PreparedPair
    version: str
    clocks: tuple[Clock, Clock] | None = None  # timed tracks: frames are these clocks' frames
    clock_cov: np.ndarray = field(default_factory=unknown_clock_cov)  # of (rho, k(reference_frame))
    reference_frame: float = 0.0  # camera 1's frame of the reference instant
    runner_up_contrast: float = float("nan")  # method="auto"
    search: SearchResult | None = None  # method="auto"
    trace: list[TraceStep] = field(default_factory=list)  # method="iterative": the walk
    matching: Matching | None = None  # match="auto": which tracks of both cameras see the same object
    model_reason: str | None = None  # model="auto": why this model (camsync.pair.model_choice)
    audio: dict | None = None  # two videos: their sound beside the answer (camsync.audio.audio_check)
    camera_motion: list | None = None  # videos: per camera how it moved (CameraMotion.to_dict; None: a track file)

    @property
    def method(self) -> str:
        return self.options.method

    @property
    def seed(self) -> int:
        return self.options.seed

    @property
    def fps1(self) -> float | None:
        return self.options.fps1

    @property
    def fps2(self) -> float | None:
        return self.options.fps2

    @property
    def reliable(self) -> bool:
        return self.assessment.reliable

    @property
    def reasons(self) -> list[str]:
        return self.assessment.reasons

    @property
    def matching_reasons(self) -> list[str]:
        """match="auto": why the matching (which track sees which object) is not unique, though the
        mapping may be (empty: it is unique, or the matching was given)."""
        return matching_choice_reasons(self.matching)

    @property
    def aliases(self) -> list:
        """Other shifts that explain the data nearly as well (camsync.pair.aliases.Alias; empty: unique)."""
        return self.assessment.aliases

    @property
    def inliers(self) -> np.ndarray:
        """Over camera 1's samples (tracks concatenated): inliers at the estimate."""
        return self.assessment.inliers

    @property
    def n_inliers(self) -> int:
        return self.assessment.n_inliers

    @property
    def n_overlap(self) -> int:
        """The overlap: camera-1 samples with camera 2's track curves at rho * i + beta."""
        return self.assessment.n_overlap

    @property
    def inlier_ratio(self) -> float:
        return self.assessment.inlier_ratio

    @property
    def overlap_share(self) -> float:
        return self.assessment.overlap_share

    @property
    def median_speed(self) -> float:
        return self.assessment.median_speed

    @property
    def timed(self) -> bool:
        """Whether the pair was synchronized on its samples' times."""
        return self.clocks is not None

    def seconds1(self, frames):
        """Camera 1's time in seconds at its frame(s), on its own clock (None without a frame rate)."""
        if self.clocks is not None:
            return self.clocks[0].seconds(frames)
        return None if self.fps1 is None else np.asarray(frames, dtype=float) / self.fps1

    def seconds2(self, frames):
        """Camera 2's time in seconds at its frame(s), on its own clock (None without a frame rate)."""
        if self.clocks is not None:
            return self.clocks[1].seconds(frames)
        return None if self.fps2 is None else np.asarray(frames, dtype=float) / self.fps2

    @property
    def reference(self) -> dict:
        """The instant where the mapping is quoted: camera 1's frame1 (its inlier centre) and time1,
        camera 2's frame2 and time2 at the same instant (times None without frame rates)."""
        frame2 = float(self.mapping(self.reference_frame))
        time1, time2 = self.seconds1(self.reference_frame), self.seconds2(frame2)
        return {"frame1": float(self.reference_frame), "time1": finite_or_none(time1),
                "frame2": frame2, "time2": finite_or_none(time2)}

    @property
    def offset_seconds(self) -> float | None:
        """t2 - t1 at the reference instant, seconds (positive: camera 2's clock reads later)."""
        ref = self.reference
        return None if ref["time1"] is None or ref["time2"] is None else ref["time2"] - ref["time1"]

    @property
    def offset_seconds_std(self) -> float | None:
        """The standard error of offset_seconds (fps2 is the clock's rate for timed tracks)."""
        return None if self.offset_seconds is None else finite_or_none(self.reference_std / self.fps2)

    @property
    def beta_is_extrapolation(self) -> bool:
        """Whether camera 1's frame 0, where beta is the mapping, lies outside its samples' span."""
        first, last = self.pair.cam1.frame_range
        return not first <= 0.0 <= last

    @property
    def rate(self) -> float | None:
        """The clocks' rate dt2 / dt1 (1 for true clocks), when both frame rates are known (for
        timed tracks, fps1 and fps2 are the clocks' rates)."""
        return None if self.fps1 is None or self.fps2 is None else self.rho * self.fps1 / self.fps2

    def time_mapping(self, t1):
        """Camera-2 time(s) t2 in seconds for camera-1 time(s) t1 (needs both frame rates):
        t2 = time2 + rate * (t1 - time1) about the reference instant."""
        if self.rate is None:
            raise ValueError("the frame rates are unknown: no mapping in seconds")
        ref = self.reference
        return ref["time2"] + self.rate * (np.asarray(t1, dtype=float) - ref["time1"])

    @property
    def clock_line(self) -> tuple[float, float] | None:
        """(rate, intercept) with t2 = rate * t1 + intercept, or None without both frame rates."""
        if self.rate is None:
            return None
        return self.rate, float(self.time_mapping(0.0))

    @property
    def scan(self) -> list[Candidate]:
        """method="auto": every candidate of the global search."""
        return [] if self.search is None else self.search.scan

    def mapping(self, i):
        """Camera-2 frame(s) j for camera-1 frame(s) i."""
        return self.rho * np.asarray(i, dtype=float) + self.beta

    @cached_property
    def relative_pose(self):
        """With model F and both cameras' calibrations: the essential matrix and camera 2's pose
        against camera 1 (camsync.geometry.relative_pose.RelativePose), else None (also when the matching
        is not unique: another pairing of the tracks gives another pose)."""
        from ..geometry.relative_pose import relative_pose

        return None if self.matching_reasons else relative_pose(self)

    def frame_table(self, frame_times2=None) -> np.ndarray:
        """Each frame of camera 1 (every frame over its samples' span; for timed tracks, each of its
        samples' clock frames) beside camera 2's frame at the same instant, and both times in
        seconds on their own clocks (NaN without a frame rate), then camera 2's own frame index
        nearest that instant and whether camera 2 records there: rows [frame1, time1, frame2,
        time2, index2, inside2].

        frame_times2: every frame's time on camera 2's clock (a video's presentation times), for
        index2 and inside2 of a variable frame rate, where clock frames are not the file's frames.
        Without it index2 is the nearest whole frame for untimed tracks (NaN for timed ones), and
        inside2 tells whether the instant lies within camera 2's samples."""
        frames = self.pair.cam1.frames
        if self.timed:
            frame1 = np.unique(frames)
            time1, time2 = self.clocks[0].seconds(frame1), self.clocks[1].seconds(self.mapping(frame1))
        else:
            frame1 = np.arange(np.ceil(frames.min()), np.floor(frames.max()) + 1)
            time1 = frame1 / self.fps1 if self.fps1 else np.full(len(frame1), np.nan)
            time2 = self.mapping(frame1) / self.fps2 if self.fps2 else np.full(len(frame1), np.nan)
        frame2 = self.mapping(frame1)
        index2, inside2 = self._camera2_frames(frame2, time2, frame_times2)
        return np.column_stack([frame1, time1, frame2, time2, index2, inside2])

    def _camera2_frames(self, frame2: np.ndarray, time2: np.ndarray, frame_times2):
        """(index2, inside2) of frame_table."""
        if frame_times2 is not None:
            times = np.sort(np.asarray(frame_times2, dtype=float))
            if len(times) < 2:
                raise ValueError("frame_times2 needs the times of at least two frames")
            after = np.clip(np.searchsorted(times, time2), 1, len(times) - 1)
            index = np.where(time2 - times[after - 1] <= times[after] - time2, after - 1, after).astype(float)
            half = 0.5 * float(np.median(np.diff(times)))
            return index, ((time2 >= times[0] - half) & (time2 <= times[-1] + half)).astype(float)
        first, last = self.pair.cam2.frame_range
        inside = ((frame2 >= first - 0.5) & (frame2 <= last + 0.5)).astype(float)
        return (np.full(len(frame2), np.nan) if self.timed else np.round(frame2)), inside

    def score(self) -> dict:
        """The evidence behind `reliable`."""
        contrast = self.assessment.contrast
        return {
            "n_inliers": self.n_inliers,
            "n_overlap": self.n_overlap,
            "overlap_share": self.overlap_share,
            "inlier_ratio": self.inlier_ratio,
            "median_speed": self.median_speed,
            "time_contrast": None if contrast is None else contrast.ratio,
            "runner_up_contrast": finite_or_none(self.runner_up_contrast),
        }

    def to_dict(self) -> dict:
        """The documented JSON object (docs/JSON.md): numbers that do not exist are None."""
        return {
            "schema_version": JSON_SCHEMA_VERSION,
            "kind": "pair",
            "beta": self.beta,
            "rho": self.rho,
            "beta_is_extrapolation": self.beta_is_extrapolation,
            "reference": self.reference,
            "offset_seconds": self.offset_seconds,
            "offset_seconds_std": self.offset_seconds_std,
            "rate": self.rate,
            "time_source": "timestamps" if self.timed else "frames",
            "fps1": self.fps1,
            "fps2": self.fps2,
            "model": self.model,
            "model_reason": self.model_reason,
            "audio": self.audio,
            "camera_motion": self.camera_motion,
            "matrix": None if self.matrix is None else np.asarray(self.matrix).tolist(),
            "inlier_ratio": self.inlier_ratio,
            "n_inliers": self.n_inliers,
            "n_overlap": self.n_overlap,
            "reliable": self.reliable,
            "reasons": list(self.reasons),
            "aliases": [a.to_dict() for a in self.aliases],
            "n_ransac": self.n_ransac,
            "method": self.method,
            "beta_std": finite_or_none(self.beta_std),
            "rho_std": finite_or_none(self.rho_std),
            "score": self.score(),
            "seed": self.seed,
            "version": self.version,
            "options": self.options.to_dict(),
            "matching": None if self.matching is None else dict(self.matching.to_dict(),
                                                                resolved=not self.matching_reasons,
                                                                reasons=self.matching_reasons),
            "relative_pose": None if self.relative_pose is None else self.relative_pose.to_dict(),
        }

    def summary(self) -> str:
        std = "" if not np.isfinite(self.beta_std) else f" +- {self.beta_std:.3f}"
        lines = [f"at      {self.reference_line()}"]
        if self.offset_seconds is not None:
            offset_std = "" if self.offset_seconds_std is None else f" +- {self.offset_seconds_std:.4f}"
            lines.append(f"offset  {self.offset_seconds:+.4f}{offset_std} s there (t2 - t1; positive: camera 2's "
                         f"clock reads later)")
        if self.rate is not None:
            source = "the timestamps" if self.timed else "the frame rates"
            lines.append(f"rate    {self.rate:.6f} (t2 = time2 + rate * (t1 - time1), from {source})")
        lines.append(f"beta    {self.beta:+.3f}{std} frames of camera 2 at camera 1's frame 0"
                     + (" (an extrapolation)" if self.beta_is_extrapolation else ""))
        rho_std = "" if not np.isfinite(self.rho_std) else f" +- {self.rho_std:.2g}"
        lines += [
            f"rho     {self.rho:.6f}{rho_std}",
            f"model   {self.model}, inliers {self.n_inliers}/{self.n_overlap} ({100 * self.inlier_ratio:.1f} %)"
            + ("" if self.model_reason is None else f"; chosen: {self.model_reason}"),
            f"RANSACs {self.n_ransac} ({self.method}, seed {self.seed})",
            *([] if self.matching is None else [self.matching_line()]),
            *[f"matching not unique: {reason}" for reason in self.matching_reasons],
            *([] if self.relative_pose is None else [self._pose_line()]),
            *([] if self.audio is None else [self.sound_line()]),
            *([] if self.camera_motion is None else [self.motion_line()]),
            f"reliable {'yes' if self.reliable else 'no: ' + '; '.join(self.reasons)}",
        ]
        return "\n".join(lines)

    def reference_line(self) -> str:
        """Where the mapping is quoted, as a person reads it: at camera 1's clock reading, camera 2's."""
        ref = self.reference
        if ref["time1"] is None or ref["time2"] is None:
            return f"camera 1's frame {ref['frame1']:.2f} is camera 2's frame {ref['frame2']:.2f}"
        return (f"camera 1's {clock_reading(ref['time1'])} (frame {ref['frame1']:.2f}) camera 2 reads "
                f"{clock_reading(ref['time2'])} (frame {ref['frame2']:.2f})")

    def _pose_line(self) -> str:
        pose = self.relative_pose
        angle = np.degrees(np.linalg.norm(Rotation.from_matrix(pose.R).as_rotvec()))
        return (f"pose    camera 2 rotated {angle:.2f} deg, baseline direction {np.array2string(pose.t, precision=3)}; "
                f"{100 * pose.front_share:.1f} % of the inliers in front of both cameras")

    def sound_line(self) -> str:
        a = self.audio
        if a["delay_seconds"] is None:
            return f"sound   not used: {'; '.join(a['reasons'])}"
        return (f"sound   offset {a['offset_seconds']:+.4f} s there, {1000 * a['delay_seconds']:+.1f} ms after the "
                f"video's (camera 2 {a['distance_m']:+.1f} m farther from the sound)"
                + ("" if a["reliable"] else f"; {'; '.join(a['reasons'])}"))

    def motion_line(self) -> str:
        """How the videos' cameras moved, as a person reads it."""
        return "motion  " + "; ".join(f"camera {k} {motion_words(m)}" for k, m in enumerate(self.camera_motion, 1)
                                      if m is not None)

    def matching_line(self) -> str:
        m = self.matching
        evidence = "no rival mapping" if not np.isfinite(m.contrast) else f"contrast {m.contrast:.1f}x"
        return (f"matched {len(m.matches)} track pair(s); unmatched tracks: {len(m.unmatched1)} of camera 1, "
                f"{len(m.unmatched2)} of camera 2 ({m.hypotheses} hypotheses, {evidence})")

    def __repr__(self) -> str:
        std = "" if not np.isfinite(self.beta_std) else f" +- {self.beta_std:.3f}"
        state = "reliable" if self.reliable else "unreliable: " + "; ".join(self.reasons)
        return (f"SyncResult(beta {self.beta:+.3f}{std}, rho {self.rho:.6f}, {self.model}, "
                f"{self.n_inliers}/{self.n_overlap} inliers, {self.method}, seed {self.seed}, {state})")
