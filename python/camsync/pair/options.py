"""The options of a pair's synchronization in one tree of frozen dataclasses (SyncOptions with
the walk's and the search's own): each option's name, default, check and one-line doc. `resolved`
checks them once and decides what the defaults leave open, the seed drawn once and kept."""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace

import numpy as np

from ..fields import checked, count_of_at_least, draw_seed, option, optional, seed_or_none
from ..geometry.camera import Camera
from ..geometry.models import DEFAULT_THRESHOLD, ERRORS, MODELS, SOLVERS, check_error, check_solver
from ..geometry.timescale import common_ratios
from ..tracks.curve import INTERPOLATIONS, MAX_GAP
from ..validate import check_bool, check_count, check_finite, check_positive, check_positive_or_none

METHODS = ("auto", "iterative")
ERROR_NAMES = tuple(dict.fromkeys(name for model in MODELS for name in ERRORS[model]))
SOLVER_NAMES = tuple(name for model in MODELS for name in SOLVERS[model])
MAX_TIME_SCALE = 1000.0  # rho beyond this (or below its inverse) is no pair of frame rates

# The paper's variants (Table 1). pmaxvar is our reading of the variable-p_max variant: widen as
# pmax6 does, but return to d = 2^p_min after every accepted step.
VARIANTS = {
    "pmax0": dict(p_min=0, p_max=0, reset_on_accept=False),
    "pmax6": dict(p_min=0, p_max=6, reset_on_accept=False),
    "pmaxvar": dict(p_min=0, p_max=6, reset_on_accept=True),
}

# The walk's default solver per model. For F the linear 9-point solver (a generalized eigenproblem:
# a degree-6 polynomial, ~4 solutions) rather than the minimal 8-point one (degree 16, ~9
# solutions): a third of the solver's time and half the models to score, with the same success
# within the noise of the scenes (docs/PERFORMANCE.md, `python benchmark/walk.py`). method="auto"
# keeps the 8-point solver its search was tuned on.
WALK_SOLVER = {"F": "f_beta_9pt", "H": "h_beta_5pt"}


@dataclass(frozen=True)
class WalkOptions:
    """method="iterative": the paper's Algorithm 1 from beta0 at a fixed rho."""

    beta0: float = option(0.0, "Start shift in frames of camera 2.", check_finite)
    variant: str | None = option(None, "The paper's variant of Algorithm 1 (sets p_min, p_max and "
                                       "reset_on_accept).", choices=tuple(VARIANTS))
    p_min: int = option(0, "The walk's shortest interpolation distance is 2^p_min frames.", check_count)
    p_max: int = option(6, "The walk's longest interpolation distance is 2^p_max frames.", check_count)
    k_max: int = option(50, "The walk's most steps.", count_of_at_least(1))
    reset_on_accept: bool = option(False, "Return to 2^p_min after every accepted step.", check_bool)
    solver: str | None = option(None, "The walk's RANSAC solver (default: f_beta_9pt for F, h_beta_5pt for "
                                      "H; the final RANSAC uses the options' solver).", choices=SOLVER_NAMES)


def check_window(value, name: str) -> tuple[float, float, float]:
    """A search window (i, j_low, j_high): finite, j_low < j_high."""
    try:
        i, low, high = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be (i, j_low, j_high), got {value!r}") from None
    if not (np.isfinite([i, low, high]).all() and low < high):
        raise ValueError(f"{name} must be finite with j_low < j_high, got {value!r}")
    return i, low, high


@dataclass(frozen=True)
class SearchOptions:
    """method="auto": the global search over every shift."""

    rhos: tuple[float, ...] | None = option(None, "The time scales searched (default: the nominal one, else "
                                                  "every common ratio of frame rates).")
    shortlist: int | None = option(None, "Round 1's best candidates that round 2 confirms (default: "
                                         "camsync.pair.search.ROUND2_CANDIDATES).", optional(count_of_at_least(1)))
    windows: tuple[float, ...] | None = option(None, "Shares of the overlap that round 1 fits each candidate "
                                                     "on (default: camsync.pair.search.ROUND1_WINDOWS).")
    prior: bool = option(True, "Try the shift prior's best shifts first (camsync.pair.prior).", check_bool)
    prior_peaks: int | None = option(None, "The prior's best shifts of each score tried first (default: "
                                           "camsync.pair.search.PRIOR_PEAKS); 0 goes straight to the fallback "
                                           "on the prior's FALLBACK_PEAKS.", optional(check_count))
    fallback: bool = option(True, "Where the answer of the prior's best shifts is not clear, search more of "
                                  "its peaks (else that answer stands, as a light search's hypothesis).", check_bool)
    window: tuple[float, float, float] | None = option(
        None, "(i, j_low, j_high): only mappings that take camera 1's frame i into camera 2's frames j_low..j_high "
              "are searched, clock frames for timed tracks (camsync.pair.sound_window: from the sound's offset).",
        optional(check_window))


@dataclass(frozen=True)
class SyncOptions:
    """Every option of a pair's synchronization (camsync.synchronize(..., options=)). Given ones are
    checked, and what their defaults leave open is decided once (`resolved`)."""

    model: str = option("auto", "F for a general scene, H for points on a plane (or a distant scene or one "
                                "centre), auto: chosen from the data.", choices=(*MODELS, "auto"))
    method: str = option("auto", "auto: global search over every shift, rho refined; iterative: the paper's "
                                 "Algorithm 1 from the start shift beta0.", choices=METHODS)
    rho: float | None = option(None, "Nominal time scale fps2/fps1 (default: from the frame rates; none "
                                     "known: estimated).", check_positive_or_none)
    fps1: float | None = option(None, "Frame rate of camera 1 (default: its calibration's).", check_positive_or_none)
    fps2: float | None = option(None, "Frame rate of camera 2 (default: its calibration's).", check_positive_or_none)
    threshold: float | None = option(None, "Inlier threshold in pixels: Sampson (F) or symmetric transfer "
                                           "(H) error (default: 2 for F, 4 for H).", check_positive_or_none)
    error: str | None = option(None, "The error function: sampson or symmetric_epipolar for F, transfer "
                                     "for H (default: sampson, transfer).", choices=ERROR_NAMES)
    solver: str | None = option(None, "The time-shift solver of every RANSAC (default: f_beta_8pt for F, "
                                      "h_beta_5pt for H).", choices=SOLVER_NAMES)
    seed: int | None = option(None, "Random seed in [0, 2**64); None draws one, kept in the result (same "
                                    "seed, same result).", seed_or_none)
    interpolation: str = option("linear", "Camera 2's interpolation within runs of samples.",
                                choices=INTERPOLATIONS)
    max_gap: float = option(MAX_GAP, "Camera 2's longest gap interpolated across, frames of camera 2.",
                            check_positive)
    refine: bool = option(True, "Refine mapping and model by Levenberg-Marquardt, with standard errors.", check_bool)
    walk: WalkOptions = option(doc="method=\"iterative\": the walk's options.", factory=WalkOptions)
    search: SearchOptions = option(doc="method=\"auto\": the search's options.", factory=SearchOptions)

    def to_dict(self) -> dict:
        """Every option, and only the options of the method's strategy."""
        data = asdict(self)
        data.pop("search" if self.method == "iterative" else "walk")
        return data


def given_fps(fps, camera):
    """The frame rate as given, else the camera's (None when neither has one)."""
    return fps if fps is not None else getattr(camera, "fps", None)


def check_camera(camera, name):
    if camera is not None and not isinstance(camera, Camera):
        raise ValueError(f"{name} must be a camsync.Camera, got {type(camera).__name__}")
    return camera


def checked_models(options: SyncOptions) -> None:
    """Every option checked for each model the options may run with (F and H for model="auto"),
    before any work is spent (ValueError naming the option otherwise)."""
    if options.model == "auto" and (options.error is not None or options.solver is not None
                                    or options.walk.solver is not None):
        raise ValueError("error and solver belong to one model: give model='F' or model='H' with them")
    for model in MODELS if options.model == "auto" else (options.model,):
        resolved(replace(options, model=model))


def resolved(options: SyncOptions, camera1: Camera | None = None, camera2: Camera | None = None) -> SyncOptions:
    """The options checked (ValueError naming the option otherwise), with what their defaults leave
    open decided once: the frame rates from the cameras, rho from the frame rates, the model's
    threshold, error and solvers, the variant's walk, the time scales searched, and a drawn seed,
    kept in the options."""
    options = checked(options)
    model = options.model
    if model == "auto":
        raise ValueError("model='auto' is chosen by camsync.synchronize: resolve options of model F or H")
    fps1 = check_positive_or_none(given_fps(options.fps1, check_camera(camera1, "camera1")), "fps1")
    fps2 = check_positive_or_none(given_fps(options.fps2, check_camera(camera2, "camera2")), "fps2")
    rho = options.rho
    if rho is None and fps1 is not None and fps2 is not None:
        rho = fps2 / fps1
    if rho is not None and not 1 / MAX_TIME_SCALE <= rho <= MAX_TIME_SCALE:
        raise ValueError(f"rho = fps2 / fps1 must lie in [{1 / MAX_TIME_SCALE:g}, {MAX_TIME_SCALE:g}], got {rho:g}")
    if options.method == "iterative" and rho is None:
        rho = 1.0
    search = options.search
    if search.rhos is None:
        search = replace(search, rhos=(rho,) if rho is not None else tuple(common_ratios()))
    return replace(options, fps1=fps1, fps2=fps2, rho=rho,
                   threshold=DEFAULT_THRESHOLD[model] if options.threshold is None else options.threshold,
                   error=check_error(model, options.error), solver=check_solver(model, options.solver),
                   seed=draw_seed() if options.seed is None else options.seed,
                   walk=_resolved_walk(model, options.walk), search=search)


def _resolved_walk(model: str, walk: WalkOptions) -> WalkOptions:
    """The variant's p_min, p_max and reset_on_accept, and the model's walk solver (checked whatever
    the method: a bad walk option is a mistake either way)."""
    if walk.variant is not None:
        walk = replace(walk, **VARIANTS[walk.variant])
    if walk.p_min > walk.p_max:
        raise ValueError(f"need 0 <= walk.p_min <= walk.p_max, got p_min={walk.p_min}, p_max={walk.p_max}")
    return replace(walk, solver=check_solver(model, walk.solver or WALK_SOLVER[model]))
