"""A step of the story as a sequence of small behaviours (in the manner of
py_trees' ``Sequence``): each behaviour does one thing and either lets the
sequence go on (returns None) or ends the step with its verdict (a
:class:`~teachbot.agent.story.results.StepResult`). The behaviours of one
step share a blackboard, a plain dict that lives for that step."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from teachbot.agent.story.context import StoryContext
from teachbot.agent.story.results import StepResult

#: What the behaviours of one step share.
Board = dict[str, Any]
#: One behaviour: ``(context, board) -> verdict or None`` (None: go on).
Behaviour = Callable[[StoryContext, Board], StepResult | None]


class Sequence:
    """A step: its behaviours run in order until one returns a verdict.

    Parameters
    ----------
    name : str
        The step's name (one of :data:`~teachbot.agent.story.params.STEPS`).
    *behaviours : Behaviour
        The last one must return the verdict.
    """

    def __init__(self, name: str, *behaviours: Behaviour) -> None:
        if not behaviours:
            raise ValueError(f"step {name!r} needs at least one behaviour")
        self.name = name
        self.behaviours = behaviours

    def __call__(self, ctx: StoryContext) -> StepResult:
        board: Board = {}
        for behaviour in self.behaviours:
            verdict = behaviour(ctx, board)
            if verdict is not None:
                return verdict
        raise RuntimeError(f"step {self.name!r} ended without a verdict "
                           f"(its last behaviour is {self.behaviours[-1].__name__})")

    def __repr__(self) -> str:
        names = ", ".join(getattr(b, "__name__", repr(b)) for b in self.behaviours)
        return f"Sequence({self.name!r}: {names})"


def needs_cast(name: str, count: int) -> Behaviour:
    """A behaviour that ends step ``name`` as failed (``nothing_taught``) when
    fewer than ``count`` objects were taught."""

    def taught_enough(ctx: StoryContext, board: Board) -> StepResult | None:
        return StepResult(name, False, "nothing_taught") if len(ctx.cast) < count else None

    taught_enough.__name__ = f"at_least_{count}_taught"
    return taught_enough
