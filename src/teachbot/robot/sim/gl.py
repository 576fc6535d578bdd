"""Pick an offscreen OpenGL backend for MuJoCo before it is imported.

MuJoCo reads ``MUJOCO_GL`` once, when ``mujoco`` is first imported, so the
choice must happen before that import. :func:`import_mujoco` honours a backend
the caller names (from settings) or one already set in the process, and
otherwise takes the first of osmesa, egl whose library is installed.
"""

from __future__ import annotations

import ctypes.util
import os
import sys
from types import ModuleType

BACKENDS: tuple[str, ...] = ("osmesa", "egl")
_LIBRARIES = {"osmesa": "OSMesa", "egl": "EGL", "glfw": "glfw"}


def available_backends() -> list[str]:
    """Offscreen backends whose shared library can be found on this machine."""
    return [b for b in BACKENDS if ctypes.util.find_library(_LIBRARIES[b])]


def import_mujoco(preferred: str | None = None) -> ModuleType:
    """Import ``mujoco`` with a working offscreen GL backend.

    Parameters
    ----------
    preferred : {"osmesa", "egl", "glfw"}, optional
        Backend to use; default: ``MUJOCO_GL`` if the process already set it,
        else the first available of osmesa, egl.

    Raises
    ------
    RuntimeError
        If no backend library is installed, or mujoco was already imported
        with a different backend.
    """
    if "mujoco" in sys.modules:
        current = os.environ.get("MUJOCO_GL")
        if preferred and current and preferred != current:
            raise RuntimeError(
                f"mujoco was already imported with MUJOCO_GL={current!r}; cannot switch to "
                f"{preferred!r} in this process"
            )
        return sys.modules["mujoco"]
    choice = preferred or os.environ.get("MUJOCO_GL")
    if choice is None:
        found = available_backends()
        if not found:
            raise RuntimeError(
                "no offscreen OpenGL backend for MuJoCo: install Debian libosmesa6 "
                "(apt-get install libosmesa6) or an EGL driver (libegl1), or set MUJOCO_GL"
            )
        choice = found[0]
    if choice not in _LIBRARIES:
        raise RuntimeError(f"unknown MuJoCo GL backend {choice!r}; known: {', '.join(_LIBRARIES)}")
    os.environ["MUJOCO_GL"] = choice
    if choice == "osmesa":
        os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
    elif choice == "egl":
        os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    import mujoco

    return mujoco
