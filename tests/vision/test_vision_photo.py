"""Photo mode (teachbot.vision.photo): colour cut by edges, candidates scored."""

import json

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.vision.metrics import iou
from teachbot.vision.photo import (
    FEATURE_NAMES,
    PhotoConfig,
    RegionScorer,
    extract_photo_regions,
    load_scorer,
    photo_candidates,
    quadratic_terms,
)

ORANGE = (245, 140, 20)
WHITE = (250, 250, 250)


def _touching_oranges() -> np.ndarray:
    """Two orange discs that touch, their outlines darker (as fruit photograph)."""
    img = np.full((240, 320, 3), WHITE, np.uint8)
    for cx in (110, 200):
        cv2.circle(img, (cx, 120), 46, ORANGE, -1)
        cv2.circle(img, (cx, 120), 46, (150, 70, 10), 3)
    return img


def _boxes(regions):
    return [r.bbox for r in regions]


def test_touching_objects_of_one_colour_are_two_regions():
    regions = extract_photo_regions(_touching_oranges())
    oranges = [r for r in regions if r.colour == "orange"]
    assert len(oranges) == 2
    truth = [(64, 74, 93, 93), (154, 74, 93, 93)]
    for gt in truth:
        assert max(iou(r.bbox, gt) for r in oranges) > 0.8
    # the seeds' colour-first mode joins them into one region
    from teachbot.vision.segment import extract_regions

    assert len([r for r in extract_regions(_touching_oranges()) if r.colour == "orange"]) == 1


def test_object_on_a_background_of_its_own_hue_is_cut_out_by_its_edge():
    img = np.full((240, 320, 3), (235, 200, 40), np.uint8)  # a yellow wall
    cv2.ellipse(img, (160, 120), (90, 35), 20, 0, 360, (250, 215, 30), -1)
    cv2.ellipse(img, (160, 120), (90, 35), 20, 0, 360, (120, 90, 10), 3)
    regions = extract_photo_regions(img)
    assert regions, "the yellow object was not found"
    x, _y, w, _h = regions[0].bbox
    assert 60 <= x <= 90 and 150 <= w <= 190 and regions[0].colour == "yellow"
    assert all(r.area < 0.5 * img.shape[0] * img.shape[1] for r in regions)  # no wall


def test_shading_and_a_highlight_keep_one_object():
    img = np.full((240, 320, 3), WHITE, np.uint8)
    cv2.circle(img, (160, 120), 70, (200, 20, 25), -1)
    yy, xx = np.mgrid[0:240, 0:320]
    shade = np.clip(1.0 - (xx - 90) / 300.0, 0.45, 1.0)[..., None]  # darker to the right
    inside = ((xx - 160) ** 2 + (yy - 120) ** 2 <= 70 ** 2)[..., None]
    img = np.where(inside, (img * shade).astype(np.uint8), img)
    cv2.circle(img, (135, 95), 14, WHITE, -1)  # specular highlight
    regions = extract_photo_regions(img)
    reds = [r for r in regions if r.colour == "red"]
    assert len(reds) == 1
    assert iou(reds[0].bbox, (90, 50, 141, 141)) > 0.85
    assert not reds[0].holes  # the highlight is filled in


def test_specks_and_slivers_are_not_objects():
    img = np.full((240, 320, 3), WHITE, np.uint8)
    cv2.circle(img, (100, 120), 50, ORANGE, -1)
    cv2.circle(img, (100, 120), 50, (150, 70, 10), 2)
    cv2.circle(img, (260, 40), 3, (20, 20, 230), -1)  # a speck
    cv2.line(img, (200, 200), (310, 205), (20, 160, 20), 2)  # a thin green line
    regions = extract_photo_regions(img)
    assert [r.colour for r in regions] == ["orange"]


def test_regions_are_in_the_frame_pixels_of_a_large_photo():
    small = _touching_oranges()
    big = cv2.resize(small, (1280, 960), interpolation=cv2.INTER_LINEAR)
    found = extract_photo_regions(big)
    assert len(found) == 2
    area_small = sum(r.area for r in extract_photo_regions(small))
    assert sum(r.area for r in found) == pytest.approx(16 * area_small, rel=0.05)
    for r in found:
        x, y, w, h = r.bbox
        assert r.roi.mask.shape == (h, w)
        assert 0 <= x and x + w <= 1280 and y + h <= 960
        assert r.area == pytest.approx(np.pi * (4 * 47.5) ** 2, rel=0.1)  # 46 px + outline


def test_bgr_order_names_the_colour_right():
    bgr = np.ascontiguousarray(_touching_oranges()[:, :, ::-1])
    assert {r.colour for r in extract_photo_regions(bgr, order="bgr")} == {"orange"}


def test_no_score_threshold_keeps_more_candidates():
    img = _touching_oranges()
    every = extract_photo_regions(img, config=PhotoConfig(min_score=0.0))
    assert len(every) >= len(extract_photo_regions(img))
    assert len(photo_candidates(img)) >= len(every)


@pytest.mark.parametrize("kwargs, word", [
    ({"work_side": 10}, "work_side"),
    ({"s_min": 1.5}, "s_min"),
    ({"min_score": -0.1}, "min_score"),
    ({"canny_levels": ()}, "canny_levels"),
    ({"canny_levels": (-1.0,)}, "canny_levels"),
])
def test_bad_config_is_refused_with_its_name(kwargs, word):
    with pytest.raises(ValueError, match=word):
        PhotoConfig(**kwargs)


def test_scorer_round_trip_and_refusals(tmp_path):
    scorer = load_scorer()
    assert RegionScorer.from_dict(json.loads(json.dumps(scorer.to_dict()))) == scorer
    with pytest.raises(ValueError, match="weights"):
        RegionScorer(mean=scorer.mean, scale=scorer.scale, weights=(1.0,), bias=0.0)
    stale = {**scorer.to_dict(), "features": ["area"]}
    bad = tmp_path / "stale.json"
    bad.write_text(json.dumps(stale))
    with pytest.raises(ValueError, match="refit"):
        load_scorer(str(bad))
    garbage = tmp_path / "garbage.json"
    garbage.write_text("{not json")
    with pytest.raises(ValueError, match="not a region scorer"):
        load_scorer(str(garbage))


def test_quadratic_terms_are_the_products():
    z = np.array([[2.0, 3.0]])
    assert quadratic_terms(z).tolist() == [[2.0, 3.0, 4.0, 6.0, 9.0]]
    n = len(FEATURE_NAMES)
    assert quadratic_terms(np.zeros((4, n))).shape == (4, n + n * (n + 1) // 2)


@settings(max_examples=25, deadline=None)
@given(
    h=st.integers(16, 90), w=st.integers(16, 90), seed=st.integers(0, 2**16),
    blocky=st.booleans(),
)
def test_any_frame_gives_regions_inside_it(h, w, seed, blocky):
    rng = np.random.default_rng(seed)
    if blocky:  # large patches of colour, so candidates exist
        img = cv2.resize(rng.integers(0, 256, (4, 4, 3), dtype=np.uint8), (w, h),
                         interpolation=cv2.INTER_NEAREST)
    else:
        img = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
    for r in extract_photo_regions(img, config=PhotoConfig(min_score=0.0)):
        x, y, bw, bh = r.bbox
        assert 0 <= x and 0 <= y and x + bw <= w and y + bh <= h
        assert r.roi.mask.shape == (bh, bw) and r.area > 0
        assert 0.0 <= r.colour_confidence <= 1.0
