"""A pair's report, DIR/report.html with PNG figures beside it (opens offline).

A banner when the result is unreliable, the summary and where it came from (input files with
their hashes, calibrations, the command, run time), both trajectories before and after sync (H:
camera 1 mapped into camera 2; F: epipolar lines with the synced points on them), the evidence
near the optimum (inliers and robust cost against the shift, sub-frame steps), the score over the
search's candidate shifts, the local shift along the recording against the fitted mapping, the
walk's trace (method="iterative", as the paper's Fig. 7), the residual histogram with the
threshold, the inlier ratio over time, and the residuals over time before and after sync.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from ..geometry.models import errors
from ..geometry.timescale import local_optima
from ..outputs import atomic_write_text
from ..tracks.curve import curve_points
from .page import html_page, save_figure
from .pair_table import summary_rows
from .video import CAPTIONS as VIDEO_CAPTIONS
from .video import figure_stills, player_html

# Every file a report writes into its folder (the CLI refuses a folder where one is an input).
REPORT_FILES = ("report.html", "trajectories.png", "search.png", "optimum.png", "local_shift.png", "before_after.png",
                "trace.png", "residuals.png", "matches.png", "timeline.png", "graph.png", "tracks.png", "activity.png",
                "projected.png", "reprojection.png", "clock.png", "stills.png")
# How to read each figure, under it on the page.
CAPTIONS = {
    "trajectories.png": "Both cameras' samples before and after the sync, coloured by time on camera 1's clock. "
                        "With H camera 1's samples mapped into camera 2 should lie on camera 2's; with F each of "
                        "camera 2's synced points should lie on the epipolar line of camera 1's point.",
    "matches.png": "Which track of camera 1 sees which of camera 2 (match auto): matched tracks share a colour, "
                   "unmatched ones are grey.",
    "optimum.png": "The evidence near the answer, the model fixed: inliers (higher is better) and the robust cost "
                   "(lower is better) against the shift, in frames of camera 2. One sharp optimum at 0 is what "
                   "the answer rests on; a flat top or a second peak means time is poorly determined.",
    "search.png": "The global search: every candidate shift's score and the shift prior. The answer should stand "
                  "far above the runner-up (their ratio is the runner-up contrast in the table).",
    "local_shift.png": "The best shift in windows along the recording against the fitted mapping (0). Points "
                       "scattered about 0 mean one straight mapping fits throughout; a slope or a bend means "
                       "drift, a wrong rate or a variable frame rate.",
    "trace.png": "The walk of method iterative (the paper's Algorithm 1): each step's shift and its inliers.",
    "residuals.png": "The inliers' residuals in pixels (histogram) against the inlier threshold, and the inlier "
                     "ratio over time: it should stay high wherever both cameras see the object.",
    "before_after.png": "The median residual over time without the shift (camera 2 at its own frame numbers) and "
                        "with it: lower is better, and the sync should bring it down everywhere.",
}
NEAR = 5.0  # frames of camera 2 on each side of beta in the evidence near the optimum
NEAR_STEP = 0.05


def _synced(result):
    """Camera-1 frames and points, camera 2 at rho * i + beta (the trajectory the estimate saw),
    and where camera 2 has a point."""
    cam1, frames = result.pair.cam1, result.pair.cam1.frames
    x2, valid = curve_points(result.pair.curves, cam1.track_ids, result.mapping(frames))
    return frames, cam1.points, x2, valid


def figure_trajectories(result, out) -> str:
    cam1, cam2 = result.pair.cam1, result.pair.cam2
    frames1, x1 = cam1.frames, cam1.points
    frames2, x2 = cam2.frames, cam2.points
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    # Colour by time on camera 1's clock: camera 2's frame j is camera 1's (j - beta) / rho.
    t2 = (frames2 - result.beta) / result.rho
    lo, hi = min(frames1.min(), t2.min()), max(frames1.max(), t2.max())
    for ax, points, t, title in ((axes[0], x1, frames1, "camera 1"), (axes[1], x2, t2, "camera 2")):
        sc = ax.scatter(points[:, 0], points[:, 1], c=t, s=2, cmap="viridis", vmin=lo, vmax=hi)
        ax.set_title(f"{title} (colour: camera-1 frame after sync)")
        ax.invert_yaxis()
        ax.set_aspect("equal", adjustable="datalim")
    fig.colorbar(sc, ax=axes[1], label="camera-1 frame")
    pixels = "undistorted px" if result.pair.camera1 is not None or result.pair.camera2 is not None else "px"
    for ax in axes:
        ax.set_xlabel(f"x, {pixels}")
        ax.set_ylabel(f"y, {pixels}")
    ax = axes[2]
    frames, p1, p2, valid = _synced(result)
    if result.matrix is None or not valid.any():
        ax.text(0.5, 0.5, "no model", ha="center", va="center", transform=ax.transAxes)
    elif result.model == "H":
        mapped = np.column_stack([p1, np.ones(len(p1))]) @ result.matrix.T
        mapped = mapped[:, :2] / mapped[:, 2:]
        ax.plot(p2[valid, 0], p2[valid, 1], ".", ms=2, color="0.6", label="camera 2 at the synced frames")
        ax.scatter(mapped[valid, 0], mapped[valid, 1], c=frames[valid], s=2, cmap="viridis", label="H x camera 1")
        ax.set_title("camera 1 mapped into camera 2 by H, beside camera 2 at the synced frames")
        ax.legend(loc="best", fontsize=8)
        ax.invert_yaxis()
    else:
        ax.plot(p2[valid, 0], p2[valid, 1], "-", lw=0.5, color="0.7")
        picks = np.flatnonzero(valid & (result.inliers if result.inliers is not None else valid))
        picks = picks[np.linspace(0, len(picks) - 1, min(8, len(picks))).astype(int)] if len(picks) else picks
        width = np.ptp(p2[valid, 0]) or 1.0
        xs = np.linspace(p2[valid, 0].min() - 0.1 * width, p2[valid, 0].max() + 0.1 * width, 2)
        colours = plt.cm.viridis(np.linspace(0, 1, max(len(picks), 1)))
        for k, c in zip(picks, colours):
            a, b, cc = result.matrix @ np.append(p1[k], 1.0)
            if abs(b) > 1e-12:
                ax.plot(xs, -(a * xs + cc) / b, color=c, lw=0.8)
            ax.plot(*p2[k], "o", color=c, ms=5, mec="k")
        ax.set_ylim(p2[valid, 1].max() + 0.1 * width, p2[valid, 1].min() - 0.1 * width)
        ax.set_title("camera 2: epipolar lines of 8 camera-1 points\nand the synced camera-2 points on them")
    return save_figure(fig, out, "trajectories.png")


def figure_search(result, out) -> str | None:
    if not result.scan:
        return None
    search = result.search
    prior = min(search.prior, key=lambda p: abs(p.rho - result.rho), default=None)
    rows = 3 if prior is not None else 1
    fig, axes = plt.subplots(rows, 1, figsize=(10, 2.6 * rows + 1.0), sharex=True, squeeze=False)
    axes = axes[:, 0]
    if prior is not None:
        _plot_prior(axes[0], axes[1], prior, result.beta)
    ax = axes[-1]
    scan = sorted(result.scan, key=lambda c: c.beta0)
    ax.plot([c.beta0 for c in scan], [c.support for c in scan], ".-" if len(scan) > 30 else "o", lw=0.6, ms=3,
            label="round 1: time-dependent inliers (linearised)")
    ax.plot([c.beta for c in search.confirmed], [c.support for c in search.confirmed], "s", color="C1",
            label="round 2: time-dependent inliers")
    ax.axvline(result.beta, color="C3", lw=1, label=f"chosen beta {result.beta:+.2f}")
    ax.set_xlabel("candidate shift (frames of camera 2)")
    ax.set_ylabel("time-dependent inliers")
    where = "the prior's best shifts" if search.from_prior else "every shift"
    ax.set_title(f"RANSACs on {where} (d = {search.d:g}); best / runner-up = {result.runner_up_contrast:.1f}")
    ax.legend(fontsize=8)
    return save_figure(fig, out, "search.png")


PRIOR_BINS = 400  # the prior's curves drawn as their best value in this many bins of shift


def _plot_prior(geometric_ax, speed_ax, prior, beta: float) -> None:
    """The shift prior at one rho, each score's best per bin of shifts: the geometric evidence
    -log10(smallest / second eigenvalue) and the speed correlation's z-score (higher is better)."""
    edges = np.linspace(prior.beta.min(), prior.beta.max() + 1e-9, PRIOR_BINS + 1)
    which = np.clip(np.searchsorted(edges, prior.beta, side="right") - 1, 0, PRIOR_BINS - 1)
    centres = (edges[:-1] + edges[1:]) / 2
    evidence = -np.log10(np.maximum(-prior.geometric, 1e-12))
    for ax, values, colour, label in ((geometric_ax, evidence, "C0", "-log10 eigenvalue ratio"),
                                      (speed_ax, prior.speed, "C2", "speed z-score")):
        best = np.full(PRIOR_BINS, -np.inf)
        np.maximum.at(best, which, np.where(np.isfinite(values), values, -np.inf))
        shown = np.isfinite(best)
        ax.plot(centres[shown], best[shown], lw=0.8, color=colour)
        ax.axvline(beta, color="C3", lw=1)
        ax.set_ylabel(label)
    geometric_ax.set_title(f"shift prior at rho {prior.rho:.6f}, every shift scored before any RANSAC: "
                           f"the epipolar residual (higher: a model fits)")
    speed_ax.set_title("and the correlation of both cameras' image speed (higher: the motion matches)")


def _errors_at(result, j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every camera-1 sample's error (px) with camera 2 at its frames j (one per sample), the
    model fixed, and which samples camera 2 reaches there."""
    p1 = result.pair.cam1.points
    p2, valid = curve_points(result.pair.curves, result.pair.cam1.track_ids, j)
    e = np.full(len(p1), np.inf)
    e[valid] = errors(result.matrix, p1[valid], p2[valid], result.options.error)
    return e, valid


def figure_optimum(result, out) -> str | None:
    """Inliers and robust (MSAC) cost against the shift around beta, the model fixed: a sharp single
    optimum is what the synchronization rests on."""
    if result.matrix is None:
        return None
    threshold = result.options.threshold
    shifts = np.arange(-NEAR, NEAR + NEAR_STEP / 2, NEAR_STEP)
    inliers, cost = [], []
    synced = result.mapping(result.pair.cam1.frames)
    for shift in shifts:
        e, valid = _errors_at(result, synced + shift)
        inliers.append(int((e < threshold).sum()))
        cost.append(float((np.minimum(e[valid], threshold) ** 2).sum() / max(valid.sum(), 1)))
    fig, axes = plt.subplots(1, 2, figsize=(12, 3.6))
    for ax, values, label in ((axes[0], inliers, f"inliers (error < {threshold:g} px)"),
                              (axes[1], cost, "mean min(error, threshold)^2, px^2")):
        ax.plot(result.beta + shifts, values, lw=1.2)
        ax.axvline(result.beta, color="C3", lw=1, label=f"beta {result.beta:+.3f}")
        if np.isfinite(result.beta_std) and result.beta_std > 0:
            ax.axvspan(result.beta - 3 * result.beta_std, result.beta + 3 * result.beta_std, color="C3", alpha=0.15,
                       label=f"+-3 standard errors ({result.beta_std:.3f})")
        ax.set_xlim(result.beta - NEAR, result.beta + NEAR)
        ax.set_xlabel("shift beta (frames of camera 2)")
        ax.set_ylabel(label)
        ax.legend(fontsize=8)
    axes[0].set_title(f"evidence near the optimum, {result.model} fixed (undistorted pixels)")
    axes[1].set_title("robust cost (lower is better)")
    return save_figure(fig, out, "optimum.png")


def figure_local_shift(result, out) -> str | None:
    """The shift that fits best in windows along the overlap, to a fraction of a frame with its
    standard error, against the fitted mapping: drift, a wrong rate or a variable frame rate
    shows as a slope or a bend."""
    if result.matrix is None:
        return None
    centres, offsets, stds, counts = local_optima(result.pair.cam1, result.pair.curves, result.matrix,
                                                  result.beta, result.rho, threshold=result.options.threshold,
                                                  error=result.options.error, max_offset=NEAR)
    if len(centres) < 2:
        return None
    fig, ax = plt.subplots(figsize=(11, 3.6))
    sign = "-" if result.beta < 0 else "+"
    ax.axhline(0.0, color="C3", lw=1, label=f"the fitted mapping j = {result.rho:.6f} i {sign} {abs(result.beta):.3f}")
    ax.errorbar(centres, offsets, yerr=stds, fmt="none", ecolor="C0", elinewidth=1, capsize=3)
    sizes = 15 + 80 * counts / counts.max()
    ax.scatter(centres, offsets, s=sizes, color="C0", zorder=3,
               label=f"best shift in a window, +- its standard error for independent residuals (dot area: inliers, "
                     f"at most {counts.max()})")
    span = max(0.5, 1.3 * float(np.max(np.abs(offsets) + stds)))
    ax.set_ylim(-span, span)
    ax.set_xlabel("camera-1 frame (window centre)")
    ax.set_ylabel("local shift - fitted\n(frames of camera 2)")
    ax.set_title("the shift along the recording")
    ax.legend(fontsize=8, loc="upper left")
    return save_figure(fig, out, "local_shift.png")


def figure_before_after(result, out) -> str | None:
    """The median residual over time with no shift (camera 2 at its own frame numbers, rho 1) and
    at the estimate."""
    if result.matrix is None:
        return None
    frames = result.pair.cam1.frames
    synced, valid = _errors_at(result, result.mapping(frames))
    raw, raw_valid = _errors_at(result, frames)
    fig, ax = plt.subplots(figsize=(11, 3.4))
    edges = np.linspace(frames.min(), frames.max() + 1e-9, 61)
    for e, ok, label, colour in ((raw, raw_valid, "before: camera 2's frame = camera 1's", "0.5"),
                                 (synced, valid, "after: j = rho * i + beta", "C0")):
        which = np.digitize(frames[ok], edges) - 1
        medians = [np.median(e[ok][which == b]) if (which == b).any() else np.nan for b in range(60)]
        ax.plot((edges[:-1] + edges[1:]) / 2, medians, "o-", ms=3, lw=1, color=colour, label=label)
    ax.axhline(result.options.threshold, color="C3", lw=1, ls="--", label=f"threshold {result.options.threshold:g} px")
    ax.set_yscale("log")
    ax.set_xlabel("camera-1 frame")
    ax.set_ylabel(f"median {result.options.error} error, px")
    ax.set_title(f"residuals of {result.model} over time, before and after the sync (undistorted pixels)")
    ax.legend(fontsize=8)
    return save_figure(fig, out, "before_after.png")


def figure_trace(result, out) -> str | None:
    if not result.trace:
        return None
    chosen = [s for s in result.trace if s.chosen]
    steps = np.arange(len(chosen))
    fig, axes = plt.subplots(3, 1, figsize=(8, 6), sharex=True)
    axes[0].plot(steps, [s.beta for s in chosen], "o-")
    axes[0].set_ylabel("beta_k")
    axes[1].plot(steps, [s.inliers for s in chosen], "o-", color="C1")
    axes[1].set_ylabel("inliers_k")
    axes[2].plot(steps, [s.d for s in chosen], "o-", color="C2")
    axes[2].set_ylabel("d_k")
    axes[2].set_xlabel("iteration k")
    for s, k in zip(chosen, steps):
        if s.accepted:
            axes[0].plot(k, s.beta, "o", color="C3")
    axes[0].set_title("Algorithm 1 (red: accepted steps)")
    return save_figure(fig, out, "trace.png")


def figure_residuals(result, out) -> str | None:
    if result.matrix is None:
        return None
    threshold, error = result.options.threshold, result.options.error
    frames, p1, p2, valid = _synced(result)
    e = errors(result.matrix, p1[valid], p2[valid], error)
    fig, axes = plt.subplots(1, 2, figsize=(12, 3.8))
    axes[0].hist(np.minimum(e, 5 * threshold), bins=60, color="C0")
    axes[0].axvline(threshold, color="C3", label=f"threshold {threshold:g} px")
    axes[0].set_xlabel(f"{error} error, px (clipped at {5 * threshold:g})")
    axes[0].set_ylabel("samples")
    axes[0].set_title("residuals at the estimate")
    axes[0].legend()
    order = np.argsort(frames[valid])
    inlier = (e < threshold)[order]
    window = max(25, len(inlier) // 60)
    ratio = np.convolve(inlier, np.ones(window) / window, mode="valid")
    axes[1].plot(frames[valid][order][window // 2: window // 2 + len(ratio)], ratio, ".", ms=2)
    axes[1].set_ylim(0, 1.05)
    axes[1].set_xlabel("camera-1 frame")
    axes[1].set_ylabel(f"inlier ratio ({window} samples)")
    axes[1].set_title("where the model holds")
    return save_figure(fig, out, "residuals.png")


def figure_matches(result, out) -> str | None:
    """match="auto": both cameras' tracks, the matched ones coloured by group (the matches that share
    a track), the rest grey."""
    matching = result.matching
    if matching is None or matching.tracks is None:
        return None
    objects = matching.objects()
    colour_of = {1: {m.track1: objects[m.track2] for m in matching.matches}, 2: objects}
    colours = plt.cm.tab10(np.arange(max(len(set(objects.values())), 1)) % 10)
    fig, axes = plt.subplots(1, 2, figsize=(14, 6))
    for ax, camera, tracks in ((axes[0], 1, matching.tracks[0]), (axes[1], 2, matching.tracks[1])):
        for k, track in enumerate(tracks):
            matched = k in colour_of[camera]
            ax.plot(track[:, 1], track[:, 2], "-", lw=1.2 if matched else 0.6,
                    color=colours[colour_of[camera][k]] if matched else "0.75", zorder=2 if matched else 1)
        ax.set_title(f"camera {camera}: {len(colour_of[camera])} of {len(tracks)} tracks matched\n"
                     f"(colour: matched group, grey: unmatched)")
        ax.set_xlabel("x (px)")
        ax.set_ylabel("y (px)")
        ax.invert_yaxis()
        ax.set_aspect("equal", adjustable="datalim")
    return save_figure(fig, out, "matches.png")


def write_sync_report(out, result, title="camsync: two-camera synchronization", provenance=None,
                      videos=None, motions=(None, None)) -> Path:
    """DIR/report.html for a SyncResult, drawn from the tracks and trajectories it was computed
    from (result.pair: undistorted, cleaned).

    Parameters
    ----------
    out : str or Path
        The folder (made when missing) of report.html and its PNG figures.
    result : SyncResult
    title : str
    provenance : list of (str, str), optional
        Rows of where the result came from (camsync.report.page.provenance); the seed and the
        version are added.
    videos : (VideoInfo, VideoInfo), optional
        Both cameras' videos (camsync.video.probe) of a pair synchronized in time: the report
        then shows both frames at synced instants and plays both videos in sync.
    motions : (CameraMotion, CameraMotion), optional
        How the videos' cameras moved (camsync.video.run_tracking(...).motion): a moving camera's
        stills are shown in its reference view, where its tracks are.

    Returns
    -------
    Path
        The report's path.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    summary = summary_rows(result)
    images = [figure_stills(result, videos, out, motions) if videos else None,
              figure_trajectories(result, out), figure_matches(result, out), figure_optimum(result, out),
              figure_search(result, out), figure_local_shift(result, out), figure_trace(result, out),
              figure_residuals(result, out), figure_before_after(result, out)]
    note = "Camera 1's frame i corresponds to camera 2's frame j = rho * i + beta."
    origin = list(provenance or []) + [("seed", str(result.seed)), ("camsync", result.version)]
    page = html_page(title, summary, [i for i in images if i], note, None if result.reliable else result.reasons, origin,
                     {**CAPTIONS, **VIDEO_CAPTIONS}, extra=player_html(result, videos, out) if videos else "")
    atomic_write_text(out / "report.html", page)
    return out / "report.html"
