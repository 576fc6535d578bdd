"""``teachbot evaluate detection``: object extraction on real photos, per mode.

* fruit-detection-voc: recall of ground-truth boxes at IoU >= 0.5 by a region
  of the right colour (apple red or green, banana yellow, orange orange),
  precision of the fruit-coloured regions and of all returned regions, and
  mean RoI quality q (seed 002 eq. 2) of the best right-coloured region per
  box. Modes: ``colour`` (the seeds' colour-first extraction, the default of
  ``teachbot detect``) and ``photo`` (:mod:`teachbot.vision.photo`, colour cut
  by edges with a region scorer). Parts: ``tune`` is the photos whose index
  (sorted by file name) is not a multiple of 4, ``held-out`` the others; the
  photo mode was tuned and its scorer fitted on ``tune`` only;
* COIL-100: q of the found RoI (union of the regions) against the object's
  box, the bounding box of all pixels brighter than 40/255 (the objects stand
  on black velvet of grey level 25).
"""

from __future__ import annotations

import json
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from teachbot.config import Settings
from teachbot.evaluation._data import (
    data_path,
    read_boxed_images,
    read_labelled_images,
    scale_box,
)
from teachbot.evaluation.progress import Progress, tracked
from teachbot.types import BBox, Region
from teachbot.vision.image import read_image
from teachbot.vision.metrics import iou, roi_quality
from teachbot.vision.photo import (
    FEATURE_NAMES,
    PhotoConfig,
    RegionScorer,
    extract_photo_regions,
    photo_candidates,
    quadratic_terms,
)
from teachbot.vision.segment import extract_regions

FRUIT_COLOURS = {"apple": {"red", "green"}, "banana": {"yellow"}, "orange": {"orange"}}
FRUIT_HUES = {"red", "green", "yellow", "orange"}
SEED_Q = {"Apple": 0.945, "Banana": 0.859, "Dice": 0.960, "Mobile": 0.949, "Pear": 0.959}


#: Which photos each part holds, by index in file-name order.
PARTS = {
    "tune": lambda i: i % 4 != 0,
    "held-out": lambda i: i % 4 == 0,
    "all": lambda _i: True,
}

#: The extraction variants the fruit table compares: report key -> (title, options).
FRUIT_VARIANTS: dict[str, tuple[str, dict]] = {
    "fruit": ("colour-first extraction", {}),
    "fruit_separate_touching": ("+ watershed split of touching objects",
                                {"separate_touching": True}),
    "fruit_one_mask": ("one chromatic mask, no mixed-colour split", {"split_below": 0.0}),
}


def select_part(images: list, part: str) -> list[tuple[int, object]]:
    """``(index, image)`` of the images of one part (see :data:`PARTS`); ValueError
    names the parts."""
    if part not in PARTS:
        raise ValueError(f"unknown part {part!r}; known: {', '.join(PARTS)}")
    keep = PARTS[part]
    return [(i, im) for i, im in enumerate(images) if keep(i)]


def _score_image(regions: list[Region], truth: list[tuple[str, BBox]]) -> dict:
    """One photo's counts: boxes and hits per class, q per box, regions matched."""
    hits: Counter = Counter()
    totals: Counter = Counter()
    qs = []
    for label, gt in truth:
        totals[label] += 1
        cands = [r for r in regions if r.colour in FRUIT_COLOURS[label]]
        hits[label] += any(iou(r.bbox, gt) >= 0.5 for r in cands)
        qs.append(max((roi_quality(r.bbox, gt) for r in cands), default=0.0))
    matched = [
        any(r.colour in FRUIT_COLOURS[lab] and iou(r.bbox, gt) >= 0.5 for lab, gt in truth)
        for r in regions
    ]
    fruit = [r.colour in FRUIT_HUES for r in regions]
    return {"hits": hits, "totals": totals, "qs": qs, "all": len(regions),
            "all_ok": sum(matched), "fruit": sum(fruit),
            "fruit_ok": sum(m and f for m, f in zip(matched, fruit, strict=True))}


def _aggregate(rows: list[dict], seconds: float) -> dict:
    hits: Counter = sum((r["hits"] for r in rows), Counter())
    totals: Counter = sum((r["totals"] for r in rows), Counter())
    qs = [q for r in rows for q in r["qs"]]
    n_all, n_fruit = sum(r["all"] for r in rows), sum(r["fruit"] for r in rows)
    return {
        "images": len(rows),
        "boxes": sum(totals.values()),
        "per_class": {k: {"boxes": totals[k], "found": hits[k], "recall": hits[k] / totals[k]}
                      for k in sorted(totals)},
        "recall": sum(hits.values()) / max(1, sum(totals.values())),
        "precision": sum(r["fruit_ok"] for r in rows) / max(1, n_fruit),
        "regions": n_fruit,
        "precision_all": sum(r["all_ok"] for r in rows) / max(1, n_all),
        "regions_all": n_all,
        "mean_q": float(np.mean(qs)) if qs else 0.0,
        "seconds_per_image": seconds / max(1, len(rows)),
    }


def evaluate_fruit(
    folder: Path, *, max_side: int, min_area: float, limit: int = 0,
    options: dict | None = None, mode: str = "colour", part: str = "all",
    photo_config: PhotoConfig | None = None, progress: Progress | None = None,
) -> dict:
    """Recall, precision and q on the fruit photos of one ``part``.

    ``mode="colour"``: ``extract_regions`` with ``options``; ``mode="photo"``:
    ``extract_photo_regions`` with ``photo_config``. ``precision`` is over the
    fruit-coloured regions, ``precision_all`` over all returned regions. With
    ``part="all"`` the figures of each part are also given under its name.
    ``progress(stage, done, total)`` hears of each photo (stage ``fruit <mode>``).
    """
    if mode not in ("colour", "photo"):
        raise ValueError(f"unknown mode {mode!r}; known: colour, photo")
    options = options or {}
    images = select_part(read_boxed_images(folder), part)
    if limit:
        images = images[:limit]
    rows: list[tuple[int, dict]] = []
    t0 = time.perf_counter()
    for index, item in tracked(images, f"fruit {mode}", progress):
        img = read_image(item.path, max_side=max_side)
        scale = img.shape[1] / item.width
        if mode == "photo":
            regions = extract_photo_regions(img, config=photo_config)
        else:
            regions = extract_regions(img, min_area_fraction=min_area, **options)
        rows.append((index, _score_image(
            regions, [(label, scale_box(box, scale)) for label, box in item.boxes])))
    seconds = time.perf_counter() - t0
    report = {"mode": mode, "part": part, **_aggregate([r for _i, r in rows], seconds),
              "options": options}
    if part == "all":
        for name in ("tune", "held-out"):
            chosen = [r for i, r in rows if PARTS[name](i)]
            report[name] = _aggregate(chosen, seconds * len(chosen) / max(1, len(rows)))
    return report


def scorer_training_set(
    folder: Path, *, max_side: int, part: str = "tune", config: PhotoConfig | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Features of every photo-mode candidate and whether it matches a box of its colour."""
    cfg = config or PhotoConfig()
    rows: list[np.ndarray] = []
    labels: list[bool] = []
    for _index, item in select_part(read_boxed_images(folder), part):
        img = read_image(item.path, max_side=max_side)
        scale = img.shape[1] / item.width
        truth = [(label, scale_box(box, scale)) for label, box in item.boxes]
        for colour, bbox, features in photo_candidates(img, cfg):
            rows.append(features)
            labels.append(any(colour in FRUIT_COLOURS[lab] and iou(bbox, gt) >= 0.5
                              for lab, gt in truth))
    return np.array(rows).reshape(-1, len(FEATURE_NAMES)), np.array(labels, dtype=bool)


def fit_scorer(features: np.ndarray, labels: np.ndarray, *, c: float = 0.03) -> RegionScorer:
    """Standardise, add pairwise products, then an L2 logistic regression
    (scikit-learn, inverse strength ``c``, chosen by grouped 5-fold CV on the
    tune photos) as a :class:`RegionScorer`."""
    from sklearn.linear_model import LogisticRegression

    if features.shape[0] == 0 or labels.all() or not labels.any():
        raise ValueError("fitting a scorer needs candidates of both kinds (objects and not)")
    mean = features.mean(axis=0)
    scale = features.std(axis=0)
    scale[scale == 0] = 1.0
    terms = quadratic_terms((features - mean) / scale)
    model = LogisticRegression(C=c, max_iter=5000).fit(terms, labels)
    return RegionScorer(
        mean=tuple(round(float(v), 6) for v in mean),
        scale=tuple(round(float(v), 6) for v in scale),
        weights=tuple(round(float(v), 6) for v in model.coef_[0]),
        bias=round(float(model.intercept_[0]), 6),
    )


def _union(regions: list[Region]) -> BBox | None:
    if not regions:
        return None
    x0 = min(r.bbox[0] for r in regions)
    y0 = min(r.bbox[1] for r in regions)
    x1 = max(r.bbox[0] + r.bbox[2] for r in regions)
    y1 = max(r.bbox[1] + r.bbox[3] for r in regions)
    return (x0, y0, x1 - x0, y1 - y0)


def coil_truth_box(img: np.ndarray) -> BBox | None:
    """Box of the object: pixels brighter than the velvet (grey level 25-26 in
    COIL) by a margin, after a 3x3 opening against sensor specks."""
    fg = cv2.morphologyEx(
        (img.max(axis=2) > 40).astype(np.uint8), cv2.MORPH_OPEN, np.ones((3, 3), np.uint8)
    )
    ys, xs = np.nonzero(fg)
    if xs.size == 0:
        return None
    return (
        int(xs.min()),
        int(ys.min()),
        int(xs.max() - xs.min() + 1),
        int(ys.max() - ys.min() + 1),
    )


def evaluate_coil(folder: Path, *, limit: int = 0, progress: Progress | None = None) -> dict:
    """q of the found RoI against :func:`coil_truth_box`, chromatic and not-black regions.

    ``progress(stage, done, total)`` hears of each image (stages ``coil <mode>``).
    """
    items = read_labelled_images(folder)
    if limit:
        items = items[:limit]
    result = {}
    for mode, colour in (("chromatic", None), ("not-black", "any")):
        qs = []
        for path, _label in tracked(items, f"coil {mode}", progress):
            img = read_image(path)
            gt = coil_truth_box(img)
            if gt is None:
                continue
            found = _union(extract_regions(img, colour=colour, min_area_fraction=0.002))
            qs.append(roi_quality(found, gt) if found else 0.0)
        arr = np.array(qs)
        result[mode] = {
            "images": int(arr.size),
            "mean_q": float(arr.mean()),
            "min_q": float(arr.min()),
            "max_q": float(arr.max()),
            "median_q": float(np.median(arr)),
        }
    return result


PHOTO_TITLE = "photo mode (colour cut by edges, region scorer)"
MODES = ("colour", "photo", "both")

# evaluate_detection measures and returns a DetectionReport;
# teachbot.interfaces.evaluate.detection parses the options and prints (issue 11 §1).


@dataclass(frozen=True)
class DetectionParams:
    """What ``evaluate detection`` measures on (defaults = the command's option defaults).

    Parameters
    ----------
    data : Path or None
        Data root with ``fruit-detection-voc`` and ``coil-100``; None: ``data_dir``.
    max_side : int
        Shrink photos to this longer side first.
    min_area : float
        Smallest region as a fraction of the frame (colour modes).
    limit : int
        Use only the first N images of each set; 0: all.
    mode : str
        ``colour`` (the colour-first variants), ``photo`` or ``both``.
    part : str
        Fruit photos of ``tune``, ``held-out`` or ``all`` (see :data:`PARTS`).
    coil : bool
        Also measure COIL-100.
    """

    data: Path | None = None
    max_side: int = 800
    min_area: float = 0.005
    limit: int = 0
    mode: str = "both"
    part: str = "all"
    coil: bool = True

    def __post_init__(self) -> None:
        if self.data is not None and not isinstance(self.data, str | Path):
            raise ValueError(f"data must be a directory path or None, got {self.data!r}")
        for name, low in (("max_side", 1), ("limit", 0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < low:
                raise ValueError(f"{name} must be a whole number >= {low}, got {value!r}")
        if (isinstance(self.min_area, bool) or not isinstance(self.min_area, int | float)
                or not 0 <= self.min_area < 1):
            raise ValueError(f"min_area must be a fraction in [0, 1), got {self.min_area!r}")
        if self.mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}, got {self.mode!r}")
        if not isinstance(self.part, str) or self.part not in PARTS:
            raise ValueError(f"part must be one of {', '.join(PARTS)}, got {self.part!r}")
        if not isinstance(self.coil, bool):
            raise ValueError(f"coil must be True or False, got {self.coil!r}")


@dataclass(frozen=True)
class DetectionReport:
    """Fruit figures per variant (keys of :data:`FRUIT_VARIANTS` and ``fruit_photo``,
    each as :func:`evaluate_fruit` returns), COIL-100 q per mode (None when skipped)."""

    fruit: dict[str, dict[str, Any]]
    coil: dict[str, dict[str, Any]] | None = None
    seed_002_table_2_hsv: dict[str, float] = field(default_factory=lambda: dict(SEED_Q))

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object: the fruit variants, ``coil``, ``seed_002_table_2_hsv``."""
        out: dict[str, Any] = json.loads(json.dumps(self.fruit))
        if self.coil is not None:
            out["coil"] = json.loads(json.dumps(self.coil))
        out["seed_002_table_2_hsv"] = dict(self.seed_002_table_2_hsv)
        return out


@dataclass(frozen=True)
class ScorerFit:
    """What ``--fit-scorer`` did: candidates seen, how many match a box, the file written."""

    candidates: int
    matching: int
    target: Path


def evaluate_detection(params: DetectionParams, settings: Settings, *,
                       progress: Progress | None = None) -> DetectionReport:
    """Extract regions on the fruit photos (per mode and variant) and on COIL-100.

    Parameters
    ----------
    params : DetectionParams
        Data root, image size, modes, part and limit.
    settings : Settings
        Gives ``data_dir`` when ``params.data`` is None.
    progress : callable, optional
        ``progress(stage, done, total)`` per image; stages ``fruit colour``,
        ``fruit photo``, ``coil chromatic``, ``coil not-black``.

    Returns
    -------
    DetectionReport

    Raises
    ------
    ValueError
        A data set or its ``labels.csv`` is missing.
    """
    root = Path(params.data or settings.data_dir)
    fruit_dir = data_path(root, "fruit-detection-voc")
    runs: list[tuple[str, str, dict]] = []
    if params.mode in ("colour", "both"):
        runs += [(key, "colour", options) for key, (_t, options) in FRUIT_VARIANTS.items()]
    if params.mode in ("photo", "both"):
        runs.append(("fruit_photo", "photo", {}))
    fruit = {
        key: evaluate_fruit(fruit_dir, max_side=params.max_side, min_area=params.min_area,
                            limit=params.limit, options=options, mode=mode, part=params.part,
                            progress=progress)
        for key, mode, options in runs
    }
    coil = (evaluate_coil(data_path(root, "coil-100"), limit=params.limit, progress=progress)
            if params.coil else None)
    return DetectionReport(fruit=fruit, coil=coil)


def fit_detection_scorer(params: DetectionParams, settings: Settings,
                         target: Path) -> ScorerFit:
    """Fit the photo mode's region scorer on the tune photos and write it to ``target``.

    Uses ``params.data`` and ``params.max_side`` only (the scorer always learns
    from the ``tune`` part, never the held-out one).
    """
    root = Path(params.data or settings.data_dir)
    features, labels = scorer_training_set(data_path(root, "fruit-detection-voc"),
                                           max_side=params.max_side, part="tune")
    scorer = fit_scorer(features, labels)
    target = Path(target)
    target.write_text(json.dumps(scorer.to_dict(), indent=1) + "\n", encoding="utf-8")
    return ScorerFit(candidates=int(labels.size), matching=int(labels.sum()), target=target)
