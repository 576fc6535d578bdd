"""The typed report of ``evaluate grasp``: one :class:`GraspEpisode` per scene, the
totals as :class:`GraspReport` fields, the simulator's model checks and (when asked)
centring learnt in the simulator; ``to_dict()`` is the ``--json`` object."""

from __future__ import annotations

from collections import Counter, defaultdict
from dataclasses import dataclass
from typing import Any

import numpy as np

from teachbot.evaluation.figures import as_json, optional

SEED_BEST_Q = 0.960
GOAL_SUCCESS = 0.95


@dataclass(frozen=True)
class GraspEpisode:
    """One scene's task, judged by the simulator's ground truth."""

    seed: int
    task: str
    success: bool
    cause: str | None
    believed: bool
    sim_seconds: float
    wall_seconds: float
    centring_steps: int
    displaced: dict[str, float]
    """Other objects moved more than 2 cm, name -> metres."""
    others: int
    position_error: float | None
    """The robot's final object position against the truth, metres (None: no estimate)."""


@dataclass(frozen=True)
class RoiRow:
    """RoI quality of one visible object in a scene's first head-camera frame."""

    seed: int
    object: str
    kind: str
    colour: str
    q: float
    q_all: float
    found: bool
    pixels: int


@dataclass(frozen=True)
class ModelChecks:
    """How well the simulator matches its models (see ``grasp.model_checks``)."""

    open_loop_error_pct: dict[str, float]
    closed_loop_error_pct: dict[str, float]
    fk_max_error_m: float
    fk_configurations: int


@dataclass(frozen=True)
class SimTracking:
    """Centring learnt inside the simulator's tracking env, guided vs unguided."""

    seeds: int
    max_episodes: int
    teacher_budget: int
    guided_episodes_mean: float
    unguided_episodes_mean: float
    guided_episodes_std: float
    unguided_episodes_std: float
    guided_optimal: int
    unguided_optimal: int
    episodes: dict[str, list[int]]
    shipped_policy_in_sim: dict[str, Any]


def _mean(values: list[float]) -> float:
    return float(np.mean(values)) if values else float("nan")


@dataclass(frozen=True)
class GraspReport:
    """Grasp success and its causes, RoI quality q, the model checks (and tracking).

    The fields are the ``--json`` object's keys in order; ``tracking`` is left out
    unless asked, ``model_checks`` until measured.
    """

    scenes: int
    first_seed: int
    layout: str
    mono: bool
    objects: int | None
    spacing: float
    success_rate: float
    goal_success_rate: float
    failures: dict[str, int]
    success_by_task: dict[str, float]
    false_beliefs: int
    displaced_objects: int
    """Other objects moved > 2 cm by a task (ground truth), over all tasks."""
    displaced_object_rate: float
    tasks_displacing: float
    mean_sim_seconds: float
    mean_wall_seconds: float
    mean_centring_steps: float
    mean_position_error_m: float
    max_position_error_m: float
    roi_q_mean: float
    roi_q_median: float
    roi_q_all_colours_mean: float
    roi_objects: int
    roi_found_rate: float
    roi_q_by_kind: dict[str, float]
    roi_q_by_colour: dict[str, float]
    roi_q_mean_boxes_400px_up: float
    roi_objects_400px_up: int
    seed_best_q: float
    wall_seconds: float
    episodes: list[GraspEpisode]
    tracking: SimTracking | None = optional()
    model_checks: ModelChecks | None = optional()

    @classmethod
    def of(cls, episodes: list[GraspEpisode], rois: list[RoiRow], *, first: int,
           n_scenes: int, layout: str, mono: bool, n_objects: int | None, spacing: float,
           wall_seconds: float) -> GraspReport:
        """The totals of ``episodes`` and ``rois`` (no tracking, no model checks yet)."""
        errors = [e.position_error for e in episodes if e.position_error is not None]
        by_verb: dict[str, list[bool]] = defaultdict(list)
        for e in episodes:
            by_verb[e.task.split()[0]].append(e.success)
        by_kind: dict[str, list[float]] = defaultdict(list)
        by_colour: dict[str, list[float]] = defaultdict(list)
        for r in rois:
            by_kind[r.kind].append(r.q)
            by_colour[r.colour].append(r.q)
        big = [r.q for r in rois if r.pixels >= 400]
        qs = [r.q for r in rois]
        displaced = sum(len(e.displaced) for e in episodes)
        return cls(
            scenes=n_scenes, first_seed=first, layout=layout, mono=mono, objects=n_objects,
            spacing=spacing,
            success_rate=sum(e.success for e in episodes) / max(n_scenes, 1),
            goal_success_rate=GOAL_SUCCESS,
            failures=dict(Counter(e.cause for e in episodes if not e.success)),
            success_by_task={v: sum(s) / len(s) for v, s in sorted(by_verb.items())},
            false_beliefs=sum(e.believed != e.success for e in episodes),
            displaced_objects=displaced,
            displaced_object_rate=displaced / max(sum(e.others for e in episodes), 1),
            tasks_displacing=sum(bool(e.displaced) for e in episodes) / max(n_scenes, 1),
            mean_sim_seconds=float(np.mean([e.sim_seconds for e in episodes])),
            mean_wall_seconds=float(np.mean([e.wall_seconds for e in episodes])),
            mean_centring_steps=float(np.mean([e.centring_steps for e in episodes])),
            mean_position_error_m=_mean(errors),
            max_position_error_m=float(np.max(errors)) if errors else float("nan"),
            roi_q_mean=_mean(qs),
            roi_q_median=float(np.median(qs)) if qs else float("nan"),
            roi_q_all_colours_mean=_mean([r.q_all for r in rois]),
            roi_objects=len(qs),
            roi_found_rate=float(np.mean([r.found for r in rois])) if rois else 0.0,
            roi_q_by_kind={k: float(np.mean(v)) for k, v in sorted(by_kind.items())},
            roi_q_by_colour={k: float(np.mean(v)) for k, v in sorted(by_colour.items())},
            roi_q_mean_boxes_400px_up=_mean(big),
            roi_objects_400px_up=len(big),
            seed_best_q=SEED_BEST_Q,
            wall_seconds=wall_seconds,
            episodes=episodes,
        )

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object (nan stays nan, as before)."""
        out: dict[str, Any] = as_json(self)
        return out
