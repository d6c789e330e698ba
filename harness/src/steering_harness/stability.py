"""The steering system's modes about rest, from the FMU's own Model Exchange Jacobian.

DESIGN.md section 9's rule for every preset: linearised about rest (hands off, constant
inputs, no tyre load) with friction off, at 0, 20 and 100 km/h, every oscillatory mode decays
at 5 1/s or faster and no real eigenvalue is positive. The free chain's rigid rotation (with
no tyre load nothing centres it) shows as a zero and a slow real mode, and the states a
parameter set does not use (the rotor of a rigid gear, a sensor without filter, an assist
without lag) as zeros: neither carries information about the assist loop.

:func:`jacobian` takes ``d der(x) / d x`` from ``fmi2GetDirectionalDerivative`` (exact: the FMU
differentiates its own equations), :func:`modes` its eigenvalues, :func:`check_rule` the rule
over the speeds. The Jacobian can be checked against central differences of
``fmi2GetDerivatives`` (:func:`difference_jacobian`).
"""

from __future__ import annotations

from ctypes import Array, c_double
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np
from fmpy.fmi2 import FMU2Model

from .fmu import TORQUE_MODE, SteeringModel
from .units import from_kmh

RULE_SPEEDS_KMH = (0.0, 20.0, 100.0)
"""The speeds the rule is checked at, km/h."""
LEAST_DECAY = 5.0
"""The least decay rate of an oscillatory mode the rule allows, 1/s."""
OSCILLATION = 1e-6
"""An eigenvalue is oscillatory when its imaginary part exceeds this (rad/s)."""
FRICTION_OFF = {"column.frictionTorque": 0.0, "rack.frictionForce": 0.0, "motor.gearFriction": 0.0, "motor.gearEfficiency": 1.0,
                "sbw.feelFriction": 0.0, "rackMotor.gearFriction": 0.0, "rackMotor.gearEfficiency": 1.0}
"""The parameters that take friction out (the gear's load friction goes with its efficiency),
steer-by-wire's too: the feel's friction and the rack motor's gear. Left in, a friction at rest
sticks, and its presliding bristle (2000 N.m/rad for the feel's, far stiffer than the 115 N.m/rad
torsion bar) holds its shaft in the linearisation: the feel friction holds the hand-wheel
column, and the steering wheel's mode on the bar is then the wheel's alone (docs/steer-by-wire.md
3b)."""


def _instance(model: SteeringModel, parameters: Mapping[str, float], speed: float,
              kingpin_moment: float = 0.0, steering_wheel_angle: float = 0.0) -> tuple[FMU2Model, dict]:
    md = model.description
    vr = model.value_references
    fmu = FMU2Model(guid=md.guid, unzipDirectory=model.unzip_directory, modelIdentifier=md.modelExchange.modelIdentifier,
                    instanceName="modes")
    fmu.instantiate(loggingOn=False)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in parameters.items():
        if name in model.string_parameters:
            fmu.setString([vr[name]], [value])
        else:
            (fmu.setInteger if name in model.integer_parameters else fmu.setReal)([vr[name]], [value])
    fmu.setInteger([vr["driver.mode"]], [TORQUE_MODE])
    fmu.setReal([vr["vehicle.speed"]], [speed])
    fmu.setReal([vr["kingpin.momentLeft"], vr["kingpin.momentRight"], vr["driver.steeringWheelAngle"]],
                [kingpin_moment, kingpin_moment, steering_wheel_angle])
    fmu.exitInitializationMode()
    fmu.enterContinuousTimeMode()
    return fmu, vr


def _state_names(model: SteeringModel) -> list[str]:
    """The continuous states in the order of the state vector (the ModelStructure's Derivatives)."""
    return [d.variable.derivative.name for d in model.description.derivatives]


def _vector(values) -> Array:
    return (c_double * len(values))(*values)


def jacobian(fmu, parameters: Mapping[str, float] | None = None, *, speed: float = 0.0,
             kingpin_moment: float = 0.0, steering_wheel_angle: float = 0.0,
             friction_off: Mapping[str, float] = FRICTION_OFF) -> tuple[list[str], np.ndarray]:
    """The state names and ``d der(x) / d x`` at rest at ``speed`` (m/s), friction off, from
    the FMU's directional derivatives. Hands off with no tyre load by default; with
    ``kingpin_moment`` (N.m on each kingpin, held) the rest where the steering carries it,
    the hand torque equal to the torsion bar's (an equilibrium in torque mode: the hand
    torque, a constant input, does not enter the Jacobian), so the assist acts on its slope
    at that torque. The rest is at ``steering_wheel_angle`` (rad; the joints' ratio there).
    ``friction_off`` are the values that take friction out (:data:`FRICTION_OFF`; fewer keep
    a friction in, sticking)."""
    model = SteeringModel.of(fmu)
    parameters = {**model.check_parameters(parameters), **friction_off}
    instance, vr = _instance(model, parameters, speed, kingpin_moment, steering_wheel_angle)
    try:
        states = _state_names(model)
        known = [vr[s] for s in states]
        unknown = [vr[f"der({s})"] for s in states]
        unit = np.eye(len(states))
        columns = [instance.getDirectionalDerivative(unknown, known, list(unit[j])) for j in range(len(states))]
        return states, np.array(columns).T
    finally:
        instance.terminate()
        instance.freeInstance()


def difference_jacobian(fmu, parameters: Mapping[str, float] | None = None, *, speed: float = 0.0,
                        kingpin_moment: float = 0.0, relative_step: float = 1e-6) -> np.ndarray:
    """The same Jacobian by central differences of ``fmi2GetDerivatives``, each state moved by
    ``relative_step`` of its nominal value."""
    model = SteeringModel.of(fmu)
    parameters = {**model.check_parameters(parameters), **FRICTION_OFF}
    instance, _ = _instance(model, parameters, speed, kingpin_moment)
    try:
        n = len(model.description.derivatives)
        x, nominal, dx = (c_double * n)(), (c_double * n)(), (c_double * n)()
        instance.getContinuousStates(x, n)
        instance.getNominalsOfContinuousStates(nominal, n)
        x0 = np.array(x)

        def derivatives(at: np.ndarray) -> np.ndarray:
            instance.setContinuousStates(_vector(at), n)
            instance.getDerivatives(dx, n)
            return np.array(dx)

        columns = []
        for j in range(n):
            h = relative_step * nominal[j]
            step = np.zeros(n)
            step[j] = h
            columns.append((derivatives(x0 + step) - derivatives(x0 - step)) / (2.0 * h))
        return np.array(columns).T
    finally:
        instance.terminate()
        instance.freeInstance()


@dataclass(frozen=True)
class Modes:
    """The eigenvalues at one speed, sorted by decay (least damped first)."""

    speed: float
    eigenvalues: tuple[complex, ...]

    @property
    def oscillatory(self) -> tuple[complex, ...]:
        """One of each conjugate pair (positive imaginary part), least damped first."""
        return tuple(z for z in self.eigenvalues if z.imag > OSCILLATION)

    @property
    def real(self) -> tuple[float, ...]:
        return tuple(z.real for z in self.eigenvalues if abs(z.imag) <= OSCILLATION)

    @property
    def least_decay(self) -> float:
        """The slowest decay rate of an oscillatory mode, 1/s (inf without one)."""
        return min((-z.real for z in self.oscillatory), default=float("inf"))

    def frequency_of_least_damped(self) -> float:
        """The frequency of the least damped oscillatory mode, Hz."""
        z = max(self.oscillatory, key=lambda z: z.real)
        return z.imag / (2.0 * np.pi)


def modes(fmu, parameters: Mapping[str, float] | None = None, *, speed: float = 0.0,
          kingpin_moment: float = 0.0, steering_wheel_angle: float = 0.0,
          friction_off: Mapping[str, float] = FRICTION_OFF) -> Modes:
    """The eigenvalues of :func:`jacobian` at ``speed`` (m/s), ``kingpin_moment`` (N.m) and
    ``steering_wheel_angle`` (rad), friction taken out by ``friction_off``."""
    _, j = jacobian(fmu, parameters, speed=speed, kingpin_moment=kingpin_moment, steering_wheel_angle=steering_wheel_angle,
                    friction_off=friction_off)
    eigenvalues = sorted(np.linalg.eigvals(j), key=lambda z: -z.real)
    return Modes(speed=speed, eigenvalues=tuple(complex(z) for z in eigenvalues))


@dataclass(frozen=True)
class RuleCheck:
    """DESIGN.md 9's rule at each speed: the slowest oscillatory decay and the largest real
    eigenvalue (which the free rotation's zero bounds from above by rounding)."""

    speeds: tuple[float, ...]
    least_decay: tuple[float, ...]
    largest_real: tuple[float, ...]

    @property
    def holds(self) -> bool:
        return all(d >= LEAST_DECAY for d in self.least_decay) and all(r <= 1e-6 for r in self.largest_real)


def check_rule(fmu, parameters: Mapping[str, float] | None = None, *,
               speeds_kmh: Sequence[float] = RULE_SPEEDS_KMH, kingpin_moment: float = 0.0,
               friction_off: Mapping[str, float] = FRICTION_OFF) -> RuleCheck:
    """The rule over ``speeds_kmh`` for the parameter set (about a loaded rest with
    ``kingpin_moment``, N.m on each kingpin, too; with ``friction_off`` short of
    :data:`FRICTION_OFF`, a check with a friction left in, not the rule)."""
    model = SteeringModel.of(fmu)
    found = [modes(model, parameters, speed=from_kmh(v), kingpin_moment=kingpin_moment, friction_off=friction_off)
             for v in speeds_kmh]
    return RuleCheck(speeds=tuple(speeds_kmh), least_decay=tuple(m.least_decay for m in found),
                     largest_real=tuple(max(m.real) for m in found))
