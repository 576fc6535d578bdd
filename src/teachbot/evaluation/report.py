"""The demo report: ``DIR/index.html`` from a :class:`teachbot.agent.story.StoryResult`.

Writes beside it: ``map.png`` (top-down map of the table from ground truth,
before and after), ``qlearning.png`` (reward per episode, guided and
unguided), ``pid.png`` (servo step response), ``story.json`` (everything the
page shows). The per-turn camera frames, WAV files and the video were
written by the story itself; the page links them. Plots use matplotlib
(Agg backend, headless).
"""

from __future__ import annotations

import html
import json
from pathlib import Path
from typing import Any

#: Matplotlib colours of the scene's colour names (white drawn with an outline).
_PLOT_COLOURS = {"red": "#d91414", "green": "#1ab326", "blue": "#1a33e6", "yellow": "#ebd914",
                 "cyan": "#14ccd9", "magenta": "#cc14bf", "orange": "#f26108", "black": "#0a0a0a",
                 "white": "#f7f7f7"}


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_map(maps: dict[str, dict], path: Path) -> Path:
    """Top-down map: objects (by true position), placement points, robot pose."""
    import math

    plt = _plt()
    panels = [k for k in ("before", "after") if k in maps]
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 5), dpi=100,
                             squeeze=False)
    for ax, key in zip(axes[0], panels, strict=True):
        snap = maps[key]
        for name, (x, y) in snap["places"].items():
            ax.add_patch(plt.Rectangle((x - 0.08, y - 0.08), 0.16, 0.16, fill=False,
                                       ls="--", ec="grey"))
            ax.annotate(name, (x, y - 0.12), ha="center", fontsize=8, color="grey")
        for obj in snap["objects"]:
            ax.scatter(obj["x"], obj["y"], s=120, c=_PLOT_COLOURS.get(obj["colour"], "grey"),
                       edgecolors="black", zorder=3)
            ax.annotate(obj["kind"], (obj["x"] + 0.03, obj["y"] + 0.03), fontsize=8)
        rx, ry, yaw = snap["robot"]
        ax.add_patch(plt.Circle((rx, ry), 0.15, fill=False, ec="black"))
        ax.arrow(rx, ry, 0.2 * math.cos(yaw), 0.2 * math.sin(yaw), head_width=0.04,
                 color="black")
        ax.set_title(f"{key} (ground truth)", fontsize=10)
        ax.set_xlim(-1.0, 1.2)
        ax.set_ylim(-1.1, 1.1)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m, robot's forward)")
        ax.set_ylabel("y (m, robot's left)")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def plot_qlearning(curve: dict, path: Path) -> Path:
    """Reward per episode, guided and unguided, with the first optimal episode marked."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.5, 3.6), dpi=100)
    for name in ("guided", "unguided"):
        if name not in curve:
            continue
        rewards = curve[name]["reward"]
        first = curve[name].get("first_optimal_episode")
        note = f"optimal after {first} episodes" if first else \
            f"not optimal within {len(rewards)} episodes"
        line, = ax.plot(range(1, len(rewards) + 1), rewards, marker=".",
                        label=f"{name} ({note})")
        if first:
            ax.axvline(first, color=line.get_color(), ls=":", lw=1)
    ax.set_xlabel("episode")
    ax.set_ylabel("total reward")
    ax.set_title(f"interactive Q-learning, seed 000 §2D\n({curve.get('source', '')}; "
                 "dotted: greedy policy first optimal)", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def plot_pid(pid: dict, path: Path) -> Path:
    """Unit step of the servo plant under the tuned and the seed's PID gains."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.5, 3.6), dpi=100)
    kp, ki, kd = pid["tuned_gains"]
    ax.plot(pid["t"], pid["tuned"], label=f"tuned Kp={kp:g} Ki={ki:g} Kd={kd:g}",
            drawstyle="steps-post")
    sk = pid["seed_gains"]
    ax.plot(pid["t"], pid["seed"], label=f"seed 001 Kp={sk[0]:g} Ki={sk[1]:g} Kd={sk[2]:g}",
            drawstyle="steps-post")
    for name, curve in pid.get("extra", {}).items():
        ax.plot(curve["t"], curve["y"], label=name, ls="--" if name.startswith("model") else "-")
    ax.axhspan(0.98, 1.02, color="green", alpha=0.12, lw=0)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("servo position (unit step)")
    ax.set_title(f"400/(s²+50s), sampled at {pid['dt'] * 1e3:g} ms", fontsize=9)
    ax.set_ylim(0, 1.4)
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def _e(value: Any) -> str:
    return html.escape("" if value is None else str(value))


def _step_rows(steps: list[dict]) -> str:
    rows = []
    for s in steps:
        verdict = "succeeded" if s["ok"] else "FAILED"
        cls = "ok" if s["ok"] else "bad"
        rows.append(f"<tr class='{cls}'><td>{_e(s['name'])}</td><td>{verdict}</td>"
                    f"<td>{_e(s['cause'] or '')}</td><td>{s['seconds']:.1f} s "
                    f"({s.get('cpu_seconds', 0.0):.1f} s CPU)</td>"
                    f"<td><details><summary>ground truth</summary><pre>"
                    f"{_e(json.dumps(s['detail'], ensure_ascii=False, indent=1))}</pre>"
                    "</details></td></tr>")
    return "\n".join(rows)


def _turn_rows(turns: list[dict]) -> str:
    rows = []
    for t in turns:
        frame = (f"<a href='{_e(t['frame'])}'><img src='{_e(t['frame'])}' width='200' "
                 f"alt='head camera after turn {t['index']}'></a>") if t.get("frame") else ""
        audio = (f"<audio controls preload='none' src='{_e(t['audio'])}'></audio><br>"
                 f"<a href='{_e(t['audio'])}'>{_e(t['audio'])}</a>") if t.get("audio") else "-"
        action = t.get("action")
        act = ""
        if action:
            act = f"{_e(action.get('name'))}: {'ok' if action.get('ok') else 'failed'}"
            if action.get("cause"):
                act += f" ({_e(action['cause'])})"
        error = f"<br><span class='bad'>error: {_e(t['error'])}</span>" if t.get("error") else ""
        truth = t.get("truth") or {}
        if truth.get("held") or truth.get("moved"):
            act += (f"<br><small>truth: held {_e(truth.get('held'))}, moved "
                    f"{_e(truth.get('moved') or 'nothing')}</small>")
        rows.append(
            f"<tr><td>{t['index']}</td><td>{_e(t['step'])}</td>"
            f"<td dir='auto'><b>person:</b> {_e(t['utterance'])}<br>"
            f"<b>robot:</b> {_e(t['reply'])}{error}</td>"
            f"<td>{act}</td><td>{frame}</td><td>{audio}</td></tr>")
    return "\n".join(rows)


def _guidance(data: dict) -> str:
    """The person's guidance words while the robot learned to centre (track step)."""
    track = next((s for s in data["steps"] if s["name"] == "track"), None)
    lesson = (track or {}).get("detail", {}).get("guided_learning") or {}
    words = lesson.get("words")
    if not words or track is None:
        return ""
    shown = " ".join(words[:60]) + (" ..." if len(words) > 60 else "")
    return (f"<p dir='auto'>What the person said while the robot learned ({len(words)} words, "
            f"{lesson.get('guided_steps')} moves guided): <i>{_e(shown)}</i><br>"
            f"Taught table: {_e(track['detail'].get('taught_policy'))}.</p>")


def write_report(result: Any, out: str | Path) -> Path:
    """Write ``index.html`` (and its figures and ``story.json``) for a story result.

    Returns the path of ``index.html``. Every file the page references is in ``out``.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    data = result.to_dict()
    figures = {"map": plot_map(data["maps"], out / "map.png").name}
    if data["figures"].get("qlearning"):
        figures["qlearning"] = plot_qlearning(data["figures"]["qlearning"],
                                              out / "qlearning.png").name
    if data["figures"].get("pid"):
        figures["pid"] = plot_pid(data["figures"]["pid"], out / "pid.png").name
    summary = data["summary"]
    summary["paths"].update({k: v for k, v in figures.items()})
    summary["paths"]["report"] = "index.html"
    summary["paths"]["json"] = "story.json"
    (out / "story.json").write_text(json.dumps(data, ensure_ascii=False, indent=1),
                                    encoding="utf-8")
    ok = summary["success"]
    banner = ("<p class='ok'>Every step succeeded by ground truth.</p>" if ok else
              "<p class='bad'>Not every step succeeded by ground truth: see the failed "
              "steps below.</p>")
    links = []
    if "video" in summary["paths"]:
        links.append(f"<a href='{_e(summary['paths']['video'])}'>head-camera video of the "
                     "motion phases (mp4, arm camera inset)</a>")
    links.append(f"<a href='{_e(summary['paths']['memory'])}'>the robot's memory (SQLite)</a>")
    links.append("<a href='story.json'>all results (JSON)</a>")
    speech = (f"<p class='bad'>Speech: {_e(result.speech_note)}</p>" if result.speech_note
              else "<p>Every reply below was spoken to a WAV file with espeak-ng.</p>")
    pid = data["figures"].get("pid", {})
    page = f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<title>teachbot demo, seed {result.seed}</title>
<style>
body {{ font-family: sans-serif; margin: 1.5em; max-width: 1200px; }}
table {{ border-collapse: collapse; }} td, th {{ border: 1px solid #ccc; padding: 4px 6px;
vertical-align: top; }} .ok {{ color: #176617; }} .bad {{ color: #b00000; font-weight: bold; }}
tr.bad td {{ background: #fbeaea; }} pre {{ max-width: 600px; overflow: auto; font-size: 80%; }}
</style></head><body>
<h1>teachbot demo: one story in the simulator (scene seed {result.seed})</h1>
{banner}
<p>Total {summary['seconds']['total']:.1f} s wall time
({summary['cpu_seconds']['total']:.1f} s CPU of this process). Each step is judged by the
simulator's ground truth, not by what the robot believes.</p>
<h2>Steps</h2>
<table><tr><th>step</th><th>verdict</th><th>cause</th><th>time</th><th>detail</th></tr>
{_step_rows(data['steps'])}
</table>
<h2>Files</h2><ul>{''.join(f'<li>{link}</li>' for link in links)}</ul>
{speech}
<h2>Transcript</h2>
<table><tr><th>#</th><th>step</th><th>exchange</th><th>action</th>
<th>head camera (what the robot found)</th><th>spoken reply</th></tr>
{_turn_rows(data['turns'])}
</table>
<h2>Map of the table (top-down, ground truth)</h2>
<img src="{figures['map']}" alt="map of the table before and after">
<h2>Q-learning</h2>
{f'<img src="{figures["qlearning"]}" alt="Q-learning curve">' if "qlearning" in figures else ""}
{_guidance(data)}
<h2>PID step response</h2>
{f'<img src="{figures["pid"]}" alt="PID step response">' if "pid" in figures else ""}
<p>Tuned gains {_e(pid.get('tuned_gains'))} (from {_e(pid.get('gains_from'))}); unit-step
metrics {_e(pid.get('tuned_metrics'))}; simulated joint against the model for the same step:
largest difference {_e(pid.get('sim_vs_model_max_error'))} (unit step).</p>
</body></html>
"""
    path = out / "index.html"
    path.write_text(page, encoding="utf-8")
    return path


def referenced_files(index: str | Path) -> list[str]:
    """Every local file (``src`` / ``href``) an index.html references."""
    import re

    text = Path(index).read_text(encoding="utf-8")
    refs = re.findall(r"(?:src|href)=['\"]([^'\"#]+)['\"]", text)
    return sorted({r for r in refs if "://" not in r})
