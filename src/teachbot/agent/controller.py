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

from teachbot.agent.cancel import CancelToken, watching
from teachbot.agent.perception import (  # noqa: F401 (re-exported: the seam callers use)
    KNOWN_SHAPES,
    RegionPerception,
    RgbdPerception,
    demo_scene,
    seen_objects_from_regions,
    sim_perception,
)
from teachbot.agent.sim_body import (
    TRACKING_POLICY,
    SimMotion,
    sim_truth,
    stored_policy,
)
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
from teachbot.types import ActionResult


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
        from teachbot.agent.appearance import RecognitionParams, camera_appearance_for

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
            skill_params = SkillParams.from_settings(settings)
            motion = SimMotion(world, params=skill_params,
                               taught_policy=lambda: stored_policy(store, TRACKING_POLICY))
            # the robot takes its own views of what it is taught (seed 002), keeping
            # the settings' [views] clearance from the other objects
            appearance = camera_appearance_for(
                perception, store, db_url, robot=world,
                params=RecognitionParams(clearance=skill_params.views))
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

    def respond(self, text: str, *, asked_at: float | None = None) -> Turn:
        """Answer one utterance (see :meth:`DialogueManager.respond`).

        A :meth:`cancel` while the turn's skill runs stops the robot at the
        next control tick; the action's cause is then ``"cancelled"``. With
        ``asked_at`` (``time.monotonic()`` when the utterance arrived, for
        callers that queue turns), a cancel made since then also stops it."""
        self.cancel_token.clear(before=asked_at)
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
        shape signatures; the camera ensemble's views taught from an object of
        its colour and shape). Returns the ObjectInfo as it was."""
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
        relabel = getattr(self.appearance, "relabel", None)
        if before is not None and relabel is not None:  # the camera views move over
            relabel(self._look(before), before.type, info.type)
        elif (before is not None and not getattr(self.appearance, "decides_unknown", False)
              and self._unlearn_look(before)):  # a look learned again (not camera views)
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
