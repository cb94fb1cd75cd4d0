"""Sound as a second clock: a video's audio on its own clock, and the offset and rate between two
cameras' sound."""

from .check import audio_check
from .decode import AUDIO_RATE, Audio, AudioError, read_audio
from .offset import AudioOffset, audio_offset

__all__ = ["AUDIO_RATE", "Audio", "AudioError", "AudioOffset", "audio_check", "audio_offset", "read_audio"]
