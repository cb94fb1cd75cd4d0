"""model="auto" against a given model: time and choice on synthetic general (F) and planar (H)
scenes, the two runs of each pair interleaved.

    python benchmark/model_choice.py [--scenes 10] [--frames 3000]

Rows: per scene kind, the median time of model F (or H, the scene's own) and of model auto, their
ratio, how often auto chose the scene's model, and the median error of both in frames.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import camsync
from camsync.synthetic import make_scene


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenes", type=int, default=10)
    parser.add_argument("--frames", type=int, default=3000)
    args = parser.parse_args()
    print(f"{args.scenes} scenes of {args.frames} samples per kind, rho given, shifts in +-50 frames")
    print(f"{'scene':<8}{'given ms':>10}{'auto ms':>10}{'auto / given':>14}{'auto chose':>12}"
          f"{'given error':>13}{'auto error':>12}")
    for kind in ("F", "H"):
        seconds = {"given": [], "auto": []}
        errors = {"given": [], "auto": []}
        chosen = 0
        for k in range(args.scenes):
            scene = make_scene(args.frames, model=kind, seed=700 + k)
            order = ("given", "auto") if k % 2 == 0 else ("auto", "given")
            for run in order:
                start = time.perf_counter()
                r = camsync.synchronize(scene.cam1, scene.cam2, model=kind if run == "given" else "auto", rho=1.0,
                                        seed=k)
                seconds[run].append(time.perf_counter() - start)
                errors[run].append(abs(r.beta - scene.beta))
                chosen += run == "auto" and r.model == kind
        given, auto = (1e3 * np.median(seconds[run]) for run in ("given", "auto"))
        print(f"{kind:<8}{given:>10.0f}{auto:>10.0f}{auto / given:>14.2f}{f'{chosen}/{args.scenes}':>12}"
              f"{np.median(errors['given']):>13.4f}{np.median(errors['auto']):>12.4f}")


if __name__ == "__main__":
    main()
