"""Zernike moments of binary or grey regions (seed 000 §2A.5, eq. 2-6).

The moment of order ``n`` and repetition ``m`` (``0 <= m <= n``, ``n - m``
even) of an image ``f`` mapped onto the unit disc is

    Z_nm = (n + 1) / pi * sum_{x, y in disc} f(x, y) R_nm(rho) exp(-i m theta) dA

(seed eq. 3-5, with the pixel area ``dA`` so that the discrete sum
approximates the integral; other normalisations are options).

Numerics
--------
The seed's factorial formula (eq. 5) cancels catastrophically at high order:
mahotas, which evaluates it in doubles, already leaves ``|R_nm| <= 1`` near
``n = 60``. Here radial polynomials come from **Kintner's three-term
recurrence in n** for fixed ``m`` (the recurrence of the underlying Jacobi
polynomials, forward-stable on [0, 1]); ``|R_nm| <= 1`` holds to rounding at
order 500 and beyond.

Two mappings onto the unit disc (:func:`disc_coordinates`):

* ``"image"`` (seed steps b-d, Tahmasbi's convention): the disc is inscribed in
  the square image and centred on the image centre; pixels outside are
  discarded. Pixel ``(x, y)`` (column, row) sits at
  ``u = (2x - N + 1) / N``, ``v = (N - 1 - 2y) / N`` (y axis up).
* ``"centroid"``: the disc is centred on the intensity centroid and its
  radius is the distance to the farthest foreground pixel (or ``radius``),
  which makes the moments translation and scale invariant.

Speed
-----
* :class:`ZernikeBasis` holds ``conj(V_nm)`` for one crop size and one moment
  set; :func:`zernike_basis` caches it, so the moments of a crop cost one
  matrix product.
* :func:`all_zernike_moments` computes every moment up to a degree with a
  Chebyshev projection: ``R_nm(rho) / rho^(m mod 2)`` is a polynomial of
  degree ``<= degree // 2`` in ``s = 2 rho^2 - 1``, so the image is first
  reduced to Chebyshev moments ``C_mk = sum f exp(-i m theta) rho^(m mod 2)
  T_k(s)`` (one BLAS product) and each ``Z_nm`` is then a short dot product
  with the Chebyshev coefficients of its radial polynomial (exact, well
  conditioned since ``|T_k| <= 1``). For the image mapping the eight-fold
  symmetry of the pixel grid is folded in first, so only an octant of the
  disc is visited.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from contextlib import AbstractContextManager
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from threadpoolctl import ThreadpoolController

Moment = tuple[int, int]

MAPPINGS = ("image", "centroid")
NORMALISATIONS = ("area", "mass", "count")


# --------------------------------------------------------------------------- BLAS threads


@lru_cache(maxsize=1)
def _blas_controller() -> ThreadpoolController:
    return ThreadpoolController()


def _single_thread_blas() -> AbstractContextManager[object]:
    """BLAS limited to one thread for the products in here.

    Measured on the shared 2-core machine: a threaded OpenBLAS spins against
    the other jobs, and the order-500 moments took 2.5 s cold / 3.2 s warm
    with two threads against 1.7 s / 0.45 s with one; a degree-40 set 25 ms
    against 6 ms. The limit costs a few microseconds and is undone on exit.
    """
    return _blas_controller().limit(limits=1, user_api="blas")


# --------------------------------------------------------------------------- moment sets


def moment_set(degree: int, *, orders: Iterable[int] | None = None) -> tuple[Moment, ...]:
    """All ``(n, m)`` with ``0 <= m <= n <= degree`` and ``n - m`` even.

    Ordered by ``n`` then ``m`` (the order mahotas returns its magnitudes in).

    Parameters
    ----------
    degree : int
        Highest order, ``>= 0``.
    orders : iterable of int, optional
        Keep only these orders ``n``.
    """
    degree = _check_nonneg_int(degree, "degree")
    keep = None if orders is None else set(orders)
    return tuple(
        (n, m)
        for n in range(degree + 1)
        if keep is None or n in keep
        for m in range(n % 2, n + 1, 2)
    )


def check_moments(moments: Iterable[Sequence[int]]) -> tuple[Moment, ...]:
    """Validate a moment list; return it as a tuple of ``(n, m)`` int pairs."""
    out = []
    for item in moments:
        try:
            n, m = (int(v) for v in item)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"a moment must be a pair (n, m) of ints; received {item!r}") from exc
        if n < 0 or m < 0 or m > n or (n - m) % 2:
            raise ValueError(
                f"moment (n={n}, m={m}) is not valid; accepted: 0 <= m <= n with n - m even"
            )
        out.append((n, m))
    if not out:
        raise ValueError("the moment list is empty; give at least one (n, m)")
    return tuple(out)


def _check_nonneg_int(value: object, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 0:
        raise ValueError(f"{name} must be a non-negative int; received {value!r}")
    return int(value)


# --------------------------------------------------------------------------- radial polynomials


def _kintner(rho: np.ndarray, m: int, n_max: int) -> list[np.ndarray]:
    """``[R_{m,m}, R_{m+2,m}, ..., R_{n_max,m}]`` by Kintner's recurrence."""
    r2 = rho * rho
    with np.errstate(under="ignore"):
        first = rho**m
    # Subnormals slow every later product down a hundredfold; they are 0 for
    # all purposes here (|R| <= 1).
    first[np.abs(first) < 1e-290] = 0.0
    rows = [first]
    if n_max >= m + 2:
        rows.append(first * ((m + 2) * r2 - (m + 1)))
    for n in range(m + 4, n_max + 1, 2):
        k1 = (n + m) * (n - m) * (n - 2) / 2.0
        k2 = 2.0 * n * (n - 1) * (n - 2)
        k3 = -(m * m) * (n - 1) - n * (n - 1.0) * (n - 2)
        k4 = -n * (n + m - 2) * (n - m - 2) / 2.0
        rows.append(((k2 * r2 + k3) * rows[-1] + k4 * rows[-2]) / k1)
    return rows


def _pair_index(n: np.ndarray, m: np.ndarray) -> np.ndarray:
    """Index of ``(n, m)`` in :func:`moment_set` order."""
    # Order j holds j // 2 + 1 moments; summed over j < n this is
    # h (h + 1) for n = 2h and h (h + 1) + h + 1 for n = 2h + 1.
    half = n // 2
    before = half * (half + 1) + np.where(n % 2 == 1, half + 1, 0)
    return before + (m - n % 2) // 2


def _radial_all(rho: np.ndarray, degree: int) -> np.ndarray:
    """``R_nm(rho)`` for all of :func:`moment_set` (degree), Kintner vectorised over m."""
    rho = np.asarray(rho, dtype=np.float64).ravel()
    total = len(moment_set(degree))
    out = np.empty((total, rho.size))
    r2 = rho[None, :] * rho[None, :]
    ms = np.arange(degree + 1)
    with np.errstate(under="ignore"):
        prev2 = rho[None, :] ** ms[:, None].astype(np.float64)
    prev2[np.abs(prev2) < 1e-290] = 0.0
    out[_pair_index(ms, ms)] = prev2
    if degree >= 2:
        ms1 = ms[: degree - 1]
        prev1 = prev2[: degree - 1] * ((ms1[:, None] + 2) * r2 - (ms1[:, None] + 1))
        out[_pair_index(ms1 + 2, ms1)] = prev1
    for k in range(2, degree // 2 + 1):
        mk = ms[: degree - 2 * k + 1].astype(np.float64)[:, None]
        n = mk + 2 * k
        k1 = (n + mk) * (n - mk) * (n - 2) / 2.0
        k2 = 2.0 * n * (n - 1) * (n - 2)
        k3 = -(mk * mk) * (n - 1) - n * (n - 1.0) * (n - 2)
        k4 = -n * (n + mk - 2) * (n - mk - 2) / 2.0
        rows = mk.shape[0]
        cur = ((k2 * r2 + k3) * prev1[:rows] + k4 * prev2[:rows]) / k1
        out[_pair_index(ms[:rows] + 2 * k, ms[:rows])] = cur
        prev2, prev1 = prev1, cur
    return out


def radial_polynomials(rho: np.ndarray, moments: Iterable[Sequence[int]]) -> np.ndarray:
    """Zernike radial polynomials ``R_nm(rho)`` for a set of moments.

    Parameters
    ----------
    rho : array_like
        Radii, normally in ``[0, 1]``.
    moments : iterable of (n, m)
        Orders and repetitions (see :func:`check_moments`).

    Returns
    -------
    ndarray, shape ``(len(moments),) + rho.shape``
    """
    pairs = check_moments(moments)
    rho = np.asarray(rho, dtype=np.float64)
    flat = rho.ravel()
    out = np.empty((len(pairs), flat.size))
    by_m: dict[int, list[int]] = {}
    for i, (_, m) in enumerate(pairs):
        by_m.setdefault(m, []).append(i)
    for m, idx in by_m.items():
        rows = _kintner(flat, m, max(pairs[i][0] for i in idx))
        for i in idx:
            out[i] = rows[(pairs[i][0] - m) // 2]
    return out.reshape((len(pairs), *rho.shape))


def radial_polynomial(n: int, m: int, rho: np.ndarray) -> np.ndarray:
    """``R_nm(rho)`` of one moment (see :func:`radial_polynomials`)."""
    return radial_polynomials(rho, [(n, m)])[0]


# --------------------------------------------------------------------------- disc mapping


@dataclass(frozen=True)
class DiscCoordinates:
    """Pixels of an image mapped onto the unit disc.

    Attributes
    ----------
    rows, cols : ndarray of int
        Pixel indices of the pixels inside the disc (``rho <= 1``).
    rho, theta : ndarray of float
        Their polar coordinates; ``theta`` counter-clockwise with y up.
    pixel_area : float
        Area of one pixel in disc units (``dA`` of eq. 3).
    """

    rows: np.ndarray
    cols: np.ndarray
    rho: np.ndarray
    theta: np.ndarray
    pixel_area: float


def _as_image(image: np.ndarray) -> np.ndarray:
    arr = np.asarray(image)
    if arr.ndim != 2 or arr.size == 0:
        raise ValueError(f"expected a non-empty 2-D mask or grey image; received shape {arr.shape}")
    if arr.dtype == bool:
        return arr.astype(np.float64)
    if not np.issubdtype(arr.dtype, np.number):
        raise ValueError(f"expected a numeric or boolean image; received dtype {arr.dtype}")
    out = arr.astype(np.float64)
    if not np.all(np.isfinite(out)):
        raise ValueError("the image contains NaN or infinite values")
    return out


def _centroid_and_radius(image: np.ndarray, radius: float | None) -> tuple[float, float, float]:
    """Intensity centroid ``(cx, cy)`` in pixels and the disc radius in pixels."""
    ys, xs = np.nonzero(image)
    if xs.size == 0:
        raise ValueError("the image is empty (no non-zero pixel); it has no centroid")
    w = image[ys, xs]
    total = w.sum()
    if total <= 0:
        raise ValueError("the image's non-zero pixels sum to <= 0; it has no centroid")
    cx = float((xs * w).sum() / total)
    cy = float((ys * w).sum() / total)
    if radius is None:
        # Half a pixel beyond the farthest pixel centre keeps its whole pixel inside.
        radius = float(np.sqrt(((xs - cx) ** 2 + (ys - cy) ** 2).max())) + 0.5
    elif not radius > 0:
        raise ValueError(f"radius must be > 0 pixels; received {radius!r}")
    return cx, cy, float(radius)


def disc_coordinates(
    shape: tuple[int, int],
    *,
    centre: tuple[float, float] | None = None,
    radius: float | None = None,
) -> DiscCoordinates:
    """Map the pixels of an image of ``shape`` onto the unit disc.

    Parameters
    ----------
    shape : (rows, cols)
        Image shape. Without ``centre`` and ``radius`` the image must be
        square and the inscribed-disc ("image") mapping is used.
    centre : (x, y), optional
        Disc centre in pixel coordinates (column, row).
    radius : float, optional
        Disc radius in pixels (required with ``centre``).
    """
    h, w = (int(v) for v in shape)
    if h <= 0 or w <= 0:
        raise ValueError(f"shape must be positive (rows, cols); received {shape!r}")
    ys, xs = np.mgrid[:h, :w]
    if centre is None:
        if h != w:
            raise ValueError(
                f"the inscribed-disc mapping needs a square image; received shape {shape}"
            )
        u = (2.0 * xs - w + 1) / w
        v = (h - 1 - 2.0 * ys) / h
        area = (2.0 / w) ** 2
    else:
        if radius is None or not radius > 0:
            raise ValueError(f"radius must be > 0 with a centre; received {radius!r}")
        u = (xs - centre[0]) / radius
        v = (centre[1] - ys) / radius
        area = 1.0 / radius**2
    rho = np.hypot(u, v)
    inside = rho <= 1.0
    return DiscCoordinates(
        rows=ys[inside],
        cols=xs[inside],
        rho=rho[inside],
        theta=np.arctan2(v[inside], u[inside]),
        pixel_area=area,
    )


def _norm_factors(
    moments: Sequence[Moment], image_in_disc: np.ndarray, pixel_area: float, normalisation: str
) -> np.ndarray:
    """Per-moment factor multiplying ``sum f conj(V)``."""
    n = np.array([p[0] for p in moments], dtype=np.float64)
    if normalisation == "area":
        return (n + 1) / np.pi * pixel_area
    if normalisation == "mass":  # mahotas: weights f / sum(f) inside the disc
        total = float(image_in_disc.sum())
        if total <= 0:
            raise ValueError("no foreground inside the disc; 'mass' normalisation undefined")
        return (n + 1) / np.pi / total
    if normalisation == "count":  # Tahmasbi: (n+1) / (pixels in disc + 1)
        return (n + 1) / (image_in_disc.size + 1.0)
    raise ValueError(f"normalisation must be one of {NORMALISATIONS}; received {normalisation!r}")


# --------------------------------------------------------------------------- cached basis


class ZernikeBasis:
    """``conj(V_nm)`` on the inscribed disc of an ``N x N`` crop, for one moment set.

    Build it with :func:`zernike_basis` (cached). ``moments(image)`` is then a
    single complex matrix product over the pixels inside the disc.
    """

    def __init__(self, size: int, moments: Iterable[Sequence[int]]) -> None:
        size = _check_nonneg_int(size, "size")
        if size < 2:
            raise ValueError(f"crop size must be >= 2 pixels; received {size}")
        self.size = size
        self.moments_set = check_moments(moments)
        self.coords = disc_coordinates((size, size))
        self.flat_index = self.coords.rows * size + self.coords.cols
        radial = radial_polynomials(self.coords.rho, self.moments_set)
        m = np.array([p[1] for p in self.moments_set], dtype=np.float64)
        self.conj_basis = radial * np.exp(-1j * m[:, None] * self.coords.theta[None, :])
        self.conj_basis.setflags(write=False)
        # Real and imaginary rows stacked: a real matrix-vector product. (A
        # complex one goes to a threaded zgemv that stalls for ~15 ms on a
        # busy machine; the real one takes ~0.1 ms either way.)
        self._stacked = np.ascontiguousarray(
            np.concatenate([self.conj_basis.real, self.conj_basis.imag])
        )
        self._stacked.setflags(write=False)

    def moments(self, image: np.ndarray, *, normalisation: str = "area") -> np.ndarray:
        """Complex moments of a ``size x size`` image, aligned with ``moments_set``."""
        arr = _as_image(image)
        if arr.shape != (self.size, self.size):
            raise ValueError(
                f"this basis is for {self.size}x{self.size} crops; received shape {arr.shape}"
            )
        values = arr.ravel()[self.flat_index]
        factor = _norm_factors(self.moments_set, values, self.coords.pixel_area, normalisation)
        with _single_thread_blas():
            prod = self._stacked @ values
        k = len(self.moments_set)
        return factor * (prod[:k] + 1j * prod[k:])

    def reconstruct(self, values: np.ndarray) -> np.ndarray:
        """Eq. 6 on this crop's grid; values must come from an ``area``-normalised full set."""
        return reconstruct(values, self.moments_set, self.size)


@lru_cache(maxsize=32)
def _basis_cached(size: int, moments: tuple[Moment, ...]) -> ZernikeBasis:
    return ZernikeBasis(size, moments)


def zernike_basis(size: int, moments: Iterable[Sequence[int]]) -> ZernikeBasis:
    """The cached :class:`ZernikeBasis` for ``(size, moments)``."""
    return _basis_cached(_check_nonneg_int(size, "size"), check_moments(moments))


# --------------------------------------------------------------------------- moments


def zernike_moments(
    image: np.ndarray,
    moments: Iterable[Sequence[int]] | None = None,
    *,
    degree: int | None = None,
    mapping: str = "image",
    radius: float | None = None,
    normalisation: str = "area",
) -> np.ndarray:
    """Complex Zernike moments ``Z_nm`` of a mask or grey image.

    Parameters
    ----------
    image : ndarray (H, W)
        Boolean mask or non-negative grey image (the object is non-zero).
    moments : iterable of (n, m), optional
        Which moments; default all up to ``degree`` (:func:`moment_set`).
    degree : int, optional
        Used when ``moments`` is not given.
    mapping : {"image", "centroid"}
        Inscribed disc centred on the image centre (seed steps b-d; image
        must be square), or disc centred on the centroid with radius
        ``radius`` (default: farthest foreground pixel + 0.5).
    normalisation : {"area", "mass", "count"}
        ``(n+1)/pi * dA`` (integral approximation), ``(n+1)/pi / sum(f)``
        (mahotas), or ``(n+1) / (pixels in disc + 1)`` (Tahmasbi).

    Returns
    -------
    ndarray of complex, aligned with the moment list.
    """
    arr = _as_image(image)
    if moments is None:
        if degree is None:
            raise ValueError("give either moments=[(n, m), ...] or degree=N")
        pairs = moment_set(degree)
    else:
        pairs = check_moments(moments)
    if mapping == "image":
        if arr.shape[0] != arr.shape[1]:
            raise ValueError(
                f"mapping='image' needs a square image; received shape {arr.shape} "
                "(crop it, or use mapping='centroid')"
            )
        return zernike_basis(arr.shape[0], pairs).moments(arr, normalisation=normalisation)
    if mapping != "centroid":
        raise ValueError(f"mapping must be one of {MAPPINGS}; received {mapping!r}")
    cx, cy, rad = _centroid_and_radius(arr, radius)
    coords = disc_coordinates(arr.shape, centre=(cx, cy), radius=rad)
    values = arr[coords.rows, coords.cols]
    radial = radial_polynomials(coords.rho, pairs)
    m = np.array([p[1] for p in pairs], dtype=np.float64)
    angle = m[:, None] * coords.theta[None, :]
    factor = _norm_factors(pairs, values, coords.pixel_area, normalisation)
    with _single_thread_blas():
        real = (radial * np.cos(angle)) @ values
        imag = (radial * np.sin(angle)) @ values
    return factor * (real - 1j * imag)


# --------------------------------------------------------------------------- all moments, fast


def _chebyshev_table(s: np.ndarray, k_max: int) -> np.ndarray:
    """``T_k(s)`` for ``k = 0..k_max``, shape ``(s.size, k_max + 1)`` (C order)."""
    table = np.empty((s.size, k_max + 1))
    table[:, 0] = 1.0
    if k_max >= 1:
        table[:, 1] = s
    two_s = 2.0 * s
    for k in range(2, k_max + 1):
        np.multiply(two_s, table[:, k - 1], out=table[:, k])
        table[:, k] -= table[:, k - 2]
    return table


def _radial_chebyshev_coefficients(degree: int) -> tuple[tuple[Moment, ...], np.ndarray]:
    """Chebyshev coefficients (in ``s = 2 rho^2 - 1``) of ``R_nm / rho^(m mod 2)``."""
    pairs = moment_set(degree)
    k_max = degree // 2
    j = np.arange(k_max + 1)
    nodes = np.cos(np.pi * (j + 0.5) / (k_max + 1))  # first-kind Chebyshev points
    rho = np.sqrt((nodes + 1.0) / 2.0)
    values = _radial_all(rho, degree)
    odd = np.array([p[1] % 2 for p in pairs], dtype=bool)
    np.divide(values, rho[None, :], out=values, where=odd[:, None])
    # Values at first-kind Chebyshev points -> coefficients is a DCT-II. scipy is
    # imported here, not at the top: it costs ~0.2 s and detect's start-up never needs it.
    from scipy.fft import dct

    coeffs = dct(values, type=2, axis=1) / (k_max + 1)
    coeffs[:, 0] /= 2.0
    return pairs, coeffs


@lru_cache(maxsize=4)
def _coefficients_by_m(degree: int) -> tuple[tuple[np.ndarray, ...], tuple[np.ndarray, ...]]:
    """Per repetition m: positions of its moments in :func:`moment_set` order
    and their Chebyshev coefficient rows as one contiguous block."""
    pairs, coeffs = _radial_chebyshev_coefficients(degree)
    m_of = np.array([p[1] for p in pairs])
    order = np.argsort(m_of, kind="stable")
    indices = tuple(np.split(order, np.cumsum(np.bincount(m_of, minlength=degree + 1))[:-1]))
    return indices, tuple(np.ascontiguousarray(coeffs[idx]) for idx in indices)


@lru_cache(maxsize=4)
def _octant(size: int, degree: int) -> tuple[np.ndarray, ...]:
    """Octant pixels of the inscribed disc: indices of their 8 images, weights, angles, table."""
    # Integer coordinates u = 2x - N + 1, v = N - 1 - 2y; the disc is u^2 + v^2 <= N^2.
    half = np.arange(size - 1, -1, -2)  # values of u >= 0 ... all of parity N - 1
    half = half[half >= 0]
    u, v = np.meshgrid(half, half, indexing="ij")
    keep = (v <= u) & (u * u + v * v <= size * size)
    u, v = u[keep], v[keep]
    # Sorted by radius, so that pixels sharing a radius (about 40 % of them)
    # can be summed before the product with the Chebyshev table.
    r2 = u * u + v * v
    by_radius = np.argsort(r2, kind="stable")
    u, v, r2 = u[by_radius], v[by_radius], r2[by_radius]
    starts = np.flatnonzero(np.concatenate([[True], r2[1:] != r2[:-1]]))
    weight = np.ones(u.size)
    weight[u == v] *= 0.5  # the diagonal is its own mirror image
    weight[v == 0] *= 0.5  # so is the axis (odd N only)
    weight[(u == 0) & (v == 0)] = 1.0 / 8.0  # origin (odd N): all eight images coincide

    def flat(uu: np.ndarray, vv: np.ndarray) -> np.ndarray:
        x = (uu + size - 1) // 2
        y = (size - 1 - vv) // 2
        return y * size + x

    plus = np.stack([flat(u, v), flat(-v, u), flat(-u, -v), flat(v, -u)])
    minus = np.stack([flat(u, -v), flat(v, u), flat(-u, v), flat(-v, -u)])
    rho = np.sqrt(r2) / size
    phi = np.arctan2(v, u)
    rho_unique = rho[starts]
    table = _chebyshev_table(2.0 * rho_unique * rho_unique - 1.0, degree // 2)
    return plus, minus, weight, rho, phi, table, starts


def _sum_chebyshev(
    g_rows: Iterable[tuple[int, np.ndarray]],
    table: np.ndarray,
    degree: int,
    starts: np.ndarray | None = None,
) -> np.ndarray:
    """Chebyshev moments ``C[m, k] = sum_p g_m(p) T_k(s_p)`` from rows ``(m, g_m)``.

    With ``starts``, pixels come sorted by radius, ``table`` has one row per
    distinct radius and ``starts`` gives where each radius begins.
    """
    cheb = np.zeros((degree + 1, table.shape[1]), dtype=np.complex128)
    batch_size = 64
    buffer: np.ndarray | None = None  # rows: real parts, then imaginary parts
    ms: list[int] = []

    def flush() -> None:
        if not ms:
            return
        b = len(ms)
        block = buffer[: 2 * b] if b == batch_size else np.concatenate(
            [buffer[:b], buffer[batch_size : batch_size + b]]
        )
        if starts is not None:
            block = np.add.reduceat(block, starts, axis=1)
        # Real BLAS product on stacked real and imaginary parts (a complex
        # product would upcast the real table and cost twice as much).
        prod = block @ table
        cheb[ms] = prod[:b] + 1j * prod[b:]
        ms.clear()

    for m, row in g_rows:
        if buffer is None:
            buffer = np.empty((2 * batch_size, row.size))
        i = len(ms)
        buffer[i] = row.real
        buffer[batch_size + i] = row.imag
        ms.append(m)
        if len(ms) == batch_size:
            flush()
    flush()
    return cheb


def all_zernike_moments(
    image: np.ndarray,
    degree: int,
    *,
    mapping: str = "image",
    radius: float | None = None,
    normalisation: str = "area",
) -> tuple[tuple[Moment, ...], np.ndarray]:
    """Every moment ``Z_nm`` with ``n <= degree``, fast and stable.

    Same conventions as :func:`zernike_moments`; the result equals it to
    rounding. The image mapping uses the eight-fold symmetry of the pixel
    grid (its tables are cached per ``(size, degree)``); the centroid mapping
    visits only the non-zero pixels inside the disc.

    Returns
    -------
    moments : tuple of (n, m)
        :func:`moment_set` order.
    values : ndarray of complex
    """
    with _single_thread_blas():
        return _all_zernike_moments(
            image, degree, mapping=mapping, radius=radius, normalisation=normalisation
        )


def _all_zernike_moments(
    image: np.ndarray,
    degree: int,
    *,
    mapping: str = "image",
    radius: float | None = None,
    normalisation: str = "area",
) -> tuple[tuple[Moment, ...], np.ndarray]:
    degree = _check_nonneg_int(degree, "degree")
    arr = _as_image(image)
    pairs = moment_set(degree)
    if mapping == "image":
        size = arr.shape[0]
        if arr.shape[0] != arr.shape[1]:
            raise ValueError(f"mapping='image' needs a square image; received shape {arr.shape}")
        plus, minus, weight, rho, phi, table, starts = _octant(size, degree)
        flat = arr.ravel()
        fp = flat[plus] * weight  # (4, P)
        fm = flat[minus] * weight
        # A_r = sum_k P_k (-i)^(r k): one combination per residue r = m mod 4.
        turn = (-1j) ** (np.arange(4)[:, None] * np.arange(4)[None, :])  # [r, k]
        a_r = turn @ fp
        b_r = turn @ fm
        step = np.exp(-1j * phi)
        odd_rho = rho

        def rows() -> Iterable[tuple[int, np.ndarray]]:
            e = np.ones_like(step)
            for m in range(degree + 1):
                g = e * a_r[m % 4] + np.conj(e) * b_r[m % 4]
                yield m, (g * odd_rho if m % 2 else g)
                e = e * step

        cheb = _sum_chebyshev(rows(), table, degree, starts)
        in_disc = (
            np.bincount(np.concatenate([plus.ravel(), minus.ravel()]), minlength=flat.size) > 0
        )
        values_in_disc = flat[in_disc]
        pixel_area = (2.0 / size) ** 2
    elif mapping == "centroid":
        cx, cy, rad = _centroid_and_radius(arr, radius)
        ys, xs = np.nonzero(arr)
        u = (xs - cx) / rad
        v = (cy - ys) / rad
        rho = np.hypot(u, v)
        inside = rho <= 1.0
        u, v, rho = u[inside], v[inside], rho[inside]
        f = arr[ys[inside], xs[inside]]
        with np.errstate(invalid="ignore", divide="ignore"):
            step = np.where(rho > 0, (u - 1j * v) / rho, 1.0)
        table = _chebyshev_table(2.0 * rho * rho - 1.0, degree // 2)

        def rows() -> Iterable[tuple[int, np.ndarray]]:
            g = f.astype(np.complex128)
            for m in range(degree + 1):
                yield m, (g * rho if m % 2 else g)
                g = g * step

        cheb = _sum_chebyshev(rows(), table, degree)
        values_in_disc = f
        pixel_area = 1.0 / rad**2
        if normalisation == "count":
            raise ValueError("normalisation='count' is only defined for mapping='image'")
    else:
        raise ValueError(f"mapping must be one of {MAPPINGS}; received {mapping!r}")
    # Per repetition m, one small product (gathering cheb[m] for every moment
    # would allocate len(pairs) x (K + 1) complex values: 250 MB at order 500).
    z = np.empty(len(pairs), dtype=np.complex128)
    # Real products on (re, im) columns: a complex product would first copy
    # the real coefficient block into a complex array.
    cheb_re_im = np.ascontiguousarray(np.stack([cheb.real, cheb.imag], axis=-1))
    for m, (idx, block) in enumerate(zip(*_coefficients_by_m(degree), strict=True)):
        part = block @ cheb_re_im[m]
        z[idx] = part[:, 0] + 1j * part[:, 1]
    return pairs, _norm_factors(pairs, values_in_disc, pixel_area, normalisation) * z


# --------------------------------------------------------------------------- reconstruction


def reconstruct(values: np.ndarray, moments: Iterable[Sequence[int]], size: int) -> np.ndarray:
    """Image from its moments (seed eq. 6) on the inscribed disc of a ``size`` crop.

    ``values`` must be ``area``-normalised moments of a real image with
    ``m >= 0``; the ``m < 0`` half follows from ``Z_{n,-m} = conj(Z_nm)``.
    Pixels outside the disc are 0.
    """
    pairs = check_moments(moments)
    z = np.asarray(values, dtype=np.complex128)
    if z.shape != (len(pairs),):
        raise ValueError(f"expected {len(pairs)} moment values; received shape {z.shape}")
    basis = zernike_basis(size, pairs)
    m = np.array([p[1] for p in pairs])
    weight = np.where(m > 0, 2.0, 1.0)
    # V_nm = conj(conj_basis); sum_m Z V + conj(Z V) = 2 Re(Z V) for m > 0.
    inside = (weight[:, None] * (z[:, None] * np.conj(basis.conj_basis)).real).sum(axis=0)
    out = np.zeros(size * size)
    out[basis.flat_index] = inside
    return out.reshape(size, size)
