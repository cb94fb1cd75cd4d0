"""The paper's experiments in their --quick form: they run, write their files, and show what the
paper shows (CI's smoke test of docs/EVALUATION.md)."""

import numpy as np
import pytest
from click.testing import CliRunner

from camsync.cli import main
from camsync.experiments import paper, real
from camsync.formats import drone


def _near(rows, beta, **where):
    return [r for r in rows if abs(r["beta_gt"] - beta) < 0.5 and all(r[k] == v for k, v in where.items())]


@pytest.mark.slow
def test_fig3_one_ransac_with_d1_recovers_a_few_frames_and_the_7pt_does_not(tmp_path):
    rows = paper.fig3(tmp_path, quick=True)
    assert (tmp_path / "fig3.csv").stat().st_size > 0 and (tmp_path / "fig3.png").stat().st_size > 10_000
    for model, classical in (("F", "f_7pt"), ("H", "h_4pt")):
        timed = _near(rows, 4.3, model=model, solver="d=1")
        assert np.median([abs(r["beta"] - r["beta_gt"]) for r in timed]) < 0.5
        assert all(r["beta"] == 0.0 for r in _near(rows, 4.3, model=model, solver=classical))
        at_truth = np.mean([r["inlier_ratio"] for r in _near(rows, 0.3, model=model, solver=classical)])
        shifted = np.mean([r["inlier_ratio"] for r in _near(rows, 4.3, model=model, solver=classical)])
        assert shifted < 0.5 * at_truth


def test_fig3_summary_lists_the_recovered_shifts_as_ranges_of_the_grid():
    rows = [dict(solver="d=1", beta_gt=b, beta=b + error) for b, error in
            [(-2.7, 3.0), (-1.7, 0.1), (-0.7, 0.2), (0.3, 0.0), (1.3, 0.9), (2.3, 0.4), (2.3, 0.45)]]
    assert paper.recovered_shifts(rows, solver="d=1") == "-1.7 ... +0.3, +2.3"
    assert paper.recovered_shifts(rows, solver="f_7pt") == "none"


@pytest.mark.slow
def test_fig5_sub_frame_accuracy_at_every_noise_level(tmp_path):
    rows = paper.fig5(tmp_path, quick=True)
    median = {n: np.median([r["error"] for r in rows if r["noise"] == n]) for n in {r["noise"] for r in rows}}
    assert median[0.0] < 0.05 and max(median.values()) < 0.25


def test_fig8_pose_from_the_time_shift_solver_beats_the_7pt_away_from_zero(tmp_path):
    rows = paper.fig8(tmp_path, quick=True)
    for solver, limit in (("f_beta_8pt", 10.0),):
        assert np.median([r["rotation_deg"] for r in _near(rows, 5.3, solver=solver)]) < limit
    assert np.median([r["rotation_deg"] for r in _near(rows, 5.3, solver="f_7pt")]) > 20.0


@pytest.mark.slow
def test_table1_pmax0_is_cheapest_and_wider_variants_reach_further(tmp_path):
    rows = paper.table1(tmp_path, quick=True, echo=lambda *_: None)
    cost = {v: np.mean([r["n_ransac"] for r in rows if r["variant"] == v]) for v in ("pmax0", "pmax6", "pmaxvar")}
    assert cost["pmax0"] < cost["pmax6"] and cost["pmax0"] < cost["pmaxvar"]
    far = {v: np.mean([r["success"] for r in rows if r["variant"] == v and r["bin"] != "0-10"]) for v in cost}
    # pmax0 walks with d = 1 only and may stop short of a 9-frame shift (90 % in the 0-10 bin of the
    # full table); the wide variants recover every shift of that bin.
    assert far["pmax6"] > far["pmax0"]
    assert all(r["success"] for r in rows if r["bin"] == "0-10" and r["variant"] != "pmax0")


@pytest.mark.slow
@pytest.mark.skipif(drone.data_root() is None, reason="drone data not found (set CAMSYNC_DATA)")
def test_real_algorithm1_converges_from_far_where_the_baselines_do_not(tmp_path):
    rows = real.run(tmp_path, quick=True, echo=lambda *_: None)
    rate = {a: np.mean([r["success"] for r in rows if r["algorithm"] == a and r["shift"] != 0])
            for a in ("T", "T_beta-lin", "Algorithm 1 pmax6")}
    assert rate["Algorithm 1 pmax6"] >= 0.9 and rate["T"] == 0.0 and rate["T_beta-lin"] < 0.5


@pytest.mark.slow
@pytest.mark.skipif(drone.data_root() is None, reason="drone data not found (set CAMSYNC_DATA)")
def test_rtk_log_truth_confirms_the_pairs_within_a_third_of_a_frame(tmp_path):
    from camsync.experiments import rtk

    results = rtk.run(tmp_path, datasets=("dataset2",), workers=1, echo=lambda *_: None)["dataset2"]
    assert all(row["fits"] for row in results["cameras"])
    summary = results["summary"]
    assert summary["pairs_judged"] == 6 and summary["wrong"] == 0
    assert summary["median_error"] < rtk.TARGET
    assert (tmp_path / "rtk_dataset2_pairs.csv").exists()


def test_log_truth_maps_frames_through_both_clocks():
    from camsync.experiments.rtk import log_truth
    from camsync.log3d.result3d import Sync3DResult

    def clock(rho, beta, variance):
        return Sync3DResult(rho=rho, beta=beta, pose=None, inliers=np.zeros(0, bool), rmse=0.0, reasons=[],
                            candidates=[], options={}, clock_cov=np.diag([0.0, variance]))

    a, b = clock(0.1, 5.0, 1e-4), clock(0.2, -3.0, 4e-4)  # k = 0.1 i + 5 = 0.2 j - 3
    j, std = log_truth(a, b, np.array([0.0, 100.0]))
    assert np.allclose(j, [40.0, 90.0])
    assert np.allclose(std, np.sqrt(1e-4 + 4e-4) / 0.2)


def test_experiments_cli_writes_its_files(tmp_path):
    result = CliRunner().invoke(main, ["experiments", "fig8", "--quick", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "fig8.csv").exists() and (tmp_path / "fig8.png").exists()


def test_ground_truth_spread_measures_how_far_the_table_disagrees_with_itself():
    from types import SimpleNamespace

    from camsync.experiments.drone import ground_truth_spread

    # A consistent table for three cameras: camera k's frame j_k = rho_k * t + beta_k.
    rho, beta = np.array([1.0, 0.5, 2.0]), np.array([0.0, 100.0, -50.0])
    alpha = rho[None, :] / rho[:, None]
    shift = beta[None, :] - alpha * beta[:, None]
    frames = np.array([0.0, 500.0, 1000.0])
    everything_fits = lambda i, j: True  # noqa: E731
    table = SimpleNamespace(alpha=alpha, beta=shift)
    assert np.allclose(ground_truth_spread(table, 0, 1, frames, everything_fits), 0.0, atol=1e-9)
    # One entry rounded off by 1e-3 in its time scale: the spread grows with the frame.
    alpha_off = alpha.copy()
    alpha_off[0, 1] += 1e-3
    spread = ground_truth_spread(SimpleNamespace(alpha=alpha_off, beta=shift), 0, 1, frames, everything_fits)
    assert np.allclose(spread, 1e-3 * frames)
    # With no third camera usable (no pair fits), only the inverted entry of (1, 0) is left.
    spread = ground_truth_spread(SimpleNamespace(alpha=alpha_off, beta=shift), 0, 1, frames, lambda i, j: False)
    assert np.allclose(spread, 1e-3 * frames)


def test_rounding_error_is_what_the_rounding_of_the_table_cannot_explain():
    from camsync.experiments.drone import rounding_error

    frames = np.array([0.0, 500.0, 1000.0])
    # An error the rounding allows (alpha off by 4e-5, beta by 3e-3) is no error.
    assert rounding_error(4e-5 * frames + 3e-3, frames, 5e-5, 5e-3) == pytest.approx(0.0, abs=1e-9)
    # 2e-4 per frame against 1e-4 of rounding: 0.1 frame at frame 1000 is left, 0.09 once beta's
    # 0.01 centres it.
    assert rounding_error(2e-4 * frames, frames, 1e-4, 0.0) == pytest.approx(0.1)
    assert rounding_error(2e-4 * frames, frames, 1e-4, 0.01) == pytest.approx(0.09)
    # No rounding: the largest error.
    assert rounding_error([0.5, -1.5, 1.0], frames, 0.0, 0.0) == pytest.approx(1.5)
