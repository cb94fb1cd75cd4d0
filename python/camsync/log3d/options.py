"""The options of a camera against a 3D log, in one frozen dataclass: each option's name, default,
check and one-line doc. `resolved_3d` checks them once and draws the seed once, kept."""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..fields import checked, draw_seed, option, optional, seed_or_none
from ..geometry.camera import checked_resolution
from ..validate import check_positive_or_none

THRESHOLD = 5.0  # px: the reprojection inlier threshold, by default


@dataclass(frozen=True)
class Sync3DOptions:
    """Every option of camsync.synchronize_3d (options=)."""

    rho: float | None = option(None, "The log's time units per camera frame, if known.", check_positive_or_none)
    log_rate: float | None = option(None, "The log's time units per second (default: the common log rates are tried).",
                                check_positive_or_none)
    fps: float | None = option(None, "The camera's frame rate (default: its calibration's, or the clock of timed "
                                     "tracks).", check_positive_or_none)
    resolution: tuple[int, int] | None = option(None, "Image size (width, height) without a calibration: the "
                                                      "principal point is its centre.", optional(checked_resolution))
    threshold: float = option(THRESHOLD, "Reprojection inlier threshold in pixels.", check_positive_or_none)
    seed: int | None = option(None, "Random seed of the RANSACs in [0, 2**64); None draws one, kept in the result.",
                              seed_or_none)
    max_gap: float | None = option(None, "The log's longest gap interpolated across, in its time units (default: "
                                         "3 median steps).", check_positive_or_none)


def resolved_3d(options: Sync3DOptions) -> Sync3DOptions:
    """The options checked (ValueError naming the option otherwise), the seed drawn once and kept."""
    options = checked(options)
    threshold = THRESHOLD if options.threshold is None else options.threshold
    return replace(options, threshold=threshold, seed=draw_seed() if options.seed is None else options.seed)
