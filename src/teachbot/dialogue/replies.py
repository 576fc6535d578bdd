"""Bilingual reply templates and noun-phrase rendering (English, Modern Standard Arabic).

Templates are plain ``str.format`` strings keyed by a reply id; every id has
both languages (a test checks it). Arabic noun phrases put the adjective after
the noun and make the colour agree in gender: كرة حمراء (a feminine noun,
ending in taa marbuta) but مكعب أحمر.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

LANGUAGES = ("en", "ar")

TEMPLATES: dict[str, dict[str, str]] = {
    "greeting": {
        "en": "Hello! I can describe what I see, learn objects, find, bring, grip and "
        "remember places. Say 'cancel' at any time.",
        "ar": "مرحبا! أستطيع وصف ما أراه وتعلم الأشياء والبحث عنها وإحضارها وإمساكها وتذكر "
        "أماكنها. قل «إلغاء» في أي وقت.",
    },
    "nice_to_meet": {"en": "Nice to meet you, {name}.", "ar": "تشرفت بمعرفتك يا {name}."},
    "hello_again": {"en": "Hello! What shall I do?", "ar": "أهلا! ماذا تريد أن أفعل؟"},
    "welcome": {"en": "You are welcome.", "ar": "عفوا."},
    "know_objects": {
        "en": "I have learned {count}: {items}.",
        "ar": "تعلمت {count}: {items}.",
    },
    "next_to": {"en": "Next to {anchor} I see {other}.", "ar": "بجانب {anchor} {other}."},
    "next_to_nothing": {
        "en": "I see nothing next to {anchor}.",
        "ar": "لا أرى شيئا بجانب {anchor}.",
    },
    "know_nothing_yet": {
        "en": "I have not learned any object yet. Show me one and say 'this is a ...'.",
        "ar": "لم أتعلم أي شيء بعد. أرني شيئا وقل «هذا ...».",
    },
    "cancelled": {"en": "Okay, I stopped that.", "ar": "حسنا، توقفت عن ذلك."},
    "stopped": {"en": "Stopping.", "ar": "أتوقف الآن."},
    "nothing_to_cancel": {"en": "Okay.", "ar": "حسنا."},
    "timeout": {
        "en": "I waited a long time for your answer, so I stopped asking.",
        "ar": "انتظرت إجابتك طويلا، لذلك توقفت عن السؤال.",
    },
    "not_understood": {
        "en": "Sorry, I did not understand that. You can ask me to find, bring, grip, "
        "describe or learn something.",
        "ar": "عذرا، لم أفهم ذلك. يمكنك أن تطلب مني أن أبحث أو أحضر أو أمسك أو أصف أو أتعلم شيئا.",
    },
    "not_understood_part": {
        "en": "Sorry, I understood '{understood}' but not the rest.",
        "ar": "عذرا، فهمت «{understood}» ولم أفهم الباقي.",
    },
    "no_question": {
        "en": "I did not ask anything. What shall I do?",
        "ar": "لم أسأل عن شيء. ماذا تريد أن أفعل؟",
    },
    "internal_error": {
        "en": "Sorry, something went wrong inside me; nothing was changed. Please try again.",
        "ar": "عذرا، حدث خطأ داخلي ولم يتغير شيء. حاول مرة أخرى من فضلك.",
    },
    "memory_read_only": {
        "en": "My memory can only be read just now, so I could not keep that. I still know "
        "everything I was taught before.",
        "ar": "ذاكرتي للقراءة فقط الآن، فلم أستطع حفظ ذلك. ما زلت أعرف كل ما تعلمته من قبل.",
    },
    # describe
    "see_nothing": {"en": "I do not see any object.", "ar": "لا أرى أي شيء."},
    "see_objects": {"en": "I see {count}: {items}.", "ar": "أرى {count}: {items}."},
    # teach (seed 002)
    "ask_what_to_learn": {"en": "What should I learn?", "ar": "ماذا تريد أن أتعلم؟"},
    "confirm_name": {
        "en": "Did you say {this} is {phrase}?",
        "ar": "هل قلت إن {this} {phrase}؟",
    },
    "ask_name_again": {
        "en": "Sorry. Please tell me again what {it} is.",
        "ar": "عذرا. أخبرني مرة أخرى ما {it} من فضلك.",
    },
    "learned_object": {
        "en": "Thank you, I learned that {this} is {phrase}.",
        "ar": "شكرا، تعلمت أن {this} {phrase}.",
    },
    "learned_object_no_view": {
        "en": "Thank you, I learned the word for {phrase}, but I see nothing to look at.",
        "ar": "شكرا، تعلمت كلمة {phrase}، لكني لا أرى شيئا أنظر إليه.",
    },
    # classify
    "this_is": {"en": "{this} is {phrase}. Am I right?", "ar": "{this} {phrase}. هل أنا على صواب؟"},
    "this_is_unsure": {
        "en": "I think {this} is {phrase}, but I am not sure. Am I right?",
        "ar": "أظن أن {this} {phrase}، لكني لست متأكدا. هل أنا على صواب؟",
    },
    "glad_right": {
        "en": "Good, I will remember {it} better.",
        "ar": "جيد، سأتذكر{h} بشكل أفضل.",
    },
    "which_object": {
        "en": "I see several objects; I mean {phrase} {where}.",
        "ar": "أرى عدة أشياء؛ أقصد {phrase} {where}.",
    },
    # learning dialogue (seed 000)
    "unknown_object": {
        "en": "I do not know {this} {phrase}. What is {it}?",
        "ar": "لا أعرف {this} {phrase}. ما {it}؟",
    },
    "unknown_this_one": {
        "en": "I don't know this one; it looks like {phrase}. What is {it}? "
        "Tell me and I will learn {it}.",
        "ar": "لا أعرف هذا الشيء؛ يبدو مثل {phrase}. ما هو؟ أخبرني وسأتعلمه.",
    },
    "ask_type": {"en": "What is {it}?", "ar": "ما {it}؟"},
    "ask_category": {
        "en": "What kind of thing is {name}? For example a toy, a fruit or a container.",
        "ar": "ما نوع {name}؟ مثلا لعبة أو فاكهة أو وعاء.",
    },
    "ask_colour": {"en": "What colour is {name}?", "ar": "ما لون {name}؟"},
    "ask_shape": {"en": "What shape is {name}?", "ar": "ما شكل {name}؟"},
    "ask_use": {"en": "What is {name} used for?", "ar": "ما فائدة {name}؟"},
    "learned_concept": {
        "en": "Thank you, now I know {name}{details}.",
        "ar": "شكرا، الآن أعرف {name}{details}.",
    },
    "learning_given_up": {
        "en": "All right, I will not learn {it} now.",
        "ar": "حسنا، لن أتعلم{h} الآن.",
    },
    # a misspelt command
    "did_you_mean": {
        "en": "Did you mean \"{text}\"?",
        "ar": "هل تقصد «{text}»؟",
    },
    # new words
    "ask_word_meaning": {
        "en": "I do not know the word '{word}'. What does it mean?",
        "ar": "لا أعرف كلمة «{word}». ماذا تعني؟",
    },
    "learned_word": {
        "en": "Thank you, '{word}' means {meaning}.",
        "ar": "شكرا، «{word}» تعني {meaning}.",
    },
    # syntax errors
    "ask_missing_object": {
        "en": "What should I {verb}?",
        "ar": "ما الذي تريد أن {verb}؟",
    },
    "ask_missing_place": {"en": "Where should I put {it}?", "ar": "أين أضع{h}؟"},
    # find / fetch / grip
    "found": {"en": "{phrase} is {where}.", "ar": "{phrase} {where}."},
    "found_pointing": {
        "en": "{phrase} is {where}. I am pointing at {it}.",
        "ar": "{phrase} {where}. أنا أشير إلي{h}.",
    },
    "found_unsure": {
        "en": "I think {phrase} is {where}, but I am not sure.",
        "ar": "أظن أن {phrase} {where}، لكني لست متأكدا.",
    },
    "found_several": {
        "en": "I see {count} that could be {phrase}; the {first} is {where}.",
        "ar": "أرى {count} قد تكون {phrase}؛ {first} {where}.",
    },
    "not_sure": {
        "en": "I am not sure; I cannot see {phrase}.",
        "ar": "لست متأكدا؛ لا أرى {phrase}.",
    },
    "see_instead": {
        "en": "I see no {phrase}; there is {other}. Shall I {verb} {it}?",
        "ar": "لا أرى {phrase}؛ هناك {other}. هل {verb}؟",
    },
    "offer_declined": {"en": "All right, I will leave {it}.", "ar": "حسنا، سأترك{h}."},
    "fact_noted": {
        "en": "All right, I will remember that {phrase} is {value}.",
        "ar": "حسنا، سأتذكر أن {phrase} {value}.",
    },
    "fact_noted_seen": {
        "en": "All right, I will remember that {phrase} is {value}; to me {it} {looks} {seen}.",
        "ar": "حسنا، سأتذكر أن {phrase} {value}؛ أرا{h} {seen}.",
    },
    "fetched": {"en": "Here is {phrase}.", "ar": "تفضل، {phrase}."},
    "gripped": {"en": "I am holding {phrase}.", "ar": "أمسك {phrase} الآن."},
    "tracking": {"en": "I am following {phrase}.", "ar": "أتتبع {phrase}."},
    "looking": {"en": "I am looking at {phrase}.", "ar": "أنظر إلى {phrase}."},
    "released": {"en": "I let {it} go.", "ar": "تركت{h}."},
    "put_done": {"en": "I put {it} {where}.", "ar": "وضعت{h} {where}."},
    "motion_failed": {
        "en": "I found {phrase} but I could not {verb} {it}.",
        "ar": "وجدت {phrase} لكني لم أستطع أن {verb}.",
    },
    "motion_failed_plain": {"en": "I could not do that.", "ar": "لم أستطع فعل ذلك."},
    # where (seed 000 Fig. 16.e-f)
    "is_at": {"en": "{phrase} is {where}{how}.", "ar": "{phrase} {where}{how}."},
    "ask_where": {
        "en": "I do not know where {phrase} is. Where is {it}?",
        "ar": "لا أعرف أين {phrase}. أين {it}؟",
    },
    "ask_place_again": {
        "en": "Please tell me a place, for example 'in the kitchen'.",
        "ar": "أخبرني بمكان من فضلك، مثلا «في المطبخ».",
    },
    "contents": {"en": "{where}, I know of {items}.", "ar": "{where} أعرف: {items}."},
    "contents_none": {
        "en": "I do not know of anything {where}.",
        "ar": "لا أعرف شيئا {where}.",
    },
    "place_conflict": {"en": "That cannot be: {fact}.", "ar": "لا يمكن ذلك: {fact}."},
    "place_in_itself": {
        "en": "a place cannot be inside itself",
        "ar": "لا يكون المكان داخل نفسه",
    },
    "place_learned": {
        "en": "Thank you, I will remember that {phrase} is {where}.",
        "ar": "شكرا، سأتذكر أن {phrase} {where}.",
    },
    # what colour / knowledge questions
    "colour_is": {"en": "{phrase} is {colour}.", "ar": "لون {phrase} {colour}."},
    "colour_yes": {"en": "Yes, {phrase} is {colour}.", "ar": "نعم، لون {phrase} {colour}."},
    "colour_no": {"en": "No, {phrase} is {colour}.", "ar": "لا، لون {phrase} {colour}."},
    "colour_usually": {"en": "{name} is usually {colour}.", "ar": "{name} عادة {colour}."},
    "colour_unknown": {
        "en": "I do not know what colour {name} is.",
        "ar": "لا أعرف لون {name}.",
    },
    "shape_is": {"en": "{phrase} is {shape}.", "ar": "شكل {phrase} {shape}."},
    "shape_plain": {"en": "It is {shape}.", "ar": "شكل هذا الشيء {shape}."},
    "shape_unknown": {
        "en": "I cannot tell the shape of {name}.",
        "ar": "لا أستطيع أن أعرف شكل {name}.",
    },
    "use_is": {"en": "{phrase} is {use}.", "ar": "{phrase} {use}."},
    "use_unknown": {
        "en": "I do not know what {name} is used for.",
        "ar": "لا أعرف فائدة {name}.",
    },
    "kinds_known": {
        "en": "I know these kinds of {name}: {items}.",
        "ar": "أعرف هذه الأنواع من {name}: {items}.",
    },
    "kinds_none": {"en": "I do not know any {name} yet.", "ar": "لا أعرف أي {name} بعد."},
    "fact_learned": {
        "en": "Thank you, I will remember: {name} is {details}.",
        "ar": "شكرا، سأتذكر أن {name} {details}.",
    },
    "fact_conflict": {
        "en": "That cannot be: {category} is already a kind of {name}.",
        "ar": "لا يمكن ذلك: {category} نوع من {name} أصلا.",
    },
    "fact_known": {
        "en": "Yes, I know: {name} is {details}.",
        "ar": "نعم، أعرف أن {name} {details}.",
    },
    "is_a_yes": {"en": "Yes, {name} is {category}.", "ar": "نعم، {name} {category}."},
    "is_a_no": {
        "en": "No, as far as I know {name} is {not_} {category}.",
        "ar": "لا، على حد علمي {name} {not_} {category}.",
    },
    "know_concept": {"en": "{name} is {parents}{details}.", "ar": "{name} {parents}{details}."},
    # honest replies about actions (built from the ActionResult)
    "still_waiting": {
        "en": "Sorry, I did not understand that. I am still waiting for your answer "
        "(say 'cancel' to drop my question).",
        "ar": "عذرا، لم أفهم ذلك. ما زلت أنتظر إجابتك (قل «إلغاء» لترك سؤالي).",
    },
    "question_dropped": {"en": "(I drop my question.)", "ar": "(أترك سؤالي.)"},
    "imagined_point_at": {
        "en": "{phrase} is {where}. I would point at {it} (imagined scene).",
        "ar": "{phrase} {where}. كنت سأشير إلي{h} (مشهد متخيل).",
    },
    "imagined_bring": {
        "en": "I would bring {phrase} to you (imagined scene).",
        "ar": "كنت سأحضر {phrase} إليك (مشهد متخيل).",
    },
    "imagined_grip": {
        "en": "I would hold {phrase} now (imagined scene).",
        "ar": "كنت سأمسك {phrase} الآن (مشهد متخيل).",
    },
    "imagined_track": {
        "en": "I would follow {phrase} (imagined scene).",
        "ar": "كنت سأتتبع {phrase} (مشهد متخيل).",
    },
    "imagined_look": {
        "en": "I see {phrase}; I would point at {it} (imagined scene).",
        "ar": "أرى {phrase}، وكنت سأشير إلي{h} (مشهد متخيل).",
    },
    "imagined_release": {
        "en": "I would let {it} go (imagined scene).",
        "ar": "كنت سأترك{h} (مشهد متخيل).",
    },
    "imagined_put": {
        "en": "I would put {it} {where} (imagined scene).",
        "ar": "كنت سأضع{h} {where} (مشهد متخيل).",
    },
    "imagined_drive": {
        "en": "I would {where} (imagined scene).",
        "ar": "كنت س{where} (مشهد متخيل).",
    },
    "drove": {"en": "Done ({where}).", "ar": "تم ({where})."},
    "cause_cancelled": {
        "en": "I stopped, as you asked, before I could {verb} {it}.",
        "ar": "توقفت كما طلبت قبل أن {verb}.",
    },
    "cause_not_holding": {"en": "I am not holding anything.", "ar": "لا أمسك أي شيء."},
    "cause_unreachable": {
        "en": "I see {phrase} but I cannot reach {it}.",
        "ar": "أرى {phrase} لكني لا أستطيع الوصول إلي{h}.",
    },
    "cause_no_arm": {
        "en": "I have no arm here, so I cannot {verb} {it}.",
        "ar": "ليس لي ذراع هنا، فلا أستطيع أن {verb}.",
    },
    "cause_not_found": {
        "en": "I could not find {phrase} when I tried to {verb} {it}.",
        "ar": "لم أجد {phrase} عندما حاولت أن {verb}.",
    },
    "cause_dropped": {
        "en": "I tried to {verb} {phrase} but {it} slipped.",
        "ar": "حاولت أن {verb} ({phrase}) لكن{h} انزلق{t}.",
    },
    "cause_no_base": {
        "en": "I have no wheels here, so I cannot {where}.",
        "ar": "ليس لي عجلات هنا، فلا أستطيع أن {where}.",
    },
    "cause_bad_motion": {
        "en": "I cannot {where} in one go.",
        "ar": "لا أستطيع أن {where} مرة واحدة.",
    },
    "cause_unknown_place": {
        "en": "I do not know how to get {where}.",
        "ar": "لا أعرف كيف أصل {where}.",
    },
    "unknown_look": {
        "en": "I do not know what {phrase} {looks} like yet. What is it?",
        "ar": "لا أعرف بعد شكل {phrase}. ما {it}؟",
    },
    "in_view": {"en": "{phrase} is here, {where}.", "ar": "{phrase} هنا، {where}."},
}

POSITIONS = {
    "left": {"en": "on the left", "ar": "على اليسار"},
    "centre": {"en": "in the middle", "ar": "في الوسط"},
    "right": {"en": "on the right", "ar": "على اليمين"},
    "left_of": {"en": "to the left of {other}", "ar": "على يسار {other}"},
    "right_of": {"en": "to the right of {other}", "ar": "على يمين {other}"},
}

PLACE_PREPOSITIONS = {
    "room": {"en": "in the {name}", "ar": "في {name}"},
    "furniture": {"en": "on the {name}", "ar": "على {name}"},
    "spot": {"en": "at the {name}", "ar": "عند {name}"},
    "container": {"en": "in the {name}", "ar": "في {name}"},
}

#: Places one puts things *in* ("in the tray", not "at the tray").
CONTAINERS = frozenset(
    {
        "tray",
        "box",
        "basket",
        "bin",
        "drawer",
        "bag",
        "bowl",
        "cupboard",
        "fridge",
        "sink",
        "closet",
        "wardrobe",
    }
)

#: How the robot knows a place. "seen" only for what perception saw in this
#: session; a "seen" place from an earlier session is "seen_before".
HOW_KNOWN = {
    "seen": {"en": " (I saw {it} there)", "ar": " (رأيت{h} هناك)"},
    "seen_before": {"en": " (when I last saw {it})", "ar": " (عندما رأيت{h} آخر مرة)"},
    "told": {"en": " (you told me)", "ar": " (أخبرتني بذلك)"},
}

#: Arabic verbs carry their object pronoun ``{h}`` (ه / ها), filled by
#: :meth:`teachbot.dialogue.phrasing.Phrasing.verb`.
VERB_NAMES = {
    "find": {"en": "find", "ar": "أبحث عن{h}"},
    "bring": {"en": "bring", "ar": "أحضر{h}"},
    "fetch": {"en": "bring", "ar": "أحضر{h}"},
    "grip": {"en": "grip", "ar": "أمسك{h}"},
    "track": {"en": "track", "ar": "أتتبع{h}"},
    "look": {"en": "look at", "ar": "أنظر إلي{h}"},
    "put": {"en": "put", "ar": "أضع{h}"},
    "release": {"en": "let go of", "ar": "أترك{h}"},
    "learn": {"en": "learn", "ar": "أتعلم{h}"},
    "point": {"en": "point at", "ar": "أشير إلي{h}"},
    "point_at": {"en": "point at", "ar": "أشير إلي{h}"},
    "drive": {"en": "move", "ar": "أتحرك"},
}


def render(key: str, language: str, **fields: object) -> str:
    """Fill the template ``key`` in ``language`` ("en" or "ar").

    Raises
    ------
    ValueError
        For an unknown key or language.
    """
    if key not in TEMPLATES:
        raise ValueError(f"unknown reply {key!r}; known: {sorted(TEMPLATES)}")
    if language not in LANGUAGES:
        raise ValueError(f"reply language must be one of {LANGUAGES}, got {language!r}")
    text = TEMPLATES[key][language].format(**fields)
    return text[:1].upper() + text[1:] if language == "en" else text


#: (concept, language, form) -> word or None
Namer = Callable[[str, str, str | None], str | None]


def is_feminine_arabic(noun: str) -> bool:
    """Grammatical gender of an Arabic noun by its ending: taa marbuta (ة) or
    alif maqsura / hamza-alif (ى، اء) mark the feminine, as in كرة، دمية."""
    noun = noun.strip()
    return noun.endswith(("ة", "ى", "اء")) and len(noun) > 1


def noun_phrase(
    namer: Namer,
    language: str,
    *,
    type: str | None = None,
    colour: str | None = None,
    shape: str | None = None,
    article: bool = True,
    definite: bool = False,
) -> str:
    """ "a red ball" / "the red circle" / "كرة حمراء" for the given slots.

    The noun is the type's name, else the shape's, else "object"; unknown
    concepts are written as they are.
    """

    def name(concept: str | None, form: str | None = None) -> str | None:
        if concept is None:
            return None
        return namer(concept, language, form) or concept.replace("_", " ")

    noun = name(type) or name(shape) or ("object" if language == "en" else "شيء")
    if language == "en":
        # A type names the thing; its shape is left out ("a red ball", not "a red circle ball").
        words = [w for w in (name(colour), noun) if w]
        if words[-1] == words[0] and len(words) > 1:
            words = words[1:]
        text = " ".join(words)
        if definite:
            return f"the {text}"
        if article:
            return f"{'an' if text[:1] in 'aeiou' else 'a'} {text}"
        return text
    feminine = is_feminine_arabic(noun)
    colour_word = name(colour, "feminine" if feminine else "masculine") if colour else None
    text = " ".join(w for w in (noun, colour_word) if w)
    if definite:
        return " ".join("ال" + w if not w.startswith("ال") else w for w in text.split(" "))
    return text


def join_items(items: Sequence[str], language: str) -> str:
    """ "a, b and c" / "أ و ب و ج"."""
    items = list(items)
    if not items:
        return ""
    if len(items) == 1:
        return items[0]
    if language == "en":
        return ", ".join(items[:-1]) + " and " + items[-1]
    return " و".join(items)


def count_phrase(count: int, language: str) -> str:
    if language == "en":
        return "one object" if count == 1 else f"{count} objects"
    return "شيئا واحدا" if count == 1 else f"{count} أشياء"
