"""The multi-camera drone recordings (Albl et al., IROS 2020; CC BY-NC-SA 4.0, not shipped).

Looked up in $CAMSYNC_DATA, else in ../shared/data/drone next to the working directory or the
source tree. A data set folder holds cameras.txt ("camK - device"), detections/camK.txt and, for
dataset4, README.md with the ground-truth synchronization: frame i of camera a is frame
j = alpha[a][b] * i + beta[a][b] of camera b.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..geometry.camera import Camera
from ..tracks.container import Tracks
from .track_files import read_tracks

# Calibration file per device where a device has several (the data set's ATTRIBUTION.md).
CALIBRATION_FILES = {
    "dataset4": {"mate10": "mate10_2.json", "sonyG": "sonyG_2.json"},
    "dataset1": {"sonyG": "sonyG_2.json"},
    "dataset2": {"sonyG": "sonyG_2.json"},
}


def data_root() -> Path | None:
    """The drone data folder: $CAMSYNC_DATA, else ../shared/data/drone beside the working directory
    or the source tree.

    Returns
    -------
    Path or None
        None when it is not on this machine.
    """
    candidates = []
    if os.environ.get("CAMSYNC_DATA"):
        candidates.append(Path(os.environ["CAMSYNC_DATA"]))
    candidates += [Path.cwd() / ".." / "shared" / "data" / "drone",
                   Path(__file__).resolve().parents[3] / "shared" / "data" / "drone"]
    return next((p.resolve() for p in candidates if (p / "calibration").is_dir()), None)


@dataclass
class DroneDataset:
    name: str
    devices: list[str]
    cameras: list[Camera]
    tracks: list[Tracks]  # raw (distorted) detections
    alpha: np.ndarray | None = None  # ground truth, (n, n)
    beta: np.ndarray | None = None
    # Half a unit of the last digit the ground-truth tables print: the true alpha and beta of an
    # entry lie within this of it.
    alpha_rounding: float = 0.0
    beta_rounding: float = 0.0

    def ground_truth(self, a: int, b: int) -> tuple[float, float] | None:
        """(rho, beta) of camera a -> camera b, or None without ground truth."""
        return None if self.alpha is None else (float(self.alpha[a, b]), float(self.beta[a, b]))


def _table(text: str, heading: str, n: int) -> tuple[np.ndarray, float]:
    """The n x n markdown table under a heading of the ground-truth README, and half a unit of its
    last printed digit."""
    section = text[text.index(heading):]
    rows = [line for line in section.splitlines() if re.match(r"^\|\s*\d+\s*\|", line)][:n]
    cells = [[x.strip() for x in row.strip().strip("|").split("|")[1:n + 1]] for row in rows]
    table = np.array([[float(x) for x in row] for row in cells])
    if table.shape != (n, n):
        raise ValueError(f"ground-truth table {heading!r}: expected {n}x{n}, got {table.shape}")
    decimals = max(len(x.partition(".")[2]) for row in cells for x in row)
    return table, 0.5 * 10.0**-decimals


def _calibration(root: Path, dataset: str, device: str) -> Path:
    folder = root / "calibration" / device
    name = CALIBRATION_FILES.get(dataset, {}).get(device, f"{device}.json")
    path = folder / name
    if not path.is_file():
        raise ValueError(f"{path}: no calibration for device {device!r}")
    return path


def load(dataset: str = "dataset4", root=None) -> DroneDataset:
    """One drone data set.

    Parameters
    ----------
    dataset : "dataset4", "dataset1" or "dataset2"
    root : str or Path, optional
        The data folder (default: data_root()).

    Returns
    -------
    DroneDataset
        Devices, cameras (calibration, fps), raw (distorted) detections, and for dataset4 the
        published ground-truth tables.

    Raises
    ------
    ValueError
        No data folder, or a file of the data set missing or malformed (naming it).
    """
    root = Path(root) if root is not None else data_root()
    if root is None:
        raise ValueError("drone data not found: set CAMSYNC_DATA to the folder holding calibration/ and datasetK/")
    folder = root / dataset
    listing = folder / "cameras.txt"
    if not listing.is_file():
        raise ValueError(f"{listing}: no such file")
    devices = []
    for number, line in enumerate(listing.read_text().splitlines(), start=1):
        if line.strip():
            if "-" not in line:
                raise ValueError(f"{listing}:{number}: expected 'camK - device', got {line!r}")
            devices.append(line.split("-", 1)[1].strip())
    cameras = [Camera.from_json(_calibration(root, dataset, d)) for d in devices]
    for k, (camera, device) in enumerate(zip(cameras, devices)):
        camera.name = f"cam{k} ({device})"
    tracks = [read_tracks(folder / "detections" / f"cam{k}.txt", "text") for k in range(len(devices))]
    truth = {}
    readme = folder / "README.md"
    if readme.is_file() and "### Time shift" in readme.read_text():
        text = readme.read_text()
        (alpha, alpha_rounding), (beta, beta_rounding) = (_table(text, heading, len(devices))
                                                          for heading in ("### Time scale", "### Time shift"))
        truth = dict(alpha=alpha, beta=beta, alpha_rounding=alpha_rounding, beta_rounding=beta_rounding)
    return DroneDataset(dataset, devices, cameras, tracks, **truth)
