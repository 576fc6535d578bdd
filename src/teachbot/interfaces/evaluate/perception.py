"""``teachbot evaluate perception``: options -> :class:`PerceptionParams` -> the report,
printed."""

from __future__ import annotations

import argparse
import json
import sys

from teachbot.config import Settings
from teachbot.evaluation import perception
from teachbot.evaluation.perception import (
    GOAL_KIND,
    GOAL_Q,
    SEED_BEST_Q,
    VIEWS,
    PerceptionParams,
    PerceptionReport,
    evaluate_perception,
    parse_seeds,
)
from teachbot.interfaces.evaluate._progress import Bars


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "perception",
        help="depth-based objects, 3-D kind accuracy per kind and RoI quality q in the simulator",
        description=perception.__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--seeds", default="0-49", help="scene seeds, e.g. 0-49 (default)")
    p.add_argument("--held-out", default="100-199", metavar="SEEDS",
                   help="a second range reported apart (default 100-199; '' to skip)")
    p.add_argument("--min-pixels", type=int, default=30,
                   help="smallest visible object counted (default 30 pixels, as evaluate grasp)")
    p.add_argument("--view", choices=VIEWS, default="front",
                   help="front: objects ahead (default); around: objects all round, the robot "
                   "turned to one; table: one more object standing on the table, the robot "
                   "facing it")
    p.add_argument("--mono", action="store_true",
                   help="also evaluate the RGB-only background-difference path")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def params_from(args: argparse.Namespace) -> PerceptionParams:
    """The parameters the options ask for (ValueError saying what is accepted)."""
    return PerceptionParams(
        seeds=tuple(parse_seeds(args.seeds)),
        held_out=tuple(parse_seeds(args.held_out)) if args.held_out.strip() else (),
        min_pixels=args.min_pixels, view=args.view, mono=args.mono)


def run(args: argparse.Namespace, settings: Settings) -> int:
    try:
        params = params_from(args)
    except ValueError as e:
        print(f"teachbot evaluate perception: {e}", file=sys.stderr)
        return 2
    report = evaluate_perception(params, settings,
                                 progress=None if args.json else Bars("scene"))
    if args.json:
        print(json.dumps(report.to_dict()))
        return 0
    print_tables(report)
    return 0


def print_tables(report: PerceptionReport) -> None:
    print(f"thresholds tuned on seeds {report.tuned_on}; objects with >= {report.min_pixels} "
          "visible pixels in the head camera")
    for key, r in report.ranges.items():
        label = "tuned range" if r["overlaps_tuning"] else "held out"
        print_report(f"{key.replace('_', '-')} ({label})", r)
    print(f"wall time {report.wall_seconds:.1f} s")


def _fmt(x: float | None) -> str:
    return "  -  " if x is None else f"{x:.1%}"


def print_report(name: str, r: dict) -> None:
    print(f"{name}: seeds {r['seeds']} ({r['scenes']} {r['view']} scenes, {r['objects']} "
          "objects)")
    b = r["chromatic_baseline"]
    print(f"  found (IoU >= 0.5)  all {_fmt(r['recall'])}  black {_fmt(r['recall_black'])}  "
          f"white {_fmt(r['recall_white'])}  chromatic {_fmt(r['recall_chromatic'])}   "
          f"[chromatic extraction: all {_fmt(b['recall'])}, black {_fmt(b['recall_black'])}, "
          f"white {_fmt(b['recall_white'])}]")
    print(f"  RoI quality q  mean {r['q_mean']:.3f}  min {r['q_min']:.3f}  (objects not cut by "
          f"the border: {r['q_mean_inside']:.3f})   [chromatic: {b['q_mean']:.3f}; seed 002 best "
          f"{SEED_BEST_Q:.3f}; goal {GOAL_Q:.2f}]")
    print(f"  kind accuracy {r['kind_accuracy']:.1%} overall, lowest per kind "
          f"{_fmt(r['min_kind_accuracy'])} (goal {GOAL_KIND:.0%}); colour "
          f"{r['colour_accuracy']:.1%}; false positives {r['false_positives']}; "
          f"{r['ms_per_frame']:.1f} ms/frame "
          f"[chromatic {b['ms_per_frame']:.1f}]")
    print("    kind       n   correct  accuracy  inside-frame  confusions")
    for kind, d in r["per_kind"].items():
        conf = {k: v for k, v in r["confusion"][kind].items() if k != kind}
        print(f"    {kind:9s} {d['n']:3d}  {d['correct']:4d}     {_fmt(d['accuracy']):>6s}   "
              f"{_fmt(d['accuracy_inside']):>6s}       {conf or ''}")
    if "mono_background" in r:
        m = r["mono_background"]
        print(f"  --mono background difference: found {_fmt(m['recall'])} (black "
              f"{_fmt(m['recall_black'])}, white {_fmt(m['recall_white'])}), q {m['q_mean']:.3f}, "
              f"colour {_fmt(m['colour_accuracy'])}, false positives {m['false_positives']}")
