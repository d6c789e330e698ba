"""The study's three manoeuvres, the on-centre weave, the step steer, and the released steering of the free-control check.

Each function runs the steering FMU with the single-track vehicle through
:class:`~steering_harness.master.CoSimulation` and returns ``(history, indices)``: the
time histories as a numpy structured array (columns in
:meth:`~steering_harness.master.CoSimulation.history`) and the indices as a dataclass.
Indices are computed from the FMU's outputs and the vehicle's response only; the linear
theory appears nowhere here except as the drivers' rough idea of the car.

Everything is SI (m/s, rad, rad/s): the arguments, the histories and the indices; the
units people quote (km/h, deg) appear only where a table or a figure is written
(:mod:`steering_harness.units`). ``fmu_path`` is the path of the .fmu or an open :class:`~steering_harness.fmu.SteeringModel`
(a sweep opens it once per worker). Arguments are checked before anything runs; a bad one raises ValueError (or
FileNotFoundError for a missing .fmu) with a message that names it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field, fields
from typing import Mapping

import numpy as np

from . import indices as ix
from .drivers import (ConstantRadiusDriver, HandsOff, LateralAccelerationHold, OpenLoop, SteadyStateModel,
                      SweptSine)
from .fmu import TORQUE_MODE, SteeringModel, read_steering_constants
from .master import CoSimulation, Progress
from .theory import (by_wire_ratio, compliant_angle_input_response, effective_front_cornering_stiffness, stability_factor,
                     steady_state_yaw_rate_gain)
from .units import DEG, GRAVITY, from_kmh, to_display
from .vehicle import Vehicle, check_speed

SWEPT_SINE_SPEED = from_kmh(80.0)
"""Speed of the swept sine, m/s (80 km/h)."""
SWEPT_SINE_AMPLITUDE = 25.0 * DEG
"""Steering-wheel amplitude of the swept sine, rad (25 deg)."""
RELEASE_SPEED = from_kmh(100.0)
"""Speed of the steer release, m/s (100 km/h)."""
RELEASE_LATERAL_ACCELERATION = 4.0
"""Steady lateral acceleration before the release, m/s^2."""
GRADIENT_RANGE = (0.05 * GRAVITY, 0.4 * GRAVITY)
"""Lateral accelerations between which the steering-wheel angle gradient is fitted, m/s^2."""
LOCAL_FIT_HALF_WIDTH = 0.005 * GRAVITY
"""Half width of the straight line fitted around 0.05 g for the steering-wheel angle there, m/s^2."""
FINAL_VALUE_WINDOW = 1.0
"""The last seconds of a release record averaged for its final steady value, s."""
MIN_AFTER_RELEASE = 2.0
"""Shortest run after the release that leaves a final value to average, s."""


def _unit(unit: str, description: str, *, optional: bool = False):
    """An index field; ``optional`` ones (NaN when the FMU lacks what they need) are left out of the rows then."""
    return field(default=math.nan if optional else dataclasses.MISSING,
                 metadata={"unit": unit, "description": description, "optional": optional})


class IndexRecord:
    """Mixin for the indices dataclasses: the scalar indices as rows (name, value, unit, description)."""

    def rows(self) -> list[tuple[str, float, str, str]]:
        """(name, value, unit, description) of every scalar index, SI (an optional index only when present)."""
        out = []
        for f in fields(self):
            if "unit" in f.metadata:
                value = getattr(self, f.name)
                if f.metadata.get("optional") and math.isnan(value):
                    continue
                out.append((f.name, value, f.metadata["unit"], f.metadata["description"]))
        return out

    def display_rows(self) -> list[tuple[str, float, str, str]]:
        """:meth:`rows` in the units people quote (km/h, deg, deg/s), for tables."""
        return [(name, *to_display(value, unit), description) for name, value, unit, description in self.rows()]

    def as_dict(self) -> dict[str, float]:
        return {name: value for name, value, _, _ in self.rows()}


def _check_positive(name: str, value, unit: str, *, allow_zero: bool = False) -> float:
    ok = isinstance(value, (int, float)) and math.isfinite(value) and (value >= 0.0 if allow_zero else value > 0.0)
    if not ok:
        what = "zero or above" if allow_zero else "above zero"
        raise ValueError(f"{name} = {value!r} {unit} is refused: it must be a finite number {what}")
    return float(value)


def _progress(enabled: bool, label: str, duration: float):
    return Progress(label, duration) if enabled else None


def _driver_model(sim: CoSimulation, vehicle: Vehicle) -> SteadyStateModel:
    """The drivers' idea of the car: rigid single track with the FMU's on-centre overall ratio,
    or in steer-by-wire the ratio law's at the speed (:func:`~steering_harness.theory.by_wire_ratio`;
    the mechanical ratio where the law has no closed form)."""
    parameters = {**sim.model.integer_parameters, **sim.instance.parameters}
    by_wire = by_wire_ratio(parameters, sim.speed) is not None
    return SteadyStateModel(overall_ratio=sim.steering.overall_ratio, wheelbase=vehicle.wheelbase,
                            stability_factor=stability_factor(vehicle),
                            ratio_at=(lambda speed: by_wire_ratio(parameters, speed)) if by_wire else None)


# --- 1. swept sine ---------------------------------------------------------------------

@dataclass(frozen=True)
class SweptSineIndices(IndexRecord):
    """Indices of the swept-sine manoeuvre; ``curve`` and ``coherence`` are the frequency responses."""

    speed: float = _unit("m/s", "vehicle speed")
    amplitude: float = _unit("rad", "steering-wheel amplitude")
    frequency_low: float = _unit("Hz", "lowest frequency of the sweep")
    frequency_high: float = _unit("Hz", "highest frequency of the sweep")
    gain_frequency: float = _unit("Hz", "frequency of the yaw-rate gain index")
    yaw_rate_gain: float = _unit("1/s", "yaw-rate gain r/theta_sw ((rad/s)/rad) at gain_frequency")
    yaw_rate_phase_at_gain_frequency: float = _unit("rad", "yaw-rate phase at gain_frequency")
    delay_frequency: float = _unit("Hz", "frequency of the delay-time indices")
    lateral_acceleration_phase: float = _unit("rad", "phase of a_y over theta_sw at delay_frequency")
    lateral_acceleration_delay: float = _unit("s", "lateral-acceleration delay time -phase/(2 pi f) at delay_frequency")
    yaw_rate_phase: float = _unit("rad", "phase of r over theta_sw at delay_frequency")
    yaw_rate_delay: float = _unit("s", "yaw-rate delay time -phase/(2 pi f) at delay_frequency")
    coherence_yaw_rate_min: float = _unit("1", "smallest coherence of r with theta_sw in the band")
    coherence_lateral_acceleration_min: float = _unit("1", "smallest coherence of a_y with theta_sw in the band")
    coherence_at_delay_frequency: float = _unit("1", "coherence of a_y with theta_sw at delay_frequency")
    curve: np.ndarray = field(default=None, repr=False)
    """frequency (Hz), yawRateGain (1/s), yawRatePhase (rad), lateralAccelerationGain ((m/s^2)/rad), lateralAccelerationPhase (rad)."""
    coherence: np.ndarray = field(default=None, repr=False)
    """frequency (Hz), yawRate, lateralAcceleration: coherence with the steering-wheel angle."""


def swept_sine(fmu_path, *, speed: float = SWEPT_SINE_SPEED, amplitude: float = SWEPT_SINE_AMPLITUDE,
               frequency_band: tuple[float, float] = (0.2, 2.0), sweep_duration: float = 60.0,
               lead_in_cycles: int = 4, lead_out_cycles: int = 10, tail: float = 3.0, gain_frequency: float = 0.2, delay_frequency: float = 1.0,
               vehicle: Vehicle = Vehicle(), steering_parameters: Mapping[str, float] | None = None, preset: str | None = None,
               step_size: float = 1e-3, progress: bool = False):
    """Swept-sine steering in angle mode (ISO 7401 style): yaw-rate gain and delay times.

    ``speed`` m/s, ``amplitude`` rad (steering wheel), ``frequency_band`` Hz. Returns
    ``(history, SweptSineIndices)``.
    """
    check_speed(speed)
    sweep = SweptSine(amplitude=amplitude, frequency_band=tuple(frequency_band), sweep_duration=sweep_duration,
                      lead_in_cycles=lead_in_cycles, lead_out_cycles=lead_out_cycles, tail=tail)
    _check_positive("step_size", step_size, "s")
    ix.check_band(sweep.frequency_band, sweep.duration, 1.0 / step_size)
    low, high = sweep.frequency_band
    for name, f in (("gain_frequency", gain_frequency), ("delay_frequency", delay_frequency)):
        if not (isinstance(f, (int, float)) and low <= f <= high):
            raise ValueError(f"{name} = {f!r} Hz is refused: it must lie inside frequency_band = {sweep.frequency_band!r} Hz")
    model = SteeringModel.of(fmu_path)  # checked and opened once, extracted once
    steering_parameters = model.parameter_set(preset, steering_parameters)  # the preset, then single values

    steps = int(round(sweep.duration / step_size))
    angle = sweep.angle(np.arange(steps + 1) * step_size)  # + the end point of the last step
    with CoSimulation(model, speed=speed, duration=steps * step_size, vehicle=vehicle,
                      steering_parameters=steering_parameters, step_size=step_size,
                      progress=_progress(progress, "swept sine", steps * step_size)) as sim:
        sim.advance(steps, OpenLoop(angle, step_size))
        history = sim.history()
    if sim.progress:
        sim.progress.done()
    return history, swept_sine_indices(history, frequency_band=sweep.frequency_band, amplitude=amplitude,
                                       gain_frequency=gain_frequency, delay_frequency=delay_frequency)


def swept_sine_indices(history: np.ndarray, *, frequency_band: tuple[float, float], amplitude: float,
                       gain_frequency: float = 0.2, delay_frequency: float = 1.0) -> SweptSineIndices:
    """Frequency responses and indices of a swept-sine history (module :mod:`~steering_harness.indices`)."""
    t = history["time"]
    rate = 1.0 / (t[1] - t[0])
    ix.check_band(frequency_band, t[-1] - t[0], rate)
    x = history["steeringWheel.angle"]
    r, ay = history["vehicle.yawRate"], history["vehicle.lateralAcceleration"]
    f, (h_r, h_ay) = ix.transfer_function_estimates(x, [r, ay], rate)
    f_band, phase_r = ix.phase(f, h_r, frequency_band)
    _, phase_ay = ix.phase(f, h_ay, frequency_band)
    inside = (f >= frequency_band[0] - 1e-12) & (f <= frequency_band[1] + 1e-12)
    curve = np.zeros(f_band.size, dtype=[("frequency", "f8"), ("yawRateGain", "f8"), ("yawRatePhase", "f8"),
                                         ("lateralAccelerationGain", "f8"), ("lateralAccelerationPhase", "f8")])
    curve["frequency"] = f_band
    curve["yawRateGain"] = np.abs(h_r[inside])
    curve["yawRatePhase"] = phase_r
    curve["lateralAccelerationGain"] = np.abs(h_ay[inside])
    curve["lateralAccelerationPhase"] = phase_ay

    fc, (coh_r, coh_ay) = ix.coherence_estimates(x, [r, ay], rate, frequency_band[0])
    in_c = (fc >= frequency_band[0] - 1e-12) & (fc <= frequency_band[1] + 1e-12)
    coherence = np.zeros(np.count_nonzero(in_c), dtype=[("frequency", "f8"), ("yawRate", "f8"), ("lateralAcceleration", "f8")])
    coherence["frequency"], coherence["yawRate"], coherence["lateralAcceleration"] = fc[in_c], coh_r[in_c], coh_ay[in_c]

    phase_ay_at = ix.at_frequency(f_band, phase_ay, delay_frequency)
    phase_r_at = ix.at_frequency(f_band, phase_r, delay_frequency)
    return SweptSineIndices(
        speed=float(np.mean(history["vehicle.speed"])),
        amplitude=amplitude,
        frequency_low=frequency_band[0], frequency_high=frequency_band[1],
        gain_frequency=gain_frequency,
        yaw_rate_gain=abs(ix.at_frequency(f, h_r, gain_frequency)),
        yaw_rate_phase_at_gain_frequency=ix.at_frequency(f_band, phase_r, gain_frequency),
        delay_frequency=delay_frequency,
        lateral_acceleration_phase=phase_ay_at,
        lateral_acceleration_delay=ix.delay_time(phase_ay_at, delay_frequency),
        yaw_rate_phase=phase_r_at,
        yaw_rate_delay=ix.delay_time(phase_r_at, delay_frequency),
        coherence_yaw_rate_min=float(coh_r[in_c].min()),
        coherence_lateral_acceleration_min=float(coh_ay[in_c].min()),
        coherence_at_delay_frequency=ix.at_frequency(fc, coh_ay, delay_frequency),
        curve=curve, coherence=coherence)


# --- 2. constant radius ------------------------------------------------------------------

@dataclass(frozen=True)
class ConstantRadiusIndices(IndexRecord):
    """Indices of constant-radius cornering."""

    radius: float = _unit("m", "radius of the circle")
    steering_wheel_angle_gradient: float = _unit("rad/(m/s^2)", "slope of theta_sw over a_y between the gradient limits")
    steering_wheel_angle_gradient_per_g: float = _unit("rad/g", "the same slope per g (9.80665 m/s^2)")
    gradient_low: float = _unit("m/s^2", "lower limit of the gradient fit (0.05 g)")
    gradient_high: float = _unit("m/s^2", "upper limit of the gradient fit (0.4 g)")
    steering_wheel_angle_at_low: float = _unit("rad", "steering-wheel angle at the lower limit (0.05 g)")
    radius_deviation_max: float = _unit("%", "largest deviation of the path radius V^2/a_y from R during the speed ramp")
    yaw_rate_radius_deviation_max: float = _unit("%", "largest deviation of V/r from R during the speed ramp")
    speed_low: float = _unit("m/s", "speed at the start of the ramp")
    speed_high: float = _unit("m/s", "speed at the end of the ramp")


def constant_radius(fmu_path, *, radius: float = 100.0, start_lateral_acceleration: float = 0.03 * GRAVITY,
                    end_lateral_acceleration: float = 0.45 * GRAVITY, speed_rate: float = 0.15,
                    settle_time: float = 10.0, gradient_range: tuple[float, float] = GRADIENT_RANGE,
                    speed_update: float = 0.005, vehicle: Vehicle = Vehicle(),
                    steering_parameters: Mapping[str, float] | None = None, preset: str | None = None, step_size: float = 1e-3,
                    progress: bool = False):
    """Constant-radius cornering (ISO 4138 style) with the speed raised slowly.

    The driver holds a left-hand circle of ``radius`` m (:class:`ConstantRadiusDriver`). The
    speed is held at ``sqrt(R a_start)`` for ``settle_time`` s, then raised at ``speed_rate``
    m/s^2 to ``sqrt(R a_end)`` (updated every ``speed_update`` s, each block at its mid-time
    speed). Slowly matters: the sideslip changes with speed, and the lateral acceleration
    differs from the steady ``V^2/R`` by ``v_y_dot = V_dot d(V beta)/dV``, which at the default
    rate stays below 0.5 % of it. Each speed update changes the slip angles (they go with
    1/V) and so makes the lateral acceleration jump a little: 0.75 mm/s every 5 ms keeps
    the jumps below 0.1 %. Returns ``(history, ConstantRadiusIndices)``.
    """
    _check_positive("radius", radius, "m")
    _check_positive("start_lateral_acceleration", start_lateral_acceleration, "m/s^2")
    _check_positive("speed_rate", speed_rate, "m/s^2")
    _check_positive("settle_time", settle_time, "s", allow_zero=True)
    _check_positive("step_size", step_size, "s")
    _check_positive("speed_update", speed_update, "s")
    if not (isinstance(end_lateral_acceleration, (int, float)) and end_lateral_acceleration > start_lateral_acceleration):
        raise ValueError(f"end_lateral_acceleration = {end_lateral_acceleration!r} m/s^2 is refused: it must exceed "
                         f"start_lateral_acceleration = {start_lateral_acceleration!r} m/s^2")
    low, high = gradient_range
    if not (start_lateral_acceleration < low < high < end_lateral_acceleration):
        raise ValueError(f"gradient_range = {gradient_range!r} m/s^2 is refused: it must lie inside the ramp "
                         f"({start_lateral_acceleration:g}, {end_lateral_acceleration:g}) m/s^2")
    model = SteeringModel.of(fmu_path)  # checked and opened once, extracted once
    steering_parameters = model.parameter_set(preset, steering_parameters)  # the preset, then single values

    speed_start, speed_end = math.sqrt(radius * start_lateral_acceleration), math.sqrt(radius * end_lateral_acceleration)
    block = max(1, int(round(speed_update / step_size)))
    settle_steps = int(round(settle_time / step_size))
    ramp_blocks = int(math.ceil((speed_end - speed_start) / speed_rate / (block * step_size)))
    total = settle_steps + ramp_blocks * block
    with CoSimulation(model, speed=speed_start, duration=total * step_size, vehicle=vehicle,
                      steering_parameters=steering_parameters, step_size=step_size,
                      progress=_progress(progress, "constant radius", total * step_size)) as sim:
        driver = ConstantRadiusDriver(radius, _driver_model(sim, vehicle), step_size=step_size, speed=sim.speed)
        sim.advance(settle_steps, driver)
        speeds = [min(speed_start + speed_rate * (n + 0.5) * block * step_size, speed_end) for n in range(ramp_blocks)]

        def tell_driver(speed: float) -> None:
            driver.speed = speed

        sim.advance_at_speeds(speeds, block, driver, tell_driver)  # set_speed, then advance, block by block
        history = sim.history()
    if sim.progress:
        sim.progress.done()
    return history, constant_radius_indices(history, radius=radius, ramp_start=settle_steps * step_size,
                                            gradient_range=gradient_range)


def constant_radius_indices(history: np.ndarray, *, radius: float, ramp_start: float,
                            gradient_range: tuple[float, float] = GRADIENT_RANGE) -> ConstantRadiusIndices:
    """Steering-wheel angle gradient and radius check of a constant-radius history."""
    ramp = history[history["time"] >= ramp_start]
    ay = ramp["vehicle.lateralAcceleration"]
    sw = ramp["steeringWheel.angle"]
    low, high = gradient_range
    if ay.max() < high or ay.min() > low:
        raise ValueError(f"the run covers a_y from {ay.min():.3f} to {ay.max():.3f} m/s^2, not the gradient range {gradient_range!r}")
    slope, _ = ix.slope_between(ay, sw, low, high)
    speed = ramp["vehicle.speed"]
    path_radius = speed ** 2 / ay
    yaw_radius = speed / ramp["vehicle.yawRate"]
    return ConstantRadiusIndices(
        radius=radius,
        steering_wheel_angle_gradient=slope,
        steering_wheel_angle_gradient_per_g=slope * GRAVITY,
        gradient_low=low, gradient_high=high,
        steering_wheel_angle_at_low=ix.local_value(ay, sw, low, LOCAL_FIT_HALF_WIDTH),
        radius_deviation_max=100.0 * float(np.max(np.abs(path_radius / radius - 1.0))),
        yaw_rate_radius_deviation_max=100.0 * float(np.max(np.abs(yaw_radius / radius - 1.0))),
        speed_low=float(speed[0]), speed_high=float(speed[-1]))


# --- 3. steer release ---------------------------------------------------------------------

@dataclass(frozen=True)
class SteerReleaseIndices(IndexRecord):
    """Indices of cornering with steer release."""

    speed: float = _unit("m/s", "vehicle speed")
    release_time: float = _unit("s", "time of the release (switch to torque mode, 0 N.m)")
    lateral_acceleration_at_release: float = _unit("m/s^2", "lateral acceleration at the release")
    steering_wheel_angle_at_release: float = _unit("rad", "steering-wheel angle held before the release")
    yaw_rate_at_release: float = _unit("rad/s", "yaw rate at the release")
    yaw_rate_first_peak: float = _unit("rad/s", "first peak of the yaw rate after the release")
    time_to_first_peak: float = _unit("s", "time from the release to the first yaw-rate peak")
    yaw_rate_final: float = _unit("rad/s", "final steady yaw rate (mean of the last second)")
    yaw_rate_magnitude_ratio: float = _unit("1", "(first peak - value at release)/(final value - value at release)")
    steering_wheel_angle_first_peak: float = _unit("rad", "first steering-wheel angle peak after the release (overshoot through centre)")


def steer_release(fmu_path, *, speed: float = RELEASE_SPEED, lateral_acceleration: float = RELEASE_LATERAL_ACCELERATION,
                  ramp_time: float = 2.0,
                  settle_time: float = 5.0, hold_time: float = 2.0, after_release: float = 6.0,
                  vehicle: Vehicle = Vehicle(), steering_parameters: Mapping[str, float] | None = None, preset: str | None = None,
                  step_size: float = 1e-3, progress: bool = False):
    """Cornering with steer release (ISO 17288 style).

    Angle mode: a PI driver steers to ``lateral_acceleration`` (m/s^2, ramped over
    ``ramp_time``, then ``settle_time`` to settle), the steering wheel is then held still for
    ``hold_time``; at that communication point the FMU switches to torque mode with zero
    torque (hands off) and runs ``after_release`` seconds. Returns
    ``(history, SteerReleaseIndices)``.
    """
    history, release_time = steer_release_history(
        fmu_path, speed=speed, lateral_acceleration=lateral_acceleration, ramp_time=ramp_time,
        settle_time=settle_time, hold_time=hold_time, after_release=after_release, vehicle=vehicle,
        steering_parameters=steering_parameters, preset=preset, step_size=step_size, progress=progress)
    return history, steer_release_indices(history, release_time=release_time)


def steer_release_history(fmu_path, *, speed: float = RELEASE_SPEED,
                          lateral_acceleration: float = RELEASE_LATERAL_ACCELERATION,
                          ramp_time: float = 2.0, settle_time: float = 5.0, hold_time: float = 2.0,
                          after_release: float = 6.0, vehicle: Vehicle = Vehicle(),
                          steering_parameters: Mapping[str, float] | None = None, preset: str | None = None, step_size: float = 1e-3,
                          progress: bool = False):
    """The run of :func:`steer_release` without its indices: ``(history, release_time)`` (s).

    For studies whose released oscillation need not settle (the coupling-step study).
    """
    check_speed(speed)
    _check_positive("lateral_acceleration", lateral_acceleration, "m/s^2")
    _check_positive("ramp_time", ramp_time, "s", allow_zero=True)
    _check_positive("settle_time", settle_time, "s")
    _check_positive("hold_time", hold_time, "s")
    _check_positive("step_size", step_size, "s")
    if not (isinstance(after_release, (int, float)) and after_release >= MIN_AFTER_RELEASE):
        raise ValueError(f"after_release = {after_release!r} s is refused: at least {MIN_AFTER_RELEASE:g} s are needed "
                         f"for the final value")
    model = SteeringModel.of(fmu_path)  # checked and opened once, extracted once
    steering_parameters = model.parameter_set(preset, steering_parameters)  # the preset, then single values

    hold_from = ramp_time + settle_time
    release_steps = int(round((hold_from + hold_time) / step_size))
    free_steps = int(round(after_release / step_size))
    total = release_steps + free_steps
    with CoSimulation(model, speed=speed, duration=total * step_size, vehicle=vehicle,
                      steering_parameters=steering_parameters, step_size=step_size,
                      progress=_progress(progress, "steer release", total * step_size)) as sim:
        driver = LateralAccelerationHold(lateral_acceleration, _driver_model(sim, vehicle), speed=speed,
                                         step_size=step_size, ramp_time=ramp_time, hold_from=hold_from)
        sim.advance(release_steps, driver)
        sim.set_mode(TORQUE_MODE)
        sim.advance(free_steps, HandsOff())
        history = sim.history()
    if sim.progress:
        sim.progress.done()
    return history, release_steps * step_size


def steer_release_indices(history: np.ndarray, *, release_time: float) -> SteerReleaseIndices:
    """Yaw-rate magnitude ratio and companions of a steer-release history."""
    t = history["time"]
    r = history["vehicle.yawRate"]
    sw = history["steeringWheel.angle"]
    k = int(np.searchsorted(t, release_time - 1e-9))
    last_second = t >= t[-1] - FINAL_VALUE_WINDOW
    final = float(np.mean(r[last_second]))
    peak_time, peak = ix.first_peak(t, r, t[k], final)
    sw_final = float(np.mean(sw[last_second]))
    _, sw_peak = ix.first_peak(t, sw, t[k], sw_final)
    return SteerReleaseIndices(
        speed=float(history["vehicle.speed"][k]),
        release_time=float(t[k]),
        lateral_acceleration_at_release=float(history["vehicle.lateralAcceleration"][k]),
        steering_wheel_angle_at_release=float(sw[k]),
        yaw_rate_at_release=float(r[k]),
        yaw_rate_first_peak=peak,
        time_to_first_peak=peak_time - float(t[k]),
        yaw_rate_final=final,
        yaw_rate_magnitude_ratio=ix.magnitude_ratio(float(r[k]), peak, final),
        steering_wheel_angle_first_peak=sw_peak)


# --- free control ---------------------------------------------------------------------------

@dataclass(frozen=True)
class ReleasedSteeringIndices(IndexRecord):
    """How the released steering's oscillation develops (free control)."""

    speed: float = _unit("m/s", "vehicle speed")
    initial_steering_wheel_angle: float = _unit("rad", "steering-wheel angle at the start, hands off")
    growth_rate: float = _unit("1/s", "growth rate of the steering-wheel oscillation (negative: decays)")
    frequency: float = _unit("Hz", "frequency of the steering-wheel oscillation")


def released_steering(fmu_path, *, speed: float, steering_wheel_angle: float = 5.0 * DEG,
                      duration: float = 8.0, skip: float = 1.0, vehicle: Vehicle = Vehicle(),
                      steering_parameters: Mapping[str, float] | None = None, preset: str | None = None, step_size: float = 1e-3,
                      progress: bool = False):
    """Free control: hands off from the start (torque mode, zero torque) with the steering wheel
    turned to ``steering_wheel_angle`` (rad) and the car running straight at ``speed`` (m/s).

    The growth rate of the steering-wheel oscillation after ``skip`` seconds tells stable
    (negative) from unstable (positive). Returns ``(history, ReleasedSteeringIndices)``.
    """
    check_speed(speed)
    _check_positive("duration", duration, "s")
    _check_positive("step_size", step_size, "s")
    if not (isinstance(skip, (int, float)) and 0.0 <= skip < duration):
        raise ValueError(f"skip = {skip!r} s is refused: it must lie in [0, duration)")
    model = SteeringModel.of(fmu_path)  # checked and opened once, extracted once
    steering_parameters = model.parameter_set(preset, steering_parameters)  # the preset, then single values
    steps = int(round(duration / step_size))
    with CoSimulation(model, speed=speed, duration=steps * step_size, vehicle=vehicle,
                      steering_parameters=steering_parameters, step_size=step_size, mode=TORQUE_MODE,
                      steering_wheel_angle=steering_wheel_angle,
                      progress=_progress(progress, "released steering", steps * step_size)) as sim:
        sim.advance(steps, HandsOff())
        history = sim.history()
    if sim.progress:
        sim.progress.done()
    late = history[history["time"] >= skip]
    sw = late["steeringWheel.angle"]
    crossings = np.flatnonzero(np.signbit(sw[1:]) != np.signbit(sw[:-1]))
    frequency = (0.5 * (crossings.size - 1) / (late["time"][crossings[-1]] - late["time"][crossings[0]])
                 if crossings.size >= 3 else math.nan)
    return history, ReleasedSteeringIndices(
        speed=speed, initial_steering_wheel_angle=steering_wheel_angle,
        growth_rate=ix.envelope_growth_rate(late["time"], sw), frequency=frequency)


# --- 4. on-centre weave ------------------------------------------------------------------

WEAVE_SPEED = from_kmh(100.0)
"""Speed of the on-centre weave, m/s (100 km/h)."""
WEAVE_FREQUENCY = 0.2
"""Steering frequency of the weave, Hz."""
WEAVE_LATERAL_ACCELERATION = 2.0
"""Peak lateral acceleration the weave's amplitude is sized for, m/s^2."""


@dataclass(frozen=True)
class WeaveIndices(IndexRecord):
    """On-centre indices of the weave, from its cross plots over the measured cycles."""

    speed: float = _unit("m/s", "vehicle speed")
    frequency: float = _unit("Hz", "steering frequency")
    amplitude: float = _unit("rad", "steering-wheel amplitude (sized for the peak lateral acceleration)")
    peak_lateral_acceleration: float = _unit("m/s^2", "peak lateral acceleration reached (half peak to peak)")
    peak_torque: float = _unit("N.m", "peak steering-wheel torque (half peak to peak)")
    torque_at_zero_ay: float = _unit("N.m", "steering-wheel torque at 0 g: half the loop's width in torque at a_y = 0")
    torque_gradient_at_zero_ay: float = _unit("N.m/(m/s^2)", "slope of torque over a_y near 0 g, mean of both branches")
    ay_at_zero_torque: float = _unit("m/s^2", "lateral acceleration at 0 N.m: half the loop's width in a_y at torque 0")
    steering_sensitivity: float = _unit("(m/s^2)/rad", "a_y per steering-wheel angle near 0 g, mean of both branches")
    angle_hysteresis: float = _unit("rad", "steering-wheel angle hysteresis: the loop's width in angle at a_y = 0")
    measured_from: float = _unit("s", "start of the measured cycles")


def weave(fmu_path, *, speed: float = WEAVE_SPEED, frequency: float = WEAVE_FREQUENCY,
          lateral_acceleration: float = WEAVE_LATERAL_ACCELERATION, amplitude: float | None = None,
          settle_cycles: int = 2, measured_cycles: int = 4, vehicle: Vehicle = Vehicle(),
          steering_parameters: Mapping[str, float] | None = None, preset: str | None = None,
          step_size: float = 1e-3, progress: bool = False):
    """On-centre weave (ISO 13674-1 style): a steering-wheel sine in angle mode.

    ``speed`` m/s, ``frequency`` Hz; the amplitude (rad) is sized so that the linear model of
    steering and car (:func:`~steering_harness.theory.compliant_angle_input_response`, with the
    FMU's on-centre constants) reaches ``lateral_acceleration`` (m/s^2) at ``frequency``, then
    scaled once by what a first run reaches (the torsion bar, assist and friction are not in the
    linear model), unless ``amplitude`` is given. ``settle_cycles`` run first, the indices come from the
    ``measured_cycles`` after them (:func:`~steering_harness.indices.weave_indices`). Returns
    ``(history, WeaveIndices)``.
    """
    check_speed(speed)
    _check_positive("frequency", frequency, "Hz")
    _check_positive("lateral_acceleration", lateral_acceleration, "m/s^2")
    _check_positive("step_size", step_size, "s")
    if amplitude is not None:
        _check_positive("amplitude", amplitude, "rad")
    for name, n in (("settle_cycles", settle_cycles), ("measured_cycles", measured_cycles)):
        if not (isinstance(n, int) and n >= (0 if name == "settle_cycles" else 1)):
            raise ValueError(f"{name} = {n!r} is refused: a whole number of cycles (measured at least 1)")
    model = SteeringModel.of(fmu_path)  # checked and opened once, extracted once
    steering_parameters = model.parameter_set(preset, steering_parameters)  # the preset, then single values

    settle = settle_cycles / frequency
    steps = int(round((settle_cycles + measured_cycles) / frequency / step_size))
    if amplitude is None:  # the linear model's amplitude, then one calibration run that scales it
        steering = read_steering_constants(model, steering_parameters)
        _, ay_per_angle = compliant_angle_input_response(frequency, speed, vehicle, steering)
        amplitude = lateral_acceleration / abs(ay_per_angle)
        history = _weave_run(model, amplitude, frequency, steps, speed, vehicle, steering_parameters, step_size, None)
        reached = weave_indices(history, measured_from=settle, frequency=frequency, amplitude=amplitude)
        amplitude *= lateral_acceleration / reached.peak_lateral_acceleration
    history = _weave_run(model, amplitude, frequency, steps, speed, vehicle, steering_parameters, step_size,
                         _progress(progress, "weave", steps * step_size))
    return history, weave_indices(history, measured_from=settle, frequency=frequency, amplitude=amplitude)


def _weave_run(model, amplitude, frequency, steps, speed, vehicle, steering_parameters, step_size, progress):
    with CoSimulation(model, speed=speed, duration=steps * step_size, vehicle=vehicle,
                      steering_parameters=steering_parameters, step_size=step_size, progress=progress) as sim:
        t = np.arange(steps + 1) * step_size
        sim.advance(steps, OpenLoop(amplitude * np.sin(2.0 * math.pi * frequency * t), step_size))
        history = sim.history()
    if progress:
        progress.done()
    return history


def weave_indices(history: np.ndarray, *, measured_from: float, frequency: float, amplitude: float) -> WeaveIndices:
    """The weave's indices from the part of ``history`` from ``measured_from`` (s) on."""
    part = history[history["time"] >= measured_from - 1e-9]
    got = ix.weave_indices(part["vehicle.lateralAcceleration"], part["steeringWheel.torque"],
                           part["steeringWheel.angle"])
    return WeaveIndices(
        speed=float(np.mean(part["vehicle.speed"])), frequency=frequency, amplitude=amplitude,
        peak_lateral_acceleration=got["peak_lateral_acceleration"], peak_torque=got["peak_torque"],
        torque_at_zero_ay=got["torque_at_zero_ay"], torque_gradient_at_zero_ay=got["torque_gradient_at_zero_ay"],
        ay_at_zero_torque=got["ay_at_zero_torque"], steering_sensitivity=got["steering_sensitivity"],
        angle_hysteresis=got["angle_hysteresis"], measured_from=measured_from)


# --- 5. step steer ---------------------------------------------------------------------------

STEP_STEER_SPEED = from_kmh(100.0)
"""Speed of the step steer, m/s (100 km/h)."""
STEP_STEER_LATERAL_ACCELERATION = 4.0
"""Steady lateral acceleration the step steer's angle is sized for, m/s^2."""
STEADY_WINDOW = 0.5
"""The last seconds of a step-steer run averaged for its steady values, s."""


@dataclass(frozen=True)
class StepSteerIndices(IndexRecord):
    """Steady state and yaw-rate response of a steering-wheel angle step (ISO 7401 style)."""

    speed: float = _unit("m/s", "vehicle speed")
    steering_wheel_angle: float = _unit("rad", "steering-wheel angle of the step")
    step_time: float = _unit("s", "time of the step: the middle of its ramp")
    lateral_acceleration: float = _unit("m/s^2", "steady lateral acceleration (mean of the last 0.5 s)")
    yaw_rate: float = _unit("rad/s", "steady yaw rate (mean of the last 0.5 s)")
    steering_wheel_torque: float = _unit("N.m", "steady steering-wheel torque (mean of the last 0.5 s)")
    wheel_angle_mean: float = _unit("rad", "steady mean front-wheel angle, the FMU's wheel.angleMean")
    steady_deviation: float = _unit("1", "largest relative deviation of the yaw rate from its steady value in the last 0.5 s")
    yaw_rate_rise_time: float = _unit("s", "yaw rate from 10 % to 90 % of its steady value")
    yaw_rate_response_time: float = _unit("s", "from the step (50 % of the steering input) to 90 % of the steady yaw rate")
    yaw_rate_peak_time: float = _unit("s", "from the step to the yaw rate's peak")
    yaw_rate_overshoot: float = _unit("1", "(peak - steady) / steady yaw rate")


def step_steer(fmu_path, *, speed: float = STEP_STEER_SPEED, lateral_acceleration: float = STEP_STEER_LATERAL_ACCELERATION,
               angle: float | None = None, ramp_time: float = 0.1, before: float = 0.5, duration: float = 8.0,
               vehicle: Vehicle = Vehicle(), steering_parameters: Mapping[str, float] | None = None,
               preset: str | None = None, step_size: float = 1e-3, progress: bool = False):
    """A steering-wheel angle step in angle mode from straight running (ISO 7401 style).

    ``before`` s straight, then the steering wheel ramps in ``ramp_time`` s to ``angle`` (rad; by
    default the angle the linear steady state, with the gear's compliance in C_f,eff, gives
    ``lateral_acceleration`` m/s^2 at ``speed``) and holds for ``duration`` s, long enough for the
    steady values (the last 0.5 s) to settle to 1e-9. Returns ``(history, StepSteerIndices)``.
    """
    check_speed(speed)
    _check_positive("lateral_acceleration", lateral_acceleration, "m/s^2")
    _check_positive("ramp_time", ramp_time, "s")
    _check_positive("before", before, "s", allow_zero=True)
    _check_positive("step_size", step_size, "s")
    if not (isinstance(duration, (int, float)) and duration >= 2.0 * STEADY_WINDOW):
        raise ValueError(f"duration = {duration!r} s is refused: at least {2 * STEADY_WINDOW:g} s after the step")
    model = SteeringModel.of(fmu_path)
    steering_parameters = model.parameter_set(preset, steering_parameters)
    if angle is None:
        steering = read_steering_constants(model, steering_parameters)
        cf_eff = effective_front_cornering_stiffness(vehicle, steering)
        gain = steady_state_yaw_rate_gain(speed, vehicle, steering.overall_ratio, cf_eff)
        angle = lateral_acceleration / (speed * gain)
    elif not (isinstance(angle, (int, float)) and math.isfinite(angle) and angle != 0.0):
        raise ValueError(f"angle = {angle!r} rad is refused: it must be finite and not zero")
    steps = int(round((before + ramp_time + duration) / step_size))
    t = np.arange(steps + 1) * step_size
    samples = angle * np.clip((t - before) / ramp_time, 0.0, 1.0)
    with CoSimulation(model, speed=speed, duration=steps * step_size, vehicle=vehicle,
                      steering_parameters=steering_parameters, step_size=step_size,
                      progress=_progress(progress, "step steer", steps * step_size)) as sim:
        sim.advance(steps, OpenLoop(samples, step_size))
        history = sim.history()
    if sim.progress:
        sim.progress.done()
    return history, step_steer_indices(history, step_time=before + 0.5 * ramp_time, angle=float(angle))


def step_steer_indices(history: np.ndarray, *, step_time: float, angle: float) -> StepSteerIndices:
    """The step steer's indices from its history (the step at ``step_time`` s, the middle of its ramp)."""
    t, r = history["time"], history["vehicle.yawRate"]
    steady = t >= t[-1] - STEADY_WINDOW + 1e-9
    r_ss = float(np.mean(r[steady]))
    k_peak = int(np.argmax(np.abs(r)))
    return StepSteerIndices(
        speed=float(np.mean(history["vehicle.speed"])), steering_wheel_angle=angle, step_time=step_time,
        lateral_acceleration=float(np.mean(history["vehicle.lateralAcceleration"][steady])), yaw_rate=r_ss,
        steering_wheel_torque=float(np.mean(history["steeringWheel.torque"][steady])),
        wheel_angle_mean=float(np.mean(history["wheel.angleMean"][steady])),
        steady_deviation=float(np.max(np.abs(r[steady] / r_ss - 1.0))),
        yaw_rate_rise_time=ix.crossing_time(t, r, 0.9 * r_ss) - ix.crossing_time(t, r, 0.1 * r_ss),
        yaw_rate_response_time=ix.crossing_time(t, r, 0.9 * r_ss) - step_time,
        yaw_rate_peak_time=float(t[k_peak]) - step_time,
        yaw_rate_overshoot=float(r[k_peak]) / r_ss - 1.0)
