"""Colour-first object extraction (seed 000 "edge detection based on colour",
seed 001 §IV.C steps 1-6, seed 002 RoiPicFinder).

Pipeline of :func:`extract_regions`:

1. RGB -> HSV (full-range 8-bit hue, :mod:`teachbot.vision.colour`);
2. threshold: the pixels of one named colour, or all chromatic pixels;
3. morphological opening (removes specks) then closing (fills pinholes and
   thin gaps), elliptical kernel scaled with the frame;
4. border following with holes and children (Suzuki-Abe, OpenCV
   ``findContours`` with ``RETR_TREE``): even depths of the tree are object
   outlines, odd depths are holes, an object inside a hole is a child;
5. regions of interest: mask, contour, holes, bounding box, centroid, area,
   colour name by pixel vote with confidence, and the cropped RoiPic.

Blobs smaller than ``min_area_fraction`` of the frame (default 0.05 %,
154 pixels at 640x480: a 12x12 pixel object) are dropped as noise.
"""

from __future__ import annotations

import cv2
import numpy as np

from teachbot.types import Region, RoiPic
from teachbot.vision.colour import (
    COLOUR_NAMES,
    HUE_LUT,
    V_MAX_BLACK,
    chromatic_mask_u8,
    colour_labels_u8,
    colour_mask_u8,
    rgb_to_hsv_u8,
)
from teachbot.vision.image import as_rgb

DEFAULT_MIN_AREA_FRACTION = 0.0005


def morph_kernel_size(shape: tuple[int, ...]) -> int:
    """Odd kernel side for opening/closing: about 1 % of the shorter side, at least 3."""
    k = max(3, round(min(shape[:2]) / 100))
    return k if k % 2 else k + 1


def clean_mask(mask: np.ndarray, *, ksize: int | None = None) -> np.ndarray:
    """Opening then closing of a uint8 0/255 mask with an elliptical kernel."""
    k = morph_kernel_size(mask.shape) if ksize is None else ksize
    if k <= 1:
        return mask
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (k, k))
    opened = cv2.morphologyEx(mask, cv2.MORPH_OPEN, kernel)
    return cv2.morphologyEx(opened, cv2.MORPH_CLOSE, kernel)


ANY_COLOUR = "any"


def foreground_mask(hsv_u8: np.ndarray, colour: str | None = None) -> np.ndarray:
    """uint8 0/255 mask of one colour's pixels, of all chromatic pixels (None), or of
    every pixel that is not black (``"any"``: objects on a black background, the
    set-up of seed 000 §3 and of COIL)."""
    if colour is None:
        return chromatic_mask_u8(hsv_u8)
    if colour == ANY_COLOUR:
        return cv2.inRange(hsv_u8, (0, 0, int(np.floor(V_MAX_BLACK * 255)) + 1), (255, 255, 255))
    return colour_mask_u8(hsv_u8, colour)


def chromatic_codes_u8(hsv_u8: np.ndarray, chroma: np.ndarray | None = None) -> np.ndarray:
    """The chromatic colour code of each pixel, 0 where it is not chromatic.

    :func:`colour_labels_u8` without its white and black steps: those only
    matter for a region less than a third chromatic, which :func:`_vote` then
    labels in full. ``chroma`` is :func:`chromatic_mask_u8` of the frame when the
    caller has it.
    """
    if chroma is None:
        chroma = chromatic_mask_u8(hsv_u8)
    # codes are < 16, so AND with the 0/255 chroma mask keeps or clears them
    return cv2.bitwise_and(cv2.LUT(hsv_u8[..., 0], HUE_LUT), chroma)


def _vote(codes: np.ndarray, mask_u8: np.ndarray, hsv_u8: np.ndarray) -> tuple[str, float]:
    """:func:`~teachbot.vision.colour.vote_colour` of the pixels under a mask (0 / non-0).

    ``codes`` are :func:`chromatic_codes_u8` (or full labels) of the crop; counted by
    one histogram call. With a third of the pixels chromatic only chromatic
    colours compete (vote_colour's rule) and these counts decide; otherwise the
    crop is labelled in full (white, black, grey) from ``hsv_u8``. Same result as
    vote_colour on the full labels.
    """
    n = len(COLOUR_NAMES)
    counts = cv2.calcHist([codes], [0], mask_u8, [n], [0, n]).ravel().astype(np.int64)
    total = int(counts.sum())
    if total == 0:
        return "unknown", 0.0
    chroma = counts[3:]
    if chroma.sum() * 3 < total:
        full = colour_labels_u8(hsv_u8)
        counts = cv2.calcHist([full], [0], mask_u8, [n], [0, n]).ravel().astype(np.int64)
        best = int(np.argmax(counts))
    else:
        best = 3 + int(np.argmax(chroma))
    return COLOUR_NAMES[best], float(counts[best]) / total


def regions_from_mask(
    mask: np.ndarray,
    rgb: np.ndarray,
    hsv_u8: np.ndarray,
    *,
    min_area: float,
    labels: np.ndarray | None = None,
) -> list[Region]:
    """Trace a clean binary mask into :class:`~teachbot.types.Region` objects.

    Parameters
    ----------
    mask : uint8 array, 0/255
    rgb : the frame the mask came from (for the RoiPic crop)
    hsv_u8 : the frame in full-range HSV (for the colour vote, labelled per crop only)
    min_area : regions with a smaller filled area (pixels) are dropped
    labels : the frame's chromatic colour codes (:func:`chromatic_codes_u8` of
        ``hsv_u8``), when the caller has them already; each region's crop is
        coded otherwise
    """
    contours, hierarchy = cv2.findContours(mask, cv2.RETR_TREE, cv2.CHAIN_APPROX_SIMPLE)
    if hierarchy is None or len(contours) == 0:
        return []
    hier = hierarchy[0]  # rows: next, previous, first child, parent
    depth = np.zeros(len(contours), dtype=np.int32)
    for i in range(len(contours)):
        p = hier[i][3]
        d = 0
        while p != -1:
            d += 1
            p = hier[p][3]
        depth[i] = d
    regions: list[Region] = []
    index_of: dict[int, int] = {}
    parent_object: dict[int, int] = {}
    for i in range(len(contours)):
        if depth[i] % 2:
            continue
        contour = contours[i]
        if cv2.contourArea(contour) < min_area:
            continue
        x, y, w, h = cv2.boundingRect(contour)
        holes = []
        child = hier[i][2]
        while child != -1:
            holes.append(contours[child])
            child = hier[child][0]
        crop_mask = np.zeros((h, w), dtype=np.uint8)
        cv2.drawContours(crop_mask, [contour], -1, 255, thickness=cv2.FILLED, offset=(-x, -y))
        if holes:
            cv2.drawContours(crop_mask, holes, -1, 0, thickness=cv2.FILLED, offset=(-x, -y))
            # a hole's own boundary pixels belong to the object
            cv2.drawContours(crop_mask, holes, -1, 255, thickness=1, offset=(-x, -y))
        m = cv2.moments(crop_mask, binaryImage=True)
        area = float(m["m00"])
        if area < min_area:
            continue
        boolean = crop_mask > 0
        crop_hsv = hsv_u8[y : y + h, x : x + w]
        crop_codes = (chromatic_codes_u8(crop_hsv) if labels is None
                      else labels[y : y + h, x : x + w])
        colour, confidence = _vote(crop_codes, crop_mask, crop_hsv)
        centroid = (x + m["m10"] / area, y + m["m01"] / area)
        regions.append(
            Region(
                bbox=(int(x), int(y), int(w), int(h)),
                centroid=(float(centroid[0]), float(centroid[1])),
                area=area,
                contour=contour.reshape(-1, 2).astype(np.int32),
                holes=[hole.reshape(-1, 2).astype(np.int32) for hole in holes],
                colour=colour,
                colour_confidence=confidence,
                roi=RoiPic(image=rgb[y : y + h, x : x + w].copy(), mask=boolean),
            )
        )
        index_of[i] = len(regions) - 1
        if depth[i] >= 2:
            parent_object[i] = hier[hier[i][3]][3]  # the object whose hole holds us
    for i, parent in parent_object.items():
        if parent in index_of:
            regions[index_of[parent]].children.append(index_of[i])
    return regions


def shifted(r: Region, dx: int, dy: int) -> Region:
    """``r`` moved by ``(dx, dy)`` pixels: a region found in a crop, in the frame's pixels."""
    x, y, w, h = r.bbox
    off = np.array([dx, dy], dtype=np.int32)
    return Region(
        bbox=(x + dx, y + dy, w, h),
        centroid=(r.centroid[0] + dx, r.centroid[1] + dy),
        area=r.area,
        contour=r.contour + off,
        holes=[hole + off for hole in r.holes],
        colour=r.colour,
        colour_confidence=r.colour_confidence,
        roi=r.roi,
    )


def split_by_colour(
    region: Region,
    rgb: np.ndarray,
    hsv_u8: np.ndarray,
    *,
    min_area: float,
    min_share: float = 0.1,
    ksize: int | None = None,
    labels: np.ndarray | None = None,
) -> list[Region]:
    """Split a region of mixed colours into one region per colour.

    A chromatic mask joins touching objects of different colours (an orange
    beside a banana, red apples in an orange crate); within the region's box,
    each chromatic colour holding at least ``min_share`` of its pixels is
    traced on its own. Returns ``[region]`` when nothing splits off.
    """
    x, y, w, h = region.bbox
    crop = (chromatic_codes_u8(hsv_u8[y : y + h, x : x + w]) if labels is None
            else labels[y : y + h, x : x + w])
    n = len(COLOUR_NAMES)
    mask_u8 = region.roi.mask.view(np.uint8)  # 0/1: a mask for calcHist and bitwise_and
    counts = cv2.calcHist([crop], [0], mask_u8, [n], [0, n]).ravel()
    total = max(1.0, float(counts.sum()))
    parts: list[Region] = []
    for code in range(3, n):
        if counts[code] < min_share * total:
            continue
        same = cv2.inRange(crop, code, code)
        sub = cv2.bitwise_and(same, same, mask=mask_u8)
        sub = clean_mask(sub, ksize=ksize)
        found = regions_from_mask(
            sub, rgb[y : y + h, x : x + w], hsv_u8[y : y + h, x : x + w], min_area=min_area,
            labels=crop,
        )
        parts.extend(shifted(r, x, y) for r in found)
    return parts or [region]


def split_touching(
    region: Region,
    rgb: np.ndarray,
    hsv_u8: np.ndarray,
    *,
    min_area: float,
    solidity_below: float = 0.9,
    peak_ratio: float = 0.55,
) -> list[Region]:
    """Split touching objects of one colour (a pile of oranges) by watershed.

    Only regions clearly not convex (area / convex-hull area below
    ``solidity_below``) are tried. Markers are the connected parts of the
    distance transform above ``peak_ratio`` of its maximum; with two or more,
    OpenCV's watershed on the crop divides the mask between them.
    """
    hull = cv2.convexHull(region.contour.reshape(-1, 1, 2))
    hull_area = cv2.contourArea(hull)
    if hull_area <= 0 or region.area / hull_area >= solidity_below:
        return [region]
    mask = region.roi.mask.astype(np.uint8)
    dist = cv2.distanceTransform(mask, cv2.DIST_L2, 5)
    peaks = (dist > peak_ratio * float(dist.max())).astype(np.uint8)
    n, markers = cv2.connectedComponents(peaks)
    if n <= 2:  # background + one peak: a single object
        return [region]
    markers = markers.astype(np.int32)
    markers[mask == 0] = n  # one marker for the background
    x, y, w, h = region.bbox
    crop = np.ascontiguousarray(rgb[y : y + h, x : x + w][:, :, ::-1])
    cv2.watershed(crop, markers)
    parts: list[Region] = []
    for label in range(1, n):
        sub = ((markers == label) & (mask > 0)).astype(np.uint8) * 255
        found = regions_from_mask(
            sub, rgb[y : y + h, x : x + w], hsv_u8[y : y + h, x : x + w], min_area=min_area
        )
        parts.extend(shifted(r, x, y) for r in found)
    return parts or [region]


def extract_regions(
    image: np.ndarray,
    *,
    colour: str | None = None,
    order: str = "rgb",
    min_area_fraction: float = DEFAULT_MIN_AREA_FRACTION,
    morph_ksize: int | None = None,
    split_below: float = 0.8,
    separate_touching: bool = False,
) -> list[Region]:
    """Find coloured objects in a frame, colour first (seed 000 Table 2, right column).

    Parameters
    ----------
    image : ndarray
        Any accepted image (:mod:`teachbot.vision.image`); RGB unless
        ``order="bgr"``.
    colour : str, optional
        Only objects of this colour (a name of
        :data:`teachbot.vision.colour.COLOUR_NAMES`, e.g. "yellow", "black");
        all chromatic objects when omitted; ``"any"`` for every object that
        is not black (on a black background).
    min_area_fraction : float
        Smallest object, as a fraction of the frame area.
    morph_ksize : int, optional
        Side of the opening/closing kernel; about 1 % of the shorter image
        side by default.
    split_below : float
        In all-colour mode, a region whose winning colour holds less than this
        share of its pixels is split into one region per colour
        (:func:`split_by_colour`); 0 disables splitting.
    separate_touching : bool
        Also split touching objects of one colour by watershed
        (:func:`split_touching`); off by default, since it costs time and
        can cut a single non-convex object.

    Returns
    -------
    list of Region
        Largest first.
    """
    if not 0.0 <= min_area_fraction < 1.0:
        raise ValueError(f"min_area_fraction must be in [0, 1), got {min_area_fraction}")
    rgb = as_rgb(image, order=order)
    hsv = rgb_to_hsv_u8(rgb)
    raw = foreground_mask(hsv, colour)
    mask = clean_mask(raw, ksize=morph_ksize)
    min_area = max(1.0, min_area_fraction * rgb.shape[0] * rgb.shape[1])
    # one coding of the frame serves every region's vote and split
    labels = chromatic_codes_u8(hsv, raw if colour is None else None)
    regions = regions_from_mask(mask, rgb, hsv, min_area=min_area, labels=labels)
    if colour is None and split_below > 0:
        split: list[Region] = []
        for r in regions:
            if r.colour_confidence < split_below:
                split.extend(split_by_colour(r, rgb, hsv, min_area=min_area, ksize=morph_ksize,
                                             labels=labels))
            else:
                split.append(r)
        regions = split
    if separate_touching:
        regions = [p for r in regions for p in split_touching(r, rgb, hsv, min_area=min_area)]
    if colour is not None and colour != ANY_COLOUR:
        for r in regions:
            # the colour was asked for; the confidence is its share of the region
            r.colour = colour
    order_idx = sorted(range(len(regions)), key=lambda i: -regions[i].area)
    remap = {old: new for new, old in enumerate(order_idx)}
    out = [regions[i] for i in order_idx]
    for r in out:
        r.children = sorted(remap[c] for c in r.children)
    return out
