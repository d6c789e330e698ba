"""Drivers: what sets the FMU's driver input at each communication point.

A driver has one method, ``command(step, time, yaw_rate, lateral_acceleration)``, that
returns the pair ``(value, rate)``: the steering-wheel angle (rad, angle mode) or torque
(N.m, torque mode) at that communication point and its rate over the following step (rad/s
or N.m/s). The master sends the rate to the FMU as the input's first derivative
(``fmi2SetRealInputDerivatives``, order 1), so inside the step the input runs along the
straight line ``value + rate (t - t_k)``; a rate of 0 holds the value over the step (the
FMU's zero-order hold, DESIGN.md section 3.1).

- :class:`OpenLoop` plays precomputed samples with the first-order hold between them: the
  rate is ``(samples[k+1] - samples[k]) / h``, so each step ends exactly on the next sample
  and the input never runs past what the manoeuvre commands.
- The closed-loop drivers (:class:`ConstantRadiusDriver`, :class:`LateralAccelerationHold`)
  only know their command at the communication point, from the car's state there; they
  hold it over the step (rate 0). An extrapolated rate from earlier steps is what the
  FMU's old semantics did and what DESIGN.md 3.1 rules out as a default.
- :class:`HandsOff` holds zero torque (rate 0). The closed-loop drivers carry a steady-state model of the car (the
rigid single-track theory, which they need not know exactly) for their feedforward and to
scale their feedback; their integral action removes what the model gets wrong.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np


@dataclass(frozen=True)
class SweptSine:
    """A steering-wheel sine whose frequency rises linearly through a band (ISO 7401 style).

    ``lead_in_cycles`` at the lowest frequency, a linear sweep of ``sweep_duration``
    seconds from ``frequency_band[0]`` to ``frequency_band[1]``, ``lead_out_cycles`` at the
    highest frequency (the dwells give the band edges as much input power as its inside),
    ending on a whole cycle at the straight-ahead position, then ``tail`` seconds at
    straight ahead so that the response has died away when the record ends.
    """

    amplitude: float = math.radians(25.0)
    """Steering-wheel amplitude, rad."""
    frequency_band: tuple[float, float] = (0.2, 2.0)
    """Lowest and highest frequency, Hz."""
    sweep_duration: float = 60.0
    """Duration of the sweep proper, s (stretched slightly to end on a whole cycle)."""
    lead_in_cycles: int = 4
    """Cycles at the lowest frequency before the sweep."""
    lead_out_cycles: int = 10
    """Cycles at the highest frequency after the sweep."""
    tail: float = 3.0
    """Straight-ahead time after the sweep, s."""

    def __post_init__(self) -> None:
        low, high = self.frequency_band
        if not (math.isfinite(low) and math.isfinite(high) and 0.0 < low < high):
            raise ValueError(f"frequency_band = {self.frequency_band!r} Hz is refused: it needs 0 < low < high")
        if not (math.isfinite(self.amplitude) and self.amplitude != 0.0):
            raise ValueError(f"amplitude = {self.amplitude!r} rad is refused: it must be finite and not zero")
        if not (math.isfinite(self.sweep_duration) and self.sweep_duration > 0.0):
            raise ValueError(f"sweep_duration = {self.sweep_duration!r} s is refused: it must be above zero")
        if self.lead_in_cycles < 0 or self.lead_out_cycles < 0 or not (math.isfinite(self.tail) and self.tail >= 0.0):
            raise ValueError(f"lead_in_cycles = {self.lead_in_cycles!r}, lead_out_cycles = {self.lead_out_cycles!r}, "
                             f"tail = {self.tail!r} s: none may be negative")

    @property
    def _sweep_time(self) -> float:
        """Sweep duration stretched so that the sweep ends after a whole number of cycles."""
        low, high = self.frequency_band
        cycles = math.ceil(0.5 * (low + high) * self.sweep_duration - 1e-9)
        return cycles / (0.5 * (low + high))

    @property
    def lead_in(self) -> float:
        """Duration of the lead-in, s."""
        return self.lead_in_cycles / self.frequency_band[0]

    @property
    def lead_out(self) -> float:
        """Duration of the lead-out, s."""
        return self.lead_out_cycles / self.frequency_band[1]

    @property
    def steering_end(self) -> float:
        """End of the steering input (start of the tail), s."""
        return self.lead_in + self._sweep_time + self.lead_out

    @property
    def duration(self) -> float:
        """Lead-in, sweep, lead-out and tail, s."""
        return self.steering_end + self.tail

    def cycles(self, time) -> np.ndarray:
        """Phase in cycles at ``time`` (s); constant after the lead-out."""
        low, high = self.frequency_band
        t = np.asarray(time, dtype=float)
        sweep = self._sweep_time
        tau = np.clip(t - self.lead_in, 0.0, sweep)
        after = np.clip(t - self.lead_in - sweep, 0.0, self.lead_out)
        return low * np.minimum(t, self.lead_in) + low * tau + (high - low) * tau ** 2 / (2.0 * sweep) + high * after

    def frequency(self, time) -> np.ndarray:
        """Instantaneous frequency, Hz (zero in the tail)."""
        low, high = self.frequency_band
        t = np.asarray(time, dtype=float)
        f = np.clip(low + (high - low) * (t - self.lead_in) / self._sweep_time, low, high)
        return np.where(t <= self.steering_end, f, 0.0)

    def angle(self, time) -> np.ndarray:
        """Steering-wheel angle, rad."""
        t = np.asarray(time, dtype=float)
        angle = self.amplitude * np.sin(2.0 * np.pi * self.cycles(t))
        return np.where(t <= self.steering_end, angle, 0.0)


class OpenLoop:
    """Plays back a precomputed input, one sample per communication point (step 0 first).

    ``samples[k]`` is the input at ``t_k = k h`` (``h = step_size``, s); the rate over step k
    is ``(samples[k+1] - samples[k]) / h`` (first-order hold), so the input reaches the next
    sample exactly at the end of the step. Give one sample more than the steps to be run
    (the end point of the last step); without it the last step holds its value (rate 0).
    """

    def __init__(self, samples, step_size: float) -> None:
        if not (isinstance(step_size, (int, float)) and math.isfinite(step_size) and step_size > 0.0):
            raise ValueError(f"step_size = {step_size!r} s is refused: it must be a finite number above zero")
        values = np.asarray(samples, dtype=float).ravel()
        rates = np.zeros_like(values)
        rates[:-1] = np.diff(values) / float(step_size)
        self._commands = list(zip(values.tolist(), rates.tolist()))

    def __len__(self) -> int:
        return len(self._commands)

    def command(self, step: int, time: float, yaw_rate: float, lateral_acceleration: float) -> tuple[float, float]:
        return self._commands[step]


class HandsOff:
    """Torque mode with the hands off: zero torque, held."""

    def command(self, step: int, time: float, yaw_rate: float, lateral_acceleration: float) -> tuple[float, float]:
        return 0.0, 0.0


@dataclass(frozen=True)
class SteadyStateModel:
    """The driver's idea of the car: the rigid single track in steady state.

    ``steer_per_curvature(V) = i L (1 + K V^2)`` is the steering-wheel angle (rad) per unit
    path curvature (1/m) at speed V; ``i`` is ``ratio_at(V)`` where the steering has a ratio
    that changes with speed (a steer-by-wire law), else ``overall_ratio``.
    """

    overall_ratio: float
    wheelbase: float
    stability_factor: float
    ratio_at: Callable[[float], float] | None = None

    def steer_per_curvature(self, speed: float) -> float:
        ratio = self.overall_ratio if self.ratio_at is None else self.ratio_at(speed)
        return ratio * self.wheelbase * (1.0 + self.stability_factor * speed * speed)


class ConstantRadiusDriver:
    """Holds the path on a circle of ``radius`` while the speed changes slowly.

    ``theta_sw = G(V) (kappa_t + k_p e + k_i integral(e) dt)`` with the target curvature
    ``kappa_t = 1/R`` (raised linearly from 0 over ``steer_in_time`` at the start, so the
    wheel is never jerked), the curvature error ``e = kappa_t - r / V`` and ``G(V)`` the
    model's steer per curvature: feedforward from the current steady-state need plus PI
    feedback on curvature. Set ``speed`` (m/s) whenever the master's speed changes.

    The feedback uses the yaw rate, a state of the car, and not the lateral acceleration:
    a_y follows the wheel angle within the same step (the tyres have no lag), and at low
    speed a proportional term on it closes an algebraic loop with a gain above one per step.
    In steady state r/V and the path curvature a_y/V^2 agree.
    """

    def __init__(self, radius: float, model: SteadyStateModel, *, step_size: float, speed: float,
                 steer_in_time: float = 2.0, proportional_gain: float = 0.5, integral_gain: float = 4.0) -> None:
        self.radius, self.model, self.step_size, self.steer_in_time = radius, model, step_size, steer_in_time
        self.proportional_gain, self.integral_gain = proportional_gain, integral_gain
        self.integral = 0.0
        self.speed = speed

    @property
    def speed(self) -> float:
        return self._speed

    @speed.setter
    def speed(self, value: float) -> None:
        self._speed = value
        self._inverse_speed = 1.0 / value
        self._steer_per_curvature = self.model.steer_per_curvature(value)

    def command(self, step: int, time: float, yaw_rate: float, lateral_acceleration: float) -> tuple[float, float]:
        target = 1.0 / self.radius
        if time < self.steer_in_time:
            target *= time / self.steer_in_time
        error = target - yaw_rate * self._inverse_speed
        self.integral += error * self.step_size
        return self._steer_per_curvature * (target + self.proportional_gain * error + self.integral_gain * self.integral), 0.0


class LateralAccelerationHold:
    """Steers to a steady lateral acceleration, then holds the steering wheel still.

    Until ``hold_from`` (s): the target rises linearly to ``target`` (m/s^2) over
    ``ramp_time`` and a PI controller, with feedforward and gains scaled by the model's
    steady-state gain, steers the steady-state lateral acceleration ``V r`` to it (the yaw
    rate, a state, rather than a_y itself, which follows the steer within a step; in steady
    state they agree). From ``hold_from`` on: the angle reached then, unchanged, so the car
    settles with the wheel held.
    """

    def __init__(self, target: float, model: SteadyStateModel, *, speed: float, step_size: float,
                 ramp_time: float, hold_from: float, proportional_gain: float = 0.3, integral_gain: float = 3.0) -> None:
        self.target, self.ramp_time, self.hold_from, self.step_size = target, ramp_time, hold_from, step_size
        self.speed = speed
        # steering-wheel angle per lateral acceleration in the model, rad per m/s^2
        self.steer_per_acceleration = model.steer_per_curvature(speed) / speed ** 2
        self.proportional_gain, self.integral_gain = proportional_gain, integral_gain
        self.integral = 0.0
        self.held: float | None = None
        self.angle = 0.0

    def command(self, step: int, time: float, yaw_rate: float, lateral_acceleration: float) -> tuple[float, float]:
        if time >= self.hold_from:
            if self.held is None:
                self.held = self.angle
            return self.held, 0.0
        wanted = self.target * min(1.0, time / self.ramp_time) if self.ramp_time > 0 else self.target
        error = wanted - self.speed * yaw_rate
        self.integral += error * self.step_size
        self.angle = self.steer_per_acceleration * (wanted + self.proportional_gain * error + self.integral_gain * self.integral)
        return self.angle, 0.0
