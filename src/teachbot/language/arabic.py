"""Arabic text: normalisation, clitic and suffix removal (seed 000 §2B).

Seed 000 tokenises the sentence and omits affixes added at the beginning of a
word (the article ال) or at its end before looking a word up. Here:

1. :func:`normalise` strips diacritics and tatweel (pyarabic), unifies the
   alef forms (أ إ آ ٱ -> ا), hamza seats (ؤ -> و,
   ئ -> ي) and taa marbuta (ة -> ه), so "أحمرُ" and "احمر" compare equal.
   The lexicon normalises its own forms the same way.
2. :func:`candidate_splits` lists the ways a normalised word can be read as
   ``prefixes + base + suffix``: the conjunctions و ف, the prepositions ب ل ك,
   the article ال (and لل = ل + ال), and the attached pronouns and number
   endings. The lexicon tries them in order and the first known base wins, so
   known forms always beat the stemmer.
3. :func:`light_stem` and :func:`root` (tashaphyne) are the last resort for a
   word no split explains.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

import pyarabic.araby as araby
from tashaphyne.stemming import ArabicLightStemmer

_LETTER_MAP = str.maketrans(
    {
        "أ": "ا",
        "إ": "ا",
        "آ": "ا",
        "ٱ": "ا",
        "ؤ": "و",
        "ئ": "ي",
        "ة": "ه",
        # Persian / Urdu look-alikes people type on some keyboards.
        "ی": "ي",
        "ک": "ك",
        "ە": "ه",
    }
)

ARABIC_LETTER = re.compile(r"[\u0621-\u064A\u0671-\u06D3\u06FA-\u06FF]")
_NON_WORD = re.compile(r"[^\u0621-\u064A\u0671-\u06D3\u06FA-\u06FF]+")

# Proclitics in the order they attach: conjunction, then preposition, then article.
CONJUNCTIONS = ("و", "ف")
PREPOSITIONS = ("ب", "ل", "ك")
ARTICLE = "ال"
# Enclitics (pronouns) and number / gender endings, longest first. "ه" is
# left out on purpose: after normalisation it is also the taa marbuta.
PRONOUN_SUFFIXES = ("هما", "هم", "هن", "كم", "كن", "ها", "نا", "ني", "ك", "ي")
# Number endings, and the alef of the indefinite accusative (أجد كوبا).
NUMBER_SUFFIXES = ("ات", "ون", "ين", "ان", "ا")
MIN_BASE = 2


def normalise(word: str) -> str:
    """Normalise Arabic spelling variants so equal words compare equal.

    Parameters
    ----------
    word : str
        A word or text in Arabic script (other characters pass through,
        except Arabic punctuation-like tatweel and diacritics, which go).

    Returns
    -------
    str
        The text without diacritics or tatweel, with unified alef,
        hamza seats and taa marbuta (written ``ه``).
    """
    if not isinstance(word, str):
        raise ValueError(f"normalise expects a str, got {type(word).__name__}")
    text = araby.strip_tashkeel(word)
    text = araby.strip_tatweel(text)
    # Dagger alef and other small marks pyarabic leaves in place.
    text = text.replace("\u0670", "").replace("\u0653", "").replace("\u0654", "")
    text = text.replace("\u0655", "")
    return text.translate(_LETTER_MAP)


@dataclass(frozen=True)
class Split:
    """One reading of a normalised word as clitics around a base.

    Attributes
    ----------
    base : str
        The word without the removed affixes.
    conjunction : str
        ``"و"``, ``"ف"`` or ``""``.
    preposition : str
        ``"ب"``, ``"ل"``, ``"ك"`` or ``""``; an attached preposition makes
        the word the object of a prepositional phrase ("بالمطبخ" = in the kitchen).
    article : bool
        Whether the article ال was attached (the word is definite).
    suffix : str
        The removed ending ("ها" in أحضرها = bring it), or ``""``.
    """

    base: str
    conjunction: str = ""
    preposition: str = ""
    article: bool = False
    suffix: str = ""

    @property
    def pronoun(self) -> bool:
        """True when the removed ending is an attached pronoun (an object "it")."""
        return self.suffix in PRONOUN_SUFFIXES or self.suffix == "ه"


def _prefix_readings(word: str) -> list[tuple[str, str, bool, str]]:
    """All ``(conjunction, preposition, article, rest)`` readings of ``word``."""
    readings = [("", "", False, word)]
    for conj in ("", *CONJUNCTIONS):
        if conj and not word.startswith(conj):
            continue
        after_conj = word[len(conj) :]
        for prep in ("", *PREPOSITIONS):
            if prep and not after_conj.startswith(prep):
                continue
            after_prep = after_conj[len(prep) :]
            # ل + ال is written لل: the alef of the article drops.
            if prep == "ل" and after_prep.startswith("ل") and len(after_prep) - 1 >= MIN_BASE:
                readings.append((conj, prep, True, after_prep[1:]))
            if after_prep.startswith(ARTICLE) and len(after_prep) - 2 >= MIN_BASE:
                readings.append((conj, prep, True, after_prep[2:]))
            if (conj or prep) and len(after_prep) >= MIN_BASE:
                readings.append((conj, prep, False, after_prep))
    return readings


@lru_cache(maxsize=8192)
def candidate_splits(word: str) -> tuple[Split, ...]:
    """List readings of a normalised word, the least stripped first.

    Parameters
    ----------
    word : str
        A normalised Arabic word (see :func:`normalise`).

    Returns
    -------
    tuple of Split
        The word itself first, then readings with proclitics removed, then
        with an ending removed as well. Bases shorter than two letters are
        never produced.
    """
    seen: set[tuple[str, str, str, bool, str]] = set()
    out: list[Split] = []

    def add(split: Split) -> None:
        key = (split.base, split.conjunction, split.preposition, split.article, split.suffix)
        if key not in seen and len(split.base) >= MIN_BASE:
            seen.add(key)
            out.append(split)

    readings = _prefix_readings(word)
    readings.sort(key=lambda r: len(r[0]) + len(r[1]) + (2 if r[2] else 0))
    for conj, prep, article, rest in readings:
        add(Split(rest, conj, prep, article))
    for suffixes in ((*PRONOUN_SUFFIXES, "ه"), NUMBER_SUFFIXES):
        for conj, prep, article, rest in readings:
            for suffix in suffixes:
                if rest.endswith(suffix) and len(rest) - len(suffix) >= MIN_BASE:
                    base = rest[: -len(suffix)]
                    add(Split(base, conj, prep, article, suffix))
                    # A taa marbuta becomes ت before a suffix: كرتها -> كره + ها.
                    if base.endswith("ت"):
                        add(Split(base[:-1] + "ه", conj, prep, article, suffix))
    return tuple(out)


_STEMMER = ArabicLightStemmer()


@lru_cache(maxsize=8192)
def light_stem(word: str) -> str:
    """Tashaphyne's light stem of a normalised word (article and affixes removed)."""
    if not word:
        return word
    _STEMMER.light_stem(word)
    return normalise(_STEMMER.get_stem() or word)


@lru_cache(maxsize=8192)
def root(word: str) -> str:
    """Tashaphyne's root of a normalised word; roots are steadier than stems.

    ``الحمراء`` and ``أحمر`` both give ``حمر`` (see docs/ARCHITECTURE.md).
    """
    if not word:
        return word
    _STEMMER.light_stem(word)
    return normalise(_STEMMER.get_root() or word)


def words(text: str) -> list[str]:
    """Split normalised Arabic text into words (everything not a letter separates)."""
    return [w for w in _NON_WORD.split(normalise(text)) if w]


# Function words, normalised. They are never reported as unknown.
DEMONSTRATIVES = frozenset(normalise(w) for w in ("هذا", "هذه", "ذلك", "تلك", "هذي", "ذاك", "هاذا"))
PRONOUNS = frozenset(
    normalise(w) for w in ("هو", "هي", "هم", "إياه", "إياها", "إنه", "إنها", "انه", "انها")
)
DETERMINERS = frozenset({"ال"})
COPULAS = frozenset(
    normalise(w)
    for w in ("يكون", "تكون", "كان", "كانت", "يوجد", "توجد", "موجود", "موجودة", "يقع", "تقع")
)
LOCATIVE_PREPOSITIONS = frozenset(
    normalise(w)
    for w in (
        "في",
        "على",
        "فوق",
        "تحت",
        "داخل",
        "بجانب",
        "جانب",
        "عند",
        "قرب",
        "بقرب",
        "أمام",
        "خلف",
        "وسط",
        "قرب",
        "بين",
        "علي",
    )
)
GOAL_PREPOSITIONS = frozenset(normalise(w) for w in ("إلى", "الى", "نحو", "لـ"))
SOURCE_PREPOSITIONS = frozenset(normalise(w) for w in ("من",))
USED_FOR = frozenset(
    normalise(w)
    for w in (
        "يستخدم",
        "تستخدم",
        "يستعمل",
        "تستعمل",
        "نستخدم",
        "نستعمل",
        "استخدم",
        "يستخدمه",
        "مستخدم",
        "مستخدمة",
        "تستخدمها",
        "يستخدمها",
        "للاستخدام",
        "فائدة",
        "وظيفة",
    )
)
POLITE_PHRASES = tuple(
    tuple(normalise(w) for w in phrase.split())
    for phrase in (
        "من فضلك",
        "من فضلكم",
        "من فضلكِ",
        "لو سمحت",
        "لو سمحتي",
        "لو سمحتم",
        "رجاء",
        "رجاءً",
        "أرجوك",
        "أرجو",
        "ارجوك",
        "اذا سمحت",
        "إذا سمحت",
        "بليز",
        "يا روبوت",
        "يا",
        "روبوت",
        "الروبوت",
        "شكرا",
        "شكراً",
    )
)
AUXILIARIES = frozenset(
    normalise(w)
    for w in (
        "هل",
        "يمكنك",
        "تستطيع",
        "ممكن",
        "أن",
        "ان",
        "أريد",
        "اريد",
        "أريدك",
        "أود",
        "لي",
        "لنا",
        "الآن",
        "الان",
        "فقط",
        "بسرعة",
        "و",
        "ثم",
        "انت",
        "أنت",
        "أنا",
        "انا",
        "قد",
        "لقد",
        "رجاء",
        "عن",
        "مرة",
        "أخرى",
        "اخري",
        "هنا",
        "هناك",
        "أيضا",
        "ايضا",
        "جيدا",
        "أرى",
        "أجد",
        "أخبرني",
        "اخبرني",
        "قل",
        "نجد",
        "تعرف",
        "تعرفه",
        "تعرفها",
        "أعرف",
        "تعرفين",
        "الذي",
        "التي",
        "كل",
        "بعض",
    )
)
FOR_WORDS = frozenset(normalise(w) for w in ("لكي", "كي", "لأجل"))
FILLERS = frozenset(normalise(w) for w in ("امم", "اممم", "ممم", "اه", "آه", "يعني"))
# Multi-word prepositions, read as one word of the given role.
PREPOSITION_PHRASES = (
    (tuple(normalise(w) for w in "إلى جانب".split()), "loc"),
    (tuple(normalise(w) for w in "بالقرب من".split()), "loc"),
    (tuple(normalise(w) for w in "من أجل".split()), "for"),
    (tuple(normalise(w) for w in "على أنه".split()), "aux"),  # "as": تعلمه على أنه كوب
    (tuple(normalise(w) for w in "على أنها".split()), "aux"),
)
SEE_WORDS = frozenset(normalise(w) for w in ("ترى", "تري", "تشاهد", "رأيت", "ترين"))
NAME_INTRODUCERS = (
    (normalise("اسمي"),),
    (normalise("أنا"),),
    (normalise("انا"),),
    (normalise("ادعى"),),
    (normalise("نادني"),),
)
QUESTION_PARTICLES = frozenset(normalise(w) for w in ("هل", "أ"))
NEGATIONS = frozenset(normalise(w) for w in ("ليس", "ليست", "لم", "لن", "غير"))


# -- gender and number ---------------------------------------------------------------
GENDERS = ("f", "m")
_FEMININE_ENDINGS = ("ة", "ى", "اء")


def head_word(word: str) -> str:
    """The first word of a phrase without diacritics and the article: the head of
    an idafa (غرفة النوم -> غرفة) is what a reply agrees with."""
    if not isinstance(word, str):
        raise ValueError(f"expected an Arabic word as a str, got {type(word).__name__}")
    parts = araby.strip_tatweel(araby.strip_tashkeel(word)).split()
    head = parts[0] if parts else ""
    for prefix in ("وال", "فال", "بال", "كال", "ال"):
        if head.startswith(prefix) and len(head) - len(prefix) >= MIN_BASE:
            return head[len(prefix) :]
    return head


def guess_gender(word: str) -> str:
    """Grammatical gender of an Arabic noun guessed from its form.

    Feminine ("f") when the head word ends in taa marbuta (ة, or ه once
    normalised), alef maqsura (ى) or alef + hamza (اء); masculine ("m")
    otherwise. The article and a following idafa noun are ignored (الكرة,
    غرفة النوم -> f). For learned words; the lexicon records the gender of
    the seed nouns, exceptions included (ماء m, أرض f).

    Parameters
    ----------
    word : str
        An Arabic word or phrase (diacritics allowed).

    Returns
    -------
    str
        "f" or "m".

    Examples
    --------
    >>> guess_gender("كرة"), guess_gender("صندوق"), guess_gender("الحمراء")
    ('f', 'm', 'f')
    """
    head = head_word(word)
    if head.endswith(_FEMININE_ENDINGS) or (len(head) >= 3 and head.endswith("ه")):
        return "f"
    return "m"


def dual(word: str) -> str:
    """The dual (nominative) of an Arabic noun or phrase: كرة -> كرتان, كوب -> كوبان.

    A final taa marbuta opens to ت before the ending. In an idafa the head
    takes the construct dual without its nun (غرفة النوم -> غرفتا النوم).
    """
    parts = araby.strip_tatweel(araby.strip_tashkeel(word)).split()
    if not parts:
        raise ValueError("dual needs a non-empty Arabic word")
    head, rest = parts[0], parts[1:]
    stem = head[:-1] + "ت" if head.endswith(("ة", "ه")) else head
    if stem.endswith("ى"):
        stem = stem[:-1] + "ي"
    # In an idafa the dual loses its nun: غرفتا النوم.
    return " ".join([stem + ("ا" if rest else "ان"), *rest])


def sound_plural(word: str) -> str | None:
    """The sound feminine plural (-ات) of a noun ending in taa marbuta, else None.

    كرة -> كرات, سيارة -> سيارات. Broken plurals (كوب -> أكواب) cannot be
    derived: the lexicon lists them (:meth:`teachbot.language.Lexicon.plural`).
    """
    parts = araby.strip_tatweel(araby.strip_tashkeel(word)).split()
    if not parts or not parts[0].endswith("ة"):
        return None
    return " ".join([parts[0][:-1] + "ات", *parts[1:]])
