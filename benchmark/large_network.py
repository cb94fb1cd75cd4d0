"""Large networks: the spanning pair selection against all pairs, and 100 cameras on a Dask cluster.

    python benchmark/large_network.py [--cameras 100] [--subset 20] [--workers 2] [--seed 1] [--no-cli]
                                      [--evidence 100 200 400 1000 2000] [--all-pairs-up-to 400]
                                      [--timeline 250 500 1000 2000]

A synthetic area network (camsync.synthetic.area: cameras along one object's path, each seeing it
for a stretch of its recording). First the subset of the --subset cameras earliest along the path
with every pair and with pairs="spanning" (local process pool), then all --cameras with
pairs="spanning" through a Dask LocalCluster of --workers processes, then the same through
`camsync network --scheduler ADDRESS --pairs spanning` on files written to a temporary folder.
Each row: pairs synchronized, cameras placed, the timeline's error against the truth (frames of
each placed camera at the middle of its samples, mapped from the reference; and between every two
placed cameras that saw the object together for over SHARED frames, at the middle of that time),
the wall time, the reliable pairs more than a frame off the truth, and the pairs synchronized
whose cameras never saw the object at the same time. Then how the pair selection and the timeline
grow: on --evidence cameras, the time of the spanning selection's evidence (on the pairs the
index proposes, and on every pair up to --all-pairs-up-to cameras) and its recall (the share of
the pairs that saw the object together for over SHARED frames that it compares); on links of
--timeline cameras along a line, each linked to its 1st, 2nd, 3rd, 5th, 7th and 11th next (pairs
made up, not synchronized: the solve alone), the time of the timeline solve, its cycle errors and
the next round's pairs.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from itertools import combinations
from pathlib import Path

import numpy as np
from scipy.sparse import csr_array, triu

from camsync import synchronize_network
from camsync.formats.track_files import write_tracks
from camsync.network.selection import MIN_LINKS, covisibility, needed_pairs
from camsync.network.timeline import Link, choose_reference, cycle_errors, solve_timeline
from camsync.synthetic.area import make_area_network


def timeline_errors(scene, cameras: list[int], reference: int, rho, beta, placed) -> np.ndarray:
    """|network's frame - true frame| of each placed camera at the middle of its samples."""
    errors = []
    for k, camera in enumerate(cameras):
        if k == reference or not placed[k]:
            continue
        middle = float(np.median(scene.cams[camera].frames))
        true_rho, true_beta = scene.mapping(cameras[reference], camera)
        i = (middle - true_beta) / true_rho  # the reference camera's frame
        ratio = rho[k] / rho[reference]
        errors.append(ratio * (i - beta[reference]) + beta[k] - middle)
    return np.abs(errors)


SHARED = 300.0  # frames of camera 0 that two cameras must both see the object in for their pair's error


def overlap_errors(scene, cameras: list[int], rho, beta, placed) -> np.ndarray:
    """|network's frame of b - true frame| at the middle of the time both saw the object, for
    every two placed cameras a, b that saw it together for more than SHARED frames: how well the
    timeline holds the cameras that film the same moments, whatever their distance to the reference."""
    k = np.flatnonzero(placed)
    c = np.array(cameras)[k]
    first, last = _seen_spans(scene, list(c))
    a, b = np.triu_indices(len(k), 1)
    shared = np.minimum(last[a], last[b]) - np.maximum(first[a], first[b])
    a, b = a[shared > SHARED], b[shared > SHARED]
    t = (np.maximum(first[a], first[b]) + np.minimum(last[a], last[b])) / 2
    frame_a, true_b = scene.rho[c[a]] * t + scene.beta[c[a]], scene.rho[c[b]] * t + scene.beta[c[b]]
    frame_b = rho[k[b]] / rho[k[a]] * (frame_a - beta[k[a]]) + beta[k[b]]
    return np.abs(frame_b - true_b)


def wrong_pairs(scene, cameras: list[int], net) -> str:
    """The reliable pairs more than a frame off the truth at the middle of their overlap, of all reliable."""
    reliable = [p for p in net.pairs if p.result.reliable]
    wrong = 0
    for p in reliable:
        true_rho, true_beta = scene.mapping(cameras[p.a], cameras[p.b])
        wrong += abs(p.result.mapping(p.middle) - (true_rho * p.middle + true_beta)) > 1.0
    return f"{wrong}/{len(reliable)}"


def blind_pairs(scene, cameras: list[int], net) -> str:
    """The synchronized pairs whose cameras never saw the object at the same time, of all."""
    first, last = _seen_spans(scene, cameras)
    a, b = np.array([[p.a, p.b] for p in net.pairs]).T
    return f"{int(np.sum(np.minimum(last[a], last[b]) <= np.maximum(first[a], first[b])))}/{len(net.pairs)}"


def row(case: str, synced: int, total: int, placed, errors: np.ndarray, pairs: np.ndarray, seconds: float,
        wrong: str = "-", blind: str = "-") -> None:
    figures = [f"{f(e):.3f}" if len(e) else "-" for e in (errors, pairs) for f in (np.median, np.max)]
    print(f"{case:<34}{f'{synced}/{total}':>11}{f'{int(np.sum(placed))}/{len(placed)}':>9}"
          + "".join(f"{x:>10}" for x in figures) + f"{seconds:>9.1f}{wrong:>11}{blind:>13}")


def through_library(scene, cameras, selection, **options):
    start = time.perf_counter()
    net = synchronize_network([scene.cams[k] for k in cameras], fps=[scene.fps[k] for k in cameras], seed=0,
                              pairs=selection, **options)
    seconds = time.perf_counter() - start
    errors = timeline_errors(scene, cameras, net.reference, net.rho, net.beta, net.reliable)
    pairs = overlap_errors(scene, cameras, net.rho, net.beta, net.reliable)
    return (len(net.pairs), net.reliable, errors, pairs, seconds, wrong_pairs(scene, cameras, net),
            blind_pairs(scene, cameras, net))


def through_cli(scene, address: str):
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        entries = []
        for k, (tracks, fps) in enumerate(zip(scene.cams, scene.fps)):
            write_tracks(tracks, folder / f"cam{k}.csv", "csv")
            entries.append(f"  - {{name: cam{k}, detections: cam{k}.csv, fps: {fps}}}")
        (folder / "cameras.yaml").write_text("cameras:\n" + "\n".join(entries) + "\n")
        start = time.perf_counter()
        command = str(Path(sys.executable).with_name("camsync"))  # the console script beside this Python
        subprocess.run([command, "network", str(folder / "cameras.yaml"), "--scheduler",
                        address, "--pairs", "spanning", "--json", str(folder / "timeline.json"), "--quiet"])
        seconds = time.perf_counter() - start
        timeline = json.loads((folder / "timeline.json").read_text())
    cams = timeline["cameras"]
    rho = np.array([np.nan if c["rho"] is None else c["rho"] for c in cams])
    beta = np.array([np.nan if c["beta"] is None else c["beta"] for c in cams])
    placed = np.array([c["reliable"] for c in cams])
    cameras = list(range(len(cams)))
    errors = timeline_errors(scene, cameras, timeline["reference"], rho, beta, placed)
    return len(timeline["pairs"]), placed, errors, overlap_errors(scene, cameras, rho, beta, placed), seconds, "-"


def evidence_times(sizes: list[int], all_pairs_up_to: int, seed: int) -> None:
    """The spanning selection's evidence on area networks of each size: on the index's pairs, and
    on every pair; with the share of the pairs that saw the object together for over SHARED frames
    that were compared (the index's recall)."""
    if sizes:
        print(f"{'evidence':<24}{'cameras':>8}{'pairs':>10}{'seconds':>9}{'recall':>8}")
    for n in sizes:
        scene = make_area_network(n, seed=seed)
        together = covisible_pairs(scene, list(range(n)))
        for name, pairs in (("index", None), ("every pair", list(combinations(range(n), 2)))):
            if pairs is not None and n > all_pairs_up_to:
                continue
            start = time.perf_counter()
            evidence = covisibility(scene.cams, scene.fps, pairs)
            seconds = time.perf_counter() - start
            compared = triu(evidence, k=1).tocoo()
            found = len(together & set(zip(compared.row.tolist(), compared.col.tolist())))
            print(f"{name:<24}{n:>8}{evidence.nnz // 2:>10}{seconds:>9.1f}{found / max(len(together), 1):>8.2f}")


def covisible_pairs(scene, cameras: list[int]) -> set[tuple[int, int]]:
    """The pairs (a < b, indices into cameras) that saw the object together for over SHARED frames."""
    first, last = _seen_spans(scene, cameras)
    a, b = np.triu_indices(len(cameras), 1)
    keep = np.minimum(last[a], last[b]) - np.maximum(first[a], first[b]) > SHARED
    return set(zip(a[keep].tolist(), b[keep].tolist()))


def _seen_spans(scene, cameras: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """The first and last frame of camera 0 in which each camera saw the object."""
    seen = [(scene.cams[j].frames - scene.beta[j]) / scene.rho[j] for j in cameras]
    return np.array([s.min() for s in seen]), np.array([s.max() for s in seen])


class _Agreeing:
    """A made-up reliable pair result: clock mapping j = i + beta."""

    rho, beta_std, reliable = 1.0, 0.1, True

    def __init__(self, beta: float):
        self.beta = beta

    def mapping(self, frame: float) -> float:
        return frame + self.beta


def timeline_times(sizes: list[int], seed: int) -> None:
    """The timeline solve, its cycle errors and the next round's pairs on made-up links."""
    rng = np.random.default_rng(seed)
    if sizes:
        print(f"{'timeline':<24}{'cameras':>8}{'links':>10}{'solve s':>9}{'cycles s':>10}{'round s':>9}")
    for n in sizes:
        start_of = rng.permutation(n) * 60.0
        along = np.argsort(start_of)
        links = []
        for r in range(n):
            for step in (1, 2, 3, 5, 7, 11):
                if r + step < n:
                    a, b = sorted((int(along[r]), int(along[r + step])))
                    links.append(Link(a, b, _Agreeing(start_of[a] - start_of[b] + rng.normal(0, 0.05)), 700.0))
        ends = np.array([[p.a, p.b] for p in links])
        evidence = csr_array((np.ones(2 * len(links)), (ends.ravel(), ends[:, ::-1].ravel())), shape=(n, n))
        times = []
        for step in (lambda: solve_timeline(n, links, choose_reference(n, links), MIN_LINKS),
                     lambda: cycle_errors(links), lambda: needed_pairs(n, links, evidence)):
            start = time.perf_counter()
            step()
            times.append(time.perf_counter() - start)
        print(f"{'':<24}{n:>8}{len(links):>10}{times[0]:>9.2f}{times[1]:>10.2f}{times[2]:>9.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cameras", type=int, default=100)
    parser.add_argument("--subset", type=int, default=20)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--no-cli", action="store_true", help="leave out the CLI row")
    parser.add_argument("--evidence", type=int, nargs="*", default=[100, 200, 400, 1000, 2000],
                        help="network sizes whose pair selection evidence is timed")
    parser.add_argument("--all-pairs-up-to", type=int, default=400,
                        help="the largest network whose every pair's evidence is timed too")
    parser.add_argument("--timeline", type=int, nargs="*", default=[250, 500, 1000, 2000],
                        help="network sizes whose timeline solve is timed on made-up links")
    args = parser.parse_args()
    scene = make_area_network(args.cameras, seed=args.seed)
    along = np.argsort([np.median((c.frames - scene.beta[k]) / scene.rho[k]) for k, c in enumerate(scene.cams)])
    subset = sorted(int(k) for k in along[:args.subset])
    print(f"area network of {args.cameras} cameras (seed {args.seed}), {args.workers} workers")
    print(f"{'':<54}{'to the reference':>20}{'overlapping pairs':>20}")
    print(f"{'case':<34}{'pairs':>11}{'placed':>9}{'median':>10}{'max':>10}{'median':>10}{'max':>10}{'wall s':>9}"
          f"{'off > 1':>11}{'never both':>13}")
    n = len(subset)
    for selection in ("all", "spanning"):
        synced, *figures = through_library(scene, subset, selection, workers=args.workers)
        row(f"{n} cameras, {selection}", synced, n * (n - 1) // 2, *figures)
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True) as cluster:
        n = args.cameras
        synced, *figures = through_library(scene, list(range(n)), "spanning", scheduler=cluster.scheduler_address)
        row(f"{n} cameras, spanning, Dask", synced, n * (n - 1) // 2, *figures)
        if not args.no_cli:
            synced, *figures = through_cli(scene, cluster.scheduler_address)
            row(f"{n} cameras, CLI --scheduler", synced, n * (n - 1) // 2, *figures)
    evidence_times(args.evidence, args.all_pairs_up_to, args.seed)
    timeline_times(args.timeline, args.seed)


if __name__ == "__main__":
    main()
