"""``teachbot evaluate objects``: options -> :class:`ObjectsParams` -> the report, printed."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from teachbot.config import Settings
from teachbot.evaluation import objects
from teachbot.evaluation.objects import (
    KEYPOINTS,
    OUTPUTS,
    STOP_RULES,
    SUBSETS,
    VOTES,
    ObjectsParams,
    ObjectsReport,
    evaluate_objects,
    parse_weights,
)
from teachbot.interfaces.evaluate._progress import Bars


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "objects",
        help="object learning: precision/recall per learner type and for the ensemble",
        description=objects.__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "--data",
        metavar="DIR",
        help="directory with images and labels.csv (file,label,pose_deg); "
        "default: <data_dir>/coil-100",
    )
    group = p.add_mutually_exclusive_group()
    group.add_argument(
        "--objects", type=int, metavar="N", help="use the first N objects in labels.csv order"
    )
    group.add_argument(
        "--subset",
        choices=[*SUBSETS, "all"],
        default="all",
        help="named COIL-100 subset (default all)",
    )
    p.add_argument(
        "--pose-step",
        type=float,
        default=ObjectsParams.pose_step,
        metavar="DEG",
        help="keep poses that are multiples of DEG (default 15: COIL-20's 72 poses "
        "become 24 like COIL-100's); 0 keeps all",
    )
    p.add_argument("--train", type=int, default=15, help="training views per object (15)")
    p.add_argument("--blocks", type=int, default=3, help="angle blocks per object (3)")
    p.add_argument(
        "--vote",
        choices=VOTES,
        default="mean",
        help="ensemble vote: weighted mean (default) or seed eq. (1) as printed",
    )
    p.add_argument(
        "--stop",
        choices=STOP_RULES,
        default="sample",
        help="RPROP stop rule: error summed per sample (default) or the seed's mean over outputs",
    )
    p.add_argument(
        "--keypoints",
        choices=KEYPOINTS,
        default="orb",
        help="detector of the keypoint hash learners (default orb)",
    )
    p.add_argument(
        "--outputs",
        choices=OUTPUTS,
        default="normalised",
        help="what RPROP learners vote with: outputs divided by their sum (default) or "
        "the raw sigmoid outputs (the seed's o)",
    )
    p.add_argument(
        "--unseen",
        type=int,
        default=0,
        metavar="K",
        help="never teach the last K selected objects; report how many of their views "
        'come out "unknown" (open set)',
    )
    p.add_argument("--zernike", type=int, default=0, metavar="K",
                   help="add K neuro-Zernike shape learners (not in the seed; slow features)")
    p.add_argument("--weights", default="", metavar="F=G,...",
                   help="learner weights g per feature type, e.g. keypoint_orb=0.5 "
                        "(default 1 for all)")
    p.add_argument("--novelty", type=float, default=0.0, metavar="MARGIN",
                   help='add a row for the ensemble with the calibrated "unknown" '
                   "(teachbot.learning.novelty, colour & texture and TinyPic distances, "
                   "MARGIN times the leave-one-out radius; not in the seed; default off)")
    p.add_argument("--seed", type=int, default=0, help="random seed of the learners")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def params_from(args: argparse.Namespace) -> ObjectsParams:
    """The parameters the options ask for (ValueError on a bad value)."""
    return ObjectsParams(
        data=Path(args.data) if args.data else None, objects=args.objects or None,
        subset=args.subset, pose_step=args.pose_step, train=args.train, blocks=args.blocks,
        vote=args.vote, stop=args.stop, keypoints=args.keypoints, outputs=args.outputs,
        unseen=args.unseen, zernike=args.zernike, weights=parse_weights(args.weights),
        novelty=args.novelty, seed=args.seed,
    )


def run(args: argparse.Namespace, settings: Settings) -> int:
    try:
        report = evaluate_objects(params_from(args), settings, progress=Bars("img"))
    except ValueError as exc:
        print(f"teachbot evaluate objects: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(report.to_dict(), indent=2))
    else:
        print_table(report)
    return 0


def print_table(report: ObjectsReport) -> None:
    d = report.to_dict()
    print(
        f"data: {d['data']}  objects: {d['objects']}  views: {d['views']} "
        f"(train {d['train_views']}, test {d['test_views']})"
    )
    print(f"split: {d['split']}")
    print(
        f"vote: {d['vote']} ({d['outputs']} outputs)  stop rule: "
        f"{d['stop_rule']}  "
        f"unknown below confidence {d['threshold']}"
    )
    print(f"{'classifier':<28}{'precision':>10}{'recall':>8}{'tp':>6}{'fp':>6}{'fn':>6}")
    rows = dict(d["results"])
    rows["baseline: 1-NN raw pixels"] = d["baseline_1nn_raw_pixels"]
    for name, r in rows.items():
        print(
            f"{name:<28}{r['precision']:>10.3f}{r['recall']:>8.3f}"
            f"{r['tp']:>6}{r['fp']:>6}{r['fn']:>6}"
        )
    open_set = d["unseen_objects"]
    if open_set:
        print(f"never taught: {len(open_set['objects'])} objects, {open_set['views']} views; "
              'share answered "unknown" (higher is better):')
        for name, r in open_set.items():
            if isinstance(r, dict):
                print(f"  {name:<26}{r['unknown_rate']:>10.3f}")
    s = d["seconds"]
    print(
        f"time: features {s['features_per_roi'] * 1e3:.2f} ms/RoI, training "
        f"{s['fit']:.2f} s, ensemble vote {s['classify_per_roi'] * 1e3:.3f} ms/RoI"
    )
