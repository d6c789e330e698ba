"""The low-speed manoeuvres of steering feel: returnability after a release at 20 km/h and the
parking effort at standstill, with the car's low-speed moments on (the weight's aligning moment
and the tyre's bore torque, :mod:`steering_harness.low_speed_moments`).

Both run the steering FMU with the single-track car through
:class:`~steering_harness.master.CoSimulation` and return ``(history, indices)`` like the study's
manoeuvres (:mod:`steering_harness.manoeuvres`), SI throughout. Their car is
:data:`~steering_harness.vehicle.LOW_SPEED_CAR` unless one is given: the study's car with kingpin
inclination 12 deg, caster 3.7 deg and the bore torque on.

- **Returnability**: 20 km/h, the steering wheel turned slowly (angle mode) to 90 deg and held
  until the car turns steadily, then let go (torque mode, 0 N.m). How far it comes back: the
  angle 3 s after the release, the time to come within 15 deg of centre (production cars: within
  15 deg in 3 s), the residual angle where it stops.
- **Parking effort**: the car at rest (speed 0, the FMU's ``vehicle.speed`` 0, no tyre side
  forces, only the bore torque and the weight act), the steering wheel turned at 90 deg/s in angle
  mode from centre to full lock: the steering-wheel angle at which the rack reaches its travel
  limit with no load on it (:func:`full_lock_angle`, from the FMU's own static equilibrium), so
  the end stop is never struck (under load the gear's twist keeps the rack a little short).
  Peak torque (target under 6 N.m with EPS), torque and rack force at half lock, and the motor's
  peak torque, speed and current where the FMU has ``motor.torque``, ``motor.speed``,
  ``motor.current``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from . import indices as ix
from .drivers import HandsOff, OpenLoop
from .fmu import TORQUE_MODE, SteeringInstance, SteeringModel
from .manoeuvres import IndexRecord, _check_positive, _progress, _unit
from .master import CoSimulation
from .units import DEG, from_kmh
from .vehicle import LOW_SPEED_CAR, Vehicle, check_speed

RETURN_SPEED = from_kmh(20.0)
"""Speed of the returnability manoeuvre, m/s (20 km/h)."""
RETURN_ANGLE = 90.0 * DEG
"""Steering-wheel angle let go from, rad."""
RETURN_STEER_RATE = 30.0 * DEG
"""How fast the steering wheel is turned to it, rad/s (slowly: 3 s)."""
RETURN_BAND = 15.0 * DEG
"""Within this of centre the steering wheel counts as back, rad."""
RETURN_CHECK_TIME = 3.0
"""The angle is read this long after the release, s (the target: back within the band by then)."""
STILL_SPEED = 0.5 * DEG
"""Below this steering-wheel speed it has stopped, rad/s."""
PARKING_STEER_RATE = 90.0 * DEG
PARKING_EDGE_TIME = 0.2
"""How long the driver takes to bring the steering wheel up to the parking rate and back to
rest at lock, s: a smooth start and stop (the rate along a smoothstep), not the jolt of an
instant one, which with the assist motor's rotor on the gear (some 0.2 kg.m2 behind its
reduction) is a torque spike of its own."""
"""Steering-wheel speed of the parking manoeuvre, rad/s."""
MOTOR_OUTPUTS = ("motor.torque", "motor.speed", "motor.current")
"""The assist motor's outputs, reported where the FMU has them."""


# --- returnability -------------------------------------------------------------------------

@dataclass(frozen=True)
class ReturnabilityIndices(IndexRecord):
    """How far and how fast the released steering wheel comes back at low speed."""

    speed: float = _unit("m/s", "vehicle speed")
    release_time: float = _unit("s", "time of the release (torque mode, 0 N.m)")
    angle_at_release: float = _unit("rad", "steering-wheel angle let go from")
    torque_at_release: float = _unit("N.m", "steering-wheel torque holding it there (mean of the last 0.5 s)")
    lateral_acceleration_at_release: float = _unit("m/s^2", "lateral acceleration at the release")
    angle_after_check_time: float = _unit("rad", "steering-wheel angle 3 s after the release")
    time_to_band: float = _unit("s", "from the release until the angle is within 15 deg of centre (NaN: never)")
    residual_angle: float = _unit("rad", "steering-wheel angle where it stopped (at the end of the run)")
    stop_time: float = _unit("s", "from the release until it stopped for good: speed below 0.5 deg/s (NaN: still moving)")
    overshoot_angle: float = _unit("rad", "the farthest it swung past centre (0: never)")


def returnability(fmu_path, *, speed: float = RETURN_SPEED, angle: float = RETURN_ANGLE,
                  steer_rate: float = RETURN_STEER_RATE, hold_time: float = 2.0, after_release: float = 10.0,
                  vehicle: Vehicle = LOW_SPEED_CAR, steering_parameters: Mapping[str, float] | None = None,
                  preset: str | None = None, step_size: float = 1e-3, progress: bool = False):
    """Returnability: at ``speed`` (m/s; 0 lets go at standstill, where only the weight's moment
    and the bore torque act) the steering wheel turned at ``steer_rate`` (rad/s) to ``angle``
    (rad), held ``hold_time`` s, then let go for ``after_release`` s. Returns
    ``(history, ReturnabilityIndices)``."""
    check_speed(speed, standstill=True)
    _check_positive("angle", angle, "rad")
    _check_positive("steer_rate", steer_rate, "rad/s")
    _check_positive("hold_time", hold_time, "s")
    _check_positive("step_size", step_size, "s")
    if not (isinstance(after_release, (int, float)) and after_release > RETURN_CHECK_TIME):
        raise ValueError(f"after_release = {after_release!r} s is refused: it must exceed {RETURN_CHECK_TIME:g} s")
    model = SteeringModel.of(fmu_path)
    steering_parameters = model.parameter_set(preset, steering_parameters)
    held_steps = int(round((angle / steer_rate + hold_time) / step_size))
    free_steps = int(round(after_release / step_size))
    t = np.arange(held_steps + 1) * step_size
    with CoSimulation(model, speed=speed, duration=(held_steps + free_steps) * step_size, vehicle=vehicle,
                      steering_parameters=steering_parameters, step_size=step_size,
                      progress=_progress(progress, "returnability", (held_steps + free_steps) * step_size)) as sim:
        sim.advance(held_steps, OpenLoop(np.minimum(steer_rate * t, angle), step_size))
        sim.set_mode(TORQUE_MODE)
        sim.advance(free_steps, HandsOff())
        history = sim.history()
    if sim.progress:
        sim.progress.done()
    return history, returnability_indices(history, release_time=held_steps * step_size)


def returnability_indices(history: np.ndarray, *, release_time: float) -> ReturnabilityIndices:
    """The returnability's indices from its history (released at ``release_time`` s)."""
    t, angle = history["time"], history["steeringWheel.angle"]
    k = int(np.searchsorted(t, release_time - 1e-9))
    held = (t >= release_time - 0.5) & (t < release_time)
    after = t >= t[k]
    sign = math.copysign(1.0, angle[k])
    past = -sign * angle[after]
    return ReturnabilityIndices(
        speed=float(history["vehicle.speed"][k]), release_time=float(t[k]), angle_at_release=float(angle[k]),
        torque_at_release=float(np.mean(history["steeringWheel.torque"][held])),
        lateral_acceleration_at_release=float(history["vehicle.lateralAcceleration"][k]),
        angle_after_check_time=ix.value_at(t, angle, t[k] + RETURN_CHECK_TIME),
        time_to_band=ix.crossing_time(t, sign * angle, RETURN_BAND, t[k]) - float(t[k]),
        residual_angle=float(angle[-1]),
        stop_time=ix.still_from(t[after], history["steeringWheel.speed"][after], STILL_SPEED) - float(t[k]),
        overshoot_angle=float(max(0.0, past.max())))


# --- parking -------------------------------------------------------------------------------

@dataclass(frozen=True)
class ParkingIndices(IndexRecord):
    """The effort of turning the steering wheel to full lock with the car at rest."""

    full_lock_angle: float = _unit("rad", "steering-wheel angle where the unloaded rack reaches its travel limit")
    steer_rate: float = _unit("rad/s", "steering-wheel speed")
    peak_torque: float = _unit("N.m", "largest steering-wheel torque while turning at the steady rate")
    peak_torque_overall: float = _unit("N.m", "largest steering-wheel torque, the start and the stop at lock included")
    torque_at_half_lock: float = _unit("N.m", "steering-wheel torque at half the full-lock angle")
    torque_at_full_lock: float = _unit("N.m", "steering-wheel torque as the steering wheel reaches full lock")
    rack_force_at_half_lock: float = _unit("N", "rack force (the kingpin moments through the linkage) at half lock")
    peak_rack_force: float = _unit("N", "largest rack force")
    rack_position_reached: float = _unit("m", "rack position at the end (short of the limit by the gear's twist)")
    wheel_angle_left_at_lock: float = _unit("rad", "left wheel angle at the end")
    wheel_angle_right_at_lock: float = _unit("rad", "right wheel angle at the end")
    motor_peak_torque: float = _unit("N.m", "largest motor torque (motor.torque)", optional=True)
    motor_peak_speed: float = _unit("rad/s", "largest motor speed (motor.speed)", optional=True)
    motor_peak_current: float = _unit("A", "largest motor current (motor.current)", optional=True)


def full_lock_angle(fmu_path, steering_parameters: Mapping[str, float] | None = None, *, side: float = 1.0) -> float:
    """The steering-wheel angle (rad; ``side`` +1 to the left, -1 to the right) at which the rack
    stands at its travel limit with the kingpins unloaded, from the FMU's outputs: its static
    equilibrium at an initial steering-wheel angle (``rack.position``), solved for
    ``rack.travelLimit`` by bracketed secant steps (Illinois) to 1e-9 of the limit. An angle the
    FMU refuses at initialisation (the linkage cannot reach so far) counts as beyond the limit."""
    model = SteeringModel.of(fmu_path)
    parameters = model.check_parameters(steering_parameters)
    limit = parameters.get("rack.travelLimit", model.parameters["rack.travelLimit"])

    def miss(angle: float) -> float:
        try:
            with SteeringInstance(model, steering_parameters=parameters, steering_wheel_angle=side * angle,
                                  instance_name="full lock") as instance:
                return side * instance.get("rack.position")[0] - limit
        except ValueError:
            return limit

    miss(0.0)  # the parameter set itself is sound
    low, high = 0.0, math.pi
    f_low, f_high = -limit, miss(high)
    while f_high < 0.0:
        low, f_low, high = high, f_high, 2.0 * high
        if high > 20.0 * math.pi:
            raise ValueError(f"the rack does not reach its travel limit {limit} m within 10 turns of the steering wheel")
        f_high = miss(high)
    kept = 0
    for _ in range(100):
        angle = high - f_high * (high - low) / (f_high - f_low)
        f = miss(angle)
        if abs(f) <= 1e-9 * limit:
            return side * _first_at_limit(miss, low, angle, limit)
        if f < 0.0:
            low, f_low = angle, f
            f_high, kept = (0.5 * f_high if kept == -1 else f_high), -1
        else:
            high, f_high = angle, f
            f_low, kept = (0.5 * f_low if kept == 1 else f_low), 1
    raise ValueError("the full-lock angle did not converge")


def _first_at_limit(miss, low: float, angle: float, limit: float) -> float:
    """The smallest angle in ``(low, angle]`` at the travel limit. A mechanical rack passes the
    limit into its stop, so the limit is met at one angle and ``angle`` is it; a steer-by-wire
    rack is held at the travel from the ratio law's full lock on, so every angle beyond meets it
    too and the lock is that interval's lower end, found by bisection to 1e-9 rad."""
    at_limit = lambda a: miss(a) >= -1e-9 * limit  # noqa: E731
    if not at_limit(angle - 1e-6):
        return angle
    high = angle
    while high - low > 1e-9:
        middle = 0.5 * (low + high)
        if at_limit(middle):
            high = middle
        else:
            low = middle
    return high


def parking_path(t, *, steer_rate: float, lock_angle: float, edge_time: float = PARKING_EDGE_TIME):
    """The steering-wheel angle (rad) at times ``t`` (s) of the parking turn: the rate rises from
    0 to ``steer_rate`` along a smoothstep over ``edge_time``, holds, and falls the same way to
    reach ``lock_angle`` at rest; each edge covers ``steer_rate edge_time / 2``."""
    t = np.asarray(t, dtype=float)
    steady = lock_angle / steer_rate - edge_time  # the steady phase's duration
    if steady < 0.0:
        raise ValueError(f"lock_angle = {lock_angle} rad is refused: at {steer_rate} rad/s the smooth start and stop "
                         f"({edge_time} s each) need at least {steer_rate * edge_time} rad")

    def edge(tau):  # the angle covered tau into an edge: rate r S(tau / T), S = 3u^2 - 2u^3
        u = np.clip(tau / edge_time, 0.0, 1.0)
        return steer_rate * edge_time * (u ** 3 - 0.5 * u ** 4)

    end = 2.0 * edge_time + steady
    rising = edge(t)
    cruising = 0.5 * steer_rate * edge_time + steer_rate * (t - edge_time)
    falling = lock_angle - edge(end - t)
    return np.where(t <= edge_time, rising, np.where(t < edge_time + steady, cruising, np.where(t < end, falling, lock_angle)))


def parking(fmu_path, *, steer_rate: float = PARKING_STEER_RATE, lock_angle: float | None = None,
            hold_time: float = 0.5, vehicle: Vehicle = LOW_SPEED_CAR,
            steering_parameters: Mapping[str, float] | None = None, preset: str | None = None,
            step_size: float = 1e-3, edge_time: float = PARKING_EDGE_TIME, progress: bool = False):
    """Parking effort: the car at rest, the steering wheel turned at ``steer_rate`` (rad/s, angle
    mode, with a smooth start and stop over ``edge_time`` s: :func:`parking_path`) from centre to
    ``lock_angle`` (rad; default :func:`full_lock_angle`), then held ``hold_time`` s. Returns
    ``(history, ParkingIndices)``."""
    _check_positive("steer_rate", steer_rate, "rad/s")
    _check_positive("hold_time", hold_time, "s", allow_zero=True)
    _check_positive("step_size", step_size, "s")
    _check_positive("edge_time", edge_time, "s")
    model = SteeringModel.of(fmu_path)
    steering_parameters = model.parameter_set(preset, steering_parameters)
    if lock_angle is None:
        lock_angle = full_lock_angle(model, steering_parameters)
    _check_positive("lock_angle", lock_angle, "rad")
    turn_time = lock_angle / steer_rate + edge_time
    steps = int(math.ceil(turn_time / step_size)) + int(round(hold_time / step_size))
    t = np.arange(steps + 1) * step_size
    with CoSimulation(model, speed=0.0, duration=steps * step_size, vehicle=vehicle,
                      steering_parameters=steering_parameters, step_size=step_size,
                      progress=_progress(progress, "parking", steps * step_size)) as sim:
        sim.advance(steps, OpenLoop(parking_path(t, steer_rate=steer_rate, lock_angle=lock_angle, edge_time=edge_time), step_size))
        history = sim.history()
    if sim.progress:
        sim.progress.done()
    return history, parking_indices(history, lock_angle=lock_angle, steer_rate=steer_rate, edge_time=edge_time)


def parking_indices(history: np.ndarray, *, lock_angle: float, steer_rate: float,
                    edge_time: float = PARKING_EDGE_TIME) -> ParkingIndices:
    """The parking effort's indices from its history (turned toward ``lock_angle`` rad)."""
    angle, torque, force = history["steeringWheel.angle"], history["steeringWheel.torque"], history["rack.force"]
    t = history["time"]
    steady = (t >= edge_time) & (t <= lock_angle / steer_rate)
    names = history.dtype.names
    motor = {name: float(np.max(np.abs(history[name]))) if name in names else math.nan for name in MOTOR_OUTPUTS}
    return ParkingIndices(
        full_lock_angle=lock_angle, steer_rate=steer_rate,
        peak_torque=float(torque[steady][np.argmax(np.abs(torque[steady]))]),
        peak_torque_overall=float(torque[np.argmax(np.abs(torque))]),
        torque_at_half_lock=ix.value_at(angle, torque, 0.5 * lock_angle),
        torque_at_full_lock=ix.value_at(angle, torque, lock_angle * (1.0 - 1e-12)),
        rack_force_at_half_lock=ix.value_at(angle, force, 0.5 * lock_angle),
        peak_rack_force=float(force[np.argmax(np.abs(force))]),
        rack_position_reached=float(history["rack.position"][-1]),
        wheel_angle_left_at_lock=float(history["wheel.angleLeft"][-1]),
        wheel_angle_right_at_lock=float(history["wheel.angleRight"][-1]),
        motor_peak_torque=motor["motor.torque"], motor_peak_speed=motor["motor.speed"],
        motor_peak_current=motor["motor.current"])
