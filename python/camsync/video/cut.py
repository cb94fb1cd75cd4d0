"""FFmpeg commands that cut synchronized videos to their common interval, so the clips play in sync.

Each video's clock is related to the reference's by t = rate * t_ref + offset (seconds on each
video's own timestamps, camsync.tracks.clock). The common interval is where every video has frames; each
is cut from the instant that starts it on its own clock, for the interval's length on that clock.
The cut seeks by timestamp (-seek_timestamp 1: the times are the container's own, as camsync
reads them) and re-encodes, so that each clip starts at its first frame at or after the instant:
the clips' first frames are at most one frame period apart. Every frame keeps its own timestamp
(-fps_mode passthrough: a variable frame rate is not re-timed to a constant one; -enc_time_base -1:
in the source's time base, not rounded to the nominal frame period), so the clips' clocks are the
originals' from the instant on.
"""

from __future__ import annotations

import shlex
from dataclasses import dataclass
from pathlib import Path

from ..outputs import check_outputs, unique_stems
from . import VideoInfo


@dataclass
class Cut:
    """One video's part of the common interval: from `start` for `duration` seconds of its clock."""

    path: Path
    start: float
    duration: float
    output: Path

    def command(self) -> list[str]:
        # -nostdin: in a script of several commands ffmpeg would read the next one as its input.
        return ["ffmpeg", "-nostdin", "-y", "-v", "error", "-seek_timestamp", "1", "-ss", f"{self.start:.6f}",
                "-i", str(self.path), "-t", f"{self.duration:.6f}", "-fps_mode", "passthrough", "-enc_time_base", "-1",
                "-c:v", "libx264", "-crf", "18", "-pix_fmt", "yuv420p", "-c:a", "aac", str(self.output)]

    def shell(self) -> str:
        return shlex.join(self.command())


def common_cuts(videos: list[tuple[Path, VideoInfo]], clocks: list[tuple[float, float]], folder) -> list[Cut]:
    """The cuts of every video (path, its probe) with its clock (rate, offset) against the
    reference's, written to folder/<name>.synced.mp4 (the folder made; names told apart by their
    folders where videos share one, camsync.outputs.unique_stems); ValueError when the videos
    share no time."""
    if len(videos) != len(clocks) or len(videos) < 2:
        raise ValueError("cutting to a common interval needs two or more videos, each with its clock")
    # Each video's span on the reference clock.
    spans = [((info.start_time - offset) / rate, (info.start_time + info.duration - offset) / rate)
             for (_, info), (rate, offset) in zip(videos, clocks)]
    start, end = max(s for s, _ in spans), min(e for _, e in spans)
    if not end > start:
        raise ValueError("the videos share no time: nothing to cut")
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    names = unique_stems([path for path, _ in videos])
    cuts = [Cut(Path(path), rate * start + offset, rate * (end - start), folder / f"{name}.synced.mp4")
            for (path, _), (rate, offset), name in zip(videos, clocks, names)]
    check_outputs({f"video {k + 1}": path for k, (path, _) in enumerate(videos)},
                  {"the clip": cut.output for cut in cuts})
    return cuts
