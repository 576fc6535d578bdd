"""The Controller: wires the dialogue to the knowledge store, the language
layer and a perception (and motion) port.

Everything above the agent layer (the CLI, a web UI) talks to a
:class:`Controller` only. Perception ports provided here:

* :class:`RegionPerception` -- objects found in an RGB image by the vision
  pipeline (:func:`teachbot.vision.segment.extract_regions`, colour first, then
  the neuro-Zernike shape classifier of :func:`teachbot.vision.shape.label_shapes`).
  A still image cannot be acted on, so motion is :class:`~teachbot.dialogue.ports.NoMotion`.
* :func:`demo_scene` -- a small scripted scene (red ball-like circle, blue
  square, yellow triangle) for trying the dialogue without a camera.
* ``"sim"`` -- the head camera of the MuJoCo simulation, read through the same
  region pipeline; fetch, grip and put run the find-approach-grip skill
  (:class:`SimMotion`), find points the arm at the object and track follows it
  with the arm camera (:mod:`teachbot.agent.skills`).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from teachbot.dialogue.manager import DialogueManager, Turn
from teachbot.dialogue.ports import (
    AppearancePort,
    MotionPort,
    NoMotion,
    PerceptionPort,
    ScriptedScene,
    SeenObject,
    SignatureAppearance,
)
from teachbot.knowledge.store import KnowledgeStore
from teachbot.types import Region

#: Shape labels the dialogue knows (the vision classifier may also say "unknown").
KNOWN_SHAPES = frozenset({"circle", "square", "rectangle", "triangle"})
#: Colour names of the vision layer the vocabulary does not use as they are.
_COLOUR_ALIASES = {"purple": "magenta", "violet": "magenta", "pink": "magenta"}


def seen_objects_from_regions(
    regions: list[Region],
    frame_shape: tuple[int, ...],
    *,
    small_below: float = 0.01,
    big_above: float = 0.08,
) -> list[SeenObject]:
    """Turn vision :class:`~teachbot.types.Region` s into dialogue :class:`SeenObject` s.

    Parameters
    ----------
    regions : list of Region
        As returned by :func:`teachbot.vision.segment.extract_regions`.
    frame_shape : tuple
        ``(height, width, ...)`` of the frame the regions came from.
    small_below, big_above : float
        Area fractions under / over which an object is called "small" / "big".
    """
    if len(frame_shape) < 2 or frame_shape[0] <= 0 or frame_shape[1] <= 0:
        raise ValueError(f"frame_shape must be (height, width, ...) > 0, got {frame_shape!r}")
    height, width = int(frame_shape[0]), int(frame_shape[1])
    seen = []
    for index, region in enumerate(regions):
        cx, cy = region.centroid
        share = float(region.area) / float(width * height)
        shape = region.shape if region.shape in KNOWN_SHAPES else None
        colour = _COLOUR_ALIASES.get(region.colour, region.colour)
        if colour in ("unknown", "", None):
            colour = None
        seen.append(
            SeenObject(
                id=f"r{index}",
                colour=colour,
                shape=shape,
                position=(float(cx) / width, float(cy) / height),
                area=share,
                size="small" if share < small_below else "big" if share > big_above else None,
                features=(index,),
            )
        )
    return seen


class RegionPerception:
    """A :class:`PerceptionPort` over frames from any source, through the vision pipeline.

    Parameters
    ----------
    frame_source : callable
        Returns the current RGB uint8 frame ``(H, W, 3)``.
    min_area_fraction : float
        Smallest object as a share of the frame (see ``extract_regions``).
    static : bool
        True when the frame never changes (an image file): regions are
        computed once and cached.
    """

    def __init__(
        self,
        frame_source: Callable[[], np.ndarray],
        *,
        min_area_fraction: float = 0.0005,
        static: bool = False,
        frame_key: Callable[[], object] | None = None,
    ) -> None:
        self.frame_source = frame_source
        self.min_area_fraction = float(min_area_fraction)
        self.static = static
        self.frame_key = frame_key
        self._key: object = None
        self._cache: list[SeenObject] | None = None
        self.regions: list[Region] = []
        self.shape_error: str | None = None

    @classmethod
    def from_image(
        cls, path: str | Path, *, min_area_fraction: float = 0.0005, max_side: int = 640
    ) -> RegionPerception:
        """Perception of one still image file (RGB after reading)."""
        from teachbot.vision.image import read_image

        image = read_image(path, max_side=max_side)
        return cls(lambda: image, min_area_fraction=min_area_fraction, static=True)

    def visible_objects(self) -> list[SeenObject]:
        if self._cache is not None and (
            self.static or (self.frame_key is not None and self.frame_key() == self._key)
        ):
            return list(self._cache)
        if self.frame_key is not None:
            self._key = self.frame_key()
        from teachbot.vision.segment import extract_regions
        from teachbot.vision.shape import label_shapes

        frame = self.frame_source()
        regions = extract_regions(frame, min_area_fraction=self.min_area_fraction)
        try:
            label_shapes(regions)
            self.shape_error = None
        except (OSError, ValueError) as exc:
            # No trained shape model here: colours and positions still work.
            self.shape_error = str(exc)
        self.regions = regions
        objects = seen_objects_from_regions(regions, frame.shape)
        if self.static or self.frame_key is not None:
            self._cache = objects
        return list(objects)


class EnsembleAppearance:
    """An :class:`AppearancePort` over seed 002's hybrid ensemble, for region perception.

    Learning adds the object's RoiPic (the region the perception port found)
    to :class:`teachbot.learning.ensemble.HybridEnsemble` and retrains; the
    ensemble is saved beside the database (:mod:`teachbot.knowledge.appearance`)
    so it survives restarts. Recognition asks the ensemble; because an ensemble
    that knows one object answers that object for everything, its answer is
    kept only when the object's colour is one this label was seen with
    (``colours_of``, from the knowledge store).

    Parameters
    ----------
    perception : RegionPerception
        The port whose last regions the objects' ``features`` index.
    colours_of : callable
        ``label -> set of colours`` remembered for that label.
    path : path, optional
        Appearance file to load from and save to; None keeps it in memory.
    """

    def __init__(
        self,
        perception: RegionPerception,
        *,
        colours_of: Callable[[str], set[str | None]],
        path: Path | None = None,
    ) -> None:
        from teachbot.learning.ensemble import HybridEnsemble

        self.perception = perception
        self.colours_of = colours_of
        self.path = path
        self.fallback = SignatureAppearance()
        self.load_error: str | None = None
        # (regions list identity, object id) -> answer; a turn asks about the same
        # objects several times, a new frame or a lesson clears it.
        self._cache: dict[tuple[int, str], tuple[str, float] | None] = {}
        # The file is owned by knowledge.appearance.AppearanceMemory (load or new,
        # every lesson saved atomically); without a file the ensemble lives in memory.
        self.memory: Any = None
        self.ensemble = HybridEnsemble()
        if path is not None:
            from teachbot.knowledge.appearance import AppearanceMemory

            try:
                self.memory = AppearanceMemory(path)
                self.ensemble = self.memory.ensemble
            except ValueError as exc:  # a damaged file: keep it, learn in memory only
                self.load_error = str(exc)

    def _roi(self, obj: SeenObject):
        if not obj.features:
            return None
        index = obj.features[0]
        regions = self.perception.regions
        return regions[index].roi if isinstance(index, int) and 0 <= index < len(regions) else None

    def learn(self, obj: SeenObject, label: str) -> str | None:
        self.fallback.learn(obj, label)
        self._cache.clear()
        roi = self._roi(obj)
        if roi is None:
            return None
        if self.memory is not None:
            self.memory.learn(roi, label)
        else:
            self.ensemble.add_object([roi], label)
        return f"ensemble:{label}:{int((self.ensemble.labels == label).sum())}"

    def recognise(self, obj: SeenObject) -> tuple[str, float] | None:
        key = (id(self.perception.regions), obj.id)
        if key not in self._cache:
            self._cache = {k: v for k, v in self._cache.items() if k[0] == key[0]}
            self._cache[key] = self._recognise(obj)
        return self._cache[key]

    def _recognise(self, obj: SeenObject) -> tuple[str, float] | None:
        roi = self._roi(obj)
        if roi is None or self.ensemble.labels.size == 0:
            return self.fallback.recognise(obj)
        label, confidence = self.ensemble.classify(roi)
        if label == "unknown":
            return None
        colours = self.colours_of(label)
        if colours and obj.colour not in colours:
            return None
        return label, confidence


def demo_scene() -> ScriptedScene:
    """Three objects on a table, for trying the dialogue without a camera."""
    return ScriptedScene.of(
        ("red", "circle", 0.2, 0.55),
        ("blue", "square", 0.5, 0.5),
        ("yellow", "triangle", 0.8, 0.6),
    )


def sim_perception(
    *, gl_backend: str | None = None, seed: int = 0, size: tuple[int, int] = (320, 240)
) -> tuple[RegionPerception, Any]:
    """Perception of the MuJoCo simulation's head camera (a random everyday scene).

    Returns the perception port and the :class:`teachbot.robot.sim.world.SimWorld`
    (close it when done).

    Raises
    ------
    ValueError
        If the simulator is not installed or cannot render here.
    """
    try:
        from teachbot.robot.sim.scenes import random_scene
        from teachbot.robot.sim.world import SimWorld
    except ImportError as exc:
        raise ValueError(f"simulation scene not available: {exc}") from exc
    try:
        world = SimWorld(random_scene(seed), scene_size=size, gl_backend=gl_backend)
    except Exception as exc:  # MuJoCo / OpenGL set-up failures come in many types
        raise ValueError(f"simulation scene could not start: {type(exc).__name__}: {exc}") from exc
    # One frame per simulated instant: a turn asks several times.
    perception = RegionPerception(
        lambda: world.frame("scene", depth=False).rgb, frame_key=lambda: world.time
    )
    return perception, world


#: Shape seen -> the grip skill's object word (its shape preference is soft;
#: the skill finds the target by colour first).
_KIND_FOR_SHAPE = {"circle": "ball", "square": "cube", "rectangle": "box", "triangle": "prism"}


class SimMotion:
    """A :class:`MotionPort` on the simulated robot through the find-approach-grip
    skill (:func:`teachbot.agent.grip.find_approach_grip`).

    fetch = "bring" (to the user), grip = "grip", put = carry the held object to
    a placement point the simulator knows (table, tray, user), point_at and
    track run :func:`teachbot.agent.skills.point_at` and
    :func:`teachbot.agent.skills.track`. ``outcomes`` keeps each skill run's report.
    """

    def __init__(
        self, world: Any, *, places: dict[str, tuple[float, float, float]] | None = None
    ) -> None:
        from teachbot.robot.sim.scenes import PLACES

        self.world = world
        self.places = dict(PLACES if places is None else places)
        self.holding: SeenObject | None = None
        self.outcomes: list[dict] = []

    def _run(self, verb: str, obj: SeenObject, place: str | None = None) -> bool:
        from teachbot.agent.grip import GripTask, find_approach_grip

        if obj.colour is None:
            return False
        task = GripTask(
            verb=verb,
            colour=obj.colour,
            kind=_KIND_FOR_SHAPE.get(obj.shape or "", "block"),
            place=place,
        )
        outcome = find_approach_grip(self.world, task, places=self.places)
        self.outcomes.append(outcome.to_dict())
        return bool(outcome.success)

    def point_at(self, obj: SeenObject) -> bool:
        """Point the arm at ``obj`` (:func:`teachbot.agent.skills.point_at`), hold it
        a second, then lower the arm out of the head camera's view (a raised arm
        hides objects the next question may be about)."""
        from teachbot.agent.grip import GripTask
        from teachbot.agent.skills import PointParams, point_at

        if obj.colour is None:
            return False
        kind = _KIND_FOR_SHAPE.get(obj.shape or "", "block")
        task = GripTask(verb="grip", colour=obj.colour, kind=kind)
        outcome = point_at(self.world, task, params=PointParams(rest_after=True))
        self.outcomes.append(outcome.to_dict())
        return bool(outcome.success)

    def track(self, obj: SeenObject) -> bool:
        """Follow ``obj`` with the arm camera for a few seconds
        (:func:`teachbot.agent.skills.track`), then stow the arm."""
        from teachbot.agent.grip import GripTask
        from teachbot.agent.skills import DEFAULT_TRACK_SECONDS, track

        if obj.colour is None:
            return False
        kind = _KIND_FOR_SHAPE.get(obj.shape or "", "block")
        task = GripTask(verb="grip", colour=obj.colour, kind=kind)
        outcome = track(self.world, task, seconds=DEFAULT_TRACK_SECONDS)
        self.outcomes.append(outcome.to_dict())
        return bool(outcome.success)

    def fetch(self, obj: SeenObject) -> bool:
        ok = self._run("bring", obj, "user")
        self.holding = None
        return ok

    def grip(self, obj: SeenObject) -> bool:
        ok = self._run("grip", obj)
        self.holding = obj if ok else None
        return ok

    def put(self, place: str, obj: SeenObject | None = None) -> bool:
        target = obj or self.holding
        if target is None or place not in self.places:
            return False
        ok = self._run("put", target, place)
        self.holding = None
        return ok

    def release(self) -> bool:
        self.world.set_gripper(self.world.geometry.max_opening)
        self.world.wait(0.5)
        self.holding = None
        return True

    def stop(self) -> None:
        self.world.stop()


def _ensemble_for(
    perception: RegionPerception, store: KnowledgeStore, db_url: str
) -> AppearancePort:
    """The learned-appearance port for region perception, saved beside a SQLite file."""
    path: Path | None
    try:
        from teachbot.knowledge.appearance import appearance_path

        path = appearance_path(db_url)
    except (ImportError, ValueError):  # memory or server database: keep it in memory
        path = None

    def colours_of(label: str) -> set[str | None]:
        return {o.colour for o in store.objects(type=label, include_subtypes=False)}

    try:
        return EnsembleAppearance(perception, colours_of=colours_of, path=path)
    except ImportError:  # learning layer missing: colour + shape memory only
        return SignatureAppearance()


class Controller:
    """The robot's mind as the interfaces see it: one method, :meth:`respond`.

    Parameters
    ----------
    store : KnowledgeStore
    perception : PerceptionPort
    motion : MotionPort, optional
    appearance : AppearancePort, optional
        Default: a :class:`SignatureAppearance` (colour + shape memory).
    language : {"en", "ar"}
        Reply language for utterances without letters.
    speaker : str, optional
        The person talking (stored with what they teach).
    clock, timeout_s
        Passed to :class:`~teachbot.dialogue.manager.DialogueManager`.
    """

    def __init__(
        self,
        store: KnowledgeStore,
        perception: PerceptionPort,
        *,
        motion: MotionPort | None = None,
        appearance: AppearancePort | None = None,
        language: str = "en",
        speaker: str | None = None,
        clock: Callable[[], float] | None = None,
        timeout_s: float = 60.0,
    ) -> None:
        from teachbot.language import Lexicon, parse

        self.store = store
        self.perception = perception
        self.motion = motion if motion is not None else NoMotion()
        self.appearance = appearance if appearance is not None else SignatureAppearance()
        self._closers: list[Callable[[], None]] = []
        options: dict[str, Any] = {"timeout_s": timeout_s}
        if clock is not None:
            options["clock"] = clock
        self.dialogue = DialogueManager(
            store,
            perception,
            motion=self.motion,
            appearance=self.appearance,
            parse=parse,
            lexicon=None,
            language=language,
            speaker=speaker,
            **options,
        )
        if self.dialogue.lexicon is None:  # pragma: no cover - language layer always has Lexicon
            self.dialogue.lexicon = Lexicon()

    @classmethod
    def open(
        cls,
        db_url: str,
        *,
        scene: str | None = None,
        language: str = "en",
        speaker: str | None = None,
        min_area_fraction: float = 0.0005,
        gl_backend: str | None = None,
        timeout_s: float = 60.0,
    ) -> Controller:
        """Open the memory at ``db_url`` and a scene.

        Parameters
        ----------
        scene : str, optional
            ``None`` (nothing in view), ``"demo"`` (:func:`demo_scene`),
            ``"sim"`` (the simulation's head camera) or the path of an image.

        Raises
        ------
        ValueError
            For a scene that is not one of these or an image that cannot be read.
        """
        store = KnowledgeStore(db_url)
        closers: list[Callable[[], None]] = [store.close]
        motion: MotionPort | None = None
        appearance: AppearancePort | None = None
        perception: PerceptionPort
        if scene is None or scene == "none":
            perception = ScriptedScene()
        elif scene == "demo":
            demo = demo_scene()
            perception, motion, appearance = demo, demo, demo
        elif scene == "sim":
            perception, world = sim_perception(gl_backend=gl_backend)
            closers.append(world.close)
            motion = SimMotion(world)
            appearance = _ensemble_for(perception, store, db_url)
        else:
            path = Path(scene)
            if not path.is_file():
                store.close()
                raise ValueError(
                    f"--scene must be an image file, 'demo', 'sim' or 'none'; got {scene!r} "
                    "(no such file)"
                )
            perception = RegionPerception.from_image(path, min_area_fraction=min_area_fraction)
            appearance = _ensemble_for(perception, store, db_url)
        controller = cls(
            store,
            perception,
            motion=motion,
            appearance=appearance,
            language=language,
            speaker=speaker,
            timeout_s=timeout_s,
        )
        controller._closers = closers
        return controller

    def respond(self, text: str) -> Turn:
        """Answer one utterance (see :meth:`DialogueManager.respond`)."""
        return self.dialogue.respond(text)

    def greeting(self) -> str:
        return self.dialogue.greeting()

    @property
    def state(self) -> str:
        return self.dialogue.state

    def close(self) -> None:
        for close in reversed(self._closers):
            close()
        self._closers = []

    def __enter__(self) -> Controller:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
