"""A video's sound as one mono signal on the file's own clock: decoded with PyAV, mixed down and
resampled to AUDIO_RATE, each decoded frame placed by its timestamp (so AAC priming, edit lists and
a stream that starts late keep their times), frame by frame."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import av
import numpy as np

from ..validate import InputError, MissingFile

AUDIO_RATE = 8000  # samples per second of the mono mix: 0.125 ms a sample, refined to a fraction


@dataclass
class Audio:
    """samples[k] is the sound at start + k / rate seconds on the file's clock."""

    samples: np.ndarray  # float32, mono
    rate: int
    start: float
    path: str

    @property
    def duration(self) -> float:
        return len(self.samples) / self.rate

    def times(self) -> tuple[float, float]:
        return self.start, self.start + self.duration


class AudioError(InputError):
    """A file whose sound cannot be read, naming it and why."""

    def __init__(self, path, reason: str):
        super().__init__(f"{path}: {reason}")


def read_audio(path, rate: int = AUDIO_RATE) -> Audio:
    """The file's first audio stream as an Audio (AudioError when it has none or cannot be read)."""
    path = Path(path)
    if not path.is_file():
        raise MissingFile(path, "video")
    try:
        container = av.open(str(path))
    except av.error.FFmpegError as error:
        raise AudioError(path, f"not a readable media file ({error})") from None
    with container:
        if not container.streams.audio:
            raise AudioError(path, "no audio stream")
        stream = container.streams.audio[0]
        resampler = av.AudioResampler(format="flt", layout="mono", rate=rate)
        pieces = []
        try:
            for frame in container.decode(stream):
                if frame.pts is None:
                    continue
                start = float(frame.pts * frame.time_base)
                for out in resampler.resample(frame):
                    pieces.append((start, out.to_ndarray().reshape(-1)))
                    start += out.samples / rate
        except av.error.FFmpegError as error:
            raise AudioError(path, f"cannot decode its sound ({error})") from None
    if not pieces:
        raise AudioError(path, "its audio stream holds no samples")
    return Audio(_placed(pieces, rate), rate, pieces[0][0], str(path))


def _placed(pieces: list[tuple[float, np.ndarray]], rate: int) -> np.ndarray:
    """The pieces on one timeline from the first one's start: each at its timestamp, a gap silent,
    an overlap overwritten (timestamps, not the count of samples, say where a piece belongs)."""
    first = pieces[0][0]
    end = max(int(round((t - first) * rate)) + len(p) for t, p in pieces)
    signal = np.zeros(end, np.float32)
    for t, p in pieces:
        at = max(int(round((t - first) * rate)), 0)
        signal[at:at + len(p)] = p[:max(end - at, 0)]
    return signal
