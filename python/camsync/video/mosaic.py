"""A moving camera's background model, held in its reference view (a mosaic that grows as the
camera pans): each frame is warped into it and compared there, per pixel a running mean and
variance (a single Gaussian, as one mode of OpenCV's MOG2); background entering the view for the
first time is learned, never detected."""

from __future__ import annotations

import cv2
import numpy as np

from .camera_motion import picture_corners

LEARN_FRAMES = 10  # frames a mosaic pixel is seen before it may hold a detection
VARIANCE_INIT, VARIANCE_MIN, VARIANCE_MAX = 15.0, 4.0, 75.0  # grey levels^2, MOG2's defaults
MAX_SPAN = 6  # the mosaic spans at most this many pictures across and down (memory stays bounded)


def _shift(dx: float, dy: float) -> np.ndarray:
    return np.array([[1.0, 0, dx], [0, 1.0, dy], [0, 0, 1.0]])


class MosaicBackground:
    """The background of pictures of `size` (width, height) in the reference view's pixels at
    the same scale; history (frames) and threshold (squared distance in variances) as MOG2's."""

    def __init__(self, size: tuple[int, int], history: int, threshold: float):
        self.size = size
        self.floor_rate = 1.0 / history
        self.threshold = threshold
        self.origin = np.zeros(2, int)  # the reference pixel at the mosaic's (0, 0)
        self.mean = np.zeros((0, 0), np.float32)
        self.variance = np.zeros((0, 0), np.float32)
        self.seen = np.zeros((0, 0), np.uint16)
        self.ones = np.full(size[::-1], 255, np.uint8)

    def apply(self, picture: np.ndarray, to_reference: np.ndarray) -> np.ndarray | None:
        """The foreground mask (255 where an object is) of a picture whose pixels to_reference
        maps to the reference view's; the model learns the picture. None where the picture
        falls outside the mosaic's bounds."""
        box = self._footprint(to_reference)
        if box is None:
            return None
        x0, y0, x1, y1 = box
        warp = _shift(-x0, -y0) @ to_reference
        size = (x1 - x0, y1 - y0)
        seen = cv2.warpPerspective(picture.astype(np.float32), warp, size, flags=cv2.INTER_LINEAR)
        inside = cv2.erode(cv2.warpPerspective(self.ones, warp, size, flags=cv2.INTER_NEAREST), None, iterations=2) > 0
        rows, cols = slice(y0 - self.origin[1], y1 - self.origin[1]), slice(x0 - self.origin[0], x1 - self.origin[0])
        foreground = self._learn(seen, inside, self.mean[rows, cols], self.variance[rows, cols], self.seen[rows, cols])
        return cv2.warpPerspective(foreground, warp, self.size, flags=cv2.INTER_NEAREST | cv2.WARP_INVERSE_MAP)

    def _learn(self, seen, inside, mean, variance, count) -> np.ndarray:
        """Foreground where a learned pixel is far from its mean; every pixel inside the picture
        then updated (in place: the arguments are views of the model)."""
        difference = seen - mean
        squared = difference * difference
        foreground = inside & (count >= LEARN_FRAMES) & (squared > self.threshold * variance)
        rate = np.maximum(1.0 / (count.astype(np.float32) + 1), self.floor_rate) * inside
        new = inside & (count == 0)
        mean += rate * difference
        variance += rate * (squared - variance)
        variance[new] = VARIANCE_INIT
        np.clip(variance, VARIANCE_MIN, VARIANCE_MAX, out=variance)
        count += (inside & (count < np.iinfo(np.uint16).max)).astype(np.uint16)
        return foreground.astype(np.uint8) * 255

    def _footprint(self, to_reference: np.ndarray):
        """The picture's box in the reference view (x0, y0, x1, y1), the mosaic grown to hold it;
        None when it would grow past its bounds."""
        xy = picture_corners(to_reference, *self.size)
        if xy is None:
            return None
        x0, y0 = np.floor(xy.min(axis=0)).astype(int) - 1
        x1, y1 = np.ceil(xy.max(axis=0)).astype(int) + 1
        if not self._grow(x0, y0, x1, y1):
            return None
        return x0, y0, x1, y1

    def _grow(self, x0: int, y0: int, x1: int, y1: int) -> bool:
        """Grow the mosaic (by half a picture beyond what is needed) to hold a box, within bounds."""
        have = self.origin[0], self.origin[1], self.origin[0] + self.mean.shape[1], self.origin[1] + self.mean.shape[0]
        if self.mean.size and x0 >= have[0] and y0 >= have[1] and x1 <= have[2] and y1 <= have[3]:
            return True
        pad_x, pad_y = self.size[0] // 2, self.size[1] // 2
        if not self.mean.size:
            have = (x0, y0, x1, y1)
        want = (min(have[0], x0 - pad_x), min(have[1], y0 - pad_y), max(have[2], x1 + pad_x), max(have[3], y1 + pad_y))
        if want[2] - want[0] > MAX_SPAN * self.size[0] or want[3] - want[1] > MAX_SPAN * self.size[1]:
            return False
        shape = (want[3] - want[1], want[2] - want[0])
        at = (have[1] - want[1], have[0] - want[0])
        self.mean = _placed(self.mean, shape, at, np.float32)
        self.variance = _placed(self.variance, shape, at, np.float32)
        self.seen = _placed(self.seen, shape, at, np.uint16)
        self.origin = np.array(want[:2])
        return True


def _placed(old: np.ndarray, shape, at, dtype) -> np.ndarray:
    """A zero array of shape with old copied in at (row, column)."""
    new = np.zeros(shape, dtype)
    new[at[0]:at[0] + old.shape[0], at[1]:at[1] + old.shape[1]] = old
    return new
