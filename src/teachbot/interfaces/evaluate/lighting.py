"""``teachbot evaluate lighting``: options -> :class:`LightingParams` -> the report, printed."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from teachbot.config import Settings
from teachbot.evaluation import lighting
from teachbot.evaluation.lighting import (
    SCALES,
    LightingParams,
    LightingReport,
    evaluate_lighting,
)
from teachbot.interfaces.evaluate._progress import Bars


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "lighting",
        help="HSV table vs mean-RGB colour naming under brightness 0.4x-1.6x",
        description=lighting.__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--data", metavar="DIR", help="data root (default: settings data_dir)")
    p.add_argument("--limit", type=int, default=LightingParams.limit,
                   help="use only the first N photos")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def params_from(args: argparse.Namespace) -> LightingParams:
    """The parameters the options ask for (ValueError on a bad limit)."""
    return LightingParams(data=Path(args.data) if args.data else None, limit=args.limit)


def run(args: argparse.Namespace, settings: Settings) -> int:
    report = evaluate_lighting(params_from(args), settings, progress=Bars("img"))
    if args.json:
        print(json.dumps(report.to_dict(), indent=2))
    else:
        print_table(report)
    return 0


def print_table(report: LightingReport) -> None:
    for name, r in report.sets.items():
        print(f"{name} ({r.objects} objects): colour named right, by brightness scale")
        print("  method     " + " ".join(f"{s:>5.1f}x" for s in SCALES))
        for method in ("hsv_table", "mean_rgb"):
            print(f"  {method:10s} " + " ".join(f"{a:6.3f}" for a in getattr(r, method)))
