"""Solver benchmark: numerical stability and runtime, C++ core and Python side by side.

    python benchmark/solvers.py [--instances 100000] [--python-instances 5000] [--seed 1]

For every solver and scale (unit coordinates; pixels of a 1000x1000 image with ~8 px/frame
velocities) over random noise-free instances: the distribution of log10 of the error of the best
solution (||M - M_true|| + |beta - beta_true|), the failure rate (error > 1e-6), the mean number of
real solutions, and the time per call in the C++ core (a loop in C++, no Python) and through the
Python API. OpenCV's 7-point solver is timed from Python on the same instances as camsync's f_7pt.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from camsync import _benchmark
from camsync.geometry import solvers

PYTHON_CALLS = {
    "f_beta_8pt": lambda p: solvers.f_beta_8pt(p["x1"], p["x2"], p["v"]),
    "f_beta_8pt[companion]": lambda p: solvers.f_beta_8pt(p["x1"], p["x2"], p["v"], root_finder="companion"),
    "f_beta_9pt": lambda p: solvers.f_beta_9pt(p["x1"], p["x2"], p["v"], enforce_rank2=True),
    "f_beta_9pt[shift-invert]": lambda p: solvers.f_beta_9pt(p["x1"], p["x2"], p["v"], enforce_rank2=True,
                                                              method="shift-invert"),
    "h_beta_5pt": lambda p: solvers.h_beta_5pt(p["x1"], p["x2"], p["v"]),
    "h_beta_5pt[gep]": lambda p: solvers.h_beta_5pt(p["x1"], p["x2"], p["v"], method="gep"),
    "f_7pt": lambda p: solvers.f_7pt(p["x1"], p["x2"]),
    "f_8pt": lambda p: solvers.f_8pt(p["x1"], p["x2"]),
    "h_4pt": lambda p: solvers.h_4pt(p["x1"], p["x2"]),
}


def microseconds_per_call(call, problems) -> float:
    """Median over 5 passes of the mean time per call, in microseconds."""
    passes = []
    for _ in range(5):
        start = time.perf_counter()
        for p in problems:
            call(p)
        passes.append((time.perf_counter() - start) / len(problems) * 1e6)
    return float(np.median(passes))


def opencv_7pt(p):
    import cv2

    return cv2.findFundamentalMat(p["x1"], p["x2"], cv2.FM_7POINT)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--instances", type=int, default=100_000, help="instances per solver and scale (C++)")
    parser.add_argument("--python-instances", type=int, default=5_000, help="instances timed from Python")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    header = f"{'solver':<26}{'scale':<7}{'med log10':>10}{'p99 log10':>10}{'fail %':>8}{'sols':>6}{'C++ us':>8}{'Py us':>8}"
    print(header)
    print("-" * len(header))
    for solver in _benchmark.solvers():
        for scale in ("unit", "pixel"):
            row = _benchmark.run(solver, scale, args.instances, args.seed)
            problems = _benchmark.problems(solver, scale, args.python_instances, args.seed)
            python_us = microseconds_per_call(PYTHON_CALLS[solver], problems)
            print(
                f"{solver:<26}{scale:<7}{row['median_log10_error']:>10.2f}{row['p99_log10_error']:>10.2f}"
                f"{100 * row['failure_rate']:>8.3f}{row['mean_solutions']:>6.2f}"
                f"{row['microseconds_per_call']:>8.2f}{python_us:>8.2f}"
            )
            if solver == "f_7pt":
                print(f"{'  OpenCV FM_7POINT':<26}{scale:<7}{'':>10}{'':>10}{'':>8}{'':>6}{'':>8}"
                      f"{microseconds_per_call(opencv_7pt, problems):>8.2f}")


if __name__ == "__main__":
    main()
