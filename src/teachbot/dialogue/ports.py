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

from collections.abc import Iterable, Mapping, Sequence
from contextlib import AbstractContextManager
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

from teachbot.types import ActionResult, BaseMotion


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
    """What the robot can do with its arm and wheels.

    Each action returns a :class:`~teachbot.types.ActionResult` (truthy iff
    ok; ``cause`` says why not; ``imagined`` when nothing physical moved).
    Legacy implementations returning a bare bool are wrapped by
    :func:`as_result`.
    """

    def point_at(self, obj: SeenObject) -> ActionResult: ...

    def fetch(self, obj: SeenObject) -> ActionResult: ...

    def grip(self, obj: SeenObject) -> ActionResult: ...

    def release(self) -> ActionResult: ...

    def track(self, obj: SeenObject) -> ActionResult: ...

    def put(self, place: str, obj: SeenObject | None = None) -> ActionResult:
        """Carry ``obj`` (or what the robot holds, when None) to ``place``."""
        ...

    def stop(self) -> None: ...

    # Optional: ``drive(motion: BaseMotion) -> ActionResult`` for base motion by
    # command; a port without it cannot drive (the reply says so).


def as_result(value: object, name: str, target: str | None = None) -> ActionResult:
    """An :class:`ActionResult` for whatever a motion port returned.

    A result passes through (its target filled in when missing); a legacy
    bool becomes ok / failed (cause "failed": the port did not say why);
    None (a port that returns nothing) counts as failed with cause "no_result".
    """
    if isinstance(value, ActionResult):
        if value.target is None and target is not None:
            return ActionResult(value.name, value.ok, value.cause, target, value.imagined)
        return value
    if isinstance(value, bool):
        return ActionResult(name, value, None if value else "failed", target)
    return ActionResult(name, False, "no_result", target)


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
    """A :class:`MotionPort` for a robot without an arm (a still image): every
    action fails with cause "no_arm"."""

    def _no(self, name: str, target: str | None) -> ActionResult:
        return ActionResult(name, False, "no_arm", target)

    def point_at(self, obj: SeenObject) -> ActionResult:
        return self._no("point_at", obj.id)

    def fetch(self, obj: SeenObject) -> ActionResult:
        return self._no("fetch", obj.id)

    def grip(self, obj: SeenObject) -> ActionResult:
        return self._no("grip", obj.id)

    def release(self) -> ActionResult:
        return self._no("release", None)

    def track(self, obj: SeenObject) -> ActionResult:
        return self._no("track", obj.id)

    def put(self, place: str, obj: SeenObject | None = None) -> ActionResult:
        return self._no("put", place)

    def drive(self, motion: BaseMotion) -> ActionResult:
        return ActionResult("drive", False, "no_base", motion.direction)

    def stop(self) -> None:
        return None


@runtime_checkable
class Memory(Protocol):
    """What the dialogue needs from the knowledge layer, and nothing more.

    :class:`teachbot.knowledge.store.KnowledgeStore` satisfies it
    structurally (a test checks every name). Return types are the store's
    snapshots (``ConceptInfo``, ``ObjectInfo``, ``PlaceAnswer``), used by
    attribute only.
    """

    def transaction(self) -> AbstractContextManager[Any]: ...

    def last_event_id(self) -> int: ...

    def events_since(self, event_id: int = 0) -> list[tuple[int, str, str]]: ...

    # concepts and words
    def has_concept(self, name: str) -> bool: ...

    def concept(self, name: str) -> Any: ...

    def kind_of(self, name: str) -> str | None: ...

    def concepts(self, *, kind: str | None = None) -> list[str]: ...

    def concept_for_word(self, word: str, language: str) -> str | None: ...

    def word_for(self, concept: str, language: str, *, form: str | None = None) -> str | None: ...

    def learned_words(self) -> list[tuple[str, str, str]]: ...

    def ancestors(self, name: str) -> list[str]: ...

    def is_a(self, name: str, category: str) -> bool: ...

    def kinds_of(self, name: str, *, kinds: Sequence[str] = ...) -> list[str]: ...

    def properties(self, name: str) -> dict[str, list[str]]: ...

    def add_concept(
        self,
        name: str,
        *,
        kind: str = ...,
        parents: Sequence[str] = ...,
        properties: Mapping[str, str | Sequence[str]] | None = ...,
        words: Sequence[tuple[str, str]] = ...,
        speaker: str | None = ...,
        origin: str = ...,
    ) -> bool: ...

    def add_word(self, word: str, language: str, concept: str, **options: Any) -> Any: ...

    # places and objects
    def place_chain(self, name: str) -> list[str]: ...

    def places(self) -> list[tuple[str, str, str | None]]: ...

    def add_place(self, name: str, **options: Any) -> Any: ...

    def objects(self, **slots: Any) -> list[Any]: ...

    def objects_at(self, place: str) -> list[Any]: ...

    def where_is(self, **slots: Any) -> Any: ...

    def record_object(self, type: str, **slots: Any) -> int: ...

    def set_place(self, place: str, **slots: Any) -> int: ...


#: Every name of :class:`Memory` (for the structural check in the tests).
MEMORY_METHODS: tuple[str, ...] = tuple(
    name for name in vars(Memory) if not name.startswith("_") and callable(vars(Memory)[name])
)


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

    def unlearn(self, obj: SeenObject, label: str) -> None:
        """Forget that ``obj``'s look is ``label`` (the user corrected it)."""
        signature = (obj.colour, obj.shape)
        kept = [s for s in self.examples.get(label, []) if s != signature]
        if kept:
            self.examples[label] = kept
        else:
            self.examples.pop(label, None)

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
        When False every motion fails with cause "unreachable" (to test the
        dialogue's failure replies). Successes are ``imagined``: nothing moves.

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
    #: Like the robot's camera appearance: None from :meth:`recognise` means
    #: "unknown", and the dialogue must not guess from colour and shape.
    decides_unknown: bool = False

    @classmethod
    def of(
        cls,
        *specs: tuple[str | None, str | None, float, float]
        | tuple[str | None, str | None, float, float, str | None],
        can_move: bool = True,
        decides_unknown: bool = False,
    ) -> ScriptedScene:
        """Build a scene from ``(colour, shape, x, y)`` or ``(colour, shape, x, y,
        kind)`` tuples (ids o1, o2, ...)."""
        objects = []
        for i, spec in enumerate(specs, start=1):
            if len(spec) not in (4, 5):
                raise ValueError(
                    f"a scene object is (colour, shape, x, y) or (colour, shape, x, y, kind); "
                    f"got {spec!r}"
                )
            c, s, x, y = spec[:4]
            kind = spec[4] if len(spec) == 5 else None  # type: ignore[misc]
            objects.append(
                SeenObject(id=f"o{i}", colour=c, shape=s, position=(x, y), area=0.05, kind=kind)
            )
        return cls(objects=objects, can_move=can_move, decides_unknown=decides_unknown)

    def visible_objects(self) -> list[SeenObject]:
        return list(self.objects)

    def _act(self, name: str, target: str) -> ActionResult:
        # Nothing physical moves here: a success is imagined, and says so.
        self.actions.append((name, target))
        if not self.can_move:
            return ActionResult(name, False, "unreachable", target, imagined=True)
        return ActionResult(name, True, None, target, imagined=True)

    def point_at(self, obj: SeenObject) -> ActionResult:
        return self._act("point_at", obj.id)

    def fetch(self, obj: SeenObject) -> ActionResult:
        # "bring": carried to the user, so not held afterwards.
        return self._act("fetch", obj.id)

    def grip(self, obj: SeenObject) -> ActionResult:
        result = self._act("grip", obj.id)
        if result.ok:
            self.holding = obj.id
        return result

    def release(self) -> ActionResult:
        if self.holding is None:
            self.actions.append(("release", ""))
            return ActionResult("release", False, "not_holding", None, imagined=True)
        result = self._act("release", self.holding)
        if result.ok:
            self.holding = None
        return result

    def track(self, obj: SeenObject) -> ActionResult:
        return self._act("track", obj.id)

    def put(self, place: str, obj: SeenObject | None = None) -> ActionResult:
        if obj is None and self.holding is None:
            self.actions.append(("put", place))
            return ActionResult("put", False, "not_holding", place, imagined=True)
        if obj is not None:
            self.actions.append(("grip", obj.id))
        result = self._act("put", place)
        if result.ok:
            self.holding = None
        return result

    def drive(self, motion: BaseMotion) -> ActionResult:
        return self._act("drive", motion.direction)

    def stop(self) -> None:
        self.actions.append(("stop", ""))

    def learn(self, obj: SeenObject, label: str) -> str | None:
        return self.appearance.learn(obj, label)

    def recognise(self, obj: SeenObject) -> tuple[str, float] | None:
        return self.appearance.recognise(obj)

    def unlearn(self, obj: SeenObject, label: str) -> None:
        self.appearance.unlearn(obj, label)


def objects_from_specs(specs: Iterable[Sequence]) -> list[SeenObject]:
    """``[(colour, shape, x, y), ...]`` to SeenObjects with ids o1, o2, ... ."""
    return ScriptedScene.of(*[tuple(s) for s in specs]).objects  # type: ignore[arg-type]
