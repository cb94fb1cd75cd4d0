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
