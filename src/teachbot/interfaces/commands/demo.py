"""``teachbot demo``: the main job -- one story in the simulator, headless.

A scripted person meets the robot in a seeded MuJoCo scene (issue 10 §9):

1. the robot describes the table;
2. the person teaches two objects, one in English and one in Arabic;
3. the robot turns, recognises them from the new view, answers "what is
   this?" and "where is ...?" / "أين ...؟", and learns a place;
4. it tracks one object while the person slides it;
5. it brings one object to the user and puts the other in the tray;
6. every reply is spoken to a WAV file (espeak-ng).

Each step is judged by the simulator's ground truth; a failed step is shown
as failed. Writes DIR/index.html (transcript with the camera frame of each
turn, map of the table, Q-learning curve, PID step response, links to the
video and audio) and prints where it is. ``--seeds 0-19`` runs the story
on many scenes and reports the success rate and time per phase.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from teachbot.config import Settings
from teachbot.interfaces.outputs import folder_problem


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "demo", help="run the main demo story in the simulator and write DIR/index.html",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default="out/demo", metavar="DIR",
                   help="where the report, frames, audio and video go (default out/demo)")
    p.add_argument("--seed", type=int, default=7, help="scene seed (default 7)")
    p.add_argument("--seeds", metavar="RANGE",
                   help="run the story on several scenes instead, e.g. 0-19 or 1,4,9 "
                   "(one report per seed in DIR/seed_N; prints success rate and time per phase)")
    p.add_argument("--quick", action="store_true",
                   help="shorter story: fewer own views, shorter tracking, no video")
    p.add_argument("--no-speech", action="store_true",
                   help="do not speak the replies (the speech step then fails)")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object last: success, each step's success, seconds "
                   "per phase and the paths written")
    p.set_defaults(func=run)


def _progress(quiet: bool):
    def say(text: str) -> None:
        print(text, file=sys.stderr if quiet else sys.stdout, flush=True)

    return say


def run(args: argparse.Namespace, settings: Settings) -> int:
    from teachbot.evaluation.demo import evaluation_table, format_table, parse_seeds, run_demo

    out = Path(args.out)
    try:  # an empty --seeds is a mistake too, not "one seed"
        seeds = parse_seeds(args.seeds) if args.seeds is not None else None
    except ValueError as exc:
        print(f"teachbot demo: {exc}", file=sys.stderr)
        return 2
    problem = folder_problem(out)
    if problem:  # said before the story, not after minutes of simulation
        print(f"teachbot demo: {problem}", file=sys.stderr)
        return 2
    say = _progress(args.json)
    try:
        if seeds is None:
            summary = run_demo(args.seed, out, settings=settings, quick=args.quick,
                               speak=not args.no_speech, progress=say)
            print(f"report: {summary['paths']['report']}", file=sys.stderr if args.json
                  else sys.stdout, flush=True)
            if args.json:
                print(json.dumps(summary, ensure_ascii=False))
            return 0 if summary["success"] else 1
        runs = []
        for seed in seeds:
            say(f"== seed {seed}")
            runs.append(run_demo(seed, out / f"seed_{seed}", settings=settings,
                                 quick=args.quick, speak=not args.no_speech, progress=say))
    except ValueError as exc:
        print(f"teachbot demo: {exc}", file=sys.stderr)
        return 1
    table = evaluation_table(runs)
    if args.json:
        print(json.dumps(table | {"runs": runs}, ensure_ascii=False))
    else:
        print(format_table(table))
    return 0
