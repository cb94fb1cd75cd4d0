"""Two builds of camsync side by side on the iterative-sync target, interleaved in one process.

    python benchmark/compare_builds.py OLD_DIR NEW_DIR [--scenes 20] [--method iterative|auto]

OLD_DIR and NEW_DIR each hold a `camsync` package with its built `_core` (for example a checkout's
`python/` folder after copying the extension in). Both synchronize the same pairs, alternating
which goes first, so that the machine's drifting speed affects both alike: the medians and their
ratio are what to quote, not the absolute times. --method iterative (default): 10k samples per
camera, shifts of 45-50 frames, Algorithm 1 from beta0 = 0. --method auto: 3k samples per camera,
shifts anywhere in +-1000 frames, no prior; the answers of both builds are compared too.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import time

import numpy as np


def load(directory: str):
    """The camsync package in `directory`, imported afresh (its modules import each other relatively)."""
    for name in [m for m in sys.modules if m == "camsync" or m.startswith("camsync.")]:
        del sys.modules[name]
    sys.path.insert(0, directory)
    try:
        return importlib.import_module("camsync")
    finally:
        sys.path.pop(0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--scenes", type=int, default=20)
    parser.add_argument("--method", choices=("iterative", "auto"), default="iterative")
    args = parser.parse_args()
    builds = {"old": load(args.old), "new": load(args.new)}
    make_scene = builds["new"].synthetic.make_scene
    rng = np.random.default_rng(7)
    if args.method == "iterative":
        samples, shifts = 10_000, rng.uniform(45.0, 50.0, args.scenes) * rng.choice([-1, 1], args.scenes)
    else:
        samples, shifts = 3000, rng.uniform(-1000.0, 1000.0, args.scenes)
    seconds = {name: [] for name in builds}
    errors = {name: [] for name in builds}
    for k, beta in enumerate(shifts):
        scene = make_scene(samples, beta=float(beta), seed=200 + k)
        for name in (("old", "new") if k % 2 == 0 else ("new", "old")):
            start = time.perf_counter()
            r = builds[name].synchronize(scene.cam1, scene.cam2, rho=1.0, method=args.method, seed=k)
            seconds[name].append(time.perf_counter() - start)
            errors[name].append(abs(r.beta - beta))
    print(f"{args.scenes} pairs, {samples} samples, {args.method}, interleaved")
    for name, directory in (("old", args.old), ("new", args.new)):
        e = np.array(errors[name])
        print(f"{name} ({directory}): median {1e3 * np.median(seconds[name]):.1f} ms, "
              f"within 1 frame {100 * np.mean(e < 1.0):.0f} %, median error {np.median(e):.4f} frames")
    print(f"new / old median time: {np.median(seconds['new']) / np.median(seconds['old']):.2f}")


if __name__ == "__main__":
    main()
