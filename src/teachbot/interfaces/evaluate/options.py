"""Options and the run step the ``evaluate`` front ends share (not an area itself:
no ``register``).

``pid`` and ``qlearning`` take ``--json`` / ``--quiet`` and print strict, indented
JSON (:func:`run_quiet`); ``grasp`` and ``skills`` take ``--scenes`` / ``--first`` /
``--layout`` / ``--mono`` / ``--json``, refuse bad values with exit 2 and print
one-line JSON (:func:`run_scenes`). Each ``add_*`` adds its options where it is
called, so an area's ``--help`` keeps its order.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from typing import Any, Protocol

from teachbot.config import Settings
from teachbot.interfaces.evaluate._progress import Bars


class _Report(Protocol):
    def to_dict(self) -> dict[str, Any]: ...


def positive_int(text: str) -> int:
    """An argparse type: a whole number >= 1."""
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
    return value


def add_json_option(parser: argparse.ArgumentParser,
                    text: str = "print the results as JSON") -> None:
    """``--json``, helped by ``text``."""
    parser.add_argument("--json", action="store_true", help=text)


def add_output_options(parser: argparse.ArgumentParser) -> None:
    """``--json`` (the results as JSON) and ``--quiet`` (no progress bar)."""
    add_json_option(parser)
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def add_scene_options(parser: argparse.ArgumentParser, *, scenes: int, scenes_help: str,
                      first_help: str) -> None:
    """``--scenes`` (default ``scenes``) and ``--first`` (default 0), seeded scenes."""
    parser.add_argument("--scenes", type=int, default=scenes, help=scenes_help)
    parser.add_argument("--first", type=int, default=0, help=first_help)


def add_layout_option(parser: argparse.ArgumentParser, text: str) -> None:
    """``--layout front|around`` (default front), helped by ``text``."""
    parser.add_argument("--layout", choices=("front", "around"), default="front", help=text)


def add_mono_option(parser: argparse.ArgumentParser) -> None:
    """``--mono``: the head camera without depth."""
    parser.add_argument("--mono", action="store_true",
                        help="head camera without depth: locate by seed 001 eq. 24-25 from RGB")


def run_quiet(args: argparse.Namespace, settings: Settings, *,
              params_from: Callable[[argparse.Namespace], Any],
              evaluate: Callable[..., _Report], show: Callable[[Any], None]) -> int:
    """``evaluate(params, settings, progress=bars)`` (no bars with ``--quiet``), then
    the report as indented strict JSON (``--json``) or ``show(report)``."""
    report = evaluate(params_from(args), settings, progress=None if args.quiet else Bars())
    if args.json:
        json.dump(report.to_dict(), sys.stdout, indent=1, allow_nan=False)
        print()
    else:
        show(report)
    return 0


def run_scenes(area: str, args: argparse.Namespace, settings: Settings, *,
               params_from: Callable[[argparse.Namespace], Any],
               evaluate: Callable[..., _Report],
               show: Callable[[Any, Any], None]) -> int:
    """The parameters (a ValueError: the message on stderr, exit 2), ``evaluate``
    with scene bars, then the report as one JSON line (``--json``) or
    ``show(report, params)``."""
    try:
        params = params_from(args)
    except ValueError as exc:
        print(f"teachbot evaluate {area}: {exc}", file=sys.stderr)
        return 2
    bars = Bars("scene")
    try:
        report = evaluate(params, settings, progress=bars)
    finally:
        bars.close()
    if args.json:
        print(json.dumps(report.to_dict()))
        return 0
    show(report, params)
    return 0
