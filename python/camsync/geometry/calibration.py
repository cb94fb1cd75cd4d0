"""Calibration files of other tools, read as a camera's parameters (what camsync.Camera takes):
OpenCV FileStorage and COLMAP's cameras.txt.

OpenCV FileStorage (YAML or XML, what cv2.calibrateCamera's samples and most robotics tools
write): the intrinsics under `camera_matrix` (or `cameraMatrix`, `K`), the distortion under
`distortion_coefficients` (or `distCoeffs`, `dist_coeffs`, `D`), optional `image_width` and
`image_height` (or `image_size`), `fps`, and `distortion_model: fisheye` (or `equidistant`) for
OpenCV's fisheye model. A stereo file (cv2.stereoCalibrate's names, as `camsync sync
--export-opencv` writes them) holds both cameras: camera k's intrinsics under `K{k}` (or `M{k}`),
its distortion under `D{k}` and its image size under `size{k}` ([width, height]).

COLMAP's cameras.txt: one camera per line, `CAMERA_ID MODEL WIDTH HEIGHT PARAMS...` with the models
SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV, FULL_OPENCV and OPENCV_FISHEYE. COLMAP puts
the first pixel's centre at (0.5, 0.5), camsync and OpenCV at (0, 0): the principal point moves by
half a pixel.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..validate import MissingFile, text_lines

MATRIX_KEYS = ("camera_matrix", "cameraMatrix", "K")
DISTORTION_KEYS = ("distortion_coefficients", "distCoeffs", "dist_coeffs", "D")
STEREO_CAMERAS = (1, 2)


def stereo_keys(camera: int) -> tuple[tuple[str, ...], tuple[str, ...], str]:
    """A stereo file's keys of camera 1 or 2: intrinsics, distortion, image size."""
    return (f"K{camera}", f"M{camera}"), (f"D{camera}",), f"size{camera}"


FISHEYE_NAMES = ("fisheye", "equidistant")

# COLMAP model: (parameter count, how its parameters become fx, fy, cx, cy and OpenCV coefficients)
COLMAP_MODELS = {
    "SIMPLE_PINHOLE": (3, lambda p: ((p[0], p[0], p[1], p[2]), None, "opencv")),
    "PINHOLE": (4, lambda p: ((p[0], p[1], p[2], p[3]), None, "opencv")),
    "SIMPLE_RADIAL": (4, lambda p: ((p[0], p[0], p[1], p[2]), [p[3], 0.0, 0.0, 0.0], "opencv")),
    "RADIAL": (5, lambda p: ((p[0], p[0], p[1], p[2]), [p[3], p[4], 0.0, 0.0], "opencv")),
    "OPENCV": (8, lambda p: (tuple(p[:4]), list(p[4:8]), "opencv")),
    "FULL_OPENCV": (12, lambda p: (tuple(p[:4]), list(p[4:12]), "opencv")),
    "OPENCV_FISHEYE": (8, lambda p: (tuple(p[:4]), list(p[4:8]), "fisheye")),
}


def opencv_parameters(path, camera: int = 1) -> tuple[dict, str]:
    """A camera's parameters from an OpenCV FileStorage file (YAML or XML; the keys in the module
    docstring): of a stereo file, camera 1 or 2 (`camera`); of a single camera's file, that camera.

    Returns
    -------
    (dict, str)
        camsync.Camera's keywords, and where they come from (the prefix of its errors).

    Raises
    ------
    ValueError
        Naming the file and the key: no such file, not a FileStorage, no camera matrix, a key
        that is not a matrix, coefficients that do not fit the model.
    """
    import cv2

    path = Path(path)
    if not path.is_file():
        raise MissingFile(path, "calibration file")
    try:
        storage = cv2.FileStorage(str(path), cv2.FILE_STORAGE_READ)
    except (cv2.error, SystemError) as error:  # OpenCV's parser raises through a SystemError
        cause = error.__cause__ if isinstance(error, SystemError) and error.__cause__ else error
        raise ValueError(f"{path}: not an OpenCV FileStorage file: {getattr(cause, 'err', cause)}") from None
    try:
        if not storage.isOpened():
            raise ValueError(f"{path}: not an OpenCV FileStorage file")
        if camera not in STEREO_CAMERAS:
            raise ValueError(f"{path}: camera must be 1 or 2, got {camera!r}")
        matrix_keys, distortion_keys, size_key = stereo_keys(camera)
        stereo = any(not storage.getNode(key).empty() for key in matrix_keys)
        if not stereo:
            matrix_keys, distortion_keys, size_key = MATRIX_KEYS, DISTORTION_KEYS, "image_size"
        K = _matrix(storage, path, matrix_keys, required=True)
        dist = _matrix(storage, path, distortion_keys, required=False)
        model_node = storage.getNode("distortion_model")
        model = "fisheye" if not model_node.empty() and model_node.string().lower() in FISHEYE_NAMES else "opencv"
        fps = _number(storage, "fps")
        width, height = (None, None) if stereo else (_number(storage, "image_width"), _number(storage, "image_height"))
        if width is None or height is None:
            width, height = _size(storage.getNode(size_key))
    finally:
        storage.release()
    resolution = None if width is None or height is None else (width, height)
    return dict(K=K, dist=None if dist is None else dist.ravel(), fps=fps, resolution=resolution,
                name=f"{path} camera {camera}" if stereo else str(path), model=model), str(path)


def _matrix(storage, path: Path, keys, required: bool):
    import cv2

    for key in keys:
        node = storage.getNode(key)
        if not node.empty():
            try:
                value = node.mat()
            except cv2.error:  # rows x cols that its data does not fill
                raise ValueError(f"{path}: '{key}' is not a whole matrix (its rows and cols do not match its "
                                 f"data)") from None
            if value is None:
                raise ValueError(f"{path}: '{key}' is not a matrix")
            return np.asarray(value, dtype=np.float64)
    if required:
        raise ValueError(f"{path}: no camera matrix (expected one of the keys {', '.join(keys)})")
    return None


def _size(node) -> tuple[float | None, float | None]:
    """(width, height) of an image_size written as a sequence [w, h] or as a matrix."""
    if node.isSeq() and node.size() == 2:
        return node.at(0).real(), node.at(1).real()
    value = None if node.empty() else node.mat()
    return (None, None) if value is None or value.size != 2 else tuple(float(v) for v in value.ravel())


def _number(storage, key: str) -> float | None:
    node = storage.getNode(key)
    return None if node.empty() or not node.isReal() and not node.isInt() else float(node.real())


def colmap_parameters(path, camera_id: int | None = None) -> tuple[dict, str]:
    """A camera's parameters from a COLMAP cameras.txt.

    Parameters
    ----------
    path : str or Path
    camera_id : int, optional
        Which camera (default: the first).

    Returns
    -------
    (dict, str)
        camsync.Camera's keywords, the principal point moved by half a pixel to camsync's
        convention, and where they come from (the file and line, the prefix of its errors).

    Raises
    ------
    ValueError
        Naming the file and line: no such file, not text, a non-number, an unknown model, a
        wrong parameter count, no camera (with that id).
    """
    path = Path(path)
    lines = text_lines(path, "calibration file")
    for number, line in enumerate(lines, start=1):
        tokens = line.split("#", 1)[0].split()
        if not tokens:
            continue
        if len(tokens) < 4:
            raise ValueError(f"{path}:{number}: expected 'CAMERA_ID MODEL WIDTH HEIGHT PARAMS...'")
        try:
            found_id, width, height = int(tokens[0]), int(tokens[2]), int(tokens[3])
            params = [float(t) for t in tokens[4:]]
        except ValueError:
            raise ValueError(f"{path}:{number}: not a number in {line.strip()!r}") from None
        if camera_id is not None and found_id != camera_id:
            continue
        model = tokens[1].upper()
        if model not in COLMAP_MODELS:
            raise ValueError(f"{path}:{number}: camera model {tokens[1]!r} is not one of {', '.join(COLMAP_MODELS)}")
        count, convert = COLMAP_MODELS[model]
        if len(params) != count:
            raise ValueError(f"{path}:{number}: {model} takes {count} parameters, got {len(params)}")
        (fx, fy, cx, cy), dist, kind = convert(params)
        K = np.array([[fx, 0.0, cx - 0.5], [0.0, fy, cy - 0.5], [0.0, 0.0, 1.0]])
        return (dict(K=K, dist=dist, resolution=(width, height), name=f"{path} camera {found_id}", model=kind),
                f"{path}:{number}")
    raise ValueError(f"{path}: no camera" + ("" if camera_id is None else f" with id {camera_id}"))
