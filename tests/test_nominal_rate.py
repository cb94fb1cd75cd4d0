"""A video's nominal frame rate comes from its typical frame interval, never from a count over
gaps or dropped frames."""

from fractions import Fraction

import numpy as np
import pytest
from videos import write_video

from camsync.video import probe
from camsync.video.decode import nominal_rate


def _times(fps, n, rng=None, drop=0.0, gap_after=None, gap=0.0):
    times = np.arange(n) / fps
    if gap_after is not None:
        times[gap_after:] += gap
    if drop:
        times = times[rng.random(n) >= drop]
    return times


def test_dropped_frames_leave_the_rate_of_the_typical_interval():
    times = _times(10.0, 600, np.random.default_rng(1), drop=0.12)
    average = (len(times) - 1) / (times[-1] - times[0])
    assert average < 9.0  # what a count over the duration says
    assert nominal_rate([average], times) == pytest.approx(10.0)


@pytest.mark.parametrize("gap", [3.0, 3600.0])
def test_a_gap_in_the_recording_does_not_change_the_rate(gap):
    times = _times(30.0, 300, gap_after=150, gap=gap)
    average = (len(times) - 1) / (times[-1] - times[0])
    assert nominal_rate([None, average], times) == pytest.approx(30.0)
    assert nominal_rate([Fraction(30000, 1001), average], times) == pytest.approx(30000 / 1001)


def test_a_video_with_a_gap_is_probed_at_its_frame_rate(tmp_path):
    path = tmp_path / "gap.mp4"
    write_video(path, _times(30.0, 60, gap_after=30, gap=3.0))
    assert probe(path).fps == pytest.approx(30.0, rel=1e-3)
