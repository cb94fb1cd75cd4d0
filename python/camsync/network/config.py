"""Network configuration files (camsync network CONFIG), JSON or YAML:

    cameras:
      - name: cam0                      # optional
        detections: detections/cam0.txt # a track file (camsync.formats.track_files formats)
        format: text                    # optional, default: detected
        fps: 59.94                      # optional when the calibration has it
        calibration: gopro3.json        # optional: K-matrix, distCoeff, fps
      - name: phone
        video: videos/phone.mp4         # instead of detections: tracked, matched to the others' tracks
        mask: videos/phone_mask.png     # optional, with start and end (seconds)
        motion: moving                  # optional: auto (the default), static or moving (pans, zooms, hand-held)
      - name: rtk
        trajectory: flight/rtk.txt      # a 3D log of the filmed object: rows 'sample x y z'
        max_gap: 3                      # optional: its longest gap interpolated across
    model: auto                         # optional: F, H or auto (the default)
    reference: 0                        # optional (default: the best-connected camera)
    pairs: auto                         # optional: all, spanning, auto, or a list of [a, b]
    seed: 0                             # optional: pair k uses seed + k
    match: auto                         # optional: given or auto (default: auto for videos)

Paths may use ~ and $VARIABLES; relative ones are relative to the configuration file. Trajectory
entries join the timeline after the cameras (camsync.network); reference counts cameras only.
"""

from __future__ import annotations

import json
import math
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import yaml
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    StrictInt,
    ValidationError,
    field_validator,
    model_validator,
)

from ..fields import default_of, doc_of, leaf_fields
from ..formats.track_files import READ_FORMATS, read_tracks
from ..geometry.camera import Camera
from ..log3d.trajectory3d import Trajectory3D, read_trajectory
from ..pair.options import SyncOptions
from ..tracks.container import Tracks
from ..validate import MissingFile
from ..video.jobs import TrackJob, run_job
from .options import NetworkOptions
from .selection import SELECTIONS

OPTIONS = leaf_fields(NetworkOptions)  # the configuration's keys read their defaults and docs here
MODEL = OPTIONS["pair.model"]  # a network's model is its pairs' option


class CameraEntry(BaseModel):
    """One camera of a network configuration."""

    model_config = ConfigDict(extra="forbid")
    name: str | None = None
    detections: str | None = Field(default=None, description="a track file (camsync.formats.track_files formats)")
    video: str | None = Field(default=None, description="a video, tracked instead of a track file; its tracks are "
                                                        "matched to the other cameras' tracks")
    mask: str | None = Field(default=None, description="video: an image of the displayed picture, not black where "
                                                       "nothing is to be detected")
    start: float | None = Field(default=None, description="video: the first time to process, seconds")
    end: float | None = Field(default=None, description="video: the time to stop at, seconds")
    motion: Literal["auto", "static", "moving"] | None = Field(
        default=None, description="video: whether its camera moves (pans, tilts, zooms, is hand-held): auto (the "
                                  "default) decides from the background's motion over the first seconds")
    format: Literal[("auto",) + READ_FORMATS] = "auto"  # type: ignore[valid-type]
    columns: dict[str, str] | None = Field(default=None, description="a CSV header's names for camsync's columns, "
                                                                     "e.g. {frame: f, track: object_id}")
    box_point: Literal["centre", "bottom"] = Field(default="centre", description="the point of a bounding box "
                                                                                  "(MOTChallenge columns)")
    fps: float | None = Field(default=None, description="frame rate; optional when the calibration has it")
    calibration: str | None = Field(default=None, description="a calibration file: camsync JSON (K-matrix, distCoeff, "
                                                              "fps), OpenCV YAML/XML or COLMAP cameras.txt")
    trajectory: str | None = Field(default=None, description="instead of a camera: a 3D log of the filmed object, "
                                                             "rows 'sample x y z' on its own clock")
    max_gap: float | None = Field(default=None, description="trajectory: its longest gap interpolated across, in "
                                                            "its time units")

    @field_validator("fps", "max_gap", mode="before")
    @classmethod
    def _positive_finite(cls, value):
        if value is None:
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and value > 0):
            raise ValueError(f"must be a finite number > 0, got {value!r}")
        return value

    @model_validator(mode="after")
    def _one_source(self):
        if self.trajectory is not None:
            others = [key for key in ("detections", "video", "mask", "start", "end", "motion", "fps", "calibration",
                                      "columns")
                      if getattr(self, key) is not None]
            others += [key for key, default in (("format", "auto"), ("box_point", "centre"))
                       if getattr(self, key) != default]
            if others:
                raise ValueError(f"a 'trajectory' entry takes only name and max_gap, got {', '.join(others)}")
            return self
        if self.max_gap is not None:
            raise ValueError("max_gap is for a 'trajectory'")
        if (self.detections is None) == (self.video is None):
            raise ValueError("give exactly one of 'detections' (a track file), 'video' and 'trajectory'")
        if self.video is None and (self.mask, self.start, self.end, self.motion) != (None, None, None, None):
            raise ValueError("mask, start, end and motion are for a 'video'")
        return self


class NetworkFile(BaseModel):
    """A network configuration file (JSON or YAML); the published schema is this model's."""

    model_config = ConfigDict(extra="forbid")
    cameras: list[CameraEntry] = Field(min_length=2)
    model: Literal["F", "H", "auto"] = Field(default=default_of(MODEL), description=doc_of(MODEL))
    reference: StrictInt | None = Field(default=default_of(OPTIONS["reference"]), ge=0,
                                        description=doc_of(OPTIONS["reference"]))
    pairs: Literal[SELECTIONS] | list[tuple[StrictInt, StrictInt]] = Field(default=default_of(OPTIONS["pairs"]),
                                                                          description=doc_of(OPTIONS["pairs"]))
    seed: StrictInt = Field(default=default_of(OPTIONS["seed"]), ge=0, lt=2**64, description=doc_of(OPTIONS["seed"]))
    match: Literal["given", "auto"] | None = Field(default=default_of(OPTIONS["match"]),
                                                   description=doc_of(OPTIONS["match"]))

    def options(self) -> NetworkOptions:
        """The file's options (every pair's model among them)."""
        pairs = self.pairs if isinstance(self.pairs, str) else tuple(self.pairs)
        return NetworkOptions(reference=self.reference, pairs=pairs, seed=self.seed, match=self.match,
                              pair=SyncOptions(model=self.model))

    @field_validator("cameras")
    @classmethod
    def _unique_names(cls, cameras):
        names = [c.name for c in cameras if c.name is not None]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise ValueError(f"camera names must be unique, {', '.join(map(repr, duplicates))} repeat")
        if all(c.trajectory is not None for c in cameras):
            raise ValueError("a network needs at least one camera beside its trajectories")
        return cameras


def schema() -> dict:
    """The JSON schema of network configuration files (docs/network.schema.json)."""
    return NetworkFile.model_json_schema()


@dataclass
class NetworkConfig:
    names: list[str]
    tracks: list[Tracks]
    cameras: list[Camera | None]
    fps: list[float | None]
    options: NetworkOptions = NetworkOptions()
    trajectories: list[Trajectory3D] | None = None
    trajectory_names: list[str] | None = None
    videos: list[Path | None] | None = None  # per camera: its video, None for a track file


def _resolve(base: Path, value) -> Path:
    """A path of the file, ~ and $VARIABLES expanded (a file whose name holds a literal $ is taken
    as it is); ValueError naming a variable that is not set."""
    if "$" in str(value) and (base / str(value)).exists():
        return base / str(value)
    expanded = os.path.expandvars(os.path.expanduser(str(value)))
    unset = re.findall(r"\$\{?([A-Za-z_][A-Za-z0-9_]*)", expanded)
    if unset:
        raise ValueError(f"{base / str(value)}: no such file, and the environment variable {unset[0]} that it "
                         f"names is not set")
    return base / expanded


def _error(path, message, line=None):
    return ValueError(f"{path}:{line}: {message}" if line else f"{path}: {message}")


def _where(data, location) -> str:
    """A pydantic error location as the file's words: 'camera 1 (cam1): fps'."""
    parts, location = [], list(location)
    if len(location) >= 2 and location[0] == "cameras" and isinstance(location[1], int):
        k = location[1]
        entry = data["cameras"][k] if isinstance(data.get("cameras"), list) and k < len(data["cameras"]) else None
        name = entry.get("name") if isinstance(entry, dict) else None
        parts.append(f"camera {k}" + (f" ({name})" if name is not None else ""))
        location = location[2:]
    if location:
        parts.append(".".join(str(x) for x in location))
    return ": ".join(parts)


# A configuration's nodes once its YAML aliases are expanded: a few per camera. A file that
# expands beyond this (nested aliases grow exponentially) is refused before it is built.
MAX_YAML_NODES = 100_000


def _load_yaml(path: Path, text: str):
    root = yaml.compose(text, Loader=yaml.SafeLoader)
    if root is not None and _expanded_nodes(root, {}) > MAX_YAML_NODES:
        raise _error(path, f"its YAML aliases expand to more than {MAX_YAML_NODES} nodes: not a network configuration")
    return yaml.safe_load(text)


def _expanded_nodes(node, sizes: dict) -> int:
    """The node count of node with every alias expanded (each shared node counted once per use)."""
    if id(node) not in sizes:
        sizes[id(node)] = MAX_YAML_NODES + 1  # an alias to itself expands without end
        children = node.value if isinstance(node.value, list) else []
        items = [part for child in children for part in (child if isinstance(child, tuple) else (child,))]
        sizes[id(node)] = min(1 + sum(_expanded_nodes(c, sizes) for c in items), MAX_YAML_NODES + 1)
    return sizes[id(node)]


def _validated(path: Path, data) -> NetworkFile:
    if not isinstance(data, dict):
        raise _error(path, "expected a mapping with a list 'cameras' of at least 2 entries")
    try:
        return NetworkFile.model_validate(data)
    except ValidationError as error:
        first = error.errors()[0]
        where = _where(data, first["loc"])
        message = first["msg"].removeprefix("Value error, ")
        if first["type"] == "missing":
            message = "is required"
        elif first["type"] == "too_short" and first["loc"] == ("cameras",):
            where, message = "cameras", "expected a list of at least 2 entries"
        elif first["type"] == "extra_forbidden":
            message = "unknown key"
        elif first["type"] == "int_type":
            message = f"must be an integer, got {first['input']!r}"
        raise _error(path, f"{where}: {message}" if where else message) from None


def _video_job(base: Path, entry: CameraEntry) -> TrackJob:
    mask = None if entry.mask is None else str(_resolve(base, entry.mask))
    return TrackJob(str(_resolve(base, entry.video)), entry.start, entry.end, mask, entry.motion or "auto")


def _track_in_turn(jobs: list[TrackJob]) -> list[Tracks]:
    return [run_job(job).require_tracks() for job in jobs]


def read_config(path, track_videos=None, check_inputs=None) -> NetworkConfig:
    """A network configuration, validated against its schema (ValueError naming the file, the
    camera and the key), with every track file and calibration read and every video tracked by
    track_videos(jobs: list of camsync.video.jobs.TrackJob) -> their Tracks (default: one after
    another in this process, cached; the CLI runs them on its workers).
    check_inputs({label: path}), when given, sees every file the configuration names before any
    is read (the CLI refuses outputs that would replace one)."""
    path = Path(path)
    if not path.is_file():
        raise MissingFile(path, "configuration file")
    try:
        text = path.read_text()
    except UnicodeDecodeError:
        raise _error(path, "not a text file") from None
    try:
        data = json.loads(text) if path.suffix.lower() == ".json" else _load_yaml(path, text)
    except RecursionError:
        raise _error(path, "nested too deeply to be a network configuration") from None
    except json.JSONDecodeError as error:
        raise _error(path, f"not valid JSON: {error.msg}", error.lineno) from None
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        raise _error(path, f"not valid YAML: {getattr(error, 'problem', error)}",
                     None if mark is None else mark.line + 1) from None
    config = _validated(path, data)
    if check_inputs is not None:
        check_inputs(_named_files(path, config))
    try:
        return _read_entries(path, config, track_videos or _track_in_turn)
    except MissingFile as error:  # a file the configuration names: bad input, not a usage mistake
        raise ValueError(f"{path}: {error}") from None


def _named_files(path: Path, config: NetworkFile) -> dict:
    """{label: path} of every file the configuration names."""
    files = {"configuration": path}
    for k, entry in enumerate(config.cameras):
        for key in ("detections", "video", "mask", "calibration", "trajectory"):
            if getattr(entry, key) is not None:
                files[f"camera {k}'s {key}"] = _resolve(path.parent, getattr(entry, key))
    return files


def _read_entries(path: Path, config: NetworkFile, track_videos) -> NetworkConfig:
    names, tracks, cameras, fps, logs, log_names, videos = [], [], [], [], [], [], []
    for k, entry in enumerate(config.cameras):
        if entry.trajectory is not None:
            logs.append(read_trajectory(_resolve(path.parent, entry.trajectory), entry.max_gap))
            log_names.append(entry.name if entry.name is not None else f"trajectory{len(logs) - 1}")
            continue
        camera = Camera.from_file(_resolve(path.parent, entry.calibration)) if entry.calibration else None
        if camera is not None and entry.video is not None:
            from ..video import probe

            info = probe(_resolve(path.parent, entry.video))
            camera = camera.at_resolution(info.width, info.height, f"the video {entry.video}")
        rate = entry.fps if entry.fps is not None else (None if camera is None else camera.fps)
        names.append(entry.name if entry.name is not None else f"cam{len(names)}")
        tracks.append(_video_job(path.parent, entry) if entry.video is not None else
                      read_tracks(_resolve(path.parent, entry.detections), entry.format, columns=entry.columns,
                                  box_point=entry.box_point))
        videos.append(None if entry.video is None else _resolve(path.parent, entry.video))
        cameras.append(camera)
        fps.append(None if rate is None else float(rate))
    if config.reference is not None and config.reference >= len(names):
        raise _error(path, f"reference: must be a camera index in [0, {len(names)}), got {config.reference}")
    jobs = [t for t in tracks if isinstance(t, TrackJob)]
    tracked = iter(track_videos(jobs) if jobs else [])  # every video at once: the caller's workers share them
    tracks = [next(tracked) if isinstance(t, TrackJob) else t for t in tracks]
    return NetworkConfig(names, tracks, cameras, fps, config.options(), logs or None, log_names or None, videos)
