"""Sound as a second clock: a video's audio on its own clock, and the offset and rate between two
cameras' sound."""

from .check import SoundResult, audio_check, videos_sound
from .decode import AUDIO_RATE, Audio, AudioError, read_audio
from .offset import AudioOffset, audio_offset

__all__ = ["AUDIO_RATE", "Audio", "AudioError", "AudioOffset", "SoundResult", "audio_check", "audio_offset",
           "read_audio", "videos_sound"]
