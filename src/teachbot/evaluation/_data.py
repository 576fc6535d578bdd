"""Readers of the evaluation data sets in ``settings.data_dir`` (not a command)."""

from __future__ import annotations

import csv
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

from teachbot.types import BBox


@dataclass(frozen=True)
class BoxedImage:
    path: Path
    width: int
    height: int
    boxes: list[tuple[str, BBox]]


def data_path(root: str | Path, name: str) -> Path:
    p = Path(root) / name
    if not p.is_dir():
        raise ValueError(
            f"data set {name!r} not found under {Path(root).resolve()}; "
            "set data_dir (TEACHBOT_DATA_DIR) or pass --data"
        )
    return p


def read_boxed_images(folder: Path) -> list[BoxedImage]:
    """``labels.csv`` rows ``file,label,xmin,ymin,xmax,ymax,width,height,...`` grouped by image."""
    csv_path = folder / "labels.csv"
    if not csv_path.is_file():
        raise ValueError(f"{csv_path} not found: a boxed-image set needs labels.csv")
    grouped: dict[str, list[dict[str, str]]] = defaultdict(list)
    with csv_path.open(newline="", encoding="utf-8") as fh:
        for row in csv.DictReader(fh):
            grouped[row["file"]].append(row)
    out = []
    for name, rows in sorted(grouped.items()):
        boxes = []
        for r in rows:
            x0, y0, x1, y1 = (int(float(r[k])) for k in ("xmin", "ymin", "xmax", "ymax"))
            boxes.append((r["label"], (x0, y0, x1 - x0, y1 - y0)))
        out.append(BoxedImage(folder / name, int(rows[0]["width"]), int(rows[0]["height"]), boxes))
    return out


def read_labelled_images(folder: Path) -> list[tuple[Path, str]]:
    """``labels.csv`` rows ``file,label,...`` as (path, label)."""
    csv_path = folder / "labels.csv"
    if not csv_path.is_file():
        raise ValueError(f"{csv_path} not found: an image set needs labels.csv")
    with csv_path.open(newline="", encoding="utf-8") as fh:
        return [(folder / r["file"], r["label"]) for r in csv.DictReader(fh)]


def scale_box(box: BBox, scale: float) -> BBox:
    return tuple(round(v * scale) for v in box)  # type: ignore[return-value]
