"""The high-level API: camsync.synchronize, as stages.

(match="auto": the tracks matched across the cameras first, camsync.pair.matching) -> prepare
(options validated once, tracks undistorted and cleaned, camera 2's track curves built:
camsync.pair.options, camsync.pair.prepare) -> estimate (the strategy of the method:
camsync.pair.search's GlobalSearch or camsync.pair.iterative's Walk) -> refine (the same
strategy) -> assess (every reliability rule: camsync.assess) -> SyncResult (camsync.pair.result).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..assess import assess, caveat_reasons
from ..fields import with_keywords
from ..geometry.camera import Camera
from ..phases import phase
from ..tracks.clock import moved_clock_cov, on_clock, pair_clocks
from ..tracks.container import Tracks
from .aliases import find_aliases
from .iterative import Walk
from .matching import Matching, candidate_pairs, match_tracks, matched_tracks, rematch, resolve_match
from .model_choice import choose_model
from .options import SyncOptions, given_fps, resolved
from .prepare import prepare
from .result import SyncResult
from .search import GlobalSearch

STRATEGIES = {"auto": GlobalSearch, "iterative": Walk}


def synchronize(cam1, cam2, *, model: str | None = None, rho: float | None = None, method: str | None = None,
                camera1: Camera | None = None, camera2: Camera | None = None, threshold: float | None = None,
                seed: int | None = None, fps1: float | None = None, fps2: float | None = None,
                match: str | None = None, options: SyncOptions | None = None, progress=None) -> SyncResult:
    """Time shift, time scale and the model F or H between two cameras from their tracks.

    Parameters
    ----------
    cam1, cam2 : camsync.Tracks, (n, 3) array of rows [frame, x, y], or a list of such arrays
        With match="given", track k of both cameras sees the same point. Camera 1's frame i is camera 2's frame
        j = rho * i + beta. When both Tracks carry times (camsync.video.track gives them), the
        pair is synchronized in time, on clock frames (camsync.tracks.clock): the result's
        offset_seconds and rate relate the clocks about the reference instant (result.reference),
        t2 = time2 + rate * (t1 - time1) with offset_seconds = time2 - time1, exactly for a
        variable frame rate too.
    model : "F", "H" or "auto", optional
        A fundamental matrix (general scene) or a homography (a plane, a distant scene, or one
        centre: a camera turned or zoomed about it); "auto" (default options.model, "auto") fits
        F and chooses H where a homography explains nearly all of F's inliers, or where only H
        gives a reliable answer: result.model is the choice, result.model_reason says why.
    rho : float, optional
        The nominal time scale fps2 / fps1 (default: from fps1 and fps2; none known: the common
        frame-rate ratios are searched, method="auto").
    method : "auto" or "iterative", optional
        "auto" (the default): a global search over every shift with enough overlap, the time
        scale refined from local shifts, then (options.refine) Levenberg-Marquardt over (model,
        beta, rho) on a spline through camera 2's smoothed samples, a given rho weighing in as a
        measurement good to 0.1 %, giving beta_std and rho_std (and mapping_std(i)).
        "iterative": the paper's Algorithm 1 from options.walk.beta0 at a fixed rho (default 1),
        then (options.refine) one more RANSAC with local optimisation linearised at the estimate.
    camera1, camera2 : camsync.Camera, optional
        Points are undistorted with their K and distortion; their fps stand in for fps1, fps2.
    threshold : float, optional
        Inlier threshold in pixels (default 2 for F's Sampson error, 4 for H's transfer error).
    seed : int, optional
        Random seed in [0, 2**64); None draws one, kept in result.seed (same seed, same result).
    fps1, fps2 : float, optional
        The cameras' frame rates (default: the cameras', or the clocks of timed tracks).
    match : "given", "auto" or None
        "given": track k of camera 1 sees the same point as track k of camera 2. "auto": which
        tracks see the same object is found from geometry and time (camsync.pair.matching), with the
        mapping; result.matching lists the matches and the unmatched tracks. None: "auto" for
        different numbers of tracks and for tracks with times (videos), else "given".
    options : camsync.SyncOptions, optional
        Every other option (the walk's, the search's, camera 2's interpolation, the error
        function, the solver, refine): camsync.pair.options. A keyword given here wins over the
        same field of options.
    progress : callable, optional
        Called as progress(done, total) while the search or the walk runs.

    Returns
    -------
    SyncResult
        beta, rho (with beta_std, rho_std), the matrix, reliable and reasons, the options, seed
        and version, and the prepared pair it was computed from.

    Raises
    ------
    ValueError
        On bad tracks or arguments (wrong shapes, non-finite values, unknown names, numbers out of
        range). Degenerate data gives a result with reliable=False instead.
    """
    cam1, cam2 = Tracks.coerce(cam1, "cam1"), Tracks.coerce(cam2, "cam2")
    options = with_keywords(SyncOptions, options, model=model, rho=rho, method=method, threshold=threshold, seed=seed,
                            fps1=fps1, fps2=fps2)
    if options.model == "auto":
        return choose_model(lambda chosen: synchronize(cam1, cam2, camera1=camera1, camera2=camera2, match=match,
                                                       options=chosen, progress=progress), options)
    clocks = pair_clocks(cam1, cam2, given_fps(options.fps1, camera1), given_fps(options.fps2, camera2))
    if clocks is not None:
        cam1, cam2 = on_clock(cam1, clocks[0]), on_clock(cam2, clocks[1])
        options = replace(options, fps1=clocks[0].fps, fps2=clocks[1].fps)
    options = resolved(options, camera1, camera2)
    run = _Run(options, camera1, camera2, clocks, progress, caveat_reasons(cam1, cam2))
    if resolve_match(match, cam1, cam2) == "given" or len(cam1) == len(cam2) == 1:
        return run(*Tracks.coerce_pair(cam1, cam2))
    return _matched(run, cam1, cam2)


def _matched(run: "_Run", cam1: Tracks, cam2: Tracks) -> SyncResult:
    """match="auto": the matching of the best hypothesis, the pipeline on its track pairs, and once
    more where the refined estimate matches other pairs."""
    seen1, seen2 = (c.undistort(t) if c is not None else t for c, t in ((run.camera1, cam1), (run.camera2, cam2)))
    matching, pairs = match_tracks(seen1, seen2, run.options, run.progress)
    # No matched pair: the longest pair's result, which the rematch may still support.
    result = run(*matched_tracks(cam1, cam2, pairs or candidate_pairs(cam1, cam2, 1)), matching)
    if result.matrix is None:
        return result
    rematched, new_pairs = rematch(seen1, seen2, matching, result, run.options)
    if new_pairs and set(new_pairs) != set(pairs):
        result = run(*matched_tracks(cam1, cam2, new_pairs), rematched)
        rematched = rematch(seen1, seen2, matching, result, run.options)[0]
    result.matching = rematched
    return result


def inlier_or_all(frames: np.ndarray, inliers: np.ndarray) -> np.ndarray:
    """The frames of the inliers, or all of them when there is none."""
    return frames[inliers] if np.any(inliers) else frames


def reference_frame(frames, inliers) -> float:
    """The reference instant of a result: the median of camera 1's inlier frames (of all its frames
    without inliers), inside the data wherever frame 0 is."""
    chosen = inlier_or_all(frames, inliers)
    return float(np.median(chosen)) if len(chosen) else 0.0


class _Run:
    """The stages for matched tracks: prepare, estimate, refine, assess, SyncResult."""

    def __init__(self, options, camera1, camera2, clocks, progress, caveats=()):
        self.options, self.camera1, self.camera2 = options, camera1, camera2
        self.clocks, self.progress, self.caveats = clocks, progress, caveats

    def __call__(self, cam1: Tracks, cam2: Tracks, matching: Matching | None = None) -> SyncResult:
        from .. import __version__

        options = self.options
        with phase("prepare", lambda: f"{pair.cam1.n_samples} and {pair.cam2.n_samples} samples"):
            pair = prepare(cam1, cam2, options, self.camera1, self.camera2)
        solution, details, assessment = self._stages(pair, options, matching)
        if not assessment.reliable and getattr(details, "from_prior", False):
            # The prior's few peaks can miss the right shift and still look clear to the search;
            # the rules at the estimate see it first. Then the fallback on more of its peaks decides.
            spent, prior = solution.n_ransac, details.prior
            fallback = replace(options, search=replace(options.search, prior_peaks=0))
            solution, details, assessment = self._stages(pair, fallback, matching)
            solution.n_ransac += spent
            details.prior = prior  # for the report
        reference = reference_frame(pair.cam1.frames, assessment.inliers)
        return SyncResult(beta=float(solution.beta), rho=float(solution.rho), model=options.model,
                          matrix=solution.matrix, n_ransac=solution.n_ransac, assessment=assessment,
                          options=options, pair=pair, version=__version__, clocks=self.clocks,
                          clock_cov=moved_clock_cov(solution.clock_cov, solution.reference_frame, reference),
                          reference_frame=reference,
                          runner_up_contrast=solution.runner_up_contrast,
                          search=details if options.method == "auto" else None,
                          trace=details.trace if options.method == "iterative" else [], matching=matching)

    def _stages(self, pair, options, matching):
        """estimate, refine and assess: (Solution, the strategy's details, Assessment)."""
        strategy = STRATEGIES[options.method](pair, options)
        with phase("search" if options.method == "auto" else "walk",
                   lambda: f"beta {solution.beta:+.3f}, rho {solution.rho:.6f}, {solution.n_ransac} RANSACs"):
            solution, details = strategy.estimate(self.progress)
        if options.refine:
            with phase("refine", lambda: f"beta {solution.beta:+.3f} +- {solution.beta_std:.3g}"):
                solution = strategy.refine(solution)
        with phase("aliases", lambda: f"{len(aliases)} other shift(s) a period proposes"):
            aliases = find_aliases(pair, solution, options)
        with phase("assess", lambda: "reliable" if assessment.reliable else "; ".join(assessment.reasons)):
            assessment = assess(pair, solution, options, matching, aliases, self.caveats)
        return solution, details, assessment
