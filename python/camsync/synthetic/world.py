"""A textured 3D world for rendered cameras, and the paths of cameras that move.

The world is a ground plane, box buildings behind the scene and a far sky, each face a textured
rectangle drawn through its plane's homography (exact for any camera pose, translation
included), far faces first. A CameraPath pans, tilts, rolls and zooms a camera about its centre,
adds a hand's tremor and, optionally, sways the centre sideways (parallax).

World axes as the scenes': y points down, the cameras look along +z at the origin.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from scipy.spatial.transform import Rotation

GROUND_Y = 3.0  # metres below the origin: the cameras stand 2-4 m above it
NEAR = 0.05  # metres: faces are clipped to this depth in front of a camera
TREMOR_HZ = (1.0, 6.0)  # a hand's tremor, its band


@dataclass(frozen=True)
class CameraPath:
    """How a rendered camera moves over its clock: pan, tilt and roll (degrees, the amplitudes of
    slow sweeps, one per `period` seconds), zoom (the focal length's largest factor, reached and
    released smoothly), tremor (degrees RMS of a hand's shake, 1-6 Hz) and sway (metres: the
    amplitude of the centre's sideways motion; 0 keeps the centre fixed)."""

    pan: float = 0.0
    tilt: float = 0.0
    roll: float = 0.0
    zoom: float = 1.0
    tremor: float = 0.0
    sway: float = 0.0
    period: float = 8.0


class Poses:
    """A camera's intrinsics and pose over its clock: (K, R, t) arrays for an array of times,
    X_cam = R X + t; still when path is None."""

    def __init__(self, K: np.ndarray, R: np.ndarray, t: np.ndarray, path: CameraPath | None, seed: int = 0):
        self.K, self.R, self.centre, self.path = K, R, -R.T @ t, path
        rng = np.random.default_rng(seed)
        self.tremor_hz = rng.uniform(*TREMOR_HZ, (6, 3))
        self.tremor_phase = rng.uniform(0, 2 * np.pi, (6, 3))

    def __call__(self, times) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        times = np.atleast_1d(np.asarray(times, dtype=float))
        n = len(times)
        if self.path is None:
            return np.repeat(self.K[None], n, 0), np.repeat(self.R[None], n, 0), np.tile(-self.R @ self.centre, (n, 1))
        p = self.path
        sweep = np.sin(2 * np.pi * times / p.period)
        shake = np.sin(2 * np.pi * self.tremor_hz[None] * times[:, None, None] + self.tremor_phase[None]).sum(axis=1)
        shake *= p.tremor / np.sqrt(self.tremor_hz.shape[0] / 2)  # RMS of a sum of unit sines: sqrt(m / 2)
        angles = np.column_stack([p.pan * sweep, p.tilt * np.sin(2 * np.pi * times / (1.3 * p.period)),
                                  p.roll * np.sin(2 * np.pi * times / (0.7 * p.period))]) + shake
        turn = Rotation.from_euler("yxz", np.radians(angles)).as_matrix()  # about the camera's own axes
        R = turn @ self.R
        focal = 1 + (p.zoom - 1) * (1 - np.cos(2 * np.pi * times / p.period)) / 2
        K = np.repeat(self.K[None], n, 0)
        K[:, 0, 0] *= focal
        K[:, 1, 1] *= focal
        side = p.sway * np.sin(2 * np.pi * times / (0.9 * p.period))
        centres = self.centre[None] + side[:, None] * self.R[0][None]
        return K, R, -np.einsum("nij,nj->ni", R, centres)


def project(poses: tuple[np.ndarray, np.ndarray, np.ndarray], X: np.ndarray) -> np.ndarray:
    """(n, 3) points, each seen at its own pose of poses (n of each) -> (n, 2) pixels (NaN behind)."""
    K, R, t = poses
    camera = np.einsum("nij,nj->ni", R, X) + t
    x = np.einsum("nij,nj->ni", K, camera)
    out = x[:, :2] / x[:, 2:]
    out[camera[:, 2] <= NEAR] = np.nan
    return out


def _texture(rng, shape, scales, contrast: float) -> np.ndarray:
    """Smooth noise summed over scales (px), of spread `contrast` grey levels."""
    total = np.zeros(shape, np.float32)
    for scale in scales:
        noise = cv2.GaussianBlur(rng.standard_normal(shape).astype(np.float32), (0, 0), scale)
        total += noise / (noise.std() + 1e-9)
    return contrast * total / (total.std() + 1e-9)


@dataclass
class _Face:
    """A textured rectangle: texture pixel (col, row) at world origin + col * u + row * v."""

    origin: np.ndarray
    u: np.ndarray
    v: np.ndarray
    texture: np.ndarray
    outward: np.ndarray | None = None  # a wall's outward normal (drawn when it faces the camera)

    def corners(self) -> np.ndarray:
        h, w = self.texture.shape
        return np.array([self.origin, self.origin + w * self.u, self.origin + w * self.u + h * self.v,
                         self.origin + h * self.v])


def _facade(rng, width_px: int, height_px: int) -> np.ndarray:
    """A building's wall: a base grey, noise, and rows of darker windows."""
    base = rng.uniform(95, 175)
    wall = base + _texture(rng, (height_px, width_px), (1.5, 6), 12)
    step = int(rng.integers(18, 30))
    for row in range(step // 2, height_px - step // 2, step):
        for col in range(step // 3, width_px - step // 2, step):
            wall[row:row + step // 2, col:col + step // 2] = base * rng.uniform(0.6, 0.8)
    return wall


class World:
    """The ground (0.05 m a texture pixel), 7 buildings behind the scene and a far sky."""

    def __init__(self, rng: np.random.Generator):
        ground = 125 + _texture(rng, (1600, 2000), (3, 10, 40), 32)
        sky = 205 - 60 * np.linspace(0, 1, 300, dtype=np.float32)[::-1, None] + _texture(rng, (300, 800), (8, 30), 6)
        self.backdrop = [_Face(np.array([-12000.0, -3000.0, 2000.0]), np.array([30.0, 0, 0]), np.array([0, 11.0, 0]),
                               sky)] + _ground_strips(ground)
        self.walls = []
        for _ in range(7):
            self.walls += _building(rng, rng.uniform(-30, 30), rng.uniform(14, 40), rng.uniform(4, 10),
                                    rng.uniform(4, 10), rng.uniform(4, 14))

    def image(self, K: np.ndarray, R: np.ndarray, t: np.ndarray, size: tuple[int, int]) -> np.ndarray:
        """The world seen by one camera pose, (height, width) float32 grey levels."""
        image = np.zeros(size[::-1], np.float32)
        centre = -R.T @ t
        walls = sorted(self.walls, key=lambda f: -np.linalg.norm(f.corners().mean(axis=0) - centre))
        for face in self.backdrop + [f for f in walls if f.outward @ (centre - f.corners().mean(axis=0)) > 0]:
            _draw_face(image, face, K, R, t)
        return image


GROUND_BLUR = ((10.0, 0.0), (25.0, 2.0), (80.0, 5.0))  # (farthest z in metres, blur in texture px) of its strips


def _ground_strips(texture: np.ndarray) -> list[_Face]:
    """The ground from z = -30 m to 50 m in strips, the farther ones blurred more: a lens's and
    the sensor's low pass, without which the far ground's fine texture shimmers as a camera moves."""
    pixel, start, faces = 0.05, -30.0, []
    for far, blur in GROUND_BLUR:
        rows = slice(int((start + 30) / pixel), int((min(far, 50.0) + 30) / pixel))
        strip = texture[rows] if blur == 0 else cv2.GaussianBlur(texture, (0, 0), blur)[rows]
        faces.append(_Face(np.array([-50.0, GROUND_Y, start]), np.array([pixel, 0, 0]), np.array([0, 0, pixel]),
                           np.ascontiguousarray(strip)))
        start = far
        if far >= 50:
            break
    return faces


def _building(rng, x: float, z: float, width: float, depth: float, height: float) -> list[_Face]:
    """A box standing on the ground: its four walls (the roof is not seen from the ground)."""
    px = 0.1  # metres a texture pixel
    top = GROUND_Y - height
    corners = [np.array([x, top, z]), np.array([x + width, top, z]), np.array([x + width, top, z + depth]),
               np.array([x, top, z + depth])]
    centre = np.array([x + width / 2, top, z + depth / 2])
    down = np.array([0, px, 0.0])
    faces = []
    for a, b in zip(corners, corners[1:] + corners[:1]):
        length = np.linalg.norm(b - a)
        across = (b - a) / length * px
        outward = np.cross(across, down)
        if outward @ ((a + b) / 2 - centre) < 0:
            outward = -outward
        faces.append(_Face(a, across, down, _facade(rng, int(length / px), int(height / px)), outward))
    return faces


def _clipped(points: np.ndarray, axis: int, bound: float, above: bool = True) -> np.ndarray:
    """A convex polygon clipped to points[:, axis] >= bound (or <= bound), Sutherland-Hodgman."""
    sign = 1.0 if above else -1.0
    out = []
    for a, b in zip(points, np.roll(points, -1, axis=0)):
        da, db = sign * (a[axis] - bound), sign * (b[axis] - bound)
        if da >= 0:
            out.append(a)
        if (da >= 0) != (db >= 0):
            out.append(a + da / (da - db) * (b - a))
    return np.array(out).reshape(-1, points.shape[1])


def _on_picture(pixels: np.ndarray, width: int, height: int) -> np.ndarray:
    """A projected polygon clipped to a px beyond the picture (fast to fill, whatever its size)."""
    for axis, low, high in ((0, -2.0, width + 2.0), (1, -2.0, height + 2.0)):
        pixels = _clipped(_clipped(pixels, axis, low), axis, high, above=False)
        if len(pixels) < 3:
            break
    return pixels


def _draw_face(image: np.ndarray, face: _Face, K, R, t) -> None:
    """Paint a face into image through its plane's homography, its edges anti-aliased."""
    polygon = _clipped(face.corners() @ R.T + t, 2, NEAR)
    if len(polygon) < 3:
        return
    pixels = polygon @ K.T
    height, width = image.shape
    pixels = _on_picture(pixels[:, :2] / pixels[:, 2:], width, height)
    if len(pixels) < 3:
        return
    x0, y0 = np.maximum(np.floor(pixels.min(axis=0)).astype(int) - 1, 0)
    x1, y1 = np.minimum(np.ceil(pixels.max(axis=0)).astype(int) + 2, (width, height))
    if x1 <= x0 or y1 <= y0:
        return
    plane = K @ np.column_stack([R @ face.u, R @ face.v, R @ face.origin + t])  # texture pixel -> image pixel
    shifted = np.array([[1.0, 0, -x0], [0, 1, -y0], [0, 0, 1]]) @ plane
    paint = cv2.warpPerspective(face.texture, shifted, (x1 - x0, y1 - y0), flags=cv2.INTER_LINEAR,
                                borderMode=cv2.BORDER_REPLICATE)
    cover = np.zeros((y1 - y0, x1 - x0), np.uint8)
    corners = np.round((pixels - [x0, y0]) * 16).astype(np.int32)
    cv2.fillConvexPoly(cover, corners, 255, cv2.LINE_AA, shift=4)
    alpha = cover.astype(np.float32) / 255
    region = image[y0:y1, x0:x1]
    region += alpha * (paint - region)
