"""Errors of the memory, each a :class:`ValueError` so callers that already catch
bad input (the command line says one line and exits 2) keep doing so."""

from __future__ import annotations

from collections.abc import Sequence


class KnowledgeStoreError(ValueError):
    """The memory cannot do what was asked; the message says what and what is accepted."""


class DamagedMemoryError(KnowledgeStoreError):
    """The database file fails SQLite's own check: it is not opened for writing.

    Attributes
    ----------
    problems : tuple of str
        What ``PRAGMA quick_check`` (or the failed read) reported.
    """

    def __init__(self, message: str, problems: Sequence[str] = ()) -> None:
        super().__init__(message)
        self.problems = tuple(problems)


class ForeignDatabaseError(KnowledgeStoreError):
    """The database holds another application's tables: teachbot will not add its own."""


class ReadOnlyMemoryError(KnowledgeStoreError):
    """The memory can only be read (a read-only file system or folder): it answers,
    but a step that would write is refused whole and changes nothing."""


class ImportRefused(KnowledgeStoreError):
    """A memory import broke the rules; nothing was changed.

    Attributes
    ----------
    problems : tuple of str
        Every refused item, as ``"where: what is wrong (what is accepted)"``.
    """

    def __init__(self, problems: Sequence[str], *, note: str = "") -> None:
        self.problems = tuple(problems)
        shown = "; ".join(self.problems[:10])
        more = f"; and {len(self.problems) - 10} more" if len(self.problems) > 10 else ""
        super().__init__(
            f"memory import refused, nothing was changed: {len(self.problems)} "
            f"problem(s): {shown}{more}" + (f" ({note})" if note else "")
        )
