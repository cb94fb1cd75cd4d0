"""What a report shows of videos: frames as displayed, stills of both cameras at synchronized
instants, and a player that plays both videos in sync in the page."""

from __future__ import annotations

import html
import json
import os
from pathlib import Path

import cv2
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Circle

from ..tracks.curve import curve_points
from ..video.camera_motion import apply
from .page import save_figure

STILL_QUANTILES = (0.15, 0.38, 0.62, 0.85)  # of camera 1's inlier frames: the instants shown
CIRCLE_RADIUS = 18.0  # px around a matched object
MOSAIC_SIDE = 2400  # px: the largest side of a moving camera's mosaic in a figure
CAPTIONS = {
    "stills.png": "Both cameras at the same instants: camera 2's frame at camera 1's instant by the mapping. The "
                  "object camera 1 sees is circled in both; in camera 2 the epipolar line of camera 1's point "
                  "(F) or its transfer (H, a cross) must pass through the circled object.",
}


def displayed_frame(info, time: float) -> np.ndarray:
    """The video's frame at or after `time` (seconds, its container's clock) as displayed."""
    from ..video import frames

    for frame in frames(info.path, start=time):
        return np.rot90(frame.luma, info.rotation // 90)
    return np.zeros((info.height, info.width), np.uint8)


def camera_view(info, motion, time: float) -> tuple[np.ndarray, tuple[float, float, float, float]]:
    """The frame at `time` as displayed, or for a moving camera (motion: its CameraMotion) warped
    into its reference view, where its tracks are; with the image's extent for imshow (left,
    right, bottom, top in the view's pixels)."""
    if motion is None or not motion.moving:
        return displayed_frame(info, time), (-0.5, info.width - 0.5, info.height - 0.5, -0.5)
    return reference_mosaic(info, motion, [time])


def reference_mosaic(info, motion, times) -> tuple[np.ndarray, tuple[float, float, float, float]]:
    """A moving camera's frames at `times` warped into its reference view and laid over each
    other (the later on top), at most MOSAIC_SIDE px across; with its extent for imshow."""
    corners = np.array([[0, 0], [info.width, 0], [0, info.height], [info.width, info.height]], float) - 0.5
    warps = [motion.homography_at(t) for t in times]
    placed = np.concatenate([apply(H, corners) for H in warps])
    (x0, y0), (x1, y1) = np.floor(placed.min(axis=0)), np.ceil(placed.max(axis=0))
    scale = min(1.0, MOSAIC_SIDE / max(x1 - x0, y1 - y0))
    fit = np.array([[scale, 0, -scale * x0], [0, scale, -scale * y0], [0, 0, 1]])
    size = (int(np.ceil(scale * (x1 - x0))), int(np.ceil(scale * (y1 - y0))))
    mosaic = np.zeros(size[::-1], np.uint8)
    for t, H in zip(times, warps):
        image = displayed_frame(info, t)
        warped = cv2.warpPerspective(image, fit @ H, size, flags=cv2.INTER_LINEAR)
        seen = cv2.warpPerspective(np.full(image.shape, 255, np.uint8), fit @ H, size, flags=cv2.INTER_NEAREST)
        seen = cv2.erode(seen, None, iterations=2) > 0  # not the border, where the warp blends in black
        mosaic[seen] = warped[seen]
    return mosaic, (x0 - 0.5, x1 - 0.5, y1 - 0.5, y0 - 0.5)


def synced_instants(result) -> list[tuple[float, float, int]]:
    """(t1, t2, row) at STILL_QUANTILES of camera 1's inlier samples: times on each camera's clock
    and the sample's row in the prepared pair."""
    cam1 = result.pair.cam1
    rows = np.flatnonzero(result.inliers) if np.any(result.inliers) else np.arange(cam1.n_samples)
    order = rows[np.argsort(cam1.frames[rows], kind="stable")]
    picked = [int(order[int(q * (len(order) - 1))]) for q in STILL_QUANTILES]
    times1 = result.clocks[0].seconds(cam1.frames[picked])
    return [(float(t1), float(result.time_mapping(t1)), row) for t1, row in zip(times1, picked)]


def figure_stills(result, videos, out, motions=(None, None)) -> str | None:
    """Camera 1's and camera 2's frames side by side at synced instants, the object circled and
    camera 1's point's epipolar line (or H-transfer) drawn in camera 2; a moving camera's frame
    (motions: its CameraMotion) in its reference view."""
    if result.matrix is None or not result.timed:
        return None
    cam1 = result.pair.cam1
    instants = synced_instants(result)
    fig, axes = plt.subplots(len(instants), 2, figsize=(13, 3.6 * len(instants)), squeeze=False)
    for (t1, t2, row), (ax1, ax2) in zip(instants, axes):
        x1 = cam1.points[row]
        j = result.mapping(cam1.frames[row])
        x2, valid = curve_points(result.pair.curves, cam1.track_ids[[row]], np.array([j]))
        views = ((ax1, videos[0], motions[0], t1, x1, "camera 1"), (ax2, videos[1], motions[1], t2, x2[0], "camera 2"))
        for ax, info, motion, t, point, name in views:
            image, extent = camera_view(info, motion, t - 0.5 / info.fps)
            ax.imshow(image, cmap="gray", vmin=0, vmax=255, extent=extent)
            if name == "camera 1" or valid[0]:
                ax.add_patch(Circle(point, CIRCLE_RADIUS, fill=False, color="C1", lw=2))
            moved = "" if motion is None or not motion.moving else ", in its reference view"
            ax.set_title(f"{name} at {t:.3f} s{moved}", fontsize=10)
            ax.set_axis_off()
        _draw_model(ax2, result, x1, ax2.images[0].get_extent())
    return save_figure(fig, out, "stills.png")


def _draw_model(ax, result, x1: np.ndarray, extent) -> None:
    """Camera 1's point in camera 2: its epipolar line (F) or its transfer (H), over the image's
    extent (left, right, bottom, top)."""
    p = np.array([x1[0], x1[1], 1.0])
    if result.model == "H":
        q = result.matrix @ p
        ax.plot(q[0] / q[2], q[1] / q[2], "+", color="C0", ms=16, mew=2)
        return
    a, b, c = result.matrix @ p
    left, right, bottom, top = extent
    if abs(b) > abs(a):
        xs = np.array([left, right])
        ys = -(a * xs + c) / b
    else:
        ys = np.array([top, bottom])
        xs = -(b * ys + c) / a
    ax.plot(xs, ys, "-", color="C0", lw=1)
    ax.set_xlim(left, right)
    ax.set_ylim(bottom, top)


def player_html(result, videos, out) -> str:
    """Both videos in the page with one scrubber over camera 1's recording: camera 2 follows
    t2 = time2 + rate * (t1 - time1), on the containers' own timestamps (a variable frame rate
    too). The page's script offers seek(t1) and t2(t1)."""
    if not result.timed:
        return ""
    ref = result.reference
    sync = {"rate": result.rate, "time1": ref["time1"], "time2": ref["time2"],
            "start1": videos[0].start_time, "start2": videos[1].start_time,
            "frame2": 1.0 / videos[1].fps}
    first, last = videos[0].start_time, videos[0].start_time + videos[0].duration
    sources = [html.escape(os.path.relpath(Path(info.path).resolve(), Path(out).resolve())) for info in videos]
    return f"""<h2>Both videos in sync</h2>
<p>Drag the slider (camera 1's time) or play: camera 2 follows by the mapping.</p>
<div style="display:flex;gap:1%"><video id="video1" src="{sources[0]}" muted preload="auto" style="width:49%"></video>
<video id="video2" src="{sources[1]}" muted preload="auto" style="width:49%"></video></div>
<p><input id="scrub" type="range" min="{first:.6f}" max="{last:.6f}" step="0.001" value="{first:.6f}"
style="width:80%"> <button id="play">play</button> <span id="clock"></span></p>
<script>
const sync = {json.dumps(sync)};
const video1 = document.getElementById("video1"), video2 = document.getElementById("video2");
const scrub = document.getElementById("scrub"), clock = document.getElementById("clock");
function t2(t1) {{ return sync.time2 + sync.rate * (t1 - sync.time1); }}
function seek(t1) {{
  video1.currentTime = t1 - sync.start1;
  video2.currentTime = Math.max(t2(t1) - sync.start2, 0);
  clock.textContent = "camera 1 " + t1.toFixed(3) + " s, camera 2 " + t2(t1).toFixed(3) + " s";
}}
scrub.addEventListener("input", () => seek(parseFloat(scrub.value)));
document.getElementById("play").addEventListener("click", () => {{
  if (video1.paused) {{ video2.playbackRate = sync.rate; video1.play(); video2.play(); }}
  else {{ video1.pause(); video2.pause(); }}
}});
video1.addEventListener("timeupdate", () => {{
  const t1 = video1.currentTime + sync.start1;
  scrub.value = t1;
  if (!video1.paused && Math.abs(video2.currentTime - (t2(t1) - sync.start2)) > sync.frame2) {{
    video2.currentTime = t2(t1) - sync.start2;  // keep camera 2 within a frame of the mapping
  }}
}});
</script>
"""
