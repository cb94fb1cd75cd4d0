"""model="auto": F for a general scene, H for a plane or for two views of one centre, each choice
with its reason; the explicit models stay as they are."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import camsync
from camsync.synthetic import make_scene


def one_centre_pair(seed: int, beta: int = 37):
    """Camera 2 is camera 1 turned and zoomed about its centre (its picture through H = K2 R K1^-1),
    beta frames later, each with 0.5 px of noise."""
    scene = make_scene(1500, seed=seed, noise=0.0, outlier_ratio=0.0)
    K1 = np.array([[1000.0, 0, 500], [0, 1000, 500], [0, 0, 1]])
    K2 = np.array([[1400.0, 0, 500], [0, 1400, 500], [0, 0, 1]])
    H = K2 @ Rotation.from_euler("xyz", [3, -8, 10], degrees=True).as_matrix() @ np.linalg.inv(K1)
    rng = np.random.default_rng(seed)
    track = scene.cam1.tracks[0]
    mapped = np.column_stack([track[:, 1:3], np.ones(len(track))]) @ H.T
    x2 = mapped[:, :2] / mapped[:, 2:]
    cam1 = np.column_stack([track[:, 0], track[:, 1:3] + rng.normal(0, 0.5, (len(track), 2))])
    cam2 = np.column_stack([track[:, 0] + beta, x2 + rng.normal(0, 0.5, x2.shape)])
    return cam1, cam2, H


@pytest.mark.parametrize("seed", [0, 1])
def test_a_general_scene_is_f_with_its_reason(seed):
    scene = make_scene(1500, seed=seed)
    auto = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=3)
    explicit = camsync.synchronize(scene.cam1, scene.cam2, model="F", rho=1.0, seed=3)
    assert auto.model == "F" and "general scene" in auto.model_reason and explicit.model_reason is None
    assert auto.beta == explicit.beta and np.array_equal(auto.matrix, explicit.matrix)  # the same F run
    assert auto.to_dict()["model_reason"] == auto.model_reason and "chosen:" in auto.summary()


@pytest.mark.parametrize("seed", [0, 1])
def test_a_plane_is_h_and_right(seed):
    scene = make_scene(1500, model="H", seed=seed)
    result = camsync.synchronize(scene.cam1, scene.cam2, rho=1.0, seed=3)
    assert result.model == "H" and "a plane, a distant scene or one centre" in result.model_reason
    assert result.reliable and abs(result.beta - scene.beta) < 0.1


def test_two_views_of_one_centre_are_h_with_the_homography_of_the_turn():
    cam1, cam2, H = one_centre_pair(seed=2)
    result = camsync.synchronize(cam1, cam2, rho=1.0, seed=3)
    assert result.model == "H" and result.reliable and abs(result.beta - 37) < 0.1
    points = np.column_stack([cam1[:, 1:3], np.ones(len(cam1))])
    found, true = points @ result.matrix.T, points @ H.T
    gap = np.linalg.norm(found[:, :2] / found[:, 2:] - true[:, :2] / true[:, 2:], axis=1)
    assert np.median(gap) < 0.2 and gap.max() < 1.0  # px: the turn's homography, from 0.5 px noise


def test_auto_checks_both_models_options_before_any_work():
    scene = make_scene(200, seed=0)
    with pytest.raises(ValueError, match="error and solver belong to one model"):
        camsync.synchronize(scene.cam1, scene.cam2, options=camsync.SyncOptions(error="sampson"))
    with pytest.raises(ValueError, match="model must be one of"):
        camsync.synchronize(scene.cam1, scene.cam2, model="E")
