"""The paper's synthetic experiments (Albl et al. 2017, section 5 and appendix), rerun with camsync.

Setting: the package's scene generator (1000x1000 px, focal 1000 px, ~8 px per frame, 0.5 px noise,
10 % outliers), F and H. Every run is a CSV row; every figure a PNG. quick=True runs a reduced
grid (fewer scenes and shifts) in well under two minutes; scenes=N sets the scenes per point.

- fig3: one RANSAC from beta0 = 0 with interpolation distance d: estimated beta and inlier ratio
  vs beta_gt, beside the classical 7-point F / 4-point H.
- fig5: sub-frame error of synchronize(method="iterative") vs beta_gt for several noise levels.
- fig8: rotation and translation error of the pose from the estimated F (known K) vs beta_gt,
  beside the 7-point F.
- table1: RANSACs per synchronization of the variants pmax0 / pmax6 / pmaxvar per |beta_gt| bin.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..geometry.models import CLASSICAL_SOLVER, errors
from ..geometry.robust import estimate
from ..pair.options import SyncOptions, WalkOptions
from ..pair.sync import synchronize
from ..synthetic import make_scene


def _progress(items, desc):
    from tqdm import tqdm

    return tqdm(items, desc=desc, leave=False, disable=None)


def write_csv(rows: list[dict], path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _mean_by(rows, key, value, **where):
    """{key value: mean of value} over the rows matching where."""
    groups = {}
    for r in rows:
        if all(r[k] == v for k, v in where.items()):
            groups.setdefault(r[key], []).append(r[value])
    return {k: float(np.mean(v)) for k, v in sorted(groups.items())}


# Fig. 3's summary: a shift counts as recovered where this share of the scenes is within this many frames.
RECOVERED_FRAMES = 0.5
RECOVERED_SHARE = 0.8


def recovered_shifts(rows, **where) -> str:
    """The beta_gt of the rows matching where that count as recovered, as ranges of the grid."""
    hits = {}
    for r in rows:
        if all(r[k] == v for k, v in where.items()):
            hits.setdefault(r["beta_gt"], []).append(abs(r["beta"] - r["beta_gt"]) <= RECOVERED_FRAMES)
    grid = sorted(hits)
    good = [i for i, b in enumerate(grid) if np.mean(hits[b]) >= RECOVERED_SHARE]
    ranges = []
    for i in good:
        if ranges and ranges[-1][1] == i - 1:
            ranges[-1][1] = i
        else:
            ranges.append([i, i])
    return ", ".join(f"{grid[a]:+.1f}" if a == b else f"{grid[a]:+.1f} ... {grid[b]:+.1f}" for a, b in ranges) or "none"


def fig3(out: Path, quick: bool = False, seed: int = 0, scenes: int | None = None, echo=print) -> list[dict]:
    shifts = np.arange(-20, 21, 4 if quick else 1, dtype=float)
    distances = (1, 4, 16) if quick else (1, 2, 4, 8, 16, 32)
    scenes = scenes or (3 if quick else 100)
    rows = []
    for model in ("F", "H"):
        for beta in _progress(shifts, f"fig3 {model}"):
            for k in range(scenes):
                scene = make_scene(1000, model=model, beta=float(beta) + 0.3, seed=seed + 1000 * k + int(beta) + 50)
                for d in distances:
                    e = estimate(scene.cam1, scene.cam2, model=model, d=d, seed=k)
                    rows.append(dict(model=model, solver=f"d={d}", beta_gt=scene.beta, beta=e.beta,
                                     inlier_ratio=e.inlier_ratio))
                e = estimate(scene.cam1, scene.cam2, model=model, solver=CLASSICAL_SOLVER[model], seed=k)
                rows.append(dict(model=model, solver=CLASSICAL_SOLVER[model], beta_gt=scene.beta, beta=e.beta,
                                 inlier_ratio=e.inlier_ratio))
    write_csv(rows, out / "fig3.csv")
    echo(f"beta_gt recovered (within {RECOVERED_FRAMES} frame in {100 * RECOVERED_SHARE:.0f} % of {scenes} scenes):")
    for model in ("F", "H"):
        for solver in [f"d={d}" for d in distances] + [CLASSICAL_SOLVER[model]]:
            echo(f"{model}  {solver:<8}{recovered_shifts(rows, model=model, solver=solver)}")
    plt = _plt()
    fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    for col, model in enumerate(("F", "H")):
        for solver in [f"d={d}" for d in distances] + [CLASSICAL_SOLVER[model]]:
            beta = _mean_by(rows, "beta_gt", "beta", model=model, solver=solver)
            ratio = _mean_by(rows, "beta_gt", "inlier_ratio", model=model, solver=solver)
            style = "k--" if solver == CLASSICAL_SOLVER[model] else "-"
            axes[0, col].plot(list(beta), list(beta.values()), style, label=solver)
            axes[1, col].plot(list(ratio), list(ratio.values()), style, label=solver)
        axes[0, col].plot(shifts, shifts, ":", color="0.6")
        axes[0, col].set_title(f"{model}: estimated beta (one RANSAC from beta0 = 0)")
        axes[1, col].set_title(f"{model}: inlier ratio")
        axes[1, col].set_xlabel("beta_gt (frames)")
        axes[0, col].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "fig3.png", dpi=100)
    plt.close(fig)
    return rows


def fig5(out: Path, quick: bool = False, seed: int = 0, scenes: int | None = None, echo=print) -> list[dict]:
    shifts = np.arange(-20, 21, 10 if quick else 2, dtype=float)
    noises = (0.0, 0.5, 1.0, 2.0)
    scenes = scenes or (2 if quick else 20)
    rows = []
    for noise in _progress(noises, "fig5"):
        for beta in shifts:
            for k in range(scenes):
                scene = make_scene(1000, beta=float(beta) + 0.37, noise=noise, seed=seed + 7000 + 100 * k + int(beta))
                r = synchronize(scene.cam1, scene.cam2, rho=1.0, method="iterative", seed=k)
                rows.append(dict(noise=noise, beta_gt=scene.beta, beta=r.beta, error=abs(r.beta - scene.beta),
                                 reliable=r.reliable))
    write_csv(rows, out / "fig5.csv")
    echo(f"{'noise px':>8}{'median error':>14}{'within 0.25':>13}{'reliable':>10}{'reliable, > 1 off':>19}")
    for noise in noises:
        sel = [r for r in rows if r["noise"] == noise]
        error = np.array([r["error"] for r in sel])
        reliable = np.array([r["reliable"] for r in sel])
        echo(f"{noise:>8}{np.median(error):>14.3f}{100 * np.mean(error <= 0.25):>12.0f}%{100 * np.mean(reliable):>9.0f}%"
             f"{int(np.sum(reliable & (error > 1))):>19}")
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for noise in noises:
        median = {}
        for r in rows:
            if r["noise"] == noise:
                median.setdefault(round(r["beta_gt"]), []).append(r["error"])
        ax.semilogy(list(median), [np.median(v) for v in median.values()], "o-", label=f"noise {noise} px")
    ax.set_xlabel("beta_gt (frames)")
    ax.set_ylabel("median |beta - beta_gt| (frames)")
    ax.set_title("sub-frame accuracy of Algorithm 1 (+ final RANSAC)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "fig5.png", dpi=100)
    plt.close(fig)
    return rows


def _pose_errors(F, scene, data) -> tuple[float, float]:
    """Rotation and translation-direction errors (degrees) of the pose from F with known K."""
    import cv2

    if F is None:
        return 180.0, 180.0
    E = scene.K.T @ F @ scene.K
    _, R, t, _ = cv2.recoverPose(E, data.x1, data.u, scene.K)
    angle = np.degrees(np.arccos(np.clip((np.trace(R @ scene.R.T) - 1) / 2, -1, 1)))
    t_true = scene.t / np.linalg.norm(scene.t)
    t_angle = np.degrees(np.arccos(np.clip(abs(float(t.ravel() @ t_true)), -1, 1)))
    return float(angle), float(t_angle)


def fig8(out: Path, quick: bool = False, seed: int = 0, scenes: int | None = None, echo=print) -> list[dict]:
    from ..tracks.curve import correspondences, track_curves

    shifts = np.arange(0, 21, 5 if quick else 1, dtype=float)
    scenes = scenes or (3 if quick else 100)
    rows = []
    for beta in _progress(shifts, "fig8"):
        for k in range(scenes):
            scene = make_scene(1000, beta=float(beta) + 0.3, seed=seed + 9000 + 100 * k + int(beta))
            curves = track_curves(scene.cam2)
            for solver in ("f_beta_8pt", "f_7pt"):
                e = estimate(scene.cam1, scene.cam2, d=4 if solver == "f_beta_8pt" else 1, solver=solver, seed=k)
                # The pose from the points F explains, camera 2 taken at the estimated shift.
                data = correspondences(scene.cam1, curves, e.beta, 1.0, 1.0)
                if e.matrix is not None:
                    explained = errors(e.matrix, data.x1, data.u, "sampson") < 2.0
                    data = data.rows(explained) if explained.sum() >= 8 else data
                rotation, translation = _pose_errors(e.matrix, scene, data)
                rows.append(dict(solver=solver, beta_gt=scene.beta, rotation_deg=rotation, translation_deg=translation))
    write_csv(rows, out / "fig8.csv")
    columns = [b for b in sorted({r["beta_gt"] for r in rows}) if round(b - 0.3) in (0, 2, 5, 10, 15, 20)]
    echo("median errors (degrees) at beta_gt " + " ".join(f"{b:>7.1f}" for b in columns))
    for solver in ("f_beta_8pt", "f_7pt"):
        for key in ("rotation_deg", "translation_deg"):
            cells = [np.median([r[key] for r in rows if r["solver"] == solver and r["beta_gt"] == b]) for b in columns]
            echo(f"{solver:<12}{key.replace('_deg', ''):<22}" + " ".join(f"{c:>7.1f}" for c in cells))
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for solver in ("f_beta_8pt", "f_7pt"):
        for ax, key in zip(axes, ("rotation_deg", "translation_deg")):
            values = {}
            for r in rows:
                if r["solver"] == solver:
                    values.setdefault(round(r["beta_gt"]), []).append(r[key])
            ax.plot(list(values), [np.median(v) for v in values.values()], "o-",
                    label=f"{solver} (d=4)" if solver == "f_beta_8pt" else solver)
            ax.set_title(f"median {key.replace('_deg', '')} error (degrees)")
            ax.set_xlabel("beta_gt (frames)")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(out / "fig8.png", dpi=100)
    plt.close(fig)
    return rows


def table1(out: Path, quick: bool = False, seed: int = 0, echo=print, scenes: int | None = None) -> list[dict]:
    bins = [(0, 10), (10, 20), (20, 30), (30, 40), (40, 50)]
    scenes = scenes or (3 if quick else 20)
    rows = []
    for low, high in _progress(bins, "table1"):
        for k in range(scenes):
            rng = np.random.default_rng(seed + 31 * k + low)
            beta = float(rng.uniform(low, high)) * rng.choice([-1, 1])
            scene = make_scene(1000, beta=beta, seed=seed + 5000 + 31 * k + low)
            for variant in ("pmax0", "pmax6", "pmaxvar"):
                r = synchronize(scene.cam1, scene.cam2, rho=1.0, method="iterative", seed=k,
                                options=SyncOptions(refine=False, walk=WalkOptions(variant=variant)))
                rows.append(dict(bin=f"{low}-{high}", variant=variant, beta_gt=beta, n_ransac=r.n_ransac,
                                 success=abs(r.beta - beta) < 1.0))
    write_csv(rows, out / "table1.csv")
    echo(f"{'|beta_gt|':<10}" + "".join(f"{v:>22}" for v in ("pmax0", "pmax6", "pmaxvar")))
    for low, high in bins:
        cells = []
        for variant in ("pmax0", "pmax6", "pmaxvar"):
            sel = [r for r in rows if r["bin"] == f"{low}-{high}" and r["variant"] == variant]
            cells.append(f"{np.mean([r['n_ransac'] for r in sel]):7.1f} RANSACs {100 * np.mean([r['success'] for r in sel]):4.0f}%")
        echo(f"{low}-{high:<7}" + "".join(f"{c:>22}" for c in cells))
    return rows
