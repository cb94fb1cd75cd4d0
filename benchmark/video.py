"""Videos in: centroid accuracy, synchronization accuracy, throughput and memory on rendered videos.

    python benchmark/video.py [--pairs 20] [--variable-pairs 10] [--moving-pairs 6] [--seconds 10]
                              [--only SECTION ...]

Sections (all by default):
- centroids: tracked drone centres against the renderer's truth on 1920x1080 renders;
- sync: rendered 640x360 pairs, one drone, 30 and 25 fps at constant rates, and pairs whose
  second camera is phone-like (variable frame rate: jittered intervals, dropped frames); error of
  the offset in frames of camera 2, and confident-wrong results (reliable, yet off by more than
  one frame);
- moving: rendered 640x360 pairs before a textured world (ground, buildings), still cameras
  beside cameras that pan, zoom, roll and shake in the hand, one or both, and one that sways
  sideways (its parallax makes the answer unreliable) or whips faster than it can be followed
  (answered: the pairs where both cameras gave tracks); the same columns, with the background's
  residual and the share of frames whose motion was lost;
- throughput: decode + detect + track of a 1920x1080 H.264 render on one core (one decoder
  thread, OpenCV on one thread), beside plain PyAV decoding of the same file, medians of 3 runs,
  and the background subtraction alone (camsync's mixture against OpenCV's MOG2);
- moving throughput: the same for a 1920x1080 render of a panning, zooming, shaking camera
  (motion="moving"), beside a still camera's render of that size;
- memory: peak resident memory of tracking 1920x1080 renders of two lengths, each in a fresh process.
Every video is rendered into a temporary folder first.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import av
import cv2
import numpy as np

import camsync
from camsync.synthetic import VideoCamera, render_pair, render_scene
from camsync.synthetic.world import CameraPath
from camsync.tracks.container import one_object
from camsync.video import frames, probe, run_tracking, track
from camsync.video.detect import Detector, DetectorSettings

SECTIONS = ("centroids", "sync", "moving", "throughput", "moving-throughput", "memory")
HAND = CameraPath(tilt=4, roll=3, pan=-8, tremor=0.3, period=6)  # a camera held in the hand
MOVING_PAIRS = (("still cameras", (CameraPath(), None)),
                ("one pans, zooms, shakes", (CameraPath(pan=15, zoom=1.3, tremor=0.2), None)),
                ("both move", (CameraPath(pan=12, zoom=1.4, tremor=0.2), HAND)),
                ("one zooms 2x, one pans", (CameraPath(zoom=2.0, tremor=0.1, period=10), CameraPath(pan=-10))),
                ("one sways 1 m sideways", (CameraPath(pan=10, sway=1.0, tremor=0.1), None)),
                ("one whips (250 deg/s)", (CameraPath(pan=60, period=1.5), None)))
HD = (1920, 1080)


def centroids(folder: Path, seconds: float) -> None:
    errors = []
    for seed in range(2):
        scene = render_scene(folder / f"hd{seed}", [VideoCamera("hd", *HD, 30.0)], duration=seconds, seed=seed)
        video = scene.videos[0]
        rows = np.concatenate(track(video.path, cache=False).tracks)
        errors.append(np.linalg.norm(rows[:, 1:3] - video.truth[0][rows[:, 0].astype(int)], axis=1))
    errors = np.concatenate(errors)
    print(f"\ncentroids, {HD[0]}x{HD[1]}, {len(errors)} samples of 2 renders")
    print(f"{'median px':>10} {'p95 px':>8} {'max px':>8}")
    print(f"{np.median(errors):10.3f} {np.percentile(errors, 95):8.3f} {errors.max():8.3f}")


def sync(folder: Path, pairs: int, variable_pairs: int) -> None:
    print("\nsync, 640x360 pairs of 10 s, one drone; error of the offset in frames of camera 2")
    print(f"{'pairs':<26} {'n':>3} {'median':>8} {'p90':>8} {'max':>8} {'reliable':>9} {'confident-wrong':>16}")
    for variable, count in ((False, pairs), (True, variable_pairs)):
        errors, reliable = [], []
        for seed in range(count):
            scene = render_pair(folder / f"pair{int(variable)}_{seed}", seed=seed, variable=variable)
            tracks = [one_object(track(v.path, cache=False)) for v in scene.videos]
            result = camsync.synchronize(*tracks, seed=0)
            errors.append(abs(result.offset_seconds - scene.offset()) * scene.videos[1].camera.fps)
            reliable.append(result.reliable)
        errors, reliable = np.array(errors), np.array(reliable)
        wrong = int((reliable & (errors > 1.0)).sum())
        name = "30 / 25 fps, variable" if variable else "30 / 25 fps, constant"
        print(f"{name:<26} {count:3d} {np.median(errors):8.4f} {np.percentile(errors, 90):8.4f} {errors.max():8.4f} "
              f"{reliable.sum():5d}/{count:<3d} {wrong:16d}")


def moving(folder: Path, pairs: int) -> None:
    print("\nmoving, 640x360 pairs of 10 s before a textured world, one drone, 30 and 25 fps; error of the offset "
          "in frames of camera 2")
    print(f"{'pairs':<26} {'n':>3} {'answered':>8} {'median':>8} {'p90':>8} {'max':>8} {'reliable':>9} "
          f"{'confident-wrong':>16} {'residual px':>12} {'lost %':>7}")
    for row, (name, motion) in enumerate(MOVING_PAIRS):
        errors, reliable, residual, lost = [], [], [], []
        for seed in range(pairs):
            scene = render_pair(folder / f"moving{row}_{seed}", seed=seed, motion=motion)
            runs = [run_tracking(v.path, cache=False) for v in scene.videos]
            moved = [run.motion for run in runs if run.motion.moving]
            residual += [m.parallax for m in moved]
            lost += [100 * m.lost.mean() for m in moved]
            if any(run.tracks is None for run in runs):  # nothing tracked: no answer at all
                errors.append(np.nan)
                reliable.append(False)
                continue
            result = camsync.synchronize(*(one_object(run.tracks) for run in runs), seed=0)
            errors.append(abs(result.offset_seconds - scene.offset()) * scene.videos[1].camera.fps)
            reliable.append(result.reliable)
        errors, reliable = np.array(errors), np.array(reliable)
        wrong = int((reliable & (errors > 1.0)).sum())
        answered = errors[np.isfinite(errors)]
        spread = (f"{np.median(answered):8.4f} {np.percentile(answered, 90):8.4f} {answered.max():8.4f}" if len(answered)
                  else f"{'-':>8} {'-':>8} {'-':>8}")
        moved = f"{np.median(residual):12.2f} {np.median(lost):7.1f}" if residual else f"{'-':>12} {'-':>7}"
        print(f"{name:<26} {pairs:3d} {len(answered):8d} {spread} {reliable.sum():5d}/{pairs:<3d} {wrong:16d} {moved}")


def _plain_decode(path: Path) -> int:
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        stream.thread_count = 1
        return sum(1 for _ in container.decode(stream))


THROUGHPUT_CRF = (23, 20)  # x264's default, and about a phone's bit rate


def throughput(folder: Path, seconds: float) -> None:
    cv2.setNumThreads(1)
    print(f"\nthroughput, {HD[0]}x{HD[1]} H.264, one core, median of 3 runs side by side")
    print(f"{'bit rate':>14} {'frames':>7} {'plain decode f/s':>17} {'tracking f/s':>13} {'ratio':>6}")
    for crf in THROUGHPUT_CRF:
        scene = render_scene(folder / f"speed{crf}", [VideoCamera("hd", *HD, 30.0, crf=crf)], duration=seconds,
                             seed=7)
        path, n = scene.videos[0].path, len(scene.videos[0].times)
        plain, tracking = [], []
        for _ in range(3):
            for times, work in ((plain, lambda: _plain_decode(path)),
                                (tracking, lambda: track(path, cache=False, threads=1))):
                start = time.perf_counter()
                work()
                times.append(time.perf_counter() - start)
        mbit = path.stat().st_size * 8 / seconds / 1e6
        plain, tracking = np.median(plain), np.median(tracking)
        print(f"{mbit:9.1f} Mbit/s {n:7d} {n / plain:17.1f} {n / tracking:13.1f} {tracking / plain:6.2f}")
    subtractor_times(path)


def subtractor_times(path: Path) -> None:
    """The background subtraction alone on the detector's 400 px copies of the video's frames:
    each subtractor's ms a frame, median of 3 runs side by side."""
    detector = Detector(DetectorSettings(), (HD[1], HD[0]))
    copies = [cv2.resize(f.luma, detector.small_size, interpolation=cv2.INTER_LINEAR) for f in frames(path)]
    times = {name: [] for name in ("mixture", "mog2")}
    for _ in range(3):
        for name in times:
            model = Detector(DetectorSettings(subtractor=name), (HD[1], HD[0])).subtractor
            start = time.perf_counter()
            for copy in copies:
                model.apply(copy)
            times[name].append((time.perf_counter() - start) / len(copies) * 1e3)
    mixture, mog2 = np.median(times["mixture"]), np.median(times["mog2"])
    print(f"background subtraction on {detector.small_size[0]}x{detector.small_size[1]} copies, ms a frame: "
          f"mixture {mixture:.2f}, OpenCV MOG2 {mog2:.2f} ({mixture / mog2:.2f})")


def moving_throughput(folder: Path, seconds: float) -> None:
    cv2.setNumThreads(1)
    print(f"\nmoving throughput, {HD[0]}x{HD[1]} H.264, one core, median of 3 runs side by side")
    print(f"{'video':<40} {'frames':>7} {'plain decode f/s':>17} {'tracking f/s':>13} {'ratio':>6}")
    still = render_scene(folder / "still_hd", [VideoCamera("hd", *HD, 30.0, motion=CameraPath())],
                         duration=seconds, seed=7).videos[0].path
    panning = render_scene(folder / "moving_hd", [VideoCamera("hd", *HD, 30.0, motion=MOVING_PAIRS[1][1][0])],
                           duration=seconds, seed=7).videos[0].path
    rows = (("still camera, motion static", still, "static"), ("panning camera, motion moving", panning, "moving"),
            ("panning camera, motion auto", panning, "auto"))
    timings = {name: ([], []) for name, _, _ in rows}
    for _ in range(3):
        for name, path, motion in rows:
            plain, tracking = timings[name]
            start = time.perf_counter()
            _plain_decode(path)
            plain.append(time.perf_counter() - start)
            start = time.perf_counter()
            track(path, cache=False, threads=1, motion=motion)
            tracking.append(time.perf_counter() - start)
    still_time = np.median(timings[rows[0][0]][1])
    for name, path, _ in rows:
        n = probe(path).frame_count
        plain, tracking = np.median(timings[name][0]), np.median(timings[name][1])
        print(f"{name:<40} {n:7d} {n / plain:17.1f} {n / tracking:13.1f} {tracking / plain:6.2f}")
    print(f"moving / still tracking time: {np.median(timings[rows[1][0]][1]) / still_time:.2f}")


MEMORY_PROBE = """
import resource, sys
from camsync.video import track
if sys.argv[1] != "-":
    track(sys.argv[1], cache=False, threads=1)
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def _peak_mb(path: str) -> float:
    out = subprocess.run([sys.executable, "-c", MEMORY_PROBE, path], capture_output=True, text=True, check=True)
    return int(out.stdout.split()[-1]) / 1024


def memory(folder: Path, seconds: float) -> None:
    print(f"\nmemory, {HD[0]}x{HD[1]}: peak resident memory of tracking, in a fresh process")
    print(f"{'video':>8} {'frames':>7} {'file MB':>8} {'peak MB':>8}")
    print(f"{'none':>8} {0:7d} {0:8.1f} {_peak_mb('-'):8.0f}   (camsync imported, nothing tracked)")
    for length in (seconds, 3 * seconds):
        scene = render_scene(folder / f"mem{length:g}", [VideoCamera("hd", *HD, 30.0)], duration=length, seed=8)
        path = scene.videos[0].path
        print(f"{length:7g}s {len(scene.videos[0].times):7d} {path.stat().st_size / 1e6:8.1f} {_peak_mb(str(path)):8.0f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pairs", type=int, default=20)
    parser.add_argument("--variable-pairs", type=int, default=10)
    parser.add_argument("--moving-pairs", type=int, default=6)
    parser.add_argument("--seconds", type=float, default=10.0, help="Length of the 1080p renders.")
    parser.add_argument("--only", nargs="+", choices=SECTIONS, default=SECTIONS)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        if "centroids" in args.only:
            centroids(folder, args.seconds / 2)
        if "sync" in args.only:
            sync(folder, args.pairs, args.variable_pairs)
        if "moving" in args.only:
            moving(folder, args.moving_pairs)
        if "throughput" in args.only:
            throughput(folder, args.seconds)
        if "moving-throughput" in args.only:
            moving_throughput(folder, args.seconds)
        if "memory" in args.only:
            memory(folder, args.seconds)


if __name__ == "__main__":
    main()
