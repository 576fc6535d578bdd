"""3-D shape features from an object's depth points."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from teachbot.learning.shape3d import (
    SHAPE3D_SIZE,
    DepthRoi,
    points_features,
    shape3d_features,
)
from teachbot.types import RoiPic


def cylinder_top(diameter: float, height: float, n: int = 800) -> np.ndarray:
    """Points of a cylinder's flat top and a strip of its near side, as seen from above."""
    rng = np.random.default_rng(0)
    r = diameter / 2 * np.sqrt(rng.uniform(0, 1, n))
    a = rng.uniform(0, 2 * np.pi, n)
    top = np.stack([r * np.cos(a), r * np.sin(a), np.full(n, height)], axis=1)
    s = rng.uniform(-0.5, 0.5, n // 4)
    side = np.stack([diameter / 2 * np.cos(s), diameter / 2 * np.sin(s),
                     rng.uniform(0, height, n // 4)], axis=1)
    return np.vstack([top, side])


def sphere_cap(diameter: float, n: int = 800) -> np.ndarray:
    """The upper half of a sphere resting on the floor."""
    rng = np.random.default_rng(1)
    r = diameter / 2
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    u[:, 2] = np.abs(u[:, 2])
    return u * r + np.array([0.0, 0.0, r])


def test_height_and_flat_top_tell_a_disc_from_a_ball():
    disc = points_features(cylinder_top(0.06, 0.022))
    ball = points_features(sphere_cap(0.06))
    assert math.exp(disc[0]) == pytest.approx(0.022, abs=0.001)
    assert math.exp(ball[0]) == pytest.approx(0.06, abs=0.002)
    # a flat top gathers the points within 2 mm of it; a sphere's spread down
    assert disc[6] > 0.7 > 0.3 > ball[6]
    # of similar width from above
    assert abs(disc[3] - ball[3]) < 0.3


def test_features_do_not_depend_on_yaw_or_place_on_the_floor():
    pts = cylinder_top(0.05, 0.07)
    pts[:, 0] *= 1.6  # an oval top, so the axes matter
    yaw = 0.9
    rot = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0],
                    [0, 0, 1]])
    moved = pts @ rot.T + np.array([0.4, -0.2, 0.0])
    np.testing.assert_allclose(points_features(pts), points_features(moved), atol=1e-4)


def test_rois_without_points_give_zeros_and_bad_input_is_refused():
    img, mask = np.zeros((4, 4, 3), np.uint8), np.ones((4, 4), bool)
    assert not shape3d_features(RoiPic(img, mask)).any()
    roi = DepthRoi(img, mask, points=cylinder_top(0.05, 0.05))
    assert isinstance(roi, RoiPic) and shape3d_features(roi).shape == (SHAPE3D_SIZE,)
    assert shape3d_features(roi)[0] != 0
    assert not points_features(np.zeros((5, 3))).any()  # floor only: nothing measured
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        points_features(np.zeros((10, 2)))
    with pytest.raises(ValueError, match="finite"):
        points_features(np.full((30, 3), np.nan))
    with pytest.raises(ValueError, match="RoiPic"):
        shape3d_features("not a roi")  # type: ignore[arg-type]


@settings(max_examples=60, deadline=None)
@given(arrays(np.float64, st.tuples(st.integers(0, 60), st.just(3)),
              elements=st.floats(-0.5, 0.5, allow_nan=False)))
def test_any_finite_points_give_a_finite_vector(points):
    out = points_features(points)
    assert out.shape == (SHAPE3D_SIZE,) and np.all(np.isfinite(out))


def _views(height: float, n: int, seed: int) -> list[DepthRoi]:
    """Views of one cylinder that all look the same in the image: only depth differs."""
    rng = np.random.default_rng(seed)
    img = np.full((24, 24, 3), 120, np.uint8)
    mask = np.zeros((24, 24), bool)
    mask[4:20, 4:20] = True
    out = []
    for _ in range(n):
        pts = cylinder_top(0.05, height, n=400)
        pts += rng.normal(0.0, 0.0005, pts.shape)
        out.append(DepthRoi(img + rng.integers(0, 6, img.shape, dtype=np.uint8), mask,
                            points=pts))
    return out


def test_the_ensemble_tells_heights_apart_and_a_new_height_is_unknown():
    from teachbot.learning.ensemble import UNKNOWN, HybridEnsemble, seed_learners
    from teachbot.learning.novelty import NoveltyParams

    ens = HybridEnsemble(
        seed_learners(colour_texture=0, tiny_pic=0, keypoint=0, shape3d=1),
        novelty=NoveltyParams(combine="max", margin=1.5, weights=(("shape3d", 1.0),),
                              min_spread=(("shape3d", 0.03),), min_radius=0.6))
    ens.add_object(_views(0.03, 6, 0), "low")
    assert ens.classify_views(_views(0.03, 2, 1))[0] == "low"  # one label: a memory
    assert ens.classify_views(_views(0.08, 2, 2))[0] == UNKNOWN
    ens.add_object(_views(0.08, 6, 3), "tall")
    assert ens.classify_views(_views(0.08, 2, 4))[0] == "tall"
    assert ens.classify_views(_views(0.03, 2, 5))[0] == "low"
    assert ens.classify_views(_views(0.055, 2, 6))[0] == UNKNOWN  # never taught
    arrays, meta = ens.to_state()
    back = HybridEnsemble.from_state(arrays, meta)
    assert back.classify_views(_views(0.08, 2, 7))[0] == "tall"


def test_views_without_depth_are_judged_without_the_3d_shape():
    from teachbot.learning.ensemble import UNKNOWN, HybridEnsemble, seed_learners
    from teachbot.learning.novelty import NoveltyParams

    ens = HybridEnsemble(
        seed_learners(colour_texture=1, tiny_pic=0, keypoint=0, shape3d=1),
        novelty=NoveltyParams(combine="max", margin=2.0,
                              weights=(("colour_texture", 1.0), ("shape3d", 1.0)),
                              min_spread=(("colour_texture", 0.01), ("shape3d", 0.03)),
                              min_radius=0.6))
    ens.add_object(_views(0.03, 6, 0), "low")
    flat = [RoiPic(v.image, v.mask) for v in _views(0.03, 2, 1)]  # the same views, no depth
    assert ens.classify_views(flat)[0] == UNKNOWN  # a zero 3-D shape is far from the taught
    assert ens.classify_views(flat, skip_features=("shape3d",))[0] == "low"
    with pytest.raises(ValueError, match="no learner"):
        ens.classify_views(flat, skip_features=("shape3d", "colour_texture"))
    with pytest.raises(ValueError, match="no feature type"):
        ens.novelty.scores(ens.extract(flat), skip=("shape3d", "colour_texture"))
