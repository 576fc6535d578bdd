"""Reading outline drawings: closing, features, synthetic strokes, grouped CV."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from teachbot.interfaces.cli import main
from teachbot.vision.drawing import (
    close_drawing,
    curvature_corners,
    drawing_features,
    quad_aspect,
    read_drawing,
)
from teachbot.vision.shape import make_classifier
from teachbot.vision.shape_data import synthetic_drawings


def outline_square(gap: int = 0, side: int = 40) -> np.ndarray:
    canvas = np.zeros((70, 70), np.uint8)
    pts = np.array([[15, 15], [15 + side, 15], [15 + side, 15 + side], [15, 15 + side]])
    cv2.polylines(canvas, [pts], True, 1, 2)
    if gap:
        canvas[15 + side // 2 : 15 + side // 2 + gap, 10:20] = 0  # a gap in the left side
    return canvas > 0


def test_a_square_outline_with_a_gap_is_read_as_a_filled_square():
    closed = read_drawing(outline_square(gap=5))
    assert not closed.hull_used
    filled = closed.filled.astype(bool)
    ys, xs = np.nonzero(filled)
    box = (xs.max() - xs.min() + 1) * (ys.max() - ys.min() + 1)
    assert filled.sum() / box > 0.9  # a solid square, not a ring
    assert quad_aspect(outline_square(gap=5)) < 1.1


def test_strokes_inside_the_outline_count_as_stray_ink():
    plain = outline_square()
    with_line = plain.copy()
    with_line[35, 20:50] = True  # a stroke across the inside
    assert read_drawing(with_line).stray_ink > read_drawing(plain).stray_ink + 0.05


def test_curvature_counts_the_corners_of_a_square_and_none_of_a_circle():
    t = np.linspace(0, 2 * np.pi, 128, endpoint=False)
    circle = np.stack([np.cos(t), np.sin(t)], axis=1) * 40
    assert curvature_corners(circle) == 0
    side = np.linspace(-1, 1, 32, endpoint=False)
    square = np.concatenate([
        np.stack([side, -np.ones(32)], 1), np.stack([np.ones(32), side], 1),
        np.stack([-side, np.ones(32)], 1), np.stack([-np.ones(32), -side], 1),
    ]) * 40
    assert curvature_corners(square) == 4


def test_an_empty_mask_is_a_clear_error():
    with pytest.raises(ValueError, match="empty"):
        close_drawing(np.zeros((20, 20), bool))
    with pytest.raises(ValueError, match="2-D"):
        close_drawing(np.zeros((3, 3, 3), bool))


@settings(max_examples=40, deadline=None)
@given(arrays(bool, st.tuples(st.integers(1, 40), st.integers(1, 40))))
def test_features_never_crash_and_are_finite(mask):
    if not mask.any():
        mask[0, 0] = True
    f = drawing_features(mask)
    assert f.shape == (35,) and np.isfinite(f).all()


def test_synthetic_drawings_are_reproducible_strokes_of_every_class():
    a, la = synthetic_drawings(2, seed=5)
    b, lb = synthetic_drawings(2, seed=5)
    assert la == lb and set(la) == {"circle", "square", "rectangle", "triangle", "other"}
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    # Outlines, not silhouettes: the ink covers little of its box.
    assert np.mean([m.sum() / m.size for m in a]) < 0.2


def test_drawn_contour_learns_synthetic_drawings_it_did_not_see():
    masks, labels = synthetic_drawings(25, seed=0)
    clf = make_classifier("drawn_contour", seed=0).fit(masks, labels)
    test, truth = synthetic_drawings(6, seed=99)
    predicted = [p for p, _ in clf.predict(test)]
    expected = ["unknown" if t == "other" else t for t in truth]
    accuracy = np.mean([p == t for p, t in zip(predicted, expected, strict=True)])
    assert accuracy >= 0.7


def test_evaluate_shapes_grouped_cv_by_drawer(tmp_path, capsys):
    folder = tmp_path / "drawn"
    folder.mkdir()
    masks, labels = synthetic_drawings(4, seed=3)
    rows = ["file,label,drawer"]
    for i, (mask, label) in enumerate(zip(masks, labels, strict=True)):
        cv2.imwrite(str(folder / f"{i}.png"), np.where(mask, 0, 255).astype(np.uint8))
        rows.append(f"{i}.png,{label},p{i % 3}")
    (folder / "labels.csv").write_text("\n".join(rows) + "\n")
    code = main([
        "evaluate", "shapes", "--data", str(folder), "--cv-by", "drawer", "--cv-drawings", "4",
        "--train-synthetic", "4", "--classifiers", "drawn_contour", "--json", "--quiet",
    ])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    assert report["default"] == "default" and report["groups"] == 3
    (results,) = report["sets"].values()
    assert sum(results["drawn_contour"]["counts"].values()) == len(masks)
    assert main(["evaluate", "shapes", "--data", str(folder), "--cv-by", "nosuch", "--quiet"]) == 2
    assert "no column 'nosuch'" in capsys.readouterr().err


def test_the_shipped_model_reads_a_drawn_triangle_with_a_gap_and_a_star():
    from teachbot.vision.shape import classify_drawing

    canvas = np.zeros((70, 70), np.uint8)
    cv2.polylines(canvas, [np.array([[10, 60], [60, 60], [35, 12]])], True, 1, 2)
    canvas[54:64, 30:36] = 0  # a small gap where the pen did not meet
    assert classify_drawing(canvas > 0)[0] == "triangle"
    star = np.zeros((70, 70), np.uint8)
    t = np.arange(10) * np.pi / 5
    r = np.where(np.arange(10) % 2 == 0, 30, 12)
    pts = np.stack([35 + r * np.cos(t), 35 + r * np.sin(t)], axis=1).astype(np.int32)
    cv2.polylines(star, [pts], True, 1, 2)
    assert classify_drawing(star > 0)[0] == "unknown"
