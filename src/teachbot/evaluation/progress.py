"""How an evaluation reports its progress without printing (issue 11 §1).

An ``evaluate_<area>`` function takes ``progress=None`` or a callable
``progress(stage, done, total)``: ``stage`` names the loop (``"load"``,
``"operators"`` ...), ``done`` of ``total`` items are finished. The command line
draws a bar from it; a test or a server may count or ignore it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from typing import TypeVar

Progress = Callable[[str, int, int], None]

T = TypeVar("T")


def tracked(items: Iterable[T], stage: str, progress: Progress | None,
            total: int | None = None) -> Iterator[T]:
    """Yield ``items``, telling ``progress`` after each one (and once at 0 before).

    ``total`` defaults to ``len(items)``; pass it for a generator.
    """
    if progress is None:
        yield from items
        return
    n = total if total is not None else len(items)  # type: ignore[arg-type]
    progress(stage, 0, n)
    for i, item in enumerate(items, start=1):
        yield item
        progress(stage, i, n)


class Steps:
    """A counter of one stage's steps told to ``progress`` (for loops that are not one
    iterable): ``update()`` after each step."""

    def __init__(self, stage: str, total: int, progress: Progress | None) -> None:
        self.stage, self.total, self.done = stage, total, 0
        self._progress = progress
        if progress is not None:
            progress(stage, 0, total)

    def update(self, n: int = 1) -> None:
        self.done += n
        if self._progress is not None:
            self._progress(self.stage, self.done, self.total)
