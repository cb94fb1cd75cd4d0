"""The drone recordings against their RTK logs (camsync experiments rtk).

Every camera of datasets 1, 2 and 4 is synchronized with its data set's RTK log
(camsync.synchronize_3d: no prior on the offset, the log's rate found). Two cameras a and b that
both fit their logs imply the pair's mapping: camera a's frame i is the log's time
k = rho_a * i + beta_a, which is camera b's frame j = (k - beta_b) / rho_b. Every camera pair of
the network (camsync.synchronize_network, no prior) is judged against that log-derived truth at
the first, middle and last frame of its overlap, beside the published table (dataset4) at the
same frames. A camera "fits" its log when the log's clock is reliable and explains
FIT_SHARE of the samples that meet the log.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from ..formats import drone
from ..log3d.sync3d import synchronize_3d
from ..network.run import synchronize_network
from ..network.timeline import inlier_frames
from ..progress import progress_bar
from .drone import _fmt, _places, at_places, write_rows

FIT_SHARE = 0.7
TARGET = 0.3  # frames: the median pair error the log-derived truth is to confirm
DATASETS = ("dataset4", "dataset1", "dataset2")


def log_path(name: str) -> Path:
    root = drone.data_root()
    if root is None:
        raise ValueError("drone data not found: set CAMSYNC_DATA to the folder holding calibration/ and datasetK/")
    return root / name / "trajectory" / "rtk.txt"


def camera_rows(ds, log: Path, seed: int) -> tuple[list[dict], list]:
    """Per camera: its clock and pose against the log; and the results."""
    rows, results = [], []
    for k, (tracks, camera) in enumerate(zip(ds.tracks, ds.cameras)):
        start = time.perf_counter()
        result = synchronize_3d(tracks, log, camera=camera, seed=seed + k)
        share = result.n_inliers / max(result.n_overlap, 1)
        rows.append(dict(camera=k, device=ds.devices[k], reliable=result.reliable, log_rate=result.log_rate, rho=result.rho,
                         beta=result.beta, beta_std=result.beta_std, inliers=result.n_inliers,
                         overlap=result.n_overlap, share=share, rmse=result.rmse,
                         fits=result.reliable and share >= FIT_SHARE, seconds=time.perf_counter() - start,
                         reasons="; ".join(result.reasons)))
        results.append(result)
    return rows, results


def log_truth(a, b, frames: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Camera b's frames at camera a's frames by way of the log, and their standard errors."""
    k = a.mapping(frames)
    j = b.frames(k)
    std = np.sqrt(a.mapping_std(frames) ** 2 + b.mapping_std(j) ** 2) / b.rho
    return j, std


def pair_rows(ds, net, logged: list, fits: list[bool]) -> list[dict]:
    rows = []
    for link in net.pairs:
        a, b, r = link.a, link.b, link.result
        row = dict(pair=f"{a}-{b}", reliable=r.reliable, beta=r.beta, rho=r.rho, fits=fits[a] and fits[b])
        if row["fits"]:
            inliers = inlier_frames(r)
            frames = np.array([inliers.min(), np.median(inliers), inliers.max()])
            truth, std = log_truth(logged[a], logged[b], frames)
            row.update(**at_places("err", r.mapping(frames) - truth), **at_places("truth_std", std))
            table = ds.ground_truth(a, b)
            if table is not None:
                row.update(at_places("table", table[0] * frames + table[1] - truth))
        rows.append(row)
    return rows


def run(out: Path | None = None, *, datasets=DATASETS, seed: int = 0, workers: int | None = None,
        echo=print) -> dict:
    """Run the experiment, print the tables, write CSVs to out; returns the rows."""
    results = {}
    for name in datasets:
        ds = drone.load(name)
        log = log_path(name)
        cameras, logged = camera_rows(ds, log, seed)
        echo(f"\n{name}: {len(ds.tracks)} cameras against {log.name}")
        echo("camera  device              reliable  log rate    rho          beta        beta_std  inliers/overlap"
             "  rmse px  time s")
        for row in cameras:
            echo(f"{row['camera']:<7} {row['device']:<19} {'yes' if row['reliable'] else 'no ':<9} "
                 f"{_fmt(row['log_rate'], '9.5f'):>9}  {_fmt(row['rho'], '.8f'):>11} {_fmt(row['beta'], '+10.3f'):>11} "
                 f"{_fmt(row['beta_std'], '9.4f'):>9} {row['inliers']:>7}/{row['overlap']:<7}  "
                 f"{_fmt(row['rmse'], '6.2f'):>7} {row['seconds']:7.1f}"
                 + ("" if row["reliable"] else f"  ({row['reasons']})"))
        fits = [row["fits"] for row in cameras]
        progress, close = progress_bar(True, f"{name} pairs")
        try:
            net = synchronize_network(ds.tracks, cameras=ds.cameras, seed=seed, workers=workers, progress=progress,
                                      names=[f"cam{k} ({d})" for k, d in enumerate(ds.devices)])
        finally:
            close()
        pairs = pair_rows(ds, net, logged, fits)
        has_table = ds.alpha is not None
        echo("pair  reliable  cameras fit  camsync - log truth start/middle/end (frames)  truth std"
             + ("   table - log truth start/middle/end" if has_table else ""))
        for row in pairs:
            line = f"{row['pair']:<5} {'yes' if row['reliable'] else 'no ':<9} {'yes' if row['fits'] else 'no ':<12}"
            if row["fits"]:
                line += (" " + " ".join(f"{v:+8.3f}" for v in _places(row, "err")) + "        "
                         f"{max(_places(row, 'truth_std')):8.4f}")
                if has_table:
                    line += "   " + " ".join(f"{v:+8.2f}" for v in _places(row, "table"))
            echo(line)
        judged = [r for r in pairs if r["fits"] and r["reliable"]]
        errors = [abs(r["err_middle"]) for r in judged]
        worst = [max(abs(v) for v in _places(r, "err")) for r in judged]
        wrong = [r for r in pairs if r["fits"] and r["reliable"] and max(abs(v) for v in _places(r, "err")) > 2.0]
        summary = dict(pairs_judged=len(judged), median_error=float(np.median(errors)) if errors else float("nan"),
                       worst_error=max(worst, default=float("nan")), wrong=len(wrong))
        echo(f"pairs whose cameras fit their logs: {sum(r['fits'] for r in pairs)} of {len(pairs)}; reliable among them: "
             f"{len(judged)}; |camsync - log truth| at the middle: median {summary['median_error']:.3f} frames "
             f"(target {TARGET}); worst over the overlap {summary['worst_error']:.3f}; over 2 frames: {len(wrong)}")
        if has_table:
            table = [abs(r["table_middle"]) for r in pairs if r["fits"]]
            echo(f"published table - log truth at the middle: median {np.median(table):.2f} frames, "
                 f"largest {max(table):.2f}")
        results[name] = dict(cameras=cameras, pairs=pairs, summary=summary)
        if out is not None:
            for kind, rows in (("cameras", cameras), ("pairs", pairs)):
                write_rows(out / f"rtk_{name}_{kind}.csv", rows)
    return results

