"""The narrow interfaces through which the dialogue sees and acts.

The dialogue never touches cameras, arms or classifiers directly: it asks a
:class:`PerceptionPort` what is in view, a :class:`MotionPort` to point,
fetch, grip, release, track, put and stop, and an :class:`AppearancePort` to
learn or recognise the appearance of an object in view (seed 002: the
hybrid ensemble). The agent layer wires real implementations (camera image,
MuJoCo robot, learned ensemble); :class:`ScriptedScene` implements all three
for tests and scripted demos.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable


@dataclass(frozen=True)
class SeenObject:
    """One object in the robot's view, as the dialogue needs it.

    Attributes
    ----------
    id : str
        Stable within one view (used to point at it again).
    colour, shape : str or None
        Canonical colour and shape names (``"red"``, ``"circle"``) or None if unsure.
    position : (float, float)
        Centre in normalised view coordinates: x in [0, 1] left to right,
        y in [0, 1] top to bottom.
    area : float
        Share of the view the object covers, in [0, 1].
    size : str or None
        ``"small"`` / ``"big"`` when perception can tell.
    features : tuple
        Opaque appearance data for an :class:`AppearancePort` (e.g. the
        :class:`~teachbot.types.Region` index or a feature vector key).
    kind : str or None
        3-D kind when perception can tell ("cube", "mug"); ``shape`` stays the
        2-D outline.
    """

    id: str
    colour: str | None
    shape: str | None
    position: tuple[float, float] = (0.5, 0.5)
    area: float = 0.0
    size: str | None = None
    features: tuple = ()
    kind: str | None = None


@runtime_checkable
class PerceptionPort(Protocol):
    """What the robot sees now."""

    def visible_objects(self) -> list[SeenObject]:
        """The objects in view, in any order."""
        ...


@runtime_checkable
class MotionPort(Protocol):
    """What the robot can do with its arm and wheels. Each returns True on success."""

    def point_at(self, obj: SeenObject) -> bool: ...

    def fetch(self, obj: SeenObject) -> bool: ...

    def grip(self, obj: SeenObject) -> bool: ...

    def release(self) -> bool: ...

    def track(self, obj: SeenObject) -> bool: ...

    def put(self, place: str, obj: SeenObject | None = None) -> bool:
        """Carry ``obj`` (or what the robot holds, when None) to ``place``."""
        ...

    def stop(self) -> None: ...


@runtime_checkable
class AppearancePort(Protocol):
    """Learns and recognises the look of objects in view (seed 002 ensemble)."""

    def learn(self, obj: SeenObject, label: str) -> str | None:
        """Train on ``obj`` as ``label``; return an appearance reference to store, or None."""
        ...

    def recognise(self, obj: SeenObject) -> tuple[str, float] | None:
        """The best label for ``obj`` and its confidence in [0, 1], or None if nothing learned."""
        ...


class NoMotion:
    """A :class:`MotionPort` for a robot without an arm (a still image): every action fails."""

    def point_at(self, obj: SeenObject) -> bool:
        return False

    def fetch(self, obj: SeenObject) -> bool:
        return False

    def grip(self, obj: SeenObject) -> bool:
        return False

    def release(self) -> bool:
        return False

    def track(self, obj: SeenObject) -> bool:
        return False

    def put(self, place: str, obj: SeenObject | None = None) -> bool:
        return False

    def stop(self) -> None:
        return None


class SignatureAppearance:
    """An :class:`AppearancePort` that remembers (colour, shape) signatures per label.

    The simplest honest stand-in for a learned classifier: an object is
    recognised as a label taught on an object of the same colour and shape,
    with confidence = share of that label's examples matching. Used by
    :class:`ScriptedScene` and by the image-backed perception until the
    learned ensemble is wired.
    """

    def __init__(self) -> None:
        self.examples: dict[str, list[tuple[str | None, str | None]]] = {}

    def learn(self, obj: SeenObject, label: str) -> str | None:
        self.examples.setdefault(label, []).append((obj.colour, obj.shape))
        return f"signature:{obj.colour or '-'}/{obj.shape or '-'}"

    def recognise(self, obj: SeenObject) -> tuple[str, float] | None:
        best: tuple[str, float] | None = None
        for label, signatures in self.examples.items():
            hits = sum(1 for s in signatures if s == (obj.colour, obj.shape))
            if hits and (best is None or hits / len(signatures) > best[1]):
                best = (label, hits / len(signatures))
        return best


@dataclass
class ScriptedScene:
    """A scene held in a list, implementing perception, motion and appearance.

    Parameters
    ----------
    objects : sequence of SeenObject
        What is in view; edit :attr:`objects` to change the scene between turns.
    can_move : bool
        When False every motion fails (to test the dialogue's failure replies).

    Attributes
    ----------
    actions : list of tuple
        Every motion asked for, e.g. ``("point_at", "o1")``, for assertions.
    """

    objects: list[SeenObject] = field(default_factory=list)
    can_move: bool = True
    actions: list[tuple[str, str]] = field(default_factory=list)
    appearance: SignatureAppearance = field(default_factory=SignatureAppearance)
    holding: str | None = None

    @classmethod
    def of(
        cls, *specs: tuple[str | None, str | None, float, float], can_move: bool = True
    ) -> ScriptedScene:
        """Build a scene from ``(colour, shape, x, y)`` tuples (ids o1, o2, ...)."""
        return cls(
            objects=[
                SeenObject(id=f"o{i}", colour=c, shape=s, position=(x, y), area=0.05)
                for i, (c, s, x, y) in enumerate(specs, start=1)
            ],
            can_move=can_move,
        )

    def visible_objects(self) -> list[SeenObject]:
        return list(self.objects)

    def _act(self, name: str, target: str) -> bool:
        self.actions.append((name, target))
        return self.can_move

    def point_at(self, obj: SeenObject) -> bool:
        return self._act("point_at", obj.id)

    def fetch(self, obj: SeenObject) -> bool:
        ok = self._act("fetch", obj.id)
        if ok:
            self.holding = obj.id
        return ok

    def grip(self, obj: SeenObject) -> bool:
        ok = self._act("grip", obj.id)
        if ok:
            self.holding = obj.id
        return ok

    def release(self) -> bool:
        ok = self._act("release", self.holding or "")
        if ok:
            self.holding = None
        return ok

    def track(self, obj: SeenObject) -> bool:
        return self._act("track", obj.id)

    def put(self, place: str, obj: SeenObject | None = None) -> bool:
        if obj is None and self.holding is None:
            self.actions.append(("put", place))
            return False  # nothing to put
        if obj is not None:
            self.actions.append(("grip", obj.id))
        ok = self._act("put", place)
        if ok:
            self.holding = None
        return ok

    def stop(self) -> None:
        self.actions.append(("stop", ""))

    def learn(self, obj: SeenObject, label: str) -> str | None:
        return self.appearance.learn(obj, label)

    def recognise(self, obj: SeenObject) -> tuple[str, float] | None:
        return self.appearance.recognise(obj)


def objects_from_specs(specs: Iterable[Sequence]) -> list[SeenObject]:
    """``[(colour, shape, x, y), ...]`` to SeenObjects with ids o1, o2, ... ."""
    return ScriptedScene.of(*[tuple(s) for s in specs]).objects  # type: ignore[arg-type]
