"""A network of videos: tracking and synchronization against the plain decoding of every video.

    python benchmark/video_network.py [--cameras 20] [--seconds 60] [--size 1920x1080] [--workers 2]
                                      [--small 4] [--repeat 3] [--keep FOLDER]

Renders --cameras still cameras (camsync.synthetic.render_scene: one drone, 30 and 25 fps in
turn, starts up to 2 s apart) of --seconds each into a temporary folder and writes their network
configuration. Then, in one run and on the same cores: the plain decoding of every video (PyAV,
each video a job on --workers processes); `camsync network` of the configuration (tracking every
video on the workers, then every pair) with --workers and no cache, against that decoding
(target <= 1.5); and on the first --small videos `camsync network --workers 1` against
`--workers 2` (target <= 0.6). Each row: the median wall time of --repeat runs, the runs of the
two cases it compares taking turns (the machine's speed drifts over minutes), and the cameras
placed. --keep: render into FOLDER and keep the videos there, or time the ones a run with the
same arguments left there.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import av
import numpy as np

from camsync.cli.common import EXIT_UNRELIABLE
from camsync.parallel import map_jobs
from camsync.synthetic import VideoCamera, render_scene


def decoded_frames(path: str) -> int:
    with av.open(path) as container:
        return sum(1 for _ in container.decode(container.streams.video[0]))


def write_config(folder: Path, cameras: list[VideoCamera], count: int) -> Path:
    path = folder / f"network{count}.yaml"
    entries = [f"  - {{name: {c.name}, video: {c.file_name}, fps: {c.fps}}}" for c in cameras[:count]]
    path.write_text("cameras:\n" + "\n".join(entries) + "\n")
    return path


def network(config: Path, workers: int) -> tuple[float, int]:
    """camsync network's wall time and the cameras it placed."""
    out = config.with_suffix(f".w{workers}.json")
    command = [sys.executable, "-m", "camsync.cli", "network", str(config), "--workers", str(workers),
               "--no-cache", "--json", str(out), "--quiet"]
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode not in (0, EXIT_UNRELIABLE):  # some camera unplaced: counted below
        raise SystemExit(f"camsync network {config.name} failed: {done.stderr.strip()}")
    seconds = time.perf_counter() - start
    return seconds, sum(c["reliable"] for c in json.loads(out.read_text())["cameras"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cameras", type=int, default=20)
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--size", default="1920x1080")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--small", type=int, default=4, help="videos of the --workers 1 against 2 rows")
    parser.add_argument("--repeat", type=int, default=3, help="runs of each case, taking turns")
    parser.add_argument("--keep", help="a folder to render the videos into and keep, or to time the ones kept there")
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    rng = np.random.default_rng(3)
    cameras = [VideoCamera(f"cam{k}", width, height, (30.0, 25.0)[k % 2], start=float(rng.uniform(0, 2)))
               for k in range(args.cameras)]
    with tempfile.TemporaryDirectory() as name:
        folder = Path(args.keep or name)
        rendered(folder, cameras, args)
        print(f"{'case':<44}{'wall s':>8}{'placed':>8}{'ratio':>8}")
        videos = [str(folder / c.file_name) for c in cameras]
        config, small = write_config(folder, cameras, args.cameras), write_config(folder, cameras, args.small)
        (decoding, _), (seconds, placed) = in_turn(args.repeat, lambda: (plain_decoding(videos, args.workers), None),
                                              lambda: network(config, args.workers))
        print(f"{f'plain decoding of {args.cameras} videos':<44}{decoding:>8.1f}")
        print(f"{f'camsync network, {args.cameras} videos':<44}{seconds:>8.1f}{f'{placed}/{args.cameras}':>8}"
              f"{seconds / decoding:>8.2f}   (target <= 1.5 times the decoding)")
        (one, placed_one), (two, placed_two) = in_turn(args.repeat, lambda: network(small, 1),
                                                       lambda: network(small, 2))
        print(f"{f'camsync network, {args.small} videos, --workers 1':<44}{one:>8.1f}{f'{placed_one}/{args.small}':>8}")
        print(f"{f'camsync network, {args.small} videos, --workers 2':<44}{two:>8.1f}{f'{placed_two}/{args.small}':>8}"
              f"{two / one:>8.2f}   (target <= 0.6 times --workers 1)")


def plain_decoding(videos: list[str], workers: int) -> float:
    start = time.perf_counter()
    map_jobs(decoded_frames, videos, workers=workers)
    return time.perf_counter() - start


def in_turn(repeat: int, first, second) -> tuple[tuple, tuple]:
    """Each case's median wall time over `repeat` runs taking turns, with what its last run gave."""
    runs = [(first(), second()) for _ in range(repeat)]
    return tuple((float(np.median([r[k][0] for r in runs])), runs[-1][k][1]) for k in range(2))


def rendered(folder: Path, cameras: list[VideoCamera], args) -> None:
    """The cameras' videos in folder: rendered, unless a run with the same arguments left them there."""
    made = folder / "rendered.json"
    asked = {"cameras": args.cameras, "seconds": args.seconds, "size": args.size}
    if made.exists() and json.loads(made.read_text()) == asked:
        print(f"{args.cameras} videos of {args.seconds:g} s at {args.size} kept from an earlier run; "
              f"{args.workers} workers")
        return
    if not made.exists() and folder.is_dir() and any(folder.iterdir()):
        raise SystemExit(f"{folder}: not empty and not a folder of this benchmark's videos; give a new or empty one")
    start = time.perf_counter()
    render_scene(folder, cameras, duration=args.seconds, seed=3)
    made.write_text(json.dumps(asked))
    seconds = time.perf_counter() - start
    print(f"{args.cameras} videos of {args.seconds:g} s at {args.size} rendered in {seconds:.0f} s; "
          f"{args.workers} workers")


if __name__ == "__main__":
    main()
