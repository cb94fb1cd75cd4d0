"""Bad input gets a message that says what is wrong with it, naming the file (and line)."""

import pytest
from click.testing import CliRunner
from videos import write_video

from camsync.cli import EXIT_USAGE, main
from camsync.formats.track_files import read_tracks
from camsync.network.config import read_config


def test_a_raw_h264_stream_renamed_mp4_is_named_for_what_it_is(tmp_path):
    path = tmp_path / "raw.mp4"
    write_video(path, [k / 30 for k in range(30)], container_format="h264")
    result = CliRunner().invoke(main, ["track", str(path)])
    assert result.exit_code == 1 and "carry no timestamps" in result.output and "raw.mp4" in result.output


def test_a_missing_mask_is_a_usage_error(tmp_path):
    video = tmp_path / "a.mp4"
    write_video(video, [k / 30 for k in range(5)])
    result = CliRunner().invoke(main, ["track", str(video), "--mask", str(tmp_path / "none.png")])
    assert result.exit_code == EXIT_USAGE and "none.png" in result.output


def test_a_mot_box_of_no_size_is_refused_naming_its_line(tmp_path):
    path = tmp_path / "gt.txt"
    path.write_text("1,1,100,200,20,40,1,1,1.0\n2,1,102,201,-20,40,1,1,1.0\n")
    with pytest.raises(ValueError, match=r"gt.txt:2: a box needs a positive width and height, got -20 x 40"):
        read_tracks(path)


def test_a_configuration_path_with_a_literal_dollar_is_read_as_it_is(tmp_path):
    rows = "\n".join(f"{k} {10 + k} {20 + 2 * k}" for k in range(40))
    (tmp_path / "cost$1.txt").write_text(rows)
    (tmp_path / "b.txt").write_text(rows)
    config = tmp_path / "net.yaml"
    config.write_text("cameras:\n  - {detections: 'cost$1.txt'}\n  - {detections: b.txt}\n")
    assert len(read_config(config).tracks) == 2
    config.write_text("cameras:\n  - {detections: 'none$HOPEFULLY_UNSET.txt'}\n  - {detections: b.txt}\n")
    with pytest.raises(ValueError, match="no such file, and the environment variable HOPEFULLY_UNSET"):
        read_config(config)


def test_format_mot_reads_boxes_and_refuses_other_column_counts(tmp_path):
    path = tmp_path / "det.txt"
    path.write_text("1,3,100,200,20,40,0.9,-1,-1,-1\n2,3,102,201,20,40,0.9,-1,-1,-1\n")
    assert read_tracks(path, "mot").tracks[0].tolist() == [[1, 110, 220], [2, 112, 221]]
    path.write_text("1,100,200\n2,101,201\n")
    with pytest.raises(ValueError, match=r"det.txt:1: expected MOTChallenge's 9 or 10 columns"):
        read_tracks(path, "mot")
    result = CliRunner().invoke(main, ["convert", str(path), str(tmp_path / "o.csv"), "--from", "mot"])
    assert result.exit_code == 1 and "MOTChallenge" in result.output
