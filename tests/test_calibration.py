"""Calibration files of other tools: OpenCV FileStorage (YAML, XML), COLMAP cameras.txt, and
OpenCV's fisheye model."""

import json

import cv2
import numpy as np
import pytest

import camsync
from camsync.geometry.camera import read_colmap, read_opencv

K = np.array([[1200.0, 0.0, 959.5], [0.0, 1190.0, 539.5], [0.0, 0.0, 1.0]])
DIST = np.array([-0.1, 0.05, 0.001, -0.002, 0.01])


def write_storage(path, **values):
    storage = cv2.FileStorage(str(path), cv2.FILE_STORAGE_WRITE)
    for key, value in values.items():
        storage.write(key, value)
    storage.release()


@pytest.mark.parametrize("suffix", [".yaml", ".xml"])
def test_opencv_filestorage_in_yaml_and_xml(tmp_path, suffix):
    path = tmp_path / f"camera{suffix}"
    write_storage(path, camera_matrix=K, distortion_coefficients=DIST.reshape(1, 5), image_width=1920,
                  image_height=1080, fps=29.97)
    camera = camsync.Camera.from_file(path)
    assert np.allclose(camera.K, K) and np.allclose(camera.dist, DIST)
    assert camera.resolution == (1920, 1080) and camera.fps == pytest.approx(29.97) and camera.model == "opencv"


def test_opencv_filestorage_with_other_key_names_and_the_fisheye_model(tmp_path):
    path = tmp_path / "fisheye.yml"
    write_storage(path, K=K, D=np.array([[0.02, -0.01, 0.003, -0.001]]), distortion_model="equidistant")
    camera = read_opencv(path)
    assert camera.model == "fisheye" and len(camera.dist) == 4 and camera.resolution is None


def test_fisheye_points_undistort_as_opencv_fisheye_does():
    D = np.array([0.05, -0.02, 0.004, -0.001])
    camera = camsync.Camera(K, D, model="fisheye")
    ideal = np.array([[300.0, 200.0], [1500.0, 900.0], [960.0, 540.0]])
    normalised = np.linalg.solve(K, np.column_stack([ideal, np.ones(3)]).T).T[:, :2]
    distorted = cv2.fisheye.distortPoints(normalised.reshape(-1, 1, 2), K, D).reshape(-1, 2)
    assert np.allclose(camera.undistort_points(distorted), ideal, atol=1e-3)
    with pytest.raises(ValueError, match="4 finite fisheye coefficients"):
        camsync.Camera(K, DIST, model="fisheye")


def test_colmap_cameras_txt_moves_the_principal_point_by_half_a_pixel(tmp_path):
    path = tmp_path / "cameras.txt"
    path.write_text("# Camera list\n1 PINHOLE 1920 1080 1200 1190 960 540\n"
                    "2 OPENCV 640 480 500 501 320 240 -0.1 0.05 0.001 -0.002\n"
                    "3 SIMPLE_RADIAL 640 480 500 320 240 -0.2\n4 OPENCV_FISHEYE 640 480 500 500 320 240 0.1 0 0 0\n")
    first = camsync.Camera.from_file(path)
    assert np.allclose(first.K, K) and first.dist is None and first.resolution == (1920, 1080)
    second = read_colmap(path, camera_id=2)
    assert np.allclose(second.dist, [-0.1, 0.05, 0.001, -0.002]) and second.K[0, 2] == 319.5
    assert np.allclose(read_colmap(path, 3).dist, [-0.2, 0, 0, 0]) and read_colmap(path, 4).model == "fisheye"


@pytest.mark.parametrize("text, message", [
    ("1 PINHOLE 1920 1080 1200 1190 960\n", ":1: PINHOLE takes 4 parameters, got 3"),
    ("1 THIN_PRISM 640 480 1 2 3 4\n", ":1: camera model 'THIN_PRISM' is not one of"),
    ("1 PINHOLE wide 1080 1 2 3 4\n", ":1: not a number"),
    ("# nothing\n", "no camera"),
])
def test_bad_colmap_files_name_the_file_and_line(tmp_path, text, message):
    path = tmp_path / "cameras.txt"
    path.write_text(text)
    with pytest.raises(ValueError, match=message):
        read_colmap(path)


def test_bad_opencv_files_name_the_file_and_the_key(tmp_path):
    path = tmp_path / "camera.yaml"
    write_storage(path, intrinsics=K)
    with pytest.raises(ValueError, match=r"camera.yaml: no camera matrix \(expected one of the keys camera_matrix"):
        read_opencv(path)
    broken = tmp_path / "broken.yaml"
    broken.write_text("%YAML:1.0\n---\ncamera_matrix: [1, 2\n")
    with pytest.raises(ValueError, match="broken.yaml"):
        read_opencv(broken)
    with pytest.raises(ValueError, match="unknown calibration format"):
        camsync.Camera.from_file(tmp_path / "camera.ini")


def test_the_json_calibration_takes_the_fisheye_model(tmp_path):
    path = tmp_path / "camera.json"
    path.write_text(json.dumps({"K-matrix": K.tolist(), "distCoeff": [0.1, 0, 0, 0], "model": "fisheye"}))
    assert camsync.Camera.from_file(path).model == "fisheye"


def test_a_binary_calibration_names_the_file(tmp_path):
    path = tmp_path / "camera.json"
    path.write_bytes(b"\xff\xfe\x00binary")
    with pytest.raises(ValueError, match="camera.json: not a text file"):
        camsync.Camera.from_file(path)


@pytest.mark.parametrize("resolution, shown", [('"1920x1080"', "'1920x1080'"), ("[1e400, 5]", "[inf, 5]"),
                                               ("[1920.5, 1080]", "[1920.5, 1080]"), ("[0, 1080]", "[0, 1080]")])
def test_a_resolution_that_is_not_two_positive_integers_is_refused_in_one_line(tmp_path, resolution, shown):
    path = tmp_path / "cam.json"
    path.write_text('{"K-matrix": [[1000, 0, 500], [0, 1000, 500], [0, 0, 1]], "resolution": %s}' % resolution)
    with pytest.raises(ValueError, match=r"cam.json: resolution must be \[width, height\]") as error:
        camsync.Camera.from_file(path)
    assert shown in str(error.value) and "\n" not in str(error.value)


def test_an_opencv_matrix_whose_data_does_not_fill_it_is_refused_in_one_line(tmp_path):
    path = tmp_path / "cam.yaml"
    path.write_text("%YAML:1.0\n---\nK: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                    "   data: [ 1000., 0., 500., 0., 1000. ]\n")
    with pytest.raises(ValueError, match="cam.yaml: 'K' is not a whole matrix") as error:
        camsync.Camera.from_file(path)
    assert "\n" not in str(error.value)


def test_a_stereo_export_reads_back_camera_by_camera(tmp_path):
    from camsync.formats.export import write_opencv
    from camsync.synthetic import make_scene

    scene = make_scene(600, beta=4.2, seed=12)
    K2 = scene.K * np.array([[1.1, 1, 1], [1, 1.1, 1], [1, 1, 1]])
    cameras = (camsync.Camera(scene.K, dist=[0.01, 0, 0, 0], resolution=(1000, 1000)),
               camsync.Camera(K2, resolution=(1000, 1000)))
    result = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=1, camera1=cameras[0], camera2=cameras[1])
    path = tmp_path / "stereo.yaml"
    write_opencv(result, path)
    for k, expected in ((1, cameras[0]), (2, cameras[1])):
        back = camsync.Camera.from_file(path, camera=k)
        assert np.allclose(back.K, expected.K) and back.resolution == (1000, 1000)
        assert np.allclose(back.dist if back.dist is not None else 0, expected.dist if expected.dist is not None else 0)
    cv_stereo = tmp_path / "m.yaml"  # cv2.stereoCalibrate's own names: M1, D1, M2, D2
    storage = cv2.FileStorage(str(cv_stereo), cv2.FILE_STORAGE_WRITE)
    for name, value in (("M1", scene.K), ("D1", np.zeros((1, 5))), ("M2", K2), ("D2", np.zeros((1, 5)))):
        storage.write(name, value)
    storage.release()
    assert np.allclose(read_opencv(cv_stereo, camera=2).K, K2)
    with pytest.raises(ValueError, match="camera must be 1 or 2"):
        read_opencv(cv_stereo, camera=3)


def test_a_calibration_fits_another_size_of_the_same_aspect_ratio_and_refuses_another_ratio():
    camera = camsync.Camera(np.array([[1000.0, 0, 959.5], [0, 1000.0, 539.5], [0, 0, 1]]), resolution=(1920, 1080),
                            name="gopro.json")
    assert camera.at_resolution(1920, 1080) is camera and camsync.Camera(camera.K).at_resolution(640, 360).K is not None
    half = camera.at_resolution(960, 540)
    # The same ray through the same point of the picture: pixel centres at integers, K scaled by 1/2.
    assert np.allclose(half.K, [[500.0, 0, 479.5], [0, 500.0, 269.5], [0, 0, 1]]) and half.resolution == (960, 540)
    with pytest.raises(ValueError, match=r"gopro.json: calibrated for 1920x1080, but the video is 1440x1080"):
        camera.at_resolution(1440, 1080)
