"""Synchronization benchmark: camsync.synchronize on synthetic pairs, the exhaustive-search
baseline, and one RANSAC beside OpenCV.

    python benchmark/sync.py [--repeats 3] [--scenes 20] [--hard-pairs 8] [--search-scenes 10] [--no-large]

Rows: method "auto" with no prior (nominal rho given) against exhaustive search over every
integer shift (camsync.experiments.baselines) on pairs of 1k and 3k samples per camera; the paper's Algorithm 1
("iterative", from beta0 = 0) on 1k and 10k, and on 10k with the target's 50-frame shift (and
"auto" on that pair); Algorithm 1 over --scenes pairs of 10k with shifts of 45-50 frames; --hard-pairs
pairs of 3k samples with the shift anywhere in +-1000 frames, method "auto" with the nominal rho, with
no frame rate known (rho=None) and with the prior's path skipped (SearchOptions(prior_peaks=0):
the fallback on more of the prior's peaks), each pair's time ratios to the nominal rho's; then one
RANSAC on the same correspondences (beta = 0 data, 10 % outliers per camera) with camsync's F+beta
8-point, camsync's 7-point and cv2.findFundamentalMat(USAC_DEFAULT), and one RANSAC of the walk
linearised far from the truth (where its time goes) with the 8-point solver and the walk's own.
Then the search's targets over --search-scenes pairs of 10k samples with the shift anywhere in
+-3333 frames (method "auto", no prior on the shift): its median time against one
cv2.findFundamentalMat(USAC_DEFAULT) on each pair's 10k true correspondences, exhaustive search on
the first pair against auto on it, the same pairs with
no frame rate known (rho=None) and with the fallback forced against the nominal rho, and (unless --no-large) one pair of 1e5
and one of 1e6 samples: time ratio and peak memory (tracemalloc). Everything in one run, medians
of --repeats.
"""

from __future__ import annotations

import argparse
import time
import tracemalloc

import numpy as np

import camsync
from camsync.experiments.baselines import exhaustive_search
from camsync.geometry.robust import ransac, ransac_options
from camsync.pair.iterative import WALK_RANSAC
from camsync.pair.options import WALK_SOLVER
from camsync.synthetic import make_scene
from camsync.tracks.curve import correspondences, track_curves


def timed(call, repeats):
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = call()
        times.append(time.perf_counter() - start)
    return float(np.median(times)), result


def row(case, seconds, error, ransacs, reliable=""):
    print(f"{case:<52}{1e3 * seconds:>10.1f}{error:>+10.3f}{ransacs:>9}{str(reliable):>9}")


def target_scenes(count: int) -> None:
    """The target's case over many scenes rather than one: Algorithm 1 on 10k samples per camera
    with |shift| in [45, 50] frames (either sign, from beta0 = 0), each synchronized once."""
    rng = np.random.default_rng(7)
    shifts = rng.uniform(45.0, 50.0, count) * rng.choice([-1, 1], count)
    seconds, found = [], []
    for k, beta in enumerate(shifts):
        scene = make_scene(10_000, beta=float(beta), seed=200 + k)
        s, r = timed(lambda: camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, method="iterative", seed=k), 1)
        seconds.append(s)
        found.append(abs(r.beta - beta) < 1.0)
    seconds, found = np.array(seconds), np.array(found)

    def median(values):
        return f"{1e3 * np.median(values):.1f} ms" if len(values) else "none"

    print(f"{'':<4}{count} scenes, 10000 samples, |beta| 45-50, iterative: median {median(seconds)} "
          f"(walks within 1 frame: {100 * found.mean():.0f} %, median {median(seconds[found])}; "
          f"the others: median {median(seconds[~found])})")


FALLBACK = camsync.SyncOptions(search=camsync.SearchOptions(prior_peaks=0))  # straight to the fallback


def ratio_line(what: str, numerator: list[float], denominator: list[float], target: float) -> None:
    """The median and the worst over pairs of one time ratio, against its target on every pair."""
    ratios = np.array(numerator) / np.array(denominator)
    print(f"{'':<4}{what}: median {np.median(ratios):.1f}, worst {ratios.max():.1f} (target <= {target:g} on every pair)")


def hard_pairs(count: int, repeats: int) -> None:
    """Pairs of 3000 samples with the shift anywhere in +-1000 frames, method auto: the nominal rho
    given, no frame rate known, and the fallback forced (prior_peaks=0), each against the first."""
    print(f"\n{count} pairs of 3000 samples, shift anywhere in +-1000, method auto")
    print(f"{'':<4}{'seed':>4}{'shift':>9}{'rho given ms':>14}{'no rho ms':>11}{'fallback ms':>13}"
          f"{'errors (frames)':>26}")
    given, unknown, fallback, lost = [], [], [], 0
    for seed in range(count):
        scene = make_scene(3000, seed=seed, max_shift=1000)
        runs = [timed(lambda: camsync.synchronize(scene.cam1, scene.cam2, rho=rho, seed=1, options=options), repeats)
                for rho, options in ((1.0, None), (None, None), (1.0, FALLBACK))]
        for times, (seconds, _) in zip((given, unknown, fallback), runs):
            times.append(seconds)
        lost += sum(not (r.reliable and abs(r.beta - scene.beta) < 1.0) for _, r in runs)
        errors = " ".join(f"{r.beta - scene.beta:+.3f}" for _, r in runs)
        print(f"{'':<4}{seed:>4}{scene.beta:>+9.1f}{1e3 * given[-1]:>14.0f}{1e3 * unknown[-1]:>11.0f}"
              f"{1e3 * fallback[-1]:>13.0f}{errors:>26}")
    ratio_line("no frame rate known / rho given", unknown, given, 3)
    ratio_line("fallback / the prior's path", fallback, given, 5)
    print(f"{'':<4}runs lost (unreliable or > 1 frame off): {lost} of {3 * count}")


def search_targets(count: int, large: bool) -> None:
    """method="auto" on pairs of 10k samples, shifts anywhere: against OpenCV's USAC, and with no rho."""
    import cv2

    rng = np.random.default_rng(11)
    auto, usac, unknown, fallback, errors, lost, prior = [], [], [], [], [], 0, 0
    print(f"\n{count} pairs of 10000 samples, shift anywhere in +-3333, method auto")
    for k in range(count):
        beta = float(rng.uniform(-3333.0, 3333.0))
        scene = make_scene(10_000, beta=beta, seed=500 + k)
        truth = correspondences(scene.cam1, track_curves(scene.cam2), beta, 1.0, 1.0)
        seconds, _ = timed(lambda: cv2.findFundamentalMat(truth.x1, truth.u, cv2.USAC_DEFAULT, 2.0, 0.9999), 3)
        usac.append(seconds)
        seconds, r = timed(lambda: camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=k), 1)
        auto.append(seconds)
        errors.append(abs(r.beta - beta))
        lost += not (r.reliable and errors[-1] < 1.0)
        prior += r.search.from_prior
        seconds, r = timed(lambda: camsync.synchronize(scene.cam1, scene.cam2, seed=k), 1)
        unknown.append(seconds)
        lost += not (r.reliable and abs(r.beta - beta) < 1.0)
        seconds, r = timed(lambda: camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=k, options=FALLBACK), 1)
        fallback.append(seconds)
        lost += not (r.reliable and abs(r.beta - beta) < 1.0)
        if k == 0:
            exhaustive_s, e = timed(lambda: exhaustive_search(scene.cam1, scene.cam2, seed=1), 1)
            print(f"{'':<4}first pair (shift {beta:+.1f}): exhaustive search {exhaustive_s:.1f} s ({e.n_ransac} RANSACs, "
                  f"error {e.beta - beta:+.3f}), {exhaustive_s / auto[-1]:.0f}x auto's {1e3 * auto[-1]:.0f} ms")
    print(f"{'':<4}median: auto {1e3 * np.median(auto):.0f} ms, one OpenCV USAC {1e3 * np.median(usac):.1f} ms, "
          f"auto / USAC {np.median(auto) / np.median(usac):.1f} (target <= 10)")
    print(f"{'':<4}median error {np.median(errors):.4f} frames, max {max(errors):.4f}; settled by the prior: {prior} of "
          f"{count}; runs lost (unreliable or > 1 frame off; rho given, none, the fallback): {lost}")
    print(f"{'':<4}no frame rate known: median {1e3 * np.median(unknown):.0f} ms; the fallback forced: median "
          f"{1e3 * np.median(fallback):.0f} ms")
    ratio_line("no frame rate known / rho given", unknown, auto, 3)
    ratio_line("fallback / the prior's path", fallback, auto, 5)
    if not large:
        return
    used = {}
    for n in (100_000, 1_000_000):
        beta = 0.3 * n + 0.37
        scene = make_scene(n, beta=beta, seed=2)
        tracemalloc.start()
        seconds, r = timed(lambda: camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=1), 1)
        peak = tracemalloc.get_traced_memory()[1] / 1e6
        tracemalloc.stop()
        used[n] = seconds
        print(f"{'':<4}{n} samples: {seconds:.1f} s, peak {peak:.0f} MB, error {r.beta - beta:+.4f}, reliable {r.reliable}")
    print(f"{'':<4}1e6 / 1e5 time: {used[1_000_000] / used[100_000]:.1f} (target <= 10)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--scenes", type=int, default=20, help="scenes of the 45-50 frame row")
    parser.add_argument("--search-scenes", type=int, default=10, help="10k pairs of the search's targets")
    parser.add_argument("--hard-pairs", type=int, default=8, help="3k pairs with the shift in +-1000 frames")
    parser.add_argument("--no-large", action="store_true", help="skip the 1e5 and 1e6 sample pairs")
    args = parser.parse_args()
    print(f"{'case':<52}{'median ms':>10}{'beta err':>10}{'RANSACs':>9}{'reliable':>9}")
    for n, beta in ((1_000, -46.2), (3_000, -903.4)):
        scene = make_scene(n, beta=beta, seed=1)
        auto_s, r = timed(lambda: camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=1), args.repeats)
        row(f"auto, {n} samples, beta {beta:+g}", auto_s, r.beta - beta, r.n_ransac, r.reliable)
        exhaustive_s, e = timed(lambda: exhaustive_search(scene.cam1, scene.cam2, seed=1), 1)
        row(f"exhaustive search (1 run), {n} samples", exhaustive_s, e.beta - beta, e.n_ransac)
        print(f"{'':<4}exhaustive / auto time ratio: {exhaustive_s / auto_s:.0f}")
    for n, beta in ((1_000, 17.3), (10_000, 17.3), (10_000, -49.6)):
        scene = make_scene(n, beta=beta, seed=1)
        seconds, r = timed(lambda: camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, method="iterative", seed=1),
                           args.repeats)
        row(f"iterative (Algorithm 1), {n} samples, beta {beta:+g}", seconds, r.beta - beta, r.n_ransac, r.reliable)
    seconds, r = timed(lambda: camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=1), 1)
    row(f"auto (1 run), {n} samples, beta {beta:+g}", seconds, r.beta - beta, r.n_ransac, r.reliable)
    target_scenes(args.scenes)
    hard_pairs(args.hard_pairs, args.repeats)
    search_targets(args.search_scenes, not args.no_large)

    import cv2

    print(f"\n{'one RANSAC on beta = 0 data':<52}{'median ms':>10}{'inliers':>10}{'iters':>9}")
    for n in (1_000, 10_000):
        scene = make_scene(n, beta=0.0, seed=2)
        data = correspondences(scene.cam1, track_curves(scene.cam2), 0.0, 1.0, 1.0)
        for solver in ("f_beta_8pt", "f_7pt"):
            seconds, e = timed(lambda: ransac(data, solver=solver, beta0=0.0, d=1.0, error="sampson",
                                              options=ransac_options(threshold=2.0, seed=1)), args.repeats)
            print(f"{f'camsync {solver}, {n} correspondences':<52}{1e3 * seconds:>10.1f}{e.n_inliers:>10}{e.iterations:>9}")
        seconds, (F, mask) = timed(lambda: cv2.findFundamentalMat(data.x1, data.u, cv2.USAC_DEFAULT, 2.0, 0.9999),
                                   args.repeats)
        print(f"{f'OpenCV USAC_DEFAULT, {n} correspondences':<52}{1e3 * seconds:>10.1f}{int(mask.sum()):>10}{'':>9}")
    # What the walk pays far from the truth: a RANSAC of Algorithm 1 (its iteration cap, confidence
    # and rejection test, no local optimisation, 2000 correspondences) linearised 17.3 frames off,
    # where few points fit.
    scene = make_scene(10_000, beta=17.3, seed=1)
    data = correspondences(scene.cam1.every(5), track_curves(scene.cam2), 0.0, 1.0, 1.0)
    for solver in ("f_beta_8pt", WALK_SOLVER["F"]):  # the 8-point solver and the walk's
        seconds, e = timed(lambda: ransac(data, solver=solver, beta0=0.0, d=1.0, error="sampson",
                                          options=ransac_options(threshold=2.0, seed=1, **WALK_RANSAC)),
                           args.repeats)
        print(f"{f'camsync {solver}, {len(data)} corr., 17.3 frames off':<52}{1e3 * seconds:>10.1f}{e.n_inliers:>10}"
              f"{e.iterations:>9}")


if __name__ == "__main__":
    main()
