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

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from tqdm import tqdm

from teachbot.config import Settings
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


def _print_set(name: str, results: dict[str, dict]) -> None:
    first = next(iter(results.values()))
    classes = list(first["per_class"])
    counts = ", ".join(f"{c} {first['counts'][c]}" for c in classes)
    print(f"\n== {name} ({counts})")
    header = f"{'classifier':<14}" + "".join(f"{c:>10}" for c in classes)
    print(header + f"{'all':>8}{'ms':>7}")
    for clf, res in results.items():
        cells = "".join(f"{res['per_class'][c]:>10.1f}" for c in classes)
        print(f"{clf:<14}{cells}{res['accuracy']:>8.2f}{res['median_ms_per_mask']:>7.2f}")
    for clf, res in results.items():
        print(f"\nconfusion {clf} (rows true, columns predicted)")
        print(" " * 11 + "".join(f"{p[:9]:>10}" for p in SHAPE_LABELS))
        for t, row in res["confusion"].items():
            print(f"{t:<11}" + "".join(f"{row[p]:>10}" for p in SHAPE_LABELS))


def handler(args: argparse.Namespace, settings: Settings) -> int:
    from teachbot.evaluation.shape_sets import read_labelled_dir, training_set

    data = Path(args.data) if args.data else Path(settings.data_dir) / "four-shapes"
    names = args.classifiers or list(CLASSIFIER_NAMES)
    if args.cv_by:
        return _cv_handler(args, data, names)
    try:
        if args.train:
            masks, labels = training_set(
                data, n_synthetic=args.train_synthetic, seed=0, progress=not args.quiet
            )
            bar = tqdm(total=len(names), desc="training", file=sys.stderr, disable=args.quiet)
            models = train_classifiers(
                masks, labels, names=names, progress=lambda _n: bar.update(1)
            )
            bar.close()
        else:
            models = load_models(args.model)
        test_masks, test_labels, _ = read_labelled_dir(
            data, part=args.part, progress=not args.quiet
        )
    except ValueError as exc:
        print(f"teachbot evaluate shapes: {exc}", file=sys.stderr)
        return 2
    missing = [n for n in names if n not in models]
    if missing:
        print(f"teachbot evaluate shapes: model file lacks {missing}; use --train", file=sys.stderr)
        return 2
    sets = {f"{data.name} ({args.part})": (test_masks, test_labels)}
    if args.synthetic > 0:
        sets["synthetic beyond training"] = beyond_training_set(args.synthetic, seed=1000)
    report: dict[str, dict] = {}
    for set_name, (masks, labels) in sets.items():
        results = {}
        for name in tqdm(names, desc=set_name, file=sys.stderr, disable=args.quiet, leave=False):
            results[name] = score(models[name], masks, labels)
        report[set_name] = results
    if args.json:
        json.dump(
            {
                "default": DEFAULT_CLASSIFIER,
                "model": "trained now" if args.train else str(args.model),
                "sets": report,
                "seed_table3": SEED_TABLE3,
            },
            sys.stdout,
            indent=1,
        )
        print()
    else:
        print(f"model: {'trained now (--train)' if args.train else args.model}")
        for set_name, results in report.items():
            _print_set(set_name, results)
    return 0


def _cv_handler(args: argparse.Namespace, data: Path, names: list[str]) -> int:
    from teachbot.evaluation.shape_sets import read_labelled_dir
    from teachbot.vision.shape import MLP_FEATURES

    names = [n for n in names if n in MLP_FEATURES or n == "default"]
    try:
        masks, labels, files = read_labelled_dir(data, part="all", progress=not args.quiet)
        groups = read_groups(data, files, args.cv_by)
        results = {
            name: grouped_cv(
                name,
                masks,
                labels,
                groups,
                n_drawings=args.cv_drawings,
                n_synthetic=args.train_synthetic,
                model=args.model,
            )
            for name in tqdm(names, desc="grouped CV", file=sys.stderr, disable=args.quiet)
        }
    except ValueError as exc:
        print(f"teachbot evaluate shapes: {exc}", file=sys.stderr)
        return 2
    set_name = f"{data.name} (leave one {args.cv_by} out)"
    if args.json:
        json.dump(
            {
                "default": DEFAULT_CLASSIFIER,
                "model": "trained per fold",
                "sets": {set_name: results},
                "groups": len(set(groups)),
                "synthetic_drawings_per_class": args.cv_drawings,
                "synthetic_silhouettes_per_class": args.train_synthetic,
            },
            sys.stdout,
            indent=1,
        )
        print()
    else:
        print(
            f"trained per fold on the other {args.cv_by}s + {args.cv_drawings} synthetic "
            f"drawings + {args.train_synthetic} synthetic silhouettes per class"
        )
        _print_set(set_name, results)
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "shapes",
        help="shape classifiers: accuracy per class and confusion (seed 000 Table 3)",
        description="Accuracy per class and confusion matrices of every shape classifier "
        "on a labelled directory (labels.csv: file,label; labels other than circle, square, "
        "rectangle, triangle count as unknown) and on a synthetic set rotated and scaled "
        "beyond the training range.",
    )
    parser.add_argument(
        "--data",
        metavar="DIR",
        default=None,
        help="labelled directory (default: <data_dir>/four-shapes)",
    )
    parser.add_argument(
        "--part",
        choices=("test", "train", "all"),
        default="test",
        help="which part of DIR: the held-out blocks (default), the "
        "training blocks, or all files (use 'all' for a directory that "
        "was never trained on)",
    )
    parser.add_argument(
        "--train",
        action="store_true",
        help="train the classifiers now instead of using the shipped model",
    )
    parser.add_argument(
        "--train-synthetic",
        type=int,
        default=300,
        metavar="N",
        help="with --train or --cv-by: synthetic training silhouettes per class (default 300)",
    )
    parser.add_argument(
        "--model",
        default=str(DEFAULT_MODEL_PATH),
        metavar="FILE",
        help="model file (default: the shipped one)",
    )
    parser.add_argument(
        "--synthetic",
        type=int,
        default=100,
        metavar="N",
        help="synthetic beyond-training masks per class (default 100; 0 skips)",
    )
    parser.add_argument(
        "--classifiers",
        nargs="+",
        choices=CLASSIFIER_NAMES,
        default=None,
        help="evaluate only these",
    )
    parser.add_argument(
        "--cv-by",
        metavar="COLUMN",
        default=None,
        help="grouped cross-validation instead: leave each value of this labels.csv "
        "column out in turn (e.g. drawer), training the MLP classifiers per fold",
    )
    parser.add_argument(
        "--cv-drawings",
        type=int,
        default=200,
        metavar="N",
        help="with --cv-by: synthetic stroke drawings per class added to each fold "
        "(default 200, as the shipped drawn_contour)",
    )
    parser.add_argument("--json", action="store_true", help="print the results as JSON")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")
    parser.set_defaults(func=handler)
