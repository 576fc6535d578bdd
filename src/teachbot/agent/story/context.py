"""What the story's steps share (:class:`StoryContext`): the seeded simulated
controller with its watched ports, the log of turns, the person's words, the
frames, audio and video written on the way."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from teachbot.agent.story.params import StoryParams
from teachbot.agent.story.pictures import annotate_seen, video_frame, write_png
from teachbot.agent.story.results import TurnLog
from teachbot.agent.story.words import Character, character
from teachbot.agent.story_ports import (
    Call,
    open_sim_controller,
    turn_action,
    turn_truth,
    use_camera_appearance,
    watch_ports,
)
from teachbot.config import Settings


def fresh_memory(out: Path) -> Path:
    """``out/memory.db``, with any memory (and appearance file) of an earlier story removed."""
    db = out / "memory.db"
    for suffix in ("", "-wal", "-shm", ".appearance.npz"):
        Path(f"{db}{suffix}").unlink(missing_ok=True)
    return db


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
        db = fresh_memory(out)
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
        """Close the controller (and its simulator)."""
        self.controller.close()

    # -- video -------------------------------------------------------------
    def _record(self, world: Any) -> None:
        if not self.recording or self.params.quick or world.time + 1e-9 < self._next_frame:
            return
        self._next_frame = world.time + 1.0 / self.params.video_fps
        self.video_frames.append(video_frame(world))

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
        perception = self.controller.perception
        seen = perception.visible_objects()
        rgb = self.world.frame("scene", depth=False).rgb
        picture = annotate_seen(rgb, seen, getattr(perception, "regions", None))
        name = f"turn_{index:02d}.png"
        write_png(picture, self.out / name)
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
        return character(self.lexicon, obj, taken)

    def masks_before(self, call: Call) -> dict:
        """The true segmentation ``call`` was made about (taken just before it)."""
        return call.before if call.before is not None else self.world.truth.segmentation("scene")
