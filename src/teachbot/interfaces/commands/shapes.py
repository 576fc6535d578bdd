"""``teachbot shapes train``: train the shape classifiers and write the model file.

The shipped default model (``teachbot/vision/models/shapes_default.npz``) is
reproduced by::

    teachbot shapes train --data ../shared/data/four-shapes

which trains on the seeded synthetic set (rotations within +-30 degrees,
object radii 22-43 px; see :mod:`teachbot.vision.shape_data`) plus the
*training* part of the labelled directory (:func:`is_held_out` keeps every
fourth block of 150 sample numbers out for evaluation).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tqdm import tqdm

from teachbot.config import Settings
from teachbot.evaluation.shape_sets import training_set
from teachbot.vision.shape import (
    CLASSIFIER_NAMES,
    DEFAULT_CLASSIFIER,
    DEFAULT_MODEL_PATH,
    MLP_FEATURES,
    merge_models,
    save_models,
    train_classifiers,
)


def _partial_refusal(args: argparse.Namespace) -> str | None:
    """Why a run must not start (a partial model over the shipped one), or None."""
    if not args.only or args.merge:
        return None
    if Path(args.out).resolve() != DEFAULT_MODEL_PATH.resolve():
        return None
    kept = [n for n in CLASSIFIER_NAMES if n not in args.only]
    return (
        f"--only {' '.join(args.only)} with the default --out would replace the shipped "
        f"model by a partial one (losing {', '.join(kept)}; detect needs "
        f"{DEFAULT_CLASSIFIER}); give --out FILE for a separate model, or --merge to "
        "replace only these classifiers in the shipped model"
    )


def handler(args: argparse.Namespace, settings: Settings) -> int:
    refusal = _partial_refusal(args)
    if refusal is None and args.merge and not Path(args.out).is_file():
        refusal = f"--merge needs an existing model file; {args.out} does not exist"
    if refusal is None and not any(n in MLP_FEATURES for n in (args.only or CLASSIFIER_NAMES)):
        refusal = (
            f"{', '.join(args.only)} are rule classifiers with nothing to train; "
            f"trainable: {', '.join(MLP_FEATURES)}"
        )
    if refusal:
        print(f"teachbot shapes train: {refusal}", file=sys.stderr)
        return 2
    try:
        masks, labels = training_set(
            args.data,
            n_synthetic=args.synthetic,
            seed=args.seed,
            progress=not args.quiet,
            n_drawings=args.drawings,
            part=args.data_part,
        )
    except ValueError as exc:
        print(f"teachbot shapes train: {exc}", file=sys.stderr)
        return 2
    if not masks:
        print(
            "teachbot shapes train: nothing to train on: give --synthetic, --drawings or --data",
            file=sys.stderr,
        )
        return 2
    names = args.only or CLASSIFIER_NAMES
    bar = tqdm(total=len(names), desc="training", file=sys.stderr, disable=args.quiet)

    def step(name: str) -> None:
        bar.set_postfix_str(name)
        bar.update(1)

    models = train_classifiers(masks, labels, names=names, seed=args.seed, progress=step)
    bar.close()
    try:
        if args.merge:
            path = merge_models(models.values(), args.out)
        else:
            path = save_models(models.values(), args.out)
    except (OSError, ValueError) as exc:
        print(f"teachbot shapes train: cannot write the model {args.out}: {exc}", file=sys.stderr)
        return 2
    how = "merged into" if args.merge else "->"
    print(f"trained {len(models)} classifiers on {len(masks)} masks {how} {path}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "shapes",
        help="shape recognition: train the classifiers",
        description="Shape recognition (neuro-Zernike and the seed 000 Table 3 baselines).",
    )
    sub = parser.add_subparsers(dest="shapes_command", metavar="ACTION")
    train = sub.add_parser(
        "train",
        help="train all shape classifiers and write the model file",
        description="Train on the seeded synthetic set plus the training part of --data "
        "(labels.csv with file,label; every 4th block of 150 sample numbers is held out) "
        "and write the MLP weights as .npz.",
    )
    train.add_argument(
        "--data",
        metavar="DIR",
        default=None,
        help="labelled image directory to add (e.g. ../shared/data/four-shapes)",
    )
    train.add_argument(
        "--out",
        metavar="FILE",
        default=str(DEFAULT_MODEL_PATH),
        help="model file to write (default: the shipped model)",
    )
    train.add_argument(
        "--synthetic",
        type=int,
        default=400,
        metavar="N",
        help="synthetic silhouettes per class (default 400; 0 for none)",
    )
    train.add_argument(
        "--drawings",
        type=int,
        default=0,
        metavar="N",
        help="synthetic stroke drawings per class to add (default 0; the shipped "
        "drawn_contour: --synthetic 0 --drawings 200 on all of hand-drawn-shapes)",
    )
    train.add_argument(
        "--data-part",
        choices=("train", "all"),
        default="train",
        help="which part of --data to train on (default: the training blocks)",
    )
    train.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    train.add_argument(
        "--only",
        nargs="+",
        choices=CLASSIFIER_NAMES,
        default=None,
        help="train only these classifiers",
    )
    train.add_argument(
        "--merge",
        action="store_true",
        help="replace only the trained classifiers in the existing --out file, keep the others",
    )
    train.add_argument("--quiet", action="store_true", help="no progress bars")
    train.set_defaults(func=handler)
    parser.set_defaults(func=lambda args, settings: parser.print_help() or 0)
