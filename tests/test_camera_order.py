"""The cameras are treated alike: a short clip is synchronized against a long recording whichever
camera it is."""

import pytest

from camsync import synchronize
from camsync.synthetic import make_scene
from camsync.tracks.container import Tracks


@pytest.mark.parametrize("seed, start", [(202, 1100), (205, 2000)])
def test_a_short_clip_as_camera_2_is_found_as_it_is_as_camera_1(seed, start):
    scene = make_scene(3000, seed=seed, beta=0.0, max_shift=0)
    rows = scene.cam2.tracks[0]
    clip = Tracks(rows[(rows[:, 0] >= start) & (rows[:, 0] < start + 250)], "clip")
    as_camera_2 = synchronize(scene.cam1, clip, seed=1, fps1=30.0, fps2=30.0)
    as_camera_1 = synchronize(clip, scene.cam1, seed=1, fps1=30.0, fps2=30.0)
    for result in (as_camera_2, as_camera_1):
        assert result.reliable, result.reasons
        assert abs(float(result.mapping(result.reference["frame1"])) - result.reference["frame1"]) < 0.5
