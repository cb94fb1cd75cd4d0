"""Results quoted where they were measured: a mapping, its offset and its standard errors do not
depend on where frame 0 or time 0 is (timecode frame numbers, Unix-epoch timestamps)."""

import numpy as np
import pytest

from camsync import synchronize
from camsync.pair.result import clock_reading
from camsync.synthetic import make_scene
from camsync.tracks.container import Tracks

EPOCH = 1.7e9
AHEAD = 100.5  # camera 2's clock against camera 1's, seconds


@pytest.fixture(scope="module")
def scene():
    return make_scene(1500, beta=12.4, seed=8, max_shift=0)


def _moved(tracks: Tracks, frames: float = 0.0, seconds: float | None = None, fps: float = 30.0) -> Tracks:
    rows = [np.column_stack([t[:, 0] + frames, t[:, 1:]]) for t in tracks]
    times = None if seconds is None else [seconds + t[:, 0] / fps for t in tracks]
    return Tracks(rows, tracks.name, times, None if seconds is None else fps)


def test_epoch_timestamps_give_the_offset_at_the_data_not_at_time_zero(scene):
    result = synchronize(_moved(scene.cam1, seconds=EPOCH), _moved(scene.cam2, seconds=EPOCH + AHEAD), seed=3,
                         fps1=30.0, fps2=30.0)
    assert result.reliable and result.timed
    truth = AHEAD + scene.beta / 30  # t2 - t1 at any instant: rate 1
    assert abs(result.offset_seconds - truth) * 30 < 0.1
    assert result.offset_seconds_std * 30 < 0.1
    ref = result.reference
    first, last = EPOCH, EPOCH + 1500 / 30
    assert first < ref["time1"] < last and abs(ref["time2"] - ref["time1"] - result.offset_seconds) < 1e-6
    assert abs(result.time_mapping(ref["time1"] + 10.0) - (ref["time1"] + 10.0 + truth)) * 30 < 0.1
    data = result.to_dict()
    assert data["reference"] == ref and data["offset_seconds"] == result.offset_seconds
    assert "UTC" in result.summary()


def test_timecode_frames_give_the_same_mapping_and_errors_as_frames_from_zero(scene):
    start = 1_296_000  # 12:00:00 at 30 fps
    near = synchronize(scene.cam1, scene.cam2, seed=3, fps1=30.0, fps2=30.0)
    far = synchronize(_moved(scene.cam1, start), _moved(scene.cam2, start), seed=3, fps1=30.0, fps2=30.0)
    assert near.reliable and far.reliable
    assert far.reference["frame1"] == pytest.approx(near.reference["frame1"] + start)
    assert far.offset_seconds == pytest.approx(near.offset_seconds, abs=1e-4)
    assert far.reference_std == pytest.approx(near.reference_std, rel=0.05)
    assert far.beta_is_extrapolation and not near.beta_is_extrapolation
    # beta is the intercept at frame 0, with the error an extrapolation that far has.
    assert far.beta_std > 10 * far.reference_std
    assert "12:00:" in far.summary() and "an extrapolation" in far.summary()


def test_frames_near_a_trillion_keep_the_standard_error_of_frames_near_zero(scene):
    near = synchronize(scene.cam1, scene.cam2, seed=3, fps1=30.0, fps2=30.0)
    far = synchronize(_moved(scene.cam1, 1e12), _moved(scene.cam2, 1e12), seed=3, fps1=30.0, fps2=30.0)
    assert far.reliable
    i = far.reference["frame1"]
    assert float(far.mapping_std(i)) == pytest.approx(float(near.mapping_std(i - 1e12)), rel=0.1)
    assert far.reference["frame2"] - far.reference["frame1"] == pytest.approx(
        near.reference["frame2"] - near.reference["frame1"], abs=0.01)


@pytest.mark.parametrize("seconds, reading", [(43207.5, "12:00:07.50"), (-61.25, "-0:01:01.25"),
                                              (59.999, "0:01:00.00"), (1.7e9, "2023-11-14 22:13:20.00 UTC")])
def test_clock_readings_are_written_as_a_person_reads_a_clock(seconds, reading):
    assert clock_reading(seconds) == reading
