"""The relative pose of a calibrated synchronized pair and its OpenCV and COLMAP exports: against
the synthetic truth, against the drone cameras' poses from their RTK log, and on the command line."""

import cv2
import numpy as np
import pytest
from click.testing import CliRunner
from scipy.spatial.transform import Rotation

import camsync
from camsync.cli import main
from camsync.formats import drone
from camsync.formats.track_files import write_tracks
from camsync.synthetic import make_scene


def angle(R1, R2) -> float:
    return float(np.degrees(np.linalg.norm(cv2.Rodrigues(R1 @ R2.T)[0])))


def direction_angle(t1, t2) -> float:
    return float(np.degrees(np.arccos(np.clip(t1 @ t2 / np.linalg.norm(t1) / np.linalg.norm(t2), -1, 1))))


@pytest.fixture(scope="module")
def scene():
    return make_scene(1500, beta=8.3, seed=4, noise=0.3, outlier_ratio=0.05)


def test_the_pose_from_f_is_the_true_relative_pose(scene):
    camera = camsync.Camera(scene.K)
    result = camsync.synchronize(scene.cam1, scene.cam2, camera1=camera, camera2=camera, rho=1.0, seed=0)
    pose = result.relative_pose
    assert result.reliable and pose is not None
    assert angle(pose.R, scene.R) < 0.5
    assert direction_angle(pose.t, scene.t) < 2.0
    assert pose.front_share > 0.95
    assert np.allclose(np.linalg.svd(pose.E, compute_uv=False), [2**-0.5, 2**-0.5, 0.0], atol=1e-9)
    assert result.to_dict()["relative_pose"]["front_share"] == pose.front_share


def test_without_calibrations_there_is_no_pose(scene):
    result = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=0)
    assert result.relative_pose is None and result.to_dict()["relative_pose"] is None


def test_exports_to_opencv_and_colmap(tmp_path, scene):
    a, b = tmp_path / "left.txt", tmp_path / "right.txt"
    write_tracks(scene.cam1, a)
    write_tracks(scene.cam2, b)
    calibration = tmp_path / "calib.json"
    K = scene.K
    calibration.write_text('{"K-matrix": %s, "fps": 30, "resolution": [1000, 1000]}' % K.tolist())
    out = tmp_path / "stereo.yaml"
    result = CliRunner().invoke(main, ["sync", str(a), str(b), "--calib1", str(calibration), "--calib2", str(calibration),
                                       "--rho", "1", "--export-opencv", str(out), "--export-colmap",
                                       str(tmp_path / "colmap"), "--quiet"])
    assert result.exit_code == 0, result.output
    storage = cv2.FileStorage(str(out), cv2.FILE_STORAGE_READ)
    assert np.allclose(storage.getNode("K1").mat(), K) and angle(storage.getNode("R").mat(), scene.R) < 0.5
    assert storage.getNode("beta").real() == pytest.approx(8.3, abs=0.1)
    storage.release()
    cameras = [line for line in (tmp_path / "colmap" / "cameras.txt").read_text().splitlines()
               if not line.startswith("#")]
    assert [c.split()[:4] for c in cameras] == [["1", "PINHOLE", "1000", "1000"], ["2", "PINHOLE", "1000", "1000"]]
    assert float(cameras[0].split()[6]) == pytest.approx(K[0, 2] + 0.5)  # COLMAP's pixel centres at 0.5
    images = [line for line in (tmp_path / "colmap" / "images.txt").read_text().splitlines()
              if line and not line.startswith("#")]
    qw, qx, qy, qz = map(float, images[1].split()[1:5])
    assert angle(Rotation.from_quat([qx, qy, qz, qw]).as_matrix(), scene.R) < 0.5
    assert images[0].split()[-1] == "left" and images[1].split()[-1] == "right"


def test_an_export_without_calibrations_is_one_line(tmp_path, scene):
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    write_tracks(scene.cam1, a)
    write_tracks(scene.cam2, b)
    result = CliRunner().invoke(main, ["sync", str(a), str(b), "--rho", "1", "--export-colmap", str(tmp_path / "c"),
                                       "--quiet"])
    assert result.exit_code == 1
    assert len(result.output.strip().splitlines()) == 1 and "calibrations" in result.output


@pytest.mark.slow
@pytest.mark.skipif(drone.data_root() is None, reason="drone data not on this machine")
def test_drone_pair_pose_agrees_with_both_cameras_poses_against_the_rtk_log():
    data = drone.load("dataset4")
    log = drone.data_root() / "dataset4" / "trajectory" / "rtk.txt"
    result = camsync.synchronize(data.tracks[4], data.tracks[6], camera1=data.cameras[4], camera2=data.cameras[6],
                                 seed=0)
    a, b = (camsync.synchronize_3d(data.tracks[k], log, camera=data.cameras[k], seed=0).pose for k in (4, 6))
    R = b.R @ a.R.T  # X6 = R X4 + t from both poses in the log's frame
    t = b.t - R @ a.t
    pose = result.relative_pose
    assert angle(pose.R, R) < 1.0 and direction_angle(pose.t, t) < 1.0
