"""Object masks for shape recognition: checked, filled, cropped and normalised.

Every shape classifier (:mod:`teachbot.vision.shape`) starts from one of these:
:func:`prepare_mask` keeps the largest object, filled, so that outlines and
silhouettes look alike; :func:`canonical_crop` puts it centred and
size-normalised on a square canvas for the moment features.
"""

from __future__ import annotations

import cv2
import numpy as np


def as_mask(mask: np.ndarray) -> np.ndarray:
    """``mask`` as a boolean 2-D array; ``ValueError`` for an empty, non-2-D or non-numeric one."""
    arr = np.asarray(mask)
    if arr.ndim != 2 or arr.size == 0:
        raise ValueError(f"expected a non-empty 2-D mask; received shape {arr.shape}")
    if arr.dtype != bool:
        if not np.issubdtype(arr.dtype, np.number):
            raise ValueError(f"expected a bool or numeric mask; received dtype {arr.dtype}")
        arr = arr > 0
    return arr


def prepare_mask(mask: np.ndarray, *, pad: int = 2) -> np.ndarray:
    """Largest object of ``mask``, filled, cropped to its box plus ``pad``: uint8 0/1.

    Raises ``ValueError`` for an empty mask.
    """
    arr = as_mask(mask).astype(np.uint8)
    contours, _ = cv2.findContours(arr, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    if not contours:
        raise ValueError("the mask is empty: no object pixel to classify")
    biggest = max(contours, key=lambda c: (cv2.contourArea(c), len(c)))
    x, y, w, h = cv2.boundingRect(biggest)
    out = np.zeros((h + 2 * pad, w + 2 * pad), np.uint8)
    cv2.drawContours(out, [biggest], -1, 1, thickness=cv2.FILLED, offset=(pad - x, pad - y))
    return out


def image_to_mask(image: np.ndarray) -> np.ndarray:
    """Boolean object mask of a picture of one shape, dark on light or light on dark.

    Otsu threshold on grey; the side that covers less of the image border is
    the object.
    """
    arr = np.asarray(image)
    if arr.ndim == 3 and arr.shape[2] in (3, 4):
        arr = cv2.cvtColor(arr[..., :3].astype(np.uint8), cv2.COLOR_RGB2GRAY)
    if arr.ndim != 2 or arr.size == 0:
        raise ValueError(f"expected a grey (H, W) or colour (H, W, 3|4) image; got {arr.shape}")
    grey = arr.astype(np.uint8) if arr.dtype != np.uint8 else arr
    _, bright = cv2.threshold(grey, 0, 1, cv2.THRESH_BINARY | cv2.THRESH_OTSU)
    bright = bright.astype(bool)
    border = np.concatenate([bright[0], bright[-1], bright[:, 0], bright[:, -1]])
    return ~bright if border.mean() > 0.5 else bright


def min_area_aspect(mask: np.ndarray) -> float:
    """Long / short side of the minimum-area rectangle around the largest object."""
    filled = prepare_mask(mask)
    contours, _ = cv2.findContours(filled, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    (_, (w, h), _) = cv2.minAreaRect(max(contours, key=cv2.contourArea))
    short = max(min(w, h), 1.0)
    return float(max(w, h, 1.0) / short)


def canonical_crop(mask: np.ndarray, size: int, *, fill: float = 1.0) -> np.ndarray:
    """Float32 ``size x size`` crop: centroid at the centre, farthest pixel at ``fill`` x half side.

    Linear resampling keeps sub-pixel edge information (a grey rim).
    """
    filled = prepare_mask(mask)
    m = cv2.moments(filled, binaryImage=True)
    if m["m00"] <= 0:
        raise ValueError("the mask has zero area")
    cx, cy = m["m10"] / m["m00"], m["m01"] / m["m00"]
    ys, xs = np.nonzero(filled)
    radius = float(np.sqrt(((xs - cx) ** 2 + (ys - cy) ** 2).max())) + 0.5
    scale = fill * (size / 2.0) / radius
    # Pixel centre (cx, cy) -> crop centre ((size - 1) / 2, (size - 1) / 2).
    affine = np.float32(
        [[scale, 0, (size - 1) / 2 - scale * cx], [0, scale, (size - 1) / 2 - scale * cy]]
    )
    return cv2.warpAffine(
        filled.astype(np.float32),
        affine,
        (size, size),
        flags=cv2.INTER_LINEAR,
        borderMode=cv2.BORDER_CONSTANT,
        borderValue=0.0,
    )
