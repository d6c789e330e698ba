//! What the system reports ([`Outputs`]): at a communication point from the state, the drive
//! and the loads, and at any full state for the continuous form; with the outputs' exact
//! directional derivatives along the inputs, from the same equations in dual numbers.

use crate::model::cardan::CardanKinematics;
use crate::model::outputs::Outputs;
use crate::model::scalar::{dual, Real};
use crate::model::states::{slot, Clutch, Direction};

use super::column::Bristles;
use super::inputs::{Drive, LoadValues, Loads, WheelMotion};
use super::state::{Full, State};
use super::system::SteeringSystem;

/// The torques and forces reported at one instant, N.m and N.
struct Torques<T> {
    gear_torque: T,
    torsion_bar_torque: T,
    assist_torque: T,
    motor_torque: T,
    sensor_torque: T,
    column_friction: T,
    rack_friction: T,
    gear_friction: T,
    steering_wheel_torque: T,
    /// Steer-by-wire: command (wheel angle, rack position), force estimate, feel torque, the
    /// rack motor's torque.
    by_wire: Option<[T; 5]>,
}

impl SteeringSystem {
    /// `outputs` with the wheel angles of [`Self::wheel_angles`], so that an output read
    /// alone and read with the others is the same to the bit.
    pub(in crate::model) fn with_wheel_angles(&self, mut outputs: Outputs) -> Outputs {
        let (left, right) = self.wheel_angles(outputs.rack_position);
        outputs.wheel_angle_left = left;
        outputs.wheel_angle_right = right;
        outputs.wheel_angle_mean = (left + right) * 0.5;
        outputs
    }

    /// What the model reports for `state` under `drive` and `moments`. In angle input the
    /// steering wheel's angle, speed and acceleration are the drive's.
    pub fn outputs(&self, state: &State, drive: Drive, moments: &Loads) -> Outputs {
        self.with_wheel_angles(self.communication_outputs(state, drive, moments, &Direction::default(), |value, _| value, |x| x))
    }

    /// The derivatives of [`Self::outputs`] along the input part of `direction` (the
    /// steering-wheel angle in angle input, its torque in torque input, the kingpin moments,
    /// vehicle speed and external assist; `direction.state` is ignored: at a communication
    /// point the state is no unknown of the outputs). Each field of the result is the
    /// derivative of that output. Exact (dual numbers through the same equations).
    pub fn output_directional_derivative(&self, state: &State, drive: Drive, loads: &Loads, direction: &Direction) -> Outputs {
        self.communication_outputs(state, drive, loads, direction, dual, |x| x.eps)
    }

    /// [`Self::outputs`] in the scalar `T`: `lift(value, seed)` makes a known of its value and
    /// its seed in `direction`, `value` reads a result.
    fn communication_outputs<T: Real>(
        &self,
        state: &State,
        drive: Drive,
        loads: &Loads,
        direction: &Direction,
        lift: impl Fn(f64, f64) -> T,
        value: impl Fn(T) -> f64,
    ) -> Outputs {
        let fixed = |x: f64| lift(x, 0.0);
        let (angle, speed, wheel) = match drive {
            Drive::Angle { angle, speed, acceleration } => {
                (lift(angle, direction.steering_wheel_angle), fixed(speed), WheelMotion::Prescribed { acceleration: fixed(acceleration) })
            }
            Drive::Torque { torque, .. } => (
                fixed(state.steering_wheel_angle),
                fixed(state.steering_wheel_speed),
                WheelMotion::Driven { torque: lift(torque, direction.steering_wheel_torque) },
            ),
        };
        // A clutch the host has just changed acts at once.
        let mut at = state.to_vector();
        let clutch = match self.by_wire {
            Some(_) => self.clutch_after(&mut at, &state.clutch, loads.clutch, loads),
            None => state.clutch,
        };
        let mut y = at.map(fixed);
        (y[slot::WHEEL_ANGLE], y[slot::WHEEL_SPEED]) = (angle, speed);
        self.outputs_of(&y, wheel, &LoadValues::of(loads, direction, lift), &clutch, value)
    }

    /// What the model reports at the full state `y` (steering wheel where it is shown, the
    /// bristles as they are deflected there) with the wheel moving as `wheel` says; each
    /// quantity read out by `value`.
    pub(in crate::model) fn outputs_of<T: Real>(&self, y: &Full<T>, wheel: WheelMotion<T>, loads: &LoadValues<T>, clutch: &Clutch, value: impl Fn(T) -> f64) -> Outputs {
        let (angle, speed, s, s_dot) = (y[slot::WHEEL_ANGLE], y[slot::WHEEL_SPEED], y[slot::RACK_POSITION], y[slot::RACK_VELOCITY]);
        let column_angle = if self.assist.is_some() { y[slot::COLUMN_ANGLE] } else { angle };
        let kin = match self.by_wire {
            None => self.cardan.kinematics(column_angle),
            Some(_) => self.joints_shown(y, column_angle, clutch),
        };
        let linkage = self.linkage.kinematics(s);
        let torques = self.torques_at(y, &kin, wheel, loads, clutch);
        let linkage_ratio = linkage.ratio();
        let local_radius = self.gear.local_radius(s);
        let Torques {
            gear_torque,
            torsion_bar_torque,
            assist_torque,
            motor_torque,
            sensor_torque,
            column_friction,
            rack_friction,
            gear_friction,
            steering_wheel_torque,
            by_wire,
        } = torques;
        let (motor_angle, motor_speed) = self.rotor_of(y, &kin);
        let motor_current = self.motor.map_or(T::from(0.0), |m| m.current(motor_torque));
        let zero = T::from(0.0);
        let [wheel_angle_command, rack_position_command, force_estimate, feel_torque, rack_motor_torque] = by_wire.unwrap_or([zero; 5]);
        let (rack_motor_angle, rack_motor_speed) = self.rack_rotor_of(y);
        let rack_motor_current = self.by_wire().map_or(zero, |sbw| sbw.rack_motor.current(rack_motor_torque));
        let (tracking_error, by_wire_ratio) = match self.by_wire {
            Some(_) if !clutch.closed => {
                let mean = linkage.mean_angle();
                // 0 on centre, and so is its derivative there (a dual zero value with a
                // nonzero derivative would divide by zero).
                let ratio = if mean.re() == 0.0 { zero } else { angle / mean };
                (rack_position_command - s, ratio)
            }
            _ => (zero, zero),
        };
        Outputs {
            road_wheel_angle_command: value(wheel_angle_command),
            rack_position_command: value(rack_position_command),
            rack_force_estimate: value(force_estimate),
            by_wire_ratio: value(by_wire_ratio),
            tracking_error: value(tracking_error),
            rack_motor_angle: value(rack_motor_angle),
            rack_motor_speed: value(rack_motor_speed),
            rack_motor_torque: value(rack_motor_torque),
            rack_motor_current: value(rack_motor_current),
            feel_torque: value(feel_torque),
            clutch_offset: if clutch.closed && self.by_wire.is_some() { clutch.offset } else { 0.0 },
            wheel_angle_left: value(linkage.left.angle),
            wheel_angle_right: value(linkage.right.angle),
            wheel_angle_mean: value(linkage.mean_angle()),
            steering_wheel_angle: value(angle),
            steering_wheel_speed: value(speed),
            steering_wheel_torque: value(steering_wheel_torque),
            intermediate_angle: value(kin.intermediate_angle),
            output_angle: value(kin.output_angle),
            pinion_angle: value(self.gear.pinion_angle(s)),
            pinion_torque: value(gear_torque),
            rack_position: value(s),
            rack_velocity: value(s_dot),
            rack_force: value(linkage.rack_force(loads.left, loads.right)),
            stop_force: value(self.stop_force(s, s_dot)),
            shaft_ratio: value(kin.ratio),
            linkage_ratio: value(linkage_ratio),
            // i = d theta_sw / d delta_m = 1 / (i_u (ds / d theta_p) d delta_m / ds)
            overall_ratio: value(T::from(1.0) / (kin.ratio * local_radius * linkage_ratio)),
            gear_ratio: value(local_radius),
            torsion_bar_torque: value(torsion_bar_torque),
            assist_torque: value(assist_torque),
            column_angle: value(column_angle),
            column_friction_torque: value(column_friction),
            rack_friction_force: value(rack_friction),
            energy: value(self.energy_at(y, &kin, &linkage, motor_torque, rack_motor_torque)),
            motor_angle: value(motor_angle),
            motor_speed: value(motor_speed),
            motor_torque: value(motor_torque),
            motor_current: value(motor_current),
            sensor_torque: value(sensor_torque),
            gear_friction_torque: value(gear_friction),
        }
    }

    /// The torques and forces [`Self::outputs_of`] reports, from the full equations (the gear
    /// alone for the manual system without friction).
    fn torques_at<T: Real>(&self, y: &Full<T>, kin: &CardanKinematics<T>, wheel: WheelMotion<T>, loads: &LoadValues<T>, clutch: &Clutch) -> Torques<T> {
        let zero = T::from(0.0);
        let speed = y[slot::WHEEL_SPEED];
        let (s, s_dot) = (y[slot::RACK_POSITION], y[slot::RACK_VELOCITY]);
        let mut by_wire = None;
        let (gear_torque, torsion_bar_torque, assist_torque, motor_torque, sensor_torque, column_friction, rack_friction, gear_friction) = if self.is_plain() {
            let gear_torque = self.gear.torque(kin.output_angle, kin.ratio * speed, s, s_dot);
            (gear_torque, kin.ratio * gear_torque, zero, zero, zero, zero, zero, zero)
        } else {
            let b = self.balance(y, kin, &self.rack_terms(s), &Bristles::of(y), &self.actions(wheel, loads, clutch));
            by_wire = b.by_wire.map(|w| [w.wheel_angle_command, w.rack_position_command, w.force_estimate, w.feel_torque, w.rack_motor_torque]);
            (b.gear_torque, b.torsion_bar_torque, b.assist_torque, b.motor_torque, b.sensor_torque, b.column_friction, b.rack_friction, b.gear_friction)
        };
        let p = &self.parameters;
        let steering_wheel_torque = match wheel {
            // T_sw = J_sw alpha_sw + c_sw omega_sw + (i_u T_g + T_fc without assist, T_tb with)
            WheelMotion::Prescribed { acceleration } => {
                let column = if self.assist.is_some() { torsion_bar_torque } else { torsion_bar_torque + column_friction };
                acceleration * p.steering_wheel_inertia + speed * p.steering_wheel_damping + column
            }
            WheelMotion::Driven { torque } => torque,
        };
        Torques {
            gear_torque,
            torsion_bar_torque,
            assist_torque,
            motor_torque,
            sensor_torque,
            column_friction,
            rack_friction,
            gear_friction,
            steering_wheel_torque,
            by_wire,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dynamics::testing::{system_with, variable_ratio};

    #[test]
    fn on_centre_overall_ratio_matches_design() {
        let system = system_with(|_| {});
        let out = system.outputs(&State::default(), Drive::Angle { angle: 0.0, speed: 0.0, acceleration: 0.0 }, &Loads::default());
        assert!((out.overall_ratio - 14.9).abs() < 0.15, "overall ratio {}", out.overall_ratio);
    }

    #[test]
    fn the_overall_ratio_is_the_derivative_of_steering_wheel_over_mean_wheel_angle() {
        let system = system_with(variable_ratio);
        let mean = |angle: f64| {
            let state = system.rest_state(angle, &Loads::default()).unwrap();
            system.outputs(&state, Drive::Angle { angle, speed: 0.0, acceleration: 0.0 }, &Loads::default()).wheel_angle_mean
        };
        for angle in [0.5, 2.9, 4.0, 6.0, -5.0] {
            let state = system.rest_state(angle, &Loads::default()).unwrap();
            let out = system.outputs(&state, Drive::Angle { angle, speed: 0.0, acceleration: 0.0 }, &Loads::default());
            let h = 1e-4;
            let numeric = 2.0 * h / (mean(angle + h) - mean(angle - h));
            assert!((numeric - out.overall_ratio).abs() < 1e-6 * numeric, "at {angle} rad: {numeric} vs {}", out.overall_ratio);
            assert!((out.gear_ratio - 1.0 / system.gear().ratio(state.rack_position)).abs() < 1e-15);
        }
    }
}
