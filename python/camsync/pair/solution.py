"""What the estimate and refine stages hand on: the mapping and model a strategy found."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..assess import runner_up_contrast
from ..tracks.clock import ClockErrors, unknown_clock_cov


@dataclass
class Solution(ClockErrors):
    """Camera 1's frame i is camera 2's frame j = rho * i + beta; matrix F or H (None: no model).
    clock_cov: the (2, 2) covariance of (rho, k(reference_frame)) of the final refinement (NaN
    without one), beta_std, rho_std and mapping_std(i) its standard errors. reasons: what
    the strategy itself found doubtful (the assess stage adds the common rules)."""

    matrix: np.ndarray | None
    beta: float
    rho: float
    n_ransac: int
    clock_cov: np.ndarray = field(default_factory=unknown_clock_cov)
    reasons: list[str] = field(default_factory=list)
    # method="auto": the search's support of the best candidate and of the best one elsewhere
    # (the runner-up; 0 when there is none), None for the walk.
    supports: tuple[float, float] | None = None
    reference_frame: float = 0.0  # camera 1's frame about which clock_cov is given

    @property
    def runner_up_contrast(self) -> float:
        """How many times more support the best has than the runner-up (NaN: no search)."""
        return float("nan") if self.supports is None else runner_up_contrast(*self.supports)
