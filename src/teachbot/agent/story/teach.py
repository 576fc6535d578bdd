"""Step 2, ``teach``: the person teaches the two largest objects the robot
described, one in English and one in Arabic; judged by which object the
appearance port really learned from (ground truth under its region) and the
own views the robot took."""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

from teachbot.agent import story_truth as truth_judge
from teachbot.agent.story.behaviour import Behaviour, Board, Sequence
from teachbot.agent.story.context import StoryContext
from teachbot.agent.story.results import StepResult
from teachbot.agent.story.words import Character, article
from teachbot.agent.story_ports import Call, views_taken

LANGUAGES = ("en", "ar")


def choose_cast(ctx: StoryContext, described: list[str] | None = None
                ) -> dict[str, Character]:
    """The two objects the person teaches: the two largest in view with different
    nouns, among those the robot described when it described any (a person
    teaches what the robot has just said it sees; a missed object already
    failed the describe step)."""
    masks = truth_judge.visible_objects(ctx.world, min_pixels=ctx.params.min_visible_pixels)
    order = sorted(masks, key=lambda n: (n not in (described or ()), -int(masks[n].sum())))
    cast: dict[str, Character] = {}
    for name in order:
        who = ctx.character(ctx.world.scene.get(name), {c.concept for c in cast.values()})
        if who is not None:
            cast["en" if "en" not in cast else "ar"] = who
        if len(cast) == 2:
            break
    return cast


def lesson(who: Character, lang: str) -> tuple[str, str]:
    """What the person says to teach ``who`` in ``lang``, and the yes to a check."""
    if lang == "en":
        return f"this is {article(who.colour)} {who.colour} {who.word_en}", "yes"
    return f"{'هذه' if who.feminine else 'هذا'} {who.word_ar} {who.colour_ar}", "نعم"


def learned_by_truth(ctx: StoryContext, calls: list[Call], who: Character) -> dict:
    """Whether the port's last ``learn`` call was about ``who`` (by the true
    segmentation under the object it was given) with ``who``'s concept."""
    learned = [c for c in calls if c.port == "appearance" and c.method == "learn"]
    if not learned:
        return {"ok": False, "cause": "nothing_learned"}
    obj, label = learned[-1].args[0], learned[-1].args[1]
    under = truth_judge.object_at(ctx.masks_before(learned[-1]), *obj.position)
    if under != who.name:
        return {"ok": False, "cause": "learned_another_object", "learned_object": under,
                "label": label}
    if label != who.concept:
        return {"ok": False, "cause": "wrong_label", "label": label}
    return {"ok": True, "cause": None, "label": label, "seen_id": obj.id}


def pick_the_cast(ctx: StoryContext, board: Board) -> StepResult | None:
    """The person picks the two objects; fewer than two in view ends the step."""
    ctx.cast = choose_cast(ctx, ctx.described)
    if len(ctx.cast) < 2:
        return StepResult("teach", False, "fewer_than_two_objects_in_view",
                          detail={"cast": [asdict(c) for c in ctx.cast.values()]})
    board["detail"] = {"cast": {k: asdict(c) for k, c in ctx.cast.items()}}
    ctx.recording = True  # the robot takes its own views: its arm moves
    return None


def teach_in(lang: str) -> Behaviour:
    """The behaviour that teaches the object of language ``lang`` (yes to a check)."""

    def teach_one(ctx: StoryContext, board: Board) -> None:
        who = ctx.cast[lang]
        teach, yes = lesson(who, lang)
        _, calls = ctx.say("teach", teach)
        if ctx.controller.state.endswith("confirm"):
            _, more = ctx.say("teach", yes)
            calls = calls + more
        verdict: dict[str, Any] = learned_by_truth(ctx, calls, who)
        ctx.settle("teach")
        verdict["views"] = views_taken(ctx.controller)
        if verdict["ok"] and verdict["views"].get("ok") is False:
            verdict.update(ok=False, cause=f"no own views ({verdict['views']['cause']})")
        board["detail"][lang] = verdict

    teach_one.__name__ = f"teach_{lang}"
    return teach_one


def judge_teaching(ctx: StoryContext, board: Board) -> StepResult:
    """Both lessons must have been learned from the right object."""
    ctx.recording = False
    detail = board["detail"]
    ok = all(detail[lang]["ok"] for lang in LANGUAGES)
    causes = [f"{lang}: {detail[lang]['cause']}" for lang in LANGUAGES if not detail[lang]["ok"]]
    return StepResult("teach", ok, "; ".join(causes) or None, detail=detail)


step_teach = Sequence("teach", pick_the_cast, *(teach_in(lang) for lang in LANGUAGES),
                      judge_teaching)
