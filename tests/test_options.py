"""One options model: SyncOptions is the single source of each option's default, check and doc, and
the API's keywords, the CLI's flags and the network configuration's keys read it."""

import json
from dataclasses import replace
from typing import get_args

import click
import numpy as np
import pytest
from click.testing import CliRunner

import camsync
from camsync import NetworkOptions, Sync3DOptions, SyncOptions, WalkOptions
from camsync.cli import main
from camsync.cli.network import NETWORK_FLAGS, network
from camsync.cli.pair import SYNC3D_FLAGS, SYNC_FLAGS, sync, sync3d
from camsync.fields import default_of, doc_of, leaf_fields
from camsync.formats.track_files import write_tracks
from camsync.network.config import NetworkFile
from camsync.pair.options import resolved
from camsync.synthetic import make_logged_scene, make_scene
from camsync.video import DetectorSettings, TrackerSettings


@pytest.fixture(scope="module")
def scene():
    return make_scene(600, beta=6.3, seed=5)


@pytest.mark.parametrize("options", [SyncOptions, Sync3DOptions, NetworkOptions, DetectorSettings, TrackerSettings])
def test_every_option_has_a_one_line_doc(options):
    for path, f in leaf_fields(options).items():
        assert doc_of(f) and "\n" not in doc_of(f), path


@pytest.mark.parametrize("command,options,own_flags,prefix", [(sync, SyncOptions, SYNC_FLAGS, "options_"),
                                                              (sync3d, Sync3DOptions, SYNC3D_FLAGS, "options_"),
                                                              (network, NetworkOptions, NETWORK_FLAGS, "flags_")])
def test_the_cli_flags_read_their_defaults_choices_and_help_from_the_options(command, options, own_flags, prefix):
    flags = {p.name: p for p in command.params if p.name.startswith(prefix)}
    assert len(flags) == len(own_flags)
    for path, own in own_flags.items():
        field, flag = leaf_fields(options)[path], flags[prefix + path.replace(".", "_")]
        assert flag.default == own.get("default", default_of(field)), path
        assert flag.opts[0] == "--" + path.rsplit(".", 1)[-1].replace("_", "-"), path
        assert flag.help == own.get("help", doc_of(field)), path
        if isinstance(flag.type, click.Choice) and "type" not in own:
            assert tuple(flag.type.choices) == field.metadata["choices"], path


def test_the_network_configuration_reads_its_keys_from_the_options():
    model = NetworkFile.model_fields["model"]
    field = leaf_fields(SyncOptions)["model"]
    assert model.default == default_of(field) and get_args(model.annotation) == field.metadata["choices"]
    assert model.description == doc_of(field)
    for key in ("reference", "pairs", "seed", "match"):
        own, field = NetworkFile.model_fields[key], leaf_fields(NetworkOptions)[key]
        assert own.default == default_of(field) and own.description == doc_of(field), key


def test_a_keyword_wins_over_the_same_option_and_the_rest_of_the_options_hold(scene):
    options = SyncOptions(model="H", max_gap=3.0, interpolation="cubic", refine=False)
    result = camsync.synchronize(scene.cam1, scene.cam2, model="F", rho=1.0, seed=2, options=options)
    assert result.options.model == "F" and result.model == "F"
    assert (result.options.max_gap, result.options.interpolation, result.options.refine) == (3.0, "cubic", False)
    assert np.isnan(result.beta_std)  # not refined: no standard errors
    assert abs(result.beta - scene.beta) < 1.0


def test_a_results_options_give_the_same_result_again(scene):
    first = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0)
    again = camsync.synchronize(scene.cam1, scene.cam2, options=first.options)
    assert again.options == first.options
    assert again.beta == first.beta and np.array_equal(again.matrix, first.matrix)


def test_resolving_decides_the_defaults_once_and_names_a_bad_nested_option():
    options = resolved(SyncOptions(model="H", fps1=25.0, fps2=50.0, walk=WalkOptions(variant="pmaxvar")))
    assert options.rho == 2.0 and options.threshold == 4.0 and options.error == "transfer"
    assert options.walk.solver == "h_beta_5pt" and options.walk.reset_on_accept and options.walk.p_max == 6
    assert options.search.rhos == (2.0,) and options.seed is not None
    assert resolved(options) == options  # resolving is idempotent: a stored options object is complete
    with pytest.raises(ValueError, match=r"walk\.k_max must be an integer >= 1, got 0"):
        resolved(replace(options, walk=WalkOptions(k_max=0)))
    with pytest.raises(ValueError, match=r"search\.prior must be True or False"):
        resolved(replace(options, search=replace(options.search, prior="yes")))


def test_options_given_on_the_command_line_reach_the_result(tmp_path, scene):
    write_tracks(scene.cam1, tmp_path / "a.txt")
    write_tracks(scene.cam2, tmp_path / "b.txt")
    run = CliRunner().invoke(main, ["sync", str(tmp_path / "a.txt"), str(tmp_path / "b.txt"), "--rho", "1",
                                    "--max-gap", "3", "--interpolation", "cubic", "--no-refine", "--k-max", "7",
                                    "--json", "-", "-q"])
    assert run.exit_code in (0, 3), run.output
    options = json.loads(run.output)["options"]
    assert (options["max_gap"], options["interpolation"], options["refine"], options["seed"]) == (3.0, "cubic",
                                                                                                    False, 0)
    iterative = CliRunner().invoke(main, ["sync", str(tmp_path / "a.txt"), str(tmp_path / "b.txt"), "--rho", "1",
                                          "--method", "iterative", "--k-max", "7", "--beta0", "4", "--json", "-",
                                          "-q"])
    walk = json.loads(iterative.output)["options"]["walk"]
    assert (walk["k_max"], walk["beta0"]) == (7, 4.0)


def test_the_3d_sync_reads_its_options_and_keywords_win():
    scene = make_logged_scene(1200, seed=3)
    options = camsync.Sync3DOptions(threshold=7.0, seed=11, log_rate=10.0)
    result = camsync.synchronize_3d(scene.tracks, scene.trajectory, camera=scene.camera, seed=4, options=options)
    assert (result.options["threshold"], result.options["seed"], result.options["log_rate"]) == (7.0, 4, 10.0)
    with pytest.raises(ValueError, match="resolution must be"):
        camsync.synchronize_3d(scene.tracks, scene.trajectory, options=camsync.Sync3DOptions(resolution=(0, 5)))


def test_the_trackers_settings_name_a_bad_option():
    with pytest.raises(ValueError, match=r"tracker\.min_length must be an integer >= 2, got 1"):
        TrackerSettings(min_length=1)
    with pytest.raises(ValueError, match=r"detector\.subtractor must be one of"):
        DetectorSettings(subtractor="median")
    with pytest.raises(ValueError, match=r"detector\.min_area must not exceed detector\.max_area"):
        DetectorSettings(min_area=10.0, max_area=5.0)


def test_the_track_command_reads_its_tracker_flags_from_the_settings(tmp_path):
    from camsync.cli.tracks import track

    flags = {p.name: p for p in track.params}
    for prefix, settings in (("detector_", DetectorSettings), ("tracker_", TrackerSettings)):
        for name, param in flags.items():
            if name.startswith(prefix):
                field = leaf_fields(settings)[name.removeprefix(prefix)]
                assert param.default == default_of(field) and param.help == doc_of(field), name
    assert {"tracker_min_length", "tracker_gate", "detector_subtractor"} <= flags.keys()
