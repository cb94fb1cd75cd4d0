"""Random exact solver instances built in numpy, independently of the C++ problem generator."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


def _camera_pair(rng: np.random.Generator, pixel: bool):
    focal, center = (1000.0, 500.0) if pixel else (1.0, 0.0)
    K = np.array([[focal, 0, center], [0, focal, center], [0, 0, 1.0]])
    R = Rotation.from_rotvec(rng.uniform(-0.3, 0.3, 3)).as_matrix()
    t = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-0.3, 0.3)])
    speed = (8.0 if pixel else 0.008) * rng.uniform(0.5, 1.5)
    return K, R, t, speed


def _project(K, X):
    x = X @ K.T
    return x[:, :2] / x[:, 2:]


def _velocities(rng, n, speed):
    angle = rng.uniform(0, 2 * np.pi, n)
    return speed * np.column_stack([np.cos(angle), np.sin(angle)])


def _unit(M):
    return M / np.linalg.norm(M)


def fundamental_instance(n: int, seed: int, pixel: bool = True, beta: float | None = None):
    """(x1, x2, v, F, beta) with (x2 + beta v)^T F x1 = 0 for a random 3D scene."""
    rng = np.random.default_rng(seed)
    K, R, t, speed = _camera_pair(rng, pixel)
    beta = rng.uniform(-5, 5) if beta is None else beta
    X = np.column_stack([rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(4, 8, n)])
    v = _velocities(rng, n, speed)
    x1 = _project(K, X)
    x2 = _project(K, X @ R.T + t) - beta * v
    tx = np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])
    Ki = np.linalg.inv(K)
    return x1, x2, v, _unit(Ki.T @ tx @ R @ Ki), beta


def homography_instance(n: int, seed: int, pixel: bool = True, beta: float | None = None):
    """(x1, x2, v, H, beta) with H x1 ~ x2 + beta v for points on a random plane."""
    rng = np.random.default_rng(seed)
    K, R, t, speed = _camera_pair(rng, pixel)
    beta = rng.uniform(-5, 5) if beta is None else beta
    normal = _unit(np.array([rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 1.0]))
    distance = rng.uniform(5, 7)
    rays = np.column_stack([rng.uniform(-0.3, 0.3, n), rng.uniform(-0.3, 0.3, n), np.ones(n)])
    X = rays * (distance / (rays @ normal))[:, None]
    v = _velocities(rng, n, speed)
    x1 = _project(K, X)
    x2 = _project(K, X @ R.T + t) - beta * v
    H = K @ (R + np.outer(t, normal) / distance) @ np.linalg.inv(K)
    return x1, x2, v, _unit(H), beta


def model_distance(A, B):
    """Distance between two 3x3 models up to scale and sign."""
    A, B = _unit(A), _unit(B)
    return min(np.linalg.norm(A - B), np.linalg.norm(A + B))


def best_error(models, betas, model, beta):
    """The error of the best solution: model distance + |beta error| (inf without solutions)."""
    errors = [model_distance(m, model) + abs(b - beta) for m, b in zip(models, betas)]
    return min(errors, default=np.inf)
