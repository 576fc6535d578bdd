"""A tqdm bar on stderr drawn from an evaluation's ``progress(stage, done, total)``."""

from __future__ import annotations

import sys
from typing import Any


class Bars:
    """One bar per stage, opened when its stage first reports and closed when done.

    Like the bars before the split: on stderr, off when stderr is not a terminal
    (``disable=None``).
    """

    def __init__(self, unit: str = "it") -> None:
        self._unit = unit
        self._stage: str | None = None
        self._bar: Any = None

    def __call__(self, stage: str, done: int, total: int) -> None:
        if stage != self._stage:
            self.close()
            from tqdm import tqdm

            self._stage = stage
            self._bar = tqdm(total=total, desc=stage, unit=self._unit, file=sys.stderr,
                             disable=None)
        self._bar.update(done - self._bar.n)
        if done >= total:
            self.close()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
        self._bar = None
        self._stage = None
