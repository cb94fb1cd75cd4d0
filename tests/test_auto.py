"""method="auto": global search with no prior, time scale, final refinement, evidence."""

import numpy as np
import pytest
from test_sync import line_scene

import camsync
from camsync.assess import mapping_std_reasons
from camsync.geometry.timescale import common_ratios
from camsync.pair.options import SyncOptions, resolved
from camsync.pair.prepare import prepare
from camsync.pair.refine import NOMINAL_RHO_STD, Refinement, refine_mapping, residual_correlation, with_nominal_rho
from camsync.pair.shifts import scan_distance
from camsync.pair.solution import Solution
from camsync.synthetic import make_scene
from camsync.synthetic.area import make_area_network
from camsync.tracks.curve import correspondences, track_curves


def test_auto_is_the_default_and_reaches_any_offset():
    # 3000 frames, shift of 900: far beyond any interpolation distance.
    scene = make_scene(3000, beta=-903.4, seed=21)
    result = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=1)
    assert result.method == "auto" and result.reliable
    assert abs(result.beta - scene.beta) < 0.1
    # O(range / d) candidates, far fewer than the 6000 shifts an exhaustive search would try.
    assert len(result.scan) <= 6000 / result.search.d + 2


@pytest.mark.parametrize("model", ["F", "H"])
def test_noise_free_scene_is_recovered_exactly(model):
    scene = make_scene(1000, model=model, beta=31.37, noise=0.0, outlier_ratio=0.0, seed=5)
    result = camsync.synchronize(scene.cam1, scene.cam2, model=model, rho=1.0, seed=2)
    assert abs(result.beta - 31.37) < 0.01 and abs(result.rho - 1.0) < 1e-5
    assert min(np.linalg.norm(result.matrix - scene.matrix), np.linalg.norm(result.matrix + scene.matrix)) < 1e-3


def test_a_wrong_nominal_rho_is_refined():
    # Nominal 1.0 but the truth is 1.002: 6 frames of drift over 3000 frames.
    scene = make_scene(3000, beta=17.2, rho=1.002, seed=6)
    result = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=1)
    assert result.reliable and abs(result.rho - 1.002) < 2e-5
    assert np.abs(result.mapping([0, 1500, 2999]) - (1.002 * np.array([0, 1500, 2999]) + 17.2)).max() < 0.1


# A nominal rho 0.2-0.3 % off drifts 4-6 frames over the overlap: one shift fits only a narrow band
# of it. Measured on these scenes: the search before the central-window round 1 found 4 of the 6.
DRIFTING = [(1.002, 17.2, 2000, 61), (0.997, -8.2, 2000, 62), (1.003, 40.7, 1500, 63),
            (0.998, -25.5, 2500, 64), (1.0025, 3.3, 2000, 65), (0.9975, 11.9, 2000, 66)]


@pytest.mark.parametrize("rho,beta,n,seed", DRIFTING)
def test_a_drifting_nominal_rho_is_found_and_refined(rho, beta, n, seed):
    scene = make_scene(n, beta=beta, rho=rho, seed=seed)
    result = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=3)
    frames = np.array([0, n / 2, n - 1])
    assert result.reliable, result.reasons
    assert np.abs(result.mapping(frames) - (rho * frames + beta)).max() < 0.25


def test_unknown_rho_is_found_among_the_common_frame_rate_ratios():
    assert all(any(abs(r - target) < 1e-3 for r in common_ratios()) for target in (0.5, 25 / 30, 1.0, 2.0, 0.8))
    scene = make_scene(1200, beta=-12.6, rho=0.5, seed=7)  # 60 fps -> 30 fps, nothing said
    result = camsync.synchronize(scene.cam1, scene.cam2, seed=1)
    assert result.reliable and abs(result.rho - 0.5) < 1e-4 and abs(result.beta + 12.6) < 0.1


def test_standard_errors_match_the_spread_over_noise_draws():
    errors, stds = [], []
    for seed in range(6):
        scene = make_scene(800, beta=5.5, noise=1.0, seed=100 + seed)
        result = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=seed)
        errors.append(result.beta - 5.5)
        stds.append(result.beta_std)
    rms, typical = np.sqrt(np.mean(np.square(errors))), np.median(stds)
    assert 0.3 * typical < rms < 3 * typical, (rms, typical)


@pytest.mark.slow
def test_homography_standard_errors_match_the_spread_over_noise_draws_on_one_path():
    # H's forward and backward residuals of a sample measure the same noise: counted as four
    # independent residuals, they made beta_std 1.5 times too small here.
    clean = make_scene(400, model="H", beta=10.0, noise=0.0, outlier_ratio=0.0, seed=0)
    rng = np.random.default_rng(5)
    errors, stds = [], []
    for seed in range(40):
        cam1, cam2 = (np.column_stack([c.frames, c.points + rng.normal(size=c.points.shape)])
                      for c in (clean.cam1, clean.cam2))
        result = camsync.synchronize(cam1, cam2, model="H", rho=1.0, seed=seed)
        errors.append(result.beta - 10.0)
        stds.append(result.beta_std)
    rms, typical = np.sqrt(np.mean(np.square(errors))), np.median(stds)
    assert 0.75 * typical < rms < 1.3 * typical, (rms, typical)


def test_residual_correlation_is_the_lag_one_autocorrelation_within_tracks():
    rng = np.random.default_rng(0)
    white = rng.normal(size=20_000)
    ar = np.zeros(20_000)
    for k in range(1, len(ar)):
        ar[k] = 0.7 * ar[k - 1] + rng.normal()
    one_track = np.zeros(20_000, int)
    assert residual_correlation(white[:, None], one_track) < 0.03
    assert abs(residual_correlation(ar[:, None], one_track) - 0.7) < 0.03
    # H: forward x, y and backward x, y per sample, one AR(1) series each.
    series = np.stack([np.roll(ar, 5000 * k) for k in range(4)], axis=1)
    assert abs(residual_correlation(series, one_track) - 0.7) < 0.05
    # Pairs across a track boundary do not count: alternating tracks of a smooth series see none.
    assert residual_correlation(ar[:, None], np.arange(20_000)) == 0.0


def test_scan_distance_follows_the_trajectory():
    # The paper's setting (8 px/frame on a curving path) allows d = 8; a slow one much more.
    fast = scan_distance(track_curves(make_scene(1000, seed=1).cam2))
    slow = scan_distance(track_curves(make_scene(1000, speed=1.0, seed=1).cam2))
    assert fast <= 8 and slow >= 4 * fast


def test_a_hovering_stretch_does_not_win_the_search():
    # Camera 2 sees the point stand still for 600 frames before it moves: any shift fits the still
    # part, only the right one fits the motion.
    scene = make_scene(1500, beta=250.0, seed=9)
    cam1, cam2 = scene.cam1.tracks[0].copy(), scene.cam2.tracks[0].copy()
    cam2[:600, 1:3] = cam2[600, 1:3] + np.random.default_rng(0).normal(0, 0.5, (600, 2))
    result = camsync.synchronize(cam1, cam2, rho=1.0, seed=1)
    assert result.reliable and abs(result.beta - 250.0) < 0.2
    assert result.score()["time_contrast"] > 1.3


def test_unrelated_tracks_are_unreliable():
    a, b = make_scene(1000, seed=1), make_scene(1000, seed=2)
    result = camsync.synchronize(a.cam1, b.cam2, rho=1.0, seed=1)
    assert not result.reliable and np.isfinite(result.beta) and result.reasons


def test_the_refinement_has_one_optimum_on_slow_noisy_motion_not_one_per_frame():
    # Through interpolated noisy samples the cost had a local minimum about every frame: starts a
    # frame apart ended a frame apart, each with a standard error of 0.02 frames.
    scene = make_scene(400, model="H", beta=31.0, seed=420, noise=0.5, outlier_ratio=0.0, speed=1.0)
    options = resolved(SyncOptions(model="H", rho=1.0, seed=0))
    pair = prepare(scene.cam1, scene.cam2, options)
    betas = [refine_mapping(pair, scene.matrix, 31.0 + start, 1.0, model="H", threshold=options.threshold,
                            error=options.error).beta for start in (-1.5, -0.5, 0.5, 1.5)]
    assert np.ptp(betas) < 0.05, betas


def test_a_nominal_rho_weighs_in_by_its_standard_error():
    covariance = np.array([[4e-6, -4e-4], [-4e-4, 0.05]])  # of (rho, beta): rho's standard error 2e-3
    short = Refinement(np.eye(3), 10.0, 1.004, covariance, 0.5, 100, True)
    weighed = with_nominal_rho(short, 1.0, refit=lambda moved: moved)
    weights = np.array([1 / 4e-6, 1 / (NOMINAL_RHO_STD**2)])  # the refined rho's and the nominal's
    assert weighed.rho == pytest.approx(weights @ [1.004, 1.0] / weights.sum())
    assert weighed.rho_std == pytest.approx(np.sqrt(1 / weights.sum()))
    assert weighed.beta_std < short.beta_std
    # beta moves along its correlation with rho: -100 frames per unit of rho here
    assert weighed.beta - 10.0 == pytest.approx(-100 * (weighed.rho - 1.004))
    long = Refinement(np.eye(3), 10.0, 1.004, covariance * 1e-6, 0.5, 100, True)
    assert with_nominal_rho(long, 1.0, refit=lambda moved: moved) is long


def test_a_mapping_uncertain_by_more_than_half_a_frame_is_unreliable():
    estimation = Solution(np.eye(3), 0.0, 1.0, 1, clock_cov=np.diag([1e-6, 0.04]))
    assert not mapping_std_reasons(estimation, np.array([0.0, 400.0]))  # 0.2 and 0.45 frames
    assert mapping_std_reasons(estimation, np.array([0.0, 500.0]))  # 0.54 frames at frame 500
    assert not mapping_std_reasons(Solution(np.eye(3), 0.0, 1.0, 1), np.array([0.0, 1e6]))  # none known


def test_a_chance_fit_of_cameras_that_never_saw_the_object_at_once_is_unreliable():
    # Two cameras of an area network whose views of the object never overlap in time: a shift 426
    # frames off lets an F fit 83 % of a 278-sample overlap, with clear contrasts (the prior's
    # path); the fallback finds a rival nearly as good, and time barely matters at either.
    scene = make_area_network(100, seed=1)
    rho, beta = scene.mapping(0, 52)
    assert len(correspondences(scene.cams[0], track_curves(scene.cams[52]), beta, rho, 1.0)) == 0
    result = camsync.synchronize(scene.cams[0], scene.cams[52], fps1=scene.fps[0], fps2=scene.fps[52], seed=51)
    assert not result.reliable
    assert any(reason.startswith("no clear optimum") for reason in result.reasons), result.reasons


def test_a_wrong_shift_that_only_beats_the_priors_other_peaks_is_not_settled_by_them():
    # Two area-network cameras that share 222 samples of slow motion: a shift 88 frames off beat
    # the runner-up among the prior's peaks 1.7 times (145 against 85), and another shift over
    # every shift matches it (144 against 143).
    scene = make_area_network(100, seed=1)
    rho, beta = scene.mapping(19, 20)
    result = camsync.synchronize(scene.cams[19], scene.cams[20], fps1=scene.fps[19], fps2=scene.fps[20], seed=99)
    assert not result.search.from_prior
    assert result.reliable is False or abs(result.beta - beta) < 1.0, result


def test_the_fallback_decides_where_the_priors_answer_fails_the_rules(monkeypatch):
    # A shift along a straight line at constant speed looks clear to the search (the prior's path)
    # and fails the rules at the estimate; then the fallback on more of the prior's peaks runs, as
    # it does for a video pair of the drone recordings whose prior's first peaks all missed the
    # right shift.
    from camsync.pair.search import GlobalSearch

    searches = []
    search = GlobalSearch.search

    def counted(self, progress=None):
        result = search(self, progress)
        searches.append((self.options.search.prior_peaks, result.from_prior))
        return result

    monkeypatch.setattr(GlobalSearch, "search", counted)
    cam1, cam2 = line_scene(300, -20.0, 4, "H")
    assert not camsync.synchronize(cam1, cam2, model="H", rho=1.0, seed=4).reliable
    assert searches == [(None, True), (0, False)]
    searches.clear()
    scene = make_scene(600, beta=4.0, seed=5)
    assert camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=0).reliable
    assert searches == [(None, True)]


@pytest.mark.parametrize("seed", [2, 5])
def test_no_frame_rate_known_stays_on_the_priors_path(seed):
    # The coarse screen of the time scales missed the right one here by the geometric score alone,
    # and the full search then ran once per time scale (26-53 thousand RANSACs).
    scene = make_scene(3000, seed=seed, max_shift=1000)
    result = camsync.synchronize(scene.cam1, scene.cam2, seed=0)
    assert result.reliable and abs(result.beta - scene.beta) < 0.05 and abs(result.rho - 1.0) < 1e-4
    assert result.search.from_prior
    # The screen's best rate of each score settles it: not many more RANSACs than with rho given.
    given = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=0)
    assert result.n_ransac < 2 * given.n_ransac, (result.n_ransac, given.n_ransac)
