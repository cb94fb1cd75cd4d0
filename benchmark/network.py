"""Network benchmark: the whole dataset4 network (7 cameras, 21 pairs, no prior) on this machine.

    python benchmark/network.py [--workers 1 2]

Needs the drone data (camsync.drone: $CAMSYNC_DATA); prints the wall time per worker count, in
one run, and how many cameras were placed reliably. Target: <= 30 s wall on 2 cores.
"""

from __future__ import annotations

import argparse
import time

import camsync
from camsync import drone


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--dataset", default="dataset4")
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


if __name__ == "__main__":
    main()
