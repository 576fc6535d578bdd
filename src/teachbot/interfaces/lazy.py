"""Pieces that keep building the ``teachbot`` parser cheap (issue 11 §1).

``teachbot --help`` builds every command's parser, so a command module imports
nothing heavy at its top. An option whose choices come from a heavy module gets
:class:`LazyChoices`: the module is imported only when argparse needs the
choices, that is when the option is given or this command's help is printed.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Any


class LazyChoices(Sequence[str]):
    """Choices of an option, loaded by ``load()`` on first use.

    Give the option a ``metavar``: argparse lists the choices in the usage line
    otherwise, and building the parser would load them.
    """

    def __init__(self, load: Callable[[], Sequence[str]]) -> None:
        self._load = load
        self._values: tuple[str, ...] | None = None

    def _get(self) -> tuple[str, ...]:
        if self._values is None:
            self._values = tuple(self._load())
        return self._values

    def __getitem__(self, i: Any) -> Any:
        return self._get()[i]

    def __len__(self) -> int:
        return len(self._get())

    def __contains__(self, value: object) -> bool:
        return value in self._get()

    def __iter__(self) -> Iterator[str]:
        return iter(self._get())

    @property
    def loaded(self) -> bool:
        """Whether the choices were needed yet (for tests of the start-up)."""
        return self._values is not None
