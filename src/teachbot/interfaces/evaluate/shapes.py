"""``teachbot evaluate shapes``: options -> :class:`ShapesParams` -> the report, printed."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from teachbot.config import Settings
from teachbot.evaluation.shapes import (
    CLASSIFIER_NAMES,
    DEFAULT_MODEL_PATH,
    PARTS,
    SHAPE_LABELS,
    ShapesCvReport,
    ShapesParams,
    evaluate_shapes,
)
from teachbot.interfaces.evaluate._progress import Bars


def params_from(args: argparse.Namespace) -> ShapesParams:
    """The parameters the options ask for (ValueError on a bad value)."""
    return ShapesParams(
        data=Path(args.data) if args.data else None, part=args.part, train=args.train,
        train_synthetic=args.train_synthetic, model=args.model, synthetic=args.synthetic,
        synthetic_seed=args.synthetic_seed,
        classifiers=tuple(args.classifiers) if args.classifiers else None,
        cv_by=args.cv_by, cv_drawings=args.cv_drawings, show_progress=not args.quiet,
    )


def run(args: argparse.Namespace, settings: Settings) -> int:
    try:
        report = evaluate_shapes(params_from(args), settings,
                                 progress=None if args.quiet else Bars())
    except ValueError as exc:
        print(f"teachbot evaluate shapes: {exc}", file=sys.stderr)
        return 2
    if args.json:
        json.dump(report.to_dict(), sys.stdout, indent=1)
        print()
    elif isinstance(report, ShapesCvReport):
        print(
            f"trained per fold on the other {args.cv_by}s + {args.cv_drawings} synthetic "
            f"drawings + {args.train_synthetic} synthetic silhouettes per class"
        )
        for set_name, results in report.sets.items():
            print_set(set_name, results)
    else:
        print(f"model: {'trained now (--train)' if args.train else args.model}")
        for set_name, results in report.sets.items():
            print_set(set_name, results)
    return 0


def print_set(name: str, results: dict[str, dict]) -> None:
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
        choices=PARTS,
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
        default=ShapesParams.train_synthetic,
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
        default=ShapesParams.synthetic,
        metavar="N",
        help="synthetic beyond-training masks per class (default 100; 0 skips)",
    )
    parser.add_argument(
        "--synthetic-seed",
        type=int,
        default=ShapesParams.synthetic_seed,
        metavar="S",
        help="seed of that synthetic set (default 1000; 2000 and 4000 were held out)",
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
        default=ShapesParams.cv_drawings,
        metavar="N",
        help="with --cv-by: synthetic stroke drawings per class added to each fold "
        "(default 200, as the shipped drawn_contour)",
    )
    parser.add_argument("--json", action="store_true", help="print the results as JSON")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")
    parser.set_defaults(func=run)
