"""Tracks, camera 2's interpolated track curves, and correspondence generation."""

import numpy as np
import pytest

from camsync import Tracks
from camsync.formats.track_files import read_tracks
from camsync.tracks.curve import (
    TrackCurve,
    correspondences,
    measured_points,
    sampled_correspondences,
    track_curves,
)
from camsync.tracks.spikes import without_spikes
from camsync.tracks.spline import run_index, smoothed, smoothing_penalty, smoothing_spline_values


def linear_track(frames, start=(100.0, 200.0), velocity=(3.0, -2.0)):
    frames = np.asarray(frames, dtype=float)
    return np.column_stack([frames, start[0] + velocity[0] * frames, start[1] + velocity[1] * frames])


@pytest.mark.parametrize("interpolation", ["linear", "cubic"])
def test_interpolation_is_exact_on_uniform_motion(interpolation):
    curves = TrackCurve(linear_track(range(0, 50)), interpolation)
    j = np.array([0.0, 0.25, 10.5, 48.9, 49.0])
    points, valid = curves(j)
    assert valid.all()
    assert np.allclose(points, linear_track(j)[:, 1:], atol=1e-9)


def test_interpolation_never_crosses_a_long_gap():
    frames = list(range(0, 10)) + [11, 12] + list(range(20, 30))  # a gap of 2 (allowed), one of 8
    curves = TrackCurve(linear_track(frames), max_gap=2)
    _, valid = curves(np.array([-0.5, 0.0, 10.5, 15.0, 12.5, 20.0, 29.0, 29.5]))
    assert valid.tolist() == [False, True, True, False, False, True, True, False]


def test_linear_interpolation_matches_numpy_inside_runs_for_any_query_order():
    rng = np.random.default_rng(3)
    for _ in range(50):
        frames = np.sort(rng.choice(80, size=int(rng.integers(1, 40)), replace=False)).astype(float)
        track = np.column_stack([frames, rng.normal(size=(len(frames), 2))])
        j = np.concatenate([rng.uniform(-5, 85, 100), np.sort(rng.uniform(-5, 85, 100)), frames])
        points, valid = TrackCurve(track, "linear")(j)
        # The run logic of the cubic path (runs of >= 4 samples are splines, shorter ones linear)
        # must agree on where the curves exists.
        assert (TrackCurve(track, "cubic")(j)[1] == valid).all()
        expected = np.column_stack([np.interp(j, frames, track[:, c]) for c in (1, 2)])
        assert np.allclose(points[valid], expected[valid])
        assert (points[~valid] == 0).all()


def test_correspondences_follow_the_time_model_with_rho_and_backward_d():
    cam1 = Tracks(linear_track(range(0, 40), start=(0, 0), velocity=(1, 1)))
    cam2 = Tracks(linear_track(np.arange(0, 100), start=(500, 500), velocity=(2.0, 0.5)))
    data = correspondences(cam1, track_curves(cam2), beta0=3.5, rho=0.5, d=-2)
    j0 = 0.5 * data.frames + 3.5
    assert np.allclose(data.u, linear_track(j0, start=(500, 500), velocity=(2.0, 0.5))[:, 1:])
    assert np.allclose(data.v, [2.0, 0.5])  # per frame, whatever the sign of d
    assert np.allclose(data.x1, data.frames[:, None] * [1, 1])
    assert len(data) == 40


@pytest.mark.parametrize("central", [False, True])
def test_linear_correspondences_in_the_core_equal_the_sampled_ones(central):
    # The core's one-pass path against the same correspondences from the curves's points: equal
    # to the last bit, on tracks with gaps, strided camera-1 rows, rho != 1 and either sign of d.
    rng = np.random.default_rng(5)
    for _ in range(20):
        frames = np.sort(rng.choice(300, size=200, replace=False)).astype(float)
        curves = TrackCurve(np.column_stack([frames, rng.normal(size=(200, 2)) * 50]), "linear")
        track = np.column_stack([np.arange(0.0, 400.0), rng.normal(size=(400, 2))])[:: int(rng.integers(1, 4))]
        beta0, rho, d = rng.uniform(-50, 50), rng.choice([0.5, 1.0, 1.3]), rng.choice([-8.0, -1.0, 2.0, 16.0])
        fast = curves.correspondences(track, beta0, rho, d, central)
        sampled = sampled_correspondences(curves, track, beta0, rho, d, central)
        assert 0 < len(fast[0]) < len(track)
        for a, b in zip(fast, sampled):
            assert a.shape == b.shape and np.array_equal(a, b)


def test_correspondences_skip_samples_outside_camera_2():
    cam1 = Tracks(linear_track(range(0, 100)))
    cam2 = Tracks(linear_track(range(0, 50)))
    data = correspondences(cam1, track_curves(cam2), beta0=-10.0, rho=1.0, d=4)
    assert data.frames.min() == 10 and data.frames.max() == 55  # j0 = i - 10 and j0 + 4 within 0..49


@pytest.mark.parametrize(
    "tracks,message",
    [
        (np.zeros((5, 2)), "shape \\(n, 3\\)"),
        (np.zeros((0, 3)), "empty"),
        ([], "no tracks"),
        (np.array([[0, 1, 2], [0, 1, 2.0]]), "frames must increase, row 1"),
        (np.array([[0, 1, 2], [1, np.nan, 2.0]]), "non-finite value in row 1"),
        ("abc", "numeric"),
    ],
)
def test_bad_tracks_raise_value_error(tracks, message):
    with pytest.raises(ValueError, match=message):
        Tracks(tracks, "cam")


def test_a_fractional_track_id_is_an_error_naming_the_file_and_line(tmp_path):
    path = tmp_path / "cam.csv"
    path.write_text("frame,x,y,track\n0,1,2,1\n1,2,3,1.5\n")
    with pytest.raises(ValueError, match=r"cam.csv:3: track id must be an integer, got 1.5"):
        read_tracks(path)


def test_a_binary_file_is_an_error_naming_the_file(tmp_path):
    path = tmp_path / "cam.txt"
    path.write_bytes(b"\xff\xfe\x00\x01garbage\x9c")
    with pytest.raises(ValueError, match=r"cam.txt: not a text file"):
        read_tracks(path)


def test_the_cubic_trajectory_is_scipys_spline_in_every_run_and_the_chord_in_short_ones():
    from scipy.interpolate import CubicSpline

    rng = np.random.default_rng(3)
    frames = np.cumsum(rng.choice([1, 1, 1, 2, 3, 5, 9], 400)).astype(float)
    points = rng.normal(size=(400, 2)).cumsum(axis=0)
    curves = TrackCurve(np.column_stack([frames, points]), "cubic", max_gap=2.0)
    breaks = np.flatnonzero(np.diff(frames) > 2.0) + 1
    for a, b in zip(np.concatenate([[0], breaks]), np.concatenate([breaks, [len(frames)]])):
        if b - a < 2:
            continue
        j = np.linspace(frames[a], frames[b - 1], 17)
        got, valid = curves(j)
        assert valid.all()
        if b - a >= 4:
            expected = CubicSpline(frames[a:b], points[a:b])(j)
        else:
            expected = np.column_stack([np.interp(j, frames[a:b], points[a:b, c]) for c in (0, 1)])
        np.testing.assert_allclose(got, expected, atol=1e-9)


def test_the_smoothing_spline_is_scipys_in_every_run_for_any_penalty():
    from scipy.interpolate import make_smoothing_spline

    rng = np.random.default_rng(4)
    frames = np.cumsum(rng.choice([1.0, 1.0, 1.5, 2.0, 7.0], 300))
    points = rng.normal(size=(300, 2)).cumsum(axis=0)
    run = run_index(frames, 2.0)
    for penalty in (0.0, 0.01, 3.0, 1e4):
        got = smoothing_spline_values(frames, points, run, penalty)
        for r in np.unique(run):
            rows = run == r
            if rows.sum() < 3 or penalty == 0.0:  # nothing to smooth, or no penalty: the samples
                np.testing.assert_allclose(got[rows], points[rows], atol=1e-9)
            elif rows.sum() >= 5:  # as many as scipy's needs
                expected = make_smoothing_spline(frames[rows], points[rows], lam=penalty)(frames[rows])
                np.testing.assert_allclose(got[rows], expected, atol=1e-8)


def test_smoothing_takes_the_noise_off_slow_motion_and_leaves_fast_motion_alone():
    rng = np.random.default_rng(5)
    frames = np.arange(600.0)
    slow = np.column_stack([frames, 300 + 0.5 * frames, 200 + 20 * np.sin(frames / 90)])
    fast = np.column_stack([frames, 500 + 300 * np.cos(frames / 6), 500 + 300 * np.sin(frames / 5)])
    for truth, gain in ((slow, 0.5), (fast, 1.0)):
        noisy = truth.copy()
        noisy[:, 1:3] += rng.normal(0, 0.5, (600, 2))
        error = np.linalg.norm(smoothed(Tracks(noisy), 2.0).tracks[0][:, 1:3] - truth[:, 1:3], axis=1)
        raw = np.linalg.norm(noisy[:, 1:3] - truth[:, 1:3], axis=1)
        assert np.sqrt(np.mean(error**2)) < gain * np.sqrt(np.mean(raw**2)) * 1.05


def test_a_hovering_stretch_does_not_choose_the_smoothing_of_the_moving_one():
    frames = np.arange(1000.0)
    moving = np.column_stack([frames, 500 + 300 * np.cos(frames / 6), 500 + 300 * np.sin(frames / 5)])
    moving[:700, 1:3] = moving[700, 1:3]  # still for 700 frames, then fast
    moving[:, 1:3] += np.random.default_rng(6).normal(0, 0.5, (1000, 2))
    still, fast = (smoothing_penalty(Tracks(part), 2.0) for part in (moving[:700], moving[700:]))
    whole = smoothing_penalty(Tracks(moving), 2.0)
    assert whole <= 10 * fast and 100 * whole <= still


@pytest.mark.parametrize("spikes, velocity", [([0, 40, 99], (4.0, -3.0)),
                                              ([], (20.0, -15.0))])  # 25 px per frame: the fast ends stay
def test_spikes_are_dropped_at_the_ends_of_a_track_too(spikes, velocity):
    track = linear_track(np.arange(100), velocity=velocity)
    track[spikes, 1:3] += 300.0
    kept = without_spikes(Tracks(track), 10.0).tracks[0]
    np.testing.assert_array_equal(kept[:, 0], np.delete(np.arange(100), spikes))


def test_measured_points_move_the_nearest_sample_along_the_trajectory():
    track = linear_track(np.concatenate([np.arange(50), np.arange(60, 100)]))
    noisy = track.copy()
    noisy[:, 1:3] += np.random.default_rng(0).normal(size=(len(track), 2))
    spline = track_curves(Tracks(track), "cubic", 2.0)
    j = np.array([10.3, 10.7, 49.0, 49.6, 55.0, 61.2])
    points, valid = measured_points(Tracks(noisy), spline, np.zeros(len(j), int), j)
    np.testing.assert_array_equal(valid, [True, True, True, False, False, True])  # 49.6: past the run's end
    nearest = np.array([10, 11, 49, 61])  # row of the sample nearest each valid j
    rows = np.array([10, 11, 49, 51])
    moved = noisy[rows, 1:3] + np.outer(j[valid] - nearest, [3.0, -2.0])
    np.testing.assert_allclose(points[valid], moved)
