"""camsync.Camera: calibration files and undistortion (against OpenCV's own projection)."""

import json

import cv2
import numpy as np
import pytest

import camsync

K = np.array([[874.5, 0.0, 970.3], [0.0, 894.1, 531.3], [0.0, 0.0, 1.0]])
DIST = np.array([-0.26, 0.075, -0.00014, 0.00017, -0.009])  # a GoPro-like wide-angle lens


def test_undistort_inverts_opencv_distortion():
    rng = np.random.default_rng(0)
    ideal = rng.uniform([100, 100], [1820, 980], (200, 2))
    normalized = np.column_stack([(ideal - K[:2, 2]) / K[[0, 1], [0, 1]], np.ones(200)])
    distorted, _ = cv2.projectPoints(normalized, np.zeros(3), np.zeros(3), K, DIST)
    camera = camsync.Camera(K, DIST, fps=59.94)
    assert np.abs(camera.undistort_points(distorted.reshape(-1, 2)) - ideal).max() < 0.01


def test_undistort_keeps_frames_and_no_distortion_is_identity():
    track = np.array([[1.0, 500.0, 400.0], [2.0, 510.0, 405.0]])
    assert np.array_equal(camsync.Camera(K).undistort(track).tracks[0], track)
    moved = camsync.Camera(K, DIST).undistort(track).tracks[0]
    assert np.array_equal(moved[:, 0], track[:, 0]) and not np.allclose(moved, track)


def test_calibration_json(tmp_path):
    path = tmp_path / "cam.json"
    path.write_text(json.dumps({"K-matrix": K.tolist(), "distCoeff": DIST.tolist(), "fps": 59.94,
                                "resolution": [1920, 1080]}))
    camera = camsync.Camera.from_json(path)
    assert camera.fps == 59.94 and camera.resolution == (1920, 1080) and np.allclose(camera.K, K)


@pytest.mark.parametrize("text,message", [
    ('{"K-matrix": [[1, 0], [0, 1]]}', "3x3"),
    ('{"fps": 30}', "needs a 'K-matrix'"),
    ('{\n"K-matrix": [[1, 0, 0],\n oops]}', r"cam.json:3: not valid JSON"),
    ('{"K-matrix": [[800, 0, 500], [0, 800, 500], [0, 0, 1]], "distCoeff": [1, 2, 3]}', "4, 5 or 8"),
    ('{"K-matrix": [[800, 0, 500], [0, 800, 500], [0, 0, 1]], "fps": -1}', "fps must be"),
])
def test_bad_calibration_files_name_the_file(tmp_path, text, message):
    path = tmp_path / "cam.json"
    path.write_text(text)
    with pytest.raises(ValueError, match=message) as error:
        camsync.Camera.from_json(path)
    assert str(path) in str(error.value)
    with pytest.raises(ValueError, match="no such calibration file"):
        camsync.Camera.from_json(tmp_path / "missing.json")
