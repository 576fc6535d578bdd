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

from teachbot.agent.cancel import CANCELLED, Cancelled, CancelToken, active, watching
from teachbot.agent.views import (
    CameraView,
    ImaginedBody,
    check_camera,
    imagined_frame,
    imagined_objects,
    view_objects,
)
from teachbot.config import Settings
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
from teachbot.types import ActionResult, BaseMotion, Region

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
                kind=region.kind,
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


class RgbdPerception(RegionPerception):
    """A :class:`PerceptionPort` over a robot's head camera with depth: every
    object standing on the floor or a table, black, white and grey included,
    each with its 3-D kind (:func:`teachbot.vision.rgbd.regions_from_rgbd`).
    Falls back to the colour extraction when no support plane is in view.
    Regions touching the bottom edge (the robot's own base) are left out.

    Parameters
    ----------
    robot : Robot
        Anything with ``frame("scene", depth=True)`` and a ``time``.
    min_area_fraction : float
        Smallest object as a share of the frame.
    """

    def __init__(self, robot: Any, *, min_area_fraction: float = 0.0005) -> None:
        super().__init__(lambda: robot.frame("scene", depth=False).rgb,
                         min_area_fraction=min_area_fraction, frame_key=lambda: robot.time)
        self.robot = robot

    def visible_objects(self) -> list[SeenObject]:
        if self._cache is not None and self.frame_key() == self._key:
            return list(self._cache)
        from teachbot.vision.rgbd import regions_from_rgbd
        from teachbot.vision.segment import extract_regions

        self._key = self.frame_key()
        frame = self.robot.frame("scene", depth=True)
        try:
            regions = regions_from_rgbd(frame.rgb, frame.depth, frame.intrinsics, frame.pose)
        except ValueError:  # no support plane in view
            regions = extract_regions(frame.rgb, min_area_fraction=self.min_area_fraction)
        h, w = frame.rgb.shape[:2]
        regions = [r for r in regions if r.area >= self.min_area_fraction * h * w
                   and r.bbox[1] + r.bbox[3] < h - 1]
        self.regions = regions
        self._cache = seen_objects_from_regions(regions, frame.rgb.shape)
        return list(self._cache)


def demo_scene() -> ScriptedScene:
    """Three objects on a table, for trying the dialogue without a camera."""
    return ScriptedScene.of(
        ("red", "circle", 0.2, 0.55),
        ("blue", "square", 0.5, 0.5),
        ("yellow", "triangle", 0.8, 0.6),
    )


def sim_perception(
    *, gl_backend: str | None = None, seed: int = 0, size: tuple[int, int] = (320, 240),
    min_area_fraction: float = 0.0005,
) -> tuple[RegionPerception, Any]:
    """Perception of the MuJoCo simulation's head camera with depth (a random
    everyday scene of ``seed``), :class:`RgbdPerception`.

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
    return RgbdPerception(world, min_area_fraction=min_area_fraction), world


class SimMotion:
    """A :class:`MotionPort` on the simulated robot through the skills of
    :mod:`teachbot.agent.skills`; every action returns an
    :class:`~teachbot.types.ActionResult` with the skill's real cause.

    fetch = "bring" (to the user), grip = "grip", put = carry the held (or the
    given) object to a placement point the simulator knows (table, tray,
    user), point_at and track run the pointing and tracking skills, drive the
    base-motion skill. After each task the robot goes back to its home pose
    (where it started, facing the table; the arm at rest), so the next
    question finds the table in view. ``outcomes`` keeps each skill run's report.
    """

    def __init__(
        self,
        world: Any,
        *,
        places: dict[str, tuple[float, float, float]] | None = None,
        params: Any = None,
        home: tuple[float, float, float] | None = None,
        taught_policy: Callable[[], Any] | None = None,
    ) -> None:
        from teachbot.agent.skills.config import SkillParams
        from teachbot.robot.sim.scenes import PLACES

        self.world = world
        #: Returns the centring Q-table a person taught (seed 000 §2D), kept in
        #: the memory, or None; asked at every track so a new lesson counts.
        self.taught_policy = taught_policy
        self.places = dict(PLACES if places is None else places)
        self.params = params if params is not None else SkillParams()
        self.home = tuple(home) if home is not None else tuple(world.base_pose())
        self.holding: SeenObject | None = None
        self.outcomes: list[dict] = []
        # a stop from another thread ends a running skill at its next control tick (a
        # robot without a clock hook is stopped between the skill's phases only)
        listeners = getattr(world, "listeners", None)
        if isinstance(listeners, list):
            listeners.append(_check_active_token)

    def _track_policy(self) -> Any:
        taught = self.taught_policy() if self.taught_policy is not None else None
        return taught if taught is not None else self.params.track_policy()

    def _target(self, verb: str, obj: SeenObject, place: str | None = None):
        """The skill target for a seen object: its colour and, when perception
        told one, its kind (a 2-D outline alone does not constrain the kind)."""
        from teachbot.agent.skills.target import SEEN_TO_KIND, Target

        kind = SEEN_TO_KIND.get(obj.kind or "")
        if obj.colour is None and kind is None:
            return None
        return Target(verb=verb, colour=obj.colour, kind=kind, place=place)

    def _result(self, name: str, outcome: Any, target: str | None) -> ActionResult:
        self.outcomes.append(outcome.to_dict())
        ok = bool(outcome.success)
        return ActionResult(name, ok, None if ok else (outcome.failure_cause or "failed"), target)

    def _go_home(self, *, rest_arm: bool = True) -> None:
        """Back to the home pose; a failed drive home is recorded, not raised.
        After a stop the robot stays where it stopped."""
        from teachbot.agent.skills.motion import drive_to_pose, go_home
        from teachbot.agent.skills.run import SkillFailure

        token = active()
        if token is not None and token.is_set():
            return
        obstacles = self.outcomes[-1].get("obstacles", []) if self.outcomes else []
        try:
            if rest_arm:
                go_home(self.world, self.home, self.params.grip.base, obstacles=obstacles)
            else:
                drive_to_pose(self.world, self.home, self.params.grip.base, obstacles=obstacles)
        except (SkillFailure, ValueError) as exc:
            self.outcomes.append({"skill": "home", "success": False, "failure_cause": str(exc)})
        except Cancelled:
            self.world.stop()
            self.outcomes.append({"skill": "home", "success": False, "failure_cause": CANCELLED})

    def _grip_skill(self, name: str, verb: str, obj: SeenObject, place: str | None = None
                    ) -> ActionResult:
        from teachbot.agent.skills.grip import find_approach_grip

        target = self._target(verb, obj, place)
        if target is None:
            return ActionResult(name, False, "no_description", obj.id)
        outcome = find_approach_grip(self.world, target, places=self.places,
                                     policy=self.params.grip_policy(), params=self.params.grip)
        result = self._result(name, outcome, obj.id if place is None else place)
        self._go_home(rest_arm=not (verb == "grip" and result.ok))
        return result

    def point_at(self, obj: SeenObject) -> ActionResult:
        """Point the arm at ``obj``, hold it a second, then lower the arm out of
        the head camera's view (a raised arm hides objects the next question
        may be about) and go home."""
        from dataclasses import replace

        from teachbot.agent.skills.point import point_at

        target = self._target("point", obj)
        if target is None:
            return ActionResult("point_at", False, "no_description", obj.id)
        outcome = point_at(self.world, target, params=replace(self.params.point, rest_after=True),
                           grip_params=self.params.grip)
        result = self._result("point_at", outcome, obj.id)
        self._go_home()
        return result

    def track(self, obj: SeenObject) -> ActionResult:
        """Follow ``obj`` with the arm camera for a few seconds, then stow the
        arm and go home."""
        from teachbot.agent.skills.track import track

        target = self._target("track", obj)
        if target is None:
            return ActionResult("track", False, "no_description", obj.id)
        tp = self.params.track
        outcome = track(self.world, target, seconds=tp.seconds, policy=self._track_policy(),
                        params=tp, grip_params=self.params.grip)
        result = self._result("track", outcome, obj.id)
        self._go_home()
        return result

    def fetch(self, obj: SeenObject) -> ActionResult:
        result = self._grip_skill("fetch", "bring", obj, "user")
        self.holding = None
        return result

    def grip(self, obj: SeenObject) -> ActionResult:
        result = self._grip_skill("grip", "grip", obj)
        self.holding = obj if result.ok else None
        return result

    def put(self, place: str, obj: SeenObject | None = None) -> ActionResult:
        """Put ``obj`` (or what the robot holds) on / in ``place``. What it holds
        is carried straight there; another object is found and gripped first."""
        target = obj or self.holding
        if target is None:
            return ActionResult("put", False, "not_holding", place)
        if place not in self.places:
            return ActionResult("put", False, "unknown_place", place)
        if self.holding is not None and (obj is None or obj.id == self.holding.id):
            result = self._put_held(place)
        else:
            result = self._grip_skill("put", "put", target, place)
        self.holding = None
        return result

    def _put_held(self, place: str) -> ActionResult:
        from teachbot.agent.skills.grip import put_held

        grip = next((o for o in reversed(self.outcomes) if o.get("task", "").startswith("grip")),
                    {})
        target = self._target("put", self.holding, place)
        if target is None:
            return ActionResult("put", False, "no_description", place)
        outcome = put_held(self.world, target, height=grip.get("estimated_height") or 0.05,
                           places=self.places, params=self.params.grip,
                           obstacles=grip.get("obstacles", []))
        result = self._result("put", outcome, place)
        self._go_home()
        return result

    def release(self) -> ActionResult:
        if self.holding is None and self.world.gripper_opening() >= \
                self.world.geometry.max_opening - 1e-3:
            return ActionResult("release", False, "not_holding")
        self.world.set_gripper(self.world.geometry.max_opening)
        self.world.wait(0.5)
        self.holding = None
        return ActionResult("release", True)

    def drive(self, motion: BaseMotion) -> ActionResult:
        """Drive the base as asked ("turn left", "move forward 20 cm"); the new
        pose becomes home (the person moved the robot on purpose)."""
        from teachbot.agent.skills.drive import drive

        try:
            outcome = drive(self.world, motion, params=self.params.drive)
        except ValueError:
            return ActionResult("drive", False, "bad_motion", motion.direction)
        result = self._result("drive", outcome, motion.direction)
        self.home = tuple(self.world.base_pose())
        return result

    def stop(self) -> None:
        self.world.stop()


def _check_active_token(_world: Any) -> None:
    """World listener: raise :class:`Cancelled` when the skill running on this
    thread (inside :meth:`Controller.respond`) was asked to stop."""
    token = active()
    if token is not None:
        token.check()


#: The memory's name of the centring Q-table a person teaches (train-tracking, the demo).
TRACKING_POLICY = "tracking"


def stored_policy(store: Any, name: str) -> Any:
    """The Q-learner kept in the memory under ``name``, or None when none (or it is unusable)."""
    from teachbot.control.qlearning import QLearner

    kept = store.load_policy(name) if hasattr(store, "load_policy") else None
    if kept is None:
        return None
    table, meta = kept
    if len(table) != 5 or any(len(row) != 5 for row in table):
        return None  # not the seed's 5 states x 5 actions: keep the default rule
    allowed = ("alpha", "gamma", "selection", "temperature", "epsilon")
    options = {k: v for k, v in (meta or {}).items() if k in allowed}
    try:
        return QLearner.from_table(table, options)
    except ValueError:  # a table of another shape: keep the default rule
        return None


def sim_truth(world: Any, since: dict[str, Any] | None = None, *, moved_above: float = 0.02
              ) -> dict:
    """Ground truth of a simulated world now: each object's position, which is
    held (in the gripper, lifted), and which moved more than ``moved_above``
    metres since the positions ``since`` (name -> xyz)."""
    truth = world.truth
    positions = truth.object_positions()
    grasp = world.grasp_site_position()
    held = [name for name, p in positions.items()
            if p[2] > world.scene.get(name).height / 2 + 0.02
            and float(np.linalg.norm(p - grasp)) < 0.06]
    moved = {}
    for name, p in positions.items():
        before = None if since is None else since.get(name)
        if before is not None:
            d = float(np.linalg.norm(np.asarray(p)[:2] - np.asarray(before)[:2]))
            if d > moved_above:
                moved[name] = round(d, 4)
    return {"held": held[0] if held else None, "moved": moved,
            "objects": {n: [round(float(v), 4) for v in p] for n, p in positions.items()},
            "base_pose": [round(float(v), 4) for v in world.base_pose()]}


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
        #: Cancelled by :meth:`cancel` (any thread): the running skill stops.
        self.cancel_token = CancelToken()
        self.last_turn: Turn | None = None
        #: The imagined robot's pose and arm (scenes without a simulator or hardware),
        #: moved by an interface that drives it; :meth:`view` draws from it.
        self.imagined_body = ImaginedBody()
        self._body: Any = None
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
        min_area_fraction: float | None = None,
        gl_backend: str | None = None,
        timeout_s: float = 60.0,
        seed: int | None = None,
        settings: Settings | None = None,
    ) -> Controller:
        """Open the memory at ``db_url`` and a scene.

        Parameters
        ----------
        scene : str, optional
            ``None`` (nothing in view), ``"demo"`` (:func:`demo_scene`),
            ``"sim"`` (the simulation's head camera), ``"camera"`` /
            ``"camera:INDEX|PATH|URL"`` (a live camera, a video file or a stream,
            no arm) or the path of an image.
        seed : int, optional
            The simulated scene's seed (default: ``settings.sim.seed``, 0).
        settings : Settings, optional
            Sim size and renderer, vision's smallest object and every skill's
            parameters (defaults when None); ``min_area_fraction`` and
            ``gl_backend``, when given, win over it.

        Raises
        ------
        ValueError
            For a scene that is not one of these or an image that cannot be read.
        """
        from teachbot.agent.skills.config import SkillParams

        settings = settings or Settings()
        if min_area_fraction is None:
            min_area_fraction = settings.vision.min_area_fraction
        if gl_backend is None:
            gl_backend = settings.sim.gl_backend or None
        seed = settings.sim.seed if seed is None else int(seed)
        store = KnowledgeStore(db_url)
        closers: list[Callable[[], None]] = [store.close]
        motion: MotionPort | None = None
        appearance: AppearancePort | None = None
        perception: PerceptionPort
        from teachbot.agent.recognition import camera_appearance_for

        if scene is None or scene == "none":
            perception = ScriptedScene()
        elif scene == "demo":
            demo = demo_scene()
            perception, motion, appearance = demo, demo, demo
        elif scene == "sim":
            try:
                perception, world = sim_perception(
                    gl_backend=gl_backend, seed=seed,
                    size=(settings.sim.width, settings.sim.height),
                    min_area_fraction=min_area_fraction)
            except ValueError:
                store.close()
                raise
            closers.append(world.close)
            motion = SimMotion(world, params=SkillParams.from_settings(settings),
                               taught_policy=lambda: stored_policy(store, TRACKING_POLICY))
            # the robot takes its own views of what it is taught (seed 002)
            appearance = camera_appearance_for(perception, store, db_url, robot=world)
        elif scene == "camera" or scene.startswith("camera:"):
            from teachbot.agent.camera_scene import open_camera_scene

            try:
                perception, motion, more = open_camera_scene(scene, settings)
            except ValueError:
                store.close()
                raise
            closers.extend(more)
            appearance = camera_appearance_for(perception, store, db_url)
        else:
            path = Path(scene)
            if not path.is_file():
                store.close()
                raise ValueError(
                    f"--scene must be an image file, 'demo', 'sim', 'camera[:INDEX|:PATH|:URL]' or "
                    f"'none'; got {scene!r} "
                    "(no such file)"
                )
            perception = RegionPerception.from_image(path, min_area_fraction=min_area_fraction)
            appearance = camera_appearance_for(perception, store, db_url)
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
        controller._truth_since = controller._positions()
        return controller

    def _positions(self) -> dict[str, Any] | None:
        world = getattr(self.motion, "world", None)
        if world is None or not hasattr(world, "truth"):
            return None
        return world.truth.object_positions()

    def truth(self) -> dict | None:
        """Ground truth after the last turn, in the simulator only (None otherwise):
        ``held`` (the object in the gripper or None), ``moved`` (objects moved more
        than 2 cm since the previous call, metres), ``objects`` (where each is now,
        world xyz) and the base pose. Never used by the robot itself."""
        world = getattr(self.motion, "world", None)
        if world is None or not hasattr(world, "truth"):
            return None
        out = sim_truth(world, getattr(self, "_truth_since", None))
        self._truth_since = world.truth.object_positions()
        return out

    def respond(self, text: str) -> Turn:
        """Answer one utterance (see :meth:`DialogueManager.respond`).

        A :meth:`cancel` while the turn's skill runs stops the robot at the
        next control tick; the action's cause is then ``"cancelled"``."""
        self.cancel_token.clear()
        with watching(self.cancel_token):
            turn = self.dialogue.respond(text)
        self.last_turn = turn
        return turn

    # ------------------------------------------------------------------ views

    @property
    def body(self) -> Any:
        """Direct motion of the base, arm and gripper for remote controls
        (:class:`teachbot.agent.body.Body`), made on first use."""
        if self._body is None:
            from teachbot.agent.body import Body

            self._body = Body(self)
        return self._body

    @property
    def world(self) -> Any:
        """The simulated (or hardware) robot the skills move, or None when imagined."""
        return getattr(self.motion, "world", None)

    def view(self, camera: str = "head", *, perceive: bool = True) -> CameraView:
        """A snapshot of ``camera`` ("head" or "arm") and what perception found in it.

        The head view's objects carry the learned label (the appearance memory)
        and mark the object under discussion after the last turn; the arm view
        finds colour regions in the arm camera. In an imagined scene the frame
        is drawn (:func:`teachbot.agent.views.imagined_frame`) from
        :attr:`imagined_body`. A camera or an image scene has a head camera only.
        ``perceive=False`` gives the frame alone (no objects; cheaper).

        Raises
        ------
        ValueError
            For another camera name, or "arm" in a scene without an arm camera.
        """
        check_camera(camera)
        referent = ((self.last_turn.referent if self.last_turn else None) or {}).get("id")
        world = self.world
        if world is not None:
            frame = np.ascontiguousarray(
                world.frame("scene" if camera == "head" else "arm", depth=False).rgb)
            if not perceive:
                return CameraView(camera, frame, (), imagined=False)
            if camera == "head":
                seen = self.perception.visible_objects()
                objects = view_objects(seen, getattr(self.perception, "regions", None),
                                       frame.shape, recognise=self.appearance.recognise,
                                       referent=referent)
            else:
                arm = RegionPerception(lambda: frame, static=True)
                objects = view_objects(arm.visible_objects(), arm.regions, frame.shape)
            return CameraView(camera, frame, objects, imagined=False)
        if isinstance(self.perception, ScriptedScene):
            seen = imagined_objects(self.perception.visible_objects(), self.imagined_body)
            frame = imagined_frame(seen, self.imagined_body, camera)
            objects = view_objects(seen, None, frame.shape, recognise=self.appearance.recognise,
                                   referent=referent) if camera == "head" and perceive else ()
            return CameraView(camera, frame, objects, imagined=True)
        if camera == "arm":
            raise ValueError("this scene (a camera or an image) has no arm camera; "
                             "ask for the 'head' camera")
        seen = self.perception.visible_objects() if perceive else []
        current = getattr(self.perception, "current_rgb", None)
        frame = current() if current is not None else None
        if frame is None:
            source = getattr(self.perception, "frame_source", None)
            if source is None:
                raise ValueError("this scene has no camera frame to show")
            frame = source()
        frame = np.ascontiguousarray(frame)
        objects = view_objects(seen, getattr(self.perception, "regions", None), frame.shape,
                               recognise=self.appearance.recognise, referent=referent)
        return CameraView(camera, frame, objects, imagined=False)

    # ------------------------------------------------------------------ memory edits

    def forget_object(self, object_id: int) -> Any:
        """Forget a remembered object (``KnowledgeStore.forget_object``); its look is
        unlearned where the appearance memory can unlearn one look (colour and
        shape signatures; the camera-trained ensemble keeps its views of the
        type). Returns the ObjectInfo as it was."""
        info = self.store.forget_object(object_id, speaker=self.dialogue.speaker)
        self._unlearn_look(info)
        return info

    def rename_object(self, object_id: int, name: str) -> Any:
        """Call a remembered object ``name`` (``KnowledgeStore.rename_object``): its
        look is relearned under the new name where the appearance memory can, and
        a name the robot has no word for becomes a learned English word."""
        before = next((o for o in self.store.objects() if o.id == object_id), None)
        info = self.store.rename_object(object_id, name, speaker=self.dialogue.speaker)
        if self.store.concept_for_word(info.type, "en") is None:
            self.store.add_word(info.type, "en", info.type, speaker=self.dialogue.speaker)
        if before is not None and self._unlearn_look(before):
            self.appearance.learn(self._look(info), info.type)
        self.dialogue.reload_words()
        return info

    @staticmethod
    def _look(info: Any) -> SeenObject:
        return SeenObject(id=f"memory{info.id}", colour=info.colour, shape=info.shape,
                          position=(0.5, 0.5), area=0.0)

    def _unlearn_look(self, info: Any) -> bool:
        unlearn = getattr(self.appearance, "unlearn", None)
        if unlearn is None:
            return False
        unlearn(self._look(info), info.type)
        return True

    def forget_word(self, word: str, language: str) -> list[str]:
        """Forget a learned word; the dialogue stops understanding it at once."""
        concepts = self.store.forget_word(word, language, speaker=self.dialogue.speaker)
        self.dialogue.reload_words()
        return concepts

    def rename_word(self, word: str, language: str, new: str) -> list[str]:
        """Spell a learned word ``new`` instead; the dialogue understands the new one."""
        concepts = self.store.rename_word(word, language, new, speaker=self.dialogue.speaker)
        self.dialogue.reload_words()
        return concepts

    def memory(self) -> dict[str, Any]:
        """Remembered objects, learned words and places, as JSON data."""
        store = self.store
        return {
            "objects": [{"id": o.id, "type": o.type, "colour": o.colour, "shape": o.shape,
                         "size": o.size, "place": o.place} for o in store.objects()],
            "words": [{"word": w, "language": lang, "concept": c}
                      for w, lang, c in store.learned_words()],
            "places": [{"name": n, "level": lv, "parent": p} for n, lv, p in store.places()],
            "counts": store.counts(),
        }

    # ------------------------------------------------------------------ stopping

    def cancel(self, reason: str = "stop") -> None:
        """Stop the skill running now (if any), from any thread; returns at once."""
        self.cancel_token.cancel(reason)

    def stop(self, reason: str = "stop") -> ActionResult:
        """On the robot's thread, between turns: stop the wheels and hold the arm."""
        self.motion.stop()
        return ActionResult("stop", True, reason, None,
                            imagined=getattr(self.motion, "world", None) is None)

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
