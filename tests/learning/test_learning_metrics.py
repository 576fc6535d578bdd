"""Precision and recall as seed 002 §5.2 defines them."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.learning.metrics import seed_precision_recall


def test_counts_by_the_seed_rules():
    truth = ["a", "a", "b", "b", "c"]
    pred = ["a", "b", "b", "a", "c"]
    conf = [0.9, 0.8, 0.44, 0.3, 0.45]
    r = seed_precision_recall(truth, pred, conf)
    # a right and confident: tp; a->b confident: fp; two below 0.45: fn
    # (one of them right, one wrong); c at exactly 0.45 is confident: tp
    assert (r.tp, r.fp, r.fn) == (2, 1, 2)
    assert r.precision == pytest.approx(2 / 3) and r.recall == pytest.approx(2 / 4)
    assert r.n == 5


def test_empty_denominators():
    r = seed_precision_recall(["a"], ["a"], [0.1])
    assert r.precision == 1.0 and r.recall == 0.0


def test_bad_input():
    with pytest.raises(ValueError, match="same length"):
        seed_precision_recall(["a"], ["a", "b"], [1.0])
    with pytest.raises(ValueError, match="NaN"):
        seed_precision_recall(["a"], ["a"], [float("nan")])


@settings(max_examples=50, deadline=None)
@given(st.lists(st.tuples(st.sampled_from("abc"), st.sampled_from("abc"),
                          st.floats(0, 1)), min_size=1, max_size=40))
def test_counts_partition_the_test_set(rows):
    t, p, c = (list(x) for x in zip(*rows, strict=True))
    r = seed_precision_recall(t, p, c)
    assert r.tp + r.fp + r.fn == len(rows)
    assert 0.0 <= r.precision <= 1.0 and 0.0 <= r.recall <= 1.0
    assert r.fn == int((np.asarray(c) < 0.45).sum())
