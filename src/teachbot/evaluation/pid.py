"""``teachbot evaluate pid``: the servo PID table of docs/EVALUATION.md.

Step metrics of seed 001's gains under each reading of eq. 8/10 (continuous
ideal, gains per sample at 1 ms and 10 ms, gains in continuous units sampled),
positional vs incremental, and the project's tuned gains; writes the step plot
(default ``docs/images/pid_step.png``). The rows are measured in
:mod:`~teachbot.evaluation.pid_steps`, the MuJoCo joint steps (``sim``) in
:mod:`~teachbot.evaluation.pid_sim`, the plot in :mod:`~teachbot.evaluation.pid_plot`;
:mod:`teachbot.interfaces.evaluate.pid` parses the options and prints.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from teachbot.config import Settings
from teachbot.evaluation.control_common import check_positive, strict_json
from teachbot.evaluation.pid_steps import SEED_FIG7, run_pid
from teachbot.evaluation.progress import Progress

__all__ = ["DEFAULT_PLOT", "SEED_FIG7", "PidParams", "PidReport", "evaluate_pid"]

DEFAULT_PLOT = Path("docs/images/pid_step.png")


@dataclass(frozen=True)
class PidParams:
    """What ``evaluate pid`` measures.

    Parameters
    ----------
    duration : float
        Seconds simulated for the sampled loops.
    u_max : float
        Actuator limit |u| of the tuned loops.
    load : float
        Size of the load step applied after the step settles (plant input units).
    tune_iterations : int
        Differential-evolution generations of the tuner (>= 1).
    plot : Path or None
        Where to write the step plot; None: no plot.
    sim : bool
        Also step each arm joint in MuJoCo under the PID servo loop.
    """

    duration: float = 5.0
    u_max: float = 10.0
    load: float = 2.0
    tune_iterations: int = 40
    plot: Path | None = DEFAULT_PLOT
    sim: bool = False

    def __post_init__(self) -> None:
        check_positive(self, "tune_iterations")
        for name in ("duration", "u_max", "load"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ValueError(f"{name} must be a number, got {value!r}")
        if not np.isfinite(self.duration) or self.duration <= 0:
            raise ValueError(f"duration must be a positive number of seconds, "
                             f"got {self.duration!r}")
        if not np.isfinite(self.u_max) or self.u_max <= 0:
            raise ValueError(f"u_max must be a positive number, got {self.u_max!r}")
        if not np.isfinite(self.load):
            raise ValueError(f"load must be a finite number, got {self.load!r}")


@dataclass(frozen=True)
class PidReport:
    """Step metrics per loop (``rows``), the MuJoCo joint steps (``sim_rows``) and the
    plot written."""

    plant: str
    seed_fig7: dict[str, float]
    rows: list[dict[str, Any]]
    sim_rows: list[dict[str, Any]] = field(default_factory=list)
    plot: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """The ``--json`` object (strict JSON: inf and nan as None)."""
        return strict_json(dataclasses.asdict(self))


def evaluate_pid(params: PidParams, settings: Settings | None = None, *,
                 progress: Progress | None = None) -> PidReport:
    """The servo PID table of docs/EVALUATION.md (see the module's docstring).

    Parameters
    ----------
    params : PidParams
    settings : Settings, optional
        Not read; taken like every area's.
    progress : callable, optional
        ``progress(stage, done, total)``, stage ``"pid"``.

    Returns
    -------
    PidReport
    """
    return PidReport(**run_pid(params, progress))
