"""The settings' ``[views]`` clearance is the one the view-taking planner uses
when the chat's robot is taught by its camera (issue 10 §1), in the real
simulator (MuJoCo): a clearance wider than the table's gaps makes every
viewpoint "crowded", the default one takes the views."""

from __future__ import annotations

import os
from pathlib import Path

from teachbot.agent.appearance import CameraAppearance
from teachbot.agent.controller import Controller
from teachbot.config import load_settings

os.environ.setdefault("MUJOCO_GL", "osmesa")
os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")


def _views_of_the_cube(settings) -> tuple[float, object]:
    with Controller.open("sqlite://", scene="sim", seed=0, settings=settings) as c:
        port = c.appearance
        assert isinstance(port, CameraAppearance) and port.robot is c.motion.world
        cube = next(o for o in c.perception.visible_objects() if o.kind == "cube")
        port.views_of(cube)
        return port.params.clearance.clearance, port.last_views


def test_a_toml_file_and_a_variable_set_the_clearance_of_the_views(tmp_path: Path):
    f = tmp_path / "s.toml"
    f.write_text("[views]\nclearance = 0.3\n", encoding="utf-8")
    clearance, views = _views_of_the_cube(load_settings(f, environ={}))
    assert clearance == 0.3
    # no viewpoint keeps 30 cm from every neighbour on seed 0's table
    assert not views.ok and views.cause == "crowded" and views.frames == 0

    # the variable wins over the file: back to 4 cm, and the views are taken
    clearance, views = _views_of_the_cube(
        load_settings(f, environ={"TEACHBOT_VIEWS_CLEARANCE": "0.04"}))
    assert clearance == 0.04
    assert views.ok and len(views.rois) >= 4, (views.cause, views.frames)
