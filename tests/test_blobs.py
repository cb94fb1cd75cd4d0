"""The detector's C++ steps around the background: the bilinear downscaling agrees with OpenCV's
INTER_LINEAR, the blob finder's components with OpenCV's connected components, a blob's refined
centre is accurate on a noisy picture, and bad input is refused."""

import cv2
import numpy as np
import pytest

from camsync.native import downscale, find_blobs


@pytest.mark.parametrize("size, target", [((1080, 1920), (225, 400)), ((480, 640), (240, 320)), ((90, 161), (37, 50)),
                                          ((40, 60), (40, 60))])
def test_the_downscaling_agrees_with_opencv_within_a_level(size, target):
    picture = np.random.default_rng(1).integers(0, 256, size, dtype=np.uint8)
    picture = cv2.GaussianBlur(picture, (0, 0), 1.5)  # the smooth picture a camera sees, and sharp edges left in
    picture[size[0] // 3:, size[1] // 2] = 255
    ours = downscale(picture, target[1], target[0]).astype(int)
    theirs = cv2.resize(picture, target[::-1], interpolation=cv2.INTER_LINEAR).astype(int)
    assert ours.shape == target
    assert np.abs(ours - theirs).max() <= 1


def test_the_downscaling_reads_a_crop_by_its_rows():
    picture = np.random.default_rng(2).integers(0, 256, (100, 300), dtype=np.uint8)
    crop = picture[10:90, 50:250]
    assert np.array_equal(downscale(crop, 50, 20), downscale(crop.copy(), 50, 20))


def _components_mask(rng) -> np.ndarray:
    """Random blobs on a (60, 80) mask, some of them touching."""
    mask = np.zeros((60, 80), np.uint8)
    for _ in range(12):
        x, y, r = rng.integers(4, 76), rng.integers(4, 56), rng.integers(1, 4)
        cv2.circle(mask, (int(x), int(y)), int(r), 255, -1)
    return mask


@pytest.mark.parametrize("seed", range(5))
def test_the_blobs_are_opencvs_components_with_their_areas_and_centroids(seed):
    mask = _components_mask(np.random.default_rng(seed))
    scale = 0.5
    luma = cv2.resize(mask, None, fx=2, fy=2, interpolation=cv2.INTER_NEAREST)  # bright where the mask is set
    centres, areas = find_blobs(mask, mask, luma, scale, 4, 0.0, 1e9, 3.0)
    count, _, stats, centroids = cv2.connectedComponentsWithStats(mask, connectivity=8)
    assert len(centres) == count - 1
    theirs = (centroids[1:] + 0.5) / scale - 0.5  # full-resolution pixels
    ours_order, their_order = np.lexsort(centres.T), np.lexsort(theirs.T)  # OpenCV labels in another order
    assert np.allclose(areas[ours_order], stats[1:, cv2.CC_STAT_AREA][their_order] / scale**2)
    assert np.allclose(centres[ours_order], theirs[their_order], atol=1e-9)


def test_a_square_on_a_noisy_picture_is_centred_within_a_tenth_of_a_pixel():
    rng = np.random.default_rng(4)
    luma = np.clip(rng.normal(100, 2, (400, 600)), 0, 255)
    x0, y0 = 301.3, 152.6  # the top-left corner of a 7 px square, anti-aliased
    cols, rows = np.arange(600), np.arange(400)
    cover = np.outer(np.clip(np.minimum(rows + 0.5 - y0, y0 + 7 - rows + 0.5), 0, 1),
                     np.clip(np.minimum(cols + 0.5 - x0, x0 + 7 - cols + 0.5), 0, 1))
    luma = np.clip(luma - 70 * cover, 0, 255).astype(np.uint8)
    mask = (cv2.resize(cover, (150, 100), interpolation=cv2.INTER_AREA) > 0.05).astype(np.uint8) * 255
    centres, areas = find_blobs(mask, cv2.dilate(mask, np.ones((3, 3), np.uint8)), luma, 0.25, 4, 4.0, 1e4, 3.0)
    assert centres.shape == (1, 2)
    assert np.abs(centres[0] - (x0 + 3.5, y0 + 3.5)).max() < 0.1
    assert areas[0] == np.count_nonzero(mask) / 0.25**2


def test_blobs_out_of_the_area_bounds_are_left_out():
    mask = _components_mask(np.random.default_rng(0))
    luma = cv2.resize(mask, None, fx=2, fy=2, interpolation=cv2.INTER_NEAREST)
    _, areas = find_blobs(mask, mask, luma, 0.5, 4, 0.0, 1e9, 3.0)
    bounds = np.sort(areas)[[2, -3]]
    _, kept = find_blobs(mask, mask, luma, 0.5, 4, bounds[0], bounds[1], 3.0)
    assert np.array_equal(kept, areas[(areas >= bounds[0]) & (areas <= bounds[1])])


def test_bad_input_is_refused():
    mask, luma = np.zeros((10, 20), np.uint8), np.zeros((40, 80), np.uint8)
    with pytest.raises(ValueError, match="differ in size"):
        find_blobs(mask, mask[:, :10], luma, 0.25, 4, 0.0, 1e9, 3.0)
    with pytest.raises(ValueError, match="rows must be contiguous"):
        find_blobs(mask, mask, luma[:, ::2], 0.25, 4, 0.0, 1e9, 3.0)
    with pytest.raises(ValueError, match="scale"):
        find_blobs(mask, mask, luma, 1.5, 4, 0.0, 1e9, 3.0)
    far = mask.copy()
    far[8:10, 16:19] = 255  # beyond a luma smaller than the masks at this scale imply: no blob, no read past it
    centres, _ = find_blobs(far, far, luma[:20, :40], 0.25, 4, 0.0, 1e9, 3.0)
    assert centres.shape == (0, 2)
    with pytest.raises(ValueError, match="positive"):
        downscale(luma, 0, 10)
    with pytest.raises(ValueError, match="empty"):
        downscale(luma[:0], 10, 10)
