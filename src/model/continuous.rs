//! The continuous-time form of the equations of motion, for hosts that integrate the model
//! themselves (FMI Model Exchange), with their exact directional derivatives.
//!
//! **States.** A fixed vector of [`CONTINUOUS_STATES`], whatever the parameters:
//! `x = [theta_sw, omega_sw, theta_c, omega_c, s, s_dot, T_a]` (steering-wheel angle and
//! speed, lower-column angle and speed, rack position and velocity, lagged assist torque).
//! Without assist the column is rigid: `der(theta_c) = omega_sw`, `der(omega_c) =
//! der(omega_sw)`, so a column started equal to the wheel stays equal (and the equations
//! read the wheel's). Without an assist lag (no assist, or `assist.timeConstant` = 0)
//! `der(T_a) = 0`: `T_a` stays where it started, 0, and the assist is its demand.
//!
//! **Torque input** ([`Steer::Torque`]) gives exactly the equations Co-Simulation integrates
//! ([`SteeringSystem::step`]): the same friction, assist, end stops and variable ratio, from
//! the same code.
//!
//! **Angle input** ([`Steer::Angle`]). Model Exchange has no input derivatives, but the gear
//! damping, the torsion-bar damping and the steering-wheel torque need the prescribed wheel's
//! speed and acceleration. So the steering wheel follows the angle input `u` through a
//! critically damped second-order filter (the technique of Modelica's
//! `Rotational.Sources.Position` with `exact = false`):
//!
//! ```text
//! der(theta_sw) = omega_sw,   der(omega_sw) = alpha_sw = w^2 (u - theta_sw) - 2 w omega_sw
//! w = 2 pi driver.angleFilterFrequency
//! ```
//!
//! and the rest of the system is driven by the filtered wheel exactly as in Co-Simulation's
//! angle input (the wheel prescribed by `theta_sw`, `omega_sw`, `alpha_sw`); the steering-wheel
//! torque is `J_sw alpha_sw + c_sw omega_sw + (column term)` with the filter's `alpha_sw`. A
//! switch from angle to torque input continues from the states, one from torque to angle input
//! starts the filter from the wheel's states: no jump either way.
//!
//! **Friction.** The bristle deflections are no continuous states (a stiff bristle state would
//! need a tiny step or an implicit solver, and the displacement map needs no event
//! indicators). As in Co-Simulation, where [`super::friction::Friction::deflect`] maps the
//! displacement since an anchor taken at each substep's start, the deflection here is the
//! exact map of the displacement since an anchor: [`Anchors`] holds the deflections with the
//! column angle and rack position where they were taken, the equations use
//! `deflect(anchor_bristle, position - anchor_position)`, and the host re-anchors at each
//! completed integrator step and event ([`SteeringSystem::complete_integrator_step`]). Between
//! anchors the friction is the exact presliding/sliding map of the motion in one direction.
//!
//! **Directional derivatives** ([`SteeringSystem::continuous_directional_derivative`]) are
//! those of the same equations evaluated in dual numbers (forward-mode automatic
//! differentiation, [`super::scalar`]): exact, not finite differences, with the anchors
//! held. At a non-smooth point (a kink of the assist curve, the edge of an end stop, the
//! friction map's switch from sticking to slipping) they are the one-sided derivative along
//! the direction.

use std::f64::consts::TAU;

use super::dynamics::{Bristles, Full, LoadValues, Loads, State, SteeringSystem, WheelMotion};
use super::states::{slot, Anchors, Clutch, ContinuousState, Direction, CONTINUOUS_STATES};
use super::outputs::Outputs;
use super::scalar::{dual, Real};

/// What the driver does, held by the host (no input derivatives in Model Exchange).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Steer {
    /// The steering-wheel angle input `u`, rad: the wheel follows it through the filter.
    Angle(f64),
    /// The driver's torque on the rim, N.m; zero is hands off.
    Torque(f64),
}

/// The driver's input as a scalar of the evaluation.
#[derive(Clone, Copy)]
enum SteerValue<T> {
    Angle(T),
    Torque(T),
}

/// Everything the continuous equations read, in the scalar `T`: the full state (the
/// continuous states with the bristles deflected from their anchors), the driver's input and
/// the loads.
struct Knowns<T> {
    y: Full<T>,
    steer: SteerValue<T>,
    loads: LoadValues<T>,
    /// Steer-by-wire's clutch (discrete, from the anchors).
    clutch: Clutch,
}

impl SteeringSystem {
    /// The continuous state of a Co-Simulation `state`.
    pub fn continuous_state(&self, state: &State) -> ContinuousState {
        let y = state.to_vector();
        std::array::from_fn(|i| y[i])
    }

    /// The friction anchors of `state`: its bristles, anchored at its column angle (the
    /// steering wheel's without assist) and rack position.
    pub fn anchors(&self, state: &State) -> Anchors {
        let y = state.to_vector();
        Anchors {
            column_angle: self.column_of(state).0,
            column_bristle: state.column_bristle,
            rack_position: state.rack_position,
            rack_bristle: state.rack_bristle,
            gear_angle: self.gear_angle(&y, &self.cardan.drive_kinematics(y[slot::COLUMN_ANGLE] - self.joint_offset(&state.clutch))),
            gear_bristle: state.gear_bristle,
            rack_gear_angle: self.rack_gear_angle(&y),
            rack_gear_bristle: state.rack_gear_bristle,
            feel_angle: state.column_angle,
            feel_bristle: state.feel_bristle,
            clutch: state.clutch,
        }
    }

    /// The Co-Simulation `State` at `x` with the bristles deflected from `anchors`: for saved
    /// states and for outputs. Without assist the column is the steering wheel; without a lag
    /// the assist torque is no state (0), as Co-Simulation keeps them.
    pub fn state_at(&self, x: &ContinuousState, anchors: &Anchors) -> State {
        let mut y = self.knowns(x, anchors, Steer::Torque(0.0), &Loads::default(), &Direction::default(), |v, _| v).y;
        self.settle_dependents(&mut y, &anchors.clutch);
        State { clutch: anchors.clutch, ..State::from_vector(&y) }
    }

    /// `der(x)` at `x` under `steer` and `loads` (their rates are not read: a Model Exchange
    /// host holds its inputs), the friction deflected from `anchors`.
    pub fn state_derivatives(&self, x: &ContinuousState, anchors: &Anchors, steer: Steer, loads: &Loads) -> ContinuousState {
        let rates = self.continuous_rates(&self.knowns(x, anchors, steer, loads, &Direction::default(), |v, _| v));
        std::array::from_fn(|i| rates[i])
    }

    /// What the model reports at `x` under `steer` and `loads`; in angle input the steering
    /// wheel is the filtered one (`theta_sw`, `omega_sw` of `x`, `alpha_sw` of the filter).
    pub fn continuous_outputs(&self, x: &ContinuousState, anchors: &Anchors, steer: Steer, loads: &Loads) -> Outputs {
        let knowns = self.knowns(x, anchors, steer, loads, &Direction::default(), |v, _| v);
        self.with_wheel_angles(self.outputs_of(&knowns.y, self.wheel_motion(&knowns), &knowns.loads, &knowns.clutch, |v| v))
    }

    /// The states and anchors after the clutch was asked to be `closed` at `x` under `loads`
    /// (Model Exchange, at an event): steer-by-wire's clutch takes its offset, or re-bases
    /// the law and lets the rack loop take the rack over (its states change), as
    /// [`SteeringSystem::step`] does at a step's start. Nothing changes where the clutch
    /// does not (the mechanical architecture, or the value it already has): the states the
    /// host set are its own, even entries the system would settle otherwise.
    pub fn clutch_switched(&self, x: &ContinuousState, anchors: &Anchors, closed: bool, loads: &Loads) -> (ContinuousState, Anchors) {
        let mut y = self.state_at(x, anchors).to_vector();
        let clutch = self.clutch_after(&mut y, &anchors.clutch, closed, loads);
        if clutch == anchors.clutch {
            return (*x, *anchors);
        }
        let mut next = *x;
        for (i, x) in next.iter_mut().enumerate() {
            *x = y[i];
        }
        (next, Anchors { clutch, ..*anchors })
    }

    /// The anchors after a completed integrator step (or an event) at `x`: the friction
    /// re-anchored at the current column angle and rack position with the deflections there.
    pub fn complete_integrator_step(&self, x: &ContinuousState, anchors: &Anchors) -> Anchors {
        self.anchors(&self.state_at(x, anchors))
    }

    /// The derivatives of [`Self::state_derivatives`] and of [`Self::continuous_outputs`]
    /// along `direction` in the states and inputs, the anchors held. Exact: the same
    /// equations evaluated in dual numbers. Each entry (and each field of the outputs) is the
    /// derivative of that quantity.
    pub fn continuous_directional_derivative(
        &self,
        x: &ContinuousState,
        anchors: &Anchors,
        steer: Steer,
        loads: &Loads,
        direction: &Direction,
    ) -> (ContinuousState, Outputs) {
        let knowns = self.knowns(x, anchors, steer, loads, direction, dual);
        let rates = self.continuous_rates(&knowns);
        let outputs = self.outputs_of(&knowns.y, self.wheel_motion(&knowns), &knowns.loads, &knowns.clutch, |v| v.eps);
        (std::array::from_fn(|i| rates[i].eps), outputs)
    }

    /// The knowns in the scalar `T`, `lift(value, seed)` making each of its value and its seed
    /// in `direction`.
    fn knowns<T: Real>(
        &self,
        x: &ContinuousState,
        anchors: &Anchors,
        steer: Steer,
        loads: &Loads,
        direction: &Direction,
        lift: impl Fn(f64, f64) -> T,
    ) -> Knowns<T> {
        let mut y = Full::<T>::from_element(T::from(0.0));
        for i in 0..CONTINUOUS_STATES {
            y[i] = lift(x[i], direction.state[i]);
        }
        let column = if self.assist.is_some() { y[slot::COLUMN_ANGLE] } else { y[slot::WHEEL_ANGLE] };
        let gear = self.gear_angle(&y, &self.cardan.drive_kinematics(column - self.joint_offset(&anchors.clutch)));
        let bristles = anchors.at(self, &y, column, gear);
        (y[slot::COLUMN_BRISTLE], y[slot::RACK_BRISTLE], y[slot::GEAR_BRISTLE]) = (bristles.column, bristles.rack, bristles.gear);
        (y[slot::RACK_GEAR_BRISTLE], y[slot::FEEL_BRISTLE]) = (bristles.rack_gear, bristles.feel);
        let steer = match steer {
            Steer::Angle(u) => SteerValue::Angle(lift(u, direction.steering_wheel_angle)),
            Steer::Torque(torque) => SteerValue::Torque(lift(torque, direction.steering_wheel_torque)),
        };
        Knowns { y, steer, loads: LoadValues::of(loads, direction, lift), clutch: anchors.clutch }
    }

    /// The steering wheel's acceleration through the angle filter toward the input `u`,
    /// `alpha_sw = w^2 (u - theta_sw) - 2 w omega_sw`, rad/s^2.
    #[inline]
    fn angle_filter<T: Real>(&self, u: T, theta_sw: T, omega_sw: T) -> T {
        let w = TAU * self.parameters.angle_filter_frequency;
        (u - theta_sw) * (w * w) - omega_sw * (2.0 * w)
    }

    /// How the steering wheel moves: through the filter in angle input, driven in torque input.
    fn wheel_motion<T: Real>(&self, knowns: &Knowns<T>) -> WheelMotion<T> {
        match knowns.steer {
            SteerValue::Angle(u) => WheelMotion::Prescribed { acceleration: self.angle_filter(u, knowns.y[slot::WHEEL_ANGLE], knowns.y[slot::WHEEL_SPEED]) },
            SteerValue::Torque(torque) => WheelMotion::Driven { torque },
        }
    }

    /// `d/dt` of the full state at the knowns (its first [`CONTINUOUS_STATES`] entries are
    /// `der(x)`), from the exact Cardan kinematics.
    fn continuous_rates<T: Real>(&self, knowns: &Knowns<T>) -> Full<T> {
        let y = &knowns.y;
        let column = if self.assist.is_some() { y[slot::COLUMN_ANGLE] } else { y[slot::WHEEL_ANGLE] };
        let kin = self.cardan.drive_kinematics(column - self.joint_offset(&knowns.clutch));
        let bristles = Bristles::of(y);
        let actions = self.actions(self.wheel_motion(knowns), &knowns.loads, &knowns.clutch);
        self.balance(y, &kin, &self.rack_terms(y[slot::RACK_POSITION]), &bristles, &actions).rates
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Drive, Parameters};

    /// A tiny linear congruential generator (Knuth's MMIX constants): seeded, deterministic.
    struct Lcg(u64);

    impl Lcg {
        /// A uniform number in `[low, high)`.
        fn uniform(&mut self, low: f64, high: f64) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            low + (high - low) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
        }
    }

    /// An EPS car with the assist law (the column-EPS preset before the presets ran boost
    /// maps), at `assist_type`.
    fn eps_car(p: &mut Parameters, assist_type: f64) {
        p.assist_type = assist_type;
        p.assist_gain = 3.0;
        p.assist_reference_speed = 15.0;
        p.assist_deadband = 0.2;
        p.assist_max_torque = 60.0;
        p.assist_time_constant = 0.005;
        p.assist_active_damping = 0.3;
        p.assist_active_return = 2.0;
        p.torsion_bar_stiffness = 115.0;
        p.torsion_bar_damping = 0.5;
        p.column_inertia = 0.03;
        p.column_damping = 0.05;
        p.column_friction_torque = 0.5;
        p.column_friction_stiffness = 2000.0;
        p.rack_friction_force = 250.0;
        p.rack_friction_stiffness = 2.0e6;
    }

    fn variable_ratio(p: &mut Parameters) {
        p.pinion_radius_end = 0.0065;
        p.variable_ratio_start = 0.02;
        p.variable_ratio_end = 0.05;
    }

    fn system_with(f: impl FnOnce(&mut Parameters)) -> SteeringSystem {
        let mut p = Parameters::default();
        f(&mut p);
        SteeringSystem::build(&p).unwrap()
    }

    /// The cases of the Jacobian test: the manual default, column EPS (lag and friction),
    /// rack EPS with the variable-ratio rack, and manual steering with friction and the
    /// variable ratio.
    fn jacobian_cases() -> Vec<(&'static str, SteeringSystem)> {
        vec![
            ("manual", system_with(|_| {})),
            ("column EPS", system_with(|p| eps_car(p, 1.0))),
            ("rack EPS, variable ratio", system_with(|p| {
                eps_car(p, 3.0);
                p.gear_stiffness = 300.0;
                variable_ratio(p);
            })),
            ("manual, friction, variable ratio", system_with(|p| {
                p.column_friction_torque = 0.5;
                p.rack_friction_force = 250.0;
                variable_ratio(p);
            })),
            // The actuator in full: a rigid pinion motor (its rotor seen through the joints),
            // its gear friction, the sensor's filter and the controller's derivative term,
            // the torsion bar's stop and the gear's lash; and a compliant column motor with
            // lash in its own gear.
            ("pinion EPS, rigid motor, sensor filter, stop, lash", system_with(|p| {
                eps_car(p, 2.0);
                p.motor.gear_friction = 0.2;
                p.motor.gear_efficiency = 0.9;
                p.sensor_time_constant = 0.002;
                p.assist_torque_derivative_time = 0.01;
                p.torsion_bar_max_twist = 0.02;
                p.gear_lash = 0.002;
            })),
            ("column EPS, compliant motor gear with lash", system_with(|p| {
                eps_car(p, 1.0);
                p.motor.gear_stiffness = 3000.0;
                p.motor.gear_lash = 0.003;
                p.motor.gear_friction = 0.2;
                p.motor.gear_efficiency = 0.85;
            })),
            // Steer-by-wire with the column cut: the speed-dependent law, the rack loop, the
            // feel with its friction, the rack motor's gear friction; and with a compliant
            // rack motor gear.
            ("steer-by-wire, speed-dependent law", system_with(|p| {
                p.architecture = 1.0;
                p.ratio_law = 1.0;
                p.rack_motor.gear_friction = 0.2;
                p.rack_motor.gear_efficiency = 0.9;
            })),
            ("steer-by-wire, yaw-rate gain law, compliant rack motor gear", system_with(|p| {
                p.architecture = 1.0;
                p.ratio_law = 2.0;
                p.rack_motor.gear_stiffness = 2e4;
                p.assist_time_constant = 0.005;
            })),
        ]
    }

    /// Every output quantity, in the order of the `outputs!` list.
    fn quantities(o: &Outputs) -> [f64; 41] {
        [
            o.wheel_angle_left, o.wheel_angle_right, o.wheel_angle_mean, o.steering_wheel_angle, o.steering_wheel_speed,
            o.steering_wheel_torque, o.intermediate_angle, o.output_angle, o.pinion_angle, o.pinion_torque, o.rack_position,
            o.rack_velocity, o.rack_force, o.stop_force, o.shaft_ratio, o.linkage_ratio, o.overall_ratio, o.gear_ratio,
            o.torsion_bar_torque, o.assist_torque, o.column_angle, o.column_friction_torque, o.rack_friction_force, o.energy,
            o.motor_angle, o.motor_speed, o.motor_torque, o.motor_current, o.sensor_torque, o.gear_friction_torque,
            o.road_wheel_angle_command, o.rack_position_command, o.rack_force_estimate, o.by_wire_ratio, o.tracking_error,
            o.rack_motor_angle, o.rack_motor_speed, o.rack_motor_torque, o.rack_motor_current, o.feel_torque, o.clutch_offset,
        ]
    }

    /// One evaluation point: state, anchors, driver input and loads.
    #[derive(Clone, Copy)]
    struct Point {
        x: ContinuousState,
        anchors: Anchors,
        steer: Steer,
        loads: Loads,
    }

    /// A random point: steering wheel within +-8.5 rad, the rack near where the wheel puts it
    /// (up to 3 mm off, sometimes into an end stop), anchors within a few bristle deflections;
    /// one in four anchored where it is (as after a completed integrator step) with the
    /// bristles presliding, where the derivative is the elastic one on both sides.
    fn random_point(system: &SteeringSystem, rng: &mut Lcg, angle_input: bool) -> Point {
        let theta = rng.uniform(-8.5, 8.5);
        let column = theta + rng.uniform(-0.05, 0.05);
        let omega = rng.uniform(-10.0, 10.0);
        let s = system.unloaded_rack_position(column) + rng.uniform(-3e-3, 3e-3);
        let column_speed = omega + rng.uniform(-1.0, 1.0);
        // The rotor near where the column puts it (within a few mrad of mesh windup at the
        // shaft), turning near its speed.
        let n = system.motor().map_or(0.0, |m| m.reduction);
        let rotor = n * (column + rng.uniform(-5e-3, 5e-3));
        let rotor_speed = n * (column_speed + rng.uniform(-0.5, 0.5));
        let rack_velocity = rng.uniform(-0.5, 0.5);
        // Steer-by-wire's rack motor's rotor near where the rack puts it, and its loop's integral.
        let scale = system.by_wire().map_or(0.0, |sbw| sbw.rack_rotor_scale);
        let x = [
            theta, omega, column, column_speed, s, rack_velocity, rng.uniform(-20.0, 20.0),
            rotor, rotor_speed, rng.uniform(-10.0, 10.0),
            scale * (s + rng.uniform(-1e-4, 1e-4)), scale * (rack_velocity + rng.uniform(-1e-2, 1e-2)), rng.uniform(-1e-4, 1e-4),
            s + rng.uniform(-2e-3, 2e-3), rack_velocity + rng.uniform(-0.05, 0.05),
        ];
        let here = rng.uniform(0.0, 1.0) < 0.25;
        let (offset, share) = if here { (0.0, 0.6) } else { (1.0, 1.0) };
        let anchors = Anchors {
            column_angle: if system.assist().is_some() { column } else { theta } + offset * rng.uniform(-4e-4, 4e-4),
            column_bristle: share * rng.uniform(-2.5e-4, 2.5e-4),
            rack_position: s + offset * rng.uniform(-2e-4, 2e-4),
            rack_bristle: share * rng.uniform(-1.25e-4, 1.25e-4),
            gear_angle: if n > 0.0 { rotor / n } else { 0.0 } + offset * rng.uniform(-1e-3, 1e-3),
            gear_bristle: share * rng.uniform(-1e-3, 1e-3),
            ..Anchors::default()
        };
        let steer = if angle_input { Steer::Angle(theta + rng.uniform(-0.3, 0.3)) } else { Steer::Torque(rng.uniform(-8.0, 8.0)) };
        let mut loads = Loads::new(rng.uniform(-150.0, 150.0), rng.uniform(-150.0, 150.0));
        loads.vehicle_speed = rng.uniform(0.0, 40.0);
        loads.external_assist = rng.uniform(-5.0, 5.0);
        Point { x, anchors, steer, loads }
    }

    /// The knowns of a point: the states, then the driver's input, the kingpin moments, the
    /// vehicle speed and the external assist. Each with its difference step and its typical
    /// change (which scales the comparison, see `worst_error_at`).
    const KNOWNS: usize = CONTINUOUS_STATES + 5;
    const STEPS: [f64; KNOWNS] = [2e-6, 1e-4, 2e-6, 1e-4, 5e-7, 1e-5, 1e-4, 4e-5, 2e-3, 1e-4, 2e-3, 2e-3, 1e-8, 5e-7, 1e-5, 2e-6, 1e-3, 1e-3, 1e-4, 1e-4];
    const TYPICAL: [f64; KNOWNS] = [1e-2, 1.0, 1e-2, 1.0, 1e-3, 1e-2, 1.0, 0.2, 20.0, 1.0, 2.0, 20.0, 1e-5, 1e-3, 1e-2, 0.1, 10.0, 10.0, 1.0, 1.0];

    /// The direction along known `j`, and the point moved along it by `h`.
    fn along(point: &Point, j: usize, h: f64) -> (Direction, Point) {
        let (mut d, mut p) = (Direction::default(), *point);
        if j < CONTINUOUS_STATES {
            d.state[j] = 1.0;
            p.x[j] += h;
            return (d, p);
        }
        match j - CONTINUOUS_STATES {
            0 => match &mut p.steer {
                Steer::Angle(u) => {
                    d.steering_wheel_angle = 1.0;
                    *u += h;
                }
                Steer::Torque(t) => {
                    d.steering_wheel_torque = 1.0;
                    *t += h;
                }
            },
            1 => (d.moment_left, p.loads.left) = (1.0, p.loads.left + h),
            2 => (d.moment_right, p.loads.right) = (1.0, p.loads.right + h),
            3 => (d.vehicle_speed, p.loads.vehicle_speed) = (1.0, p.loads.vehicle_speed + h),
            _ => (d.external_assist, p.loads.external_assist) = (1.0, p.loads.external_assist + h),
        }
        (d, p)
    }

    /// The derivatives and the outputs at a point, as one vector.
    fn evaluate(system: &SteeringSystem, p: &Point) -> Vec<f64> {
        let mut v = system.state_derivatives(&p.x, &p.anchors, p.steer, &p.loads).to_vec();
        v.extend(quantities(&system.continuous_outputs(&p.x, &p.anchors, p.steer, &p.loads)));
        v
    }

    /// Row `i`'s largest sensitivity to a typical change of any known, from the exact
    /// Jacobian `columns[j][i]`.
    fn row_scales(columns: &[Vec<f64>]) -> Vec<f64> {
        (0..columns[0].len()).map(|i| (0..KNOWNS).map(|j| (columns[j][i] * TYPICAL[j]).abs()).fold(0.0, f64::max)).collect()
    }

    /// The worst relative error of the exact derivatives (`exact` along a direction) of what
    /// `evaluate` gives against central differences at one point, over the columns of the
    /// `knowns` (indices of [`along`]), and how many columns were skipped because a kink
    /// lies in the stencil.
    ///
    /// The differences are the five-point central ones, `(8 (f(x+h) - f(x-h)) - (f(x+2h) -
    /// f(x-2h))) / 12h`, whose truncation error is `h^4 f^(5) / 30`: at the steps of `STEPS`
    /// below 1e-9 relative even where the bristle map curves over its steady deflection.
    /// An entry is compared relative to `max(|fd|, scale)`, with `scale` the larger of
    /// - 1e-3 of the row's largest sensitivity to a typical change of any known, per typical
    ///   change of this one: an entry far below the row's dominant ones is held to 1e-3 of
    ///   them, not to its own size;
    /// - `1e6 eps |f| / h`: the level at which the differences' own rounding of the value `f`
    ///   reaches 1e-6.
    ///
    /// A kink in the stencil (a branch of the friction map, an end stop, the assist curve)
    /// shows as second-order forward and backward differences that disagree by more than
    /// 1e-4 of `max(|fd|, scale)`; for smooth entries they agree to `(h / z_ss)^2`, 5e-5.
    fn worst_error(point: &Point, knowns: std::ops::Range<usize>, exact: impl Fn(&Direction) -> Vec<f64>, evaluate: impl Fn(&Point) -> Vec<f64>) -> (f64, usize) {
        let exact: Vec<Vec<f64>> = (0..KNOWNS).map(|j| exact(&along(point, j, 0.0).0)).collect();
        let scales = row_scales(&exact);
        let centre = evaluate(point);
        let (mut worst, mut skipped) = (0.0f64, 0);
        for j in knowns {
            let h = STEPS[j];
            let at = |k: f64| evaluate(&along(point, j, k * h).1);
            let (m2, m1, p1, p2) = (at(-2.0), at(-1.0), at(1.0), at(2.0));
            let (mut column_worst, mut kink) = (0.0f64, false);
            for i in 0..centre.len() {
                let fd = (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * h);
                let floor = (1e-3 * scales[i] / TYPICAL[j]).max(1e6 * f64::EPSILON * centre[i].abs() / h);
                let reference = fd.abs().max(floor).max(f64::MIN_POSITIVE);
                let forward = (-3.0 * centre[i] + 4.0 * p1[i] - p2[i]) / (2.0 * h);
                let backward = (3.0 * centre[i] - 4.0 * m1[i] + m2[i]) / (2.0 * h);
                kink |= (forward - backward).abs() > 1e-4 * reference;
                column_worst = column_worst.max((exact[j][i] - fd).abs() / reference);
            }
            if kink {
                skipped += 1;
            } else {
                worst = worst.max(column_worst);
            }
        }
        (worst, skipped)
    }

    /// Runs `check` (worst relative error and skipped columns at one point) at 25 random
    /// points per Jacobian case and input mode, over the knowns `knowns`; at
    /// most a tenth of the columns may be skipped.
    fn at_random_points(label: &str, seed: u64, knowns: std::ops::Range<usize>, check: impl Fn(&SteeringSystem, &Point) -> (f64, usize)) {
        let mut rng = Lcg(seed);
        let (points, columns) = (25, knowns.len());
        for (name, system) in jacobian_cases() {
            for angle_input in [false, true] {
                let (mut worst, mut skipped) = (0.0f64, 0);
                for _ in 0..points {
                    let (error, kinks) = check(&system, &random_point(&system, &mut rng, angle_input));
                    worst = worst.max(error);
                    skipped += kinks;
                }
                println!("{label}, {name}, angle input {angle_input}: worst relative error {worst:.2e}, {skipped} of {} columns skipped", points * columns);
                assert!(worst <= 1e-5, "{label}, {name}, angle input {angle_input}: {worst:e}");
                assert!(skipped * 10 <= points * columns, "{label}, {name}: {skipped} columns with a kink in the stencil");
            }
        }
    }

    #[test]
    fn the_exact_jacobian_matches_central_differences() {
        at_random_points("ME derivatives and outputs", 20261215, 0..KNOWNS, |system, point| {
            let exact = |d: &Direction| {
                let (dx, dy) = system.continuous_directional_derivative(&point.x, &point.anchors, point.steer, &point.loads, d);
                dx.iter().copied().chain(quantities(&dy)).collect()
            };
            worst_error(point, 0..KNOWNS, exact, |p| evaluate(system, p))
        });
    }

    /// The Co-Simulation drive of a point's driver input (angle input with a speed and an
    /// acceleration of its own).
    fn drive_of(point: &Point) -> Drive {
        match point.steer {
            Steer::Angle(angle) => Drive::Angle { angle, speed: point.x[1], acceleration: 40.0 },
            Steer::Torque(torque) => Drive::Torque { torque, rate: 0.0 },
        }
    }

    #[test]
    fn the_output_derivatives_at_a_communication_point_match_central_differences() {
        at_random_points("CS outputs", 4711, CONTINUOUS_STATES..KNOWNS, |system, point| {
            let state = system.state_at(&point.x, &point.anchors);
            let exact = |d: &Direction| quantities(&system.output_directional_derivative(&state, drive_of(point), &point.loads, d)).to_vec();
            let outputs = |p: &Point| quantities(&system.outputs(&state, drive_of(p), &p.loads)).to_vec();
            worst_error(point, CONTINUOUS_STATES..KNOWNS, exact, outputs)
        });
    }

    /// `x + k h`.
    fn moved(x: &ContinuousState, k: &ContinuousState, h: f64) -> ContinuousState {
        std::array::from_fn(|i| x[i] + k[i] * h)
    }

    /// One classical Runge-Kutta step of `der(x)` with the anchors held, then re-anchored at
    /// the end as a host does after each completed integrator step.
    fn rk4(system: &SteeringSystem, x: &mut ContinuousState, anchors: &mut Anchors, steer: Steer, loads: &Loads, h: f64) {
        let f = |x: &ContinuousState| system.state_derivatives(x, anchors, steer, loads);
        let k1 = f(x);
        let k2 = f(&moved(x, &k1, 0.5 * h));
        let k3 = f(&moved(x, &k2, 0.5 * h));
        let k4 = f(&moved(x, &k3, h));
        *x = std::array::from_fn(|i| x[i] + (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]) * (h / 6.0));
        *anchors = system.complete_integrator_step(x, anchors);
    }

    /// The Model Exchange integration: `seconds` at the fine step `ME_STEP` from `start`, with
    /// `watch(t, outputs)` every millisecond.
    fn integrate(system: &SteeringSystem, start: &State, steer: Steer, loads: &Loads, seconds: f64, mut watch: impl FnMut(f64, &Outputs)) {
        let (mut x, mut anchors) = (system.continuous_state(start), system.anchors(start));
        let per_millisecond = (1e-3 / ME_STEP).round() as usize;
        for k in 1..=(seconds * 1e3).round() as usize {
            for _ in 0..per_millisecond {
                rk4(system, &mut x, &mut anchors, steer, loads, ME_STEP);
            }
            watch(k as f64 * 1e-3, &system.continuous_outputs(&x, &anchors, steer, loads));
        }
    }

    /// The fine fixed step of the test's own Model Exchange integration, s.
    const ME_STEP: f64 = 1e-6;

    /// The largest difference of the steering-wheel and road-wheel angles, rad.
    fn angle_difference(a: &Outputs, b: &Outputs) -> f64 {
        [(a.steering_wheel_angle, b.steering_wheel_angle), (a.wheel_angle_left, b.wheel_angle_left), (a.wheel_angle_right, b.wheel_angle_right)]
            .iter()
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn in_torque_input_the_continuous_form_integrates_to_what_co_simulation_steps() {
        let (torque, mut loads) = (1.5, Loads::new(-10.0, -8.0));
        loads.vehicle_speed = 5.0;
        for (name, system) in [("manual", system_with(|_| {})), ("column EPS", system_with(|p| eps_car(p, 1.0)))] {
            let rest = system.rest_state(0.0, &loads).unwrap();
            let mut cs = Vec::new();
            let mut state = rest;
            for _ in 0..1000 {
                state = system.step(&state, Drive::Torque { torque, rate: 0.0 }, &loads, 1e-3).unwrap();
                cs.push(system.outputs(&state, Drive::Torque { torque, rate: 0.0 }, &loads));
            }
            let mut worst = 0.0f64;
            integrate(&system, &rest, Steer::Torque(torque), &loads, 1.0, |t, out| {
                worst = worst.max(angle_difference(out, &cs[(t * 1e3).round() as usize - 1]));
            });
            let turned = cs.last().unwrap().steering_wheel_angle;
            println!("{name}: ME vs CS {worst:.2e} rad (the wheel turned {turned:.3} rad)");
            assert!(turned.abs() > 0.1, "{name}: the wheel moves: {turned}");
            assert!(worst < 1e-6, "{name}: {worst:e} rad");
        }
    }

    /// The angle filter's step response from rest, `theta(t) = u (1 - (1 + w t) e^{-w t})`,
    /// with its speed `u w^2 t e^{-w t}` and acceleration `u w^2 (1 - w t) e^{-w t}`.
    fn filtered_step(u: f64, w: f64, t: f64) -> (f64, f64, f64) {
        let decay = (-w * t).exp();
        (u * (1.0 - (1.0 + w * t) * decay), u * w * w * t * decay, u * w * w * (1.0 - w * t) * decay)
    }

    #[test]
    fn in_angle_input_the_steering_wheel_follows_the_critically_damped_filter() {
        let system = system_with(|_| {});
        let (u, w) = (0.5, std::f64::consts::TAU * 200.0);
        let (mut x, mut anchors) = ([0.0; CONTINUOUS_STATES], Anchors::default());
        let mut worst = 0.0f64;
        for k in 1..=20_000 {
            rk4(&system, &mut x, &mut anchors, Steer::Angle(u), &Loads::default(), ME_STEP);
            let (theta, omega, _) = filtered_step(u, w, k as f64 * ME_STEP);
            worst = worst.max((x[0] - theta).abs()).max((x[1] - omega).abs() / w);
        }
        println!("filter step response: {worst:.2e} rad from the closed form");
        assert!(worst < 1e-12, "{worst:e}");
        assert!((x[0] - u).abs() < 1e-9 && x[4] > 0.0, "settled on the input, the rack followed: {x:?}");
    }

    #[test]
    fn in_angle_input_the_continuous_form_follows_co_simulation_fed_the_filtered_path() {
        // A slow filter (10 Hz), so the quadratic path of each 0.1 ms Co-Simulation step
        // follows the filtered path to 1e-8 rad.
        let (u, frequency, h) = (0.5, 10.0, 1e-4);
        let w = std::f64::consts::TAU * frequency;
        let loads = Loads::new(-10.0, -8.0);
        for (name, system) in [
            ("manual", system_with(|p| p.angle_filter_frequency = frequency)),
            ("column EPS", system_with(|p| {
                eps_car(p, 1.0);
                p.angle_filter_frequency = frequency;
                // The filtered step turns the column at up to 12 rad/s, the rotor at 250
                // rad/s: past the default corner speed, where the motor's envelope has a
                // kink that costs a 0.1 ms step its fourth order. Here the comparison is of
                // the smooth equations.
                p.motor.corner_speed = 1000.0;
                p.motor.no_load_speed = 2000.0;
            })),
        ] {
            let mut state = system.rest_state(0.0, &loads).unwrap();
            let mut cs = Vec::new();
            for k in 0..10_000 {
                let (angle, speed, acceleration) = filtered_step(u, w, k as f64 * h);
                state = system.step(&state, Drive::Angle { angle, speed, acceleration }, &loads, h).unwrap();
                if (k + 1) % 10 == 0 {
                    let (angle, speed, acceleration) = filtered_step(u, w, (k + 1) as f64 * h);
                    cs.push(system.outputs(&state, Drive::Angle { angle, speed, acceleration }, &loads));
                }
            }
            let rest = system.rest_state(0.0, &loads).unwrap();
            let mut worst = 0.0f64;
            integrate(&system, &rest, Steer::Angle(u), &loads, 1.0, |t, out| {
                worst = worst.max(angle_difference(out, &cs[(t * 1e3).round() as usize - 1]));
            });
            println!("{name}: ME angle input vs CS on the filtered path {worst:.2e} rad");
            assert!(worst < 1e-6, "{name}: {worst:e} rad");
        }
    }

    #[test]
    fn without_damping_and_inputs_the_continuous_form_conserves_energy() {
        let undamped = |p: &mut Parameters| {
            p.steering_wheel_damping = 0.0;
            p.gear_damping = 0.0;
            p.rack_damping = 0.0;
            p.torsion_bar_damping = 0.0;
            p.column_damping = 0.0;
            p.motor.damping = 0.0;
            // The wind-up below stays clear of the bar's (damped) stop.
            p.torsion_bar_max_twist = 0.3;
        };
        let cases = [
            ("manual", system_with(undamped)),
            ("variable ratio", system_with(|p| {
                undamped(p);
                variable_ratio(p);
            })),
            ("torsion bar, no boost", system_with(|p| {
                undamped(p);
                p.assist_type = 1.0;
                p.assist_gain = 0.0;
            })),
        ];
        for (name, system) in cases {
            // Wound up against a rack in the ratio blend, at rest.
            let rest = system.rest_state(4.0, &Loads::default()).unwrap();
            let start = State { steering_wheel_angle: 4.2, column_angle: rest.column_angle + 0.1, ..rest };
            let (mut x, mut anchors) = (system.continuous_state(&start), system.anchors(&start));
            let e0 = system.energy(&start);
            let mut worst = 0.0f64;
            for _ in 0..100_000 {
                rk4(&system, &mut x, &mut anchors, Steer::Torque(0.0), &Loads::default(), 1e-5);
                worst = worst.max((system.energy(&system.state_at(&x, &anchors)) - e0).abs() / e0);
            }
            println!("{name}: relative energy drift {worst:.2e} over 1 s");
            assert!(worst < 1e-8, "{name}: {worst:e}");
        }
    }

    #[test]
    fn the_continuous_state_and_anchors_give_back_the_state() {
        let mut p = Parameters::default();
        eps_car(&mut p, 2.0);
        p.motor.gear_stiffness = 3000.0;
        p.motor.gear_friction = 0.2;
        p.sensor_time_constant = 0.002;
        let system = SteeringSystem::build(&p).unwrap();
        let state = State {
            steering_wheel_angle: 0.4,
            steering_wheel_speed: -1.0,
            column_angle: 0.38,
            column_speed: -0.9,
            rack_position: 0.01,
            rack_velocity: 0.02,
            assist_torque: 3.0,
            motor_angle: 7.9,
            motor_speed: -19.0,
            sensor_torque: 2.5,
            column_bristle: 1e-4,
            rack_bristle: -5e-5,
            gear_bristle: 2e-4,
            ..State::default()
        };
        let (x, anchors) = (system.continuous_state(&state), system.anchors(&state));
        assert_eq!(x, [0.4, -1.0, 0.38, -0.9, 0.01, 0.02, 3.0, 7.9, -19.0, 2.5, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(system.state_at(&x, &anchors), state);
        assert_eq!(system.complete_integrator_step(&x, &anchors), anchors);
        // Moved on, the bristles deflect by the displacement since the anchors (elastic here).
        let moved = system.state_at(&[0.4, -1.0, 0.38 + 2e-5, -0.9, 0.01 - 1e-5, 0.02, 3.0, 7.9 + 22.0 * 1e-4, -19.0, 2.5, 0.0, 0.0, 0.0, 0.0, 0.0], &anchors);
        assert!((moved.column_bristle - 1.2e-4).abs() < 1e-15 && (moved.rack_bristle + 6e-5).abs() < 1e-15, "{moved:?}");
        assert!((moved.gear_bristle - 3e-4).abs() < 1e-12, "the gear's bristle with the rotor over N: {moved:?}");
        // Without assist the column is the steering wheel, and there is no rotor or sensor.
        let manual = system_with(|_| {});
        let rigid = manual.state_at(&[0.4, -1.0, 9.0, 9.0, 0.01, 0.02, 9.0, 9.0, 9.0, 9.0, 9.0, 9.0, 9.0, 9.0, 9.0], &Anchors::default());
        assert_eq!((rigid.column_angle, rigid.column_speed, rigid.assist_torque), (0.4, -1.0, 0.0));
        assert_eq!((rigid.motor_angle, rigid.motor_speed, rigid.sensor_torque), (0.0, 0.0, 0.0));
    }

    #[test]
    #[ignore = "timing, run with --ignored --nocapture"]
    fn a_directional_derivative_costs_a_few_evaluations() {
        let system = system_with(|p| eps_car(p, 1.0));
        let point = random_point(&system, &mut Lcg(7), false);
        let direction = Direction { state: [1.0; CONTINUOUS_STATES], ..Direction::default() };
        let n = 200_000;
        let time = |f: &dyn Fn() -> f64| {
            let start = std::time::Instant::now();
            let mut sum = 0.0;
            for _ in 0..n {
                sum += std::hint::black_box(f());
            }
            (start.elapsed().as_secs_f64() / n as f64 * 1e9, sum)
        };
        let (plain, _) = time(&|| system.state_derivatives(std::hint::black_box(&point.x), &point.anchors, point.steer, &point.loads)[5]);
        let (derivative, _) = time(&|| system.continuous_directional_derivative(std::hint::black_box(&point.x), &point.anchors, point.steer, &point.loads, &direction).0[5]);
        let (outputs, _) = time(&|| system.continuous_outputs(std::hint::black_box(&point.x), &point.anchors, point.steer, &point.loads).energy);
        println!("state_derivatives {plain:.0} ns, continuous_outputs {outputs:.0} ns, continuous_directional_derivative {derivative:.0} ns: {:.1} x", derivative / plain);
    }
}
