"""The rules every stored name and text keeps, whether taught or imported.

One set of rules for both ways in, so that any memory the robot can hold can
be exported and imported again: a name has a letter, is not only a number, and is at
most :data:`~teachbot.knowledge.schema.MAX_NAME` characters (what the store
keeps); short columns have their widths; kinds and origins are the known ones.
"""

from __future__ import annotations

import re

from teachbot.knowledge.schema import CONCEPT_KINDS, MAX_NAME, ORIGINS
from teachbot.knowledge.store.errors import KnowledgeStoreError

#: Longest free text (an event summary).
MAX_TEXT = 100_000
#: Widths of the short columns: colour, shape, size and property keys; word forms.
MAX_SLOT = 50
MAX_TAG = 20

_NUMERIC = re.compile(r"[\W\d_]*\d[\W\d_]*")


def name_problem(value: str, what: str, *, limit: int = MAX_NAME) -> str | None:
    """What is wrong with ``value`` as a name, or None."""
    if len(value) > limit:
        return f"{what} is {len(value)} characters long (at most {limit} are accepted)"
    if not value.strip():
        return f"{what} is empty (a visible name is required)"
    if _NUMERIC.fullmatch(value.strip()):
        return f"{what} {value!r} is only a number (a name with letters is required)"
    if not any(ch.isalpha() for ch in value):
        return f"{what} {value!r} has no letter (a name with letters is required)"
    return None


def text_problem(value: str | None, what: str, limit: int) -> str | None:
    """What is wrong with ``value`` as a free text of at most ``limit`` characters, or None."""
    if value is not None and len(value) > limit:
        return f"{what} is {len(value)} characters long (at most {limit} are accepted)"
    return None


def require_name(value: str | None, what: str, *, limit: int = MAX_NAME) -> None:
    """Raise :class:`KnowledgeStoreError` if ``value`` (when given) breaks the name rules."""
    if value is not None and (problem := name_problem(value, what, limit=limit)):
        raise KnowledgeStoreError(problem)


def require_text(value: str | None, what: str, limit: int = MAX_NAME) -> None:
    if problem := text_problem(value, what, limit):
        raise KnowledgeStoreError(problem)


def require_kind(kind: str) -> None:
    if kind not in CONCEPT_KINDS:
        raise KnowledgeStoreError(
            f"concept kind must be one of {', '.join(CONCEPT_KINDS)}; got {kind!r}"
        )


def require_origin(origin: str) -> None:
    if origin not in ORIGINS:
        raise KnowledgeStoreError(f"origin must be one of {', '.join(ORIGINS)}; got {origin!r}")
