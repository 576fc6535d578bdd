"""Reading utterances: parsing, the lexicon of learned words, and filling a
command's slots from words learned since it was parsed.

:class:`Reading` is the part of the session that turns text into a
:class:`~teachbot.types.Command`; it holds nothing of the conversation.
"""

from __future__ import annotations

import traceback
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from teachbot.dialogue.ports import Memory
from teachbot.dialogue.referents import words_of
from teachbot.dialogue.seeing import View
from teachbot.types import Command, Intent

__all__ = ["MAX_UTTERANCE_CHARS", "Reading", "default_parse", "script_language"]

#: Utterances longer than this are cut before parsing (a pasted book should
#: not stall the robot); the reply still comes.
MAX_UTTERANCE_CHARS = 2000

_SLOT_OF_KIND = {"colour": "colour", "shape": "shape", "place": "place", "size": "size"}


def default_parse() -> Callable[..., Command] | None:
    """:func:`teachbot.language.parse`, or None when the language layer is absent."""
    try:
        from teachbot.language import parse  # type: ignore[attr-defined]
    except ImportError:  # the language layer is not there (yet)
        return None
    return parse


def script_language(text: str, default: str) -> str:
    """The language the letters of ``text`` are in ("en" / "ar"), else ``default``."""
    try:
        from teachbot.language.detect import detect_language
    except ImportError:
        arabic = sum(1 for ch in text if "\u0600" <= ch <= "\u06ff")
        latin = sum(1 for ch in text if ch.isascii() and ch.isalpha())
        if arabic == latin:
            return default
        return "ar" if arabic > latin else "en"
    return detect_language(text, default=default)


class Reading:
    """Parsing for the session (mixed into :class:`~teachbot.dialogue.session.Session`)."""

    store: Memory
    parse: Callable[..., Command] | None
    lexicon: Any
    default_language: str
    last_error: str | None
    view: View
    _names: dict[tuple[str, str, str | None], str | None]

    def read(self, text: str) -> Command:
        """Parse a whole utterance (cut to :data:`MAX_UTTERANCE_CHARS`); a parser
        failure gives an UNKNOWN command and is kept in ``last_error``."""
        clipped = text[:MAX_UTTERANCE_CHARS]
        from_script = script_language(clipped, self.default_language)
        if self.parse is None:
            raise ValueError("no parser available: pass parse= or install teachbot.language")
        try:
            command = self.parse(clipped, self.lexicon, language=from_script)
        except Exception:  # a parser bug must not silence the robot
            self.last_error = traceback.format_exc()
            command = Command(text=clipped, language=from_script, intent=Intent.UNKNOWN)
        if not any(ch.isalpha() for ch in clipped):
            command = replace(command, language=self.default_language)
        return command

    def parse_text(self, text: str, language: str) -> Command | None:
        """Parse a piece of an utterance (a correction's tail), or None."""
        if self.parse is None or not text.strip():
            return None
        try:
            return self.resolve_words(self.parse(text, self.lexicon, language=language))
        except Exception:
            return None

    def reparse(self, command: Command) -> Command:
        """After learning words, read a postponed command again."""
        if self.parse is not None and command.text:
            try:
                fresh = self.parse(command.text, self.lexicon, language=command.language)
                return self.with_word(self.resolve_words(fresh))
            except Exception:
                pass
        return self.resolve_words(command)

    def resolve_words(self, command: Command) -> Command:
        """Fill empty slots from unknown words the store has learned since parsing."""
        if not command.unknown_words:
            return command
        obj = replace(command.object)
        left = []
        for word in command.unknown_words:
            concept = self.store.concept_for_word(word, command.language)
            kind = self.store.kind_of(concept) if concept else None
            if kind is None:
                left.append(word)
                continue
            slot = _SLOT_OF_KIND.get(kind, "type")
            if getattr(obj, slot) is None:
                setattr(obj, slot, concept)
            else:
                left.append(word)
        return replace(command, object=obj, unknown_words=left)

    def with_word(self, command: Command) -> Command:
        """Fill ``object.word`` with the user's own English noun for the type
        ("my mug" -> mug, while the type is cup) when the parser did not."""
        desc = command.object
        if desc.word or desc.type is None or command.language != "en":
            return command
        if self.lexicon is None or not hasattr(self.lexicon, "lookup"):
            return command
        name = self.name_of(desc.type, "en")
        for token in words_of(command.text):
            try:
                senses = self.lexicon.lookup(token, "en")
            except Exception:
                continue
            if any(s.concept == desc.type for s in senses):
                if token != name and token.isalpha():
                    return replace(command, object=replace(desc, word=token))
                return command
        return command

    def name_of(self, concept: str, language: str, form: str | None = None) -> str | None:
        """Display name of a concept (cached; cleared when words are learned)."""
        key = (concept, language, form)
        if key not in self._names:
            self._names[key] = self.store.word_for(concept, language, form=form)
        return self._names[key]

    def build_lexicon(self) -> Any:
        """A fresh :class:`teachbot.language.Lexicon` with the store's learned words."""
        try:
            from teachbot.language import Lexicon  # type: ignore[attr-defined]
        except ImportError:
            return None
        lexicon = Lexicon()
        for word, language, concept in self.store.learned_words():
            kind = self.store.kind_of(concept) or "type"
            try:
                lexicon.add(word, language, concept, kind=kind)
            except ValueError:
                continue  # a kind the lexicon does not take (e.g. the root): skip the word
        return lexicon

    def reload_words(self) -> None:
        """Read the learned words from the store again (after one was forgotten or
        respelled outside the conversation)."""
        self._names.clear()
        self.view.forget()
        if self.parse is not None:
            self.lexicon = self.build_lexicon()

    def teach_lexicon(self, word: str, language: str, concept: str, kind: str) -> None:
        """Add a word just learned to the lexicon (and forget cached names)."""
        self._names.clear()
        self.view.forget()
        if self.lexicon is not None and hasattr(self.lexicon, "add"):
            try:
                self.lexicon.add(word, language, concept, kind=kind)
            except ValueError:
                pass
