"""Phrasing and agreement for both reply languages (beside :mod:`replies`).

The state machine and the flows never build Arabic grammar themselves: they
name the noun under discussion and ask a :class:`Phrasing` for the forms
that agree with it. In Arabic the attached pronoun, the independent
pronoun, the demonstrative, the colour adjective and the ordinal follow the
noun's gender; a non-human plural agrees as a feminine singular (كرات حمراء،
رأيتها). Numbers follow the counting rules: 1 and 2 agree (كرة واحدة،
كرتان), 3-10 take the opposite gender and a plural noun (ثلاث كرات، ثلاثة
مكعبات), 11 and above a singular noun.

Gender comes from the lexicon (``Lexicon.gender``) when it has it; until then
(and for learned words) from the form: taa marbuta, alif maqsura or hamza
after alif mark the feminine.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from teachbot.dialogue import replies

#: (concept, language, form) -> word or None
Namer = Callable[[str, str, str | None], str | None]

#: Template fields that carry agreement; Arabic templates may use them where
#: English needs nothing (a test checks the two languages otherwise match).
AGREEMENT_FIELDS = frozenset({"h", "t", "it", "this", "first", "not_", "verb", "looks"})

_ONES_FOR_FEMININE = ("", "", "", "ثلاث", "أربع", "خمس", "ست", "سبع", "ثماني", "تسع", "عشر")
_ONES_FOR_MASCULINE = (
    "",
    "",
    "",
    "ثلاثة",
    "أربعة",
    "خمسة",
    "ستة",
    "سبعة",
    "ثمانية",
    "تسعة",
    "عشرة",
)
_EN_NUMBERS = ("no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")
#: Broken plurals of the nouns the robot says most, for when the lexicon has none.
_AR_PLURALS = {"شيء": "أشياء", "كوب": "أكواب", "صندوق": "صناديق", "قلم": "أقلام", "كتاب": "كتب"}


def guess_gender(word: str) -> str:
    """ "f" or "m" for an Arabic noun by its form (the fallback when the lexicon
    cannot tell): ة، ى or اء at the end of the head word mark the feminine."""
    try:
        from teachbot.language.arabic import guess_gender as lexical_guess
    except ImportError:  # the language layer without gender yet
        lexical_guess = None
    if lexical_guess is not None:
        try:
            return lexical_guess(word)
        except Exception:  # a guesser bug must not silence the robot
            pass
    head = word.strip().split(" ")[0] if word.strip() else ""
    return "f" if replies.is_feminine_arabic(head) else "m"


@dataclass(frozen=True)
class Noun:
    """The noun a reply is about: its Arabic display form, gender and number.

    Attributes
    ----------
    text : str
        The noun as displayed (no article), e.g. كرة.
    gender : {"f", "m"}
    plural : bool
        More than one (a non-human plural agrees as a feminine singular).
    """

    text: str
    gender: str = "m"
    plural: bool = False

    @property
    def agrees_feminine(self) -> bool:
        return self.gender == "f" or self.plural


class Phrasing:
    """Noun phrases and agreeing forms in one reply language.

    Parameters
    ----------
    language : {"en", "ar"}
    namer : callable
        ``namer(concept, language, form)`` -> display word or None (the memory's words).
    lexicon : optional
        A :class:`teachbot.language.Lexicon`; its ``gender`` / ``plural`` are
        used when present.
    """

    def __init__(self, language: str, namer: Namer, lexicon: Any = None) -> None:
        if language not in replies.LANGUAGES:
            raise ValueError(f"language must be one of {replies.LANGUAGES}, got {language!r}")
        self.language = language
        self.namer = namer
        self.lexicon = lexicon

    # ------------------------------------------------------------------ nouns

    def name(self, concept: str, form: str | None = None) -> str:
        return self.namer(concept, self.language, form) or concept.replace("_", " ")

    def noun(self, concept: str | None, *, word: str | None = None, plural: bool = False) -> Noun:
        """The Arabic noun for ``concept`` (or the user's ``word``) with its gender."""
        if word:
            text = word
        elif concept:
            text = self.namer(concept, "ar", None) or concept.replace("_", " ")
        else:
            text = "شيء"
        if text.startswith("ال") and len(text) > 4:
            text = text[2:]
        return Noun(text=text, gender=self.gender(concept, text), plural=plural)

    def gender(self, concept: str | None, text: str) -> str:
        lexicon_gender = getattr(self.lexicon, "gender", None)
        for key in (text, concept):
            if lexicon_gender is None or not key:
                continue
            try:
                got = lexicon_gender(key, "ar")
            except Exception:  # unknown to the lexicon: the form decides
                continue
            if got in ("f", "m"):
                return got
        return guess_gender(text)

    def plural(self, noun: Noun) -> str:
        lexicon_plural = getattr(self.lexicon, "plural", None)
        if lexicon_plural is not None:
            try:
                got = lexicon_plural(noun.text, "ar")
                if got and got != noun.text:
                    return got
            except Exception:
                pass
        if noun.text in _AR_PLURALS:
            return _AR_PLURALS[noun.text]
        if noun.text.endswith("ة"):
            return noun.text[:-1] + "ات"
        return noun.text + "ات"

    def noun_phrase(
        self,
        *,
        type: str | None = None,
        colour: str | None = None,
        shape: str | None = None,
        word: str | None = None,
        definite: bool = False,
        article: bool = True,
    ) -> str:
        """ "a red ball" / "the red mug" / "الكرة الحمراء"; ``word`` (the user's own
        noun) replaces the concept's name."""
        if word and self.language == "en":
            words = [w for w in ((self.name(colour) if colour else None), word) if w]
            text = " ".join(words)
            if definite:
                return f"the {text}"
            if article:
                return f"{'an' if text[:1] in 'aeiou' else 'a'} {text}"
            return text
        if word and self.language == "ar":
            noun = self.noun(type, word=word)
            colour_word = (
                self.name(colour, "feminine" if noun.agrees_feminine else "masculine")
                if colour
                else None
            )
            text = " ".join(w for w in (noun.text, colour_word) if w)
            if definite:
                return " ".join("ال" + w if not w.startswith("ال") else w for w in text.split(" "))
            return text
        return replies.noun_phrase(
            self.namer,
            self.language,
            type=type,
            colour=colour,
            shape=shape,
            article=article,
            definite=definite,
        )

    # ------------------------------------------------------------------ agreement

    def agreement(self, noun: Noun | None) -> dict[str, str]:
        """The agreeing forms for a template: ``h`` attached pronoun (ه / ها),
        ``t`` the feminine ending of a past verb (انزلقت),
        ``it`` (هو / هي), ``this`` (هذا / هذه), ``first`` (الأول / الأولى),
        ``not_`` (ليس / ليست)."""
        if self.language == "en":
            return {
                "h": "",
                "t": "",
                "it": "them" if noun and noun.plural else "it",
                "this": "these" if noun and noun.plural else "this",
                "first": "first",
                "not_": "not",
                "looks": "look" if noun and noun.plural else "looks",
            }
        feminine = noun is not None and noun.agrees_feminine
        return {
            "h": "ها" if feminine else "ه",
            "t": "ت" if feminine else "",
            "it": "هي" if feminine else "هو",
            "this": "هذه" if feminine else "هذا",
            "first": "الأولى" if feminine else "الأول",
            "not_": "ليست" if feminine else "ليس",
        }

    def verb(self, name: str, noun: Noun | None) -> str:
        """The verb of an action with its object pronoun ("grip" / أمسكها)."""
        table = replies.VERB_NAMES.get(name, replies.VERB_NAMES["find"])
        return table[self.language].format(**self.agreement(noun))

    def count(
        self,
        n: int,
        noun: Noun | None = None,
        *,
        concept: str | None = None,
        accusative: bool = False,
    ) -> str:
        """ "three objects" / ثلاثة أشياء / كرتان: a number with its counted noun.

        ``accusative`` for the object of a verb (أرى شيئين، أرى شيئا واحدا);
        the default is the nominative (كرتان، مكعب واحد).
        """
        if n < 0:
            raise ValueError(f"a count must be >= 0, got {n}")
        if self.language == "en":
            word = self.name(concept) if concept else "object"
            number = _EN_NUMBERS[n] if n < len(_EN_NUMBERS) else str(n)
            if n == 1:
                return f"one {word}"
            return f"{number} {_english_plural(word)}"
        noun = noun or self.noun(concept)
        if n == 0:
            return "لا " + noun.text
        if n == 1:
            if noun.gender == "f":
                return f"{noun.text} واحدة"
            if accusative:
                return f"{_accusative(noun.text)} واحدا"
            return f"{noun.text} واحد"
        if n == 2:
            stem = noun.text[:-1] + "ت" if noun.text.endswith("ة") else noun.text
            if stem.endswith("يء"):
                stem = stem[:-1] + "ئ"  # شيء -> شيئين: the hamza sits on a yaa seat
            return stem + ("ين" if accusative else "ان")
        if n <= 10:
            ones = _ONES_FOR_FEMININE if noun.gender == "f" else _ONES_FOR_MASCULINE
            return f"{ones[n]} {self.plural(noun)}"
        tanwin = "ً" if noun.text.endswith("ة") else "ًا"
        return f"{n} {noun.text}{tanwin}"


def _accusative(word: str) -> str:
    """The indefinite accusative of a masculine noun: مكعبا، شيئا."""
    if word.endswith("يء"):
        return word[:-1] + "ئا"
    if word.endswith(("ء", "ى", "ا")):
        return word
    return word + "ا"


def _english_plural(word: str) -> str:
    if word.endswith(("s", "x", "ch", "sh")):
        return word + "es"
    if word.endswith("y") and word[-2:-1] not in tuple("aeiou"):
        return word[:-1] + "ies"
    return word + "s"
