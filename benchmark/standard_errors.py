"""Do the standard errors of method="auto" cover the truth?

    python benchmark/standard_errors.py [--scenes 24] [--noise 1.0]

Synthetic pairs of 2000 samples (shifts uniform in +-300 frames, camera 2's clock 0.03 % fast,
both claiming 30 fps) synchronized with no prior; prints the median error of beta and the share of
pairs whose error is within 1 and 2 of its beta_std (a calibrated error: about 68 and 95 %).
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
    args = parser.parse_args()
    rng = np.random.default_rng(11)
    errors, normalised = [], []
    for k in range(args.scenes):
        scene = make_scene(2000, beta=float(rng.uniform(-300, 300)), seed=500 + k, noise=args.noise, rho=1.0003)
        r = camsync.synchronize(scene.cam1, scene.cam2, fps1=30.0, fps2=30.0, seed=k)
        errors.append(abs(r.beta - scene.beta))
        normalised.append(errors[-1] / r.beta_std)
    z = np.array(normalised)
    print(f"{args.scenes} pairs, {args.noise:g} px noise: median |beta error| {np.median(errors):.4f} frames, "
          f"median error / beta_std {np.median(z):.2f}, within 1 std {100 * np.mean(z < 1):.0f} %, "
          f"within 2 std {100 * np.mean(z < 2):.0f} %")


if __name__ == "__main__":
    main()
