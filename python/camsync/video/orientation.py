"""The display rotation: coded pixels to the picture as displayed (pixel centres at integers)."""

from __future__ import annotations

import numpy as np


def displayed_points(points: np.ndarray, rotation: int, coded_shape: tuple[int, int]) -> np.ndarray:
    """(n, 2) coded (x, y) -> displayed (x, y) for a display rotating the coded picture `rotation`
    degrees counterclockwise (what np.rot90 does to the image array)."""
    if rotation == 0:
        return points
    height, width = coded_shape
    x, y = points[:, 0], points[:, 1]
    turned = {90: (y, width - 1 - x), 180: (width - 1 - x, height - 1 - y), 270: (height - 1 - y, x)}
    return np.column_stack(turned[rotation])


def coded_image(displayed: np.ndarray, rotation: int) -> np.ndarray:
    """A displayed-orientation image (a mask) turned back to the coded orientation."""
    return np.rot90(displayed, -(rotation // 90))


def displayed_homographies(homographies: np.ndarray, rotation: int, coded_shape: tuple[int, int]) -> np.ndarray:
    """(n, 3, 3) homographies between coded pixels turned into ones between displayed pixels."""
    basis = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    origin, x_axis, y_axis = displayed_points(basis, rotation, coded_shape)
    turn = np.array([[*(x_axis - origin), 0], [*(y_axis - origin), 0], [*origin, 1]]).T
    return turn @ homographies @ np.linalg.inv(turn)
