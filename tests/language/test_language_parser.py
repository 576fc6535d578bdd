"""parse(): imperatives, questions, teaching statements, answers, syntax problems."""

from __future__ import annotations

import pytest

from teachbot.language import Lexicon, parse
from teachbot.types import Command, Intent

VERBS_EN = {
    "look": "look at the red ball",
    "find": "find the red ball",
    "bring": "bring the red ball",
    "grip": "grip the red ball",
    "release": "release the red ball",
    "track": "track the red ball",
    "describe": "describe the red ball",
    "learn": "learn the red ball",
    "put": "put the red ball on the table",
    "stop": "stop",
}
VERBS_AR = {
    "look": "انظر إلى الكرة الحمراء",
    "find": "ابحث عن الكرة الحمراء",
    "bring": "أحضر الكرة الحمراء",
    "grip": "امسك الكرة الحمراء",
    "release": "اترك الكرة الحمراء",
    "track": "تتبع الكرة الحمراء",
    "describe": "صف الكرة الحمراء",
    "learn": "تعلم الكرة الحمراء",
    "put": "ضع الكرة الحمراء على الطاولة",
    "stop": "توقف",
}
POLITE_EN = ("{}", "please {}", "{}, please", "could you please {}", "can you {}?")
POLITE_AR = ("{}", "من فضلك {}", "{} من فضلك", "لو سمحت {}", "{} لو سمحت")


def _check_verb(command: Command, verb: str) -> None:
    assert command.intent == Intent(verb), command
    if verb != "stop":
        assert command.object.type == "ball" and command.object.colour == "red", command
    if verb == "put":
        assert command.target_place == "table"
    assert command.problem is None, command.problem
    assert command.unknown_words == []


@pytest.mark.parametrize("verb", sorted(VERBS_EN))
@pytest.mark.parametrize("frame", POLITE_EN)
def test_english_imperatives_with_and_without_please(verb, frame):
    command = parse(frame.format(VERBS_EN[verb]))
    assert command.language == "en"
    _check_verb(command, verb)


@pytest.mark.parametrize("verb", sorted(VERBS_AR))
@pytest.mark.parametrize("frame", POLITE_AR)
def test_arabic_imperatives_with_and_without_please(verb, frame):
    command = parse(frame.format(VERBS_AR[verb]))
    assert command.language == "ar"
    _check_verb(command, verb)


def test_arabic_diacritics_and_tatweel_do_not_matter():
    plain = parse("ابحث عن الكرة الحمراء")
    marked = parse("اِبْحَثْ عَنِ الكُـــرَةِ الحَمْرَاءِ")
    assert (marked.intent, marked.object) == (plain.intent, plain.object)


@pytest.mark.parametrize("text", ["find", "ابحث", "bring", "أحضر", "please grip", "تتبع"])
def test_verb_without_object_reports_missing_object(text):
    command = parse(text)
    assert command.intent in (Intent.FIND, Intent.BRING, Intent.GRIP, Intent.TRACK)
    assert command.problem is not None and "object" in command.problem.missing
    assert any(part.startswith("intent=") for part in command.problem.understood)


@pytest.mark.parametrize("text", ["put the ball", "ضع الكرة"])
def test_put_without_place_reports_missing_target(text):
    command = parse(text)
    assert command.intent == Intent.PUT and command.object.type == "ball"
    assert command.problem is not None and command.problem.missing == ["target_place"]


@pytest.mark.parametrize("text", ["bring it", "أحضرها", "grab that", "امسكه", "learn this"])
def test_deictic_object_is_not_missing(text):
    assert parse(text).problem is None


@pytest.mark.parametrize(
    ("text", "intent", "slots"),
    [
        ("where is the ball?", Intent.WHERE, {"type": "ball"}),
        ("where's the red cube", Intent.WHERE, {"type": "cube", "colour": "red"}),
        ("أين الكرة؟", Intent.WHERE, {"type": "ball"}),
        ("what is this?", Intent.WHAT, {}),
        ("ما هذا؟", Intent.WHAT, {}),
        ("ما هذه", Intent.WHAT, {}),
        ("what colour is the ball?", Intent.WHAT_COLOUR, {"type": "ball"}),
        ("what color is it", Intent.WHAT_COLOUR, {}),
        ("ما لون الكرة؟", Intent.WHAT_COLOUR, {"type": "ball"}),
        ("what do you see?", Intent.DESCRIBE, {}),
        ("ماذا ترى؟", Intent.DESCRIBE, {}),
        ("do you see the ball?", Intent.FIND, {"type": "ball"}),
        ("هل ترى الكرة؟", Intent.FIND, {"type": "ball"}),
        ("is an apple a fruit?", Intent.WHAT, {"type": "apple", "category": "fruit"}),
    ],
)
def test_questions(text, intent, slots):
    command = parse(text)
    assert command.intent == intent, command
    for name, value in slots.items():
        assert getattr(command.object, name) == value, command


@pytest.mark.parametrize(
    ("text", "intent", "slots"),
    [
        ("this is a red ball", Intent.TEACH, {"type": "ball", "colour": "red"}),
        ("هذه كرة حمراء", Intent.TEACH, {"type": "ball", "colour": "red"}),
        ("هذا مكعب أزرق", Intent.TEACH, {"type": "cube", "colour": "blue"}),
        ("the ball is red", Intent.TEACH, {"type": "ball", "colour": "red"}),
        ("الكرة حمراء", Intent.TEACH, {"type": "ball", "colour": "red"}),
        ("an apple is a fruit", Intent.TEACH, {"type": "apple", "category": "fruit"}),
        ("a ball is used for playing", Intent.TEACH, {"type": "ball", "function": "playing"}),
        ("الكرة تستخدم للعب", Intent.TEACH, {"type": "ball", "function": "playing"}),
        ("the ball is in the kitchen", Intent.TELL_PLACE, {"type": "ball", "place": "kitchen"}),
        ("الكرة في المطبخ", Intent.TELL_PLACE, {"type": "ball", "place": "kitchen"}),
        ("الكرة بالمطبخ", Intent.TELL_PLACE, {"type": "ball", "place": "kitchen"}),
        ("الكتاب في غرفة النوم", Intent.TELL_PLACE, {"type": "book", "place": "bedroom"}),
    ],
)
def test_teaching_statements(text, intent, slots):
    command = parse(text)
    assert command.intent == intent, command
    for name, value in slots.items():
        assert getattr(command.object, name) == value, command
    assert command.problem is None


def test_red_ball_noun_phrase_is_not_a_statement():
    # Definite adjective: "the red ball", an answer; indefinite: "the ball is red".
    assert parse("الكرة الحمراء").intent == Intent.ANSWER
    assert parse("الكرة حمراء").intent == Intent.TEACH


def test_teaching_a_new_word_keeps_the_name():
    command = parse("this is a zorb")
    assert command.intent == Intent.TEACH
    assert command.answer == "zorb" and command.unknown_words == ["zorb"]
    assert command.problem is None


@pytest.mark.parametrize(
    ("text", "intent", "answer"),
    [
        ("yes", Intent.YES, "yes"),
        ("نعم", Intent.YES, "yes"),
        ("no", Intent.NO, "no"),
        ("لا", Intent.NO, "no"),
        ("Ali", Intent.ANSWER, "Ali"),
        ("my name is Ali", Intent.ANSWER, "Ali"),
        ("اسمي علي", Intent.ANSWER, "علي"),
    ],
)
def test_answers(text, intent, answer):
    command = parse(text)
    assert command.intent == intent
    assert command.answer == answer


def test_correction_keeps_the_slots():
    command = parse("no, it is a cube")
    assert command.intent == Intent.NO and command.object.type == "cube"


@pytest.mark.parametrize(
    ("text", "slot", "value"),
    [
        ("red", "colour", "red"),
        ("حمراء", "colour", "red"),
        ("in the kitchen", "place", "kitchen"),
        ("للعب", "function", "playing"),
        ("a ball", "type", "ball"),
        ("round", "shape", "circle"),
    ],
)
def test_bare_answers_fill_slots(text, slot, value):
    command = parse(text)
    assert command.intent == Intent.ANSWER
    assert getattr(command.object, slot) == value


def test_unknown_word_in_a_command_is_a_problem():
    command = parse("find the zorb")
    assert command.intent == Intent.FIND
    assert command.unknown_words == ["zorb"]
    assert command.problem is not None and command.problem.unknown == ["zorb"]


def test_learned_word_makes_the_same_command_work():
    # Seed 000's test of learning: the same command, after learning, works.
    before = parse("find the zorb")
    lexicon = Lexicon(learned=[("zorb", "en", "ball")])
    after = parse("find the zorb", lexicon)
    assert before.problem is not None
    assert after.problem is None and after.object.type == "ball"
    arabic = Lexicon(learned=[("طابوقة", "ar", "block")])
    assert parse("أحضر الطابوقة", arabic).object.type == "block"


@pytest.mark.parametrize("text", ["", "   ", "?", "the the the", "is", "please please"])
def test_empty_or_meaningless_input_is_unknown_with_problem(text):
    command = parse(text)
    assert command.intent == Intent.UNKNOWN
    assert command.problem is not None and command.problem.missing == ["intent"]
    assert command.problem.message


def test_unknown_verb_is_unknown_intent_with_the_word_listed():
    command = parse("fnd the ball")
    assert command.intent == Intent.UNKNOWN
    assert command.problem is not None and "fnd" in command.problem.unknown
    assert command.object.type == "ball"  # still understood


def test_mixed_language_input():
    command = parse("find the كرة")
    assert command.language == "en"
    assert command.intent == Intent.FIND and command.object.type == "ball"
    command = parse("ابحث عن ball")
    assert command.language == "ar"
    assert command.intent == Intent.FIND and command.object.type == "ball"


def test_ambiguous_words_by_position():
    assert parse("bring the orange").object.type == "orange_fruit"
    orange_ball = parse("bring the orange ball").object
    assert (orange_ball.type, orange_ball.colour) == ("ball", "orange")
    assert parse("find the cube").object.type == "cube"
    assert parse("find the square").object.shape == "square"


def test_places_and_targets():
    command = parse("bring me the apple from the kitchen")
    assert command.object.place == "kitchen" and command.target_place is None
    command = parse("bring it to the table")
    assert command.target_place == "table"
    command = parse("ضعها في الصندوق")
    assert command.intent == Intent.PUT and command.target_place == "box"
    assert command.problem is None


def test_forced_language_and_bad_arguments():
    assert parse("123", language="ar").language == "ar"
    with pytest.raises(ValueError, match="str"):
        parse(b"find")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="str"):
        parse(None)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="language"):
        parse("find", language="fr")
    with pytest.raises(ValueError, match="Lexicon"):
        parse("find", lexicon={"ball": "ball"})  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("text", "verb"),
    [
        ("don't grab the ball", "grip"),
        ("do not drop it", "release"),
        ("never drop the cup", "release"),
        ("لا تمسك الكرة", "grip"),
        ("لا تتوقف", "stop"),
    ],
)
def test_negated_commands_are_not_acted_on(text, verb):
    command = parse(text)
    assert command.intent == Intent.UNKNOWN
    assert command.problem is not None
    assert command.problem.understood[:2] == [f"intent={verb}", "negated"]


@pytest.mark.parametrize(
    ("text", "intent"),
    [
        ("no, find the ball", Intent.FIND),
        ("لا، ابحث عن الكرة", Intent.FIND),
        ("yes, put it on the table", Intent.PUT),
    ],
)
def test_answer_word_then_command_is_the_command(text, intent):
    assert parse(text).intent == intent


def test_unknown_arabic_word_is_reported_without_its_article():
    command = parse("أحضر الزورب")
    assert command.unknown_words == ["زورب"]
    lexicon = Lexicon(learned=[(command.unknown_words[0], "ar", "ball")])
    for text in ("أحضر الزورب", "أحضر زورب", "ابحث بالزورب"):
        assert parse(text, lexicon).object.type == "ball", text


def test_ali_is_a_name_unless_a_noun_follows():
    assert parse("علي").answer == "علي"
    assert parse("علي").intent == Intent.ANSWER
    assert parse("ضع الكرة علي الطاولة").target_place == "table"


@pytest.mark.parametrize(
    ("text", "intent", "slots"),
    [
        ("is the ball in the kitchen?", Intent.WHERE, {"type": "ball", "place": "kitchen"}),
        ("هل الكرة في المطبخ؟", Intent.WHERE, {"type": "ball", "place": "kitchen"}),
        ("هل التفاح طعام؟", Intent.WHAT, {"type": "apple", "category": "food"}),
        ("what fruit do you know?", Intent.WHAT, {"type": "fruit"}),
        ("ما الفواكه التي تعرفها؟", Intent.WHAT, {"type": "fruit"}),
    ],
)
def test_knowledge_questions(text, intent, slots):
    command = parse(text)
    assert command.intent == intent
    for name, value in slots.items():
        assert getattr(command.object, name) == value
    assert command.problem is None


@pytest.mark.parametrize(
    ("text", "intent", "slots"),
    [
        ("look, this is a green apple", Intent.TEACH, {"type": "apple", "colour": "green"}),
        ("انظر، هذه تفاحة خضراء", Intent.TEACH, {"type": "apple", "colour": "green"}),
        ("look at this", Intent.LOOK, {}),
        ("do you remember where the book is?", Intent.WHERE, {"type": "book"}),
        ("remember this cup", Intent.LEARN, {"type": "cup"}),
        ("is the ball red?", Intent.WHAT_COLOUR, {"type": "ball", "colour": "red"}),
        ("هل الكرة حمراء؟", Intent.WHAT_COLOUR, {"type": "ball", "colour": "red"}),
        (
            "search the living room for the ball",
            Intent.FIND,
            {"type": "ball", "place": "living_room"},
        ),
        ("place it on top of the shelf", Intent.PUT, {}),
        ("لكي تلعب", Intent.ANSWER, {"function": "playing"}),
    ],
)
def test_discourse_markers_embedded_and_yes_no_questions(text, intent, slots):
    command = parse(text)
    assert command.intent == intent, command
    for name, value in slots.items():
        assert getattr(command.object, name) == value, command


@pytest.mark.parametrize("text", ["hmm", "umm", "امم"])
def test_fillers_alone_are_not_answers(text):
    assert parse(text).intent == Intent.UNKNOWN


def test_multi_word_preposition_gives_the_target():
    assert parse("place it on top of the shelf").target_place == "shelf"
    assert parse("put the cup next to the box").target_place == "box"


@pytest.mark.parametrize(
    "text",
    ["put the ball from the kitchen on the table", "انقل الكرة من المطبخ إلى الطاولة"],
)
def test_put_from_a_place_onto_another(text):
    command = parse(text)
    assert command.intent == Intent.PUT
    assert (command.object.place, command.target_place) == ("kitchen", "table")


@pytest.mark.parametrize(
    ("text", "intent", "slots", "target"),
    [
        ("i want the blue bottle", Intent.BRING, {"type": "bottle", "colour": "blue"}, None),
        ("أريد الزجاجة الزرقاء", Intent.BRING, {"type": "bottle", "colour": "blue"}, None),
        ("point at the yellow cube", Intent.LOOK, {"type": "cube"}, None),
        ("أسقط التفاحة في الصندوق", Intent.RELEASE, {"type": "apple"}, "box"),
        ("learn this object as a cup", Intent.LEARN, {"type": "cup"}, None),
        ("تعلم هذا الشيء على أنه كوب", Intent.LEARN, {"type": "cup"}, None),
        ("أين أجد كوبا؟", Intent.WHERE, {"type": "cup"}, None),
    ],
)
def test_wishes_pointing_drop_targets_and_as(text, intent, slots, target):
    command = parse(text)
    assert command.intent == intent, command
    for name, value in slots.items():
        assert getattr(command.object, name) == value, command
    assert command.target_place == target
    assert command.problem is None, command.problem


@pytest.mark.parametrize(
    ("text", "intent"),
    [
        ("you will find the ball in the living room", Intent.TELL_PLACE),
        ("can you find the ball in the kitchen", Intent.FIND),
        ("الزجاجة فارغة", Intent.TEACH),
        ("أخبرني بلونه", Intent.WHAT_COLOUR),
        ("forget about it", Intent.CANCEL),
    ],
)
def test_statements_and_requests_without_a_head_verb(text, intent):
    assert parse(text).intent == intent


def test_unknown_predicate_is_the_new_word():
    command = parse("الزجاجة فارغة")
    assert command.object.type == "bottle" and command.answer == "فارغة"
