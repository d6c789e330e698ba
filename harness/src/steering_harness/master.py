"""The co-simulation master: the steering FMU and the single-track vehicle, step by step.

Every communication step (default 1 ms) at time ``t_k``:

1. the vehicle, from its state ``(v_y, r)_k`` and the FMU's wheel angles ``delta_L,k``,
   ``delta_R,k``, gives the tyre forces, the lateral acceleration and the kingpin moments;
2. the driver gives the steering-wheel angle (angle mode) or torque (torque mode) and its
   rate over the step (:mod:`steering_harness.drivers`);
3. ``fmi2SetReal`` sets driver input and kingpin moments, ``fmi2SetRealInputDerivatives``
   the driver input's first derivative (so the FMU runs the input along the driver's line
   over the step instead of holding it, DESIGN.md section 3.1), ``fmi2GetReal`` reads every
   Real output at ``t_k`` (so outputs with direct feedthrough, such as the steering-wheel
   angle and torque, belong to the inputs of ``t_k``);
4. ``fmi2DoStep`` advances the FMU to ``t_k+1`` with the kingpin moments held;
5. ``fmi2GetReal`` reads the new wheel angles, and the vehicle advances exactly with the
   wheel angles ramped between ``t_k`` and ``t_k+1`` (see :mod:`steering_harness.vehicle`).

With the car's low-speed moments on (:mod:`steering_harness.low_speed_moments`), step 1 adds
the weight's moment at the wheel angles and the bore patches' moment at their deflections, and
step 5 carries the deflections over the step (the wheel angles' change, the distance rolled) by
the patch's exact map; the deflections are the car's state beside ``(v_y, r)``. At standstill
(speed 0) the car does not move: no tyre forces, ``v_y = r = 0``, only those moments act.

Row k of the record is the communication point ``t_k``: FMU outputs, vehicle state and
kingpin moments there. The value-reference arrays are ctypes arrays prepared once;
``fmi2GetReal`` writes straight into the numpy record (one ctypes view of the whole record,
addressed by byte offset), the vehicle columns are collected per chunk and written with one
numpy assignment. The loop calls the FMU's C functions directly (fmpy's ctypes functions,
without its per-call Python wrapper) and checks each status itself. Speed is constant within :meth:`advance`;
:meth:`set_speed` re-discretises the vehicle between calls, and :meth:`advance_at_speeds` runs a
schedule of speeds, a few steps each, in one loop (the constant-radius ramp).
"""

from __future__ import annotations

import math
import sys
import time as wallclock
from ctypes import PyDLL, byref, c_double, c_int, c_size_t, c_void_p
from typing import Callable, Mapping, Protocol, Sequence

import numpy as np
from fmpy.fmi2 import fmi2Integer, fmi2Real, fmi2True, fmi2ValueReference, fmi2Warning

from .fmu import ANGLE_MODE, TORQUE_MODE, FmuError, SteeringInstance, SteeringModel
from .vehicle import Vehicle, check_speed, loop_coefficients, schedule_coefficients

RECORDED_VEHICLE = ("vehicle.lateralVelocity", "vehicle.yawRate", "vehicle.lateralAcceleration",
                    "kingpin.momentLeft", "kingpin.momentRight")
"""Columns written by the loop after the FMU outputs, in this order."""

RECORDED_LOW_SPEED = ("kingpin.weightMomentLeft", "kingpin.weightMomentRight", "kingpin.boreMomentLeft",
                      "kingpin.boreMomentRight", "tyre.boreDeflectionLeft", "tyre.boreDeflectionRight")
"""The low-speed moments' columns (N.m, rad), after those: written by the loop when they are on, 0 when off."""

STANDSTILL = (1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0)
"""The vehicle's loop coefficients at speed 0: the car stands still."""

LEADING = ("time", "driver.mode", "vehicle.speed")
"""Columns filled per phase, before the FMU outputs."""

DERIVED = ("tyre.forceLeft", "tyre.forceRight", "tyre.forceRear", "tyre.slipAngleLeft", "tyre.slipAngleRight",
           "tyre.slipAngleRear", "vehicle.sideslipAngle", "vehicle.pathCurvature", "vehicle.yawAngle",
           "vehicle.positionX", "vehicle.positionY")
"""Columns computed from the others when the history is taken."""

CHUNK = 5000
"""Steps between progress reports."""

ONE, TWO, THREE = c_size_t(1), c_size_t(2), c_size_t(3)
"""Value-reference counts of the loop's calls, as the C type the FMI functions take."""


def _bare_function(library: PyDLL, name: str):
    """A new ctypes function object for the FMU library's ``name``: returns fmi2Status, no argtypes."""
    function = library[name]  # item access makes a new object
    function.restype = c_int
    function.argtypes = None
    return function


def _holding_the_gil(slave) -> PyDLL:
    """The FMU's library, loaded already by fmpy, seen through ctypes.PyDLL: its functions are
    called without releasing the GIL (fmpy's, through CDLL, release it and take it back around
    every call). The FMU's calls take microseconds and the loop is the only Python thread with
    work to do, so the release bought nothing and cost 13 % of a call (45 of 330 ns). The
    FMU's logger callback runs as before: ctypes callbacks take the GIL the caller holds."""
    return PyDLL(slave.dll._name, handle=slave.dll._handle)  # the same handle: no second dlopen


STATUS_NAMES = {0: "OK", 1: "Warning", 2: "Discard", 3: "Error", 4: "Fatal", 5: "Pending"}
"""fmi2Status values by name, for error messages."""


MAX_STEP_SIZE = 0.1

# The FMU's choice for a step without input derivatives: 1 ramps to the value, 0 holds it.
HOLD_PARAMETER = "driver.angleInterpolation"
"""Longest communication step the master accepts, s. The study's manoeuvres use 1 ms; the
coupling-step study (:mod:`steering_harness.coupling_step`) goes up to this limit, past the
step where the released steering of the harness car stops decaying."""


class Driver(Protocol):
    """What a driver does at each communication point: the FMU's driver input (rad or N.m)
    and its rate over the following step (rad/s or N.m/s; 0 holds the input)."""

    def command(self, step: int, time: float, yaw_rate: float, lateral_acceleration: float) -> tuple[float, float]: ...


class Progress:
    """A one-line progress report on stderr, rewritten at most every ``interval`` seconds."""

    def __init__(self, label: str, total_time: float, *, stream=None, interval: float = 0.5) -> None:
        self.label, self.total, self.stream, self.interval = label, total_time, stream or sys.stderr, interval
        self._last = -math.inf
        self._start = wallclock.perf_counter()

    def __call__(self, simulated_time: float) -> None:
        now = wallclock.perf_counter()
        if now - self._last >= self.interval:
            self._last = now
            share = 100.0 * simulated_time / self.total if self.total > 0 else 100.0
            self.stream.write(f"\r{self.label}: {share:5.1f} % ({simulated_time:6.1f} s of {self.total:.1f} s simulated, "
                              f"{now - self._start:5.1f} s wall)")
            self.stream.flush()

    def done(self) -> None:
        self.stream.write(f"\r{self.label}: done, {self.total:.1f} s simulated in "
                          f"{wallclock.perf_counter() - self._start:.1f} s wall" + " " * 20 + "\n")
        self.stream.flush()


class CoSimulation:
    """One manoeuvre's co-simulation of the steering FMU with the single-track vehicle.

    ``duration`` (s) sizes the record; ``advance`` refuses to run past it. The FMU starts
    in ``mode`` with the steering wheel at ``steering_wheel_angle`` (rad), the vehicle in
    straight running at ``speed`` (m/s) unless ``lateral_velocity`` and ``yaw_rate`` say
    otherwise; ``speed`` 0 is a car at rest (parking). The bore patches start untwisted.
    Close it (or use ``with``) to free the FMU instance.
    """

    def __init__(self, fmu_path, *, speed: float, duration: float, vehicle: Vehicle = Vehicle(),
                 steering_parameters: Mapping[str, float] | None = None, step_size: float = 1e-3,
                 mode: int = ANGLE_MODE, steering_wheel_angle: float = 0.0,
                 lateral_velocity: float = 0.0, yaw_rate: float = 0.0,
                 progress: Callable[[float], None] | None = None) -> None:
        check_speed(speed, standstill=True)
        if speed == 0.0 and (lateral_velocity != 0.0 or yaw_rate != 0.0):
            raise ValueError(f"lateral_velocity = {lateral_velocity!r} m/s, yaw_rate = {yaw_rate!r} rad/s are refused "
                             f"at speed 0: a car at rest has neither")
        if not (isinstance(step_size, (int, float)) and math.isfinite(step_size) and 0.0 < step_size <= MAX_STEP_SIZE):
            raise ValueError(f"step_size = {step_size!r} s is refused: the communication step must lie in "
                             f"(0, {MAX_STEP_SIZE}] s (the manoeuvres use 1 ms; longer steps let the released "
                             f"steering oscillate without decay, see `python -m steering_harness coupling-step`)")
        if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration >= step_size):
            raise ValueError(f"duration = {duration!r} s is refused: it must be at least one step_size ({step_size} s)")
        model = SteeringModel.of(fmu_path)
        self.model, self.vehicle, self.step_size = model, vehicle, float(step_size)
        self.progress = progress
        steering_parameters = dict(steering_parameters or {})
        if HOLD_PARAMETER in model.integer_parameters:
            # This master sends the driver's rate on every step it has one; a step it sends
            # none for is held, as the driver's command says (the FMU's default would ramp
            # to it, for hosts that cannot send rates: DESIGN.md 3.1).
            steering_parameters.setdefault(HOLD_PARAMETER, 0)
        self.instance = SteeringInstance(model, steering_parameters=steering_parameters, mode=mode,
                                         steering_wheel_angle=steering_wheel_angle, vehicle_speed=speed)
        try:
            self.steering = self.instance.steering_constants() if steering_wheel_angle == 0.0 else None
            self._prepare_record(int(round(duration / self.step_size)))
            self._prepare_calls()
        except BaseException:
            self.instance.close()
            raise
        self.mode = mode
        self.step = 0
        self.lateral_velocity, self.yaw_rate = float(lateral_velocity), float(yaw_rate)
        self.bore_deflections = (0.0, 0.0)
        """The front tyres' bore-patch deflections (left, right), rad: the car's state beside (v_y, r)."""
        self.wheel_angles = tuple(self.instance.get("wheel.angleLeft", "wheel.angleRight"))
        self._weight, self._patch = vehicle.weight_moment(), vehicle.bore_patch()
        self.set_speed(speed)

    # -- set-up ---------------------------------------------------------------------------

    def _prepare_record(self, steps: int) -> None:
        self.fmu_columns = self.model.real_outputs
        names = LEADING + self.fmu_columns + RECORDED_VEHICLE + RECORDED_LOW_SPEED + DERIVED
        self.columns = names
        self.capacity = steps
        self._buffer = np.full((steps, len(names)), np.nan)
        # A ctypes double at the record's first byte: byref(record, offset) is a pointer to
        # double anywhere in the record, so fmi2GetReal writes row k's FMU outputs at byte
        # k * row_bytes + outputs_byte; the vehicle columns follow them.
        self._record = fmi2Real.from_buffer(self._buffer)
        self._row_bytes = len(names) * self._buffer.itemsize
        self._outputs_byte = len(LEADING) * self._buffer.itemsize
        self._vehicle_column = len(LEADING) + len(self.fmu_columns)

    def _prepare_calls(self) -> None:
        vr = self.model.value_references
        self._vr_inputs = {
            ANGLE_MODE: (fmi2ValueReference * 3)(vr["driver.steeringWheelAngle"], vr["kingpin.momentLeft"], vr["kingpin.momentRight"]),
            TORQUE_MODE: (fmi2ValueReference * 3)(vr["driver.steeringWheelTorque"], vr["kingpin.momentLeft"], vr["kingpin.momentRight"]),
        }
        self._inputs = (fmi2Real * 3)()
        self._vr_driver = {
            ANGLE_MODE: (fmi2ValueReference * 1)(vr["driver.steeringWheelAngle"]),
            TORQUE_MODE: (fmi2ValueReference * 1)(vr["driver.steeringWheelTorque"]),
        }
        self._first_order = (fmi2Integer * 1)(1)
        self._rate = (fmi2Real * 1)()
        self._constants: dict[int, tuple] = {}
        self._vr_outputs = (fmi2ValueReference * len(self.fmu_columns))(*[vr[n] for n in self.fmu_columns])
        self._vr_wheels = (fmi2ValueReference * 2)(vr["wheel.angleLeft"], vr["wheel.angleRight"])
        self._wheels = (fmi2Real * 2)()
        speed = vr.get("vehicle.speed")  # an FMU without the input: advance_at_speeds sets nothing
        self._vr_speed = None if speed is None else (fmi2ValueReference * 1)(speed)
        self._speed_value = (fmi2Real * 1)()

    # -- control -------------------------------------------------------------------------

    @property
    def time(self) -> float:
        """The current communication point, s."""
        return self.step * self.step_size

    def set_speed(self, speed: float) -> None:
        """Sets the vehicle speed (m/s) for the following steps, and the FMU's input
        ``vehicle.speed`` with it (the assist reads it). 0 stands the car still, which it must be
        already (no lateral velocity, no yaw rate)."""
        speed = check_speed(speed, standstill=True)
        if speed == 0.0 and (self.lateral_velocity != 0.0 or self.yaw_rate != 0.0):
            raise ValueError(f"speed = 0 m/s is refused while the car moves (lateral velocity "
                             f"{self.lateral_velocity!r} m/s, yaw rate {self.yaw_rate!r} rad/s)")
        self.speed = speed
        self.instance.set_vehicle_speed(self.speed)
        self._coefficients = (STANDSTILL if speed == 0.0 else
                              loop_coefficients(self.vehicle, self.speed, self.step_size))

    def set_integer_input(self, name: str, value: int) -> None:
        """Sets an Integer input of the FMU (``sbw.clutch``) at the current communication point:
        the FMU holds it from there until it is set again. Between :meth:`advance` calls, as
        :meth:`set_mode` is (the hot loop sends the driver's Real input and the kingpin moments only)."""
        self.instance.set_integer_input(name, value)

    def set_mode(self, mode: int) -> None:
        """Switches driver.mode at the current communication point (1 angle, 2 torque)."""
        self.instance.set_mode(mode)
        self.mode = mode

    def advance(self, steps: int, driver: Driver) -> None:
        """Runs ``steps`` communication steps with ``driver`` in the current mode and speed."""
        self._check_room(steps)
        begin = self.step
        self._buffer[begin:begin + steps, 1] = self.mode
        self._buffer[begin:begin + steps, 2] = self.speed
        while self.step < begin + steps:
            self._run([(self.speed, self._coefficients, min(CHUNK, begin + steps - self.step))], driver)
            if self.progress is not None:
                self.progress(self.time)

    def advance_at_speeds(self, speeds: Sequence[float], block: int, driver: Driver,
                          on_speed: Callable[[float], None] | None = None) -> None:
        """Runs ``block`` steps at each speed of ``speeds`` (m/s) in turn, calling ``on_speed(speed)``
        as each speed begins (to tell the driver).

        The same as ``for s in speeds: set_speed(s); on_speed(s); advance(block, driver)``,
        value for value, in one loop: a slow speed ramp changes the speed every few steps (the
        sweep's constant-radius ramp 13 000 times in 26 000 steps), and a call of
        :meth:`advance` and :meth:`set_speed` per block cost a third of that manoeuvre.
        """
        speeds = tuple(map(float, speeds))  # checked where the schedule is discretised, once per schedule
        if not (isinstance(block, int) and block >= 1):
            raise ValueError(f"block = {block!r} is refused: a whole number of steps, at least 1")
        self._check_room(len(speeds) * block)
        if not speeds:
            return
        coefficients = schedule_coefficients(self.vehicle, speeds, self.step_size)
        begin = self.step
        self._buffer[begin:begin + len(speeds) * block, 1] = self.mode
        self._buffer[begin:begin + len(speeds) * block, 2] = np.repeat(speeds, block)
        per_run = max(1, CHUNK // block)
        for first in range(0, len(speeds), per_run):
            last = min(first + per_run, len(speeds))
            self._run([(speeds[n], coefficients[n], block) for n in range(first, last)], driver,
                      set_speed=True, on_speed=on_speed)
            if self.progress is not None:
                self.progress(self.time)
        self.speed, self._coefficients = speeds[-1], coefficients[-1]

    def _check_room(self, steps: int) -> None:
        if steps < 0 or self.step + steps > self.capacity:
            raise ValueError(f"steps = {steps}: the record holds {self.capacity} steps and {self.step} are used")

    def _loop_constants(self, mode: int) -> tuple:
        """What the loop needs besides the speed's coefficients, gathered once per mode.

        The FMU's functions are fresh ctypes function objects of its library (not fmpy's, which
        stay as they are) without argtypes: every argument goes in as a ctypes object already
        (handle, sizes and the step as c_void_p, c_size_t, c_double; arrays and byref pointers),
        which halves the cost of a call against ctypes' per-call argument conversion; and they
        keep the GIL (:func:`_holding_the_gil`).
        """
        v, slave = self.vehicle, self.instance.slave
        library = _holding_the_gil(slave)
        set_real, get_real, do_step, set_derivatives = (
            _bare_function(library, name) for name in ("fmi2SetReal", "fmi2GetReal", "fmi2DoStep",
                                                       "fmi2SetRealInputDerivatives"))
        tyres = (v.cg_to_front_axle, v.cg_to_rear_axle, 0.5 * v.front_cornering_stiffness, -v.rear_cornering_stiffness)
        return (tyres, 1.0 / v.mass, -v.trail, c_void_p(slave.component), set_real, get_real, do_step,
                set_derivatives, self._vr_inputs[mode], self._inputs, self._vr_driver[mode], self._first_order,
                self._rate, self._vr_outputs, c_size_t(len(self.fmu_columns)), self._vr_wheels, self._wheels,
                self._record, self._row_bytes, self._outputs_byte, self._vr_speed, self._speed_value)

    def _run(self, segments: list[tuple[float, tuple, int]], driver: Driver, *, set_speed: bool = False,
             on_speed: Callable[[float], None] | None = None) -> None:
        """The hot loop (module docstring); locals only, no allocation but floats.

        ``segments`` are ``(speed, loop coefficients, steps)`` run one after the other; with
        ``set_speed`` each one first sets the FMU's ``vehicle.speed`` and calls ``on_speed``.
        A driver rate of 0 sends no fmi2SetRealInputDerivatives: the FMU drops input
        derivatives after every step and, with ``driver.angleInterpolation`` 0 (set at
        instantiation), holds an input that has none (docs/model.md section 5), which is what
        a rate of 0 says; the closed-loop drivers and hands off send 0 every step.
        """
        h = self.step_size
        step, time_point = c_double(h), c_double()  # time_point.value set per step: cheaper than a new c_double
        constants = self._constants.get(self.mode)
        if constants is None:
            constants = self._constants[self.mode] = self._loop_constants(self.mode)
        ((front_arm, rear_arm, half_front, negative_rear), inv_mass, negative_trail, component, set_real, get_real,
         do_step, set_derivatives, vr_inputs, inputs, vr_driver, first_order, rate, vr_outputs, n_outputs, vr_wheels,
         wheels, record, row_bytes, outputs_byte, vr_speed, speed_value) = constants
        weight, patch = self._weight, self._patch
        weight_moments = None if weight is None else weight.moments
        deflect = None if patch is None else patch.deflect
        negative_bore = 0.0 if patch is None else -patch.stiffness
        low_speed = weight is not None or patch is not None
        weight_left = weight_right = 0.0
        command = driver.command
        vy, r = self.lateral_velocity, self.yaw_rate
        left, right = self.wheel_angles
        bore_left, bore_right = self.bore_deflections
        begin = start = k = self.step
        vehicle_rows, low_speed_rows = [], []
        keep, keep_low_speed = vehicle_rows.append, low_speed_rows.append
        try:
            for speed, (p00, p01, p10, p11, g0v, g0r, g1v, g1r), steps in segments:
                if set_speed:
                    if vr_speed is not None:
                        speed_value[0] = speed
                        status = set_real(component, vr_speed, ONE, speed_value)
                        if status > fmi2Warning:
                            self._refused("fmi2SetReal", status, start * h)
                    if on_speed is not None:
                        on_speed(speed)
                plain = not low_speed and speed > 0.0  # the study's car: the tyres alone
                moving = speed > 0.0
                rolled = speed * h
                for k in range(start, start + steps):
                    t = k * h
                    if plain:
                        # Vehicle.tyre_forces written out, operation for operation (a call per step
                        # cost 5 % of the loop; test_master_loop holds the record to the method)
                        front_slip = (vy + front_arm * r) / speed
                        force_left = half_front * (left - front_slip)
                        force_right = half_front * (right - front_slip)
                        ay = (force_left + force_right + negative_rear * (vy - rear_arm * r) / speed) * inv_mass
                        moment_left = negative_trail * force_left
                        moment_right = negative_trail * force_right
                    else:  # Vehicle.steering_moments: the same tyre forces (none at standstill), weight, bore
                        if moving:
                            front_slip = (vy + front_arm * r) / speed
                            force_left = half_front * (left - front_slip)
                            force_right = half_front * (right - front_slip)
                            ay = (force_left + force_right + negative_rear * (vy - rear_arm * r) / speed) * inv_mass
                            moment_left = negative_trail * force_left
                            moment_right = negative_trail * force_right
                        else:
                            ay = moment_left = moment_right = 0.0
                        if weight_moments is not None:
                            weight_left, weight_right = weight_moments(left, right)
                        patch_left = negative_bore * bore_left
                        patch_right = negative_bore * bore_right
                        moment_left = moment_left + weight_left + patch_left
                        moment_right = moment_right + weight_right + patch_right
                        keep_low_speed((weight_left, weight_right, patch_left, patch_right, bore_left, bore_right))
                    inputs[0], slope = command(k, t, r, ay)
                    inputs[1] = moment_left
                    inputs[2] = moment_right
                    status = set_real(component, vr_inputs, THREE, inputs)
                    if status > fmi2Warning:
                        self._refused("fmi2SetReal", status, t)
                    if slope:  # a NaN goes to the FMU, which refuses it
                        rate[0] = slope
                        status = set_derivatives(component, vr_driver, ONE, first_order, rate)
                        if status > fmi2Warning:
                            self._refused("fmi2SetRealInputDerivatives", status, t)
                    status = get_real(component, vr_outputs, n_outputs, byref(record, k * row_bytes + outputs_byte))
                    if status > fmi2Warning:
                        self._refused("fmi2GetReal", status, t)
                    time_point.value = t
                    status = do_step(component, time_point, step, fmi2True)
                    if status > fmi2Warning:
                        self._refused("fmi2DoStep", status, t)
                    status = get_real(component, vr_wheels, TWO, wheels)
                    if status > fmi2Warning:
                        self._refused("fmi2GetReal", status, t)
                    keep((vy, r, ay, moment_left, moment_right))
                    steer_sum = left + right
                    if deflect is not None:  # the patches over the step: the wheels' turn, the distance rolled
                        bore_left = deflect(bore_left, wheels[0] - left, rolled)
                        bore_right = deflect(bore_right, wheels[1] - right, rolled)
                    left = wheels[0]
                    right = wheels[1]
                    new_sum = left + right
                    vy, r = (p00 * vy + p01 * r + g0v * steer_sum + g1v * new_sum,
                             p10 * vy + p11 * r + g0r * steer_sum + g1r * new_sum)
                start += steps
        finally:
            if vehicle_rows:
                j = self._vehicle_column
                self._buffer[begin:begin + len(vehicle_rows), j:j + len(RECORDED_VEHICLE)] = vehicle_rows
                j += len(RECORDED_VEHICLE)
                self._buffer[begin:begin + len(vehicle_rows), j:j + len(RECORDED_LOW_SPEED)] = (
                    low_speed_rows[:len(vehicle_rows)] if low_speed else 0.0)
            self.step = begin + len(vehicle_rows)
        self.lateral_velocity, self.yaw_rate = vy, r
        self.bore_deflections = (bore_left, bore_right)
        self.wheel_angles = (left, right)

    def _refused(self, function: str, status: int, time: float) -> None:
        """Raises FmuError for a call the FMU refused (status above fmi2Warning), with its log."""
        label = STATUS_NAMES.get(status, str(status))
        raise FmuError(f"the FMU refused {function} (status {label}) at t = {time:.4f} s: {self.instance.last_messages()}")

    # -- results ---------------------------------------------------------------------------

    def history(self) -> np.ndarray:
        """The record so far as a numpy structured array, one row per communication point.

        Columns: ``time``, ``driver.mode``, ``vehicle.speed``, every Real output of the FMU
        under its own name, the vehicle's ``vehicle.lateralVelocity``, ``vehicle.yawRate``,
        ``vehicle.lateralAcceleration``, the inputs ``kingpin.momentLeft/Right`` (all the car's
        moments), their low-speed parts ``kingpin.weightMoment*``, ``kingpin.boreMoment*`` and the
        patches' ``tyre.boreDeflection*``, and the derived ``tyre.*``, ``vehicle.sideslipAngle``,
        ``vehicle.pathCurvature`` (a_y/V^2), ``vehicle.yawAngle`` and ``vehicle.positionX/Y`` (SI
        units, rad). At standstill the tyre forces, slip angles and path curvature are 0.
        """
        n = self.step
        data = self._buffer[:n].copy()
        col = {name: i for i, name in enumerate(self.columns)}
        data[:, col["time"]] = np.arange(n) * self.step_size
        speed = data[:, col["vehicle.speed"]]
        vy, r = data[:, col["vehicle.lateralVelocity"]], data[:, col["vehicle.yawRate"]]
        left, right = data[:, col["wheel.angleLeft"]], data[:, col["wheel.angleRight"]]
        v = self.vehicle
        moving = speed > 0.0
        if not moving.all():  # a car at rest: no slip, no side force, no path
            speed = np.where(moving, speed, 1.0)
            vy, r = np.where(moving, vy, 0.0), np.where(moving, r, 0.0)
            left, right = np.where(moving, left, 0.0), np.where(moving, right, 0.0)
        force_left, force_right, force_rear = v.tyre_forces(vy, r, left, right, speed)
        slip_front = (vy + v.cg_to_front_axle * r) / speed
        derived = {
            "tyre.forceLeft": force_left,
            "tyre.forceRight": force_right,
            "tyre.forceRear": force_rear,
            "tyre.slipAngleLeft": left - slip_front,
            "tyre.slipAngleRight": right - slip_front,
            "tyre.slipAngleRear": -(vy - v.cg_to_rear_axle * r) / speed,
            "vehicle.sideslipAngle": np.arctan2(vy, speed),
            "vehicle.pathCurvature": data[:, col["vehicle.lateralAcceleration"]] / speed ** 2,
        }
        speed = data[:, col["vehicle.speed"]]
        h = self.step_size
        yaw = np.concatenate([[0.0], np.cumsum(0.5 * (r[1:] + r[:-1]) * h)]) if n else np.zeros(0)
        course = yaw + derived["vehicle.sideslipAngle"]
        ground_speed = np.hypot(speed, vy)
        vx_world, vy_world = ground_speed * np.cos(course), ground_speed * np.sin(course)
        derived["vehicle.yawAngle"] = yaw
        derived["vehicle.positionX"] = np.concatenate([[0.0], np.cumsum(0.5 * (vx_world[1:] + vx_world[:-1]) * h)]) if n else yaw
        derived["vehicle.positionY"] = np.concatenate([[0.0], np.cumsum(0.5 * (vy_world[1:] + vy_world[:-1]) * h)]) if n else yaw
        for name, values in derived.items():
            data[:, col[name]] = values
        dtype = np.dtype([(name, np.float64) for name in self.columns])
        return data.view(dtype).reshape(n)

    def close(self) -> None:
        """Frees the FMU instance."""
        self.instance.close()

    def __enter__(self) -> "CoSimulation":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
