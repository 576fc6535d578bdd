"""``teachbot demo``: the main job, end to end, headless.

Stages (each prints what it does and writes pictures to ``--out``):

1. vision: a generated scene of coloured shapes; colour-first extraction,
   shapes, an annotated picture.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import cv2

from teachbot.config import Settings
from teachbot.vision.draw import annotate
from teachbot.vision.segment import extract_regions
from teachbot.vision.synthetic import synthetic_scene


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "demo", help="run the main demo headless and write its pictures",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default="out/demo", metavar="DIR",
                   help="where pictures and logs go (default out/demo)")
    p.add_argument("--seed", type=int, default=7, help="scene seed (default 7)")
    p.set_defaults(func=run)


def _say(text: str) -> None:
    print(text, flush=True)


def stage_vision(out: Path, seed: int) -> None:
    from teachbot.vision.shape import label_shapes

    _say("== 1. vision: colour-first extraction on a generated 640x480 scene")
    frame, truth = synthetic_scene(seed=seed, n_objects=5)
    t0 = time.perf_counter()
    regions = label_shapes(extract_regions(frame))
    ms = 1000 * (time.perf_counter() - t0)
    for i, r in enumerate(regions):
        _say(f"   {i}: {r.colour:8s} {r.shape or '-':10s} box {r.bbox} area {r.area:.0f}")
    _say(f"   {len(regions)} objects found ({len(truth)} drawn) in {ms:.1f} ms")
    path = out / "vision_scene.png"
    cv2.imwrite(str(path), cv2.cvtColor(annotate(frame, regions), cv2.COLOR_RGB2BGR))
    _say(f"   annotated picture: {path}")


def run(args: argparse.Namespace, settings: Settings) -> int:
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    try:
        stage_vision(out, args.seed)
    except ValueError as exc:
        print(f"teachbot demo: {exc}", file=sys.stderr)
        return 1
    _say(f"demo done; pictures in {out}")
    return 0
