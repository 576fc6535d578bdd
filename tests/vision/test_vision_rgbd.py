"""Objects from RGB-D frames: depth segmentation, 3-D kind, the background path.

Pure tests use a small ray caster (floor, boxes, spheres, vertical cylinders)
so the expected answer is known exactly; one test renders a real MuJoCo scene
with black and white objects, which the chromatic extraction never sees.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from teachbot.vision.depth import (
    DepthParams,
    background_mask,
    fit_support_plane,
    median_background,
    point_cloud,
)
from teachbot.vision.geometry import Intrinsics
from teachbot.vision.kind import (
    KindFeatures,
    classify_kind,
    fit_sphere,
    kind_features,
    robust_circle,
)
from teachbot.vision.rgbd import (
    RgbdParams,
    analyse_rgbd,
    regions_from_background,
    regions_from_rgbd,
)
from teachbot.vision.segment import extract_regions

W, H = 320, 240  # the simulator head camera's default; kinds need this detail
K = Intrinsics.from_fovy(55.0, W, H)


def camera_pose(height: float = 0.42, tilt_deg: float = 40.0) -> np.ndarray:
    """A camera at (0, 0, height) looking along world +x, tilted down."""
    t = math.radians(tilt_deg)
    forward = np.array([math.cos(t), 0.0, -math.sin(t)])
    right = np.array([0.0, -1.0, 0.0])
    down = np.cross(forward, right)
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([right, down, forward])
    pose[:3, 3] = [0.0, 0.0, height]
    return pose


def render(objects, pose=None, *, floor_rgb=(107, 107, 105)):
    """Ray-cast ``objects`` on the floor z=0: ``("box", centre_xy, (sx, sy, sz), rgb)``,
    ``("sphere", centre_xy, (d,), rgb)``, ``("cylinder", centre_xy, (d, h), rgb)``.
    Returns (rgb, z-depth)."""
    pose = camera_pose() if pose is None else pose
    u, v = np.meshgrid(np.arange(W), np.arange(H))
    dirs_cam = np.stack([(u - K.cx) / K.fx, (v - K.cy) / K.fy, np.ones_like(u, float)], -1)
    dirs = dirs_cam @ pose[:3, :3].T  # z-depth t along these (camera z component 1)
    o = pose[:3, 3]
    t_best = np.where(dirs[..., 2] < 0, -o[2] / np.minimum(dirs[..., 2], -1e-9), np.inf)
    rgb = np.zeros((H, W, 3), np.uint8)
    rgb[:] = floor_rgb
    for kind, (cx, cy), size, colour in objects:
        if kind == "box":
            lo = np.array([cx - size[0] / 2, cy - size[1] / 2, 0.0])
            hi = np.array([cx + size[0] / 2, cy + size[1] / 2, size[2]])
            with np.errstate(divide="ignore", invalid="ignore"):
                t1, t2 = (lo - o) / dirs, (hi - o) / dirs
            tn = np.nanmax(np.minimum(t1, t2), axis=-1)
            tf = np.nanmin(np.maximum(t1, t2), axis=-1)
            t = np.where((tn <= tf) & (tn > 0), tn, np.inf)
        elif kind == "sphere":
            r = size[0] / 2
            c = np.array([cx, cy, r])
            oc = o - c
            a = (dirs**2).sum(-1)
            b = 2 * (dirs @ oc)
            disc = b * b - 4 * a * (oc @ oc - r * r)
            t = np.where(disc >= 0, (-b - np.sqrt(np.maximum(disc, 0))) / (2 * a), np.inf)
        else:  # vertical cylinder with a flat top
            r, h = size[0] / 2, size[1]
            dx, dy = dirs[..., 0], dirs[..., 1]
            ox, oy = o[0] - cx, o[1] - cy
            a = dx * dx + dy * dy
            b = 2 * (ox * dx + oy * dy)
            disc = b * b - 4 * a * (ox * ox + oy * oy - r * r)
            ts = np.where(disc >= 0, (-b - np.sqrt(np.maximum(disc, 0))) / (2 * a), np.inf)
            zs = o[2] + ts * dirs[..., 2]
            ts = np.where((zs >= 0) & (zs <= h), ts, np.inf)
            ttop = (h - o[2]) / np.minimum(dirs[..., 2], -1e-9)
            xt, yt = ox + ttop * dx, oy + ttop * dy
            ttop = np.where(xt * xt + yt * yt <= r * r, ttop, np.inf)
            t = np.minimum(ts, ttop)
        nearer = t < t_best
        t_best = np.where(nearer, t, t_best)
        rgb[nearer] = colour
    return rgb, t_best.astype(np.float32)


SCENE = [
    ("box", (0.60, 0.12), (0.045, 0.045, 0.045), (10, 10, 10)),       # black cube
    ("sphere", (0.75, -0.10), (0.05,), (247, 247, 247)),               # white sphere
    ("cylinder", (0.55, -0.12), (0.045, 0.065), (210, 20, 20)),        # red cylinder
    ("box", (0.85, 0.10), (0.035, 0.07, 0.04), (20, 40, 220)),         # blue box
]


@pytest.fixture(scope="module")
def frame():
    rgb, depth = render(SCENE)
    return rgb, depth, camera_pose()


def test_every_object_found_with_colour_and_kind(frame):
    rgb, depth, pose = frame
    regions = regions_from_rgbd(rgb, depth, K, pose)
    got = sorted((r.colour, r.kind) for r in regions)
    assert got == sorted([("black", "cube"), ("white", "sphere"), ("red", "cylinder"),
                          ("blue", "box")])
    for r in regions:
        assert 0.5 <= r.kind_confidence <= 1.0
        assert r.shape in ("square", "circle", "rectangle")


def test_chromatic_extraction_misses_black_and_white(frame):
    """The reason for the depth path: colour-first extraction finds only two."""
    colours = {r.colour for r in extract_regions(frame[0])}
    assert "black" not in colours and "white" not in colours


def test_positions_and_heights_are_metric(frame):
    rgb, depth, pose = frame
    result = analyse_rgbd(rgb, depth, K, pose)
    by_kind = {o.region.kind: o for o in result.objects}
    assert abs(by_kind["cube"].height - 0.045) < 0.002
    assert abs(by_kind["cylinder"].height - 0.065) < 0.002
    # the visible points lean towards the camera; the middle stays within 2 cm
    assert np.linalg.norm(by_kind["sphere"].position[:2] - [0.75, -0.10]) < 0.02
    assert abs(result.plane.offset) < 1e-3 and result.plane.normal[2] > 0.999


def test_objects_on_a_table_top_are_split_from_it():
    table = ("box", (0.7, 0.0), (0.25, 0.25, 0.10), (140, 128, 117))
    cube = ("box", (0.7, 0.0), (0.045, 0.045, 0.145), (10, 10, 10))  # 4.5 cm above the top
    rgb, depth = render([table, cube])
    result = analyse_rgbd(rgb, depth, K, camera_pose())
    assert len(result.supports) == 1 and abs(result.supports[0].offset - 0.10) < 1e-3
    assert [(o.region.colour, o.region.kind) for o in result.objects] == [("black", "cube")]
    assert abs(result.objects[0].height - 0.045) < 0.002


def test_known_plane_and_flat_marks():
    mark = ("box", (0.6, 0.0), (0.15, 0.15, 0.001), (90, 90, 95))  # a floor pad
    rgb, depth = render([mark])
    params = RgbdParams(depth=DepthParams(plane="known"))
    assert regions_from_rgbd(rgb, depth, K, camera_pose(), params) == []


def test_bad_inputs_say_what_is_accepted(frame):
    rgb, depth, pose = frame
    with pytest.raises(ValueError, match="does not match"):
        regions_from_rgbd(rgb, depth[:-1], K, pose)
    with pytest.raises(ValueError, match="no depth image"):
        regions_from_rgbd(rgb, None, K, pose)
    with pytest.raises(ValueError, match="2-D"):
        regions_from_rgbd(rgb, depth[..., None], K, pose)
    with pytest.raises(ValueError, match="4x4"):
        regions_from_rgbd(rgb, depth, K, pose[:3])
    with pytest.raises(ValueError, match="orthonormal"):
        regions_from_rgbd(rgb, depth, K, pose * 2)
    with pytest.raises(ValueError, match="Intrinsics"):
        regions_from_rgbd(rgb, depth, (1, 2, 3, 4), pose)
    with pytest.raises(ValueError, match="float"):
        regions_from_rgbd(rgb, depth.astype(np.int32), K, pose)
    with pytest.raises(ValueError, match="no support plane"):
        regions_from_rgbd(rgb, np.full_like(depth, np.inf), K, pose)
    with pytest.raises(ValueError, match="shape must be"):
        RgbdParams(shape="blob")
    with pytest.raises(ValueError, match="plane must be"):
        DepthParams(plane="guess")


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(arrays(np.float32, (20, 24), elements=st.one_of(
    st.floats(0.125, 3.0, width=32), st.just(np.inf), st.just(np.nan), st.just(0.0))))
def test_any_depth_image_gives_regions_or_a_clear_error(depth):
    k = Intrinsics.from_fovy(55.0, 24, 20)
    rgb = np.zeros((20, 24, 3), np.uint8)
    try:
        regions = regions_from_rgbd(rgb, depth, k, camera_pose())
    except ValueError as e:
        assert "support plane" in str(e)
    else:
        assert all(r.kind is not None for r in regions)


def test_point_cloud_lands_on_the_floor():
    _, depth = render([])
    pts = point_cloud(depth, K, camera_pose())
    seen = np.isfinite(pts[..., 2])
    assert seen.mean() > 0.5 and np.abs(pts[seen][:, 2]).max() < 1e-4
    plane = fit_support_plane(pts, DepthParams())
    assert abs(plane.offset) < 1e-4


def test_sphere_and_circle_fits():
    rng = np.random.default_rng(1)
    d = rng.normal(size=(300, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    centre, radius, rms = fit_sphere(0.025 * d + [0.5, 0.1, 0.025])
    assert abs(radius - 0.025) < 1e-6 and rms < 1e-6 and np.allclose(centre, [0.5, 0.1, 0.025])
    a = rng.uniform(0, math.pi, 200)
    ring = np.column_stack([0.027 * np.cos(a), 0.027 * np.sin(a)])
    handle = rng.uniform([0.027, -0.005], [0.043, 0.005], size=(40, 2))
    _, r, rms = robust_circle(np.vstack([ring, handle]))
    assert abs(r - 0.027) < 2e-4 and rms < 5e-4


def test_too_few_points_is_unknown_and_features_need_points():
    f = KindFeatures(*([5] + [0.0] * 16))
    assert classify_kind(f) == ("unknown", 0.0)
    with pytest.raises(ValueError, match="at least 4"):
        kind_features(np.zeros((2, 3)), pixel=0.004)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        kind_features(np.zeros((10, 2)), pixel=0.004)


def test_background_path_finds_black_and_white():
    empty, _ = render([])
    rgb, _ = render(SCENE)
    regions = regions_from_background(rgb, empty)
    assert {"black", "white", "red", "blue"} <= {r.colour for r in regions}
    assert all(r.kind is None for r in regions)
    med = median_background([empty, empty, rgb])
    assert np.array_equal(med, empty)
    assert not background_mask(empty, med).any()
    with pytest.raises(ValueError, match="one shape"):
        background_mask(rgb, rgb[:-1])


def test_black_and_white_objects_in_the_simulator():
    """The real MuJoCo head camera: black and white objects are found and their
    kinds are right; their boxes match the simulator's segmentation."""
    from teachbot.robot.sim.scenes import Scene, make_object
    from teachbot.robot.sim.world import SimWorld
    from teachbot.vision.metrics import roi_quality

    scene = Scene(objects=[
        make_object("cube", "black", (0.55, 0.15), yaw=0.4, size=(0.045, 0.045, 0.045)),
        make_object("cylinder", "white", (0.7, -0.12), size=(0.045, 0.065)),
        make_object("mug", "magenta", (0.85, 0.1), yaw=1.0),
    ])
    with SimWorld(scene, scene_size=(320, 240)) as world:
        frame = world.frame("scene", depth=True)
        boxes = world.truth.boxes("scene")
    regions = regions_from_rgbd(frame.rgb, frame.depth, frame.intrinsics, frame.pose)
    assert sorted((r.colour, r.kind) for r in regions) == [
        ("black", "cube"), ("magenta", "mug"), ("white", "cylinder")]
    for r in regions:
        name = f"{r.colour}_{r.kind}"
        assert roi_quality(r.bbox, boxes[name]) > 0.85, name  # one lost row at most


def test_an_object_cut_in_two_by_a_nearer_one_is_one_region():
    bar = ("box", (0.80, 0.0), (0.03, 0.12, 0.03), (20, 160, 20))        # green, lying across
    post = ("cylinder", (0.62, 0.0), (0.05, 0.12), (200, 20, 20))        # red, in front of it
    rgb, depth = render([bar, post])
    regions = regions_from_rgbd(rgb, depth, K, camera_pose())
    assert sorted(r.colour for r in regions) == ["green", "red"]
    green = next(r for r in regions if r.colour == "green")
    red = next(r for r in regions if r.colour == "red")
    # the bar's box spans both sides of the post
    assert green.bbox[0] < red.bbox[0] and green.bbox[0] + green.bbox[2] > red.bbox[0] + red.bbox[2]
    split = regions_from_rgbd(rgb, depth, K, camera_pose(), RgbdParams(merge_extent=0.0))
    assert sum(r.colour == "green" for r in split) == 2


def test_shape_modes(frame):
    rgb, depth, pose = frame
    none = regions_from_rgbd(rgb, depth, K, pose, RgbdParams(shape="none"))
    assert all(r.shape is None and r.kind is not None for r in none)
    classified = regions_from_rgbd(rgb, depth, K, pose, RgbdParams(shape="classifier"))
    labels = {"circle", "square", "rectangle", "triangle", "unknown"}
    assert all(r.shape in labels and 0.0 <= r.shape_confidence <= 1.0 for r in classified)


def test_points_near_the_camera_can_be_ignored():
    post = ("box", (0.36, 0.0), (0.02, 0.02, 0.40), (120, 120, 125))   # a grey post near the lens
    cube = ("box", (0.75, 0.05), (0.045, 0.045, 0.045), (10, 10, 10))
    rgb, depth = render([post, cube])
    assert len(regions_from_rgbd(rgb, depth, K, camera_pose())) == 2
    near = RgbdParams(depth=DepthParams(min_depth=0.6))  # the post is 0.55 m away at most
    assert [r.kind for r in regions_from_rgbd(rgb, depth, K, camera_pose(), near)] == ["cube"]


def test_a_white_object_with_a_shaded_side_is_white():
    cyl = ("cylinder", (0.7, 0.0), (0.05, 0.07), (245, 245, 245))
    rgb, depth = render([cyl])
    ys, xs = np.nonzero(rgb[..., 0] == 245)
    shade = ys > np.percentile(ys, 35)  # the lower two thirds in shade: mid grey
    rgb[ys[shade], xs[shade]] = (150, 150, 150)
    assert [r.colour for r in regions_from_rgbd(rgb, depth, K, camera_pose())] == ["white"]
    plain = RgbdParams(white_share=0.0)
    assert [r.colour for r in regions_from_rgbd(rgb, depth, K, camera_pose(), plain)] == ["grey"]


def test_the_arm_reaching_into_the_head_camera_is_not_an_object():
    """Parts in the air (the robot's own arm) go to ``floating``; the objects stay."""
    from teachbot.robot.sim.scenes import Scene, make_object
    from teachbot.robot.sim.world import SimWorld

    scene = Scene(objects=[make_object("cylinder", "white", (0.60, 0.15), size=(0.045, 0.06)),
                           make_object("disc", "black", (0.7, -0.2), size=(0.06, 0.022))])
    with SimWorld(scene, scene_size=(320, 240)) as world:
        # the arm reaching forward over a point 0.33 m ahead, 0.15 m up (from the IK)
        world.set_joint_targets({"yaw": 0.0, "shoulder": 0.955, "elbow": -1.14,
                                 "wrist": -1.387, "roll": 0.0})
        world.wait(1.5)
        frame = world.frame("scene", depth=True)
    result = analyse_rgbd(frame.rgb, frame.depth, frame.intrinsics, frame.pose)
    assert sorted((r.colour, r.kind) for r in result.regions) == [
        ("black", "disc"), ("white", "cylinder")]
    assert result.floating and sum(int(m.sum()) for m in result.floating) > 300
    keep_all = analyse_rgbd(frame.rgb, frame.depth, frame.intrinsics, frame.pose,
                            RgbdParams(max_float=None))
    assert len(keep_all.regions) > 2


def test_parts_larger_than_any_object_are_furniture():
    board = ("box", (0.9, -0.15), (0.05, 0.25, 0.5), (140, 128, 117))  # its top out of view
    cube = ("box", (0.6, 0.1), (0.045, 0.045, 0.045), (10, 10, 10))
    rgb, depth = render([board, cube])
    result = analyse_rgbd(rgb, depth, K, camera_pose())
    assert [r.kind for r in result.regions] == ["cube"]
    assert len(result.furniture) == 1 and result.furniture[0].sum() > 500
