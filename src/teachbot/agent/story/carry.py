"""Step 5, ``carry``: the robot brings one taught object to the user and puts
the other in the tray; judged by where each really ended and whether anything
else was displaced."""

from __future__ import annotations

from teachbot.agent import story_truth as truth_judge
from teachbot.agent.story.behaviour import Behaviour, Board, Sequence, needs_cast
from teachbot.agent.story.context import StoryContext
from teachbot.agent.story.results import StepResult
from teachbot.agent.story.words import Character


def carry(ctx: StoryContext, who: Character, utterance: str, place: str) -> dict:
    """Say ``utterance``; ``who`` must end at ``place`` and nothing else may move."""
    before = truth_judge.positions(ctx.world)
    ctx.recording = True
    try:
        ctx.say("carry", utterance)
        ctx.settle("carry")
        ctx.world.wait(0.5)  # let a released object settle before judging
    finally:
        ctx.recording = False
    ok, cause = ctx.world.truth.judge(who.name, place=place)
    after = truth_judge.positions(ctx.world)
    action = ctx.turns[-1].action or {}
    # Carrying one object must leave the others where they were (issue 10 §6).
    others = truth_judge.displaced(before, after, skip=[who.name])
    if ok and others:
        ok, cause = False, "displaced " + ", ".join(f"{n} {d:.2f} m" for n, d in others.items())
    return {"ok": bool(ok), "cause": cause, "robot_says_ok": action.get("ok"),
            "robot_cause": action.get("cause"), "target": who.name, "place": place,
            "final_position": after[who.name], "displaced_others": others}


def errand(key: str, lang: str, place: str) -> Behaviour:
    """The behaviour carrying the object taught in ``lang`` to ``place``."""

    def run(ctx: StoryContext, board: Board) -> None:
        who = ctx.cast[lang]
        utterance = (f"bring the {who.colour} {who.word_en}" if place == "user"
                     else f"put the {who.colour} {who.word_en} in the {place}")
        board.setdefault("detail", {})[key] = carry(ctx, who, utterance, place)

    run.__name__ = f"{key}_{lang}"
    return run


def judge_carrying(ctx: StoryContext, board: Board) -> StepResult:
    """Both errands must have ended right."""
    detail = board["detail"]
    causes = [f"{k}: {v['cause']}" for k, v in detail.items() if not v["ok"]]
    return StepResult("carry", not causes, "; ".join(causes) or None, detail=detail)


step_carry = Sequence("carry", needs_cast("carry", 2), errand("bring", "en", "user"),
                      errand("tray", "ar", "tray"), judge_carrying)
