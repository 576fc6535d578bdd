"""``teachbot evaluate AREA ...``: the measured quality tables of docs/EVALUATION.md."""

from __future__ import annotations

import argparse
import importlib
import pkgutil

from teachbot import evaluation as evaluations


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "evaluate",
        help="measure quality on a data set (accuracy, precision/recall, ...)",
        description="Measure quality on a data set; each area prints the table "
        "that docs/EVALUATION.md records.",
    )
    sub = parser.add_subparsers(dest="area", metavar="AREA")
    for info in sorted(pkgutil.iter_modules(evaluations.__path__), key=lambda m: m.name):
        if not info.name.startswith("_"):
            module = importlib.import_module(f"{evaluations.__name__}.{info.name}")
            # helper modules of an area (no register) are not areas themselves
            if callable(getattr(module, "register", None)):
                module.register(sub)
    parser.set_defaults(func=lambda args, settings: parser.print_help() or 0)
