"""Cameras that move: each frame's homography to the reference view, tracking in that view, and
the pair synchronized as for still cameras; the limits (a camera that translates, motion that
cannot be followed) said as reasons."""

import json

import cv2
import numpy as np
import pytest
from click.testing import CliRunner
from scipy.spatial.transform import Rotation

import camsync
from camsync.cli import main
from camsync.formats.track_files import read_tracks
from camsync.synthetic import render_pair
from camsync.synthetic.world import CameraPath
from camsync.video import run_tracking
from camsync.video.camera_motion import apply
from camsync.video.motion import MotionEstimator

SIZE = (640, 360)
CORNERS = np.array([[0, 0], [SIZE[0] - 1, 0], [0, SIZE[1] - 1], [SIZE[0] - 1, SIZE[1] - 1]], float)


def _texture(rng, shape) -> np.ndarray:
    total = np.zeros(shape, np.float32)
    for scale in (3, 8, 20):
        noise = cv2.GaussianBlur(rng.standard_normal(shape).astype(np.float32), (0, 0), scale)
        total += 40 * noise / noise.std()
    return np.clip(total + 128, 0, 255).astype(np.uint8)


@pytest.fixture(scope="module")
def turning():
    """A camera turning and zooming about its centre over a textured plane for 8 s at 30 fps,
    out and back: its frames and each frame's true homography to the first frame's picture."""
    rng = np.random.default_rng(1)
    plane = _texture(rng, (1400, 2400))
    K = np.array([[800, 0, (SIZE[0] - 1) / 2], [0, 800, (SIZE[1] - 1) / 2], [0, 0, 1.0]])
    place = np.array([[1, 0, 900], [0, 1, 500], [0, 0, 1.0]])  # the first frame's pixels on the plane
    frames, truths = [], []
    for t in np.arange(240) / 30:
        phase = 2 * np.pi * t / 8
        angles = [0.3 * np.sin(phase), 0.08 * np.sin(2 * phase), 0.04 * np.sin(phase)]
        R = Rotation.from_euler("yxz", angles).as_matrix()
        Kt = K.copy()
        Kt[:2, :2] *= 1 + 0.25 * (1 - np.cos(phase)) / 2
        truth = K @ R.T @ np.linalg.inv(Kt)
        frame = cv2.warpPerspective(plane, place @ truth, SIZE, flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP)
        frames.append(np.clip(frame + rng.normal(0, 2, frame.shape), 0, 255).astype(np.uint8))
        truths.append(truth)
    return frames, truths


def _corner_error(estimated, truth) -> float:
    return float(np.abs(apply(estimated, CORNERS) - apply(truth, CORNERS)).max())


def test_a_camera_that_turns_and_zooms_is_followed_to_a_fraction_of_a_pixel(turning):
    estimator = MotionEstimator(SIZE[::-1])
    errors = [_corner_error(estimator(frame).to_reference, truth) for frame, truth in zip(*turning)]
    assert len(estimator.keyframes) > 2  # it turned far enough to need new keyframes
    assert np.median(errors) < 0.15 and max(errors) < 0.5
    assert errors[-1] < 0.2  # back where it started: anchored to the first keyframe, no drift


def test_a_frame_of_another_scene_is_lost_and_the_camera_found_again(turning):
    frames, truths = turning
    other = _texture(np.random.default_rng(9), SIZE[::-1])
    estimator = MotionEstimator(SIZE[::-1])
    for frame in frames[:60]:
        estimator(frame)
    assert estimator(other).to_reference is None
    found = estimator(frames[60]).to_reference
    assert found is not None and _corner_error(found, truths[60]) < 0.5


def test_a_picture_without_texture_cannot_be_followed():
    estimator = MotionEstimator(SIZE[::-1])
    blank = np.full(SIZE[::-1], 120, np.uint8)
    estimator(blank)
    assert estimator(blank).to_reference is None


@pytest.fixture(scope="module")
def panning(tmp_path_factory):
    """Camera 1 pans, zooms and shakes in the hand; camera 2 stands still."""
    return render_pair(tmp_path_factory.mktemp("panning"), seed=1,
                       motion=(CameraPath(pan=15, zoom=1.3, tremor=0.2), None))


@pytest.fixture(scope="module")
def panning_runs(panning):
    return [run_tracking(v.path, cache=False) for v in panning.videos]


def test_motion_auto_tells_a_moving_camera_from_a_still_one(panning_runs):
    moving, still = (run.motion for run in panning_runs)
    assert moving.chosen == "moving" and "moves up to" in moving.reason
    assert still.chosen == "static" and "at most" in still.reason
    summary = moving.to_dict()
    assert summary["per_second"]["pan"]["median"] > 50 and summary["per_second"]["zoom"]["max"] > 0.02
    assert summary["residual_px"]["median"] < 0.5 and summary["lost_frames"] == 0


def test_a_moving_camera_is_tracked_in_its_reference_view(panning, panning_runs):
    video, tracks = panning.videos[0], panning_runs[0].tracks
    rows = np.concatenate(tracks.tracks)
    truth = video.reference[0][rows[:, 0].astype(int)]
    errors = np.linalg.norm(rows[:, 1:3] - truth, axis=1)
    assert len(rows) > 200 and np.median(errors) < 0.5
    assert tracks.caveats == ()


def test_a_pair_with_a_moving_camera_is_synchronized_to_a_fraction_of_a_frame(panning, panning_runs):
    result = camsync.synchronize(*(camsync.tracks.container.one_object(run.tracks) for run in panning_runs), seed=0)
    assert result.reliable, result.reasons
    assert abs(result.offset_seconds - panning.offset()) * 30 < 0.25


def test_the_track_csv_of_a_moving_camera_maps_back_to_its_picture(tmp_path, panning):
    video = panning.videos[0]
    out = tmp_path / "tracks.csv"
    result = CliRunner().invoke(main, ["track", str(video.path), "-o", str(out), "--motion", "moving", "--no-cache"])
    assert result.exit_code == 0, result.output
    assert "camera  moving (pan" in result.output
    header = out.read_text().splitlines()[0].split(",")
    assert header == ["frame", "time", "x", "y", "track"] + [f"h{r}{c}" for r in (1, 2, 3) for c in (1, 2, 3)]
    table = np.loadtxt(out, delimiter=",", skiprows=1)
    homographies = table[:, 5:].reshape(-1, 3, 3)
    picture = np.array([apply(np.linalg.inv(H), row[None, 2:4])[0] for H, row in zip(homographies, table)])
    truth = video.truth[0][table[:, 0].astype(int)]
    assert np.nanmedian(np.linalg.norm(picture - truth, axis=1)) < 0.5
    assert read_tracks(out).n_samples == len(table)  # the homography columns are read past


@pytest.mark.slow
def test_camsync_sync_says_how_each_camera_moved(tmp_path, panning):
    out = tmp_path / "sync.json"
    paths = [str(v.path) for v in panning.videos]
    result = CliRunner().invoke(main, ["sync", *paths, "--json", str(out), "--no-cache"])
    assert "motion  camera 1 moving" in result.output and "camera 2 still" in result.output
    motion = json.loads(out.read_text())["camera_motion"]
    assert [m["chosen"] for m in motion] == ["moving", "static"]


def test_a_motion_that_is_not_known_is_refused(panning):
    with pytest.raises(ValueError, match="motion must be one of"):
        run_tracking(panning.videos[0].path, motion="wobbly", cache=False)


def test_a_still_camera_with_little_texture_is_assumed_static(tmp_path):
    scene = render_pair(tmp_path, seed=2, duration=3.0)  # the sky alone
    motion = run_tracking(scene.videos[0].path, cache=False).motion
    assert motion.chosen == "static"


@pytest.mark.slow
def test_a_pair_of_cameras_that_both_move_and_zoom_is_synchronized(tmp_path):
    scene = render_pair(tmp_path, seed=1, motion=(CameraPath(pan=12, zoom=1.4, tremor=0.2),
                                                  CameraPath(tilt=4, roll=3, pan=-8, tremor=0.3, period=6)))
    runs = [run_tracking(v.path, cache=False) for v in scene.videos]
    assert [run.motion.chosen for run in runs] == ["moving", "moving"]
    result = camsync.synchronize(runs[0].tracks, runs[1].tracks, seed=0)
    assert result.reliable, result.reasons
    assert abs(result.offset_seconds - scene.offset()) * 30 < 0.25


@pytest.mark.slow
def test_a_camera_that_translates_makes_the_answer_unreliable(tmp_path):
    scene = render_pair(tmp_path, seed=2, motion=(CameraPath(pan=10, sway=1.0, tremor=0.1), None))
    runs = [run_tracking(v.path, cache=False) for v in scene.videos]
    assert any("the camera translates: parallax" in c for c in runs[0].tracks.caveats)
    result = camsync.synchronize(runs[0].tracks, runs[1].tracks, seed=0)
    assert not result.reliable and any(r.startswith("camera 1: the camera translates") for r in result.reasons)


@pytest.mark.slow
def test_a_camera_that_whips_faster_than_it_can_be_followed_says_where(tmp_path):
    scene = render_pair(tmp_path, seed=2, duration=6.0, motion=(CameraPath(pan=60, period=1.5), None))
    run = run_tracking(scene.videos[0].path, cache=False, motion="moving")
    assert run.motion.lost.any()
    assert any(c.startswith("camera motion lost at") for c in run.motion.caveats(640))
    if run.tracks is None:
        with pytest.raises(ValueError, match="camera motion lost at"):
            run.require_tracks()


def test_a_network_entry_takes_motion_for_a_video_only(tmp_path):
    from camsync.network.config import read_config

    (tmp_path / "a.txt").write_text("frame x y\n0 1 2\n1 2 3\n")
    (tmp_path / "net.yaml").write_text("cameras:\n  - detections: a.txt\n    motion: moving\n  - detections: a.txt\n")
    with pytest.raises(ValueError, match="motion are for a 'video'"):
        read_config(tmp_path / "net.yaml")


@pytest.mark.slow
def test_the_reports_show_a_moving_camera_in_its_reference_view(tmp_path, panning):
    paths = [str(v.path) for v in panning.videos]
    runner = CliRunner()
    assert runner.invoke(main, ["track", paths[0], "-o", str(tmp_path / "t.csv"), "--report", str(tmp_path / "track"),
                                "--no-cache", "-q"]).exit_code == 0
    page = (tmp_path / "track" / "report.html").read_text()
    assert "moving (pan" in page and "in the camera&#x27;s reference view" in page
    runner.invoke(main, ["sync", *paths, "--report", str(tmp_path / "sync"), "--no-cache", "-q"])
    page = (tmp_path / "sync" / "report.html").read_text()
    assert "camera 1 moving (pan" in page and (tmp_path / "sync" / "stills.png").is_file()


def test_a_moving_camera_asked_of_the_sky_alone_fails_with_the_reason(tmp_path):
    scene = render_pair(tmp_path, seed=2, duration=3.0)  # the sky: nothing to follow
    result = CliRunner().invoke(main, ["track", str(scene.videos[0].path), "--motion", "moving", "--no-cache",
                                       "-o", str(tmp_path / "t.csv")])
    assert result.exit_code == 1 and result.output.count("\n") == 1
    assert "camera motion lost at 0.0-" in result.output


def test_auto_takes_a_background_it_cannot_follow_for_a_still_one(turning):
    # Drifting clouds, water or a crowd fill some pictures: that the background cannot be followed
    # is no evidence that the camera moves.
    from camsync.video.decode import Frame
    from camsync.video.tracking import _Watch

    watch = _Watch(SIZE[::-1])
    other = _texture(np.random.default_rng(9), SIZE[::-1])
    for k, luma in enumerate([turning[0][0]] * 5 + [other] * 5):
        verdict = watch.see(Frame(k, k / 30, luma, 30.0))
    assert verdict.chosen == "static" and "could not be followed" in verdict.reason


@pytest.mark.slow
def test_a_networks_json_says_how_its_video_cameras_moved(tmp_path, panning):
    config = tmp_path / "net.yaml"
    config.write_text("cameras:\n" + "".join(f"  - {{video: {v.path}}}\n" for v in panning.videos))
    result = CliRunner().invoke(main, ["network", str(config), "--json", str(tmp_path / "net.json"), "--no-cache"])
    assert result.exit_code == 0, result.output
    motion = json.loads((tmp_path / "net.json").read_text())["camera_motion"]
    assert [m["chosen"] for m in motion] == ["moving", "static"] and "camera 0 moving (pan" in result.output
