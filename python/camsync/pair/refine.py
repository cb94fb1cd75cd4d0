"""Final refinement: (F or H, beta, rho) on the inliers by the core's one refiner.

Camera 2's track curves are cubic splines through its samples smoothed (camsync.tracks.spline.smoothed),
so beta and rho move continuously (sub-frame) on a cost without a ripple at every frame. The
mapping is fitted about camera 1's middle frame m, j = rho (i - m) + b_m, which decorrelates the
two. Each round linearises the spline at the current mapping (its point u and derivative v at j)
and hands the rows to the refiner (camsync.native.refine: F on its rank-2 manifold with Sampson
residuals, H with symmetric transfer residuals, soft-L1 loss, analytic Jacobians), which corrects
b_m and rho along u + (db + drho (i - m)) v; the rounds end when the correction is negligible.
Standard errors come from the Gauss-Newton covariance at the optimum, with the residual noise
judged on camera 2's measured samples (not the smoothed spline), widened for the correlation of
neighbouring residuals and for H's residuals that measure the same noise twice. A nominal rho
(from given frame rates) is one more measurement of rho.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry.scoring import inlier_mask
from ..geometry.timescale import MAX_RELATIVE_CHANGE
from ..native import refine as refine_core
from ..native import refinement_options
from ..tracks.clock import ClockErrors
from ..tracks.container import Tracks
from ..tracks.curve import TrackCurve, curve_points, curve_velocities, measured_points

MAX_ROUNDS = 20  # relinearisations of the spline
ROUND_ITERATIONS = 10  # refiner iterations per round
CONVERGED_FRAMES = 1e-4  # a round that moves the mapping less than this (frames of camera 2) ends them
MAX_STRETCH = 64.0  # a round's time step is stretched up to this many times while the cost falls
GATHER_THRESHOLDS = 3.0
# A nominal rho (given, or the ratio of given frame rates) is a measurement of the time scale this
# good, relative: frame rates hold their nominal values to about 0.1 %. Over a short overlap it
# outweighs what the samples say of rho; over a long one the samples outweigh it.
NOMINAL_RHO_STD = 1e-3
MIN_NOMINAL_GAIN = 1e-3  # a nominal rho that would move the refined one less (in share) is left out
# Residuals per row over the independent noise terms they measure: H's forward and backward
# transfer residuals of a row both measure the same two (camera 1's and camera 2's noise), so its
# four residuals carry the information of two; F's one Sampson residual is one.
RESIDUAL_REDUNDANCY = {"F": 1.0, "H": 2.0}
MODEL_PARAMETERS = {"F": 7, "H": 8}  # F on its rank-2 manifold, H up to scale


@dataclass
class Refinement(ClockErrors):
    matrix: np.ndarray
    beta: float
    rho: float
    clock_cov: np.ndarray  # of (rho, k(reference_frame))
    rms: float  # residual, px
    n_points: int
    converged: bool
    reference_frame: float = 0.0  # camera 1's middle inlier frame


def residual_correlation(residuals: np.ndarray, track: np.ndarray) -> float:
    """Lag-1 autocorrelation of the residuals along each track, in [0, 0.95]. residuals: (n, k),
    k series of one value per sample (F: the Sampson residual; H: forward x, y and backward x, y),
    track each sample's track."""
    same = track[1:] == track[:-1]
    products = (residuals[1:] * residuals[:-1])[same].sum()
    squares = (residuals**2).sum()
    return float(np.clip(products / squares, 0.0, 0.95)) if squares > 0 else 0.0


def refine(cam1: Tracks, curves: list[TrackCurve], start: tuple, inliers, *, model: str, threshold: float,
           fix_rho: bool = False, robust: bool = True, measured: Tracks | None = None) -> Refinement | None:
    """Refine from start = (matrix, beta, rho) on the camera-1 samples where `inliers` (one mask
    over the concatenated samples); None when too few samples stay inside camera 2's track curves. A
    cubic spline through a gross outlier rings over its neighbours and biases beta toward whole
    frames: build it from camera 2 without spikes (camsync.tracks.spikes.without_spikes). A linear
    curves with fix_rho=True and robust=False gives the Noguchi-Kato baseline
    (camsync.experiments.baselines). measured: camera 2's samples when the curves smooth them
    (`measured_points`)."""
    problem = _Problem.of(cam1, curves, np.asarray(inliers, bool), model, threshold, fix_rho, robust)
    if problem is None:
        return None
    matrix, beta, rho = start
    fit = problem.solve(np.asarray(matrix, float) / np.linalg.norm(matrix), rho * problem.middle + beta, rho)
    if fit is None:
        return None
    refined, rows, at_middle, rho, converged = fit
    residuals = refined.report.residuals.reshape(len(rows), -1)
    covariance = problem.time_covariance(refined, rows, at_middle, rho, measured)  # of (b_m, rho)
    swap = np.array([[0.0, 1.0], [1.0, 0.0]])  # to (rho, b_m), b_m the mapping at the middle frame
    return Refinement(matrix=refined.matrix, beta=float(at_middle - rho * problem.middle), rho=float(rho),
                      clock_cov=swap @ covariance @ swap, rms=float(np.sqrt(np.mean(residuals**2))),
                      n_points=len(rows), converged=converged, reference_frame=problem.middle)


@dataclass
class _Problem:
    """The refinement's samples about camera 1's middle inlier frame (t = frame - middle), camera
    2's curves, and the loss."""

    x1: np.ndarray
    t: np.ndarray
    track: np.ndarray
    middle: float
    curves: list[TrackCurve]
    model: str
    fix_rho: bool
    loss_scale: float
    threshold_cost: float  # the loss of one residual of one threshold

    @classmethod
    def of(cls, cam1: Tracks, curves, keep: np.ndarray, model: str, threshold: float, fix_rho: bool,
           robust: bool) -> "_Problem | None":
        frames = cam1.frames[keep]
        if len(frames) < cls.min_rows(model):
            return None
        middle = float(np.median(frames))
        # Soft-L1 of scale c at r = c, or least squares.
        threshold_cost = 2 * threshold**2 * (np.sqrt(2) - 1) if robust else threshold**2
        return cls(cam1.points[keep], frames - middle, cam1.track_ids[keep], middle, curves, model, fix_rho,
                   threshold if robust else 0.0, threshold_cost)

    @staticmethod
    def min_rows(model: str) -> int:
        return 2 * (MODEL_PARAMETERS[model] + 2)  # twice the model's parameters and the clock's two

    def linearised(self, matrix, at_middle: float, rho: float, iterations: int):
        """The refiner on the spline linearised at the mapping: (its RefinedModel, the rows inside
        the curves), or None when too few are."""
        j = rho * self.t + at_middle
        u, valid = curve_points(self.curves, self.track, j)
        if valid.sum() < self.min_rows(self.model):
            return None
        rows = np.flatnonzero(valid)
        v = (curve_velocities(self.curves, self.track[rows], j[rows]) if iterations
             else np.zeros((len(rows), 2)))
        refined = refine_core(matrix, 0.0, np.ascontiguousarray(self.x1[rows]), np.ascontiguousarray(u[rows]), v,
                              np.ascontiguousarray(self.t[rows]), self.model,
                              refinement_options(max_iterations=iterations, loss_scale=self.loss_scale,
                                                 refine_rho=not self.fix_rho))
        return refined, rows

    def cost(self, matrix, at_middle: float, rho: float) -> float:
        """The robust cost at a mapping on the spline itself; a sample pushed outside the
        curves cost what a residual of one threshold does (it neither pulls nor helps)."""
        at = self.linearised(matrix, at_middle, rho, 0)
        if at is None:
            return np.inf
        refined, rows = at
        outside = (len(self.t) - len(rows)) * len(refined.report.residuals) / max(len(rows), 1)
        return refined.report.initial_cost + outside * self.threshold_cost

    def solve(self, matrix, at_middle: float, rho: float):
        """Rounds of the refiner, each linearised at the mapping so far: (the last RefinedModel, its
        rows, the mapping at the middle frame, rho, converged), or None when the samples leave the
        curves or a step is not finite."""
        span = float(np.abs(self.t).max())
        converged, refined, rows = False, None, None
        for _ in range(MAX_ROUNDS):
            at = self.linearised(matrix, at_middle, rho, ROUND_ITERATIONS)
            if at is None:
                return None
            refined, rows = at
            step_beta, step_rho = refined.beta, refined.report.rho_step
            if not (np.isfinite(step_beta) and np.isfinite(step_rho) and np.all(np.isfinite(refined.matrix))):
                return None
            matrix = refined.matrix
            # Through a spline of noisy samples the linearisation's steps fall short by a steady
            # factor (the second-order term it drops is large), so the step is stretched while the
            # cost on the spline keeps falling.
            scale, best = 1.0, self.cost(matrix, at_middle + step_beta, rho + step_rho)
            while scale < MAX_STRETCH:
                trial = self.cost(matrix, at_middle + 2 * scale * step_beta, rho + 2 * scale * step_rho)
                if not trial < best:
                    break
                scale, best = 2 * scale, trial
            at_middle, rho = at_middle + scale * step_beta, rho + scale * step_rho
            if scale * (abs(step_beta) + abs(step_rho) * span) < CONVERGED_FRAMES:
                converged = True
                break
        return refined, rows, at_middle, rho, converged

    def time_covariance(self, refined, rows, at_middle: float, rho: float, measured: Tracks | None) -> np.ndarray:
        """The covariance of (the mapping at the middle frame, rho) at the optimum: the refiner's
        (J^T W J)^-1 times the residual variance, judged on camera 2's measured samples when given
        (the smoothed curves keep only the noise's slow part, which is the part that moves
        beta, so its residuals understate what beta's error is made of: 1.5 times over repeated
        noise on slow motion)."""
        noise, noise_rows = refined.report.residuals.reshape(len(rows), -1), rows
        if measured is not None:
            y, near = measured_points(measured, self.curves, self.track, rho * self.t + at_middle)
            near = np.flatnonzero(near)
            if len(near) >= self.min_rows(self.model):
                noise_rows = near
                noise = refine_core(refined.matrix, 0.0, np.ascontiguousarray(self.x1[near]), y[near],
                                    np.zeros((len(near), 2)), np.ascontiguousarray(self.t[near]), self.model,
                                    refinement_options(max_iterations=0, loss_scale=self.loss_scale)
                                    ).report.residuals.reshape(len(near), -1)
        dof = max(noise.size - MODEL_PARAMETERS[self.model] - (1 if self.fix_rho else 2), 1)
        # Neighbouring samples share camera 2's spline (and any slow drift of the detections): their
        # residuals are correlated, which leaves fewer independent samples than rows. The variance
        # of a mean of AR(1) residuals grows by (1 + c) / (1 - c).
        c = residual_correlation(noise, self.track[noise_rows])
        sigma2 = float((noise**2).sum()) / dof * (1 + c) / (1 - c) * RESIDUAL_REDUNDANCY[self.model]
        return refined.report.time_information_inverse * sigma2


def refine_mapping(pair, matrix, beta: float, rho: float, *, model: str, threshold: float, error: str,
                   rounds: int = 4, nominal_rho: float | None = None) -> Refinement | None:
    """refine on the samples of a PreparedPair within GATHER_THRESHOLDS thresholds, then gather
    them again at the refined mapping and repeat while the inliers grow (a better rho brings back
    the ends of the overlap). Gathering wider than the threshold keeps the samples that a small
    error in beta pushes out, which are the very ones that tell beta; the robust loss tames the
    rest. The inliers are counted on the refinement's own curves (pair.spline). A nominal_rho
    joins as a measurement of rho (`with_nominal_rho`)."""
    cam1, curves = pair.cam1, pair.spline

    def inliers(matrix, beta, rho, scale=1.0):
        return inlier_mask(cam1, curves, matrix, beta, rho, scale * threshold, error)

    count = inliers(matrix, beta, rho).sum()
    mask, best = inliers(matrix, beta, rho, GATHER_THRESHOLDS), None
    for _ in range(rounds):
        r = refine(cam1, curves, (matrix, beta, rho), mask, model=model, threshold=threshold, measured=pair.cam2)
        if r is None or abs(r.rho / rho - 1) > MAX_RELATIVE_CHANGE:  # clocks do not drift that much
            break
        grown = inliers(r.matrix, r.beta, r.rho).sum()
        if grown < 0.98 * count:
            break
        best, matrix, beta, rho = r, r.matrix, r.beta, r.rho
        if grown <= 1.01 * count:
            break
        count, mask = grown, inliers(matrix, beta, rho, GATHER_THRESHOLDS)
    if best is None or nominal_rho is None:
        return best
    # The refit's own covariance is not kept (with_nominal_rho keeps the updated one), so it needs
    # no measured samples.
    return with_nominal_rho(best, nominal_rho, lambda r: refine(
        cam1, curves, (best.matrix, r.beta, r.rho), inliers(best.matrix, r.beta, r.rho, GATHER_THRESHOLDS),
        model=model, threshold=threshold, fix_rho=True))


def with_nominal_rho(r: Refinement, nominal: float, refit) -> Refinement:
    """The refinement with the nominal rho as a measurement of standard error NOMINAL_RHO_STD *
    nominal: (rho, beta) and their covariance updated as a Kalman filter does (the refinement's
    cost is quadratic in them near its optimum), then the model refitted at the updated rho by
    refit(r) (a refinement with rho fixed, whose beta is the cost's optimum there: the updated beta
    to first order). r as it is when the nominal changes it too little, or the refit fails."""
    c = r.clock_cov
    if not np.all(np.isfinite(c)):
        return r
    gain = c[:, 0] / (c[0, 0] + (NOMINAL_RHO_STD * nominal) ** 2)
    if gain[0] < MIN_NOMINAL_GAIN:
        return r
    update = gain * (nominal - r.rho)  # of (rho, k(reference_frame))
    moved = Refinement(r.matrix, r.beta + update[1] - update[0] * r.reference_frame, r.rho + update[0],
                       c - np.outer(gain, c[0]), r.rms, r.n_points, r.converged, r.reference_frame)
    fixed = refit(moved)
    if fixed is None:
        return r
    return Refinement(fixed.matrix, fixed.beta, moved.rho, moved.clock_cov, fixed.rms, fixed.n_points, fixed.converged,
                      moved.reference_frame)
