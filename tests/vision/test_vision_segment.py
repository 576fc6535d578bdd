import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.vision.segment import extract_regions, morph_kernel_size


def _scene():
    img = np.full((240, 320, 3), 30, np.uint8)
    cv2.rectangle(img, (20, 20), (119, 89), (230, 20, 20), -1)  # red 100x70
    cv2.rectangle(img, (50, 40), (79, 69), (30, 30, 30), -1)  # a hole in it
    cv2.circle(img, (65, 55), 6, (230, 20, 20), -1)  # a child inside the hole
    cv2.circle(img, (220, 150), 40, (20, 20, 230), -1)  # blue disc
    pts = np.array([[150, 230], [210, 230], [180, 180]], np.int32)
    cv2.fillPoly(img, [pts], (240, 230, 20))  # yellow triangle
    img[5, 300] = (255, 0, 255)  # a one-pixel speck: noise
    return img


def test_finds_objects_with_colour_box_and_area():
    regions = extract_regions(_scene())
    names = sorted(r.colour for r in regions)
    assert names == ["blue", "red", "red", "yellow"]
    red = max((r for r in regions if r.colour == "red"), key=lambda r: r.area)
    assert red.bbox == (20, 20, 100, 70)
    assert red.area == pytest.approx(100 * 70 - 30 * 30, rel=0.03)
    assert len(red.holes) == 1
    assert red.colour_confidence > 0.95
    blue = next(r for r in regions if r.colour == "blue")
    assert blue.centroid == pytest.approx((220, 150), abs=0.6)
    assert blue.area == pytest.approx(np.pi * 40**2, rel=0.03)
    assert blue.roi.image.shape[:2] == blue.roi.mask.shape == (blue.bbox[3], blue.bbox[2])


def test_child_inside_hole_is_linked_to_parent():
    regions = extract_regions(_scene())
    red_big = max(range(len(regions)), key=lambda i: regions[i].area)
    child = next(i for i, r in enumerate(regions) if r.colour == "red" and r.area < 200)
    assert regions[red_big].children == [child]


def test_one_colour_only_and_order():
    regions = extract_regions(_scene(), colour="blue")
    assert len(regions) == 1 and regions[0].colour == "blue"
    areas = [r.area for r in extract_regions(_scene())]
    assert areas == sorted(areas, reverse=True)


def test_black_object_on_white():
    img = np.full((100, 100, 3), 250, np.uint8)
    img[30:60, 40:80] = 10
    (r,) = extract_regions(img, colour="black")
    assert r.bbox == (40, 30, 40, 30)


def test_bgr_input_named_explicitly():
    rgb = _scene()
    assert [r.bbox for r in extract_regions(rgb[..., ::-1].copy(), order="bgr")] == [
        r.bbox for r in extract_regions(rgb)
    ]


def test_min_area_drops_noise_blobs():
    img = np.zeros((200, 200, 3), np.uint8)
    img[10:14, 10:14] = (255, 0, 0)  # 16 px < 0.05 % of 40000 = 20 px -> dropped
    img[100:130, 100:130] = (255, 0, 0)
    assert len(extract_regions(img, morph_ksize=1)) == 1
    assert len(extract_regions(img, morph_ksize=1, min_area_fraction=0.0)) == 2
    with pytest.raises(ValueError):
        extract_regions(img, min_area_fraction=1.5)


def test_empty_and_uniform_frames():
    assert extract_regions(np.zeros((32, 32, 3), np.uint8)) == []
    assert morph_kernel_size((480, 640)) == 5


@settings(max_examples=40, deadline=None)
@given(st.integers(16, 96), st.integers(16, 96), st.integers(0, 2**32 - 1),
       st.sampled_from([None, "red", "black", "white", "grey", "orange"]))
def test_random_frames_never_crash(h, w, seed, colour):
    img = np.random.default_rng(seed).integers(0, 256, (h, w, 3), dtype=np.uint8)
    for r in extract_regions(img, colour=colour):
        x, y, bw, bh = r.bbox
        assert 0 <= x and 0 <= y and x + bw <= w and y + bh <= h
        assert 0.0 <= r.colour_confidence <= 1.0
        assert r.mask_in_frame(img.shape).sum() == pytest.approx(r.area, abs=1)
