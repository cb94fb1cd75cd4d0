"""A video's frames through the detector and the tracker, cached by content and settings."""

from __future__ import annotations

from dataclasses import asdict

import cv2
import numpy as np

from ..tracks.container import Tracks
from ..validate import check_finite
from . import cache as cache_store
from .camera_motion import CameraMotion, apply
from .decode import VideoInfo, frames, inspect
from .detect import Detector, DetectorSettings
from .motion import MIN_POINTS, MotionEstimator
from .orientation import coded_image, displayed_homographies, displayed_points
from .prefetch import prefetched
from .run import TrackingRun
from .tracker import Tracker, TrackerSettings

PROGRESS_EVERY = 25  # frames between progress calls
MOTIONS = ("auto", "static", "moving")
AUTO_SECONDS = 2.0  # of the video that motion="auto" looks at
AUTO_MOTION_PX = 1.0  # a picture corner moving farther than this over them: a moving camera
WATCH_EVERY = 5  # of the frames over AUTO_SECONDS, the ones whose motion motion="auto" follows


def read_mask(path, info: VideoInfo) -> np.ndarray:
    """A mask image (any format OpenCV reads) of the picture as displayed: True where it is not
    black, the regions to ignore. ValueError naming the file when it cannot be used."""
    image = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    if image is None:
        raise ValueError(f"{path}: not an image")
    if image.shape != (info.height, info.width):
        raise ValueError(f"{path}: mask is {image.shape[1]}x{image.shape[0]} px but the video displays "
                         f"{info.width}x{info.height}")
    return image > 0


def run_tracking(path, *, start: float | None = None, end: float | None = None, mask=None,
                 detector: DetectorSettings | None = None, tracker: TrackerSettings | None = None,
                 cache=True, threads: int = 0, progress=None, motion: str = "auto") -> TrackingRun:
    """camsync.video.track's work, with everything it saw.

    Parameters
    ----------
    path, start, end, mask, detector, tracker, cache, threads, progress, motion
        As camsync.video.track.

    Returns
    -------
    TrackingRun
        The video's VideoInfo, the tracks (None when no moving object was tracked), every
        frame's time and every detection (for the tracking report).

    Raises
    ------
    ValueError
        As camsync.video.track, except that no track is a TrackingRun without tracks.
    """
    detector = detector or DetectorSettings()
    tracker = tracker or TrackerSettings()
    start = None if start is None else check_finite(start, "start")
    end = None if end is None else check_finite(end, "end")
    if start is not None and end is not None and end <= start:
        raise ValueError(f"end ({end:g} s) must come after start ({start:g} s)")
    if motion not in MOTIONS:
        raise ValueError(f"motion must be one of {MOTIONS}, got {motion!r}")
    info, times = inspect(path)
    mask_image = None if mask is None else read_mask(mask, info)
    job = _Job(path, info, times, start, end, threads)
    folder = cache_store.folder_of(cache)
    if folder is None:
        return job.run(mask_image, detector, tracker, motion, progress)
    settings = {"start": start, "end": end, "mask": None if mask is None else cache_store.content_hash(mask),
                "detector": asdict(detector), "tracker": asdict(tracker), "motion": motion}
    name = cache_store.key(path, settings)
    run = cache_store.load(folder, name, info)
    if run is None:
        run = job.run(mask_image, detector, tracker, motion, progress)
        cache_store.store(folder, name, run)
    return run


def _detected(luma: np.ndarray, detect: Detector, step) -> np.ndarray:
    """A frame's detections in coded pixels, or for a moving camera (step: the frame's
    FrameMotion) in its reference view's, none where its motion was lost."""
    if step is None:
        return detect(luma).centres
    if step.to_reference is None:
        return np.zeros((0, 2))
    return apply(step.to_reference, detect(luma, step.to_reference).centres)


class _Watch:
    """motion="auto": the background followed over the first AUTO_SECONDS of the frames (every
    WATCH_EVERY-th, beside the still camera's tracking, which goes on unless the camera moves);
    verdict: the CameraMotion once decided."""

    def __init__(self, shape: tuple[int, int]):
        self.estimator = MotionEstimator(shape)
        height, width = shape
        self.corners = np.array([[0, 0], [width - 1, 0], [0, height - 1], [width - 1, height - 1]], float)
        self.first, self.seconds, self.worst, self.seen = None, 0.0, 0.0, 0
        self.verdict: CameraMotion | None = None

    def see(self, frame) -> CameraMotion | None:
        if self.verdict is not None:
            return self.verdict
        self.first = frame.time if self.first is None else self.first
        self.seconds = frame.time - self.first
        if self.seconds >= AUTO_SECONDS:
            self.verdict = self.decided()
        elif self.seen % WATCH_EVERY == 0:
            self._follow(frame)
        self.seen += 1
        return self.verdict

    def _follow(self, frame) -> None:
        step = self.estimator(frame.luma)
        if len(self.estimator.keyframes[0].corners) < MIN_POINTS:  # too few corners to follow, ever
            self.verdict = CameraMotion("static", "too little background texture to follow a camera's motion: "
                                                  "static assumed")
        elif step.to_reference is None:  # drifting clouds, water, a crowd: no evidence that the camera moves
            self.verdict = CameraMotion("static", f"the background could not be followed at {frame.time:.2f} s: "
                                                  f"static assumed (motion='moving' follows what it can)")
        else:
            moved = np.linalg.norm(apply(step.to_reference, self.corners) - self.corners, axis=1).max()
            self.worst = max(self.worst, float(moved))

    def decided(self) -> CameraMotion:
        """The verdict, or the one of the frames seen so far (a video shorter than AUTO_SECONDS)."""
        if self.verdict is not None:
            return self.verdict
        if self.worst > AUTO_MOTION_PX:
            return CameraMotion("moving", f"the background moves up to {self.worst:.1f} px over the first "
                                          f"{self.seconds:.1f} s")
        return CameraMotion("static", f"the background moves at most {self.worst:.2f} px over the first "
                                      f"{self.seconds:.1f} s")


class _Job:
    """Tracking one video's frames between start and end."""

    def __init__(self, path, info: VideoInfo, presentation: np.ndarray, start, end, threads: int):
        self.path, self.info, self.presentation = path, info, presentation
        self.start, self.end, self.threads = start, end, threads
        rotated = info.rotation in (90, 270)
        self.coded_shape = (info.width, info.height) if rotated else (info.height, info.width)

    def run(self, mask_image, detector_settings, tracker_settings, motion: str, progress) -> TrackingRun:
        """The tracking run; motion="auto" tracks as a still camera while it watches the
        background, and starts again as a moving one where the background moves."""
        ignore = None if mask_image is None else coded_image(mask_image, self.info.rotation)
        settings = (ignore, detector_settings, tracker_settings, progress)
        if motion != "auto":
            return self._pass(CameraMotion(motion, "asked for"), *settings)
        watch = _Watch(self.coded_shape)
        return self._pass(None, *settings, watch=watch) or self._pass(watch.decided(), *settings)

    def _pass(self, camera, ignore, detector_settings, tracker_settings, progress, watch=None) -> TrackingRun | None:
        """One pass over the frames (camera: its motion, None while a watch decides it); None when
        the watch finds the camera moving."""
        moving = camera is not None and camera.moving
        detect = Detector(detector_settings, self.coded_shape, ignore, moving=moving)
        estimator = MotionEstimator(self.coded_shape) if moving else None
        linker = Tracker(tracker_settings)
        times, counts, steps = [], [], []
        for frame in prefetched(frames(self.path, self.start, self.end, self.threads, self.presentation)):
            if watch is not None and watch.verdict is None and (seen := watch.see(frame)) is not None and seen.moving:
                return None
            step = None if estimator is None else estimator(frame.luma, detect.mask)
            points = _detected(frame.luma, detect, step)
            linker.update(frame.index, frame.time, displayed_points(points, self.info.rotation, self.coded_shape))
            times.append(frame.time)
            counts.append(len(points))
            steps.append(step)
            if progress is not None and len(times) % PROGRESS_EVERY == 0:
                progress(frame.index + 1, self.info.frame_count)
        if watch is not None:
            camera = watch.decided()
            if camera.moving:
                return None
        if progress is not None:
            progress(self.info.frame_count, self.info.frame_count)
        if moving:
            camera = self._moved(camera, np.array(times), steps)
        return TrackingRun(self.info, self._tracks(linker.finish()), np.array(times), np.array(counts, dtype=int),
                           camera)

    def _moved(self, camera: CameraMotion, times: np.ndarray, steps) -> CameraMotion:
        """The camera's motion over the frames (steps: each frame's FrameMotion), as displayed."""
        coded = np.array([np.full((3, 3), np.nan) if s.to_reference is None else s.to_reference for s in steps])
        shown = displayed_homographies(coded.reshape(-1, 3, 3), self.info.rotation, self.coded_shape)
        centre = ((self.info.width - 1) / 2, (self.info.height - 1) / 2)
        return CameraMotion(camera.chosen, camera.reason, times, shown, np.array([s.residual for s in steps]), centre)

    def _tracks(self, found) -> Tracks | None:
        if not found:
            return None
        return Tracks([np.column_stack([f, p]) for f, _, p in found], str(self.path), [t for _, t, _ in found],
                      self.info.fps)
