"""How the demo story meets the parts: it watches the dialogue's ports and adapts to
their APIs (which grow while the project does).

:class:`Watched` passes every call on a port through and records it, so the
story's referee can tell which object the dialogue really learned,
recognised or moved (a seam, not a stand-in: the real port does the work).
The other functions open the seeded simulated controller, install the
robot's own-view appearance port, read a turn's action and keep a taught
Q-table, each falling back to what the current parts offer.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from teachbot.config import Settings


@dataclass
class Call:
    """One recorded call: ``before`` is the snapshot taken just before it ran
    (e.g. the true segmentation the call's arguments refer to)."""

    port: str
    method: str
    args: tuple
    result: Any
    sim_time: float
    before: Any = None


class Watched:
    """Passes every call to the wrapped port and records it (a seam, not a stand-in).

    ``snapshot()``, when given, is taken before each call and kept with it: the
    robot may move during the call (own views), the referee judges the scene
    the call was made about.
    """

    def __init__(self, inner: Any, port: str, log: list[Call], clock: Callable[[], float],
                 snapshot: Callable[[], Any] | None = None):
        object.__setattr__(self, "_inner", inner)
        object.__setattr__(self, "_port", port)
        object.__setattr__(self, "_log", log)
        object.__setattr__(self, "_clock", clock)
        object.__setattr__(self, "_snapshot", snapshot)

    def __getattr__(self, name: str) -> Any:
        attr = getattr(self._inner, name)
        if name.startswith("_") or not callable(attr):
            return attr

        def call(*args: Any, **kwargs: Any) -> Any:
            before = self._snapshot() if self._snapshot is not None else None
            result = attr(*args, **kwargs)
            self._log.append(Call(self._port, name, args, result, self._clock(), before))
            return result

        return call

    def __setattr__(self, name: str, value: Any) -> None:
        setattr(self._inner, name, value)


# ---------------------------------------------------------------------------
# Adapters to the parts' APIs (they change while the project grows)


def open_sim_controller(seed: int, db_url: str, settings: Settings, size: tuple[int, int]
                        ) -> tuple[Any, Any, str]:
    """A Controller on the seeded sim scene: ``(controller, world, how)``."""
    from teachbot.agent.controller import Controller

    controller = Controller.open(db_url, scene="sim", seed=seed,
                                 gl_backend=settings.sim.gl_backend or None, settings=settings)
    return controller, controller.motion.world, "Controller.open(scene='sim', seed, settings)"


def watch_ports(controller: Any, log: list[Call], clock: Callable[[], float],
                snapshots: dict[str, Callable[[], Any]] | None = None) -> str:
    """Record the dialogue's calls on its appearance and motion ports
    (with ``snapshots[port]()`` taken before each call of that port)."""
    dialogue = getattr(controller, "dialogue", None)
    done = []
    for port in ("appearance", "motion"):
        holder = dialogue if dialogue is not None and hasattr(dialogue, port) else None
        if holder is None or getattr(holder, port) is None:
            continue
        snap = (snapshots or {}).get(port)
        setattr(holder, port, Watched(getattr(holder, port), port, log, clock, snap))
        done.append(port)
    return "+".join(done) or "none"


def turn_action(turn: Any, calls: list[Call], motion: Any) -> dict | None:
    """The turn's action ``{name, target, ok, cause}``: the dialogue's own when it
    reports one, else the motion port's last call and outcome."""
    data = turn.to_dict()
    if isinstance(data.get("action"), dict):
        return data["action"]
    moves = [c for c in calls if c.port == "motion" and c.method not in ("stop",)]
    if not moves:
        return None
    last = moves[-1]
    result = last.result
    if hasattr(result, "to_dict") and hasattr(result, "ok"):
        return {**result.to_dict(), "name": getattr(result, "name", last.method)}
    cause = None
    outcomes = getattr(motion, "outcomes", None)
    if outcomes:
        cause = outcomes[-1].get("failure_cause")
    target = getattr(last.args[0], "colour", None) if last.args else None
    return {"name": last.method, "target": target, "ok": bool(result), "cause": cause}


def use_camera_appearance(controller: Any, world: Any, db_url: str, n_views: int | None
                        ) -> str:
    """The robot learns from its own arm-camera views (CameraAppearance) when that
    port exists; the controller's own appearance port is kept when it is one."""
    try:
        from teachbot.agent.appearance import CameraAppearance, RecognitionParams
        from teachbot.agent.recognition import ViewParams
    except ImportError:
        return "head-camera region (no CameraAppearance)"
    dialogue = controller.dialogue
    if isinstance(getattr(dialogue, "appearance", None), CameraAppearance):
        return "CameraAppearance (the controller's)"
    from teachbot.knowledge.appearance import appearance_path

    store = controller.store

    def colours_of(label: str) -> set[str | None]:
        return {o.colour for o in store.objects(type=label, include_subtypes=False)}

    views = ViewParams() if n_views is None else ViewParams(n_views=n_views)
    port = CameraAppearance(controller.perception, colours_of=colours_of,
                            path=appearance_path(db_url), robot=world,
                            params=RecognitionParams(views=views))
    dialogue.appearance = controller.appearance = port
    return "CameraAppearance (installed by the story)"


def views_taken(controller: Any) -> dict:
    """How many own views the appearance port took at its last look."""
    port = controller.dialogue.appearance
    port = getattr(port, "_inner", port)
    views = getattr(port, "last_views", None)
    if views is None:
        return {"how": f"one view ({type(port).__name__} takes no views of its own)",
                "views": 1}
    return {"how": type(port).__name__, "views": len(views.rois), "frames": views.frames,
            "ok": bool(views.ok), "cause": views.cause}


def keep_track_policy(controller: Any, learner: Any) -> str:
    """Keep the person-taught Q-table in the memory, and hand it to the tracking
    skill when the motion port takes one."""
    where = []
    store = controller.store
    if hasattr(store, "save_policy"):
        store.save_policy("tracking", learner.to_table(), {"taught_by": "story person"})
        where.append("saved in the memory as 'tracking'")
    motion = getattr(controller.dialogue, "motion", None)
    motion = getattr(motion, "_inner", motion)
    if hasattr(motion, "set_track_policy"):
        motion.set_track_policy(learner)
        where.append("used by the tracking skill")
    else:
        where.append("the tracking skill acts with its own default table")
    return "; ".join(where)


def turn_truth(controller: Any) -> dict | None:
    """The controller's ground truth after a turn (what was held or moved), when it
    reports one; for the report only."""
    truth = getattr(controller, "truth", None)
    if not callable(truth):
        return None
    data = truth()
    if not isinstance(data, dict):
        return None
    return {k: data[k] for k in ("held", "moved") if k in data}
