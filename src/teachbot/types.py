"""Small shared dataclasses used across layers.

Conventions
-----------
* Images handed between layers are RGB ``uint8`` arrays of shape ``(H, W, 3)``
  unless a name says otherwise (``bgr``, ``grey``). OpenCV's BGR order is only
  used inside functions that say so.
* Boxes are ``(x, y, w, h)`` in pixels, ``x`` to the right, ``y`` down.
* Hue, saturation and value are in ``[0, 1]`` (seed 000, Table 1).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

BBox = tuple[int, int, int, int]


@dataclass(frozen=True)
class RoiPic:
    """A region of interest cut out of a frame (seed 002 "RoiPic").

    Attributes
    ----------
    image : ndarray
        RGB uint8 crop of the bounding box, shape ``(h, w, 3)``.
    mask : ndarray
        Boolean object mask of the same ``(h, w)``: True on the object.
    """

    image: np.ndarray
    mask: np.ndarray


@dataclass
class Region:
    """One object found in a frame by colour-first extraction.

    Attributes
    ----------
    bbox : (x, y, w, h)
        Axis-aligned bounding box in frame pixels.
    centroid : (x, y)
        Centre of mass of the region's mask, frame pixels (float).
    area : float
        Mask area in pixels (holes excluded).
    contour : ndarray
        Outer boundary, ``(N, 2)`` int32 points ``(x, y)`` in frame pixels.
    holes : list of ndarray
        Boundaries of holes inside the region, each ``(N, 2)`` int32.
    colour : str
        Colour name by pixel vote (see :mod:`teachbot.vision.colour`).
    colour_confidence : float
        Share of the region's pixels that voted for ``colour``, in [0, 1].
    roi : RoiPic
        The cropped picture and mask.
    shape : str or None
        Shape label once a shape classifier ran ("circle", "square",
        "rectangle", "triangle", "unknown").
    shape_confidence : float
        Confidence of ``shape`` in [0, 1]; 0 when no classifier ran.
    children : list of int
        Indices (into the same region list) of regions fully inside this one.
    kind : str or None
        3-D object kind when an RGB-D step ran ("cube", "cylinder", "mug" ...);
        ``shape`` stays the 2-D outline name.
    kind_confidence : float
        Confidence of ``kind`` in [0, 1]; 0 when no kind step ran.
    """

    bbox: BBox
    centroid: tuple[float, float]
    area: float
    contour: np.ndarray
    holes: list[np.ndarray]
    colour: str
    colour_confidence: float
    roi: RoiPic
    shape: str | None = None
    shape_confidence: float = 0.0
    children: list[int] = field(default_factory=list)
    kind: str | None = None
    kind_confidence: float = 0.0

    def mask_in_frame(self, frame_shape: tuple[int, ...]) -> np.ndarray:
        """The region's boolean mask pasted into an all-False frame-sized array."""
        full = np.zeros(frame_shape[:2], dtype=bool)
        x, y, w, h = self.bbox
        full[y : y + h, x : x + w] = self.roi.mask
        return full


class Intent(StrEnum):
    """What an utterance asks for (seed 000 §2B, seed 002 §2)."""

    LOOK = "look"
    FIND = "find"
    BRING = "bring"
    GRIP = "grip"
    RELEASE = "release"
    TRACK = "track"
    DESCRIBE = "describe"
    LEARN = "learn"
    PUT = "put"
    STOP = "stop"
    WHERE = "where"
    WHAT = "what"
    WHAT_COLOUR = "what_colour"
    TEACH = "teach"  # "this is a red ball"
    TELL_PLACE = "tell_place"  # "the ball is in the kitchen"
    YES = "yes"
    NO = "no"
    ANSWER = "answer"  # a bare name or phrase given as an answer
    CANCEL = "cancel"
    DRIVE = "drive"  # base motion by command: "turn left", "move forward 20 cm"
    UNKNOWN = "unknown"


@dataclass
class ObjectDescription:
    """The object an utterance talks about. Unset slots are None.

    ``type`` is the canonical concept name (English lemma, e.g. "ball").
    ``colour`` and ``shape`` are canonical English names from the lexicon.
    ``place`` is a canonical place name ("kitchen", "table").
    ``function`` is what it is used for ("playing"), as in "a ball is used for
    playing". ``category`` is an is-a parent the utterance states or asks
    about ("an apple is a fruit", "is an apple food?").
    """

    type: str | None = None
    colour: str | None = None
    shape: str | None = None
    size: str | None = None
    place: str | None = None
    function: str | None = None
    category: str | None = None
    #: The user's own head noun, as said ("mug" where ``type`` is "cup";
    #: "phone" for a word the robot has no concept for yet). Replies use it.
    word: str | None = None

    def is_empty(self) -> bool:
        return all(
            v is None
            for v in (
                self.type,
                self.colour,
                self.shape,
                self.size,
                self.place,
                self.function,
                self.category,
            )
        )


@dataclass
class SyntaxProblem:
    """Why an utterance did not fit the grammar: never raised, always returned."""

    understood: list[str]
    missing: list[str]
    unknown: list[str]
    message: str


@dataclass
class Command:
    """A parsed utterance."""

    text: str
    language: str  # "en" or "ar"
    intent: Intent
    object: ObjectDescription = field(default_factory=ObjectDescription)
    target_place: str | None = None  # for "put X on the table"
    answer: str | None = None  # for ANSWER / names
    unknown_words: list[str] = field(default_factory=list)
    problem: SyntaxProblem | None = None
    #: Base motion for :attr:`Intent.DRIVE`.
    drive: BaseMotion | None = None
    #: The next command of a sequence ("move to the kitchen and grab the fork"):
    #: the robot does this one, then ``then``.
    then: Command | None = None

    def steps(self) -> list[Command]:
        """This command and every one chained after it, in order."""
        out: list[Command] = []
        node: Command | None = self
        while node is not None:
            out.append(node)
            node = node.then
        return out


@dataclass(frozen=True)
class BaseMotion:
    """A base motion asked for by command (seed 001 §IV.B).

    ``direction`` is one of "forward", "back", "left", "right" (left and right
    turn in place); ``amount`` is metres for forward / back and degrees for a
    turn, or None for the skill's default step.
    """

    direction: str
    amount: float | None = None


@dataclass(frozen=True)
class ActionResult:
    """What an action of the robot did: the only source of a reply about it.

    Attributes
    ----------
    name : str
        The action ("point_at", "grip", "fetch", "put", "release", "track", "drive").
    ok : bool
        True only when the action happened and succeeded.
    cause : str or None
        Why it failed, as a short machine word ("unreachable", "not_holding",
        "not_found", "no_arm", "dropped", ...); None when ok.
    target : str or None
        The id of the object (or the place) it was done to.
    imagined : bool
        True when nothing physical moved (a scripted / imagined scene): a
        reply must say it imagines the action.
    """

    name: str
    ok: bool
    cause: str | None = None
    target: str | None = None
    imagined: bool = False

    def __bool__(self) -> bool:  # lets ``if motion.grip(obj):`` keep meaning success
        return self.ok

    def to_dict(self) -> dict[str, object]:
        return {"name": self.name, "target": self.target, "ok": self.ok, "cause": self.cause,
                "imagined": self.imagined}
