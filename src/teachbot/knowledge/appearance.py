"""The trained appearance memory (the hybrid ensemble) in a file beside the knowledge database.

The semantic network lives in the database (:mod:`teachbot.knowledge.store`);
what objects *look like* (the taught views' feature vectors and the learners'
weights) lives in ``<database file>.appearance.npz``, for example
``var/teachbot.db.appearance.npz``. The file is a plain NumPy ``.npz``
(no pickles: it is read with ``allow_pickle=False``) holding the arrays of
:meth:`HybridEnsemble.to_state` plus one entry ``__meta__`` with the JSON
metadata, whose ``file_format``/``file_version`` are checked on load.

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


def save_appearance(ensemble: HybridEnsemble, path: str | os.PathLike[str]) -> Path:
    """Write the ensemble atomically to ``path`` (created folders included); returns the path."""
    path = Path(path)
    arrays, meta = ensemble.to_state()
    if _META_KEY in arrays:
        raise ValueError(f"array name {_META_KEY!r} is reserved")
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
    try:
        return HybridEnsemble.from_state(arrays, meta, extractors=extractors)
    except KeyError as exc:
        raise ValueError(f"{path}: entry {exc} missing; the file is damaged") from None


class AppearanceMemory:
    """The taught appearances of objects, kept in one file and saved after every lesson.

    A thin owner of a :class:`HybridEnsemble` for the agent layer: it loads
    the file if it exists (an empty memory otherwise), and every
    :meth:`learn` retrains and writes the file atomically, so a lesson is
    never lost by a later crash.

    Parameters
    ----------
    path : path-like
        The appearance file, e.g. ``appearance_path(settings.knowledge.db_url)``.
    ensemble_factory : callable, optional
        Builds the empty ensemble when there is no file (the seed's set-up
        by default).
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        ensemble_factory: Callable[[], HybridEnsemble] = HybridEnsemble,
    ) -> None:
        self.path = Path(path)
        try:
            self.ensemble = load_appearance(self.path)
        except FileNotFoundError:
            self.ensemble = ensemble_factory()

    @property
    def labels(self) -> list[str]:
        """The objects taught so far, sorted."""
        return [str(c) for c in self.ensemble.classes_]

    def learn(self, rois: RoiPic | Sequence[RoiPic], label: str) -> None:
        """Teach one or more views of ``label`` (new or known), then save."""
        views = [rois] if isinstance(rois, RoiPic) else list(rois)
        self.ensemble.add_object(views, label)
        save_appearance(self.ensemble, self.path)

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
