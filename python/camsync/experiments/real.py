"""The paper's real-data protocol (section 7) on dataset4: start every algorithm from the
ground-truth mapping shifted by beta0 in [-50, 50] frames and count the runs that end within one
frame of the ground truth (at the middle of the overlap), 5 runs per shift (the paper's Fig. 4,
third and fourth columns). Pairs: those whose ground truth fits best (F refitted at it keeps
>= 89 % of the overlap), so that "within one frame" measures the algorithm, not the ground truth.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..formats import drone
from ..pair.options import SyncOptions, WalkOptions
from ..pair.sync import synchronize
from . import baselines
from .paper import _plt, _progress, write_csv

PAIRS = ((4, 5), (5, 6), (2, 4), (4, 6))


def _algorithms(cam1, cam2, rho, beta0, seed):
    yield "T", baselines.classical(cam1, cam2, rho=rho, beta0=beta0, seed=seed).beta
    yield "T_beta-lin", baselines.nonlinear(cam1, cam2, rho=rho, beta0=beta0, seed=seed).beta
    yield "T_beta-spl", baselines.nonlinear(cam1, cam2, rho=rho, beta0=beta0, spline=True, seed=seed).beta
    yield "T_beta-new-lin-iter", baselines.nonlinear_iterative(cam1, cam2, rho=rho, beta0=beta0, seed=seed).beta
    walk = WalkOptions(variant="pmax6", beta0=beta0)
    yield "Algorithm 1 pmax6", synchronize(cam1, cam2, rho=rho, method="iterative", seed=seed,
                                           options=SyncOptions(walk=walk)).beta


def run(out: Path, quick: bool = False, seed: int = 0, echo=print, scenes: int | None = None) -> list[dict]:
    ds = drone.load("dataset4")
    pairs = PAIRS[:2] if quick else PAIRS
    # quick: the widest starts at which the full run converges every time (+-45; at +-50 it is 90-95 %)
    shifts = np.array([-45.0, -25.0, 0.0, 25.0, 45.0]) if quick else np.arange(-50, 51, 5, dtype=float)
    runs = scenes or (1 if quick else 5)
    rows = []
    for a, b in pairs:
        cam1, cam2 = ds.cameras[a].undistort(ds.tracks[a]), ds.cameras[b].undistort(ds.tracks[b])
        rho, beta = ds.ground_truth(a, b)
        for shift in _progress(shifts, f"real {a}-{b}"):
            for k in range(runs):
                for name, estimate in _algorithms(cam1, cam2, rho, beta + shift, seed + k):
                    error = estimate - beta  # rho is fixed: the mapping's error at any frame
                    rows.append(dict(pair=f"{a}-{b}", algorithm=name, shift=shift, run=k, error=error,
                                     success=abs(error) < 1.0))
    write_csv(rows, out / "real.csv")
    names = list(dict.fromkeys(r["algorithm"] for r in rows))
    plt = _plt()
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for name in names:
        rate = {s: np.mean([r["success"] for r in rows if r["algorithm"] == name and r["shift"] == s]) for s in shifts}
        ax.plot(list(rate), list(rate.values()), "o-", label=name)
    ax.set_xlabel("start shift from the ground truth (frames)")
    ax.set_ylabel("success rate (within 1 frame)")
    ax.set_title(f"dataset4, pairs {', '.join(f'{a}-{b}' for a, b in pairs)}")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "real.png", dpi=100)
    plt.close(fig)
    echo(f"{'algorithm':<22}" + "".join(f"{int(s):>6}" for s in shifts))
    for name in names:
        echo(f"{name:<22}" + "".join(
            f"{100 * np.mean([r['success'] for r in rows if r['algorithm'] == name and r['shift'] == s]):6.0f}" for s in shifts))
    return rows
