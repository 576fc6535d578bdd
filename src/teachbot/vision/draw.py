"""Pictures of what the vision pipeline found: boxes, contours and labels."""

from __future__ import annotations

import cv2
import numpy as np

from teachbot.types import Region
from teachbot.vision.image import as_rgb


def annotate(image: np.ndarray, regions: list[Region]) -> np.ndarray:
    """A copy of the RGB frame with each region's contour, box and label drawn."""
    out = as_rgb(image).copy()
    scale = max(0.4, min(out.shape[:2]) / 600)
    thick = max(1, round(2 * scale))
    for i, r in enumerate(regions):
        x, y, w, h = r.bbox
        cv2.drawContours(out, [r.contour.reshape(-1, 1, 2)], -1, (255, 255, 255), thick)
        for hole in r.holes:
            cv2.drawContours(out, [hole.reshape(-1, 1, 2)], -1, (255, 0, 255), thick)
        cv2.rectangle(out, (x, y), (x + w - 1, y + h - 1), (0, 255, 0), thick)
        label = f"{i}: {r.colour}"
        if r.shape:
            label += f" {r.shape}"
        (tw, th), base = cv2.getTextSize(label, cv2.FONT_HERSHEY_SIMPLEX, 0.5 * scale, 1)
        ty = max(th + base, y - 3)
        cv2.rectangle(out, (x, ty - th - base), (x + tw, ty + base // 2), (0, 0, 0), -1)
        cv2.putText(
            out,
            label,
            (x, ty - base // 2),
            cv2.FONT_HERSHEY_SIMPLEX,
            0.5 * scale,
            (255, 255, 255),
            1,
            cv2.LINE_AA,
        )
    return out
