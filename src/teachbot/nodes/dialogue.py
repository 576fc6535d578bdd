"""The dialogue node: the Controller over remote parts, serving ``respond``.

It builds the ordinary :class:`~teachbot.agent.controller.Controller` with
:mod:`teachbot.nodes.proxies` for memory, perception, motion and appearance,
so a turn is the same code as in one process. A part that does not answer
within the timeout makes the turn roll back and the reply say which part
("my camera is not answering"); the next turn tries again.
"""

from __future__ import annotations

import dataclasses
import logging
import threading
from typing import Any

from teachbot.config import Settings
from teachbot.nodes.base import NodeOptions, wait_for_node
from teachbot.nodes.bus import Bus
from teachbot.nodes.messages import Say, TurnEvent, encode
from teachbot.nodes.proxies import (
    RemoteAppearance,
    RemoteMemory,
    RemoteMotion,
    RemotePerception,
    RemoteUnlearning,
    Silence,
)

log = logging.getLogger(__name__)

#: How each part is named in the reply when it does not answer.
PART_NAMES = {
    "en": {"camera": "camera", "perception": "vision", "learning": "appearance memory",
           "knowledge": "memory", "motion": "arm", "speech": "voice", "dialogue": "mind"},
    "ar": {"camera": "الكاميرا", "perception": "الرؤية", "learning": "ذاكرة المظهر",
           "knowledge": "الذاكرة", "motion": "الذراع", "speech": "الصوت", "dialogue": "العقل"},
}


def not_answering(parts: list[str], language: str) -> str:
    """The reply when ``parts`` did not answer: "my camera is not answering." """
    names = PART_NAMES.get(language, PART_NAMES["en"])
    if language == "ar":
        return " ".join(f"{names.get(p, p)} لا تجيب الآن، حاول مرة أخرى." for p in parts)
    said = " and ".join(f"my {names.get(p, p)}" for p in parts)
    verb = "are" if len(parts) > 1 else "is"
    return f"Sorry, {said} {verb} not answering; nothing was changed. Please try again."


class DialogueNode:
    """The Controller and the silence of the parts it asked this turn."""

    def __init__(self, bus: Bus, options: NodeOptions) -> None:
        from teachbot.agent.controller import Controller

        self.bus = bus
        self.silence = Silence()
        #: The turn running now (0: none yet); a stop names it to the motion node.
        self.turn = 0
        self.running = False
        settings = bus.settings
        needed = ["knowledge", "learning"]  # the controller reads them as it starts
        if options.scene == "sim":  # the simulator is built before the first turn can look
            needed += ["motion", "camera", "perception"]
        for node in needed:
            wait_for_node(bus, node, settings.turn_timeout_s)
        caps = bus.call("learning", "capabilities")
        appearance_cls = RemoteUnlearning if "unlearn" in caps["methods"] else RemoteAppearance
        appearance = appearance_cls(
            bus, self.silence, timeout=settings.motion_timeout_s if caps.get("moves") else None)
        appearance.decides_unknown = bool(caps.get("decides_unknown", False))
        self.memory = RemoteMemory(bus, self.silence)
        self.controller = Controller(
            self.memory,  # type: ignore[arg-type]
            RemotePerception(bus, self.silence),
            motion=RemoteMotion(bus, self.silence, timeout=settings.motion_timeout_s,
                                turn=lambda: self.turn),
            appearance=appearance,
            language=options.language, speaker=options.speaker, timeout_s=options.timeout_s)
        self.events = bus.publisher("events", "turn")

    def respond(self, text: str) -> dict[str, Any]:
        self.silence.parts.clear()
        self.turn += 1
        self.running = True
        try:
            turn = self.controller.respond(text)
        finally:
            self.running = False
        if self.silence.parts:
            turn = dataclasses.replace(
                turn, reply=not_answering(list(self.silence.parts), turn.language))
        data = turn.to_dict()
        data["silent"] = list(self.silence.parts)
        self.events.put(encode(TurnEvent(turn=data)))
        self.bus.put(encode(Say(text=turn.reply, language=turn.language)), "speech", "say")
        return data

    def greeting(self) -> str:
        return self.controller.greeting()

    def view(self) -> dict[str, Any]:
        """The head camera's frame (PNG) and what perception found in it, with the
        learned labels and the object under discussion (``Controller.view``); None
        for a scene without pixels (the client draws the imagined one)."""
        import cv2

        if self.controller.perception.current_rgb() is None:
            return {"png": None, "view": None}
        view = self.controller.view("head")
        ok, png = cv2.imencode(".png", view.image[:, :, ::-1])
        return {"png": png.tobytes() if ok else None, "view": view.to_dict()}

    def referent(self) -> str | None:
        """The id of the object under discussion after the last turn."""
        turn = self.controller.last_turn
        return ((turn.referent if turn else None) or {}).get("id")

    def state(self) -> str:
        return self.controller.state

    def cancel(self, reason: str = "stop") -> bool:
        """Stop this turn's skill (the urgent channel: any thread, at once): the motion
        node stops it, or stops it as it starts. False when no turn is running."""
        if not self.running:
            return False
        turn = self.turn

        def forward() -> None:  # not on Zenoh's callback thread: a get there could block it
            try:
                self.bus.call("motion", "cancel", reason, turn=turn, urgent=True)
            except Exception:  # the motion node is gone: nothing runs there to stop
                log.warning("the stop of turn %s did not reach the motion node", turn)

        threading.Thread(target=forward, daemon=True).start()
        return True


def start(bus: Bus, options: NodeOptions, app: Settings, stop: threading.Event) -> DialogueNode:
    return DialogueNode(bus, options)


def urgent_handlers(node: DialogueNode) -> dict:
    return {"cancel": node.cancel}


def handlers(node: DialogueNode) -> dict:
    c = node.controller
    return {"respond": node.respond, "greeting": node.greeting, "state": node.state,
            "tick": c.dialogue.tick, "view": node.view, "referent": node.referent,
            # the web panel's memory (the Controller's own edits: words reloaded at once)
            "memory": c.memory, "forget_object": c.forget_object,
            "rename_object": c.rename_object, "forget_word": c.forget_word,
            "rename_word": c.rename_word, "lexicon_forms": c.dialogue.lexicon.forms}
