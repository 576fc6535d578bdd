"""The trained appearance memory (the hybrid ensemble) in a file beside the knowledge database.

The semantic network lives in the database (:mod:`teachbot.knowledge.store`);
what objects *look like* (the taught views' feature vectors and the learners'
weights) lives in ``<database file>.appearance.npz``, for example
``var/teachbot.db.appearance.npz``. The file is a plain NumPy ``.npz``
(no pickles: it is read with ``allow_pickle=False``) holding the arrays of
:meth:`HybridEnsemble.to_state` plus one entry ``__meta__`` with the JSON
metadata, whose ``file_format``/``file_version`` are checked on load, and
``__looks__``, the look (colour and shape) of the object each view was taught
from, so that forgetting or renaming one remembered object unlearns or
relabels its own views only (files from before it have no looks: their
views match any look).

Writing is atomic: the file is written to a temporary file in the same
folder, flushed to disk, then moved over the old one with ``os.replace``, so
a process killed mid-write leaves the previous file intact.
"""

from __future__ import annotations

import json
import os
import tempfile
import zipfile
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np
from sqlalchemy.engine import make_url

from teachbot.learning.ensemble import HybridEnsemble
from teachbot.types import RoiPic

FILE_FORMAT = "teachbot.appearance"
FILE_VERSION = 1
SUFFIX = ".appearance.npz"
_META_KEY = "__meta__"
_LOOKS_KEY = "__looks__"
#: The look of views taught before looks were kept: it matches any look.
ANY_LOOK = ""


def look_key(colour: str | None, shape: str | None) -> str:
    """The look of a taught object as stored per view: ``"red|circle"``, ``"red|"``."""
    return f"{colour or ''}|{shape or ''}"


def look_colour(look: str) -> str | None:
    """The colour of a stored look (None when it has none)."""
    return look.split("|", 1)[0] or None


def appearance_path(database: str | os.PathLike[str]) -> Path:
    """The appearance file that belongs to a database file or SQLite URL.

    ``"var/teachbot.db"`` and ``"sqlite:///var/teachbot.db"`` both give
    ``var/teachbot.db.appearance.npz``. Databases without a file (an
    in-memory SQLite, a PostgreSQL URL) have no place beside them: pass a
    file path instead.
    """
    text = os.fspath(database)
    if "://" in text:
        url = make_url(text)
        if url.get_backend_name() != "sqlite" or not url.database or url.database == ":memory:":
            raise ValueError(f"database {url.render_as_string(hide_password=True)!r} is not a "
                             "SQLite file; give the appearance file's path explicitly")
        text = url.database
    if not text:
        raise ValueError("empty database path")
    return Path(text + SUFFIX)


def save_appearance(ensemble: HybridEnsemble, path: str | os.PathLike[str], *,
                    looks: Sequence[str] | None = None) -> Path:
    """Write the ensemble atomically to ``path`` (created folders included); returns the path.

    ``looks``, when given, holds one look (:func:`look_key`) per taught view.
    """
    path = Path(path)
    arrays, meta = ensemble.to_state()
    for key in (_META_KEY, _LOOKS_KEY):
        if key in arrays:
            raise ValueError(f"array name {key!r} is reserved")
    if looks is not None:
        if len(looks) != ensemble.labels.size:
            raise ValueError(f"{len(looks)} looks for {ensemble.labels.size} taught views")
        arrays[_LOOKS_KEY] = np.asarray(list(looks), dtype=str)
    meta = {**meta, "file_format": FILE_FORMAT, "file_version": FILE_VERSION}
    payload = {k: np.asarray(v) for k, v in arrays.items()}
    for k, v in payload.items():
        if v.dtype == object:
            raise ValueError(f"array {k!r} holds Python objects; only plain arrays are saved")
    payload[_META_KEY] = np.frombuffer(json.dumps(meta).encode("utf-8"), dtype=np.uint8)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **payload)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def load_appearance(
    path: str | os.PathLike[str],
    *,
    extractors: Mapping[str, Callable[[RoiPic], np.ndarray]] | None = None,
) -> HybridEnsemble:
    """Read an ensemble written by :func:`save_appearance`.

    Raises
    ------
    FileNotFoundError
        If there is no such file (nothing taught yet).
    ValueError
        If the file is not an appearance file, is damaged, or has another
        format version.
    """
    return load_appearance_looks(path, extractors=extractors)[0]


def load_appearance_looks(
    path: str | os.PathLike[str],
    *,
    extractors: Mapping[str, Callable[[RoiPic], np.ndarray]] | None = None,
) -> tuple[HybridEnsemble, list[str]]:
    """:func:`load_appearance` with the look of each taught view (:data:`ANY_LOOK`
    for views of a file from before looks were kept)."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except FileNotFoundError:
        raise
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise ValueError(f"{path} is not a readable appearance file: {exc}") from None
    if _META_KEY not in arrays:
        raise ValueError(f"{path} has no {_META_KEY} entry; not a teachbot appearance file")
    try:
        meta = json.loads(arrays.pop(_META_KEY).tobytes().decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: damaged metadata ({exc})") from None
    if meta.get("file_format") != FILE_FORMAT:
        raise ValueError(f"{path} has format {meta.get('file_format')!r}, expected "
                         f"{FILE_FORMAT!r}")
    if meta.get("file_version") != FILE_VERSION:
        raise ValueError(f"{path} has appearance file version {meta.get('file_version')!r}; "
                         f"this teachbot reads version {FILE_VERSION}")
    stored = arrays.pop(_LOOKS_KEY, None)
    try:
        ensemble = HybridEnsemble.from_state(arrays, meta, extractors=extractors)
    except KeyError as exc:
        raise ValueError(f"{path}: entry {exc} missing; the file is damaged") from None
    n = ensemble.labels.size
    looks = [str(v) for v in stored.tolist()] if stored is not None else [ANY_LOOK] * n
    if len(looks) != n:
        raise ValueError(f"{path}: {len(looks)} looks for {n} taught views; the file is damaged")
    return ensemble, looks


def keep_views(ensemble: HybridEnsemble, keep: np.ndarray, labels: np.ndarray | None = None,
               *, factory: Callable[[], HybridEnsemble] = HybridEnsemble) -> HybridEnsemble:
    """The ensemble retrained on the taught views where ``keep`` is True (under
    ``labels``, one per taught view, when given): the same ensemble refitted, or
    an empty one from ``factory`` when no view is kept."""
    keep = np.asarray(keep, dtype=bool)
    if keep.shape != ensemble.labels.shape:
        raise ValueError(f"keep has shape {keep.shape}; there are {ensemble.labels.size} views")
    names = ensemble.labels if labels is None else np.asarray(labels, dtype=object)
    if not keep.any():
        return factory()
    features = {k: v[keep] for k, v in ensemble.memory.items()}
    ensemble.fit_features(features, [str(x) for x in names[keep]])
    return ensemble


class AppearanceMemory:
    """The taught appearances of objects, kept in one file and saved after every lesson.

    A thin owner of a :class:`HybridEnsemble` for the agent layer: it loads
    the file if it exists (an empty memory otherwise), and every
    :meth:`learn`, :meth:`forget` and :meth:`relabel` retrains and writes the
    file atomically, so a lesson is never lost by a later crash. Each taught
    view keeps the look of the object it was taught from (:attr:`looks`), so
    one remembered object's views can be forgotten or renamed alone.

    Parameters
    ----------
    path : path-like or None
        The appearance file, e.g. ``appearance_path(settings.knowledge.db_url)``;
        None keeps the memory in this process only.
    ensemble_factory : callable, optional
        Builds the empty ensemble when there is no file, and again when the
        last view is forgotten (the seed's set-up by default).
    """

    def __init__(
        self,
        path: str | os.PathLike[str] | None,
        *,
        ensemble_factory: Callable[[], HybridEnsemble] = HybridEnsemble,
    ) -> None:
        self.path = None if path is None else Path(path)
        self.factory = ensemble_factory
        self.looks: list[str] = []
        if self.path is None:
            self.ensemble = ensemble_factory()
            return
        try:
            self.ensemble, self.looks = load_appearance_looks(self.path)
        except FileNotFoundError:
            self.ensemble = ensemble_factory()

    @property
    def labels(self) -> list[str]:
        """The objects taught so far, sorted."""
        return [str(c) for c in self.ensemble.classes_]

    def save(self) -> None:
        """Write the file (nothing when the memory is kept in this process)."""
        if self.path is not None:
            save_appearance(self.ensemble, self.path, looks=self.looks)

    def learn(self, rois: RoiPic | Sequence[RoiPic], label: str, *, look: str = ANY_LOOK
              ) -> None:
        """Teach one or more views of ``label`` (new or known), of an object with
        ``look`` (:func:`look_key`), then save."""
        views = [rois] if isinstance(rois, RoiPic) else list(rois)
        self.ensemble.add_object(views, label)
        self.looks.extend([look] * len(views))
        self.save()

    def views_of(self, label: str, look: str | None = None) -> np.ndarray:
        """Which taught views are of ``label`` with ``look`` (any look when None; a
        view without a look matches every look), as a boolean mask."""
        mask = np.asarray(self.ensemble.labels == label, dtype=bool)
        if look is not None:
            looks = np.asarray(self.looks, dtype=object)
            mask &= (looks == look) | (looks == ANY_LOOK)
        return mask

    def forget(self, label: str, look: str | None = None) -> int:
        """Unlearn the views of ``label`` (those of ``look`` only, when given),
        retrain and save; how many views were forgotten."""
        gone = self.views_of(label, look)
        if not gone.any():
            return 0
        self.ensemble = keep_views(self.ensemble, ~gone, factory=self.factory)
        self.looks = [k for k, g in zip(self.looks, gone, strict=True) if not g]
        self.save()
        return int(gone.sum())

    def relabel(self, old: str, new: str, look: str | None = None) -> int:
        """Teach the views of ``old`` (those of ``look`` only, when given) as
        ``new`` instead, retrain and save; how many views were relabelled."""
        moved = self.views_of(old, look)
        if not moved.any() or old == new:
            return 0
        labels = self.ensemble.labels.copy()
        labels[moved] = new
        self.ensemble = keep_views(self.ensemble, np.ones(labels.shape, bool), labels,
                                   factory=self.factory)
        self.save()
        return int(moved.sum())

    def recognise(self, roi: RoiPic | Sequence[RoiPic]) -> tuple[str, float] | None:
        """``(label, confidence)`` of one view or several views of one object;
        None if nothing is taught.

        The label is ``"unknown"`` below the ensemble's threshold (0.45) or,
        when the ensemble has a calibrated "unknown" (``novelty``), when the
        views are not near the chosen label's own taught views. Without one,
        a single taught object has nothing to tell it from: every view is
        that object, with confidence 1 (the seed's behaviour).
        """
        if self.ensemble.labels.size == 0:
            return None
        views = [roi] if isinstance(roi, RoiPic) else list(roi)
        return self.ensemble.classify_views(views)
