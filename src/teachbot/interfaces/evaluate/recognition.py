"""``teachbot evaluate recognition``: options -> :class:`RecognitionParams` -> the report,
printed."""

from __future__ import annotations

import argparse
import json
import sys

from teachbot.config import Settings
from teachbot.evaluation import recognition
from teachbot.evaluation.recognition import (
    HELD_OUT_FIRST,
    RecognitionParams,
    RecognitionReport,
    evaluate_recognition,
)
from teachbot.interfaces.evaluate._progress import Bars


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "recognition",
        help="learning objects from the robot's own camera: taught objects told apart, "
             "untaught ones unknown (seeded MuJoCo scenes)",
        description=recognition.__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--first", type=int, default=HELD_OUT_FIRST,
                   help=f"first seed (default {HELD_OUT_FIRST}, held out; seeds 0-39 were "
                   "used for tuning, 1000-1029 and 2000-2029 during development)")
    p.add_argument("--seeds", type=int, default=RecognitionParams.seeds,
                   help="number of seeds (default 30)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace, settings: Settings) -> int:
    try:
        params = RecognitionParams(first=args.first, seeds=args.seeds)
    except ValueError as exc:
        print(f"teachbot evaluate recognition: {exc}", file=sys.stderr)
        return 2
    result = evaluate_recognition(params, settings,
                                  progress=None if args.json else Bars("scene"))
    if args.json:
        print(json.dumps(result.to_dict()))
    else:
        print_table(result)
    return 0


def print_table(result: RecognitionReport) -> None:
    report, rows = result.to_dict(), result.rows
    first, last = result.seeds
    two, one = report["two_labels"], report["one_label"]
    tag = "held-out" if report["held_out"] else "includes tuning or development seeds"
    print(f"recognition from the robot's own camera, seeds {first}-{last} "
          f"({tag}), {len(rows)} scenes")
    print(f"  two taught (same colour, different kinds): told apart {two['taught_told_apart']:.1%}"
          f"; untaught unknown {two['untaught_unknown']:.1%} (same colour "
          f"{two['untaught_same_colour_unknown']:.1%}, other colour "
          f"{two['untaught_other_colour_unknown']:.1%})")
    print(f"  one taught: recognised {one['taught_recognised']:.1%}; others unknown "
          f"{one['others_unknown']:.1%}")
    print(f"  scenes with an object displaced > 2 cm: {report['displaced_over_2cm']}; "
          f"{report['wall_seconds']:.0f} s")
    for r in rows:
        wrong = [f"{s}:{n}->{r[s][n] or 'unknown'}" for s in ("two", "one")
                 for n in r["objects"] if not r[f"{s}_right"][n]]
        if wrong:
            print(f"  seed {r['seed']}: " + ", ".join(wrong))
