"""What the global search (camsync.pair.search) finds: its candidates and its result, with the
rules of camsync.assess the search can judge on its own."""

from __future__ import annotations

from dataclasses import dataclass

from ..assess import MIN_PRIOR_CONTRAST, clear_of, contrast_reasons, inlier_ratio_reasons
from ..geometry.robust import Estimate
from ..geometry.scoring import TimeContrast
from .prior import ShiftScores


@dataclass
class Candidate:
    """One candidate of the search: the shift it was linearised at and what its RANSAC found."""

    beta0: float
    rho: float
    beta: float
    # Estimated inliers over the whole overlap that depend on time (round 1: along the
    # linearisation; round 2: the time contrast's excess).
    support: float
    n_overlap: int
    estimate: Estimate | None = None
    contrast: TimeContrast | None = None  # round 2
    n_ransac: int = 0  # RANSACs run for this candidate

    def __repr__(self) -> str:
        return (f"Candidate(beta0 {self.beta0:+.2f}, rho {self.rho:.6f}, beta {self.beta:+.3f}, "
                f"support {self.support:.1f}, overlap {self.n_overlap})")


@dataclass
class SearchResult:
    best: Candidate | None
    runner_up: Candidate | None  # the best confirmed candidate far from the best
    scan: list[Candidate]  # round 1, every candidate, fitted on its whole overlap
    scan_central: list[Candidate]  # round 1 on the central quarter of each candidate's overlap
    confirmed: list[Candidate]  # round 2
    d: float
    n_ransac: int
    prior: list[ShiftScores]  # the prior's scores per rho searched (empty: no segments overlap)
    from_prior: bool = False  # whether the result is the prior path's (else the fallback's or the full search's)

    def __repr__(self) -> str:
        return (f"SearchResult(best {self.best!r}, d {self.d:g}, {len(self.scan)} candidates"
                f"{' (prior)' if self.from_prior else ''}, {len(self.confirmed)} confirmed, {self.n_ransac} RANSACs)")

    @property
    def supports(self) -> tuple[float, float]:
        """The best candidate's support and the runner-up's (0 when there is none)."""
        runner_up = 0.0 if self.runner_up is None else max(self.runner_up.support, 0.0)
        return (0.0 if self.best is None else self.best.support), runner_up

    @property
    def clear(self) -> bool:
        """Whether the best passes the reliability rules the search can judge (camsync.assess): it
        beats the runner-up (MIN_PRIOR_CONTRAST times), most of its overlap are inliers, and time
        matters."""
        contrast = None if self.best is None else self.best.contrast
        return (contrast is not None and clear_of(*self.supports, MIN_PRIOR_CONTRAST)
                and not contrast_reasons(contrast)
                and not inlier_ratio_reasons(contrast.inliers / max(contrast.n_overlap, 1)))
