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

from teachbot.config import Settings
from teachbot.interfaces.lazy import LazyChoices

# Training (numpy, OpenCV, the classifiers) is in teachbot.evaluation.shape_training,
# imported when the command runs.


def _classifier_names() -> tuple[str, ...]:
    from teachbot.evaluation.shape_training import CLASSIFIER_NAMES

    return tuple(CLASSIFIER_NAMES)


def handler(args: argparse.Namespace, settings: Settings) -> int:
    from tqdm import tqdm

    from teachbot.evaluation.shape_training import ShapeTraining, refusal, train_shape_models

    config = ShapeTraining(data=args.data, out=args.out, synthetic=args.synthetic,
                           drawings=args.drawings, data_part=args.data_part, seed=args.seed,
                           only=tuple(args.only) if args.only else None, merge=args.merge)
    why = refusal(config)
    if why:
        print(f"teachbot shapes train: {why}", file=sys.stderr)
        return 2
    bars: list[tqdm] = []  # opened at the first classifier, after the set's own bars

    def step(name: str) -> None:
        if not bars:
            bars.append(tqdm(total=len(config.names), desc="training", file=sys.stderr,
                             disable=args.quiet))
        bars[0].set_postfix_str(name)
        bars[0].update(1)

    try:
        trained = train_shape_models(config, progress=not args.quiet, on_classifier=step)
    except ValueError as exc:
        print(f"teachbot shapes train: {exc}", file=sys.stderr)
        return 2
    finally:
        for bar in bars:
            bar.close()
    how = "merged into" if trained.merged else "->"
    print(f"trained {trained.classifiers} classifiers on {trained.masks} masks {how} "
          f"{trained.path}")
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
        default=None,
        help="model file to write (default: the shipped model, "
        "teachbot/vision/models/shapes_default.npz)",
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
        choices=LazyChoices(_classifier_names),
        metavar="NAME",
        default=None,
        help="train only these classifiers (%(choices)s)",
    )
    train.add_argument(
        "--merge",
        action="store_true",
        help="replace only the trained classifiers in the existing --out file, keep the others",
    )
    train.add_argument("--quiet", action="store_true", help="no progress bars")
    train.set_defaults(func=handler)
    parser.set_defaults(func=lambda args, settings: parser.print_help() or 0)
