"""A tracking run's report: the tracks drawn on a frame of the video and the detector's activity
over time."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from ..outputs import atomic_write_text
from ..pair.result import motion_words
from .page import html_page, save_figure
from .video import camera_view, reference_mosaic

MOSAIC_QUANTILES = np.linspace(0, 1, 9)  # of a moving camera's frame times: the frames of its mosaic
LABELLED_TRACKS = 20  # tracks numbered on the frame, the longest first (more would hide the picture)
CAPTIONS = {
    "tracks.png": "The tracks drawn over a frame of the video: each moving object's path, as the tracker "
                  "followed it.",
    "activity.png": "What the detector saw over time: detections per second, and how long the tracks last.",
}


def figure_tracks_on_frame(run, out) -> str:
    tracks = run.tracks
    middle = float(np.median(run.frame_times)) if len(run.frame_times) else 0.0
    if run.motion.moving:  # the reference view grows as the camera turns: frames over the whole recording
        image, extent = reference_mosaic(run.info, run.motion, np.quantile(run.frame_times, MOSAIC_QUANTILES))
    else:
        image, extent = camera_view(run.info, run.motion, middle)
    fig, ax = plt.subplots(figsize=(12, 12 * image.shape[0] / max(image.shape[1], 1) + 0.6))
    ax.imshow(image, cmap="gray", vmin=0, vmax=255, extent=extent)
    tracks = list(tracks or [])
    colours = plt.cm.tab10(np.arange(len(tracks)) % 10)
    labelled = set(sorted(range(len(tracks)), key=lambda k: -len(tracks[k]))[:LABELLED_TRACKS])
    for k, track in enumerate(tracks):
        ax.plot(track[:, 1], track[:, 2], "-", color=colours[k], lw=1)
        if k in labelled:
            ax.text(track[0, 1], track[0, 2], str(k), color=colours[k], fontsize=8)
    shown = "" if len(tracks) <= LABELLED_TRACKS else f" (the {LABELLED_TRACKS} longest numbered)"
    frame = "a mosaic of its frames in the camera's reference view" if run.motion.moving else \
        f"the frame at {middle:.2f} s"
    ax.set_title(f"{len(tracks)} track(s) over {frame}{shown}")
    ax.set_axis_off()
    return save_figure(fig, out, "tracks.png")


def figure_tracking_activity(run, out) -> str:
    fig, axes = plt.subplots(1, 2, figsize=(13, 4))
    if len(run.frame_times):
        first, last = run.frame_times.min(), run.frame_times.max()
        bins = np.arange(np.floor(first), np.ceil(last) + 1.0)
        counts, _ = np.histogram(run.frame_times, bins, weights=run.detections)
        axes[0].step(bins[:-1], counts, where="post")
    axes[0].set_ylim(bottom=0)
    axes[0].set_xlabel("time (s)")
    axes[0].set_ylabel("detections per second")
    axes[0].set_title("detections over the recording")
    lengths = [len(t) for t in run.tracks] if run.tracks is not None else []
    if len(lengths) > 1:
        axes[1].hist(lengths, bins=min(30, len(lengths)), color="C1")
        axes[1].set_xlabel("track length (samples)")
        axes[1].set_ylabel("tracks")
    else:
        axes[1].text(0.5, 0.5, f"{len(lengths)} track" + (f" of {lengths[0]} samples" if lengths else "s"),
                     ha="center", va="center", fontsize=12, transform=axes[1].transAxes)
        axes[1].set_axis_off()
    axes[1].set_title("track lengths")
    return save_figure(fig, out, "activity.png")


def write_tracking_report(out, run, title="camsync: moving objects of one video") -> Path:
    """DIR/report.html for a camsync.video.TrackingRun: the tracks drawn over a frame, detections
    per second and track lengths.

    Parameters
    ----------
    out : str or Path
        The folder (made when missing) of report.html and its PNG figures.
    run : TrackingRun
    title : str

    Returns
    -------
    Path
        The report's path.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    info, tracks = run.info, run.tracks
    summary = [("video", info.path),
               ("stream", f"{info.codec}, {info.width}x{info.height} as displayed, rotation {info.rotation}, "
                          f"{info.fps:.3f} fps nominal, {info.frame_count} frames, {info.duration:.2f} s"),
               ("timestamps", "irregular (variable frame rate)" if info.variable_frame_rate else "regular"),
               ("processed", f"{len(run.frame_times)} frames, {int(run.detections.sum())} detections"),
               ("camera", motion_words(run.motion.to_dict())),
               ("tracks", "none" if tracks is None else f"{len(tracks)}, {tracks.n_samples} samples")]
    images = [figure_tracks_on_frame(run, out), figure_tracking_activity(run, out)]
    caveats = run.motion.caveats(info.width)
    warning, warning_title = caveats or None, "The tracks may not hold."
    if not tracks:
        warning, warning_title = [f"no moving object was tracked in {len(run.frame_times)} frames", *caveats], \
            "Nothing tracked."
    where = "in the camera's reference view (the first frame's picture, extended)" if run.motion.moving else \
        "as displayed"
    atomic_write_text(out / "report.html", html_page(title, summary, images, f"x, y {where}; times in seconds.",
                                                     warning, captions=CAPTIONS, warning_title=warning_title))
    return out / "report.html"
