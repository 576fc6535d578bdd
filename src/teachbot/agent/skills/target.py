"""What a skill is asked to act on: one :class:`Target`, built from a parsed
:class:`~teachbot.types.Command` (text reaches the skills only through
:func:`teachbot.language.parse`), from a seen object, or from its parts.

One table says which object kinds a word accepts and which 2-D outlines the
head camera may see them as (:data:`KIND_WORDS`); one table turns what the
vision layer saw -- a 3-D kind or a 2-D shape -- into a kind word
(:data:`SEEN_TO_KIND`).
"""

from __future__ import annotations

from dataclasses import dataclass

from teachbot.types import Command, Intent, ObjectDescription

#: Object kinds of the simulated scenes (the words a 3-D kind step answers with).
OBJECT_KINDS: tuple[str, ...] = ("cube", "box", "cylinder", "disc", "prism", "sphere",
                                 "can", "mug", "ball", "banana")

_ROUND = ("disc", "cylinder", "can", "mug", "sphere", "ball")

#: Kind word -> (object kinds it accepts, 2-D outlines the head camera may see
#: them as). The outlines are a soft preference only: an oblique view distorts them.
KIND_WORDS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "cube": (("cube",), ("square", "rectangle")),
    "block": (("cube", "box"), ("square", "rectangle")),
    "box": (("box",), ("rectangle", "square")),
    "cylinder": (("cylinder", "can"), ("rectangle", "square", "circle")),
    "disc": (("disc",), ("circle", "rectangle")),
    "disk": (("disc",), ("circle", "rectangle")),
    "prism": (("prism",), ("triangle",)),
    "triangle": (("prism",), ("triangle",)),
    "sphere": (("sphere", "ball"), ("circle",)),
    "ball": (("ball", "sphere"), ("circle",)),
    "can": (("can",), ("rectangle",)),
    "mug": (("mug",), ("rectangle", "square")),
    "cup": (("mug",), ("rectangle", "square")),
    "banana": (("banana",), ("rectangle",)),
    "round": (_ROUND, ("circle",)),
    "object": (OBJECT_KINDS, ()),
    "thing": (OBJECT_KINDS, ()),
}

#: What vision saw -> the kind word for it. 3-D kinds name themselves; a 2-D
#: outline names the widest kind word it is consistent with (a circle may be a
#: disc, a ball, a can ... seen from above or afar, so it is "round").
SEEN_TO_KIND: dict[str, str] = {
    **{k: k for k in OBJECT_KINDS},
    "square": "cube",
    "rectangle": "block",
    "circle": "round",
    "triangle": "prism",
}

#: Concept names of the lexicon (and their plural-free aliases) -> kind words.
_CONCEPT_TO_KIND: dict[str, str] = {"cup": "mug", "glass": "mug", "disk": "disc",
                                    "block": "block", "toy_ball": "ball"}

_INTENT_VERBS = {Intent.GRIP: "grip", Intent.BRING: "bring", Intent.PUT: "put",
                 Intent.FIND: "point", Intent.LOOK: "point", Intent.TRACK: "track"}

#: Places the robot knows by default (the simulator's placement points).
DEFAULT_PLACES: tuple[str, ...] = ("table", "tray", "user")


def kind_word(obj: ObjectDescription) -> str | None:
    """The kind word an object description names: the user's own noun, the
    concept, then the shape (through :data:`SEEN_TO_KIND`); None if none."""
    for name in (obj.word, obj.type):
        if name in KIND_WORDS:
            return name
        if name in _CONCEPT_TO_KIND:
            return _CONCEPT_TO_KIND[name]
    if obj.shape in SEEN_TO_KIND:
        return SEEN_TO_KIND[obj.shape]
    return None


def seen_kind(kind: str | None, shape: str | None = None) -> str | None:
    """The kind word for what vision saw: its 3-D ``kind`` when known, else its 2-D ``shape``."""
    return SEEN_TO_KIND.get(kind or "") or SEEN_TO_KIND.get(shape or "")


@dataclass(frozen=True)
class Target:
    """What to act on and what to do: ``verb`` (grip, bring, put, point, track),
    the object's ``colour`` and ``kind`` word (either may be None, not both),
    and for "put" / "bring" the placement point."""

    verb: str
    colour: str | None
    kind: str | None
    place: str | None = None

    def __post_init__(self) -> None:
        if self.kind is not None and self.kind not in KIND_WORDS:
            raise ValueError(f"unknown object word {self.kind!r}; known: "
                             f"{', '.join(sorted(KIND_WORDS))}")
        if self.colour is None and self.kind is None:
            raise ValueError("a target needs a colour or an object word")

    @property
    def kinds(self) -> tuple[str, ...]:
        """The object kinds this target accepts (every kind when no word was given)."""
        return KIND_WORDS[self.kind][0] if self.kind else OBJECT_KINDS

    @property
    def outlines(self) -> tuple[str, ...]:
        """2-D outlines the head camera may see it as (a preference)."""
        return KIND_WORDS[self.kind][1] if self.kind else ()

    def accepts(self, kind: str | None) -> bool | None:
        """Whether a seen object of ``kind`` fits; None when the kind is unknown."""
        if kind is None:
            return None
        return kind in self.kinds

    @property
    def target(self) -> str:
        """The object as words, e.g. "red cube"."""
        return " ".join(w for w in (self.colour, self.kind or "object") if w)

    @property
    def text(self) -> str:
        """The task as a sentence, e.g. "put the red cube on the table"."""
        verb = {"point": "point at"}.get(self.verb, self.verb)
        if self.place is None or self.verb == "bring":
            return f"{verb} the {self.target}"
        preposition = {"table": "on", "tray": "in"}.get(self.place, "to")
        return f"{verb} the {self.target} {preposition} the {self.place}"

    def but(self, **changes) -> Target:
        """A copy with some fields changed."""
        from dataclasses import replace

        return replace(self, **changes)

    @classmethod
    def from_command(cls, command: Command, *, places: tuple[str, ...] = DEFAULT_PLACES
                     ) -> Target:
        """The target of a parsed command (English or Arabic).

        Raises
        ------
        ValueError
            If the intent is not grip / bring / put / find / look / track, or
            the object or (for put) a known place is missing; says which.
        """
        verb = _INTENT_VERBS.get(command.intent)
        if verb is None:
            raise ValueError(f"command {command.text!r} is a {command.intent.value!r}, not "
                             "grip / bring / put / point / track")
        obj = command.object
        kind = kind_word(obj)
        colour = obj.colour if obj.colour not in ("grey", "gray") else None
        problems = []
        if colour is None and kind is None:
            problems.append(f"no colour and no object the robot knows (type {obj.type!r}, "
                            f"shape {obj.shape!r}; known: {', '.join(sorted(KIND_WORDS))})")
        place = command.target_place or obj.place
        if verb == "bring":
            place = "user"
        elif verb != "put":
            place = None
        elif place not in places:
            problems.append(f"no known place (got {place!r}; known: {', '.join(places)})")
        if problems:
            raise ValueError(f"cannot run {command.text!r}: " + "; ".join(problems))
        return cls(verb=verb, colour=colour, kind=kind, place=place)

    @classmethod
    def parse(cls, text: str, *, places: tuple[str, ...] = DEFAULT_PLACES) -> Target:
        """:meth:`from_command` of :func:`teachbot.language.parse` (English or Arabic)."""
        from teachbot.language import parse

        if not isinstance(text, str):
            raise ValueError(f"a task must be text, got {type(text).__name__}")
        return cls.from_command(parse(text), places=places)


#: The name the grip skill used; one target type serves every skill.
GripTask = Target


def task_from_command(command: Command, *, places: tuple[str, ...] = DEFAULT_PLACES) -> Target:
    """:meth:`Target.from_command` (kept for callers of the grip skill's name)."""
    return Target.from_command(command, places=places)


__all__ = [
    "DEFAULT_PLACES",
    "KIND_WORDS",
    "OBJECT_KINDS",
    "SEEN_TO_KIND",
    "GripTask",
    "Target",
    "kind_word",
    "seen_kind",
    "task_from_command",
]
