"""The calibrated "unknown": per-label distance models with leave-one-out radii."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from teachbot.learning.novelty import NoveltyModel, NoveltyParams


def _clusters(rng, centres, n=8, spread=0.1):
    x = np.vstack([rng.normal(c, spread, size=(n, len(c))) for c in centres])
    y = np.repeat([f"l{i}" for i in range(len(centres))], n)
    return {"f": x}, y


def test_own_views_are_known_and_far_views_novel():
    rng = np.random.default_rng(0)
    memory, y = _clusters(rng, [(0.0, 0.0, 0.0), (3.0, 0.0, 0.0)])
    model = NoveltyModel(NoveltyParams(margin=1.5)).fit(memory, y)
    near = {"f": rng.normal((0.0, 0.0, 0.0), 0.05, size=(5, 3))}
    far = {"f": rng.normal((0.0, 6.0, 0.0), 0.05, size=(5, 3))}
    s_near, s_far = model.scores(near), model.scores(far)
    assert s_near.shape == (5, 2)
    assert np.all(s_near[:, 0] <= 1.0) and np.all(s_near[:, 1] > 1.0)
    assert np.all(s_far > 1.0)


def test_one_label_is_a_valid_memory():
    rng = np.random.default_rng(1)
    memory, y = _clusters(rng, [(1.0, 1.0)])
    model = NoveltyModel().fit(memory, y)
    assert model.scores({"f": np.array([[1.0, 1.0]])})[0, 0] <= 1.0
    assert model.scores({"f": np.array([[4.0, -2.0]])})[0, 0] > 1.0


def test_max_needs_every_feature_type_to_agree():
    rng = np.random.default_rng(2)
    memory = {"a": rng.normal(0, 0.1, (8, 2)), "b": rng.normal(0, 0.1, (8, 2))}
    y = ["x"] * 8
    query = {"a": np.zeros((1, 2)), "b": np.full((1, 2), 5.0)}  # near in a, far in b
    mean = NoveltyModel(NoveltyParams(margin=1.0, weights=(("a", 1.0), ("b", 0.01)))).fit(
        memory, y)
    worst = NoveltyModel(NoveltyParams(combine="max", margin=1.0)).fit(memory, y)
    assert worst.scores(query)[0, 0] > 1.0
    assert worst.scores(query)[0, 0] > mean.scores(query)[0, 0]
    per_feature = NoveltyModel(NoveltyParams(combine="max", margins=(("b", 1e6),))).fit(
        memory, y)
    assert per_feature.scores(query)[0, 0] <= 1.0  # b's margin is huge: only a counts


def test_floors_keep_identical_views_from_rejecting_their_own_noise():
    views = {"f": np.zeros((6, 2))}  # every taught view alike: radius 0
    query = {"f": np.array([[0.01, 0.0]])}  # below the feature's noise
    strict = NoveltyModel(NoveltyParams(margin=1.0)).fit(views, ["a"] * 6)
    floored = NoveltyModel(NoveltyParams(margin=1.0, min_spread=(("f", 0.05),),
                                         min_radius=0.5)).fit(views, ["a"] * 6)
    assert strict.scores(query)[0, 0] > 1.0
    assert floored.scores(query)[0, 0] <= 1.0
    assert floored.scores({"f": np.array([[1.0, 0.0]])})[0, 0] > 1.0


def test_single_view_label_has_a_default_radius():
    model = NoveltyModel(NoveltyParams(single_view_radius=0.5)).fit(
        {"f": np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 1.0]])}, ["a", "a", "b"])
    assert model.radius("f", "b") == pytest.approx(0.5 * np.sqrt(2))


def test_params_round_trip_and_bad_values():
    p = NoveltyParams(margin=2.0, combine="max", weights=(("f", 1.0),), margins=(("f", 3.0),),
                      min_spread=(("f", 0.1),), min_radius=0.5)
    assert NoveltyParams.from_dict(p.to_dict()) == p
    for bad in ({"margin": 0}, {"quantile": 0}, {"combine": "median"},
                {"weights": (("f", -1.0),)}, {"margins": (("f", 0.0),)},
                {"min_spread": (("f", -1.0),)}, {"min_radius": -1.0}):
        with pytest.raises(ValueError):
            NoveltyParams(**bad)
    with pytest.raises(ValueError, match="unknown novelty parameters"):
        NoveltyParams.from_dict({"margn": 1})
    with pytest.raises(ValueError, match="does not store"):
        NoveltyModel(NoveltyParams(weights=(("g", 1.0),))).fit({"f": np.zeros((2, 2))}, "ab")
    with pytest.raises(ValueError, match="not fitted"):
        NoveltyModel().scores({"f": np.zeros((1, 2))})


@settings(max_examples=40, deadline=None)
@given(
    train=arrays(np.float64, st.tuples(st.integers(1, 6), st.just(3)),
                 elements=st.floats(-1e3, 1e3)),
    query=arrays(np.float64, st.tuples(st.integers(1, 4), st.just(3)),
                 elements=st.floats(-1e3, 1e3)),
)
def test_scores_are_finite_and_non_negative_for_any_input(train, query):
    labels = ["a", "b"] * (train.shape[0] // 2) + ["a"] * (train.shape[0] % 2)
    model = NoveltyModel().fit({"f": train}, labels)
    s = model.scores({"f": query})
    assert s.shape == (query.shape[0], len(set(labels)))
    assert np.all(np.isfinite(s)) and np.all(s >= 0)
