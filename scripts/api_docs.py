"""Writes docs/API.md, the API reference, from the docstrings of camsync's public names.

    .venv/bin/python scripts/api_docs.py
"""

from __future__ import annotations

import inspect
from pathlib import Path

import camsync
from camsync import baselines, calibration, clock, drone, io, matching, relative_pose, report, synthetic, tracks, video

SECTIONS = [
    ("camsync", camsync, camsync.__all__),
    ("camsync.video", video, ["probe", "frames", "track", "run_tracking", "VideoInfo", "DetectorSettings",
                              "TrackerSettings", "TrackingRun"]),
    ("camsync.io", io, ["read_tracks", "write_tracks", "write_frame_table"]),
    ("camsync.calibration", calibration, ["read_opencv", "read_colmap"]),
    ("camsync.relative_pose", relative_pose, ["RelativePose", "relative_pose", "write_opencv", "write_colmap"]),
    ("camsync.clock", clock, ["Clock", "on_clock"]),
    ("camsync.matching", matching, ["Matching", "TrackMatch", "match_tracks", "resolve_match"]),
    ("camsync.tracks", tracks, ["one_object"]),
    ("camsync.synthetic", synthetic, ["make_scene", "make_network", "make_multi_scene", "make_logged_scene",
                                      "make_logged_cameras", "render_pair",
                                      "render_scene", "VideoCamera", "MovingObject", "VideoScene"]),
    ("camsync.drone", drone, ["load", "data_root", "DroneDataset"]),
    ("camsync.report", report, ["write_sync_report", "write_network_report", "write_tracking_report"]),
    ("camsync.baselines", baselines, ["classical", "nonlinear", "nonlinear_iterative", "exhaustive_search"]),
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
