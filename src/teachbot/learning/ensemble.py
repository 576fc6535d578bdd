"""The hybrid ensemble of seed 002 §4: learners over different features, weighted vote.

Each learner is a classifier (by default the seed's :class:`RpropMLP`; any
scikit-learn classifier with ``predict_proba`` works) over one feature type
of :data:`teachbot.vision.features.EXTRACTORS`, with a weight ``g``. The
seed's set-up is the default (:func:`seed_learners`): five colour and
texture learners, three pixel-pattern (TinyPic) learners and two keypoint
learners, networks differing by their random seed.

Vote
----
Seed 002 eq. (1) as printed::

    o_ensemble,c = max_l(o_l,c * g_l) / sum_l(o_l,c * g_l)

taken literally, this is the share of the strongest learner in the total
support of class ``c``: it is 1 for a class that only one learner supports
even weakly, and 1 / L when all L learners agree fully, so it cannot be the
vote the seed meant (its confidences are compared with 0.45). Two votes are
offered (``vote=``):

* ``"mean"`` (default): the weighted mean of the learners' confidences,
  ``o_c = sum_l(g_l o_l,c) / sum_l g_l``; with confidences that sum to 1 per
  learner, the ensemble's sum to 1 too, and 0.45 is a meaningful bar;
* ``"eq1"``: the printed formula, kept for the comparison in
  docs/EVALUATION.md.

The winning class is the one with the highest ``o_c``, and its ``o_c`` is
the confidence; below ``threshold`` (0.45, seed 002 §5.2) the answer is
:data:`UNKNOWN`.

Calibrated "unknown" and a prior
--------------------------------
With ``novelty=NoveltyParams(...)`` the ensemble also keeps a
:class:`~teachbot.learning.novelty.NoveltyModel` over the taught views: the
vote picks the label, and the label stands only if the view is near enough
to that label's own taught views (a distance calibrated on them by
leave-one-out); otherwise the answer is :data:`UNKNOWN`. So one taught label
is a valid memory (its own object is recognised, any other is unknown), and
an object never taught is unknown rather than the closest label. A prior
(``prior=``: a weight per label, e.g. from the colour the person taught)
multiplies the vote before the decision: a soft weight, never an override.
Without ``novelty`` (the default) everything is as in the seed, so the COIL
figures are unchanged.

Memory and incremental teaching
-------------------------------
The ensemble keeps every taught view's feature vectors (not the images), so
:meth:`HybridEnsemble.add_object` only extracts the new views' features and
retrains: RPROP learners continue from their weights (warm start, a new
output unit for the new class), other learners are refitted from memory.
:meth:`to_state` / :meth:`from_state` give plain arrays plus JSON metadata
(format version :data:`STATE_VERSION`) for
:mod:`teachbot.knowledge.appearance`.
"""

from __future__ import annotations

import importlib
import json
from collections.abc import Callable, Collection, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, cast

import numpy as np
from sklearn.base import clone

from teachbot.learning.metrics import UNKNOWN_THRESHOLD
from teachbot.learning.mlp import RpropMLP
from teachbot.learning.novelty import NoveltyModel, NoveltyParams
from teachbot.learning.shape3d import shape3d_features
from teachbot.learning.silhouette import silhouette_features
from teachbot.types import RoiPic
from teachbot.vision.features import EXTRACTORS

UNKNOWN = "unknown"
STATE_VERSION = 1
VOTES = ("mean", "eq1")
#: The project's feature extractors plus the learning layer's own silhouette and
#: 3-D shape (from a :class:`~teachbot.learning.shape3d.DepthRoi`'s points).
DEFAULT_EXTRACTORS: dict[str, Callable[[RoiPic], np.ndarray]] = {
    **EXTRACTORS, "silhouette": silhouette_features, "shape3d": shape3d_features,
}
OUTPUTS = ("normalised", "raw")

#: Feature type -> learner type name used in reports.
LEARNER_TYPES = {
    "colour_texture": "colour & texture",
    "tiny_pic": "pixel pattern",
    "keypoint_sift": "keypoint hash (SIFT)",
    "keypoint_orb": "keypoint hash (ORB)",
    "zernike": "neuro-Zernike shape",
    "silhouette": "silhouette size & shape",
    "shape3d": "3-D shape from depth",
}


@dataclass
class LearnerSpec:
    """One member of the ensemble.

    Attributes
    ----------
    feature : str
        Key of the feature extractor (see ``HybridEnsemble(extractors=...)``).
    estimator : classifier
        An unfitted scikit-learn style classifier; it is cloned before fitting.
    weight : float
        The seed's ``g``.
    name : str
        Shown in reports; defaults to ``feature`` plus a number.
    """

    feature: str
    estimator: object
    weight: float = 1.0
    name: str = ""
    fitted: Any = field(default=None, repr=False)  # a fitted scikit-learn classifier


def seed_learners(
    *,
    colour_texture: int = 5,
    tiny_pic: int = 3,
    keypoint: int = 2,
    keypoint_feature: str = "keypoint_orb",
    zernike: int = 0,
    silhouette: int = 0,
    shape3d: int = 0,
    weights: Mapping[str, float] | None = None,
    random_state: int = 0,
    error_per: str = "sample",
    **mlp_options: Any,
) -> list[LearnerSpec]:
    """Seed 002's set-up: 5 colour & texture, 3 pixel-pattern, 2 keypoint RPROP MLPs.

    Parameters
    ----------
    zernike : int
        Extra neuro-Zernike shape learners (not in the seed; default none).
    silhouette : int
        Extra learners over :func:`~teachbot.learning.silhouette.silhouette_features`
        (not in the seed; for crops of a known scale; default none).
    shape3d : int
        Extra learners over :func:`~teachbot.learning.shape3d.shape3d_features`
        (not in the seed; for views with depth points; default none).
    weights : mapping, optional
        ``g`` per feature type (default 1 for all).
    random_state : int
        Learner ``i`` gets seed ``random_state + i``.
    error_per : {"sample", "output"}
        The RPROP stop rule (:class:`RpropMLP`). The seed's ``"output"``
        (mean over all outputs <= 0.01) stops far too early with many
        classes (recall 0.22 on 50 COIL objects, docs/EVALUATION.md), so the
        default bounds the error summed over each sample's outputs instead.
    mlp_options
        Passed to every :class:`RpropMLP`.
    """
    weights = dict(weights or {})
    used = {"colour_texture", "tiny_pic", keypoint_feature, "zernike", "silhouette", "shape3d"}
    if set(weights) - used:
        raise ValueError(f"weights given for {sorted(set(weights) - used)}; the learners use "
                         f"{sorted(used)}")
    specs: list[LearnerSpec] = []
    for feature, count in (
        ("colour_texture", colour_texture),
        ("tiny_pic", tiny_pic),
        (keypoint_feature, keypoint),
        ("zernike", zernike),
        ("silhouette", silhouette),
        ("shape3d", shape3d),
    ):
        for k in range(count):
            seed = random_state + len(specs)
            specs.append(
                LearnerSpec(
                    feature=feature,
                    estimator=RpropMLP(random_state=seed, warm_start=True, error_per=error_per,
                                   **mlp_options),
                    weight=float(weights.get(feature, 1.0)),
                    name=f"{feature}_{k}",
                )
            )
    return specs


def _check_rois(rois: Sequence[RoiPic]) -> list[RoiPic]:
    rois = list(rois)
    if not rois:
        raise ValueError("no views given; at least one RoiPic is needed")
    return rois


class HybridEnsemble:
    """Seed 002's hybrid ensemble with an incremental teaching API.

    Parameters
    ----------
    learners : list of LearnerSpec, optional
        Members; :func:`seed_learners` by default.
    threshold : float
        Confidence below which the answer is ``"unknown"`` (seed: 0.45).
    vote : {"mean", "eq1"}
        How the learners' confidences are combined (module docstring).
    outputs : {"normalised", "raw"}
        What an RPROP learner contributes: its sigmoid outputs divided by
        their sum (``predict_proba``), or the raw outputs, the seed's ``o``
        (``decision_function``). Raw outputs stay low for an object never
        taught, so more of those come out "unknown" (docs/EVALUATION.md);
        other learners always give ``predict_proba``.
    extractors : mapping, optional
        Feature name -> function(RoiPic) -> 1-d array; the project's
        :data:`~teachbot.vision.features.EXTRACTORS` and ``"silhouette"``
        (:data:`DEFAULT_EXTRACTORS`) by default.
    novelty : NoveltyParams, optional
        Calibrated "unknown" (module docstring); None keeps the seed's rule
        (confidence below ``threshold`` only).
    """

    def __init__(
        self,
        learners: Sequence[LearnerSpec] | None = None,
        *,
        threshold: float = UNKNOWN_THRESHOLD,
        vote: str = "mean",
        outputs: str = "normalised",
        extractors: Mapping[str, Callable[[RoiPic], np.ndarray]] | None = None,
        novelty: NoveltyParams | None = None,
    ) -> None:
        if vote not in VOTES:
            raise ValueError(f"vote must be one of {VOTES}, got {vote!r}")
        if outputs not in OUTPUTS:
            raise ValueError(f"outputs must be one of {OUTPUTS}, got {outputs!r}")
        if not 0.0 <= threshold <= 1.0:
            raise ValueError(f"threshold must be in [0, 1], got {threshold}")
        self.learners = list(seed_learners() if learners is None else learners)
        if not self.learners:
            raise ValueError("an ensemble needs at least one learner")
        self.extractors = dict(DEFAULT_EXTRACTORS if extractors is None else extractors)
        for i, spec in enumerate(self.learners):
            if spec.feature not in self.extractors:
                raise ValueError(
                    f"learner {spec.name or i} uses unknown feature "
                    f"{spec.feature!r}; known: {sorted(self.extractors)}"
                )
            if spec.weight < 0:
                raise ValueError(f"learner weight g must be >= 0, got {spec.weight}")
            spec.name = spec.name or f"{spec.feature}_{i}"
        self.threshold = threshold
        self.vote = vote
        self.outputs = outputs
        self.novelty_params = novelty
        if novelty is not None:
            unknown = [n for n, _ in novelty.weights if n not in self.extractors]
            if unknown:
                raise ValueError(f"novelty weights name unknown features {unknown}; known: "
                                 f"{sorted(self.extractors)}")
        self.novelty: NoveltyModel | None = None
        self.memory: dict[str, np.ndarray] = {}
        self.labels = np.array([], dtype=object)

    # -- features ------------------------------------------------------------------------
    @property
    def feature_names(self) -> list[str]:
        """Feature types the members (and the novelty model) use, in first-use order."""
        names = [s.feature for s in self.learners]
        if self.novelty_params is not None:
            names += [n for n, _ in self.novelty_params.weights]
        return list(dict.fromkeys(names))

    def extract(self, rois: Sequence[RoiPic]) -> dict[str, np.ndarray]:
        """Feature matrices ``{feature: (n, d)}`` of the views, each feature computed once."""
        rois = _check_rois(rois)
        return {
            name: np.stack([self.extractors[name](r) for r in rois]).astype(np.float32)
            for name in self.feature_names
        }

    # -- teaching ------------------------------------------------------------------------
    @property
    def classes_(self) -> np.ndarray:
        """Known object labels, sorted."""
        return np.unique(self.labels) if self.labels.size else np.array([], dtype=object)

    def fit_features(self, features: Mapping[str, np.ndarray], labels: Sequence[str]) -> None:
        """Forget everything and learn from feature matrices (as from :meth:`extract`)."""
        self.memory = {}
        self.labels = np.array([], dtype=object)
        for spec in self.learners:
            spec.fitted = None
        self._add_features(features, labels)

    def fit(self, rois: Sequence[RoiPic], labels: Sequence[str]) -> HybridEnsemble:
        """Forget everything and learn the labelled views."""
        self.fit_features(self.extract(rois), labels)
        return self

    def add_object(self, rois: Sequence[RoiPic], label: str) -> None:
        """Teach views of one object (new or already known) and retrain.

        The stored views stay; RPROP learners warm-start from their weights.
        """
        if not isinstance(label, str) or not label.strip() or label == UNKNOWN:
            raise ValueError(
                f"label must be a non-empty name other than {UNKNOWN!r}, got {label!r}"
            )
        rois = _check_rois(rois)
        self._add_features(self.extract(rois), [label] * len(rois))

    def _add_features(self, features: Mapping[str, np.ndarray], labels: Sequence[str]) -> None:
        label_array = np.asarray(labels, dtype=object)
        missing = set(self.feature_names) - set(features)
        if missing:
            raise ValueError(f"features missing for {sorted(missing)}")
        for name in self.feature_names:
            if features[name].shape[0] != label_array.size:
                raise ValueError(
                    f"feature {name!r} has {features[name].shape[0]} rows for "
                    f"{label_array.size} labels"
                )
        if UNKNOWN in set(label_array.tolist()):
            raise ValueError(f"{UNKNOWN!r} is reserved and cannot be a label")
        for name in self.feature_names:
            new = np.asarray(features[name], dtype=np.float32)
            self.memory[name] = (
                new if name not in self.memory else np.vstack([self.memory[name], new])
            )
        self.labels = np.concatenate([self.labels, label_array])
        self._train()

    def _train(self) -> None:
        y = self.labels.astype(str)
        if self.novelty_params is not None:
            self.novelty = NoveltyModel(self.novelty_params).fit(self.memory, y)
        if np.unique(y).size < 2:
            # One object only: nothing to discriminate; every view is that object.
            for spec in self.learners:
                spec.fitted = None
            return
        for spec in self.learners:
            est = spec.fitted
            if not (isinstance(est, RpropMLP) and est.warm_start):
                est = clone(spec.estimator)
            spec.fitted = est.fit(self.memory[spec.feature], y)

    # -- classifying ---------------------------------------------------------------------
    def _learner_probas(
        self, features: Mapping[str, np.ndarray], specs: Sequence[LearnerSpec]
    ) -> list[np.ndarray]:
        """Each member's confidences over :attr:`classes_`, shape (n, k) each."""
        classes = self.classes_.astype(str)
        out = []
        for spec in specs:
            if spec.fitted is None:
                raise ValueError(f"learner {spec.name} is not fitted; teach the ensemble first")
            if self.outputs == "raw" and isinstance(spec.fitted, RpropMLP):
                p = spec.fitted.decision_function(features[spec.feature])
            else:
                p = spec.fitted.predict_proba(features[spec.feature])
            full = np.zeros((p.shape[0], classes.size))
            cols = np.searchsorted(classes, np.asarray(spec.fitted.classes_).astype(str))
            full[:, cols] = p
            out.append(full)
        return out

    def combine(self, probas: Sequence[np.ndarray], weights: Sequence[float]) -> np.ndarray:
        """Ensemble confidences ``(n, k)`` from members' ``(n, k)`` confidences by the vote."""
        g = np.asarray(weights, dtype=float)
        stack = np.stack(probas) * g[:, None, None]  # (L, n, k)
        if self.vote == "mean":
            return cast(np.ndarray, stack.sum(axis=0) / max(g.sum(), 1e-12))
        total = stack.sum(axis=0)
        return np.where(total > 0, stack.max(axis=0) / np.maximum(total, 1e-12), 0.0)

    def predict_proba_features(
        self, features: Mapping[str, np.ndarray], *, members: Sequence[int] | None = None
    ) -> np.ndarray:
        """Ensemble confidences over :attr:`classes_` for feature matrices.

        ``members`` restricts the vote to some learners (indices), e.g. one type.
        """
        if self.labels.size == 0:
            raise ValueError("the ensemble knows no object yet; teach one first")
        n = next(iter(features.values())).shape[0]
        if self.classes_.size == 1:
            return np.ones((n, 1))
        idx = range(len(self.learners)) if members is None else list(members)
        specs = [self.learners[i] for i in idx]
        return self.combine(self._learner_probas(features, specs), [s.weight for s in specs])

    def _prior_matrix(
        self, prior: Mapping[str, float] | np.ndarray | None, n: int
    ) -> np.ndarray | None:
        if prior is None:
            return None
        classes = [str(c) for c in self.classes_]
        if isinstance(prior, Mapping):
            unknown = set(prior) - set(classes)
            if unknown:
                raise ValueError(f"prior names labels {sorted(unknown)} that were never taught; "
                                 f"taught: {classes}")
            row = np.array([float(prior.get(c, 1.0)) for c in classes])
            m = np.tile(row, (n, 1))
        else:
            m = np.broadcast_to(np.asarray(prior, dtype=float), (n, len(classes))).copy()
        if not np.all(np.isfinite(m)) or np.any(m < 0):
            raise ValueError("prior weights must be finite and >= 0")
        return m

    def decide(
        self,
        proba: np.ndarray,
        *,
        prior: Mapping[str, float] | np.ndarray | None = None,
        novelty: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Labels (or ``"unknown"``) and confidences from ensemble outputs.

        Parameters
        ----------
        proba : (n, k)
            Ensemble confidences over :attr:`classes_`.
        prior : mapping label -> weight, or array (k,) / (n, k), optional
            Multiplies the vote (then renormalised): a soft preference.
            Labels not named weigh 1. A row of zeros leaves the vote as it is.
        novelty : (n, k), optional
            Novelty scores (:class:`NoveltyModel`); the chosen label stands
            only with a score <= 1, and its confidence is scaled by
            ``1 - score / 2`` (so a known view keeps at least half).
        """
        proba = np.asarray(proba, dtype=float)
        weights = self._prior_matrix(prior, proba.shape[0])
        if weights is not None:
            weighted = proba * weights
            sums = weighted.sum(axis=1, keepdims=True)
            proba = np.where(sums > 0, weighted / np.maximum(sums, 1e-12), proba)
        best = np.argmax(proba, axis=1)
        rows = np.arange(proba.shape[0])
        conf = proba[rows, best]
        labels = self.classes_.astype(object)[best]
        unknown = conf < self.threshold
        if novelty is not None:
            score = np.asarray(novelty, dtype=float)[rows, best]
            unknown |= ~(score <= 1.0)
            conf = conf * np.clip(1.0 - score / 2.0, 0.0, 1.0)
        labels[unknown] = UNKNOWN
        return labels, conf

    def set_novelty(self, params: NoveltyParams | None) -> None:
        """Switch the calibrated "unknown" on (or off, with None) and calibrate it
        on the taught views now; ValueError if a named feature was never stored."""
        if params is not None:
            unknown = [n for n, _ in params.weights if n not in self.extractors]
            if unknown:
                raise ValueError(f"novelty weights name unknown features {unknown}; known: "
                                 f"{sorted(self.extractors)}")
            missing = [n for n, _ in params.weights if self.memory and n not in self.memory]
            if missing:
                raise ValueError(f"the taught views have no {missing} features; stored: "
                                 f"{sorted(self.memory)}")
        self.novelty_params = params
        self.novelty = None
        if params is not None and self.labels.size:
            self.novelty = NoveltyModel(params).fit(self.memory, self.labels.astype(str))

    def novelty_scores(self, features: Mapping[str, np.ndarray], *,
                       skip: Collection[str] = ()) -> np.ndarray | None:
        """Novelty scores ``(n, k)`` of feature matrices, None without a novelty model;
        ``skip`` leaves feature types out (:meth:`NoveltyModel.scores`)."""
        return None if self.novelty is None else self.novelty.scores(features, skip=skip)

    def predict(
        self, rois: Sequence[RoiPic], *, prior: Mapping[str, float] | np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Labels (or ``"unknown"``) and confidences of the views."""
        features = self.extract(rois)
        return self.decide(self.predict_proba_features(features), prior=prior,
                           novelty=self.novelty_scores(features))

    def classify(
        self, roi: RoiPic, *, prior: Mapping[str, float] | np.ndarray | None = None
    ) -> tuple[str, float]:
        """One view's label (or ``"unknown"``) and confidence."""
        labels, conf = self.predict([roi], prior=prior)
        return str(labels[0]), float(conf[0])

    def classify_views(
        self,
        rois: Sequence[RoiPic],
        *,
        prior: Mapping[str, float] | np.ndarray | None = None,
        skip_features: Collection[str] = (),
    ) -> tuple[str, float]:
        """One answer for several views of the same object: the views' votes and
        novelty scores are averaged, then decided once.

        ``skip_features`` leaves feature types out of the vote and the novelty
        score (e.g. ``("shape3d",)`` for views without depth points);
        ValueError when no learner is left.
        """
        features = self.extract(rois)
        skip = set(skip_features)
        members = [i for i, s in enumerate(self.learners) if s.feature not in skip]
        if not members:
            raise ValueError(f"skipping {sorted(skip)} leaves no learner in the ensemble")
        proba = self.predict_proba_features(features, members=members).mean(axis=0,
                                                                           keepdims=True)
        scores = self.novelty_scores(features, skip=skip)
        if scores is not None:
            scores = scores.mean(axis=0, keepdims=True)
        labels, conf = self.decide(proba, prior=prior, novelty=scores)
        return str(labels[0]), float(conf[0])

    def members_of_type(self, feature: str) -> list[int]:
        """Indices of the learners over one feature type."""
        return [i for i, s in enumerate(self.learners) if s.feature == feature]

    # -- state ---------------------------------------------------------------------------
    def to_state(self) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Plain arrays and JSON-able metadata that :meth:`from_state` rebuilds exactly.

        Arrays: ``memory/<feature>`` (taught views' features), ``labels``,
        and ``learner<i>/w<j>`` for RPROP learners. Other learners are
        described by class path and parameters and refitted from memory on
        load (scikit-learn estimators are deterministic given their seed).
        """
        arrays: dict[str, np.ndarray] = {f"memory/{k}": v for k, v in self.memory.items()}
        arrays["labels"] = self.labels.astype(str)
        learners = []
        for i, spec in enumerate(self.learners):
            est = spec.estimator
            entry = {
                "name": spec.name,
                "feature": spec.feature,
                "weight": spec.weight,
                "class": f"{type(est).__module__}.{type(est).__qualname__}",
                "params": _jsonable_params(est),
                "fitted": spec.fitted is not None,
            }
            if isinstance(spec.fitted, RpropMLP):
                for j, w in enumerate(spec.fitted.weights_):
                    arrays[f"learner{i}/w{j}"] = w
                arrays[f"learner{i}/classes"] = spec.fitted.classes_.astype(str)
            learners.append(entry)
        meta = {
            "format": "teachbot.hybrid_ensemble",
            "version": STATE_VERSION,
            "threshold": self.threshold,
            "vote": self.vote,
            "outputs": self.outputs,
            "novelty": None if self.novelty_params is None else self.novelty_params.to_dict(),
            "learners": learners,
        }
        return arrays, json.loads(json.dumps(meta))

    @classmethod
    def from_state(
        cls,
        arrays: Mapping[str, np.ndarray],
        meta: Mapping[str, Any],
        *,
        extractors: Mapping[str, Callable[[RoiPic], np.ndarray]] | None = None,
    ) -> HybridEnsemble:
        """Rebuild an ensemble saved by :meth:`to_state`; ValueError on a wrong format."""
        if meta.get("format") != "teachbot.hybrid_ensemble":
            raise ValueError(f"not a hybrid ensemble state (format {meta.get('format')!r})")
        if meta.get("version") != STATE_VERSION:
            raise ValueError(
                f"ensemble state version {meta.get('version')!r} is not supported; "
                f"this teachbot reads version {STATE_VERSION}"
            )
        specs = [
            LearnerSpec(
                feature=e["feature"],
                estimator=_build_estimator(e["class"], e["params"]),
                weight=float(e["weight"]),
                name=e["name"],
            )
            for e in meta["learners"]
        ]
        ens = cls(
            specs,
            threshold=float(meta["threshold"]),
            vote=meta["vote"],
            outputs=meta.get("outputs", "normalised"),
            extractors=extractors,
            novelty=(NoveltyParams.from_dict(meta["novelty"]) if meta.get("novelty") else None),
        )
        ens.memory = {
            k.split("/", 1)[1]: np.asarray(v, dtype=np.float32)
            for k, v in arrays.items()
            if k.startswith("memory/")
        }
        ens.labels = np.asarray(arrays["labels"]).astype(object)
        y = ens.labels.astype(str)
        for i, (spec, entry) in enumerate(zip(ens.learners, meta["learners"], strict=True)):
            if not entry["fitted"]:
                continue
            if f"learner{i}/w0" in arrays:
                est = clone(spec.estimator)
                est.weights_ = [
                    np.asarray(arrays[f"learner{i}/w{j}"], dtype=np.float32) for j in range(2)
                ]
                est.classes_ = np.asarray(arrays[f"learner{i}/classes"]).astype(str)
                est.n_features_in_ = est.weights_[0].shape[0] - 1
                spec.fitted = est
            else:
                spec.fitted = clone(spec.estimator).fit(ens.memory[spec.feature], y)
        if ens.novelty_params is not None and y.size:
            # recomputed from the stored views: deterministic, nothing else to save
            ens.novelty = NoveltyModel(ens.novelty_params).fit(ens.memory, y)
        return ens


def _jsonable_params(est: Any) -> dict[str, Any]:
    params: dict[str, Any] = est.get_params(deep=False)
    try:
        json.dumps(params)
    except TypeError:
        raise ValueError(
            f"{type(est).__name__} parameters are not plain values and cannot be "
            "saved; use estimators with plain parameters"
        ) from None
    return params


#: Only classes from these packages are rebuilt from a state file.
_TRUSTED_PACKAGES = ("sklearn.", "teachbot.")


def _build_estimator(path: str, params: Mapping[str, Any]) -> Any:
    if not path.startswith(_TRUSTED_PACKAGES):
        raise ValueError(f"estimator class {path!r} is not from {_TRUSTED_PACKAGES}")
    module, _, name = path.rpartition(".")
    try:
        klass = getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError):
        raise ValueError(f"estimator class {path!r} cannot be found") from None
    return klass(**params)
