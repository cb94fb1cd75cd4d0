"""Moving objects in a camera's frames: background subtraction on a bilinear downscaled copy (MOG2's
Gaussian mixture in camsync's C++ core, or OpenCV's subtractors, or for a moving camera the
mosaic's in its reference view), cleaned by morphology; then, in the C++ core, blobs by connected
components with area limits, each blob's centre refined to sub-pixel precision on the
full-resolution luma."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from ..fields import check_fields, count_of_at_least, option
from ..native import MixtureBackground, downscale, find_blobs
from ..validate import check_non_negative, check_positive
from .mosaic import MosaicBackground
from .motion import scaling

SUBTRACTORS = ("mixture", "mog2", "knn")
NOISE_SIGMAS = 3.0  # full-resolution pixels count toward a centre where they differ from the background this much


@dataclass(frozen=True)
class DetectorSettings:
    """The detector's options (each field: its default, check and doc)."""

    subtractor: str = option("mixture", "The background subtractor: mixture (MOG2's Gaussian mixture, up to three "
                                        "modes a pixel, in camsync's C++ core: a fifth of OpenCV's time), or OpenCV's "
                                        "mog2 or knn.", choices=SUBTRACTORS)
    width: int = option(400, "Width in px of the downscaled copy it runs on (never upscaled).", count_of_at_least(16))
    history: int = option(500, "Frames of the subtractor's history.", count_of_at_least(1))
    var_threshold: float = option(25.0, "The subtractor's threshold (KNN's dist2Threshold for knn).", check_positive)
    min_area: float = option(4.0, "Smallest blob, full-resolution px^2.", check_non_negative)
    max_area: float = option(20000.0, "Largest blob, full-resolution px^2.", check_positive)
    opening: int = option(0, "Kernel size of the morphological opening on the downscaled mask (0: none).",
                          count_of_at_least(0))
    join: int = option(2, "Downscaled px of dilation after it, joining the fragments of one object (a slow "
                          "object's inside fades into the background).", count_of_at_least(0))
    margin: int = option(4, "Full-resolution px around a blob's box where its centre is refined.",
                         count_of_at_least(1))

    def __post_init__(self):
        check_fields(self, "detector.")
        if self.min_area > self.max_area:
            raise ValueError(f"detector.min_area must not exceed detector.max_area, got {self.min_area} and "
                             f"{self.max_area}")


@dataclass
class Detections:
    """One frame's blobs: centres (n, 2) in full-resolution coded pixels (pixel centres at
    integers) and areas (n,) in full-resolution px^2."""

    centres: np.ndarray
    areas: np.ndarray


def _subtractor(settings: DetectorSettings, size: tuple[int, int]):
    if settings.subtractor == "mixture":
        return MixtureBackground(*size, settings.history, settings.var_threshold)
    if settings.subtractor == "knn":
        return cv2.createBackgroundSubtractorKNN(settings.history, settings.var_threshold, False)
    return cv2.createBackgroundSubtractorMOG2(settings.history, settings.var_threshold, False)


class Detector:
    """Detections frame by frame for one video of coded size (height, width). ignore: an optional
    (height, width) bool array, True where nothing is detected (in coded orientation); moving:
    the background is held in the reference view (each frame then comes with its homography)."""

    def __init__(self, settings: DetectorSettings, shape: tuple[int, int], ignore: np.ndarray | None = None,
                 moving: bool = False):
        self.settings = settings
        self.shape = shape
        self.scale = min(1.0, settings.width / shape[1])
        self.small_size = (max(1, round(shape[1] * self.scale)), max(1, round(shape[0] * self.scale)))
        self.to_small = scaling(self.scale)
        self.subtractor = (MosaicBackground(self.small_size, settings.history, settings.var_threshold) if moving
                           else _subtractor(settings, self.small_size))
        self.mask = None  # the last frame's foreground, downscaled
        self.kernel = None if settings.opening == 0 else np.ones((settings.opening, settings.opening), np.uint8)
        self.joiner = None if settings.join == 0 else np.ones((2 * settings.join + 1,) * 2, np.uint8)
        self.keep = None
        if ignore is not None:
            small = cv2.resize(ignore.astype(np.uint8), self.small_size, interpolation=cv2.INTER_NEAREST)
            self.keep = (small == 0).astype(np.uint8)

    def __call__(self, luma: np.ndarray, to_reference: np.ndarray | None = None) -> Detections:
        """The frame's blobs; to_reference: a moving camera's homography of the frame (coded
        full-resolution pixels to the reference view's)."""
        small = downscale(luma, *self.small_size)
        if to_reference is None:
            mask = self.subtractor.apply(small)
        else:
            mask = self.subtractor.apply(small, self.to_small @ to_reference @ np.linalg.inv(self.to_small))
        if mask is None:
            self.mask = None
            return Detections(np.zeros((0, 2)), np.zeros(0))
        self.mask = mask
        if self.keep is not None:
            mask *= self.keep
        if self.kernel is not None:
            mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, self.kernel)
        joined = mask if self.joiner is None else cv2.dilate(mask, self.joiner)
        settings = self.settings
        centres, areas = find_blobs(mask, joined, luma, self.scale, settings.margin, settings.min_area,
                                    settings.max_area, NOISE_SIGMAS)
        return Detections(centres, areas)
