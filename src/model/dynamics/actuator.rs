//! The assist's actuator at the shaft it drives (DESIGN.md section 9): the motor's torque
//! from the controller's command through the current loop's lag and the motor's envelope,
//! the gear's load friction, and what reaches the driven shaft.
//!
//! The driven shaft is the lower column (column assist), the output shaft of the Cardan
//! joints (pinion assist: the column sees it through the joints) or the rack as the
//! pinion-equivalent angle `s / r_p` (rack assist). With a rigid gear the rotor turns with
//! that shaft, `theta_m = N theta_d`, and its inertia and damping are part of the shaft's
//! (system.rs folds them in); the shaft receives `N T_m` less the gear's friction. With a
//! compliant gear the rotor is a body of its own,
//!
//! ```text
//! J_m omega_m_dot = T_m - c_m omega_m - (T_mesh + T_gf) / N
//! ```
//!
//! and the shaft receives the mesh's torque `T_mesh` (the gear's spring with its lash), the
//! friction acting on the rotor's turning. The gear friction's level follows the torque the
//! motor delivers, `T_0 + (1 - eta) |N T_m|`.

use crate::model::assist::{AssistLaw, AssistLocation};
use crate::model::cardan::CardanKinematics;
use crate::model::friction::Friction;
use crate::model::motor::{Motor, MotorGear};
use crate::model::scalar::Real;
use crate::model::states::slot;

use super::state::Full;
use super::system::SteeringSystem;

/// What the actuator does at one instant.
pub(super) struct Actuation<T> {
    /// The torque the motor delivers, `T_m`, N.m at the rotor.
    pub(super) motor_torque: T,
    /// The gear's friction, N.m at the driven shaft (opposing the gear's turning when
    /// positive along it).
    pub(super) gear_friction: T,
    /// What reaches the driven shaft, N.m: `N T_m` less the gear friction with a rigid
    /// gear, the mesh's torque with a compliant one.
    pub(super) delivered: T,
    /// The compliant rotor's acceleration, rad/s^2 (None for a rigid gear: the rotor turns
    /// with the shaft).
    pub(super) rotor_acceleration: Option<T>,
}

/// A motor where it is mounted: the shaft it drives, the slots of its rotor in the full
/// state (used with a compliant gear) and its gear's friction with `1 / largest level`. The
/// assist (or hand-wheel) motor and steer-by-wire's rack motor are two mounts of the one
/// actuator below.
pub(super) struct Mount<'a> {
    pub(super) motor: &'a Motor,
    pub(super) location: AssistLocation,
    pub(super) angle: usize,
    pub(super) speed: usize,
    pub(super) friction: &'a Friction,
    pub(super) inverse_level: f64,
}

impl SteeringSystem {
    /// The assist motor's mount (the hand-wheel motor's in steer-by-wire): where the law acts.
    #[inline(always)]
    pub(super) fn hand_mount<'a>(&'a self, law: &AssistLaw, motor: &'a Motor) -> Mount<'a> {
        Mount {
            motor,
            location: law.location,
            angle: slot::MOTOR_ANGLE,
            speed: slot::MOTOR_SPEED,
            friction: &self.gear_friction,
            inverse_level: self.inverse_gear_friction_level,
        }
    }

    /// The driven shaft's angle and speed at state `y` with the joints at `kin`: the column's,
    /// the output shaft's, or the rack's over `r_p`.
    #[inline]
    pub(super) fn driven_shaft<T: Real>(&self, location: AssistLocation, y: &Full<T>, kin: &CardanKinematics<T>) -> (T, T) {
        match location {
            AssistLocation::Column => (y[slot::COLUMN_ANGLE], y[slot::COLUMN_SPEED]),
            AssistLocation::Pinion => (kin.output_angle, kin.ratio * y[slot::COLUMN_SPEED]),
            AssistLocation::Rack => {
                let inverse = self.gear.inverse_radius();
                (y[slot::RACK_POSITION] * inverse, y[slot::RACK_VELOCITY] * inverse)
            }
        }
    }

    /// The motor gear's angle at the driven shaft's scale, where its friction's bristle is
    /// anchored: the driven shaft's with a rigid gear, the rotor's over `N` with a compliant
    /// one. Zero without assist.
    #[inline]
    pub(in crate::model) fn gear_angle<T: Real>(&self, y: &Full<T>, kin: &CardanKinematics<T>) -> T {
        match (&self.assist, &self.motor) {
            (Some(law), Some(motor)) => match motor.gear {
                MotorGear::Rigid => self.driven_shaft(law.location, y, kin).0,
                MotorGear::Compliant(_) => y[slot::MOTOR_ANGLE] * motor.inverse_reduction(),
            },
            _ => T::from(0.0),
        }
    }

    /// The actuator `mount` at state `y` with the joints at `kin`, the controller asking for
    /// `command` at the driven shaft (its demand after the lag), the gear's bristle deflected
    /// by `gear_bristle`.
    #[inline(always)]
    pub(super) fn actuate<T: Real>(&self, mount: &Mount, y: &Full<T>, kin: &CardanKinematics<T>, command: T, gear_bristle: T) -> Actuation<T> {
        let motor = mount.motor;
        let n = motor.reduction;
        let (shaft_angle, shaft_speed) = self.driven_shaft(mount.location, y, kin);
        let rigid = motor.gear.is_rigid();
        let (rotor_angle, rotor_speed) = if rigid { (shaft_angle * n, shaft_speed * n) } else { (y[mount.angle], y[mount.speed]) };
        let motor_torque = motor.deliver(command * motor.inverse_reduction(), rotor_speed);
        let gear_friction = if mount.friction.is_on() {
            let gear_speed = if rigid { shaft_speed } else { rotor_speed * motor.inverse_reduction() };
            mount.friction.force(gear_bristle, gear_speed) * (motor.gear_friction_level(motor_torque) * mount.inverse_level)
        } else {
            T::from(0.0)
        };
        if rigid {
            return Actuation { motor_torque, gear_friction, delivered: motor_torque * n - gear_friction, rotor_acceleration: None };
        }
        let mesh = motor.mesh_torque(rotor_angle, rotor_speed, shaft_angle, shaft_speed);
        let rotor_acceleration = (motor_torque - rotor_speed * motor.damping - (mesh + gear_friction) * motor.inverse_reduction()) * motor.inverse_inertia();
        Actuation { motor_torque, gear_friction, delivered: mesh, rotor_acceleration: Some(rotor_acceleration) }
    }

    /// The rack motor gear's angle at the pinion-equivalent scale, where its friction's
    /// bristle is anchored (steer-by-wire; zero otherwise).
    #[inline]
    pub(in crate::model) fn rack_gear_angle<T: Real>(&self, y: &Full<T>) -> T {
        match &self.by_wire {
            Some(sbw) => match sbw.rack_motor.gear {
                MotorGear::Rigid => y[slot::RACK_POSITION] * self.gear.inverse_radius(),
                MotorGear::Compliant(_) => y[slot::RACK_MOTOR_ANGLE] * sbw.rack_motor.inverse_reduction(),
            },
            None => T::from(0.0),
        }
    }

    /// The rack motor's rotor angle and speed: the rack's pinion-equivalent ones times its
    /// reduction with a rigid gear, its own with a compliant one, zeros without it.
    #[inline]
    pub(in crate::model) fn rack_rotor_of<T: Real>(&self, y: &Full<T>) -> (T, T) {
        match &self.by_wire {
            Some(sbw) if sbw.rack_motor.gear.is_rigid() => {
                let scale = sbw.rack_rotor_scale;
                (y[slot::RACK_POSITION] * scale, y[slot::RACK_VELOCITY] * scale)
            }
            Some(_) => (y[slot::RACK_MOTOR_ANGLE], y[slot::RACK_MOTOR_SPEED]),
            None => (T::from(0.0), T::from(0.0)),
        }
    }

    /// The rotor's angle and speed where it turns with the driven shaft (a rigid gear) at
    /// state `y`: `N theta_d`, `N omega_d`; the state's own with a compliant gear, zeros
    /// without assist.
    #[inline]
    pub(in crate::model) fn rotor_of<T: Real>(&self, y: &Full<T>, kin: &CardanKinematics<T>) -> (T, T) {
        match (&self.assist, &self.motor) {
            (Some(law), Some(motor)) if motor.gear.is_rigid() => {
                let (angle, speed) = self.driven_shaft(law.location, y, kin);
                (angle * motor.reduction, speed * motor.reduction)
            }
            (Some(_), Some(_)) => (y[slot::MOTOR_ANGLE], y[slot::MOTOR_SPEED]),
            _ => (T::from(0.0), T::from(0.0)),
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{DMatrix, SMatrix};

    use crate::model::dynamics::testing::system_with;
    use crate::model::motor::Motor;
    use crate::model::states::{Direction, CONTINUOUS_STATES};
    use crate::model::{Drive, Loads, Parameters, State, Steer, SteeringSystem};

    /// The eigenvalues of the continuous form linearised at rest on centre in torque input,
    /// hands off: the Jacobian of der(x) from its exact directional derivatives.
    fn jacobian_eigenvalues(system: &SteeringSystem) -> Vec<(f64, f64)> {
        let rest = system.rest_state(0.0, &Loads::default()).unwrap();
        let (x, anchors) = (system.continuous_state(&rest), system.anchors(&rest));
        let mut jacobian = SMatrix::<f64, CONTINUOUS_STATES, CONTINUOUS_STATES>::zeros();
        for j in 0..CONTINUOUS_STATES {
            let mut direction = Direction::default();
            direction.state[j] = 1.0;
            let (column, _) = system.continuous_directional_derivative(&x, &anchors, Steer::Torque(0.0), &Loads::default(), &direction);
            for i in 0..CONTINUOUS_STATES {
                jacobian[(i, j)] = column[i];
            }
        }
        jacobian.complex_eigenvalues().iter().map(|z| (z.re, z.im)).collect()
    }

    /// The textbook three-body model on centre: steering wheel, lower column and rack as
    /// masses, the torsion bar and the gear (through the joints' centre ratio `i0` and
    /// `1 / r_p`) as springs and dampers, the motor's rotor where `extra` puts it (inertia and
    /// damping added on the column, and on the rack over `r_p^2`). Its eigenvalues.
    fn three_bodies(p: &Parameters, i0: f64, rack_inertia: f64, extra: [(f64, f64); 2]) -> Vec<(f64, f64)> {
        let r = p.pinion_radius;
        let [(jc, cc), (jr, cr)] = extra;
        let mass = SMatrix::<f64, 3, 3>::from_diagonal(&[p.steering_wheel_inertia, p.column_inertia + jc, rack_inertia + jr].into());
        let (k_tb, k_g) = (p.torsion_bar_stiffness, p.gear_stiffness);
        let stiffness = SMatrix::<f64, 3, 3>::new(
            k_tb, -k_tb, 0.0, //
            -k_tb, k_tb + k_g * i0 * i0, -k_g * i0 / r, //
            0.0, -k_g * i0 / r, k_g / (r * r),
        );
        let (c_tb, c_g) = (p.torsion_bar_damping, p.gear_damping);
        let damping = SMatrix::<f64, 3, 3>::new(
            p.steering_wheel_damping + c_tb, -c_tb, 0.0, //
            -c_tb, c_tb + p.column_damping + c_g * i0 * i0 + cc, -c_g * i0 / r, //
            0.0, -c_g * i0 / r, p.rack_damping + c_g / (r * r) + cr,
        );
        let inverse = mass.try_inverse().unwrap();
        let mut a = DMatrix::<f64>::zeros(6, 6);
        for i in 0..3 {
            a[(i, i + 3)] = 1.0;
            for j in 0..3 {
                a[(i + 3, j)] = -(inverse * stiffness)[(i, j)];
                a[(i + 3, j + 3)] = -(inverse * damping)[(i, j)];
            }
        }
        a.complex_eigenvalues().iter().map(|z| (z.re, z.im)).collect()
    }

    /// Every eigenvalue of the textbook model is one of the Jacobian's (to 1e-7 of its
    /// size); the Jacobian's others are the states the rigid case does not use (zeros).
    fn assert_same_modes(name: &str, code: &[(f64, f64)], theory: &[(f64, f64)]) {
        let mut left: Vec<(f64, f64)> = code.to_vec();
        for &(re, im) in theory {
            let scale = re.hypot(im).max(1.0);
            let at = left
                .iter()
                .position(|&(a, b)| (a - re).hypot(b - im) <= 1e-7 * scale)
                .unwrap_or_else(|| panic!("{name}: no mode {re} + {im} i among {left:?}"));
            left.remove(at);
        }
        assert!(left.iter().all(|&(a, b)| a.hypot(b) < 1e-9), "{name}: left over {left:?}");
        let oscillating = theory.iter().filter(|z| z.1 > 1.0).count();
        assert!(oscillating >= 2, "{name}: two oscillating modes: {theory:?}");
    }

    fn eps(p: &mut Parameters, location: f64) {
        p.assist_type = location;
        p.assist_gain = 0.0;
        p.assist_time_constant = 0.0;
    }

    /// Rigid gear: the rotor's `N^2 J_m` and `N^2 c_m` join the shaft it drives, the
    /// column, the output shaft (seen through the joints as `i_u^2` of them) or the rack
    /// (over `r_p^2`): the modes of the code's Jacobian are those of the textbook model
    /// built from those closed forms.
    #[test]
    fn a_rigid_gear_puts_the_rotor_on_the_shaft_it_drives() {
        for (name, location) in [("column", 1.0), ("pinion", 2.0), ("rack", 3.0)] {
            let system = system_with(|p| eps(p, location));
            let p = *system.parameters();
            let motor: Motor = *system.motor().unwrap();
            let (j, c) = (motor.reflected_inertia(), motor.reflected_damping());
            assert!((j - 22.0 * 22.0 * 4.5e-4).abs() < 1e-15 && (c - 22.0 * 22.0 * 3.3e-3).abs() < 1e-15);
            let i0 = system.cardan().drive_kinematics(0.0).ratio;
            let rates = system.linkage().rates(0.0);
            let rack = p.rack_mass + p.kingpin_inertia * (rates.left.rate.powi(2) + rates.right.rate.powi(2));
            let r2 = p.pinion_radius * p.pinion_radius;
            let extra = match location as i64 {
                1 => [(j, c), (0.0, 0.0)],
                2 => [(j * i0 * i0, c * i0 * i0), (0.0, 0.0)],
                _ => [(0.0, 0.0), (j / r2, c / r2)],
            };
            let code = jacobian_eigenvalues(&system);
            assert_same_modes(name, &code, &three_bodies(&p, i0, rack, extra));
            // Without the rotor the modes move: the test can tell.
            let without = three_bodies(&p, i0, rack, [(0.0, 0.0), (0.0, 0.0)]);
            assert!(without.iter().any(|&(re, im)| code.iter().all(|&(a, b)| (a - re).hypot(b - im) > 1e-3 * re.hypot(im))), "{name}");
        }
    }

    /// The rotor on the output shaft turns through the joints' fluctuating ratio: the
    /// column's inertia `J_c + N^2 J_m i_u^2` changes with its angle and the equation of
    /// motion carries `N^2 J_m i_u i_u' omega_c^2`. Undamped and unloaded, swinging over
    /// four turns of the joints, the energy stays: without that term it would not.
    #[test]
    fn a_rotor_seen_through_the_joints_keeps_the_energy() {
        let system = system_with(|p| {
            eps(p, 2.0);
            p.bend_angle_1 = 35f64.to_radians();
            p.steering_wheel_damping = 0.0;
            p.gear_damping = 0.0;
            p.rack_damping = 0.0;
            p.torsion_bar_damping = 0.0;
            p.column_damping = 0.0;
            p.motor.damping = 0.0;
            p.torsion_bar_max_twist = 1.0;
            // The rack bounces off its end stops without losing energy.
            p.stop_damping = 0.0;
        });
        // Everything turning at 6 rad/s from straight ahead, the bar twisted.
        let mut state = State { steering_wheel_speed: 6.0, column_speed: 6.0, steering_wheel_angle: 0.05, ..State::default() };
        state.rack_velocity = 6.0 * system.cardan().drive_kinematics(0.0).ratio * system.gear().pinion_radius;
        let e0 = system.energy(&state);
        let mut worst: f64 = 0.0;
        let mut turned: f64 = 0.0;
        let travel = system.parameters().travel_limit;
        for _ in 0..20_000 {
            state = system.step(&state, Drive::Torque { torque: 0.0, rate: 0.0 }, &Loads::default(), 1e-4).unwrap();
            // The end stop's spring is no part of the energy: compared between bounces.
            if state.rack_position.abs() < travel {
                worst = worst.max((system.energy(&state) - e0).abs() / e0);
            }
            turned = turned.max(state.column_angle.abs());
        }
        assert!(turned > 3.0, "the column swings through the joints' fluctuation: {turned} rad");
        // RK4 at 0.1 ms leaves 2e-7 here; without the slope's term the drift is 0.13.
        assert!(worst < 1e-6, "relative energy drift {worst:e}");
    }

    /// Sliding steadily, the gear's friction is its load friction: `T_0 + (1 - eta) N T_m`
    /// at the driven shaft, and what reaches the shaft is `N T_m` less that.
    #[test]
    fn steady_assist_is_the_motor_torque_through_the_reduction_less_the_load_friction() {
        let system = system_with(|p| {
            p.assist_type = 1.0;
            p.assist_gain = 0.0;
            p.motor.gear_friction = 0.3;
            p.motor.gear_efficiency = 0.8;
        });
        // The steering wheel turned at a steady 0.5 rad/s while a host's controller asks for
        // 12 N.m at the column.
        let loads = Loads { external_assist: 12.0, ..Loads::default() };
        let mut state = system.rest_state(0.0, &loads).unwrap();
        let h = 1e-3;
        let mut out = None;
        for k in 0..1000 {
            let drive = Drive::Angle { angle: 0.5 * k as f64 * h, speed: 0.5, acceleration: 0.0 };
            state = system.step(&state, drive, &loads, h).unwrap();
            out = Some(system.outputs(&state, Drive::Angle { angle: 0.5 * (k + 1) as f64 * h, speed: 0.5, acceleration: 0.0 }, &loads));
        }
        let out = out.unwrap();
        let motor = system.motor().unwrap();
        assert!((out.motor_torque - 12.0 / 22.0).abs() < 1e-9, "the command over N: {}", out.motor_torque);
        assert!((out.assist_torque - 12.0).abs() < 1e-9, "N T_m: {}", out.assist_torque);
        let level = 0.3 + (1.0 - 0.8) * 12.0;
        assert!((out.gear_friction_torque - level).abs() < 1e-6 * level, "sliding at its level {level}: {}", out.gear_friction_torque);
        assert!((motor.gear_friction_level(out.motor_torque) - level).abs() < 1e-12);
        assert!((out.motor_current - out.motor_torque / 0.06).abs() < 1e-12);
    }

    /// Above the corner speed the supply's limit falls along the line to the no-load speed:
    /// a column turned fast with a large demand delivers that line's torque.
    #[test]
    fn turned_fast_the_motor_delivers_the_torque_the_supply_leaves() {
        let system = system_with(|p| {
            p.assist_type = 1.0;
            p.assist_gain = 0.0;
            p.assist_time_constant = 0.0;
        });
        let loads = Loads { external_assist: 60.0, ..Loads::default() };
        let mut state = system.rest_state(0.0, &loads).unwrap();
        let (h, speed) = (1e-3, 15.0);
        let mut seen = Vec::new();
        for k in 0..400 {
            let drive = Drive::Angle { angle: speed * k as f64 * h, speed, acceleration: 0.0 };
            state = system.step(&state, drive, &loads, h).unwrap();
            let out = system.outputs(&state, Drive::Angle { angle: speed * (k + 1) as f64 * h, speed, acceleration: 0.0 }, &loads);
            seen.push((out.motor_speed, out.motor_torque, out.motor_current));
        }
        let (rotor, torque, current) = *seen.last().unwrap();
        assert!(rotor > 150.0 && rotor < 400.0, "past the corner: {rotor} rad/s");
        let line = 5.0 * (400.0 - rotor) / (400.0 - 150.0);
        assert!((torque - line).abs() < 1e-12, "{torque} N.m on the line's {line}");
        assert!((current - torque / 0.06).abs() < 1e-12);
        // And at every point on the way, within the envelope.
        for (w, t, _) in seen {
            let limit = if w <= 150.0 { 5.0 } else { (5.0 * (400.0 - w) / 250.0).max(0.0) };
            assert!(t <= limit + 1e-12, "{t} N.m at {w} rad/s");
        }
    }

    /// A compliant gear: the rotor is a body of its own, the mesh carries the torque with its
    /// lash. At rest the mesh is wound by what it carries beyond half the lash, and the
    /// driven column gets the motor's torque through it.
    #[test]
    fn a_compliant_gear_carries_the_torque_through_its_mesh() {
        let system = system_with(|p| {
            p.assist_type = 1.0;
            p.assist_gain = 0.0;
            p.motor.gear_stiffness = 5000.0;
            p.motor.gear_lash = 0.004;
        });
        let loads = Loads { external_assist: 6.0, ..Loads::default() };
        let mut state = system.rest_state(0.0, &loads).unwrap();
        for _ in 0..3000 {
            state = system.step(&state, Drive::Angle { angle: 0.0, speed: 0.0, acceleration: 0.0 }, &loads, 1e-3).unwrap();
        }
        let out = system.outputs(&state, Drive::Angle { angle: 0.0, speed: 0.0, acceleration: 0.0 }, &loads);
        assert!(state.motor_speed.abs() < 1e-9 && state.column_speed.abs() < 1e-9, "at rest: {state:?}");
        let windup = state.motor_angle / 22.0 - state.column_angle;
        assert!((windup - (6.0 / 5000.0 + 0.002)).abs() < 1e-9, "wound by T/k beyond half the lash: {windup}");
        assert!((out.assist_torque - 6.0).abs() < 1e-9);
    }
}

