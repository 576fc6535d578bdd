"""Commands as people give them to house robots (issue 9 sections 6-7), both languages."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from teachbot.knowledge.vocabulary import HOUSEHOLD_NOUNS
from teachbot.language import Lexicon, parse
from teachbot.types import BaseMotion, Command, Intent

LEXICON = Lexicon()


def _steps(command: Command) -> list[tuple[str, str | None, str | None]]:
    return [
        (s.intent.value, s.object.word, s.target_place or s.object.place) for s in command.steps()
    ]


# -- open vocabulary ---------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "intent", "word"),
    [
        ("bring me the phone", Intent.BRING, "phone"),
        ("could you please bring me the remote", Intent.BRING, "remote"),
        ("find my keys", Intent.FIND, "keys"),
        ("where is my laptop?", Intent.WHERE, "laptop"),
        ("grab the umbrella", Intent.GRIP, "umbrella"),  # lemminflect, not the household list
        ("pick up the tv remote", Intent.GRIP, "remote"),  # English head: the last noun
        ("hand me the watch", Intent.BRING, "watch"),  # a verb form after "the" is a noun
        ("أحضر لي الهاتف", Intent.BRING, "هاتف"),
        ("أين هاتفي؟", Intent.WHERE, "هاتف"),  # possessive removed
        ("ابحث عن نظارتي", Intent.FIND, "نظارة"),  # ت of the possessive back to ة
        ("امسك الجهاز اللوحي", Intent.GRIP, "جهاز"),  # Arabic head: the first noun
        ("ناولني المنشفة", Intent.BRING, "منشفة"),
    ],
)
def test_known_noun_without_concept_is_the_object(text, intent, word):
    command = parse(text, LEXICON)
    assert command.intent == intent
    assert command.object.type is None
    assert command.object.word == word
    assert command.unknown_words == []  # a noun needs no meaning, only a look
    assert command.problem is None


@pytest.mark.parametrize(
    ("text", "word", "concept"),
    [
        ("bring my mug", "mug", "cup"),
        ("find the red ball", "ball", "ball"),
        ("put the glass on the table", "glass", "cup"),
        ("أحضر كوبي", "كوب", "cup"),
        ("ابحث عن الكرة الحمراء", "كرة", "ball"),
        ("امسك بالصندوق", "صندوق", "box"),
    ],
)
def test_word_is_the_users_own_noun_for_known_types(text, word, concept):
    command = parse(text, LEXICON)
    assert (command.object.word, command.object.type) == (word, concept)


def test_glasses_are_not_two_cups():
    command = parse("find my glasses", LEXICON)
    assert command.object.type is None and command.object.word == "glasses"


def test_unknown_head_noun_stays_unknown_and_is_marked_as_the_head():
    for text, word in (("find the zorb", "zorb"), ("أحضر الزورب", "زورب")):
        command = parse(text, LEXICON)
        assert command.unknown_words == [word], text
        assert command.object.word == word, text


def test_naming_keeps_the_new_word_to_learn():
    command = parse("this is a phone", LEXICON)
    assert command.intent == Intent.TEACH
    assert command.unknown_words == ["phone"] and command.answer == "phone"
    assert command.object.word == "phone"


@pytest.mark.parametrize(
    ("text", "intent", "place"),
    [
        ("put the keys in the garage", Intent.PUT, "garage"),
        ("bring the phone to the laundry room", Intent.BRING, "laundry room"),
        ("find the towel in the attic", Intent.FIND, "attic"),
        ("the keys are in the garage", Intent.TELL_PLACE, "garage"),
        ("ضع المفاتيح في غرفة الضيوف", Intent.PUT, "غرفة الضيوف"),
        ("أحضر الكوب إلى الكومودينو", Intent.BRING, "كومودينو"),
    ],
)
def test_unknown_noun_after_a_preposition_is_the_place(text, intent, place):
    command = parse(text, LEXICON)
    assert command.intent == intent
    assert (command.target_place or command.object.place) == place


@pytest.mark.parametrize(
    ("text", "place"),
    [
        ("put the cup in the dining room", "dining_room"),
        ("hang the towel in the bathroom", "bathroom"),
        ("leave the book on the sofa", "sofa"),
        ("put it in the closet", "closet"),
        ("ضع الكوب في غرفة الطعام", "dining_room"),
        ("علق المعطف في الخزانة", "closet"),
        ("اترك الكتاب على الأريكة", "sofa"),
    ],
)
def test_household_places_are_concepts(text, place):
    command = parse(text, LEXICON)
    assert command.intent == Intent.PUT
    assert command.target_place == place


@pytest.mark.parametrize(
    ("text", "concept"),
    [
        (f"grab the {en}", concept)
        for en, concept in (
            ("tray", "tray"), ("prism", "prism"), ("disc", "disc"), ("can", "can"),
            ("mug", "cup"), ("cube", "cube"), ("box", "box"), ("cylinder", "cylinder"),
            ("sphere", "sphere"), ("ball", "ball"), ("banana", "banana"),
        )
    ]
    + [
        (f"امسك {ar}", concept)
        for ar, concept in (
            ("الصينية", "tray"), ("المنشور", "prism"), ("القرص", "disc"), ("التنكة", "can"),
            ("الكوب", "cup"), ("المكعب", "cube"), ("الصندوق", "box"),
            ("الأسطوانة", "cylinder"), ("الجسم الكروي", "sphere"), ("الكرة", "ball"),
            ("الموزة", "banana"),
        )
    ],
)  # fmt: skip
def test_every_simulated_kind_has_a_word(text, concept):
    command = parse(text, LEXICON)
    assert command.intent == Intent.GRIP and command.object.type == concept


# -- forms of commands ---------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "intent", "target"),
    [
        ("take the towel to the bathroom", Intent.BRING, "bathroom"),
        ("bring the cup to the kitchen", Intent.BRING, "kitchen"),
        ("carry the book to the bedroom", Intent.BRING, "bedroom"),
        ("leave the keys in the hall", Intent.PUT, "hallway"),
        ("hang the coat in the closet", Intent.PUT, "closet"),
        ("put the ball on the shelf", Intent.PUT, "shelf"),
        ("خذ المنشفة إلى الحمام", Intent.BRING, "bathroom"),
        ("أحضر الكوب إلى المطبخ", Intent.BRING, "kitchen"),
        ("اترك المفاتيح في الممر", Intent.PUT, "hallway"),
        ("علق المعطف في الخزانة", Intent.PUT, "closet"),
    ],
)
def test_take_bring_to_a_place_and_leave_put_hang(text, intent, target):
    command = parse(text, LEXICON)
    assert (command.intent, command.target_place) == (intent, target)
    assert command.problem is None


def test_leave_without_a_place_lets_go_and_drop_stays_release():
    assert parse("leave it", LEXICON).intent == Intent.RELEASE
    assert parse("اتركها", LEXICON).intent == Intent.RELEASE
    drop = parse("drop the apple in the box", LEXICON)
    assert (drop.intent, drop.target_place) == (Intent.RELEASE, "box")


@pytest.mark.parametrize(
    ("text", "steps"),
    [
        (
            "move to the living room and grab the fork",
            [("drive", None, "living_room"), ("grip", "fork", None)],
        ),
        (
            "go to the kitchen and bring me the phone",
            [("drive", None, "kitchen"), ("bring", "phone", None)],
        ),
        ("find the ball, then bring it to me", [("find", "ball", None), ("bring", None, None)]),
        (
            "اذهب إلى غرفة المعيشة وامسك الشوكة",
            [("drive", None, "living_room"), ("grip", "شوكة", None)],
        ),
        ("توجه إلى المطبخ ثم أحضر الكوب", [("drive", None, "kitchen"), ("bring", "كوب", None)]),
    ],
)
def test_move_then_act_is_a_sequence(text, steps):
    command = parse(text, LEXICON)
    assert _steps(command) == steps
    assert command.text == text
    assert command.steps()[0].drive is None  # going to a place: the skill plans the motion


def test_going_to_a_place_alone_is_one_drive_step():
    for text, place in (("go to the kitchen", "kitchen"), ("اذهب إلى المطبخ", "kitchen")):
        command = parse(text, LEXICON)
        assert _steps(command) == [("drive", None, place)], text


def test_and_between_two_objects_is_the_same_verb_twice():
    # Before (brief S2-I) the cup was silently dropped; now each object is a step.
    command = parse("find the ball and the cup", LEXICON)
    assert command.intent == Intent.FIND and command.object.type == "ball"
    assert command.then is not None and command.then.intent == Intent.FIND
    assert command.then.object.type == "cup" and command.then.then is None


@pytest.mark.parametrize(
    ("text", "intent", "word"),
    [
        ("I need my glasses, find them", Intent.FIND, "glasses"),
        ("I'm cold, bring me my jumper", Intent.BRING, "jumper"),
        ("could you please find my wallet", Intent.FIND, "wallet"),
        ("would you kindly hand me the towel", Intent.BRING, "towel"),
        ("i want my laptop", Intent.BRING, "laptop"),
        ("أحتاج نظارتي، ابحث عنها", Intent.FIND, "نظارة"),
        ("أشعر بالبرد، أحضر لي كنزتي", Intent.BRING, "كنزة"),
        ("هل يمكنك من فضلك أن تبحث عن محفظتي", Intent.FIND, "محفظة"),
    ],
)
def test_polite_and_indirect_forms(text, intent, word):
    command = parse(text, LEXICON)
    assert (command.intent, command.object.word) == (intent, word)
    assert command.unknown_words == [] and command.problem is None


def test_negation_is_kept():
    for text in ("don't grab the phone", "لا تمسك الهاتف", "never bring the towel to the bathroom"):
        command = parse(text, LEXICON)
        assert command.intent == Intent.UNKNOWN, text
        assert command.problem is not None and "negated" in command.problem.understood, text


# -- base motion ----------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "motion"),
    [
        ("turn left", BaseMotion("left")),
        ("turn right 90 degrees", BaseMotion("right", 90.0)),
        ("please turn to the left", BaseMotion("left")),
        ("move forward 20 centimetres", BaseMotion("forward", 0.2)),
        ("move back 10 cm", BaseMotion("back", 0.1)),
        ("go forward 1 metre", BaseMotion("forward", 1.0)),
        ("go back", BaseMotion("back")),
        ("لف يسارا", BaseMotion("left")),
        ("استدر يمينا ٩٠ درجة", BaseMotion("right", 90.0)),
        ("تقدم", BaseMotion("forward")),
        ("تقدم ٢٠ سنتيمترا", BaseMotion("forward", 0.2)),
        ("ارجع", BaseMotion("back")),
        ("ارجع إلى الخلف", BaseMotion("back")),
    ],
)
def test_base_motion(text, motion):
    command = parse(text, LEXICON)
    assert command.intent == Intent.DRIVE
    assert command.drive == motion
    assert command.problem is None


@pytest.mark.parametrize(
    "text", ["right", "left", "turn left 20 cm", "go back to the kitchen", "أرجع الكرة إلى الطاولة"]
)
def test_not_a_base_motion(text):
    command = parse(text, LEXICON)
    assert command.drive is None


def test_bare_right_is_still_yes():
    assert parse("right", LEXICON).intent == Intent.YES


# -- never crashes ----------------------------------------------------------------------
WORDS = [
    *(f for en, ar, _g in HOUSEHOLD_NOUNS for f in (*en[:2], *ar[:2])),
    *"take bring to leave hang put in on and then move go turn left right forward back".split(),
    *"90 20 degrees cm the my me please could you , I'm cold need find them".split(),
    *"خذ أحضر إلى اترك علق في على و ثم اذهب توجه لف يسارا يمينا تقدم ارجع ٢٠ درجة".split(),
    *"وامسك ابحث عنها أحتاج ، لي من فضلك الخلف سم ال ي".split(),
]
SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(st.lists(st.sampled_from(WORDS), max_size=14), st.booleans())
def test_word_salad_of_commands_never_crashes(words, question):
    text = " ".join(words) + ("?" if question else "")
    command = parse(text, LEXICON)
    assert isinstance(command, Command) and command.text == text
    for step in command.steps():
        assert isinstance(step, Command) and isinstance(step.intent, Intent)
        assert (step.drive is None) or step.intent == Intent.DRIVE
        assert step.object.word is None or isinstance(step.object.word, str)
        assert all(isinstance(w, str) for w in step.unknown_words)
    assert len(command.steps()) <= 2


@SETTINGS
@given(st.text(max_size=80))
def test_any_text_gives_a_command(text):
    command = parse(text, LEXICON)
    assert isinstance(command, Command)
    assert all(isinstance(s, Command) for s in command.steps())


# -- forms fixed after the held-out parts were scored (see docs/evaluation/language.md) --
@pytest.mark.parametrize(
    ("text", "intent", "word"),
    [
        ("I'm freezing, could you bring me my sweater", Intent.BRING, "sweater"),
        ("I can't find my keys, can you look for them?", Intent.FIND, "keys"),
        ("I lost my wallet, where is it?", Intent.WHERE, "wallet"),
        ("I'd like my towel, please", Intent.BRING, "towel"),
        ("can I have the remote", Intent.BRING, "remote"),
        ("stick the phone in the drawer", Intent.PUT, "phone"),
        ("ابحث عن التذكرة", Intent.FIND, "تذكرة"),  # not ال + تذكر (remember)
        ("أريد سواري", Intent.BRING, "سوار"),
        ("ممكن تجيب المنشفة", Intent.BRING, "منشفة"),
        ("دور على مفاتيحي", Intent.FIND, "مفاتيح"),
        ("خذي قفازاتي إلى الحمام", Intent.BRING, "قفازات"),  # plural + possessive
    ],
)
def test_indirect_and_colloquial_forms(text, intent, word):
    command = parse(text, LEXICON)
    assert (command.intent, command.object.word) == (intent, word)


def test_what_do_you_call_this_has_no_object_word():
    command = parse("what do you call this?", LEXICON)
    assert command.intent == Intent.WHAT and command.object.word is None


def test_arabic_idafa_place_and_more_motion():
    command = parse("ضع الكوب في غسالة الصحون", LEXICON)
    assert command.target_place == "غسالة الصحون"
    assert parse("turn around", LEXICON).drive == BaseMotion("left", 180.0)
    assert parse("back up a little", LEXICON).drive == BaseMotion("back")
    assert parse("تقدم مترين", LEXICON).drive == BaseMotion("forward", 2.0)


# -- parser sides of the dialogue bugs of issue 9 ------------------------------------------
def test_orange_circle_is_a_colour_and_a_shape_not_the_fruit():
    command = parse("what is this orange circle?", LEXICON)
    assert command.intent == Intent.WHAT
    assert (command.object.type, command.object.colour) == (None, "orange")
    assert command.object.word == "circle"  # the user's own words for the reply
    assert parse("bring the orange", LEXICON).object.type == "orange_fruit"
    assert parse("ابحث عن الدائرة الحمراء", LEXICON).object.word == "دائرة"


@pytest.mark.parametrize(
    ("text", "concept", "word"),
    [
        ("it's not an apple, it's a ball", "ball", "ball"),
        ("that is not a cup but a bottle", "bottle", "bottle"),
        ("it's not an apple, it's a tomato", None, "tomato"),
        ("هذه ليست تفاحة، إنها كرة", "ball", "كرة"),
        ("ليست تفاحة بل كرة", "ball", "كرة"),
    ],
)
def test_correction_is_a_no_with_the_right_name(text, concept, word):
    command = parse(text, LEXICON)
    assert command.intent == Intent.NO and command.answer == "no"
    assert (command.object.type, command.object.word) == (concept, word)


def test_it_is_a_can_keeps_the_can():
    command = parse("it is a can", LEXICON)
    assert (command.intent, command.object.type) == (Intent.TEACH, "can")


def test_warm_up_loads_the_noun_dictionary():
    from teachbot.language import english, warm_up

    warm_up()
    assert english.dictionary_noun("stapler") and not english.dictionary_noun("quickly")
