"""The minimal and classical solvers: exact recovery, agreement with OpenCV, degenerate and bad input."""

import cv2
import numpy as np
import pytest
from instances import best_error, fundamental_instance, homography_instance, model_distance

from camsync import _benchmark
from camsync.geometry import solvers

SEEDS = range(40)
TIME_SHIFT_SOLVERS = [
    ("f_beta_8pt", lambda x1, x2, v: solvers.f_beta_8pt(x1, x2, v), 8, fundamental_instance),
    ("f_beta_8pt[companion]", lambda x1, x2, v: solvers.f_beta_8pt(x1, x2, v, root_finder="companion"), 8,
     fundamental_instance),
    ("f_beta_9pt", lambda x1, x2, v: solvers.f_beta_9pt(x1, x2, v), 9, fundamental_instance),
    ("f_beta_9pt[shift-invert]", lambda x1, x2, v: solvers.f_beta_9pt(x1, x2, v, method="shift-invert"), 9,
     fundamental_instance),
    ("h_beta_5pt", lambda x1, x2, v: solvers.h_beta_5pt(x1, x2, v), 5, homography_instance),
    ("h_beta_5pt[gep]", lambda x1, x2, v: solvers.h_beta_5pt(x1, x2, v, method="gep"), 5, homography_instance),
]


@pytest.mark.parametrize("pixel", [False, True], ids=["unit", "pixel"])
@pytest.mark.parametrize("name,solve,n,instance", TIME_SHIFT_SOLVERS, ids=[s[0] for s in TIME_SHIFT_SOLVERS])
def test_time_shift_solvers_recover_noise_free_instances(name, solve, n, instance, pixel):
    errors = []
    for seed in SEEDS:
        x1, x2, v, model, beta = instance(n, seed, pixel)
        models, betas = solve(x1, x2, v)
        assert models.shape == (len(betas), 3, 3) and betas.shape == (len(betas),)
        assert np.all(np.isfinite(models)) and np.all(np.isfinite(betas))
        assert np.allclose(np.linalg.norm(models, axis=(1, 2)), 1.0)
        errors.append(best_error(models, betas, model, beta))
    # Every instance recovered; almost all to near machine precision.
    assert max(errors) < 1e-6, name
    assert np.median(errors) < 1e-10, name


def test_f_beta_8pt_solutions_satisfy_the_constraints():
    x1, x2, v, _, _ = fundamental_instance(8, seed=7)
    models, betas = solvers.f_beta_8pt(x1, x2, v)
    assert 1 <= len(betas) <= 16
    h1 = np.column_stack([x1, np.ones(8)])
    for F, beta in zip(models, betas):
        h2 = np.column_stack([x2 + beta * v, np.ones(8)])
        # Epipolar residuals relative to the magnitude of the terms (pixel coordinates ~1e3).
        residual = np.abs(np.einsum("ij,jk,ik->i", h2, F, h1)) / (np.linalg.norm(h2, axis=1) * np.linalg.norm(h1, axis=1))
        assert residual.max() < 1e-9
        assert abs(np.linalg.det(F)) < 1e-9


def test_f_beta_9pt_rank2_option_returns_singular_matrices():
    x1, x2, v, F, beta = fundamental_instance(9, seed=3)
    models, betas = solvers.f_beta_9pt(x1, x2, v, enforce_rank2=True)
    assert all(abs(np.linalg.det(m)) < 1e-12 for m in models)
    assert best_error(models, betas, F, beta) < 1e-8


def test_h_beta_5pt_variants_agree():
    for seed in range(10):
        x1, x2, v, _, _ = homography_instance(5, seed)
        _, b_elimination = solvers.h_beta_5pt(x1, x2, v)
        _, b_gep = solvers.h_beta_5pt(x1, x2, v, method="gep")
        assert np.allclose(np.sort(b_elimination), np.sort(b_gep), atol=1e-7)


@pytest.mark.parametrize("pixel", [False, True], ids=["unit", "pixel"])
def test_classical_solvers_recover_noise_free_instances(pixel):
    for seed in SEEDS:
        x1, x2, _, F, _ = fundamental_instance(8, seed, pixel, beta=0.0)
        assert min(model_distance(m, F) for m in solvers.f_7pt(x1[:7], x2[:7])) < 1e-8
        assert model_distance(solvers.f_8pt(x1, x2)[0], F) < 1e-7
        x1, x2, _, H, _ = homography_instance(4, seed, pixel, beta=0.0)
        assert model_distance(solvers.h_4pt(x1, x2)[0], H) < 1e-8


# On exact data OpenCV's solvers come out less accurate than ours (measured: 2e-5 against 1e-12
# for the 8-point F in pixels), so agreement is asserted to OpenCV's accuracy, and ours is asserted
# to be at least as close to the truth.


def test_f_7pt_agrees_with_opencv():
    for seed in SEEDS:
        x1, x2, _, F, _ = fundamental_instance(7, seed, beta=0.0)
        ours = solvers.f_7pt(x1, x2)
        theirs = cv2.findFundamentalMat(x1, x2, cv2.FM_7POINT)[0].reshape(-1, 3, 3)
        assert len(ours) == len(theirs)
        for m in theirs:  # the same roots of the same cubic, spurious ones included
            assert min(model_distance(m, o) for o in ours) < 1e-3
        assert min(model_distance(o, F) for o in ours) <= max(1e-10, min(model_distance(m, F) for m in theirs))


def test_f_8pt_agrees_with_opencv_on_exact_and_noisy_points():
    rng = np.random.default_rng(0)
    for seed in SEEDS:
        x1, x2, _, F, _ = fundamental_instance(30, seed, beta=0.0)
        theirs = cv2.findFundamentalMat(x1, x2, cv2.FM_8POINT)[0]
        ours = solvers.f_8pt(x1, x2)[0]
        assert model_distance(ours, theirs) < 1e-3
        assert model_distance(ours, F) <= max(1e-10, model_distance(theirs, F))
        a, b = x1 + 0.3 * rng.standard_normal(x1.shape), x2 + 0.3 * rng.standard_normal(x2.shape)
        # Both normalize, then solve least squares: the normalizations differ, the minimizers hardly.
        assert model_distance(solvers.f_8pt(a, b)[0], cv2.findFundamentalMat(a, b, cv2.FM_8POINT)[0]) < 5e-2


def test_h_4pt_agrees_with_opencv():
    for seed in SEEDS:
        for n in (4, 12):
            x1, x2, _, H, _ = homography_instance(n, seed, beta=0.0)
            theirs = cv2.findHomography(x1, x2, 0)[0]
            ours = solvers.h_4pt(x1, x2)[0]
            assert model_distance(ours, theirs) < 1e-3
            assert model_distance(ours, H) <= max(1e-12, model_distance(theirs, H))


def test_time_shift_solvers_with_zero_shift_match_the_classical_ones():
    for seed in range(10):
        x1, x2, v, F, _ = fundamental_instance(9, seed, beta=0.0)
        F8 = solvers.f_8pt(x1[:8], x2[:8])[0]
        for models, betas in (solvers.f_beta_8pt(x1[:8], x2[:8], v[:8]), solvers.f_beta_9pt(x1, x2, v)):
            k = np.argmin(np.abs(betas))
            assert abs(betas[k]) < 1e-8
            assert model_distance(models[k], F8) < 1e-7 and model_distance(models[k], F) < 1e-7
        x1, x2, v, H, _ = homography_instance(5, seed, beta=0.0)
        models, betas = solvers.h_beta_5pt(x1, x2, v)
        k = np.argmin(np.abs(betas))
        assert abs(betas[k]) < 1e-8 and model_distance(models[k], solvers.h_4pt(x1[:4], x2[:4])[0]) < 1e-8


def _degenerate_inputs(n):
    x1, x2, v, _, _ = fundamental_instance(n, seed=1)
    t = np.linspace(0, 1, n)[:, None]
    collinear = np.hstack([100 + 500 * t, 200 + 300 * t])
    yield "collinear x1", collinear, x2, v
    yield "collinear x2", x1, collinear, v
    yield "zero velocities", x1, x2, np.zeros_like(v)
    yield "repeated points", np.repeat(x1[:1], n, axis=0), np.repeat(x2[:1], n, axis=0), v
    yield "all zero", np.zeros((n, 2)), np.zeros((n, 2)), np.zeros((n, 2))
    yield "parallel velocities", x1, x2, np.tile([[3.0, 4.0]], (n, 1))


@pytest.mark.parametrize("name,solve,n,instance", TIME_SHIFT_SOLVERS, ids=[s[0] for s in TIME_SHIFT_SOLVERS])
def test_time_shift_solvers_on_degenerate_input_return_finite_solutions(name, solve, n, instance):
    for case, x1, x2, v in _degenerate_inputs(n):
        models, betas = solve(x1, x2, v)
        assert np.all(np.isfinite(models)) and np.all(np.isfinite(betas)), (name, case)
        assert models.shape == (len(betas), 3, 3)


def test_classical_solvers_on_degenerate_input_return_finite_solutions():
    for case, x1, x2, _ in _degenerate_inputs(8):
        for models in (solvers.f_7pt(x1[:7], x2[:7]), solvers.f_8pt(x1, x2), solvers.h_4pt(x1, x2)):
            assert models.ndim == 3 and np.all(np.isfinite(models)), case


GOOD = fundamental_instance(8, seed=0)


@pytest.mark.parametrize(
    "x1,x2,v,message",
    [
        (GOOD[0][:7], GOOD[1][:7], GOOD[2][:7], "exactly 8 points, got 7"),
        (GOOD[0].T, GOOD[1], GOOD[2], "shape \\(n, 2\\)"),
        (GOOD[0].ravel(), GOOD[1], GOOD[2], "shape \\(n, 2\\)"),
        (np.where(np.eye(8, 2) > 0, np.nan, GOOD[0]), GOOD[1], GOOD[2], "x1 has a non-finite value in row 0"),
        (GOOD[0], np.where(np.eye(8, 2) > 0, np.inf, GOOD[1]), GOOD[2], "x2 has a non-finite value"),
        (GOOD[0], GOOD[1], GOOD[2][:7], "v needs exactly 8 points"),
        ("not numbers", GOOD[1], GOOD[2], "numeric array"),
    ],
)
def test_bad_input_raises_value_error(x1, x2, v, message):
    with pytest.raises(ValueError, match=message):
        solvers.f_beta_8pt(x1, x2, v)


def test_bad_input_to_the_other_solvers():
    x1, x2, v, _, _ = fundamental_instance(9, seed=0)
    with pytest.raises(ValueError, match="at least 8"):
        solvers.f_8pt(x1[:7], x2[:7])
    with pytest.raises(ValueError, match="same number of rows"):
        solvers.f_8pt(x1, x2[:8])
    with pytest.raises(ValueError, match="at least 4"):
        solvers.h_4pt(x1[:3], x2[:3])
    with pytest.raises(ValueError, match="exactly 7"):
        solvers.f_7pt(x1, x2)
    with pytest.raises(ValueError, match="exactly 9"):
        solvers.f_beta_9pt(x1[:8], x2[:8], v[:8])
    with pytest.raises(ValueError, match="exactly 5"):
        solvers.h_beta_5pt(x1, x2, v)
    with pytest.raises(ValueError, match="method must be"):
        solvers.h_beta_5pt(x1[:5], x2[:5], v[:5], method="groebner")
    with pytest.raises(ValueError, match="root_finder must be"):
        solvers.f_beta_8pt(x1[:8], x2[:8], v[:8], root_finder="magic")
    with pytest.raises(ValueError, match="method must be 'polynomial'"):
        solvers.f_beta_9pt(x1[:9], x2[:9], v[:9], method="qz")


def test_integer_and_list_input_is_converted():
    x1, x2, v, F, beta = fundamental_instance(8, seed=2)
    models, betas = solvers.f_beta_8pt(x1.tolist(), x2.tolist(), v.tolist())
    assert best_error(models, betas, F, beta) < 1e-8
    assert solvers.h_4pt(np.array([[0, 0], [1, 0], [0, 1], [1, 1]]), np.array([[0, 0], [2, 0], [0, 2], [2, 2]])).shape == (1, 3, 3)


# Benchmark instances (pixel scale, seed 1) on which the degree-16 polynomial alone misses the
# solution: the 5x6 pencil is close to rank 4 there, and the solver recovers F and beta from its
# near-null space.
NEAR_RANK_DROP = (245, 3417, 8327, 9719, 11870, 13114)


def test_f_beta_8pt_recovers_solutions_near_a_rank_drop_of_the_pencil():
    problems = _benchmark.problems("f_beta_8pt", "pixel", max(NEAR_RANK_DROP) + 1, 1)
    for k in NEAR_RANK_DROP:
        p = problems[k]
        models, betas = solvers.f_beta_8pt(p["x1"], p["x2"], p["v"])
        assert best_error(models, betas, p["model"], p["beta"]) < 1e-10, k


def test_f_beta_8pt_returns_each_solution_once():
    # Several roots of a cluster polish or recover to the same solution; it is handed out once, so
    # there are never more than the 16 that det F(beta) allows (instance 3417 gave 49 before).
    problems = _benchmark.problems("f_beta_8pt", "pixel", 4000, 1)
    for k, p in enumerate(problems):
        models, betas = solvers.f_beta_8pt(p["x1"], p["x2"], p["v"])
        assert len(betas) <= 16, k
        order = np.argsort(betas)
        for i, j in zip(order[:-1], order[1:]):
            same_model = min(np.linalg.norm(models[i] - models[j]), np.linalg.norm(models[i] + models[j])) <= 1e-8
            assert not (abs(betas[i] - betas[j]) <= 1e-8 * (1 + abs(betas[j])) and same_model), k


@pytest.mark.parametrize("scale", ["unit", "pixel"])
def test_f_beta_8pt_failure_rate_within_target(scale):
    # The target: at most 0.1 % of noise-free instances without a solution within 1e-6.
    row = _benchmark.run("f_beta_8pt", scale, 100_000, 1)
    assert row["failure_rate"] <= 1e-3
    assert row["median_log10_error"] <= -11


def _pose_instance(rng, shift):
    from scipy.spatial.transform import Rotation

    K = np.array([[1000.0, 0.0, 500.0], [0.0, 1000.0, 500.0], [0.0, 0.0, 1.0]])
    P = K @ np.column_stack([Rotation.from_rotvec(rng.uniform(-0.5, 0.5, 3)).as_matrix(),
                             [*rng.uniform(-1, 1, 2), rng.uniform(10, 20)]])
    X, V = rng.uniform(-2, 2, (6, 3)), rng.uniform(-1, 1, (6, 3))
    image = np.column_stack([X + shift * V, np.ones(6)]) @ P.T
    return K, P / np.linalg.norm(P), image[:, :2] / image[:, 2:], X, V


def _unsigned(P, truth):
    return min(np.linalg.norm(P - truth), np.linalg.norm(P + truth))


def test_p_beta_6pt_recovers_the_camera_and_the_shift_exactly():
    rng = np.random.default_rng(5)
    for _ in range(20):
        shift = float(rng.uniform(-3, 3))
        _, truth, x, X, V = _pose_instance(rng, shift)
        cameras, shifts = solvers.p_beta_6pt(x, X, V)
        assert cameras.shape[1:] == (3, 4) and len(cameras) == len(shifts) >= 1
        errors = [_unsigned(P, truth) + abs(s - shift) for P, s in zip(cameras, shifts)]
        assert min(errors) < 1e-8


def test_p_beta_6pt_agrees_with_opencv_pnp_on_static_points():
    rng = np.random.default_rng(6)
    K, truth, x, X, V = _pose_instance(rng, 0.0)
    cameras, shifts = solvers.p_beta_6pt(x, X, V)
    ok, rvec, tvec = cv2.solvePnP(X, x, K, None, flags=cv2.SOLVEPNP_SQPNP)
    assert ok
    opencv = K @ np.column_stack([cv2.Rodrigues(rvec)[0], tvec.ravel()])
    best = min(range(len(cameras)), key=lambda k: abs(shifts[k]))
    assert abs(shifts[best]) < 1e-8
    assert _unsigned(cameras[best], opencv / np.linalg.norm(opencv)) < 1e-6


@pytest.mark.parametrize("bad", ["x", "X", "V"])
def test_p_beta_6pt_rejects_bad_shapes_and_non_finite_values(bad):
    rng = np.random.default_rng(7)
    _, _, x, X, V = _pose_instance(rng, 1.0)
    args = {"x": x, "X": X, "V": V}
    with pytest.raises(ValueError):
        solvers.p_beta_6pt(**dict(args, **{bad: args[bad][:5]}))
    broken = args[bad].copy()
    broken[2, 1] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        solvers.p_beta_6pt(**dict(args, **{bad: broken}))


def _normalised(K, x):
    return (x - K[:2, 2]) / K[0, 0]


def test_pose_beta_3p5pt_recovers_the_pose_and_the_shift_on_most_instances():
    rng = np.random.default_rng(8)
    failures = 0
    for _ in range(60):
        shift = float(rng.uniform(-2, 2))
        K, truth, x, X, V = _pose_instance(rng, shift)
        rotations, translations, shifts = solvers.pose_beta_3p5pt(_normalised(K, x[:4]), X[:4], V[:4], max_shift=3.0)
        assert rotations.shape[1:] == (3, 3) and translations.shape[1:] == (3,) and len(shifts) == len(rotations)
        cameras = [K @ np.column_stack([R, t]) for R, t in zip(rotations, translations)]
        errors = [_unsigned(P / np.linalg.norm(P), truth) + abs(s - shift) for P, s in zip(cameras, shifts)]
        failures += not min(errors, default=np.inf) < 1e-7
    assert failures <= 4  # about 3 % of random instances: roots where P3P branches meet


def test_pose_beta_3p5pt_agrees_with_opencv_p3p_on_static_points():
    rng = np.random.default_rng(9)
    K, truth, x, X, V = _pose_instance(rng, 0.0)
    rotations, translations, shifts = solvers.pose_beta_3p5pt(_normalised(K, x[:4]), X[:4], V[:4], max_shift=3.0)
    best = int(np.argmin(np.abs(shifts)))
    _, rvecs, tvecs = cv2.solveP3P(X[:3], x[:3], K, None, flags=cv2.SOLVEPNP_AP3P)
    opencv = [cv2.Rodrigues(r)[0] for r in rvecs]
    assert abs(shifts[best]) < 1e-8
    assert min(np.linalg.norm(rotations[best] - R) for R in opencv) < 1e-6


def test_pose_beta_3p5pt_rejects_bad_input():
    rng = np.random.default_rng(10)
    K, _, x, X, V = _pose_instance(rng, 1.0)
    with pytest.raises(ValueError, match="exactly 4"):
        solvers.pose_beta_3p5pt(_normalised(K, x[:3]), X[:4], V[:4], max_shift=3.0)
    with pytest.raises(ValueError, match="max_shift"):
        solvers.pose_beta_3p5pt(_normalised(K, x[:4]), X[:4], V[:4], max_shift=0.0)
