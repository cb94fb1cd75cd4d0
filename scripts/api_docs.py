"""Writes docs/API.md, the API reference, from the docstrings of camsync's public names.

    .venv/bin/python scripts/api_docs.py
"""

from __future__ import annotations

import inspect
from pathlib import Path

import camsync
from camsync import audio, report, synthetic, tracks, video
from camsync.experiments import baselines
from camsync.formats import drone, export
from camsync.formats import track_files as io
from camsync.geometry import calibration, camera, relative_pose
from camsync.pair import matching, sound_window
from camsync.synthetic import world
from camsync.tracks import clock
from camsync.video import jobs

SECTIONS = [
    ("camsync", camsync, camsync.__all__),
    ("camsync.video", video, ["probe", "frames", "track", "run_tracking", "VideoInfo", "DetectorSettings",
                              "TrackerSettings", "TrackingRun", "CameraMotion"]),
    ("camsync.video.jobs", jobs, ["TrackJob", "track_all"]),
    ("camsync.audio", audio, ["read_audio", "audio_offset", "Audio", "AudioOffset", "videos_sound", "audio_check",
                              "SoundResult"]),
    ("camsync.pair.sound_window", sound_window, ["sound_window"]),
    ("camsync.formats.track_files", io, ["read_tracks", "write_tracks", "write_frame_table"]),
    ("camsync.geometry.camera", camera, ["read_opencv", "read_colmap"]),
    ("camsync.geometry.calibration", calibration, []),
    ("camsync.geometry.relative_pose", relative_pose, ["RelativePose", "relative_pose"]),
    ("camsync.formats.export", export, ["write_opencv", "write_colmap"]),
    ("camsync.tracks.clock", clock, ["Clock", "on_clock"]),
    ("camsync.pair.matching", matching, ["Matching", "TrackMatch", "match_tracks", "resolve_match"]),
    ("camsync.tracks", tracks, ["one_object"]),
    ("camsync.synthetic", synthetic, ["make_scene", "make_network", "make_multi_scene", "make_logged_scene",
                                      "make_logged_cameras", "render_pair",
                                      "render_scene", "VideoCamera", "MovingObject", "VideoScene"]),
    ("camsync.synthetic.world", world, ["CameraPath"]),
    ("camsync.formats.drone", drone, ["load", "data_root", "DroneDataset"]),
    ("camsync.report", report, ["write_sync_report", "write_network_report", "write_tracking_report"]),
    ("camsync.experiments.baselines", baselines, ["classical", "nonlinear", "nonlinear_iterative",
                                                  "exhaustive_search"]),
]


def entry(module_name: str, name: str, obj) -> str:
    kind = "class" if inspect.isclass(obj) else "module" if inspect.ismodule(obj) else "function"
    try:
        signature = str(inspect.signature(obj)) if kind != "module" else ""
    except (TypeError, ValueError):
        signature = ""
    doc = inspect.getdoc(obj) or "(no docstring)"
    return f"### `{module_name}.{name}{signature}`\n\n*{kind}*\n\n```text\n{doc}\n```\n"


def main() -> None:
    parts = ["# API reference\n", "Generated from the docstrings by `scripts/api_docs.py`; do not edit by hand.\n"]
    for title, module, names in SECTIONS:
        parts.append(f"## {title}\n\n{inspect.getdoc(module) or ''}\n")
        parts += [entry(title, name, getattr(module, name)) for name in names if name != "__version__"]
    out = Path(__file__).resolve().parents[1] / "docs" / "API.md"
    out.write_text("\n".join(parts))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
