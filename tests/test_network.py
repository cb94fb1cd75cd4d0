"""Camera networks: pairwise sync, the global timeline, outlier pairs, Dask, the CLI."""

import json
from dataclasses import dataclass, field
from itertools import combinations
from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner
from scipy.sparse import csr_array

from camsync.cli import main
from camsync.formats.track_files import write_tracks
from camsync.network.candidates import candidate_pairs
from camsync.network.config import schema
from camsync.network.graph import beyond_bridges
from camsync.network.overlap import Recordings, spans_on_timeline
from camsync.network.result import NetworkResult
from camsync.network.run import synchronize_network
from camsync.network.selection import (
    MAX_ALL_PAIRS,
    _speed_grids,
    bridge_sides,
    covisibility,
    resolve_selection,
    spanning_pairs,
)
from camsync.network.timeline import Link, confirmed_links, cycle_errors, joining_links, solve_timeline
from camsync.synthetic import make_logged_cameras, make_network
from camsync.synthetic.area import make_area_network


@pytest.fixture(scope="module")
def scene():
    return make_network(4, 700, fps=[30, 30, 60, 25], seed=1)


@pytest.fixture(scope="module")
def local(scene):
    return synchronize_network(scene.cams, fps=scene.fps, seed=0, workers=2)


def test_every_camera_lands_on_the_timeline(scene, local):
    assert local.reliable.all()
    assert np.abs(local.rho - scene.rho).max() < 1e-4
    assert np.abs(local.beta - scene.beta).max() < 0.1
    rho, beta = local.mapping(2, 3)
    true_rho, true_beta = scene.mapping(2, 3)
    assert abs(rho - true_rho) < 1e-4 and abs(rho * 300 + beta - (true_rho * 300 + true_beta)) < 0.1
    assert all(p.used for p in local.pairs) and max(e for _, e in local.cycle_errors) < 0.2
    assert all(0 < p.seconds < 60 for p in local.pairs)  # each pair's own wall time, from its worker


@dataclass
class PairOutcome:
    """What the timeline reads of a pair's SyncResult: its mapping, standard error and reliability."""

    beta: float
    rho: float
    reliable: bool = True
    beta_std: float = 0.05
    reasons: list = field(default_factory=list)

    def mapping(self, i):
        return self.rho * np.asarray(i, dtype=float) + self.beta


def _link(a, b, rho, beta, middle=500.0):
    return Link(a, b, PairOutcome(beta, rho), middle)


def test_a_wrong_pair_is_rejected_by_the_others():
    truth_rho, truth_beta = np.array([1.0, 1.0, 2.0, 0.5]), np.array([0.0, 40.0, -30.0, 12.0])
    links = []
    for a in range(4):
        for b in range(a + 1, 4):
            rho = truth_rho[b] / truth_rho[a]
            links.append(_link(a, b, rho, truth_beta[b] - rho * truth_beta[a]))
    links[1].result.beta += 25.0  # pair 0-2, confidently wrong
    rho, beta, reliable = solve_timeline(4, links)
    assert reliable.all() and np.allclose(rho, truth_rho) and np.allclose(beta, truth_beta, atol=1e-6)
    assert not links[1].used and all(p.used for p in links if p is not links[1])


def test_a_long_line_of_cameras_is_solved_exactly_and_its_wrong_pairs_dropped():
    # 600 cameras one after another, each linked to its 1st, 2nd and 3rd next, at frame rates
    # from 0.5 to 2 times the reference's; three pairs confidently wrong, two of them agreeing in
    # a triangle; 1200 more cameras that no pair reaches (fewer links than cameras: the wrong
    # ones must still go).
    rng = np.random.default_rng(4)
    n, unreached = 600, 1200
    truth_rho, truth_beta = 2.0 ** rng.uniform(-1, 1, n), rng.uniform(-3000, 3000, n)
    truth_rho[0], truth_beta[0] = 1.0, 0.0
    links = []
    for a in range(n):
        for b in range(a + 1, min(a + 4, n)):
            rho = truth_rho[b] / truth_rho[a]
            links.append(_link(a, b, rho, truth_beta[b] - rho * truth_beta[a]))
    by_pair = {(p.a, p.b): p for p in links}
    # 301 placed 40 frames late by its pair with 300 and early by its pair with 302: the triangle
    # 300-301-302 agrees and confirms both, every other triangle of theirs disagrees.
    wrong = [by_pair[(300, 301)], by_pair[(301, 302)], by_pair[(450, 452)]]
    wrong[0].result.beta += 40.0
    wrong[1].result.beta -= 40.0 * wrong[1].result.rho
    wrong[2].result.beta += 40.0
    rho, beta, reliable = solve_timeline(n + unreached, links, 0, 2)
    assert reliable[:n].all() and not reliable[n:].any()
    assert np.allclose(rho[:n], truth_rho) and np.allclose(beta[:n], truth_beta, atol=1e-6)
    assert not any(p.used for p in wrong) and sum(p.used for p in links) == len(links) - 3
    errors = cycle_errors(links)  # the triangles of used pairs: each with two others' line
    assert len(errors) > 2 * n and max(e for _, e in errors) < 1e-6


def test_unconnected_cameras_are_unreliable_not_guessed():
    links = [_link(0, 1, 1.0, 5.0), _link(1, 2, 1.0, 5.0), _link(0, 2, 1.0, 10.0)]
    links[1].result.reliable = links[2].result.reliable = False
    rho, beta, reliable = solve_timeline(3, links)
    assert list(reliable) == [True, True, False]
    assert np.isfinite(beta[:2]).all() and np.isnan(beta[2]) and np.isnan(rho[2])  # no invented place
    assert np.isnan(links[1].residual) and np.isnan(links[2].residual)
    net = NetworkResult(rho, beta, reliable, 0, links, names=["a", "b", "c"])
    assert net.unplaced_reason(2) == "none of its 2 pairs is reliable" and net.unplaced_reason(0) is None
    assert "c                        unplaced: none of its 2 pairs is reliable" in net.summary()


@pytest.mark.slow
def test_dask_cluster_gives_the_local_result(scene, local):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            remote = synchronize_network(scene.cams, fps=scene.fps, seed=0, scheduler=client)
    assert np.array_equal(remote.rho, local.rho) and np.array_equal(remote.beta, local.beta)
    assert [p.result.beta for p in remote.pairs] == [p.result.beta for p in local.pairs]


def test_network_cli_writes_the_timeline(tmp_path, scene):
    cameras = []
    for k, tracks in enumerate(scene.cams[:3]):
        write_tracks(tracks, tmp_path / f"cam{k}.txt")
        cameras.append({"name": f"cam{k}", "detections": f"cam{k}.txt", "fps": scene.fps[k]})
    (tmp_path / "net.yaml").write_text(yaml.safe_dump({"cameras": cameras}))
    out = tmp_path / "timeline.json"
    result = CliRunner().invoke(main, ["network", str(tmp_path / "net.yaml"), "--json", str(out), "--workers", "1"])
    assert result.exit_code == 0, result.output
    # One line per pair on standard error; the stages of each pair's synchronization only with -v.
    lines = result.stderr.splitlines()
    assert sum(line.startswith("camsync: pair ") for line in lines) == 3
    assert not any(line.startswith(("camsync: prepare", "camsync: search")) for line in lines)
    verbose = CliRunner().invoke(main, ["network", str(tmp_path / "net.yaml"), "--json", str(out), "--workers", "1",
                                        "-v"])
    assert any(line.startswith("camsync: prepare") for line in verbose.stderr.splitlines())
    timeline = json.loads(out.read_text())
    assert timeline["schema_version"] == 3 and len(timeline["pairs"]) == 3
    assert all(pair["seconds"] > 0 for pair in timeline["pairs"])
    betas = [c["beta"] for c in timeline["cameras"]]
    assert np.allclose(betas, scene.beta[:3], atol=0.1)
    instant = timeline["reference_instant"]
    for k, camera in enumerate(timeline["cameras"]):  # seconds on each camera's clock against camera 0's
        frame_k = camera["rho"] * instant["frame"] + camera["beta"]  # at the reference instant
        assert camera["offset_seconds"] == pytest.approx(frame_k / scene.fps[k] - instant["time"])
        assert camera["rate"] == pytest.approx(camera["rho"] * scene.fps[0] / scene.fps[k])


@pytest.mark.slow
def test_a_trajectory_entry_places_a_camera_no_other_camera_shares_time_with(tmp_path):
    # Cameras 0 and 1 film the first 50 s of the flight, camera 2 a later minute only.
    scenes = make_logged_cameras([30.0, 60.0, 900.0], 1500, seed=3, outlier_ratio=0.05)
    entries = []
    for k, scene in enumerate(scenes):
        write_tracks(scene.tracks, tmp_path / f"cam{k}.txt")
        entries.append({"name": f"cam{k}", "detections": f"cam{k}.txt", "fps": 30.0})
    log = scenes[0].trajectory
    (tmp_path / "log.txt").write_text("\n".join(f"{k:g} {x:.6f} {y:.6f} {z:.6f}"
                                               for k, (x, y, z) in zip(log.samples, log.points)))
    entries.append({"name": "log", "trajectory": "log.txt"})
    (tmp_path / "net.yaml").write_text(yaml.safe_dump({"cameras": entries}))
    out = tmp_path / "timeline.json"
    result = CliRunner().invoke(main, ["network", str(tmp_path / "net.yaml"), "--json", str(out), "--workers", "1",
                                       "--quiet"])
    assert result.exit_code == 0, result.output
    timeline = json.loads(out.read_text())
    nodes = {c["name"]: c for c in timeline["cameras"]}
    assert all(c["reliable"] for c in nodes.values()) and nodes["log"]["trajectory"] is True
    reference = timeline["reference"]
    assert reference in (0, 1, 2) and not timeline["cameras"][reference]["trajectory"]
    rho, middle = scenes[0].rho, 750.0  # the middle of the reference camera's recording
    for k, scene in enumerate(scenes):  # camera k's frame = its log time minus beta_k, over rho
        expected = middle + (scenes[reference].beta - scene.beta) / rho
        assert nodes[f"cam{k}"]["rho"] * middle + nodes[f"cam{k}"]["beta"] == pytest.approx(expected, abs=0.15)
        assert nodes[f"cam{k}"]["rho"] == pytest.approx(1.0, abs=1e-3)
    log_time = nodes["log"]["rho"] * middle + nodes["log"]["beta"]
    assert log_time == pytest.approx(rho * middle + scenes[reference].beta, abs=0.05)
    pair_02 = next(p for p in timeline["pairs"] if (p["a"], p["b"]) == (0, 2))
    assert pair_02["reliable"] is False  # camera 2 shares no time with camera 0: placed through the log


@pytest.mark.parametrize("config,message", [
    ("cameras: [{detections: a.txt}]", "at least 2"),
    ("cameras:\n  - {detections: a.txt}\n  - {fps: 30}",
     "camera 1: give exactly one of 'detections' (a track file), 'video' and 'trajectory'"),
    ("cameras:\n  - {detections: a.txt}\n  - {trajectory: log.txt, fps: 30}",
     "camera 1: a 'trajectory' entry takes only name and max_gap, got fps"),
    ("cameras:\n  - {trajectory: a.txt}\n  - {trajectory: b.txt}", "at least one camera beside its trajectories"),
    ("cameras:\n  - {detections: a.txt}\n  - {detections: a.txt, max_gap: 3}", "camera 1: max_gap is for a 'trajectory'"),
    ("cameras:\n  - {detections: a.txt, name: x}\n  - {detections: a.txt, name: x}", "names must be unique, 'x'"),
    ("cameras:\n  - {detections: a.txt}\n  - {detections: a.txt, name: b, fps: .inf}", "camera 1 (b): fps: must be a finite"),
    ("cameras:\n  - {detections: a.txt}\n  - {detections: a.txt, fps: true}", "camera 1: fps: must be a finite"),
    ("cameras:\n  - {detections: a.txt}\n  - {detections: a.txt, fps: x}", "camera 1: fps: must be a finite"),
    ("cameras:\n  - {detections: a.txt}\n  - {detections: a.txt}\nreference: true", "reference: must be an integer"),
    ("cameras:\n  - {detections: a.txt}\n  - {detections: a.txt, fsp: 30}", "camera 1: fsp: unknown key"),
    ("cameras:\n  - {detections: missing.txt}\n  - {detections: missing.txt}", "missing.txt: no such file"),
    ("cameras: [\n  {detections: a.txt", "net.yaml:2: not valid YAML"),
    ("cameras:\n  - {detections: $CAMSYNC_UNSET_ROOT/a.txt}\n  - {detections: a.txt}",
     "the environment variable CAMSYNC_UNSET_ROOT that it names is not set"),
])
def test_network_cli_rejects_bad_configs_in_one_line(tmp_path, config, message):
    (tmp_path / "net.yaml").write_text(config)
    result = CliRunner().invoke(main, ["network", str(tmp_path / "net.yaml")])
    assert result.exit_code == 1
    assert message in result.output and "Traceback" not in result.output
    assert len(result.output.strip().splitlines()) == 1


def test_the_reference_defaults_to_the_best_connected_camera():
    from camsync.network.timeline import choose_reference

    links = [_link(0, 1, 1.0, 5.0), _link(0, 2, 1.0, 5.0), _link(1, 2, 1.0, 0.0), _link(1, 3, 1.0, 2.0),
             _link(2, 3, 1.0, 2.0), _link(0, 3, 1.0, 7.0)]
    for p in links:
        p.result.reliable = 0 not in (p.a, p.b)  # camera 0 is broken
    assert choose_reference(4, links) == 1
    rho, beta, reliable = solve_timeline(4, links, choose_reference(4, links))
    assert list(reliable) == [False, True, True, True] and beta[1] == 0.0 and abs(beta[2] - 0.0) < 1e-9


def test_the_configurations_options_reach_the_pairs_and_a_flag_wins_over_them(tmp_path, scene):
    cameras = []
    for k, tracks in enumerate(scene.cams[:3]):
        write_tracks(tracks, tmp_path / f"cam{k}.txt")
        cameras.append({"name": f"cam{k}", "detections": f"cam{k}.txt", "fps": scene.fps[k]})
    config = {"cameras": cameras, "seed": 40, "pairs": [[0, 1], [1, 2]], "match": "given", "reference": 1,
              "model": "F"}
    (tmp_path / "net.yaml").write_text(yaml.safe_dump(config))
    out = tmp_path / "timeline.json"
    for flags, seed in (([], 40), (["--seed", "7"], 7)):
        result = CliRunner().invoke(main, ["network", str(tmp_path / "net.yaml"), "--json", str(out), "--workers",
                                           "1", "--quiet", *flags])
        assert result.exit_code == 0, result.output
        timeline = json.loads(out.read_text())
        assert timeline["selection"] == "given" and timeline["reference"] == 1
        assert [(p["a"], p["b"]) for p in timeline["pairs"]] == [(0, 1), (1, 2)]
        # Pair k's seed is the network's plus its index among all pairs: (0, 1) is 0, (1, 2) is 2.
        assert [p["options"]["seed"] for p in timeline["pairs"]] == [seed, seed + 2]
        assert all(p["options"]["model"] == "F" for p in timeline["pairs"])


def test_network_options_are_checked_before_any_pair_runs(scene):
    from camsync import NetworkOptions, SyncOptions

    with pytest.raises(ValueError, match="pairs must be one of"):
        synchronize_network(scene.cams, fps=scene.fps, options=NetworkOptions(pairs="every"))
    with pytest.raises(ValueError, match="pair.max_gap must be a positive number"):
        synchronize_network(scene.cams, fps=scene.fps, options=NetworkOptions(pair=SyncOptions(max_gap=-1.0)))
    with pytest.raises(ValueError, match="seed must be an integer"):
        synchronize_network(scene.cams, fps=scene.fps, seed=-1)
    with pytest.raises(ValueError, match="match must be one of"):
        synchronize_network(scene.cams, fps=scene.fps, options=NetworkOptions(match="maybe"))


@pytest.mark.slow
def test_network_cli_on_a_dask_scheduler_address_with_a_report(tmp_path, scene, local):
    distributed = pytest.importorskip("dask.distributed")
    cameras = []
    for k, tracks in enumerate(scene.cams):
        write_tracks(tracks, tmp_path / f"cam{k}.txt")
        cameras.append({"name": f"cam{k}", "detections": f"cam{k}.txt", "fps": scene.fps[k]})
    (tmp_path / "net.json").write_text(json.dumps({"cameras": cameras, "reference": 0}))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        result = CliRunner().invoke(main, ["network", str(tmp_path / "net.json"), "--scheduler",
                                           cluster.scheduler_address, "--json", str(tmp_path / "t.json"),
                                           "--report", str(tmp_path / "report"), "--quiet"])
    assert result.exit_code == 0, result.output
    timeline = json.loads((tmp_path / "t.json").read_text())
    # The track files hold 6 decimals, so the inputs differ from `local`'s in the last digits.
    assert np.allclose([c["beta"] for c in timeline["cameras"]], local.beta, atol=1e-3)
    assert (tmp_path / "report" / "report.html").exists() and (tmp_path / "report" / "graph.png").exists()


def test_the_published_schema_is_the_one_configurations_are_validated_against():
    published = json.loads((Path(__file__).resolve().parents[1] / "docs" / "network.schema.json").read_text())
    assert published == schema()  # regenerate with scripts/network_schema.py


def test_a_camera_whose_unconfirmed_pairs_disagree_is_left_unplaced():
    # Cameras 0-2 agree around a triangle; camera 3's two pairs (to 0 and 1) disagree by 30 frames and
    # no triangle through camera 3 holds: neither can be told right, so camera 3 gets no place.
    links = [_link(0, 1, 1.0, 5.0), _link(0, 2, 1.0, 10.0), _link(1, 2, 1.0, 5.0),
             _link(0, 3, 1.0, 20.0), _link(1, 3, 1.0, 45.0)]
    rho, beta, reliable = solve_timeline(4, links)
    assert list(reliable) == [True, True, True, False] and np.isnan(beta[3])
    assert all(p.used for p in links[:3]) and not any(p.used for p in links[3:])


def test_a_camera_reached_by_one_pair_keeps_its_place():
    links = [_link(0, 1, 1.0, 5.0), _link(0, 2, 1.0, 10.0), _link(1, 2, 1.0, 5.0), _link(2, 3, 1.0, 7.0)]
    rho, beta, reliable = solve_timeline(4, links)
    assert reliable.all() and beta[3] == pytest.approx(17.0)


def test_pair_selection_is_checked_and_auto_syncs_all_pairs_of_small_networks():
    assert resolve_selection("auto", MAX_ALL_PAIRS) == "all"
    assert resolve_selection("auto", MAX_ALL_PAIRS + 1) == "spanning"
    assert resolve_selection([(2, 0), (0, 2), (1, 3)], 4) == [(0, 2), (1, 3)]
    for bad in ("some", [(0, 0)], [(0, 4)]):
        with pytest.raises(ValueError, match="pair"):
            resolve_selection(bad, 4)


def test_spanning_pairs_connect_every_camera_to_its_best_partners():
    rng = np.random.default_rng(0)
    evidence = rng.uniform(0, 10, (9, 9))
    evidence = (evidence + evidence.T) / 2
    pairs = spanning_pairs(csr_array(evidence))
    graph = {k: set() for k in range(9)}
    for a, b in pairs:
        graph[a].add(b)
        graph[b].add(a)
    reached, frontier = {0}, [0]
    while frontier:
        for j in graph[frontier.pop()] - reached:
            reached.add(j)
            frontier.append(j)
    assert reached == set(range(9))
    for k in range(9):
        best = sorted(set(range(9)) - {k}, key=lambda j: -evidence[k, j])[:2]
        assert set(best) <= graph[k]


def test_bridges_are_the_edges_that_split_a_group():
    assert not bridge_sides(9, [])  # no edge, no bridge
    triangles = [(0, 1), (1, 2), (0, 2), (3, 4), (4, 5), (3, 5)]
    assert bridge_sides(6, triangles) == []
    assert [sorted(s) for s in bridge_sides(6, triangles + [(2, 3)])] == [[0, 1, 2]]
    path = [(k, k + 1) for k in range(5)]  # every edge a bridge; the smaller side, the first camera's on a tie
    assert [sorted(s) for s in bridge_sides(6, path)] == [[0], [0, 1], [0, 1, 2], [4, 5], [5]]


def test_a_group_that_one_pair_alone_joins_is_left_unplaced_when_two_links_are_asked_for():
    # Two triangles, each consistent, joined by the pair 2-3 alone: nothing checks that pair.
    truth = np.array([0.0, 10.0, 20.0, 900.0, 910.0, 920.0])
    pairs = [(0, 1), (1, 2), (0, 2), (3, 4), (4, 5), (3, 5), (2, 3)]
    links = [_link(a, b, 1.0, truth[b] - truth[a]) for a, b in pairs]
    links[-1].result.beta += 300.0  # the lone pair confidently wrong
    rho, beta, reliable = solve_timeline(6, links, 0, 2)
    assert list(reliable) == [True] * 3 + [False] * 3 and np.isnan(beta[3:]).all()
    assert not links[-1].used and np.allclose(beta[:3], truth[:3])
    assert beyond_bridges(6, pairs, 0) == {3, 4, 5} and beyond_bridges(6, pairs, 4) == {0, 1, 2}
    assert beyond_bridges(6, pairs[:6] + [(2, 3), (1, 4)], 0) == set()  # two paths: checked


def test_two_groups_that_two_agreeing_pairs_join_share_one_timeline():
    # Two consistent triangles joined by the pairs 2-3 and 1-4, which no triangle checks; they agree
    # on how the groups' clocks relate, so both groups are placed even when two links are asked for.
    # A third group joined by two pairs that disagree stays off the timeline.
    truth = np.array([0.0, 10.0, 20.0, 900.0, 910.0, 920.0, 2000.0, 2010.0, 2020.0])
    pairs = [(0, 1), (1, 2), (0, 2), (3, 4), (4, 5), (3, 5), (6, 7), (7, 8), (6, 8), (2, 3), (1, 4), (5, 6), (4, 7)]
    links = [_link(a, b, 1.0, truth[b] - truth[a]) for a, b in pairs]
    links[-1].result.beta += 300.0  # pair 4-7 confidently wrong: it disagrees with pair 5-6
    rho, beta, reliable = solve_timeline(9, links, 0, 2)
    assert list(reliable) == [True] * 6 + [False] * 3
    assert np.allclose(beta[:6], truth[:6]) and links[9].used and links[10].used
    assert {id(p) for p in joining_links(9, links, confirmed_links(links))} == {id(links[9]), id(links[10])}


def test_the_timeline_proposes_the_recordings_that_overlap_a_camera_there_most():
    on = np.array([[0.0, 600.0], [100.0, 700.0], [550.0, 1150.0], [650.0, 1250.0], [np.nan, np.nan],
                   [2000.0, 2600.0], [-400.0, 300.0]])
    recordings = Recordings(on)
    assert recordings.partners(0, set(), 3) == [1, 6]  # camera 2 shares 50 frames: too few
    assert recordings.partners(0, {(0, 1)}, 3) == [6]
    assert recordings.partners(2, set(), 2) == [3, 1]
    assert recordings.partners(4, set(), 2) == [] and recordings.partners(5, set(), 2) == []


def test_cameras_off_the_timeline_are_found_there_through_their_reliable_pairs():
    rho, beta = np.array([1.0, 2.0, 0.5, 1.5, 1.0]), np.array([0.0, 30.0, -20.0, 100.0, 7.0])
    links = [_link(a, b, rho[b] / rho[a], beta[b] - rho[b] / rho[a] * beta[a])
             for a, b in ((0, 1), (1, 2), (2, 3), (3, 4))]
    links[3].result.reliable = False  # camera 4: no reliable pair, no place
    spans = np.array([[0.0, 100.0], [10.0, 900.0], [0.0, 50.0], [5.0, 60.0], [0.0, 10.0]])
    placed = np.array([1.0, np.nan, np.nan, np.nan, np.nan]), np.array([0.0, np.nan, np.nan, np.nan, np.nan])
    on = spans_on_timeline(links, *placed, spans)
    assert np.allclose(on[:4], ((spans - beta[:, None]) / rho[:, None])[:4]) and np.isnan(on[4]).all()


def test_the_index_proposes_partners_that_share_the_view_among_few_pairs():
    # 120 cameras: of those that share a long stretch of the object's time with another camera,
    # nearly all get such a partner proposed, while a small fraction of all pairs is compared.
    scene = make_area_network(120, seed=5)
    proposed = candidate_pairs([_speed_grids(c, 1.0) for c in scene.cams])
    assert len(proposed) < 0.2 * 120 * 119 / 2
    seen = [np.round((c.frames - scene.beta[k]) / scene.rho[k]) for k, c in enumerate(scene.cams)]
    sharing = {(a, b) for a, b in combinations(range(120), 2) if np.intersect1d(seen[a], seen[b]).size > 300}
    cameras = {k for pair in sharing for k in pair}
    found = {k for pair in sharing.intersection(proposed) for k in pair}
    assert len(found) > 0.9 * len(cameras)


def test_covisibility_ranks_cameras_that_share_their_view_above_those_that_do_not():
    scene = make_area_network(12, seed=3)
    evidence = covisibility(scene.cams, scene.fps)
    seen = [np.round((c.frames - scene.beta[k]) / scene.rho[k]) for k, c in enumerate(scene.cams)]
    shared = [evidence[a, b] for a in range(12) for b in range(a + 1, 12) if np.intersect1d(seen[a], seen[b]).size > 200]
    apart = [evidence[a, b] for a in range(12) for b in range(a + 1, 12) if np.intersect1d(seen[a], seen[b]).size == 0]
    assert shared and apart and np.median(shared) > np.median(apart)


@pytest.mark.slow
def test_a_spanning_network_places_cameras_as_all_pairs_do_with_fewer_pairs():
    scene = make_area_network(14, seed=2)
    net = synchronize_network(scene.cams, fps=scene.fps, seed=0, workers=2)  # "auto": spanning beyond 12 cameras
    assert net.selection == "spanning" and len(net.pairs) < 14 * 13 // 2
    placed = [k for k in range(14) if net.reliable[k] and k != net.reference]
    assert len(placed) >= 8
    for k in placed:
        middle = float(np.median(scene.cams[k].frames))
        true_rho, true_beta = scene.mapping(net.reference, k)
        rho, beta = net.mapping(net.reference, k)
        assert abs(rho * (middle - true_beta) / true_rho + beta - middle) < 1.0


def test_with_two_links_asked_for_a_camera_reached_by_one_pair_is_left_unplaced():
    links = [_link(0, 1, 1.0, 5.0), _link(0, 2, 1.0, 10.0), _link(1, 2, 1.0, 5.0), _link(2, 3, 1.0, 7.0)]
    rho, beta, reliable = solve_timeline(4, links, min_links=2)
    assert list(reliable) == [True, True, True, False] and not links[3].used
