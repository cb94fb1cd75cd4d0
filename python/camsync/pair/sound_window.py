"""The visual search narrowed by the sound: the mappings within the sound's travel time of the
offset the videos' sound gives (camsync.audio_offset)."""

from __future__ import annotations

from ..assess import MAX_SOUND_DELAY
from ..geometry.camera import Camera
from ..tracks.clock import pair_clocks
from ..tracks.container import Tracks
from .options import SyncOptions, given_fps


def sound_window(cam1: Tracks, cam2: Tracks, offset_seconds: float, time1: float, options: SyncOptions | None = None,
                 camera1: Camera | None = None, camera2: Camera | None = None) -> tuple[float, float, float]:
    """The SearchOptions.window of two timed cameras whose sound gives t2 - t1 = offset_seconds
    at camera 1's time1 (seconds on its clock): the mappings that put camera 2's clock within
    MAX_SOUND_DELAY of it then (a sound's travel time is never more), in the clock frames
    camsync.synchronize searches with these options and cameras.

    Raises
    ------
    ValueError
        Tracks without times: a sound says nothing of frames counted from 0.
    """
    options = options or SyncOptions()
    clocks = pair_clocks(cam1, cam2, given_fps(options.fps1, camera1), given_fps(options.fps2, camera2))
    if clocks is None:
        raise ValueError("a sound window needs tracks with times (videos)")
    first, second = clocks
    return (float(first.frames(time1)), float(second.frames(time1 + offset_seconds - MAX_SOUND_DELAY)),
            float(second.frames(time1 + offset_seconds + MAX_SOUND_DELAY)))
