"""ShapeCache: the same answers as label_shapes, each distinct mask classified once."""

import numpy as np
import pytest

from teachbot.types import Region, RoiPic
from teachbot.vision.segment import extract_regions
from teachbot.vision.segment_shapes import ShapeCache, ShapeCacheConfig, mask_key
from teachbot.vision.shape import label_shapes
from teachbot.vision.synthetic import synthetic_scene


def _regions(seed):
    rgb, _ = synthetic_scene(seed=seed, n_objects=4, width=320, height=240)
    return extract_regions(rgb)


def test_same_answers_as_label_shapes_and_repeats_are_hits():
    cache = ShapeCache()
    for seed in range(3):
        expected = label_shapes(_regions(seed))
        for _ in range(2):  # the same frame twice: the second time from the cache
            got = cache.label(_regions(seed))
            assert [r.shape for r in got] == [r.shape for r in expected]
            assert [r.shape_confidence for r in got] == pytest.approx(
                [r.shape_confidence for r in expected], abs=1e-9)
    assert cache.misses == sum(len(_regions(s)) for s in range(3))
    assert cache.hits == cache.misses


def _region(mask):
    h, w = mask.shape
    return Region(bbox=(0, 0, w, h), centroid=(0.0, 0.0), area=float(mask.sum()),
                  contour=np.zeros((0, 2), np.int32), holes=[], colour="red",
                  colour_confidence=1.0, roi=RoiPic(np.zeros((h, w, 3), np.uint8), mask))


def test_batches_misses_and_forgets_the_oldest():
    calls = []

    def predict(masks):  # a stand-in classifier at the seam: counts its calls
        calls.append(len(masks))
        return [("circle", float(m.sum()) / m.size) for m in masks]

    masks = [np.eye(8, dtype=bool), np.ones((8, 8), bool), np.tri(8, dtype=bool)]
    cache = ShapeCache(ShapeCacheConfig(max_entries=2), predict=predict)
    cache.label([_region(m) for m in masks])
    assert calls == [3]  # one batch for the three new masks
    cache.label([_region(masks[2])])
    assert calls == [3] and cache.hits == 1
    cache.label([_region(masks[0])])  # forgotten: only two are kept
    assert calls == [3, 1]
    empty = _region(np.zeros((4, 4), bool))
    cache.label([empty])
    assert (empty.shape, empty.shape_confidence) == ("unknown", 0.0)
    with pytest.raises(ValueError, match="max_entries"):
        ShapeCacheConfig(max_entries=-1)


def test_mask_key_tells_size_and_pixels_apart():
    a = np.zeros((4, 8), bool)
    b = np.zeros((8, 4), bool)
    c = a.copy()
    c[1, 1] = True
    assert len({mask_key(a), mask_key(b), mask_key(c)}) == 3
    assert mask_key(a) == mask_key(a.copy())
