"""Network configuration files (camsync network CONFIG), JSON or YAML:

    cameras:
      - name: cam0                      # optional
        detections: detections/cam0.txt # a track file (camsync.io formats)
        format: text                    # optional, default: detected
        fps: 59.94                      # optional when the calibration has it
        calibration: gopro3.json        # optional: K-matrix, distCoeff, fps
    model: F                            # optional
    reference: 0                        # optional (default: the best-connected camera)

Paths may use ~ and $VARIABLES; relative ones are relative to the configuration file.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import yaml

from .camera import Camera
from .io import read_tracks
from .tracks import Tracks


@dataclass
class NetworkConfig:
    names: list[str]
    tracks: list[Tracks]
    cameras: list[Camera | None]
    fps: list[float | None]
    model: str = "F"
    reference: int | None = None


def _resolve(base: Path, value) -> Path:
    return base / os.path.expandvars(os.path.expanduser(str(value)))


def _error(path, message, line=None):
    return ValueError(f"{path}:{line}: {message}" if line else f"{path}: {message}")


def read_config(path) -> NetworkConfig:
    path = Path(path)
    if not path.is_file():
        raise _error(path, "no such configuration file")
    text = path.read_text()
    try:
        data = json.loads(text) if path.suffix.lower() == ".json" else yaml.safe_load(text)
    except json.JSONDecodeError as error:
        raise _error(path, f"not valid JSON: {error.msg}", error.lineno) from None
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        raise _error(path, f"not valid YAML: {getattr(error, 'problem', error)}",
                     None if mark is None else mark.line + 1) from None
    if not isinstance(data, dict) or not isinstance(data.get("cameras"), list) or len(data["cameras"]) < 2:
        raise _error(path, "expected a mapping with a list 'cameras' of at least 2 entries")
    for k, entry in enumerate(data["cameras"]):  # the whole structure before any file is read
        if not isinstance(entry, dict) or "detections" not in entry:
            raise _error(path, f"camera {k}: needs a 'detections' file")
    names, tracks, cameras, fps = [], [], [], []
    for k, entry in enumerate(data["cameras"]):
        where = f"camera {k}"
        camera = None
        if entry.get("calibration"):
            camera = Camera.from_json(_resolve(path.parent, entry["calibration"]))
        rate = entry.get("fps", None if camera is None else camera.fps)
        if rate is not None and not (isinstance(rate, (int, float)) and rate > 0):
            raise _error(path, f"{where}: fps must be a positive number, got {rate!r}")
        names.append(str(entry.get("name", f"cam{k}")))
        tracks.append(read_tracks(_resolve(path.parent, entry["detections"]), entry.get("format", "auto")))
        cameras.append(camera)
        fps.append(None if rate is None else float(rate))
    model = data.get("model", "F")
    if model not in ("F", "H"):
        raise _error(path, f"model must be 'F' or 'H', got {model!r}")
    reference = data.get("reference")
    if reference is not None and (not isinstance(reference, int) or not 0 <= reference < len(names)):
        raise _error(path, f"reference must be a camera index in [0, {len(names)}), got {reference!r}")
    return NetworkConfig(names, tracks, cameras, fps, model, reference)
