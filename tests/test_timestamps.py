"""Video timestamps that real files carry: joined recordings whose clock starts again are refused,
naming the time, instead of being tracked as one recording."""

import numpy as np
import pytest
from videos import write_video

from camsync.video import presentation_times
from camsync.video.decode import VideoError


def test_joined_transport_streams_whose_clock_starts_again_are_refused_naming_the_time(tmp_path):
    parts = [tmp_path / "a.ts", tmp_path / "b.ts"]
    for part in parts:
        write_video(part, np.arange(90) / 30, "mpegts")
    joined = tmp_path / "joined.ts"
    joined.write_bytes(parts[0].read_bytes() + parts[1].read_bytes())
    assert len(presentation_times(parts[0])) == 90
    with pytest.raises(VideoError, match=r"joined.ts: the timestamps start again at \d+\.\d+ s after \d+\.\d+ s"):
        presentation_times(joined)


def test_a_repeated_timestamp_drops_that_frame_with_a_warning(caplog):
    from camsync.video.decode import without_repeats

    times = np.array([0.0, 1 / 30, 2 / 30, 2 / 30, 3 / 30])
    kept = without_repeats("phone.mp4", times)
    assert np.array_equal(kept, [0.0, 1 / 30, 2 / 30, 3 / 30])
    assert "phone.mp4: 1 frame(s) repeat the timestamp" in caplog.text
