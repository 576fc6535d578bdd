"""``teachbot demo``: the main job, end to end, headless.

Stages (each prints what it does and writes pictures to ``--out``):

1. vision: a generated scene of coloured shapes; colour-first extraction,
   shapes, an annotated picture;
2. dialogue: the teaching, classification and find dialogues of the seeds in
   English and in Arabic with a scripted scene, stored in an SQLite memory
   in ``--out``; then a restart that still knows what was taught;
3. simulation: the robot finds, approaches, grips and places an object in
   MuJoCo (video and key pictures in ``--out/sim``).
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


EXAMPLES = Path(__file__).resolve().parents[4] / "examples" / "dialogues"
RESTART_SCRIPT = "what is this red circle?\nما هذه الدائرة الحمراء؟\n"


def _cli(argv: list[str]) -> int:
    from teachbot.interfaces.cli import main

    return main(argv)


def stage_dialogue(out: Path) -> int:
    db = out / "memory.db"
    for suffix in ("", "-wal", "-shm"):
        Path(f"{db}{suffix}").unlink(missing_ok=True)
    url = f"sqlite:///{db}"
    status = 0
    for lang in ("en", "ar"):
        script = EXAMPLES / f"teach_{lang}.txt"
        if not script.is_file():
            raise ValueError(f"example dialogue {script} is missing")
        _say(f"== 2. dialogue ({lang}): {script.name}, scripted scene, memory {db}")
        status |= _cli(["chat", "--scene", "demo", "--db", url, "--script", str(script)])
    restart = out / "after_restart.txt"
    restart.write_text(RESTART_SCRIPT, encoding="utf-8")
    _say("== 2b. a new session on the same memory file: it still knows the ball")
    status |= _cli(["chat", "--scene", "demo", "--db", url, "--script", str(restart)])
    return status


def stage_sim(out: Path, seed: int) -> int:
    _say(f"== 3. simulation: find, approach, grip and place (MuJoCo, seed {seed})")
    return _cli(["sim", "--seed", str(seed), "--out", str(out / "sim")])


def run(args: argparse.Namespace, settings: Settings) -> int:
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    try:
        stage_vision(out, args.seed)
        status = stage_dialogue(out)
        status |= stage_sim(out, 1)
    except (ValueError, RuntimeError) as exc:
        print(f"teachbot demo: {exc}", file=sys.stderr)
        return 1
    _say(f"demo done in {time.perf_counter() - started:.0f} s; pictures, memory and video in {out}")
    return status
