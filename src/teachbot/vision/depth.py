"""Objects from a depth image: back-projection, the support plane, and the
connected parts standing on it (issue 10 §3).

Chromatic thresholds (:mod:`teachbot.vision.segment`) never see black, white
or grey objects. Depth does not care about colour: every pixel is turned into
a 3-D point with the camera's intrinsics and pose, the support plane (the
floor or a table top) is fitted by RANSAC, and the pixels standing higher
than ``min_height`` above it are split into objects by connected components,
cut where the depth jumps (an object seen in front of another).

For the RGB-only ``--mono`` head camera, :func:`background_mask` marks the
pixels that differ from a picture of the empty scene (or from the median of
several frames), so that path needs no chromatic colour either.

All functions are pure: arrays and dataclasses in, arrays out.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import cv2
import numpy as np

from teachbot.vision.geometry import Intrinsics


@dataclass(frozen=True)
class Plane:
    """The plane ``normal . X = offset`` (world frame, unit normal pointing up)."""

    normal: tuple[float, float, float]
    offset: float

    def height(self, points: np.ndarray) -> np.ndarray:
        """Signed distance of ``(..., 3)`` points above the plane."""
        return cast(np.ndarray, points @ np.asarray(self.normal) - self.offset)


@dataclass(frozen=True)
class DepthParams:
    """Parameters of the depth segmentation.

    Attributes
    ----------
    min_height : float
        Metres above the support plane a pixel's point must stand to belong
        to an object. The default 0.2 mm suits the simulator, whose depth is
        exact to about a micrometre: the lowest pixel row of an object on the
        floor is often less than a millimetre up, and the seed's RoI quality
        counts every lost row (0.966 at 1 mm, 0.983 at 0.2 mm on seeds 0-39).
        A real depth camera needs about 10 mm (its noise) and loses that row.
    plane : {"ransac", "known"}
        Fit the support plane by RANSAC (default) or take the horizontal
        plane at ``plane_height``.
    plane_height : float
        Height of the known support (``plane="known"``), also the prior the
        RANSAC plane must lie within ``plane_search`` of.
    plane_search : float
        RANSAC only considers points within this many metres of
        ``plane_height`` (keeps the top of a large box from winning).
    ransac_iterations, ransac_tolerance, ransac_samples :
        RANSAC rounds, inlier distance in metres, and how many points are
        drawn from the image for the fit.
    max_tilt_deg : float
        Largest angle between a fitted plane's normal and the vertical.
    self_radius : float
        Points horizontally closer than this to the camera are the robot's own
        body (chassis, wheels) and are ignored.
    max_range : float
        Points farther than this (horizontally) from the camera are ignored.
    min_depth : float
        Points nearer than this to the camera centre (metres) are ignored: the gripper's
        fingers in the wrist camera. For the wrist camera use
        ``DepthParams(self_radius=0.0, min_depth=0.08)``.
    depth_jump : float
        Relative depth step between neighbouring pixels that separates two
        objects (0.04 = 4 % of the depth).
    min_pixels : int
        Smallest object in pixels.
    support_min_area : float
        A part whose flat top is larger than this (square metres) is a support
        (a table); the objects on it are split off as their own regions.
    seed : int
        Seed of RANSAC's sampling, so results are reproducible.
    """

    min_height: float = 0.0002
    plane: str = "ransac"
    plane_height: float = 0.0
    plane_search: float = 0.05
    ransac_iterations: int = 60
    ransac_tolerance: float = 0.003
    ransac_samples: int = 2000
    max_tilt_deg: float = 10.0
    self_radius: float = 0.3
    max_range: float = 3.0
    min_depth: float = 0.0
    depth_jump: float = 0.04
    min_pixels: int = 12
    support_min_area: float = 0.02
    seed: int = 0

    def __post_init__(self) -> None:
        if self.plane not in ("ransac", "known"):
            raise ValueError(f"plane must be 'ransac' or 'known', got {self.plane!r}")
        for name in ("min_height", "ransac_tolerance", "depth_jump", "plane_search"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)}")
        if self.min_pixels < 1 or self.ransac_iterations < 1 or self.ransac_samples < 3:
            raise ValueError("min_pixels, ransac_iterations must be >= 1, ransac_samples >= 3")


def check_depth(depth: np.ndarray, shape: tuple[int, ...] | None = None) -> np.ndarray:
    """A depth image as float32 ``(H, W)``; ValueError says what was wrong."""
    if depth is None:
        raise ValueError(
            "no depth image (None): take the frame with depth, or use "
            "rgbd.regions_from_background / segment.extract_regions for RGB only"
        )
    d = np.asarray(depth)
    if d.ndim != 2:
        raise ValueError(f"depth must be a 2-D (H, W) array of metres, got shape {d.shape}")
    if shape is not None and d.shape != tuple(shape[:2]):
        raise ValueError(f"depth shape {d.shape} does not match the image's {tuple(shape[:2])}")
    if not np.issubdtype(d.dtype, np.floating):
        raise ValueError(f"depth must be float metres (inf where nothing was seen), got {d.dtype}")
    return d.astype(np.float32, copy=False)


def check_pose(pose: np.ndarray) -> np.ndarray:
    """A 4x4 ``world_from_camera`` transform; ValueError when it is not one."""
    p = np.asarray(pose, dtype=float)
    if p.shape != (4, 4) or not np.all(np.isfinite(p)):
        raise ValueError(
            f"camera pose must be a finite 4x4 world_from_camera matrix, got shape {p.shape}"
        )
    r = p[:3, :3]
    if not np.allclose(r @ r.T, np.eye(3), atol=1e-4):
        raise ValueError("camera pose's rotation part is not orthonormal")
    return p


def point_cloud(depth: np.ndarray, k: Intrinsics, pose: np.ndarray) -> np.ndarray:
    """World points ``(H, W, 3)`` of every pixel; NaN where the depth is not a
    positive finite number.

    ``depth`` is z-depth along the optical axis (OpenCV camera axes), ``pose``
    the camera's 4x4 ``world_from_camera``.
    """
    d = check_depth(depth)
    p = check_pose(pose)
    h, w = d.shape
    r = p[:3, :3].astype(np.float32)
    u = (np.arange(w, dtype=np.float32) - k.cx) / k.fx
    v = (np.arange(h, dtype=np.float32) - k.cy) / k.fy
    # world ray of each pixel for unit z-depth: R @ (u, v, 1)
    rays = u[None, :, None] * r[:, 0] + (v[:, None, None] * r[:, 1] + r[:, 2])
    with np.errstate(invalid="ignore"):
        z = np.where(d > 0, d, np.nan).astype(np.float32)
    z[~np.isfinite(z)] = np.nan
    return z[..., None] * rays + p[:3, 3].astype(np.float32)


def fit_support_plane(points: np.ndarray, params: DepthParams) -> Plane:
    """The support plane under the objects: RANSAC on points near the prior
    height (or the known plane), refined by least squares on its inliers.

    Raises
    ------
    ValueError
        When too few points lie near the prior height (no support in view).
    """
    if params.plane == "known":
        return Plane((0.0, 0.0, 1.0), params.plane_height)
    # every other pixel in both directions is plenty for a plane and 4x faster
    flat = points[::2, ::2].reshape(-1, 3)
    flat = flat[np.isfinite(flat[:, 0])]
    near = flat[np.abs(flat[:, 2] - params.plane_height) < params.plane_search]
    if len(near) < 3:
        raise ValueError(
            f"no support plane in view: {len(near)} points within {params.plane_search} m of "
            f"height {params.plane_height} m"
        )
    rng = np.random.default_rng(params.seed)
    if len(near) > params.ransac_samples:
        near = near[rng.integers(0, len(near), params.ransac_samples)]
    cos_tilt = np.cos(np.radians(params.max_tilt_deg))
    # all RANSAC rounds at once: one triple of points per round
    tri = near[rng.integers(0, len(near), size=(params.ransac_iterations, 3))]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    norms = np.linalg.norm(normals, axis=1)
    ok = norms > 1e-9
    normals = normals / np.where(ok, norms, 1.0)[:, None]
    normals *= np.where(normals[:, 2] < 0, -1.0, 1.0)[:, None]
    ok &= normals[:, 2] >= cos_tilt
    if not ok.any():
        return Plane((0.0, 0.0, 1.0), params.plane_height)
    offsets = np.einsum("ij,ij->i", normals, tri[:, 0])
    counts = (np.abs(near @ normals.T - offsets) < params.ransac_tolerance).sum(axis=0)
    best = int(np.argmax(np.where(ok, counts, -1)))
    best_n, best_d = normals[best], float(offsets[best])
    inliers = near[np.abs(near @ best_n - best_d) < params.ransac_tolerance]
    centre = inliers.mean(axis=0)
    # least squares: the normal is the direction of least spread of the inliers
    _, _, vt = np.linalg.svd(inliers - centre, full_matrices=False)
    n = vt[2] if vt[2][2] > 0 else -vt[2]
    if n[2] < cos_tilt:
        n = best_n
    return Plane((float(n[0]), float(n[1]), float(n[2])), float(n @ centre))


def depth_edges(depth: np.ndarray, jump: float) -> np.ndarray:
    """Pixels where the depth to a 4-neighbour changes by more than ``jump``
    times the depth (object borders against what is behind them)."""
    d = np.where(np.isfinite(depth), depth, 1e6).astype(np.float32)
    edge = np.zeros(d.shape, dtype=bool)
    dx = np.abs(np.diff(d, axis=1)) > jump * np.minimum(d[:, 1:], d[:, :-1])
    dy = np.abs(np.diff(d, axis=0)) > jump * np.minimum(d[1:, :], d[:-1, :])
    # mark the farther pixel of each step, so the nearer object keeps its outline
    far_x = d[:, 1:] > d[:, :-1]
    edge[:, 1:] |= dx & far_x
    edge[:, :-1] |= dx & ~far_x
    far_y = d[1:, :] > d[:-1, :]
    edge[1:, :] |= dy & far_y
    edge[:-1, :] |= dy & ~far_y
    return edge


def standing_mask(points: np.ndarray, plane: Plane, camera: np.ndarray,
                  params: DepthParams) -> tuple[np.ndarray, np.ndarray]:
    """Pixels whose points stand above the support (outside the robot's own
    body radius, beyond ``min_depth`` from the camera centre ``camera``), and
    every pixel's height above the plane (NaN where there is no depth)."""
    height = plane.height(points)
    horizontal = np.hypot(points[..., 0] - camera[0], points[..., 1] - camera[1])
    with np.errstate(invalid="ignore"):
        mask = (height > params.min_height) & (horizontal > params.self_radius)
        mask &= horizontal < params.max_range
        if params.min_depth > 0:
            mask &= np.linalg.norm(points - np.asarray(camera[:3], dtype=np.float32),
                                   axis=-1) > params.min_depth
    return mask, height


def label_parts(mask: np.ndarray, depth: np.ndarray, params: DepthParams) -> tuple[int, np.ndarray]:
    """Connected parts of ``mask``, cut at depth steps; the cut pixels are given
    back to the part beside them at the most similar depth.

    Returns ``(n, labels)`` with labels 1..n-1 for parts of at least
    ``min_pixels`` and 0 elsewhere.
    """
    core = mask & ~depth_edges(depth, params.depth_jump)
    n, labels = cv2.connectedComponents(core.astype(np.uint8), connectivity=4)
    labels = labels.astype(np.int32)
    rest = mask & (labels == 0)
    if rest.any() and n > 1:
        d = np.where(np.isfinite(depth), depth, 1e6)
        for _ in range(3):  # grow the parts back over the cut border, nearest depth first
            ys, xs = np.nonzero(rest)
            if ys.size == 0:
                break
            best_lab = np.zeros(ys.size, dtype=np.int32)
            best_gap = np.full(ys.size, np.inf)
            for dy, dx in ((0, 1), (0, -1), (1, 0), (-1, 0)):
                ny = np.clip(ys + dy, 0, mask.shape[0] - 1)
                nx = np.clip(xs + dx, 0, mask.shape[1] - 1)
                lab = labels[ny, nx]
                gap = np.abs(d[ny, nx] - d[ys, xs])
                # only across a smooth step: a far pixel never joins the near part
                better = (lab > 0) & (gap < best_gap) & (gap <= params.depth_jump * d[ys, xs])
                best_lab[better], best_gap[better] = lab[better], gap[better]
            take = best_lab > 0
            labels[ys[take], xs[take]] = best_lab[take]
            rest[ys[take], xs[take]] = False
    counts = np.bincount(labels.ravel(), minlength=n)
    keep = np.flatnonzero(counts >= params.min_pixels)
    keep = keep[keep > 0]
    remap = np.zeros(n, dtype=np.int32)
    remap[keep] = np.arange(1, keep.size + 1)
    return keep.size + 1, remap[labels]


def background_mask(image: np.ndarray, background: np.ndarray, *, threshold: float = 30.0,
                    ksize: int = 3) -> np.ndarray:
    """Boolean mask of the pixels of ``image`` that differ from ``background``
    (an RGB picture of the empty scene, or the median of several frames: see
    :func:`median_background`) by more than ``threshold`` in RGB distance
    (0-441); cleaned by an opening with a ``ksize`` square."""
    img = np.asarray(image)
    bg = np.asarray(background)
    if img.shape != bg.shape or img.ndim != 3 or img.shape[2] != 3:
        raise ValueError(
            f"image and background must be RGB (H, W, 3) of one shape, got {img.shape} and "
            f"{bg.shape}"
        )
    diff = np.linalg.norm(img.astype(np.float32) - bg.astype(np.float32), axis=2)
    mask = (diff > threshold).astype(np.uint8)
    if ksize > 1:
        mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, np.ones((ksize, ksize), np.uint8))
    return cast(np.ndarray, mask > 0)


def median_background(frames: list[np.ndarray] | np.ndarray) -> np.ndarray:
    """Per-pixel median of several RGB frames of one view: objects that move
    between the frames drop out, the still background stays."""
    stack = np.asarray(frames)
    if stack.ndim != 4 or stack.shape[0] < 1 or stack.shape[3] != 3:
        raise ValueError(f"frames must be N RGB (H, W, 3) images, got shape {stack.shape}")
    median: np.ndarray = np.median(stack, axis=0)
    return median.astype(np.uint8)


def merge_occluded(n: int, labels: np.ndarray, depth: np.ndarray, points: np.ndarray,
                   colours: np.ndarray, *, max_extent: float = 0.13) -> tuple[int, np.ndarray]:
    """Join the pieces of an object that a nearer object cuts in two.

    Two parts are one object seen on both sides of an occluder when they have
    the same colour (``colours``: a per-pixel colour code, the majority of each
    part counts), both touch one part nearer to the camera than either of
    them, and their points together span at most ``max_extent`` metres
    horizontally (about one object). A banana behind a can is the case this
    is for; two objects of one colour behind one occluder would be joined too.

    Returns the new ``(n, labels)`` with labels renumbered 1..n-1.
    """
    if n <= 3:  # an occluder and two pieces at least
        return n, labels
    kernel = np.ones((3, 3), np.uint8)
    parts = range(1, n)
    masks = {i: labels == i for i in parts}
    near = {i: float(np.median(depth[masks[i]])) for i in parts}
    colour = {i: int(np.bincount(colours[masks[i]]).argmax()) for i in parts}
    ring = {i: (cv2.dilate(masks[i].astype(np.uint8), kernel) > 0) & ~masks[i] for i in parts}
    touches = {i: set(np.unique(labels[ring[i]])) - {0} for i in parts}
    parent = {i: i for i in parts}

    def root(i: int) -> int:
        while parent[i] != i:
            i = parent[i]
        return i

    for a in parts:
        for b in parts:
            if b <= a or colour[a] != colour[b] or root(a) == root(b):
                continue
            occluders = {c for c in touches[a] & touches[b] if near[c] < min(near[a], near[b])}
            if not occluders:
                continue
            xy = points[masks[a] | masks[b]][:, :2]
            span = float(np.max(np.ptp(xy, axis=0))) if len(xy) else np.inf
            if span <= max_extent:
                parent[root(b)] = root(a)
    roots = sorted({root(i) for i in parts})
    if len(roots) == n - 1:
        return n, labels
    new = {r: k for k, r in enumerate(roots, start=1)}
    lut = np.zeros(n, dtype=np.int32)
    for i in parts:
        lut[i] = new[root(i)]
    return len(roots) + 1, lut[labels]
