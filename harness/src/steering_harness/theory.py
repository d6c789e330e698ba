"""Linear theory of the study, for cross-checks of the co-simulation.

Sign conventions: ISO 8855 (x forward, y left, z up); steer angles, yaw rate and lateral
acceleration are positive to the left. The stability factor is written so that
``K > 0`` means understeer::

    K = m / L^2 (b / C_f - a / C_r)                         s^2/m^2

Steady state (single track, steering-wheel angle ``theta_sw`` over the overall ratio
``i``): ``r / theta_sw = (V / L) / ((1 + K V^2) i)``, and on a circle of radius R the
steering-wheel angle is ``theta_sw = i (L / R + K L a_y)``, so its gradient over the
lateral acceleration is ``i K L`` (rad per m/s^2).

Steering compliance as an effective front cornering stiffness. In the steering FMU the
only compliance is the gear stiffness ``k_g`` between output shaft and rack. At rest the
rack balances ``T_g / r_p + M_L delta_L' + M_R delta_R' = 0`` with
``T_g = k_g (theta_o - s / r_p)``. Linearised on centre (``delta_L' = delta_R' = delta_m'``,
``delta_m = delta_m' s``, ``theta_o = i_u theta_sw``) this gives::

    delta_m = theta_sw / i + (M_L + M_R) / k_w,     k_w = k_g / (r_p delta_m')^2

``k_w`` is the gear stiffness referred to the mean wheel angle (the whole axle's moment
``M_L + M_R`` acts on it), since ``r_p delta_m'`` is the ratio of mean wheel angle to pinion
angle. The aligning moments are ``M_L + M_R = -(t_p + t_m) F_yf`` and
``F_yf = C_f (delta_m - beta_f)`` with the front slip ``beta_f = (v_y + a r)/V``; eliminating
``delta_m``::

    F_yf = C_f,eff (theta_sw / i - beta_f),   C_f,eff = C_f / (1 + C_f (t_p + t_m) / k_w)

so the compliant car is the rigid one with ``C_f`` replaced by ``C_f,eff`` and the wheel
angle by ``theta_sw / i`` (this is exact in steady state and quasi-static in dynamics;
the rack inertia and dampings are left out, which is checked against the full linear
model of the steering system in :func:`compliant_angle_input_response`).

Angle-input transfer functions (from the single-track equations by Cramer's rule, with
``C_a = C_f + C_r``, ``C_b = a C_f - b C_r``, ``C_c = a^2 C_f + b^2 C_r``)::

    D(s)          = m I_z s^2 + (m C_c + I_z C_a)/V s + C_f C_r L^2 / V^2 (1 + K V^2)
    r/theta_sw    = (m a C_f s + C_f C_r L / V) / (i D(s))
    a_y/theta_sw  = (I_z C_f s^2 + C_f C_r b L / V s + C_f C_r L) / (i D(s))

Free control (hands off). The steering system as one rigid degree of freedom, the mean
wheel angle ``delta``, with inertia and damping referred to it
(``J = J_sw i^2 + m_r / delta_m'^2 + 2 J_kp``, ``c = c_sw i^2 + c_r / delta_m'^2``) and driven by
the aligning moments only::

    J delta_ddot + c delta_dot = -(t_p + t_m) F_yf = -(t_p + t_m) C_f (delta - (v_y + a r)/V)

Coupled to the single track, the characteristic equation is the quartic
``a4 s^4 + a3 s^3 + a2 s^2 + a1 s + a0 = 0`` with (``t = t_p + t_m``,
``D(s) = m I_z s^2 + d1 s + d0``)::

    a4 = J m I_z
    a3 = J d1 + c m I_z
    a2 = J d0 + c d1 + C_f t m I_z
    a1 = c d0 + C_f C_r t (I_z + m b^2) / V
    a0 = m b C_f C_r t

Routh-Hurwitz: stable if and only if every coefficient is positive and
``Delta_3 = a3 a2 a1 - a4 a1^2 - a0 a3^2 > 0``. ``a0 > 0`` always (with a positive trail the
free-control car has no static divergence: a released steering lets the front axle carry
no force, a weathercock); the critical speed is where ``Delta_3`` changes sign, the onset
of an oscillatory instability of the steering coupled with the yaw motion. It exists when
the steering is heavy and lightly damped against the trail's restoring stiffness.
:func:`free_control_state_matrix` also gives the full linearised model (steering wheel and
rack as two inertias joined by the gear compliance) for comparison.

With power assist (:class:`AssistConstants`, ``assist.type`` 1 column, 2 pinion, 3 rack) the
rigid steering carries the assist's parts referred to the mean wheel angle. With the torsion bar
rigid, ``theta_sw = theta_c = i delta``; the shaft the assist drives turns ``n_d`` times as fast
as the column (``n_d = 1`` on the column, ``i_u`` on the pinion and, through a rigid gear, at the
rack's pinion-equivalent ``s / r_p``). Hands off, the only torques on the steering wheel are the
bar's and its damping's, so the sensor reads the torque that accelerates it,
``T_s = -(J_sw theta_sw_ddot + c_sw theta_sw_dot)``; the assist adds ``G(V) T_s`` at the driven
shaft, whose power ``G T_s n_d omega_c`` is the generalised force ``-G n_d i^2 (J_sw delta_ddot +
c_sw delta_dot)``: the steering wheel's inertia and damping count ``1 + G n_d`` times. The active
damping and return ``-s(V) (c_a omega_c + k_a theta_c)`` at the driven shaft give ``c_a s n_d i^2``
and a stiffness ``k = k_a s n_d i^2``. The rotor's ``N^2 J_m`` counts by ``i_d^2``, ``i_d`` its shaft's
speed per mean-wheel speed: ``i`` (column), ``i_u i`` (pinion), ``1 / (r_p delta_m')`` (rack, the
same through a rigid gear)::

    J = (1 + G n_d) J_sw i^2 + J_c i^2 + N^2 J_m (i_d)^2 + m_r / delta_m'^2 + 2 J_kp
    c = (1 + G n_d) c_sw i^2 + (c_c + c_a s n_d) i^2 + N^2 c_m (i_d)^2 + c_r / delta_m'^2
    k = k_a s n_d i^2

and the quartic gains ``k D(s)``: ``a2 += k m I_z``, ``a1 += k d1``, ``a0 += k d0``. About rest a
dead band (``T_0 > 0``) leaves the boost no slope (``G`` counts 0). The lag, the sensor's filter
and the derivative term act in milliseconds and are left out of the rigid model;
:func:`linear_steering` (and ``rigid=False``) carries them with the bar and the gear compliance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from .vehicle import Vehicle, check_speed


ASSIST_LOCATIONS = {1: "column", 2: "pinion", 3: "rack"}
"""``assist.type`` -> where the assist (and with a rigid gear the motor's rotor) acts."""


@dataclass(frozen=True)
class AssistConstants:
    """The assist's constants the linear theory needs (SI units): torsion bar, lower column, the
    motor's rotor behind a rigid gear, and the law of docs/model.md 10.2 and 12.2."""

    location: int
    """``assist.type``: 1 column, 2 pinion, 3 rack (the rack's as the pinion-equivalent shaft ``s / r_p``)."""
    torsion_bar_stiffness: float
    """k_tb, N.m/rad."""
    torsion_bar_damping: float
    """c_tb, N.m.s/rad (the bar's material damping: the sensor does not see it)."""
    column_inertia: float
    """J_c of the lower column, kg.m2."""
    column_damping: float
    """c_c, N.m.s/rad."""
    rotor_inertia: float
    """N^2 J_m: the rotor referred to the shaft it drives, kg.m2."""
    rotor_damping: float
    """N^2 c_m, N.m.s/rad."""
    gain: float
    """G_0 of the boost ``G(V) = G_0 / (1 + V / V_ref)``."""
    reference_speed: float
    """V_ref, m/s."""
    deadband: float = 0.0
    """T_0, N.m: about rest (no torque in the bar) a dead band leaves the boost no slope."""
    time_constant: float = 0.0
    """tau_a of the assist's lag, s (0: none)."""
    sensor_time_constant: float = 0.0
    """tau_s of the torque sensor's filter, s (0: none)."""
    derivative_time: float = 0.0
    """tau_d of the torque-derivative compensation ``k_tb tau_d (omega_sw - omega_c)``, s."""
    active_damping: float = 0.0
    """c_a, N.m.s/rad, scheduled with ``s(V)``."""
    active_return: float = 0.0
    """k_a, N.m/rad, scheduled with ``s(V)``."""
    rigid_gear: bool = True
    """The rotor turns with the shaft it drives (``motor.gearStiffness`` = 0); the theory needs it."""
    map_slopes: tuple[tuple[float, float], ...] = ()
    """With a boost map (``assist.boostTable``): ``(V, dA/dT at T = 0)`` at its speeds, in place of
    the law's gain and dead band (:func:`~steering_harness.boost_maps.slopes_at_zero`); empty: the law."""

    def __post_init__(self) -> None:
        if self.location not in ASSIST_LOCATIONS:
            raise ValueError(f"location = {self.location!r} is refused: 1 (column), 2 (pinion) or 3 (rack)")

    def check_rigid_gear(self) -> None:
        """ValueError when the rotor is a body of its own (a compliant gear), which the theory leaves out."""
        if not self.rigid_gear:
            raise ValueError("the linear theory takes the motor's gear rigid (motor.gearStiffness = 0): "
                             "a compliant gear makes the rotor a body of its own")

    def gain_at(self, speed: float) -> float:
        """G(V) = G_0 / (1 + |V| / V_ref)."""
        return self.gain / (1.0 + abs(speed) / self.reference_speed)

    def schedule(self, speed: float) -> float:
        """s(V) = min(1, |V| / V_ref): the share of active damping and return at ``speed``."""
        return min(1.0, abs(speed) / self.reference_speed)

    def boost_slope(self, speed: float) -> float:
        """d T_a* / d T_in about rest: the map's slope at zero torque, or the law's G(V) (0 inside
        a dead band, T_0 > 0)."""
        if self.map_slopes:
            speeds, slopes = zip(*self.map_slopes)
            return float(np.interp(abs(speed), speeds, slopes))
        return self.gain_at(speed) if self.deadband <= 0.0 else 0.0


@dataclass(frozen=True)
class SteeringConstants:
    """On-centre constants of the steering FMU that the linear theory needs (SI units)."""

    overall_ratio: float
    """i = d theta_sw / d delta_m on centre (output ratio.overall)."""
    shaft_ratio: float
    """i_u of the universal gearing on centre (output ratio.shaft)."""
    linkage_ratio: float
    """delta_m' = d delta_m / ds on centre, rad/m (output ratio.linkage)."""
    pinion_radius: float
    """r_p, m."""
    gear_stiffness: float
    """k_g, N.m/rad."""
    gear_damping: float
    """c_g, N.m.s/rad."""
    steering_wheel_inertia: float
    """J_sw, kg.m2."""
    steering_wheel_damping: float
    """c_sw, N.m.s/rad."""
    rack_mass: float
    """m_r, kg."""
    rack_damping: float
    """c_r, N.s/m."""
    kingpin_inertia: float
    """J_kp of one wheel, kg.m2."""
    assist: AssistConstants | None = None
    """The assist (None: the manual system, steering wheel and column one rigid body)."""

    @property
    def gear_stiffness_at_wheel(self) -> float:
        """k_w = k_g / (r_p delta_m')^2: the gear stiffness referred to the mean wheel angle, N.m/rad."""
        return self.gear_stiffness / (self.pinion_radius * self.linkage_ratio) ** 2

    @property
    def inertia_at_wheel(self) -> float:
        """J = J_sw i^2 + m_r / delta_m'^2 + 2 J_kp: the rigid steering's inertia about the mean wheel angle, kg.m2."""
        return (self.steering_wheel_inertia * self.overall_ratio ** 2
                + self.rack_mass / self.linkage_ratio ** 2 + 2.0 * self.kingpin_inertia)

    @property
    def damping_at_wheel(self) -> float:
        """c = c_sw i^2 + c_r / delta_m'^2: the rigid steering's damping about the mean wheel angle, N.m.s/rad."""
        return self.steering_wheel_damping * self.overall_ratio ** 2 + self.rack_damping / self.linkage_ratio ** 2

    @property
    def driven_shaft_ratio(self) -> float:
        """The speed of the shaft the assist drives per column speed on centre: 1 (column), i_u
        (pinion, and rack through a rigid gear: ``s_dot / r_p = i_u omega_c``); 0 without assist."""
        if self.assist is None:
            return 0.0
        return 1.0 if self.assist.location == 1 else self.shaft_ratio

    @property
    def rotor_ratio_at_wheel(self) -> float:
        """The square of the driven shaft's speed per mean-wheel speed, what the rotor's ``N^2 J_m``
        is multiplied by at the wheel: ``i^2`` (column), ``(i_u i)^2`` (pinion),
        ``1 / (r_p delta_m')^2`` (rack; the same as the pinion's through a rigid gear)."""
        if self.assist is None:
            return 0.0
        return {1: self.overall_ratio ** 2, 2: (self.shaft_ratio * self.overall_ratio) ** 2,
                3: 1.0 / (self.pinion_radius * self.linkage_ratio) ** 2}[self.assist.location]

    def rigid_at_wheel(self, speed: float) -> tuple[float, float, float]:
        """``(J, c, k)``: the rigid steering's inertia (kg.m2), damping (N.m.s/rad) and stiffness
        (N.m/rad) about the mean wheel angle at ``speed`` (m/s), hands off (module docstring).
        Manual: ``(J, c, 0)`` of :attr:`inertia_at_wheel`, :attr:`damping_at_wheel`. With assist
        the boost counts the steering wheel's inertia and damping ``1 + G(V) n_d`` times (``n_d``
        the :attr:`driven_shaft_ratio`), the lower column and the rotor add theirs, and the active
        damping and return add ``c_a s(V) n_d i^2`` and ``k_a s(V) n_d i^2``."""
        if self.assist is None:
            return self.inertia_at_wheel, self.damping_at_wheel, 0.0
        a = self.assist
        a.check_rigid_gear()
        i2, driven, rotor = self.overall_ratio ** 2, self.driven_shaft_ratio, self.rotor_ratio_at_wheel
        boost = 1.0 + a.boost_slope(speed) * driven
        schedule = a.schedule(speed)
        rack_and_wheels = self.rack_mass / self.linkage_ratio ** 2 + 2.0 * self.kingpin_inertia
        inertia = (self.steering_wheel_inertia * boost + a.column_inertia) * i2 + a.rotor_inertia * rotor + rack_and_wheels
        damping = ((self.steering_wheel_damping * boost + a.column_damping + a.active_damping * schedule * driven) * i2
                   + a.rotor_damping * rotor + self.rack_damping / self.linkage_ratio ** 2)
        return inertia, damping, a.active_return * schedule * driven * i2


# --- steady state --------------------------------------------------------------------

def stability_factor(vehicle: Vehicle, front_cornering_stiffness: float | None = None) -> float:
    """K = m / L^2 (b / C_f - a / C_r), s^2/m^2; positive = understeer."""
    cf = vehicle.front_cornering_stiffness if front_cornering_stiffness is None else front_cornering_stiffness
    return vehicle.mass / vehicle.wheelbase ** 2 * (
        vehicle.cg_to_rear_axle / cf - vehicle.cg_to_front_axle / vehicle.rear_cornering_stiffness)


def effective_front_cornering_stiffness(vehicle: Vehicle, steering: SteeringConstants) -> float:
    """C_f,eff = C_f / (1 + C_f (t_p + t_m) / k_w), N/rad: the gear compliance folded into the front axle."""
    cf = vehicle.front_cornering_stiffness
    return cf / (1.0 + cf * vehicle.trail / steering.gear_stiffness_at_wheel)


def steady_state_yaw_rate_gain(speed: float, vehicle: Vehicle, overall_ratio: float,
                               front_cornering_stiffness: float | None = None) -> float:
    """r / theta_sw = (V / L) / ((1 + K V^2) i), 1/s (rad/s per rad)."""
    check_speed(speed)
    k = stability_factor(vehicle, front_cornering_stiffness)
    return speed / vehicle.wheelbase / ((1.0 + k * speed ** 2) * overall_ratio)


def steering_wheel_angle_gradient(vehicle: Vehicle, overall_ratio: float,
                                  front_cornering_stiffness: float | None = None) -> float:
    """d theta_sw / d a_y = i K L on a constant radius, rad per m/s^2."""
    return overall_ratio * stability_factor(vehicle, front_cornering_stiffness) * vehicle.wheelbase


def steady_state_steering_wheel_angle(radius: float, lateral_acceleration, vehicle: Vehicle, overall_ratio: float,
                                      front_cornering_stiffness: float | None = None):
    """theta_sw = i (L / R + K L a_y) on a circle of radius R, rad."""
    k = stability_factor(vehicle, front_cornering_stiffness)
    return overall_ratio * vehicle.wheelbase * (1.0 / radius + k * np.asarray(lateral_acceleration))


def understeer_gradient(vehicle: Vehicle) -> float:
    """K_us = (m / L) (b / C_f - a / C_r) = K L, rad per m/s^2: ``delta = L / R + K_us a_y``
    (the steer-by-wire law 2's ``sbw.understeerGradient`` for this car)."""
    return stability_factor(vehicle) * vehicle.wheelbase


def by_wire_ratio(parameters: Mapping[str, float], speed: float) -> float | None:
    """The steer-by-wire ratio law's steady ratio (steering-wheel over mean road-wheel angle) at
    ``speed`` (m/s), the closed forms of DESIGN.md 11 from a full parameter set (the FMU's start
    values updated with what is set); None for the mechanical system and for what has no closed
    form (law 3's map, a host's command).

    ``law 0: i``; ``law 1: i_lo + (i_hi - i_lo) h(u)``, ``h = u^2 (3 - 2u)``,
    ``u = (|V| - V_lo) / (V_hi - V_lo)`` held to [0, 1]; ``law 2: V / (K_r (L + K_us V^2))``
    held to [i_min, i_max]."""
    if int(parameters.get("steering.architecture", 0)) != 1 or int(parameters.get("sbw.commandSource", 0)) != 0:
        return None
    law, v = int(parameters.get("sbw.ratioLaw", 0)), abs(float(speed))
    if law == 0:
        return float(parameters["sbw.ratio"])
    if law == 1:
        low, high = float(parameters["sbw.ratioLow"]), float(parameters["sbw.ratioHigh"])
        v_low, v_high = float(parameters["sbw.speedLow"]), float(parameters["sbw.speedHigh"])
        u = min(1.0, max(0.0, (v - v_low) / (v_high - v_low)))
        return low + (high - low) * u * u * (3.0 - 2.0 * u)
    if law == 2:
        gain, wheelbase = float(parameters["sbw.yawRateGain"]), float(parameters["sbw.wheelbase"])
        ratio = v / (gain * (wheelbase + float(parameters["sbw.understeerGradient"]) * v * v))
        return min(float(parameters["sbw.ratioMax"]), max(float(parameters["sbw.ratioMin"]), ratio))
    return None


def characteristic_speed(vehicle: Vehicle, front_cornering_stiffness: float | None = None) -> float:
    """sqrt(1/K) for an understeering car (yaw gain is largest there), sqrt(-1/K) (critical) for oversteer, m/s."""
    k = stability_factor(vehicle, front_cornering_stiffness)
    return math.inf if k == 0.0 else math.sqrt(1.0 / abs(k))


# --- angle input, transfer functions -------------------------------------------------

@dataclass(frozen=True)
class TransferFunction:
    """A rational function of s: numerator and denominator coefficients, highest power first."""

    numerator: np.ndarray
    denominator: np.ndarray

    def __call__(self, s):
        """The value at complex s."""
        return np.polyval(self.numerator, s) / np.polyval(self.denominator, s)

    def frequency_response(self, frequency_hz):
        """H(j 2 pi f) at frequencies in Hz."""
        return self(2j * np.pi * np.asarray(frequency_hz, dtype=float))


def _vehicle_denominator(speed: float, vehicle: Vehicle, cf: float) -> np.ndarray:
    """D(s) = m I_z s^2 + d1 s + d0 of the single track (module docstring)."""
    m, a, b, iz, cr = vehicle.mass, vehicle.cg_to_front_axle, vehicle.cg_to_rear_axle, vehicle.yaw_inertia, vehicle.rear_cornering_stiffness
    v, length = speed, vehicle.wheelbase
    c_a, c_c = cf + cr, a * a * cf + b * b * cr
    k = stability_factor(vehicle, cf)
    return np.array([m * iz, (m * c_c + iz * c_a) / v, cf * cr * length ** 2 / v ** 2 * (1.0 + k * v * v)])


def yaw_rate_transfer_function(speed: float, vehicle: Vehicle, overall_ratio: float,
                               front_cornering_stiffness: float | None = None) -> TransferFunction:
    """r / theta_sw (s) of the single track with the steering-wheel angle as input."""
    check_speed(speed)
    cf = vehicle.front_cornering_stiffness if front_cornering_stiffness is None else front_cornering_stiffness
    cr, a, length = vehicle.rear_cornering_stiffness, vehicle.cg_to_front_axle, vehicle.wheelbase
    numerator = np.array([vehicle.mass * a * cf, cf * cr * length / speed])
    return TransferFunction(numerator, overall_ratio * _vehicle_denominator(speed, vehicle, cf))


def lateral_acceleration_transfer_function(speed: float, vehicle: Vehicle, overall_ratio: float,
                                           front_cornering_stiffness: float | None = None) -> TransferFunction:
    """a_y / theta_sw (s) of the single track with the steering-wheel angle as input."""
    check_speed(speed)
    cf = vehicle.front_cornering_stiffness if front_cornering_stiffness is None else front_cornering_stiffness
    cr, b, length = vehicle.rear_cornering_stiffness, vehicle.cg_to_rear_axle, vehicle.wheelbase
    numerator = np.array([vehicle.yaw_inertia * cf, cf * cr * b * length / speed, cf * cr * length])
    return TransferFunction(numerator, overall_ratio * _vehicle_denominator(speed, vehicle, cf))


# --- the full linear model of steering system and vehicle -----------------------------

def _steering_rows(speed: float, vehicle: Vehicle, steering: SteeringConstants):
    """Shared terms of the linearised steering system: rack inertia, aligning-moment terms."""
    lin = steering.linkage_ratio
    rack_inertia = steering.rack_mass + 2.0 * steering.kingpin_inertia * lin ** 2  # M(0)
    return lin, rack_inertia


def compliant_angle_input_state_space(speed: float, vehicle: Vehicle, steering: SteeringConstants):
    """Linear model with the steering-wheel angle prescribed: states (s, s_dot, v_y, r).

    Rack: ``M s_ddot = T_g / r_p - c_r s_dot + delta_m' (M_L + M_R)`` with
    ``T_g = k_g (i_u theta - s/r_p) + c_g (i_u theta_dot - s_dot/r_p)`` and
    ``M_L + M_R = -(t_p + t_m) C_f (delta_m' s - (v_y + a r)/V)``. Returns
    ``(A, B_angle, B_rate, C, D_angle)`` where the input enters as
    ``B_angle theta + B_rate theta_dot`` and the outputs are ``(r, a_y)``.
    """
    check_speed(speed)
    lin, rack_inertia = _steering_rows(speed, vehicle, steering)
    kg, cg, rp, iu = steering.gear_stiffness, steering.gear_damping, steering.pinion_radius, steering.shaft_ratio
    a_veh, b_veh = vehicle.state_space(speed)  # input delta_m
    t, cf, a = vehicle.trail, vehicle.front_cornering_stiffness, vehicle.cg_to_front_axle
    A = np.zeros((4, 4))
    A[0, 1] = 1.0
    # rack: gear spring/damper on s, rack damping, aligning moments through the linkage
    A[1, 0] = (-kg / rp ** 2 - lin * t * cf * lin) / rack_inertia
    A[1, 1] = (-cg / rp ** 2 - steering.rack_damping) / rack_inertia
    A[1, 2] = lin * t * cf / speed / rack_inertia
    A[1, 3] = lin * t * cf * a / speed / rack_inertia
    A[2:, 2:] = a_veh
    A[2:, 0] = b_veh * lin
    b_angle = np.zeros(4)
    b_rate = np.zeros(4)
    b_angle[1] = kg * iu / rp / rack_inertia
    b_rate[1] = cg * iu / rp / rack_inertia
    m, cr, b = vehicle.mass, vehicle.rear_cornering_stiffness, vehicle.cg_to_rear_axle
    C = np.zeros((2, 4))
    C[0, 3] = 1.0
    # a_y = (F_yf + F_yr) / m
    C[1, 0] = cf * lin / m
    C[1, 2] = (-cf - cr) / (m * speed)
    C[1, 3] = (-cf * a + cr * b) / (m * speed)
    return A, b_angle, b_rate, C


def compliant_angle_input_response(frequency_hz, speed: float, vehicle: Vehicle, steering: SteeringConstants):
    """(r / theta_sw, a_y / theta_sw) at frequencies in Hz from the full linear steering model."""
    A, b_angle, b_rate, C = compliant_angle_input_state_space(speed, vehicle, steering)
    f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    out = np.empty((2, f.size), dtype=complex)
    for n, fn in enumerate(f):
        s = 2j * np.pi * fn
        x = np.linalg.solve(s * np.eye(4) - A, b_angle + s * b_rate)
        out[:, n] = C @ x
    if np.ndim(frequency_hz) == 0:
        return out[0, 0], out[1, 0]
    return out[0], out[1]


# --- free control ----------------------------------------------------------------------

def free_control_polynomial(speed: float, vehicle: Vehicle, steering: SteeringConstants) -> np.ndarray:
    """Coefficients (a4, a3, a2, a1, a0) of the rigid-steering free-control quartic (module docstring)."""
    check_speed(speed)
    m, a, b, iz = vehicle.mass, vehicle.cg_to_front_axle, vehicle.cg_to_rear_axle, vehicle.yaw_inertia
    cf, cr, t, v = vehicle.front_cornering_stiffness, vehicle.rear_cornering_stiffness, vehicle.trail, speed
    j, c, k = steering.rigid_at_wheel(speed)
    _, d1, d0 = _vehicle_denominator(speed, vehicle, cf)
    return np.array([
        j * m * iz,
        j * d1 + c * m * iz,
        j * d0 + c * d1 + (cf * t + k) * m * iz,
        c * d0 + k * d1 + cf * cr * t * (iz + m * b * b) / v,
        k * d0 + m * b * cf * cr * t,
    ])


def routh_first_column(coefficients) -> np.ndarray:
    """First column of the Routh array of a polynomial (highest power first).

    A polynomial with a positive leading coefficient has all roots in the open left half
    plane if and only if every entry is positive. A zero entry (marginal case) is
    returned as zero and the rest as NaN.
    """
    p = np.asarray(coefficients, dtype=float)
    if p[0] < 0.0:
        p = -p
    n = p.size
    rows = [p[0::2].copy(), p[1::2].copy()]
    width = rows[0].size
    rows = [np.pad(r, (0, width - r.size)) for r in rows]
    for _ in range(n - 2):
        upper, lower = rows[-2], rows[-1]
        if lower[0] == 0.0:
            column = [r[0] for r in rows] + [math.nan] * (n - len(rows))
            return np.array(column)
        new = np.zeros(width)
        new[:-1] = (lower[0] * upper[1:] - upper[0] * lower[1:]) / lower[0]
        rows.append(new)
    return np.array([r[0] for r in rows])


def is_hurwitz_stable(coefficients) -> bool:
    """True when every root of the polynomial has a negative real part (Routh criterion)."""
    column = routh_first_column(coefficients)
    return bool(np.all(column > 0.0))


def free_control_routh_condition(speed: float, vehicle: Vehicle, steering: SteeringConstants) -> float:
    """Delta_3 = a3 a2 a1 - a4 a1^2 - a0 a3^2 of the free-control quartic; positive = stable (with all a_i > 0)."""
    a4, a3, a2, a1, a0 = free_control_polynomial(speed, vehicle, steering)
    return a3 * a2 * a1 - a4 * a1 * a1 - a0 * a3 * a3


def free_control_state_matrix(speed: float, vehicle: Vehicle, steering: SteeringConstants, *,
                              rigid: bool = True) -> np.ndarray:
    """State matrix of the released car.

    ``rigid=True``: states (v_y, r, delta, delta_dot), the quartic's model (with assist its
    inertia, damping and stiffness from :meth:`SteeringConstants.rigid_at_wheel`).
    ``rigid=False``: the states of :func:`linear_steering`, then (v_y, r): the steering FMU
    linearised on centre (manual: theta_sw, omega_sw, s, s_dot, steering wheel and rack joined
    by the gear compliance; with assist also the lower column on the torsion bar, the rotor,
    the assist's lag and the sensor's filter).
    """
    check_speed(speed)
    a_veh, b_veh = vehicle.state_space(speed)
    t, cf, a, v = vehicle.trail, vehicle.front_cornering_stiffness, vehicle.cg_to_front_axle, speed
    if rigid:
        j, c, k = steering.rigid_at_wheel(speed)
        A = np.zeros((4, 4))
        A[:2, :2] = a_veh
        A[:2, 2] = b_veh
        A[2, 3] = 1.0
        # J delta_ddot = -c delta_dot - k delta - t C_f (delta - (v_y + a r)/V)
        A[3] = [t * cf / (j * v), t * cf * a / (j * v), -(t * cf + k) / j, -c / j]
        return A
    linear = linear_steering(speed, steering)
    n = len(linear.states)
    rack = linear.states.index("rack.position")
    lin = steering.linkage_ratio
    A = np.zeros((n + 2, n + 2))
    A[:n, :n] = linear.matrix
    # the kingpin moments M_L + M_R = -(t_p + t_m) C_f (delta_m' s - (v_y + a r)/V)
    A[:n, rack] += linear.moment_input * (-t * cf * lin)
    A[:n, n] += linear.moment_input * (t * cf / v)
    A[:n, n + 1] += linear.moment_input * (t * cf * a / v)
    A[n:, n:] = a_veh
    A[n:, rack] = b_veh * lin
    return A


@dataclass(frozen=True)
class LinearSteering:
    """The steering system linearised on centre, hands off, the kingpin moments as its input:
    ``x_dot = matrix x + moment_input (M_L + M_R)`` over ``states`` (named as the FMU's)."""

    states: tuple[str, ...]
    matrix: np.ndarray
    moment_input: np.ndarray


def linear_steering(speed: float, steering: SteeringConstants) -> LinearSteering:
    """The steering system alone, linearised on centre at ``speed`` (m/s, 0 allowed: it sets the
    assist's ``G(V)`` and ``s(V)``), hands off, as the FMU's Model Exchange Jacobian has it.

    Bodies ``q``: the steering wheel and the rack (manual, the column rigid), or the steering
    wheel, the lower column and the rack (assist), with ``M q_ddot + C q_dot + K q = Q``: the
    gear ``T_g = k_g (i_u theta_c - s / r_p) + c_g (...)`` between column and rack, the torsion
    bar between steering wheel and column, the rotor's ``N^2 J_m`` and ``N^2 c_m`` on the column
    (column assist), on the column as ``i_u^2`` of them (pinion: the output shaft turns with the
    column through the joints) or on the rack over ``r_p^2`` (rack). The assist acts with
    ``T_a`` at the column, ``i_u T_a`` at the column (pinion) or ``T_a / r_p`` on the rack, from
    ``T_a* = G(V) (T_s + k_tb tau_d (omega_sw - omega_c)) - s(V) (c_a omega_c + k_a theta_c)``,
    ``T_s = k_tb (theta_sw - theta_c)`` (through the sensor's filter when ``tau_s > 0``, a state),
    lagged by ``tau_a`` (a state when ``tau_a > 0``). The boost's slope is
    :meth:`AssistConstants.boost_slope`. The rotor's gear is rigid; friction, stops, the
    motor's envelope and the torque limit are left out.
    """
    if not (isinstance(speed, (int, float)) and math.isfinite(speed) and speed >= 0.0):
        raise ValueError(f"speed = {speed!r} m/s is refused: zero or a finite forward speed")
    lin = steering.linkage_ratio
    rack_inertia = steering.rack_mass + 2.0 * steering.kingpin_inertia * lin ** 2  # M(0)
    kg, cg, rp, iu = steering.gear_stiffness, steering.gear_damping, steering.pinion_radius, steering.shaft_ratio
    a = steering.assist
    if a is None:
        names = (("steeringWheel.angle", "steeringWheel.speed"), ("rack.position", "rack.velocity"))
        mass = np.diag([steering.steering_wheel_inertia, rack_inertia])
        damping = np.diag([steering.steering_wheel_damping, steering.rack_damping])
        gear = np.array([iu, -1.0 / rp])  # T_g per (theta_sw, s)
        bar = np.zeros(2)
    else:
        a.check_rigid_gear()
        names = (("steeringWheel.angle", "steeringWheel.speed"), ("column.angle", "column.speed"),
                 ("rack.position", "rack.velocity"))
        on_column = {1: 1.0, 2: iu * iu, 3: 0.0}[a.location]
        on_rack = 1.0 / rp ** 2 if a.location == 3 else 0.0
        mass = np.diag([steering.steering_wheel_inertia, a.column_inertia + a.rotor_inertia * on_column,
                        rack_inertia + a.rotor_inertia * on_rack])
        damping = np.diag([steering.steering_wheel_damping, a.column_damping + a.rotor_damping * on_column,
                           steering.rack_damping + a.rotor_damping * on_rack])
        gear = np.array([0.0, iu, -1.0 / rp])  # T_g per (theta_sw, theta_c, s)
        bar = np.array([1.0, -1.0, 0.0])       # the twist per (theta_sw, theta_c, s)
    n = len(names)
    stiffness = kg * np.outer(gear, gear)
    damping = damping + cg * np.outer(gear, gear)
    if a is not None:
        stiffness = stiffness + a.torsion_bar_stiffness * np.outer(bar, bar)
        damping = damping + a.torsion_bar_damping * np.outer(bar, bar)
    extras = []
    if a is not None and a.time_constant > 0.0:
        extras.append("assist.laggedTorque")
    if a is not None and a.sensor_time_constant > 0.0:
        extras.append("torqueSensor.laggedTorque")
    size = 2 * n + len(extras)
    inverse_mass = np.linalg.inv(mass)
    A = np.zeros((size, size))
    A[:n, n:2 * n] = np.eye(n)
    A[n:2 * n, :n] = -inverse_mass @ stiffness
    A[n:2 * n, n:2 * n] = -inverse_mass @ damping
    if a is not None:
        def unit(index: int) -> np.ndarray:
            e = np.zeros(size)
            e[index] = 1.0
            return e

        twist = np.concatenate([bar, np.zeros(size - n)])              # theta_sw - theta_c
        twist_rate = np.concatenate([np.zeros(n), bar, np.zeros(size - 2 * n)])
        if a.sensor_time_constant > 0.0:
            sensor = unit(2 * n + extras.index("torqueSensor.laggedTorque"))
            A[2 * n + extras.index("torqueSensor.laggedTorque")] = (a.torsion_bar_stiffness * twist - sensor) / a.sensor_time_constant
        else:
            sensor = a.torsion_bar_stiffness * twist
        controller_input = sensor + a.torsion_bar_stiffness * a.derivative_time * twist_rate
        schedule = a.schedule(speed)
        demand = (a.boost_slope(speed) * controller_input
                  - schedule * (a.active_damping * unit(n + 1) + a.active_return * unit(1)))
        if a.time_constant > 0.0:
            lagged = 2 * n + extras.index("assist.laggedTorque")
            A[lagged] = (demand - unit(lagged)) / a.time_constant
            applied = unit(lagged)
        else:
            applied = demand
        acts = {1: np.array([0.0, 1.0, 0.0]), 2: np.array([0.0, iu, 0.0]), 3: np.array([0.0, 0.0, 1.0 / rp])}[a.location]
        A[n:2 * n] += np.outer(inverse_mass @ acts, applied)
    moment = np.zeros(size)
    moment[n:2 * n] = inverse_mass @ (lin * np.eye(n)[-1])  # F_ext = delta_m' (M_L + M_R) on the rack
    # interleave each body's angle and speed, as the FMU orders its states
    order = [k for body in range(n) for k in (body, n + body)] + list(range(2 * n, size))
    states = tuple(name for pair in names for name in pair) + tuple(extras)
    return LinearSteering(states=states, matrix=A[np.ix_(order, order)], moment_input=moment[order])


def free_control_eigenvalues(speed: float, vehicle: Vehicle, steering: SteeringConstants, *, rigid: bool = True) -> np.ndarray:
    """Eigenvalues of the released car, 1/s, sorted by decreasing real part."""
    ev = np.linalg.eigvals(free_control_state_matrix(speed, vehicle, steering, rigid=rigid))
    return ev[np.argsort(-ev.real)]


@dataclass(frozen=True)
class Mode:
    """An oscillatory mode ``lambda = -decay_rate +- j 2 pi frequency``."""

    frequency: float
    """Damped frequency Im(lambda) / (2 pi), Hz (what zero crossings of a record measure)."""
    decay_rate: float
    """-Re(lambda), 1/s (negative: growing)."""

    @property
    def damping_ratio(self) -> float:
        """-Re(lambda) / |lambda|, 1."""
        return self.decay_rate / math.hypot(self.decay_rate, 2.0 * math.pi * self.frequency)

    @classmethod
    def from_record(cls, growth_rate: float, frequency: float) -> "Mode":
        """The mode a record's growth rate (1/s) and damped frequency (Hz) describe."""
        return cls(frequency=float(frequency), decay_rate=-float(growth_rate))


def least_damped_mode(eigenvalues, *, oscillation: float = 1e-6) -> Mode | None:
    """The oscillatory mode (imaginary part above ``oscillation`` rad/s) that decays slowest, or None."""
    oscillatory = [complex(z) for z in eigenvalues if complex(z).imag > oscillation]
    if not oscillatory:
        return None
    z = max(oscillatory, key=lambda z: z.real)
    return Mode(frequency=z.imag / (2.0 * math.pi), decay_rate=-z.real)


def free_control_critical_speed(vehicle: Vehicle, steering: SteeringConstants, *, rigid: bool = True,
                                speed_range: tuple[float, float] = (1.0, 100.0), grid_step: float = 0.25) -> float | None:
    """The lowest speed (m/s) in ``speed_range`` above which the released car is unstable, or None.

    Stability at each speed is Routh's criterion on the characteristic polynomial: the
    closed-form quartic when ``rigid``, else the characteristic polynomial of the full
    linear model. The grid brackets the first change to unstable, bisection refines it.
    """
    def stable(v: float) -> bool:
        if rigid:
            return is_hurwitz_stable(free_control_polynomial(v, vehicle, steering))
        return is_hurwitz_stable(np.real(np.poly(free_control_state_matrix(v, vehicle, steering, rigid=False))))

    low, high = speed_range
    speeds = np.arange(low, high + 0.5 * grid_step, grid_step)
    previous = None
    for v in speeds:
        if not stable(float(v)):
            if previous is None:
                return float(v)
            lo, hi = previous, float(v)
            while hi - lo > 1e-6 * hi:
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if stable(mid) else (lo, mid)
            return 0.5 * (lo + hi)
        previous = float(v)
    return None
