"""Step 3, ``recognise``: the robot turns, is asked "what is this ...?" and
"where is ...?" in English and Arabic, is told a place, and turns back. Judged
by the true base pose, the object the robot really looked at, the true image
band of the object and the memory."""

from __future__ import annotations

from typing import Any

from teachbot.agent import story_truth as truth_judge
from teachbot.agent.story.behaviour import Behaviour, Board, Sequence, needs_cast
from teachbot.agent.story.context import StoryContext
from teachbot.agent.story.moving import move, turn_plan
from teachbot.agent.story.results import StepResult
from teachbot.agent.story.words import Character, colour_ar_base, definite_ar

LANGUAGES = ("en", "ar")


def what_question(ctx: StoryContext, who: Character, lang: str) -> str:
    """"What is this <colour> object?" in ``lang``."""
    if lang == "en":
        return f"what is this {who.colour} object?"
    return f"ما هذا الشيء ال{colour_ar_base(ctx.lexicon, who.colour)}؟"


def ask_what(ctx: StoryContext, who: Character, lang: str) -> dict:
    """"What is this <colour> object?": the robot must look at the right object (by
    truth) and name what it was taught, not the other taught object."""
    question = what_question(ctx, who, lang)
    turn, calls = ctx.say("recognise", question)
    looks = [c for c in calls if c.port == "appearance" and c.method == "recognise"]
    seen_as = {id(c): truth_judge.object_at(ctx.masks_before(c), *c.args[0].position)
               for c in looks}
    on_it = [c for c in looks if seen_as[id(c)] == who.name]
    referent = turn.to_dict().get("referent")
    names = {who.word_en, ctx.lexicon.name(who.concept, lang), who.word_ar}
    others = [c for c in ctx.cast.values() if c.name != who.name]
    other_names = {n for c in others for n in (c.word_en, c.word_ar)} - names
    named = any(n in turn.reply for n in names)
    port = on_it[-1].result if on_it else None
    detail = {"question": question, "appearance_answer": None if port is None else port[0],
              "confidence": None if port is None else round(float(port[1]), 3),
              "looked_at": sorted({seen_as[id(c)] or "?" for c in looks}),
              "referent": referent}
    verdict: dict[str, Any]
    if looks and not on_it:
        verdict = {"ok": False, "cause": "looked_at_another_object"}
    elif not named:
        verdict = {"ok": False, "cause": "not_recognised"}
    elif any(n in turn.reply for n in other_names):
        verdict = {"ok": False, "cause": "named_the_other_object"}
    else:
        verdict = {"ok": True, "cause": None}
    ctx.settle("recognise", right=verdict["ok"])
    return {**verdict, **detail}


def ask_where(ctx: StoryContext, who: Character, lang: str) -> dict:
    """"Where is the ...?": the position said must be the object's true image band."""
    from teachbot.dialogue.replies import POSITIONS

    question = (f"where is the {who.word_en}?" if lang == "en"
                else f"أين {definite_ar(who.word_ar)}؟")
    turn, _ = ctx.say("recognise", question)
    masks = truth_judge.visible_objects(ctx.world, min_pixels=ctx.params.min_visible_pixels)
    ctx.settle("recognise")
    if who.name not in masks:
        return {"ok": False, "cause": "not_in_view_by_truth", "question": question}
    band, x = truth_judge.image_band(masks[who.name])
    bands = truth_judge.acceptable_bands(x)
    said = [b for b in ("left", "centre", "right") if POSITIONS[b][lang] in turn.reply]
    ok = bool(said) and set(said) <= bands
    return {"ok": ok, "cause": None if ok else "wrong_or_no_position", "true_band": band,
            "true_x": round(x, 3), "said": said, "question": question}


def tell_place(ctx: StoryContext, who: Character) -> dict:
    """The person tells where the object belongs; judged by the robot's memory
    (the place is stored for that object) and by the reply confirming it."""
    turn, _ = ctx.say("recognise", f"the {who.word_en} is in the kitchen")
    ctx.settle("recognise")
    answer = ctx.controller.store.where_is(type=who.concept)
    chain = list(answer.chain) if answer is not None else []
    confirmed = "kitchen" in turn.reply and bool(turn.learned)
    ok = "kitchen" in chain and confirmed
    cause = None if ok else ("not_in_memory" if "kitchen" not in chain else "not_confirmed")
    return {"ok": ok, "cause": cause, "memory": chain, "learned": list(turn.learned)}


def turn_away(ctx: StoryContext, board: Board) -> None:
    """The robot turns (so it sees the objects from elsewhere)."""
    board["degrees"] = degrees = round(turn_plan(ctx))
    board["detail"] = {"move": move(ctx, "recognise", degrees)}
    board["moved"] = abs(board["detail"]["move"]["true_degrees"]) >= abs(degrees) / 2


def questions_in(lang: str) -> Behaviour:
    """The behaviour asking what and where the object taught in ``lang`` is."""

    def ask(ctx: StoryContext, board: Board) -> None:
        who = ctx.cast[lang]
        board["detail"][f"what_{lang}"] = ask_what(ctx, who, lang)
        board["detail"][f"where_{lang}"] = ask_where(ctx, who, lang)

    ask.__name__ = f"ask_what_and_where_{lang}"
    return ask


def tell_the_place(ctx: StoryContext, board: Board) -> None:
    """The person says where the English-taught object belongs."""
    board["detail"]["place"] = tell_place(ctx, ctx.cast["en"])


def turn_back(ctx: StoryContext, board: Board) -> None:
    """The robot turns back as far as it turned."""
    board["detail"]["move_back"] = move(ctx, "recognise", -board["degrees"])


def judge_recognition(ctx: StoryContext, board: Board) -> StepResult:
    """Every part must have succeeded, and the base must really have turned."""
    detail = board["detail"]
    parts = [k for k, v in detail.items() if isinstance(v, dict) and "ok" in v and not v["ok"]]
    if not board["moved"]:
        parts.insert(0, "move")
    return StepResult("recognise", not parts, ", ".join(f"{p} failed" for p in parts) or None,
                      detail=detail)


step_recognise = Sequence("recognise", needs_cast("recognise", 2), turn_away,
                          *(questions_in(lang) for lang in LANGUAGES), tell_the_place,
                          turn_back, judge_recognition)
