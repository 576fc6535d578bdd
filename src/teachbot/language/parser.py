"""Utterance -> :class:`teachbot.types.Command`, for English and Arabic.

The grammar is small and shared by both languages: each token is tagged
either with a function role (determiner, demonstrative, copula, preposition,
politeness, ...) or with its lexicon senses (verb, question word, colour,
type, place, ...). Then, first match wins:

1. a negated command ("don't grab it", لا تمسك الكرة) is never acted on:
   ``Intent.UNKNOWN`` with the verb in ``problem.understood``;
2. cancel words;
3. a leading yes / no (the rest still fills slots: "no, it is a cube"),
   unless a command follows ("no, find the ball"); verdicts ("that's
   correct", هذا صحيح); names ("my name is Ali", اسمي علي);
4. an imperative verb heading the utterance (seed 000 §2B imperative syntax,
   also after "please", "can you", "من فضلك", "هل يمكنك أن"; a leading "look,"
   / "انظر،" before a statement only draws attention);
5. questions: where (أين), what colour (ما لون), what (ما / ماذا), "what do
   you see" (describe), "do you see X" / هل ترى (find), "do you remember
   where ..." (where);
6. an imperative verb anywhere (free word order: "the red ball, find it");
7. yes / no questions: "is an apple a fruit?" (what + category), "is the
   ball in the kitchen?" (where), "is the ball red?" (what colour);
8. statements: "this is a red ball" / هذه كرة حمراء (teach), "the ball is in
   the kitchen" / الكرة في المطبخ (tell place), "a ball is used for playing" /
   الكرة تستخدم للعب (teach, function), "the ball is red" / الكرة حمراء (teach),
   "a gizmo is a kind of toy" / الزورب نوع من الألعاب (teach, category);
9. a bare phrase: an answer ("red", "in the kitchen", "Ali").

Anything else is ``Intent.UNKNOWN`` with a :class:`~teachbot.types.SyntaxProblem`.

Before these rules, two whole-utterance forms (issue 9 section 7):

* base motion: "turn left", "turn right 90 degrees", "move forward 20
  centimetres", "go back", لف يسارا، تقدم، ارجع -> ``Intent.DRIVE`` with
  ``Command.drive = BaseMotion(direction, amount)`` (metres / degrees;
  :mod:`teachbot.language.motion`);
* sequences: "move to the living room and grab the fork", اذهب إلى المطبخ وامسك
  الشوكة, "find the ball, then bring it" -> the first command with the next one
  in ``Command.then`` (``Command.steps()`` lists them). Going to a place is
  ``Intent.DRIVE`` with ``target_place`` set and ``drive`` None (the skill
  drives there); "go to the kitchen" alone is the same one-step command.

* corrections: "it's not an apple, it's a tomato", "that is not a cup but a
  bottle", ليست تفاحة بل كرة -> ``Intent.NO`` with the right name in ``object``
  (as "no, it is a ball").

A colour word before a noun or a shape is the colour ("the orange circle":
colour orange, word "circle"; "the orange" alone is the fruit).

Verbs read by what follows them: "take / grab X to PLACE" (خذ ... إلى) is
bring with ``target_place``; "leave / put / hang X in PLACE" (اترك / ضع / علق)
is put; "leave it" alone is release. An aside before a comma ("I'm cold,
bring me my jumper", أشعر بالبرد، أحضر لي ...) does not count; the object may
stand before the command ("I need my glasses, find them").

Open vocabulary (issue 9 section 6). ``object.word`` is always the user's own
head noun of the object (English: the last noun of the phrase, "my tv
remote" -> "remote"; Arabic: the first, as written without the article,
attached preposition or possessive, نظارتي -> نظارة), also when ``type`` is
a concept ("my mug": word "mug", type "cup"). A word with no concept is:

* a *known noun* when the household noun list of the vocabulary has it or,
  in English, lemminflect's dictionary (shipped in its wheel) lists it as a
  noun. In a command or question it is the object (``type`` None, ``word``
  set) or, after a preposition, the place (``target_place`` / ``place`` is
  the word itself: "put the keys in the garage" -> "garage"), and it is
  *not* in ``unknown_words``: it needs no meaning, only a look;
* otherwise an *unknown word*: it stays in ``unknown_words`` (and in
  ``problem``) even when it is the head noun, so ``object.word`` equal to an
  entry of ``unknown_words`` marks an unknown head noun ("find the zorb").

In naming statements and answers ("this is a phone") every word without a
concept stays in ``unknown_words``: it is a new name to learn.

Place statements: a place word as the subject ("the table is in the kitchen")
is ``object.type``; a second place holds the first ("on the table in the
kitchen": ``object.place`` table, ``target_place`` kitchen). A new word said to
be a kind or to have a use ("a gizmo is a toy") stays in ``unknown_words`` and
also names ``object.type``, so the dialogue can store the fact at once.
The object slots are filled from the words that are not the intent's own:
colour, shape, size and type words, and places after a preposition (in, on,
في, على, or an attached ب / ل). Slot values are concept ids of the lexicon.
"""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass, field

from teachbot.language import arabic, english
from teachbot.language.detect import detect_language, token_language
from teachbot.language.lexicon import Lexicon, Sense
from teachbot.language.motion import MOVE_VERBS, base_motion
from teachbot.types import Command, Intent, ObjectDescription, SyntaxProblem

MAX_TOKENS = 300
"""Only the first this many words are analysed: commands are short, and it
keeps a pasted novel from costing seconds. The full text stays in ``Command.text``."""

_TOKEN = re.compile(r"[^\W_]+(?:['\u2019][^\W_]+)*['\u2019]?")
_QUESTION_MARKS = ("?", "\u061f")

VERB_INTENTS = {
    "look": Intent.LOOK,
    "find": Intent.FIND,
    "bring": Intent.BRING,
    "grip": Intent.GRIP,
    "release": Intent.RELEASE,
    "track": Intent.TRACK,
    "describe": Intent.DESCRIBE,
    "learn": Intent.LEARN,
    "put": Intent.PUT,
    "stop": Intent.STOP,
    "cancel": Intent.CANCEL,
}
NEEDS_OBJECT = frozenset({Intent.FIND, Intent.BRING, Intent.GRIP, Intent.TRACK, Intent.PUT})
NEEDS_TARGET = frozenset({Intent.PUT})
# Intents whose unknown words are new names to learn, not a failure to understand.
NAMING_INTENTS = frozenset({Intent.TEACH, Intent.TELL_PLACE, Intent.ANSWER, Intent.YES, Intent.NO})
_SLOT_KINDS = frozenset({"colour", "shape", "type", "place", "size", "function", "category"})
_NOUN_KINDS = ("type", "category", "place")
_ADJECTIVE_KINDS = frozenset({"colour", "shape", "size"})
# Categories too general to name the object ("the red thing", مكانك "your place").
_GENERIC = frozenset({"thing", "place", "room", "furniture"})

# Function roles.
DET, DEM, PRON, COP, LOC, GOAL, SRC, USED, FOR, AUX, NEG, SEE, POLITE, NAME_INTRO, KIND = (
    "det", "dem", "pron", "cop", "loc", "goal", "src", "used", "for", "aux", "neg", "see",
    "polite", "name_intro", "kind",
)  # fmt: skip

_EN_ROLES: dict[str, str] = {}
for _role, _words in (
    (AUX, english.AUXILIARIES),
    (NEG, english.NEGATIONS),
    (DET, english.DETERMINERS),
    (DEM, english.DEMONSTRATIVES),
    (PRON, english.PRONOUNS),
    (COP, english.COPULAS),
    (LOC, english.LOCATIVE_PREPOSITIONS),
    (GOAL, english.GOAL_PREPOSITIONS),
    (SRC, english.SOURCE_PREPOSITIONS),
    (USED, english.USED_FOR),
    (FOR, english.FOR),
    (SEE, english.SEE_WORDS),
    (AUX, english.FILLERS),
):
    _EN_ROLES.update(dict.fromkeys(_words, _role))
_EN_ROLES.update(
    dict.fromkeys(
        ("scene", "surroundings", "around", "front", "everything", "tell", "say", "know", "new"),
        AUX,
    )
)

_AR_ROLES: dict[str, str] = {}
for _role, _words in (
    (AUX, arabic.AUXILIARIES),
    (NEG, arabic.NEGATIONS),
    (DET, arabic.DETERMINERS),
    (DEM, arabic.DEMONSTRATIVES),
    (PRON, arabic.PRONOUNS),
    (COP, arabic.COPULAS),
    (LOC, arabic.LOCATIVE_PREPOSITIONS),
    (GOAL, arabic.GOAL_PREPOSITIONS),
    (SRC, arabic.SOURCE_PREPOSITIONS),
    (USED, arabic.USED_FOR),
    (SEE, arabic.SEE_WORDS),
    (FOR, arabic.FOR_WORDS),
    (AUX, arabic.FILLERS),
):
    _AR_ROLES.update(dict.fromkeys(_words, _role))
_AR_ROLES.update(
    dict.fromkeys((arabic.normalise(w) for w in ("المشهد", "مشهد", "امامك", "أمامك", "حولك")), AUX)
)

_EN_POLITE = english.POLITE_PHRASES
_AR_POLITE = arabic.POLITE_PHRASES
_EN_NAME_INTRO = english.NAME_INTRODUCERS
_AR_NAME_INTRO = arabic.NAME_INTRODUCERS
_EN_PREP_PHRASES = tuple((role, (phrase,)) for phrase, role in english.PREPOSITION_PHRASES)
_AR_PREP_PHRASES = tuple((role, (phrase,)) for phrase, role in arabic.PREPOSITION_PHRASES)
# "a kind of" / نوع من: works like a copula before the kind ("a gizmo is a kind of
# toy", الزورب نوع من الألعاب), so that من is not read as "from" a place.
_EN_KIND_PHRASES = (
    (KIND, tuple((k, "of") for k in ("kind", "kinds", "type", "types", "sort", "sorts"))),
)
_AR_KIND_PHRASES = (
    (
        KIND,
        tuple(
            tuple(arabic.normalise(w) for w in p.split())
            for p in ("نوع من أنواع", "من أنواع", "نوع من", "من نوع")
        ),
    ),
)


@dataclass
class Token:
    """One word of an utterance after tagging.

    Attributes
    ----------
    surface : str
        The word as written (diacritics and tatweel removed).
    word : str
        Normalised form.
    lang : {"en", "ar"}
        Language of the token's own script.
    senses : tuple of Sense
        Lexicon meanings, empty for function words and unknown words.
    role : str or None
        Function role ("det", "loc", "polite", ...), None for content words.
    preposition : str
        An Arabic preposition attached to the word ("ب", "ل").
    article : bool
        Whether it carried the article ال.
    pronoun : bool
        Whether it carried an object pronoun (أحضرها).
    span : int
        How many written words the token covers (phrases: "living room").
    comma : bool
        Whether a comma follows the token.
    """

    surface: str
    word: str
    lang: str
    senses: tuple[Sense, ...] = ()
    role: str | None = None
    preposition: str = ""
    article: bool = False
    pronoun: bool = False
    span: int = 1
    comma: bool = False
    base: str = ""
    noun: bool = False

    def sense(self, *kinds: str) -> Sense | None:
        """The first sense of one of ``kinds``, or None."""
        return next((s for s in self.senses if s.kind in kinds), None)

    @property
    def unknown(self) -> bool:
        return not self.senses and self.role is None

    @property
    def has_slot(self) -> bool:
        return any(s.kind in _SLOT_KINDS for s in self.senses)


def _clean(text: str) -> str:
    """Compose, drop Arabic diacritics and tatweel, keep case (for answers)."""
    text = unicodedata.normalize("NFKC", text)
    return arabic.araby.strip_tatweel(arabic.araby.strip_tashkeel(text))


def _raw_words(text: str, default_lang: str) -> tuple[list[tuple[str, str, str]], set[int]]:
    """``(surface, normalised, lang)`` per written word, contractions expanded,
    and the indices of the words a comma follows ("look, this is ...")."""
    out: list[tuple[str, str, str]] = []
    commas: set[int] = set()
    for match in _TOKEN.finditer(text):
        surface = match.group(0)
        lang = token_language(surface) or default_lang
        if lang == "ar":
            out.append((surface, arabic.normalise(surface), "ar"))
        else:
            parts = english.expand(english.normalise(surface))
            if len(parts) == 1:
                out.append((surface.strip("'\u2019"), parts[0], "en"))
            else:
                out.extend((part, part, "en") for part in parts)
        if text[match.end() : match.end() + 2].lstrip()[:1] in (",", "\u060c"):
            commas.add(len(out) - 1)
        if len(out) >= MAX_TOKENS:
            break
    return out[:MAX_TOKENS], commas


def _match_phrase(words: list[tuple[str, str, str]], i: int, phrase: tuple[str, ...]) -> bool:
    if i + len(phrase) > len(words):
        return False
    for k, expected in enumerate(phrase):
        _surface, word, lang = words[i + k]
        if word == expected:
            continue
        # Arabic phrase words may carry the article or a clitic in the utterance.
        if lang == "ar" and any(s.base == expected for s in arabic.candidate_splits(word)):
            continue
        return False
    return True


def tokenize(text: str, lexicon: Lexicon, *, default_lang: str = "en") -> list[Token]:
    """Split and tag an utterance (see :class:`Token`).

    Multi-word forms are matched longest first: politeness phrases, name
    introducers ("my name is", اسمي) and the lexicon's phrases ("look for",
    "living room", "غرفة النوم").
    """
    words, commas = _raw_words(_clean(text), default_lang)
    tokens: list[Token] = []
    i = 0
    while i < len(words):
        surface, word, lang = words[i]
        polite = _EN_POLITE if lang == "en" else _AR_POLITE
        intro = _EN_NAME_INTRO if lang == "en" else _AR_NAME_INTRO
        matched = False
        preps = _EN_PREP_PHRASES if lang == "en" else _AR_PREP_PHRASES
        kinds = _EN_KIND_PHRASES if lang == "en" else _AR_KIND_PHRASES
        for role, phrases in ((POLITE, polite), (NAME_INTRO, intro), *kinds, *preps):
            for phrase in phrases:
                if _match_phrase(words, i, phrase):
                    joined = " ".join(w[0] for w in words[i : i + len(phrase)])
                    tokens.append(
                        Token(joined, " ".join(phrase), lang, role=role, span=len(phrase))
                    )
                    i += len(phrase)
                    matched = True
                    break
            if matched:
                break
        if matched:
            continue
        candidates = lexicon.phrases_starting(word, lang)
        if lang == "ar" and not candidates:
            for split in arabic.candidate_splits(word)[1:]:
                candidates = lexicon.phrases_starting(split.base, lang)
                if candidates:
                    break
        for phrase, _sense in candidates:
            if _match_phrase(words, i, phrase):
                senses = tuple(s for p, s in candidates if p == phrase)
                joined = " ".join(w[0] for w in words[i : i + len(phrase)])
                prep = ""
                if lang == "ar":
                    first = next(
                        (s for s in arabic.candidate_splits(word) if s.base == phrase[0]), None
                    )
                    prep = first.preposition if first else ""
                tokens.append(
                    Token(
                        joined, " ".join(phrase), lang, senses, preposition=prep, span=len(phrase)
                    )
                )
                i += len(phrase)
                matched = True
                break
        if matched:
            continue
        tokens.append(_tag_word(surface, word, lang, lexicon))
        i += 1
    last = -1
    for tok in tokens:
        last += tok.span
        tok.comma = last in commas
        if tok.unknown:
            tok.noun = lexicon.is_noun(tok.word, tok.lang)
            if tok.lang == "ar" and not tok.preposition:
                # بالمرآب، للمرآب: an unknown noun in a prepositional phrase. Only the
                # sure prefix forms: بطانية is not ب + طانية.
                if tok.word.startswith(("بال", "وبال")):
                    tok.preposition = "ب"
                elif tok.word.startswith(("لل", "ولل")) and len(tok.word) > 4:
                    tok.preposition = "ل"
    for k in range(1, len(tokens)):
        tok = tokens[k]
        # "the watch", "my set": after a determiner a verb form is the noun.
        if (
            tokens[k - 1].role == DET
            and tok.lang == "en"
            and tok.senses
            and all(s.kind == "verb" for s in tok.senses)
            and lexicon.is_noun(tok.word, "en")
        ):
            tokens[k] = Token(
                tok.surface, tok.word, "en", span=tok.span, comma=tok.comma, noun=True
            )
        elif tok.lang == "en" and tok.role == AUX and _opens_noun(tokens[k - 1]):
            # "the can": a function-word form that names a thing after a determiner.
            nouns = tuple(s for s in lexicon.lookup(tok.word, "en") if s.kind == "type")
            if nouns:
                tokens[k] = Token(
                    tok.surface, tok.word, "en", nouns, span=tok.span, comma=tok.comma
                )
    # "علي" is the name Ali, or "على" (on) typed with a dotted yeh: a
    # preposition only when a noun follows it.
    for k, tok in enumerate(tokens):
        if tok.lang == "ar" and tok.word == _ALI and tok.role == LOC:
            nxt = tokens[k + 1] if k + 1 < len(tokens) else None
            if nxt is None or not (nxt.article or _is_noun(nxt)):
                tokens[k] = Token(tok.surface, tok.word, "ar")
    return tokens


def _opens_noun(prev: Token) -> bool:
    """Whether a noun may follow: a determiner or an adjective ("the red can")."""
    if prev.role == DET:
        return True
    return prev.role is None and prev.sense(*_ADJECTIVE_KINDS) is not None


def _tag_word(surface: str, word: str, lang: str, lexicon: Lexicon) -> Token:
    roles = _EN_ROLES if lang == "en" else _AR_ROLES
    if word.isdigit():
        return Token(surface, word, lang, role=AUX)
    # A learned word beats a function word of the same form; otherwise
    # closed-class words are read before the lexicon (so في is never ف + ي).
    analysis = lexicon.analyse(word, lang)
    learned = tuple(s for s in analysis.senses if s.how == "learned")
    if learned:
        return Token(
            surface,
            word,
            lang,
            learned,
            None,
            analysis.preposition,
            analysis.article,
            analysis.pronoun,
        )
    if word in roles:
        return Token(surface, word, lang, role=roles[word])
    if lang == "ar" and not analysis.senses:
        # Function words with clitics: "وهذه", "فهل", "وفي".
        for split in arabic.candidate_splits(word)[1:]:
            if split.base in roles and not split.suffix:
                return Token(surface, word, lang, role=roles[split.base])
    if lang == "ar" and not analysis.senses:
        # A preposition with an attached pronoun is "it": ابحث عنها (look for it).
        for split in arabic.candidate_splits(word)[1:]:
            if split.base in _AR_PRONOUN_HOSTS and split.pronoun and not split.preposition:
                return Token(surface, word, lang, role=PRON, pronoun=True)
    return Token(
        surface,
        word,
        lang,
        analysis.senses,
        None,
        analysis.preposition,
        analysis.article,
        analysis.pronoun,
        base=analysis.base,
    )


_AR_PRONOUN_HOSTS = frozenset(
    arabic.normalise(w) for w in ("عن", "الى", "في", "على", "ل", "من", "مع")
)


@dataclass
class _Slots:
    obj: ObjectDescription = field(default_factory=ObjectDescription)
    target_place: str | None = None
    deictic: bool = False
    unknown: list[str] = field(default_factory=list)
    unknown_surface: list[str] = field(default_factory=list)
    content_surface: list[str] = field(default_factory=list)


def _unknown_form(tok: Token) -> str:
    """How an unknown word is reported: English lower case; Arabic as written
    (diacritics removed) without a leading article, so the dialogue can store
    the bare word ("الزورب" -> "زورب") and later read it with any clitics."""
    if tok.lang != "ar":
        return tok.word
    for prefix in ("وال", "فال", "بال", "كال", "لل", "ال"):
        rest = len(tok.word) - len(prefix)
        if tok.word.startswith(prefix) and rest >= 2:
            if len(tok.surface) == len(tok.word):
                return tok.surface[len(prefix) :]
            return tok.word[len(prefix) :]
    return tok.surface if len(tok.surface) == len(tok.word) else tok.word


def _drop_discourse_markers(tokens: list[Token]) -> None:
    """ "look, this is a green apple" / انظر، هذه تفاحة: the verb before the comma
    only draws attention; the statement after it is what is said."""
    content = _content(tokens)
    if len(content) < 2:
        return
    first, second = tokens[content[0]], tokens[content[1]]
    verb = first.sense("verb")
    if first.comma and verb is not None and verb.concept in _DISCOURSE_VERBS:
        if second.role in (DEM, PRON):
            tokens[content[0]] = Token(first.surface, first.word, first.lang, role=AUX)


def _drop_first_person_aside(tokens: list[Token]) -> None:
    """ "I'm freezing, could you bring me my sweater": a clause about oneself
    before a comma, with a command after it. Its verbs ("freezing" is a form of
    freeze = stop) are not the command; its nouns stay ("I need my glasses,
    find them")."""
    comma = next((i for i, t in enumerate(tokens) if t.comma), None)
    if comma is None or _command_verb_at(tokens, comma + 1) is None:
        return
    first = tokens[0]
    if not (first.word in _SUBJECTS or first.role == NAME_INTRO):
        return
    for i in range(comma + 1):
        tok = tokens[i]
        if tok.sense("verb") and not tok.has_slot:
            tokens[i] = Token(tok.surface, tok.word, tok.lang, role=AUX, comma=tok.comma)


def _negated_verb(tokens: list[Token], content: list[int]) -> tuple[int, int] | None:
    """``(negation index, verb index)`` of a negated command, else None.

    "don't grab the ball", "never drop it", "لا تمسك الكرة" (لا + a present-tense
    verb is the Arabic negative imperative). The robot must not act on these.
    """
    if len(content) < 2:
        return None
    neg, nxt = tokens[content[0]], tokens[content[1]]
    verb = nxt.sense("verb")
    if verb is None or verb.concept not in VERB_INTENTS:
        return None
    if neg.lang == "en" and any(t.word in _SUBJECTS for t in tokens[: content[0]]):
        return None  # "I can't find my keys": a statement, not "do not find"
    if neg.lang == "en" and (neg.role == NEG or neg.word == "never"):
        return content[0], content[1]
    if neg.lang == "ar" and neg.word in _AR_NEG_IMPERATIVE and nxt.word[:1] in ("ت", "ي"):
        return content[0], content[1]
    return None


_AR_NEG_IMPERATIVE = frozenset({arabic.normalise("لا")})
# Subject pronouns: the word after one is a verb ("I lost my keys", "you call this").
_SUBJECTS = frozenset({"i", "you", "we", "they"})
_ALI = arabic.normalise("علي")
_REMEMBER = frozenset({"remember", "recall", arabic.normalise("تتذكر"), arabic.normalise("تذكر")})
_DISCOURSE_VERBS = frozenset({"look", "learn"})
_WANT = frozenset(
    {
        "want", "need", "like", "have",  # "I'd like my ...", "can I have the ..."
        *(arabic.normalise(w) for w in ("أريد", "أحتاج", "نريد", "نحتاج", "أود", "بدي")),
    }
)  # fmt: skip


def _arabic_nounish(tok: Token) -> bool:
    """An unknown Arabic word with a noun's marks: the article or a possessive
    ending (السوار, سواري); verbs take neither."""
    return (
        tok.lang == "ar"
        and tok.unknown
        and (tok.word.startswith("ال") or (len(tok.word) >= 4 and tok.word.endswith("ي")))
    )


def _is_noun(tok: Token) -> bool:
    return tok.sense(*_NOUN_KINDS) is not None


def _choose_object_sense(tokens: list[Token], i: int) -> Sense | None:
    """Pick the sense of a content word used inside a noun phrase.

    A word that is both a type and a shape or colour ("cube", "box",
    "orange") is the type when it heads the phrase, i.e. when no noun
    follows it in English (Arabic adjectives follow the noun, so there the
    first such word is the head).
    """
    tok = tokens[i]
    noun = tok.sense(*_NOUN_KINDS)
    adjective = tok.sense(*_ADJECTIVE_KINDS)
    if noun and adjective:
        if tok.lang == "en":
            nxt = next((t for t in tokens[i + 1 :] if t.role not in (DET,)), None)
            # "the orange circle", "the orange phone": a colour before a noun or shape.
            if nxt is not None and (
                nxt.noun or (nxt.senses and (_is_noun(nxt) or nxt.sense("shape")))
            ):
                return adjective
        return noun
    return noun or adjective or tok.sense("function")


def _fill_slots(
    tokens: list[Token], intent: Intent, skip: set[int], *, lexicon: Lexicon | None = None
) -> _Slots:
    """Fill the object description and target place from the non-intent words."""
    slots = _Slots()
    obj = slots.obj
    pp: str | None = None  # "loc", "goal", "src", "for" while inside a prepositional phrase
    after_pp_noun = False  # Arabic adjectives after a PP noun belong to it
    after_pp_article = True  # whether that PP noun carried ال (else an idafa may follow)
    after_copula = False
    chained = intent in _PLACE_CHAIN_INTENTS
    subject_places: list[str] = []  # place words outside any PP ("the table is ...")
    pp_places: list[str] = []  # places after a preposition, in order of mention
    modifier_place: str | None = None  # "on the kitchen table": the kitchen
    subject_unknown: list[int] = []  # unknown words before the first noun ("a gizmo is ...")
    type_at: int | None = None  # index of the word that gave obj.type
    consumed: set[int] = set()  # words read into an open-vocabulary place phrase
    for i, tok in enumerate(tokens):
        if i in consumed:
            continue
        if i in skip:
            if tok.pronoun:
                slots.deictic = True  # أحضرها: bring it
            if tok.role == COP:
                after_copula = True  # "is an apple a fruit?"
            pp = None
            continue
        if tok.role is not None:
            after_pp_noun = False
            if tok.role in (LOC, GOAL, SRC, FOR):
                pp = tok.role
            elif tok.role in (DEM, PRON):
                if pp is None:
                    slots.deictic = True
            elif tok.role in (COP, KIND):
                after_copula = True
            continue
        if tok.unknown:
            slots.unknown.append(_unknown_form(tok))
            slots.unknown_surface.append(tok.surface)
            place_pp = pp if pp in (LOC, GOAL, SRC) else None
            if tok.lang == "ar" and tok.preposition == "ل":
                place_pp = GOAL
            elif tok.lang == "ar" and tok.preposition == "ب" and tok.noun:
                # ب is "in" or "with": بالكاميرا (with the camera), بالضبط (exactly)
                # are no places; only a known noun is taken as one.
                place_pp = LOC
            # A place fact names an unknown place only with a known noun ("the keys
            # are in the garage"); "in the zorb" leaves the word to be asked about.
            open_place = place_pp is not None and intent in _OPEN_PLACE_INTENTS
            word, end = (
                _place_phrase(tokens, i)
                if open_place and (tok.noun or not chained)
                else (None, i + 1)
            )
            if word is not None:
                # Open vocabulary: an unknown noun after a preposition is the place.
                for j in range(i + 1, end):
                    consumed.add(j)
                    if tokens[j].unknown:
                        slots.unknown.append(_unknown_form(tokens[j]))
                        slots.unknown_surface.append(tokens[j].surface)
                _set_place(slots, intent, place_pp, word, chained, pp_places)
                pp = None
                after_pp_noun, after_pp_article = True, tok.article or tok.lang != "ar"
                continue
            if pp is None and obj.type is None:
                subject_unknown.append(i)
            if pp is not None and pp != FOR:
                pp = None
            continue
        if tok.sense("verb") and not tok.has_slot:
            pp = None  # "I want you to find ...": the "to" was not a goal
            continue
        if tok.pronoun and pp is None:
            slots.deictic = True
        if not tok.has_slot:
            continue
        slots.content_surface.append(tok.surface)
        local_pp = pp
        if tok.preposition:
            local_pp = {"ب": LOC, "ل": GOAL, "ك": None}.get(tok.preposition)
            if tok.preposition == "ب" and i - 1 in skip and tok.sense("place") is None:
                local_pp = None  # أمسك بالصندوق: the verb's object, not a place
            if tok.preposition == "ل" and tok.sense("function"):
                local_pp = FOR
        if after_pp_noun and tok.lang == "ar" and not _is_noun(tok) and not tok.preposition:
            continue  # "على الطاولة الحمراء": the table is red, not the object
        if (
            chained
            and after_pp_noun
            and tok.lang == "ar"
            and not after_pp_article
            and tok.article
            and not tok.preposition
            and tok.sense("place")
        ):
            # "على طاولة المطبخ" (idafa, "on the table of the kitchen"): the kitchen holds it.
            pp_places.append(tok.sense("place").concept)  # type: ignore[union-attr]
            after_pp_noun = False
            continue
        after_pp_noun = False
        if local_pp == FOR and intent in (Intent.FIND, Intent.LOOK) and _is_noun(tok):
            local_pp = None  # "search the living room for the ball": the ball is sought
        if local_pp == FOR or (tok.sense("function") and not _is_noun(tok)):
            function = tok.sense("function")
            if function is not None:
                obj.function = obj.function or function.concept
            pp = None
            continue
        if local_pp in (LOC, GOAL, SRC) and intent not in (Intent.LOOK,):
            noun = tok.sense("place", "type", "category")
            if noun is None:
                continue  # an adjective inside the phrase ("on the red table")
            if noun.concept in _GENERIC and tok.lang == "ar" and intent in _OPEN_PLACE_INTENTS:
                # غرفة الضيوف (the guests' room): a room named by an unknown noun.
                nxt = tokens[i + 1] if i + 1 < len(tokens) else None
                if nxt is not None and nxt.unknown and nxt.word.startswith("ال"):
                    consumed.add(i + 1)
                    slots.unknown.append(_unknown_form(nxt))
                    slots.unknown_surface.append(nxt.surface)
                    _set_place(
                        slots,
                        intent,
                        local_pp,
                        f"{_own_word(tok)} {nxt.surface}",
                        chained,
                        pp_places,
                    )
                    pp = None
                    after_pp_noun = True
                    continue
            as_target = (intent in (Intent.PUT, Intent.RELEASE) and local_pp != SRC) or (
                intent in (Intent.BRING, Intent.TRACK, Intent.DRIVE) and local_pp == GOAL
            )
            if as_target:
                slots.target_place = slots.target_place or noun.concept
            elif chained:
                nxt = tokens[i + 1] if i + 1 < len(tokens) else None
                if (
                    tok.lang == "en"
                    and nxt is not None
                    and nxt.role is None
                    and nxt.sense("place") is not None
                    and noun.kind == "place"
                ):
                    modifier_place = modifier_place or noun.concept  # "kitchen" of "kitchen table"
                    continue
                pp_places.append(noun.concept)
                if modifier_place is not None:
                    pp_places.append(modifier_place)
                    modifier_place = None
            else:
                obj.place = obj.place or noun.concept
            pp = None
            after_pp_noun = True
            after_pp_article = tok.article or tok.lang != "ar"
            continue
        sense = _choose_object_sense(tokens, i)
        if sense is None:
            continue
        if sense.kind == "place":
            if intent == Intent.TELL_PLACE:
                subject_places.append(sense.concept)
            else:
                obj.place = obj.place or sense.concept
        elif sense.kind in _NOUN_KINDS:
            if sense.concept in _GENERIC:
                continue
            if obj.type is None:
                obj.type = sense.concept
                type_at = i
            elif obj.category is None and (
                after_copula
                # Arabic nominal sentence: التفاحة فاكهة (the apple is a fruit).
                or (tok.lang == "ar" and not tok.article and intent in (Intent.TEACH, Intent.WHAT))
            ):
                obj.category = sense.concept
        elif sense.kind == "colour":
            obj.colour = obj.colour or sense.concept
        elif sense.kind == "shape":
            obj.shape = obj.shape or sense.concept
        elif sense.kind == "size":
            obj.size = obj.size or sense.concept
        elif sense.kind == "function":
            obj.function = obj.function or sense.concept
    if chained:
        _place_chain(
            slots,
            intent,
            subject_places,
            pp_places,
            modifier_place,
            lexicon,
            # a copula, or the verb of "you will find the table in the kitchen"
            stated=bool(skip) or any(t.role == COP for t in tokens),
            lang=next((t.lang for t in tokens if t.role is None), "en"),
        )
    if intent == Intent.TEACH and type_at is None and obj.function and subject_unknown:
        _unknown_subject_used_for(tokens, slots, subject_unknown)
    if intent in (Intent.TEACH, Intent.WHAT) and type_at is not None:
        _unknown_subject_is_a(
            tokens, slots, subject_unknown, type_at, slots_question=intent == Intent.WHAT
        )
    return slots


# Intents whose places form a chain: "the ball is on the table in the kitchen".
_PLACE_CHAIN_INTENTS = frozenset({Intent.TELL_PLACE, Intent.ANSWER})
# Intents whose unknown noun after a preposition is a place (open vocabulary).
_OPEN_PLACE_INTENTS = frozenset(
    {
        Intent.PUT, Intent.BRING, Intent.RELEASE, Intent.DRIVE, Intent.FIND, Intent.WHERE,
        Intent.GRIP, Intent.TRACK, Intent.TELL_PLACE, Intent.ANSWER,
    }
)  # fmt: skip


def _set_place(
    slots: _Slots, intent: Intent, pp: str | None, place: str, chained: bool, pp_places: list[str]
) -> None:
    """Put a place into the slot its preposition and the intent give it."""
    as_target = (intent in (Intent.PUT, Intent.RELEASE) and pp != SRC) or (
        intent in (Intent.BRING, Intent.TRACK, Intent.DRIVE) and pp == GOAL
    )
    if as_target:
        slots.target_place = slots.target_place or place
    elif chained:
        pp_places.append(place)
    else:
        slots.obj.place = slots.obj.place or place


def _place_phrase(tokens: list[Token], i: int) -> tuple[str | None, int]:
    """The open-vocabulary place starting at the unknown word ``i`` and the index
    after it: English compounds ("laundry room", "guest room") run over the
    following unknown words and a generic room word; an Arabic place is one word
    (its adjectives and idafa nouns follow it and are not part of its name here).
    None when a known place ends the compound ("the coffee table": the table)."""
    end = i + 1
    first = tokens[i]
    if first.lang == "ar" and not first.word.startswith(("ال", "بال", "لل")) and end < len(tokens):
        nxt = tokens[end]
        if nxt.unknown and nxt.lang == "ar" and nxt.word.startswith("ال"):
            # An indefinite noun then a definite one: an idafa, غسالة الصحون.
            return f"{_own_word(first)} {nxt.surface}", end + 1
    if tokens[i].lang == "en":
        while end < len(tokens) and tokens[end].role is None and tokens[end].lang == "en":
            nxt = tokens[end]
            generic = nxt.sense("category", "place")
            if nxt.unknown or (generic is not None and generic.concept in _GENERIC):
                end += 1
                continue
            if generic is not None:
                return None, i + 1  # "the coffee table": the known place is the head
            break
    return " ".join(_own_word(t) for t in tokens[i:end]), end


def _own_word(tok: Token) -> str:
    """The user's own form of a noun: English lower case; Arabic as written,
    without the article, an attached preposition or a possessive ending
    (هاتفي -> هاتف, نظارتي -> نظارة, بالمنشفة -> منشفة)."""
    if tok.lang != "ar":
        return tok.word
    if tok.span > 1:
        return tok.surface
    if tok.unknown or not tok.base:
        form = _unknown_form(tok)
        if not tok.article and not tok.preposition and len(form) >= 4 and form.endswith("ي"):
            form = form[:-1]  # a possessive "my": هاتفي
            if form.endswith("ت") and not form.endswith("ات"):
                form = form[:-1] + "ة"
        return form
    for split in arabic.candidate_splits(tok.word):
        if split.base != tok.base:
            continue
        start = len(tok.word) - len(split.base) - len(split.suffix)
        if len(tok.surface) != len(tok.word):
            return split.base
        own = tok.surface[start : start + len(split.base)]
        if split.suffix and own.endswith("ت") and split.base.endswith("ه"):
            own = own[:-1] + "ة"  # كرتي -> كرة
        return own
    return tok.surface


def _place_chain(
    slots: _Slots,
    intent: Intent,
    subject_places: list[str],
    pp_places: list[str],
    modifier_place: str | None,
    lexicon: Lexicon | None,
    *,
    stated: bool,
    lang: str,
) -> None:
    """Set ``object.place`` and the containing ``target_place`` from the places said.

    "the table is in the kitchen" / الطاولة في المطبخ: a place word as the
    subject of a place statement is the thing located (``object.type``), the
    place after the preposition is where it is. "the ball is on the table in
    the kitchen" / الكرة على الطاولة في المطبخ: the first place is where the
    object is, the next one holds that place (``target_place``, which the
    dialogue stores as the container). A room named before furniture ("in the
    kitchen on the table") is still the container. In English the subject
    needs a copula ("the table is in ..."): "the table in the kitchen" is a
    noun phrase, a place answer.
    """
    obj = slots.obj
    if modifier_place is not None:
        pp_places.append(modifier_place)  # "on the kitchen" with no noun after it
    if (
        intent == Intent.TELL_PLACE
        and subject_places
        and pp_places
        and obj.type is None
        and subject_places[0] not in pp_places
        and (stated or lang == "ar")
    ):
        obj.type = subject_places.pop(0)
    chain: list[str] = []
    for place in ([obj.place] if obj.place else []) + subject_places + pp_places:
        if place not in chain:
            chain.append(place)
    if not chain:
        return
    if len(chain) >= 2 and _is_room(chain[0], lexicon) and not _is_room(chain[1], lexicon):
        chain[0], chain[1] = chain[1], chain[0]
    obj.place = chain[0]
    if len(chain) >= 2 and slots.target_place is None:
        slots.target_place = chain[1]


def _is_room(place: str, lexicon: Lexicon | None) -> bool:
    entry = (lexicon or _default_lexicon()).entry(place)
    return entry is not None and "room" in entry.parents


def _new_word_id(tokens: list[Token], indices: list[int]) -> str:
    """The concept id the dialogue makes for a new name (``_concept_id`` there):
    English words in lower case joined by "_", Arabic words without the article."""
    words = [_unknown_form(tokens[i]) for i in indices]
    if tokens[indices[0]].lang == "ar":
        return " ".join(words)
    return "_".join(w.casefold() for w in words)


def _unknown_subject_used_for(
    tokens: list[Token], slots: _Slots, subject_unknown: list[int]
) -> None:
    """ "a gizmo is used for playing" / الزورب يستخدم للعب: a use stated for a new
    word; like :func:`_unknown_subject_is_a`, the word also names ``object.type``."""
    if slots.deictic or slots.obj.type is not None:
        return
    verb = next((i for i, t in enumerate(tokens) if t.role in (COP, USED, FOR)), None)
    if verb is None or any(i > verb for i in subject_unknown):
        return
    if any(t.role is None and _is_noun(t) for t in tokens[:verb]):
        return
    slots.obj.type = _new_word_id(tokens, subject_unknown)


def _unknown_subject_is_a(
    tokens: list[Token],
    slots: _Slots,
    subject_unknown: list[int],
    type_at: int,
    *,
    slots_question: bool,
) -> None:
    """ "a gizmo is a toy" / الزورب لعبة / الزورب نوع من الألعاب: an unknown word
    stated to be a known kind. The kind is ``object.category``; the new word
    stays in ``unknown_words`` and also names ``object.type`` (the concept id
    the dialogue makes for a new name: English words joined by "_", Arabic
    without the article), so that the fact can be stored at once. In the
    question "is a gizmo a toy?" / هل الزورب لعبة؟ only the category is set:
    the word is not known yet, so there is no concept to ask about.
    """
    obj = slots.obj
    if obj.category is not None or not subject_unknown or slots.deictic:
        return
    if any(i > type_at for i in subject_unknown):
        return
    head = tokens[type_at]
    before = tokens[:type_at]
    stated = any(t.role in (COP, KIND) for t in before)
    if head.lang == "ar" and not stated:
        # A nominal sentence: a definite unknown subject, an indefinite predicate.
        first = tokens[subject_unknown[0]]
        stated = not head.article and first.lang == "ar" and first.word.startswith("ال")
    if not stated or any(t.role is None and _is_noun(t) for t in before):
        return
    obj.category = obj.type
    # "is a gizmo a toy?": the dialogue asks what the word means first.
    obj.type = None if slots_question else _new_word_id(tokens, subject_unknown)


def _first(tokens: list[Token], predicate, start: int = 0) -> int | None:
    return next((i for i in range(start, len(tokens)) if predicate(tokens[i])), None)


def _content(tokens: list[Token]) -> list[int]:
    """Indices of tokens that are not politeness or auxiliaries."""
    return [i for i, t in enumerate(tokens) if t.role not in (POLITE, AUX)]


def _understood(intent: Intent, slots: _Slots) -> list[str]:
    parts = [] if intent == Intent.UNKNOWN else [f"intent={intent.value}"]
    for name in ("type", "colour", "shape", "size", "place", "function", "category"):
        value = getattr(slots.obj, name)
        if value is not None:
            parts.append(f"{name}={value}")
    if slots.target_place:
        parts.append(f"target_place={slots.target_place}")
    if slots.deictic:
        parts.append("object=this")
    return parts


def _question_concept(tok: Token) -> str | None:
    sense = tok.sense("question")
    return sense.concept if sense else None


def _decide(tokens: list[Token], question: bool) -> tuple[Intent, set[int], str | None]:
    """The intent, the indices of the tokens that expressed it, and a name answer."""
    content = _content(tokens)
    if not content:
        return Intent.UNKNOWN, set(), None
    head = content[0]
    head_tok = tokens[head]

    def verb_at(i: int) -> Sense | None:
        return tokens[i].sense("verb")

    # 1. cancel near the start.
    for i in content[:3]:
        v = verb_at(i)
        if v and v.concept == "cancel":
            return Intent.CANCEL, {i}, None
    # 2. yes / no -- unless a command follows: "no, find the ball", "لا، ابحث عن الكرة".
    answer = head_tok.sense("answer")
    then_verb = tokens[content[1]].sense("verb") if len(content) > 1 else None
    if answer is not None and then_verb is not None and then_verb.concept in VERB_INTENTS:
        if tokens[content[1]].senses[0].kind == "verb":
            return VERB_INTENTS[then_verb.concept], {head, content[1]}, None
    if answer is not None and (len(content) == 1 or not head_tok.has_slot):
        return (Intent.YES if answer.concept == "yes" else Intent.NO), {head}, answer.concept
    # "that's correct", "هذا صحيح", "that is wrong": a verdict, not a teaching.
    words = [i for i in content if tokens[i].role not in (DEM, PRON, COP, DET)]
    if len(words) == 1 and head_tok.role in (DEM, PRON):
        verdict = tokens[words[0]].sense("answer")
        if verdict is not None and not tokens[words[0]].has_slot:
            return (
                (Intent.YES if verdict.concept == "yes" else Intent.NO),
                set(content),
                (verdict.concept),
            )
    # 3. names: "my name is Ali" / اسمي علي. The name is not read for slots.
    if head_tok.role == NAME_INTRO and _command_verb_at(tokens, head + 1) is None:
        rest = [i for i in content[1:] if tokens[i].role not in (DET, POLITE)]
        if rest:
            name = " ".join(tokens[i].surface for i in rest)
            return Intent.ANSWER, set(content), name
    # 4. an imperative verb heading the utterance beats later question words
    #    ("describe what you see", صف ما تراه).
    head_verb = verb_at(head)
    # "you will find the ball in the kitchen": a statement of where it is.
    if (
        not question
        and len(tokens) > 2
        and tokens[0].word == "you"
        and tokens[1].word in ("will", "can", "could", "may", "might", "should")
        and head_verb is not None
        and head_verb.concept == "find"
        and any(t.role == LOC for t in tokens)
    ):
        return Intent.TELL_PLACE, {head}, None
    embedded_question = (
        head_tok.word in _REMEMBER
        and len(content) > 1
        and _question_concept(tokens[content[1]]) in ("where", "what")
    )  # "do you remember where the book is?" asks where it is
    if head_verb is not None and head_verb.concept in VERB_INTENTS and not embedded_question:
        return VERB_INTENTS[head_verb.concept], {head}, None
    # 5. questions.
    q_idx = _first(tokens, lambda t: _question_concept(t) in ("where", "what"))
    if q_idx is not None and q_idx in content[:4]:
        if _question_concept(tokens[q_idx]) == "where":
            return Intent.WHERE, {q_idx}, None
        colour_q = _first(tokens, lambda t: _question_concept(t) == "colour", q_idx + 1)
        if colour_q is not None and colour_q <= q_idx + 4:
            return Intent.WHAT_COLOUR, {q_idx, colour_q}, None
        see = _first(tokens, lambda t: t.role == SEE, q_idx + 1)
        if see is not None:
            slots = _fill_slots(tokens, Intent.DESCRIBE, {q_idx, see})
            if slots.obj.is_empty():
                return Intent.DESCRIBE, {q_idx, see}, None
        extra = {
            i
            for i in range(q_idx + 1, min(q_idx + 3, len(tokens)))
            if _question_concept(tokens[i]) in ("shape", "name")
        }
        return Intent.WHAT, {q_idx} | extra, None
    # "tell me the colour of the apple", "لون الكرة؟" (a question without ما).
    colour_q = _first(tokens, lambda t: _question_concept(t) == "colour")
    first_noun = next((i for i in content if tokens[i].role != DET), head)
    if colour_q is not None and (colour_q == first_noun or question) and head_tok.role != DEM:
        return Intent.WHAT_COLOUR, {colour_q}, None
    # "tell me the shape of the ball", "شكل الكرة؟": there is no shape intent the
    # dialogue answers, so it is a what-question about the object (whose answer
    # names its shape), like "what shape is the ball?" / ما شكل الكرة؟.
    shape_q = _first(tokens, lambda t: _question_concept(t) == "shape")
    if (
        shape_q is not None
        and (shape_q == first_noun or question)
        and head_tok.role != DEM
        and (question or not any(t.role == COP for t in tokens[shape_q:]))
    ):
        return Intent.WHAT, {shape_q}, None
    # "do you see the ball?" / "هل ترى الكرة" -> find.
    see = _first(tokens, lambda t: t.role == SEE)
    if see is not None and (question or see in content[:2] or tokens[0].role == AUX):
        return Intent.FIND, {see}, None
    # 6. imperatives in free word order: the first word that is mainly a verb.
    for i in content:
        v = verb_at(i)
        if v is not None and tokens[i].senses[0].kind == "verb" and v.concept in VERB_INTENTS:
            return VERB_INTENTS[v.concept], {i}, None
    # "I want the blue bottle", أريد الزجاجة الزرقاء: a wish for an object is a fetch.
    if any(tokens[i].word in _WANT for i in range(min(3, len(tokens)))) and any(
        tokens[i].sense("type") or tokens[i].noun or _arabic_nounish(tokens[i]) for i in content
    ):
        want = next(i for i in range(min(3, len(tokens))) if tokens[i].word in _WANT)
        return Intent.BRING, {want}, None
    # 7. yes / no questions: "is an apple a fruit?", هل التفاحة فاكهة؟ (what, with
    #    the category); "is the ball in the kitchen?", هل الكرة في المطبخ؟ (where).
    first_word = tokens[0].word
    if question and (
        (tokens[0].role == COP and tokens[0].lang == "en")
        or (tokens[0].lang == "ar" and first_word in arabic.QUESTION_PARTICLES)
    ):
        if any(t.role in (LOC, GOAL) or (t.preposition == "ب" and _is_noun(t)) for t in tokens):
            return Intent.WHERE, {0}, None
        if any(t.sense("colour") and not _is_noun(t) for t in tokens):
            return Intent.WHAT_COLOUR, {0}, None  # "is the ball red?" / هل الكرة حمراء؟
        return Intent.WHAT, {0}, None
    # 8. statements and bare phrases.
    outside_pp = _outside_pp(tokens, content)
    subject = [
        i
        for i in outside_pp
        if tokens[i].has_slot or tokens[i].unknown or tokens[i].role in (DEM, PRON)
    ]
    roles = {tokens[i].role for i in content}
    has_loc = any(tokens[i].role in (LOC, GOAL) for i in content) or any(
        tokens[i].preposition == "ب" and _is_noun(tokens[i]) for i in content
    )
    has_use = USED in roles or any(
        (tokens[i].role == FOR or tokens[i].preposition == "ل")
        and tokens[i + 1 if tokens[i].role == FOR else i].sense("function")
        for i in content
        if i + 1 < len(tokens) or tokens[i].role != FOR
    )
    name_q = {i for i in content if _question_concept(tokens[i]) in ("name", "shape")}
    has_words = any(tokens[i].has_slot or tokens[i].unknown for i in content)
    if not subject and not name_q:
        # "in the kitchen", "for playing", "Ali", "red": an answer -- unless it
        # starts with an unknown word before a phrase, which looks like a
        # command with an unknown verb ("fnd the ball").
        if not has_words:
            return Intent.UNKNOWN, set(), None
        if USED in roles:
            return Intent.TEACH, set(), None
        if head_tok.unknown and len(content) > 1 and _looks_like_phrase(tokens, content[1:]):
            return Intent.UNKNOWN, set(), None
        if all(tokens[i].role in (None, DET, LOC, GOAL, SRC, FOR) for i in content):
            return Intent.ANSWER, set(), None
        return Intent.UNKNOWN, set(), None
    if has_use:
        return Intent.TEACH, name_q, None
    if has_loc and not name_q:
        return Intent.TELL_PLACE, set(), None
    if head_tok.role in (DEM, PRON) or name_q:
        return Intent.TEACH, name_q, None
    if COP in roles or KIND in roles:
        return Intent.TEACH, set(), None
    if _arabic_predicate(tokens, content):
        return Intent.TEACH, set(), None
    if head_tok.unknown and len(content) > 1 and _looks_like_phrase(tokens, content[1:]):
        return Intent.UNKNOWN, set(), None
    if all(tokens[i].role in (None, DET, PRON) for i in content):
        return Intent.ANSWER, set(), None  # "a red ball", "the blue one"
    return Intent.UNKNOWN, set(), None


def _outside_pp(tokens: list[Token], content: list[int]) -> list[int]:
    """Content indices not inside a prepositional phrase (nor carrying ب / ل)."""
    out: list[int] = []
    in_pp = False
    for i in content:
        tok = tokens[i]
        if tok.role in (LOC, GOAL, SRC, FOR):
            in_pp = True
            continue
        if tok.preposition in ("ب", "ل"):
            in_pp = True
            continue
        if in_pp and tok.role is None and (tok.has_slot or tok.unknown):
            if _is_noun(tok) or tok.sense("function") or tok.unknown:
                in_pp = tok.lang == "ar"  # Arabic adjectives follow their noun
            continue
        if tok.role is not None and tok.role != DET:
            in_pp = False
        out.append(i)
    return out


def _looks_like_phrase(tokens: list[Token], rest: list[int]) -> bool:
    """Whether the words after the head begin a noun or prepositional phrase."""
    first = tokens[rest[0]]
    return first.role in (DET, LOC, GOAL, SRC, AUX) or (first.lang == "ar" and first.article)


def _arabic_predicate(tokens: list[Token], content: list[int]) -> bool:
    """A nominal sentence: a definite noun, then an indefinite adjective or noun.

    "الكرة حمراء" (the ball is red) against "الكرة الحمراء" (the red ball).
    """
    words = [tokens[i] for i in content if tokens[i].role is None]
    if len(words) >= 2 and words[0].lang == "ar" and words[0].unknown:
        # A new word said to be a known kind: الزورب لعبة (the zorb is a toy).
        return words[0].word.startswith("ال") and any(
            _is_noun(w) and not w.article and not w.preposition for w in words[1:]
        )
    if len(words) < 2 or words[0].lang != "ar" or not words[0].article:
        return False
    if not _is_noun(words[0]):
        return False
    # An unknown indefinite predicate is a new word for the subject: الزجاجة فارغة.
    return any(
        not w.article and (w.has_slot or (w.unknown and not w.word.startswith("ال")))
        for w in words[1:]
    )


# -- commands as people give them (issue 9 section 7) ----------------------------------
_THEN = frozenset({"then", arabic.normalise("ثم"), arabic.normalise("وبعدين"), "after"})
_AND = frozenset({"and", *_THEN})


# "leave" (اترك): let go of it, or, with a place, put it there.
_LEAVE = frozenset(
    {"leave", *(arabic.normalise(w) for w in ("اترك", "أترك", "اتركي", "تترك", "اتركوا"))}
)


def _command_verb(tok: Token) -> Sense | None:
    """The command verb a token is mainly (its first sense), else None."""
    if tok.senses and tok.senses[0].kind == "verb" and tok.senses[0].concept in VERB_INTENTS:
        return tok.senses[0]
    return None


def _command_verb_at(tokens: list[Token], start: int) -> int | None:
    """Index of the first command verb at or after ``start``."""
    return next((i for i in range(start, len(tokens)) if _command_verb(tokens[i])), None)


def _is_move_verb(tok: Token) -> bool:
    return tok.word in MOVE_VERBS or (
        tok.lang == "ar" and bool(tok.base) and tok.base in MOVE_VERBS
    )


def _motion_clause(tokens: list[Token]) -> int | None:
    """The verb index of "go / move / head to PLACE" (اذهب / توجه إلى المكان) with
    no object before the place, else None."""
    words = [i for i, t in enumerate(tokens) if t.role != POLITE]
    for pos, i in enumerate(words[:3]):
        if not _is_move_verb(tokens[i]):
            continue
        rest = [j for j in words[pos + 1 :] if tokens[j].role != AUX or tokens[j].role is None]
        if not rest:
            return None
        nxt = tokens[rest[0]]
        if nxt.role in (GOAL, LOC) and len(rest) > 1:
            return i
        if nxt.lang == "ar" and nxt.preposition in ("ل", "ب") and (nxt.article or _is_noun(nxt)):
            return i  # اذهب للمطبخ
        return None
    return None


def _goal_place_after(tokens: list[Token], start: int, roles: tuple[str, ...]) -> bool:
    """Whether a preposition of ``roles`` followed by a noun comes after ``start``."""
    for i in range(start, len(tokens) - 1):
        if tokens[i].role in roles:
            nxt = next((t for t in tokens[i + 1 :] if t.role != DET), None)
            if nxt is not None and nxt.role is None and (nxt.unknown or _is_noun(nxt)):
                return True
        tok = tokens[i + 1]
        if tok.lang == "ar" and tok.preposition == "ل" and GOAL in roles and tok.article:
            return True
    return False


def _adjust_intent(tokens: list[Token], intent: Intent, skip: set[int]) -> tuple[Intent, set[int]]:
    """Commands whose verb alone misleads: "go to the kitchen" is a drive, "take
    the towel to the bathroom" a bring, "اترك المفاتيح في الممر" (leave the keys in
    the hall) a put."""
    move = _motion_clause(tokens)
    if move is not None:
        return Intent.DRIVE, {move}
    verb_at = min(skip) if skip else 0
    if intent == Intent.GRIP and _goal_place_after(tokens, verb_at, (GOAL,)):
        return Intent.BRING, skip
    leave = tokens[verb_at].word in _LEAVE or tokens[verb_at].base in _LEAVE if tokens else False
    placed = _goal_place_after(tokens, verb_at, (LOC, GOAL))
    if intent == Intent.RELEASE and leave and placed:
        return Intent.PUT, skip
    if intent == Intent.PUT and leave and not placed:
        return Intent.RELEASE, skip  # "leave it": let go
    return intent, skip


def _sequence_cut(tokens: list[Token]) -> int | None:
    """Where the second command of a sequence starts: "move to the kitchen and grab
    the fork", "اذهب إلى المطبخ وامسك الشوكة", "find the ball, then bring it".

    A second command verb after "and" / "then" / ثم (or with و attached) starts
    a new step when the first part is a motion to a place, or when the joint is
    "then" / ثم and the first part has a command verb of its own.
    """
    for k in range(1, len(tokens)):
        tok = tokens[k]
        if _command_verb(tok) is None:
            continue
        prev = tokens[k - 1]
        joined = prev.word in _AND or (
            tok.lang == "ar"
            and any(
                sp.conjunction and sp.base == tok.base for sp in arabic.candidate_splits(tok.word)
            )
        )
        if not joined:
            continue
        first = tokens[:k]
        if _motion_clause(first) is not None:
            return k
        if prev.word in _THEN and any(_command_verb(t) for t in first):
            return k
        if any(_command_verb(t) for t in first) and _refers_back(tokens, k):
            return k  # "pick up the box and put it in the tray": the second verb acts on "it"
    return None


def _refers_back(tokens: list[Token], k: int) -> bool:
    """Whether the command verb at ``k`` takes a pronoun object ("put it", وضعه)."""
    if tokens[k].pronoun:
        return True
    return k + 1 < len(tokens) and tokens[k + 1].role == PRON


_BUT = frozenset({"but", "rather", *(arabic.normalise(w) for w in ("بل", "لكن", "لكنه", "لكنها"))})


def _correction_cut(tokens: list[Token]) -> int | None:
    """Where the right name starts in a correction: "it's not an apple, it's a
    tomato", "that is not a cup but a bottle", هذه ليست تفاحة، إنها طماطم, ليست
    تفاحة بل طماطم. None when the utterance is not one."""
    neg = next((i for i, t in enumerate(tokens[:4]) if t.role == NEG), None)
    if neg is None or not all(t.role in (DEM, PRON, COP, AUX) for t in tokens[:neg]):
        return None
    if tokens[0].lang == "en" and not any(t.role == COP for t in tokens[:neg]):
        return None  # "not the ball, the cup" has no statement to correct
    for k in range(neg + 1, len(tokens) - 1):
        if tokens[k].comma or tokens[k + 1].word in _BUT:
            start = k + 2 if tokens[k + 1].word in _BUT else k + 1
            return start if start < len(tokens) else None
    return None


def _np_head(tokens: list[Token], lo: int, hi: int) -> int | None:
    """The head noun of the first noun phrase outside a prepositional phrase in
    ``tokens[lo:hi]``: in English the last noun of the phrase ("the tv remote" ->
    remote), in Arabic the first (الجهاز اللوحي -> جهاز)."""
    run: list[int] = []
    in_pp = False
    for i in range(lo, hi):
        tok = tokens[i]
        if tok.role in (LOC, GOAL, SRC, FOR):
            if run:
                break
            in_pp = True
            continue
        if tok.role is not None:
            if run and tok.role == DET and not any(_nounish(tokens[j]) for j in run):
                run = []  # "I lost my keys": the phrase after "my" is the object
            elif run:
                break
            if tok.role not in (DET, AUX, POLITE):
                in_pp = False
            continue
        if tok.unknown and i > 0 and tokens[i - 1].word in _SUBJECTS and tok.lang == "en":
            continue  # "what do you call this?": after "you" comes a verb
        if tok.lang == "ar" and tok.preposition and not run:
            if not (tok.preposition == "ب" and i == lo and lo > 0 and not tok.sense("place")):
                in_pp = True  # بالمطبخ: the noun of a prepositional phrase
                continue
            # أمسك بالصندوق: ب after the verb marks its object
        if in_pp:
            continue
        if tok.word in _WANT:
            continue  # أحتاج (I need) is not the object
        noun = tok.sense("type", "category")
        if tok.unknown or (noun is not None and noun.concept not in _GENERIC):
            run.append(i)
            if tok.lang == "ar":
                break  # Arabic adjectives and idafa nouns follow the head
            continue
        if tok.sense(*_ADJECTIVE_KINDS) and not tok.sense("verb", "question", "answer"):
            run.append(i)  # an adjective before the English head
            if tok.lang == "ar" and tok.sense("shape") and len(run) == 1:
                break  # الدائرة الحمراء: a shape word heading the phrase
            continue
        if run:
            break
    heads = [i for i in run if tokens[i].unknown or tokens[i].sense("type", "category")]
    if tokens[lo if lo < len(tokens) else 0].lang == "en" and run:
        # "the orange circle": a shape word after a colour is the head the user said.
        last = tokens[run[-1]]
        if last.sense("shape") and not last.sense("type") and not last.unknown:
            heads = [run[-1]]
    elif not heads:
        heads = [i for i in run[:1] if tokens[i].sense("shape")]  # الدائرة الحمراء
    if not heads:
        return None
    nouns = [i for i in heads if not tokens[i].unknown or tokens[i].noun]
    return (nouns or heads)[-1]


def _nounish(tok: Token) -> bool:
    noun = tok.sense("type", "category")
    return tok.noun or (noun is not None and noun.concept not in _GENERIC)


def _remove_unknown(slots: _Slots, tok: Token) -> None:
    form = _unknown_form(tok)
    if form in slots.unknown:
        slots.unknown.remove(form)
    if tok.surface in slots.unknown_surface:
        slots.unknown_surface.remove(tok.surface)


def _head_noun_and_asides(
    tokens: list[Token], intent: Intent, skip: set[int], slots: _Slots
) -> None:
    """Set ``object.word`` to the user's own head noun and drop the words that
    need no meaning from ``unknown_words`` (see :func:`parse`)."""
    if intent in (Intent.YES, Intent.NO, Intent.CANCEL, Intent.STOP):
        return
    verbs = sorted(skip)
    after = verbs[-1] + 1 if verbs else 0
    head = _np_head(tokens, after, len(tokens))
    if head is None and verbs and verbs[0] > 0:
        head = _np_head(tokens, 0, verbs[0])  # "I need my glasses, find them"
    if head is not None and slots.obj.word is None:
        slots.obj.word = _own_word(tokens[head])
    if intent in NAMING_INTENTS and intent != Intent.TELL_PLACE:
        return  # a new name to learn stays in unknown_words
    # Known nouns with no concept yet ("phone") need no meaning.
    for tok in tokens:
        if tok.unknown and tok.noun:
            _remove_unknown(slots, tok)
    # "I'm cold, bring me my jumper", أشعر بالبرد، أحضر لي ...: an aside before the command.
    if verbs:
        comma = max((i for i in range(verbs[0]) if tokens[i].comma), default=None)
        if comma is not None:
            for i in range(comma + 1):
                if tokens[i].unknown and i != head:
                    _remove_unknown(slots, tokens[i])


def parse(text: str, lexicon: Lexicon | None = None, *, language: str | None = None) -> Command:
    """Parse one utterance in English or Arabic into a :class:`~teachbot.types.Command`.

    Parameters
    ----------
    text : str
        The utterance, any Unicode.
    lexicon : Lexicon, optional
        Vocabulary to read words with; the seed vocabulary by default. Pass
        one with learned words so that a word taught in dialogue is understood.
    language : {"en", "ar"}, optional
        Force the language recorded in the command (and used for words
        without letters); detected from the text by default. Each word is
        still read in its own script's language, so mixed input works.

    Returns
    -------
    Command
        Never raises for a str. An utterance that does not fit the grammar
        gives ``Intent.UNKNOWN`` (or the best intent) with ``problem`` set;
        words not in the lexicon are listed in ``unknown_words``.

    Raises
    ------
    ValueError
        If ``text`` is not a str or ``language`` is not "en" / "ar" / None.

    Examples
    --------
    >>> parse("please find the red ball").object.colour
    'red'
    >>> parse("هذه كرة حمراء").intent.value
    'teach'
    """
    if not isinstance(text, str):
        raise ValueError(f"parse expects the utterance as a str, got {type(text).__name__}")
    if language not in (None, "en", "ar"):
        raise ValueError(f"language must be 'en', 'ar' or None, got {language!r}")
    if lexicon is None:
        lexicon = _default_lexicon()
    elif not isinstance(lexicon, Lexicon):
        raise ValueError(f"lexicon must be a Lexicon or None, got {type(lexicon).__name__}")
    lang = language or detect_language(text)
    text = _without_hesitation(text)
    tokens = tokenize(text, lexicon, default_lang=lang)
    question = any(mark in text for mark in _QUESTION_MARKS)
    motion = base_motion([t.word for t in tokens if t.role != POLITE])
    if motion is not None:
        return Command(text=text, language=lang, intent=Intent.DRIVE, drive=motion)
    correction = _correction_cut(tokens)
    if correction is not None:
        # "it's not an apple, it's a tomato": a no, with what it is instead.
        command = _parse_tokens(text, tokens[correction:], lang, question, lexicon)
        if command.intent in (Intent.TEACH, Intent.ANSWER):
            command.intent, command.answer, command.problem = Intent.NO, "no", None
            return command
        tokens = tokenize(text, lexicon, default_lang=lang)
    cut = _sequence_cut(tokens)
    if cut is not None:
        first = _parse_tokens(text, tokens[:cut], lang, question, lexicon)
        second = _parse_tokens(
            " ".join(t.surface for t in tokens[cut:]), tokens[cut:], lang, question, lexicon
        )
        if first.intent in _ACTS and second.intent in _ACTS:
            first.then = second
            return first
        tokens = tokenize(text, lexicon, default_lang=lang)  # the halves were edited
    command = _parse_tokens(text, tokens, lang, question, lexicon)
    if command.intent in _TWO_OBJECT_VERBS and command.then is None:
        tokens = tokenize(text, lexicon, default_lang=lang)
        found = _second_object(tokens, lang, lexicon)
        if found is not None and found[1].intent == command.intent:
            # "bring the red ball and the blue cube": both, in turn; the first
            # object is read from the words before "and" only
            first = _parse_tokens(text, tokens[: found[0]], lang, question, lexicon)
            if first.intent == command.intent:
                first.then = found[1]
                return first
    return command


#: Verbs that take a second object after "and": "bring the ball and the cup".
_TWO_OBJECT_VERBS = frozenset({Intent.BRING, Intent.GRIP, Intent.FIND, Intent.LOOK})


def _second_object(tokens: list[Token], lang: str, lexicon: Lexicon) -> tuple[int, Command] | None:
    """ "bring the ball and the cup" -> where the second noun phrase starts and the
    command "bring the cup" (the same verb with the noun phrase after "and" / و),
    or None when there is none."""
    verb = next((i for i, t in enumerate(tokens) if _command_verb(t)), None)
    if verb is None:
        return None
    for k in range(verb + 2, len(tokens)):
        tok = tokens[k]
        if _command_verb_at(tokens, k) is not None:
            return None  # a second verb: a sequence, not a second object
        if lang == "en" and tok.word == "and" and k + 1 < len(tokens):
            nxt = tokens[k + 1]
            if nxt.role != DET and not nxt.sense("type", "shape"):
                continue  # "the red and blue ball": one ball of two colours
            rest = " ".join(t.surface for t in tokens[k + 1 :])
        elif lang == "ar" and tok.surface.startswith("و") and tok.surface[1:].startswith("ال"):
            if not tok.has_slot:
                continue
            rest = " ".join([tok.surface[1:]] + [t.surface for t in tokens[k + 1 :]])
        else:
            continue
        second = parse(tokens[verb].surface + " " + rest, lexicon, language=lang)
        obj = second.object
        if obj.type or obj.colour or obj.shape:
            return k, second
        return None
    return None


#: "no wait, it is an apple" / لا انتظر، إنها تفاحة: a change of mind, not "stop".
_HESITATION = re.compile(
    r"^\s*(?:(no|oh|um|لا)[\s,،]+)?(?:wait|hang on|hold on|انتظر|لحظة)\s*[,،.!]+\s*(?=\S)",
    re.IGNORECASE,
)


def _without_hesitation(text: str) -> str:
    """Drop a leading "wait," that only introduces what follows (a "no" stays);
    "wait" alone, or "wait!" at the end, is still a stop."""
    match = _HESITATION.match(text)
    if match is None:
        return text
    rest = text[match.end() :]
    no = match.group(1)
    if no:
        return ("لا، " if no == "لا" else "no, ") + rest
    return rest


# Intents that can be a step of a sequence.
_ACTS = frozenset({*VERB_INTENTS.values(), Intent.DRIVE}) - {Intent.CANCEL}


def _parse_tokens(
    text: str, tokens: list[Token], lang: str, question: bool, lexicon: Lexicon
) -> Command:
    """One clause's tokens -> Command (see :func:`parse`)."""
    _drop_discourse_markers(tokens)
    _drop_first_person_aside(tokens)
    content = _content(tokens)
    negated = _negated_verb(tokens, content)
    if negated is not None:
        intent, skip, answer = Intent.UNKNOWN, set(negated), None
    else:
        intent, skip, answer = _decide(tokens, question)
        intent, skip = _adjust_intent(tokens, intent, skip)
    slots = _fill_slots(tokens, intent, skip, lexicon=lexicon)
    if intent != Intent.UNKNOWN or negated is not None:
        _head_noun_and_asides(tokens, intent, skip, slots)
    command = Command(
        text=text,
        language=lang,
        intent=intent,
        object=slots.obj,
        target_place=slots.target_place,
        unknown_words=list(slots.unknown),
    )
    if intent in (Intent.YES, Intent.NO):
        command.answer = answer
    elif intent == Intent.ANSWER:
        command.answer = answer or " ".join(slots.content_surface + slots.unknown_surface) or None
        if answer is None and slots.unknown_surface and not slots.content_surface:
            command.answer = " ".join(slots.unknown_surface)
    elif intent in NAMING_INTENTS and slots.unknown_surface:
        command.answer = " ".join(slots.unknown_surface)
    command.problem = _problem(intent, slots, tokens, lang)
    if negated is not None:
        verb = tokens[negated[1]].sense("verb")
        assert verb is not None and command.problem is not None
        command.problem.understood = [
            f"intent={verb.concept}",
            "negated",
            *command.problem.understood,
        ]
        command.problem.missing = []
        command.problem.message = (
            f"A negated command ('do not {verb.concept}'): I do not act on it; "
            "say stop or cancel to make me stop."
        )
    return command


def _problem(intent: Intent, slots: _Slots, tokens: list[Token], lang: str) -> SyntaxProblem | None:
    understood = _understood(intent, slots)
    missing: list[str] = []
    unknown = list(slots.unknown)
    if intent == Intent.UNKNOWN:
        if not tokens or all(t.role in (POLITE, AUX) for t in tokens):
            message = "The utterance has no words I can use."
            missing = ["intent"]
        else:
            message = "I could not tell what you want me to do."
            missing = ["intent"]
        if unknown:
            message += " Unknown words: " + ", ".join(unknown) + "."
        return SyntaxProblem(understood, missing, unknown, message)
    no_object = slots.obj.is_empty() and slots.obj.word is None  # "the phone" is an object
    if intent in NEEDS_OBJECT and no_object and not slots.deictic and not unknown:
        missing.append("object")
    if intent == Intent.WHERE and no_object and not slots.deictic and not unknown:
        missing.append("object")
    if (
        intent in NEEDS_TARGET
        and slots.target_place is None
        and not (unknown and not slots.obj.is_empty())
    ):
        missing.append("target_place")
    if intent in NAMING_INTENTS:
        unknown_problem: list[str] = []
    else:
        unknown_problem = unknown
    if not missing and not unknown_problem:
        return None
    parts = []
    if missing:
        parts.append(
            f"'{intent.value}' needs " + " and ".join(m.replace("_", " ") for m in missing)
        )
    if unknown_problem:
        parts.append("unknown words: " + ", ".join(unknown_problem))
    return SyntaxProblem(understood, missing, unknown_problem, "; ".join(parts) + ".")


_DEFAULT: list[Lexicon] = []


def _default_lexicon() -> Lexicon:
    """The seed lexicon, built once (an input-free cache: the seed is constant)."""
    if not _DEFAULT:
        _DEFAULT.append(Lexicon())
    return _DEFAULT[0]
