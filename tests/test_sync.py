"""One RANSAC (camsync.estimate) and the iterative synchronization (camsync.synchronize)."""

import json
import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import camsync
from camsync import SyncOptions, WalkOptions
from camsync.geometry.models import errors
from camsync.synthetic import make_scene
from camsync.tracks.curve import correspondences, track_curves


def model_error(A, B):
    return min(np.linalg.norm(A - B), np.linalg.norm(A + B))


@pytest.mark.parametrize("model", ["F", "H"])
def test_one_ransac_recovers_a_small_shift_and_the_classical_solver_does_not(model):
    scene = make_scene(800, model=model, beta=2.4, seed=11)
    timed = camsync.estimate(scene.cam1, scene.cam2, model=model, d=1, seed=1)
    assert abs(timed.beta - 2.4) < 0.2
    classical = camsync.estimate(scene.cam1, scene.cam2, model=model, d=1, seed=1,
                                 solver="f_7pt" if model == "F" else "h_4pt")
    assert classical.beta == 0.0
    assert classical.n_inliers < 0.8 * timed.n_inliers


def test_symmetric_epipolar_error_recovers_the_shift_too():
    scene = make_scene(800, beta=-1.8, seed=12)
    e = camsync.estimate(scene.cam1, scene.cam2, seed=1, threshold=3.0,
                         options=camsync.EstimateOptions(error="symmetric_epipolar"))
    assert abs(e.beta + 1.8) < 0.2
    with pytest.raises(ValueError, match="error must be"):
        camsync.estimate(scene.cam1, scene.cam2, options=camsync.EstimateOptions(error="euclid"))
    with pytest.raises(ValueError, match="symmetric transfer error"):
        camsync.estimate(scene.cam1, scene.cam2, model="H", options=camsync.EstimateOptions(error="sampson"))


def test_estimate_is_deterministic_with_a_seed():
    scene = make_scene(600, beta=1.5, seed=2)
    a = camsync.estimate(scene.cam1, scene.cam2, seed=7)
    b = camsync.estimate(scene.cam1, scene.cam2, seed=7)
    assert a.beta == b.beta and np.array_equal(a.matrix, b.matrix) and np.array_equal(a.inliers, b.inliers)


@pytest.mark.parametrize("model,metric,threshold", [("F", "sampson", 2.0), ("F", "symmetric_epipolar", 3.0),
                                                    ("H", "transfer", 4.0)])
def test_inliers_scored_in_float_agree_with_the_errors_in_double(model, metric, threshold):
    # RANSAC scores in float; away from the threshold its inliers are those of the double errors.
    scene = make_scene(3000, model=model, beta=3.3, noise=1.0, seed=13)
    e = camsync.estimate(scene.cam1, scene.cam2, model=model, d=1, beta0=3.0, seed=1, threshold=threshold,
                         options=camsync.EstimateOptions(error=metric))
    data = correspondences(scene.cam1, track_curves(scene.cam2), 3.0, 1.0, 1)
    error = errors(e.matrix, data.x1, data.u + e.dbeta * data.v, metric)
    clear = np.abs(error - threshold) > 1e-3
    assert clear.mean() > 0.99 and e.n_inliers == e.inliers.sum() > 0.5 * len(data)
    assert np.array_equal(e.inliers[clear], error[clear] < threshold)


def test_estimate_recovers_the_fundamental_matrix_of_a_noise_free_scene():
    scene = make_scene(600, beta=0.7, noise=0.0, outlier_ratio=0.0, seed=4)
    e = camsync.estimate(scene.cam1, scene.cam2, seed=1)
    assert abs(e.beta - 0.7) < 0.05
    assert e.inlier_ratio > 0.95


# 40 scenes per model with |beta| <= 40 from beta0 = 0. Measured with these seeds: 31 F and 29 H
# scenes within 0.25 frame (over seeds 0-59: 75 % F, 73 % H), and every scene that is not is
# marked unreliable or within a frame.
SEEDS = range(40)


@pytest.mark.slow
@pytest.mark.parametrize("model", ["F", "H"])
def test_synchronize_recovers_shifts_up_to_40_frames(model):
    recovered, confident_wrong = 0, 0
    for seed in SEEDS:
        scene = make_scene(1000, model=model, seed=seed, max_shift=40.0)
        result = camsync.synchronize(scene.cam1, scene.cam2, model=model, method="iterative", seed=seed)
        ok = abs(result.beta - scene.beta) < 0.25
        recovered += ok
        confident_wrong += result.reliable and abs(result.beta - scene.beta) > 1.0
    assert recovered >= 0.6 * len(SEEDS), recovered
    assert confident_wrong == 0


@pytest.mark.parametrize("model,seed", [("F", 3), ("H", 4)])
def test_auto_finds_large_shifts_with_no_prior(model, seed):
    scene = make_scene(1000, model=model, seed=seed, beta=-47.3 if model == "F" else 44.8)
    result = camsync.synchronize(scene.cam1, scene.cam2, model=model, rho=1.0, seed=seed)
    assert abs(result.beta - scene.beta) < 0.2 and result.reliable
    assert abs(result.rho - 1.0) < 1e-3 and 0 < result.beta_std < 0.2
    best = max(result.scan, key=lambda c: c.support)
    assert abs(best.beta - scene.beta) <= result.search.d  # the winner of round 1 was near already
    assert result.runner_up_contrast > 3 and result.assessment.contrast.ratio > 2


def test_synchronize_with_rho_one_half():
    # Camera 2 at half the frame rate moves ~16 px per frame: -3.2 frames are ~50 px.
    scene = make_scene(1000, beta=-3.2, rho=0.5, seed=5)
    result = camsync.synchronize(scene.cam1, scene.cam2, rho=0.5, method="iterative", seed=1, fps1=60, fps2=30)
    assert abs(result.beta + 3.2) < 0.25 and result.reliable
    assert result.offset_seconds == pytest.approx(result.beta / 30)
    assert result.mapping(100) == pytest.approx(50 + result.beta)
    assert result.offset_seconds == pytest.approx(-3.2 / 30, abs=0.01)


def test_synchronize_with_30_percent_outliers_and_gaps():
    scene = make_scene(1500, beta=12.7, outlier_ratio=0.3, seed=8)
    keep = np.ones(1500, bool)
    keep[300:340] = keep[900:905] = False  # a long gap and a short one in camera 2
    cam2 = scene.cam2.tracks[0][keep]
    result = camsync.synchronize(scene.cam1, cam2, rho=1.0, seed=3)
    assert abs(result.beta - 12.7) < 0.25 and result.reliable


def test_synchronize_is_deterministic_with_a_seed_and_reports_a_trace():
    scene = make_scene(800, beta=9.0, seed=9)
    a = camsync.synchronize(scene.cam1, scene.cam2, method="iterative", seed=5)
    b = camsync.synchronize(scene.cam1, scene.cam2, method="iterative", seed=5)
    assert a.beta == b.beta and a.n_ransac == b.n_ransac
    assert len(a.trace) >= 2 and all(step.d in (2.0**p * s for p in range(7) for s in (1, -1)) for step in a.trace)
    assert sum(step.accepted for step in a.trace) >= 1


def test_pmax0_stops_after_the_first_step_without_improvement():
    scene = make_scene(800, beta=1.0, seed=10)
    pmax0, pmax6 = (camsync.synchronize(scene.cam1, scene.cam2, method="iterative", seed=1,
                                        options=SyncOptions(refine=False, walk=WalkOptions(variant=variant)))
                    for variant in ("pmax0", "pmax6"))
    assert pmax0.n_ransac < pmax6.n_ransac
    assert {abs(step.d) for step in pmax0.trace} == {1.0}


@pytest.mark.parametrize("method", ["iterative", "auto"])
@pytest.mark.parametrize("rows", [1, 5])
@pytest.mark.parametrize("rho", [1.0, None])  # None: no frame rates either
def test_tiny_tracks_give_an_unreliable_finite_result(method, rows, rho):
    track = make_scene(100, beta=0.0, seed=0).cam1.tracks[0][:rows]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no division by zero on the way either
        result = camsync.synchronize(track, track, method=method, rho=rho, seed=1)
    assert not result.reliable and np.isfinite(result.beta) and result.matrix is None


def test_static_point_is_unreliable_not_a_confident_answer():
    frames = np.arange(500.0)
    still = np.column_stack([frames, np.full(500, 400.0), np.full(500, 300.0)])
    result = camsync.synchronize(still, still + [0, 5, 5], rho=1.0, seed=1)
    assert not result.reliable and np.isfinite(result.beta)


@pytest.mark.parametrize(
    "kwargs,message",
    [
        (dict(model="E"), "model must be"),
        (dict(rho=0.0), "rho must be"),
        (dict(rho=-1.0), "rho must be"),
        (dict(method="magic"), "method must be"),
        (dict(options=SyncOptions(walk=WalkOptions(variant="pmax9"))), "walk.variant must be one of"),
        (dict(fps2=0), "fps2 must be"),
        (dict(options=SyncOptions(walk=WalkOptions(beta0=np.nan))), "walk.beta0 must be finite"),
        (dict(options=SyncOptions(walk=WalkOptions(k_max=0))), "walk.k_max must be an integer >= 1"),
        (dict(options=SyncOptions(walk=WalkOptions(p_min=3, p_max=2))), "p_min <= walk.p_max"),
        (dict(model="F", options=SyncOptions(solver="h_4pt")), "solver for model 'F'"),
        (dict(options=SyncOptions(solver="h_4pt")), "error and solver belong to one model"),
        (dict(options=SyncOptions(refine="no")), "refine must be True or False"),
        (dict(options={"model": "H"}), "options must be a camsync.SyncOptions"),
    ],
)
def test_synchronize_rejects_bad_arguments(kwargs, message):
    scene = make_scene(100, beta=0.0, seed=0)
    with pytest.raises(ValueError, match=message):
        camsync.synchronize(scene.cam1, scene.cam2, **kwargs)


def test_synchronize_rejects_bad_tracks():
    good = make_scene(100, beta=0.0, seed=0).cam1
    with pytest.raises(ValueError, match="frames must increase"):
        camsync.synchronize(good, np.array([[1, 0, 0], [1, 1, 1.0]]))
    with pytest.raises(ValueError, match="cam1 has 1 track"):
        camsync.synchronize(good, [good.tracks[0], good.tracks[0]], match="given")
    with pytest.raises(ValueError, match="match must be one of"):
        camsync.synchronize(good, good, match="by hand")
    with pytest.raises(ValueError, match="empty"):
        camsync.synchronize(good, np.zeros((0, 3)))


def test_a_result_keeps_its_seed_and_options_and_prints_compactly():
    scene = make_scene(300, beta=2.0, seed=3)
    first = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0)  # the seed is drawn once and kept
    again = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=first.seed)
    assert again.beta == first.beta and np.array_equal(again.matrix, first.matrix)
    assert len(repr(first)) < 300 and "seed" in repr(first)
    data = json.loads(json.dumps(first.to_dict()))
    assert data["seed"] == first.seed and data["options"]["method"] == "auto" and data["version"]
    assert first.pair.cam1.n_samples == scene.cam1.n_samples and first.options.threshold == 2.0


@pytest.mark.parametrize("kwargs,message", [
    (dict(beta0=np.nan), "beta0 must be finite"),
    (dict(beta0=np.inf), "beta0 must be finite"),
    (dict(d=np.nan), "d must be finite"),
    (dict(rho=np.nan), "rho must be a positive number"),
    (dict(options=camsync.EstimateOptions(max_gap=np.inf)), "max_gap must be a positive number"),
    (dict(options=camsync.EstimateOptions(max_iterations=0)), "max_iterations must be"),
    (dict(options=dict(max_gap=2.0)), "options must be a camsync.EstimateOptions"),
    (dict(rho="1"), "rho must be a number"),
    (dict(beta0="0"), "beta0 must be a number"),
    (dict(seed=-1), "seed must be"),
    (dict(threshold=0), "threshold must be a positive number"),
])
def test_estimate_rejects_non_finite_and_mistyped_arguments(kwargs, message):
    scene = make_scene(100, beta=0.0, seed=0)
    with pytest.raises(ValueError, match=message):
        camsync.estimate(scene.cam1, scene.cam2, **kwargs)


def test_standard_errors_hold_at_large_frame_numbers():
    # The same pair with every frame number moved by an offset: rho and its error do not change,
    # and beta (the shift at frame 0, far from the data) carries rho's error over that distance.
    scene = make_scene(1000, beta=5.5, seed=3)
    reference = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=1)
    for offset in (1e6, 1e12):
        moved = [[t + np.array([offset, 0.0, 0.0]) for t in cam.tracks] for cam in (scene.cam1, scene.cam2)]
        r = camsync.synchronize(*moved, rho=1.0, seed=1)
        assert r.rho_std == pytest.approx(reference.rho_std, rel=0.01)
        assert r.beta_std == pytest.approx(offset * r.rho_std, rel=0.05)
        assert abs(r.mapping(offset + 500) - (offset + 505.5)) < 0.1


def line_scene(n, beta, seed, model):
    """A point moving at constant speed along a straight 3D line (on the plane z = 0 for H): any
    shift along it is absorbed by some model, so the shift cannot be observed."""
    rng = np.random.default_rng(seed)
    a, d = rng.uniform(-0.6, 0.6, 3), rng.normal(size=3)
    if model == "H":
        a[2] = d[2] = 0.0
    d /= np.linalg.norm(d)
    angle = rng.uniform(0.5, 0.9)
    R2 = Rotation.from_rotvec([0.0, angle, 0.0]).as_matrix()

    def project(R, X):  # a camera 10 units from the origin, looking at it
        x = (X @ R.T) + np.array([0.0, 0.0, 10.0])
        return 1000.0 * x[:, :2] / x[:, 2:] + 500.0

    frames = np.arange(n, dtype=float)
    path = lambda f: a + np.outer((f - n / 2) * 0.03, d)  # noqa: E731 - about 3 px per frame
    x1, x2 = project(np.eye(3), path(frames)), project(R2, path(frames - beta))
    x1 += rng.normal(0, 0.5, x1.shape)
    x2 += rng.normal(0, 0.5, x2.shape)
    return np.column_stack([frames, x1]), np.column_stack([frames, x2])


@pytest.mark.parametrize("model", ["F", "H"])
@pytest.mark.parametrize("method", ["auto", "iterative"])
def test_a_shift_along_a_straight_line_at_constant_speed_is_not_reliable(model, method):
    for seed in range(3):
        cam1, cam2 = line_scene(300, 12.3, seed, model)
        result = camsync.synchronize(cam1, cam2, model=model, rho=1.0, seed=seed, method=method)
        assert not result.reliable, result


def test_a_time_scale_that_maps_the_recording_onto_one_instant_is_not_reliable():
    # rho = 1e-3 maps camera 1's 100 frames onto 0.1 frames of camera 2: one camera-2 point, through
    # which every epipolar line passes when F's epipole sits there.
    for seed in range(3):
        scene = make_scene(100, seed=seed)
        result = camsync.synchronize(scene.cam1, scene.cam2, rho=1e-3, seed=seed)
        assert not result.reliable, result


@pytest.mark.parametrize("rho", [1e-6, 1e6, 1001.0])
def test_a_time_scale_no_pair_of_frame_rates_has_is_rejected(rho):
    scene = make_scene(100, seed=0)
    with pytest.raises(ValueError, match="rho"):
        camsync.synchronize(scene.cam1, scene.cam2, rho=rho)


def test_a_runner_up_within_the_noise_of_the_best_is_not_a_clear_optimum():
    # Found by the fuzz suite: 2 px noise and 30 % outliers in both cameras; the search's best (17
    # time-dependent inliers, 103 frames off) beat its runner-up (11) by a ratio of 1.5, which for
    # such counts is noise.
    scene = make_scene(400, model="F", beta=2.0, seed=1496, noise=2.0, outlier_ratio=0.3, speed=8.0)
    result = camsync.synchronize(scene.cam1, scene.cam2, model="F", rho=1.0, seed=1496)
    assert abs(result.beta - 2.0) < 1.0 or not result.reliable, result


@pytest.mark.slow
def test_an_explicit_time_scale_far_from_the_truth_is_not_reliable():
    # Both cameras run at the same rate; the caller claims 600 and 30 fps (rho 0.05).
    for seed in range(4):
        scene = make_scene(3000, seed=seed, max_shift=1500, rho=1.0005)
        result = camsync.synchronize(scene.cam1, scene.cam2, fps1=600, fps2=30, seed=seed)
        assert not result.reliable, result


def test_the_frame_table_of_timed_tracks_maps_each_sample_time_to_the_other_clock():
    scene = make_scene(600, beta=12.0, seed=31)
    cam1, cam2 = (camsync.Tracks([t.tracks[0]], name, times=[t.tracks[0][:, 0] / 30.0])
                  for t, name in ((scene.cam1, "a"), (scene.cam2, "b")))
    result = camsync.synchronize(cam1, cam2, seed=0)
    table = result.frame_table()
    assert np.allclose(table[:, 0], np.unique(result.pair.cam1.frames))
    assert np.allclose(table[:, 3], result.time_mapping(table[:, 1]))
    assert np.allclose(table[:, 3] - table[:, 1], 12.0 / 30.0, atol=0.01)
    assert np.isnan(table[:, 4]).all()  # no frame list of camera 2: its file's index is unknown


def test_the_frame_table_finds_camera_2s_own_frame_of_a_variable_frame_rate():
    scene = make_scene(600, beta=12.0, seed=31)
    cam1, cam2 = (camsync.Tracks([t.tracks[0]], name, times=[t.tracks[0][:, 0] / 30.0])
                  for t, name in ((scene.cam1, "a"), (scene.cam2, "b")))
    result = camsync.synchronize(cam1, cam2, seed=0)
    # Camera 2's file: frames 0.024-0.087 s apart (a phone), fewer than its clock frames.
    steps = np.random.default_rng(1).uniform(0.024, 0.087, 300)
    times = np.concatenate([[0.0], np.cumsum(steps)])
    table = result.frame_table(times)
    nearest = np.argmin(np.abs(times[None, :] - table[:, 3][:, None]), axis=1)
    inside = (table[:, 3] >= -0.5 * np.median(steps)) & (table[:, 3] <= times[-1] + 0.5 * np.median(steps))
    assert np.array_equal(table[:, 4], nearest) and np.array_equal(table[:, 5], inside)
    assert 0 < inside.sum() < len(table)  # camera 1 records beyond camera 2's file
