"""The real drone recordings (skipped when the data is not on this machine; see camsync.formats.drone)."""

import numpy as np
import pytest

import camsync
from camsync.formats import drone

pytestmark = pytest.mark.skipif(drone.data_root() is None, reason="drone data not found (set CAMSYNC_DATA)")


@pytest.fixture(scope="module")
def dataset4():
    return drone.load("dataset4")


def test_loader_reads_cameras_detections_and_ground_truth(dataset4):
    assert len(dataset4.tracks) == len(dataset4.cameras) == 7
    assert dataset4.devices[0] == "gopro3" and dataset4.cameras[0].fps == pytest.approx(59.94, abs=0.01)
    rho, beta = dataset4.ground_truth(0, 1)
    assert rho == pytest.approx(0.4983) and beta == pytest.approx(1156.29)
    # The tables print alpha to 4 decimals and beta to 2.
    assert dataset4.alpha_rounding == pytest.approx(5e-5) and dataset4.beta_rounding == pytest.approx(5e-3)
    # The detections' "0 0" rows (not visible) are gone.
    assert all((np.abs(t[:, 1:3]).sum(axis=1) > 0).all() for tracks in dataset4.tracks for t in tracks)


def test_a_fitting_pair_syncs_within_two_frames_with_no_prior(dataset4):
    a, b = 4, 6  # sony5100 (30 fps) and sony5n (25 fps), about 2300 frames apart
    r = camsync.synchronize(dataset4.tracks[a], dataset4.tracks[b], camera1=dataset4.cameras[a],
                            camera2=dataset4.cameras[b], seed=1)
    rho, beta = dataset4.ground_truth(a, b)
    frames = dataset4.tracks[a].tracks[0][:, 0][r.inliers]
    checkpoints = np.array([frames.min(), np.median(frames), frames.max()])
    assert r.reliable and np.abs(r.mapping(checkpoints) - (rho * checkpoints + beta)).max() < 2.0


def test_a_pair_whose_ground_truth_does_not_fit_is_unreliable(dataset4):
    a, b = 3, 5  # mate10 (variable frame rate): F refitted at the ground truth keeps 8 % of the overlap
    r = camsync.synchronize(dataset4.tracks[a], dataset4.tracks[b], camera1=dataset4.cameras[a],
                            camera2=dataset4.cameras[b], seed=1)
    assert not r.reliable and r.reasons and np.isfinite(r.beta)


def test_dataset2_network_is_cycle_consistent_within_a_frame():
    from camsync.experiments import drone as experiment

    results = experiment.run(None, datasets=("dataset2",), workers=2, echo=lambda *_: None)["dataset2"]
    assert all(row["reliable"] for row in results["pairs"])
    assert results["cycles"] and max(e for _, e in results["cycles"]) < 1.0


def test_the_tutorial_configuration_reads(monkeypatch):
    from pathlib import Path

    from camsync.network.config import read_config

    monkeypatch.setenv("CAMSYNC_DATA", str(drone.data_root()))
    cfg = read_config(Path(__file__).parents[1] / "examples" / "drone_dataset4.yaml")
    assert cfg.names[0] == "gopro3" and len(cfg.tracks) == 7 and cfg.fps[0] == pytest.approx(59.94, abs=0.01)


def test_the_tutorials_pair_gives_the_numbers_it_quotes(dataset4):
    """docs/TUTORIAL.md, section 2: pair 4-6 with both calibrations."""
    r = camsync.synchronize(dataset4.tracks[4], dataset4.tracks[6], camera1=dataset4.cameras[4],
                            camera2=dataset4.cameras[6], seed=0)
    assert r.reliable and r.model == "F" and (r.n_inliers, r.n_overlap, r.n_ransac) == (2857, 2857, 28)
    assert round(r.beta, 3) == -2303.142 and round(r.rho, 6) == 0.834168 and round(r.offset_seconds, 4) == -92.1249


@pytest.mark.slow
def test_the_tutorials_network_gives_the_numbers_it_quotes(dataset4):
    """docs/TUTORIAL.md, section 3: 21 pairs, 13 reliable, 13 triangles within 0.21 frames, camera 3
    unplaced."""
    net = camsync.synchronize_network(dataset4.tracks, cameras=dataset4.cameras, seed=0, workers=2)
    reliable = {(p.a, p.b) for p in net.pairs if p.result.reliable}
    assert len(net.pairs) == 21 and len(reliable) == 13
    assert reliable == {(a, b) for a in range(7) for b in range(a + 1, 7) if 3 not in (a, b)} - {(1, 2), (2, 5)}
    assert len(net.cycle_errors) == 13 and round(max(e for _, e in net.cycle_errors), 2) == 0.21
    assert [bool(placed) for placed in net.reliable] == [True, True, True, False, True, True, True]
