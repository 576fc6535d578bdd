"""The seed 002 learner: a three-layer MLP trained full-batch with RPROP.

Set-up of seed 002 §5 (there with ENCOG): input - 100 hidden sigmoid units -
one sigmoid output unit per class, weights and biases drawn uniformly from
[-0.25, 0.25], targets one-hot (1 for the class, 0 elsewhere), trained with
RPROP on the whole training set for at most 100 epochs or until the mean
squared error over all outputs is at most 0.01.

RPROP variant: iRPROP- (Igel and Huesken 2000): each weight has its own step,
grown by 1.2 while its gradient keeps its sign and shrunk by 0.5 when the
sign flips (then that weight's gradient is zeroed for one epoch); steps start
at 0.1 and stay in [1e-6, 50]. These are ENCOG's and Riedmiller's defaults.

The estimator follows scikit-learn (``fit``, ``predict``, ``predict_proba``,
``classes_``, ``get_params``), so it can be cloned and mixed with any
scikit-learn classifier in :class:`teachbot.learning.ensemble.HybridEnsemble`.
``predict_proba`` is the sigmoid outputs divided by their sum;
:meth:`RpropMLP.decision_function` gives the raw outputs.

With ``warm_start=True`` a second ``fit`` continues from the current weights;
classes already known keep their output units and a new class gets a freshly
drawn one. This makes teaching one more object a short top-up instead of a
new training (see the ensemble's ``add_object``).
"""

from __future__ import annotations

from typing import cast

import numpy as np
from numpy.typing import ArrayLike
from sklearn.base import BaseEstimator, ClassifierMixin
from threadpoolctl import threadpool_limits

_ETA_PLUS, _ETA_MINUS = 1.2, 0.5
_STEP_MIN, _STEP_MAX = 1e-6, 50.0


def _sigmoid(z: np.ndarray) -> np.ndarray:
    # Clipped at +-15 (outputs within 3e-7 of 0 and 1): products of derivatives of
    # saturated units otherwise underflow into float32 denormals, which made
    # training several times slower; exp never overflows either.
    return cast(np.ndarray, 1.0 / (1.0 + np.exp(-np.clip(z, -15.0, 15.0))))


class RpropMLP(ClassifierMixin, BaseEstimator):  # type: ignore[misc]  # sklearn is untyped
    """Three-layer sigmoid MLP with full-batch iRPROP- training (seed 002 §5).

    Parameters
    ----------
    hidden : int
        Hidden units (seed: 100).
    init_range : float
        Initial weights and biases are uniform in ``[-init_range, init_range]``.
    max_epochs : int
        Epoch limit (seed: 100).
    target_error : float
        Stop when the mean squared error over all outputs is at most this (seed: 0.01).
    step_init : float
        Initial RPROP step of every weight.
    error_per : {"output", "sample"}
        What ``target_error`` bounds: the mean squared error over all outputs
        (``"output"``, the seed's and ENCOG's) or the squared error summed
        over a sample's outputs, averaged over samples (``"sample"``). The
        first loosens as classes are added (with 50 classes a target output
        of 0.3 already meets 0.01); the second does not.
    warm_start : bool
        Continue from the current weights in the next ``fit``.
    random_state : int
        Seed of the initial weights; equal seeds give equal networks.

    Attributes
    ----------
    classes_ : ndarray
        Class labels in output order.
    weights_ : list of ndarray
        ``[W1 (d+1, hidden), W2 (hidden+1, k)]`` float32, last row = bias.
    n_epochs_ : int
        Epochs run by the last ``fit``.
    errors_ : list of float
        Mean squared error before each epoch's update in the last ``fit``.
    """

    def __init__(
        self,
        *,
        hidden: int = 100,
        init_range: float = 0.25,
        max_epochs: int = 100,
        target_error: float = 0.01,
        step_init: float = 0.1,
        error_per: str = "output",
        warm_start: bool = False,
        random_state: int = 0,
    ) -> None:
        self.hidden = hidden
        self.init_range = init_range
        self.max_epochs = max_epochs
        self.target_error = target_error
        self.step_init = step_init
        self.error_per = error_per
        self.warm_start = warm_start
        self.random_state = random_state

    # -- helpers -------------------------------------------------------------------------
    def _draw(self, rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
        return rng.uniform(-self.init_range, self.init_range, size=shape).astype(np.float32)

    def _check_X(self, X: ArrayLike) -> np.ndarray:
        X = np.asarray(X, dtype=np.float32)
        if X.ndim != 2 or X.shape[0] == 0:
            raise ValueError(
                f"X must be a non-empty 2-d array (n_samples, n_features), got shape {X.shape}"
            )
        if not np.isfinite(X).all():
            raise ValueError("X contains NaN or infinity")
        return X

    def _init_weights(self, n_features: int, classes: np.ndarray) -> list[np.ndarray]:
        rng = np.random.default_rng(self.random_state)
        w1 = self._draw(rng, (n_features + 1, self.hidden))
        w2 = self._draw(rng, (self.hidden + 1, classes.size))
        if not (self.warm_start and hasattr(self, "weights_")):
            return [w1, w2]
        old_w1, old_w2 = self.weights_
        if old_w1.shape != w1.shape:
            raise ValueError(
                f"warm start with {n_features} features, the network has {old_w1.shape[0] - 1}"
            )
        # Known classes keep their output unit; a new class gets the fresh column.
        old_index = {c: i for i, c in enumerate(self.classes_.tolist())}
        for j, c in enumerate(classes.tolist()):
            if c in old_index:
                w2[:, j] = old_w2[:, old_index[c]]
        return [old_w1.copy(), w2]

    def _forward(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        w1, w2 = self.weights_
        hidden = _sigmoid(X @ w1[:-1] + w1[-1])
        return hidden, _sigmoid(hidden @ w2[:-1] + w2[-1])

    # -- estimator API -------------------------------------------------------------------
    def fit(self, X: ArrayLike, y: ArrayLike) -> RpropMLP:
        """Train on ``X`` (n, d) floats and labels ``y`` (n,)."""
        X = self._check_X(X)
        y = np.asarray(y)
        if y.shape != (X.shape[0],):
            raise ValueError(f"y must have shape ({X.shape[0]},), got {y.shape}")
        if self.error_per not in ("output", "sample"):
            raise ValueError(f"error_per must be 'output' or 'sample', got {self.error_per!r}")
        if self.hidden < 1 or self.max_epochs < 0:
            raise ValueError(
                f"hidden must be >= 1 and max_epochs >= 0, got {self.hidden}, {self.max_epochs}"
            )
        classes, y_index = np.unique(y, return_inverse=True)
        self.weights_ = self._init_weights(X.shape[1], classes)
        self.classes_ = classes
        self.n_features_in_ = X.shape[1]
        targets = np.zeros((X.shape[0], classes.size), dtype=np.float32)
        targets[np.arange(X.shape[0]), y_index] = 1.0
        error_scale = 1.0 if self.error_per == "output" else float(classes.size)
        self.errors_: list[float] = []
        self.n_epochs_ = 0
        # One BLAS thread: these matrices are small, and on a shared machine more
        # threads only wait for each other (measured 5x slower with 2 busy cores).
        with threadpool_limits(limits=1, user_api="blas"):
            self._rprop(X, targets, error_scale)
        return self

    def _rprop(self, X: np.ndarray, targets: np.ndarray, error_scale: float) -> None:
        steps = [np.full_like(w, self.step_init) for w in self.weights_]
        prev = [np.zeros_like(w) for w in self.weights_]
        n_out = targets.size
        for _ in range(self.max_epochs):
            hidden, out = self._forward(X)
            diff = out - targets
            error = float(np.mean(diff * diff)) * error_scale
            self.errors_.append(error)
            if error <= self.target_error:
                break
            # Gradient of the mean squared error (its scale does not matter to RPROP).
            d_out = diff * out * (1.0 - out) * (2.0 / n_out)
            w2 = self.weights_[1]
            d_hidden = (d_out @ w2[:-1].T) * hidden * (1.0 - hidden)
            grads = [
                np.vstack([X.T @ d_hidden, d_hidden.sum(axis=0, keepdims=True)]),
                np.vstack([hidden.T @ d_out, d_out.sum(axis=0, keepdims=True)]),
            ]
            for w, g, g_prev, step in zip(self.weights_, grads, prev, steps, strict=True):
                agree = g * g_prev
                step[agree > 0] = np.minimum(step[agree > 0] * _ETA_PLUS, _STEP_MAX)
                step[agree < 0] = np.maximum(step[agree < 0] * _ETA_MINUS, _STEP_MIN)
                g[agree < 0] = 0.0  # iRPROP-: no move after a sign change
                w -= np.sign(g) * step
                g_prev[...] = g
            self.n_epochs_ += 1

    def decision_function(self, X: ArrayLike) -> np.ndarray:
        """Raw sigmoid outputs, shape ``(n, n_classes)``, each in (0, 1)."""
        if not hasattr(self, "weights_"):
            raise ValueError("this RpropMLP is not fitted yet; call fit first")
        X = self._check_X(X)
        if X.shape[1] != self.n_features_in_:
            raise ValueError(
                f"X has {X.shape[1]} features, the network expects {self.n_features_in_}"
            )
        return self._forward(X)[1]

    def predict_proba(self, X: ArrayLike) -> np.ndarray:
        """Outputs divided by their row sum: confidences that add up to 1."""
        out = self.decision_function(X).astype(np.float64) + 1e-12
        return cast(np.ndarray, out / out.sum(axis=1, keepdims=True))

    def predict(self, X: ArrayLike) -> np.ndarray:
        return cast(np.ndarray, self.classes_[np.argmax(self.decision_function(X), axis=1)])
