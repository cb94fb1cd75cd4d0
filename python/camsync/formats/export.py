"""Exports of a calibrated pair: an OpenCV stereo file and a COLMAP text model."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
from scipy.spatial.transform import Rotation

from ..geometry.camera import Camera
from ..geometry.relative_pose import RelativePose
from ..outputs import atomic_path, atomic_write_text


def required_parts(result) -> tuple[Camera, Camera, RelativePose]:
    pose = result.relative_pose
    if pose is None:
        raise ValueError("exporting a pair needs model F, both cameras' calibrations and a model with inliers")
    return result.pair.camera1, result.pair.camera2, pose


def write_opencv(result, path) -> None:
    """An OpenCV FileStorage (YAML or XML by the name) in the names of cv2.stereoCalibrate: K1, D1,
    K2, D2, R, T (unit length), E, F, image sizes, and the time mapping j = rho * i + beta.

    Raises
    ------
    ValueError
        Without model F, both calibrations and a model with inliers.
    """
    camera1, camera2, pose = required_parts(result)
    with atomic_path(path) as partial:
        _write_storage(partial, result, camera1, camera2, pose)


def _write_storage(path, result, camera1: Camera, camera2: Camera, pose) -> None:
    storage = cv2.FileStorage(str(path), cv2.FILE_STORAGE_WRITE)
    try:
        for name, value in (("K1", camera1.K), ("D1", _distortion(camera1)), ("K2", camera2.K),
                            ("D2", _distortion(camera2)), ("R", pose.R), ("T", pose.t.reshape(3, 1)), ("E", pose.E),
                            ("F", np.asarray(result.matrix))):
            storage.write(name, np.asarray(value, dtype=np.float64))
        for name, camera in (("size1", camera1), ("size2", camera2)):
            if camera.resolution is not None:
                storage.write(name, np.array(camera.resolution, dtype=np.float64).reshape(1, 2))
        storage.write("rho", float(result.rho))
        storage.write("beta", float(result.beta))
    finally:
        storage.release()


COLMAP_MARK = "# camsync two-view model"  # the first line of every file the COLMAP export writes
COLMAP_FILES = ("cameras.txt", "images.txt", "points3D.txt")
COLMAP_MODEL_FILES = COLMAP_FILES + ("cameras.bin", "images.bin", "points3D.bin")


def write_colmap(result, folder, force: bool = False) -> list[Path]:
    """COLMAP's text model of the two views (cameras.txt, images.txt, an empty points3D.txt):
    image 1 at the origin, image 2 at (R, t) with a unit baseline, to seed a reconstruction.

    A folder that holds another COLMAP model (a model file that this export did not write) is
    refused unless force=True: its points3D.txt would be replaced by an empty one.

    Returns
    -------
    list of Path
        The three files written (folder made when missing).

    Raises
    ------
    ValueError
        Without model F, both calibrations and a model with inliers.
    """
    camera1, camera2, pose = required_parts(result)
    folder = Path(folder)
    if not force:
        check_colmap_folder(folder)
    folder.mkdir(parents=True, exist_ok=True)
    cameras = [COLMAP_MARK, "# CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]"]
    for k, camera in enumerate((camera1, camera2), start=1):
        cameras.append(f"{k} {_colmap_camera(camera)}")
    images = [COLMAP_MARK, "# IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME", "# POINTS2D[] as (X, Y, POINT3D_ID)"]
    names = (Path(result.pair.cam1.name).stem or "camera1", Path(result.pair.cam2.name).stem or "camera2")
    for k, (R, t) in enumerate(((np.eye(3), np.zeros(3)), (pose.R, pose.t)), start=1):
        x, y, z, w = Rotation.from_matrix(R).as_quat()
        values = " ".join(f"{v:.12g}" for v in (w, x, y, z, *t))
        images += [f"{k} {values} {k} {names[k - 1]}", ""]
    paths = [folder / name for name in COLMAP_FILES]
    for path, lines in zip(paths, (cameras, images, [COLMAP_MARK, "# POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[]"])):
        atomic_write_text(path, "\n".join(lines) + "\n")
    return paths


def check_colmap_folder(folder) -> None:
    """ValueError when folder holds a COLMAP model file that the export did not write."""
    for name in COLMAP_MODEL_FILES:
        path = Path(folder) / name
        if path.is_file() and not _written_by_export(path):
            raise ValueError(f"{folder} holds a COLMAP model ({name}) that the export would replace: "
                             f"choose an empty folder, or give --force")


def _written_by_export(path: Path) -> bool:
    try:
        with open(path, errors="replace") as f:
            return f.readline().rstrip("\n") == COLMAP_MARK
    except OSError:
        return False


def _distortion(camera: Camera) -> np.ndarray:
    return np.zeros((1, 5)) if camera.dist is None else camera.dist.reshape(1, -1)


def _colmap_camera(camera: Camera) -> str:
    """MODEL WIDTH HEIGHT PARAMS: PINHOLE without distortion, OPENCV_FISHEYE for the fisheye model,
    else FULL_OPENCV (k1 k2 p1 p2 k3 k4 k5 k6)."""
    K = camera.K
    width, height = camera.resolution if camera.resolution is not None else (round(2 * K[0, 2] + 1),
                                                                              round(2 * K[1, 2] + 1))
    # COLMAP puts the first pixel's centre at (0.5, 0.5), camsync and OpenCV at (0, 0).
    intrinsics = [K[0, 0], K[1, 1], K[0, 2] + 0.5, K[1, 2] + 0.5]
    if camera.dist is None or not camera.dist.any():
        return f"PINHOLE {width} {height} " + " ".join(f"{v:.12g}" for v in intrinsics)
    if camera.model == "fisheye":
        return f"OPENCV_FISHEYE {width} {height} " + " ".join(f"{v:.12g}" for v in (*intrinsics, *camera.dist))
    coefficients = np.zeros(8)
    coefficients[:len(camera.dist)] = camera.dist
    return f"FULL_OPENCV {width} {height} " + " ".join(f"{v:.12g}" for v in (*intrinsics, *coefficients))
