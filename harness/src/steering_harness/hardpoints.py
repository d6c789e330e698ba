"""Column geometry from hardpoints (DESIGN.md section 6): bend, plane and phase angles.

Designers know points, not angles. From the steering-wheel axis (a point and a direction),
the centres of the two Cardan joints and the pinion axis (a point and a direction), all in
vehicle axes (m), :func:`column_geometry` gives what the FMU takes:

- the shaft axes, oriented downstream: ``a1`` along the steering-wheel axis toward joint 1,
  ``a2`` from joint 1 to joint 2, ``a3`` along the pinion axis away from joint 2 (a direction
  given the other way round is turned; an axis is a line);
- the bend angles ``beta1 = angle(a1, a2)``, ``beta2 = angle(a2, a3)``;
- the plane angle ``psi``: from the normal of bend plane 1, ``n1 = a1 x a2``, to the normal
  of bend plane 2, ``n2 = a2 x a3``, turning right-handed about ``a2``, in (-90, 90] deg (a
  plane is the same plane turned by 180 deg);
- the phase angle ``alpha`` (the yoke of the intermediate shaft at joint 2 against its yoke
  at joint 1, the same sense about ``a2``) that makes the fluctuation of the shaft ratio
  ``i_u`` over a turn smallest, and that fluctuation (max - min of ``i_u``) beside the one
  the in-phase yokes (``alpha = 0``) leave.

``i_u`` is the FMU's closed form (DESIGN.md 2.1), a function of ``beta1``, ``beta2`` and
``delta = alpha - psi``; the optimum is found numerically over ``delta`` (a grid, then a
bounded search). The tests check all of it against a 3-D yoke construction of their own.
"""

from __future__ import annotations

import json
import math
import pathlib
from dataclasses import asdict, dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from .units import DEG

ON_AXIS_TOLERANCE = 1e-3
"""How far a joint centre may lie off the axis it should be on, m."""
THETA_SAMPLES = 720
"""Input-yoke angles over the 180-deg period at which the fluctuation is evaluated."""


def shaft_ratio(theta, beta1: float, beta2: float, delta: float):
    """``i_u(theta)`` of the double Cardan joint (DESIGN.md 2.1); ``theta`` the input-yoke
    angle from bend plane 1, ``delta = alpha - psi`` (rad)."""
    theta = np.asarray(theta, dtype=float)
    c1 = math.cos(beta1)
    phi = theta + np.arctan2(np.sin(theta) * np.cos(theta) * (1.0 - c1), c1 * np.cos(theta) ** 2 + np.sin(theta) ** 2)
    x = phi + delta
    return (math.cos(beta1) * math.cos(beta2)
            / ((1.0 - math.sin(beta1) ** 2 * np.cos(theta) ** 2) * (1.0 - math.sin(beta2) ** 2 * np.sin(x) ** 2)))


def fluctuation(beta1: float, beta2: float, delta: float, samples: int = THETA_SAMPLES) -> float:
    """max - min of ``i_u`` over a turn of the input (its period is 180 deg)."""
    ratio = shaft_ratio(np.linspace(0.0, math.pi, samples, endpoint=False), beta1, beta2, delta)
    return float(ratio.max() - ratio.min())


def _unit(vector, name: str) -> np.ndarray:
    v = np.asarray(vector, dtype=float).reshape(-1)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{name} = {vector!r} is refused: it must be three finite numbers (vehicle axes)")
    norm = float(np.linalg.norm(v))
    if norm < 1e-12:
        raise ValueError(f"{name} = {vector!r} is refused: a direction must not be zero")
    return v / norm


def _wrap_half_turn(angle: float) -> float:
    """``angle`` (rad) into (-90, 90] deg."""
    wrapped = math.remainder(angle, math.pi)
    return math.pi / 2 if math.isclose(wrapped, -math.pi / 2, abs_tol=1e-15) else wrapped + 0.0


def _off_axis(point, axis_point, axis_direction) -> float:
    d = np.asarray(point, dtype=float) - np.asarray(axis_point, dtype=float)
    return float(np.linalg.norm(d - np.dot(d, axis_direction) * axis_direction))


@dataclass(frozen=True)
class ColumnGeometry:
    """The column's angles from its hardpoints (rad) and the ratio fluctuation (1)."""

    bend_angle_1: float
    bend_angle_2: float
    plane_angle: float
    phase_angle: float
    """The phase angle that makes the fluctuation of i_u smallest."""
    fluctuation: float
    """max - min of i_u over a turn with ``phase_angle``."""
    fluctuation_in_phase: float
    """The same with the yokes in phase (alpha = 0)."""
    mean_ratio: float
    """Mean of i_u over a turn with ``phase_angle``."""

    def fmu_parameters(self) -> dict[str, float]:
        """The FMU parameters these set (rad)."""
        return {"cardan.bendAngle1": self.bend_angle_1, "cardan.bendAngle2": self.bend_angle_2,
                "cardan.planeAngle": self.plane_angle, "cardan.phaseAngle": self.phase_angle}

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def axes(steering_wheel_point, steering_wheel_direction, joint1, joint2, pinion_point, pinion_direction):
    """The three shaft axes ``(a1, a2, a3)``, unit vectors oriented downstream, checked."""
    j1 = np.asarray(joint1, dtype=float)
    j2 = np.asarray(joint2, dtype=float)
    a2 = _unit(j2 - j1, "joint2 - joint1")
    a1 = _unit(steering_wheel_direction, "steering_wheel_direction")
    a3 = _unit(pinion_direction, "pinion_direction")
    a1 = a1 if np.dot(a1, a2) >= 0.0 else -a1
    a3 = a3 if np.dot(a3, a2) >= 0.0 else -a3
    for name, point, axis_point, axis in (("joint1", j1, steering_wheel_point, a1), ("joint2", j2, pinion_point, a3)):
        off = _off_axis(point, axis_point, axis)
        if off > ON_AXIS_TOLERANCE:
            where = "steering-wheel" if name == "joint1" else "pinion"
            raise ValueError(f"{name} lies {1e3 * off:.1f} mm off the {where} axis: a joint centre must lie on its "
                             f"shaft's axis (within {1e3 * ON_AXIS_TOLERANCE:g} mm)")
    for name, a, b in (("bend angle 1", a1, a2), ("bend angle 2", a2, a3)):
        if np.linalg.norm(np.cross(a, b)) < 1e-12:
            continue  # a straight joint: no bend plane, any plane angle
        if math.acos(min(1.0, float(np.dot(a, b)))) >= 0.5 * math.pi - 1e-9:
            raise ValueError(f"{name} is 90 deg or more: a Cardan joint cannot run there")
    return a1, a2, a3


def column_geometry(steering_wheel_point, steering_wheel_direction, joint1, joint2, pinion_point,
                    pinion_direction) -> ColumnGeometry:
    """Bend, plane and best phase angle of the column with these hardpoints (module docstring)."""
    a1, a2, a3 = axes(steering_wheel_point, steering_wheel_direction, joint1, joint2, pinion_point, pinion_direction)
    beta1 = math.acos(float(np.clip(np.dot(a1, a2), -1.0, 1.0)))
    beta2 = math.acos(float(np.clip(np.dot(a2, a3), -1.0, 1.0)))
    n1, n2 = np.cross(a1, a2), np.cross(a2, a3)
    if np.linalg.norm(n1) < 1e-12 or np.linalg.norm(n2) < 1e-12:
        psi = 0.0  # one joint straight: its plane is undefined and the plane angle does not matter
    else:
        psi = _wrap_half_turn(math.atan2(float(np.dot(np.cross(n1, n2), a2)), float(np.dot(n1, n2))))
    grid = np.arange(0.0, 180.0, 1.0) * DEG
    values = [fluctuation(beta1, beta2, d) for d in grid]
    best = float(grid[int(np.argmin(values))])
    found = minimize_scalar(lambda d: fluctuation(beta1, beta2, d), bounds=(best - DEG, best + DEG),
                            method="bounded", options={"xatol": 1e-10})
    delta = float(found.x) if found.fun <= min(values) else best
    alpha = _wrap_half_turn(psi + delta)
    theta = np.linspace(0.0, math.pi, THETA_SAMPLES, endpoint=False)
    return ColumnGeometry(bend_angle_1=beta1, bend_angle_2=beta2, plane_angle=psi, phase_angle=alpha,
                          fluctuation=fluctuation(beta1, beta2, alpha - psi),
                          fluctuation_in_phase=fluctuation(beta1, beta2, -psi),
                          mean_ratio=float(np.mean(shaft_ratio(theta, beta1, beta2, alpha - psi))))


def load_hardpoints(path) -> dict:
    """Hardpoints from a JSON file (m, vehicle axes)::

        {"steering_wheel_axis": {"point": [x, y, z], "direction": [x, y, z]},
         "joint1": [x, y, z], "joint2": [x, y, z],
         "pinion_axis": {"point": [x, y, z], "direction": [x, y, z]}}

    Returns the keyword arguments of :func:`column_geometry`.
    """
    try:
        data = json.loads(pathlib.Path(path).read_text())
        return {"steering_wheel_point": data["steering_wheel_axis"]["point"],
                "steering_wheel_direction": data["steering_wheel_axis"]["direction"],
                "joint1": data["joint1"], "joint2": data["joint2"],
                "pinion_point": data["pinion_axis"]["point"], "pinion_direction": data["pinion_axis"]["direction"]}
    except FileNotFoundError:
        raise
    except (ValueError, KeyError, TypeError) as e:
        raise ValueError(f"hardpoints file '{path}' is refused: {e!r} (see steering_harness.hardpoints.load_hardpoints "
                         f"for its form)") from e
