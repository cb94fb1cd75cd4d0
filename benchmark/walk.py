"""What the RANSACs inside Algorithm 1 cost and buy: success and time of the walk per setting.

    python benchmark/walk.py [--scenes 100] [--samples 10000] [--min-shift 0] [--max-shift 40]
                             [--outliers 0.1] [--settings 500:0.9999:3 200:0.99:2]
                             [--solver f_beta_8pt f_beta_9pt]

Each setting is ITERATIONS:CONFIDENCE[:SIGMAS] of every RANSAC of the walk (SIGMAS: the scoring's
early-rejection test; default the walk's). By default the setting before this benchmark existed
(500 iterations, 0.9999, 3 sigmas) against the walk's own (camsync.pair.iterative WALK_*), with the
walk's solver (WALK_SOLVER) or each --solver in turn. The same synthetic scenes (|shift| uniform in
[min-shift, max-shift], either sign, from beta0 = 0) are walked with each setting in turn, in one
run; success = the walk ends within 1 frame of the truth (the paper's Table 1).
"""

from __future__ import annotations

import argparse
import itertools
import time

import numpy as np

from camsync.pair.iterative import WALK_CONFIDENCE, WALK_ITERATIONS, WALK_REJECTION_SIGMAS, iterative_sync
from camsync.pair.options import WALK_SOLVER, SyncOptions, WalkOptions, resolved
from camsync.synthetic import make_scene
from camsync.tracks.curve import track_curves


def setting(text: str) -> tuple[int, float, float]:
    iterations, confidence, *sigmas = text.split(":")
    return int(iterations), float(confidence), float(sigmas[0]) if sigmas else WALK_REJECTION_SIGMAS


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenes", type=int, default=100)
    parser.add_argument("--samples", type=int, default=10_000)
    parser.add_argument("--min-shift", type=float, default=0.0)
    parser.add_argument("--max-shift", type=float, default=40.0)
    parser.add_argument("--outliers", type=float, default=0.1, help="gross outlier share per camera")
    parser.add_argument("--solver", nargs="+", default=[WALK_SOLVER["F"]])
    parser.add_argument("--settings", nargs="+", type=setting,
                        default=[(500, 0.9999, 3.0), (WALK_ITERATIONS, WALK_CONFIDENCE, WALK_REJECTION_SIGMAS)])
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    shifts = rng.uniform(args.min_shift, args.max_shift, args.scenes) * rng.choice([-1, 1], args.scenes)
    scenes = [make_scene(args.samples, beta=float(b), outlier_ratio=args.outliers, seed=100 + k)
              for k, b in enumerate(shifts)]
    print(f"{args.scenes} scenes, {args.samples} samples, {args.min_shift:g} <= |shift| <= {args.max_shift:g}, "
          f"{100 * args.outliers:g} % outliers")
    print(f"{'solver':>12}{'iterations':>11}{'confidence':>12}{'sigmas':>8}{'success':>9}{'median ms':>11}"
          f"{'RANSACs':>9}")
    for solver, (iterations, confidence, sigmas) in itertools.product(args.solver, args.settings):
        ok, seconds, ransacs = [], [], []
        for k, scene in enumerate(scenes):
            start = time.perf_counter()
            options = resolved(SyncOptions(model="F", rho=1.0, seed=k, walk=WalkOptions(solver=solver)))
            settings = dict(max_iterations=iterations, confidence=confidence, rejection_sigmas=sigmas,
                            local_optimization=False)
            walk = iterative_sync(scene.cam1, track_curves(scene.cam2), options, ransac_settings=settings)
            seconds.append(time.perf_counter() - start)
            ok.append(abs(walk.beta - scene.beta) < 1.0)
            ransacs.append(walk.n_ransac)
        print(f"{solver:>12}{iterations:>11}{confidence:>12g}{sigmas:>8g}{100 * np.mean(ok):>8.0f}%"
              f"{1e3 * np.median(seconds):>11.0f}{np.median(ransacs):>9.0f}")


if __name__ == "__main__":
    main()
