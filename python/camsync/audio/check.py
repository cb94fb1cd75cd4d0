"""The sound beside a visual answer: the audio's offset at the result's reference instant, and its
delay against the video's (the sound's travel time: the audio is never averaged into the answer)."""

from __future__ import annotations

from ..assess import MAX_SOUND_DELAY, sound_reasons
from .decode import AudioError
from .offset import audio_offset

SPEED_OF_SOUND = 343.0  # m/s


def audio_check(path1, path2, result) -> dict:
    """The sound of two videos beside a SyncResult synchronized in time: offset_seconds (the sound's
    t2 - t1 at the result's reference instant), rate, delay_seconds (the sound's offset minus the
    video's: how much later camera 2 hears than camera 1, from the sound's travel time),
    distance_m (the path difference that delay implies), reliable and reasons."""
    try:
        sound = audio_offset(path1, path2)
    except AudioError as error:
        return _unused([str(error)])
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
