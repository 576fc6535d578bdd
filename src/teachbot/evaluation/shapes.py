"""``teachbot evaluate shapes``: seed 000 Table 3, measured.

For each classifier: accuracy per true class (labels outside circle, square,
rectangle, triangle count as ``unknown``) and a confusion matrix, on

* the labelled directory ``--data`` (its held-out part by default), and
* a synthetic set rotated and scaled beyond the training range
  (``--synthetic N`` per class; 0 to skip).

The shipped models are used unless ``--train`` is given (then the classifiers
are trained first on the synthetic training set plus the training part of
``--data``, exactly as ``teachbot shapes train`` does).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from teachbot.config import Settings
from teachbot.evaluation.progress import Progress, Steps, tracked
from teachbot.vision.shape import (
    CLASSIFIER_NAMES,
    DEFAULT_CLASSIFIER,
    DEFAULT_MODEL_PATH,
    SHAPE_LABELS,
    ShapeClassifier,
    load_models,
    to_learned_label,
    train_classifiers,
)
from teachbot.vision.shape_data import beyond_training_set

# evaluate_shapes measures and returns a ShapesReport (ShapesCvReport with cv_by);
# teachbot.interfaces.evaluate.shapes parses the options and prints (issue 11 §1).

PARTS = ("test", "train", "all")


@dataclass(frozen=True)
class ShapesParams:
    """What ``evaluate shapes`` measures on (defaults = the command's option defaults).

    Parameters
    ----------
    data : Path or None
        Labelled directory; None: ``<data_dir>/four-shapes``.
    part : str
        ``test`` (held-out blocks), ``train`` or ``all`` files of ``data``.
    train : bool
        Train the classifiers now instead of loading ``model``.
    train_synthetic : int
        Synthetic training silhouettes per class (with ``train`` or ``cv_by``).
    model : Path or str
        Model file of the shipped classifiers.
    synthetic : int
        Synthetic beyond-training masks per class; 0 skips that set.
    synthetic_seed : int
        Seed of that set (1000, the set the figures were first given on;
        2000 and 4000 were held out for the default of 2026-12-24).
    classifiers : tuple of str or None
        Evaluate only these; None: all of ``CLASSIFIER_NAMES``.
    cv_by : str or None
        A ``labels.csv`` column: grouped cross-validation, leaving each value out.
    cv_drawings : int
        With ``cv_by``: synthetic stroke drawings per class added to each fold.
    show_progress : bool
        Let the data set readers draw their own bars on stderr.
    """

    data: Path | None = None
    part: str = "test"
    train: bool = False
    train_synthetic: int = 300
    model: Path | str = DEFAULT_MODEL_PATH
    synthetic: int = 100
    synthetic_seed: int = 1000
    classifiers: tuple[str, ...] | None = None
    cv_by: str | None = None
    cv_drawings: int = 200
    show_progress: bool = False

    def __post_init__(self) -> None:
        for name in ("data", "model"):
            value = getattr(self, name)
            if not isinstance(value, str | Path) and not (name == "data" and value is None):
                raise ValueError(f"{name} must be a path, got {value!r}")
        for name in ("train_synthetic", "synthetic", "cv_drawings", "synthetic_seed"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise ValueError(f"{name} must be a whole number >= 0, got {value!r}")
        if self.part not in PARTS:
            raise ValueError(f"part must be one of {', '.join(PARTS)}, got {self.part!r}")
        if self.classifiers is not None:
            if not isinstance(self.classifiers, tuple | list) or not all(
                    c in CLASSIFIER_NAMES for c in self.classifiers):
                raise ValueError(f"classifiers must be a sequence of "
                                 f"{', '.join(CLASSIFIER_NAMES)}, got {self.classifiers!r}")
        if self.cv_by is not None and (not isinstance(self.cv_by, str) or not self.cv_by):
            raise ValueError(f"cv_by must be a labels.csv column name, got {self.cv_by!r}")
        for name in ("train", "show_progress"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} must be True or False, got {getattr(self, name)!r}")

    @property
    def names(self) -> list[str]:
        """The classifiers to evaluate."""
        return list(self.classifiers or CLASSIFIER_NAMES)


@dataclass(frozen=True)
class ShapesReport:
    """Per set, per classifier: ``accuracy, per_class, counts, confusion,
    median_ms_per_mask`` (see :func:`score`); ``to_dict()`` is the ``--json`` object."""

    default: str
    model: str
    sets: dict[str, dict[str, dict[str, Any]]]
    seed_table3: dict[str, tuple[int, int, int]] = field(
        default_factory=lambda: dict(SEED_TABLE3))

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object: default, model, sets, seed_table3."""
        out = asdict(self)
        out["seed_table3"] = {k: list(v) for k, v in self.seed_table3.items()}
        return out


@dataclass(frozen=True)
class ShapesCvReport:
    """Grouped cross-validation: one set (``<dir> (leave one <column> out)``)."""

    default: str
    model: str
    sets: dict[str, dict[str, dict[str, Any]]]
    groups: int
    synthetic_drawings_per_class: int
    synthetic_silhouettes_per_class: int

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object of ``--cv-by``."""
        return asdict(self)


#: Seed 000 Table 3 (percent correct: circle, triangle, rectangle).
SEED_TABLE3 = {
    "Hough Transform": (98, 96, 97),
    "Neuro HT": (98, 97, 96),
    "Harris Corner Detection": (99, 95, 95),
    "Neuro HCD": (99, 96, 95),
    "Neural Network": (99, 99, 99),
    "Neuro WT": (99, 99, 98),
    "Neuro Zernike moments": (100, 100, 100),
}


def true_label(label: str) -> str:
    """``label`` lower-cased, or ``"unknown"`` when it is not a shape label."""
    label = label.strip().lower()
    return label if label in SHAPE_LABELS else "unknown"


def score(classifier: ShapeClassifier, masks: Sequence[np.ndarray], labels: Sequence[str]) -> dict:
    """Per-class accuracy, overall accuracy, confusion matrix and time per mask."""
    # One mask at a time, as detect calls it; the median resists the other
    # jobs of a shared machine.
    predicted, times = [], []
    for mask in masks:
        start = time.perf_counter()
        predicted.append(classifier.predict([mask])[0][0])
        times.append(time.perf_counter() - start)
    return _score_predictions(predicted, labels, times)


def read_groups(directory: Path, files: Sequence[str], column: str) -> list[str]:
    """The ``column`` value of each file in ``directory/labels.csv``."""
    import csv

    with (directory / "labels.csv").open(newline="", encoding="utf-8") as handle:
        reader = csv.DictReader(handle)
        if column not in (reader.fieldnames or ()):
            raise ValueError(
                f"labels.csv has no column {column!r} to group by; it has {reader.fieldnames}"
            )
        table = {r["file"]: r[column] for r in reader}
    return [table[f] for f in files]


def grouped_cv(
    name: str,
    masks: Sequence[np.ndarray],
    labels: Sequence[str],
    groups: Sequence[str],
    *,
    n_drawings: int,
    n_synthetic: int = 0,
    seed: int = 0,
    model: str | Path = DEFAULT_MODEL_PATH,
) -> dict:
    """Leave-one-group-out accuracy of classifier ``name`` (trained per fold).

    Each fold trains on the other groups plus ``n_drawings`` synthetic
    drawings and ``n_synthetic`` synthetic silhouettes per class (the same
    sets as ``teachbot shapes train --drawings N --synthetic M``), and answers
    for the left-out group exactly as :meth:`ShapeClassifier.predict` does
    (square/rectangle by aspect, ``unknown`` below the confidence threshold).

    ``default`` routes every mask first (silhouette or drawing) and trains
    each of its two parts per fold on the masks routed to it plus that part's
    own synthetic set, as the shipped parts are trained (drawing reader: the
    synthetic drawings; silhouette reader: the synthetic silhouettes). A
    part with fewer than two classes to train on answers with its shipped
    weights from ``model`` (hand-drawn-shapes has no silhouettes; the shipped
    silhouette reader never saw that set).
    """
    from teachbot.vision.shape_data import TRAINING_RANGES, synthetic_drawings, synthetic_shapes

    drawn: tuple[list[np.ndarray], list[str]] = ([], [])
    silhouettes: tuple[list[np.ndarray], list[str]] = ([], [])
    if n_drawings > 0:
        drawn = synthetic_drawings(n_drawings, seed=seed)
    if n_synthetic > 0:
        silhouettes = synthetic_shapes(n_synthetic, seed=seed, size=96, ranges=TRAINING_RANGES)
    if name != "default":
        extra = (drawn[0] + silhouettes[0], drawn[1] + silhouettes[1])
        predicted = _grouped_predictions(name, masks, labels, groups, extra, seed=seed)
        return _score_predictions(predicted, labels, [0.0])
    from teachbot.vision.drawing import ink_measures
    from teachbot.vision.shape_default import DefaultShapeConfig

    config = DefaultShapeConfig()
    inks = [ink_measures(m) for m in masks]
    routed = {
        config.silhouette: ([i for i, ink in enumerate(inks) if ink.silhouette], silhouettes),
        config.drawing: ([i for i, ink in enumerate(inks) if not ink.silhouette], drawn),
    }
    predicted = [""] * len(masks)
    for part, (idx, extra) in routed.items():
        if not idx:
            continue
        given = [inks[i].filled if part == config.silhouette else masks[i] for i in idx]
        sub_labels = [labels[i] for i in idx]
        sub_groups = [groups[i] for i in idx]
        trainable = {to_learned_label(t) for t in [*sub_labels, *extra[1]]}
        if len(trainable) >= 2:
            answers = _grouped_predictions(part, given, sub_labels, sub_groups, extra, seed=seed)
        else:
            answers = [lab for lab, _ in load_models(model)[part].predict(given)]
        for i, answer in zip(idx, answers, strict=True):
            predicted[i] = answer
    result = _score_predictions(predicted, labels, [0.0])
    result["routed"] = {part: len(idx) for part, (idx, _) in routed.items()}
    return result


def _grouped_predictions(
    name: str,
    masks: Sequence[np.ndarray],
    labels: Sequence[str],
    groups: Sequence[str],
    extra: tuple[list[np.ndarray], list[str]],
    *,
    seed: int,
) -> list[str]:
    """Per-fold answers of MLP classifier ``name`` (see :func:`grouped_cv`)."""
    from teachbot.vision.shape import MLPShapeClassifier, final_label, make_classifier

    base = make_classifier(name, seed=seed)
    if not isinstance(base, MLPShapeClassifier):
        raise ValueError(f"--cv-by needs trainable classifiers; {name!r} is a rule classifier")
    x = base.feature_matrix(masks)
    extra_x = base.feature_matrix(extra[0]) if extra[0] else np.zeros((0, x.shape[1]))
    groups_arr = np.asarray(groups)
    labels_arr = np.asarray(labels)
    predicted = [""] * len(masks)
    for group in sorted(set(groups)):
        test = groups_arr == group
        clf = make_classifier(name, seed=seed)
        clf.fit_features(np.vstack([x[~test], extra_x]), [*labels_arr[~test], *extra[1]])
        idx = np.flatnonzero(test)
        for i, (learned, conf) in zip(idx, clf.predict_learned_features(x[test]), strict=True):
            predicted[i] = final_label(masks[i], learned, conf, clf.unknown_below, clf.aspect_of)
    return predicted


def _score_predictions(predicted: Sequence[str], labels: Sequence[str], times: list[float]) -> dict:
    truth = [true_label(t) for t in labels]
    present = [c for c in SHAPE_LABELS if c in truth]
    confusion = {t: {p: 0 for p in SHAPE_LABELS} for t in present}
    for t, p in zip(truth, predicted, strict=True):
        confusion[t][p] += 1
    per_class = {t: 100.0 * confusion[t][t] / max(sum(confusion[t].values()), 1) for t in present}
    correct = sum(confusion[t][t] for t in present)
    return {
        "accuracy": 100.0 * correct / max(len(truth), 1),
        "per_class": per_class,
        "counts": {t: sum(confusion[t].values()) for t in present},
        "confusion": confusion,
        "median_ms_per_mask": 1000.0 * float(np.median(times)) if times else 0.0,
    }


def _data_dir(params: ShapesParams, settings: Settings) -> Path:
    return Path(params.data) if params.data else Path(settings.data_dir) / "four-shapes"


def evaluate_shapes(params: ShapesParams, settings: Settings, *,
                    progress: Progress | None = None) -> ShapesReport | ShapesCvReport:
    """Score every selected classifier on ``data`` and the synthetic beyond-training set.

    With ``params.cv_by`` this is :func:`evaluate_shapes_cv`.

    Parameters
    ----------
    params : ShapesParams
        Data, part, model (or training) and classifiers.
    settings : Settings
        Gives ``data_dir`` when ``params.data`` is None.
    progress : callable, optional
        ``progress(stage, done, total)`` for ``"training"`` (with ``train``) and one
        stage per set (classifiers scored).

    Returns
    -------
    ShapesReport or ShapesCvReport

    Raises
    ------
    ValueError
        Missing ``labels.csv``, or a model file lacking a selected classifier.
    """
    if params.cv_by:
        return evaluate_shapes_cv(params, settings, progress=progress)
    from teachbot.evaluation.shape_sets import read_labelled_dir, training_set

    data, names, shown = _data_dir(params, settings), params.names, params.show_progress
    if params.train:
        masks, labels = training_set(data, n_synthetic=params.train_synthetic, seed=0,
                                     progress=shown)
        steps = Steps("training", len(names), progress)
        models = train_classifiers(masks, labels, names=names,
                                   progress=lambda _n: steps.update())
    else:
        models = load_models(params.model)
    test_masks, test_labels, _ = read_labelled_dir(data, part=params.part, progress=shown)
    missing = [n for n in names if n not in models]
    if missing:
        raise ValueError(f"model file lacks {missing}; use --train")
    sets = {f"{data.name} ({params.part})": (test_masks, test_labels)}
    if params.synthetic > 0:
        sets["synthetic beyond training"] = beyond_training_set(params.synthetic,
                                                                   seed=params.synthetic_seed)
    report: dict[str, dict] = {}
    for set_name, (masks, labels) in sets.items():
        report[set_name] = {name: score(models[name], masks, labels)
                            for name in tracked(names, set_name, progress)}
    return ShapesReport(default=DEFAULT_CLASSIFIER,
                        model="trained now" if params.train else str(params.model),
                        sets=report)


def evaluate_shapes_cv(params: ShapesParams, settings: Settings, *,
                       progress: Progress | None = None) -> ShapesCvReport:
    """Leave-one-group-out accuracy (:func:`grouped_cv`) of the trainable classifiers.

    Parameters
    ----------
    params : ShapesParams
        ``cv_by`` names the ``labels.csv`` column to group by.
    settings : Settings
        Gives ``data_dir`` when ``params.data`` is None.
    progress : callable, optional
        ``progress(stage, done, total)`` for ``"grouped CV"`` (classifiers done).

    Raises
    ------
    ValueError
        No ``cv_by``, missing ``labels.csv`` or no such column.
    """
    from teachbot.evaluation.shape_sets import read_labelled_dir
    from teachbot.vision.shape import MLP_FEATURES

    if not params.cv_by:
        raise ValueError("cv_by must name a labels.csv column for grouped cross-validation")
    data = _data_dir(params, settings)
    names = [n for n in params.names if n in MLP_FEATURES or n == "default"]
    masks, labels, files = read_labelled_dir(data, part="all", progress=params.show_progress)
    groups = read_groups(data, files, params.cv_by)
    results = {
        name: grouped_cv(name, masks, labels, groups, n_drawings=params.cv_drawings,
                         n_synthetic=params.train_synthetic, model=params.model)
        for name in tracked(names, "grouped CV", progress)
    }
    return ShapesCvReport(
        default=DEFAULT_CLASSIFIER, model="trained per fold",
        sets={f"{data.name} (leave one {params.cv_by} out)": results},
        groups=len(set(groups)), synthetic_drawings_per_class=params.cv_drawings,
        synthetic_silhouettes_per_class=params.train_synthetic,
    )
