"""Training the shape classifiers: the work behind ``teachbot shapes train``.

The training set is the seeded synthetic silhouettes (and stroke drawings) plus
the *training* part of a labelled folder (:mod:`teachbot.evaluation.shape_sets`);
the MLP weights go to an ``.npz`` model file, the shipped one by default.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from teachbot.evaluation.shape_sets import training_set
from teachbot.vision.shape import (
    CLASSIFIER_NAMES,
    COMPOSITE_CLASSIFIERS,
    DEFAULT_CLASSIFIER,
    DEFAULT_MODEL_PATH,
    MLP_FEATURES,
    merge_models,
    save_models,
    train_classifiers,
)
from teachbot.vision.shape_default import DefaultShapeConfig

__all__ = ["CLASSIFIER_NAMES", "DEFAULT_MODEL_PATH", "ShapeTraining", "TrainedShapes",
           "refusal", "train_shape_models"]


@dataclass(frozen=True)
class ShapeTraining:
    """Options of one training run (the command's defaults).

    ``out`` None is the shipped model; ``only`` None trains every classifier;
    ``merge`` replaces only the trained classifiers in an existing ``out``.
    """

    data: str | None = None
    out: str | None = None
    synthetic: int = 400
    drawings: int = 0
    data_part: str = "train"
    seed: int = 0
    only: tuple[str, ...] | None = None
    merge: bool = False

    @property
    def out_path(self) -> Path:
        """The model file written."""
        return Path(self.out) if self.out else DEFAULT_MODEL_PATH

    @property
    def names(self) -> tuple[str, ...]:
        """The classifiers trained."""
        return self.only or tuple(CLASSIFIER_NAMES)


@dataclass(frozen=True)
class TrainedShapes:
    """What a run wrote: ``classifiers`` trained on ``masks`` masks into ``path``."""

    path: Path
    classifiers: int
    masks: int
    merged: bool


def refusal(config: ShapeTraining) -> str | None:
    """Why a run must not start, or None (checked before any training)."""
    if config.only and not config.merge and (config.out_path.resolve()
                                              == DEFAULT_MODEL_PATH.resolve()):
        kept = [n for n in CLASSIFIER_NAMES if n not in config.only]
        return (
            f"--only {' '.join(config.only)} with the default --out would replace the shipped "
            f"model by a partial one (losing {', '.join(kept)}; detect needs "
            f"{DEFAULT_CLASSIFIER}); give --out FILE for a separate model, or --merge to "
            "replace only these classifiers in the shipped model"
        )
    if config.merge and not config.out_path.is_file():
        return f"--merge needs an existing model file; {config.out_path} does not exist"
    if composite := [n for n in config.names if n in COMPOSITE_CLASSIFIERS]:
        parts = DefaultShapeConfig()
        return (
            f"{', '.join(composite)} has no weights of its own: it is assembled from "
            f"{parts.silhouette} (silhouettes) and {parts.drawing} (drawings); train those, "
            f"e.g. --only {parts.silhouette} {parts.drawing}"
        )
    if not any(n in MLP_FEATURES for n in config.names):
        return (
            f"{', '.join(config.names)} are rule classifiers with nothing to train; "
            f"trainable: {', '.join(MLP_FEATURES)}"
        )
    return None


def train_shape_models(config: ShapeTraining, *, progress: bool = True,
                       on_classifier: Callable[[str], None] | None = None) -> TrainedShapes:
    """Build the training set, train ``config.names`` and write the model file.

    Raises
    ------
    ValueError
        The run is refused (:func:`refusal`), the data folder is not accepted, or
        there is nothing to train on (no synthetic, drawings or data); that the
        model file could not be written is a ValueError too (the message says so).
    """
    why = refusal(config)
    if why:
        raise ValueError(why)
    masks, labels = training_set(config.data, n_synthetic=config.synthetic, seed=config.seed,
                                 progress=progress, n_drawings=config.drawings,
                                 part=config.data_part)
    if not masks:
        raise ValueError("nothing to train on: give --synthetic, --drawings or --data")
    models = train_classifiers(masks, labels, names=list(config.names), seed=config.seed,
                               progress=on_classifier)
    save = merge_models if config.merge else save_models
    try:
        path = save(models.values(), config.out_path)
    except (OSError, ValueError) as exc:
        raise ValueError(f"cannot write the model {config.out_path}: {exc}") from exc
    return TrainedShapes(Path(path), len(models), len(masks), config.merge)
