//! Stepping over a communication step ([`SteeringSystem::step`]): equal internal steps of
//! RK4, on the manual system's own small state when it has no friction (the rack alone in
//! angle input, four states in torque input) and on the full state of nine otherwise, with
//! the friction bristles anchored at each substep's start.

use nalgebra::{Vector2, Vector4};

use crate::model::assist::{AssistLocation, AtSpeed};
use crate::model::cardan::CardanKinematics;
use crate::model::integrator::{rk4_step, substeps};
use crate::model::motor::MotorGear;
use crate::model::scalar::Real;
use crate::model::states::{slot, Anchors};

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
    /// The assist's speed factors, which hold over the step too.
    speed: AtSpeed,
}

impl Anchors {
    /// The bristle deflections at column angle `theta_c`, rack position `s` and motor gear
    /// angle `gear_angle`: the exact map of the displacement since the anchor.
    #[inline(always)]
    pub(in crate::model) fn at<T: Real>(&self, system: &SteeringSystem, theta_c: T, s: T, gear_angle: T) -> Bristles<T> {
        Bristles {
            column: system.column_friction.deflect(T::from(self.column_bristle), theta_c - self.column_angle),
            rack: system.rack_friction.deflect(T::from(self.rack_bristle), s - self.rack_position),
            gear: system.gear_friction.deflect(T::from(self.gear_bristle), gear_angle - self.gear_angle),
        }
    }
}

impl Anchors {
    /// The bristle deflections at the anchors themselves ([`Self::at`] where nothing has
    /// moved since).
    #[inline]
    fn bristles(&self) -> Bristles<f64> {
        Bristles { column: self.column_bristle, rack: self.rack_bristle, gear: self.gear_bristle }
    }
}

impl SubstepAnchors {
    /// The anchors of the state `y` (full state vector) with the joints at `kin`.
    fn of(system: &SteeringSystem, y: &Full<f64>, kin: &CardanKinematics, loads: &Loads) -> Self {
        let column_angle = if system.assist.is_some() { y[slot::COLUMN_ANGLE] } else { y[slot::WHEEL_ANGLE] };
        let friction = Anchors {
            column_angle,
            column_bristle: y[slot::COLUMN_BRISTLE],
            rack_position: y[slot::RACK_POSITION],
            rack_bristle: y[slot::RACK_BRISTLE],
            gear_angle: system.gear_angle(y, kin),
            gear_bristle: y[slot::GEAR_BRISTLE],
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
        let column = if self.assist.is_some() { slot::COLUMN_ANGLE } else { slot::WHEEL_ANGLE };
        for k in 0..n {
            let t0 = k as f64 * h;
            let bristles = SubstepAnchors::of(self, &y, &self.driven_shaft_joints(y[column]), moments);
            y = rk4_step(&y, h, |tau, y| {
                let t = t0 + tau;
                let kin = self.shaft_at(y[column]);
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
                let actions = Actions { driver, path_acceleration, moments: moments.at(t), external, speed };
                // At the substep's start the state is the anchors' own: the deflections are theirs.
                let deflected = if tau == 0.0 {
                    bristles.friction.bristles()
                } else {
                    bristles.friction.at(self, y[column], y[slot::RACK_POSITION], self.gear_angle(y, &kin))
                };
                self.balance(y, &kin, &self.rack_terms_at(y[slot::RACK_POSITION]), &deflected, &actions).rates
            });
            // The bristles where the substep ends (the column's is the steering wheel's
            // without assist).
            let kin = self.driven_shaft_joints(y[column]);
            let end = bristles.friction.at(self, y[column], y[slot::RACK_POSITION], self.gear_angle(&y, &kin));
            (y[slot::COLUMN_BRISTLE], y[slot::RACK_BRISTLE], y[slot::GEAR_BRISTLE]) = (end.column, end.rack, end.gear);
        }
        if let Drive::Angle { angle, speed, acceleration } = drive {
            // The prescribed path exactly, not its integral.
            y[slot::WHEEL_ANGLE] = angle + speed * dt + 0.5 * acceleration * dt * dt;
            y[slot::WHEEL_SPEED] = speed + acceleration * dt;
        }
        self.settle_dependents(&mut y);
        State::from_vector(&y)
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
    pub(in crate::model) fn settle_dependents(&self, y: &mut Full<f64>) {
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
            let kin = self.driven_shaft_joints(y[slot::COLUMN_ANGLE]);
            (y[slot::MOTOR_ANGLE], y[slot::MOTOR_SPEED]) = self.rotor_of(y, &kin);
        }
        if self.motor.is_none() {
            y[slot::GEAR_BRISTLE] = 0.0;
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

    /// Every entry of each state, in the order of the full state vector.
    fn entries(states: &[State]) -> Vec<[f64; slot::FULL]> {
        states.iter().map(|s| s.to_vector().into()).collect()
    }

    /// The featured instance of the benches (benches/common/featured.rs: column assist with
    /// the column-EPS preset's boost map at 80 km/h, frictions, a variable-ratio rack, the
    /// whole actuator), tabulated as the FMU steps it.
    fn featured() -> (SteeringSystem, Loads) {
        let mut p = Parameters::default();
        p.assist_type = 1.0;
        for (name, value) in [
            ("column.frictionTorque", 0.5),
            ("rack.frictionForce", 250.0),
            ("assist.activeDamping", 0.3),
            ("assist.activeReturn", 2.0),
            ("gear.pinionRadiusEnd", 0.0065),
            ("vehicle.speed", 80.0 / 3.6),
            ("motor.gearStiffness", 3000.0),
            ("motor.gearLash", 0.002),
            ("motor.gearFriction", 0.2),
            ("motor.gearEfficiency", 0.9),
            ("torqueSensor.timeConstant", 0.002),
            ("assist.torqueDerivativeTime", 0.01),
            ("torsionBar.damping", 0.05),
            ("gear.lash", 0.002),
        ] {
            match crate::model::ParameterId::ALL.iter().find(|id| id.name() == name) {
                Some(&id) => *p.field_mut(id) = value,
                None => assert_eq!(name, "vehicle.speed", "a parameter"),
            }
        }
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/resources/boost/column-eps.csv")).unwrap();
        let map = std::sync::Arc::new(crate::model::BoostMap::parse(&text).unwrap());
        let system = SteeringSystem::build_with_map(&p, Some(map)).unwrap().tabulated();
        (system, Loads { vehicle_speed: 80.0 / 3.6, ..Loads::default() })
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
        let seconds: Vec<[f64; slot::FULL]> = run.iter().skip(999).step_by(1000).copied().collect();
        if std::env::var_os("STEERING_PRINT_REFERENCE").is_some() {
            println!("const MANUAL_DIGEST: u64 = {digest:#018x};");
            println!("const FEATURED_SECONDS: [[f64; slot::FULL]; 10] = {seconds:?};");
        }
        assert_eq!(digest, MANUAL_DIGEST, "the manual default's states changed");
        for i in 0..slot::FULL {
            let scale = run.iter().map(|x| x[i].abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
            for (k, (now, then)) in seconds.iter().zip(&FEATURED_SECONDS).enumerate() {
                let error = (now[i] - then[i]).abs() / scale;
                assert!(error <= 1e-12, "featured, entry {i} at {} s: {:e} vs {:e} (relative {error:e})", k + 1, now[i], then[i]);
            }
        }
    }

    /// Recorded at the commit before issue 16's work (and again from main's stepping: the same).
    const MANUAL_DIGEST: u64 = 0xefbd6b375a476661;
    const FEATURED_SECONDS: [[f64; slot::FULL]; 10] = [
        [0.4226253963607681, -0.25655203552485073, 0.41863369722331767, -0.16096545596369463, 0.003751219927776981, -0.0006696666330437119, -0.43678292819374065, 9.238436979748297, -3.545479083751043, 0.48203647471118455, -0.0002499999981417567, 0.00010452558574836757, -0.000988328855692477],
        [-0.43547402066036534, 0.09098021881415583, -0.4262473323870741, 0.0303509184112987, -0.003573589931155796, 0.00017849660622253966, -0.33183900648222503, -9.408059536660243, 1.0115635082323466, -1.0742687694800017, -5.1763478009086766e-5, -0.00012382748208352343, -0.0007537539414702579],
        [0.23380129141628514, -1.7074443314140106, 0.25615709337482556, -1.7412291794663393, 0.0025657594755895932, -0.016307513293401823, -4.962166885101939, 5.607819026899267, -38.31778256749945, -2.5785804617502777, -0.00025, -0.00012499069385358904, -0.001],
        [0.4354785662210644, 0.17288536085535372, 0.43056769350870355, 0.27956165835809477, 0.0038376086968271187, 0.002831868176064112, -0.49821624213344257, 9.508072896377316, 6.225523962096378, 0.5919909097917953, 0.00025, 0.00012499999999999992, 0.001],
        [0.43634273101780574, 0.020837826582539812, 0.4372422317366782, 0.2221718119362355, 0.0039023566843494127, 0.002352966097351479, -1.100285580487868, 9.658217119399874, 5.029919546535175, -0.0538562777354429, 0.00025, 0.00012499999999999995, 0.001],
        [0.16063013045316532, -3.2518133889377343, 0.19868605720371194, -3.421618058072483, 0.0020509257160572533, -0.031813198245822016, -9.436901794326515, 4.395436308668662, -75.3209801590754, -4.411605165827638, -0.00025, -0.0001249999583322426, -0.001],
        [-0.4057087221591627, 1.4391054842044344, -0.43576789942902294, 1.1692387506040522, -0.00374590620950238, 0.004103326465924277, 8.367081919193737, -9.628318683762144, 25.988538620209262, 3.387500730327072, 0.00025, -5.2441212103637735e-5, 0.0009999999909342278],
        [0.3362179287559631, -2.82979760483516, 0.3829483833131227, -2.540454032589184, 0.0037635898845958114, -0.01963223445156444, -13.390783117945372, 8.452075691028815, -56.13692874656307, -5.298523600571463, -0.00025, -0.00011372271814853542, -0.001],
        [0.23381343609323688, 4.242762945056771, 0.2141811153954191, 4.637734798480943, 0.0017493313579021292, 0.04293559511144692, 1.9747314946746795, 4.7412271234695975, 104.60281370344933, 2.3389187750240916, 0.00025, 0.00012499999999999998, 0.001],
        [-5.35296637515191e-7, 5.482187230265659, -0.052336261262150574, 6.160214618403965, -0.0007272292073627312, 0.05552023784787815, 12.59319955066204, -1.1857176097236906, 135.79744047043621, 6.168479659532623, 0.00025, 0.00012499999999901763, 0.001],
    ];
}
