"""Shape labels for the regions of a stream of frames: each distinct mask read once.

In video of a still scene most regions come back with the very same mask frame
after frame (a camera over a table, a photo shown for a while). The shape
classifier is deterministic, so a region whose mask is bit-for-bit one seen
before gets the label it got then; the others are classified together in one
call (:meth:`ShapeClassifier.predict` on the batch, which shares the learner's
matrix work). The answers are those of :func:`teachbot.vision.shape.label_shapes`.
"""

from __future__ import annotations

import hashlib
from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from teachbot.types import Region

#: A classifier's batch prediction: masks in, ``(label, confidence)`` per mask out.
Predict = Callable[[Sequence[np.ndarray]], list[tuple[str, float]]]


@dataclass(frozen=True)
class ShapeCacheConfig:
    """Size of a :class:`ShapeCache`.

    Attributes
    ----------
    max_entries : int
        Masks remembered (least recently used ones are forgotten first); 0
        remembers none, every mask is classified.
    """

    max_entries: int = 4096

    def __post_init__(self) -> None:
        if self.max_entries < 0:
            raise ValueError(f"max_entries must be >= 0, got {self.max_entries}")


def mask_key(mask: np.ndarray) -> bytes:
    """Identity of a boolean mask: its size and a 128-bit hash of its packed bits."""
    m = np.ascontiguousarray(mask, dtype=bool)
    digest = hashlib.blake2b(np.packbits(m).tobytes(), digest_size=16).digest()
    return np.array(m.shape, dtype=np.int64).tobytes() + digest


class ShapeCache:
    """Labels regions' shapes, remembering the answer for each distinct mask."""

    def __init__(self, config: ShapeCacheConfig | None = None,
                 predict: Predict | None = None) -> None:
        self.config = config or ShapeCacheConfig()
        self._predict = predict
        self._known: OrderedDict[bytes, tuple[str, float]] = OrderedDict()
        self.hits = 0
        self.misses = 0

    def _classifier(self) -> Predict:
        if self._predict is None:
            # the shipped model is read on first use only: not needed without shapes
            from teachbot.vision.shape import region_classifier

            self._predict = region_classifier().predict
        return self._predict

    def label(self, regions: list[Region]) -> list[Region]:
        """Set ``shape`` and ``shape_confidence`` of each region (in place), as
        :func:`~teachbot.vision.shape.label_shapes` does; returns ``regions``."""
        todo: list[tuple[Region, bytes, np.ndarray]] = []
        for region in regions:
            mask = np.asarray(region.roi.mask)
            if mask.ndim != 2 or not mask.any():
                region.shape, region.shape_confidence = "unknown", 0.0
                continue
            key = mask_key(mask)
            known = self._known.get(key)
            if known is None:
                todo.append((region, key, mask))
                continue
            self._known.move_to_end(key)
            region.shape, region.shape_confidence = known
            self.hits += 1
        if todo:
            answers = self._classifier()([mask for _r, _k, mask in todo])
            for (region, key, _mask), answer in zip(todo, answers, strict=True):
                region.shape, region.shape_confidence = answer
                self._remember(key, answer)
            self.misses += len(todo)
        return regions

    def _remember(self, key: bytes, answer: tuple[str, float]) -> None:
        if self.config.max_entries == 0:
            return
        self._known[key] = answer
        if len(self._known) > self.config.max_entries:
            self._known.popitem(last=False)
