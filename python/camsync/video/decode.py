"""Decoding with exact timestamps (PyAV): probe a file, stream its frames' luma one at a time.

Times are the container's presentation timestamps in seconds, exact for variable-frame-rate
files; a frame's index is its place in presentation order, counted over the whole file (from the
packet table, so that it holds after a seek too).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import av
import numpy as np

from ..validate import InputError, MissingFile

log = logging.getLogger(__name__)
IRREGULAR_TOLERANCE = 0.01  # relative spread of the frame intervals above which timestamps are irregular


class VideoError(InputError):
    """A file that cannot be read as a video; the message names the file."""

    def __init__(self, path, message: str):
        super().__init__(f"{path}: {message}")


@dataclass(frozen=True)
class VideoInfo:
    """What a video file says of itself. width, height: the picture as displayed (rotation
    applied); rotation: degrees counterclockwise that the display turns the coded picture;
    variable_frame_rate: whether the frame intervals are irregular (jitter or dropped frames)."""

    path: str
    fps: float  # the stream's nominal rate
    frame_count: int
    width: int
    height: int
    duration: float  # seconds from the first frame to the end of the last
    rotation: int
    variable_frame_rate: bool
    codec: str
    start_time: float  # the first frame's time, seconds


@dataclass
class Frame:
    """One decoded frame: luma as coded (before rotation), its index, its time in seconds and the
    stream's nominal rate."""

    index: int
    time: float
    luma: np.ndarray  # (coded height, coded width) uint8
    fps: float


def _open(path):
    path = Path(path)
    if not path.is_file():
        raise MissingFile(path)
    try:
        container = av.open(str(path))
    except (av.error.FFmpegError, UnicodeDecodeError) as error:
        raise VideoError(path, f"not a readable video, or a truncated one ({error.strerror or error})") from None
    if not container.streams.video:
        container.close()
        raise VideoError(path, "no video stream")
    return container


def presentation_times(path) -> np.ndarray:
    """Every frame's presentation timestamp in seconds, in presentation order, from the packets
    (demuxed, not decoded)."""
    with _open(path) as container:
        return _packet_times(path, container, container.streams.video[0])


# In decode order a frame's timestamp may precede the ones before it by a few frames (B-frames);
# one that falls this far behind them starts the clock again (concatenated MPEG-TS files).
RESTART_SECONDS = 1.0


def _packet_times(path, container, stream) -> np.ndarray:
    try:
        packets = [p.pts for p in container.demux(stream) if p.size > 0]
    except av.error.FFmpegError as error:
        raise VideoError(path, f"cannot read the packets ({error})") from None
    pts = [t for t in packets if t is not None]
    if packets and not pts:
        raise VideoError(path, f"its frames carry no timestamps (a raw {stream.codec_context.name} stream, not in a "
                               f"container?): wrap it first, e.g. ffmpeg -r RATE -i FILE -c copy out.mp4")
    if not pts:
        raise VideoError(path, "no video frames")
    times = np.array(pts, dtype=np.int64) * float(stream.time_base)
    latest = np.maximum.accumulate(times)
    restart = np.flatnonzero(times[1:] < latest[:-1] - RESTART_SECONDS)
    if len(restart):
        k = restart[0] + 1
        raise VideoError(path, f"the timestamps start again at {times[k]:.3f} s after {latest[k - 1]:.3f} s (joined "
                               f"recordings?): cut the file there, or re-encode it with continuous timestamps")
    return without_repeats(path, np.sort(times))


def without_repeats(path, times: np.ndarray) -> np.ndarray:
    """Sorted times with each repeated timestamp dropped, and a warning naming the file."""
    repeated = np.flatnonzero(np.diff(times) == 0)
    if len(repeated):
        log.warning("%s: %d frame(s) repeat the timestamp of the frame before (first at %.3f s): each is dropped",
                    path, len(repeated), times[repeated[0]])
        times = np.delete(times, repeated + 1)
    return times


# A declared rate stands where it agrees with the typical frame interval to this share: a phone's
# dropped frames or a gap in the recording change a count over the duration (average_rate), never
# the typical interval.
DECLARED_RATE_TOLERANCE = 0.05


def nominal_rate(declared: list, times: np.ndarray) -> float:
    """The nominal frame rate from the typical (median) frame interval of the timestamps, or the
    first declared rate (the stream's guessed, base and average rates) that agrees with it; a
    single frame takes the first declared rate. 0 when there is none."""
    declared = [float(r) for r in declared if r and float(r) > 0]
    steps = np.diff(times)
    steps = steps[steps > 0]
    if not len(steps):
        return declared[0] if declared else 0.0
    typical = 1.0 / float(np.median(steps))
    agreeing = [r for r in declared if abs(r / typical - 1) <= DECLARED_RATE_TOLERANCE]
    return agreeing[0] if agreeing else typical


def _nominal_rate(path, stream, times: np.ndarray) -> float:
    fps = nominal_rate([stream.guessed_rate, stream.base_rate, stream.average_rate], times)
    if not fps > 0:
        raise VideoError(path, "no frame rate")
    return fps


def _rotation(container, stream) -> int:
    """The display rotation in degrees counterclockwise (0, 90, 180, 270), from the first frame."""
    try:
        frame = next(container.decode(stream))
    except (StopIteration, av.error.FFmpegError):
        return 0
    return int(round(frame.rotation / 90.0)) % 4 * 90


def probe(path) -> VideoInfo:
    """A video's properties without decoding it whole.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    VideoInfo
        The nominal rate, frame count, size as displayed, duration, rotation, whether the
        timestamps are irregular, the codec and the first frame's time.

    Raises
    ------
    VideoError (a ValueError)
        A file that is not a readable video, naming it.
    """
    return inspect(path)[0]


def inspect(path) -> tuple[VideoInfo, np.ndarray]:
    """probe(path) and presentation_times(path), from one opening of the file: one pass over the
    packets, then the first frame decoded for the rotation."""
    with _open(path) as container:
        stream = container.streams.video[0]
        times = _packet_times(path, container, stream)
        fps = _nominal_rate(path, stream, times)
        container.seek(0, stream=stream)
        rotation = _rotation(container, stream)
        width, height = stream.codec_context.width, stream.codec_context.height
        codec = stream.codec_context.name
    steps = np.diff(times)
    irregular = len(steps) > 0 and bool(np.abs(steps * fps - 1.0).max() > IRREGULAR_TOLERANCE)
    if rotation in (90, 270):
        width, height = height, width
    last = steps[-1] if len(steps) else 1.0 / fps
    info = VideoInfo(str(path), fps, len(times), width, height, float(times[-1] - times[0] + last), rotation,
                     irregular, codec, float(times[0]))
    return info, times


def frames(path, start: float | None = None, end: float | None = None, threads: int = 0,
           times: np.ndarray | None = None) -> Iterator[Frame]:
    """The decoded frames of a video, one at a time.

    Parameters
    ----------
    path : str or Path
    start, end : float, optional
        Only the frames with start <= time < end (seconds, the container's times).
    threads : int
        Decoder threads (0: FFmpeg's choice).
    times : array, optional
        presentation_times(path), if known (saves a pass over the packets).

    Yields
    ------
    Frame
        index, time in seconds, luma as coded (before rotation), the stream's nominal rate.

    Raises
    ------
    VideoError (a ValueError)
        A file that is not a readable video, naming it.
    """
    times = presentation_times(path) if times is None else times
    with _open(path) as container:
        stream = container.streams.video[0]
        stream.thread_type = "AUTO"
        stream.thread_count = threads
        time_base = float(stream.time_base)
        fps = _nominal_rate(path, stream, times)
        if start is not None and start > times[0]:
            container.seek(int(start / time_base), stream=stream, backward=True, any_frame=False)
        previous = None
        try:
            for frame in container.decode(stream):
                if frame.pts is None:
                    continue
                time = frame.pts * time_base
                if start is not None and time < start:
                    continue
                if end is not None and time >= end:
                    break
                if time == previous:  # a repeated timestamp: the frame is dropped (see _packet_times)
                    continue
                previous = time
                index = int(np.searchsorted(times, time - 0.5 * time_base))
                yield Frame(index, time, _luma(frame), fps)
        except av.error.FFmpegError as error:
            raise VideoError(path, f"decoding failed ({error})") from None


def _luma(frame) -> np.ndarray:
    """The Y plane as an (h, w) uint8 array, without a colour conversion where the format has one."""
    if frame.format.name in ("yuv420p", "yuvj420p", "yuv422p", "yuvj422p", "yuv444p", "yuvj444p", "nv12", "gray"):
        plane = frame.planes[0]
        rows = np.frombuffer(plane, np.uint8).reshape(frame.height, plane.line_size)
        return rows[:, :frame.width]
    return frame.to_ndarray(format="gray")
