"""Tokenising: an utterance -> tagged :class:`Token` s (function roles, lexicon
senses, Arabic clitics, multi-word phrases), and small readings of a token list."""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass

from teachbot.language import arabic, english
from teachbot.language.detect import token_language
from teachbot.language.lexicon import Lexicon, Sense
from teachbot.language.parsing.grammar import (
    ADJECTIVE_KINDS,
    AUX,
    COP,
    DEM,
    DET,
    FOR,
    GOAL,
    KIND,
    LOC,
    MAX_TOKENS,
    NAME_INTRO,
    NEG,
    NOUN_KINDS,
    POLITE,
    PRON,
    SEE,
    SRC,
    USED,
    VERB_INTENTS,
)

_TOKEN = re.compile(r"[^\W_]+(?:['\u2019][^\W_]+)*['\u2019]?")


_SLOT_KINDS = frozenset({"colour", "shape", "type", "place", "size", "function", "category"})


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
            if nxt is None or not (nxt.article or is_noun(nxt)):
                tokens[k] = Token(tok.surface, tok.word, "ar")
    return tokens


def _opens_noun(prev: Token) -> bool:
    """Whether a noun may follow: a determiner or an adjective ("the red can")."""
    if prev.role == DET:
        return True
    return prev.role is None and prev.sense(*ADJECTIVE_KINDS) is not None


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


_ALI = arabic.normalise("علي")


def is_noun(tok: Token) -> bool:
    return tok.sense(*NOUN_KINDS) is not None


def first_index(tokens: list[Token], predicate, start: int = 0) -> int | None:
    return next((i for i in range(start, len(tokens)) if predicate(tokens[i])), None)


def content_indices(tokens: list[Token]) -> list[int]:
    """Indices of tokens that are not politeness or auxiliaries."""
    return [i for i, t in enumerate(tokens) if t.role not in (POLITE, AUX)]


def command_verb(tok: Token) -> Sense | None:
    """The command verb a token is mainly (its first sense), else None."""
    if tok.senses and tok.senses[0].kind == "verb" and tok.senses[0].concept in VERB_INTENTS:
        return tok.senses[0]
    return None


def command_verb_at(tokens: list[Token], start: int) -> int | None:
    """Index of the first command verb at or after ``start``."""
    return next((i for i in range(start, len(tokens)) if command_verb(tokens[i])), None)
