"""Property-based fuzzing of the public API: whatever comes in, camsync answers with a ValueError
that says what is wrong, or with a result of finite numbers; and on scenes whose truth is known, a
result marked reliable is within a frame of it.

The examples per test are bounded by the Hypothesis profile: "ci" (default) keeps the suite
fast; CAMSYNC_FUZZ_PROFILE=long runs many more.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import camsync
from camsync.formats.track_files import read_tracks
from camsync.geometry import solvers
from camsync.network.config import read_config
from camsync.synthetic import Flight, make_scene

settings.register_profile("ci", max_examples=25, deadline=None, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
settings.register_profile("long", max_examples=500, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
settings.load_profile(os.environ.get("CAMSYNC_FUZZ_PROFILE", "ci"))

ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True, width=64)
NUMBERS = st.one_of(ANY_FLOAT, st.integers(-10**20, 10**20), st.just(0), st.just(-1.0), st.just(1e300))
ODD_VALUES = st.one_of(NUMBERS, st.text(max_size=4), st.booleans(), st.none(), st.lists(st.integers(), max_size=3))


def answer(call, names=()):
    """call()'s result, or None when it raised a ValueError whose message says something (and,
    when names are given, names one of them): the only failure the API allows."""
    try:
        return call()
    except ValueError as error:
        assert str(error)
        assert not names or any(name in str(error) for name in names), error
        return None


def finite_result(result) -> None:
    """What a returned result promises: finite numbers, and a finite matrix or none."""
    assert np.isfinite(result.beta) and np.isfinite(result.rho) and result.rho > 0
    assert result.matrix is None or np.all(np.isfinite(result.matrix))
    for value in (result.beta_std, result.rho_std):
        assert np.isnan(value) or (np.isfinite(value) and value >= 0)  # NaN: no refinement ran
    assert 0.0 <= result.inlier_ratio <= 1.0
    if not result.reliable:
        assert result.reasons


def tracks_arrays():
    """Arrays of any shape and dtype, finite or not: what a careless caller may pass as a camera."""
    shapes = hnp.array_shapes(min_dims=1, max_dims=3, min_side=0, max_side=40)
    return st.one_of(
        hnp.arrays(np.float64, shapes, elements=ANY_FLOAT),
        hnp.arrays(np.int64, shapes, elements=st.integers(-1000, 1000)),
        hnp.arrays(np.float64, st.tuples(st.integers(0, 60), st.just(3)), elements=ANY_FLOAT),
        st.lists(st.lists(ODD_VALUES, max_size=4), max_size=5),
    )


@given(cam1=tracks_arrays(), cam2=tracks_arrays())
def test_synchronize_on_arbitrary_arrays_raises_value_error_or_answers_finitely(cam1, cam2):
    result = answer(lambda: camsync.synchronize(cam1, cam2, rho=1.0, seed=0))
    if result is not None:
        finite_result(result)


PARAMETERS = st.fixed_dictionaries({}, optional={
    "rho": ODD_VALUES, "fps1": ODD_VALUES, "fps2": ODD_VALUES, "threshold": ODD_VALUES, "seed": ODD_VALUES,
    "beta0": ODD_VALUES, "max_gap": ODD_VALUES, "k_max": ODD_VALUES, "p_max": ODD_VALUES,
    "model": st.sampled_from(["F", "H", "E", 3]), "method": st.sampled_from(["auto", "iterative", "x"]),
    "interpolation": st.sampled_from(["linear", "cubic", "quintic"]),
    "error": st.sampled_from([None, "sampson", "transfer", "l2"]),
})


WALK_OPTIONS = ("beta0", "k_max", "p_max")
OPTIONS = ("max_gap", "interpolation", "error")


@pytest.mark.slow
@given(parameters=PARAMETERS)
def test_synchronize_with_arbitrary_parameters_raises_value_error_or_answers_finitely(parameters):
    scene = make_scene(150, beta=3.0, seed=1)
    walk = camsync.WalkOptions(**{k: parameters.pop(k) for k in WALK_OPTIONS if k in parameters})
    options = camsync.SyncOptions(walk=walk, **{k: parameters.pop(k) for k in OPTIONS if k in parameters})
    result = answer(lambda: camsync.synchronize(scene.cam1, scene.cam2, options=options, **parameters))
    if result is not None:
        finite_result(result)


@given(parameters=st.fixed_dictionaries({}, optional={
    "d": ODD_VALUES, "beta0": ODD_VALUES, "rho": ODD_VALUES, "threshold": ODD_VALUES, "seed": ODD_VALUES,
    "max_gap": ODD_VALUES, "max_iterations": ODD_VALUES, "model": st.sampled_from(["F", "H", None])}))
def test_estimate_with_arbitrary_parameters_raises_value_error_or_answers_finitely(parameters):
    scene = make_scene(150, beta=2.0, seed=2)
    options = camsync.EstimateOptions(**{k: parameters.pop(k) for k in ("max_gap", "max_iterations") if k in parameters})
    e = answer(lambda: camsync.estimate(scene.cam1, scene.cam2, options=options, **parameters))
    if e is not None:
        assert np.isfinite(e.beta) and (e.matrix is None or np.all(np.isfinite(e.matrix)))


SOLVERS = {"f_beta_8pt": 3, "f_beta_9pt": 3, "h_beta_5pt": 3, "f_7pt": 2, "f_8pt": 2, "h_4pt": 2}


@given(name=st.sampled_from(sorted(SOLVERS)),
       points=hnp.arrays(np.float64, st.tuples(st.integers(0, 12), st.integers(1, 3)), elements=ANY_FLOAT),
       degenerate=st.booleans())
def test_solvers_on_arbitrary_points_raise_value_error_or_return_finite_solutions(name, points, degenerate):
    if degenerate and len(points):
        points = np.repeat(points[:1], len(points), axis=0)  # every point the same
    arguments = [points, points[::-1].copy(), np.ones_like(points)][: SOLVERS[name]]
    out = answer(lambda: getattr(solvers, name)(*arguments))
    for array in () if out is None else out if isinstance(out, tuple) else (out,):
        assert np.all(np.isfinite(array))


@given(content=st.one_of(st.binary(max_size=200), st.text(max_size=200)),
       suffix=st.sampled_from([".txt", ".csv", ".dat"]))
def test_track_readers_on_arbitrary_files_raise_value_error_or_give_tracks(tmp_path, content, suffix):
    path = tmp_path / f"cam{suffix}"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    tracks = answer(lambda: read_tracks(path), names=(str(path),))
    if tracks is not None:
        assert tracks.n_samples > 0 and all(np.isfinite(t).all() for t in tracks)


CAMERA_ENTRY = st.fixed_dictionaries({"detections": st.sampled_from(["a.txt", "b.txt"])}, optional={
    "name": ODD_VALUES, "fps": ODD_VALUES, "format": st.sampled_from(["auto", "text", "xml", 1]),
    "calibration": st.sampled_from([None, 3]), "extra": ODD_VALUES})


@given(config=st.one_of(
    st.fixed_dictionaries({"cameras": st.lists(CAMERA_ENTRY, max_size=4)},
                          optional={"model": st.sampled_from(["F", "H", "Q"]), "reference": ODD_VALUES}),
    ODD_VALUES))
def test_network_configurations_raise_value_error_naming_the_file_or_load(tmp_path, config):
    (tmp_path / "a.txt").write_text("\n".join(f"{k} {10 + k} {20 + 2 * k}" for k in range(20)))
    (tmp_path / "b.txt").write_text("\n".join(f"{k} {30 + k} {20 - k}" for k in range(20)))
    path = tmp_path / "net.yaml"
    path.write_text(yaml.safe_dump(config))
    loaded = answer(lambda: read_config(path), names=("net.yaml", "calibration", ".txt"))
    if loaded is not None:
        assert len(loaded.tracks) >= 2 and all(f is None or (np.isfinite(f) and f > 0) for f in loaded.fps)


def reliable_is_within_a_frame(model, seed, beta, noise, outliers, speed):
    scene = make_scene(400, model=model, beta=beta, seed=seed, noise=noise, outlier_ratio=outliers, speed=speed)
    result = camsync.synchronize(scene.cam1, scene.cam2, model=model, rho=1.0, seed=seed)
    finite_result(result)
    if result.reliable:
        assert abs(result.beta - beta) < 1.0, result


@pytest.mark.parametrize("model", ["F", "H"])
@given(seed=st.integers(0, 10**6), beta=st.floats(-60, 60), noise=st.sampled_from([0.0, 0.5, 1.0]),
       outliers=st.sampled_from([0.0, 0.05, 0.1, 0.3]), speed=st.sampled_from([0.05, 1.0, 4.0, 8.0]))
@pytest.mark.slow
def test_a_reliable_result_is_within_a_frame_of_the_truth(model, seed, beta, noise, outliers, speed):
    reliable_is_within_a_frame(model, seed, beta, noise, outliers, speed)


# Confident-wrong cases the fuzz suite found, each reliable and more than a frame off before the
# fix its comment names; each now comes out right or unreliable.
FORMERLY_CONFIDENT_WRONG = [
    # The first three, before the refit contrast (camsync.geometry.scoring.refit_inliers): with 30 % outliers
    # in each camera the search's short RANSACs rarely draw a clean sample and miss the true shift,
    # and the wrong shift they keep is one that a model refitted a few frames away explains as well.
    # slow motion: a shift 172 frames off fitted most of its overlap
    dict(seed=0, beta=0.0, noise=0.0, outliers=0.3, speed=1.0),
    # noise as large as the threshold: F and beta settled 5 frames off, beta_std 0.3
    dict(seed=1497, beta=15.0, noise=2.0, outliers=0.3, speed=4.0),
    # the true shift was never confirmed; one 179 frames off (34 against a runner-up of 19) passed
    dict(seed=0, beta=25.09375, noise=1.0, outliers=0.3, speed=8.0),
    # H with slow motion (1 px per frame), noise half a pixel: beta settled 1.4 frames off with
    # beta_std 0.04. Interpolating camera 2's noisy samples made the refinement's cost ripple with
    # the fractional shift (a local minimum every frame) and its covariance take the interpolant's
    # noisy derivative for information; camera 2's samples are smoothed for the refinement now.
    dict(model="H", seed=420, beta=31.0, noise=0.5, outliers=0.0, speed=1.0),
    # the same setting: 1.1 frames off with beta_std 0.45 after the smoothing, rho refined 2.6
    # standard errors off over a 400-frame overlap; the nominal rho now weighs in the refinement
    dict(model="H", seed=8, beta=-13.842217871555142, noise=0.5, outliers=0.0, speed=1.0),
    # H, 1 px per frame, 1 px noise, 10 % outliers: rho 11 standard errors off and the mapping 1.4
    # frames off at the start of the overlap. Camera 2's last sample was an outlier, which the
    # running median (its window repeats an end sample three times) never flagged, and the spline
    # bent to it; the ends of a track are now checked against the line through their neighbours.
    dict(model="H", seed=315, beta=8.0, noise=1.0, outliers=0.1, speed=1.0),
    # F, 30 % outliers in each camera: the shift prior's peaks missed the true shift, and one 211
    # frames off (89 of its 143 overlapping samples, 2.4 times the runner-up among the peaks)
    # passed every rule. The running median of 5 samples is itself an outlier for 16 % of the
    # samples at that rate, which left the prior flat; camera 1's spikes are dropped before it now.
    dict(seed=404, beta=0.0, noise=0.0, outliers=0.3, speed=4.0),
    # F on a looping path that runs mostly along the epipolar lines, noise-free: an alias one loop
    # (57 frames) off fitted 216 of its 342 samples and beat the right shift, which fits all 400,
    # on support: 2 frames away the right shift still kept 73 % of its inliers. The search's support
    # now counts the inliers lost half the candidates' spacing away.
    dict(seed=564177, beta=0.0, noise=0.0, outliers=0.0, speed=4.0),
    # H, 1 px per frame, 1 px noise, on paths that are nearly conics in both images (a homography
    # maps a conic onto itself while sliding points along it, so the model absorbs most of the
    # time signal): 1.68, 1.33 and 1.05 frames off with beta_std 0.44-0.48. Over repeated noise the
    # errors spread 1.5 times the standard error: the smoothed trajectory's residuals hide the
    # slow part of camera 2's noise, the very part that moves beta. The noise is now judged on
    # camera 2's measured samples, and a mapping whose standard error exceeds half a frame at an
    # end of the inliers is unreliable (0.60-0.73 here).
    dict(model="H", seed=274530, beta=-24.6, noise=1.0, outliers=0.1, speed=1.0),
    dict(model="H", seed=1130, beta=0.0, noise=1.0, outliers=0.05, speed=1.0),
    dict(model="H", seed=12681, beta=-55.0, noise=1.0, outliers=0.0, speed=1.0),
]


@pytest.mark.parametrize("case", FORMERLY_CONFIDENT_WRONG)
def test_formerly_confident_wrong_cases_are_right_or_unreliable(case):
    reliable_is_within_a_frame(**{"model": "F", **case})


def truth_at_reference(result, scene, frames1=0.0, frames2=0.0) -> float:
    """The result's mapping error at its reference instant, frames of camera 2 (both cameras'
    frame numbers moved by frames1, frames2 from the scene's)."""
    i = result.reference["frame1"]
    return float(result.mapping(i) - (scene.rho * (i - frames1) + scene.beta + frames2))


@given(seed=st.integers(0, 10**6), period=st.integers(250, 900), drift=st.sampled_from([0.0, 0.02, 0.1]),
       laps=st.integers(-1, 1))
@pytest.mark.slow
def test_a_reliable_result_on_a_loop_is_within_a_frame_or_says_it_is_ambiguous(seed, period, drift, laps):
    scene = make_scene(1000, beta=laps * period + 2.5, seed=seed, flight=Flight(period, drift))
    result = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=seed)
    finite_result(result)
    if result.reliable:
        assert abs(truth_at_reference(result, scene)) < 1.0, result


@given(seed=st.integers(0, 10**6), start=st.sampled_from([0.0, 1_296_000.0, 1e9, 1e12]),
       epoch=st.sampled_from([None, 0.0, 1.7e9]), beta=st.floats(-100, 100))
@pytest.mark.slow
def test_where_frame_0_and_time_0_are_changes_nothing_a_person_reads(seed, start, epoch, beta):
    scene = make_scene(600, beta=beta, seed=seed)

    def moved(tracks, seconds):
        rows = [np.column_stack([t[:, 0] + start, t[:, 1:]]) for t in tracks]
        times = None if seconds is None else [seconds + t[:, 0] / 30.0 for t in tracks]
        return camsync.Tracks(rows, tracks.name, times, None if seconds is None else 30.0)

    result = camsync.synchronize(moved(scene.cam1, epoch), moved(scene.cam2, None if epoch is None else epoch + 7.25),
                                 fps1=30.0, fps2=30.0, seed=seed)
    finite_result(result)
    data = result.to_dict()
    assert data["offset_seconds"] is None or np.isfinite(data["offset_seconds"])
    if result.reliable:
        if epoch is None:
            assert abs(truth_at_reference(result, scene, start, start)) < 1.0, result
        assert abs(data["offset_seconds"] - ((7.25 if epoch is not None else 0.0) + beta / 30.0)) * 30 < 1.0


@pytest.mark.slow
@given(seed=st.integers(0, 10**6), rate=st.floats(0.995, 1.005), beta=st.floats(-300, 300))
def test_a_reliable_result_at_nominal_rates_slightly_off_is_within_a_frame(seed, rate, beta):
    scene = make_scene(1500, beta=beta, rho=rate, seed=seed, max_shift=0)
    result = camsync.synchronize(scene.cam1, scene.cam2, fps1=30.0, fps2=30.0, seed=seed)
    finite_result(result)
    if result.reliable:
        assert abs(truth_at_reference(result, scene)) < 1.0, result


@given(seed=st.integers(0, 10**6), length=st.integers(60, 300), start=st.integers(0, 2500),
       short_first=st.booleans())
@pytest.mark.slow
def test_a_reliable_result_with_a_short_clip_on_either_side_is_within_a_frame(seed, length, start, short_first):
    scene = make_scene(3000, beta=0.0, seed=seed, max_shift=0)
    rows = scene.cam2.tracks[0]
    clip = camsync.Tracks(rows[(rows[:, 0] >= start) & (rows[:, 0] < start + length)], "clip")
    pair = (clip, scene.cam1) if short_first else (scene.cam1, clip)
    result = answer(lambda: camsync.synchronize(*pair, fps1=30.0, fps2=30.0, seed=seed))
    if result is not None:
        finite_result(result)
        if result.reliable:
            i = result.reference["frame1"]
            assert abs(float(result.mapping(i)) - i) < 1.0, result
