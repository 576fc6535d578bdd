"""Colour: HSV in [0, 1], the colour table of seed 000 (Table 1) and the
overlapping hue partitions of seed 002 (Table 1 features).

Hue convention
--------------
All hue, saturation and value numbers in this project are in ``[0, 1]``
(seed 000, Table 1): hue 0 is red, 1/3 green, 2/3 blue. OpenCV's 8-bit HSV is
converted in this module only: :func:`rgb_to_hsv_u8` uses OpenCV's *full*
range conversion (``COLOR_RGB2HSV_FULL``: hue 0-255, so ``hue = H / 256``),
which keeps 1.4 degree resolution instead of the 2 degrees of the default
0-179 range. :func:`opencv_hue_to_unit` converts the 0-179 convention for
callers holding such values.

The colour table
----------------
Seed 000 Table 1 gives hue ranges for the chromatic colours (yellow 0.084-0.25,
green -0.4167, cyan -0.5833, blue -0.75, magenta -0.9167, red the rest; its
red row "> 0.083 & <= 0.9168" is a misprint for the wrap-around complement),
value <= 0.19 for black and saturation <= 0.049 for white, and no saturation
or value bounds for the chromatic colours. Chosen here, with reasons:

* chromatic needs ``S >= 0.30`` and ``V >= 0.20``: below V 0.20 the table
  says black; below S 0.30 the hue of camera pixels (JPEG chroma noise,
  white-balance casts of white and grey surfaces) is unreliable and table tops
  and walls turn "coloured" (measured on the fruit photos, see
  docs/EVALUATION.md);
* white needs ``S <= 0.15`` and ``V >= 0.70``: the seed's 0.049 rejects almost
  every real white surface under indoor light; the value bound keeps mid greys
  out; pixels that are neither are "grey";
* orange (absent from Table 1) is carved out of the seed's wide yellow:
  hue 15-40 degrees (0.042-0.111); red keeps 330-15 degrees;
* the yellow/green border moves from the seed's 90 degrees (0.25) to 70
  (0.194): leaves and green apples photograph at 70-100 degrees and were
  called yellow; bananas and lemons sit at 45-60 (measured on the fruit
  photos, docs/EVALUATION.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from teachbot.vision.image import as_rgb


@dataclass(frozen=True)
class ColourRange:
    """One named colour as bounds in HSV [0, 1]. Hue bounds may wrap (lo > hi)."""

    name: str
    hue: tuple[float, float] | None  # None for achromatic colours
    sat: tuple[float, float]
    val: tuple[float, float]


S_MIN_CHROMATIC = 0.30
V_MIN_CHROMATIC = 0.20
V_MAX_BLACK = 0.19
S_MAX_WHITE = 0.15
V_MIN_WHITE = 0.70

#: Hue boundaries in [0, 1] (lower bound exclusive as in Table 1).
CHROMATIC_HUES: dict[str, tuple[float, float]] = {
    "red": (330 / 360, 15 / 360),  # wraps through 0
    "orange": (15 / 360, 40 / 360),
    "yellow": (40 / 360, 70 / 360),
    "green": (70 / 360, 0.4167),
    "cyan": (0.4167, 0.5833),
    "blue": (0.5833, 0.75),
    "magenta": (0.75, 0.9167),
}

COLOUR_TABLE: tuple[ColourRange, ...] = (
    ColourRange("black", None, (0.0, 1.0), (0.0, V_MAX_BLACK)),
    ColourRange("white", None, (0.0, S_MAX_WHITE), (V_MIN_WHITE, 1.0)),
    *(
        ColourRange(name, hue, (S_MIN_CHROMATIC, 1.0), (V_MIN_CHROMATIC, 1.0))
        for name, hue in CHROMATIC_HUES.items()
    ),
)

#: The seed's own Table 1, for comparison (chromatic rows without S/V bounds).
SEED_TABLE_1: dict[str, dict[str, tuple[float, float]]] = {
    "black": {"v": (0.0, 0.19)},
    "white": {"s": (0.0, 0.049)},
    "yellow": {"h": (0.084, 0.25)},
    "green": {"h": (0.25, 0.4167)},
    "cyan": {"h": (0.4167, 0.5833)},
    "blue": {"h": (0.5833, 0.75)},
    "magenta": {"h": (0.75, 0.9167)},
    "red": {"h": (0.9167, 0.083)},
}

#: Label codes of :func:`colour_labels`: 0 is grey (neither chromatic, black nor white).
COLOUR_NAMES: tuple[str, ...] = ("grey", "black", "white", *CHROMATIC_HUES)
CHROMATIC_NAMES: tuple[str, ...] = tuple(CHROMATIC_HUES)
_CODE = {name: i for i, name in enumerate(COLOUR_NAMES)}


def colour_code(name: str) -> int:
    """Label code of a colour name; ValueError lists the known names."""
    try:
        return _CODE[name]
    except KeyError:
        raise ValueError(f"unknown colour {name!r}; known: {', '.join(COLOUR_NAMES)}") from None


def opencv_hue_to_unit(h179: np.ndarray | float) -> np.ndarray | float:
    """OpenCV's default 8-bit hue (0-179, 2 degrees a step) to [0, 1)."""
    if isinstance(h179, np.ndarray):
        return h179.astype(np.float32) / 180.0
    return h179 / 180.0


def rgb_to_hsv_u8(rgb: np.ndarray) -> np.ndarray:
    """RGB uint8 -> HSV uint8 with *full-range* hue (``hue01 = H / 256``, ``S, V / 255``)."""
    return cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV_FULL)


def rgb_to_hsv(image: np.ndarray, *, order: str = "rgb") -> np.ndarray:
    """Any accepted image -> float32 HSV, each channel in [0, 1] (hue 0 = red)."""
    hsv = rgb_to_hsv_u8(as_rgb(image, order=order)).astype(np.float32)
    hsv[..., 0] *= 1.0 / 256.0
    hsv[..., 1:] *= 1.0 / 255.0
    return hsv


def _hue_lut() -> np.ndarray:
    """256-entry table: full-range 8-bit hue -> chromatic colour code."""
    lut = np.zeros(256, dtype=np.uint8)
    centres = (np.arange(256) + 0.5) / 256.0
    for name, (lo, hi) in CHROMATIC_HUES.items():
        inside = (centres > lo) | (centres <= hi) if lo > hi else (centres > lo) & (centres <= hi)
        lut[inside] = _CODE[name]
    return lut


_HUE_LUT = _hue_lut()
#: Full-range 8-bit hue -> chromatic colour code (read-only use outside this module).
HUE_LUT = _HUE_LUT
_S_CHROMA = int(np.ceil(S_MIN_CHROMATIC * 255))
_V_CHROMA = int(np.ceil(V_MIN_CHROMATIC * 255))
_V_BLACK = int(np.floor(V_MAX_BLACK * 255))
_S_WHITE = int(np.floor(S_MAX_WHITE * 255))
_V_WHITE = int(np.ceil(V_MIN_WHITE * 255))


def chromatic_mask_u8(hsv_u8: np.ndarray) -> np.ndarray:
    """255 where a full-range HSV pixel is chromatic (S and V above the table's bounds)."""
    return cv2.inRange(hsv_u8, (0, _S_CHROMA, _V_CHROMA), (255, 255, 255))


def colour_mask_u8(hsv_u8: np.ndarray, name: str) -> np.ndarray:
    """255 where a full-range HSV pixel has colour ``name`` (any of :data:`COLOUR_NAMES`)."""
    code = colour_code(name)
    if name == "black":
        return cv2.inRange(hsv_u8, (0, 0, 0), (255, 255, _V_BLACK))
    if name == "white":
        return cv2.inRange(hsv_u8, (0, 0, _V_WHITE), (255, _S_WHITE, 255))
    if name == "grey":
        return (colour_labels_u8(hsv_u8) == 0).astype(np.uint8) * 255
    hue_ok = cv2.LUT(hsv_u8[..., 0], (_HUE_LUT == code).astype(np.uint8) * 255)
    return cv2.bitwise_and(hue_ok, chromatic_mask_u8(hsv_u8))


def colour_labels_u8(hsv_u8: np.ndarray) -> np.ndarray:
    """Per-pixel colour code (index into :data:`COLOUR_NAMES`) of a full-range HSV image."""
    chroma = chromatic_mask_u8(hsv_u8)
    # codes are < 16, so AND with the 0/255 chroma mask keeps or clears them
    labels = cv2.bitwise_and(cv2.LUT(hsv_u8[..., 0], _HUE_LUT), chroma)
    white = cv2.inRange(hsv_u8, (0, 0, _V_WHITE), (255, _S_WHITE, 255))  # never chromatic
    labels[white > 0] = _CODE["white"]
    labels[hsv_u8[..., 2] <= _V_BLACK] = _CODE["black"]
    return labels


def colour_labels(image: np.ndarray, *, order: str = "rgb") -> np.ndarray:
    """Colour code of every pixel of an image (see :data:`COLOUR_NAMES`)."""
    return colour_labels_u8(rgb_to_hsv_u8(as_rgb(image, order=order)))


def vote_colour(
    labels: np.ndarray, mask: np.ndarray | None = None, *, chromatic_first: bool = True
) -> tuple[str, float]:
    """A region's colour name by its pixels' votes, with the winner's share as confidence.

    Parameters
    ----------
    labels : ndarray of uint8
        Colour codes (from :func:`colour_labels`).
    mask : ndarray of bool, optional
        The region's pixels; all pixels when omitted.
    chromatic_first : bool
        When at least a third of the pixels are chromatic, only chromatic
        colours compete (shading and highlights make achromatic pixels on
        any coloured object); the confidence is still over all pixels.
    """
    votes = labels[mask] if mask is not None else labels.ravel()
    total = votes.size
    if total == 0:
        return "unknown", 0.0
    counts = np.bincount(votes, minlength=len(COLOUR_NAMES))
    chroma = counts[3:]
    if chromatic_first and chroma.sum() * 3 >= total:
        best = 3 + int(np.argmax(chroma))
    else:
        best = int(np.argmax(counts))
    return COLOUR_NAMES[best], float(counts[best]) / total


def mean_rgb_colour(rgb: np.ndarray, mask: np.ndarray | None = None) -> str:
    """Seed 000's first colour method: the region's mean RGB against a colour map.

    The mean colour is matched to the nearest of the table's prototype RGB
    colours (Euclidean distance in RGB). Kept as the baseline that the HSV
    table is compared with in docs/EVALUATION.md.
    """
    pixels = rgb[mask] if mask is not None else rgb.reshape(-1, 3)
    if pixels.size == 0:
        return "unknown"
    mean = pixels.reshape(-1, 3).astype(np.float32).mean(axis=0)
    names = list(RGB_PROTOTYPES)
    protos = np.array([RGB_PROTOTYPES[n] for n in names], dtype=np.float32)
    return names[int(np.argmin(((protos - mean) ** 2).sum(axis=1)))]


RGB_PROTOTYPES: dict[str, tuple[int, int, int]] = {
    "black": (0, 0, 0),
    "white": (255, 255, 255),
    "grey": (128, 128, 128),
    "red": (255, 0, 0),
    "orange": (255, 128, 0),
    "yellow": (255, 255, 0),
    "green": (0, 255, 0),
    "cyan": (0, 255, 255),
    "blue": (0, 0, 255),
    "magenta": (255, 0, 255),
}


def hue_bin_memberships(
    hue: np.ndarray, n_bins: int, *, shift_deg: float = 0.0, half_width_deg: float = 20.0
) -> np.ndarray:
    """Overlapping hue bins of seed 002: membership of each hue in ``n_bins`` bins.

    Bin ``k`` is centred on ``k * 360 / n_bins`` degrees (0 = red, 30 = orange,
    ... for 12 bins) and spans ``+- half_width_deg``; the hue is first shifted
    by ``shift_deg`` (seed 002: also with a 30 degree shift). Bins overlap, so a
    pixel can be both red and orange, "close to what happens in human
    perception".

    Parameters
    ----------
    hue : ndarray
        Hues in [0, 1], any shape.
    n_bins : int
        6, 9 or 12 in the seed; any positive number works.

    Returns
    -------
    ndarray of bool, shape ``hue.shape + (n_bins,)``
    """
    if n_bins < 1:
        raise ValueError(f"n_bins must be >= 1, got {n_bins}")
    deg = (np.asarray(hue, dtype=np.float32) * 360.0 + shift_deg) % 360.0
    centres = np.arange(n_bins, dtype=np.float32) * (360.0 / n_bins)
    diff = np.abs(deg[..., None] - centres)
    diff = np.minimum(diff, 360.0 - diff)
    return diff <= half_width_deg
