"""Video timestamps that real files carry: joined recordings whose clock starts again are refused,
naming the time, instead of being tracked as one recording."""

from fractions import Fraction

import av
import numpy as np
import pytest

from camsync.video import presentation_times
from camsync.video.decode import VideoError


def _write(path, times, container_format=None):
    container = av.open(str(path), "w", format=container_format)
    stream = container.add_stream("libx264", rate=30)
    stream.width, stream.height, stream.pix_fmt = 64, 48, "yuv420p"
    stream.time_base = Fraction(1, 90000)
    stream.codec_context.time_base = Fraction(1, 90000)
    for k, t in enumerate(times):
        frame = av.VideoFrame.from_ndarray(np.full((48, 64), 8 * (k % 30), np.uint8), format="gray")
        frame = frame.reformat(format="yuv420p")
        frame.pts, frame.time_base = int(round(t * 90000)), stream.time_base
        container.mux(stream.encode(frame))
    container.mux(stream.encode(None))
    container.close()


def test_joined_transport_streams_whose_clock_starts_again_are_refused_naming_the_time(tmp_path):
    parts = [tmp_path / "a.ts", tmp_path / "b.ts"]
    for part in parts:
        _write(part, np.arange(90) / 30, "mpegts")
    joined = tmp_path / "joined.ts"
    joined.write_bytes(parts[0].read_bytes() + parts[1].read_bytes())
    assert len(presentation_times(parts[0])) == 90
    with pytest.raises(VideoError, match=r"joined.ts: the timestamps start again at \d+\.\d+ s after \d+\.\d+ s"):
        presentation_times(joined)
