"""Tiny videos with chosen timestamps, written with PyAV, for the tests of the decoder."""

from __future__ import annotations

from fractions import Fraction

import av
import numpy as np

TIME_BASE = Fraction(1, 90000)


def write_video(path, times, container_format=None) -> None:
    """A 64x48 H.264 video whose frames carry the given timestamps (seconds)."""
    container = av.open(str(path), "w", format=container_format)
    stream = container.add_stream("libx264", rate=30)
    stream.width, stream.height, stream.pix_fmt = 64, 48, "yuv420p"
    stream.time_base = TIME_BASE
    stream.codec_context.time_base = TIME_BASE
    for k, t in enumerate(times):
        frame = av.VideoFrame.from_ndarray(np.full((48, 64), 8 * (k % 30), np.uint8), format="gray")
        frame = frame.reformat(format="yuv420p")
        frame.pts, frame.time_base = int(round(t * 90000)), TIME_BASE
        container.mux(stream.encode(frame))
    container.mux(stream.encode(None))
    container.close()
