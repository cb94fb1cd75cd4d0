"""Videos in: decoding timestamps, detection and tracking against the renderer's truth, timed
synchronization (constant and variable frame rates), the cache, the commands, and bad files.
Every video is rendered here, at test time."""

import json
import shlex
import shutil
import subprocess

import cv2
import numpy as np
import pytest
from click.testing import CliRunner

import camsync
from camsync.cli import main
from camsync.formats.track_files import read_tracks, write_tracks
from camsync.synthetic import VideoCamera, render_pair, render_scene
from camsync.tracks.container import Tracks, one_object
from camsync.video import TrackerSettings, VideoError, frames, probe, track
from camsync.video.tracker import Tracker


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    """Camera 1 at 30 fps, camera 2 phone-like at 25 fps with a variable frame rate."""
    return render_pair(tmp_path_factory.mktemp("pair"), seed=1, variable=True)


@pytest.fixture(scope="module")
def tracked(pair):
    return [track(v.path, cache=False) for v in pair.videos]


def _errors(tracks: Tracks, video) -> np.ndarray:
    """Distances of every tracked sample to the renderer's truth, px."""
    rows = np.concatenate(tracks.tracks)
    return np.linalg.norm(rows[:, 1:3] - video.truth[0][rows[:, 0].astype(int)], axis=1)


@pytest.mark.slow
def test_decoded_timestamps_are_the_written_ones(pair):
    for video in pair.videos:
        decoded = [(f.index, f.time) for f in frames(video.path)]
        assert [i for i, _ in decoded] == list(range(len(video.times)))
        assert np.abs(np.array([t for _, t in decoded]) - video.times).max() < 1e-9


def test_probe(pair):
    constant, variable = (probe(v.path) for v in pair.videos)
    assert (constant.fps, constant.frame_count, constant.width, constant.height) == (30.0, 300, 640, 360)
    assert not constant.variable_frame_rate and constant.rotation == 0 and constant.codec == "h264"
    assert abs(constant.duration - 10.0) < 1e-6
    assert variable.variable_frame_rate and variable.frame_count == len(pair.videos[1].times)


def test_start_and_end_select_by_time_after_a_seek(pair):
    video = pair.videos[1]
    part = [(f.index, f.time) for f in frames(video.path, start=4.0, end=6.0)]
    inside = np.flatnonzero((video.times >= 4.0) & (video.times < 6.0))
    assert [i for i, _ in part] == inside.tolist()
    assert np.allclose([t for _, t in part], video.times[inside])


def test_centroids_match_the_truth(pair, tracked):
    for tracks, video in zip(tracked, pair.videos):
        errors = _errors(tracks, video)
        assert np.median(errors) < 0.1 and np.percentile(errors, 95) < 0.3
        assert tracks.timed and tracks.n_samples > 0.9 * len(video.times)
        rows = np.concatenate(tracks.tracks)
        assert np.allclose(np.concatenate(tracks.times), video.times[rows[:, 0].astype(int)])


def test_variable_frame_rate_pair_synchronizes_in_seconds(pair, tracked):
    result = camsync.synchronize(*(one_object(t) for t in tracked), seed=0)
    fps2 = pair.videos[1].camera.fps
    assert result.timed and result.reliable
    assert abs(result.offset_seconds - pair.offset()) * fps2 < 0.1
    assert abs(result.rate - 1) < 2e-4
    assert abs(result.time_mapping(5.0) - (5.0 + pair.offset())) * fps2 < 0.1


@pytest.mark.slow
def test_constant_rate_pair_within_a_twentieth_of_a_frame(tmp_path):
    scene = render_pair(tmp_path, seed=2)
    tracks = [one_object(track(v.path, cache=False)) for v in scene.videos]
    result = camsync.synchronize(*tracks, seed=0)
    assert result.reliable
    assert abs(result.offset_seconds - scene.offset()) * 25.0 < 0.05
    # Constant rates: clock frames are the files' frames, so beta is the frame mapping too.
    assert abs(result.beta - (scene.offset() * 25.0 + 0.0)) < 0.05
    assert abs(result.rho - 25.0 / 30.0) < 1e-4


def test_rotation_metadata_is_applied(tmp_path):
    camera = VideoCamera("turned", 320, 240, 30.0, rotation=90)
    scene = render_scene(tmp_path, [camera], duration=4.0, seed=3)
    info = probe(scene.videos[0].path)
    assert (info.rotation, info.width, info.height) == (90, 320, 240)
    tracks = track(scene.videos[0].path, cache=False)
    assert np.median(_errors(tracks, scene.videos[0])) < 0.1


def test_a_mask_hides_its_region(tmp_path, pair):
    video = pair.videos[0]
    mask = np.full((360, 640), 255, np.uint8)
    path = tmp_path / "mask.png"
    cv2.imwrite(str(path), mask)
    with pytest.raises(VideoError, match="no moving object"):
        track(video.path, mask=path, cache=False)
    cv2.imwrite(str(path), mask[:100])
    with pytest.raises(ValueError, match="mask is 640x100 px but the video displays 640x360"):
        track(video.path, mask=path, cache=False)


def test_the_cache_skips_decoding_on_a_second_run(tmp_path, pair, monkeypatch):
    video = pair.videos[0]
    first = track(video.path, cache=tmp_path)
    from camsync.video import tracking

    def fail(*args, **kwargs):
        raise AssertionError("decoded again")

    monkeypatch.setattr(tracking, "frames", fail)
    second = track(video.path, cache=tmp_path)
    assert all(np.array_equal(a, b) for a, b in zip(first.tracks, second.tracks))
    assert all(np.array_equal(a, b) for a, b in zip(first.times, second.times)) and second.fps == first.fps
    with pytest.raises(AssertionError, match="decoded again"):
        track(video.path, cache=tmp_path, tracker=TrackerSettings(min_length=12))


def test_crossing_objects_never_swap_tracks():
    """Two points cross at the same place and time: every track holds one point's samples only."""
    tracker = Tracker(TrackerSettings(min_length=3))
    t = np.arange(60) / 30.0
    first = np.column_stack([100 + 120 * t, 100 + 60 * t])
    second = np.column_stack([100 + 120 * t, 160 - 60 * t])
    for k in range(60):
        tracker.update(k, t[k], np.array([first[k], second[k]]))
    tracks = tracker.finish()
    assert len(tracks) >= 2
    for frames_, _, points in tracks:
        rows = frames_.astype(int)
        on_first = np.allclose(points, first[rows])
        on_second = np.allclose(points, second[rows])
        assert on_first != on_second


def test_timed_csv_round_trip(tmp_path, tracked):
    path = tmp_path / "tracks.csv"
    write_tracks(tracked[1], path, "csv")
    assert path.read_text().splitlines()[0] == "frame,time,x,y,track"
    back = read_tracks(path)
    assert back.timed and np.allclose(back.sample_times, tracked[1].sample_times, atol=1e-9)
    assert np.allclose(np.concatenate(back.tracks), np.concatenate(tracked[1].tracks), atol=1e-6)


def test_csv_columns_by_header(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("x,y,frame,time\n1,2,0,0.0\n2,3,1,0.04\n")
    tracks = read_tracks(path)
    assert tracks.tracks[0].tolist() == [[0, 1, 2], [1, 2, 3]] and tracks.times[0].tolist() == [0.0, 0.04]
    path.write_text("frame,time,x,y\n0,0.5,1,2\n1,0.4,2,3\n")
    with pytest.raises(ValueError, match=r"t.csv:3: times must increase"):
        read_tracks(path)
    path.write_text("frame,seconds,x,y\n0,0.5,1,2\n")
    with pytest.raises(ValueError, match=r"t.csv:1: header"):
        read_tracks(path)


def test_variable_frame_rate_trajectories_synchronize_like_constant_ones():
    """One scene sampled at jittered times with dropped frames: the offset in seconds as accurate
    as from regular sampling (no video)."""
    scene = camsync.synthetic.make_scene(1200, beta=0.0, seed=5, outlier_ratio=0.0, noise=0.3)
    rng = np.random.default_rng(5)
    frames2 = np.cumsum(np.clip(1 + 0.15 * rng.standard_normal(1100), 0.6, 1.6))
    frames2 = frames2[rng.random(len(frames2)) > 0.04]
    regular = scene.cam2.tracks[0]
    # Camera 2's point at its real sample times, from the dense regular samples.
    points = np.column_stack([np.interp(frames2, regular[:, 0], regular[:, c]) for c in (1, 2)])
    offset = 0.8  # camera 2's clock reads 0.8 s more
    cam1 = Tracks(scene.cam1.tracks[0], times=[scene.cam1.tracks[0][:, 0] / 30.0], fps=30.0)
    cam2 = Tracks(np.column_stack([np.arange(len(frames2)), points]), times=[frames2 / 30.0 + offset], fps=30.0)
    result = camsync.synchronize(cam1, cam2, seed=0)
    assert result.timed and result.reliable
    assert abs(result.offset_seconds - offset) * 30 < 0.1


def test_not_a_video(tmp_path):
    path = tmp_path / "notes.mp4"
    path.write_text("no video here\n")
    with pytest.raises(VideoError, match=r"notes.mp4: not a readable video"):
        probe(path)
    result = CliRunner().invoke(main, ["sync", str(path), str(path)])
    assert result.exit_code == 1 and result.output.count("\n") == 1 and "notes.mp4" in result.output


def test_truncated_video(tmp_path, pair):
    data = pair.videos[0].path.read_bytes()
    path = tmp_path / "cut.mp4"
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="cut.mp4"):
        track(path, cache=False)


def test_a_video_without_motion(tmp_path):
    path = tmp_path / "still.mp4"
    scene = render_scene(tmp_path, [VideoCamera("still", 320, 180, 30.0)], duration=2.0, speed=0.0, seed=4)
    scene.videos[0].path.rename(path)
    with pytest.raises(VideoError, match="still.mp4: no moving object tracked"):
        track(path, cache=False)
    result = CliRunner().invoke(main, ["track", str(path), "--no-cache"])
    assert result.exit_code == 1 and "no moving object tracked" in result.output


@pytest.mark.slow
def test_track_and_sync_commands(tmp_path, pair):
    out = tmp_path / "cam2.csv"
    cache = str(tmp_path / "cache")
    result = CliRunner().invoke(main, ["track", str(pair.videos[1].path), "-o", str(out), "--report",
                                       str(tmp_path / "report"), "--cache", cache])
    assert result.exit_code == 0, result.output
    assert read_tracks(out).timed and (tmp_path / "report" / "report.html").is_file()
    assert (tmp_path / "report" / "tracks.png").is_file()
    # The tracker's flags reach the tracker: no track lasts 100 000 samples.
    strict = CliRunner().invoke(main, ["track", str(pair.videos[1].path), "-o", str(tmp_path / "none.csv"),
                                       "--min-length", "100000", "--cache", cache])
    assert strict.exit_code == 1 and "no moving object tracked" in strict.output
    mapping = tmp_path / "mapping.csv"
    result = CliRunner().invoke(main, ["sync", *(str(v.path) for v in pair.videos), "--json", "-", "-q",
                                       "--cache", cache, "--mapping", str(mapping)])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["time_source"] == "timestamps"
    assert abs(data["offset_seconds"] - pair.offset()) * 25 < 0.1 and abs(data["rate"] - 1) < 2e-4
    # The phone's own frame at each of camera 1's instants: the nearest of its variable intervals.
    table = np.genfromtxt(mapping, delimiter=",", names=True)
    times2 = camsync.video.presentation_times(pair.videos[1].path)
    inside = table["inside2"] == 1
    gaps = np.abs(times2[table["index2"][inside].astype(int)] - table["time2"][inside])
    assert gaps.max() <= 0.5 * np.diff(times2).max() + 1e-6
    assert inside.sum() < len(table) or table["time2"].min() >= times2[0]


@pytest.mark.slow
def test_video_demo(tmp_path):
    result = CliRunner().invoke(main, ["demo", "--video", "--seed", "1", "--out", str(tmp_path / "demo")])
    assert result.exit_code == 0, result.output
    assert "truth   offset" in result.output and "reliable yes" in result.output
    kept = sorted(p.name for p in (tmp_path / "demo").iterdir())
    assert kept == ["cam1.mp4", "cam2.mov"] and "try next:" in result.output
    sync = next(line.strip() for line in result.output.splitlines() if line.strip().startswith("camsync sync"))
    again = CliRunner().invoke(main, shlex.split(sync)[1:] + ["-q", "--no-cache"])
    assert again.exit_code == 0, again.output
    assert CliRunner().invoke(main, ["demo", "--out", str(tmp_path / "x")]).exit_code == 2  # --out needs --video


@pytest.mark.slow
def test_network_of_videos(tmp_path):
    """Three cameras (one phone-like) from a configuration listing videos: one timeline whose
    offsets in seconds match the truth."""
    cameras = [VideoCamera("a", 480, 270, 30.0, start=0.4), VideoCamera("b", 480, 270, 25.0, start=0.0),
               VideoCamera("c", 480, 270, 30.0, start=1.1, variable=True)]
    scene = render_scene(tmp_path, cameras, duration=15.0, seed=6, speed=2.5)
    config = tmp_path / "cameras.yaml"
    config.write_text("cameras:\n" + "".join(f"  - {{name: {c.name}, video: {c.name}.mp4}}\n" for c in cameras))
    out = tmp_path / "timeline.json"
    result = CliRunner().invoke(main, ["network", str(config), "--json", str(out), "--workers", "1", "-q",
                                       "--cache", str(tmp_path / "cache")])
    assert result.exit_code == 0, result.output
    pairs = {(p["a"], p["b"]): p for p in json.loads(out.read_text())["pairs"]}
    for (a, b), p in pairs.items():
        assert p["time_source"] == "timestamps" and p["reliable"]
        assert abs(p["offset_seconds"] - scene.offset(a, b)) * cameras[b].fps < 0.1


def test_config_needs_one_source(tmp_path):
    config = tmp_path / "cameras.yaml"
    config.write_text("cameras:\n  - {video: a.mp4, detections: a.txt}\n  - {video: b.mp4}\n")
    result = CliRunner().invoke(main, ["network", str(config)])
    assert result.exit_code == 1 and "camera 0: give exactly one of 'detections'" in result.output


def test_a_csv_header_is_read_by_its_names_never_by_position(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("frame,track,x,y\n0,3,10.5,20.5\n1,3,11.5,21.5\n")
    tracks = read_tracks(path)
    assert tracks.tracks[0].tolist() == [[0, 10.5, 20.5], [1, 11.5, 21.5]]
    path.write_text("id,u,v\n0,10.5,20.5\n")
    with pytest.raises(ValueError, match=r"t.csv:1: header 'id,u,v'"):
        read_tracks(path)


def test_timed_tracks_of_single_samples_need_a_frame_rate():
    one = Tracks([np.array([[0, 1.0, 2.0]])], times=[[0.0]])
    with pytest.raises(ValueError, match="one sample per track: give the frame rate"):
        camsync.synchronize(one, one)


def _first_instant(clip, original) -> float:
    """The time of the original's frame that the clip's first frame shows (nearest in pixels)."""
    first = next(frames(clip)).luma.astype(float)
    return min(frames(original), key=lambda f: np.mean((f.luma.astype(float) - first) ** 2)).time


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="ffmpeg is not installed")
def test_ffmpeg_cuts_start_both_clips_at_the_same_instant(tmp_path, pair):
    """Both clips cut by the printed commands start within one frame period of the same instant:
    each cut's first frame is found among its original's frames by its pixels."""
    paths = [str(v.path) for v in pair.videos]
    result = CliRunner().invoke(main, ["sync", *paths, "--no-cache", "--quiet", "--ffmpeg", str(tmp_path / "clips")])
    assert result.exit_code == 0, result.output
    commands = [line for line in result.output.splitlines() if line.startswith("ffmpeg ")]
    assert len(commands) == 2
    for command in commands:
        subprocess.run(shlex.split(command), check=True, timeout=120)
    starts = [_first_instant(tmp_path / "clips" / f"{v.path.stem}.synced.mp4", v.path) for v in pair.videos]
    # Camera 2's clock reads t1 + offset at camera 1's t1.
    assert abs(starts[1] - (starts[0] + pair.offset())) <= 1 / 25 + 1e-3
    # The clips keep their frames' own timestamps (the phone's variable intervals are not re-timed):
    # synchronized again, they start at the same instant.
    clips = [track(tmp_path / "clips" / f"{v.path.stem}.synced.mp4", cache=False) for v in pair.videos]
    again = camsync.synchronize(*clips, seed=0)
    assert again.reliable and abs(again.offset_seconds) < 0.1 / 25, again  # a tenth of a frame


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="ffmpeg is not installed")
def test_network_ffmpeg_cuts_every_video_to_the_common_interval(tmp_path, pair):
    config = tmp_path / "net.yaml"
    config.write_text("cameras:\n" + "".join(f"  - {{name: {v.path.stem}, video: {v.path}}}\n" for v in pair.videos))
    result = CliRunner().invoke(main, ["network", str(config), "--workers", "1", "--no-cache", "--quiet",
                                       "--ffmpeg", str(tmp_path / "clips")])
    assert result.exit_code == 0, result.output
    commands = [line for line in result.output.splitlines() if line.startswith("ffmpeg ")]
    assert len(commands) == 2 and all(f"{v.path.stem}.synced.mp4" in c for v, c in zip(pair.videos, commands))
    for command in commands:
        subprocess.run(shlex.split(command), check=True, timeout=120)
    starts = [_first_instant(tmp_path / "clips" / f"{v.path.stem}.synced.mp4", v.path) for v in pair.videos]
    assert abs(starts[1] - (starts[0] + pair.offset())) <= 1 / 25 + 1e-3


@pytest.mark.slow
def test_a_calibration_of_another_size_is_scaled_or_refused_naming_both(tmp_path, pair):
    paths = [str(v.path) for v in pair.videos]
    K = [[1200.0, 0, 639.5], [0, 1200.0, 359.5], [0, 0, 1]]  # for 1280x720: the 640x360 videos at twice the size
    scaled, other = tmp_path / "hd.json", tmp_path / "four_thirds.json"
    scaled.write_text(json.dumps({"K-matrix": K, "resolution": [1280, 720]}))
    other.write_text(json.dumps({"K-matrix": K, "resolution": [1280, 960]}))
    run = CliRunner().invoke(main, ["sync", *paths, "--calib1", str(scaled), "--calib2", str(scaled), "--json", "-",
                                    "--no-cache", "-q"])
    assert run.exit_code == 0, run.output
    assert abs(json.loads(run.output)["offset_seconds"] - pair.offset()) * 25 < 0.1
    refused = CliRunner().invoke(main, ["sync", *paths, "--calib1", str(other), "--no-cache", "-q"])
    assert refused.exit_code == 1 and "calibrated for 1280x960, but the video" in refused.output
    assert "is 640x360" in refused.output and len(refused.output.strip().splitlines()) == 1
