"""camsync.synchronize_3d: a camera against a logged 3D trajectory, on synthetic flights with a
known clock and pose, and on the drone recordings' RTK logs when they are on this machine."""

import json

import cv2
import numpy as np
import pytest
from click.testing import CliRunner

import camsync
from camsync.cli import main
from camsync.formats import drone
from camsync.formats.track_files import write_tracks
from camsync.synthetic import make_logged_scene

EXACT = dict(noise=0.0, outlier_ratio=0.0, log_noise=0.0, gaps=0)


def rotation_error(R1, R2) -> float:
    return float(np.linalg.norm(cv2.Rodrigues(R1 @ R2.T)[0]))


def test_noise_free_flight_gives_the_clock_and_pose_exactly():
    scene = make_logged_scene(seed=1, **EXACT)
    result = camsync.synchronize_3d(scene.tracks, scene.trajectory, camera=scene.camera, log_rate=10.0, seed=0)
    assert result.reliable, result.reasons
    assert result.rho == pytest.approx(scene.rho, rel=1e-7)
    # The spline interpolates the log's samples: the flight between them is not exactly cubic.
    assert result.beta == pytest.approx(scene.beta, abs=1e-4)
    assert rotation_error(result.pose.R, scene.R) < 1e-6
    assert np.allclose(result.pose.t, scene.t, atol=1e-4)
    assert result.n_inliers == len(scene.tracks.frames)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [2, 3])
def test_unknown_log_rate_is_found_on_noisy_data_with_outliers_and_gaps(seed):
    scene = make_logged_scene(seed=seed, noise=0.5, outlier_ratio=0.15, log_noise=0.02, gaps=4)
    result = camsync.synchronize_3d(scene.tracks, scene.trajectory, camera=scene.camera, seed=0)
    assert result.reliable, result.reasons
    assert result.log_rate == pytest.approx(10.0, rel=1e-4)
    error = result.beta - scene.beta
    assert abs(error) < 0.02  # log samples: under a tenth of a camera frame
    assert abs(error) < 5 * result.beta_std
    assert rotation_error(result.pose.R, scene.R) < 2e-3


def test_uncalibrated_camera_gets_its_focal_length():
    scene = make_logged_scene(seed=4, noise=0.5, outlier_ratio=0.1)
    result = camsync.synchronize_3d(scene.tracks, scene.trajectory, log_rate=10.0, fps=30.0, resolution=(1000, 1000),
                                    seed=0)
    assert result.reliable, result.reasons
    assert result.focal == pytest.approx(1000.0, rel=0.01)
    assert abs(result.focal - 1000.0) < 5 * result.focal_std + 1.0
    assert result.beta == pytest.approx(scene.beta, abs=0.03)


@pytest.mark.slow
def test_pose_agrees_with_opencv_pnp_at_the_true_times():
    scene = make_logged_scene(seed=5, noise=0.5, outlier_ratio=0.0, log_noise=0.0, gaps=0)
    result = camsync.synchronize_3d(scene.tracks, scene.trajectory, camera=scene.camera, log_rate=10.0, seed=0)
    rows = scene.tracks.frames
    X, ok = scene.trajectory.position(scene.rho * rows + scene.beta)
    _, rvec, tvec = cv2.solvePnP(X[ok], scene.tracks.points[ok], scene.camera.K, None, flags=cv2.SOLVEPNP_ITERATIVE)
    assert rotation_error(result.pose.R, cv2.Rodrigues(rvec)[0]) < 1e-3
    assert np.linalg.norm(result.pose.t - tvec.ravel()) < 0.05 * np.linalg.norm(tvec)


def test_timed_tracks_map_seconds_to_the_log():
    scene = make_logged_scene(seed=6, noise=0.3, outlier_ratio=0.05)
    rows = scene.tracks.tracks[0]
    timed = camsync.Tracks([rows], "camera", times=[rows[:, 0] / 30.0])
    result = camsync.synchronize_3d(timed, scene.trajectory, camera=scene.camera, log_rate=10.0, seed=0)
    assert result.reliable, result.reasons
    seconds = np.array([10.0, 50.0])
    assert np.allclose(result.time_mapping(seconds), scene.rho * 30.0 * seconds + scene.beta, atol=0.03)


def test_straight_flight_is_unreliable():
    scene = make_logged_scene(seed=7, line=True)
    result = camsync.synchronize_3d(scene.tracks, scene.trajectory, camera=scene.camera, log_rate=10.0, seed=0)
    assert not result.reliable


def test_hovering_object_and_unrelated_log_are_unreliable_not_wrong():
    scene = make_logged_scene(seed=8)
    still = np.column_stack([np.arange(2000.0), np.full(2000, 400.0), np.full(2000, 300.0)])
    result = camsync.synchronize_3d(still, scene.trajectory, camera=scene.camera, log_rate=10.0, seed=0)
    assert not result.reliable
    other = make_logged_scene(seed=9)
    result = camsync.synchronize_3d(scene.tracks, other.trajectory, camera=scene.camera, seed=0)
    assert not result.reliable
    data = json.loads(json.dumps(result.to_dict()))  # finite numbers or null, never NaN
    assert data["reliable"] is False and data["reasons"]


def test_planar_or_still_logs_are_unreliable_and_say_why():
    scene = make_logged_scene(seed=15, n_frames=1500)
    log = np.column_stack([scene.trajectory.samples, scene.trajectory.points])
    for points in (np.zeros_like(log[:, 1:]), np.column_stack([log[:, 1:3], np.zeros(len(log))])):
        result = camsync.synchronize_3d(scene.tracks, np.column_stack([log[:, 0], points]), camera=scene.camera,
                                        log_rate=10.0, seed=0)
        assert not result.reliable and "plane or on a line" in result.reasons[0]
        assert json.loads(json.dumps(result.to_dict()))["beta"] is None


@pytest.mark.slow
def test_a_log_in_nanoseconds_is_found_among_the_log_rates():
    scene = make_logged_scene(seed=1)
    log = np.column_stack([scene.trajectory.samples * 1e8, scene.trajectory.points])  # 10 Hz in ns
    result = camsync.synchronize_3d(scene.tracks, log, camera=scene.camera, seed=0)
    assert result.reliable, result.reasons
    assert result.log_rate == pytest.approx(1e9, rel=1e-4)
    assert result.beta == pytest.approx(scene.beta * 1e8, abs=0.02 * 1e8)


def test_trajectory_files_with_and_without_a_sample_column(tmp_path):
    scene = make_logged_scene(seed=10, **EXACT)
    log = scene.trajectory
    four = tmp_path / "log.txt"
    four.write_text("sample x y z\n" + "\n".join(f"{k:g} {x:.9f} {y:.9f} {z:.9f}"
                                                 for k, (x, y, z) in zip(log.samples, log.points)))
    read = camsync.read_trajectory(four)
    assert np.allclose(read.samples, log.samples) and np.allclose(read.points, log.points, atol=1e-8)
    three = tmp_path / "xyz.csv"
    three.write_text("\n".join(f"{x},{y},{z}" for x, y, z in log.points[:50]))
    assert np.array_equal(camsync.read_trajectory(three).samples, np.arange(50.0))


@pytest.mark.parametrize("text, message", [
    ("0 1 2 3\n1 1 2 3\nx 1 2 3\n", ":3: expected numbers"),
    ("0 1 2 3\n1 1 2\n", ":2: expected 4 numbers"),
    ("0 1 2 3\n2 1 2 3\n1 1 2 3\n3 1 2 3\n", ":3: sample 1 does not follow 2"),
    ("0 1 2 3\n1 nan 2 3\n", ":2: a value is not finite"),
    ("", "no trajectory rows"),
])
def test_bad_trajectory_files_name_the_file_and_line(tmp_path, text, message):
    path = tmp_path / "log.txt"
    path.write_text(text)
    with pytest.raises(ValueError, match=message):
        camsync.read_trajectory(path)


def test_bad_arguments_raise_value_errors():
    scene = make_logged_scene(seed=11, n_frames=300)
    with pytest.raises(ValueError, match="threshold"):
        camsync.synchronize_3d(scene.tracks, scene.trajectory, threshold=-1.0)
    with pytest.raises(ValueError, match="rho"):
        camsync.synchronize_3d(scene.tracks, scene.trajectory, rho=0.0)
    with pytest.raises(ValueError, match="shape"):
        camsync.synchronize_3d(scene.tracks, np.zeros((10, 5)))
    with pytest.raises(ValueError, match="at least 4 samples"):
        camsync.Trajectory3D([0, 1], np.zeros((2, 3)))
    with pytest.raises(ValueError, match="no such trajectory file"):
        camsync.synchronize_3d(scene.tracks, "missing.txt")


def write_log(path, trajectory) -> str:
    path.write_text("\n".join(f"{k:g} {x:.6f} {y:.6f} {z:.6f}" for k, (x, y, z) in
                               zip(trajectory.samples, trajectory.points)))
    return str(path)


def test_cli_sync3d_writes_the_mapping_and_pose(tmp_path):
    scene = make_logged_scene(seed=12, noise=0.5, outlier_ratio=0.1)
    write_tracks(scene.tracks, tmp_path / "cam.txt", "text")
    log = write_log(tmp_path / "log.txt", scene.trajectory)
    out = tmp_path / "sync.json"
    result = CliRunner().invoke(main, ["sync3d", str(tmp_path / "cam.txt"), log, "--fps", "30", "--log-rate", "10",
                                       "--resolution", "1000", "1000", "--json", str(out), "--report",
                                       str(tmp_path / "report")])
    assert result.exit_code == 0, result.output
    assert "trajectory time k" in result.output
    page = (tmp_path / "report" / "report.html").read_text()
    assert all((tmp_path / "report" / name).is_file() and name in page
               for name in ("projected.png", "reprojection.png", "clock.png"))
    assert "the projected log" not in page and "orange path runs through the blue samples" in page
    data = json.loads(out.read_text())
    assert data["kind"] == "camera_trajectory" and data["reliable"] is True
    assert data["beta"] == pytest.approx(scene.beta, abs=0.05) and data["log_rate"] == pytest.approx(10.0, rel=1e-4)
    assert np.array(data["R"]).shape == (3, 3) and len(data["centre"]) == 3


def test_cli_sync3d_bad_log_is_one_line_and_unrelated_log_exits_3(tmp_path):
    scene = make_logged_scene(seed=13, n_frames=1500)
    write_tracks(scene.tracks, tmp_path / "cam.txt", "text")
    bad = tmp_path / "bad.txt"
    bad.write_text("0 1 2 3\n1 1 2 x\n")
    result = CliRunner().invoke(main, ["sync3d", str(tmp_path / "cam.txt"), str(bad), "--fps", "30"])
    assert result.exit_code == 1
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and "bad.txt:2:" in lines[0]
    other = write_log(tmp_path / "other.txt", make_logged_scene(seed=14).trajectory)
    result = CliRunner().invoke(main, ["sync3d", str(tmp_path / "cam.txt"), other, "--fps", "30", "--log-rate", "10",
                                       "--quiet"])
    assert result.exit_code == 3


DRONE_CAMERAS = {"sonyG": 5, "p20pro": 1}


@pytest.mark.slow
@pytest.mark.skipif(drone.data_root() is None, reason="drone data not on this machine")
@pytest.mark.parametrize("device", sorted(DRONE_CAMERAS))
def test_drone_cameras_fit_their_rtk_log_at_five_hertz(device):
    data = drone.load("dataset4")
    cam = DRONE_CAMERAS[device]
    log = drone.data_root() / "dataset4" / "trajectory" / "rtk.txt"
    result = camsync.synchronize_3d(data.tracks[cam], log, camera=data.cameras[cam], seed=0)
    assert result.reliable, result.reasons
    assert result.log_rate == pytest.approx(5.0, rel=2e-3)
    assert result.n_inliers > 0.9 * result.n_overlap
    assert result.rmse < 2.5


@pytest.mark.slow
@pytest.mark.skipif(drone.data_root() is None, reason="drone data not on this machine")
def test_drone_mate10_fits_no_clock_and_says_so():
    data = drone.load("dataset4")
    log = drone.data_root() / "dataset4" / "trajectory" / "rtk.txt"
    result = camsync.synchronize_3d(data.tracks[3], log, camera=data.cameras[3], seed=0)
    assert not result.reliable


@pytest.mark.slow
@pytest.mark.skipif(drone.data_root() is None, reason="drone data not found (set CAMSYNC_DATA)")
@pytest.mark.parametrize("camera", [0, 1])
def test_a_refit_from_the_result_on_its_own_inliers_moves_nothing(camera):
    from camsync.experiments.rtk import log_path
    from camsync.log3d.pose import refine_pose
    from camsync.log3d.sync3d import prepare_3d

    ds = drone.load("dataset4")
    log = log_path("dataset4")
    tracks, calibration = ds.tracks[camera], ds.cameras[camera]
    result = camsync.synchronize_3d(tracks, log, camera=calibration, seed=camera)
    prepared = prepare_3d(tracks, log, calibration, None, None)
    again = refine_pose(prepared.rows[:, 0], prepared.rows[:, 1:3], prepared.trajectory, result.pose, result.rho,
                        result.beta, threshold=result.options["threshold"], free_focal=False)
    centre = result.reference_frame
    assert abs(again.rho * centre + again.beta - result.mapping(centre)) < 0.1 * result.reference_std
    assert again.rmse == pytest.approx(result.rmse, abs=0.01)
    assert result.to_dict()["reference"]["frame"] == centre
