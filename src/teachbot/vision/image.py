"""Image input: validation and conversion to the one internal form, RGB uint8.

Accepted
--------
* ``numpy.ndarray`` of dtype ``uint8`` (0-255) or ``float32``/``float64``
  (0-1, no NaN or infinity);
* shape ``(H, W)`` (grey), ``(H, W, 1)``, ``(H, W, 3)`` (RGB, or BGR when
  ``order="bgr"``) or ``(H, W, 4)`` (RGBA/BGRA; alpha is dropped);
* ``16 <= H, W <= 4096``.

Anything else raises :class:`ValueError` naming what was received and what is
accepted.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import cast

import cv2
import numpy as np
from numpy.typing import NDArray

MIN_SIDE = 16
MAX_SIDE = 4096
ACCEPTED = (
    "a numpy array of dtype uint8 (0-255) or float32/float64 (0-1), shape (H, W), "
    f"(H, W, 1), (H, W, 3) or (H, W, 4), with {MIN_SIDE} <= H, W <= {MAX_SIDE}"
)


def _describe(image: object) -> str:
    if isinstance(image, np.ndarray):
        return f"array of dtype {image.dtype} and shape {image.shape}"
    return f"{type(image).__name__}"


def check_array(image: object) -> np.ndarray:
    """``image`` if it is a 2-D or 3-D (1, 3 or 4 channel) array; else a ValueError
    saying what it is and what is accepted."""
    if not isinstance(image, np.ndarray):
        raise ValueError(f"expected an image, got {_describe(image)}; accepted: {ACCEPTED}")
    if image.ndim not in (2, 3) or (image.ndim == 3 and image.shape[2] not in (1, 3, 4)):
        raise ValueError(
            f"unsupported image shape {image.shape} (channels must be 1, 3 or 4); "
            f"accepted: {ACCEPTED}"
        )
    h, w = image.shape[:2]
    if not (MIN_SIDE <= h <= MAX_SIDE and MIN_SIDE <= w <= MAX_SIDE):
        raise ValueError(f"image size {w}x{h} is out of range; accepted: {ACCEPTED}")
    if image.dtype == np.uint8:
        return image
    if image.dtype in (np.float32, np.float64):
        if not np.isfinite(image).all():
            raise ValueError(f"float image contains NaN or infinity; accepted: {ACCEPTED}")
        lo, hi = float(image.min()), float(image.max())
        if lo < 0.0 or hi > 1.0:
            raise ValueError(
                f"float image values span [{lo:g}, {hi:g}], outside [0, 1]; accepted: {ACCEPTED}"
            )
        return (image * 255.0 + 0.5).astype(np.uint8)
    raise ValueError(f"unsupported dtype {image.dtype}; accepted: {ACCEPTED}")


def as_rgb(image: object, *, order: str = "rgb") -> np.ndarray:
    """Validate ``image`` and return it as a C-contiguous RGB uint8 ``(H, W, 3)`` array.

    Parameters
    ----------
    image : ndarray
        See the module docstring for what is accepted.
    order : {"rgb", "bgr"}
        Channel order of a colour input (OpenCV images are BGR).

    Raises
    ------
    ValueError
        If the image is not accepted; the message says why.
    """
    if order not in ("rgb", "bgr"):
        raise ValueError(f"order must be 'rgb' or 'bgr', got {order!r}")
    arr = check_array(image)
    if arr.ndim == 2 or arr.shape[2] == 1:
        return np.ascontiguousarray(np.repeat(arr.reshape(arr.shape[0], arr.shape[1], 1), 3, 2))
    if arr.shape[2] == 4:
        arr = arr[:, :, :3]
    if order == "bgr":
        return cv2.cvtColor(np.ascontiguousarray(arr), cv2.COLOR_BGR2RGB)
    return np.ascontiguousarray(arr)


def as_grey(image: object, *, order: str = "rgb") -> np.ndarray:
    """Validate ``image`` and return it as grey uint8 ``(H, W)`` (ITU-R BT.601 weights)."""
    arr = check_array(image)
    if arr.ndim == 2:
        return np.ascontiguousarray(arr)
    if arr.shape[2] == 1:
        return np.ascontiguousarray(arr[:, :, 0])
    code = cv2.COLOR_RGB2GRAY if order == "rgb" else cv2.COLOR_BGR2GRAY
    return cv2.cvtColor(np.ascontiguousarray(arr[:, :, :3]), code)


def read_image(path: str | os.PathLike[str], *, max_side: int | None = None) -> np.ndarray:
    """Read an image file (PNG, JPEG, palette, RGBA, 16-bit) as RGB uint8.

    With ``max_side``, an image whose longer side exceeds it is shrunk
    (area interpolation, aspect kept) before validation, so photos larger
    than 4096 pixels can be read too.

    Raises
    ------
    ValueError
        If the file is missing, empty or not an image OpenCV can decode, or
        its size is out of range.
    """
    return read_image_scaled(path, max_side=max_side)[0]


def read_image_scaled(
    path: str | os.PathLike[str], *, max_side: int | None = None
) -> tuple[np.ndarray, float]:
    """:func:`read_image`, also returning the factor from the returned image's
    pixels to the file's pixels (1.0 when it was not shrunk), so that boxes
    found on a shrunk photo can be reported in the photo's own pixels."""
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"{p}: no such image file")
    data = np.fromfile(str(p), dtype=np.uint8)
    if data.size == 0:
        raise ValueError(f"{p}: the file is empty; expected a PNG or JPEG image")
    img = cv2.imdecode(data, cv2.IMREAD_UNCHANGED)
    if img is None:
        raise ValueError(f"{p}: not an image OpenCV can decode (PNG, JPEG, BMP, TIFF ... accepted, "
                         "up to about a gigapixel)")
    if img.dtype == np.uint16:
        img = (cast("NDArray[np.uint16]", img) >> 8).astype(np.uint8)
    if img.dtype != np.uint8:
        raise ValueError(f"{p}: unsupported pixel type {img.dtype}")
    factor = 1.0
    if max_side is not None and max(img.shape[:2]) > max_side:
        scale = max_side / max(img.shape[:2])
        size = (max(1, round(img.shape[1] * scale)), max(1, round(img.shape[0] * scale)))
        factor = img.shape[1] / size[0]
        img = cv2.resize(img, size, interpolation=cv2.INTER_AREA)
    try:
        return as_rgb(img, order="bgr"), factor
    except ValueError as exc:
        h, w = img.shape[:2]
        raise ValueError(f"{p}: {w}x{h} pixels is not a size that can be read "
                         f"({MIN_SIDE} to {MAX_SIDE} pixels a side after shrinking); {exc}"
                         ) from exc
