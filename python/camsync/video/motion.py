"""A moving camera's frames mapped to one reference view: corners of the static background
followed from a keyframe (pyramidal Lucas-Kanade, ORB where that fails), one robust homography per
frame (OpenCV's USAC MAGSAC), keyframes chained and re-anchored against the earliest keyframe that
still overlaps, so that a camera panning back and forth does not drift.

The reference view is the first frame's picture extended as a plane (a mosaic's coordinates):
exact for rotation and zoom about the camera's centre, an approximation for a camera that
translates, whose parallax is measured (the background's residual after the homography).
Homographies map coded full-resolution pixels (pixel centres at integers) of a frame to the
reference view's."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from .camera_motion import apply, picture_corners

SHRINK = cv2.INTER_LINEAR  # how frames are downscaled (INTER_AREA: a third slower, hardly more precise)
WIDTH = 640  # px of the copy the corners are followed on (never upscaled)
CORNERS = 400  # corners of a keyframe
MIN_POINTS = 24  # followed corners below which a frame's homography is not trusted
ORB_MIN_POINTS = 60  # ... and ORB matches (of 1000 features: far more of them are chance matches)
KEEP_SHARE = 0.5  # a new keyframe when fewer of its corners than this share are still followed
MIN_OVERLAP = 0.6  # ... or when less of it than this share is still in the picture
MAX_ZOOM = 1.3  # ... or when the picture is zoomed this much against it, either way
THRESHOLD = 1.0  # MAGSAC's inlier threshold, px of the copy
ANCHOR_OVERLAP = 0.5  # an earlier keyframe is an anchor where it covers this share of the new one
MAX_KEYFRAMES = 48  # kept as anchors (the earliest and the most recent)
EDGE = 12  # px of the copy: corners predicted this near the frame's edge (or beyond it) are not followed
LK_WINDOW, LK_LEVELS = 15, 2  # Lucas-Kanade's window (px of the copy) and pyramid levels
LK_CRITERIA = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 30, 0.001)
RESIDUAL_PERCENTILE = 50  # of the followed corners' distances to the homography: the background's residual
MAX_REACH = 2.5  # pictures from the reference's centre that a frame's corners may land (the mosaic holds 6 across)
PROBE_EVERY = 10  # frames between measures of the residual against an early keyframe


def scaling(scale: float) -> np.ndarray:
    """Full-resolution pixel -> downscaled pixel (cv2.resize's pixel-centre convention)."""
    offset = 0.5 * scale - 0.5
    return np.array([[scale, 0, offset], [0, scale, offset], [0, 0, 1.0]])


def _normalized(H: np.ndarray) -> np.ndarray:
    return H / H[2, 2]


@dataclass
class _Keyframe:
    image: np.ndarray  # the downscaled luma
    corners: np.ndarray  # (n, 2) in its downscaled pixels
    to_reference: np.ndarray  # its downscaled pixels -> the reference view's downscaled pixels
    orb: tuple | None = None  # (keypoints' positions, descriptors), computed when first needed


@dataclass
class FrameMotion:
    """One frame's motion: to_reference maps its coded full-resolution pixels to the reference
    view's (None: motion lost), residual the background's residual in full-resolution px against
    an early keyframe (NaN where it was not measured), points the corners that were followed."""

    to_reference: np.ndarray | None
    residual: float
    points: int


def _corners(image: np.ndarray, ignore: np.ndarray | None) -> np.ndarray:
    """A keyframe's corners, none on the moving objects (ignore: nonzero there, any scale)."""
    keep = None
    if ignore is not None:
        keep = cv2.resize((cv2.dilate(ignore, None) == 0).astype(np.uint8), image.shape[::-1],
                          interpolation=cv2.INTER_NEAREST)
    found = cv2.goodFeaturesToTrack(image, CORNERS, 0.01, max(4.0, image.shape[1] / 50), mask=keep, blockSize=5)
    return np.zeros((0, 2), np.float32) if found is None else found.reshape(-1, 2)


def _overlap(H: np.ndarray, shape: tuple[int, int]) -> float:
    """The share of a picture of `shape` that H (its pixels -> another picture's of that shape)
    keeps inside that picture, from a grid of points."""
    height, width = shape
    ys, xs = np.mgrid[0:height:height / 8, 0:width:width / 8]
    mapped = apply(H, np.column_stack([xs.ravel(), ys.ravel()]))
    inside = (mapped[:, 0] >= 0) & (mapped[:, 0] < width) & (mapped[:, 1] >= 0) & (mapped[:, 1] < height)
    return float(inside.mean())


def _zoom(H: np.ndarray) -> float:
    linear = H[:2, :2] / H[2, 2]
    return float(np.sqrt(abs(np.linalg.det(linear))))


class MotionEstimator:
    """Feed it each frame's coded luma in order (__call__ -> FrameMotion). ignore: the frame's
    moving objects at the estimator's scale (nonzero), kept out of new keyframes' corners."""

    def __init__(self, shape: tuple[int, int]):
        self.scale = min(1.0, WIDTH / shape[1])
        self.small_size = (max(16, round(shape[1] * self.scale)), max(16, round(shape[0] * self.scale)))
        self.to_small = scaling(self.scale)
        self.keyframes: list[_Keyframe] = []
        self.key: _Keyframe | None = None
        self.from_key = np.eye(3)  # the key's pixels -> the last followed frame's
        self.velocity = np.eye(3)  # the last frame-to-frame motion, for the next frame's prediction
        self.count = 0  # frames seen

    def __call__(self, luma: np.ndarray, ignore: np.ndarray | None = None) -> FrameMotion:
        small = cv2.resize(luma, self.small_size, interpolation=SHRINK)
        self.count += 1
        if self.key is None:
            self._new_key(small, np.eye(3), ignore)
            return self._motion(np.eye(3), 0.0, len(self.key.corners))
        found = self._follow(self.key, small, self.velocity @ self.from_key)
        if found is None:
            found = self._match(self.key, small)
        if found is None:
            return self._recover(small)
        from_key, _, points = found
        self.velocity = from_key @ np.linalg.inv(self.from_key)
        self.from_key = from_key
        to_reference = self.key.to_reference @ np.linalg.inv(from_key)
        if not self._within(to_reference):
            return FrameMotion(None, float("nan"), points)
        residual = self._probe(small, to_reference) if self.count % PROBE_EVERY == 0 else float("nan")
        if self._worn(from_key, points):
            self._new_key(small, to_reference, ignore)
        return self._motion(to_reference, residual, points)

    def _motion(self, small_to_reference: np.ndarray, residual: float, points: int) -> FrameMotion:
        full = np.linalg.inv(self.to_small) @ small_to_reference @ self.to_small
        return FrameMotion(_normalized(full), residual / self.scale, points)

    def _within(self, to_reference: np.ndarray) -> bool:
        """Whether the picture lands in the reference view's plane within MAX_REACH pictures of
        it (a camera turned farther, towards 90 degrees, is beyond what one plane can hold)."""
        width, height = self.small_size
        xy = picture_corners(to_reference, width, height)
        reach = MAX_REACH * np.array([width, height])
        return xy is not None and bool((np.abs(xy - [width / 2, height / 2]) <= reach).all())

    def _probe(self, small: np.ndarray, to_reference: np.ndarray) -> float:
        """The background's residual after the best single homography between the frame and the
        earliest kept keyframe that covers it: the parallax a camera's translation since then
        leaves (LK's noise alone for one that turns and zooms); NaN when none covers it."""
        for old, predicted in self._covering(to_reference):
            found = self._follow(old, small, predicted)
            return float("nan") if found is None else found[1]
        return float("nan")

    def _covering(self, to_reference: np.ndarray):
        """The kept keyframes, earliest first, that cover at least ANCHOR_OVERLAP of a picture whose
        pixels to_reference maps to the reference view's, each with its pixels -> that picture's."""
        for old in self.keyframes:
            predicted = np.linalg.inv(to_reference) @ old.to_reference
            if _overlap(np.linalg.inv(predicted), self.small_size[::-1]) >= ANCHOR_OVERLAP:
                yield old, predicted

    def _follow(self, key: _Keyframe, small: np.ndarray, predicted: np.ndarray):
        """The key -> frame homography: the frame warped onto the key by `predicted` (a key ->
        frame guess), the key's corners followed there by Lucas-Kanade, the guess corrected by
        the homography they give; None when too few are followed."""
        height, width = small.shape
        there = apply(predicted, key.corners)
        inside = ((there[:, 0] >= EDGE) & (there[:, 0] < width - EDGE) & (there[:, 1] >= EDGE)
                  & (there[:, 1] < height - EDGE))
        corners = key.corners[inside]
        if len(corners) < MIN_POINTS:
            return None
        warped = cv2.warpPerspective(small, predicted, (width, height), flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP)
        moved, status, _ = cv2.calcOpticalFlowPyrLK(key.image, warped, corners, None, winSize=(LK_WINDOW, LK_WINDOW),
                                                    maxLevel=LK_LEVELS, criteria=LK_CRITERIA)
        ok = status.ravel() == 1
        found = _fit(corners[ok], moved.reshape(-1, 2)[ok])
        if found is None:
            return None
        correction, residual, points = found
        return _normalized(predicted @ correction), residual, points

    def _match(self, key: _Keyframe, small: np.ndarray):
        """The key -> frame homography from ORB features (fast motion, or motion lost)."""
        if key.orb is None:
            key.orb = _orb(key.image)
        here = _orb(small)
        if len(key.orb[0]) < MIN_POINTS or len(here[0]) < MIN_POINTS:
            return None
        matches = cv2.BFMatcher(cv2.NORM_HAMMING, crossCheck=True).match(key.orb[1], here[1])
        if len(matches) < MIN_POINTS:
            return None
        first = np.array([m.queryIdx for m in matches])
        second = np.array([m.trainIdx for m in matches])
        return _fit(key.orb[0][first], here[0][second], ORB_MIN_POINTS)

    def _recover(self, small: np.ndarray) -> FrameMotion:
        """Motion lost against the key: try the most recent keyframes by ORB, else a lost frame."""
        for key in reversed(self.keyframes[-3:]):
            found = self._match(key, small)
            if found is not None:
                from_key, _, points = found
                self.key, self.from_key, self.velocity = key, from_key, np.eye(3)
                return self._motion(key.to_reference @ np.linalg.inv(from_key), float("nan"), points)
        self.velocity = np.eye(3)
        return FrameMotion(None, float("nan"), 0)

    def _worn(self, from_key: np.ndarray, points: int) -> bool:
        zoom = _zoom(from_key)
        return (points < KEEP_SHARE * len(self.key.corners) or _overlap(from_key, self.small_size[::-1]) < MIN_OVERLAP
                or not 1 / MAX_ZOOM < zoom < MAX_ZOOM)

    def _new_key(self, small: np.ndarray, to_reference: np.ndarray, ignore) -> None:
        key = _Keyframe(small, _corners(small, ignore), to_reference)
        anchored = self._anchor(key)
        if anchored is not None:
            key.to_reference = anchored
        self.keyframes.append(key)
        if len(self.keyframes) > MAX_KEYFRAMES:
            del self.keyframes[1]  # the first stays: it is the reference view itself
        self.key, self.from_key, self.velocity = key, np.eye(3), np.eye(3)

    def _anchor(self, key: _Keyframe) -> np.ndarray | None:
        """The new key's map to the reference through the earliest kept keyframe that covers it
        (fewer links in the chain, so less drift); None when none does."""
        for old, predicted in self._covering(key.to_reference):
            found = self._follow(old, key.image, predicted)
            if found is not None:
                return old.to_reference @ np.linalg.inv(found[0])
        return None


def _orb(image: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    keypoints, descriptors = cv2.ORB_create(1000).detectAndCompute(image, None)
    if descriptors is None:
        return np.zeros((0, 2), np.float32), np.zeros((0, 32), np.uint8)
    return np.array([k.pt for k in keypoints], np.float32), descriptors


def _fit(source: np.ndarray, target: np.ndarray, min_points: int = MIN_POINTS):
    """(homography source -> target, the residual, the points followed) by MAGSAC, or None when
    fewer than min_points agree."""
    if len(source) < min_points:
        return None
    H, inliers = cv2.findHomography(source, target, cv2.USAC_MAGSAC, THRESHOLD, maxIters=1000, confidence=0.999)
    if H is None or int(inliers.sum()) < min_points:
        return None
    inliers = inliers.ravel() == 1
    H, _ = cv2.findHomography(source[inliers], target[inliers], 0)  # least squares on the inliers
    if H is None:
        return None
    distances = np.linalg.norm(apply(H, source) - target, axis=1)
    return _normalized(H), float(np.percentile(distances, RESIDUAL_PERCENTILE)), int(inliers.sum())
