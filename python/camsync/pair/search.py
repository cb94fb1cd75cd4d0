"""Global search for the time shift with no prior (method="auto").

The shift prior (camsync.pair.prior) ranks every shift at once; the search first fits only the
best few of its peaks (PRIOR_PEAKS of each score) and keeps their result when it passes the rules
of camsync.assess that the search can judge (SearchResult.clear). Otherwise it falls back to the
search below on the prior's FALLBACK_PEAKS best peaks of each score, which bounds its cost by the
prior whatever the range. Without a prior (none asked for, or no segments overlap) the search
runs on every shift where the cameras' sample segments can overlap (never on the bare span of
frame numbers).

A time-shift solver linearised at beta0 with interpolation distance d finds shifts up to about
d away, as long as camera 2's track curves are close to a line over d frames. The search picks the
largest such d from the data (scan_distance), tries candidates about d apart over every shift that
leaves enough overlap, each with a short RANSAC on its whole overlap and one on the overlap's
central quarter (round 1), and confirms the best few of both rankings with longer RANSACs at a
finer linearisation, the time scale refined (round 2). Candidates are ranked by support: the
estimated number of inliers over the whole overlap that depend on time, never by an inlier ratio,
which means nothing on a tiny overlap. Cost: O(range / d) short RANSACs, against O(range) for an
exhaustive search; with a clear prior, a few dozen RANSACs whatever the range.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..assess import MIN_CORRESPONDENCES, MIN_SPEED, refinement_reasons
from ..geometry.models import errors
from ..geometry.robust import Estimate, ransac, ransac_options
from ..geometry.scoring import time_contrast, time_step
from ..geometry.timescale import refine_timescale
from ..phases import phase
from ..tracks.container import Tracks
from ..tracks.correspondences import Correspondences
from ..tracks.curve import correspondences
from .options import SyncOptions
from .prepare import SPIKE_THRESHOLDS, PreparedPair
from .prior import ShiftPrior, ShiftScores
from .refine import refine_mapping
from .search_result import Candidate, SearchResult
from .shifts import scan_distance, shift_intervals, window_shifts
from .solution import Solution

ROUND1_SAMPLES = 1200  # camera-1 samples kept for round 1
# Round 1 fits each candidate on its whole overlap, and again on the overlap's central quarter: a
# nominal time scale that is off drifts the shift along the overlap (0.2 % over 3000 frames: 6
# frames), and one shift then fits only a narrow band of a long overlap, too few inliers to rank
# the right candidate above the noise. The quarter holds one shift; its best few candidates join
# round 2 (where the time scale is refined) beside the best of the whole-overlap ranking, which
# stays as it is: the quarter's evidence is noisier.
ROUND1_WINDOWS = (1.0, 0.25)
ROUND2_CENTRAL_CANDIDATES = 4
WINDOW_SEEDS = 1_000_003  # window k of a candidate draws its samples from seed + k * WINDOW_SEEDS
# Round 1's evidence is a noisy ranking: on dataset2 pair 0-1 the right candidate ranks below 8th
# in some seeds (18 of 18 seeds right with 12, 16 of 18 with 8).
ROUND2_CANDIDATES = 12
# The share of the shorter recording (in camera 1's samples) a candidate must overlap: either camera
# may be the short clip.
MIN_CANDIDATE_OVERLAP = 0.1
REACH = 1.5  # a candidate's solver finds shifts up to REACH * d from its linearisation
# The prior's path: the best PRIOR_PEAKS shifts of each of its two scores at each rho, round 2 on
# the best PRIOR_SHORTLIST of them (and PRIOR_CENTRAL of the central-quarter ranking). On dataset4
# pair 0-1 with no rho known, the right shift is the geometric score's 4th peak at rho 0.5.
NARROW_WINDOW = 8  # candidates d apart: a search window this narrow is scanned in full, without the prior
PRIOR_PEAKS = 6
PRIOR_SHORTLIST = 2
PRIOR_CENTRAL = 0
# The fallback where the prior's path is not clear: round 1 on the prior's FALLBACK_PEAKS best peaks
# of each score at each rho, round 2 on the best FALLBACK_SHORTLIST (and FALLBACK_CENTRAL of the
# central-quarter ranking). On every drone pair with a right answer that answer is the geometric
# score's best peak; the fallback is the search's second chance where its rules or the estimate's
# turn that peak down, not a scan of every shift.
FALLBACK_PEAKS = 24
FALLBACK_SHORTLIST = 6
FALLBACK_CENTRAL = 2
# No rho known: each common ratio's prior on a grid of SCREEN_STEP frames, then the full prior at
# the SCREEN_RHOS best by the geometric score and the SCREEN_RHOS best by the speed's: neither alone
# is enough (on dataset4 pair 0-1, a phone's 0.3 % off the nominal ratio, the right rho ranks 3rd by
# the geometric score, 6th by speed; on synthetic 3k pairs the coarse grid misses the geometric
# score's narrow peak, 12th of 17, where the speed's stands 2x above every other rho's).
SCREEN_STEP = 8
SCREEN_RHOS = 3
# The screen's best rhos of each score whose full prior the search tries in turn: the best first (a
# clear answer there ends the search at a third of the cost), then the SCREEN_RHOS best together.
SCREEN_STAGES = (1, SCREEN_RHOS)


# Both rounds' support counts the inliers that a shift of half the candidates' spacing d loses (or
# of the time contrast's delta, if larger). Samples that move along their epipolar lines stay
# inliers a few frames away: on a looping path that runs along them the right shift kept 73 % of
# its inliers 2 frames away and an alias one loop off kept 20 %, so the contrast's own delta ranked
# the alias first; half of d away, 20 % against 12 %.
SUPPORT_SHIFT = 0.5


@dataclass(frozen=True)
class RoundBudget:
    """The RANSAC of one round: iterations, correspondences kept, local optimisation."""

    iterations: int
    max_rows: int
    local_optimization: bool


ROUND1 = RoundBudget(iterations=40, max_rows=300, local_optimization=False)
ROUND2 = RoundBudget(iterations=300, max_rows=1000, local_optimization=True)


def central_rows(data: Correspondences, share: float) -> Correspondences:
    """The rows of the central share of the data's camera-1 frames."""
    if share >= 1.0:
        return data
    order = np.argsort(data.frames, kind="stable")
    keep = max(1, int(share * len(data)))
    start = (len(data) - keep) // 2
    return data.rows(np.sort(order[start:start + keep]))


class GlobalSearch:
    """method="auto": every shift with enough overlap, for each time scale of options.search."""

    def __init__(self, pair: PreparedPair, options: SyncOptions):
        self.pair, self.options = pair, options
        self.cam1, self.curves = pair.cam1, pair.curves
        shorter = min(pair.cam1.n_samples, pair.cam2.n_samples / max(options.search.rhos))
        self.min_overlap = max(MIN_CORRESPONDENCES, MIN_CANDIDATE_OVERLAP * shorter)

    def estimate(self, progress=None) -> tuple[Solution, SearchResult]:
        search = self.search(progress)
        best = search.best
        if best is None:
            return Solution(None, 0.0, self.options.rho or 1.0, search.n_ransac, supports=(0.0, 0.0)), search
        return Solution(best.estimate.matrix, best.beta, best.rho, search.n_ransac, supports=search.supports), search

    def refine(self, solution: Solution) -> Solution:
        """Levenberg-Marquardt over (model, beta, rho) on camera 2's spline (camsync.pair.refine)."""
        if solution.matrix is None:
            return solution
        r = refine_mapping(self.pair, solution.matrix, solution.beta, solution.rho, model=self.options.model,
                           threshold=self.options.threshold, error=self.options.error, nominal_rho=self.options.rho)
        if r is None:
            return replace(solution, reasons=solution.reasons + refinement_reasons(kept_inliers=False))
        return Solution(r.matrix, r.beta, r.rho, solution.n_ransac, r.clock_cov, solution.reasons,
                          solution.supports, r.reference_frame)

    def search(self, progress=None) -> SearchResult:
        o = self.options
        d = scan_distance(self.curves)
        prior: list[ShiftScores] = []
        spent = 0
        peaks = PRIOR_PEAKS if o.search.prior_peaks is None else o.search.prior_peaks
        # A window narrow enough to scan outright needs no prior ranking of every shift.
        for prior in self._priors(o.search.rhos) if o.search.prior and not self._narrow(d) else ():
            if not (prior and peaks):
                continue
            with phase("RANSACs on the prior's best shifts", lambda: f"{len(prior)} time scale(s), "
                       f"{result.n_ransac} RANSACs, " + ("clear" if result.clear else "not clear")):
                result = self._rounds(self._prior_peaks(prior, d, peaks), d, PRIOR_SHORTLIST, PRIOR_CENTRAL, progress)
            spent += result.n_ransac
            if result.clear or not o.search.fallback:
                result.n_ransac, result.prior, result.from_prior = spent, prior, True
                return result
        if prior:
            name, grids = "fallback on the prior's peaks", self._prior_peaks(prior, d, FALLBACK_PEAKS)
            sizes = (o.search.shortlist or FALLBACK_SHORTLIST, FALLBACK_CENTRAL)
        else:
            name, grids = "full search", self._every_shift(o.search.rhos, d)
            sizes = (o.search.shortlist or ROUND2_CANDIDATES, ROUND2_CENTRAL_CANDIDATES)
        with phase(name, lambda: f"{sum(len(g) for _, g in grids)} shifts, {result.n_ransac} RANSACs"):
            result = self._rounds(grids, d, *sizes, progress)
        result.n_ransac += spent
        result.prior = prior
        return result

    def _every_shift(self, rhos: tuple[float, ...], d: float) -> list[tuple[float, np.ndarray]]:
        """Candidates d apart over every shift with overlap at each rho, as (rho, shifts) grids."""
        return [(rho, np.concatenate([np.arange(low + d / 2, high, d) for low, high in intervals]))
                for rho in rhos if (intervals := self._intervals(rho))]

    def _narrow(self, d: float) -> bool:
        """Whether the search's window spans at most NARROW_WINDOW candidates d apart at each rho."""
        window = self.options.search.window
        return window is not None and window[2] - window[1] <= NARROW_WINDOW * d

    def _intervals(self, rho: float) -> list[tuple[float, float]]:
        """The shifts with overlap at rho (shift_intervals), inside the search's window if it has one."""
        intervals = shift_intervals(self.cam1, self.pair.cam2, rho)
        window = self.options.search.window
        if window is None:
            return intervals
        low, high = window_shifts(window, rho)
        return [(max(a, low), min(b, high)) for a, b in intervals if a < high and b > low]

    def _priors(self, rhos: tuple[float, ...]):
        """The prior at a growing set of rhos, each set after the search has tried the one before:
        with few rhos, all of them at once; with more, a coarse prior (every SCREEN_STEP frames) at
        each ranks them, then the full prior at the best rho of each score, then at the SCREEN_RHOS
        best of each. A set's rhos are in the next."""
        shift_prior = ShiftPrior(self.pair, self.options.model, self.min_overlap,
                                 SPIKE_THRESHOLDS * self.options.threshold)
        full: dict[float, ShiftScores | None] = {}

        def scores(kept) -> list[ShiftScores]:
            with phase("shift prior", lambda: f"{len(kept)} time scale(s)"):
                for rho in kept:
                    if rho not in full:
                        full[rho] = shift_prior.scores(rho)
            return [p for rho in sorted(kept) if (p := full[rho]) is not None]

        if len(rhos) <= SCREEN_RHOS:
            yield scores(rhos)
            return
        with phase("time scales screened", lambda: f"{len(screened)} of {len(rhos)} with overlap"):
            screened = [p for rho in rhos if (p := shift_prior.scores(rho, SCREEN_STEP)) is not None]
        for size in SCREEN_STAGES:
            yield scores({p.rho for k in (0, 1) for p in sorted(screened, key=lambda p: -p.best[k])[:size]})

    def _prior_peaks(self, prior: list[ShiftScores], d: float, count: int) -> list[tuple[float, np.ndarray]]:
        """The best `count` shifts of each score at each rho, as (rho, shifts) grids."""
        grids, window = [], self.options.search.window
        for p in prior:
            shifts: list[float] = []
            outside = np.zeros(len(p.beta), bool)
            if window is not None:
                low, high = window_shifts(window, p.rho)
                outside = (p.beta < low) | (p.beta > high)
            for score in (p.geometric, p.speed):
                for k in p.peaks(np.where(outside, -np.inf, score), d, count):
                    if all(abs(p.beta[k] - b) > d / 2 for b in shifts):
                        shifts.append(float(p.beta[k]))
            if shifts:
                grids.append((p.rho, np.array(shifts)))
        return grids

    def _rounds(self, grids: list[tuple[float, np.ndarray]], d: float, shortlist_size: int, central_extra: int,
                progress=None) -> SearchResult:
        """Round 1 on every (rho, shifts) of grids, round 2 on the best shortlist_size of the
        whole-overlap ranking and central_extra more of the central quarter's."""
        cam1, seed = self.cam1, self.options.seed
        # Round 1 needs few rows: thin camera 1 so that building correspondences stays cheap.
        stride = max(1, cam1.n_samples // ROUND1_SAMPLES)
        thinned = cam1.every(stride)
        scan, scan_central, n_ransac = [], [], 0
        drawn = 0  # seed offset: advances with every whole-overlap candidate that found a model
        total = sum(len(g) for _, g in grids)
        for rho, grid in grids:
            for beta0 in grid:
                whole, *central = self._candidates(thinned, float(beta0), rho, d, seed + drawn, ROUND1, stride=stride,
                                                   windows=self.options.search.windows or ROUND1_WINDOWS)
                scan.append(whole)
                scan_central += central
                n_ransac += whole.n_ransac + sum(c.n_ransac for c in central)
                drawn += whole.estimate is not None
                if progress is not None:
                    progress(len(scan), total)
        # Round 2: the best few distinct candidates, confirmed one by one.
        middle = float(np.mean(cam1.frame_range))

        def far_apart(a: Candidate, b: Candidate) -> bool:  # the two map camera 1's middle frame d apart
            return abs((a.rho - b.rho) * middle + a.beta - b.beta) > d

        shortlist = []
        for ranking, size in ((scan, shortlist_size), (scan_central, shortlist_size + central_extra)):
            for c in sorted(ranking, key=lambda c: -c.support):
                if c.support <= 0 or len(shortlist) == size:
                    break
                if all(far_apart(c, s) for s in shortlist):
                    shortlist.append(c)
        confirmed = []
        for c in shortlist:
            confirmed.append(self._confirm(c, d, seed + drawn))
            n_ransac += 3
            drawn += 3
        confirmed.sort(key=lambda c: -c.support)
        best = confirmed[0] if confirmed and confirmed[0].support > 0 else None
        runner_up = None
        if best is not None:
            runner_up = next((c for c in confirmed[1:] if far_apart(c, best)), None)
        return SearchResult(best, runner_up, scan, scan_central, confirmed, d, n_ransac, [])

    def _candidates(self, cam1: Tracks, beta0: float, rho: float, d: float, seed: int, budget: RoundBudget, *,
                    stride: int = 1, windows=(1.0,)) -> list[Candidate]:
        """One candidate per share in windows: a RANSAC on that central share of the overlap, its
        support scaled to the whole overlap. cam1 may be thinned to every stride-th sample, which
        counts stride times."""
        o = self.options
        data = correspondences(cam1, self.curves, beta0, rho, d, central=True)
        # Only moving points tell time: a hovering stretch would fit a wrong shift as well as the right one.
        data = data.rows(np.linalg.norm(data.v, axis=1) >= MIN_SPEED)
        n_overlap = len(data) * stride
        candidates = [Candidate(beta0, rho, beta0, 0.0, n_overlap) for _ in windows]
        if n_overlap < self.min_overlap:
            return candidates
        for k, (window, c) in enumerate(zip(windows, candidates)):
            sample = central_rows(data, window).subset(budget.max_rows)
            e = ransac(sample, solver=o.solver, beta0=beta0, d=d, error=o.error,
                       options=ransac_options(threshold=o.threshold, seed=seed + k * WINDOW_SEEDS,
                                              max_iterations=budget.iterations,
                                              local_optimization=budget.local_optimization))
            c.n_ransac = 1
            # An estimate beyond the solver's reach is an artefact of the linearisation, not evidence.
            if e.matrix is not None and abs(e.dbeta) <= REACH * abs(d):
                c.beta, c.estimate = e.beta, e
                c.support = _time_dependent_share(sample, e, o.threshold, o.error, d) * n_overlap
        return candidates

    def _confirm(self, c: Candidate, d: float, seed: int) -> Candidate:
        """Round 2 for one candidate: RANSACs at the scan's d and a finer one, the time scale
        refined from the better of the two, RANSAC again at the refined mapping; the result with
        the most support over the whole overlap (time steps up to d: one footing for all three,
        where round 1's share along the linearisation depends on d)."""
        o = self.options

        def with_contrast(r: Candidate) -> Candidate:
            r.contrast = time_contrast(self.cam1, self.curves, r.estimate.matrix, r.beta, r.rho,
                                       threshold=o.threshold, error=o.error, max_delta=d)
            wide = max(r.contrast.delta, SUPPORT_SHIFT * d)
            r.support = float(time_contrast(self.cam1, self.curves, r.estimate.matrix, r.beta, r.rho,
                                            threshold=o.threshold, error=o.error, delta=wide).excess)
            return r

        # Relinearised at round 1's estimate, first with the scan's reach (round 1's shift may still
        # be d/2 off), then finer.
        results = []
        for k, step in enumerate((d, max(d / 4, 1.0))):
            c = self._candidates(self.cam1, c.beta, c.rho, step, seed + 2 + k, ROUND2)[0]
            if c.estimate is None:
                break
            results.append(with_contrast(c))
        if not results:
            return c
        best = max(results, key=lambda r: r.support)
        rho, beta, _ = refine_timescale(self.cam1, self.curves, best.estimate.matrix, best.beta, best.rho,
                                        threshold=o.threshold, error=o.error, max_offset=d)
        refined = self._candidates(self.cam1, beta, rho, 1.0, seed + 1, ROUND2)[0]
        if refined.estimate is not None:
            results.append(with_contrast(refined))
        return max(results, key=lambda r: r.support)


def _time_dependent_share(sample: Correspondences, e: Estimate, threshold: float, error: str, d: float) -> float:
    """Share of the rows that are inliers at the estimate but not delta frames away, along the
    linearisation (camsync.geometry.scoring's time contrast, cheaply): degenerate stretches fit any shift
    and score 0."""
    delta = max(time_step(float(np.median(np.linalg.norm(sample.v, axis=1))), threshold, max(abs(d) / 2, 1.0)),
                SUPPORT_SHIFT * abs(d))
    counts = [int((errors(e.matrix, sample.x1, sample.u + (e.dbeta + s) * sample.v, error) < threshold).sum())
              for s in (0.0, -delta, delta)]
    return max(counts[0] - max(counts[1], counts[2]), 0) / len(sample)
