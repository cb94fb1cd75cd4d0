"""Synchronization benchmark: camsync.synchronize on synthetic pairs, and one RANSAC beside OpenCV.

    python benchmark/sync.py [--repeats 3]

Rows: full synchronization (method "iterative" from beta0 = 0 and method "auto" with no prior)
on synthetic pairs of 1k and 10k samples per camera with shifts up to 50 frames; then one RANSAC
on the same correspondences (beta = 0 data, 10 % outliers per camera) with camsync's F+beta
8-point, camsync's 7-point and cv2.findFundamentalMat(USAC_DEFAULT), all in this run.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import camsync
from camsync.estimate import ransac
from camsync.synthetic import make_scene
from camsync.tracks import correspondences, trajectories


def timed(call, repeats):
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = call()
        times.append(time.perf_counter() - start)
    return float(np.median(times)), result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print(f"{'case':<44}{'median ms':>10}{'beta err':>10}{'RANSACs':>9}{'reliable':>9}")
    # method "auto" searches every shift the tracks allow (O(samples) candidates), so it is timed on
    # the 1k pair only until the coarse search becomes coarse-to-fine.
    for n, method, beta in ((1_000, "iterative", 17.3), (10_000, "iterative", 17.3), (1_000, "auto", -46.2)):
        scene = make_scene(n, beta=beta, seed=1)
        seconds, r = timed(lambda: camsync.synchronize(scene.cam1, scene.cam2, method=method, seed=1), args.repeats)
        print(f"{f'synchronize {method}, {n} samples, beta {beta:+g}':<44}{1e3 * seconds:>10.1f}"
              f"{r.beta - beta:>+10.3f}{r.n_ransac:>9}{str(r.reliable):>9}")

    import cv2

    print(f"\n{'one RANSAC on beta = 0 data':<44}{'median ms':>10}{'inliers':>10}{'iters':>9}")
    for n in (1_000, 10_000):
        scene = make_scene(n, beta=0.0, seed=2)
        data = correspondences(scene.cam1, trajectories(scene.cam2), 0.0, 1.0, 1.0)
        for solver in ("f_beta_8pt", "f_7pt"):
            seconds, e = timed(lambda: ransac(data, model="F", solver=solver, beta0=0.0, d=1.0, threshold=2.0,
                                              seed=1), args.repeats)
            print(f"{f'camsync {solver}, {n} correspondences':<44}{1e3 * seconds:>10.1f}{e.n_inliers:>10}{e.iterations:>9}")
        seconds, (F, mask) = timed(lambda: cv2.findFundamentalMat(data.x1, data.u, cv2.USAC_DEFAULT, 2.0, 0.9999),
                                   args.repeats)
        print(f"{f'OpenCV USAC_DEFAULT, {n} correspondences':<44}{1e3 * seconds:>10.1f}{int(mask.sum()):>10}{'':>9}")


if __name__ == "__main__":
    main()
