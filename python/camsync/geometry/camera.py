"""Camera intrinsics, lens distortion and frame rate: camsync.Camera.

Points are undistorted with OpenCV (cv2.undistortPoints with P = K, or cv2.fisheye's for the
fisheye model), so they stay in pixels of the same camera and the pixel thresholds keep their
meaning. Calibration files: camsync's JSON, OpenCV FileStorage (YAML or XML) and COLMAP's
cameras.txt (camsync.geometry.calibration).
"""

from __future__ import annotations

import json
import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..tracks.container import Tracks
from ..validate import MissingFile
from .calibration import colmap_parameters, opencv_parameters

MODELS = ("opencv", "fisheye")
ASPECT_TOLERANCE = 0.01  # relative: a calibration fits another picture size of the same aspect ratio
log = logging.getLogger("camsync")


def checked_resolution(value, name: str) -> tuple[int, int]:
    """(width, height) as two positive whole numbers; ValueError naming `name` otherwise (a string
    such as "1920x1080" is not read digit by digit)."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise ValueError(f"{name}: resolution must be [width, height], two positive integers, got {value!r}")
    try:
        numbers = [float(v) for v in value]
    except (TypeError, ValueError):
        raise ValueError(f"{name}: resolution must be [width, height], two positive integers, got {value!r}") from None
    if not all(np.isfinite(v) and v > 0 and float(v).is_integer() for v in numbers):
        raise ValueError(f"{name}: resolution must be [width, height], two positive integers, got {value!r}")
    return int(numbers[0]), int(numbers[1])


@dataclass
class Camera:
    """A camera's intrinsics, lens distortion and frame rate.

    Parameters
    ----------
    K : (3, 3) array
        Intrinsics with positive focal lengths (scaled so that K[2, 2] = 1).
    dist : array, optional
        OpenCV's distortion [k1, k2, p1, p2[, k3[, k4, k5, k6]]] (model "opencv") or the fisheye
        model's [k1, k2, k3, k4] (model "fisheye").
    fps : float, optional
        The nominal frame rate.
    resolution : (width, height), optional
        In pixels.
    name : str
        Named in error messages.
    model : "opencv" or "fisheye"

    Raises
    ------
    ValueError
        Naming the camera: a K that is not a finite 3x3 with positive focal lengths, coefficients
        that do not fit the model, a bad fps or model.
    """

    K: np.ndarray
    dist: np.ndarray | None = None
    fps: float | None = None
    resolution: tuple[int, int] | None = None
    name: str = "camera"
    model: str = "opencv"

    def __post_init__(self):
        self.K = np.asarray(self.K, dtype=np.float64)
        if self.K.shape != (3, 3) or not np.isfinite(self.K).all():
            raise ValueError(f"{self.name}: K must be a finite 3x3 matrix, got shape {self.K.shape}")
        if self.K[0, 0] <= 0 or self.K[1, 1] <= 0 or self.K[2, 2] == 0:
            raise ValueError(f"{self.name}: K must have positive focal lengths and K[2, 2] != 0")
        self.K = self.K / self.K[2, 2]
        if self.model not in MODELS:
            raise ValueError(f"{self.name}: model must be one of {MODELS}, got {self.model!r}")
        if self.dist is not None:
            self.dist = np.asarray(self.dist, dtype=np.float64).ravel()
            counts, kind = ((4,), "4 finite fisheye") if self.model == "fisheye" else ((4, 5, 8), "4, 5 or 8 finite OpenCV")
            if len(self.dist) not in counts or not np.isfinite(self.dist).all():
                raise ValueError(f"{self.name}: dist must hold {kind} coefficients, got {len(self.dist)}")
        if self.fps is not None and not (np.isfinite(self.fps) and self.fps > 0):
            raise ValueError(f"{self.name}: fps must be a positive number, got {self.fps}")
        if self.resolution is not None:
            self.resolution = checked_resolution(self.resolution, self.name)

    def at_resolution(self, width: int, height: int, what: str = "the video") -> "Camera":
        """This calibration for pictures of width x height: itself when it states no resolution or
        that one; K scaled when the aspect ratio is the same (a video recorded at another size of
        the same sensor), logged; ValueError naming both sizes otherwise."""
        if self.resolution is None or tuple(self.resolution) == (width, height):
            return self
        w, h = self.resolution
        if abs(width / height - w / h) > ASPECT_TOLERANCE * (w / h):
            raise ValueError(f"{self.name}: calibrated for {w}x{h}, but {what} is {width}x{height}: the aspect "
                             f"ratios differ, so the calibration does not fit")
        s = width / w
        K = self.K.copy()
        K[:2, :2] *= s
        K[:2, 2] = s * (K[:2, 2] + 0.5) - 0.5  # pixel centres at integers
        log.info("%s: calibrated for %dx%d, %s is %dx%d: K scaled by %.4g", self.name, w, h, what, width, height, s)
        return Camera(K, self.dist, self.fps, (width, height), self.name, self.model)

    @classmethod
    def from_file(cls, path, camera_id: int | None = None, camera: int = 1) -> "Camera":
        """A calibration file by its kind: camsync's JSON (.json), an OpenCV FileStorage (.yaml,
        .yml, .xml; of a stereo file, camera 1 or 2) or COLMAP's cameras.txt (.txt; camera_id:
        which camera, default the first)."""
        suffix = Path(path).suffix.lower()
        if suffix == ".json":
            return cls.from_json(path)
        if suffix in (".yaml", ".yml", ".xml"):
            return read_opencv(path, camera)
        if suffix == ".txt":
            return read_colmap(path, camera_id)
        raise ValueError(f"{path}: unknown calibration format (expected .json, .yaml, .yml, .xml or COLMAP's .txt)")

    @classmethod
    def from_json(cls, path) -> "Camera":
        """A calibration file with "K-matrix", optional "distCoeff", "fps", "resolution" and
        "model" ("opencv" or "fisheye")."""
        path = Path(path)
        try:
            with open(path) as f:
                data = json.load(f)
        except FileNotFoundError:
            raise MissingFile(path, "calibration file") from None
        except json.JSONDecodeError as error:
            raise ValueError(f"{path}:{error.lineno}: not valid JSON: {error.msg}") from None
        except RecursionError:
            raise ValueError(f"{path}: nested too deeply to be a calibration") from None
        except UnicodeDecodeError as error:
            raise ValueError(f"{path}: not a text file ({error.reason} at byte {error.start})") from None
        if not isinstance(data, dict) or "K-matrix" not in data:
            raise ValueError(f"{path}: a calibration needs a 'K-matrix' entry")
        try:
            return cls(K=data["K-matrix"], dist=data.get("distCoeff"), fps=data.get("fps"),
                       resolution=data.get("resolution"), name=str(path), model=data.get("model", "opencv"))
        except (TypeError, ValueError, IndexError, OverflowError) as error:
            message = str(error)
            raise ValueError(message if message.startswith(str(path)) else f"{path}: {message}") from None

    def undistort_points(self, points: np.ndarray) -> np.ndarray:
        """(n, 2) distorted pixels -> (n, 2) undistorted pixels of the same camera."""
        points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        if self.dist is None or not self.dist.any() or len(points) == 0:
            return points.copy()
        import cv2

        # Iterate longer than OpenCV's default 5 steps: strong wide-angle distortion needs it.
        criteria = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 30, 1e-6)
        if self.model == "fisheye":
            return cv2.fisheye.undistortPoints(points.reshape(-1, 1, 2), self.K, self.dist, R=np.eye(3), P=self.K,
                                               criteria=criteria).reshape(-1, 2)
        return cv2.undistortPoints(points.reshape(-1, 1, 2), self.K, self.dist, R=None, P=self.K,
                                   criteria=criteria).reshape(-1, 2)

    def undistort(self, tracks) -> Tracks:
        """Tracks with every point undistorted."""
        tracks = Tracks.coerce(tracks, self.name)
        out = [np.column_stack([t[:, 0], self.undistort_points(t[:, 1:3])]) for t in tracks]
        return Tracks(out, tracks.name, tracks.times, tracks.fps)


def read_opencv(path, camera: int = 1) -> Camera:
    """A camera from an OpenCV FileStorage file (YAML or XML; the keys are in
    camsync.geometry.calibration): of a stereo file, camera 1 or 2; of a single camera's file,
    that camera.

    Raises
    ------
    ValueError
        Naming the file and the key: no such file, not a FileStorage, no camera matrix, a key
        that is not a matrix, coefficients that do not fit the model.
    """
    return _camera(*opencv_parameters(path, camera))


def read_colmap(path, camera_id: int | None = None) -> Camera:
    """A camera of a COLMAP cameras.txt (default: the first), the principal point moved by half a
    pixel to camsync's convention.

    Raises
    ------
    ValueError
        Naming the file and line: no such file, not text, a non-number, an unknown model, a
        wrong parameter count, no camera (with that id).
    """
    return _camera(*colmap_parameters(path, camera_id))


def _camera(parameters: dict, where: str) -> Camera:
    """Camera(**parameters), its errors prefixed with where the parameters come from."""
    try:
        return Camera(**parameters)
    except ValueError as error:
        message = str(error)
        raise ValueError(message if message.startswith(where) else f"{where}: {message}") from None
