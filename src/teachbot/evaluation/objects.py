"""``teachbot evaluate objects``: object learning on COIL views, seed 002 Table 3 protocol.

Per object, 15 training views and the rest for testing, split by blocks of
angle (three sectors of the turntable circle; in each the first five poses
train, the others test). Precision and recall as seed 002 §5.2 defines them
(tp right class, fp wrong class, fn confidence < 0.45) for each learner type
voting alone, for the hybrid ensemble, and for a plain baseline run on the
same split: 1-nearest-neighbour on the raw pixels of the whole image
(its "confidence" is always 1, so its recall equals its precision).
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from sklearn.neighbors import KNeighborsClassifier
from threadpoolctl import threadpool_limits

from teachbot.config import Settings
from teachbot.evaluation.progress import Progress, tracked
from teachbot.learning.datasets import SUBSETS, angle_block_split, load_labelled_dir, read_labels
from teachbot.learning.ensemble import (
    LEARNER_TYPES,
    UNKNOWN,
    VOTES,
    HybridEnsemble,
    seed_learners,
)
from teachbot.learning.metrics import seed_precision_recall
from teachbot.learning.novelty import NoveltyParams
from teachbot.vision.image import read_image

#: Seed 002 Table 3 (left: all ten objects, right: similar objects).
SEED_TABLE_3 = {
    "all": {
        "pixel pattern": (0.590, 0.976),
        "colour & texture": (0.984, 1.000),
        "standardised SURF": (0.391, 0.895),
        "ensemble": (0.979, 0.939),
    },
    "similar": {
        "pixel pattern": (0.644, 1.000),
        "colour & texture": (0.893, 1.000),
        "standardised SURF": (0.621, 1.000),
        "ensemble": (1.000, 1.000),
    },
}


# evaluate_objects measures and returns an ObjectsReport; teachbot.interfaces.evaluate.objects
# parses the options and prints (issue 11 §1).

STOP_RULES = ("sample", "output")
KEYPOINTS = ("sift", "orb")
OUTPUTS = ("normalised", "raw")


@dataclass(frozen=True)
class ObjectsParams:
    """What ``evaluate objects`` measures on (defaults = the command's option defaults).

    Parameters
    ----------
    data : Path or None
        Directory with images and ``labels.csv``; None: ``<data_dir>/coil-100``.
    objects : int or None
        Use the first N objects in ``labels.csv`` order (N >= 2); None: ``subset``.
    subset : str
        A named COIL-100 subset or ``"all"`` (used when ``objects`` is None).
    pose_step : float
        Keep poses that are multiples of this many degrees; 0 keeps all.
    train, blocks : int
        Training views per object and angle blocks per object.
    vote, stop, keypoints, outputs : str
        Ensemble vote, RPROP stop rule, keypoint detector, what RPROP learners vote with.
    unseen : int
        Never teach the last K selected objects (open set).
    zernike : int
        Number of neuro-Zernike shape learners to add.
    weights : dict of str to float
        Learner weight per feature type (missing: 1).
    novelty : float
        Margin of the calibrated "unknown" row; 0: no such row.
    seed : int
        Random seed of the learners.
    """

    data: Path | None = None
    objects: int | None = None
    subset: str = "all"
    pose_step: float = 15.0
    train: int = 15
    blocks: int = 3
    vote: str = "mean"
    stop: str = "sample"
    keypoints: str = "orb"
    outputs: str = "normalised"
    unseen: int = 0
    zernike: int = 0
    weights: dict[str, float] = field(default_factory=dict)
    novelty: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        if self.data is not None and not isinstance(self.data, str | Path):
            raise ValueError(f"data must be a directory path or None, got {self.data!r}")
        for name in ("train", "blocks", "unseen", "zernike", "seed"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise ValueError(f"{name} must be a whole number >= 0, got {value!r}")
        if self.objects is not None and (isinstance(self.objects, bool)
                                         or not isinstance(self.objects, int)):
            raise ValueError(f"objects must be a whole number or None, got {self.objects!r}")
        for name in ("pose_step", "novelty"):
            value = getattr(self, name)
            if (isinstance(value, bool) or not isinstance(value, int | float)
                    or not math.isfinite(value)):
                raise ValueError(f"{name} must be a finite number, got {value!r}")
        if self.pose_step < 0:
            raise ValueError(f"pose_step must be >= 0 (0 keeps all poses), got {self.pose_step}")
        if self.novelty < 0:
            raise ValueError(f"--novelty must be 0 (off) or a margin > 0, got {self.novelty}")
        for name, accepted in (("subset", (*SUBSETS, "all")), ("vote", VOTES),
                               ("stop", STOP_RULES), ("keypoints", KEYPOINTS),
                               ("outputs", OUTPUTS)):
            if getattr(self, name) not in accepted:
                raise ValueError(f"{name} must be one of {', '.join(accepted)}, "
                                 f"got {getattr(self, name)!r}")
        if not isinstance(self.weights, dict) or not all(
                isinstance(k, str) and isinstance(v, int | float) and not isinstance(v, bool)
                for k, v in self.weights.items()):
            raise ValueError(f"weights must map feature names to numbers, got {self.weights!r}")


@dataclass(frozen=True)
class ObjectsReport:
    """Precision/recall per learner type, ensemble and baseline; fields = the ``--json`` keys.

    ``results`` maps a classifier name to ``precision, recall, tp, fp, fn, learners``;
    ``unseen_objects`` is None without ``unseen`` objects, else their names, view
    count and each classifier's ``unknown_rate``.
    """

    data: str
    objects: int
    views: int
    train_views: int
    test_views: int
    split: str
    vote: str
    outputs: str
    stop_rule: str
    keypoints: str
    weights: dict[str, float]
    threshold: float
    results: dict[str, dict[str, Any]]
    baseline_1nn_raw_pixels: dict[str, Any]
    seconds: dict[str, float]
    ensemble_misses: list[dict[str, Any]]
    unseen_objects: dict[str, Any] | None

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object."""
        return asdict(self)


def _select_labels(directory: Path, params: ObjectsParams) -> list[str] | None:
    if params.objects:
        if params.objects < 2:
            raise ValueError(f"--objects must be at least 2, got {params.objects}")
        order = list(dict.fromkeys(r[1] for r in read_labels(directory)))
        if params.objects > len(order):
            raise ValueError(f"--objects {params.objects}: {directory} has only {len(order)}")
        return order[: params.objects]
    if params.subset != "all":
        return list(SUBSETS[params.subset])
    return None


def parse_weights(text: str) -> dict[str, float]:
    """``"F=G,..."`` -> ``{F: G}`` (ValueError naming an item that is not FEATURE=NUMBER)."""
    weights = {}
    for item in filter(None, (t.strip() for t in text.split(","))):
        name, sep, value = item.partition("=")
        try:
            weights[name.strip()] = float(value)
        except ValueError:
            sep = ""
        if not sep:
            raise ValueError(f"--weights item {item!r} is not FEATURE=NUMBER")
    return weights


def _novelty_params(margin: float) -> NoveltyParams:
    if not margin > 0:
        raise ValueError(f"--novelty must be a margin > 0, got {margin}")
    return NoveltyParams(combine="max", margin=margin,
                         weights=(("colour_texture", 1.0), ("tiny_pic", 1.0)))


def raw_pixel_baseline(
    directory: Path, files: list[str], y: np.ndarray, train: np.ndarray, test: np.ndarray
) -> dict:
    """1-NN on the whole image's raw pixels (no segmentation, no features)."""
    raw = np.stack([read_image(directory / f).reshape(-1) for f in files]).astype(np.float32)
    t0 = time.perf_counter()
    knn = KNeighborsClassifier(n_neighbors=1).fit(raw[train], y[train])
    pred = knn.predict(raw[test])
    pr = seed_precision_recall(y[test], pred, np.ones(test.size))
    return {**pr.to_dict(), "seconds": time.perf_counter() - t0}


def evaluate_objects(params: ObjectsParams, settings: Settings, *,
                     progress: Progress | None = None) -> ObjectsReport:
    """Teach the ensemble on each object's training views and score it on the rest.

    Parameters
    ----------
    params : ObjectsParams
        Data, object selection, split and learner options.
    settings : Settings
        Gives ``data_dir`` when ``params.data`` is None.
    progress : callable, optional
        ``progress(stage, done, total)`` for the stages ``"read"`` (images) and
        ``"features"`` (RoIs).

    Returns
    -------
    ObjectsReport

    Raises
    ------
    ValueError
        Missing ``labels.csv``, too few or too many objects, or ``unseen`` leaving
        fewer than 2 objects to teach.
    """
    directory = Path(params.data) if params.data else Path(settings.data_dir) / "coil-100"
    # One BLAS thread: the 2 shared cores are faster without oversubscription.
    with threadpool_limits(1):
        return _evaluate(directory, params, progress)


def _evaluate(directory: Path, params: ObjectsParams,
              progress: Progress | None) -> ObjectsReport:
    labels = _select_labels(directory, params)
    views = load_labelled_dir(
        directory, labels=labels, pose_step_deg=params.pose_step or None,
        progress=(lambda rows: tracked(rows, "read", progress)) if progress else None,
    )
    y = np.array([v.label for v in views])
    poses = np.array([v.pose_deg for v in views])
    train, test = angle_block_split(y, poses, n_train=params.train, n_blocks=params.blocks)
    order = list(dict.fromkeys(y.tolist()))
    if not 0 <= params.unseen <= len(order) - 2:
        raise ValueError(f"--unseen must leave at least 2 objects to teach, got {params.unseen} "
                         f"of {len(order)}")
    unseen_labels = order[len(order) - params.unseen :] if params.unseen else []
    is_unseen = np.isin(y, unseen_labels)
    unseen = np.flatnonzero(is_unseen)
    train, test = train[~is_unseen[train]], test[~is_unseen[test]]
    learners = seed_learners(
        keypoint_feature=f"keypoint_{params.keypoints}",
        zernike=params.zernike,
        weights=dict(params.weights),
        random_state=params.seed,
        error_per=params.stop,
    )
    ens = HybridEnsemble(learners, vote=params.vote, outputs=params.outputs)
    t0 = time.perf_counter()
    feats = {name: [] for name in ens.feature_names}
    for v in tracked(views, "features", progress):
        for name in ens.feature_names:
            feats[name].append(ens.extractors[name](v.roi))
    feats = {k: np.stack(v).astype(np.float32) for k, v in feats.items()}
    t_feat = (time.perf_counter() - t0) / len(views)
    t0 = time.perf_counter()
    ens.fit_features({k: v[train] for k, v in feats.items()}, y[train])
    t_fit = time.perf_counter() - t0
    test_feats = {k: v[test] for k, v in feats.items()}
    rows = {}
    for feature in ens.feature_names:
        pred, conf = ens.decide(
            ens.predict_proba_features(test_feats, members=ens.members_of_type(feature))
        )
        rows[LEARNER_TYPES.get(feature, feature)] = {
            **seed_precision_recall(y[test], pred, conf).to_dict(),
            "learners": len(ens.members_of_type(feature)),
        }
    t0 = time.perf_counter()
    pred, conf = ens.decide(ens.predict_proba_features(test_feats))
    t_pred = (time.perf_counter() - t0) / test.size
    rows["ensemble"] = {
        **seed_precision_recall(y[test], pred, conf).to_dict(),
        "learners": len(ens.learners),
    }
    # Every test view the ensemble did not get right and confident (fp or fn).
    misses = [
        {"file": views[i].file, "label": str(y[i]), "predicted": str(p), "confidence": float(c)}
        for i, p, c in zip(test, pred, conf, strict=True)
        if p != y[i] or c < ens.threshold
    ]
    novel_name = "ensemble + calibrated unknown"
    if params.novelty:
        ens.set_novelty(_novelty_params(params.novelty))
        pred_n, conf_n = ens.decide(ens.predict_proba_features(test_feats),
                                    novelty=ens.novelty_scores(test_feats))
        rows[novel_name] = {**seed_precision_recall(y[test], pred_n, conf_n).to_dict(),
                            "learners": len(ens.learners), "margin": params.novelty}
    open_set = None
    if unseen.size:
        # Views of objects never taught: the right answer is "unknown".
        unseen_feats = {k: v[unseen] for k, v in feats.items()}
        open_set = {"objects": unseen_labels, "views": int(unseen.size)}
        for name, members in [
            *((LEARNER_TYPES.get(f, f), ens.members_of_type(f)) for f in ens.feature_names),
            ("ensemble", None),
        ]:
            u_pred, _ = ens.decide(ens.predict_proba_features(unseen_feats, members=members))
            open_set[name] = {"unknown_rate": float(np.mean(u_pred == UNKNOWN))}
        if params.novelty:
            u_pred, _ = ens.decide(ens.predict_proba_features(unseen_feats),
                                   novelty=ens.novelty_scores(unseen_feats))
            open_set[novel_name] = {"unknown_rate": float(np.mean(u_pred == UNKNOWN))}
    baseline = raw_pixel_baseline(directory, [v.file for v in views], y, train, test)
    per_block = params.train // params.blocks
    return ObjectsReport(**{
        "data": str(directory),
        "objects": int(np.unique(y).size) - len(unseen_labels),
        "views": len(views),
        "train_views": int(train.size),
        "test_views": int(test.size),
        "split": (
            f"per object, poses sorted by angle and cut into {params.blocks} equal "
            f"sectors; the first {per_block} poses of each sector train, the rest "
            f"test ({params.train} training views per object)"
        ),
        "vote": params.vote,
        "outputs": params.outputs,
        "stop_rule": params.stop,
        "keypoints": params.keypoints,
        "weights": {s.name: s.weight for s in ens.learners},
        "threshold": ens.threshold,
        "results": rows,
        "baseline_1nn_raw_pixels": baseline,
        "seconds": {"features_per_roi": t_feat, "fit": t_fit, "classify_per_roi": t_pred},
        "ensemble_misses": misses,
        "unseen_objects": open_set,
    })
