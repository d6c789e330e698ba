//! Stepping over a communication step ([`SteeringSystem::step`]): equal internal steps of
//! RK4, on the manual system's own small state when it has no friction (the rack alone in
//! angle input, four states in torque input) and on the full state of nine otherwise, with
//! the friction bristles anchored at each substep's start.

use nalgebra::{Vector2, Vector4};

use crate::model::assist::AtSpeed;
use crate::model::cardan::CardanKinematics;
use crate::model::integrator::{rk4_step, substeps};
use crate::model::motor::MotorGear;
use crate::model::scalar::Real;
use crate::model::states::{slot, Anchors, Clutch};

use super::column::{Actions, Bristles};
use super::inputs::{Drive, LoadValues, Loads};
use super::state::{Full, State};
use super::system::SteeringSystem;

/// The most internal steps one communication step may take; a longer communication step
/// is refused rather than left to run for minutes.
pub const MAX_SUBSTEPS: usize = 10_000_000;

/// Why a step was not taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepError {
    /// The state would have become NaN or infinite (the linkage driven past its toggle,
    /// or inputs far outside any physical range).
    NonFinite,
    /// The communication step needs more than MAX_SUBSTEPS internal steps.
    TooLong { substeps: f64 },
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepError::NonFinite => f.write_str("the rack would leave the linkage's reach (the wheel angles would not exist)"),
            StepError::TooLong { substeps } => write!(
                f,
                "the step would take {substeps:.3e} internal steps (at most {MAX_SUBSTEPS}); use shorter communication steps"
            ),
        }
    }
}

/// What holds over a substep, taken at its start: the friction bristles with the column
/// angle and rack position there (within the substep each deflection is the exact map of
/// the displacement since, `Friction::deflect`, not an integrated state, so the bristles'
/// fast relaxation in sliding never limits the step), and the assist's speed factors.
#[derive(Clone, Copy)]
struct SubstepAnchors {
    friction: Anchors,
    /// The assist's speed factors, which hold over the step too.
    speed: AtSpeed,
}

impl Anchors {
    /// The bristle deflections at the full state `y` with the column (the friction's body)
    /// at `theta_c` and the motor gear at `gear_angle`: the exact map of the displacement
    /// since the anchor.
    #[inline]
    pub(in crate::model) fn at<T: Real>(&self, system: &SteeringSystem, y: &Full<T>, theta_c: T, gear_angle: T) -> Bristles<T> {
        let s = y[slot::RACK_POSITION];
        let bristles = Bristles {
            column: system.column_friction.deflect(T::from(self.column_bristle), theta_c - self.column_angle),
            rack: system.rack_friction.deflect(T::from(self.rack_bristle), s - self.rack_position),
            gear: system.gear_friction.deflect(T::from(self.gear_bristle), gear_angle - self.gear_angle),
            rack_gear: T::from(0.0),
            feel: T::from(0.0),
        };
        match system.by_wire() {
            None => bristles,
            Some(sbw) => Bristles {
                rack_gear: sbw.rack_gear_friction.deflect(T::from(self.rack_gear_bristle), system.rack_gear_angle(y) - self.rack_gear_angle),
                // The feel's friction acts only while the column is cut; clutched it holds.
                feel: if self.clutch.closed {
                    T::from(self.feel_bristle)
                } else {
                    sbw.feel.friction().deflect(T::from(self.feel_bristle), y[slot::COLUMN_ANGLE] - self.feel_angle)
                },
                ..bristles
            },
        }
    }
}

impl SubstepAnchors {
    /// The anchors of the state `y` (full state vector) with the joints at `kin`.
    fn of(system: &SteeringSystem, y: &Full<f64>, kin: &CardanKinematics, loads: &Loads, clutch: &Clutch) -> Self {
        let column_angle = if system.assist.is_some() { y[slot::COLUMN_ANGLE] } else { y[slot::WHEEL_ANGLE] };
        let friction = Anchors {
            column_angle,
            column_bristle: y[slot::COLUMN_BRISTLE],
            rack_position: y[slot::RACK_POSITION],
            rack_bristle: y[slot::RACK_BRISTLE],
            gear_angle: system.gear_angle(y, kin),
            gear_bristle: y[slot::GEAR_BRISTLE],
            rack_gear_angle: system.rack_gear_angle(y),
            rack_gear_bristle: y[slot::RACK_GEAR_BRISTLE],
            feel_angle: y[slot::COLUMN_ANGLE],
            feel_bristle: y[slot::FEEL_BRISTLE],
            clutch: *clutch,
        };
        SubstepAnchors { friction, speed: system.speed_factors(loads.vehicle_speed) }
    }
}

impl SteeringSystem {
    /// Advances `state` by `dt` under `drive` and constant kingpin `moments`. On failure the
    /// caller keeps its old state.
    pub fn step(&self, state: &State, drive: Drive, moments: &Loads, dt: f64) -> Result<State, StepError> {
        let needed = dt / self.max_internal_step;
        if !(needed <= MAX_SUBSTEPS as f64) {
            return Err(StepError::TooLong { substeps: needed });
        }
        self.step_with_substeps(state, drive, moments, dt, substeps(dt, self.max_internal_step))
    }

    /// [`Self::step`] in exactly `n` equal internal steps (for convergence studies).
    pub fn step_with_substeps(
        &self,
        state: &State,
        drive: Drive,
        moments: &Loads,
        dt: f64,
        n: usize,
    ) -> Result<State, StepError> {
        let n = n.max(1);
        let (next, finite) = if self.is_plain() {
            // The manual system moves the steering wheel and the rack alone (the column is
            // the wheel; the rest stays at rest): only those need the flush and the check.
            let mut next = self.plain_step(state, drive, moments, dt, n);
            next.flush_tiny_mechanics();
            (next, next.mechanics_are_finite())
        } else {
            let mut next = self.full_step(state, drive, moments, dt, n);
            next.flush_tiny();
            (next, next.is_finite())
        };
        if finite && self.linkage.closes_at(next.rack_position) {
            Ok(next)
        } else {
            Err(StepError::NonFinite)
        }
    }

    /// The manual system without friction on its own small state.
    fn plain_step(&self, state: &State, drive: Drive, moments: &Loads, dt: f64, n: usize) -> State {
        let h = dt / n as f64;
        let (angle, speed, rack_position, rack_velocity) = match drive {
            Drive::Angle { angle, speed, acceleration } => {
                let mut y = Vector2::new(state.rack_position, state.rack_velocity);
                // The output shaft follows the prescribed wheel: (angle, speed) at time t,
                // evaluated in full at each substep's start and by series near it.
                let path = |t: f64| angle + speed * t + 0.5 * acceleration * t * t;
                let shaft = |t: f64| {
                    let kin = self.shaft_at(path(t));
                    (kin.output_angle, kin.ratio * (speed + acceleration * t))
                };
                for k in 0..n {
                    let t0 = k as f64 * h;
                    // RK4 samples the start, the middle twice and the end of the step.
                    let (start, middle, end) = (shaft(t0), shaft(t0 + 0.5 * h), shaft(t0 + h));
                    y = rk4_step(&y, h, |tau, y| {
                        let (theta_o, omega_o) = if tau == 0.0 {
                            start
                        } else if tau < h {
                            middle
                        } else {
                            end
                        };
                        let rack = self.rack_balance(&self.rack_terms_at(y[0]), theta_o, omega_o, y[0], y[1], moments.at(t0 + tau), 0.0, 0.0);
                        Vector2::new(y[1], rack.acceleration)
                    });
                }
                (angle + speed * dt + 0.5 * acceleration * dt * dt, speed + acceleration * dt, y[0], y[1])
            }
            Drive::Torque { torque, rate } => {
                let p = &self.parameters;
                let mut y = Vector4::new(state.steering_wheel_angle, state.steering_wheel_speed, state.rack_position, state.rack_velocity);
                for k in 0..n {
                    let t0 = k as f64 * h;
                    y = rk4_step(&y, h, |tau, y| {
                        let t = t0 + tau;
                        let kin = self.shaft_at(y[0]);
                        let rack = self.rack_balance(&self.rack_terms_at(y[2]), kin.output_angle, kin.ratio * y[1], y[2], y[3], moments.at(t), 0.0, 0.0);
                        let wheel_acceleration =
                            (torque + rate * t - p.steering_wheel_damping * y[1] - kin.ratio * rack.gear_torque) * self.inverse_wheel_inertia;
                        Vector4::new(y[1], wheel_acceleration, y[3], rack.acceleration)
                    });
                }
                (y[0], y[1], y[2], y[3])
            }
        };
        State {
            steering_wheel_angle: angle,
            steering_wheel_speed: speed,
            column_angle: angle,
            column_speed: speed,
            rack_position,
            rack_velocity,
            ..State::default()
        }
    }

    /// Assist, torsion bar and friction on the full state.
    fn full_step(&self, state: &State, drive: Drive, moments: &Loads, dt: f64, n: usize) -> State {
        let h = dt / n as f64;
        let mut y = state.to_vector();
        if let Drive::Angle { angle, speed, .. } = drive {
            y[slot::WHEEL_ANGLE] = angle;
            y[slot::WHEEL_SPEED] = speed;
        }
        // Steer-by-wire's clutch changes at the step's start (discrete), and holds over it.
        let clutch = self.clutch_after(&mut y, &state.clutch, moments.clutch, moments);
        let offset = self.joint_offset(&clutch);
        let cut = self.is_cut(&clutch);
        let column = if self.assist.is_some() { slot::COLUMN_ANGLE } else { slot::WHEEL_ANGLE };
        for k in 0..n {
            let t0 = k as f64 * h;
            let bristles = SubstepAnchors::of(self, &y, &self.shaft_at(y[column] - offset), moments, &clutch);
            y = rk4_step(&y, h, |tau, y| {
                let t = t0 + tau;
                let kin = self.shaft_at(y[column] - offset);
                let (driver, path_acceleration) = match drive {
                    Drive::Angle { acceleration, .. } => (None, acceleration),
                    Drive::Torque { torque, rate } => (Some(torque + rate * t), 0.0),
                };
                // The speed factors hold over the substep unless the speed has a rate.
                let speed = if moments.vehicle_speed_rate == 0.0 {
                    bristles.speed
                } else {
                    self.speed_factors(moments.vehicle_speed + moments.vehicle_speed_rate * t)
                };
                let external = moments.external_assist + moments.external_assist_rate * t;
                let moments_now = moments.at(t);
                let loads = LoadValues {
                    left: moments_now.0,
                    right: moments_now.1,
                    vehicle_speed: moments.vehicle_speed + moments.vehicle_speed_rate * t,
                    external,
                    road_wheel_angle_external: moments.road_wheel_angle_external + moments.road_wheel_angle_external_rate * t,
                    feel_torque_external: moments.feel_torque_external + moments.feel_torque_external_rate * t,
                };
                // Steer-by-wire with the column cut: the rack command on the tables.
                let command = if cut { Some(self.stepping_command(y[slot::WHEEL_ANGLE], &loads, &clutch, y[slot::RACK_POSITION])) } else { None };
                let actions = Actions { driver, path_acceleration, moments: moments_now, external, speed, loads, clutch, command };
                let deflected = bristles.friction.at(self, y, y[column], self.gear_angle(y, &kin));
                self.balance(y, &kin, &self.rack_terms_at(y[slot::RACK_POSITION]), &deflected, &actions).rates
            });
            // The bristles where the substep ends (the column's is the steering wheel's
            // without assist).
            let kin = self.shaft_at(y[column] - offset);
            let end = bristles.friction.at(self, &y, y[column], self.gear_angle(&y, &kin));
            (y[slot::COLUMN_BRISTLE], y[slot::RACK_BRISTLE], y[slot::GEAR_BRISTLE]) = (end.column, end.rack, end.gear);
            if self.by_wire.is_some() {
                (y[slot::RACK_GEAR_BRISTLE], y[slot::FEEL_BRISTLE]) = (end.rack_gear, end.feel);
            }
        }
        if let Drive::Angle { angle, speed, acceleration } = drive {
            // The prescribed path exactly, not its integral.
            y[slot::WHEEL_ANGLE] = angle + speed * dt + 0.5 * acceleration * dt * dt;
            y[slot::WHEEL_SPEED] = speed + acceleration * dt;
        }
        self.settle_dependents(&mut y, &clutch);
        State { clutch, ..State::from_vector(&y) }
    }

    /// Sets the entries of the full state that are no states of their own here to what they
    /// are: without assist the column is the steering wheel; without a lag the assist's
    /// torque, without a sensor filter the sensor's, are no states (kept at rest); the rotor
    /// of a rigid gear turns with its shaft (exactly, not its integral).
    pub(in crate::model) fn settle_dependents(&self, y: &mut Full<f64>, clutch: &Clutch) {
        if self.assist.is_none() {
            y[slot::COLUMN_ANGLE] = y[slot::WHEEL_ANGLE];
            y[slot::COLUMN_SPEED] = y[slot::WHEEL_SPEED];
        }
        if self.assist.as_ref().is_none_or(|a| a.time_constant == 0.0) {
            y[slot::ASSIST] = 0.0;
        }
        if self.inverse_sensor_time_constant == 0.0 {
            y[slot::SENSOR] = 0.0;
        }
        if self.motor.is_none_or(|m| m.gear == MotorGear::Rigid) {
            let kin = self.shaft_at(y[slot::COLUMN_ANGLE] - self.joint_offset(clutch));
            (y[slot::MOTOR_ANGLE], y[slot::MOTOR_SPEED]) = self.rotor_of(y, &kin);
        }
        if self.motor.is_none() {
            y[slot::GEAR_BRISTLE] = 0.0;
        }
        match &self.by_wire {
            Some(sbw) => {
                if sbw.rack_motor.gear == MotorGear::Rigid {
                    (y[slot::RACK_MOTOR_ANGLE], y[slot::RACK_MOTOR_SPEED]) = self.rack_rotor_of(y);
                }
            }
            None => {
                for i in [
                    slot::RACK_MOTOR_ANGLE,
                    slot::RACK_MOTOR_SPEED,
                    slot::RACK_LOOP,
                    slot::RACK_REFERENCE_POSITION,
                    slot::RACK_REFERENCE_VELOCITY,
                    slot::RACK_GEAR_BRISTLE,
                    slot::FEEL_BRISTLE,
                ] {
                    y[i] = 0.0;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dynamics::testing::system_with;
    use crate::model::Parameters;

    #[test]
    fn non_finite_state_is_refused() {
        let system = system_with(|_| {});
        let state = State::default();
        let err = system.step(&state, Drive::Torque { torque: f64::NAN, rate: 0.0 }, &Loads::default(), 1e-3);
        assert_eq!(err, Err(StepError::NonFinite));
    }

    #[test]
    fn angle_input_follows_the_prescribed_path() {
        let system = system_with(|_| {});
        let state = system.rest_state(0.0, &Loads::default()).unwrap();
        let next = system
            .step(&state, Drive::Angle { angle: 0.1, speed: 2.0, acceleration: -4.0 }, &Loads::default(), 0.01)
            .unwrap();
        assert!((next.steering_wheel_angle - (0.1 + 0.02 - 0.0002)).abs() < 1e-15);
        assert!((next.steering_wheel_speed - (2.0 - 0.04)).abs() < 1e-15);
    }

    /// Friction at any step: sliding fast at every internal step the FMU may take, the friction
    /// force holds its level without chatter.
    #[test]
    fn sliding_friction_holds_its_level_at_every_step_size() {
        let mut p = Parameters::default();
        p.assist_type = 1.0;
        p.column_friction_torque = 0.5;
        p.rack_friction_force = 250.0;
        let system = SteeringSystem::build(&p).unwrap();
        for h in [1e-4, 1e-3, 1e-2, 0.1] {
            let mut state = State::default();
            let rate = 15.0; // rad/s, a fast steering speed
            let mut levels = Vec::new();
            let mut t = 0.0;
            while t < 0.5 {
                let drive = Drive::Angle { angle: rate * t, speed: rate, acceleration: 0.0 };
                state = system.step(&state, drive, &Loads::default(), h).unwrap_or_else(|e| panic!("h = {h}: {e}"));
                t += h;
                let out = system.outputs(&state, Drive::Angle { angle: rate * t, speed: rate, acceleration: 0.0 }, &Loads::default());
                if t > 0.25 {
                    levels.push((out.column_friction_torque, out.rack_friction_force));
                }
            }
            for (column, rack) in levels {
                assert!((column - 0.5).abs() < 1e-3 && (rack - 250.0).abs() < 0.5, "h = {h}: {column} N.m, {rack} N");
            }
        }
    }
}
