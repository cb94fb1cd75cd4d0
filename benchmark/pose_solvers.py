"""Camera-against-trajectory solvers: p_beta_6pt's and pose_beta_3p5pt's stability beside OpenCV's
PnP solvers.

    python benchmark/pose_solvers.py [--instances 10000] [--seed 0]

Random noise-free instances: a 1000x1000 px camera (focal 1000 px) 10-20 m from 6 points in a
4 m box, each with a velocity of up to 1 m per time unit, and a time shift in +-3. Error: of the
best solution, ||P - P_true|| (both unit Frobenius norm, sign matched) + |dk - dk_true|; failure:
error > 1e-6. p_beta_6pt runs on the shifted images (the shift inside), and on static images
(shift 0) beside cv2.solvePnP with EPnP and SQPnP, which know K and no shift. The calibrated
pose_beta_3p5pt uses the first 4 points (the fourth by its x) with the shift searched in +-4,
beside cv2.solveP3P (AP3P) on the first 3. Times are per call through Python, medians over the
instances.
"""

from __future__ import annotations

import argparse
import time

import cv2
import numpy as np
from scipy.spatial.transform import Rotation

from camsync.geometry.solvers import p_beta_6pt, pose_beta_3p5pt

K = np.array([[1000.0, 0.0, 500.0], [0.0, 1000.0, 500.0], [0.0, 0.0, 1.0]])


def instance(rng, shift: float):
    R = Rotation.from_rotvec(rng.uniform(-0.5, 0.5, 3)).as_matrix()
    t = np.array([*rng.uniform(-1, 1, 2), rng.uniform(10, 20)])
    P = K @ np.column_stack([R, t])
    X = rng.uniform(-2, 2, (6, 3))
    V = rng.uniform(-1, 1, (6, 3))
    image = np.column_stack([X + shift * V, np.ones(6)]) @ P.T
    return P / np.linalg.norm(P), shift, image[:, :2] / image[:, 2:], X, V


def camera_error(P, truth) -> float:
    P = P / np.linalg.norm(P)
    return float(min(np.linalg.norm(P - truth), np.linalg.norm(P + truth)))


def ours(x, X, V, truth, shift):
    cameras, shifts = p_beta_6pt(x, X, V)
    errors = [camera_error(P, truth) + abs(s - shift) for P, s in zip(cameras, shifts)]
    return min(errors, default=np.inf), len(cameras)


def calibrated(x, X, V, truth, shift):
    normalised = (x[:4] - K[:2, 2]) / K[0, 0]
    rotations, translations, shifts = pose_beta_3p5pt(normalised, X[:4], V[:4], max_shift=4.0)
    errors = [camera_error(K @ np.column_stack([R, t]), truth) + abs(s - shift)
              for R, t, s in zip(rotations, translations, shifts)]
    return min(errors, default=np.inf), len(shifts)


def opencv_p3p(x, X, truth):
    count, rvecs, tvecs = cv2.solveP3P(X[:3], x[:3], K, None, flags=cv2.SOLVEPNP_AP3P)
    errors = [camera_error(K @ np.column_stack([cv2.Rodrigues(r)[0], t.ravel()]), truth) for r, t in zip(rvecs, tvecs)]
    return min(errors, default=np.inf), count


def opencv(x, X, truth, flag):
    ok, rvec, tvec = cv2.solvePnP(X, x, K, None, flags=flag)
    if not ok:
        return np.inf
    P = K @ np.column_stack([cv2.Rodrigues(rvec)[0], tvec.ravel()])
    return camera_error(P, truth)


def row(name: str, errors, seconds, solutions=None) -> None:
    errors = np.array(errors)
    finite = errors[np.isfinite(errors)]
    median = np.median(np.log10(np.maximum(finite, 1e-17))) if len(finite) else np.nan
    count = f"{np.mean(solutions):.2f}" if solutions is not None else ""
    print(f"{name:<38}{median:>10.2f}{100 * np.mean(~(errors < 1e-6)):>10.3f} %{count:>11}{1e6 * np.median(seconds):>10.1f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--instances", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    names = ("shifted", "static", "epnp", "sqpnp", "calibrated shifted", "calibrated static", "p3p")
    results = {name: ([], [], []) for name in names}

    def timed(name, solve, *arguments):
        start = time.perf_counter()
        out = solve(*arguments)
        results[name][1].append(time.perf_counter() - start)
        error, count = out if isinstance(out, tuple) else (out, 0)
        results[name][0].append(error)
        results[name][2].append(count)

    for _ in range(args.instances):
        truth, shift, x, X, V = instance(rng, float(rng.uniform(-3, 3)))
        timed("shifted", ours, x, X, V, truth, shift)
        timed("calibrated shifted", calibrated, x, X, V, truth, shift)
        truth, _, x, X, V = instance(rng, 0.0)
        timed("static", ours, x, X, V, truth, 0.0)
        timed("calibrated static", calibrated, x, X, V, truth, 0.0)
        timed("p3p", opencv_p3p, x, X, truth)
        for name, flag in (("epnp", cv2.SOLVEPNP_EPNP), ("sqpnp", cv2.SOLVEPNP_SQPNP)):
            timed(name, opencv, x, X, truth, flag)
    print(f"{args.instances} instances, seed {args.seed}")
    print(f"{'solver':<38}{'log10 err':>10}{'failures':>12}{'solutions':>11}{'us/call':>10}")
    row("p_beta_6pt, shift in +-3", *results["shifted"])
    row("p_beta_6pt, static points", *results["static"])
    row("OpenCV SOLVEPNP_EPNP (K known), static", *results["epnp"][:2])
    row("OpenCV SOLVEPNP_SQPNP (K known), static", *results["sqpnp"][:2])
    row("pose_beta_3p5pt (K known), shift in +-3", *results["calibrated shifted"])
    row("pose_beta_3p5pt (K known), static", *results["calibrated static"])
    row("OpenCV solveP3P AP3P (K known), static", *results["p3p"])


if __name__ == "__main__":
    main()
