"""Acting: what is in view for the conversation, the object under discussion,
and every action the turn asks of the robot (kept as results, in order)."""

from __future__ import annotations

from typing import Any

from teachbot.dialogue.ports import MotionPort, SeenObject, as_result
from teachbot.dialogue.referents import Referent
from teachbot.dialogue.seeing import View
from teachbot.types import ActionResult

__all__ = ["Acting"]


class Acting:
    """Seeing and acting, mixed into :class:`~teachbot.dialogue.session.Session`."""

    motion: MotionPort
    view: View
    #: The object under discussion.
    referent: Referent | None
    #: Every action asked of the robot this turn, as results, in order.
    actions: list[ActionResult]

    def visible(self) -> list[SeenObject]:
        return self.view.visible()

    def refer(self, obj: SeenObject, type: str | None = None, word: str | None = None) -> None:
        """Make ``obj`` the object under discussion."""
        if type is None and self.referent is not None and self.referent.obj.id == obj.id:
            type, word = self.referent.type, word or self.referent.word
        self.referent = Referent(obj=obj, type=type, word=word)

    def recognise(self, obj: SeenObject) -> tuple[str, float] | None:
        """The label of an object in view, or None (see :meth:`View.recognise`)."""
        return self.view.recognise(obj)

    def forget_recognitions(self) -> None:
        self.view.forget()

    def do(self, name: str, *args: Any, target: str | None = None) -> ActionResult:
        """Ask the motion port for action ``name``; the result (never a bare
        bool) is kept in :attr:`actions` for the turn's ``actions``."""
        method = getattr(self.motion, name, None)
        if method is None:
            result = ActionResult(name, False, "no_arm", target)
        else:
            result = as_result(method(*args), name, target)
        self.actions.append(result)
        return result
