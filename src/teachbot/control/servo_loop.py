"""The seed's servo loop for a set of joints: one discrete PID per joint at 1 kHz.

Each joint is the plant ``G(s) = 400 / (s^2 + 50 s)`` of seed 001 eq. 26 (a
robot realises it, e.g. the simulator through armature, damping and motor
gear). The loop reads the joint positions every ``dt``, runs one
:class:`~teachbot.control.pid.PositionalPID` (eq. 8) or
:class:`~teachbot.control.pid.IncrementalPID` (eq. 10) per joint against its
set point, and returns the plant inputs ``u`` (a command voltage, clamped to
``|u| <= u_limit``), held until the next sample (a zero-order hold).

The default gains are the project's tuner's (:func:`teachbot.control.tuning.tune_pid`,
ITAE of a unit step plus a load step under ``|u| <= 10`` at 1 ms; the
"ITAE + load step" row of ``teachbot evaluate pid``), stored as
:data:`TUNED_SERVO_GAINS` so building a robot does not run a 6 s optimisation;
:func:`retune` reproduces them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from teachbot.control.pid import IncrementalPID, PositionalPID

__all__ = [
    "TUNED_INCREMENTAL_GAINS",
    "TUNED_SERVO_GAINS",
    "TUNER_OPTIONS",
    "JointServoLoop",
    "ServoLoopConfig",
    "retune",
]

PIDForm = Literal["positional", "incremental"]

TUNER_OPTIONS: dict[str, object] = {
    "dt": 0.001, "output_limits": (-10.0, 10.0), "maxiter": 40, "seed": 0, "load_step": -2.0,
}
"""Options of :func:`~teachbot.control.tuning.tune_pid` that gave :data:`TUNED_SERVO_GAINS`
(those of ``teachbot evaluate pid``'s load-aware 1 ms row)."""

TUNED_SERVO_GAINS: tuple[float, float, float] = (99.79603008163825, 786.2463888662403,
                                                  0.69241837521823)
"""``(Kp, Ki [1/s], Kd [s])`` found by the tuner with :data:`TUNER_OPTIONS` on 400/(s^2+50s)
for the positional form. Unit step: rise 20.2 ms, overshoot 1.80 %, 2 % settling 32.6 ms."""

TUNED_INCREMENTAL_GAINS: tuple[float, float, float] = (30.6692279859036, 999.9999999999998,
                                                        0.24462155250070533)
"""The same tuning for the incremental form (eq. 10): under ``|u| <= 10`` it loses the
clamped part of each P increment, so it needs other gains (the positional ones give a
258 ms rise). Unit step: rise 29.5 ms, overshoot 1.25 %, 2 % settling 44.9 ms."""


@dataclass(frozen=True)
class ServoLoopConfig:
    """Parameters of the joint servo loop.

    Attributes
    ----------
    kp, ki, kd : float
        PID gains in continuous units (``ki`` 1/s, ``kd`` s); the tuner's for the
        positional form by default (:meth:`tuned` picks them per form).
    dt : float
        Sample time, seconds (1 kHz).
    u_limit : float
        Plant input saturation ``|u| <= u_limit`` (the tuner's actuator limit).
    form : {"positional", "incremental"}
        Seed 001 eq. 8 or eq. 10.
    derivative_on_measurement : bool
        D on ``-y`` (no kick on set-point steps), as the tuner assumed.
    setpoint_weight : float
        Set-point weight b of the P term (1: plain PID).
    """

    kp: float = TUNED_SERVO_GAINS[0]
    ki: float = TUNED_SERVO_GAINS[1]
    kd: float = TUNED_SERVO_GAINS[2]
    dt: float = 0.001
    u_limit: float = 10.0
    form: PIDForm = "positional"
    derivative_on_measurement: bool = True
    setpoint_weight: float = 1.0

    def __post_init__(self) -> None:
        if self.form not in ("positional", "incremental"):
            raise ValueError(f"form must be 'positional' or 'incremental', got {self.form!r}")
        if not self.u_limit > 0:
            raise ValueError(f"u_limit must be positive, got {self.u_limit!r}")

    @classmethod
    def tuned(cls, form: PIDForm = "positional") -> ServoLoopConfig:
        """The loop of ``form`` with the tuner's gains for that form."""
        gains = TUNED_SERVO_GAINS if form == "positional" else TUNED_INCREMENTAL_GAINS
        return cls(*gains, form=form)

    def make_pid(self) -> PositionalPID | IncrementalPID:
        """A fresh controller of this form and these gains."""
        cls = PositionalPID if self.form == "positional" else IncrementalPID
        return cls(self.kp, self.ki, self.kd, dt=self.dt,
                   output_limits=(-self.u_limit, self.u_limit),
                   derivative_on_measurement=self.derivative_on_measurement,
                   setpoint_weight=self.setpoint_weight)


class JointServoLoop:
    """One PID per joint; :meth:`update` is one 1 kHz sample of all of them.

    Parameters
    ----------
    joints : sequence of str
        Joint names, in the order of the position / set-point arrays.
    config : ServoLoopConfig
    """

    def __init__(self, joints: Sequence[str], config: ServoLoopConfig | None = None) -> None:
        if not joints:
            raise ValueError("a servo loop needs at least one joint")
        self.joints = tuple(joints)
        self.config = config or ServoLoopConfig()
        self._pids = [self.config.make_pid() for _ in self.joints]
        self.setpoints = np.zeros(len(self.joints))
        self.output = np.zeros(len(self.joints))

    def index(self, joint: str) -> int:
        try:
            return self.joints.index(joint)
        except ValueError:
            raise ValueError(f"unknown joint {joint!r}; known: {', '.join(self.joints)}") from None

    def reset(self, joint: str | None = None) -> None:
        """Forget the past errors of one joint (or all): for a joint moved without the loop."""
        for i, pid in enumerate(self._pids):
            if joint is None or self.joints[i] == joint:
                pid.reset()
                self.output[i] = pid.output

    def update(self, positions: ArrayLike) -> NDArray[np.float64]:
        """One sample: plant inputs ``u`` for the measured ``positions`` (radians)."""
        y = np.asarray(positions, dtype=float)
        if y.shape != self.setpoints.shape:
            raise ValueError(f"need {len(self.joints)} positions, got shape {y.shape}")
        # plain floats: numpy scalar indexing would cost more than the PID itself
        self.output[:] = [pid.update(sp, v) for pid, sp, v
                          in zip(self._pids, self.setpoints.tolist(), y.tolist(), strict=True)]
        return self.output


def retune(**overrides: object) -> tuple[float, float, float]:
    """Run the tuner with :data:`TUNER_OPTIONS` (plus ``overrides``) on the seed's plant.

    About 6 s; ``retune() == TUNED_SERVO_GAINS`` and
    ``retune(form="incremental") == TUNED_INCREMENTAL_GAINS`` up to float round-off.
    """
    from teachbot.control.servo import servo_plant
    from teachbot.control.tuning import tune_pid

    options = {**TUNER_OPTIONS, **overrides}
    return tune_pid(servo_plant(), **options).gains  # type: ignore[arg-type]
