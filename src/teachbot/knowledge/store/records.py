"""What the memory hands out: frozen snapshots, the stored form of words, times.

Nothing here touches a database; every other store module may import it.
"""

from __future__ import annotations

import unicodedata
from collections.abc import Mapping
from dataclasses import dataclass
from datetime import UTC, datetime
from typing import Any

from teachbot.knowledge.schema import clip_name

#: ``format`` field of a memory export.
EXPORT_FORMAT = "teachbot-memory"
#: The catch-all is-a root every object type hangs under.
ROOT_CONCEPT = "thing"
_ARABIC_DIACRITICS = {chr(c) for c in range(0x064B, 0x0653)} | {"\u0670", "\u0640"}


def normalise_word(text_: str, language: str) -> str:
    """The form words are stored and looked up in: NFC, trimmed, English case-folded,
    Arabic without diacritics and tatweel, at most ``MAX_NAME`` (200) characters."""
    word = unicodedata.normalize("NFC", text_).strip()
    if language == "ar":
        return clip_name("".join(ch for ch in word if ch not in _ARABIC_DIACRITICS))
    return clip_name(" ".join(word.casefold().split()))


def canonical_name(name: str) -> str:
    """A concept name as stored: English names normalised like words, others NFC-trimmed."""
    if name.isascii():
        return normalise_word(name, "en")
    return clip_name(unicodedata.normalize("NFC", name).strip())


def now_utc() -> datetime:
    """The default clock: an aware UTC ``datetime``."""
    return datetime.now(UTC)


def iso(moment: datetime | None) -> str | None:
    """ISO 8601 text of a stored time, in UTC (None stays None)."""
    if moment is None:
        return None
    if moment.tzinfo is None:  # SQLite hands back naive datetimes: they were stored as UTC
        moment = moment.replace(tzinfo=UTC)
    return moment.astimezone(UTC).isoformat()


def parse_time(value: Any, what: str) -> datetime | None:
    """An ISO 8601 text as an aware datetime (naive texts are read as UTC)."""
    if value is None:
        return None
    try:
        moment = datetime.fromisoformat(str(value))
    except ValueError as exc:
        raise ValueError(f"memory import: {what} {value!r} is not an ISO 8601 time") from exc
    return moment if moment.tzinfo is not None else moment.replace(tzinfo=UTC)


def as_list(value: Any) -> list[Any]:
    """One value, a sequence or a mapping (its items) as a list; None as []."""
    if value is None:
        return []
    if isinstance(value, str):
        return [value]
    if isinstance(value, Mapping):
        return list(value.items())
    return list(value)


@dataclass(frozen=True)
class WordInfo:
    """One stored name of a concept."""

    text: str
    language: str
    form: str
    is_synonym: bool
    origin: str
    learned_at: str | None
    learned_from: str | None


@dataclass(frozen=True)
class ConceptInfo:
    """A snapshot of one concept with its own arcs."""

    name: str
    kind: str
    origin: str
    parents: tuple[str, ...]
    properties: Mapping[str, tuple[str, ...]]
    words: tuple[WordInfo, ...]

    def names(self, language: str) -> list[str]:
        return [w.text for w in self.words if w.language == language]


@dataclass(frozen=True)
class ObjectInfo:
    """A snapshot of one individual object."""

    id: int
    type: str
    colour: str | None
    shape: str | None
    size: str | None
    appearance_ref: str | None
    place: str | None
    place_source: str | None
    place_at: str | None


@dataclass(frozen=True)
class PlaceAnswer:
    """Where an object is: the innermost place first, and how the robot knows."""

    object: ObjectInfo
    chain: tuple[str, ...]
    source: str | None
    at: str | None
