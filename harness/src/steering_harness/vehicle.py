"""The 2-DOF single-track vehicle that closes the loop around the steering FMU.

Equations (DESIGN.md section 4; ISO 8855 axes, positive = left)::

    m (v_y_dot + V r) = F_yf + F_yr              lateral force balance
    I_z r_dot         = a F_yf - b F_yr          yaw moment balance
    F_y,i  = (C_f / 2) alpha_i,  alpha_i = delta_i - (v_y + a r) / V     i = left, right
    F_yr   = C_r alpha_r,        alpha_r = -(v_y - b r) / V
    M_i    = -F_y,i (t_p + t_m)                  kingpin moment of front wheel i

Linear tyres with the front axle stiffness split half per wheel make the vehicle depend
on the two wheel angles only through their sum, ``F_yf = C_f (delta_m - (v_y + a r)/V)``
with ``delta_m = (delta_L + delta_R)/2``; the kingpin moments still differ per wheel.

Integration (why exact discretisation): at a constant speed the vehicle is a linear
time-invariant system ``x_dot = A x + B delta_m`` with ``x = (v_y, r)``. The co-simulation
master knows the FMU's wheel angles at both ends of each communication step, so the
input is taken as a straight line between them (first-order hold) and the step is solved
exactly with the matrix exponential::

    x_{k+1} = Phi x_k + Gamma_0 delta_m,k + Gamma_1 delta_m,k+1

The vehicle then adds no integration error at all; what is left is the co-simulation
coupling itself (kingpin moments held over a step). The hold matters: holding the wheel
angle at its start value instead would delay the steer by half a step, 0.18 deg of phase
at 1 Hz with 1 ms steps, about 1 % of the lateral-acceleration phase the study measures.
RK4 on the same input would be the truncated Taylor series of the same map, with no
gain in cost, since the coefficients are computed once per speed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np


@dataclass(frozen=True)
class Vehicle:
    """Parameters of the single-track vehicle (SI units), the study's car by default."""

    mass: float = 1920.25
    """Vehicle mass m, kg."""
    cg_to_front_axle: float = 1.20
    """Distance a from the centre of gravity to the front axle, m."""
    cg_to_rear_axle: float = 1.52
    """Distance b from the centre of gravity to the rear axle, m."""
    yaw_inertia: float = 3000.0
    """Yaw moment of inertia I_z, kg.m2."""
    front_cornering_stiffness: float = 100.0e3
    """Front axle cornering stiffness C_f (both wheels together), N/rad."""
    rear_cornering_stiffness: float = 120.0e3
    """Rear axle cornering stiffness C_r, N/rad."""
    pneumatic_trail: float = 0.025
    """Pneumatic trail t_p of a front tyre, m."""
    caster_trail: float = 0.020
    """Caster (mechanical) trail t_m of a front wheel, m."""

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"vehicle {f.name} = {value!r} is refused: it must be a finite number")
        for name in ("mass", "cg_to_front_axle", "cg_to_rear_axle", "yaw_inertia",
                     "front_cornering_stiffness", "rear_cornering_stiffness"):
            if getattr(self, name) <= 0.0:
                raise ValueError(f"vehicle {name} = {getattr(self, name)!r} is refused: it must be above zero")

    @property
    def wheelbase(self) -> float:
        """Wheelbase L = a + b, m."""
        return self.cg_to_front_axle + self.cg_to_rear_axle

    @property
    def trail(self) -> float:
        """Total trail t_p + t_m, the lever of the front tyre force about the kingpin, m."""
        return self.pneumatic_trail + self.caster_trail

    def state_space(self, speed: float, front_cornering_stiffness: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``A`` (2x2) and ``B`` (2,) of ``d(v_y, r)/dt = A (v_y, r) + B delta_m`` at ``speed`` (m/s)."""
        check_speed(speed)
        m, a, b, iz = self.mass, self.cg_to_front_axle, self.cg_to_rear_axle, self.yaw_inertia
        cf = self.front_cornering_stiffness if front_cornering_stiffness is None else front_cornering_stiffness
        cr = self.rear_cornering_stiffness
        v = speed
        a_matrix = np.array([
            [-(cf + cr) / (m * v), -(a * cf - b * cr) / (m * v) - v],
            [-(a * cf - b * cr) / (iz * v), -(a * a * cf + b * b * cr) / (iz * v)],
        ])
        b_vector = np.array([cf / m, a * cf / iz])
        return a_matrix, b_vector

    def discretise(self, speed: float, step_size: float) -> "Discretisation":
        """Exact first-order-hold discretisation of the vehicle over one step (module docstring).

        With ``P_n = (A h)^n / n!``: ``Phi = sum P_n``, the response to a held input
        ``Gamma_a = h sum P_n / (n + 1) B`` and to a unit ramp over the step
        ``Gamma_b = h sum P_n / ((n + 1)(n + 2)) B``, summed in plain floats until the terms
        vanish in double precision (|A h| is about 0.01 at 1 ms, so a handful of terms);
        cheap enough to redo every few steps while the speed changes. Steps with
        ``|A h| > 1/2`` go through :meth:`discretise_by_exponential` (same map, scaling and squaring).
        """
        if not (isinstance(step_size, (int, float)) and step_size > 0.0 and math.isfinite(step_size)):
            raise ValueError(f"step_size = {step_size!r} s is refused: it must be a finite number above zero")
        a_matrix, b_vector = self.state_space(speed)
        h = float(step_size)
        (a11, a12), (a21, a22) = (a_matrix * h).tolist()
        b1, b2 = b_vector.tolist()
        if max(abs(a11) + abs(a12), abs(a21) + abs(a22)) > 0.5:
            return self.discretise_by_exponential(speed, step_size)
        p11, p12, p21, p22 = 1.0, 0.0, 0.0, 1.0  # P_0
        phi = [0.0, 0.0, 0.0, 0.0]
        held = [0.0, 0.0, 0.0, 0.0]
        ramp = [0.0, 0.0, 0.0, 0.0]
        for n in range(40):
            w_held, w_ramp = 1.0 / (n + 1), 1.0 / ((n + 1) * (n + 2))
            for i, p in enumerate((p11, p12, p21, p22)):
                phi[i] += p
                held[i] += w_held * p
                ramp[i] += w_ramp * p
            if max(abs(p11), abs(p12), abs(p21), abs(p22)) < 1e-18:
                break
            k = 1.0 / (n + 1)
            p11, p12, p21, p22 = ((p11 * a11 + p12 * a21) * k, (p11 * a12 + p12 * a22) * k,
                                  (p21 * a11 + p22 * a21) * k, (p21 * a12 + p22 * a22) * k)
        gamma_a = np.array([h * (held[0] * b1 + held[1] * b2), h * (held[2] * b1 + held[3] * b2)])
        gamma_b = np.array([h * (ramp[0] * b1 + ramp[1] * b2), h * (ramp[2] * b1 + ramp[3] * b2)])
        return Discretisation(speed=speed, step_size=h, transition=np.array([[phi[0], phi[1]], [phi[2], phi[3]]]),
                              input_start=gamma_a - gamma_b, input_end=gamma_b)

    def discretise_by_exponential(self, speed: float, step_size: float) -> "Discretisation":
        """The same discretisation from the exponential of the augmented matrix (a reference for tests).

        ``exp([[A h, B h, 0], [0, 0, 1], [0, 0, 0]]) = [[Phi, Gamma_a, Gamma_b], [0, 1, 1], [0, 0, 1]]``
        for ``x' = A x + B (u_0 + (u_1 - u_0) tau / h)``: ``x(h) = Phi x + Gamma_a u_0 + Gamma_b (u_1 - u_0)``.
        """
        a_matrix, b_vector = self.state_space(speed)
        augmented = np.zeros((4, 4))
        augmented[:2, :2] = a_matrix * step_size
        augmented[:2, 2] = b_vector * step_size
        augmented[2, 3] = 1.0
        e = matrix_exponential(augmented)
        phi, gamma_a, gamma_b = e[:2, :2], e[:2, 2], e[:2, 3]
        return Discretisation(speed=speed, step_size=step_size, transition=phi,
                              input_start=gamma_a - gamma_b, input_end=gamma_b)

    def tyre_forces(self, lateral_velocity, yaw_rate, wheel_angle_left, wheel_angle_right, speed):
        """The tyre model: lateral forces of the left and right front tyres and of the rear axle, N.

        Floats or numpy arrays alike; the master's loop calls it every step and the history
        derives its tyre columns from it, so there is one tyre model.
        """
        front_slip_of_axle = (lateral_velocity + self.cg_to_front_axle * yaw_rate) / speed
        half = 0.5 * self.front_cornering_stiffness
        rear = -self.rear_cornering_stiffness * (lateral_velocity - self.cg_to_rear_axle * yaw_rate) / speed
        return half * (wheel_angle_left - front_slip_of_axle), half * (wheel_angle_right - front_slip_of_axle), rear

    def front_tyre_forces(self, lateral_velocity, yaw_rate, wheel_angle_left, wheel_angle_right, speed):
        """Lateral forces of the left and right front tyres, N (arrays or floats)."""
        left, right, _ = self.tyre_forces(lateral_velocity, yaw_rate, wheel_angle_left, wheel_angle_right, speed)
        return left, right

    def rear_tyre_force(self, lateral_velocity, yaw_rate, speed):
        """Lateral force of the rear axle, N."""
        return self.tyre_forces(lateral_velocity, yaw_rate, 0.0, 0.0, speed)[2]

    def kingpin_moments(self, lateral_velocity, yaw_rate, wheel_angle_left, wheel_angle_right, speed):
        """Kingpin moments M_L, M_R = -F_y,i (t_p + t_m), N.m, positive when they steer the wheel left."""
        left, right = self.front_tyre_forces(lateral_velocity, yaw_rate, wheel_angle_left, wheel_angle_right, speed)
        return -self.trail * left, -self.trail * right

    def lateral_acceleration(self, lateral_velocity, yaw_rate, wheel_angle_left, wheel_angle_right, speed):
        """Lateral acceleration a_y = v_y_dot + V r = (F_yf + F_yr) / m, m/s2."""
        left, right, rear = self.tyre_forces(lateral_velocity, yaw_rate, wheel_angle_left, wheel_angle_right, speed)
        return (left + right + rear) / self.mass


@dataclass(frozen=True)
class Discretisation:
    """``x_{k+1} = transition x_k + input_start delta_m,k + input_end delta_m,k+1``, x = (v_y, r)."""

    speed: float
    step_size: float
    transition: np.ndarray
    input_start: np.ndarray
    input_end: np.ndarray


def matrix_exponential(matrix: np.ndarray) -> np.ndarray:
    """exp(matrix) by scaling and squaring of its Taylor series.

    After scaling to a norm of at most 1/2 the series is summed until a term no longer
    changes the result in double precision (at most 18 terms, truncation below 1e-21).
    Agrees with scipy.linalg.expm to rounding; written out because that costs milliseconds
    per call on this machine for a 4x4 matrix.
    """
    norm = float(np.max(np.sum(np.abs(matrix), axis=1)))
    squarings = max(0, int(math.ceil(math.log2(norm / 0.5)))) if norm > 0.5 else 0
    scaled = matrix / (2.0 ** squarings)
    result = np.eye(matrix.shape[0])
    term = np.eye(matrix.shape[0])
    for n in range(1, 19):
        term = term @ scaled / n
        result = result + term
        if np.max(np.abs(term)) <= 1e-18 * np.max(np.abs(result)):
            break
    for _ in range(squarings):
        result = result @ result
    return result


def check_speed(speed: float, name: str = "speed") -> float:
    """Returns ``speed`` if it is a finite forward speed, else raises ValueError naming it."""
    if not isinstance(speed, (int, float)) or not math.isfinite(speed) or speed <= 0.0:
        raise ValueError(f"{name} = {speed!r} m/s is refused: the single-track vehicle needs a finite forward speed above zero")
    return float(speed)
