import math

import cv2
import numpy as np
import pytest

from teachbot.types import RoiPic
from teachbot.vision.geometry import (
    Intrinsics,
    backproject,
    backproject_to_plane,
    distance_from_height,
    edge_size,
    metric_size,
)
from teachbot.vision.metrics import iou, roi_quality


def test_edge_size_of_a_rectangle():
    img = np.zeros((60, 80, 3), np.uint8)
    cv2.rectangle(img, (10, 15), (59, 44), (200, 50, 50), -1)
    mask = np.zeros((60, 80), bool)
    mask[15:45, 10:60] = True
    w, h = edge_size(RoiPic(img, mask))
    assert abs(w - 50) <= 2 and abs(h - 30) <= 2


def test_seed_001_eq_24():
    # camera 0.5 m up, tilted 30 deg, object 0.1 m tall -> 0.4 / tan(30 deg)
    d = distance_from_height(camera_height=0.5, object_height=0.1, tilt_rad=math.radians(30))
    assert d == pytest.approx(0.4 / math.tan(math.radians(30)))
    with pytest.raises(ValueError):
        distance_from_height(camera_height=0.1, object_height=0.2, tilt_rad=0.5)


def test_backprojection_round_trip():
    k = Intrinsics.from_fovy(60.0, 320, 240)
    p = np.array([0.1, -0.05, 0.8])
    u = k.fx * p[0] / p[2] + k.cx
    v = k.fy * p[1] / p[2] + k.cy
    assert backproject(u, v, p[2], k) == pytest.approx(p)
    with pytest.raises(ValueError):
        backproject(u, v, -1.0, k)


def test_backproject_to_table_plane():
    k = Intrinsics(fx=100, fy=100, cx=50, cy=50)
    # camera 1 m above the floor looking straight down: camera z = world -z
    rot = np.array([[1, 0, 0], [0, -1, 0], [0, 0, -1]], float)
    p = backproject_to_plane(60, 50, k, rotation=rot, position=np.array([0, 0, 1.0]))
    assert p == pytest.approx([0.1, 0.0, 0.0])
    table = backproject_to_plane(50, 50, k, rotation=rot, position=np.array([0, 0, 1.0]),
                                 plane_offset=0.4)
    assert table == pytest.approx([0, 0, 0.4])
    with pytest.raises(ValueError, match="behind"):
        backproject_to_plane(50, 50, k, rotation=rot, position=np.array([0, 0, 1.0]),
                             plane_offset=2.0)
    assert metric_size(50, 2.0, 100) == 1.0


def test_roi_quality_eq_2():
    assert roi_quality((10, 10, 20, 20), (10, 10, 20, 20)) == 1.0
    # same size, shifted by (3, 4): q = 400 / (400 + 5)
    assert roi_quality((13, 14, 20, 20), (10, 10, 20, 20)) == pytest.approx(400 / 405)
    # half the area at the same place: (200 - 200) / (400 + 200) = 0
    assert roi_quality((10, 10, 10, 20), (10, 10, 20, 20)) == pytest.approx(0.0)
    assert roi_quality((10, 10, 5, 5), (10, 10, 20, 20)) < 0
    with pytest.raises(ValueError):
        roi_quality((0, 0, 5, 5), (0, 0, 0, 5))


def test_iou():
    assert iou((0, 0, 10, 10), (0, 0, 10, 10)) == 1.0
    assert iou((0, 0, 10, 10), (5, 0, 10, 10)) == pytest.approx(50 / 150)
    assert iou((0, 0, 10, 10), (20, 20, 5, 5)) == 0.0
