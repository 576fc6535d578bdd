"""The story's runner: each step in order, timed, a broken part failing only its
step; then the report data (:mod:`teachbot.agent.story.report`)."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

from teachbot.agent import story_truth as truth_judge
from teachbot.agent.story.carry import step_carry
from teachbot.agent.story.context import StoryContext
from teachbot.agent.story.describe import step_describe
from teachbot.agent.story.params import STEPS, StoryParams
from teachbot.agent.story.recognise import step_recognise
from teachbot.agent.story.report import story_result
from teachbot.agent.story.results import StepResult, StoryResult
from teachbot.agent.story.speech import step_speech
from teachbot.agent.story.teach import step_teach
from teachbot.agent.story.track import step_track
from teachbot.config import Settings

STEP_FUNCTIONS: dict[str, Callable[[StoryContext], StepResult]] = {
    "describe": step_describe, "teach": step_teach, "recognise": step_recognise,
    "track": step_track, "carry": step_carry, "speech": step_speech,
}


def run_step(ctx: StoryContext, name: str) -> StepResult:
    """Run one step, timed (wall without speaking, and CPU); an error of a part
    fails the step with its cause instead of ending the story."""
    t0, cpu0, spoken0 = time.perf_counter(), time.process_time(), ctx.speech_seconds
    try:
        result = STEP_FUNCTIONS[name](ctx)
    except Exception as exc:  # a part broke: the step failed, the story goes on
        result = StepResult(name, False, f"error: {type(exc).__name__}: {exc}")
    # Speaking the replies is the speech step's time, not the step's own.
    spoken = ctx.speech_seconds - spoken0
    result.seconds = round(time.perf_counter() - t0 - spoken, 2)
    result.cpu_seconds = round(time.process_time() - cpu0, 2)
    if name == "speech":
        result.seconds = round(ctx.speech_seconds, 2)
    return result


def clear_turn_files(out: Path) -> None:
    """Remove the frames and audio of an earlier story in ``out``."""
    for old in (*out.glob("turn_*.png"), *out.glob("turn_*.wav")):
        old.unlink()


def run_story(params: StoryParams, out: str | Path, *, settings: Settings | None = None,
              progress: Callable[[str], None] | None = None) -> StoryResult:
    """Run the whole story on scene ``params.seed``, writing pictures, audio and
    video into ``out``; every step is judged by ground truth.

    Raises
    ------
    ValueError
        When the simulator cannot start here.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    clear_turn_files(out)
    say = progress or (lambda _text: None)
    wall0, cpu0 = time.perf_counter(), time.process_time()
    ctx = StoryContext(params, out, settings or Settings(), say)
    steps: list[StepResult] = []
    maps: dict[str, dict] = {"before": truth_judge.map_snapshot(ctx.world)}
    try:
        for i, name in enumerate(STEPS, 1):
            say(f"[{i}/{len(STEPS)}] {name}")
            step = run_step(ctx, name)
            steps.append(step)
            verdict = "ok" if step.ok else f"FAILED ({step.cause})"
            say(f"      {name}: {verdict} [{step.seconds:.1f} s]")
        maps["after"] = truth_judge.map_snapshot(ctx.world)
    finally:
        ctx.close()
    result = story_result(ctx, steps, maps, say)
    result.wall_seconds = time.perf_counter() - wall0
    result.cpu_seconds = time.process_time() - cpu0
    return result
