"""The demo story (issue 10 §9): one scripted visit to the robot in the simulator.

A scripted person talks to the robot through the dialogue, exactly as
``teachbot chat --scene sim`` would, in six steps:

1. ``describe``  -- "describe the scene";
2. ``teach``     -- teaches two objects, one in English and one in Arabic;
3. ``recognise`` -- the robot moves, then is asked "what is this ...?",
   "where is ...?" / "أين ...؟" and is told a place;
4. ``track``     -- it follows one object with the arm camera while the
   person slides it (guided when the tracking skill takes guidance);
5. ``carry``     -- it brings one object to the user and puts the other in
   the tray;
6. ``speech``    -- every reply was spoken to a WAV file (espeak-ng).

Each step is judged by the simulator's ground truth
(:mod:`teachbot.agent.story_truth`): which object the robot really looked
at, where each object really ended. A step that failed is reported as
failed, with its cause. The person may look at ground truth to choose what
to say (a person sees the table); the robot never does.

The runner adapts to the parts' APIs through the small ``_adapter``
functions below (seeded sim controller, guided tracking, own views).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from teachbot.agent import story_truth as truth_judge
from teachbot.agent.story_figures import guided_learning, pid_step, qlearning_curve
from teachbot.agent.story_ports import (
    Call,
    keep_track_policy,
    open_sim_controller,
    turn_action,
    turn_truth,
    use_camera_appearance,
    views_taken,
    watch_ports,
)
from teachbot.config import Settings

#: Step names in story order.
STEPS = ("describe", "teach", "recognise", "track", "carry", "speech")
#: Words a person would use for each simulated kind, best first (English); the
#: first one the lexicon knows as an object type is used.
KIND_WORDS: dict[str, tuple[str, ...]] = {
    "cube": ("cube", "box", "block"),
    "box": ("box", "block"),
    "cylinder": ("cylinder", "can", "cup", "block"),
    "disc": ("disc", "plate", "toy"),
    "prism": ("prism", "block"),
    "sphere": ("ball", "sphere"),
    "can": ("can", "cup"),
    "mug": ("mug", "cup"),
    "ball": ("ball",),
    "banana": ("banana",),
}


@dataclass(frozen=True)
class StoryParams:
    """Numbers of the story (seconds are simulated unless said otherwise).

    Attributes
    ----------
    seed : int
        Scene seed.
    quick : bool
        Fewer own views, shorter tracking and no video (for tests).
    min_visible_pixels : int
        An object counts as visible in the head camera from this many pixels.
    track_seconds_needed : float
        Longest stretch the tracked object must stay in the arm camera.
    push_speed, push_seconds : float
        How fast (m/s) and for how long the person slides the tracked object sideways.
    turn_degrees : float
        Most the base turns before the recognition questions (and back after);
        less when more would take a taught object out of view.
    views : int, optional
        Own views per taught object when the appearance port takes views
        (default: the port's own number; 3 when quick).
    video_fps : float
        Head-camera video frames per simulated second during motion.
    speak : bool
        Speak each reply to a WAV file.
    size : (width, height)
        Head camera resolution.
    """

    seed: int = 7
    quick: bool = False
    min_visible_pixels: int = 40
    track_seconds_needed: float = 2.0
    push_speed: float = 0.02
    push_seconds: float = 4.0
    turn_degrees: float = 12.0
    views: int | None = None
    video_fps: float = 6.0
    speak: bool = True
    size: tuple[int, int] = (320, 240)


@dataclass
class StepResult:
    """One step's verdict by ground truth, with what it was built from."""

    name: str
    ok: bool
    cause: str | None = None
    seconds: float = 0.0
    detail: dict = field(default_factory=dict)
    cpu_seconds: float = 0.0


@dataclass
class TurnLog:
    """One exchange of the story, as the report shows it."""

    index: int
    step: str
    utterance: str
    language: str
    reply: str
    intent: str
    state: str
    frame: str | None = None
    audio: str | None = None
    action: dict | None = None
    wall_seconds: float = 0.0
    sim_time: float = 0.0
    error: str | None = None
    truth: dict | None = None


@dataclass
class StoryResult:
    """The whole story: steps, transcript, maps and the files written."""

    seed: int
    steps: list[StepResult]
    turns: list[TurnLog]
    maps: dict[str, dict]
    figures: dict[str, Any]
    files: dict[str, str]
    speech_note: str | None = None
    adapters: dict[str, str] = field(default_factory=dict)
    wall_seconds: float = 0.0
    cpu_seconds: float = 0.0

    @property
    def success(self) -> bool:
        """True only when every step of :data:`STEPS` ran and succeeded."""
        done = {s.name: s.ok for s in self.steps}
        return all(done.get(name, False) for name in STEPS)

    def summary(self) -> dict:
        """The ``--json`` object: success first, then each step, seconds, paths."""
        return {
            "success": self.success,
            "steps": {s.name: {"ok": s.ok, "cause": s.cause} for s in self.steps},
            "seconds": {s.name: round(s.seconds, 2) for s in self.steps}
            | {"figures": self.figures.get("seconds", 0.0), "total": round(self.wall_seconds, 2)},
            "paths": dict(self.files),
            # This process's CPU time: the wall time above grows when others load the machine.
            "cpu_seconds": {s.name: s.cpu_seconds for s in self.steps}
            | {"total": round(self.cpu_seconds, 2)},
            "seed": self.seed,
            "adapters": dict(self.adapters),
            "speech_note": self.speech_note,
        }

    def to_dict(self) -> dict:
        return {"summary": self.summary(), "steps": [asdict(s) for s in self.steps],
                "turns": [asdict(t) for t in self.turns], "maps": self.maps,
                "figures": self.figures}


# ---------------------------------------------------------------------------
# The story context and its helpers


@dataclass
class Character:
    """An object the person teaches: the scene object and the words for it."""

    name: str
    kind: str
    colour: str
    concept: str
    word_en: str
    word_ar: str
    feminine: bool
    colour_ar: str
    colour_ar_def: str


def annotate_seen(rgb: np.ndarray, seen: list[Any], regions: list[Any] | None = None,
                  *, scale: int = 2) -> np.ndarray:
    """The head-camera frame, enlarged, with what the robot found: each object's
    outline (its region's contour when known) and its colour and 3-D kind (or
    2-D shape)."""
    import cv2

    out = cv2.resize(rgb, None, fx=scale, fy=scale, interpolation=cv2.INTER_LINEAR)
    height, width = out.shape[:2]
    for i, obj in enumerate(seen):
        region = regions[i] if regions is not None and i < len(regions) else None
        contour = getattr(region, "contour", None)
        if contour is not None:
            cv2.drawContours(out, [np.asarray(contour).reshape(-1, 1, 2) * scale], -1,
                             (255, 255, 255), 1)
        x, y = int(obj.position[0] * width), int(obj.position[1] * height)
        cv2.circle(out, (x, y), 3, (0, 255, 0), -1)
        label = f"{obj.id}: {obj.colour or '?'} {getattr(obj, 'kind', None) or obj.shape or ''}"
        (tw, th), base = cv2.getTextSize(label, cv2.FONT_HERSHEY_SIMPLEX, 0.45, 1)
        tx, ty = min(x + 6, width - tw - 1), max(th + 2, y - 6)
        cv2.rectangle(out, (tx - 1, ty - th - 2), (tx + tw + 1, ty + base), (0, 0, 0), -1)
        cv2.putText(out, label, (tx, ty), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1,
                    cv2.LINE_AA)
    return out


class StoryContext:
    """What the steps share: the controller, the world, the log of turns."""

    def __init__(self, params: StoryParams, out: Path, settings: Settings,
                 progress: Callable[[str], None]) -> None:
        self.params = params
        self.out = out
        self.settings = settings
        self.progress = progress
        self.calls: list[Call] = []
        self.turns: list[TurnLog] = []
        self.adapters: dict[str, str] = {}
        self.speech_note: str | None = None
        self.speech_seconds = 0.0
        self.video_frames: list[np.ndarray] = []
        self.recording = False
        self.cast: dict[str, Character] = {}
        self.described: list[str] = []
        self.guided: dict = {}
        db = out / "memory.db"
        for suffix in ("", "-wal", "-shm", ".appearance.npz"):
            Path(f"{db}{suffix}").unlink(missing_ok=True)
        self.controller, self.world, how = open_sim_controller(
            params.seed, f"sqlite:///{db}", settings, params.size)
        self.adapters["controller"] = how
        self.adapters["appearance"] = use_camera_appearance(
            self.controller, self.world, f"sqlite:///{db}",
            params.views if params.views else (3 if params.quick else None))
        # The appearance port's calls are about what the head camera saw then.
        self.adapters["watch"] = watch_ports(
            self.controller, self.calls, lambda: self.world.time,
            {"appearance": lambda: self.world.truth.segmentation("scene")})
        from teachbot.language import Lexicon

        self.lexicon = Lexicon()
        self._next_frame = 0.0
        self.world.listeners.append(self._record)

    def close(self) -> None:
        self.controller.close()

    # -- video -------------------------------------------------------------
    def _record(self, world: Any) -> None:
        if not self.recording or self.params.quick or world.time + 1e-9 < self._next_frame:
            return
        self._next_frame = world.time + 1.0 / self.params.video_fps
        head = world.frame("scene", depth=False).rgb.copy()
        arm = world.frame("arm", depth=False).rgb
        h, w = arm.shape[:2]
        head[-h:, -w:] = arm  # arm camera inset, bottom right
        self.video_frames.append(head)

    # -- talking -----------------------------------------------------------
    def say(self, step: str, utterance: str) -> tuple[Any, list[Call]]:
        """Say one utterance to the robot; log the turn with its frame and audio."""
        n0, wall0 = len(self.calls), time.perf_counter()
        turn = self.controller.respond(utterance)
        calls = self.calls[n0:]
        index = len(self.turns)
        log = TurnLog(index=index, step=step, utterance=utterance, language=turn.language,
                      reply=turn.reply, intent=turn.intent, state=turn.state,
                      action=turn_action(turn, calls, getattr(self.controller, "motion", None)),
                      wall_seconds=round(time.perf_counter() - wall0, 3),
                      sim_time=round(self.world.time, 3), error=turn.error,
                      truth=turn_truth(self.controller))
        log.frame = self._frame(index)
        log.audio = self._speak(index, turn.reply, turn.language)
        self.turns.append(log)
        self.progress(f"    > {utterance}\n      {turn.reply}")
        return turn, calls

    def settle(self, step: str, *, right: bool = True) -> None:
        """Close a question the robot is still waiting on: the person answers a
        check with yes (or no when the robot was wrong), anything else is cancelled."""
        state = getattr(self.controller, "state", "idle")
        arabic = bool(self.turns) and self.turns[-1].language == "ar"
        if state.endswith("confirm"):
            words = ("نعم", "لا") if arabic else ("yes", "no")
            self.say(step, words[0] if right else words[1])
            state = getattr(self.controller, "state", "idle")
        if state != "idle":
            self.say(step, "إلغاء" if arabic else "cancel")

    def _frame(self, index: int) -> str:
        import cv2

        perception = self.controller.perception
        seen = perception.visible_objects()
        rgb = self.world.frame("scene", depth=False).rgb
        picture = annotate_seen(rgb, seen, getattr(perception, "regions", None))
        name = f"turn_{index:02d}.png"
        cv2.imwrite(str(self.out / name), cv2.cvtColor(picture, cv2.COLOR_RGB2BGR))
        return name

    def _speak(self, index: int, text: str, language: str) -> str | None:
        if not self.params.speak or not text.strip():
            return None
        from teachbot.speech import SpeechUnavailable, synthesise, write_wav

        t0 = time.perf_counter()
        try:
            audio = synthesise(text, language=language if language in ("en", "ar") else "en")
        except SpeechUnavailable as exc:
            if self.speech_note is None:
                self.speech_note = str(exc)
                self.progress(f"    (no speech: {exc}; the story goes on without audio)")
            return None
        finally:
            self.speech_seconds += time.perf_counter() - t0
        name = f"turn_{index:02d}.wav"
        write_wav(audio, self.out / name)
        return name

    # -- the person's words ------------------------------------------------
    def character(self, obj: Any, taken: set[str]) -> Character | None:
        """Words for a scene object, or None when the lexicon has no free noun for it."""
        for word in KIND_WORDS.get(obj.kind, ()):
            senses = [s for s in self.lexicon.lookup(word, "en") if s.kind == "type"]
            if not senses or senses[0].concept in taken:
                continue
            concept = senses[0].concept
            word_ar = self.lexicon.name(concept, "ar")
            try:
                feminine = self.lexicon.gender(concept, "ar") == "f"
            except (AttributeError, ValueError):
                feminine = word_ar.endswith("ة")
            entry = self.lexicon.entry(obj.colour)
            forms = entry.ar if entry is not None and entry.ar else (obj.colour,)
            colour_ar = forms[1] if feminine and len(forms) > 1 else forms[0]
            return Character(obj.name, obj.kind, obj.colour, concept, word, word_ar, feminine,
                             colour_ar, "ال" + colour_ar)
        return None


# ---------------------------------------------------------------------------
# The steps


def _masks_of(ctx: StoryContext, call: Call) -> dict:
    """The true segmentation the call was made about (taken just before it)."""
    return call.before if call.before is not None else ctx.world.truth.segmentation("scene")


def _learned_by_truth(ctx: StoryContext, calls: list[Call], who: Character) -> dict:
    learned = [c for c in calls if c.port == "appearance" and c.method == "learn"]
    if not learned:
        return {"ok": False, "cause": "nothing_learned"}
    obj, label = learned[-1].args[0], learned[-1].args[1]
    under = truth_judge.object_at(_masks_of(ctx, learned[-1]), *obj.position)
    if under != who.name:
        return {"ok": False, "cause": "learned_another_object", "learned_object": under,
                "label": label}
    if label != who.concept:
        return {"ok": False, "cause": "wrong_label", "label": label}
    return {"ok": True, "cause": None, "label": label, "seen_id": obj.id}


def step_describe(ctx: StoryContext) -> StepResult:
    _turn, _ = ctx.say("describe", "describe the scene")
    seen = ctx.controller.perception.visible_objects()
    verdict = truth_judge.judge_description(ctx.world, seen,
                                            min_pixels=ctx.params.min_visible_pixels)
    ctx.described = [s["truth"] for s in verdict["seen"] if s["truth"]]
    return StepResult("describe", verdict.pop("ok"), verdict.pop("cause"), detail=verdict)


def choose_cast(ctx: StoryContext, described: list[str] | None = None
                ) -> dict[str, Character]:
    """The two objects the person teaches: the two largest in view with different
    nouns, among those the robot described when it described any (a person
    teaches what the robot has just said it sees; a missed object already
    failed the describe step)."""
    masks = truth_judge.visible_objects(ctx.world, min_pixels=ctx.params.min_visible_pixels)
    order = sorted(masks, key=lambda n: (n not in (described or ()), -int(masks[n].sum())))
    cast: dict[str, Character] = {}
    for name in order:
        who = ctx.character(ctx.world.scene.get(name), {c.concept for c in cast.values()})
        if who is not None:
            cast["en" if "en" not in cast else "ar"] = who
        if len(cast) == 2:
            break
    return cast


def step_teach(ctx: StoryContext) -> StepResult:
    ctx.cast = choose_cast(ctx, ctx.described)
    if len(ctx.cast) < 2:
        return StepResult("teach", False, "fewer_than_two_objects_in_view",
                          detail={"cast": [asdict(c) for c in ctx.cast.values()]})
    detail: dict[str, Any] = {"cast": {k: asdict(c) for k, c in ctx.cast.items()}}
    en, ar = ctx.cast["en"], ctx.cast["ar"]
    lines = {
        "en": (f"this is {_article(en.colour)} {en.colour} {en.word_en}", "yes"),
        "ar": (f"{'هذه' if ar.feminine else 'هذا'} {ar.word_ar} {ar.colour_ar}", "نعم"),
    }
    ok = True
    ctx.recording = True  # the robot takes its own views: its arm moves
    for lang, (teach, yes) in lines.items():
        who = ctx.cast[lang]
        _, calls = ctx.say("teach", teach)
        if ctx.controller.state.endswith("confirm"):
            _, more = ctx.say("teach", yes)
            calls = calls + more
        verdict = _learned_by_truth(ctx, calls, who)
        ctx.settle("teach")
        verdict["views"] = views_taken(ctx.controller)
        if verdict["ok"] and verdict["views"].get("ok") is False:
            verdict.update(ok=False, cause=f"no own views ({verdict['views']['cause']})")
        detail[lang] = verdict
        ok &= verdict["ok"]
    ctx.recording = False
    causes = [f"{lang}: {detail[lang]['cause']}" for lang in ("en", "ar") if not detail[lang]["ok"]]
    return StepResult("teach", ok, "; ".join(causes) or None, detail=detail)


def _article(word: str) -> str:
    return "an" if word[:1].lower() in "aeiou" else "a"


def _turn_base(ctx: StoryContext, degrees: float) -> None:
    """Turn the base in place by ``degrees`` (left positive) with the wheels."""
    world = ctx.world
    rate = 0.6  # rad/s of the base
    wheel = rate * world.wheel_track / 2 / world.wheel_radius
    sign = 1.0 if degrees > 0 else -1.0
    world.set_wheel_velocities(-sign * wheel, sign * wheel)
    world.wait(abs(math.radians(degrees)) / rate)
    world.stop()
    world.wait(0.3)


def _turn_plan(ctx: StoryContext, *, margin: float = 0.06) -> float:
    """Degrees to ask the robot to turn (left positive): up to ``turn_degrees``,
    to the side where both taught objects stay in the head camera's view (a
    turn of ``d`` degrees shifts the image by about ``d / fov`` of its width)."""
    masks = truth_judge.visible_objects(ctx.world, min_pixels=1)
    spans = []
    for c in ctx.cast.values():
        if c.name in masks:
            xs = np.nonzero(masks[c.name].any(axis=0))[0]
            width = masks[c.name].shape[1]
            spans.append((xs.min() / width, (xs.max() + 1) / width))
    if not spans:
        return ctx.params.turn_degrees
    k = ctx.world.intrinsics("scene")
    fov = math.degrees(2 * math.atan(k.width / 2 / k.fx))
    room_left = (1 - margin - max(hi for _, hi in spans)) * fov  # turning left moves them right
    room_right = (min(lo for lo, _ in spans) - margin) * fov
    side, room = (1.0, room_left) if room_left >= room_right else (-1.0, room_right)
    return side * max(3.0, min(ctx.params.turn_degrees, 0.8 * room))


def _move(ctx: StoryContext, step: str, degrees: float) -> dict:
    """Ask the robot to turn; if the dialogue cannot drive yet, the runner turns the
    base (and says so in the step's detail). Judged by the true base pose."""
    yaw0 = ctx.world.base_pose()[2]
    side = "left" if degrees > 0 else "right"
    ctx.recording = True
    ctx.say(step, f"turn {side} {abs(degrees):g} degrees")
    ctx.settle(step)
    turned = math.degrees(ctx.world.base_pose()[2] - yaw0)
    how = "dialogue"
    if abs(turned) < abs(degrees) / 3:
        how = "story runner (the dialogue did not drive the base)"
        _turn_base(ctx, degrees)
        turned = math.degrees(ctx.world.base_pose()[2] - yaw0)
    ctx.recording = False
    return {"asked_degrees": degrees, "true_degrees": round(turned, 1), "moved_by": how}


def _what(ctx: StoryContext, who: Character, lang: str) -> dict:
    """"What is this <colour> object?": the robot must look at the right object (by
    truth) and name what it was taught, not the other taught object."""
    if lang == "en":
        question = f"what is this {who.colour} object?"
    else:
        entry = ctx.lexicon.entry(who.colour)
        forms = entry.ar if entry is not None and entry.ar else (who.colour,)
        question = f"ما هذا الشيء ال{forms[0]}؟"
    turn, calls = ctx.say("recognise", question)
    looks = [c for c in calls if c.port == "appearance" and c.method == "recognise"]
    seen_as = {id(c): truth_judge.object_at(_masks_of(ctx, c), *c.args[0].position)
               for c in looks}
    on_it = [c for c in looks if seen_as[id(c)] == who.name]
    referent = turn.to_dict().get("referent")
    names = {who.word_en, ctx.lexicon.name(who.concept, lang), who.word_ar}
    others = [c for c in ctx.cast.values() if c.name != who.name]
    other_names = {n for c in others for n in (c.word_en, c.word_ar)} - names
    named = any(n in turn.reply for n in names)
    port = on_it[-1].result if on_it else None
    detail = {"question": question, "appearance_answer": None if port is None else port[0],
              "confidence": None if port is None else round(float(port[1]), 3),
              "looked_at": sorted({seen_as[id(c)] or "?" for c in looks}),
              "referent": referent}
    if looks and not on_it:
        verdict = {"ok": False, "cause": "looked_at_another_object"}
    elif not named:
        verdict = {"ok": False, "cause": "not_recognised"}
    elif any(n in turn.reply for n in other_names):
        verdict = {"ok": False, "cause": "named_the_other_object"}
    else:
        verdict = {"ok": True, "cause": None}
    ctx.settle("recognise", right=verdict["ok"])
    return {**verdict, **detail}


def _where(ctx: StoryContext, who: Character, lang: str) -> dict:
    from teachbot.dialogue.replies import POSITIONS

    question = (f"where is the {who.word_en}?" if lang == "en"
                else f"أين {definite_ar(who.word_ar)}؟")
    turn, _ = ctx.say("recognise", question)
    masks = truth_judge.visible_objects(ctx.world, min_pixels=ctx.params.min_visible_pixels)
    ctx.settle("recognise")
    if who.name not in masks:
        return {"ok": False, "cause": "not_in_view_by_truth", "question": question}
    band, x = truth_judge.image_band(masks[who.name])
    bands = truth_judge.acceptable_bands(x)
    said = [b for b in ("left", "centre", "right") if POSITIONS[b][lang] in turn.reply]
    ok = bool(said) and set(said) <= bands
    return {"ok": ok, "cause": None if ok else "wrong_or_no_position", "true_band": band,
            "true_x": round(x, 3), "said": said, "question": question}


def definite_ar(phrase: str) -> str:
    """ال on every word of an Arabic noun phrase (كرة مصمتة -> الكرة المصمتة)."""
    return " ".join(w if w.startswith("ال") else "ال" + w for w in phrase.split())


def _place(ctx: StoryContext, who: Character) -> dict:
    """The person tells where the object belongs; judged by the robot's memory
    (the place is stored for that object) and by the reply confirming it."""
    turn, _ = ctx.say("recognise", f"the {who.word_en} is in the kitchen")
    ctx.settle("recognise")
    answer = ctx.controller.store.where_is(type=who.concept)
    chain = list(answer.chain) if answer is not None else []
    confirmed = "kitchen" in turn.reply and bool(turn.learned)
    ok = "kitchen" in chain and confirmed
    cause = None if ok else ("not_in_memory" if "kitchen" not in chain else "not_confirmed")
    return {"ok": ok, "cause": cause, "memory": chain, "learned": list(turn.learned)}


def step_recognise(ctx: StoryContext) -> StepResult:
    if len(ctx.cast) < 2:
        return StepResult("recognise", False, "nothing_taught")
    degrees = round(_turn_plan(ctx))
    detail: dict[str, Any] = {"move": _move(ctx, "recognise", degrees)}
    moved = abs(detail["move"]["true_degrees"]) >= abs(degrees) / 2
    for lang in ("en", "ar"):
        who = ctx.cast[lang]
        detail[f"what_{lang}"] = _what(ctx, who, lang)
        detail[f"where_{lang}"] = _where(ctx, who, lang)
    detail["place"] = _place(ctx, ctx.cast["en"])
    detail["move_back"] = _move(ctx, "recognise", -degrees)
    parts = [k for k, v in detail.items() if isinstance(v, dict) and "ok" in v and not v["ok"]]
    if not moved:
        parts.insert(0, "move")
    return StepResult("recognise", not parts, ", ".join(f"{p} failed" for p in parts) or None,
                      detail=detail)


def step_track(ctx: StoryContext) -> StepResult:
    if not ctx.cast:
        return StepResult("track", False, "nothing_taught")
    ctx.progress("    the person guides the arm camera's Q-learning in the simulator")
    lesson = guided_learning(budget=20, seed=ctx.params.seed, quick=ctx.params.quick)
    learner = lesson.pop("learner", None)
    ctx.guided = lesson
    policy = keep_track_policy(ctx.controller, learner) if learner is not None else None
    if lesson:
        words = lesson["words"]
        ctx.progress(f"    person: {' '.join(words[:16])}{' ...' if len(words) > 16 else ''}"
                     f"\n    optimal after {lesson['first_optimal_episode']} episodes")
    who = ctx.cast["en"]
    monitor = truth_judge.InViewMonitor(who.name)
    # The person slides it to the robot's left once the arm camera has it.
    slider = truth_judge.Slider(ctx.world, who.name, (0.0, ctx.params.push_speed),
                                gate=lambda: monitor.first_seen() is not None,
                                max_distance=ctx.params.push_speed * ctx.params.push_seconds)
    ctx.world.listeners += [monitor, slider]
    monitor.on = slider.on = ctx.recording = True
    try:
        _turn, _ = ctx.say("track", f"track the {who.colour} {who.word_en}")
    finally:
        monitor.on = slider.on = ctx.recording = False
        ctx.world.listeners.remove(monitor)
        ctx.world.listeners.remove(slider)
    ctx.settle("track")
    action = ctx.turns[-1].action or {}
    held = monitor.longest_run()
    needed = ctx.params.track_seconds_needed * (0.5 if ctx.params.quick else 1.0)
    detail = {"target": who.name, "robot_says_ok": action.get("ok"),
              "true_in_view_seconds": held, "needed_seconds": needed,
              "slid_metres": round(slider.moved, 3), "samples": len(monitor.samples),
              "guided_learning": {k: v for k, v in lesson.items() if k != "reward"},
              "taught_policy": policy}
    if lesson and lesson["first_optimal_episode"] is None:
        return StepResult("track", False, "guided learning did not reach the optimal policy",
                          detail=detail)
    if not action.get("ok"):
        return StepResult("track", False, f"robot: {action.get('cause') or 'not tracked'}",
                          detail=detail)
    if held < needed:
        return StepResult("track", False, "lost_by_truth", detail=detail)
    return StepResult("track", True, detail=detail)


def _carry(ctx: StoryContext, who: Character, utterance: str, place: str) -> dict:
    before = truth_judge.positions(ctx.world)
    ctx.recording = True
    try:
        ctx.say("carry", utterance)
        ctx.settle("carry")
        ctx.world.wait(0.5)  # let a released object settle before judging
    finally:
        ctx.recording = False
    ok, cause = ctx.world.truth.judge(who.name, place=place)
    after = truth_judge.positions(ctx.world)
    action = ctx.turns[-1].action or {}
    # Carrying one object must leave the others where they were (issue 10 §6).
    others = truth_judge.displaced(before, after, skip=[who.name])
    if ok and others:
        ok, cause = False, "displaced " + ", ".join(f"{n} {d:.2f} m" for n, d in others.items())
    return {"ok": bool(ok), "cause": cause, "robot_says_ok": action.get("ok"),
            "robot_cause": action.get("cause"), "target": who.name, "place": place,
            "final_position": after[who.name], "displaced_others": others}


def step_carry(ctx: StoryContext) -> StepResult:
    if len(ctx.cast) < 2:
        return StepResult("carry", False, "nothing_taught")
    en, ar = ctx.cast["en"], ctx.cast["ar"]
    detail = {
        "bring": _carry(ctx, en, f"bring the {en.colour} {en.word_en}", "user"),
        "tray": _carry(ctx, ar, f"put the {ar.colour} {ar.word_en} in the tray", "tray"),
    }
    causes = [f"{k}: {v['cause']}" for k, v in detail.items() if not v["ok"]]
    return StepResult("carry", not causes, "; ".join(causes) or None, detail=detail)


def step_speech(ctx: StoryContext) -> StepResult:
    spoken = [t for t in ctx.turns if t.audio]
    bad = [t.audio for t in spoken
           if not (ctx.out / t.audio).read_bytes()[:4] == b"RIFF"
           or (ctx.out / t.audio).stat().st_size <= 44]
    detail = {"turns": len(ctx.turns), "spoken": len(spoken), "bad_files": bad,
              "synthesis_seconds": round(ctx.speech_seconds, 2)}
    if not ctx.params.speak:
        return StepResult("speech", False, "speech turned off", detail=detail)
    if ctx.speech_note:
        return StepResult("speech", False, ctx.speech_note, detail=detail)
    ok = len(spoken) == len(ctx.turns) and not bad
    return StepResult("speech", ok, None if ok else "replies_without_audio", detail=detail)


STEP_FUNCTIONS: dict[str, Callable[[StoryContext], StepResult]] = {
    "describe": step_describe, "teach": step_teach, "recognise": step_recognise,
    "track": step_track, "carry": step_carry, "speech": step_speech,
}


# ---------------------------------------------------------------------------
# The runner


def _write_video(ctx: StoryContext) -> str | None:
    import cv2

    if not ctx.video_frames:
        return None
    h, w = ctx.video_frames[0].shape[:2]
    path = ctx.out / "motion.mp4"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"),
                             ctx.params.video_fps, (w, h))
    for f in ctx.video_frames:
        writer.write(cv2.cvtColor(f, cv2.COLOR_RGB2BGR))
    writer.release()
    return path.name


def run_story(params: StoryParams, out: str | Path, *, settings: Settings | None = None,
              progress: Callable[[str], None] | None = None) -> StoryResult:
    """Run the whole story on scene ``params.seed``, writing pictures, audio and
    video into ``out``; every step is judged by ground truth.

    Raises
    ------
    ValueError
        When the simulator cannot start here.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for old in (*out.glob("turn_*.png"), *out.glob("turn_*.wav")):
        old.unlink()
    say = progress or (lambda _text: None)
    wall0, cpu0 = time.perf_counter(), time.process_time()
    ctx = StoryContext(params, out, settings or Settings(), say)
    steps: list[StepResult] = []
    maps: dict[str, dict] = {"before": truth_judge.map_snapshot(ctx.world)}
    try:
        for i, name in enumerate(STEPS, 1):
            say(f"[{i}/{len(STEPS)}] {name}")
            t0, step_cpu0, spoken0 = time.perf_counter(), time.process_time(), ctx.speech_seconds
            try:
                result = STEP_FUNCTIONS[name](ctx)
            except Exception as exc:  # a part broke: the step failed, the story goes on
                result = StepResult(name, False, f"error: {type(exc).__name__}: {exc}")
            # Speaking the replies is the speech step's time, not the step's own.
            spoken = ctx.speech_seconds - spoken0
            result.seconds = round(time.perf_counter() - t0 - spoken, 2)
            result.cpu_seconds = round(time.process_time() - step_cpu0, 2)
            if name == "speech":
                result.seconds = round(ctx.speech_seconds, 2)
            steps.append(result)
            verdict = "ok" if result.ok else f"FAILED ({result.cause})"
            say(f"      {name}: {verdict} [{result.seconds:.1f} s]")
        maps["after"] = truth_judge.map_snapshot(ctx.world)
    finally:
        ctx.close()
    t0 = time.perf_counter()
    curve = qlearning_curve()
    if ctx.guided:
        say("  figures: unguided Q-learning in the simulator (for the curve)")
        unguided = guided_learning(budget=0, seed=params.seed, quick=params.quick,
                                   max_episodes=6 if params.quick else 12)
        unguided.pop("learner", None)
        curve = {"source": "MuJoCo arm camera, scripted person's words", "episodes": None,
                 "guided": ctx.guided, "unguided": unguided, "abstract_env": curve}
    figures = {"qlearning": curve, "pid": pid_step(ctx.settings)}
    figures["seconds"] = round(time.perf_counter() - t0, 2)
    files = {"memory": "memory.db"}
    video = _write_video(ctx)
    if video:
        files["video"] = video
    result = StoryResult(params.seed, steps, ctx.turns, maps, figures, files,
                         speech_note=ctx.speech_note, adapters=ctx.adapters)
    result.wall_seconds = time.perf_counter() - wall0
    result.cpu_seconds = time.process_time() - cpu0
    return result
