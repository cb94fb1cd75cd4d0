"""The shift prior (camsync.pair.prior) and the search's use of it."""

import numpy as np
import pytest

import camsync
from camsync import _core
from camsync.pair.options import SearchOptions, SyncOptions, resolved
from camsync.pair.prepare import SPIKE_THRESHOLDS, prepare
from camsync.pair.prior import PAIRS, Grid, geometric_matrices, lag_sums, segments, shift_scores
from camsync.pair.search import FALLBACK_PEAKS, PRIOR_PEAKS, GlobalSearch
from camsync.synthetic import make_scene


def _grid(first: int, points: np.ndarray) -> Grid:
    n = len(points)
    homogeneous = np.column_stack([points, np.ones(n)])
    return Grid(first, homogeneous, np.ones(n), np.zeros(n), np.zeros(n))


def _constraint_rows(x1: np.ndarray, x2: np.ndarray, model: str) -> np.ndarray:
    """The rows of x2^T F x1 = 0 (one per point) or of x2 x H x1 = 0 (two per point) in the
    model's row-major entries."""
    h1 = np.column_stack([x1, np.ones(len(x1))])
    h2 = np.column_stack([x2, np.ones(len(x2))])
    if model == "F":
        return np.einsum("na,nc->nac", h2, h1).reshape(-1, 9)
    zero = np.zeros_like(h1)
    u, v, w = h2.T
    first = np.hstack([zero, -w[:, None] * h1, v[:, None] * h1])
    second = np.hstack([w[:, None] * h1, zero, -u[:, None] * h1])
    return np.vstack([first, second])


@pytest.mark.parametrize("model", ["F", "H"])
def test_lag_sums_give_the_moment_matrix_of_the_constraint_at_every_lag(model):
    rng = np.random.default_rng(1)
    x1, x2 = rng.normal(size=(40, 2)), rng.normal(size=(55, 2))
    g1, g2 = _grid(100, x1), _grid(90, x2)
    first, sums = lag_sums(g1, g2)
    matrices = geometric_matrices(sums, model)
    assert first == 90 - 139
    for lag in (-49, -25, 0, 3, 44):  # camera 2's grid index minus camera 1's, over its whole range
        t1 = np.arange(100, 140)
        t2 = t1 + lag
        both = (t2 >= 90) & (t2 < 145)
        rows = _constraint_rows(x1[t1[both] - 100], x2[t2[both] - 90], model)
        np.testing.assert_allclose(matrices[lag - first], rows.T @ rows, atol=1e-9)
        assert sums[PAIRS.index((5, 5)), lag - first] == pytest.approx(both.sum())


def test_smallest_eigenvalues_agree_with_numpy():
    rng = np.random.default_rng(2)
    a = rng.normal(size=(30, 9, 9))
    m = a @ a.transpose(0, 2, 1)
    np.testing.assert_allclose(_core.smallest_eigenvalues(m), np.linalg.eigvalsh(m)[:, :2], rtol=1e-9, atol=1e-12)
    with pytest.raises(ValueError):
        _core.smallest_eigenvalues(np.zeros((3, 8, 8)))


def test_segments_cut_at_long_gaps_and_drop_stray_samples():
    frames = np.concatenate([[-5e8], np.arange(0, 100), np.arange(150, 400), [1e9]])
    track = np.column_stack([frames, np.zeros((len(frames), 2))])
    lengths = [len(s) for s in segments(track)]
    # The gap of 50 frames after 100 is shorter than the segment before it: one segment; both
    # stray samples are dropped.
    assert lengths == [350]


def _scores(scene, rho, model="F"):
    options = resolved(SyncOptions(model=model, rho=rho, seed=1))
    pair = prepare(scene.cam1, scene.cam2, options)
    return shift_scores(pair, rho, model, 0.1 * pair.cam1.n_samples, SPIKE_THRESHOLDS * options.threshold)


@pytest.mark.parametrize("model, rho, beta", [("F", 1.0, -1234.5), ("F", 2.0, 800.2), ("H", 0.5, 301.7)])
def test_the_best_geometric_peak_is_the_true_shift_on_noise_free_data(model, rho, beta):
    scene = make_scene(3000, model=model, beta=beta, rho=rho, noise=0.0, outlier_ratio=0.0, seed=4)
    scores = _scores(scene, rho, model)
    best = scores.beta[scores.peaks(scores.geometric, 8.0, 1)[0]]
    assert abs(best - beta) <= rho  # within one step of the grid of shifts (multiples of rho)


def test_the_prior_peaks_at_the_true_shift_with_30_percent_outliers_in_each_camera():
    # The running median of 5 samples alone is an outlier itself for 16 % of the samples here, and
    # left the best speed peak 146 frames off; the spikes are dropped first.
    scene = make_scene(400, beta=0.0, seed=404, noise=0.0, outlier_ratio=0.3, speed=4.0)
    scores = _scores(scene, 1.0)
    assert abs(scores.beta[scores.peaks(scores.speed, 8.0, 1)[0]]) <= 2.0


@pytest.mark.parametrize("seed", range(5))
def test_the_search_fits_the_true_shift_among_the_priors_peaks_on_noisy_data(seed):
    rng = np.random.default_rng(seed)
    beta = float(rng.uniform(-3000, 3000))
    scene = make_scene(5000, beta=beta, seed=seed)  # 0.5 px noise, 10 % outliers in both cameras
    options = resolved(SyncOptions(model="F", rho=1.0, seed=1))
    search = GlobalSearch(prepare(scene.cam1, scene.cam2, options), options)
    (rho, peaks), = search._prior_peaks([_scores(scene, 1.0)], 8.0, PRIOR_PEAKS)
    assert np.abs(peaks - beta).min() <= 2.0
    assert len(peaks) <= 2 * PRIOR_PEAKS


def test_a_clear_prior_settles_the_search_with_few_ransacs():
    beta = -3000.4
    scene = make_scene(10_000, beta=beta, seed=3)
    result = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=1)
    assert result.search.from_prior and result.reliable
    assert abs(result.beta - beta) < 0.05
    assert result.n_ransac < 50


def test_unrelated_tracks_fall_back_to_more_of_the_priors_peaks():
    a, b = make_scene(1500, seed=6), make_scene(1500, seed=7)
    result = camsync.synchronize(a.cam1, b.cam2, rho=1.0, seed=1)
    assert not result.reliable
    assert not result.search.from_prior
    # The fallback's candidates: more than the prior's path tries, bounded by the prior's peaks.
    assert 2 * PRIOR_PEAKS < len(result.search.scan) <= 2 * FALLBACK_PEAKS


@pytest.mark.parametrize("seed", [3, 4])
def test_the_fallback_costs_a_few_times_the_priors_path_whatever_the_range(seed):
    # prior_peaks=0 goes straight to the fallback: the same answer as the prior's path on a pair
    # whose shift lies anywhere in +-3000 frames, with a bounded number of candidates (every shift
    # d apart would be over a thousand).
    beta = float(np.random.default_rng(seed).uniform(-3000, 3000))
    scene = make_scene(5000, beta=beta, seed=seed)
    fast = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=1)
    options = SyncOptions(search=SearchOptions(prior_peaks=0))
    fallback = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=1, options=options)
    assert fast.search.from_prior and not fallback.search.from_prior
    assert fallback.reliable and abs(fallback.beta - beta) < 0.05
    assert abs(fallback.beta - fast.beta) < 0.01
    assert len(fallback.search.scan) <= 2 * FALLBACK_PEAKS


@pytest.mark.slow
@pytest.mark.parametrize("where", ["stray sample", "gap"])
def test_far_frame_numbers_cost_nothing_and_change_nothing(where):
    beta = -500.3
    scene = make_scene(3000, beta=beta, seed=3)
    a, b = scene.cam1.tracks[0], scene.cam2.tracks[0]
    plain = camsync.synchronize(a, b, rho=1.0, seed=1)
    if where == "stray sample":
        far = camsync.synchronize(np.vstack([a, [[1e9, 10.0, 10.0]]]), np.vstack([b, [[1e12, 5.0, 5.0]]]),
                                  rho=1.0, seed=1)
        assert far.beta == pytest.approx(plain.beta, abs=1e-6)
        assert far.reliable and far.search.from_prior
        assert far.n_ransac < 50  # the prior path, as for the plain pair
    else:  # the second half of camera 1 a billion frames later: it maps there, or the first half does
        moved = a.copy()
        moved[1500:, 0] += 1e9
        far = camsync.synchronize(moved, b, rho=1.0, seed=1)
        i = moved[1500, 0] if far.beta < -1e8 else a[0, 0]
        true_j = (i - 1e9 if far.beta < -1e8 else i) + beta
        assert far.reliable and far.mapping(i) == pytest.approx(true_j, abs=0.05)
        # The halves are rival answers (1.5 times the other's support), too close for the prior's
        # path alone: the full search runs, on the shifts where the halves overlap camera 2 only.
        assert len(far.search.scan) < 2 * 2 * len(b) / far.search.d
