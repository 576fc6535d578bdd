"""The story's report data, written after the steps: the figures (Q-learning
with and without the person's guidance, the servo's step response), the video
and the :class:`~teachbot.agent.story.results.StoryResult` that holds it all
(the HTML page is :mod:`teachbot.evaluation.report`'s)."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from teachbot.agent.story.context import StoryContext
from teachbot.agent.story.pictures import write_video
from teachbot.agent.story.results import StepResult, StoryResult
from teachbot.agent.story_figures import guided_learning, pid_step, qlearning_curve


def story_figures(ctx: StoryContext, say: Callable[[str], None]) -> dict[str, Any]:
    """The report's figures: the Q-learning curve (in the simulator, guided as in
    the track step and unguided, when the track step ran its lesson), the PID
    step response, and the seconds they took."""
    t0 = time.perf_counter()
    params = ctx.params
    curve = qlearning_curve()
    if ctx.guided:
        say("  figures: unguided Q-learning in the simulator (for the curve)")
        unguided = guided_learning(budget=0, seed=params.seed, quick=params.quick,
                                   max_episodes=6 if params.quick else 12)
        unguided.pop("learner", None)
        curve = {"source": "MuJoCo arm camera, scripted person's words", "episodes": None,
                 "guided": ctx.guided, "unguided": unguided, "abstract_env": curve}
    figures: dict[str, Any] = {"qlearning": curve, "pid": pid_step(ctx.settings)}
    figures["seconds"] = round(time.perf_counter() - t0, 2)
    return figures


def story_files(ctx: StoryContext) -> dict[str, str]:
    """The files the report links: the memory, and the video when there is one."""
    files = {"memory": "memory.db"}
    video = write_video(ctx.video_frames, ctx.out / "motion.mp4", ctx.params.video_fps)
    if video:
        files["video"] = video
    return files


def story_result(ctx: StoryContext, steps: list[StepResult], maps: dict[str, dict],
                 say: Callable[[str], None]) -> StoryResult:
    """Figures, video and the result of the whole story (times not yet set)."""
    figures = story_figures(ctx, say)
    files = story_files(ctx)
    return StoryResult(ctx.params.seed, steps, ctx.turns, maps, figures, files,
                       speech_note=ctx.speech_note, adapters=ctx.adapters)
