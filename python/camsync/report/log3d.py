"""A camera against a 3D log, DIR/report.html with PNG figures beside it: the camera's samples
beside the log projected through the fitted pose at the mapped times, the reprojection error
along the recording, and the clock's evidence (the inliers against a shifted clock, and the
candidate shifts the prior proposed)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from ..outputs import atomic_write_text
from .page import html_page, save_figure

PATH_GAP = 3.0  # camera frames: the projected log is drawn as a line only between samples this close
NEAR_SECONDS = 2.0  # the clock's evidence on each side of beta, in seconds of the camera (or 60 frames)
CAPTIONS = {
    "projected.png": "The camera's samples (blue: inliers, grey: outliers) and the log's path projected through "
                     "the fitted pose at the mapped times (orange): where the clock and the pose are right the "
                     "orange path runs through the blue samples.",
    "reprojection.png": "Each sample's reprojection error along the recording against the inlier threshold: the "
                        "clock holds wherever the errors stay low.",
    "clock.png": "The clock's evidence: inliers against a shift of the log's time, the pose fixed (one sharp peak "
                 "at 0), and the candidate shifts the prior proposed, each after its RANSAC (the chosen one "
                 "should stand far above the rest).",
}


def _reprojection(result, trajectory, shift: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Each sample's reprojection error in px with the log's time shifted by `shift` (inf where the
    log has no point or it lies behind the camera), and the projected points."""
    rows = result.rows
    X, ok = trajectory.position(result.mapping(rows[:, 0]) + shift)
    x, front = result.pose.project(X)
    error = np.where(ok & front, np.linalg.norm(x - rows[:, 1:3], axis=1), np.inf)
    return error, x


def figure_projected(result, trajectory, out) -> str:
    rows = result.rows
    _, x = _reprojection(result, trajectory)
    fig, ax = plt.subplots(figsize=(9, 6.5))
    ax.plot(rows[~result.inliers, 1], rows[~result.inliers, 2], ".", color="0.7", ms=2, label="outliers")
    ax.plot(rows[result.inliers, 1], rows[result.inliers, 2], ".", color="C0", ms=2, label="inliers")
    path = np.where(trajectory.valid(result.mapping(rows[:, 0]))[:, None], x, np.nan)
    path[1:][np.diff(rows[:, 0]) > PATH_GAP] = np.nan  # no line across a gap of the camera's samples
    ax.plot(path[:, 0], path[:, 1], "-", color="C1", lw=0.8, label="the log, projected")
    ax.invert_yaxis()
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (px)")
    ax.set_ylabel("y (px)")
    ax.set_title("the camera's samples and the projected log")
    ax.legend(fontsize=8, markerscale=4)
    return save_figure(fig, out, "projected.png")


def figure_reprojection(result, trajectory, out) -> str:
    error, _ = _reprojection(result, trajectory)
    threshold = result.options["threshold"]
    shown = np.isfinite(error)
    fig, ax = plt.subplots(figsize=(11, 3.6))
    ax.plot(result.rows[shown, 0], np.minimum(error[shown], 10 * threshold), ".", ms=2, color="C0")
    ax.axhline(threshold, color="C3", lw=1, label=f"threshold {threshold:g} px")
    ax.set_ylim(0, 10 * threshold)
    ax.set_xlabel("camera frame")
    ax.set_ylabel(f"reprojection error, px\n(clipped at {10 * threshold:g})")
    ax.set_title("the reprojection error along the recording")
    ax.legend(fontsize=8)
    return save_figure(fig, out, "reprojection.png")


def figure_clock(result, trajectory, out) -> str:
    threshold = result.options["threshold"]
    reach = abs(result.rho) * (NEAR_SECONDS * result.fps if result.fps else 60.0)
    shifts = np.linspace(-reach, reach, 161)
    inliers = [int((_reprojection(result, trajectory, s)[0] < threshold).sum()) for s in shifts]
    fig, axes = plt.subplots(1, 2, figsize=(13, 3.8))
    axes[0].plot(shifts, inliers, color="C0")
    axes[0].axvline(0.0, color="C3", lw=1, label=f"beta {result.beta:+.4f}")
    axes[0].set_xlabel("shift of the log's time (its units)")
    axes[0].set_ylabel(f"inliers (error < {threshold:g} px)")
    axes[0].set_title("inliers against a shifted clock, the pose fixed")
    axes[0].legend(fontsize=8)
    betas = [c.beta for c in result.candidates]
    supports = [c.support for c in result.candidates]
    axes[1].plot(betas, supports, "o", color="C0", ms=4)
    axes[1].axvline(result.beta, color="C3", lw=1, label="the answer")
    axes[1].set_xlabel("beta of the candidate (log time at camera frame 0)")
    axes[1].set_ylabel("support (inliers)")
    axes[1].set_title(f"the prior's {len(betas)} candidate shifts after their RANSACs")
    axes[1].legend(fontsize=8)
    return save_figure(fig, out, "clock.png")


def summary_rows(result) -> list[tuple[str, str]]:
    """The result as the report's table."""
    if result.pose is None:
        return [("reliable", "no: " + "; ".join(result.reasons))]
    ref, sign = result.reference, "-" if result.beta < 0 else "+"
    rate = "unknown (no camera frame rate)" if result.log_rate is None else f"{result.log_rate:.6g} per second"
    return [("at", f"camera frame {ref['frame']:.2f}: the log's time {ref['k']:.4f} +- {result.reference_std:.3g}"),
            ("mapping", f"k = {result.rho:.8g} * frame {sign} {abs(result.beta):.4f} (rho +- {result.rho_std:.2g})"),
            ("log rate", rate),
            ("camera", f"at {np.array2string(result.pose.centre, precision=2)} in the log's frame, focal "
                       f"{result.focal:.1f} px"),
            ("inliers", f"{result.n_inliers} of {result.n_overlap} samples that meet the log within "
                        f"{result.options['threshold']:g} px (rmse {result.rmse:.2f} px)"),
            ("reliable", "yes" if result.reliable else "no: " + "; ".join(result.reasons))]


def write_sync3d_report(out, result, trajectory, provenance: list[tuple[str, str]] | None = None,
                        title: str = "camsync: a camera against a 3D log") -> Path:
    """DIR/report.html for a camsync.Sync3DResult: the summary, the camera's samples beside the
    projected log, the reprojection error along the recording and the clock's evidence.

    Parameters
    ----------
    out : str or Path
        The folder (made when missing) of report.html and its PNG figures.
    result : Sync3DResult
    trajectory : camsync.Trajectory3D
        The log the result was computed against.
    provenance : list of (str, str), optional
        Rows of where the result came from (camsync.report.page.provenance).

    Returns
    -------
    Path
        The report's path.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    summary = summary_rows(result)
    images = [] if result.pose is None else [figure_projected(result, trajectory, out),
                                             figure_reprojection(result, trajectory, out),
                                             figure_clock(result, trajectory, out)]
    note = "The camera's frame i is the log's time k = rho * i + beta; the pose maps the log's points into the image."
    page = html_page(title, summary, images, note, None if result.reliable else result.reasons, provenance, CAPTIONS)
    atomic_write_text(out / "report.html", page)
    return out / "report.html"
