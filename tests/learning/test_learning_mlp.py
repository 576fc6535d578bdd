"""The seed 002 learner: three-layer sigmoid MLP with full-batch RPROP."""

from __future__ import annotations

import numpy as np
import pytest
from sklearn.base import clone

from teachbot.learning.mlp import RpropMLP


def _blobs(n_per=15, k=3, d=10, seed=0):
    rng = np.random.default_rng(seed)
    centres = rng.uniform(-0.8, 0.8, (k, d))
    X = np.vstack([c + rng.normal(0, 0.08, (n_per, d)) for c in centres]).astype(np.float32)
    y = np.repeat([f"c{i}" for i in range(k)], n_per)
    return X, y


def test_learns_separable_classes_and_reports_confidences():
    X, y = _blobs()
    m = RpropMLP(random_state=1).fit(X, y)
    assert (m.predict(X) == y).all()
    p = m.predict_proba(X)
    assert p.shape == (45, 3) and np.allclose(p.sum(axis=1), 1.0)
    assert m.classes_.tolist() == ["c0", "c1", "c2"]
    raw = m.decision_function(X)
    assert ((raw > 0) & (raw < 1)).all()


def test_stops_at_the_target_error_or_the_epoch_limit():
    X, y = _blobs()
    m = RpropMLP(target_error=0.01).fit(X, y)
    assert m.n_epochs_ < 100 and m.errors_[-1] <= 0.01
    assert m.errors_[0] > m.errors_[-1]
    capped = RpropMLP(target_error=0.0, max_epochs=7).fit(X, y)
    assert capped.n_epochs_ == 7 and len(capped.errors_) == 7


def test_error_per_sample_is_stricter_than_per_output():
    X, y = _blobs(k=8)
    per_output = RpropMLP(error_per="output").fit(X, y)
    per_sample = RpropMLP(error_per="sample").fit(X, y)
    assert per_sample.n_epochs_ > per_output.n_epochs_
    with pytest.raises(ValueError, match="error_per"):
        RpropMLP(error_per="max").fit(X, y)


def test_initial_weights_are_uniform_in_the_seed_range():
    X, y = _blobs()
    m = RpropMLP(max_epochs=0, hidden=100).fit(X, y)
    w1, w2 = m.weights_
    assert w1.shape == (11, 100) and w2.shape == (101, 3)
    for w in (w1, w2):
        assert np.abs(w).max() <= 0.25 and np.abs(w).max() > 0.2


def test_seeded_and_reproducible():
    X, y = _blobs()
    a = RpropMLP(random_state=3).fit(X, y).decision_function(X)
    b = RpropMLP(random_state=3).fit(X, y).decision_function(X)
    c = RpropMLP(random_state=4).fit(X, y).decision_function(X)
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_warm_start_keeps_known_classes_and_adds_a_new_output():
    X, y = _blobs(k=3)
    m = RpropMLP(warm_start=True, max_epochs=0).fit(X[:30], y[:30])
    old = m.weights_[1].copy()
    m.fit(X, y)  # adds class c2, no training (0 epochs): weights are carried over
    assert m.classes_.tolist() == ["c0", "c1", "c2"]
    assert np.array_equal(m.weights_[1][:, :2], old)
    m.set_params(max_epochs=100)
    m.fit(X, y)
    assert (m.predict(X) == y).all()


def test_is_a_scikit_learn_estimator():
    m = clone(RpropMLP(hidden=7, random_state=2))
    assert m.get_params()["hidden"] == 7
    X, y = _blobs()
    assert m.fit(X, y).score(X, y) == 1.0


def test_bad_input_raises():
    X, y = _blobs()
    with pytest.raises(ValueError, match="NaN"):
        RpropMLP().fit(np.full_like(X, np.nan), y)
    with pytest.raises(ValueError, match="shape"):
        RpropMLP().fit(X, y[:5])
    with pytest.raises(ValueError, match="2-d"):
        RpropMLP().fit(X[0], y[:1])
    with pytest.raises(ValueError, match="not fitted"):
        RpropMLP().predict_proba(X)
    m = RpropMLP().fit(X, y)
    with pytest.raises(ValueError, match="features"):
        m.predict(X[:, :4])
