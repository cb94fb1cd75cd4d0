"""Tracks not matched across cameras: the matching found with the mapping, from geometry and time."""

import json

import numpy as np
import pytest

import camsync
from camsync.synthetic import Flight, MovingObject, VideoCamera, make_multi_scene, make_scene, render_scene
from camsync.tracks.container import Tracks
from camsync.video import track


def _pairs(result):
    return [(m.track1, m.track2) for m in result.matching.matches]


@pytest.mark.slow
@pytest.mark.parametrize("model,seed", [("F", 1), ("F", 2), ("F", 3), ("H", 1), ("H", 5)])
def test_unmatched_tracks_of_several_objects(model, seed):
    """Objects seen by subsets of the cameras, fragments, clutter, ids shuffled: the shift within a
    quarter frame, reliable, and the co-visible samples matched to the right tracks."""
    scene = make_multi_scene(seed=seed, model=model)
    result = camsync.synchronize(scene.cam1, scene.cam2, model=model, fps1=30, fps2=30, seed=0, match="auto")
    assert result.reliable, result.reasons
    assert abs(result.beta - scene.beta) < 0.25
    assert scene.right_share(_pairs(result)) >= 0.95
    clutter1 = set(np.flatnonzero(scene.objects1 < 0))
    assert clutter1 <= set(result.matching.unmatched1)


@pytest.mark.slow
def test_no_object_seen_by_both_cameras_is_unreliable():
    first, second = make_multi_scene(seed=1), make_multi_scene(seed=2)
    result = camsync.synchronize(first.cam1, second.cam2, fps1=30, fps2=30, seed=0, match="auto")
    assert not result.reliable and result.reasons


def test_fragments_match_one_long_track_and_clutter_stays_unmatched():
    scene = make_scene(1500, beta=37.3, seed=4, outlier_ratio=0.0)
    whole = scene.cam1.tracks[0]
    rng = np.random.default_rng(4)
    fragments = [whole[0:450], whole[470:1000], whole[1020:1500]]
    clutter = [np.column_stack([np.arange(200, 600), np.cumsum(rng.normal(0, 3, (400, 2)), axis=0) + 500])]
    cam1 = Tracks(clutter + fragments, "cam1")
    result = camsync.synchronize(cam1, scene.cam2, fps1=30, fps2=30, seed=0)  # different counts: auto
    assert result.matching is not None and result.reliable, result.reasons
    assert abs(result.beta - scene.beta) < 0.1
    assert sorted(_pairs(result)) == [(1, 0), (2, 0), (3, 0)]
    assert result.matching.unmatched1 == [0]
    data = json.loads(json.dumps(result.to_dict()))
    assert [m["track1"] for m in data["matching"]["matches"]] == [m.track1 for m in result.matching.matches]
    assert all(m["n_inliers"] <= m["n_overlap"] for m in data["matching"]["matches"])


def test_given_matching_is_unchanged():
    scene = make_scene(600, beta=12.5, seed=2)
    result = camsync.synchronize(scene.cam1, scene.cam2, fps1=30, fps2=30, seed=0)
    assert result.matching is None and result.to_dict()["matching"] is None


@pytest.mark.slow
def test_rendered_videos_of_two_objects(tmp_path):
    """A drone and a ball seen by two cameras: their tracks matched and the offset found in seconds."""
    cameras = [VideoCamera("a", 640, 360, 30.0, start=0.6), VideoCamera("b", 640, 360, 25.0, start=0.0)]
    scene = render_scene(tmp_path, cameras, duration=12.0, objects=[MovingObject("drone"), MovingObject("ball", 0.25)],
                         speed=2.5, seed=11)
    tracks = [track(v.path, cache=False) for v in scene.videos]
    result = camsync.synchronize(*tracks, seed=0)  # timed tracks: match="auto"
    assert result.matching is not None and result.reliable, result.reasons
    assert abs(result.offset_seconds - scene.offset()) * 25 < 0.1
    assert len(result.matching.matches) >= 2


@pytest.mark.slow
def test_report_colours_the_matches(tmp_path):
    from camsync.report.pair import write_sync_report

    scene = make_multi_scene(seed=2)
    result = camsync.synchronize(scene.cam1, scene.cam2, fps1=30, fps2=30, seed=0, match="auto")
    page = write_sync_report(tmp_path, result).read_text()
    assert "matches.png" in page and (tmp_path / "matches.png").stat().st_size > 10_000
    groups = result.matching.objects()
    assert set(groups) == {m.track2 for m in result.matching.matches}


def _formation(seed):
    rng = np.random.default_rng(seed)
    return make_scene(1500, seed=seed, max_shift=300, flight=Flight(twin=rng.uniform(-1, 1, 3) * np.array([1, 0.3, 1])))


@pytest.mark.parametrize("seed", [1, 4])
def test_a_twin_in_formation_seen_by_one_camera_leaves_the_matching_unresolved_not_the_mapping(seed):
    scene = _formation(seed)
    only_object = Tracks([scene.cam2.tracks[1]], "cam2")  # camera 1 sees the object and its twin
    result = camsync.synchronize(scene.cam1, only_object, seed=seed, fps1=30.0, fps2=30.0, match="auto")
    assert result.reliable and abs(result.beta - scene.beta) < 0.1  # the mapping is the same either way
    assert result.matching_reasons and "not unique" in result.matching_reasons[0]
    data = result.to_dict()["matching"]
    assert data["resolved"] is False and data["alternative"] > 0
    assert result.relative_pose is None


def test_twins_seen_by_both_cameras_are_told_apart():
    scene = _formation(2)
    result = camsync.synchronize(scene.cam1, scene.cam2, seed=2, fps1=30.0, fps2=30.0, match="auto")
    assert result.reliable and not result.matching_reasons
    assert sorted((m.track1, m.track2) for m in result.matching.matches) == [(0, 1), (1, 0)]
