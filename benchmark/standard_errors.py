"""Do the standard errors of method="auto" cover the truth?

    python benchmark/standard_errors.py [--scenes 24] [--noise 1.0] [--samples 2000] [--speed 8] [--model F]

Synthetic pairs (shifts uniform in +-300 frames, or +-40 on fewer than 1000 samples; camera 2's
clock 0.03 % fast, both claiming 30 fps) synchronized with no prior; prints, over the pairs marked
reliable, the median error of beta and the share whose error is within 1 and 2 of its beta_std (a
calibrated error: about 68 and 95 %), and the largest error.
"""

from __future__ import annotations

import argparse

import numpy as np

import camsync
from camsync.synthetic import make_scene


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenes", type=int, default=24)
    parser.add_argument("--noise", type=float, default=1.0)
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--speed", type=float, default=8.0, help="median image speed in camera 1, px per frame")
    parser.add_argument("--model", choices=("F", "H"), default="F")
    args = parser.parse_args()
    rng = np.random.default_rng(11)
    reach = 300 if args.samples >= 1000 else 40
    errors, normalised = [], []
    for k in range(args.scenes):
        scene = make_scene(args.samples, model=args.model, beta=float(rng.uniform(-reach, reach)), seed=500 + k,
                           noise=args.noise, rho=1.0003, speed=args.speed)
        r = camsync.synchronize(scene.cam1, scene.cam2, model=args.model, fps1=30.0, fps2=30.0, seed=k)
        if r.reliable:
            errors.append(abs(r.beta - scene.beta))
            normalised.append(errors[-1] / r.beta_std)
    z = np.array(normalised)
    print(f"{args.model}, {args.samples} samples, {args.speed:g} px/frame, {args.noise:g} px noise: "
          f"{len(z)} of {args.scenes} pairs reliable; median |beta error| {np.median(errors):.4f} frames, "
          f"max {np.max(errors):.3f}; median error / beta_std {np.median(z):.2f}, within 1 std {100 * np.mean(z < 1):.0f} %, "
          f"within 2 std {100 * np.mean(z < 2):.0f} %")


if __name__ == "__main__":
    main()
