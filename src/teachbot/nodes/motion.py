"""The motion node: the arm and base (MotionPort) on the bus.

The scripted demo scene's pretend arm (every success ``imagined``), no arm
for a still image or an empty view, or for ``--scene sim`` the simulator
itself (:class:`teachbot.nodes.sim.SimBody`): this node owns the one MuJoCo
world, and also renders its cameras (``frame``), takes the arm's views for the
learning node (``views``) and tells the ground truth (``truth``).
"""

from __future__ import annotations

import threading
from typing import Any

from teachbot.config import Settings
from teachbot.nodes.base import NodeOptions
from teachbot.nodes.bus import Bus

ACTIONS = ("point_at", "fetch", "grip", "release", "track", "put", "drive", "stop")


def start(bus: Bus, options: NodeOptions, app: Settings, stop: threading.Event) -> Any:
    from teachbot.dialogue.ports import NoMotion

    if options.scene == "sim":
        from teachbot.nodes.sim import SimBody

        seed = app.sim.seed if options.seed is None else int(options.seed)
        body = SimBody(bus, seed, app)
        bus.detail = f"simulator, seed {seed}"
        return body
    if options.scene == "demo":
        from teachbot.agent.controller import demo_scene

        return demo_scene()
    return NoMotion()


def handlers(motion: Any) -> dict:
    from teachbot.nodes.sim import SimBody

    if isinstance(motion, SimBody):
        table = {name: motion.cancellable(getattr(motion.motion, name)) for name in ACTIONS}
        table.update(frame=motion.frame, views=motion.views, pose=motion.pose,
                     truth=motion.truth, status=motion.status, wheels=motion.wheels,
                     advance=motion.advance, arm=motion.arm, gripper=motion.gripper)
        return table
    table = {name: _ignoring_turn(getattr(motion, name)) for name in ACTIONS
             if hasattr(motion, name)}
    table["truth"] = lambda: None  # ground truth exists in the simulator only
    table["status"] = lambda: {"held": getattr(motion, "holding", None), "imagined": True}
    return table


def _ignoring_turn(action: Any) -> Any:
    """An action that takes (and ignores) the dialogue's ``_turn``: nothing to stop here."""

    def run(*args: Any, _turn: int | None = None, **kwargs: Any) -> Any:
        return action(*args, **kwargs)

    return run


def urgent_handlers(motion: Any) -> dict:
    """``motion/urgent/cancel``: stop the skill running now (answered at once, while
    the skill's own request is still running)."""
    from teachbot.nodes.sim import SimBody

    if isinstance(motion, SimBody):
        return {"cancel": motion.cancel}
    # nothing here runs long enough to stop
    return {"cancel": lambda reason="stop", turn=None: False}
