"""The still camera's mixture background (camsync's C++ core): the foreground OpenCV's MOG2 finds,
an object that stops or a pixel that flickers taken into the background as MOG2 takes it, and bad
input refused."""

import cv2
import numpy as np
import pytest

from camsync.native import MixtureBackground
from camsync.video.detect import Detector, DetectorSettings

WIDTH, HEIGHT, HISTORY, THRESHOLD = 160, 90, 500, 25.0


def _sky(rng, frames: int) -> np.ndarray:
    """A gradient with sensor noise (sigma 2 levels), (frames, HEIGHT, WIDTH) uint8."""
    gradient = np.linspace(90, 170, WIDTH)[None, :] + np.linspace(0, 20, HEIGHT)[:, None]
    return np.clip(gradient + rng.normal(0, 2, (frames, HEIGHT, WIDTH)), 0, 255).astype(np.uint8)


ENTERS = 10  # the frame where the square comes in (the first frame shows the background alone)


def _square_path(frames: int, stop: int | None = None) -> list[tuple[int, int] | None]:
    """The top-left corner of a 6 px square crossing the picture at a pixel a frame, back and
    forth, still from frame `stop` on."""
    steps = [min(k, stop) if stop is not None else k for k in range(frames)]
    return [None if k < ENTERS else (10 + abs((k + 130) % 260 - 130), 40) for k in steps]


def _with_square(sky: np.ndarray, corners) -> np.ndarray:
    video = sky.copy()
    for frame, corner in zip(video, corners):
        if corner is not None:
            x, y = corner
            frame[y:y + 6, x:x + 6] = 30
    return video


def _masks(model, video) -> np.ndarray:
    return np.array([model.apply(frame) > 0 for frame in video])


def _mog2():
    return cv2.createBackgroundSubtractorMOG2(HISTORY, THRESHOLD, False)


def test_a_moving_object_is_the_foreground_mog2_finds():
    rng = np.random.default_rng(1)
    video = _with_square(_sky(rng, 400), _square_path(400))
    ours = _masks(MixtureBackground(WIDTH, HEIGHT, HISTORY, THRESHOLD), video)[50:]
    theirs = _masks(_mog2(), video)[50:]
    square = np.zeros_like(ours)
    for k, (x, y) in enumerate(_square_path(400)[50:]):
        square[k, y:y + 6, x:x + 6] = True
    assert square.any(axis=(1, 2)).all()
    assert ours[square].mean() > 0.99  # the whole object, every frame
    assert ours[~square].mean() < 1e-4  # and nearly nothing of the noisy sky
    assert (ours & theirs).sum() / (ours | theirs).sum() > 0.95


def test_an_object_that_stops_joins_the_background_when_mog2_takes_it():
    rng = np.random.default_rng(2)
    stop = 300
    video = _with_square(_sky(rng, 450), _square_path(450, stop))
    x, y = _square_path(450, stop)[-1]

    def still_visible(model) -> np.ndarray:
        return _masks(model, video)[stop:, y + 2, x + 2]

    ours, theirs = still_visible(MixtureBackground(WIDTH, HEIGHT, HISTORY, THRESHOLD)), still_visible(_mog2())
    joins = int(np.argmin(ours))
    # The weak mode holds 1 - 0.9 of the weight after at most ln(0.9) / ln(1 - 1/500) = 53 frames
    # (sooner where the square passed before and left weight in that mode).
    assert 20 < joins <= 53 and ours[:joins].all() and not ours[joins:].any()
    assert abs(joins - int(np.argmin(theirs))) <= 3


def test_a_pixel_flickering_between_two_values_becomes_background():
    rng = np.random.default_rng(3)
    video = _sky(rng, 900)
    video[301::2, 20:30, 20:30] = 220  # every other frame from frame 300 on
    masks = _masks(MixtureBackground(WIDTH, HEIGHT, HISTORY, THRESHOLD), video)
    assert masks[301:340:2, 20:30, 20:30].all()  # at first the new value is foreground
    assert not masks[700:, 20:30, 20:30].any()  # then both modes are background


def test_the_first_frame_is_background_and_a_crop_is_read_by_its_rows():
    rng = np.random.default_rng(4)
    larger = _sky(rng, 2)
    model = MixtureBackground(WIDTH - 20, HEIGHT, HISTORY, THRESHOLD)
    assert not model.apply(larger[0][:, 10:-10]).any()
    assert model.apply(larger[1][:, 10:-10]).shape == (HEIGHT, WIDTH - 20)


def test_bad_input_is_refused():
    model = MixtureBackground(WIDTH, HEIGHT, HISTORY, THRESHOLD)
    with pytest.raises(ValueError, match="size differs"):
        model.apply(np.zeros((HEIGHT, WIDTH + 1), np.uint8))
    with pytest.raises(ValueError, match="rows must be contiguous"):
        model.apply(np.zeros((HEIGHT, 2 * WIDTH), np.uint8)[:, ::2])
    with pytest.raises(ValueError, match="history"):
        MixtureBackground(WIDTH, HEIGHT, 0, THRESHOLD)
    with pytest.raises(ValueError, match="1x1"):
        MixtureBackground(0, HEIGHT, HISTORY, THRESHOLD)


def test_the_detector_finds_the_same_blobs_with_the_mixture_as_with_mog2():
    rng = np.random.default_rng(5)
    video = _with_square(_sky(rng, 200), _square_path(200))
    found = {}
    for subtractor in ("mixture", "mog2"):
        detect = Detector(DetectorSettings(subtractor=subtractor, width=WIDTH, min_area=1.0), (HEIGHT, WIDTH))
        found[subtractor] = [detect(frame).centres for frame in video][50:]
    for ours, theirs in zip(found["mixture"], found["mog2"]):
        assert ours.shape == theirs.shape == (1, 2)
        assert np.abs(ours - theirs).max() < 1e-9
