"""Coloured objects in image files and videos: the vision work behind ``teachbot detect``.

The command parses, names outputs and prints; this module reads frames, finds the
regions (colour-first extraction, seeds 000/001/002), labels their shapes and
draws them. It imports OpenCV and numpy, so a command imports it only when it runs.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from teachbot.types import Region
from teachbot.vision.colour import CHROMATIC_NAMES, COLOUR_NAMES
from teachbot.vision.draw import annotate
from teachbot.vision.enhance import median_denoise
from teachbot.vision.image import read_image_scaled
from teachbot.vision.segment import extract_regions
from teachbot.vision.segment_shapes import ShapeCache

__all__ = [
    "COLOUR_NAMES",
    "DETECT_MAX_SIDE",
    "DETECT_MODES",
    "IMAGE_SUFFIXES",
    "VIDEO_SUFFIXES",
    "DetectParams",
    "Frame",
    "ShapeCache",
    "detect_regions",
    "expand_inputs",
    "iter_numbered_frames",
    "region_record",
    "video_length",
    "write_annotated",
]

#: Photos with a longer side beyond this are shrunk for detection (a 24-megapixel
#: photo is 6000 px wide); boxes are reported in the photo's own pixels.
DETECT_MAX_SIDE = 2048
DETECT_MODES = ("colour", "photo")
IMAGE_SUFFIXES = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp", ".ppm", ".pgm"}
VIDEO_SUFFIXES = {".mp4", ".avi", ".mkv", ".mov", ".m4v", ".mjpg", ".mjpeg"}


@dataclass(frozen=True)
class DetectParams:
    """How regions are found in one frame.

    Parameters
    ----------
    colour
        Only regions of this colour name (one of :data:`COLOUR_NAMES`, or ``"any"``
        for all that is not black); None for all chromatic regions.
    denoise
        Median-filter the frame first (kernel ``median_ksize``).
    shapes
        Label each region's shape with the shipped classifier.
    median_ksize
        Odd kernel size of the median filter.
    min_area_fraction
        Smallest region kept, as a fraction of the frame's area.
    mode
        ``"colour"``: the seeds' colour-first extraction; ``"photo"``: colour cut
        by edges with a region scorer (:mod:`teachbot.vision.photo`, for real
        photos; chromatic colours only, its own smallest size).
    """

    colour: str | None = None
    denoise: bool = False
    shapes: bool = True
    median_ksize: int = 5
    min_area_fraction: float = 0.001
    mode: str = "colour"

    def __post_init__(self) -> None:
        if self.mode not in DETECT_MODES:
            raise ValueError(f"unknown detect mode {self.mode!r}; known: {', '.join(DETECT_MODES)}")
        if self.mode == "photo" and self.colour is not None and self.colour not in CHROMATIC_NAMES:
            raise ValueError(f"--mode photo finds chromatic objects only; --colour "
                             f"{self.colour} is not one ({', '.join(CHROMATIC_NAMES)})")


@dataclass(frozen=True)
class Frame:
    """One frame of an input, or why it could not be read.

    ``index`` is None for a still image; ``scale`` maps the frame's pixels to the
    file's (a shrunk photo); ``rgb`` is None exactly when ``error`` is set.
    """

    name: str
    path: Path
    rgb: np.ndarray | None
    error: str | None = None
    index: int | None = None
    scale: float = 1.0


def video_length(path: Path) -> int:
    """Frames OpenCV reports for a video file (0 when it cannot open it)."""
    cap = cv2.VideoCapture(str(path))
    n = int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) if cap.isOpened() else 0
    cap.release()
    return max(n, 0)


def iter_numbered_frames(paths: list[Path]) -> Iterator[Frame]:
    """Every frame of every input, in order; an unreadable input is one :class:`Frame`
    with its ``error``."""
    for path in paths:
        if path.suffix.lower() in VIDEO_SUFFIXES:
            yield from _video_frames(path)
            continue
        try:
            rgb, factor = read_image_scaled(path, max_side=DETECT_MAX_SIDE)
        except ValueError as exc:
            yield Frame(str(path), path, None, str(exc))
        else:
            yield Frame(str(path), path, rgb, scale=factor)


def _video_frames(path: Path) -> Iterator[Frame]:
    if not path.is_file():
        yield Frame(str(path), path, None, f"{path}: no such video file")
        return
    cap = cv2.VideoCapture(str(path))
    if not cap.isOpened():
        yield Frame(str(path), path, None, f"{path}: cannot open video (mp4v, MJPG ... accepted)")
        return
    i = 0
    while True:
        ok, bgr = cap.read()
        if not ok:
            break
        yield Frame(f"{path}#{i}", path, cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), index=i)
        i += 1
    cap.release()
    if i == 0:
        yield Frame(str(path), path, None, f"{path}: the video has no readable frames")


def detect_regions(
    rgb: np.ndarray, params: DetectParams, shape_cache: ShapeCache | None = None,
) -> tuple[np.ndarray, list[Region]]:
    """The frame the regions were found in (denoised when asked) and the regions.

    With ``shape_cache`` (one per stream of frames), a region whose mask was seen
    before gets its shape from the cache, the same answer as ``label_shapes``.
    """
    frame = median_denoise(rgb, ksize=params.median_ksize) if params.denoise else rgb
    if params.mode == "photo":
        from teachbot.vision.photo import extract_photo_regions

        regions = extract_photo_regions(frame)
        if params.colour is not None:
            regions = [r for r in regions if r.colour == params.colour]
    else:
        regions = extract_regions(frame, colour=params.colour,
                                  min_area_fraction=params.min_area_fraction)
    if params.shapes and shape_cache is not None:
        shape_cache.label(regions)
    elif params.shapes:
        # the classifier's model is read on first use: not needed without shapes
        from teachbot.vision.shape import label_shapes

        label_shapes(regions)
    return frame, regions


def region_record(name: str, index: int, r: Region, scale: float = 1.0) -> dict[str, Any]:
    """One region as JSON; ``scale`` maps the detection frame's pixels to the file's."""
    return {
        "file": name,
        "index": index,
        "bbox": [round(v * scale) for v in r.bbox],
        "centroid": [round(r.centroid[0] * scale, 2), round(r.centroid[1] * scale, 2)],
        "area": round(r.area * scale * scale, 1) if scale != 1.0 else r.area,
        "colour": r.colour,
        "colour_confidence": round(r.colour_confidence, 4),
        "holes": len(r.holes),
        "shape": r.shape,
        "shape_confidence": round(r.shape_confidence, 4),
    }


def write_annotated(target: Path, frame: np.ndarray, regions: list[Region]) -> str | None:
    """Write ``frame`` with its regions drawn to ``target`` (PNG); why not, or None."""
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        ok = cv2.imwrite(str(target), cv2.cvtColor(annotate(frame, regions), cv2.COLOR_RGB2BGR))
    except (OSError, cv2.error) as exc:
        return str(exc)
    return None if ok else "OpenCV could not write it"


def expand_inputs(inputs: list[str]) -> list[tuple[Path, Path]]:
    """Each input file with the relative path its outputs are named after: a file
    found in a folder keeps its place under that folder, so ``x/pic.png`` and
    ``y/pic.png`` do not write over each other."""
    out: list[tuple[Path, Path]] = []
    for raw in inputs:
        p = Path(raw)
        if p.is_dir():
            found = sorted(q for q in p.rglob("*") if q.suffix.lower() in IMAGE_SUFFIXES)
            out.extend((q, q.relative_to(p)) for q in found)
        else:
            out.append((p, Path(p.name)))
    return out
