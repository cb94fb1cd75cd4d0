"""Local optimisation of each new best model (LO-RANSAC) against the final best model only.

    python benchmark/local_optimization.py [--scenes 16] [--repeats 5]

Side by side in one run: one RANSAC (f_beta_8pt and f_7pt) on 1k and 10k correspondences of a
beta = 0 pair (10 % outliers per camera), time and inliers; then method="iterative" on --scenes
pairs of 3000 samples with 1 px noise and shifts in +-20 frames (the final RANSAC of the walk has
local optimisation), median error and time, the two modes alternating which goes first.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import camsync
from camsync import native
from camsync.geometry import robust
from camsync.geometry.robust import ransac, ransac_options
from camsync.synthetic import make_scene
from camsync.tracks.curve import correspondences, track_curves

MODES = {"each new best": True, "final only": False}


def one_ransac_rows(repeats: int) -> None:
    print(f"{'one RANSAC':<44}{'mode':<16}{'median ms':>10}{'inliers':>9}{'LO runs':>9}")
    for n in (1_000, 10_000):
        scene = make_scene(n, beta=0.0, seed=2)
        data = correspondences(scene.cam1, track_curves(scene.cam2), 0.0, 1.0, 1.0)
        for solver in ("f_beta_8pt", "f_7pt"):
            for mode, each in MODES.items():
                times, options = [], ransac_options(threshold=2.0, seed=1, optimize_each_best=each)
                for _ in range(repeats):
                    start = time.perf_counter()
                    e = ransac(data, solver=solver, beta0=0.0, d=1.0, error="sampson", options=options)
                    times.append(time.perf_counter() - start)
                runs = native.ransac(data.x1, data.u, data.v, solver, "sampson", options).stats.local_optimizations
                print(f"{f'{solver}, {len(data)} correspondences':<44}{mode:<16}{1e3 * np.median(times):>10.1f}"
                      f"{e.n_inliers:>9}{runs:>9}")


def iterative_rows(scenes: int) -> None:
    rng = np.random.default_rng(3)
    shifts = rng.uniform(-20, 20, scenes)
    errors = {m: [] for m in MODES}
    seconds = {m: [] for m in MODES}
    original = robust.native_options  # every RANSAC of the package builds its options through it
    for k, beta in enumerate(shifts):
        scene = make_scene(3000, beta=float(beta), seed=300 + k, noise=1.0)
        order = list(MODES.items()) if k % 2 == 0 else list(MODES.items())[::-1]
        for mode, each in order:
            robust.native_options = lambda each=each, **values: original(**values, optimize_each_best=each)
            start = time.perf_counter()
            r = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, method="iterative", seed=k)
            seconds[mode].append(time.perf_counter() - start)
            errors[mode].append(abs(r.beta - beta))
    robust.native_options = original
    print(f"\n{'iterative, ' + str(scenes) + ' pairs of 3000 samples, 1 px':<44}{'mode':<16}{'median ms':>10}"
          f"{'within 1':>9}{'median error':>14}")
    for mode in MODES:
        e = np.array(errors[mode])
        print(f"{'':<44}{mode:<16}{1e3 * np.median(seconds[mode]):>10.1f}{100 * np.mean(e < 1):>8.0f}%"
              f"{np.median(e[e < 1]):>14.4f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenes", type=int, default=16)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    one_ransac_rows(args.repeats)
    iterative_rows(args.scenes)


if __name__ == "__main__":
    main()
