"""Videos in: centroid accuracy, synchronization accuracy, throughput and memory on rendered videos.

    python benchmark/video.py [--pairs 20] [--variable-pairs 10] [--seconds 10] [--only SECTION ...]

Sections (all by default):
- centroids: tracked drone centres against the renderer's truth on 1920x1080 renders;
- sync: rendered 640x360 pairs, one drone, 30 and 25 fps at constant rates, and pairs whose
  second camera is phone-like (variable frame rate: jittered intervals, dropped frames); error of
  the offset in frames of camera 2, and confident-wrong results (reliable, yet off by more than
  one frame);
- throughput: decode + detect + track of a 1920x1080 H.264 render on one core (one decoder
  thread, OpenCV on one thread), beside plain PyAV decoding of the same file, medians of 3 runs;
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
from camsync.tracks.container import one_object
from camsync.video import track

SECTIONS = ("centroids", "sync", "throughput", "memory")
HD = (1920, 1080)


def centroids(folder: Path, seconds: float) -> None:
    errors = []
    for seed in range(2):
        scene = render_scene(folder / f"hd{seed}", [VideoCamera("hd", *HD, 30.0)], duration=seconds, seed=seed)
        video = scene.videos[0]
        rows = np.concatenate(track(video.path, use_cache=False).tracks)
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
            tracks = [one_object(track(v.path, use_cache=False)) for v in scene.videos]
            result = camsync.synchronize(*tracks, seed=0)
            errors.append(abs(result.offset_seconds - scene.offset()) * scene.videos[1].camera.fps)
            reliable.append(result.reliable)
        errors, reliable = np.array(errors), np.array(reliable)
        wrong = int((reliable & (errors > 1.0)).sum())
        name = "30 / 25 fps, variable" if variable else "30 / 25 fps, constant"
        print(f"{name:<26} {count:3d} {np.median(errors):8.4f} {np.percentile(errors, 90):8.4f} {errors.max():8.4f} "
              f"{reliable.sum():5d}/{count:<3d} {wrong:16d}")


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
                                (tracking, lambda: track(path, use_cache=False, threads=1))):
                start = time.perf_counter()
                work()
                times.append(time.perf_counter() - start)
        mbit = path.stat().st_size * 8 / seconds / 1e6
        plain, tracking = np.median(plain), np.median(tracking)
        print(f"{mbit:9.1f} Mbit/s {n:7d} {n / plain:17.1f} {n / tracking:13.1f} {tracking / plain:6.2f}")


MEMORY_PROBE = """
import resource, sys
from camsync.video import track
if sys.argv[1] != "-":
    track(sys.argv[1], use_cache=False, threads=1)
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
    parser.add_argument("--seconds", type=float, default=10.0, help="Length of the 1080p renders.")
    parser.add_argument("--only", nargs="+", choices=SECTIONS, default=SECTIONS)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        if "centroids" in args.only:
            centroids(folder, args.seconds / 2)
        if "sync" in args.only:
            sync(folder, args.pairs, args.variable_pairs)
        if "throughput" in args.only:
            throughput(folder, args.seconds)
        if "memory" in args.only:
            memory(folder, args.seconds)


if __name__ == "__main__":
    main()
