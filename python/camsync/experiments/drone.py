"""The drone recordings with no prior: every dataset4 pair against the ground truth, the network,
and the cycle consistency of datasets 1 and 2 (camsync experiments drone).

A pair "fits" its ground truth when F refitted at the ground-truth mapping (7-point RANSAC,
2 px) keeps at least FIT_RATIO of the overlap; a pair that does not fit must come out unreliable.
The same refit at camsync's mapping is printed beside it: where the two disagree by more than a
frame, it tells which mapping the detections support.

The ground truth is itself a table of rounded, separately estimated entries: the entry of (b, a)
inverted, or the entries through a third camera c, give other mappings for (a, b). Their largest
distance from the direct entry at the same frames, the GT spread, is how far the ground truth
disagrees with itself (through cameras c whose pairs with a and b both fit). Its tables print
alpha to 4 decimals and beta to 2, so the true entry is only known to within half a unit of those
(alpha +-5e-5: up to 1.3 frames at frame 26 000): "in rounding" is the error against the ground
truth mapping within that rounding that comes closest to camsync's.
"""

from __future__ import annotations

import csv
import time
from pathlib import Path

import numpy as np
from scipy.optimize import linprog

from ..formats import drone
from ..geometry.robust import ransac, ransac_options
from ..network.run import synchronize_network
from ..network.timeline import inlier_frames
from ..progress import progress_bar
from ..synthetic.scenes import clutter_track
from ..tracks.container import Tracks
from ..tracks.curve import correspondences, track_curves

FIT_RATIO = 0.4
THRESHOLD = 2.0
PLACES = ("start", "middle", "end")  # of the overlap: its first, middle and last inlier frame


def at_places(prefix: str, values) -> dict:
    """{prefix_start: values[0], prefix_middle: values[1], prefix_end: values[2]}."""
    return {f"{prefix}_{place}": float(v) for place, v in zip(PLACES, values)}


def _places(row: dict, prefix: str) -> list[float]:
    return [row[f"{prefix}_{place}"] for place in PLACES]


def _fmt_places(row: dict, prefix: str = "err") -> str:
    return " ".join(f"{v:+8.2f}" for v in _places(row, prefix))


def refit_ratio(tracks1, tracks2, rho: float, beta: float, seed: int = 0) -> float:
    """Inlier ratio of F refitted (7-point RANSAC, no time shift) with camera 2 at rho * i + beta."""
    data = correspondences(tracks1, track_curves(tracks2), beta, rho, 1.0)
    e = ransac(data, solver="f_7pt", beta0=beta, d=1.0, error="sampson",
               options=ransac_options(threshold=THRESHOLD, seed=seed, max_iterations=2000))
    return e.inlier_ratio


def rounding_error(errors, frames, alpha_rounding: float, beta_rounding: float) -> float:
    """The smallest largest |error| at the frames over the ground-truth mappings the table's
    rounding allows: errors - (d_alpha * frames + d_beta) with |d_alpha| <= alpha_rounding and
    |d_beta| <= beta_rounding (a linear program in d_alpha, d_beta and the bound t)."""
    errors, frames = np.asarray(errors, float), np.asarray(frames, float)
    scale = max(np.abs(frames).max(), 1.0)  # d_alpha * scale keeps the program well scaled
    ones = np.ones_like(frames)
    # -t <= errors - a * frames / scale - b <= t, minimise t
    A = np.block([[-frames[:, None] / scale, -ones[:, None], -ones[:, None]],
                  [frames[:, None] / scale, ones[:, None], -ones[:, None]]])
    bounds = [(-alpha_rounding * scale, alpha_rounding * scale), (-beta_rounding, beta_rounding), (0, None)]
    result = linprog([0, 0, 1], A_ub=A, b_ub=np.concatenate([-errors, errors]), bounds=bounds)
    return float(result.x[2]) if result.success else float(np.abs(errors).max())


def _overlap_frames(link, tracks_a) -> np.ndarray:
    """First, middle and last inlier frame of camera a."""
    frames = inlier_frames(link.result)
    return np.array([frames.min(), np.median(frames), frames.max()])


def ground_truth_spread(ds, a: int, b: int, frames: np.ndarray, fits) -> np.ndarray:
    """Per frame of camera a: the largest distance of the ground truth's other mappings for (a, b)
    (the inverted entry of (b, a); through each camera c with fits(a, c) and fits(c, b)) from its
    direct entry, in frames of camera b."""
    A, B = ds.alpha, ds.beta
    direct = A[a, b] * frames + B[a, b]
    others = [(frames - B[b, a]) / A[b, a]]
    others += [A[c, b] * (A[a, c] * frames + B[a, c]) + B[c, b]
               for c in range(len(A)) if c not in (a, b) and fits(a, c) and fits(c, b)]
    return np.max(np.abs(np.array(others) - direct), axis=0)


def pair_rows(ds, net) -> list[dict]:
    rows = []
    checked = []  # (row, a, b, frames) of the pairs with ground truth, for their GT spread
    undistorted = [c.undistort(t) for c, t in zip(ds.cameras, ds.tracks)]
    for link in net.pairs:
        a, b, r = link.a, link.b, link.result
        row = dict(pair=f"{a}-{b}", reliable=r.reliable, beta=r.beta, rho=r.rho, beta_std=r.beta_std,
                   seconds=link.seconds, reasons="; ".join(r.reasons))
        truth = ds.ground_truth(a, b)
        if truth is not None:
            frames = _overlap_frames(link, ds.tracks[a])
            errors = r.mapping(frames) - (truth[0] * frames + truth[1])
            row.update(**at_places("err", errors),
                       err_rounded=rounding_error(errors, frames, ds.alpha_rounding, ds.beta_rounding),
                       gt_fit=refit_ratio(undistorted[a], undistorted[b], *truth),
                       our_fit=refit_ratio(undistorted[a], undistorted[b], r.rho, r.beta) if r.matrix is not None else 0.0)
            row["fits"] = row["gt_fit"] >= FIT_RATIO
            checked.append((row, a, b, frames))
        rows.append(row)
    fitting = {(a, b) for row, a, b, _ in checked if row["fits"]}
    fits = lambda i, j: (min(i, j), max(i, j)) in fitting  # noqa: E731
    for row, a, b, frames in checked:
        spread = ground_truth_spread(ds, a, b, frames, fits)
        row.update(at_places("gt_spread", spread))
    return rows


def camera_rows(ds, net) -> list[dict]:
    """Per camera: the network's mapping from the reference camera against the ground truth."""
    rows = []
    ref = net.reference
    for k in range(len(ds.tracks)):
        row = dict(camera=k, device=ds.devices[k], reliable=bool(net.reliable[k]), rho=net.rho[k], beta=net.beta[k])
        truth = ds.ground_truth(ref, k)
        if truth is not None and k != ref and net.reliable[k]:  # an unplaced camera has no mapping to judge
            link = net.pair(min(ref, k), max(ref, k))
            frames = ds.tracks[ref].tracks[0][:, 0] if link is None else _overlap_frames(link, ds.tracks[link.a])
            if link is not None and link.a != ref:  # frames of camera k: map them back to the reference
                frames = (frames - truth[1]) / truth[0]
            rho, beta = net.mapping(ref, k)
            e = rho * frames + beta - (truth[0] * frames + truth[1])
            row.update(at_places("err", e), err_rounded=rounding_error(e, frames, ds.alpha_rounding, ds.beta_rounding))
        rows.append(row)
    return rows


def _fmt(value, spec):
    return "" if value is None or (isinstance(value, float) and not np.isfinite(value)) else format(value, spec)


def with_clutter(tracks, count: int, rng, size) -> Tracks:
    """The drone's tracks and `count` random-walk tracks about as long and as fast, over the
    recording's frames, in a picture of `size` (width, height)."""
    drone_track = tracks.tracks[0]
    first, last = drone_track[0, 0], drone_track[-1, 0]
    speed = float(np.median(np.linalg.norm(np.diff(drone_track[:, 1:3], axis=0), axis=1)))
    added = []
    for _ in range(count):
        length = int(len(drone_track) * rng.uniform(0.3, 1.0))
        added.append(clutter_track(rng, int(rng.uniform(first, max(first, last - length))), length, speed, size))
    return Tracks(list(tracks) + added, tracks.name)


def run(out: Path | None = None, *, datasets=("dataset4", "dataset1", "dataset2"), workers: int | None = None,
        scheduler=None, seed: int = 0, clutter: int = 0, echo=print) -> dict:
    """Run the experiment, print the tables, write CSVs to out; returns the rows. clutter: that
    many random-walk tracks added to each camera's detections, the matching found (match="auto")."""
    results = {}
    rng = np.random.default_rng(seed)
    for name in datasets:
        ds = drone.load(name)
        cams = ds.tracks if not clutter else [with_clutter(t, clutter, rng, c.resolution)
                                              for t, c in zip(ds.tracks, ds.cameras)]
        start = time.perf_counter()
        progress, close = progress_bar(True, f"{name} pairs")
        try:
            net = synchronize_network(cams, cameras=ds.cameras, seed=seed, workers=workers, scheduler=scheduler,
                                      names=[f"cam{k} ({d})" for k, d in enumerate(ds.devices)], progress=progress,
                                      match="auto" if clutter else None)
        finally:
            close()
        wall = time.perf_counter() - start
        pairs, cameras = pair_rows(ds, net), camera_rows(ds, net)
        worst_cycle = max((e for _, e in net.cycle_errors), default=float("nan"))
        results[name] = dict(pairs=pairs, cameras=cameras, wall=wall, cycles=net.cycle_errors)
        echo(f"\n{name}: {len(ds.tracks)} cameras, {len(pairs)} pairs, network wall time {wall:.1f} s "
             f"(workers={workers or 'all cores'}), seed {seed}"
             + (f", {clutter} clutter tracks per camera, matching found" if clutter else ""))
        print_pairs(pairs, ds.alpha is not None, echo)
        if ds.alpha is not None:
            print_truth(ds, net, pairs, cameras, echo)
        echo(f"cycle consistency: {len(net.cycle_errors)} triangles of used pairs, worst {worst_cycle:.2f} frames")
        times = [row["seconds"] for row in pairs]
        echo(f"pair times: median {np.median(times):.1f} s, longest {max(times):.1f} s, "
             f"sum {sum(times):.1f} s in {wall:.1f} s wall")
        if out is not None:
            tag = f"_clutter{clutter}" if clutter else ""
            for kind, rows in (("pairs", pairs), ("cameras", cameras)):
                write_rows(out / f"drone_{name}{tag}_{kind}.csv", rows)
    return results


def write_rows(path: Path, rows: list[dict]) -> None:
    """The rows as a CSV file (columns: every key of any row, sorted), its folder made."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=sorted({k for r in rows for k in r}))
        writer.writeheader()
        writer.writerows(rows)


def print_pairs(pairs: list[dict], has_truth: bool, echo) -> None:
    """The table of every pair (with the errors against the ground truth where there is one)."""
    header = "pair  reliable   beta        rho        beta_std  time s"
    if has_truth:
        header += "  err start/middle/end (frames)  in rounding  GT spread  GT fit  our fit  fits"
    echo(header)
    for row in pairs:
        line = (f"{row['pair']:<5} {'yes' if row['reliable'] else 'no ':<9} {row['beta']:+11.2f} "
                f"{row['rho']:.6f} {_fmt(row['beta_std'], '8.3f'):>9} {row['seconds']:7.1f}")
        if has_truth:
            spread = max(_places(row, "gt_spread"))
            line += (f"  {_fmt_places(row)}     {row['err_rounded']:8.2f}     "
                     f"{spread:6.2f}     {row['gt_fit']:.2f}    {row['our_fit']:.2f}    {'yes' if row['fits'] else 'no'}")
        echo(line)


def print_truth(ds, net, pairs: list[dict], cameras: list[dict], echo) -> None:
    """The pairs and cameras against the ground truth: within 2 frames, within its spread, within
    what its rounding allows, and the network's cameras."""
    fitting = [r for r in pairs if r["fits"]]
    worst_error = {r["pair"]: max(abs(e) for e in _places(r, "err")) for r in fitting}
    within = [r for r in fitting if r["reliable"] and worst_error[r["pair"]] <= 2.0]
    wrong_but_reliable = [r for r in pairs if not r["fits"] and r["reliable"]]
    worst = max((worst_error[r["pair"]] for r in fitting if r["reliable"]), default=float("nan"))
    within_spread = [r for r in fitting if r["reliable"] and all(
        abs(e) <= 2.0 + s for e, s in zip(_places(r, "err"), _places(r, "gt_spread")))]
    echo(f"fitting pairs: {len(fitting)}; reliable and within 2 frames: {len(within)}; "
         f"worst error {worst:.2f} frames; non-fitting pairs marked reliable: {len(wrong_but_reliable)}")
    echo(f"reliable and within 2 frames plus the GT spread at each frame: {len(within_spread)} of {len(fitting)}; "
         f"largest GT spread over fitting pairs "
         f"{max(max(_places(r, 'gt_spread')) for r in fitting):.2f} frames")
    within_rounding = [r for r in fitting if r["reliable"] and r["err_rounded"] <= 2.0]
    echo(f"reliable and within 2 frames of a mapping the rounded ground truth allows (alpha +-{ds.alpha_rounding:g}, "
         f"beta +-{ds.beta_rounding:g}): {len(within_rounding)} of {len(fitting)}; worst "
         f"{max((r['err_rounded'] for r in fitting if r['reliable']), default=float('nan')):.2f} frames")
    echo("camera  device              reliable  network err start/middle/end vs ground truth  in rounding")
    for row in cameras:
        errs = ("reference" if row["camera"] == net.reference
                else f"unplaced: {net.unplaced_reason(row['camera'])}" if not row["reliable"]
                else f"{_fmt_places(row)}     {_fmt(row.get('err_rounded'), '8.2f')}")
        echo(f"{row['camera']:<7} {row['device']:<19} {'yes' if row['reliable'] else 'no ':<9} {errs}")
