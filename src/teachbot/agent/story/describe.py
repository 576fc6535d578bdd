"""Step 1, ``describe``: "describe the scene", judged by the simulator's
segmentation (every object of enough pixels reported once, in its colour)."""

from __future__ import annotations

from teachbot.agent import story_truth as truth_judge
from teachbot.agent.story.behaviour import Board, Sequence
from teachbot.agent.story.context import StoryContext
from teachbot.agent.story.results import StepResult


def ask_to_describe(ctx: StoryContext, board: Board) -> None:
    """The person asks for the scene."""
    ctx.say("describe", "describe the scene")


def judge_description(ctx: StoryContext, board: Board) -> StepResult:
    """What the robot reports seeing, against ground truth; keeps the objects it
    described for the teach step."""
    seen = ctx.controller.perception.visible_objects()
    verdict = truth_judge.judge_description(ctx.world, seen,
                                            min_pixels=ctx.params.min_visible_pixels)
    ctx.described = [s["truth"] for s in verdict["seen"] if s["truth"]]
    return StepResult("describe", verdict.pop("ok"), verdict.pop("cause"), detail=verdict)


step_describe = Sequence("describe", ask_to_describe, judge_description)
