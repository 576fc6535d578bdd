"""What the story gives back: each step's verdict (:class:`StepResult`), each
exchange (:class:`TurnLog`) and the whole story (:class:`StoryResult`)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from teachbot.agent.story.params import STEPS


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
        """Everything, as JSON data: the summary, steps, turns, maps and figures."""
        return {"summary": self.summary(), "steps": [asdict(s) for s in self.steps],
                "turns": [asdict(t) for t in self.turns], "maps": self.maps,
                "figures": self.figures}
