"""The machine as data, the flows' shape, the Memory port, and Arabic agreement."""

from __future__ import annotations

import dataclasses
import importlib
import string

import pytest
from transitions import MachineError

from teachbot.dialogue import replies
from teachbot.dialogue.machine import FLOW_OF, STATES, TRANSITIONS, WAITING_STATES, describe
from teachbot.dialogue.manager import DialogueManager, Session, Turn
from teachbot.dialogue.phrasing import AGREEMENT_FIELDS, Noun, Phrasing, guess_gender
from teachbot.dialogue.ports import MEMORY_METHODS, NoMotion, ScriptedScene, SeenObject, as_result
from teachbot.knowledge.store import KnowledgeStore
from teachbot.types import ActionResult


@pytest.fixture
def session():
    scene = ScriptedScene.of(("red", "circle", 0.2, 0.5))
    return Session(KnowledgeStore("sqlite://"), scene, motion=scene, appearance=scene)


def test_manager_is_the_session_with_the_old_names():
    assert DialogueManager is Session and Turn.__name__ == "Turn"


def test_an_illegal_transition_is_refused(session):
    with pytest.raises(MachineError):
        session.ask_classify_confirm()
        session.ask_word_meaning()  # classify_confirm never asks for a word's meaning
    assert session.state == "classify_confirm"
    session.finish()
    assert session.state == "idle"


def test_every_waiting_state_has_a_flow_and_the_machine_can_be_drawn():
    drawing = describe()
    assert drawing.startswith("stateDiagram-v2")
    for state in STATES:
        assert state in drawing
    assert {row["dest"] for row in TRANSITIONS} == set(STATES)
    for state in WAITING_STATES:
        flow = importlib.import_module(f"teachbot.dialogue.flows.{FLOW_OF[state]}")
        assert callable(flow.start) and callable(flow.answer)
    for name in ("act", "classify", "teach", "learn", "word", "places"):
        flow = importlib.import_module(f"teachbot.dialogue.flows.{name}")
        assert any(dataclasses.is_dataclass(v) for v in vars(flow).values()), name


def test_the_store_satisfies_the_memory_port():
    store = KnowledgeStore("sqlite://")
    missing = [name for name in MEMORY_METHODS if not callable(getattr(store, name, None))]
    assert missing == [] and len(MEMORY_METHODS) >= 20


def test_as_result_wraps_legacy_returns():
    obj = SeenObject("o1", "red", "circle")
    assert as_result(True, "grip", "o1") == ActionResult("grip", True, None, "o1")
    assert as_result(False, "grip", "o1").cause == "failed"
    assert as_result(None, "grip").ok is False
    kept = ActionResult("put", False, "not_holding")
    assert as_result(kept, "put", "table").target == "table"
    assert NoMotion().grip(obj) == ActionResult("grip", False, "no_arm", "o1")
    scene = ScriptedScene(objects=[obj])
    assert scene.release().cause == "not_holding" and scene.put("table").cause == "not_holding"
    assert scene.grip(obj).imagined and scene.release().ok


def _fields(text: str) -> set[str]:
    return {f for _, f, _, _ in string.Formatter().parse(text) if f}


NOUNS = {
    "f": Noun("كرة", "f"),
    "m": Noun("مكعب", "m"),
    "f_plural": Noun("كرات", "f", plural=True),
    "m_plural": Noun("مكعبات", "m", plural=True),
}


@pytest.mark.parametrize("key", sorted(replies.TEMPLATES))
def test_every_template_agrees_with_feminine_masculine_singular_and_plural(key):
    phrasing = Phrasing("ar", lambda concept, language, form: None)
    template = replies.TEMPLATES[key]["ar"]
    used = _fields(template) & AGREEMENT_FIELDS
    if "h" in used:  # the attached pronoun: ـها for the feminine, ـه for the masculine
        count = {}
        for name in ("f", "m"):
            fields = {f: "س" for f in _fields(template)}
            fields.update(phrasing.agreement(NOUNS[name]))
            count[name] = replies.render(key, "ar", **fields).count("ها")
        assert count["f"] > count["m"], key
    for name, noun in NOUNS.items():
        fields = {f: "س" for f in _fields(template)}
        fields.update(phrasing.agreement(noun))
        text = replies.render(key, "ar", **fields)
        feminine = noun.agrees_feminine  # a non-human plural agrees as feminine singular
        if "h" in used:
            assert "ها" in text if feminine else "ه" in text, (key, name)
        if "it" in used:
            assert ("هي" if feminine else "هو") in text, (key, name)
        if "this" in used:
            assert ("هذه" if feminine else "هذا") in text, (key, name)
        if "not_" in used:
            assert ("ليست" if feminine else "ليس") in text, (key, name)
        english = replies.render(
            key, "en", **{f: "x" for f in _fields(replies.TEMPLATES[key]["en"])}
        )
        assert "{" not in english


def test_verbs_pronouns_and_counts_follow_the_noun():
    phrasing = Phrasing("ar", lambda concept, language, form: None)
    ball, cube = NOUNS["f"], NOUNS["m"]
    assert phrasing.verb("grip", ball) == "أمسكها" and phrasing.verb("grip", cube) == "أمسكه"
    assert phrasing.verb("point", ball) == "أشير إليها"
    assert phrasing.count(1, ball) == "كرة واحدة" and phrasing.count(1, cube) == "مكعب واحد"
    assert phrasing.count(1, cube, accusative=True) == "مكعبا واحدا"
    assert phrasing.count(1, Noun("شيء", "m"), accusative=True) == "شيئا واحدا"
    assert phrasing.count(2, ball) == "كرتان" and phrasing.count(2, cube) == "مكعبان"
    assert phrasing.count(2, ball, accusative=True) == "كرتين"
    assert phrasing.count(2, Noun("شيء", "m"), accusative=True) == "شيئين"
    assert phrasing.count(3, ball) == "ثلاث كرات" and phrasing.count(3, cube) == "ثلاثة مكعبات"
    assert phrasing.count(3, Noun("شيء", "m")) == "ثلاثة أشياء"
    assert phrasing.count(12, ball).startswith("12 كرة")
    english = Phrasing("en", lambda concept, language, form: None)
    assert english.count(3) == "three objects" and english.count(1, concept="box") == "one box"
    assert english.count(2, concept="box") == "two boxes"
    with pytest.raises(ValueError):
        phrasing.count(-1)


def test_a_learned_word_takes_its_gender_from_its_form():
    assert guess_gender("زرافة") == "f" and guess_gender("صندوق") == "m"
    assert guess_gender("حلوى") == "f" and guess_gender("الحمراء") == "f"
    phrasing = Phrasing("ar", lambda concept, language, form: None)
    assert phrasing.noun("zarafa", word="زرافة").gender == "f"


def test_arabic_noun_phrases_agree_and_keep_the_users_word():
    names = {("ball", "ar"): "كرة", ("red", "ar", "feminine"): "حمراء"}

    def namer(concept, language, form):
        return names.get((concept, language, form)) or names.get((concept, language))

    phrasing = Phrasing("ar", namer)
    assert phrasing.noun_phrase(type="ball", colour="red", definite=True) == "الكرة الحمراء"
    english = Phrasing("en", lambda c, lang, f: {"cup": "cup", "red": "red"}.get(c))
    assert english.noun_phrase(type="cup", colour="red", word="mug", definite=True) == (
        "the red mug"
    )


def test_drive_is_told_from_its_result(session):
    from teachbot.types import BaseMotion, Command, Intent

    turn = session.handle(
        Command(text="turn left", language="en", intent=Intent.DRIVE, drive=BaseMotion("left", 90))
    )
    assert "imagined" in turn.reply and turn.action["name"] == "drive" and turn.action["ok"]
    still = Session(KnowledgeStore("sqlite://"), ScriptedScene())
    turn = still.handle(
        Command(text="turn left", language="ar", intent=Intent.DRIVE, drive=BaseMotion("left"))
    )
    assert turn.action["cause"] == "no_base" and "عجلات" in turn.reply
