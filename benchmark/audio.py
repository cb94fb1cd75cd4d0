"""Sound beside the audio tools people use, and the sound as the visual search's prior.

    python benchmark/audio.py [--clips 6] [--seconds 20] [--long 600] [--tools DIR] [--only SECTION ...]

Sections (all by default):
- offsets: rendered pairs (640x360, 30 and 25 fps, camera 2 phone-like) whose cameras hear claps
  from one spot, camera 1 AAC in MP4 and camera 2 PCM in MOV. camsync's sound offset, syncstart's
  and audio-offset-finder's against the audio truth (the clocks' offset plus the difference of
  the claps' travel times to the cameras), and camsync's visual offset against the clocks' truth;
  the time per pair of each as a whole process (its imports included), median over the clips;
- prior: the same clips, camsync's visual answer with the sound's window against without it
  (their difference over its standard error) and the search's RANSACs and time;
- long: one rendered pair of --long seconds: camsync.synchronize's time with the sound's window
  against without it, and its search stage's alone, side by side.
The tools run from a virtual environment of their own (--tools, default
~/.cache/camsync/bench-tools, made with pip on first use: audio-offset-finder needs numpy < 2).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
import venv
from dataclasses import replace
from pathlib import Path

import numpy as np

import camsync
from camsync.pair.options import SearchOptions, SyncOptions, resolved
from camsync.pair.prepare import prepare
from camsync.pair.search import GlobalSearch
from camsync.pair.sound_window import sound_window
from camsync.synthetic import render_pair
from camsync.tracks.clock import on_clock, pair_clocks
from camsync.tracks.container import one_object
from camsync.video import track

SECTIONS = ("offsets", "prior", "long")
TOOLS = ("syncstart", "audio-offset-finder")
CAMSYNC_PROCESS = "import sys, camsync; print(camsync.audio_offset(sys.argv[1], sys.argv[2]).offset_seconds)"


def tools_folder(folder: Path) -> Path:
    """The tools' virtual environment, made with pip where it is missing."""
    if not (folder / "bin" / "audio-offset-finder").exists():
        print(f"installing {', '.join(TOOLS)} into {folder}", file=sys.stderr)
        venv.create(folder, with_pip=True)
        subprocess.run([folder / "bin" / "pip", "install", "-q", *TOOLS], check=True)
    return folder


def _timed(command: list[str], check: bool = True) -> tuple[str, float]:
    start = time.perf_counter()
    run = subprocess.run(command, capture_output=True, text=True)
    if check and run.returncode != 0:
        raise RuntimeError(f"{command[0]} failed: {run.stderr.strip().splitlines()[-1:]}")
    return run.stdout, time.perf_counter() - start


def syncstart_offset(tools: Path, a: Path, b: Path) -> tuple[float, float]:
    """(t2 - t1, seconds) by syncstart: it names the file to cut and by how much; --take covers the
    whole clips (its default looks at the first 20 s). It exits with 1 even where it answers (its
    answer is the exit value), so its output is read whatever its status."""
    out, seconds = _timed([str(tools / "bin" / "syncstart"), str(a), str(b), "-q", "-s", "-t", "600"], check=False)
    name, cut = out.strip().splitlines()[0].rsplit(",", 1)  # then it prints the same as a tuple
    return (-float(cut) if Path(name) == a else float(cut)), seconds


def finder_offset(tools: Path, a: Path, b: Path) -> tuple[float, float]:
    """(t2 - t1, seconds) by audio-offset-finder: file b's offset within a, positive where b
    starts later (its event comes at an earlier time of b's clock)."""
    out, seconds = _timed([str(tools / "bin" / "audio-offset-finder"), "--find-offset-of", str(b), "--within", str(a),
                           "--json"])
    return -float(json.loads(out)["time_offset"]), seconds


def camsync_offset(a: Path, b: Path) -> tuple[float, float]:
    out, seconds = _timed([sys.executable, "-c", CAMSYNC_PROCESS, str(a), str(b)])
    return float(out.strip()), seconds


def _clips(folder: Path, count: int, seconds: float):
    for seed in range(count):
        yield render_pair(folder / f"clip{seed}", seed=seed, variable=True, sound="claps", duration=seconds)


def offsets(folder: Path, tools: Path, count: int, seconds: float) -> None:
    print(f"\noffsets: {count} rendered pairs of {seconds:g} s, claps from one spot; error in ms against the audio "
          f"truth (the sound's tools) or the clocks' (visual); time per pair as a whole process")
    print(f"{'method':<28} {'median ms':>10} {'max ms':>8} {'within 1 ms':>12} {'time s':>7}")
    rows = {name: ([], []) for name in ("camsync sound", *TOOLS, "camsync visual")}
    for scene in _clips(folder, count, seconds):
        a, b = (v.path for v in scene.videos)
        for name, find in (("camsync sound", lambda: camsync_offset(a, b)),
                           ("syncstart", lambda: syncstart_offset(tools, a, b)),
                           ("audio-offset-finder", lambda: finder_offset(tools, a, b))):
            offset, spent = find()
            rows[name][0].append(1000 * abs(offset - scene.sound_offset()))
            rows[name][1].append(spent)
        start = time.perf_counter()
        tracks = [track(v.path, cache=False) for v in scene.videos]
        visual = camsync.synchronize(*tracks, seed=0)
        rows["camsync visual"][1].append(time.perf_counter() - start)
        rows["camsync visual"][0].append(1000 * abs(visual.offset_seconds - scene.offset()))
    for name, (errors, spent) in rows.items():
        errors = np.array(errors)
        print(f"{name:<28} {np.median(errors):10.3f} {errors.max():8.3f} {int((errors <= 1).sum()):6d}/{len(errors):<5d} "
              f"{np.median(spent):7.2f}")


def _windowed(tracks, sound) -> SyncOptions:
    window = sound_window(*tracks, sound.offset_seconds, sound.time1)
    return SyncOptions(seed=0, search=SearchOptions(window=window))


def prior(folder: Path, count: int, seconds: float) -> None:
    print(f"\nprior: the same {count} pairs, camsync's visual answer with the sound's window and without")
    print(f"{'pair':>5} {'difference / std':>17} {'RANSACs without':>16} {'with':>6} {'sync s without':>15} {'with':>6}")
    for k, scene in enumerate(_clips(folder, count, seconds)):
        tracks = [track(v.path) for v in scene.videos]
        sound = camsync.audio_offset(*(v.path for v in scene.videos))
        timed = []
        for options in (SyncOptions(seed=0), _windowed(tracks, sound)):
            start = time.perf_counter()
            timed.append((camsync.synchronize(*tracks, options=options), time.perf_counter() - start))
        (free, free_s), (narrow, narrow_s) = timed
        z = abs(narrow.offset_seconds - free.offset_seconds) / max(free.offset_seconds_std or np.inf, 1e-12)
        print(f"{k:5d} {z:17.3f} {free.n_ransac:16d} {narrow.n_ransac:6d} {free_s:15.2f} {narrow_s:6.2f}")


def _search_seconds(tracks, options: SyncOptions) -> float:
    """The time of the search stage alone (prepare, then the global search) on timed tracks."""
    cam1, cam2 = (on_clock(t, c) for t, c in zip(tracks, pair_clocks(*tracks, None, None)))
    options = resolved(replace(options, model="F", fps1=cam1.fps, fps2=cam2.fps))
    pair = prepare(cam1, cam2, options)
    start = time.perf_counter()
    GlobalSearch(pair, options).search()
    return time.perf_counter() - start


def long(folder: Path, seconds: float) -> None:
    print(f"\nlong: one rendered pair of {seconds:g} s (30 and 25 fps), with the sound's window and without, "
          f"median of 3 side by side: camsync.synchronize as a whole, and its search stage alone (model F)")
    scene = render_pair(folder / "long", seed=11, variable=True, sound="scene", duration=seconds)
    tracks = [one_object(track(v.path)) for v in scene.videos]  # the search alone takes matched tracks
    sound = camsync.audio_offset(*(v.path for v in scene.videos))
    runs = {"without the sound": (SyncOptions(seed=0), [], [], None),
            "with the sound's window": (_windowed(tracks, sound), [], [], None)}
    for _ in range(3):
        for name, (options, whole, search, _) in runs.items():
            start = time.perf_counter()
            result = camsync.synchronize(*tracks, options=options)
            whole.append(time.perf_counter() - start)
            search.append(_search_seconds(tracks, options))
            runs[name] = (options, whole, search, result)
    print(f"{'':<26} {'synchronize s':>14} {'search s':>9} {'RANSACs':>8} {'error frames':>13} {'reliable':>9}")
    for name, (_, whole, search, result) in runs.items():
        error = (result.offset_seconds - scene.offset()) * scene.videos[1].camera.fps
        print(f"{name:<26} {np.median(whole):14.2f} {np.median(search):9.3f} {result.n_ransac:8d} {error:+13.4f} "
              f"{str(result.reliable):>9}")
    (_, whole0, search0, _), (_, whole1, search1, _) = runs.values()
    print(f"without / with: synchronize {np.median(whole0) / np.median(whole1):.2f}, "
          f"search {np.median(search0) / np.median(search1):.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--clips", type=int, default=6)
    parser.add_argument("--seconds", type=float, default=20.0, help="Length of the clips.")
    parser.add_argument("--long", type=float, default=600.0, help="Length of the long pair.")
    parser.add_argument("--tools", type=Path, default=Path.home() / ".cache" / "camsync" / "bench-tools")
    parser.add_argument("--only", nargs="+", choices=SECTIONS, default=SECTIONS)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        if "offsets" in args.only:
            offsets(folder, tools_folder(args.tools), args.clips, args.seconds)
        if "prior" in args.only:
            prior(folder, args.clips, args.seconds)
        if "long" in args.only:
            long(folder, args.long)


if __name__ == "__main__":
    main()
