"""The rendered-video route on the drone recordings (camsync experiments drone-video).

An excerpt of dataset4's detections is replayed as videos: each chosen camera's drone positions
and timing, at its resolution and frame rate, drawn as a dark disc over the renderer's sky and
encoded as H.264. The videos are tracked back and synchronized in seconds, and the result is
compared with the detections route (camsync.synchronize on the same excerpt's detections) and
with the ground truth, at the middle of each pair's overlap, in frames of the pair's second camera.
The tracked centres are compared with the replayed positions too.
"""

from __future__ import annotations

import csv
import tempfile
import time
from itertools import combinations
from pathlib import Path

import numpy as np

from ..formats import drone
from ..pair.sync import synchronize
from ..synthetic.video import VideoCamera, render_detections
from ..tracks.container import Tracks, one_object
from ..video import track

CAMERAS = (0, 4, 5)  # gopro3 (59.94 fps), sony5100 (29.97 fps), sonyG (50 fps): constant frame rates
START_STEP = 5.0  # s between the excerpt starts tried


def excerpt_windows(ds, cameras, seconds: float) -> dict[int, tuple[int, int]]:
    """Per camera (first frame, frame count) of one excerpt of `seconds` of the reference camera
    (the first), mapped by the ground truth, where the worst camera has the most detections."""
    ref = cameras[0]
    fps_ref = ds.cameras[ref].fps
    frames = {k: ds.tracks[k].tracks[0][:, 0] for k in cameras}
    best, best_cover = None, -1.0
    first, last = frames[ref][0], frames[ref][-1] - seconds * fps_ref
    for start in np.arange(first, max(first, last) + 1, START_STEP * fps_ref):
        windows, cover = {}, []
        for k in cameras:
            rho, beta = (1.0, 0.0) if k == ref else ds.ground_truth(ref, k)
            lo, hi = rho * start + beta, rho * (start + seconds * fps_ref) + beta
            windows[k] = (int(np.floor(lo)), int(np.ceil(hi - lo)))
            cover.append(np.count_nonzero((frames[k] >= lo) & (frames[k] < hi)) / (hi - lo))
        if min(cover) > best_cover:
            best, best_cover = windows, min(cover)
    return best


def _excerpt(tracks: Tracks, first: int, count: int) -> np.ndarray:
    rows = tracks.tracks[0]
    return rows[(rows[:, 0] >= first) & (rows[:, 0] < first + count)]


def _video_mapping(result, i, first_a, first_b, fps_a, fps_b):
    """A timed result's frame mapping in the recording's frame numbers: file time = (frame - first) / fps."""
    return first_b + fps_b * result.time_mapping((np.asarray(i) - first_a) / fps_a)


def run(out: Path | None = None, *, seconds: float = 60.0, cameras=CAMERAS, seed: int = 0, echo=print) -> dict:
    """Render, track back, synchronize both ways; print the tables, write CSVs to out."""
    ds = drone.load("dataset4")
    windows = excerpt_windows(ds, cameras, seconds)
    camera_rows, tracked, excerpts = [], {}, {}
    with tempfile.TemporaryDirectory() as folder:
        for k in cameras:
            first, count = windows[k]
            calib = ds.cameras[k]
            camera = VideoCamera(f"cam{k}", *calib.resolution, calib.fps)
            rows = _excerpt(ds.tracks[k], first, count)
            start = time.perf_counter()
            video = render_detections(Path(folder) / f"cam{k}.mp4", camera, rows, first, count, seed=seed + k)
            rendered = time.perf_counter()
            tracks = one_object(track(video.path, cache=False))
            tracked_at = time.perf_counter()
            samples = np.concatenate(tracks.tracks)
            error = np.linalg.norm(samples[:, 1:3] - video.truth[0][samples[:, 0].astype(int)], axis=1)
            tracked[k], excerpts[k] = tracks, Tracks(rows, f"cam{k} detections")
            camera_rows.append(dict(camera=k, device=ds.devices[k], first_frame=first, frames=count,
                                    detections=len(rows), tracked=tracks.n_samples,
                                    centre_median_px=float(np.nanmedian(error)),
                                    centre_p95_px=float(np.nanpercentile(error, 95)),
                                    render_s=rendered - start, track_s=tracked_at - rendered))
    pair_rows = []
    for a, b in combinations(cameras, 2):
        ca, cb = ds.cameras[a], ds.cameras[b]
        by_detections = synchronize(excerpts[a], excerpts[b], camera1=ca, camera2=cb, seed=seed)
        by_video = synchronize(tracked[a], tracked[b], camera1=ca, camera2=cb, seed=seed)
        middle = windows[a][0] + windows[a][1] / 2
        truth = ds.ground_truth(a, b)
        j_truth = truth[0] * middle + truth[1]
        j_video = float(_video_mapping(by_video, middle, windows[a][0], windows[b][0], ca.fps, cb.fps))
        pair_rows.append(dict(pair=f"{a}-{b}", detections_reliable=by_detections.reliable,
                              video_reliable=by_video.reliable,
                              detections_err=float(by_detections.mapping(middle) - j_truth),
                              video_err=j_video - j_truth, video_minus_detections=j_video - float(by_detections.mapping(middle)),
                              video_offset_s=by_video.offset_seconds, video_rate=by_video.rate,
                              reasons="; ".join(by_video.reasons)))
    _print(echo, seconds, camera_rows, pair_rows)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        for kind, rows in (("cameras", camera_rows), ("pairs", pair_rows)):
            with open(out / f"drone_video_{kind}.csv", "w", newline="") as f:
                writer = csv.DictWriter(f, fieldnames=list(rows[0]))
                writer.writeheader()
                writer.writerows(rows)
    return dict(cameras=camera_rows, pairs=pair_rows)


def _print(echo, seconds, camera_rows, pair_rows) -> None:
    echo(f"\ndataset4 replayed as videos: {seconds:g} s excerpts, tracked back")
    echo("camera  device              first frame  frames  detections  tracked  centre median/p95 px  render s  track s")
    for r in camera_rows:
        echo(f"{r['camera']:<7} {r['device']:<19} {r['first_frame']:11d} {r['frames']:7d} {r['detections']:11d} "
             f"{r['tracked']:8d}  {r['centre_median_px']:9.3f} / {r['centre_p95_px']:5.3f}  {r['render_s']:8.1f} "
             f"{r['track_s']:8.1f}")
    echo("pair  reliable (detections / video)  error vs ground truth, frames (detections / video)  video - detections")
    for r in pair_rows:
        echo(f"{r['pair']:<5} {'yes' if r['detections_reliable'] else 'no':>12} / {'yes' if r['video_reliable'] else 'no':<14}"
             f"  {r['detections_err']:+10.3f} / {r['video_err']:+8.3f}{'':>30}{r['video_minus_detections']:+8.3f}")
