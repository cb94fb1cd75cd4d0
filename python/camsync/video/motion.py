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

from dataclasses import dataclass, field

import cv2
import numpy as np

from ..assess import camera_motion_reasons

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


def apply(H: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(n, 2) points through a homography."""
    mapped = np.column_stack([points, np.ones(len(points))]) @ H.T
    return mapped[:, :2] / mapped[:, 2:3]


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
        corners = np.array([[0, 0, 1], [width, 0, 1], [0, height, 1], [width, height, 1]], float) @ to_reference.T
        if not (corners[:, 2] > 0).all():
            return False
        xy = corners[:, :2] / corners[:, 2:]
        return bool((np.abs(xy - [width / 2, height / 2]) <= MAX_REACH * np.array([width, height])).all())

    def _probe(self, small: np.ndarray, to_reference: np.ndarray) -> float:
        """The background's residual after the best single homography between the frame and the
        earliest kept keyframe that covers it: the parallax a camera's translation since then
        leaves (LK's noise alone for one that turns and zooms); NaN when none covers it."""
        for old in self.keyframes:
            predicted = np.linalg.inv(to_reference) @ old.to_reference  # old's pixels -> the frame's
            if _overlap(np.linalg.inv(predicted), self.small_size[::-1]) >= ANCHOR_OVERLAP:
                found = self._follow(old, small, predicted)
                return float("nan") if found is None else found[1]
        return float("nan")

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
        shape = self.small_size[::-1]
        for old in self.keyframes:
            predicted = np.linalg.inv(key.to_reference) @ old.to_reference  # old's pixels -> the new key's
            if _overlap(np.linalg.inv(predicted), shape) < ANCHOR_OVERLAP:
                continue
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


@dataclass
class CameraMotion:
    """How a camera moved: chosen "static" or "moving", and why; for a moving camera every
    processed frame's homography (n, 3, 3) from its displayed picture to the reference view's
    (NaN where the motion was lost), the background's residual (n,) in px, and the frames' times.
    The reference view is the first processed frame's picture, as displayed."""

    chosen: str
    reason: str
    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    homographies: np.ndarray = field(default_factory=lambda: np.zeros((0, 3, 3)))
    residuals: np.ndarray = field(default_factory=lambda: np.zeros(0))
    centre: tuple[float, float] = (0.0, 0.0)  # the displayed picture's centre, px

    @property
    def moving(self) -> bool:
        return self.chosen == "moving"

    @property
    def lost(self) -> np.ndarray:
        """Per frame: whether its motion could not be followed."""
        return ~np.isfinite(self.homographies).all(axis=(1, 2))

    def homography_at(self, time: float) -> np.ndarray:
        """The homography of the followed frame nearest `time` (seconds)."""
        followed = np.flatnonzero(~self.lost)
        if not len(followed):
            raise ValueError("the camera's motion was followed in no frame")
        return self.homographies[followed[np.argmin(np.abs(self.times[followed] - time))]]

    def sample_homographies(self, tracks) -> list[np.ndarray]:
        """Per track of tracks (from this camera's tracking), each sample's homography (n_k, 3, 3)
        from its frame's displayed picture to the reference view, found by the sample's time."""
        return [self.homographies[np.searchsorted(self.times, times)] for times in tracks.times]

    @property
    def parallax(self) -> float:
        """The background's residual after the homographies, px: the median over the followed frames."""
        followed = self.residuals[np.isfinite(self.residuals)]
        return float(np.median(followed)) if len(followed) else 0.0

    def caveats(self, width: int) -> list[str]:
        """Why tracks in the reference view may not hold (camsync.assess.camera_motion_reasons), for
        a picture `width` px wide."""
        if not self.moving or not len(self.times):
            return []
        return camera_motion_reasons(self.parallax, width, float(self.lost.mean()), self.lost_intervals())

    def lost_intervals(self) -> list[tuple[float, float]]:
        """The spans (first, last frame time, s) of consecutive frames whose motion was lost."""
        lost = np.concatenate([[False], self.lost, [False]]).astype(int)
        starts, ends = np.flatnonzero(np.diff(lost) == 1), np.flatnonzero(np.diff(lost) == -1) - 1
        return [(float(self.times[a]), float(self.times[b])) for a, b in zip(starts, ends)]

    def rates(self) -> dict[str, np.ndarray]:
        """Per second of the video: pan and tilt (px/s of the reference view, the picture centre's
        motion), zoom (relative change of scale per second) and roll (degrees per second)."""
        follow = ~self.lost
        if follow.sum() < 2:
            return {name: np.zeros(0) for name in ("pan", "tilt", "zoom", "roll")}
        times, pose = self.times[follow], _centre_poses(self.homographies[follow], self.centre)
        seconds = np.arange(times[0], times[-1], 1.0)
        sampled = np.column_stack([np.interp(seconds, times, pose[:, k]) for k in range(4)])
        step = np.diff(sampled, axis=0) if len(sampled) > 1 else (pose[-1:] - pose[:1]) / (times[-1] - times[0])
        return {"pan": step[:, 0], "tilt": step[:, 1], "zoom": np.expm1(step[:, 2]), "roll": np.degrees(step[:, 3])}

    def to_dict(self) -> dict:
        """JSON-able: the choice and its reason; for a moving camera its rates per second (median
        and maximum of their sizes), the background's residual and the lost spans."""
        out = {"chosen": self.chosen, "reason": self.reason}
        if not self.moving:
            return out
        residual = self.residuals[np.isfinite(self.residuals)]
        out["per_second"] = {name: _spread(values) for name, values in self.rates().items()}
        out["residual_px"] = {"median": self.parallax, "max": float(residual.max()) if len(residual) else None}
        out["lost_seconds"] = [[round(a, 3), round(b, 3)] for a, b in self.lost_intervals()]
        out["lost_frames"] = int(self.lost.sum())
        return out


def _spread(values: np.ndarray) -> dict:
    size = np.abs(values)
    return {"median": float(np.median(size)) if len(size) else 0.0, "max": float(size.max()) if len(size) else 0.0}


def _centre_poses(homographies: np.ndarray, centre) -> np.ndarray:
    """Per homography, where the picture's centre lands (x, y), the log of its local scale and
    its local rotation (radians), rotation unwrapped over the frames."""
    c = np.array([[centre[0], centre[1]], [centre[0] + 1, centre[1]], [centre[0], centre[1] + 1]])
    mapped = np.array([apply(H, c) for H in homographies])
    dx, dy = mapped[:, 1] - mapped[:, 0], mapped[:, 2] - mapped[:, 0]
    scale = np.sqrt(np.abs(dx[:, 0] * dy[:, 1] - dx[:, 1] * dy[:, 0]))
    angle = np.unwrap(np.arctan2(dx[:, 1], dx[:, 0]))
    return np.column_stack([mapped[:, 0, 0], mapped[:, 0, 1], -np.log(scale), angle])
