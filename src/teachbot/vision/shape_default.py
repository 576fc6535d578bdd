"""The default shape classifier: silhouettes and outline drawings, each by its own learner.

A camera region is a filled silhouette; a person's drawing is pen strokes
with open ends and wobble. One rule, measured on both kinds
(:attr:`teachbot.vision.drawing.InkMeasures.silhouette`), sends each mask to

* the silhouette learner (:attr:`DefaultShapeConfig.silhouette`:
  ``neuro_contour``, 8 contour-geometry values -> MLP; as accurate as
  ``zernike_contour`` on every measured set and within the 0.3 ms per region
  budget, which the seed's neuro-Zernike vector alone exceeds), given its
  largest object filled, when the mask is

  - *solid*: ink covering >= 90 % of that object's filled outline, the object
    thick (largest inscribed radius >= 0.12 of its size) and holding >= 80 %
    of the outline area, or
  - a *clean frame*, a clean closed outline whose filling is the silhouette:
    the object holding >= 80 % of the ink and enclosing one empty interior of
    >= 20 % of it, its ring fully inked, and either wide for its size (mean
    width >= 0.07 of its longer side) or among >= 20 specks of segmentation
    noise (pen lines are thinner and scans have no specks: none of the 590
    hand-drawn drawings is a clean frame); otherwise to
* the drawing learner (:attr:`DefaultShapeConfig.drawing`:
  ``drawn_contour``: gaps closed, filled, wobble-tolerant features), given
  the mask as it is.

Each answers exactly as it does alone (its own square/rectangle aspect rule
and ``unknown`` threshold). The composite has no weights of its own: the
model file holds its two parts, so ``teachbot shapes train`` rebuilds it by
training them (see docs/evaluation/perception-2d.md for the command).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from teachbot.vision.drawing import ink_measures

DEFAULT_NAME = "default"


@dataclass(frozen=True)
class DefaultShapeConfig:
    """Which trained classifiers serve the two kinds of mask (names in the model file).

    ``silhouette="zernike_contour"`` puts the seed's vector back (same
    accuracy measured, about 4x the cost; docs/evaluation/perception-2d.md).
    """

    silhouette: str = "neuro_contour"
    drawing: str = "drawn_contour"


class ShapeClassifier(Protocol):
    """What the router needs of a part (:class:`teachbot.vision.shape.ShapeClassifier`
    has it; named here so this module does not import the one that builds it)."""

    name: str
    unknown_below: float

    def predict_learned(self, masks: Sequence[np.ndarray]) -> list[tuple[str, float]]: ...

    def predict(self, masks: Sequence[np.ndarray]) -> list[tuple[str, float]]: ...

    def aspect_of(self, mask: np.ndarray) -> float: ...


class RoutedShapeClassifier:
    """Silhouettes to one classifier, outline drawings to another (see module doc).

    It has the interface of :class:`teachbot.vision.shape.ShapeClassifier`; it is
    assembled from trained parts and has nothing of its own to train.
    """

    name = DEFAULT_NAME
    trainable = False

    def __init__(self, silhouette: ShapeClassifier, drawing: ShapeClassifier) -> None:
        self.silhouette = silhouette
        self.drawing = drawing
        self.unknown_below = silhouette.unknown_below

    def fit(self, masks: Sequence[np.ndarray], labels: Sequence[str]) -> RoutedShapeClassifier:
        """Nothing to fit: the parts are trained on their own."""
        return self

    def route(self, mask: np.ndarray) -> tuple[ShapeClassifier, np.ndarray]:
        """The part that reads ``mask`` and the mask it is given.

        A silhouette (solid, or a clean frame) goes to the silhouette learner
        as its largest object, filled and cropped (what that learner's own
        preparation makes of it, so it is not done twice); a drawing goes to
        the drawing learner as is.
        """
        ink = ink_measures(mask)
        if ink.silhouette:
            return self.silhouette, ink.filled
        return self.drawing, mask

    def predict_learned(self, masks: Sequence[np.ndarray]) -> list[tuple[str, float]]:
        out = []
        for mask in masks:
            part, given = self.route(mask)
            out.append(part.predict_learned([given])[0])
        return out

    def predict(self, masks: Sequence[np.ndarray]) -> list[tuple[str, float]]:
        """``(label, confidence)`` per mask, as the routed part answers it."""
        out = []
        for mask in masks:
            part, given = self.route(mask)
            out.append(part.predict([given])[0])
        return out

    def aspect_of(self, mask: np.ndarray) -> float:
        part, given = self.route(mask)
        return part.aspect_of(given)


def build_default(
    classifiers: dict[str, ShapeClassifier], config: DefaultShapeConfig | None = None
) -> RoutedShapeClassifier:
    """The default classifier assembled from trained ``classifiers`` (by name).

    Raises ``ValueError`` naming what is missing when a part is absent.
    """
    config = config or DefaultShapeConfig()
    missing = [n for n in (config.silhouette, config.drawing) if n not in classifiers]
    if missing:
        raise ValueError(
            f"the default shape classifier needs {missing}, which are not trained or not in "
            f"the model file; train them with 'teachbot shapes train --only {' '.join(missing)}"
            " --merge ...'"
        )
    return RoutedShapeClassifier(classifiers[config.silhouette], classifiers[config.drawing])
