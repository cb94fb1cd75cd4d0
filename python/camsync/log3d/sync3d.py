"""camsync.synchronize_3d: a camera's clock and pose against a timestamped 3D trajectory.

Stages: prepare (the camera's samples undistorted, as one track, on clock frames for timed
tracks; the trajectory's spline) -> prior (camsync.log3d.prior3d: every shift at every candidate time
scale, by FFT) -> candidates (a RANSAC of p_beta_6pt at each of the best shifts, in the C++ core)
-> refine (camsync.log3d.pose: Levenberg-Marquardt over pose, focal length, rho and beta) -> assess ->
Sync3DResult (camsync.log3d.result3d).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..assess import (
    MIN_CORRESPONDENCES,
    MIN_OVERLAP_SHARE,
    MIN_TRAJECTORY_SPREAD,
    inlier_ratio_reasons,
    line_reasons_3d,
    overlap_reasons,
    runner_up_reasons,
    time_reasons,
)
from ..fields import with_keywords
from ..geometry.camera import Camera
from ..native import ransac_camera, ransac_options
from ..phases import phase
from ..tracks.clock import Clock, on_clock
from ..tracks.container import Tracks
from ..validate import SEED_LIMIT
from .options import Sync3DOptions, resolved_3d
from .pose import CameraPose, PoseFit, pose_from_projection, refine_pose, solved_pose
from .prior3d import TrajectoryPrior
from .result3d import Candidate3D, Sync3DResult
from .trajectory3d import Trajectory3D

# Log rates (units of its time per second) tried when neither rho nor log_rate is given: sample
# numbers of 1 Hz to 1 kHz receivers, seconds (1), milli-, micro- and nanoseconds.
LOG_RATES = (1.0, 2.0, 4.0, 5.0, 8.0, 10.0, 12.5, 15.0, 16.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0, 100.0, 120.0,
             200.0, 250.0, 400.0, 500.0, 1000.0, 1e6, 1e9)
# Camera rates tried with them when the camera's frame rate is not known either.
CAMERA_RATES = (24.0, 25.0, 30.0, 50.0, 60.0, 120.0)
MIN_OVERLAP = 100  # camera frames where a candidate shift must meet the trajectory (and MIN_OVERLAP_SHARE)
SCREEN_STEP = 4  # camera frames between the prior's grid points when many rhos are screened
SCREEN_RHOS = 2  # the best rhos of the screening by each score, scored again at full resolution
PEAKS = 2  # shifts per score per rho given to RANSAC
RANSAC_POINTS = 4000  # a candidate's RANSAC runs on this many evenly spaced samples at most
SEPARATION = 2.0  # seconds of log time between candidates (and the runner-up's distance)
MAX_ITERATIONS = 1000  # per candidate: 98 % to draw one clean sample at 40 % inliers
REFINED = 2  # candidates refined before the best is chosen
TIME_PIXELS = 4.0  # thresholds of image motion between beta and the time contrast's shifts


@dataclass
class Prepared:
    """The camera's samples (rows [frame, x, y], undistorted, clock frames for timed tracks), the
    trajectory, and the camera's frame rate (None: unknown)."""

    rows: np.ndarray
    trajectory: Trajectory3D
    fps: float | None
    clock: Clock | None


def synchronize_3d(tracks, trajectory, *, camera: Camera | None = None, rho: float | None = None,
                   log_rate: float | None = None, fps: float | None = None, resolution=None,
                   threshold: float | None = None, seed: int | None = None, max_gap: float | None = None,
                   options: Sync3DOptions | None = None, progress=None) -> Sync3DResult:
    """The clock mapping and pose of a camera against a 3D trajectory of the object it films.

    Parameters
    ----------
    tracks : camsync.Tracks, (n, 3) array of rows [frame, x, y], or a list of such arrays
        The object's image samples (several tracks: pieces of the one object's track). With times
        (camsync.video.track), frames are clock frames of the camera (camsync.tracks.clock).
    trajectory : camsync.Trajectory3D, a file's path, or an (m, 4) array of rows [sample, x, y, z]
        The object's 3D path on its own clock ((m, 3): rows [x, y, z] at samples 0, 1, 2, ...).
    camera : camsync.Camera, optional
        Calibration: points are undistorted, K is kept and only the pose refined. None: the focal
        length is estimated too (square pixels, principal point at the centre of `resolution`, or
        where the DLT puts it).
    rho, log_rate, fps
        The time scale rho (log units per camera frame) if known; else log_rate (log units per second)
        with the camera's fps (default: camera.fps, or the clock of timed tracks); else the common
        log rates (LOG_RATES) are tried, with CAMERA_RATES when fps is unknown too.
    threshold : float, optional
        Reprojection inlier threshold in pixels (default camsync.log3d.options.THRESHOLD).
    seed : int, optional
        Random seed of the RANSACs (None draws one, kept in the result).
    max_gap : float, optional
        The longest gap of the trajectory's samples interpolated across (default: 3 median steps).
    options : camsync.Sync3DOptions, optional
        The same options as one object (camsync.log3d.options); a keyword given here wins over
        its field.

    Returns
    -------
    Sync3DResult
        Camera frame i is the trajectory's time k = rho * i + beta; pose (R, t, K), standard
        errors, reliable and reasons.

    Raises
    ------
    ValueError
        On bad tracks, trajectories or arguments. Degenerate data gives reliable=False instead.
    """
    o = resolved_3d(with_keywords(Sync3DOptions, options, rho=rho, log_rate=log_rate, fps=fps, resolution=resolution,
                                  threshold=threshold, seed=seed, max_gap=max_gap))
    threshold, seed = o.threshold, o.seed
    prepared = prepare_3d(tracks, trajectory, camera, o.fps, o.max_gap)
    resolution = camera.resolution if o.resolution is None and camera is not None else o.resolution
    # The picture's centre, pixel centres at integers.
    principal_point = None if resolution is None else tuple(0.5 * (np.array(resolution, dtype=float)[:2] - 1))
    rhos = candidate_rhos(o.rho, o.log_rate, prepared.fps)
    with phase("shift prior", lambda: f"{len(rhos)} time scale(s), {len(shifts)} candidate shifts"):
        # A short stretch of a smooth path fits almost any camera: a shift must meet a share of
        # the recording.
        prior = TrajectoryPrior(prepared.rows, prepared.trajectory, MIN_OVERLAP, MIN_OVERLAP_SHARE)
        shifts = prior_shifts(prior, rhos, prepared, progress)
    K = None if camera is None else camera.K
    with phase("RANSACs of the candidates", lambda: f"best support {candidates[0].support if candidates else 0}"):
        candidates = [fit_candidate(prepared, r, b, K, principal_point, threshold, seed + n)
                      for n, (r, b) in enumerate(shifts)]
        candidates.sort(key=lambda c: -c.support)
    options = dict(threshold=threshold, seed=seed, rho=o.rho, log_rate=o.log_rate, fps=prepared.fps,
                   calibrated=camera is not None, max_gap=prepared.trajectory.max_gap)
    if not candidates or candidates[0].pose is None:
        return Sync3DResult.failed(prepared, candidates, options, _no_fit_reason(prepared.trajectory))
    with phase("refine", lambda: f"rho {fit.rho:.8g}, beta {fit.beta:+.4f}, {int(fit.inliers.sum())} inliers"):
        fit, candidates = refined_best(prepared, candidates, threshold, free_focal=camera is None)
    with phase("assess", lambda: "reliable" if not reasons else "; ".join(reasons)):
        reasons = assess_3d(prepared, fit, candidates, threshold)
    return Sync3DResult.of(prepared, fit, candidates, options, reasons)


def prepare_3d(tracks, trajectory, camera: Camera | None, fps: float | None, max_gap: float | None) -> Prepared:
    """The camera's samples as one track sorted by frame, undistorted, on clock frames when timed."""
    tracks = Tracks.coerce(tracks, "tracks")
    trajectory = Trajectory3D.coerce(trajectory)
    if max_gap is not None:
        trajectory = Trajectory3D(trajectory.samples, trajectory.points, trajectory.name, max_gap)
    if fps is None and camera is not None:
        fps = camera.fps
    clock = None
    if tracks.timed:
        clock = Clock.of(tracks, fps)
        tracks, fps = on_clock(tracks, clock), clock.fps
    if camera is not None:
        tracks = camera.undistort(tracks)
    rows = np.concatenate(list(tracks))
    rows = rows[np.argsort(rows[:, 0], kind="stable")]
    return Prepared(rows, trajectory, fps, clock)


def candidate_rhos(rho: float | None, log_rate: float | None, fps: float | None) -> list[float]:
    """The time scales to try: rho; log_rate / fps; the log rates over fps; over the camera rates too."""
    if rho is not None:
        return [rho]
    rates = [log_rate] if log_rate is not None else LOG_RATES
    fpses = [fps] if fps is not None else CAMERA_RATES
    values = sorted({round(r / f, 12) for r in rates for f in fpses})
    return values


def prior_shifts(prior: TrajectoryPrior, rhos: list[float], prepared: Prepared, progress) -> list[tuple[float, float]]:
    """(rho, beta) of the prior's best peaks: every rho screened on a coarse grid when there are
    several, the SCREEN_RHOS best by each score scored again in full; PEAKS per score per rho."""
    step = SCREEN_STEP if len(rhos) > SCREEN_RHOS else 1
    screened = []
    for n, r in enumerate(rhos):
        scores = prior.scores(r, step)
        if scores is not None:
            screened.append(scores)
        if progress is not None:
            progress(n + 1, len(rhos))
    # A clock a little off its nominal rate blurs the geometric score's valley more than the
    # speed correlation's peak: the best rhos of either.
    best = {s.rho: s for which in (0, 1) for s in sorted(screened, key=lambda s: -s.best[which])[:SCREEN_RHOS]}
    out = []
    for r, scores in best.items():
        if step != 1:
            scores = prior.scores(r, 1) or scores
        separation = SEPARATION * _log_per_second(r, prepared.fps)
        for score in (scores.geometric, scores.speed):
            out += [(r, float(scores.beta[k])) for k in scores.peaks(score, separation, PEAKS)]
    return list(dict.fromkeys(out))


def _log_per_second(rho: float, fps: float | None) -> float:
    return rho * (fps if fps is not None else 30.0)


def correspondences(prepared: Prepared, rho: float, beta: float):
    """The samples whose time k = rho * i + beta lies inside the trajectory: their indices, image
    points, and the trajectory's points and velocities there."""
    k = rho * prepared.rows[:, 0] + beta
    X, ok = prepared.trajectory.position(k)
    V = prepared.trajectory.velocity(k)
    index = np.flatnonzero(ok)
    return index, np.ascontiguousarray(prepared.rows[index, 1:3]), np.ascontiguousarray(X[index]), \
        np.ascontiguousarray(V[index])


def fit_candidate(prepared: Prepared, rho: float, beta: float, K, principal_point, threshold: float,
                  seed: int) -> Candidate3D:
    """A RANSAC of p_beta_6pt at (rho, beta): the shift corrected, the pose, the support."""
    index, x, X, V = correspondences(prepared, rho, beta)
    if len(index) < MIN_CORRESPONDENCES:
        return Candidate3D(rho, beta, 0, len(index), None)
    subset = np.linspace(0, len(index) - 1, min(len(index), RANSAC_POINTS)).astype(int)
    found = ransac_camera(x[subset], X[subset], V[subset],
                          ransac_options(threshold=threshold, max_iterations=MAX_ITERATIONS, seed=seed % SEED_LIMIT))
    if found.camera is None:
        return Candidate3D(rho, beta, 0, len(index), None)
    shift = found.shift
    pose = pose_from_projection(found.camera, K, principal_point)
    if pose is None:
        return Candidate3D(rho, beta, 0, len(index), None)
    inliers = _reprojected(pose, X + shift * V, x, threshold)
    if K is not None and inliers.sum() >= 6:
        pose = solved_pose(x[inliers], X[inliers] + shift * V[inliers], K, pose)
        inliers = _reprojected(pose, X + shift * V, x, threshold)
    return Candidate3D(rho, float(beta + shift), int(inliers.sum()), len(index), pose)


def _reprojected(pose: CameraPose, X: np.ndarray, x: np.ndarray, threshold: float) -> np.ndarray:
    """Which points X project within threshold of x, in front of the camera."""
    u, front = pose.project(X)
    return front & (np.linalg.norm(u - x, axis=1) < threshold)


def refined_best(prepared: Prepared, candidates: list[Candidate3D], threshold: float, free_focal: bool):
    """The best of the REFINED candidates of most support (distinct shifts) after refinement, and
    the candidates with the refined ones' support updated: a clock a little off its nominal rate
    fits only part of the samples before rho is refined."""
    fits = []
    for candidate in _distinct(candidates, prepared)[:REFINED]:
        if candidate.pose is None:
            continue
        fit = refine_pose(prepared.rows[:, 0], prepared.rows[:, 1:3], prepared.trajectory, candidate.pose,
                          candidate.rho, candidate.beta, threshold=threshold, free_focal=free_focal)
        fits.append(fit)
        candidate.rho, candidate.beta, candidate.support = fit.rho, fit.beta, int(fit.inliers.sum())
    candidates = sorted(candidates, key=lambda c: -c.support)
    return max(fits, key=lambda f: f.inliers.sum()), candidates


def _distinct(candidates: list[Candidate3D], prepared: Prepared) -> list[Candidate3D]:
    """The candidates, best first, without those near a better one."""
    kept: list[Candidate3D] = []
    for c in candidates:
        if not any(_near(c, k, prepared) for k in kept):
            kept.append(c)
    return kept


def _near(a: Candidate3D, b: Candidate3D, prepared: Prepared) -> bool:
    """The same mapping within SEPARATION seconds over the camera's samples."""
    frames = prepared.rows[[0, -1], 0]
    separation = SEPARATION * _log_per_second(a.rho, prepared.fps)
    return bool(np.all(np.abs((a.rho - b.rho) * frames + a.beta - b.beta) < separation))


def assess_3d(prepared: Prepared, fit: PoseFit, candidates: list[Candidate3D], threshold: float) -> list[str]:
    """Every reliability rule of a camera against a trajectory, each with its reason."""
    index, x, X, V = correspondences(prepared, fit.rho, fit.beta)
    n_inliers, overlap = int(fit.inliers.sum()), len(index)
    if n_inliers < MIN_CORRESPONDENCES:
        return [f"too few inliers: {n_inliers} (need {MIN_CORRESPONDENCES})"]
    best = Candidate3D(fit.rho, fit.beta, n_inliers, overlap, fit.pose)
    runner_up = max((c.support for c in candidates if not _near(c, best, prepared)), default=0)
    spread = _spread(prepared.trajectory.position(fit.rho * prepared.rows[fit.inliers, 0] + fit.beta)[0])
    return (overlap_reasons(overlap, overlap / len(prepared.rows)) + inlier_ratio_reasons(n_inliers / max(overlap, 1))
            + runner_up_reasons(n_inliers, runner_up) + line_reasons_3d(spread) + _time_reasons(prepared, fit, threshold))


def _no_fit_reason(trajectory: Trajectory3D) -> str:
    """Why no candidate fits a camera: a trajectory with no depth, or no agreement anywhere."""
    spread = np.linalg.svd(trajectory.points - trajectory.points.mean(axis=0), compute_uv=False)
    if spread[0] == 0 or spread[2] < MIN_TRAJECTORY_SPREAD * spread[0]:
        return "no candidate shift fits a camera: the trajectory lies in a plane or on a line (the 6-point camera needs depth)"
    return "no candidate shift fits a camera"


def _spread(points: np.ndarray) -> float:
    """The second principal spread of 3D points over the first (0 for fewer than 3)."""
    if len(points) < 3:
        return 0.0
    s = np.linalg.svd(points - points.mean(axis=0), compute_uv=False)
    return float(s[1] / s[0]) if s[0] > 0 else 0.0


def _time_reasons(prepared: Prepared, fit: PoseFit, threshold: float) -> list[str]:
    """The inliers at beta against those at beta +- delta, delta the log time in which the image
    moves TIME_PIXELS thresholds (median over the inliers), the pose fixed."""
    rows = prepared.rows[fit.inliers]
    k = fit.rho * rows[:, 0] + fit.beta
    step = 0.5 * prepared.trajectory.step
    ahead, ok = prepared.trajectory.position(k + step)
    here, _ = prepared.trajectory.position(k)
    image_speed = np.linalg.norm(fit.pose.project(ahead)[0] - fit.pose.project(here)[0], axis=1)[ok] / step
    speed = float(np.median(image_speed)) if len(image_speed) else 0.0
    if not speed > 0:
        return ["time does not matter: the object does not move in the image"]
    delta = TIME_PIXELS * threshold / speed
    inliers = int(fit.inliers.sum())
    shifted = max(_inliers_at(prepared, fit.pose, fit.rho, fit.beta + s * delta, threshold) for s in (-1, 1))
    return time_reasons(inliers, shifted, f"{delta:.2f} log units away")


def _inliers_at(prepared: Prepared, pose: CameraPose, rho: float, beta: float, threshold: float) -> int:
    X, ok = prepared.trajectory.position(rho * prepared.rows[:, 0] + beta)
    return int((ok & _reprojected(pose, X, prepared.rows[:, 1:3], threshold)).sum())
