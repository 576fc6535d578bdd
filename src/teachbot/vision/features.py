"""Feature extractors of seed 002 §4: fixed-length vectors in [-1, 1] from a RoiPic.

The extractors, each a pure function of a :class:`~teachbot.types.RoiPic`
(RGB uint8 crop plus boolean object mask):

* :func:`tiny_pic` -- the "pixel pattern" (TinyPic): the isolated object
  (background set to black, cropped to the mask's bounding box) scaled to
  16 x 16 RGB, 768 values.
* :func:`colour_texture_features` -- the twelve colour and texture features
  of seed 002 Table 1, 79 values (layout in :data:`COLOUR_TEXTURE_LAYOUT`).
* :func:`keypoint_hash` -- the seed's "standardised SURF" with a free
  detector (``detector="sift"`` or ``"orb"``; the ensemble uses ORB,
  3x faster and no worse here, docs/EVALUATION.md), a 256-bin histogram.
* :func:`zernike_shape_features` -- optional, issue 3's neuro-Zernike
  magnitudes of the mask (12 values).

Degenerate input
----------------
A RoiPic whose mask has no True pixel, or whose image and mask disagree in
shape, raises :class:`ValueError` in every extractor (there is no object to
describe, and a silent vector of zeros would teach the learner a fake
view). An object without any chromatic pixel is *not* degenerate: its colour
proportions are all 0 (-1 after scaling) and the sine/cosine of its mean hue
are 0. An object without any keypoint gives the all-zero hash (documented
in :func:`keypoint_hash`).

Scaling to [-1, 1]
------------------
Proportions and means in [0, 1] are mapped by ``2 p - 1``; sine and cosine
are already in [-1, 1]; the keypoint histogram is divided by its largest bin,
so it lies in [0, 1].
"""

from __future__ import annotations

from functools import lru_cache

import cv2
import numpy as np

from teachbot.types import RoiPic
from teachbot.vision.colour import S_MIN_CHROMATIC, V_MIN_CHROMATIC, hue_bin_memberships

TINY_PIC_SIDE = 16
TINY_PIC_LENGTH = TINY_PIC_SIDE * TINY_PIC_SIDE * 3

HUE_BIN_COUNTS = (6, 9, 12)
HUE_SHIFTS_DEG = (0.0, 30.0)
HUE_HALF_WIDTH_DEG = 20.0
SPECTRUM_BINS = 8

#: Layout of :func:`colour_texture_features`: (name, length) in order. Table 1
#: of seed 002 lists twelve features; the multi-valued ones (the colour
#: proportions and the two spectra) take several slots.
COLOUR_TEXTURE_LAYOUT: tuple[tuple[str, int], ...] = (
    # proportion of the coloured pixels falling in each overlapping hue bin
    # (6, 9, 12 bins, each unshifted then shifted by 30 degrees): 54 slots
    *((f"hue_bins_{n}_shift{int(s)}", n) for s in HUE_SHIFTS_DEG for n in HUE_BIN_COUNTS),
    ("coloured_proportion", 1),  # coloured pixels / object pixels
    ("mean_hue_sin", 1),  # circular mean hue of the coloured pixels
    ("mean_hue_cos", 1),
    ("object_mean_value", 1),
    ("object_mean_saturation", 1),
    ("coloured_mean_value", 1),
    ("coloured_mean_saturation", 1),
    ("uncoloured_mean_grey", 1),  # mean V of the not coloured object pixels
    ("object_proportion", 1),  # object pixels / crop pixels
    ("colour_spectrum", SPECTRUM_BINS),  # saturation histogram of coloured pixels
    ("brightness_spectrum", SPECTRUM_BINS),  # value histogram of not coloured pixels
)
COLOUR_TEXTURE_LENGTH = sum(n for _, n in COLOUR_TEXTURE_LAYOUT)

KEYPOINT_HASH_LENGTH = 256
KEYPOINT_DETECTORS = ("sift", "orb")


def _check_roi(roi: RoiPic) -> tuple[np.ndarray, np.ndarray]:
    """Validated (image, mask) of a RoiPic, or a ValueError naming the problem."""
    if not isinstance(roi, RoiPic):
        raise ValueError(f"expected a RoiPic, got {type(roi).__name__}")
    image, mask = np.asarray(roi.image), np.asarray(roi.mask)
    if image.dtype != np.uint8 or image.ndim != 3 or image.shape[2] != 3:
        raise ValueError(
            f"RoiPic.image must be RGB uint8 of shape (h, w, 3), got dtype {image.dtype} "
            f"and shape {image.shape}"
        )
    if mask.shape != image.shape[:2]:
        raise ValueError(
            f"RoiPic.mask shape {mask.shape} does not match the image's {image.shape[:2]}"
        )
    mask = mask.astype(bool, copy=False)
    if not mask.any():
        raise ValueError("RoiPic.mask has no object pixel; nothing to describe")
    return image, mask


def _mask_bbox(mask: np.ndarray) -> tuple[slice, slice]:
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    return slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1)


def isolate(roi: RoiPic) -> np.ndarray:
    """The object alone: background pixels black, cropped to the mask's bounding box."""
    image, mask = _check_roi(roi)
    ys, xs = _mask_bbox(mask)
    crop = image[ys, xs].copy()
    crop[~mask[ys, xs]] = 0
    return crop


def tiny_pic(roi: RoiPic, *, side: int = TINY_PIC_SIDE) -> np.ndarray:
    """Seed 002's TinyPic: the isolated object scaled to ``side x side`` RGB.

    The object is scaled to fill the square (aspect ratio not kept, as in the
    seed's Fig. 3) with area interpolation (an average, not a sample, so
    small textures do not alias).

    Returns
    -------
    ndarray of float32, shape ``(side * side * 3,)``
        Row-major ``(row, column, RGB)`` values ``2 * v / 255 - 1`` in [-1, 1].
    """
    if side < 1:
        raise ValueError(f"side must be >= 1, got {side}")
    small = cv2.resize(isolate(roi), (side, side), interpolation=cv2.INTER_AREA)
    return (small.reshape(-1).astype(np.float32) * (2.0 / 255.0) - 1.0).astype(np.float32)


@lru_cache(maxsize=8)
def _hue_bin_table(n_bins: int, shift_deg: float) -> np.ndarray:
    """Membership of each full-range 8-bit hue value (0-255) in the overlapping bins.

    Features are computed from a 256-bin hue histogram times this table,
    which equals binning every pixel but costs one small product.
    """
    centres = (np.arange(256, dtype=np.float32) + 0.5) / 256.0
    member = hue_bin_memberships(
        centres, n_bins, shift_deg=shift_deg, half_width_deg=HUE_HALF_WIDTH_DEG
    )
    return member.astype(np.float64)


_S_MIN_U8 = int(np.ceil(S_MIN_CHROMATIC * 255))
_V_MIN_U8 = int(np.ceil(V_MIN_CHROMATIC * 255))
_SPECTRUM_OF_U8 = np.minimum(np.arange(256) * SPECTRUM_BINS // 256, SPECTRUM_BINS - 1)


def colour_texture_features(roi: RoiPic) -> np.ndarray:
    """The twelve colour and texture features of seed 002 Table 1 (79 values).

    "Coloured" pixels are object pixels with saturation >= ``S_MIN_CHROMATIC``
    and value >= ``V_MIN_CHROMATIC`` (the project's colour table). Hue bins
    are centred on ``k * 360 / n`` degrees and span +-20 degrees, so they
    overlap (seed 002 §4); the second set shifts the hue by 30 degrees before
    binning. The two spectra divide saturation (of the coloured pixels) and
    value (of the not coloured pixels) into eight equal components each,
    as the seed's "dividing their spaces in eight components". Layout:
    :data:`COLOUR_TEXTURE_LAYOUT`. HSV is OpenCV's full-range 8-bit
    conversion (hue = H / 256), as everywhere in the project.

    Returns
    -------
    ndarray of float32, shape ``(79,)``, values in [-1, 1]
    """
    image, mask = _check_roi(roi)
    hsv = cv2.cvtColor(image, cv2.COLOR_RGB2HSV_FULL)[mask]  # (n, 3) uint8, object only
    hue, sat, val = hsv[:, 0], hsv[:, 1], hsv[:, 2]
    coloured = (sat >= _S_MIN_U8) & (val >= _V_MIN_U8)
    n_obj = hue.size
    n_col = int(np.count_nonzero(coloured))
    grey = val[~coloured]
    hue_hist = np.bincount(hue[coloured], minlength=256).astype(np.float64)
    parts: list[np.ndarray] = []
    for shift in HUE_SHIFTS_DEG:
        for n_bins in HUE_BIN_COUNTS:
            parts.append(hue_hist @ _hue_bin_table(n_bins, shift) / max(n_col, 1))
    if n_col:
        angle = (np.arange(256) + 0.5) * (2.0 * np.pi / 256.0)
        s, c = hue_hist @ np.sin(angle), hue_hist @ np.cos(angle)
        norm = np.hypot(s, c)
        # The direction of the circular mean; a balanced spread of hues gives 0, 0.
        sin_c, cos_c = (s / norm, c / norm) if norm > 1e-9 * n_col else (0.0, 0.0)
        col_v = float(val[coloured].mean()) / 255.0
        col_s = float(sat[coloured].mean()) / 255.0
    else:
        sin_c = cos_c = col_v = col_s = 0.0
    scalars01 = [
        n_col / n_obj,
        0.0,  # placeholders for sin / cos (already in [-1, 1], set below)
        0.0,
        float(val.mean()) / 255.0,
        float(sat.mean()) / 255.0,
        col_v,
        col_s,
        float(grey.mean()) / 255.0 if grey.size else 0.0,
        n_obj / mask.size,
    ]
    sat_spec = np.bincount(_SPECTRUM_OF_U8[sat[coloured]], minlength=SPECTRUM_BINS)
    val_spec = np.bincount(_SPECTRUM_OF_U8[grey], minlength=SPECTRUM_BINS)
    proportions = np.concatenate(
        [*parts, scalars01, sat_spec / max(n_col, 1), val_spec / max(grey.size, 1)]
    )
    out = 2.0 * proportions - 1.0
    n_hue = sum(len(p) for p in parts)
    out[n_hue + 1] = sin_c
    out[n_hue + 2] = cos_c
    return np.clip(out, -1.0, 1.0).astype(np.float32)


@lru_cache(maxsize=4)
def _detector(kind: str):
    # Detectors are built once per kind (input-keyed cache, no other state).
    if kind == "sift":
        return cv2.SIFT_create()
    # Small RoIs: a patch of 31 with edge threshold 31 finds nothing on a 64 px crop.
    # Four pyramid levels (scale range 1.7): RoIs arrive at roughly one size, and the
    # default eight cost 40 % more time for no better hash (docs/EVALUATION.md).
    return cv2.ORB_create(
        nfeatures=500, nlevels=4, edgeThreshold=15, patchSize=15, fastThreshold=10
    )


def _box_sums(integral: np.ndarray, x0, y0, x1, y1) -> np.ndarray:
    """Sums of ``image[y0:y1, x0:x1]`` for arrays of boxes, from an integral image."""
    return integral[y1, x1] - integral[y0, x1] - integral[y1, x0] + integral[y0, x0]


def _laplacian_signs(grey: np.ndarray, keypoints) -> np.ndarray:
    """True where the Laplacian at a keypoint is positive (a dark blob on bright ground).

    SURF's "Laplacian" bit is the sign of the Hessian's trace at the
    keypoint's scale, computed there with box filters. OpenCV's SIFT keeps
    only ``|DoG response|`` and ORB none, so the sign is computed here the
    SURF way: with an integral image, the mean of a box of side ``2 sigma``
    around the keypoint minus the mean of the ring out to ``4 sigma``
    (a box-filter difference of Gaussians, whose sign is the negative of
    the Laplacian's), ``sigma = size / 2`` as in SIFT's keypoint sizes.
    """
    integral = cv2.integral(grey, sdepth=cv2.CV_64F)
    h, w = grey.shape
    pts = np.array([kp.pt for kp in keypoints], dtype=np.float64).reshape(-1, 2)
    sigma = np.maximum(np.array([kp.size for kp in keypoints], dtype=np.float64) / 2.0, 1.0)

    def box(r):
        x0 = np.clip(np.round(pts[:, 0] - r).astype(int), 0, w)
        x1 = np.clip(np.round(pts[:, 0] + r).astype(int) + 1, 0, w)
        y0 = np.clip(np.round(pts[:, 1] - r).astype(int), 0, h)
        y1 = np.clip(np.round(pts[:, 1] + r).astype(int) + 1, 0, h)
        area = np.maximum((x1 - x0) * (y1 - y0), 1)
        return _box_sums(integral, x0, y0, x1, y1), area

    inner, inner_area = box(sigma)
    outer, outer_area = box(2.0 * sigma)
    ring_mean = (outer - inner) / np.maximum(outer_area - inner_area, 1)
    return inner / inner_area < ring_mean


def standardise_descriptors(descriptors: np.ndarray, laplacian_positive: np.ndarray) -> np.ndarray:
    """Seed 002's standardisation: each descriptor -> one byte.

    The descriptor is summed in eight equal blocks (SIFT: 128 values in blocks
    of 16, i.e. the seed's 64-value SURF blocks of eight after summing
    neighbouring pairs; ORB: 256 bits unpacked, blocks of 32 bits counted);
    bit ``k`` (k = 0..6) is 1 where block ``k + 1`` rises over block ``k``;
    bit 7 is the Laplacian sign.

    Returns
    -------
    ndarray of uint8, shape ``(n,)``
    """
    d = np.asarray(descriptors)
    if d.dtype == np.uint8 and d.ndim == 2 and d.shape[1] == 32:  # ORB: binary strings
        d = np.unpackbits(d, axis=1)
    d = d.astype(np.float32)
    if d.ndim != 2 or d.shape[1] % 8:
        raise ValueError(f"descriptors must be (n, 8k), got shape {d.shape}")
    blocks = d.reshape(d.shape[0], 8, -1).sum(axis=2)
    rises = (np.diff(blocks, axis=1) > 0).astype(np.uint8)  # (n, 7)
    weights = (1 << np.arange(7)).astype(np.uint8)
    codes = (rises * weights).sum(axis=1).astype(np.uint8)
    return codes | (np.asarray(laplacian_positive, dtype=np.uint8) << 7)


def keypoint_hash(roi: RoiPic, *, detector: str = "sift", min_side: int = 64) -> np.ndarray:
    """Standardised keypoint hash (seed 002 "standardised SURF") with a free detector.

    Keypoints are detected inside the object mask on the grey crop (upscaled
    so its shorter side is at least ``min_side`` px: detectors find nothing
    in tiny crops), each descriptor becomes one byte by
    :func:`standardise_descriptors`, and the bytes' 256-bin histogram is
    divided by its largest bin.

    Parameters
    ----------
    detector : {"sift", "orb"}
        SIFT (128-d float descriptors) or ORB (256-bit binary descriptors).
        SURF itself is patented and not in the free OpenCV builds.

    Returns
    -------
    ndarray of float32, shape ``(256,)``, values in [0, 1]
        All zeros when no keypoint is found (a plain, texture-less object).
    """
    if detector not in KEYPOINT_DETECTORS:
        raise ValueError(f"detector must be one of {KEYPOINT_DETECTORS}, got {detector!r}")
    image, mask = _check_roi(roi)
    grey = cv2.cvtColor(image, cv2.COLOR_RGB2GRAY)
    m8 = mask.astype(np.uint8) * 255
    short = min(grey.shape)
    if short < min_side:
        scale = min_side / short
        size = (round(grey.shape[1] * scale), round(grey.shape[0] * scale))
        grey = cv2.resize(grey, size, interpolation=cv2.INTER_LINEAR)
        m8 = cv2.resize(m8, size, interpolation=cv2.INTER_NEAREST)
    keypoints, descriptors = _detector(detector).detectAndCompute(grey, m8)
    hist = np.zeros(KEYPOINT_HASH_LENGTH, dtype=np.float32)
    if descriptors is None or len(keypoints) == 0:
        return hist
    codes = standardise_descriptors(descriptors, _laplacian_signs(grey, keypoints))
    hist += np.bincount(codes, minlength=KEYPOINT_HASH_LENGTH).astype(np.float32)
    return hist / hist.max()


def keypoint_hash_orb(roi: RoiPic) -> np.ndarray:
    """:func:`keypoint_hash` with the ORB detector."""
    return keypoint_hash(roi, detector="orb")


def zernike_shape_features(roi: RoiPic) -> np.ndarray:
    """Neuro-Zernike shape features (issue 3) of the RoiPic's mask, squashed into [-1, 1].

    The 12 magnitude coefficients of
    :func:`teachbot.vision.shape.zernike_magnitude_features` through
    ``tanh``; the 12 phase coefficients are left out (they swing by tens
    between neighbouring poses, measured on COIL-100). About 10-30 ms per
    RoI, so this learner is not in the default ensemble.
    """
    from teachbot.vision.shape import zernike_magnitude_features  # optional, heavy

    _check_roi(roi)
    return np.tanh(zernike_magnitude_features(roi.mask)).astype(np.float32)


#: Name -> extractor, the feature types the ensemble knows.
EXTRACTORS = {
    "colour_texture": colour_texture_features,
    "tiny_pic": tiny_pic,
    "keypoint_sift": keypoint_hash,
    "keypoint_orb": keypoint_hash_orb,
    "zernike": zernike_shape_features,
}
