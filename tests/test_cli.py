"""The command line end to end, and the track file formats."""

import json
import subprocess
import sys

import numpy as np
import pytest
from click.testing import CliRunner

from camsync.cli import main
from camsync.formats.track_files import read_tracks, write_tracks
from camsync.synthetic import make_scene


@pytest.fixture(scope="module")
def scene():
    return make_scene(800, beta=7.4, seed=21)


@pytest.mark.parametrize("fmt", ["text", "csv", "twoview"])
def test_formats_round_trip(tmp_path, scene, fmt):
    path = tmp_path / f"cam.{'csv' if fmt == 'csv' else 'txt'}"
    write_tracks(scene.cam1, path, fmt)
    back = read_tracks(path)
    assert len(back) == 1
    assert np.allclose(back.tracks[0], scene.cam1.tracks[0], atol=1e-5)


def test_text_format_drops_invisible_rows_and_reads_a_header(tmp_path):
    path = tmp_path / "cam.txt"
    path.write_text(" frame no.   x   y\n1.0 0 0\n2.0 10.5 20.5\n3.0 11.5 21.5\n")
    assert read_tracks(path).tracks[0].tolist() == [[2.0, 10.5, 20.5], [3.0, 11.5, 21.5]]


def test_a_header_is_read_by_name_never_by_position(tmp_path):
    path = tmp_path / "cam.csv"
    path.write_text("frame,track,x,y\n0,7,10,20\n1,7,11,21\n0,3,50,60\n")
    tracks = read_tracks(path)
    assert [t.tolist() for t in tracks] == [[[0, 50, 60]], [[0, 10, 20], [1, 11, 21]]]
    path.write_text("f,object,u,v\n0,1,10,20\n")
    with pytest.raises(ValueError, match=r"cam.csv:1: header 'f,object,u,v': unknown column\(s\) f, object, u, v"):
        read_tracks(path)
    mapped = read_tracks(path, columns={"frame": "f", "track": "object", "x": "u", "y": "v"})
    assert mapped.tracks[0].tolist() == [[0, 10, 20]]


def test_mot_challenge_boxes_give_their_centre_or_bottom_centre(tmp_path):
    path = tmp_path / "gt.txt"  # MOT17 ground truth: no header, 9 columns
    path.write_text("1,1,100,200,20,40,1,1,1.0\n2,1,102,201,20,40,1,1,1.0\n1,2,300,50,10,10,1,1,0.5\n")
    tracks = read_tracks(path)
    assert tracks.tracks[0].tolist() == [[1, 110, 220], [2, 112, 221]] and tracks.tracks[1].tolist() == [[1, 305, 55]]
    assert read_tracks(path, box_point="bottom").tracks[0].tolist() == [[1, 110, 240], [2, 112, 241]]
    named = tmp_path / "det.csv"  # a header with MOT's names, world x y z ignored
    named.write_text("frame,id,bb_left,bb_top,bb_width,bb_height,conf,x,y,z\n5,9,10,10,4,6,0.9,-1,-1,-1\n")
    assert read_tracks(named).tracks[0].tolist() == [[5, 12, 13]]
    result = CliRunner().invoke(main, ["convert", str(path), str(tmp_path / "out.csv"), "--box-point", "bottom"])
    assert result.exit_code == 0, result.output
    assert read_tracks(tmp_path / "out.csv").tracks[0].tolist() == [[1, 110, 240], [2, 112, 241]]
    bad = CliRunner().invoke(main, ["convert", str(path), str(tmp_path / "o.csv"), "--columns", "frame"])
    assert bad.exit_code == 2 and "NAME=COLUMN" in bad.output


def test_csv_with_several_tracks(tmp_path):
    path = tmp_path / "cam.csv"
    path.write_text("frame,x,y,track\n0,1,2,0\n1,2,3,0\n0,5,6,1\n2,7,8,1\n")
    tracks = read_tracks(path)
    assert len(tracks) == 2 and tracks.tracks[1].tolist() == [[0, 5, 6], [2, 7, 8]]


def test_twoview_format_with_several_points(tmp_path):
    path = tmp_path / "cam.txt"
    path.write_text("2 0 1.0 2.0 1 5.0 6.0\n0\n1 1 7.0 8.0\n")
    tracks = read_tracks(path, "twoview")
    assert tracks.tracks[0].tolist() == [[0, 1, 2]] and tracks.tracks[1].tolist() == [[0, 5, 6], [2, 7, 8]]


def write_pair(tmp_path, scene):
    a, b = tmp_path / "cam1.txt", tmp_path / "cam2.txt"
    write_tracks(scene.cam1, a)
    write_tracks(scene.cam2, b)
    return str(a), str(b)


def test_sync_end_to_end_writes_json(tmp_path, scene):
    a, b = write_pair(tmp_path, scene)
    out = tmp_path / "sync.json"
    result = CliRunner().invoke(main, ["sync", a, b, "--fps1", "30", "--fps2", "25", "--rho", "1", "--json", str(out)])
    assert result.exit_code == 0, result.output
    assert "beta" in result.output and "offset" in result.output
    data = json.loads(out.read_text())
    for key in ("beta", "rho", "offset_seconds", "model", "matrix", "inlier_ratio", "reliable", "n_ransac",
                "schema_version"):
        assert key in data
    assert abs(data["beta"] - 7.4) < 0.25
    ref = data["reference"]  # the offset is t2 - t1 at camera 1's inlier centre
    assert ref["frame2"] == pytest.approx(data["rho"] * ref["frame1"] + data["beta"])
    assert ref["time1"] == pytest.approx(ref["frame1"] / 30) and ref["time2"] == pytest.approx(ref["frame2"] / 25)
    assert data["offset_seconds"] == pytest.approx(ref["time2"] - ref["time1"])
    assert np.array(data["matrix"]).shape == (3, 3) and data["reliable"] is True


def test_sync_writes_the_frame_mapping_csv(tmp_path, scene):
    a, b = write_pair(tmp_path, scene)
    out = tmp_path / "mapping.csv"
    result = CliRunner().invoke(main, ["sync", a, b, "--fps1", "30", "--fps2", "25", "--rho", "1", "--mapping",
                                       str(out), "--quiet"])
    assert result.exit_code == 0, result.output
    table = np.genfromtxt(out, delimiter=",", names=True)
    assert table.dtype.names == ("frame1", "time1", "frame2", "time2", "index2", "inside2")
    frames = scene.cam1.frames
    assert table["frame1"][0] == frames.min() and table["frame1"][-1] == frames.max()
    assert np.allclose(np.diff(table["frame1"]), 1.0)
    assert np.allclose(table["frame2"], scene.rho * table["frame1"] + scene.beta, atol=0.25)
    assert np.allclose(table["time1"], table["frame1"] / 30) and np.allclose(table["time2"], table["frame2"] / 25)
    assert np.array_equal(table["index2"], np.round(table["frame2"]))
    first, last = scene.cam2.frame_range  # camera 1's frames whose instant camera 2 did not record
    assert np.array_equal(table["inside2"], (table["frame2"] >= first - 0.5) & (table["frame2"] <= last + 0.5))
    assert 0 < table["inside2"].sum() < len(table)


@pytest.mark.parametrize(
    "content,message",
    [
        ("0 1 2\n1 2 3\n1 3 4\n", "cam2.txt:3: frames must increase"),
        ("0 1 2\n1 nan 3\n", "cam2.txt:2: non-finite value"),
        ("0 1 2\n1 abc 3\n", "cam2.txt:2: not a number"),
        ("0 1 2\n1 2 3 4 5\n", "cam2.txt:2: expected 'frame x y'"),
        ("", "cam2.txt: empty file"),
        ("0 1 2 3 4 5\n", "cam2.txt: unknown track format"),
    ],
)
def test_sync_reports_a_bad_file_in_one_line(tmp_path, scene, content, message):
    a, _ = write_pair(tmp_path, scene)
    bad = tmp_path / "cam2.txt"
    bad.write_text(content)
    result = CliRunner().invoke(main, ["sync", a, str(bad), "--fps1", "30", "--fps2", "30"])
    assert result.exit_code == 1
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in result.output


def test_sync_missing_file_and_usage_errors(tmp_path):
    result = CliRunner().invoke(main, ["sync", str(tmp_path / "nope.txt"), str(tmp_path / "nope.txt"),
                                       "--fps1", "30", "--fps2", "30"])
    assert result.exit_code == 2 and "nope.txt: no such file" in result.output  # a usage mistake
    assert len(result.output.strip().splitlines()) == 1
    assert CliRunner().invoke(main, ["sync", "a.txt"]).exit_code == 2


def test_installed_command_runs_the_demo():
    done = subprocess.run([sys.executable, "-m", "camsync.cli", "demo", "--seed", "4", "--frames", "600"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode in (0, 3), done.stderr
    assert "truth" in done.stdout and "error" in done.stdout
    truth = float(done.stdout.split("truth   beta")[1].split()[0])
    estimate = float(done.stdout.split("\nbeta")[1].split()[0])
    if done.returncode == 0:  # reliable: then it must be right
        assert abs(truth - estimate) < 0.5


def test_convert_between_formats(tmp_path, scene):
    write_tracks(scene.cam1, tmp_path / "cam.txt")
    runner = CliRunner()
    assert runner.invoke(main, ["convert", str(tmp_path / "cam.txt"), str(tmp_path / "cam.csv")]).exit_code == 0
    assert runner.invoke(main, ["convert", str(tmp_path / "cam.csv"), str(tmp_path / "cam.tv"), "--to", "twoview"]).exit_code == 0
    back = read_tracks(tmp_path / "cam.tv", "twoview")
    assert np.allclose(back.tracks[0][:, 1:], scene.cam1.tracks[0][:, 1:], atol=1e-5)
    bad = runner.invoke(main, ["convert", str(tmp_path / "missing.txt"), str(tmp_path / "x.csv")])
    assert bad.exit_code == 2 and "missing.txt: no such file" in bad.output


def test_help_and_version_and_verbose():
    runner = CliRunner()
    for command in ([], ["sync"], ["network"], ["convert"], ["demo"], ["experiments", "drone"], ["experiments", "fig3"]):
        result = runner.invoke(main, command + ["--help"])
        assert result.exit_code == 0 and "Usage" in result.output
    assert runner.invoke(main, ["--version"]).output.startswith("camsync, version")
    assert runner.invoke(main, ["--verbose", "convert", "--help"]).exit_code == 0


@pytest.mark.parametrize("option", [["--seed", "-1"], ["--threshold", "0"], ["--rho", "-2"]])
def test_sync_rejects_bad_numbers_in_one_line(tmp_path, option):
    scene = make_scene(200, beta=3.0, seed=2)
    paths = []
    for k, cam in enumerate((scene.cam1, scene.cam2)):
        paths.append(str(tmp_path / f"cam{k}.txt"))
        np.savetxt(paths[-1], cam.tracks[0], header="frame x y", comments="")
    result = CliRunner().invoke(main, ["sync", *paths, *option])
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert len(result.output.strip().splitlines()) == 1 and "must be" in result.output


def test_json_dash_prints_the_result_to_standard_output(tmp_path):
    scene = make_scene(300, beta=3.0, seed=2)
    paths = []
    for k, cam in enumerate((scene.cam1, scene.cam2)):
        paths.append(str(tmp_path / f"cam{k}.txt"))
        np.savetxt(paths[-1], cam.tracks[0], header="frame x y", comments="")
    result = CliRunner().invoke(main, ["sync", *paths, "--rho", "1", "--json", "-", "--report", str(tmp_path / "r")])
    assert result.exit_code == 0, result.output
    assert abs(json.loads(result.stdout)["beta"] - 3.0) < 0.2  # stdout holds the JSON alone, the report too
    assert "beta" in result.stderr and "report.html" in result.stderr and not (tmp_path / "-").exists()


def test_every_phase_is_logged_on_standard_error_and_quiet_silences_it(tmp_path, scene):
    a, b = write_pair(tmp_path, scene)
    result = CliRunner().invoke(main, ["sync", a, b, "--fps1", "30", "--fps2", "30", "-v"])
    assert result.exit_code == 0, result.output
    for phase in ("prepare: done in", "shift prior: done in", "search: done in", "refine: done in", "assess: done in"):
        assert f"camsync: {phase}" in result.stderr
    assert "camsync: prepare ..." in result.stderr  # -v after the subcommand: the debug lines too
    assert "beta" in result.stdout and "done in" not in result.stdout
    quiet = CliRunner().invoke(main, ["sync", a, b, "--fps1", "30", "--fps2", "30", "-q"])
    assert quiet.exit_code == 0 and quiet.output == ""
