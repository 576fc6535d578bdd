"""The story's pictures: each turn's annotated head-camera frame and the video of
the robot's motion (head camera with the arm camera inset)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np


def annotate_seen(rgb: np.ndarray, seen: list[Any], regions: list[Any] | None = None,
                  *, scale: int = 2) -> np.ndarray:
    """The head-camera frame, enlarged, with what the robot found: each object's
    outline (its region's contour when known) and its colour and 3-D kind (or
    2-D shape)."""
    import cv2

    out = cv2.resize(rgb, None, fx=scale, fy=scale, interpolation=cv2.INTER_LINEAR)
    height, width = out.shape[:2]
    for i, obj in enumerate(seen):
        region = regions[i] if regions is not None and i < len(regions) else None
        contour = getattr(region, "contour", None)
        if contour is not None:
            cv2.drawContours(out, [np.asarray(contour).reshape(-1, 1, 2) * scale], -1,
                             (255, 255, 255), 1)
        x, y = int(obj.position[0] * width), int(obj.position[1] * height)
        cv2.circle(out, (x, y), 3, (0, 255, 0), -1)
        label = f"{obj.id}: {obj.colour or '?'} {getattr(obj, 'kind', None) or obj.shape or ''}"
        (tw, th), base = cv2.getTextSize(label, cv2.FONT_HERSHEY_SIMPLEX, 0.45, 1)
        tx, ty = min(x + 6, width - tw - 1), max(th + 2, y - 6)
        cv2.rectangle(out, (tx - 1, ty - th - 2), (tx + tw + 1, ty + base), (0, 0, 0), -1)
        cv2.putText(out, label, (tx, ty), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1,
                    cv2.LINE_AA)
    return out


def write_png(picture: np.ndarray, path: Path) -> None:
    """Write an RGB picture as a PNG file."""
    import cv2

    cv2.imwrite(str(path), cv2.cvtColor(picture, cv2.COLOR_RGB2BGR))


def video_frame(world: Any) -> np.ndarray:
    """The head camera's frame with the arm camera's inset bottom right."""
    head = world.frame("scene", depth=False).rgb.copy()
    arm = world.frame("arm", depth=False).rgb
    h, w = arm.shape[:2]
    head[-h:, -w:] = arm
    return head


def write_video(frames: Sequence[np.ndarray], path: Path, fps: float) -> str | None:
    """Write ``frames`` (RGB) as an MP4 video; its file name, None without frames."""
    import cv2

    if not frames:
        return None
    h, w = frames[0].shape[:2]
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, (w, h))
    for f in frames:
        writer.write(cv2.cvtColor(f, cv2.COLOR_RGB2BGR))
    writer.release()
    return path.name
