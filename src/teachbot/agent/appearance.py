"""The robot's memory of how taught objects look, from its own camera
(seed 002): :class:`CameraAppearance` is the dialogue's
:class:`~teachbot.dialogue.ports.AppearancePort`. Teaching takes several views
with the arm camera (:func:`teachbot.agent.skills.views.take_views`) and trains
the hybrid ensemble on them; recognising takes a few new views and lets the
ensemble decide, with a calibrated "unknown" and the taught colour as a soft
prior (:mod:`teachbot.agent.recognition` has the view-taking's parts).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from teachbot.agent.recognition import (
    ViewParams,
    ViewSet,
    locate,
)
from teachbot.agent.skills.views import ClearanceParams, take_views
from teachbot.dialogue.ports import SeenObject
from teachbot.learning.ensemble import UNKNOWN, HybridEnsemble, seed_learners
from teachbot.learning.novelty import NoveltyParams
from teachbot.robot.base import Robot
from teachbot.types import RoiPic

if TYPE_CHECKING:
    from teachbot.knowledge.appearance import AppearanceMemory

#: The calibrated "unknown" of the camera ensemble, tuned on evaluation seeds
#: 0-39 (``teachbot evaluate recognition --first 0 --seeds 40``) and checked on
#: 1000-1029: every feature type must find the view near the label's own views
#: (``combine="max"``). The 3-D shape from the depth points (``shape3d``,
#: :mod:`teachbot.learning.shape3d`) carries the "unknown" for objects of the
#: taught colour: 1.6 times its leave-one-out radius (taught views scored at most
#: 0.8 on seeds 1000-1029, untaught ones at least 1.7); colour & texture, at 8
#: times, refuses other colours (they score 29 and more). TinyPic (12 times) and
#: the silhouette (3 times) vary most with the viewpoint and are only backstops
#: (before the 3-D feature they had to carry the unknown and refused taught
#: spheres and prisms). Spreads and radii have floors (one pixel of silhouette
#: size is about 0.03 in its log units, 3-D lengths and shares about the same),
#: so an object whose taught views were all alike is not held to its own
#: quantisation.
CAMERA_NOVELTY = NoveltyParams(
    combine="max",
    margin=1.0,
    weights=(("colour_texture", 1.0), ("tiny_pic", 1.0), ("silhouette", 1.0),
             ("shape3d", 1.0)),
    margins=(("colour_texture", 8.0), ("tiny_pic", 12.0), ("silhouette", 3.0),
             ("shape3d", 1.6)),
    min_spread=(("colour_texture", 0.01), ("tiny_pic", 0.02), ("silhouette", 0.03),
                ("shape3d", 0.03)),
    min_radius=0.6,
)
#: Vote weights g of the camera ensemble's learner types (seed 002 eq. 1): on the
#: tuning seeds the silhouette learners told the same-colour pairs apart in 40/40
#: cases, TinyPic 37/40, colour & texture 30/40 and the ORB keypoint hash 22/40
#: (left out); the 3-D shape learners weigh as much as the silhouette's.
CAMERA_WEIGHTS = {"colour_texture": 0.5, "tiny_pic": 1.0, "silhouette": 2.0, "shape3d": 2.0}


#: Feature types left out when the views have no depth points.
NO_DEPTH = ("shape3d",)


def camera_ensemble() -> HybridEnsemble:
    """The hybrid ensemble for views from the robot's own camera: the seed's
    colour & texture and TinyPic learners plus three silhouette and three 3-D
    shape learners, with :data:`CAMERA_WEIGHTS` and the calibrated "unknown"
    :data:`CAMERA_NOVELTY`."""
    learners = seed_learners(keypoint=0, silhouette=3, shape3d=3, weights=CAMERA_WEIGHTS)
    return HybridEnsemble(learners, novelty=CAMERA_NOVELTY)


@dataclass(frozen=True)
class RecognitionParams:
    """Parameters of :class:`CameraAppearance`.

    Attributes
    ----------
    views : ViewParams
        How views are taken.
    colour_prior : float
        Prior weight of a label never taught with the object's colour (1: no
        prior); the ensemble's vote is multiplied by it, so colour can tip a
        close vote but never overrule a clear one or the "unknown".
    clearance : ClearanceParams
        How far the view-taking keeps from the other objects (the settings'
        ``[views]`` section, :class:`teachbot.agent.skills.config.SkillParams`).
    """

    views: ViewParams = field(default_factory=ViewParams)
    clearance: ClearanceParams = field(default_factory=ClearanceParams)
    colour_prior: float = 0.5

    def __post_init__(self) -> None:
        if not 0.0 <= self.colour_prior <= 1.0:
            raise ValueError(f"colour_prior must be in [0, 1], got {self.colour_prior}")


class CameraAppearance:
    """An :class:`~teachbot.dialogue.ports.AppearancePort` that learns from the
    robot's own camera views and decides with a calibrated "unknown".

    ``learn`` takes :attr:`RecognitionParams.views` views of the object with
    the arm camera (:func:`take_views`) and trains the ensemble on them;
    ``recognise`` takes a few new views and returns ``(label, confidence)``, or
    None when the object is none of the taught ones (or nothing is taught).
    Without a robot (a still image) the perception's RoiPic of the object is
    the one view.

    Parameters
    ----------
    perception : RegionPerception, optional
        Its ``regions`` give the fallback view (``obj.features[0]`` indexes them).
    colours_of : callable, optional
        ``label -> colours`` remembered for the label (the knowledge store);
        the colours the object had when taught here are added.
    path : path, optional
        The appearance file (:func:`teachbot.knowledge.appearance.appearance_path`);
        None keeps the memory in this process.
    robot : Robot, optional
        The body whose cameras and arm take the views.
    params : RecognitionParams, optional
    ensemble_factory : callable
        Builds the empty ensemble (:func:`camera_ensemble`).
    """

    #: Its None means "not one of the taught objects", decided by the ensemble.
    decides_unknown = True

    def __init__(
        self,
        perception: object | None = None,
        *,
        colours_of: Callable[[str], set[str | None]] | None = None,
        path: str | Path | None = None,
        robot: Robot | None = None,
        params: RecognitionParams | None = None,
        ensemble_factory: Callable[[], HybridEnsemble] = camera_ensemble,
    ) -> None:
        self.perception = perception
        self.colours_of = colours_of
        self.robot = robot
        self.params = params or RecognitionParams()
        self.load_error: str | None = None
        self.memory: AppearanceMemory | None = None
        self._taught_colours: dict[str, set[str | None]] = {}
        self._cache: dict[tuple, tuple[str, float] | None] = {}
        self._lessons = 0
        self.last_views: ViewSet | None = None
        from teachbot.knowledge.appearance import AppearanceMemory

        if path is not None:
            try:
                self.memory = AppearanceMemory(path, ensemble_factory=ensemble_factory)
            except ValueError as exc:  # a damaged file: keep it, learn in memory only
                self.load_error = str(exc)
        #: The taught views and their looks (the file's memory, or one in this process).
        self.taught = (self.memory if self.memory is not None
                       else AppearanceMemory(None, ensemble_factory=ensemble_factory))
        if self.ensemble.novelty_params is None:
            # a file from before the calibrated "unknown": calibrate on what it stores
            stored = set(self.ensemble.memory) or set(self.ensemble.feature_names)
            weights = tuple(p for p in CAMERA_NOVELTY.weights if p[0] in stored)
            if weights:
                self.ensemble.set_novelty(NoveltyParams(
                    combine=CAMERA_NOVELTY.combine, margin=CAMERA_NOVELTY.margin,
                    weights=weights, margins=CAMERA_NOVELTY.margins))

    @property
    def ensemble(self) -> HybridEnsemble:
        """The trained ensemble (a new one after the last view is forgotten)."""
        return self.taught.ensemble

    @property
    def labels(self) -> list[str]:
        """The objects taught so far."""
        return [str(c) for c in self.ensemble.classes_]

    def _region_view(self, obj: SeenObject) -> list[RoiPic]:
        regions = getattr(self.perception, "regions", None)
        if not obj.features or not regions:
            return []
        index = obj.features[0]
        if isinstance(index, int) and 0 <= index < len(regions):
            return [regions[index].roi]
        return []

    def views_of(self, obj: SeenObject, *, recognise: bool = False) -> list[RoiPic]:
        """Views of ``obj``: the arm camera's when there is a robot, else the perception's."""
        if self.robot is not None:
            centre = locate(self.robot, obj, params=self.params.views)
            if centre is not None:
                self.last_views = take_views(self.robot, centre, params=self.params.views,
                                             recognise=recognise,
                                             clearance=self.params.clearance)
                if self.last_views.rois:
                    return self.last_views.rois
        return self._region_view(obj)

    def learn(self, obj: SeenObject, label: str) -> str | None:
        """Take views of ``obj``, teach them as ``label`` and save; the reference
        ``camera:<label>:<views of label>``, or None when no view could be taken."""
        rois = self.views_of(obj)
        if not rois:
            return None
        return self.learn_views(rois, label, colour=obj.colour, shape=obj.shape)

    @staticmethod
    def _look(obj: SeenObject) -> str:
        from teachbot.knowledge.appearance import look_key

        return look_key(obj.colour, obj.shape)

    def learn_views(self, rois: Sequence[RoiPic], label: str, *, colour: str | None = None,
                    shape: str | None = None) -> str:
        """Teach views already taken as ``label`` (of an object of ``colour`` and
        2-D ``shape``, its look) and save; the reference
        ``camera:<label>:<views of label>``."""
        from teachbot.knowledge.appearance import look_key

        self.taught.learn(list(rois), label, look=look_key(colour, shape))
        self._taught_colours.setdefault(label, set()).add(colour)
        self._changed()
        return f"camera:{label}:{int((self.ensemble.labels == label).sum())}"

    def unlearn(self, obj: SeenObject, label: str) -> None:
        """Forget that ``obj``'s look is ``label``: the views taught as ``label``
        from an object of its colour and shape are dropped and the ensemble
        retrained (and saved), so that object is not recognised any more (the
        remembered object was forgotten, or the teacher corrected the label)."""
        if self.taught.forget(label, self._look(obj)):
            self._forget_colour(label, obj.colour)
            self._changed()

    def relabel(self, obj: SeenObject, old: str, new: str) -> None:
        """The views taught as ``old`` from an object of ``obj``'s look are
        ``new`` from now on (the remembered object was renamed); retrained and saved."""
        if self.taught.relabel(old, new, self._look(obj)):
            self._forget_colour(old, obj.colour)
            self._taught_colours.setdefault(new, set()).add(obj.colour)
            self._changed()

    def _forget_colour(self, label: str, colour: str | None) -> None:
        """Drop ``colour`` from the label's taught colours unless a view of it is left."""
        from teachbot.knowledge.appearance import ANY_LOOK, look_colour

        left = self.taught.views_of(label)
        if not left.any():
            self._taught_colours.pop(label, None)
            return
        kept = {look_colour(k) for k, v in zip(self.taught.looks, left, strict=True) if v}
        if colour not in kept and ANY_LOOK not in self.taught.looks:
            self._taught_colours.get(label, set()).discard(colour)

    def _changed(self) -> None:
        self._lessons += 1
        self._cache.clear()

    def recognise_views(self, rois: Sequence[RoiPic], *, colour: str | None = None
                        ) -> tuple[str, float] | None:
        """``(label, confidence)`` of views already taken of one object of ``colour``,
        or None: unknown, or nothing taught."""
        if self.ensemble.labels.size == 0 or not rois:
            return None
        # a view without depth (the perception's region) has no 3-D shape to compare
        skip = () if any(getattr(r, "points", None) is not None for r in rois) else NO_DEPTH
        label, conf = self.ensemble.classify_views(list(rois), prior=self._prior(colour),
                                                   skip_features=skip)
        return None if label == UNKNOWN else (label, conf)

    def _prior(self, colour: str | None) -> dict[str, float] | None:
        if colour is None or self.params.colour_prior >= 1.0:
            return None
        prior = {}
        for label in self.labels:
            colours = set(self._taught_colours.get(label, set()))
            if self.colours_of is not None:
                colours |= set(self.colours_of(label))
            colours.discard(None)
            prior[label] = 1.0 if not colours or colour in colours else self.params.colour_prior
        return prior

    def _key(self, obj: SeenObject) -> tuple:
        pose = () if self.robot is None else tuple(round(v, 2) for v in self.robot.base_pose())
        return (obj.id, round(obj.position[0], 2), round(obj.position[1], 2), pose,
                self._lessons)

    def recognise(self, obj: SeenObject) -> tuple[str, float] | None:
        """``(label, confidence)`` of ``obj``, or None: unknown, no view, or nothing taught.

        Answers are remembered per object, robot pose and lesson count (the
        dialogue asks several times in one turn; each look moves the arm)."""
        if self.ensemble.labels.size == 0:
            return None
        key = self._key(obj)
        if key not in self._cache:
            rois = self.views_of(obj, recognise=True)
            # the look moved the arm, not the base: the key before the look still holds
            self._cache[key] = self.recognise_views(rois, colour=obj.colour)
        return self._cache[key]


def camera_appearance_for(
    perception: object,
    store: object,
    db_url: str,
    *,
    robot: Robot | None = None,
    params: RecognitionParams | None = None,
) -> CameraAppearance:
    """The successor of ``controller._ensemble_for``: a :class:`CameraAppearance`
    saved beside a SQLite database (kept in memory for other databases), with
    the colours each label was taught with from the knowledge store.

    Parameters
    ----------
    perception : RegionPerception
    store : KnowledgeStore
        Its ``objects(type=label, include_subtypes=False)`` give the colours.
    db_url : str
    robot : Robot, optional
        The simulated (or real) robot whose arm camera takes the views; None
        for a still image (the perception's RoiPic is the one view).
    """
    from teachbot.knowledge.appearance import appearance_path

    path: Path | None
    try:
        path = appearance_path(db_url)
    except ValueError:  # in-memory or server database: keep the memory in this process
        path = None

    def colours_of(label: str) -> set[str | None]:
        return {o.colour for o in store.objects(type=label, include_subtypes=False)}

    return CameraAppearance(perception, colours_of=colours_of, path=path, robot=robot,
                            params=params)
