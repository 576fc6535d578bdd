"""Zernike moments: recurrence, mappings, peer checks, bounds, reconstruction."""

from __future__ import annotations

import csv
import itertools
from fractions import Fraction
from math import factorial

import cv2
import mahotas
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teachbot.vision.zernike import (
    all_zernike_moments,
    check_moments,
    moment_set,
    radial_polynomial,
    radial_polynomials,
    reconstruct,
    zernike_basis,
    zernike_moments,
)


def exact_radial(n: int, m: int, rho: Fraction) -> float:
    """Seed eq. 5 in exact rational arithmetic (no cancellation)."""
    total = Fraction(0)
    for s in range((n - m) // 2 + 1):
        coef = Fraction(
            (-1) ** s * factorial(n - s),
            factorial(s) * factorial((n + m) // 2 - s) * factorial((n - m) // 2 - s),
        )
        total += coef * rho ** (n - 2 * s)
    return float(total)


def disc_image(size: int = 64) -> np.ndarray:
    img = np.zeros((size, size), np.uint8)
    cv2.rectangle(img, (14, 20), (44, 40), 1, -1)
    cv2.circle(img, (40, 30), 12, 1, -1)
    return img


def test_moment_set_counts_and_order():
    pairs = moment_set(4)
    assert pairs == ((0, 0), (1, 1), (2, 0), (2, 2), (3, 1), (3, 3), (4, 0), (4, 2), (4, 4))
    assert len(moment_set(40)) == sum(n // 2 + 1 for n in range(41))


@pytest.mark.parametrize("bad", [[(2, 1)], [(3, 5)], [(-2, 0)], [("a", 0)], []])
def test_check_moments_rejects_bad_pairs(bad):
    with pytest.raises(ValueError):
        check_moments(bad)


@pytest.mark.parametrize(("n", "m"), [(4, 2), (10, 0), (60, 6), (140, 6), (200, 40)])
def test_recurrence_matches_exact_formula(n, m):
    rhos = [Fraction(k, 17) for k in range(18)]
    ours = radial_polynomial(n, m, np.array([float(r) for r in rhos]))
    exact = np.array([exact_radial(n, m, r) for r in rhos])
    assert np.abs(ours - exact).max() < 1e-9


def test_radial_bounded_at_high_order():
    rho = np.linspace(0, 1, 2001)
    values = radial_polynomials(rho, [(n, m) for n in (140, 200, 300) for m in (0, 2, 6, 40)])
    assert np.abs(values).max() <= 1 + 1e-9
    assert np.allclose(values[:, -1], 1.0)  # R_nm(1) = 1


def test_tahmasbi_reference_values_to_4_decimals(data_dir):
    folder = data_dir / "zernike-reference"
    with (folder / "labels.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 6
    for row in rows:
        grey = cv2.imread(str(folder / row["file"]), cv2.IMREAD_GRAYSCALE)
        f = (grey == 0).astype(float)
        z = zernike_moments(f, [(int(row["n"]), int(row["m"]))], normalisation="count")[0]
        assert round(abs(z), 4) == pytest.approx(float(row["amplitude"]), abs=1e-9)
        assert round(np.degrees(np.angle(z)), 4) == pytest.approx(
            float(row["phase_deg"]), abs=1e-9
        )


def test_agrees_with_mahotas_up_to_degree_12():
    img = disc_image(64).astype(float)
    radius = 24.0
    theirs = mahotas.features.zernike_moments(img, radius, degree=12)
    pairs, ours = all_zernike_moments(
        img, 12, mapping="centroid", radius=radius, normalisation="mass"
    )
    assert len(pairs) == len(theirs)
    assert np.allclose(np.abs(ours), theirs, atol=1e-10)


def test_bounded_at_order_140_plus():
    img = disc_image(96).astype(float)
    pairs, z = all_zernike_moments(img, 200)
    n = np.array([p[0] for p in pairs])
    # Bessel's inequality: |Z_nm|^2 pi / (n + 1) <= ||f||^2 (disc units), per moment.
    energy = img.sum() * (2 / 96) ** 2
    high = n >= 140
    assert np.all(np.abs(z[high]) ** 2 * np.pi / (n[high] + 1) <= energy * 1.01)


@pytest.mark.parametrize("size", [24, 25])
def test_fast_path_equals_direct_sum(size):
    rng = np.random.default_rng(3)
    img = rng.random((size, size))
    pairs, fast = all_zernike_moments(img, 16)
    direct = zernike_moments(img, pairs)
    assert np.abs(fast - direct).max() < 1e-12
    pairs, fast_c = all_zernike_moments(img, 16, mapping="centroid")
    assert np.abs(fast_c - zernike_moments(img, pairs, mapping="centroid")).max() < 1e-12


def test_centroid_mapping_is_translation_and_scale_invariant():
    small = np.zeros((80, 80), np.uint8)
    cv2.ellipse(small, (30, 34), (16, 9), 20, 0, 360, 1, -1)
    big = np.zeros((200, 160), np.uint8)
    cv2.ellipse(big, (100, 90), (48, 27), 20, 0, 360, 1, -1)
    pairs = moment_set(8)
    a = np.abs(zernike_moments(small, pairs, mapping="centroid"))
    b = np.abs(zernike_moments(big, pairs, mapping="centroid"))
    assert np.abs(a - b).max() < 0.03 * np.abs(a).max()


def test_rotation_keeps_magnitude_and_shifts_phase():
    img = np.zeros((64, 64), np.uint8)
    cv2.rectangle(img, (12, 24), (52, 40), 1, -1)
    rotated = np.rot90(img).copy()  # 90 degrees counter-clockwise, exact on the grid
    z0 = zernike_moments(img, [(4, 2), (6, 4)])
    z1 = zernike_moments(rotated, [(4, 2), (6, 4)])
    assert np.allclose(np.abs(z0), np.abs(z1))
    # Rotating f by a multiplies Z_nm by exp(-i m a): m = 2 flips the sign, m = 4 keeps it.
    assert np.allclose(z1, z0 * np.exp(-1j * np.array([2, 4]) * np.pi / 2), atol=1e-12)


def test_basis_is_cached():
    assert zernike_basis(32, [(4, 2), (8, 0)]) is zernike_basis(32, ((4, 2), (8, 0)))


def test_reconstruction_error_falls_with_order():
    size = 48
    img = np.zeros((size, size))
    cv2.circle(img, (20, 26), 12, 1.0, -1)
    cv2.rectangle(img, (22, 10), (36, 22), 1.0, -1)
    inside = zernike_basis(size, [(0, 0)]).flat_index
    errors = []
    for degree in (4, 12, 24, 40):
        pairs, z = all_zernike_moments(img, degree)
        rec = reconstruct(z, pairs, size)
        errors.append(np.abs(rec.ravel()[inside] - img.ravel()[inside]).mean())
    assert all(a > b for a, b in itertools.pairwise(errors))
    assert errors[-1] < 0.5 * errors[0]


def test_bad_inputs_raise_value_error():
    with pytest.raises(ValueError, match="square"):
        zernike_moments(np.ones((4, 5)), degree=2)
    with pytest.raises(ValueError, match="empty"):
        zernike_moments(np.zeros((8, 8)), degree=2, mapping="centroid")
    with pytest.raises(ValueError, match="mapping"):
        zernike_moments(np.ones((8, 8)), degree=2, mapping="bbox")
    with pytest.raises(ValueError, match="2-D"):
        zernike_moments(np.ones((8, 8, 3)), degree=2)
    with pytest.raises(ValueError, match="degree"):
        all_zernike_moments(np.ones((8, 8)), -1)


@settings(max_examples=40, deadline=None)
@given(
    size=st.integers(2, 20),
    degree=st.integers(0, 14),
    seed=st.integers(0, 2**16),
    mapping=st.sampled_from(["image", "centroid"]),
)
def test_random_images_never_crash_and_stay_finite(size, degree, seed, mapping):
    img = (np.random.default_rng(seed).random((size, size)) > 0.6).astype(float)
    if mapping == "centroid" and not img.any():
        img[0, 0] = 1
    _, z = all_zernike_moments(img, degree, mapping=mapping)
    assert np.all(np.isfinite(z))
