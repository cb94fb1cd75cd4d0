"""The sound beside a visual answer: the audio's offset at the result's reference instant, and its
delay against the video's (the sound's travel time: the audio is never averaged into the answer);
and the answer from the sound alone where no moving object gives one."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..assess import MAX_SOUND_DELAY, sound_reasons
from ..pair.result import JSON_SCHEMA_VERSION, clock_reading
from .decode import AudioError
from .offset import AudioOffset, audio_offset

SPEED_OF_SOUND = 343.0  # m/s


def videos_sound(path1, path2) -> AudioOffset:
    """camsync.audio_offset of two videos, a file without readable sound as an unreliable
    AudioOffset that says why (the visual sync never fails for the sound)."""
    try:
        return audio_offset(path1, path2)
    except AudioError as error:
        return AudioOffset(np.nan, np.nan, np.nan, 0.0, 0, [str(error)])


def audio_check(sound: AudioOffset, result) -> dict:
    """The sound of two videos (videos_sound) beside a SyncResult synchronized in time:
    offset_seconds (the sound's t2 - t1 at the result's reference instant), rate, delay_seconds
    (the sound's offset minus the video's: how much later camera 2 hears than camera 1, from the
    sound's travel time), distance_m (the path difference that delay implies), reliable and
    reasons."""
    if not sound.reliable or result.offset_seconds is None:
        return _unused(list(sound.reasons) or ["the video's clocks are unknown"])
    time1 = result.reference["time1"]
    offset = sound.offset_seconds + (sound.rate - 1.0) * (time1 - sound.time1)  # t2 - t1 at time1
    delay = offset - result.offset_seconds
    reasons = sound_reasons(delay) if result.reliable else []
    return {"offset_seconds": offset, "rate": sound.rate, "delay_seconds": delay,
            "distance_m": delay * SPEED_OF_SOUND, "reliable": not reasons, "reasons": reasons,
            "max_delay_seconds": MAX_SOUND_DELAY}


def _unused(reasons: list[str]) -> dict:
    """The sound that says nothing of the answer, and why."""
    return {"offset_seconds": None, "rate": None, "delay_seconds": None, "distance_m": None, "reliable": False,
            "reasons": reasons}


@dataclass
class SoundResult:
    """Two videos synchronized by their sound alone, where the pictures gave no answer (why:
    visual_reasons): t2 = time1 + offset_seconds + rate * (t1 - time1), in error by the difference
    of the sound's travel times to the two cameras (3 ms a metre, at most MAX_SOUND_DELAY)."""

    sound: AudioOffset
    visual_reasons: list[str]

    @property
    def reliable(self) -> bool:
        return self.sound.reliable

    @property
    def clock_line(self) -> tuple[float, float]:
        """(rate, intercept) with t2 = rate * t1 + intercept."""
        s = self.sound
        return s.rate, s.time1 + s.offset_seconds - s.rate * s.time1

    def to_dict(self) -> dict:
        s = self.sound
        return {"schema_version": JSON_SCHEMA_VERSION, "kind": "pair", "time_source": "audio",
                "reference": {"time1": s.time1, "time2": s.time1 + s.offset_seconds},
                "offset_seconds": s.offset_seconds, "offset_seconds_std": None, "rate": s.rate,
                "accuracy_seconds": MAX_SOUND_DELAY, "reliable": self.reliable, "reasons": list(s.reasons),
                "visual_reasons": list(self.visual_reasons), "audio": s.to_dict()}

    def summary(self) -> str:
        s = self.sound
        return "\n".join([
            f"at      camera 1's {clock_reading(s.time1)} camera 2 reads {clock_reading(s.time1 + s.offset_seconds)}",
            f"offset  {s.offset_seconds:+.4f} s there (t2 - t1), from the sound alone: accurate to the difference of "
            f"its travel times to the cameras (3 ms a metre, at most {MAX_SOUND_DELAY:g} s)",
            f"rate    {s.rate:.6f}",
            f"visual  no answer: {'; '.join(self.visual_reasons)}",
            f"reliable {'yes' if self.reliable else 'no: ' + '; '.join(s.reasons)}"])
