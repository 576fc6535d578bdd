"""Controller.view: camera snapshots with what perception found, in the
imagined scene, an image scene and the simulator (head and arm cameras)."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from teachbot.agent.controller import Controller
from teachbot.agent.views import ViewObject, draw_objects


def test_imagined_view_follows_the_imagined_base_and_marks_the_referent():
    with Controller.open("sqlite://", scene="demo") as c:
        before = c.view("head")
        assert before.imagined and len(before.objects) == 3
        assert {o.colour for o in before.objects} == {"red", "blue", "yellow"}
        c.respond("point at the blue square")
        after = c.view("head")
        marked = [o for o in after.objects if o.referent]
        assert [o.colour for o in marked] == ["blue"]
        c.imagined_body.advance(0.0, 0.5, 1.0)  # the imagined robot turned left
        turned = c.view("head")
        blue = next(o for o in turned.objects if o.colour == "blue")
        assert blue.box[0] < marked[0].box[0] - 0.1
        assert not np.array_equal(turned.image, after.image)
        assert c.view("arm").objects == ()


def test_image_scene_boxes_lie_on_the_drawn_shapes(tmp_path):
    img = np.full((240, 320, 3), 255, np.uint8)
    cv2.rectangle(img, (40, 60), (120, 140), (0, 0, 255), -1)  # red in BGR
    path = tmp_path / "scene.png"
    cv2.imwrite(str(path), img)
    with Controller.open("sqlite://", scene=str(path)) as c:
        view = c.view("head")
        red = [o for o in view.objects if o.colour == "red"]
        assert len(red) == 1
        x, y, w, h = red[0].box
        assert abs(x * 320 - 40) <= 3 and abs(y * 240 - 60) <= 3
        assert abs((x + w) * 320 - 121) <= 3 and abs((y + h) * 240 - 141) <= 3
        drawn = view.drawn()
        assert drawn.shape == view.image.shape and not np.array_equal(drawn, view.image)
        with pytest.raises(ValueError, match="no arm camera"):
            c.view("arm")
        with pytest.raises(ValueError, match="head, arm"):
            c.view("tail")


def test_draw_objects_paints_the_referent_red_and_leaves_the_frame():
    frame = np.zeros((100, 100, 3), np.uint8)
    out = draw_objects(frame, [ViewObject("r0", "red", "circle", None, None,
                                          (0.2, 0.2, 0.5, 0.5), referent=True)])
    assert frame.max() == 0  # the original is untouched
    assert tuple(out[20, 40]) == (255, 60, 60)  # on the top edge of the box


def test_sim_views_of_both_cameras(sim_controller):
    head = sim_controller.view("head")
    arm = sim_controller.view("arm")
    assert not head.imagined and head.image.std() > 10 and head.objects
    assert all(o.kind for o in head.objects)
    assert arm.image.shape[2] == 3 and arm.image.std() > 1
    assert not np.array_equal(head.image[: arm.height, : arm.width], arm.image[: head.height,
                                                                              : head.width])


@pytest.fixture(scope="module")
def sim_controller():
    with Controller.open("sqlite://", scene="sim", seed=0) as c:
        yield c
