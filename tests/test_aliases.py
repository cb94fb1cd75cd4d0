"""Periodic motion: shifts a lap apart explain the data alike, and the answer says so instead of
picking one of them with confidence."""

import numpy as np
import pytest

from camsync import synchronize
from camsync.pair.aliases import self_similar_lags
from camsync.synthetic import Flight, make_scene
from camsync.tracks.container import Tracks


@pytest.mark.parametrize("seed, period, drift", [(0, 750, 0.0), (1, 800, 0.05), (2, 700, 0.0)])
def test_a_loop_one_lap_later_is_ambiguous_not_confidently_wrong(seed, period, drift):
    scene = make_scene(1000, beta=-period + 3.3, seed=seed, flight=Flight(period, drift))
    result = synchronize(scene.cam1, scene.cam2, seed=1, fps1=30.0, fps2=30.0)
    assert not result.reliable
    assert any(r.startswith("ambiguous: shifts") and "periodic motion" in r for r in result.reasons)
    shifts = [a.shift for a in result.aliases] + [result.beta]
    # The truth is one of the family, to a few frames (an alias's refit is a short RANSAC, and a
    # drifting loop repeats only nearly).
    assert min(abs(s - scene.beta) for s in shifts) < (4.0 if drift == 0 else 8.0)
    assert all(abs(a.period - period) < 15 for a in result.aliases)
    assert result.to_dict()["aliases"] == [a.to_dict() for a in result.aliases]


def test_a_loop_is_seen_repeating_itself_at_its_period():
    scene = make_scene(2000, beta=0.0, seed=3, flight=Flight(600))
    lags = self_similar_lags(scene.cam1)
    assert lags and min(abs(lag - 600) for lag in lags) <= 1.0


@pytest.mark.parametrize("model", ["F", "H"])
def test_a_path_that_never_repeats_has_no_alias(model):
    for seed in range(3):
        scene = make_scene(1500, seed=40 + seed, model=model, max_shift=700)
        result = synchronize(scene.cam1, scene.cam2, seed=1, model=model, fps1=30.0, fps2=30.0)
        assert result.reliable and not result.aliases, result.reasons
        assert abs(result.beta - scene.beta) < 0.5


def test_tracks_on_fractional_clock_frames_are_judged_like_frame_numbers():
    scene = make_scene(1000, beta=0.0, seed=5, flight=Flight(300))
    rows = scene.cam1.tracks[0]
    clock = Tracks(np.column_stack([rows[:, 0] * 1.0004 + 0.37, rows[:, 1:]]), "clock frames")
    lags = self_similar_lags(clock)
    assert lags and min(abs(lag - 300 * 1.0004) for lag in lags) <= 1.0
