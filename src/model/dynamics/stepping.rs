//! Stepping over a communication step ([`SteeringSystem::step`]): equal internal steps of
//! RK4, on the manual system's own small state when it has no friction (the rack alone in
//! angle input, four states in torque input) and on the full state of nine otherwise, with
//! the friction bristles anchored at each substep's start.

use nalgebra::{Vector2, Vector4};

use crate::model::assist::{AssistLocation, AtSpeed};
use crate::model::cardan::CardanKinematics;
use crate::model::integrator::{rk4_step, rk4_step_leading, substeps};
use crate::model::scalar::Real;
use crate::model::states::{slot, Anchors, Clutch, CONTINUOUS_STATES};

use super::by_wire_parts::ByWireAtSpeed;
use super::column::{Actions, Bristles};
use super::inputs::{Drive, Loads};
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
    /// The assist's speed factors, and steer-by-wire's, which hold over the step too.
    speed: AtSpeed,
    by_wire_speed: Option<ByWireAtSpeed<f64>>,
}

impl Anchors {
    /// The bristle deflections at the full state `y` with the column (the friction's body)
    /// at `theta_c` and the motor gear at `gear_angle`: the exact map of the displacement
    /// since the anchor.
    #[inline(always)]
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

impl Anchors {
    /// The bristle deflections at the anchors themselves ([`Self::at`] where nothing has
    /// moved since; steer-by-wire's are zero without it, as `at` gives them).
    #[inline]
    fn bristles(&self, system: &SteeringSystem) -> Bristles<f64> {
        let (rack_gear, feel) = if system.by_wire().is_some() { (self.rack_gear_bristle, self.feel_bristle) } else { (0.0, 0.0) };
        Bristles { column: self.column_bristle, rack: self.rack_bristle, gear: self.gear_bristle, rack_gear, feel }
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
        SubstepAnchors { friction, speed: system.speed_factors(loads.vehicle_speed), by_wire_speed: system.by_wire_speed_factors(loads.vehicle_speed) }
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
            let finite = next.flush_tiny_and_check();
            (next, finite)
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
        // With the column cut nothing reads the joints (the hand-wheel motor turns the lower
        // column, the rack the pinion): no lookup.
        let no_joints = CardanKinematics { intermediate_angle: 0.0, output_angle: 0.0, ratio: 0.0 };
        // Steer-by-wire's command at the stage before, for the next (by_wire_command.rs).
        let mut last_command = None;
        // Without a rate in the inputs what acts holds over each substep: taken at its start.
        let held = !drive.has_rate() && !moments.have_rates();
        for k in 0..n {
            let t0 = k as f64 * h;
            let bristles = SubstepAnchors::of(self, &y, &self.driven_shaft_joints(y[column] - offset), moments, &clutch);
            let mut at_start = self.actions_at(drive, moments, &bristles, &clutch, t0);
            let mut rates = |tau, y: &Full<f64>| {
                let kin = if cut { no_joints } else { self.shaft_at(y[column] - offset) };
                let mut at_stage;
                let actions = if held {
                    &mut at_start
                } else {
                    at_stage = self.actions_at(drive, moments, &bristles, &clutch, t0 + tau);
                    &mut at_stage
                };
                // Steer-by-wire with the column cut: the stage's rack command on the tables.
                if cut {
                    let law = actions.by_wire_speed.as_ref().map(|at| at.law).expect("steer-by-wire's factors");
                    actions.command = Some(self.stepping_command(y[slot::WHEEL_ANGLE], &actions.loads, &law, &clutch, y[slot::RACK_POSITION], &mut last_command));
                }
                // At the substep's start the state is the anchors' own: the deflections are theirs.
                let deflected = if tau == 0.0 {
                    bristles.friction.bristles(self)
                } else {
                    bristles.friction.at(self, y, y[column], self.gear_angle(y, &kin))
                };
                self.balance(y, &kin, &self.rack_terms_at(y[slot::RACK_POSITION]), &deflected, actions).rates
            };
            // The bristles are anchored, not integrated; the mechanical system has no
            // steer-by-wire states.
            if self.by_wire.is_some() {
                rk4_step_leading::<CONTINUOUS_STATES, { slot::FULL }>(&mut y, h, &mut rates);
            } else {
                rk4_step_leading::<{ slot::RACK_MOTOR_ANGLE }, { slot::FULL }>(&mut y, h, &mut rates);
            }
            // The bristles where the substep ends (the column's is the steering wheel's
            // without assist).
            let kin = self.driven_shaft_joints(y[column] - offset);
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

    /// What acts `t` seconds into the step under `drive` and `loads` (steer-by-wire's rack
    /// command aside: None), with the speed factors of the substep's start (`at_start`'s)
    /// unless the vehicle speed has a rate.
    #[inline(always)]
    fn actions_at(&self, drive: Drive, loads: &Loads, at_start: &SubstepAnchors, clutch: &Clutch, t: f64) -> Actions<f64> {
        let (driver, path_acceleration) = match drive {
            Drive::Angle { acceleration, .. } => (None, acceleration),
            Drive::Torque { torque, rate } => (Some(torque + rate * t), 0.0),
        };
        let values = loads.values_at(t);
        let (speed, by_wire_speed) = if loads.vehicle_speed_rate == 0.0 {
            (at_start.speed, at_start.by_wire_speed)
        } else {
            (self.speed_factors(values.vehicle_speed), self.by_wire_speed_factors(values.vehicle_speed))
        };
        Actions {
            driver,
            path_acceleration,
            moments: (values.left, values.right),
            external: values.external,
            speed,
            by_wire_speed,
            loads: values,
            clutch: *clutch,
            command: None,
        }
    }

    /// The Cardan joints' kinematics at lower-column angle `theta_c` where the driven shaft
    /// needs them (pinion assist: the output shaft), zeros elsewhere: what the gear's angle
    /// and a rigid rotor read of the joints outside the equations, which then cost no
    /// lookup (two a substep with the assist at the column or the rack).
    #[inline]
    fn driven_shaft_joints(&self, column_angle: f64) -> CardanKinematics {
        match self.assist.as_ref().map(|law| law.location) {
            Some(AssistLocation::Pinion) => self.shaft_at(column_angle),
            _ => CardanKinematics { intermediate_angle: 0.0, output_angle: 0.0, ratio: 0.0 },
        }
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
        if self.motor.is_none_or(|m| m.gear.is_rigid()) {
            let kin = self.driven_shaft_joints(y[slot::COLUMN_ANGLE] - self.joint_offset(clutch));
            (y[slot::MOTOR_ANGLE], y[slot::MOTOR_SPEED]) = self.rotor_of(y, &kin);
        }
        if self.motor.is_none() {
            y[slot::GEAR_BRISTLE] = 0.0;
        }
        match &self.by_wire {
            Some(sbw) => {
                if sbw.rack_motor.gear.is_rigid() {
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

/// The one list of the featured instance, the benches' and the tests' (its unit test below).
#[cfg(test)]
#[path = "../../../tests/common/featured.rs"]
#[allow(dead_code)]
mod featured_list;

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

    /// The benches' swept sine (benches/do_step.rs: 25 deg, 0.2 Hz rising by 0.18 Hz/s) in
    /// angle input at 1 ms for 10 s from rest, with `loads`: the state after every step.
    fn swept_sine(system: &SteeringSystem, loads: &Loads) -> Vec<State> {
        let h = 1e-3;
        let mut state = system.rest_state(0.0, loads).unwrap();
        (0..10_000)
            .map(|k| {
                let t = k as f64 * h;
                let phase = std::f64::consts::TAU * (0.2 * t + 0.09 * t * t);
                let amplitude = 25f64.to_radians();
                let rate = amplitude * phase.cos() * std::f64::consts::TAU * (0.2 + 0.18 * t);
                state = system.step(&state, Drive::Angle { angle: amplitude * phase.sin(), speed: rate, acceleration: 0.0 }, loads, h).unwrap();
                state
            })
            .collect()
    }

    /// The mechanical system's entries of the full state vector (the states the digest and
    /// the featured seconds were recorded with, before steer-by-wire's were added).
    const MECHANICAL: [usize; 13] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, slot::COLUMN_BRISTLE, slot::RACK_BRISTLE, slot::GEAR_BRISTLE];

    /// The mechanical entries of each state, in the order of [`MECHANICAL`].
    fn entries(states: &[State]) -> Vec<[f64; 13]> {
        states.iter().map(|s| { let y = s.to_vector(); MECHANICAL.map(|i| y[i]) }).collect()
    }

    /// The featured instance of the benches (tests/common/featured.rs: column assist with
    /// the column-EPS preset's boost map at 80 km/h, frictions, a variable-ratio rack, the
    /// whole actuator), tabulated as the FMU steps it.
    fn featured() -> (SteeringSystem, Loads) {
        let mut p = Parameters::default();
        let (_, assist_type, map_file) = super::featured_list::FEATURED_LOCATIONS[0];
        p.assist_type = f64::from(assist_type);
        let mut speed = None;
        for (name, value) in super::featured_list::FEATURED_REALS {
            match crate::model::ParameterId::ALL.iter().find(|id| id.name() == name) {
                Some(&id) => *p.field_mut(id) = value,
                None => {
                    assert_eq!(name, "vehicle.speed", "a parameter");
                    speed = Some(value);
                }
            }
        }
        let text = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(map_file)).unwrap();
        let map = std::sync::Arc::new(crate::model::BoostMap::parse(&text).unwrap());
        let system = SteeringSystem::build_with_map(&p, Some(map)).unwrap().tabulated();
        (system, Loads { vehicle_speed: speed.expect("the featured speed"), ..Loads::default() })
    }

    /// What the stepping's cost may not change (issue 16): over the benches' swept sine the
    /// manual default steps bit for bit as it did (a digest of every entry of every step's
    /// state), the featured instance within 1e-12 of each entry's largest magnitude over
    /// the run, at every second, of the states recorded before its cost was cut. With
    /// STEERING_PRINT_REFERENCE set it prints both, to record them anew after a change of
    /// the physics.
    #[test]
    // Recorded on x86_64 Linux (its libm's sin and cos enter the kinematics).
    #[cfg_attr(not(all(target_os = "linux", target_arch = "x86_64")), ignore)]
    fn the_benches_runs_step_as_recorded() {
        let manual = SteeringSystem::build(&Parameters::default()).unwrap().tabulated();
        let digest = entries(&swept_sine(&manual, &Loads::default()))
            .iter()
            .flatten()
            .fold(0xcbf2_9ce4_8422_2325u64, |hash, x| (hash ^ x.to_bits()).wrapping_mul(0x0100_0000_01b3));
        let (system, loads) = featured();
        assert_eq!(system.max_internal_step(), 1e-3, "one internal step per communication step");
        let run = entries(&swept_sine(&system, &loads));
        let seconds: Vec<[f64; 13]> = run.iter().skip(999).step_by(1000).copied().collect();
        if std::env::var_os("STEERING_PRINT_REFERENCE").is_some() {
            println!("const MANUAL_DIGEST: u64 = {digest:#018x};");
            println!("const FEATURED_SECONDS: [[f64; 13]; 10] = {seconds:?};");
        }
        assert_eq!(digest, MANUAL_DIGEST, "the manual default's states changed");
        for i in 0..MECHANICAL.len() {
            let scale = run.iter().map(|x| x[i].abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
            for (k, (now, then)) in seconds.iter().zip(&FEATURED_SECONDS).enumerate() {
                let error = (now[i] - then[i]).abs() / scale;
                assert!(error <= 1e-12, "featured, entry {i} at {} s: {:e} vs {:e} (relative {error:e})", k + 1, now[i], then[i]);
            }
        }
    }

    /// The manual digest recorded at the commit before issue 16's work (and again from main's
    /// stepping: the same); the featured seconds recorded again when the featured list put the
    /// torsion bar's stop and the variable ratio within the manoeuvre's reach.
    const MANUAL_DIGEST: u64 = 0xefbd6b375a476661;
    const FEATURED_SECONDS: [[f64; 13]; 10] = [
        [0.4226253963607681, -0.25655203552485073, 0.41874294636083864, -0.1602811749191657, 0.003747698662386327, -0.0006687555715531974, -0.4489719415571072, 9.24073073259468, -3.5285061537492317, 0.46962655920005664, -0.00024999999800609355, 0.0001045500227776113, -0.0009880936618805688],
        [-0.43547402066036534, 0.09098021881415583, -0.4263238005964034, 0.030358352068882936, -0.0035716077743513886, 0.00017797024280174302, -0.31587363790241296, -9.409656404309224, 1.0102987904655258, -1.0654800592794003, -5.26441538349074e-5, -0.0001238392064505805, -0.0007552321783050311],
        [0.23380129141628514, -1.7074443314140106, 0.2561218118565918, -1.7383446936884128, 0.0025651444753902845, -0.016258398900724547, -4.953982129106028, 5.607033613504459, -38.25430436776944, -2.573870606229374, -0.00025, -0.00012499046281367623, -0.001],
        [0.4354785662210644, 0.17288536085535372, 0.43070012937229935, 0.2811967590988765, 0.0038336777278190287, 0.002810316635145695, -0.5155092833508735, 9.510823238463477, 6.262047738892037, 0.5771394321572821, 0.00025, 0.00012499999999999992, 0.001],
        [0.43634273101780574, 0.020837826582539812, 0.43744869038742923, 0.2232256061560507, 0.003898275091403696, 0.0023271027333591062, -1.1212405490070945, 9.662630699955946, 5.053385664028335, -0.07734211701317717, 0.00025, 0.00012499999999999995, 0.001],
        [0.16063013045316532, -3.2518133889377343, 0.1986370083055759, -3.417547835982362, 0.002050425584407953, -0.031772666622087775, -9.425548500825451, 4.394321394709325, -75.22985029522528, -4.4050465497409785, -0.00025, -0.00012499995662555691, -0.001],
        [-0.4057087221591627, 1.4391054842044344, -0.4358338033776965, 1.1703779484629773, -0.0037413276189729467, 0.004117849007929831, 8.387718100520246, -9.629696289215136, 26.008951722280877, 3.3953192216042245, 0.00025, -5.227729685408877e-5, 0.0009999999910396402],
        [0.3362179287559631, -2.82979760483516, 0.38292884110792147, -2.5469169215727216, 0.003753689369803699, -0.019554453562419964, -13.376548155081917, 8.451941479733481, -56.265838332037234, -5.297729751677676, -0.00025, -0.00011385478198722866, -0.001],
        [0.23381343609323688, 4.242762945056771, 0.21020527492185653, 4.682151005637765, 0.0017081158375202234, 0.04439162035091996, 3.15310247537159, 4.615661832687264, 105.39029002010831, 2.824035581227619, 0.00025, 0.00012499999999999998, 0.001],
        [-5.35296637515191e-7, 5.482187230265659, -0.04836340617748828, 5.670648945443204, -0.0006847626127336268, 0.05104485535472784, 11.885245135192049, -1.0949401694506953, 124.81608833997477, 5.599806362480709, 0.00025, 0.00012499999999943874, 0.001],
    ];
}
