"""Videos tracked as jobs on worker processes: the same runs as in this process, errors that
cross processes whole, and a network's videos tracked through its configuration at once."""

import pickle

import numpy as np
import pytest

from camsync.formats.track_files import TrackFileError
from camsync.network.config import read_config
from camsync.synthetic import render_pair
from camsync.validate import MissingFile
from camsync.video import VideoError, run_tracking
from camsync.video.chunks import OVERLAP, plan_chunks, stitched
from camsync.video.decode import VideoInfo
from camsync.video.jobs import TrackJob, track_all


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    return render_pair(tmp_path_factory.mktemp("jobs"), seed=4, duration=4.0)


def test_videos_tracked_on_two_workers_match_those_tracked_here(pair):
    jobs = [TrackJob(str(v.path), cache=False) for v in pair.videos]
    done = []
    runs = track_all(jobs, workers=2, progress=lambda k, n: done.append((k, n)))
    for video, run in zip(pair.videos, runs):
        here = run_tracking(video.path, cache=False)
        assert run.info == here.info and len(run.tracks) == len(here.tracks)
        assert all(np.array_equal(a, b) for a, b in zip(run.tracks, here.tracks))
    assert done[-1] == (2, 2)


def test_a_workers_input_error_arrives_whole(tmp_path, pair):
    for error in (VideoError("a.mp4", "no video stream"), MissingFile(tmp_path / "gone.txt"),
                  TrackFileError("t.csv", 3, "expected 3 columns")):
        back = pickle.loads(pickle.dumps(error))
        assert type(back) is type(error) and str(back) == str(error)
    with pytest.raises(MissingFile, match="missing.mp4: no such file"):
        track_all([TrackJob(str(tmp_path / "missing.mp4")), TrackJob(str(pair.videos[0].path))], workers=2)


def test_a_networks_videos_are_tracked_as_one_batch(tmp_path, pair):
    config = tmp_path / "net.yaml"
    config.write_text("cameras:\n" + "".join(f"  - {{video: {v.path}}}\n" for v in pair.videos))
    batches = []

    def track_videos(jobs):
        batches.append([job.path for job in jobs])
        return [run.require_tracks() for run in track_all(jobs, workers=1)]

    cfg = read_config(config, track_videos)
    assert batches == [[str(v.path) for v in pair.videos]] and len(cfg.tracks) == 2


def test_chunks_cover_the_video_and_overlap_where_they_are_cut():
    plan = plan_chunks(2.0, 200.0, 60.0)
    assert plan.spans[0][0] == 2.0 and plan.spans[-1][1] == 200.0
    for (start, end), (after, _), cut in zip(plan.spans, plan.spans[1:], plan.cuts):
        assert end - after == pytest.approx(OVERLAP) and cut == pytest.approx((after + end) / 2)
    assert plan_chunks(0.0, 90.0, 60.0).spans == [(0.0, 90.0)]  # up to 1.5 chunks: whole
    assert plan_chunks(0.0, 1000.0, None).spans == [(0.0, 1000.0)]


def _run(tracks, frame_times):
    from camsync.tracks.container import Tracks
    from camsync.video.run import TrackingRun

    info = VideoInfo("v.mp4", 10.0, len(frame_times), 64, 48, len(frame_times) / 10.0, 0, False, "h264", 0.0)
    rows = [np.column_stack([frames, np.full(len(frames), x), np.arange(len(frames), dtype=float)])
            for frames, x in tracks]
    return TrackingRun(info, Tracks(rows, "v.mp4", [r[:, 0] / 10.0 for r in rows], 10.0), frame_times,
                       np.ones(len(frame_times), int))


def test_tracks_are_stitched_where_two_chunks_saw_the_same_samples():
    frames = np.arange(100.0)
    # Chunk 1 (frames 0-69) and chunk 2 (frames 40-99), cut at frame 55: an object seen through
    # the cut, and one that only chunk 2 saw, whose samples chunk 1 never had.
    one = _run([(frames[:70], 5.0)], frames[:70] / 10.0)
    shifted = np.column_stack([frames[40:], np.full(60, 5.0), np.arange(40.0, 100.0)])
    two = _run([(frames[40:], 5.0), (frames[60:], 30.0)], frames[40:] / 10.0)
    two.tracks.tracks[0] = shifted  # the same samples as chunk 1 where both saw them
    run = stitched([one, two], [5.5])
    assert np.array_equal(run.frame_times, frames / 10.0) and len(run.detections) == 100
    assert len(run.tracks) == 2
    assert np.array_equal(run.tracks.tracks[0][:, 0], frames) and np.array_equal(run.tracks.times[0], frames / 10.0)
    assert np.array_equal(run.tracks.tracks[1][:, 0], frames[60:])


@pytest.mark.slow
def test_a_long_video_tracked_in_chunks_on_two_workers_matches_it_tracked_whole(tmp_path):
    from click.testing import CliRunner

    from camsync.cli import main
    from camsync.formats.track_files import read_tracks

    video = render_pair(tmp_path, seed=4, duration=14.0).videos[0]
    whole = run_tracking(video.path, cache=False)
    (chunked,) = track_all([TrackJob(str(video.path), cache=False)], workers=2, chunk=4.0)  # 4 chunks
    assert np.array_equal(chunked.frame_times, whole.frame_times)
    assert len(chunked.tracks) == len(whole.tracks)
    for a, b in zip(whole.tracks, chunked.tracks):
        assert np.array_equal(a[:, 0], b[:, 0]) and np.abs(a[:, 1:] - b[:, 1:]).max() < 0.05
    # camsync track in chunks writes the tracks of the whole run.
    out = tmp_path / "chunked.csv"
    run = CliRunner().invoke(main, ["track", str(video.path), "-o", str(out), "--chunk", "4", "--workers", "2",
                                    "--no-cache", "-q"])
    assert run.exit_code == 0, run.output
    written = read_tracks(out)
    assert len(written) == len(whole.tracks)
    for a, b in zip(whole.tracks, written):
        assert np.array_equal(a[:, 0], b[:, 0]) and np.abs(a[:, 1:] - b[:, 1:]).max() < 0.05


@pytest.mark.slow
def test_a_moving_cameras_video_is_tracked_whole_not_stitched(tmp_path):
    # Each chunk of a moving camera has a reference view of its own: no stitch can join them.
    from camsync.synthetic.world import CameraPath

    video = render_pair(tmp_path, seed=1, duration=14.0, motion=(CameraPath(pan=15, zoom=1.3, tremor=0.2), None)).videos[0]
    whole = run_tracking(video.path, cache=False)
    (chunked,) = track_all([TrackJob(str(video.path), cache=False)], workers=2, chunk=4.0)
    assert whole.motion.moving and chunked.motion.moving
    assert len(chunked.tracks) == len(whole.tracks)
    assert all(np.array_equal(a, b) for a, b in zip(whole.tracks, chunked.tracks))
    assert np.array_equal(chunked.frame_times, whole.frame_times)
