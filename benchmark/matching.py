"""Tracks not matched across cameras: accuracy and time of match="auto" against the matching given.

    python benchmark/matching.py [--scenes 10] [--h-scenes 5] [--frames 10000] [--objects 12]
                                 [--clutter 10] [--fragment 1500] [--visible 0.85] [--seed 0]

Each scene (camsync.synthetic.make_multi_scene): objects on their own smooth 3D paths (H: on one
plane), each seen by each camera with probability --visible for part of the recording, tracks cut into
fragments, random-walk clutter tracks, ids shuffled per camera, a shift anywhere in a third of the
recording. "given" synchronizes the true matching (each object's fragments joined, co-visible
objects only); "auto" the raw tracks with match="auto"; both in one run, one after the other.
Success: reliable and within 0.25 frame of the true shift; confident-wrong: reliable and more than
a frame off; right matched: the share of co-visible camera-1 samples matched to the right track.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import camsync
from camsync.synthetic import Sightings, make_multi_scene
from camsync.tracks.container import Tracks


def given_tracks(scene) -> tuple[Tracks, Tracks]:
    """The true matching: per co-visible object its fragments of each camera joined into one track."""
    joined = {1: [], 2: []}
    for obj in sorted(scene.covisible):
        for camera, tracks, objects in ((1, scene.cam1, scene.objects1), (2, scene.cam2, scene.objects2)):
            rows = np.concatenate([t for t, o in zip(tracks.tracks, objects) if o == obj])
            joined[camera].append(rows[np.argsort(rows[:, 0])])
    return Tracks(joined[1], "cam1"), Tracks(joined[2], "cam2")


def run(model: str, scenes: int, frames: int, objects: int, clutter: int, fragment: float, visible: float,
        seed: int) -> str:
    """Every scene's line as it is done; returns the model's summary row."""
    rows = []
    for k in range(scenes):
        scene = make_multi_scene(frames, objects, model=model, seed=seed + k,
                                 sightings=Sightings(visible, fragment, clutter))
        if not scene.covisible:
            continue
        start = time.perf_counter()
        given = camsync.synchronize(*given_tracks(scene), model=model, fps1=30, fps2=30, seed=0, match="given")
        middle = time.perf_counter()
        auto = camsync.synchronize(scene.cam1, scene.cam2, model=model, fps1=30, fps2=30, seed=0, match="auto")
        end = time.perf_counter()
        pairs = [(m.track1, m.track2) for m in auto.matching.matches]
        rows.append(dict(tracks=(len(scene.cam1), len(scene.cam2)), covisible=len(scene.covisible),
                         given_s=middle - start, auto_s=end - middle, given_err=abs(given.beta - scene.beta),
                         auto_err=abs(auto.beta - scene.beta), reliable=auto.reliable,
                         right=scene.right_share(pairs)))
        r = rows[-1]
        print(f"  {model} scene {k:2d}: tracks {r['tracks'][0]:2d}/{r['tracks'][1]:2d}, co-visible {r['covisible']:2d}, "
              f"given {r['given_s']:5.1f} s err {r['given_err']:.3f}, auto {r['auto_s']:5.1f} s err {r['auto_err']:.3f} "
              f"{'reliable' if r['reliable'] else 'unreliable'}, right matched {100 * r['right']:.1f} %")
    ok = [r["reliable"] and r["auto_err"] <= 0.25 for r in rows]
    wrong = [r["reliable"] and r["auto_err"] > 1.0 for r in rows]
    ratio = [r["auto_s"] / r["given_s"] for r in rows]
    right = [r["right"] for r in rows if r["reliable"]]
    tracks = np.array([r["tracks"] for r in rows])
    return (f"{model:<5} {len(rows):6d} {tracks.mean():7.1f} {np.mean([r['covisible'] for r in rows]):10.1f} "
            f"{np.median([r['given_s'] for r in rows]):8.1f} {np.median([r['auto_s'] for r in rows]):7.1f} "
            f"{np.median(ratio):6.1f} {max(ratio):6.1f} {sum(ok):5d}/{len(rows):<3d} {sum(wrong):6d} "
            f"{100 * np.median(right) if right else float('nan'):10.1f} {100 * min(right) if right else float('nan'):8.1f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenes", type=int, default=10, help="F scenes")
    parser.add_argument("--h-scenes", type=int, default=5, help="planar H scenes")
    parser.add_argument("--frames", type=int, default=10_000)
    parser.add_argument("--objects", type=int, default=12)
    parser.add_argument("--clutter", type=int, default=10, help="clutter tracks per camera")
    parser.add_argument("--fragment", type=float, default=1500.0, help="mean fragment length, frames")
    parser.add_argument("--visible", type=float, default=0.85, help="probability that a camera sees an object")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    print(f"{args.frames} frames per camera, {args.objects} objects each seen with probability {args.visible}, "
          f"{args.clutter} clutter tracks per camera")
    summary = [run(model, count, args.frames, args.objects, args.clutter, args.fragment, args.visible, args.seed)
               for model, count in (("F", args.scenes), ("H", args.h_scenes)) if count]
    print("\nmodel scenes  tracks  co-visible  given s  auto s  ratio    max   ok      wrong  right % med  right % min")
    print("\n".join(summary))


if __name__ == "__main__":
    main()
