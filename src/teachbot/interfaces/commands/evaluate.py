"""``teachbot evaluate AREA ...``: the measured quality tables of docs/EVALUATION.md.

Each area is a module of :mod:`teachbot.interfaces.evaluate`: its options and
printing around a report of :mod:`teachbot.evaluation`. Those modules import
numpy, OpenCV, MuJoCo ... at their top, so they are imported only when ``evaluate``
runs (or its help is asked for): building the ``teachbot`` parser must stay cheap
(issue 11 §1, ``teachbot --help`` <= 0.3 s).
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
from typing import Any

from teachbot.config import Settings

#: The areas' front ends (parsing and printing); the measuring is in teachbot.evaluation.
PACKAGE = "teachbot.interfaces.evaluate"


def area_modules() -> list[str]:
    """Names of the area modules (not ``_x``), from the folder's file names (none imported)."""
    package = importlib.import_module(PACKAGE)
    return sorted(info.name for info in pkgutil.iter_modules(package.__path__)
                  if not info.name.startswith("_"))


def area_parser(area: str | None = None) -> argparse.ArgumentParser:
    """The ``teachbot evaluate`` parser: with only the module named ``area`` when that
    module registers ``area`` (most do: ``objects``, ``shapes`` ...), else with every
    area (imports all area modules, so the help lists them a-z).
    """
    if area is not None and area in area_modules():
        parser, sub = _empty_parser()
        _register(area, sub)
        if area in sub.choices:
            return parser
    parser, sub = _empty_parser()
    for name in area_modules():
        _register(name, sub)
    return parser


def _empty_parser() -> tuple[argparse.ArgumentParser, argparse._SubParsersAction]:
    parser = argparse.ArgumentParser(prog="teachbot evaluate", description=DESCRIPTION)
    return parser, parser.add_subparsers(dest="area", metavar="AREA")


def _register(name: str, sub: argparse._SubParsersAction) -> None:
    module = importlib.import_module(f"{PACKAGE}.{name}")
    # helper modules of an area (no register) are not areas themselves
    if callable(getattr(module, "register", None)):
        module.register(sub)


class _FullHelp(argparse.Action):
    """``teachbot evaluate --help``: the help with every area (imports them all)."""

    def __init__(self, option_strings: list[str], dest: str, **kwargs: Any) -> None:
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: Any, option_string: str | None = None) -> None:
        area_parser().print_help()
        parser.exit()


DESCRIPTION = ("Measure quality on a data set; each area prints the table "
               "that docs/EVALUATION.md records.")


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "evaluate",
        help="measure quality on a data set (accuracy, precision/recall, ...)",
        description=DESCRIPTION,
        add_help=False,
    )
    parser.add_argument("-h", "--help", action=_FullHelp, help="show the areas and exit")
    parser.add_argument("area", nargs="?", metavar="AREA", help="what to measure")
    parser.add_argument("rest", nargs=argparse.REMAINDER, help=argparse.SUPPRESS)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace, settings: Settings) -> int:
    """Parse ``AREA ...`` with the area's own parser and run it."""
    if args.area is None:
        area_parser().print_help()
        return 0
    inner = area_parser(args.area).parse_args([args.area, *args.rest])
    return int(inner.func(inner, settings) or 0)
