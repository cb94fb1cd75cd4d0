"""Reports: the HTML parses, and every image it references exists and is a real PNG."""

from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import camsync
from camsync.cli import main
from camsync.formats import drone
from camsync.formats.track_files import write_tracks
from camsync.report.network import write_network_report
from camsync.report.pair import write_sync_report
from camsync.synthetic import make_network, make_scene


class Images(HTMLParser):
    def __init__(self):
        super().__init__()
        self.sources, self.text = [], []

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.sources.append(dict(attrs)["src"])

    def handle_data(self, data):
        self.text.append(data)


def check_report(path: Path, expected: set[str]) -> str:
    parser = Images()
    parser.feed(path.read_text())
    parser.close()
    assert expected <= set(parser.sources), parser.sources
    for source in parser.sources:
        image = path.parent / source
        data = image.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000, source
        width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
        assert width >= 400 and height >= 300, (source, width, height)
    return " ".join(parser.text)


@pytest.mark.slow
def test_sync_report_of_the_demo_scene_through_the_cli(tmp_path):
    scene = make_scene(800, beta=-21.5, seed=3)
    write_tracks(scene.cam1, tmp_path / "a.txt")
    write_tracks(scene.cam2, tmp_path / "b.txt")
    result = CliRunner().invoke(main, ["sync", str(tmp_path / "a.txt"), str(tmp_path / "b.txt"), "--fps1", "30",
                                       "--fps2", "30", "--report", str(tmp_path / "report"), "--quiet"])
    assert result.exit_code == 0, result.output
    text = check_report(tmp_path / "report" / "report.html", {"trajectories.png", "search.png", "residuals.png",
                                                                 "optimum.png", "local_shift.png", "before_after.png"})
    assert "beta" in text and "reliable" in text and "yes" in text and "Not reliable" not in text
    # Where it came from: both files with their hashes, the command, the seed.
    assert "Where it came from" in text and text.count("sha256") == 2
    assert "camsync sync" in text and "--report" in text and "run time" in text


@pytest.mark.slow
def test_an_unreliable_report_says_so_first(tmp_path):
    scene = make_scene(600, beta=4.0, seed=5)
    other = make_scene(600, beta=4.0, seed=6)  # an unrelated second camera
    r = camsync.synchronize(scene.cam1, other.cam2, rho=1.0, seed=0)
    assert not r.reliable
    html = write_sync_report(tmp_path, r).read_text()
    banner = html.index("Not reliable.")
    assert banner < html.index("<table>") and all(reason in html for reason in r.reasons)


@pytest.mark.slow
def test_iterative_report_shows_the_trace(tmp_path):
    scene = make_scene(600, beta=6.0, seed=4)
    r = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, method="iterative", seed=1)
    check_report(write_sync_report(tmp_path, r), {"trace.png", "trajectories.png"})


@pytest.mark.slow
def test_homography_report(tmp_path):
    scene = make_scene(600, model="H", beta=-9.0, seed=4)
    r = camsync.synchronize(scene.cam1, scene.cam2, model="H", rho=1.0, seed=1)
    check_report(write_sync_report(tmp_path, r), {"trajectories.png"})


def test_network_report(tmp_path):
    scene = make_network(3, 500, seed=2)
    net = camsync.synchronize_network(scene.cams, fps=scene.fps, workers=1)
    text = check_report(write_network_report(tmp_path, net, scene.cams), {"timeline.png", "graph.png"})
    assert "pair 0-1" in text


@pytest.mark.slow
@pytest.mark.skipif(drone.data_root() is None, reason="drone data not found (set CAMSYNC_DATA)")
def test_sync_report_of_a_dataset4_pair(tmp_path):
    ds = drone.load("dataset4")
    r = camsync.synchronize(ds.tracks[4], ds.tracks[6], camera1=ds.cameras[4], camera2=ds.cameras[6], seed=1)
    path = write_sync_report(tmp_path, r)
    assert np.isfinite(r.beta)
    check_report(path, {"trajectories.png", "search.png", "residuals.png"})


@pytest.mark.slow
def test_network_report_with_a_trajectory_log(tmp_path):
    from camsync.synthetic import make_logged_cameras

    scenes = make_logged_cameras([30.0, 45.0], 1200, seed=8, outlier_ratio=0.05)
    net = camsync.synchronize_network([s.tracks for s in scenes], fps=[30.0, 30.0], workers=1,
                                      trajectories=[scenes[0].trajectory], trajectory_names=["log"])
    assert net.reliable.all() and net.is_trajectory(2)
    text = check_report(write_network_report(tmp_path, net, [s.tracks for s in scenes],
                                             trajectories=[scenes[0].trajectory]), {"timeline.png", "graph.png"})
    assert "log (trajectory)" in text and "offset" in text and "Not reliable" not in text
