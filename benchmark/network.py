"""Network benchmark: the whole dataset4 network (7 cameras, 21 pairs, no prior) on this machine.

    python benchmark/network.py [--workers 1 2] [--exhaustive]

Needs the drone data (camsync.formats.drone: $CAMSYNC_DATA); prints the wall time per worker count, in
one run, and how many cameras were placed reliably. Target: <= 30 s wall on 2 cores.
--exhaustive adds pair 4-6 with method "auto" beside exhaustive search over every integer shift
(camsync.experiments.baselines), both at the nominal rho, and their mapping error against the ground truth.
--no-fps adds pairs 4-6 and 0-1 synchronized with no frame rate known (rho=None).
"""

from __future__ import annotations

import argparse
import time

import camsync
from camsync.experiments.baselines import exhaustive_search
from camsync.formats import drone


def auto_vs_exhaustive(ds, a: int = 4, b: int = 6) -> None:
    cam1, cam2 = ds.cameras[a].undistort(ds.tracks[a]), ds.cameras[b].undistort(ds.tracks[b])
    nominal = ds.cameras[b].fps / ds.cameras[a].fps
    rho, beta = ds.ground_truth(a, b)
    middle = float(cam1.tracks[0][:, 0].mean())
    start = time.perf_counter()
    auto = camsync.synchronize(cam1, cam2, rho=nominal, seed=1)
    auto_s = time.perf_counter() - start
    start = time.perf_counter()
    exhaustive = exhaustive_search(cam1, cam2, rho=nominal, seed=1)
    exhaustive_s = time.perf_counter() - start
    print(f"\npair {a}-{b}: {'s':>7}{'RANSACs':>9}{'error at the middle':>21}")
    print(f"{'auto':<10}{auto_s:>9.1f}{auto.n_ransac:>9}{auto.mapping(middle) - (rho * middle + beta):>+21.2f}")
    print(f"{'exhaustive':<10}{exhaustive_s:>9.1f}{exhaustive.n_ransac:>9}"
          f"{nominal * middle + exhaustive.beta - (rho * middle + beta):>+21.2f}")
    print(f"exhaustive / auto time ratio: {exhaustive_s / auto_s:.0f}")


def without_frame_rates(ds, pairs=((4, 6), (0, 1))) -> None:
    print(f"\n{'rho=None':<10}{'s':>7}{'rho':>11}{'truth':>9}{'error at the middle':>21}{'reliable':>10}")
    for a, b in pairs:
        cam1, cam2 = ds.cameras[a].undistort(ds.tracks[a]), ds.cameras[b].undistort(ds.tracks[b])
        rho, beta = ds.ground_truth(a, b)
        middle = float(cam1.tracks[0][:, 0].mean())
        start = time.perf_counter()
        r = camsync.synchronize(cam1, cam2, seed=1)
        seconds = time.perf_counter() - start
        print(f"{f'pair {a}-{b}':<10}{seconds:>7.1f}{r.rho:>11.6f}{rho:>9.4f}"
              f"{r.mapping(middle) - (rho * middle + beta):>+21.2f}{str(r.reliable):>10}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--dataset", default="dataset4")
    parser.add_argument("--exhaustive", action="store_true", help="also pair 4-6 against exhaustive search")
    parser.add_argument("--no-fps", action="store_true", help="also two pairs with no frame rate known")
    args = parser.parse_args()
    ds = drone.load(args.dataset)
    print(f"{args.dataset}: {len(ds.tracks)} cameras, {len(ds.tracks) * (len(ds.tracks) - 1) // 2} pairs")
    print(f"{'workers':>8}{'wall s':>9}{'reliable cameras':>18}{'used pairs':>12}")
    for workers in args.workers:
        start = time.perf_counter()
        net = camsync.synchronize_network(ds.tracks, cameras=ds.cameras, workers=workers, seed=0)
        wall = time.perf_counter() - start
        print(f"{workers:>8}{wall:>9.1f}{f'{int(net.reliable.sum())}/{len(net.rho)}':>18}"
              f"{sum(p.used for p in net.pairs):>12}")
    if args.exhaustive:
        auto_vs_exhaustive(ds)
    if args.no_fps:
        without_frame_rates(ds)


if __name__ == "__main__":
    main()
