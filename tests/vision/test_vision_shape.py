"""Shape features and classifiers: the interface detect calls, and invariances."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.types import Region, RoiPic
from teachbot.vision.shape import (
    CLASSIFIER_NAMES,
    DEFAULT_MODEL_PATH,
    SHAPE_LABELS,
    SQUARE_MAX_ASPECT,
    classify_mask,
    image_to_mask,
    label_shapes,
    load_models,
    make_classifier,
    min_area_aspect,
    neuro_zernike_features,
    save_models,
    train_classifiers,
)
from teachbot.vision.shape_data import ShapeRanges, is_held_out, render_shape, synthetic_shapes


def polygon_mask(points, size=120):
    mask = np.zeros((size, size), np.uint8)
    cv2.fillPoly(mask, [np.round(np.asarray(points)).astype(np.int32)], 1)
    return mask.astype(bool)


def rotated_rect(cx, cy, w, h, angle, size=120):
    box = cv2.boxPoints(((cx, cy), (w, h), angle))
    return polygon_mask(box, size)


def star(cx, cy, r, points=5, inner=0.45, size=120, angle=0.0):
    t = np.arange(2 * points) * np.pi / points + angle
    rr = np.where(np.arange(2 * points) % 2 == 0, r, r * inner)
    return polygon_mask(np.stack([cx + rr * np.cos(t), cy + rr * np.sin(t)], 1), size)


def disc(cx, cy, r, size=120):
    mask = np.zeros((size, size), np.uint8)
    cv2.circle(mask, (cx, cy), r, 1, -1)
    return mask.astype(bool)


def test_feature_vector_has_24_finite_values():
    f = neuro_zernike_features(rotated_rect(60, 60, 50, 30, 10))
    assert f.shape == (24,)
    assert f.dtype == np.float64
    assert np.all(np.isfinite(f))


def test_magnitude_part_is_rotation_translation_and_scale_invariant():
    a = neuro_zernike_features(rotated_rect(50, 60, 60, 36, 0, size=140)).reshape(4, 6)
    b = neuro_zernike_features(rotated_rect(90, 80, 30, 18, 90, size=140)).reshape(4, 6)
    low = slice(0, 2)  # orders 8 and 10 are well resolved at these sizes
    assert np.abs(a[low, :3] - b[low, :3]).max() < 0.05
    # The phase half is not rotation invariant (a rotation adds -m a).
    c = neuro_zernike_features(rotated_rect(50, 60, 60, 36, 45, size=140)).reshape(4, 6)
    assert np.abs(a[low, 3:] - c[low, 3:]).max() > 0.3


def test_classify_mask_with_shipped_model():
    assert DEFAULT_MODEL_PATH.is_file()
    cases = {
        "circle": disc(60, 60, 35),
        "square": rotated_rect(60, 60, 60, 60, 25),
        "rectangle": rotated_rect(60, 60, 80, 30, -35),
        "triangle": polygon_mask([(20, 95), (100, 90), (55, 20)]),
    }
    for expected, mask in cases.items():
        label, confidence = classify_mask(mask)
        assert label == expected, (expected, label, confidence)
        assert 0.6 <= confidence <= 1.0


def test_star_is_unknown():
    label, _ = classify_mask(star(60, 60, 45, angle=0.3))
    assert label == "unknown"


def test_square_rectangle_threshold():
    assert min_area_aspect(rotated_rect(60, 60, 60, 60, 30)) < SQUARE_MAX_ASPECT
    assert min_area_aspect(rotated_rect(60, 60, 90, 40, 30)) > SQUARE_MAX_ASPECT


def test_label_shapes_sets_fields_in_place():
    masks = [disc(40, 40, 30, size=80), rotated_rect(40, 40, 50, 50, 10, size=80)]
    regions = [
        Region(
            bbox=(0, 0, 80, 80), centroid=(40.0, 40.0), area=float(m.sum()),
            contour=np.zeros((0, 2), np.int32), holes=[], colour="red", colour_confidence=1.0,
            roi=RoiPic(image=np.zeros((80, 80, 3), np.uint8), mask=m),
        )
        for m in masks
    ]
    out = label_shapes(regions)
    assert out is regions
    assert [r.shape for r in regions] == ["circle", "square"]
    assert all(0 < r.shape_confidence <= 1 for r in regions)


def test_outline_and_inverted_pictures(data_dir):
    folder = data_dir / "four-shapes"
    grey = cv2.imread(str(folder / "triangle" / "453.png"), cv2.IMREAD_GRAYSCALE)
    mask = image_to_mask(grey)
    assert mask.mean() < 0.5  # the shape, not the background
    assert np.array_equal(image_to_mask(255 - grey), mask)
    outline = cv2.morphologyEx(mask.astype(np.uint8), cv2.MORPH_GRADIENT, np.ones((3, 3)))
    assert classify_mask(outline)[0] == classify_mask(mask)[0] == "triangle"


def test_held_out_four_shapes_sample(data_dir):
    folder = data_dir / "four-shapes"
    correct = total = 0
    for label in ("circle", "square", "triangle", "star"):
        files = sorted(folder.glob(f"{label}/*.png"), key=lambda p: int(p.stem))
        held = [p for p in files if is_held_out(f"{label}/{p.name}")][::15][:8]
        assert held
        for path in held:
            got, _ = classify_mask(image_to_mask(cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)))
            correct += got == (label if label != "star" else "unknown")
            total += 1
    assert correct / total >= 0.9


def test_held_out_split_is_deterministic_blocks():
    names = [f"circle/{n}.png" for n in range(0, 3000, 3)]
    held = [is_held_out(n) for n in names]
    assert held == [is_held_out(n) for n in names]
    assert 0.2 < np.mean(held) < 0.3
    assert not is_held_out("circle/3.png") and is_held_out("circle/450.png")


def test_generator_is_seeded():
    a, la = synthetic_shapes(2, seed=7, size=48)
    b, lb = synthetic_shapes(2, seed=7, size=48)
    c, _ = synthetic_shapes(2, seed=8, size=48)
    assert la == lb
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not all(np.array_equal(x, y) for x, y in zip(a, c, strict=True))


@pytest.fixture(scope="module")
def small_models():
    masks, labels = synthetic_shapes(25, seed=11, size=64)
    return train_classifiers(masks, labels, seed=0), masks, labels


def test_every_classifier_has_the_same_interface(small_models):
    models, masks, _ = small_models
    assert set(models) == set(CLASSIFIER_NAMES)
    for name, clf in models.items():
        out = clf.predict(masks[:10])
        assert len(out) == 10, name
        for label, conf in out:
            assert label in SHAPE_LABELS
            assert 0.0 <= conf <= 1.0


def test_models_round_trip_without_pickle(small_models, tmp_path):
    models, masks, _ = small_models
    path = save_models(models.values(), tmp_path / "m.npz")
    with np.load(path, allow_pickle=False) as data:
        assert "neuro_zernike/w0" in data.files
    loaded = load_models(path)
    for name in ("neuro_zernike", "raw_nn"):
        assert loaded[name].predict(masks[:12]) == models[name].predict(masks[:12])


def test_neuro_zernike_learns_the_training_set(small_models):
    models, masks, labels = small_models
    pred = [p for p, _ in models["neuro_zernike"].predict(masks)]
    truth = [t if t != "other" else "unknown" for t in labels]
    assert np.mean([p == t for p, t in zip(pred, truth, strict=True)]) > 0.8


def test_bad_inputs():
    with pytest.raises(ValueError, match="empty"):
        classify_mask(np.zeros((10, 10), bool))
    with pytest.raises(ValueError, match="2-D"):
        classify_mask(np.ones((4, 4, 3), bool))
    with pytest.raises(ValueError, match="unknown shape classifier"):
        make_classifier("wavelet")
    with pytest.raises(ValueError, match="not trained"):
        make_classifier("raw_nn").predict([disc(20, 20, 10, size=40)])


@settings(max_examples=40, deadline=None)
@given(
    kind=st.sampled_from(["circle", "square", "rectangle", "triangle", "other"]),
    seed=st.integers(0, 2**16),
    size=st.integers(16, 80),
)
def test_random_shapes_always_get_a_valid_label(kind, seed, size):
    rng = np.random.default_rng(seed)
    mask = render_shape(kind, rng=rng, size=size, ranges=ShapeRanges(scale=(0.1, 0.9)))
    if not mask.any():
        mask[size // 2, size // 2] = True
    label, conf = classify_mask(mask)
    assert label in SHAPE_LABELS
    assert 0.0 <= conf <= 1.0


def test_camera_regions_are_read_as_silhouettes_even_with_holes():
    """A colour blob with highlight holes fails the drawing test of the default
    (it would go to the drawing reader); a camera region is read by the
    silhouette part, as the same blob filled is."""
    from teachbot.vision.drawing import ink_measures
    from teachbot.vision.shape import default_classifier, region_classifier

    blob = disc(60, 60, 45, size=120).astype(np.uint8)
    rng = np.random.default_rng(3)
    for _ in range(40):  # specular highlights: small holes all over the fruit
        x, y = rng.integers(25, 95, size=2)
        cv2.circle(blob, (int(x), int(y)), 4, 0, -1)
    holed = blob.astype(bool)
    assert not ink_measures(holed).silhouette  # the default would take it for strokes
    assert region_classifier() is default_classifier().silhouette
    region = Region(bbox=(0, 0, 120, 120), centroid=(60.0, 60.0), area=float(holed.sum()),
                    contour=np.zeros((0, 2), np.int32), holes=[], colour="orange",
                    colour_confidence=1.0,
                    roi=RoiPic(image=np.zeros((120, 120, 3), np.uint8), mask=holed))
    label_shapes([region])
    assert region.shape == region_classifier().predict([holed])[0][0] == "circle"
    assert region.shape_confidence > 0.9
