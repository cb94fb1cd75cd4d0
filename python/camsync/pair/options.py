"""The options of a synchronization, validated once: camsync.synchronize's arguments as one
object, with the seed drawn once and kept, and each strategy's own small options."""

from __future__ import annotations

import secrets
from dataclasses import asdict, dataclass

from ..geometry.camera import Camera
from ..geometry.models import DEFAULT_THRESHOLD, check_error, check_model, check_solver
from ..geometry.timescale import common_ratios
from ..tracks.trajectory import INTERPOLATIONS
from ..validate import check_count, check_finite, check_positive, check_positive_or_none, check_seed

METHODS = ("auto", "iterative")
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

    beta0: float = 0.0
    p_min: int = 0
    p_max: int = 6
    k_max: int = 50
    reset_on_accept: bool = False
    solver: str = WALK_SOLVER["F"]  # of the walk's RANSACs; the final RANSAC uses SyncOptions.solver


@dataclass(frozen=True)
class SearchOptions:
    """method="auto": the time scales searched (the nominal one, or every common ratio), how many
    of round 1's best candidates round 2 confirms (None: camsync.pair.search.ROUND2_CANDIDATES), the
    shares of the overlap round 1 fits each candidate on (None: camsync.pair.search.ROUND1_WINDOWS),
    and whether the shift prior's best shifts are tried first (camsync.pair.prior)."""

    rhos: tuple[float, ...]
    shortlist: int | None = None
    windows: tuple[float, ...] | None = None
    prior: bool = True


@dataclass(frozen=True)
class SyncOptions:
    model: str
    method: str
    rho: float | None  # the nominal time scale fps2 / fps1; None: unknown
    fps1: float | None
    fps2: float | None
    threshold: float  # px: Sampson (F) or symmetric transfer (H)
    error: str
    solver: str
    seed: int
    interpolation: str
    max_gap: float
    refine: bool
    walk: WalkOptions | None = None
    search: SearchOptions | None = None

    def to_dict(self) -> dict:
        return asdict(self)


def given_fps(fps, camera):
    """The frame rate as given, else the camera's (None when neither has one)."""
    return fps if fps is not None else getattr(camera, "fps", None)


def _check_camera(camera, name):
    if camera is not None and not isinstance(camera, Camera):
        raise ValueError(f"{name} must be a camsync.Camera, got {type(camera).__name__}")
    return camera


def _walk_options(model, beta0, p_min, p_max, k_max, variant, solver) -> WalkOptions:
    reset_on_accept = False
    if variant is not None:
        if variant not in VARIANTS:
            raise ValueError(f"variant must be one of {tuple(VARIANTS)}, got {variant!r}")
        p_min, p_max, reset_on_accept = (VARIANTS[variant][k] for k in ("p_min", "p_max", "reset_on_accept"))
    p_min, p_max = check_count(p_min, "p_min"), check_count(p_max, "p_max")
    if p_min > p_max:
        raise ValueError(f"need 0 <= p_min <= p_max, got p_min={p_min}, p_max={p_max}")
    return WalkOptions(beta0=check_finite(beta0, "beta0"), p_min=p_min, p_max=p_max,
                       k_max=check_count(k_max, "k_max", 1), reset_on_accept=reset_on_accept,
                       solver=check_solver(model, solver or WALK_SOLVER[model]))


def sync_options(*, model="F", rho=None, method="auto", beta0=0.0, camera1=None, camera2=None, p_min=0, p_max=6,
                 k_max=50, threshold=None, seed=None, fps1=None, fps2=None, variant=None, solver=None,
                 interpolation="linear", max_gap=2.0, error=None, refine=True) -> SyncOptions:
    """synchronize's arguments checked and resolved into SyncOptions (ValueError naming the
    argument otherwise). The frame rates come from the cameras where not given; rho from the
    frame rates; a missing seed is drawn here, once, and kept in the options."""
    model = check_model(model)
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    camera1, camera2 = _check_camera(camera1, "camera1"), _check_camera(camera2, "camera2")
    fps1 = check_positive_or_none(given_fps(fps1, camera1), "fps1")
    fps2 = check_positive_or_none(given_fps(fps2, camera2), "fps2")
    rho = check_positive_or_none(rho, "rho")
    if rho is None and fps1 is not None and fps2 is not None:
        rho = fps2 / fps1
    if rho is not None and not 1 / MAX_TIME_SCALE <= rho <= MAX_TIME_SCALE:
        raise ValueError(f"rho = fps2 / fps1 must lie in [{1 / MAX_TIME_SCALE:g}, {MAX_TIME_SCALE:g}], got {rho:g}")
    if interpolation not in INTERPOLATIONS:
        raise ValueError(f"interpolation must be one of {INTERPOLATIONS}, got {interpolation!r}")
    # The walk's options are checked whatever the method: a bad one is a mistake either way.
    walk, search = _walk_options(model, beta0, p_min, p_max, k_max, variant, solver), None
    if method == "iterative":
        rho = 1.0 if rho is None else rho
    else:
        walk, search = None, SearchOptions(rhos=(rho,) if rho is not None else tuple(common_ratios()))
    return SyncOptions(
        model=model, method=method, rho=rho, fps1=fps1, fps2=fps2,
        threshold=DEFAULT_THRESHOLD[model] if threshold is None else check_positive(threshold, "threshold"),
        error=check_error(model, error), solver=check_solver(model, solver),
        seed=secrets.randbits(32) if seed is None else check_seed(seed), interpolation=interpolation,
        max_gap=check_positive(max_gap, "max_gap"), refine=bool(refine), walk=walk, search=search)
