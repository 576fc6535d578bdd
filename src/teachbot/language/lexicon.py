"""The lexicon: surface words in English and Arabic -> concepts of the vocabulary.

Built from :data:`teachbot.knowledge.vocabulary.SEED_VOCABULARY` (or any
sequence of :class:`~teachbot.knowledge.vocabulary.VocabularyEntry`, e.g. one
read back from the knowledge store) plus words learned in dialogue, given as
``(word, language, concept)`` triples.

Look-up order for one token, first hit wins:

1. the exact normalised form, learned words before seed words;
2. (Arabic) the form with clitics and endings removed, least stripped first
   (:func:`teachbot.language.arabic.candidate_splits`);
   (English) light inflection removal (:func:`teachbot.language.english.inflection_candidates`);
3. (Arabic) tashaphyne's light stem, then its root, compared with the stems
   and roots of the known forms -- only when exactly one concept answers.

So known forms always beat the stemmer (issue 5; DESIGN: "bare كرة stems badly").
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from teachbot.knowledge.vocabulary import (
    AR_GENDER,
    AR_PLURAL,
    HOUSEHOLD_NOUNS,
    KINDS,
    SEED_VOCABULARY,
    VocabularyEntry,
)
from teachbot.language import arabic, english

LANGUAGES = ("en", "ar")
# Indexes of vocabularies already built in this process, by their entries (the
# seed vocabulary, or entries read back from the knowledge store): building one
# costs ~15 ms, copying it ~0.2 ms (see Lexicon._restore).
_SEED_INDEX: dict[tuple, tuple] = {}
_INDEX_CACHE_SIZE = 4
# Kinds the Arabic stem / root fallback may guess; verbs and question words are
# short and closed, a guessed root there does more harm than good.
_STEMMABLE_KINDS = frozenset({"colour", "shape", "type", "place", "size"})
# Kinds of word that never take the article ال: a reading with it is wrong.
_NO_ARTICLE_KINDS = frozenset({"verb", "question"})


@dataclass(frozen=True)
class Sense:
    """One meaning of a word.

    Attributes
    ----------
    concept : str
        Concept id ("red", "ball").
    kind : str
        The concept's kind ("colour", "type", ...).
    how : str
        How the word was matched: "learned", "exact", "clitic", "inflection",
        "stem" or "root".
    """

    concept: str
    kind: str
    how: str = "exact"


@dataclass(frozen=True)
class Analysis:
    """A token after look-up.

    Attributes
    ----------
    senses : tuple of Sense
        Meanings, best first; empty when the word is unknown.
    base : str
        The normalised form that matched (without clitics), or the
        normalised token when nothing matched.
    preposition : str
        An attached Arabic preposition ("ب", "ل", "ك"), else "".
    article : bool
        Whether an article (ال) was attached.
    pronoun : bool
        Whether an object pronoun was attached (أحضرها = bring it).
    """

    senses: tuple[Sense, ...]
    base: str
    preposition: str = ""
    article: bool = False
    pronoun: bool = False


def _check_language(language: str) -> str:
    if language not in LANGUAGES:
        raise ValueError(f"language must be one of {LANGUAGES}, got {language!r}")
    return language


def normalise_phrase(text: str, language: str) -> tuple[str, ...]:
    """Normalised words of a (possibly multi-word) form in ``language``."""
    _check_language(language)
    if language == "ar":
        return tuple(arabic.words(text))
    out: list[str] = []
    for raw in english.normalise(text).replace("-", " ").split():
        out.extend(english.expand(raw.strip(".,!?;:")))
    return tuple(w for w in out if w)


@dataclass
class Lexicon:
    """Bilingual word -> concept look-up.

    Parameters
    ----------
    entries : sequence of VocabularyEntry, optional
        The vocabulary; :data:`SEED_VOCABULARY` by default.
    learned : iterable of (word, language, concept), optional
        Words learned in dialogue. ``concept`` must be in ``entries`` or be
        given with :meth:`add` and an explicit kind.

    Examples
    --------
    >>> lex = Lexicon()
    >>> lex.lookup("الحمراء", "ar")[0].concept
    'red'
    """

    entries: Sequence[VocabularyEntry] = SEED_VOCABULARY
    learned: Iterable[tuple[str, str, str]] = ()
    _by_concept: dict[str, VocabularyEntry] = field(init=False, repr=False)
    _words: dict[str, dict[str, list[Sense]]] = field(init=False, repr=False)
    _phrases: dict[str, dict[str, list[tuple[tuple[str, ...], Sense]]]] = field(
        init=False, repr=False
    )
    _stems: dict[str, set[tuple[str, str]]] = field(init=False, repr=False)
    _roots: dict[str, set[tuple[str, str]]] = field(init=False, repr=False)
    _learned_kinds: dict[str, str] = field(init=False, repr=False)
    _learned_list: list[tuple[str, str, str]] = field(init=False, repr=False)
    _genders: dict[str, str] = field(init=False, repr=False)
    _plurals: dict[str, str] = field(init=False, repr=False)
    _nouns: dict[str, set[str]] = field(init=False, repr=False)
    _noun_lines: dict[tuple[str, str], int] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        try:
            key: tuple | None = tuple(self.entries)
            cached = _SEED_INDEX.get(key)
        except TypeError:  # unhashable entries: validated (and refused) by the build
            key, cached = None, None
        if cached is None:
            self._build_index()
            if key is not None:
                if len(_SEED_INDEX) >= _INDEX_CACHE_SIZE:
                    _SEED_INDEX.pop(next(iter(_SEED_INDEX)))
                _SEED_INDEX[key] = self._snapshot()
        else:
            self._restore(cached)
        self._learned_kinds = {}
        self._learned_list = []
        learned, self.learned = list(self.learned), ()
        for item in learned:
            if not (isinstance(item, tuple | list) and len(item) == 3):
                raise ValueError(
                    f"learned words must be (word, language, concept) triples, got {item!r}"
                )
            self.add(*item)

    # -- building -----------------------------------------------------------------
    def _build_index(self) -> None:
        self._genders = {arabic.normalise(k): v for k, v in AR_GENDER.items()}
        self._plurals = {arabic.normalise(k): v for k, v in AR_PLURAL.items()}
        self._nouns = {lang: set() for lang in LANGUAGES}
        self._noun_lines = {}
        for line, (en_forms, ar_forms, gender) in enumerate(HOUSEHOLD_NOUNS):
            self._nouns["en"].update(english.normalise(w) for w in en_forms)
            for form in en_forms:
                self._noun_lines.setdefault(("en", english.normalise(form)), line)
            for form in ar_forms:
                self._nouns["ar"].add(arabic.normalise(form))
                self._genders.setdefault(arabic.normalise(form), gender)
                self._noun_lines.setdefault(("ar", arabic.normalise(form)), line)
        self._by_concept = {}
        self._words = {lang: defaultdict(list) for lang in LANGUAGES}
        self._phrases = {lang: defaultdict(list) for lang in LANGUAGES}
        self._stems = defaultdict(set)
        self._roots = defaultdict(set)
        for entry in self.entries:
            if not isinstance(entry, VocabularyEntry):
                raise ValueError(
                    f"Lexicon entries must be VocabularyEntry, got {type(entry).__name__}"
                )
            if entry.kind not in KINDS:
                raise ValueError(f"entry {entry.concept!r} has kind {entry.kind!r}; known: {KINDS}")
            if entry.concept in self._by_concept:
                raise ValueError(f"concept id {entry.concept!r} appears twice in the vocabulary")
            self._by_concept[entry.concept] = entry
            for language, forms in (("en", entry.en), ("ar", entry.ar)):
                for form in forms:
                    self._index(form, language, Sense(entry.concept, entry.kind))

    def _snapshot(self) -> tuple:
        return (
            dict(self._genders), dict(self._plurals), {k: set(v) for k, v in self._nouns.items()},
            dict(self._noun_lines), dict(self._by_concept),
            {lang: {w: list(b) for w, b in t.items()} for lang, t in self._words.items()},
            {lang: {w: list(b) for w, b in t.items()} for lang, t in self._phrases.items()},
            {k: set(v) for k, v in self._stems.items()},
            {k: set(v) for k, v in self._roots.items()},
        )  # fmt: skip

    def _restore(self, cached: tuple) -> None:
        """Copy the seed index (built once per process: the seed data is constant);
        the copies are this lexicon's own, so learned words never leak between them."""
        genders, plurals, nouns, noun_lines, by_concept, words, phrases, stems, roots = cached
        self._genders, self._plurals = dict(genders), dict(plurals)
        self._noun_lines = noun_lines  # never changed after the build
        self._nouns = {k: set(v) for k, v in nouns.items()}
        self._by_concept = dict(by_concept)
        self._words = {
            lang: defaultdict(list, {w: list(b) for w, b in t.items()}) for lang, t in words.items()
        }
        self._phrases = {
            lang: defaultdict(list, {w: list(b) for w, b in t.items()})
            for lang, t in phrases.items()
        }
        self._stems = defaultdict(set, {k: set(v) for k, v in stems.items()})
        self._roots = defaultdict(set, {k: set(v) for k, v in roots.items()})

    def _index(self, form: str, language: str, sense: Sense, *, first: bool = False) -> None:
        words = normalise_phrase(form, language)
        if not words:
            return
        if len(words) == 1:
            bucket = self._words[language][words[0]]
            if sense not in bucket:
                bucket.insert(0, sense) if first else bucket.append(sense)
            if language == "ar" and sense.kind in _STEMMABLE_KINDS and len(words[0]) >= 3:
                self._stems[arabic.light_stem(words[0])].add((sense.concept, sense.kind))
                self._roots[arabic.root(words[0])].add((sense.concept, sense.kind))
        else:
            bucket = self._phrases[language][words[0]]
            item = (words, sense)
            if item not in bucket:
                bucket.insert(0, item) if first else bucket.append(item)
                # Longest phrases are tried first.
                bucket.sort(key=lambda p: -len(p[0]))

    def add(self, word: str, language: str, concept: str, *, kind: str | None = None) -> None:
        """Add a learned word (it wins over seed words with the same form).

        Parameters
        ----------
        word : str
            The surface form as the user said it (one or more words).
        language : {"en", "ar"}
        concept : str
            The concept id it names.
        kind : str, optional
            Needed only when ``concept`` is not in the vocabulary (a new type,
            say); defaults to the concept's own kind.
        """
        if not isinstance(word, str) or not word.strip():
            raise ValueError(f"a learned word must be a non-empty str, got {word!r}")
        _check_language(language)
        if not isinstance(concept, str) or not concept:
            raise ValueError(f"a learned word needs a concept id str, got {concept!r}")
        if kind is None:
            if concept in self._by_concept:
                kind = self._by_concept[concept].kind
            else:
                kind = self._learned_kinds.get(concept, "type")
        if kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
        self._learned_kinds.setdefault(concept, kind)
        self._learned_list.append((word, language, concept))
        self._index(word, language, Sense(concept, kind, "learned"), first=True)

    def set_gender(self, word: str, gender: str) -> None:
        """Record the gender of an Arabic word (e.g. learned by asking the user once).

        Parameters
        ----------
        word : str
            The Arabic noun as said (article and diacritics allowed).
        gender : {"f", "m"}
        """
        if gender not in arabic.GENDERS:
            raise ValueError(f"gender must be one of {arabic.GENDERS}, got {gender!r}")
        key = self._gender_key(word)
        if not key:
            raise ValueError(f"set_gender needs an Arabic word, got {word!r}")
        self._genders[key] = gender

    # -- gender and number ------------------------------------------------------------
    @staticmethod
    def _gender_key(word: str) -> str:
        return " ".join(
            arabic.normalise(arabic.head_word(w)) if k == 0 else arabic.normalise(w)
            for k, w in enumerate(word.split())
        )

    def _arabic_form(self, concept_or_word: str) -> str:
        """The Arabic display form of a concept id, or the word itself."""
        if not isinstance(concept_or_word, str) or not concept_or_word.strip():
            raise ValueError(f"expected a concept id or a word, got {concept_or_word!r}")
        if arabic.ARABIC_LETTER.search(concept_or_word):
            return concept_or_word
        if concept_or_word in self._by_concept or concept_or_word in self._learned_kinds:
            return self.name(concept_or_word, "ar")
        # An English word: its concept's Arabic name, if it has one.
        senses = self.lookup(concept_or_word, "en")
        noun = next((s for s in senses if s.kind in ("type", "place", "category")), None)
        if noun is not None:
            return self.name(noun.concept, "ar")
        return self.noun_form(concept_or_word, "ar") or concept_or_word  # "phone" -> هاتف

    def gender(self, concept_or_word: str, language: str = "ar") -> str:
        """Grammatical gender of a noun: "f" or "m".

        Parameters
        ----------
        concept_or_word : str
            A concept id ("ball", a learned id), an Arabic word as said
            (الكرة, كرات, غرفة النوم) or an English word (its concept's Arabic
            name is used).
        language : {"ar", "en"}
            English nouns have no grammatical gender: "m" (the unmarked form).

        Returns
        -------
        str
            The recorded gender of the form (seed data, :meth:`set_gender`),
            else that of the concept the word names, else
            :func:`teachbot.language.arabic.guess_gender` of its form.

        Examples
        --------
        >>> lex = Lexicon()
        >>> lex.gender("ball"), lex.gender("الكوب"), lex.gender("كرات")
        ('f', 'm', 'f')
        """
        _check_language(language)
        form = self._arabic_form(concept_or_word)
        if language == "en" or not arabic.ARABIC_LETTER.search(form):
            return "m"
        key = self._gender_key(form)
        if key in self._genders:
            return self._genders[key]
        # Another form of a known noun (كرات, بالكرة): the gender of its singular.
        if " " not in key:
            analysis = self.analyse(key, "ar")
            if analysis.base in self._genders:
                return self._genders[analysis.base]
            noun = next(
                (s for s in analysis.senses if s.kind in ("type", "place", "category")), None
            )
            if noun is not None:
                singular = self._gender_key(self.name(noun.concept, "ar"))
                if singular in self._genders:
                    return self._genders[singular]
        return arabic.guess_gender(form)

    def plural(self, concept_or_word: str, language: str = "ar") -> str:
        """Plural of a noun (Arabic: listed broken plural or sound -ات; English: +s).

        Parameters
        ----------
        concept_or_word : str
            Concept id or word, as for :meth:`gender`.
        language : {"ar", "en"}

        Returns
        -------
        str
            The plural form; for an Arabic noun with no listed plural and no
            taa marbuta, the singular itself (a reply then counts with the
            singular: عدد ٣ من ...).
        """
        _check_language(language)
        if language == "en":
            word = (
                self.name(concept_or_word, "en")
                if concept_or_word in self._by_concept
                else (concept_or_word)
            )
            if word.endswith(("s", "x", "ch", "sh")):
                return word + "es"
            if word.endswith("y") and word[-2:-1] not in tuple("aeiou"):
                return word[:-1] + "ies"
            return word + "s"
        form = self._arabic_form(concept_or_word)
        parts = form.split()
        key = arabic.normalise(arabic.head_word(parts[0]))
        if key in self._plurals:
            return " ".join([self._plurals[key], *parts[1:]])
        return arabic.sound_plural(form) or form

    def dual(self, concept_or_word: str) -> str:
        """Arabic dual of a noun: ``ball`` -> كرتان, كوب -> كوبان."""
        return arabic.dual(self._arabic_form(concept_or_word))

    # -- nouns without a concept ----------------------------------------------------
    def is_noun(self, word: str, language: str) -> bool:
        """Whether a word with no concept is still known to be a noun.

        English: the household noun list (:data:`HOUSEHOLD_NOUNS`), then
        lemminflect's dictionary (it ships in its wheel: no download), which
        knows most English nouns ("umbrella", "stapler"). Arabic: the
        household list, with clitics removed (هاتفي, بالمنشفة); an Arabic
        noun outside the list is told by its position in the parser.
        """
        _check_language(language)
        if language == "ar":
            table = self._nouns["ar"]
            return any(
                split.base in table for split in arabic.candidate_splits(arabic.normalise(word))
            )
        word = english.normalise(word)
        table = self._nouns["en"]
        if word in table or any(c in table for c in english.inflection_candidates(word)):
            return True
        return english.dictionary_noun(word)

    def noun_form(self, word: str, language: str) -> str | None:
        """A household noun without a concept in another language: ``noun_form("phone",
        "ar")`` -> "هاتف", ``noun_form("الهاتف", "en")`` -> "phone" (first listed form).

        Returns None for a word not in the household list. A reply in Arabic
        about "the phone" can so name it, and agree with its gender.
        """
        _check_language(language)
        if not isinstance(word, str) or not word.strip():
            raise ValueError(f"noun_form needs a word, got {word!r}")
        line = None
        if arabic.ARABIC_LETTER.search(word):
            for split in arabic.candidate_splits(arabic.normalise(word)):
                line = self._noun_lines.get(("ar", split.base))
                if line is not None:
                    break
        else:
            key = english.normalise(word)
            line = self._noun_lines.get(("en", key))
            for candidate in english.inflection_candidates(key):
                line = line if line is not None else self._noun_lines.get(("en", candidate))
        if line is None:
            return None
        en_forms, ar_forms, _gender = HOUSEHOLD_NOUNS[line]
        return (en_forms if language == "en" else ar_forms)[0]

    # -- queries --------------------------------------------------------------------
    @property
    def learned_words(self) -> list[tuple[str, str, str]]:
        """The ``(word, language, concept)`` triples added so far."""
        return list(self._learned_list)

    def entry(self, concept: str) -> VocabularyEntry | None:
        """The vocabulary entry of ``concept``, or None (e.g. a learned concept)."""
        return self._by_concept.get(concept)

    def kind_of(self, concept: str) -> str | None:
        """The kind of a concept id, seed or learned; None when unknown."""
        entry = self._by_concept.get(concept)
        return entry.kind if entry else self._learned_kinds.get(concept)

    def name(self, concept: str, language: str) -> str:
        """Display name of a concept in a language (first listed form; id otherwise)."""
        _check_language(language)
        entry = self._by_concept.get(concept)
        if entry:
            forms = entry.en if language == "en" else entry.ar
            if forms:
                return forms[0]
        for word, lang, learned_concept in reversed(self._learned_list):
            if learned_concept == concept and lang == language:
                return word
        return concept.replace("_", " ")

    def forms(self, language: str) -> list[tuple[str, str, str]]:
        """Every known surface form in a language as ``(form, concept, kind)``.

        Seed forms as written in the vocabulary (first form of each concept
        first), then learned words; e.g. to build a speech-recognition grammar.
        """
        _check_language(language)
        out: list[tuple[str, str, str]] = []
        for entry in self.entries:
            for form in entry.en if language == "en" else entry.ar:
                out.append((form, entry.concept, entry.kind))
        for word, lang, concept in self._learned_list:
            if lang == language:
                out.append((word, concept, self.kind_of(concept) or "type"))
        return out

    def phrases_starting(self, word: str, language: str) -> list[tuple[tuple[str, ...], Sense]]:
        """Multi-word forms whose first normalised word is ``word``, longest first."""
        return list(self._phrases[_check_language(language)].get(word, ()))

    def lookup(self, token: str, language: str) -> list[Sense]:
        """Meanings of one token, best first (empty list: unknown word).

        Parameters
        ----------
        token : str
            One word as typed (any case, with or without Arabic diacritics
            and clitics).
        language : {"en", "ar"}

        Returns
        -------
        list of Sense
        """
        if not isinstance(token, str):
            raise ValueError(f"lookup expects a str token, got {type(token).__name__}")
        return list(self.analyse(token, language).senses)

    def analyse(self, token: str, language: str) -> Analysis:
        """Look a token up and say which clitics it carried (see :class:`Analysis`)."""
        _check_language(language)
        if language == "ar":
            return self._analyse_arabic(arabic.normalise(token))
        return self._analyse_english(english.normalise(token))

    def _analyse_english(self, word: str) -> Analysis:
        table = self._words["en"]
        if word in table:
            return Analysis(tuple(table[word]), word)
        if word in self._nouns["en"]:
            return Analysis((), word)  # "glasses" are not two glasses (a cup)
        for candidate in english.inflection_candidates(word):
            if candidate in table:
                senses = tuple(
                    s if s.how == "learned" else Sense(s.concept, s.kind, "inflection")
                    for s in table[candidate]
                )
                return Analysis(senses, candidate)
        return Analysis((), word)

    def _analyse_arabic(self, word: str) -> Analysis:
        table = self._words["ar"]
        for split in arabic.candidate_splits(word):
            if split.base in table:
                kinds = {s.kind for s in table[split.base]}
                if split.article and (
                    kinds <= _NO_ARTICLE_KINDS or (split.suffix and kinds <= {"answer"})
                ):
                    # التذكرة is a ticket, not ال + تذكر (remember) + ه; الصحون are
                    # plates, not ال + صح (right) + ون.
                    continue
                how = "exact" if split.base == word else "clitic"
                senses = tuple(
                    s if s.how == "learned" else Sense(s.concept, s.kind, how)
                    for s in table[split.base]
                )
                return Analysis(senses, split.base, split.preposition, split.article, split.pronoun)
        if any(split.base in self._nouns["ar"] for split in arabic.candidate_splits(word)):
            return Analysis((), word)  # a known noun: never a stemmer's guess (وسادة is not سود)
        if len(word) >= 3:
            splits = arabic.candidate_splits(word)
            first = splits[0] if splits else arabic.Split(word)
            # Strip only the clitics we are sure of before asking the stemmer.
            best = next((s for s in splits if not s.suffix and (s.article or s.preposition)), first)
            for index, how, key in (
                (self._stems, "stem", arabic.light_stem(best.base)),
                (self._roots, "root", arabic.root(best.base)),
            ):
                hits = index.get(key, set())
                if how == "root":
                    # Roots guess well for colour forms (حمر for الحمراء / أحمر) but
                    # turn names into objects elsewhere (سارة -> سيارة).
                    hits = {hit for hit in hits if hit[1] == "colour"}
                if len(hits) == 1 and len(best.base) >= 4:
                    concept, kind = next(iter(hits))
                    return Analysis(
                        (Sense(concept, kind, how),),
                        best.base,
                        best.preposition,
                        best.article,
                        False,
                    )
        return Analysis((), word)
