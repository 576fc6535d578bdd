"""The demo story as an evaluation: one seeded scene with its report, or many with a
table of success rates and time per phase (the work behind ``teachbot demo``).

:func:`run_demo` runs :func:`teachbot.agent.story.run_story` in ``out`` and writes
the report (:mod:`teachbot.evaluation.report`); :func:`evaluation_table` sums
several runs and :func:`format_table` shows the sum as text.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from teachbot.config import Settings

__all__ = ["evaluation_table", "format_table", "parse_seeds", "run_demo"]


def parse_seeds(text: str) -> list[int]:
    """``"0-19"`` or ``"1,4,9"`` (or a mix, ``"0-3,7"``) as a list of seeds.

    Raises
    ------
    ValueError
        Saying the accepted forms, for anything else (negative seeds, ``5-2``, words).
    """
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


def run_demo(seed: int, out: Path, *, settings: Settings, quick: bool = False,
             speak: bool = True, progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Run the story on scene ``seed``, write ``out/index.html`` and return the summary
    (success, each step, seconds per phase, and the paths written).

    Raises
    ------
    ValueError
        When the story cannot run with these settings (the message says why).
    """
    from teachbot.agent.story import StoryParams, run_story
    from teachbot.evaluation.report import write_report

    params = StoryParams(seed=seed, quick=quick, speak=speak,
                         size=(settings.sim.width, settings.sim.height))
    result = run_story(params, out, settings=settings, progress=progress)
    index = write_report(result, out)
    summary: dict[str, Any] = result.summary()
    summary["paths"] = {k: str(out / v) for k, v in summary["paths"].items()}
    summary["paths"].update({"report": str(index), "map": str(out / "map.png"),
                             "json": str(out / "story.json")})
    for name in ("qlearning.png", "pid.png"):
        if (out / name).is_file():
            summary["paths"][name.removesuffix(".png")] = str(out / name)
    summary["paths"]["audio"] = [str(out / t.audio) for t in result.turns if t.audio]
    summary["paths"]["frames"] = [str(out / t.frame) for t in result.turns if t.frame]
    return summary


def evaluation_table(runs: list[dict[str, Any]]) -> dict[str, Any]:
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


def format_table(table: dict[str, Any]) -> str:
    """The table of :func:`evaluation_table` as text, one row a step."""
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
