"""Discrete PID controllers in positional (seed 001 eq. 8) and incremental (eq. 10) form.

Both classes take gains in continuous units (``ki`` in 1/s, ``kd`` in s) and
an explicit sample time ``dt``; the seed's per-sample coefficients are
``Ki_seed = ki * dt`` and ``Kd_seed = kd / dt`` (see :func:`from_per_sample`).

Positional form (eq. 8)::

    u_k = Kp e_k + Ki dt sum_{j<=k} e_j + D_k,        D_k = Kd (e_k - e_{k-1}) / dt

Incremental form (eq. 10 = eq. 8 - eq. 9)::

    du_k = Kp (e_k - e_{k-1}) + Ki dt e_k + (D_k - D_{k-1}),   u_k = u_{k-1} + du_k

Without saturation the two give the same output sequence (the derivative
difference ``D_k - D_{k-1}`` is eq. 10's ``Kd [e_k - 2 e_{k-1} + e_{k-2}] / dt``
when unfiltered). They differ under output limits: the incremental form
accumulates the *clamped* output, so it cannot wind up; the positional form
has an explicit anti-windup choice.

Options shared by both:

- ``output_limits=(lo, hi)``: either may be ``None``.
- ``derivative_on_measurement``: the D term uses ``-y`` instead of ``e``, so a
  set-point step gives no derivative kick.
- ``derivative_filter_tau``: first-order low-pass (backward Euler) on the D
  term, time constant in seconds (0 = no filter).
- ``setpoint_weight`` b in [0, 1]: the P term acts on ``b r - y`` (a
  two-degree-of-freedom PID; b = 1 is eq. 8). A smaller b softens the
  response to set-point steps without weakening the rejection of loads.
- ``starting_output``: the constant ``u0`` of eq. 7, the output while the
  error is zero (in the positional form it starts the integral sum).
- Initial state: past errors are 0 (the difference equation with zero initial
  conditions, so the loop equals :func:`teachbot.control.servo.discrete_pid_tf`);
  the past measurement is taken equal to the first measurement, so derivative
  on measurement never kicks on the first sample.
"""

from __future__ import annotations

import math
from typing import Literal

__all__ = [
    "IncrementalPID",
    "PositionalPID",
    "from_per_sample",
    "from_standard_form",
    "to_per_sample",
]

AntiWindup = Literal["clamp", "conditional", "none"]
_ANTI_WINDUP = ("clamp", "conditional", "none")


def from_standard_form(kp: float, ti: float, td: float) -> tuple[float, float, float]:
    """Parallel gains ``(Kp, Kp/Ti, Kp Td)`` of seed 001 eq. 7's ``Kp [e + 1/Ti ∫e + Td de/dt]``.

    ``ti = inf`` means no integral action.
    """
    if not ti > 0 or not td >= 0:
        raise ValueError(f"need Ti > 0 (inf for none) and Td >= 0 seconds, got {ti!r}, {td!r}")
    return kp, (0.0 if ti == float("inf") else kp / ti), kp * td


def from_per_sample(
    kp: float, ki_per_sample: float, kd_per_sample: float, *, dt: float
) -> tuple[float, float, float]:
    """Continuous-unit gains from the seed's per-sample coefficients (eq. 8 as printed)."""
    _check_dt(dt)
    return kp, ki_per_sample / dt, kd_per_sample * dt


def to_per_sample(kp: float, ki: float, kd: float, *, dt: float) -> tuple[float, float, float]:
    """Per-sample coefficients ``(Kp, Ki dt, Kd / dt)`` of continuous-unit gains."""
    _check_dt(dt)
    return kp, ki * dt, kd / dt


def _check_dt(dt: float) -> None:
    if isinstance(dt, bool) or not isinstance(dt, int | float) or not math.isfinite(dt) or dt <= 0:
        raise ValueError(f"dt must be a positive finite number of seconds, got {dt!r}")


def _check_number(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    return float(value)


def _clamp(value: float, lo: float | None, hi: float | None) -> float:
    if hi is not None and value > hi:
        return hi
    if lo is not None and value < lo:
        return lo
    return value


class _PIDBase:
    def __init__(
        self,
        kp: float,
        ki: float,
        kd: float,
        *,
        dt: float,
        output_limits: tuple[float | None, float | None] = (None, None),
        derivative_on_measurement: bool = False,
        derivative_filter_tau: float = 0.0,
        starting_output: float = 0.0,
        setpoint_weight: float = 1.0,
    ) -> None:
        self.kp = _check_number("kp", kp)
        self.ki = _check_number("ki", ki)
        self.kd = _check_number("kd", kd)
        _check_dt(dt)
        self.dt = float(dt)
        try:
            lo, hi = output_limits
        except (TypeError, ValueError):
            raise ValueError(
                f"output_limits must be a pair (lo, hi) of numbers or None, got {output_limits!r}"
            ) from None
        self._lo = None if lo is None else _check_number("output_limits[0]", lo)
        self._hi = None if hi is None else _check_number("output_limits[1]", hi)
        if self._lo is not None and self._hi is not None and self._lo > self._hi:
            raise ValueError(f"output_limits lower bound exceeds upper bound: {output_limits!r}")
        self.derivative_on_measurement = bool(derivative_on_measurement)
        tau = _check_number("derivative_filter_tau", derivative_filter_tau)
        if tau < 0:
            raise ValueError(f"derivative_filter_tau must be >= 0 seconds, got {tau!r}")
        self.derivative_filter_tau = tau
        self.starting_output = _check_number("starting_output", starting_output)
        weight = _check_number("setpoint_weight", setpoint_weight)
        if not 0 <= weight <= 1:
            raise ValueError(f"setpoint_weight must be in [0, 1], got {setpoint_weight!r}")
        self.setpoint_weight = weight
        self.reset()

    @property
    def output_limits(self) -> tuple[float | None, float | None]:
        return self._lo, self._hi

    def reset(self) -> None:
        """Forget all past errors, measurements and outputs."""
        self._prev_error = 0.0
        self._prev_p_error = 0.0
        self._prev_measurement: float | None = None
        self._derivative = 0.0
        # u0 of seed 001 eq. 7: the output before any error (clamped to the limits).
        self.output = _clamp(self.starting_output, self._lo, self._hi)
        self.components = (0.0, 0.0, 0.0)

    def _derivative_term(self, error: float, measurement: float) -> float:
        if self.derivative_on_measurement:
            prev = measurement if self._prev_measurement is None else self._prev_measurement
            raw = -self.kd * (measurement - prev) / self.dt
        else:
            raw = self.kd * (error - self._prev_error) / self.dt
        if self.derivative_filter_tau > 0:
            alpha = self.derivative_filter_tau / (self.derivative_filter_tau + self.dt)
            return alpha * self._derivative + (1.0 - alpha) * raw
        return raw

    def _inputs(self, setpoint: float, measurement: float) -> tuple[float, float]:
        sp = float(setpoint)
        y = float(measurement)
        if not (math.isfinite(sp) and math.isfinite(y)):
            raise ValueError(
                f"setpoint and measurement must be finite, got {setpoint!r}, {measurement!r}"
            )
        return sp, y

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}({self.kp!r}, {self.ki!r}, {self.kd!r}, dt={self.dt!r}, "
            f"output_limits={self.output_limits!r})"
        )


class PositionalPID(_PIDBase):
    """Positional discrete PID, seed 001 eq. 8, with anti-windup.

    Parameters
    ----------
    kp, ki, kd : float
        Gains in continuous units (``ki`` per second, ``kd`` in seconds).
    dt : float, keyword-only
        Sample time in seconds; :meth:`update` must be called once per sample.
    output_limits : (float or None, float or None), keyword-only
        Saturation of the output.
    anti_windup : {"conditional", "clamp", "none"}, keyword-only
        ``"conditional"`` stops integrating while the output is saturated and
        the error would push it further; ``"clamp"`` keeps the integral term
        itself inside the output limits (simple-pid's rule); ``"none"``.
    derivative_on_measurement : bool, keyword-only
    derivative_filter_tau : float, keyword-only
        Low-pass time constant of the D term in seconds (0: none).
    starting_output : float, keyword-only
        ``u0`` of seed 001 eq. 7 (default 0).
    setpoint_weight : float, keyword-only
        Set-point weight b of the P term (default 1: plain PID).

    Examples
    --------
    >>> pid = PositionalPID(2.0, 0.0, 0.0, dt=0.01, output_limits=(-1, 1))
    >>> pid.update(0.3, 0.0)
    0.6
    """

    def __init__(
        self,
        kp: float,
        ki: float,
        kd: float,
        *,
        dt: float,
        output_limits: tuple[float | None, float | None] = (None, None),
        anti_windup: AntiWindup = "conditional",
        derivative_on_measurement: bool = False,
        derivative_filter_tau: float = 0.0,
        starting_output: float = 0.0,
        setpoint_weight: float = 1.0,
    ) -> None:
        if anti_windup not in _ANTI_WINDUP:
            raise ValueError(f"anti_windup must be one of {_ANTI_WINDUP}, got {anti_windup!r}")
        self.anti_windup = anti_windup
        super().__init__(
            kp,
            ki,
            kd,
            dt=dt,
            output_limits=output_limits,
            derivative_on_measurement=derivative_on_measurement,
            derivative_filter_tau=derivative_filter_tau,
            starting_output=starting_output,
            setpoint_weight=setpoint_weight,
        )

    def reset(self) -> None:
        super().reset()
        # The integral carries u0, so a loop at its set point starts at u0.
        self._integral = self.output

    def update(self, setpoint: float, measurement: float) -> float:
        """One sample: return the clamped control output for this error."""
        sp, y = self._inputs(setpoint, measurement)
        error = sp - y
        p_error = self.setpoint_weight * sp - y
        p = self.kp * p_error
        d = self._derivative_term(error, y)
        integral = self._integral + self.ki * self.dt * error
        if self.anti_windup == "clamp":
            integral = _clamp(integral, self._lo, self._hi)
        unclamped = p + integral + d
        output = _clamp(unclamped, self._lo, self._hi)
        if self.anti_windup == "conditional" and output != unclamped:
            # Integrating would only push further into saturation: keep the old sum.
            if (unclamped > output and error > 0) or (unclamped < output and error < 0):
                integral = self._integral
                output = _clamp(p + integral + d, self._lo, self._hi)
        self._integral = integral
        self._derivative = d
        self._prev_error = error
        self._prev_p_error = p_error
        self._prev_measurement = y
        self.output = output
        self.components = (p, integral, d)
        return output


class IncrementalPID(_PIDBase):
    """Incremental (velocity) discrete PID, seed 001 eq. 10.

    Same parameters as :class:`PositionalPID` except ``anti_windup``: the
    increment is added to the previous *clamped* output, which cannot wind up.
    ``components`` holds the three parts of the last increment.
    """

    def update(self, setpoint: float, measurement: float) -> float:
        """One sample: ``u_k = clamp(u_{k-1} + du_k)``; returns ``u_k``."""
        sp, y = self._inputs(setpoint, measurement)
        error = sp - y
        p_error = self.setpoint_weight * sp - y
        dp = self.kp * (p_error - self._prev_p_error)
        di = self.ki * self.dt * error
        d = self._derivative_term(error, y)
        dd = d - self._derivative
        output = _clamp(self.output + dp + di + dd, self._lo, self._hi)
        self._derivative = d
        self._prev_error = error
        self._prev_p_error = p_error
        self._prev_measurement = y
        self.output = output
        self.components = (dp, di, dd)
        return output
