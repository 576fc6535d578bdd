"""``teachbot evaluate edges``: options -> :class:`EdgesParams` -> the report, printed."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from teachbot.config import Settings
from teachbot.evaluation import edges
from teachbot.evaluation.edges import EdgesParams, EdgesReport, evaluate_edges
from teachbot.interfaces.evaluate._progress import Bars


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "edges",
        help="Sobel, fuzzy Sobel, Laplace, Canny (4 threshold pairs) measured",
        description=edges.__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--data", metavar="DIR", help="data root (default: settings data_dir)")
    p.add_argument(
        "--images", type=int, default=EdgesParams.images,
        help="number of COIL-100 images (every 6th, default 200)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def params_from(args: argparse.Namespace) -> EdgesParams:
    """The parameters the options ask for (ValueError on a bad count)."""
    return EdgesParams(data=Path(args.data) if args.data else None, images=args.images)


def run(args: argparse.Namespace, settings: Settings) -> int:
    report = evaluate_edges(params_from(args), settings, progress=Bars("img"))
    if args.json:
        print(json.dumps(report.to_dict(), indent=2))
    else:
        print_table(report)
    return 0


def print_table(report: EdgesReport) -> None:
    print(f"COIL-100, {report.images} images (128x128)")
    print(
        f"  {'operator':24s} {'edge %':>7s} {'outline recall':>15s} {'on outline':>11s} "
        f"{'pieces':>7s} {'noise gain':>11s} {'ms':>6s}"
    )
    for name, m in report.operators.items():
        print(
            f"  {name:24s} {m['edge_pct']:7.2f} {m['outline_recall']:15.3f} "
            f"{m['on_outline']:11.3f} {m['pieces']:7.2f} {m['noise_gain']:11.2f} {m['ms']:6.2f}"
        )
