"""Shape model files: the trained MLPs' arrays in one ``.npz`` (no pickle).

:func:`load_models` gives every classifier (MLPs from the file, the rule
classifiers, and ``default`` assembled from its parts).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np

from teachbot.vision.shape_classifier import MLPShapeClassifier, ShapeClassifier
from teachbot.vision.shape_registry import (
    CLASSIFIER_NAMES,
    MLP_FEATURES,
    RULE_CLASSIFIERS,
    make_classifier,
    with_composites,
)

DEFAULT_MODEL_PATH = Path(__file__).with_name("models") / "shapes_default.npz"


def save_models(classifiers: Iterable[ShapeClassifier], path: str | Path) -> Path:
    """Write the trained MLP classifiers' arrays to one ``.npz`` (no pickle)."""
    arrays: dict[str, np.ndarray] = {}
    names = []
    for clf in classifiers:
        if isinstance(clf, MLPShapeClassifier):
            arrays.update(clf.arrays())
            names.append(clf.name)
    if not names:
        raise ValueError("no trained MLP classifier to save")
    arrays["names"] = np.array(names, dtype=str)
    return _write_arrays(arrays, path)


def _write_arrays(arrays: dict[str, np.ndarray], path: str | Path) -> Path:
    import io

    from teachbot.io_atomic import atomic_write

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    # Temporary file, sync, rename: a full disk or a kill leaves the old model.
    return atomic_write(path, buffer.getvalue())


def model_names(path: str | Path) -> list[str]:
    """Names of the MLP classifiers stored in the model file at ``path``."""
    with np.load(Path(path), allow_pickle=False) as data:
        return [str(n) for n in data["names"]] if "names" in data.files else []


def merge_models(classifiers: Iterable[ShapeClassifier], path: str | Path) -> Path:
    """Replace only the given trained MLPs in the existing model file ``path``.

    The other classifiers stored there are kept as they are; the file is
    rewritten atomically. Raises ``ValueError`` if ``path`` is not a model file.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"cannot merge into {path}: no such model file")
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    names = [str(n) for n in arrays.get("names", np.array([], dtype=str))]
    fresh = [c for c in classifiers if isinstance(c, MLPShapeClassifier)]
    if not fresh:
        raise ValueError("no trained MLP classifier to merge")
    for clf in fresh:
        arrays = {k: v for k, v in arrays.items() if not k.startswith(f"{clf.name}/")}
        arrays.update(clf.arrays())
        if clf.name not in names:
            names.append(clf.name)
    arrays["names"] = np.array(names, dtype=str)
    return _write_arrays(arrays, path)


def load_models(path: str | Path = DEFAULT_MODEL_PATH) -> dict[str, ShapeClassifier]:
    """All classifiers: MLPs from the ``.npz`` at ``path``, plus the rule classifiers."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"shape model file not found: {path} (run 'teachbot shapes train')")
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    out: dict[str, ShapeClassifier] = {}
    for name in CLASSIFIER_NAMES:
        if name in MLP_FEATURES:
            if f"{name}/w0" in arrays:
                out[name] = MLPShapeClassifier(name, MLP_FEATURES[name]).load_arrays(arrays)
        elif name in RULE_CLASSIFIERS:
            out[name] = make_classifier(name)
    return with_composites(out)
