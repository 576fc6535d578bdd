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


def parse_seeds(text: str) -> list[int]:
    """``"0-19"`` or ``"1,4,9"`` (or a mix, ``"0-3,7"``) as a list of seeds."""
    seeds: list[int] = []
    try:
        for part in text.split(","):
            part = part.strip()
            if "-" in part[1:]:
                lo, hi = part.split("-", 1) if not part.startswith("-") else ("-", part)
                a, b = int(lo), int(hi)
                if b < a:
                    raise ValueError
                seeds.extend(range(a, b + 1))
            else:
                seeds.append(int(part))
    except ValueError:
        raise ValueError(f"--seeds must look like 0-19 or 1,4,9 (non-negative integers, "
                         f"low-high with low <= high); got {text!r}") from None
    if not seeds or any(s < 0 for s in seeds):
        raise ValueError(f"--seeds must name non-negative seeds; got {text!r}")
    return seeds


def _run_one(seed: int, out: Path, args: argparse.Namespace, settings: Settings,
             progress) -> dict:
    from teachbot.agent.story import StoryParams, run_story
    from teachbot.interfaces.report import write_report

    params = StoryParams(seed=seed, quick=args.quick, speak=not args.no_speech,
                         size=(settings.sim.width, settings.sim.height))
    result = run_story(params, out, settings=settings, progress=progress)
    index = write_report(result, out)
    summary = result.summary()
    summary["paths"] = {k: str(out / v) for k, v in summary["paths"].items()}
    summary["paths"].update({"report": str(index), "map": str(out / "map.png"),
                             "json": str(out / "story.json")})
    for name in ("qlearning.png", "pid.png"):
        if (out / name).is_file():
            summary["paths"][name.removesuffix(".png")] = str(out / name)
    summary["paths"]["audio"] = [str(out / t.audio) for t in result.turns if t.audio]
    summary["paths"]["frames"] = [str(out / t.frame) for t in result.turns if t.frame]
    return summary


def _progress(quiet: bool):
    def say(text: str) -> None:
        print(text, file=sys.stderr if quiet else sys.stdout, flush=True)

    return say


def run(args: argparse.Namespace, settings: Settings) -> int:
    out = Path(args.out)
    try:
        seeds = parse_seeds(args.seeds) if args.seeds else None
    except ValueError as exc:
        print(f"teachbot demo: {exc}", file=sys.stderr)
        return 2
    say = _progress(args.json)
    try:
        if seeds is None:
            summary = _run_one(args.seed, out, args, settings, say)
            print(f"report: {summary['paths']['report']}", file=sys.stderr if args.json
                  else sys.stdout, flush=True)
            if args.json:
                print(json.dumps(summary, ensure_ascii=False))
            return 0 if summary["success"] else 1
        runs = []
        for seed in seeds:
            say(f"== seed {seed}")
            runs.append(_run_one(seed, out / f"seed_{seed}", args, settings, say))
    except ValueError as exc:
        print(f"teachbot demo: {exc}", file=sys.stderr)
        return 1
    table = evaluation_table(runs)
    if args.json:
        print(json.dumps(table | {"runs": runs}, ensure_ascii=False))
    else:
        print(format_table(table))
    return 0


def evaluation_table(runs: list[dict]) -> dict:
    """Success rate of the story and of each step, and mean / max seconds per phase."""
    from teachbot.agent.story import STEPS

    n = len(runs)
    steps = {s: sum(r["steps"].get(s, {}).get("ok", False) for r in runs) / n for s in STEPS}
    seconds, cpu = {}, {}
    for s in (*STEPS, "total"):
        values = [r["seconds"][s] for r in runs if s in r["seconds"]]
        seconds[s] = {"mean": round(sum(values) / len(values), 2), "max": max(values)}
        values = [r["cpu_seconds"][s] for r in runs if s in r.get("cpu_seconds", {})]
        if values:
            cpu[s] = {"mean": round(sum(values) / len(values), 2), "max": max(values)}
    causes: dict[str, dict[str, int]] = {}
    for r in runs:
        for s, v in r["steps"].items():
            if not v["ok"]:
                causes.setdefault(s, {})
                causes[s][v["cause"]] = causes[s].get(v["cause"], 0) + 1
    return {"seeds": [r["seed"] for r in runs], "success_rate": sum(r["success"] for r in runs) / n,
            "step_success": steps, "seconds": seconds, "cpu_seconds": cpu,
            "failure_causes": causes}


def format_table(table: dict) -> str:
    lines = [f"demo over {len(table['seeds'])} seeds: success {table['success_rate']:.0%}",
             f"{'step':10s} {'success':>8s} {'mean s':>7s} {'max s':>6s} {'cpu s':>6s}"]
    cpu = table.get("cpu_seconds", {})
    for s in (*table["step_success"], "total"):
        rate = table["step_success"].get(s)
        sec = table["seconds"][s]
        c = f"{cpu[s]['mean']:6.1f}" if s in cpu else f"{'-':>6s}"
        shown = f"{rate:8.0%}" if rate is not None else f"{'':8s}"
        lines.append(f"{s:10s} {shown} {sec['mean']:7.1f} {sec['max']:6.1f} {c}")
    for s, causes in table["failure_causes"].items():
        lines.append(f"  {s} failures: " + "; ".join(f"{c} x{k}" for c, k in causes.items()))
    return "\n".join(lines)
