"""Synthetic scenes in the paper's setting: a point moving along a smooth random 3D curve seen by
two 1000x1000 px cameras, ~8 px per frame, Gaussian noise, gross outliers, a known shift.

Camera 2's frame j shows the point at camera-1 time i = (j - beta) / rho, so that the truth is
j = rho * i + beta (docs/CONVENTIONS.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from ..tracks.container import Tracks


@dataclass
class Scene:
    cam1: Tracks
    cam2: Tracks
    model: str  # "F" or "H"
    matrix: np.ndarray  # the true F or H, camera 1 -> camera 2, unit Frobenius norm
    beta: float
    rho: float
    K: np.ndarray  # shared intrinsics
    R: np.ndarray  # camera 2's rotation: X2 = R X1 + t
    t: np.ndarray


def _look_at(center: np.ndarray, target: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """R, t of a camera at `center` looking at `target` (world -> camera: X_c = R X + t)."""
    z = target - center
    z /= np.linalg.norm(z)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R = np.vstack([x, y, z])
    return R, -R @ center


def _smooth_curve(rng: np.random.Generator, n_terms: int = 6):
    """A random smooth closed-form curve c(t) in a ~4 m box around the origin."""
    frequencies = rng.uniform(0.1, 0.6, (n_terms, 3))
    phases = rng.uniform(0, 2 * np.pi, (n_terms, 3))
    amplitudes = rng.uniform(0.3, 1.0, (n_terms, 3)) / np.arange(1, n_terms + 1)[:, None]

    def curve(t):
        t = np.asarray(t)[:, None, None]
        return (amplitudes * np.sin(frequencies * t + phases)).sum(axis=1)

    return curve


def _loop_curve(rng: np.random.Generator, drift: float = 0.0):
    """A random closed loop c(t) of period 2 pi (three harmonics, ~4 m box), shifted by `drift`
    metres along a random direction per lap."""
    phases = rng.uniform(0, 2 * np.pi, (3, 3))
    amplitudes = rng.uniform(0.5, 1.0, (3, 3)) / np.arange(1, 4)[:, None]
    harmonics = np.arange(1, 4)[:, None]
    direction = rng.standard_normal(3)
    direction /= np.linalg.norm(direction)

    def curve(t):
        t = np.asarray(t)
        loop = (amplitudes * np.sin(harmonics * t[:, None, None] + phases)).sum(axis=1)
        return loop + drift * (t / (2 * np.pi))[:, None] * direction

    return curve


def _project(K, R, t, X):
    x = (X @ R.T + t) @ K.T
    return x[:, :2] / x[:, 2:]


def _curve_step(project, path, speed: float) -> float:
    """Curve time per frame so that `project` sees ~speed px per frame."""
    probe = np.linspace(0, 20, 2001)
    pixels_per_unit = np.median(np.linalg.norm(np.diff(project(path(probe)), axis=0), axis=1)) / 0.01
    return speed / pixels_per_unit


def _corrupt(rng, x, noise: float, outlier_ratio: float) -> None:
    """Gaussian noise, and a fraction of samples replaced by random image points, in place."""
    x += noise * rng.standard_normal(x.shape)
    outliers = rng.random(len(x)) < outlier_ratio
    x[outliers] = rng.uniform(0, 1000, (int(outliers.sum()), 2))


@dataclass(frozen=True)
class Flight:
    """How make_scene's point flies, where not along a smooth random curve. period: a closed loop,
    once every `period` frames of camera 1 (the speed then follows from the loop's size), moving by
    `drift` metres per lap. twin: a 3D offset (metres) of a second object that flies the same path
    rigidly translated (formation flight); each camera then has two tracks, camera 1 [object, twin]
    and camera 2 [twin, object]."""

    period: float | None = None
    drift: float = 0.0
    twin: tuple[float, float, float] | None = None


def make_scene(n_frames: int = 1000, *, model: str = "F", beta: float | None = None, rho: float = 1.0,
               noise: float = 0.5, outlier_ratio: float = 0.1, speed: float = 8.0, max_shift: float = 50.0,
               seed: int | None = None, flight: Flight = Flight()) -> Scene:
    """Two cameras (1000x1000 px, focal 1000 px) observing one moving point for n_frames frames each.

    model "H" keeps the point on a plane. beta defaults to a uniform draw in [-max_shift, max_shift].
    noise: Gaussian pixel noise; outlier_ratio: fraction of each camera's samples replaced by random
    image points; speed: median image speed in camera 1, px per frame; flight: a loop or a twin.
    """
    if model not in ("F", "H"):
        raise ValueError(f"model must be 'F' or 'H', got {model!r}")
    rng = np.random.default_rng(seed)
    beta = float(rng.uniform(-max_shift, max_shift)) if beta is None else float(beta)
    K, (R1, t1), (R2, t2) = _camera_pair(rng)
    period, twin = flight.period, flight.twin
    curve = _smooth_curve(rng) if period is None else _loop_curve(rng, flight.drift)
    normal = _plane_normal(rng) if model == "H" else None
    path = _on_plane(curve, normal)

    def project(R, t, X):
        return _project(K, R, t, X)

    dt = _curve_step(lambda X: project(R1, t1, X), path, speed) if period is None else 2 * np.pi / period

    frames = np.arange(n_frames, dtype=float)
    offsets = [np.zeros(3)] + ([] if twin is None else [np.asarray(twin, dtype=float)])
    views = {1: [], 2: []}
    for offset in offsets:
        for camera, (R, t), time in ((1, (R1, t1), frames), (2, (R2, t2), (frames - beta) / rho)):
            x = project(R, t, path(time * dt) + offset)
            _corrupt(rng, x, noise, outlier_ratio)
            views[camera].append(np.column_stack([frames, x]))
    R, t, matrix = _true_model(K, (R1, t1), (R2, t2), normal)
    cam1, cam2 = Tracks(views[1], "cam1"), Tracks(views[2][::-1], "cam2")
    return Scene(cam1, cam2, model, matrix, beta, rho, K, R, t)


def _camera_pair(rng):
    """K and the poses (R, t) of camera 1 at 10 m looking at the origin and of camera 2 about
    30-50 degrees around it."""
    K = np.array([[1000.0, 0, 500], [0, 1000.0, 500], [0, 0, 1]])
    R1, t1 = _look_at(np.array([0.0, 0.0, -10.0]), np.zeros(3))
    angle = rng.uniform(0.5, 0.9) * rng.choice([-1, 1])
    center2 = Rotation.from_rotvec([0.0, angle, 0.0]).apply([0.0, 0.0, -10.0]) + rng.uniform(-1, 1, 3)
    R2, t2 = _look_at(center2, rng.uniform(-0.3, 0.3, 3))
    return K, (R1, t1), (R2, t2)


def _plane_normal(rng) -> np.ndarray:
    normal = np.array([0.0, 0.0, 1.0]) + rng.uniform(-0.3, 0.3, 3)
    return normal / np.linalg.norm(normal)


def _on_plane(curve, normal):
    """The curve, or (normal given) its projection onto the plane normal . X = 0."""
    if normal is None:
        return curve
    return lambda t: curve(t) - np.outer(curve(t) @ normal, normal)


def _true_model(K, pose1, pose2, normal):
    """(R, t) of camera 2 relative to camera 1 and the unit-norm F, or H of the plane
    normal . X = 0 when a normal is given (camera 1 -> camera 2)."""
    (R1, t1), (R2, t2) = pose1, pose2
    R = R2 @ R1.T
    t = t2 - R @ t1
    if normal is not None:
        # Plane normal . X = 0 in world coordinates is n1 . X1 = d1 in camera 1's.
        n1 = R1 @ normal
        matrix = K @ (R + np.outer(t, n1) / (n1 @ t1)) @ np.linalg.inv(K)
    else:
        tx = np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])
        Ki = np.linalg.inv(K)
        matrix = Ki.T @ tx @ R @ Ki
    return R, t, matrix / np.linalg.norm(matrix)


@dataclass
class NetworkScene:
    cams: list[Tracks]
    rho: np.ndarray  # camera k's frame = rho[k] * t + beta[k], t in frames of camera 0
    beta: np.ndarray
    fps: list[float]

    def mapping(self, a: int, b: int) -> tuple[float, float]:
        """(rho, beta) with camera-a frame i <-> camera-b frame rho * i + beta."""
        rho = self.rho[b] / self.rho[a]
        return float(rho), float(self.beta[b] - rho * self.beta[a])


def make_network(n_cameras: int = 4, n_frames: int = 1000, *, fps=None, max_shift: float = 200.0,
                 noise: float = 0.5, outlier_ratio: float = 0.05, speed: float = 8.0,
                 seed: int | None = None) -> NetworkScene:
    """n_cameras (1000x1000 px, focal 1000 px) around one point moving along a smooth 3D curve,
    each recording n_frames frames at its fps (default 30 for all) with a random start within
    +-max_shift frames of camera 0's."""
    rng = np.random.default_rng(seed)
    fps = [30.0] * n_cameras if fps is None else [float(f) for f in fps]
    if len(fps) != n_cameras:
        raise ValueError(f"got {len(fps)} frame rates for {n_cameras} cameras")
    K = np.array([[1000.0, 0, 500], [0, 1000.0, 500], [0, 0, 1]])
    poses = []
    for k in range(n_cameras):
        angle = 2 * np.pi * k / n_cameras * 0.35 + rng.uniform(-0.1, 0.1)
        center = Rotation.from_rotvec([0.0, angle, 0.0]).apply([0.0, 0.0, -10.0]) + rng.uniform(-1, 1, 3)
        poses.append(_look_at(center, rng.uniform(-0.3, 0.3, 3)))
    curve = _smooth_curve(rng)
    dt = _curve_step(lambda X: _project(K, *poses[0], X), curve, speed)
    rho = np.array([f / fps[0] for f in fps])
    beta = np.concatenate([[0.0], rng.uniform(-max_shift, max_shift, n_cameras - 1)])
    cams = []
    for k, (R, t) in enumerate(poses):
        frames = np.arange(n_frames, dtype=float)
        x = _project(K, R, t, curve((frames - beta[k]) / rho[k] * dt))
        _corrupt(rng, x, noise, outlier_ratio)
        cams.append(Tracks(np.column_stack([frames, x]), f"cam{k}"))
    return NetworkScene(cams, rho, beta, fps)


@dataclass
class MultiScene:
    """Several objects seen by two cameras as unmatched tracks: objects1[k] (objects2[k]) is the
    object that track k of camera 1 (2) sees, -1 for a clutter track."""

    cam1: Tracks
    cam2: Tracks
    objects1: np.ndarray
    objects2: np.ndarray
    model: str
    matrix: np.ndarray
    beta: float
    rho: float

    @property
    def covisible(self) -> set[int]:
        return set(self.objects1[self.objects1 >= 0]) & set(self.objects2[self.objects2 >= 0])

    def covisible_samples(self) -> list[tuple[int, int, int]]:
        """(track of camera 1, its sample, track of camera 2) for every camera-1 sample of an
        object whose camera-2 track of the same object spans the true frame rho * i + beta."""
        out = []
        for a, (track, obj) in enumerate(zip(self.cam1.tracks, self.objects1)):
            if obj < 0:
                continue
            j = self.rho * track[:, 0] + self.beta
            for b, (other, obj2) in enumerate(zip(self.cam2.tracks, self.objects2)):
                if obj2 == obj:
                    out += [(a, int(k), b) for k in np.flatnonzero((j >= other[0, 0]) & (j <= other[-1, 0]))]
        return out

    def right_share(self, pairs) -> float:
        """The share of the co-visible camera-1 samples whose track is matched to the camera-2
        track that sees the same object then (pairs: (track of camera 1, track of camera 2));
        NaN when nothing is co-visible."""
        samples, chosen = self.covisible_samples(), set(pairs)
        return float(np.mean([(a, b) in chosen for a, _, b in samples])) if samples else float("nan")


def _fragments(rng, frames: np.ndarray, mean_length: float) -> list[np.ndarray]:
    """Index arrays of the pieces of a run of frames, cut at random with gaps of 3-30 frames."""
    pieces, start = [], 0
    while start < len(frames):
        length = int(rng.exponential(mean_length)) + 20
        pieces.append(np.arange(start, min(start + length, len(frames))))
        start += length + int(rng.integers(3, 31))
    return pieces


def clutter_track(rng, first: int, length: int, speed: float, size=(1000, 1000)) -> np.ndarray:
    """A random-walk track of `length` samples from frame `first` (rows [frame, x, y]): a smoothly
    turning walk of about `speed` px per frame inside an image of `size` (width, height),
    reflected at its borders."""
    turns = np.cumsum(rng.normal(0, 0.15, length))
    heading = rng.uniform(0, 2 * np.pi) + turns
    steps = speed * rng.uniform(0.5, 1.5) * np.column_stack([np.cos(heading), np.sin(heading)])
    extent = np.array(size, dtype=float) - 1
    walk = rng.uniform(0.2, 0.8, 2) * extent + np.cumsum(steps, axis=0)
    folded = np.abs(np.mod(walk, 2 * extent) - extent)  # reflected at 0 and at the far border
    points = extent - folded
    return np.column_stack([np.arange(first, first + length, dtype=float), points])


@dataclass(frozen=True)
class Sightings:
    """How make_multi_scene's cameras see its objects: each object with probability `visible`, its
    tracks cut into fragments of about `fragment_length` frames, with n_clutter random-walk tracks
    besides."""

    visible: float = 0.7
    fragment_length: float = 300.0
    n_clutter: int = 5


def make_multi_scene(n_frames: int = 2000, n_objects: int = 8, *, model: str = "F", beta: float | None = None,
                     rho: float = 1.0, noise: float = 0.5, speed: float = 6.0, max_shift: float | None = None,
                     seed: int | None = None, sightings: Sightings = Sightings()) -> MultiScene:
    """Two 1000x1000 px cameras (as make_scene) watching n_objects moving along their own smooth 3D
    curves (model "H": all on one plane), each for a random part of the recording, seen as
    `sightings` says (fragments and clutter, shuffled). beta defaults to a draw within max_shift
    (default: a third of the recording)."""
    if model not in ("F", "H"):
        raise ValueError(f"model must be 'F' or 'H', got {model!r}")
    rng = np.random.default_rng(seed)
    max_shift = n_frames / 3 if max_shift is None else max_shift
    beta = float(rng.uniform(-max_shift, max_shift)) if beta is None else float(beta)
    K, pose1, pose2 = _camera_pair(rng)
    normal = _plane_normal(rng) if model == "H" else None
    tracks = {1: [], 2: []}
    objects = {1: [], 2: []}
    for obj in range(n_objects):
        curve = _smooth_curve(rng)
        centre = rng.uniform(-2.5, 2.5, 3) * np.array([1.0, 1.0, 0.5])
        path = _on_plane(lambda time, curve=curve, centre=centre: 0.6 * curve(time) + centre, normal)
        dt = _curve_step(lambda X: _project(K, *pose1, X), path, speed)
        life = np.sort(rng.uniform(-0.2, 1.2, 2) * n_frames)
        for camera, (Rc, tc) in ((1, pose1), (2, pose2)):
            if rng.random() > sightings.visible:
                continue
            frames = np.arange(n_frames, dtype=float)
            own = frames if camera == 1 else (frames - beta) / rho  # camera-1 time of each frame
            frames = frames[(own >= life[0]) & (own <= life[1])]
            own = frames if camera == 1 else (frames - beta) / rho
            x = _project(K, Rc, tc, path(own * dt))
            inside = (x >= 0).all(axis=1) & (x < 1000).all(axis=1)
            frames, x = frames[inside], x[inside] + noise * rng.standard_normal((int(inside.sum()), 2))
            for piece in _fragments(rng, frames, sightings.fragment_length):
                if len(piece) >= 20:
                    tracks[camera].append(np.column_stack([frames[piece], x[piece]]))
                    objects[camera].append(obj)
    for camera in (1, 2):
        for _ in range(sightings.n_clutter):
            length = int(rng.integers(100, 400))
            tracks[camera].append(clutter_track(rng, int(rng.integers(0, n_frames - length)), length, speed))
            objects[camera].append(-1)
    out = []
    for camera in (1, 2):
        order = rng.permutation(len(tracks[camera]))
        out.append((Tracks([tracks[camera][k] for k in order], f"cam{camera}"), np.array(objects[camera])[order]))
    matrix = _true_model(K, pose1, pose2, normal)[2]
    return MultiScene(out[0][0], out[1][0], out[0][1], out[1][1], model, matrix, beta, rho)
