"""Learning objects from the robot's own camera, in the MuJoCo simulator.

Ground truth (object poses, segmentation) only checks what the robot did;
the robot's own code never reads it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from teachbot.agent.appearance import CameraAppearance, RecognitionParams
from teachbot.agent.recognition import ViewParams, locate, object_mask
from teachbot.agent.skills.views import take_views
from teachbot.dialogue.ports import SeenObject
from teachbot.learning.shape3d import DepthRoi, shape3d_features
from teachbot.robot.base import CameraIntrinsics, Frame
from teachbot.robot.sim.scenes import Scene, make_object
from teachbot.robot.sim.world import SimWorld
from teachbot.types import Region, RoiPic

#: Two taught objects of one colour and different kinds, an untaught one of the
#: same colour, another of another colour.
OBJECTS = (("A", "cube", "red", 0.50, 0.20), ("B", "mug", "red", 0.52, -0.10),
           ("U1", "box", "red", 0.44, 0.05 - 0.30), ("U2", "sphere", "blue", 0.46, 0.42))


@pytest.fixture(scope="module")
def world():
    rng = np.random.default_rng(3)
    scene = Scene(objects=[make_object(k, c, (x, y), yaw=float(rng.uniform(-1, 1)), rng=rng,
                                       name=n) for n, k, c, x, y in OBJECTS])
    with SimWorld(scene) as w:
        yield w


def pointed(world: SimWorld, name: str) -> SeenObject:
    """The person's pointing: the object's centre pixel in the head camera (ground truth)."""
    mask = world.truth.segmentation("scene")[name]
    ys, xs = np.nonzero(mask)
    k = world.intrinsics("scene")
    colour = world.scene.get(name).colour
    return SeenObject(id=name, colour=colour, shape=None,
                      position=(xs.mean() / k.width, ys.mean() / k.height))


def test_views_cut_out_the_object_and_the_robot_comes_back(world):
    start_pose = np.array(world.base_pose())
    start = {n: world.truth.object_position(n).copy() for n, *_ in OBJECTS}
    centre = locate(world, pointed(world, "B"))
    assert np.linalg.norm(centre[:2] - start["B"][:2]) < 0.03
    views = take_views(world, centre)
    assert views.ok and len(views.rois) >= 6 and views.cause is None
    assert np.linalg.norm(views.centre[:2] - start["B"][:2]) < 0.015
    for roi in views.rois:
        assert roi.image.shape[:2] == roi.mask.shape and roi.mask.mean() > 0.3
    # each view carries the object's depth points: its 3-D height is the mug's
    height = world.scene.get("B").height
    for roi in views.rois:
        assert isinstance(roi, DepthRoi) and roi.points.shape[1] == 3
        assert math.exp(shape3d_features(roi)[0]) == pytest.approx(height, abs=0.005)
    # the mask in one more arm view matches the simulator's segmentation
    from teachbot.agent.recognition import _approach, _go_back, _move_joints, _to_base, view_pose

    move = _approach(world, views.centre, ViewParams())
    q = view_pose(world, _to_base(world, views.centre), math.radians(-70), 0.2)
    _move_joints(world, q, 0.6)
    world.wait(0.3)
    mask = object_mask(world.frame("arm"), near=views.centre)
    truth = world.truth.segmentation("arm")["B"]
    assert (mask & truth).sum() / (mask | truth).sum() >= 0.9
    _move_joints(world, world.rest_pose, 0.8)
    _go_back(world, move, ViewParams())
    # it drove back and touched nothing
    pose = np.array(world.base_pose())
    assert np.linalg.norm(pose[:2] - start_pose[:2]) < 0.01
    assert abs(math.remainder(pose[2] - start_pose[2], 2 * math.pi)) < 0.02
    for name, p in start.items():
        assert np.linalg.norm(world.truth.object_position(name)[:2] - p[:2]) < 0.01


def test_taught_objects_told_apart_and_untaught_unknown(world, tmp_path):
    path = tmp_path / "teachbot.db.appearance.npz"
    app = CameraAppearance(robot=world, path=path)
    assert app.recognise(pointed(world, "A")) is None  # nothing taught yet
    ref = app.learn(pointed(world, "A"), "cube")
    assert ref is not None and ref.startswith("camera:cube:") and path.is_file()
    one = app.recognise(pointed(world, "A"))
    assert one is not None and one[0] == "cube" and 0.5 <= one[1] <= 1.0
    assert app.recognise(pointed(world, "B")) is None  # one label: a memory, not "all cube"
    assert app.learn(pointed(world, "B"), "mug") is not None
    assert app.labels == ["cube", "mug"]
    world.drive(0.0, 0.5)  # the robot has moved: new views
    world.wait(0.15)
    world.stop()
    assert app.recognise(pointed(world, "A"))[0] == "cube"
    assert app.recognise(pointed(world, "B"))[0] == "mug"
    assert app.recognise(pointed(world, "U1")) is None
    assert app.recognise(pointed(world, "U2")) is None
    # the memory is in the file: a new port recognises without being taught again
    again = CameraAppearance(robot=world, path=path)
    assert again.labels == ["cube", "mug"]
    assert again.recognise(pointed(world, "B"))[0] == "mug"


def test_without_a_robot_the_perception_view_is_learnt():
    rng = np.random.default_rng(0)

    class Perception:
        def __init__(self) -> None:
            self.regions: list[Region] = []

    def region(colour):
        img = np.zeros((30, 30, 3), np.uint8)
        img[5:25, 5:25] = colour
        noise = rng.integers(0, 20, img.shape, dtype=np.uint8)
        mask = np.zeros((30, 30), bool)
        mask[5:25, 5:25] = True
        return Region(bbox=(0, 0, 30, 30), centroid=(15.0, 15.0), area=400.0,
                      contour=np.zeros((0, 2), np.int32), holes=[], colour="red",
                      colour_confidence=1.0, roi=RoiPic(img + noise, mask))

    perception = Perception()
    app = CameraAppearance(perception, params=RecognitionParams(colour_prior=1.0))
    obj = SeenObject(id="r0", colour="red", shape="square", features=(0,))
    assert app.learn(obj, "block") is None  # no view of it: nothing learnt
    for _ in range(4):
        perception.regions = [region((200, 20, 20))]
        assert app.learn(obj, "block") is not None
    perception.regions = [region((200, 20, 20))]
    assert app.recognise(obj)[0] == "block"
    perception.regions = [region((20, 20, 200))]
    blue = SeenObject(id="r0", colour="blue", shape="square", features=(0,),
                      position=(0.3, 0.3))
    assert app.recognise(blue) is None


def _frame(depth: np.ndarray) -> Frame:
    h, w = depth.shape
    k = CameraIntrinsics(fx=100.0, fy=100.0, cx=w / 2, cy=h / 2, width=w, height=h)
    pose = np.eye(4)
    pose[:3, :3] = np.diag([1.0, -1.0, -1.0])  # looking straight down from 1 m
    pose[2, 3] = 1.0
    return Frame("arm", np.zeros((h, w, 3), np.uint8), depth.astype(np.float32), k, pose, 0.0)


def test_object_mask_keeps_the_blob_at_the_pixel():
    depth = np.ones((60, 80))
    depth[10:20, 10:20] = 0.95  # 5 cm high
    depth[40:50, 50:70] = 0.9
    frame = _frame(depth)
    params = ViewParams(min_pixels=20)
    near = object_mask(frame, pixel=(12, 12), params=params)
    assert near.sum() == 100 and near[15, 15]
    far = object_mask(frame, pixel=(60, 45), params=params)
    assert far.sum() == 200 and far[45, 60]
    assert object_mask(_frame(np.ones((60, 80))), pixel=(10, 10), params=params) is None
    with pytest.raises(ValueError, match="no depth"):
        object_mask(Frame("arm", frame.rgb, None, frame.intrinsics, frame.pose, 0.0))


def test_bad_parameters_are_refused():
    with pytest.raises(ValueError, match="n_views"):
        ViewParams(n_views=0)
    with pytest.raises(ValueError, match="elevations_deg"):
        ViewParams(elevations_deg=(10.0,))
    with pytest.raises(ValueError, match="distances"):
        ViewParams(distances=(2.0,))
    with pytest.raises(ValueError, match="colour_prior"):
        RecognitionParams(colour_prior=2.0)


def test_drop_in_for_the_controller(tmp_path):
    from teachbot.agent.appearance import camera_appearance_for
    from teachbot.knowledge.store import KnowledgeStore

    store = KnowledgeStore(f"sqlite:///{tmp_path / 'kb.db'}")
    try:
        app = camera_appearance_for(object(), store, f"sqlite:///{tmp_path / 'kb.db'}")
        assert app.memory is not None and str(app.memory.path).endswith("kb.db.appearance.npz")
        assert app.colours_of("cup") == set()
        memory_only = camera_appearance_for(object(), store, "sqlite://")
        assert memory_only.memory is None and memory_only.recognise(
            SeenObject(id="x", colour="red", shape=None)) is None
    finally:
        store.close()


def _depth_views(height: float, n: int, seed: int) -> list[DepthRoi]:
    """Views of one flat-topped object that look alike in the image; depth gives its height."""
    rng = np.random.default_rng(seed)
    mask = np.zeros((30, 30), bool)
    mask[5:25, 5:25] = True
    out = []
    for _ in range(n):
        r = 0.025 * np.sqrt(rng.uniform(0, 1, 400))
        a = rng.uniform(0, 2 * np.pi, 400)
        pts = np.stack([r * np.cos(a), r * np.sin(a), np.full(400, height)], axis=1)
        img = np.zeros((30, 30, 3), np.uint8)
        img[5:25, 5:25] = (200, 30, 30)
        img += rng.integers(0, 8, img.shape, dtype=np.uint8)
        out.append(DepthRoi(img, mask, points=pts + rng.normal(0, 0.0005, pts.shape)))
    return out


def test_the_3d_shape_refuses_a_lookalike_and_a_view_without_depth_is_judged_without_it():
    app = CameraAppearance()
    assert app.learn_views(_depth_views(0.03, 6, 0), "block", colour="red") == "camera:block:6"
    assert app.recognise_views(_depth_views(0.03, 3, 1), colour="red")[0] == "block"
    # same colour, same outline, twice as tall: not the taught block
    assert app.recognise_views(_depth_views(0.06, 3, 2), colour="red") is None
    # the perception's region (no depth points) is judged on colour and outline alone
    flat = [RoiPic(v.image, v.mask) for v in _depth_views(0.03, 3, 3)]
    assert app.recognise_views(flat, colour="red")[0] == "block"
    assert app.recognise_views([], colour="red") is None
