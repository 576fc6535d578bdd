"""Choosing MuJoCo's offscreen GL backend."""

from __future__ import annotations

import os

import pytest

from teachbot.robot.sim.gl import available_backends, import_mujoco


def test_a_backend_is_available_and_mujoco_imports_with_it():
    assert available_backends(), "install libosmesa6 or libegl1"
    mj = import_mujoco()
    assert os.environ["MUJOCO_GL"] in ("osmesa", "egl", "glfw")
    renderer = mj.Renderer(mj.MjModel.from_xml_string("<mujoco/>"), 8, 8)
    assert renderer.render().shape == (8, 8, 3)
    renderer.close()


def test_switching_backend_after_import_is_a_clear_error():
    import_mujoco()
    other = "egl" if os.environ["MUJOCO_GL"] != "egl" else "osmesa"
    with pytest.raises(RuntimeError, match="already imported"):
        import_mujoco(other)
