"""No command loses an input: outputs that would replace one are refused before any work, every
output appears whole (atomically), exports keep off files they do not own, and hostile files cost
bounded work."""

import os

import numpy as np
import pytest
from click.testing import CliRunner

from camsync.cli import EXIT_USAGE, main
from camsync.formats.track_files import write_tracks
from camsync.network.config import read_config
from camsync.outputs import atomic_open, unique_stems
from camsync.synthetic import make_scene
from camsync.tracks.container import Tracks
from camsync.video import cache
from camsync.video.cut import common_cuts


@pytest.fixture(scope="module")
def scene():
    return make_scene(600, beta=5.3, seed=4)


@pytest.fixture()
def files(tmp_path, scene):
    paths = tmp_path / "g1.txt", tmp_path / "g2.txt"
    for tracks, path in zip((scene.cam1, scene.cam2), paths):
        write_tracks(tracks, path, "text")
    return paths


def _unchanged(path, before: bytes):
    return path.read_bytes() == before


@pytest.mark.parametrize("option", ["--json", "--mapping", "--export-opencv"])
def test_sync_refuses_an_output_that_is_one_of_its_inputs_before_any_work(files, option):
    g1, g2 = files
    before = g1.read_bytes()
    result = CliRunner().invoke(main, ["sync", str(g1), str(g2), "-q", option, str(g1)])
    assert result.exit_code == EXIT_USAGE, result.output
    assert "would be overwritten" in result.output and str(g1) in result.output
    assert _unchanged(g1, before)


def test_an_output_named_by_another_path_to_the_input_is_refused(files, tmp_path):
    g1, g2 = files
    result = CliRunner().invoke(main, ["sync", str(g1), str(g2), "-q", "--json",
                                       str(tmp_path / "sub" / ".." / g1.name)])
    assert result.exit_code == EXIT_USAGE
    os.link(g2, tmp_path / "hard.txt")
    result = CliRunner().invoke(main, ["sync", str(g1), str(g2), "-q", "--json", str(tmp_path / "hard.txt")])
    assert result.exit_code == EXIT_USAGE


def test_track_refuses_to_write_its_tracks_over_the_video(tmp_path):
    video = tmp_path / "a.mp4"
    video.write_bytes(b"not really a video")
    result = CliRunner().invoke(main, ["track", str(video), "-o", str(video)])
    assert result.exit_code == EXIT_USAGE and "would be overwritten" in result.output
    assert video.read_bytes() == b"not really a video"


def test_convert_refuses_its_source_as_target(files):
    g1, _ = files
    before = g1.read_bytes()
    result = CliRunner().invoke(main, ["convert", str(g1), str(g1)])
    assert result.exit_code == EXIT_USAGE and _unchanged(g1, before)


def test_a_report_folder_that_holds_an_input_named_as_a_report_file_is_refused(files, tmp_path):
    g1, g2 = files
    inside = tmp_path / "report.html"
    inside.write_bytes(g2.read_bytes())
    result = CliRunner().invoke(main, ["sync", str(g1), str(inside), "-q", "--report", str(tmp_path)])
    assert result.exit_code == EXIT_USAGE and "report.html" in result.output


def test_network_refuses_a_json_over_a_file_its_configuration_names(files, tmp_path):
    g1, g2 = files
    config = tmp_path / "net.yaml"
    config.write_text(f"cameras:\n  - {{detections: {g1.name}}}\n  - {{detections: {g2.name}}}\n")
    before = g2.read_bytes()
    result = CliRunner().invoke(main, ["network", str(config), "-q", "--json", str(g2)])
    assert result.exit_code == EXIT_USAGE and "camera 1's detections" in result.output
    assert _unchanged(g2, before)
    result = CliRunner().invoke(main, ["network", str(config), "-q", "--json", str(config)])
    assert result.exit_code == EXIT_USAGE and "configuration" in result.output


def test_an_interrupted_write_leaves_the_old_file_and_no_partial_one(tmp_path):
    path = tmp_path / "out.json"
    path.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_open(path) as f:
            f.write("new, half")
            raise RuntimeError("interrupted")
    assert path.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]
    with atomic_open(path) as f:
        f.write("new")
    assert path.read_text() == "new" and sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]


def test_cut_names_stay_unique_when_two_cameras_share_a_file_name(tmp_path):
    assert unique_stems(["left/GOPR0001.MP4", "right/GOPR0001.MP4", "other.mp4"]) == [
        "left_GOPR0001", "right_GOPR0001", "other"]
    assert unique_stems(["a/x/c.mp4", "b/x/c.mp4"]) == ["a_x_c", "b_x_c"]
    assert unique_stems(["c.mp4", "c.mov"]) == ["c-1", "c-2"]

    class Info:
        start_time, duration = 0.0, 10.0

    cuts = common_cuts([("left/GOPR0001.MP4", Info()), ("right/GOPR0001.MP4", Info())], [(1.0, 0.0), (1.0, 1.0)],
                       tmp_path / "clips")
    assert [c.output.name for c in cuts] == ["left_GOPR0001.synced.mp4", "right_GOPR0001.synced.mp4"]
    assert all("-nostdin" in c.command() for c in cuts)


def test_colmap_export_refuses_a_folder_with_another_model_and_rewrites_its_own(tmp_path, scene):
    from camsync import synchronize
    from camsync.formats.export import write_colmap
    from camsync.geometry.camera import Camera

    K = scene.K
    result = synchronize(scene.cam1, scene.cam2, seed=1, rho=1.0, camera1=Camera(K), camera2=Camera(K))
    model = tmp_path / "sparse"
    model.mkdir()
    (model / "points3D.txt").write_text("# 3D point list\n1 0 0 0 255 255 255 0.1 1 1\n")
    with pytest.raises(ValueError, match="holds a COLMAP model"):
        write_colmap(result, model)
    assert "255 255 255" in (model / "points3D.txt").read_text()
    ours = tmp_path / "ours"
    write_colmap(result, ours)
    write_colmap(result, ours)  # a folder of its own export is rewritten
    write_colmap(result, model, force=True)
    assert "255" not in (model / "points3D.txt").read_text()


@pytest.mark.parametrize("damage", [b"", b"PK\x03\x04 truncated"])
def test_a_damaged_cache_entry_is_recomputed_not_fatal(tmp_path, damage):
    (tmp_path / "entry.npz").write_bytes(damage)
    assert cache.load(tmp_path, "entry", info=None) is None


def test_convert_refuses_a_twoview_file_of_mostly_empty_lines(tmp_path):
    tracks = Tracks(np.array([[1.7e12, 10.0, 20.0], [1.7e12 + 1, 11.0, 21.0]]), "ms")
    with pytest.raises(ValueError, match="use csv"):
        write_tracks(tracks, tmp_path / "t.txt", "twoview")
    assert not list(tmp_path.iterdir())


def test_yaml_aliases_that_expand_without_bound_are_refused_in_one_line(tmp_path):
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{k}: &a{k} [*a{k - 1}, *a{k - 1}, *a{k - 1}, *a{k - 1}, *a{k - 1}, *a{k - 1}, *a{k - 1}, "
              f"*a{k - 1}, *a{k - 1}, *a{k - 1}]" for k in range(1, 9)]
    path = tmp_path / "bomb.yaml"
    path.write_text("\n".join(lines) + "\ncameras: *a8\n")
    with pytest.raises(ValueError, match=r"bomb.yaml: its YAML aliases expand to more than"):
        read_config(path)


def test_json_nested_deeply_is_a_one_line_error(tmp_path):
    path = tmp_path / "deep.json"
    path.write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(ValueError, match="deep.json: nested too deeply"):
        read_config(path)


def test_an_unwritable_cache_folder_is_a_usage_error_before_any_tracking(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("a file, not a folder")
    video = tmp_path / "a.mp4"
    video.write_bytes(b"never decoded")
    result = CliRunner().invoke(main, ["track", str(video), "--cache", str(blocker / "cache")])
    assert result.exit_code == EXIT_USAGE and "cannot be made" in result.output


def test_a_device_or_a_text_file_is_named_for_what_it_is(tmp_path, files):
    _, g2 = files
    result = CliRunner().invoke(main, ["sync", "/dev/null", str(g2), "-q"])
    assert result.exit_code == EXIT_USAGE and "not a regular file" in result.output
    readme = tmp_path / "README.md"
    readme.write_text("# camsync\n\nSome words about it.\nMore words.\n")
    result = CliRunner().invoke(main, ["sync", str(readme), str(g2), "-q"])
    assert result.exit_code == 1 and "not a track file" in result.output
