"""``teachbot evaluate detection``: options -> :class:`DetectionParams` -> the report, printed."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from teachbot.config import Settings
from teachbot.evaluation import detection
from teachbot.evaluation.detection import (
    FRUIT_COLOURS,
    FRUIT_VARIANTS,
    MODES,
    PARTS,
    PHOTO_TITLE,
    SEED_Q,
    DetectionParams,
    DetectionReport,
    evaluate_detection,
    fit_detection_scorer,
)
from teachbot.interfaces.evaluate._progress import Bars


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "detection",
        help="colour-first extraction on fruit photos (recall, precision, q) and COIL-100 (q)",
        description=detection.__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--data", metavar="DIR", help="data root (default: settings data_dir)")
    p.add_argument(
        "--max-side",
        type=int,
        default=DetectionParams.max_side,
        help="shrink photos to this longer side first (default 800)",
    )
    p.add_argument(
        "--min-area",
        type=float,
        default=DetectionParams.min_area,
        help="smallest region as a fraction of the frame (default 0.005)",
    )
    p.add_argument("--limit", type=int, default=0, help="use only the first N images of each set")
    p.add_argument("--mode", choices=list(MODES), default=DetectionParams.mode,
                   help="fruit photos by the colour-first variants, the photo mode, or both "
                   "(default both)")
    p.add_argument("--part", choices=list(PARTS), default=DetectionParams.part,
                   help="which fruit photos: tune (index not a multiple of 4), held-out "
                   "(multiples of 4) or all; 'all' reports tune and held-out side by side")
    p.add_argument("--no-coil", action="store_true", help="skip COIL-100")
    p.add_argument("--fit-scorer", metavar="JSON",
                   help="fit the photo mode's region scorer on the tune photos and write it "
                   "to JSON (the shipped one is src/teachbot/vision/models/photo_scorer.json)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def params_from(args: argparse.Namespace) -> DetectionParams:
    """The parameters the options ask for (ValueError on a bad value)."""
    return DetectionParams(
        data=Path(args.data) if args.data else None, max_side=args.max_side,
        min_area=args.min_area, limit=args.limit, mode=args.mode, part=args.part,
        coil=not args.no_coil,
    )


def run(args: argparse.Namespace, settings: Settings) -> int:
    params = params_from(args)
    if args.fit_scorer:
        fit = fit_detection_scorer(params, settings, Path(args.fit_scorer))
        print(f"{fit.candidates} candidates on the tune photos, {fit.matching} match a box; "
              f"scorer written to {fit.target}")
        return 0
    report = evaluate_detection(params, settings, progress=Bars("img"))
    if args.json:
        print(json.dumps(report.to_dict(), indent=2))
    else:
        print_table(report)
    return 0


def print_table(report: DetectionReport) -> None:
    print("(prec.: share of all returned regions that box a fruit of their colour at IoU >= 0.5; "
          "fruit-p: the same over the fruit-coloured regions)")
    for key, f in report.fruit.items():
        print_fruit(key, f)
    if report.coil is not None:
        print("COIL-100 RoI quality q (seed 002 eq. 2)")
        for mode, v in report.coil.items():
            print(
                f"  {mode:10s} images {v['images']:5d} mean {v['mean_q']:.3f} "
                f"median {v['median_q']:.3f} min {v['min_q']:.3f} max {v['max_q']:.3f}"
            )
    print(
        "seed 002 Table 2 (HSV), average q: " + ", ".join(f"{k} {v:.3f}" for k, v in SEED_Q.items())
    )


def print_fruit(key: str, f: dict) -> None:
    title = FRUIT_VARIANTS[key][0] if key in FRUIT_VARIANTS else PHOTO_TITLE
    print(f"fruit-detection-voc, {title}")
    print(f"  {'part':9s} {'images':>6s} {'boxes':>5s} "
          + " ".join(f"{k:>7s}" for k in FRUIT_COLOURS)
          + f" {'recall':>7s} {'prec.':>6s} {'regions':>7s} {'fruit-p':>7s} {'q':>6s} {'ms':>6s}")
    parts = [(n, f[n]) for n in ("tune", "held-out") if n in f] + [(f["part"], f)]
    for name, v in parts:
        print(f"  {name:9s} {v['images']:6d} {v['boxes']:5d} "
              + " ".join(f"{v['per_class'][k]['recall']:7.3f}" if k in v["per_class"]
                         else f"{'-':>7s}" for k in FRUIT_COLOURS)
              + f" {v['recall']:7.3f} {v['precision_all']:6.3f} {v['regions_all']:7d} "
              f"{v['precision']:7.3f} {v['mean_q']:6.3f} {1000 * v['seconds_per_image']:6.1f}")
