"""What the estimate and refine stages hand on: the mapping and model a strategy found."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Estimation:
    """Camera 1's frame i is camera 2's frame j = rho * i + beta; matrix F or H (None: no model).
    beta_std, rho_std: standard errors of the final refinement (NaN without one). reasons: what
    the strategy itself found doubtful (the assess stage adds the common rules)."""

    matrix: np.ndarray | None
    beta: float
    rho: float
    n_ransac: int
    beta_std: float = float("nan")
    rho_std: float = float("nan")
    reasons: list[str] = field(default_factory=list)
    runner_up_contrast: float = float("nan")  # method="auto": evidence of the best over the best elsewhere
