//! The steering column's balance, and with the rack's the full equations at one instant
//! ([`SteeringSystem::balance`]). Without assist the steering wheel and the column are one
//! rigid body; with assist they are two, joined by the torsion bar (with its stop beyond
//! `torsionBar.maxTwist`), the torque sensor reads the bar's twist, and the assist motor's
//! torque enters at the column, the pinion or the rack as its location says:
//!
//! ```text
//! T_tb = k_tb tw + c_tb tw_dot + T_stop(tw, tw_dot),   tw = theta_sw - theta_c
//! T_s  = k_tb tw (through the sensor's filter, if it has one)
//! T_a* = law(T_s + k_tb tau_d tw_dot, V, theta_c, omega_c) + T_ext   (then its lag)
//! J_sw omega_sw_dot = T_d - c_sw omega_sw - T_tb
//! J(theta_c) omega_c_dot + J_o i_u i_u' omega_c^2
//!     = T_tb - c_c omega_c - T_fc + T_col - i_u (T_g - T_pin) - c_o i_u^2 omega_c
//! ```
//!
//! `T_col`, `T_pin` are what the actuator delivers where it acts (actuator.rs); with a rigid
//! gear the rotor's `N^2 J_m` and `N^2 c_m` are part of the column's `J_c`, `c_c` (column
//! assist) or sit on the output shaft as `J_o`, `c_o` (pinion assist), so that the column
//! sees them through the joints: `J(theta_c) = J_c + J_o i_u^2`, which the joints' ratio
//! modulates as the column turns.
//!
//! Generic over the scalar: in `f64` the simulation, in dual numbers its exact directional
//! derivatives.

use crate::model::assist::{AssistInputs, AssistLaw, AssistLocation, AtSpeed};
use crate::model::cardan::CardanKinematics;
use crate::model::motor::Motor;
use crate::model::scalar::Real;
use crate::model::states::{slot, Clutch};

use super::by_wire_parts::{ByWireAtSpeed, ByWireBalance};
use super::inputs::{LoadValues, WheelMotion};
use super::rack::{RackBalance, RackTerms};
use super::state::Full;
use super::system::SteeringSystem;

/// The friction bristles' deflections at one instant: the column's (rad), the rack's (m)
/// and the motor gear's (rad at the driven shaft).
#[derive(Clone, Copy)]
pub(in crate::model) struct Bristles<T> {
    pub(in crate::model) column: T,
    pub(in crate::model) rack: T,
    pub(in crate::model) gear: T,
    /// The rack motor gear's (rad, pinion-equivalent) and the feel friction's (rad at the
    /// steering wheel), in steer-by-wire.
    pub(in crate::model) rack_gear: T,
    pub(in crate::model) feel: T,
}

impl<T: Real> Bristles<T> {
    /// The deflections a full state `y` holds.
    #[inline]
    pub(in crate::model) fn of(y: &Full<T>) -> Self {
        Bristles {
            column: y[slot::COLUMN_BRISTLE],
            rack: y[slot::RACK_BRISTLE],
            gear: y[slot::GEAR_BRISTLE],
            rack_gear: y[slot::RACK_GEAR_BRISTLE],
            feel: y[slot::FEEL_BRISTLE],
        }
    }
}

/// Everything the full equations give at one instant.
pub(in crate::model) struct Balance<T> {
    /// `d/dt` of the full state.
    pub(in crate::model) rates: Full<T>,
    pub(super) gear_torque: T,
    pub(super) torsion_bar_torque: T,
    /// The motor's torque at the shaft it drives, `N T_m` (the assist's torque).
    pub(super) assist_torque: T,
    pub(super) motor_torque: T,
    pub(super) sensor_torque: T,
    pub(super) column_friction: T,
    pub(super) rack_friction: T,
    pub(super) gear_friction: T,
    /// Steer-by-wire's part.
    pub(super) by_wire: Option<ByWireBalance<T>>,
}

/// What acts on the system at one instant of the full equations.
#[derive(Clone, Copy)]
pub(in crate::model) struct Actions<T> {
    /// The driver's torque on the rim in torque input, N.m, or None when the steering wheel
    /// is prescribed.
    pub(super) driver: Option<T>,
    /// The prescribed steering-wheel acceleration `alpha_sw` (when `driver` is None), rad/s^2.
    pub(super) path_acceleration: T,
    /// Kingpin moments (left, right), N.m.
    pub(super) moments: (T, T),
    /// A host's own assist torque `T_ext`, N.m.
    pub(super) external: T,
    /// The assist's speed factors at the vehicle speed.
    pub(super) speed: AtSpeed<T>,
    /// Steer-by-wire's at the vehicle speed (None in the mechanical architecture).
    pub(super) by_wire_speed: Option<ByWireAtSpeed<T>>,
    /// Every load as it is at the instant (steer-by-wire reads the speed and the host's
    /// command and feel torque).
    pub(super) loads: LoadValues<T>,
    /// Steer-by-wire's clutch.
    pub(super) clutch: Clutch,
    /// Steer-by-wire: the rack command when the caller has it already (the stepping path
    /// computes it on its tables); None: the balance computes it exactly.
    pub(super) command: Option<crate::model::steer_by_wire::RackCommand<T>>,
}

/// The rigid-column or torsion-bar part of [`SteeringSystem::balance`]: the steering-wheel
/// and column accelerations with the torques reported.
pub(super) struct ColumnBalance<T> {
    pub(super) wheel_acceleration: T,
    pub(super) column_speed: T,
    pub(super) column_acceleration: T,
    pub(super) assist_rate: T,
    pub(super) sensor_rate: T,
    pub(super) torsion_bar_torque: T,
    pub(super) assist_torque: T,
    pub(super) motor_torque: T,
    pub(super) sensor_torque: T,
    pub(super) gear_friction: T,
    /// The rotor's speed, and its acceleration with a compliant gear (None: a rigid gear,
    /// whose rotor's acceleration follows the driven shaft's).
    pub(super) rotor_rates: (T, Option<T>),
    pub(super) rack: RackBalance<T>,
    /// Steer-by-wire's part (None in the mechanical architecture).
    pub(super) by_wire: Option<ByWireBalance<T>>,
}

/// Where a lower-column torque of the assist enters.
#[derive(Clone, Copy)]
pub(super) struct AssistSplit<T> {
    pub(super) column: T,
    pub(super) pinion: T,
    pub(super) rack: T,
}

/// The torsion bar at one instant: the torque it carries, what the sensor measures (the
/// twist alone, unfiltered) and the twist's rate.
pub(super) struct TorsionBar<T> {
    pub(super) torque: T,
    pub(super) measured: T,
    pub(super) twist_rate: T,
}

impl SteeringSystem {
    /// The assist's speed factors `G(V)`, `s(V)` at vehicle speed `V` (zeros without assist).
    #[inline]
    pub(super) fn speed_factors<T: Real>(&self, vehicle_speed: T) -> AtSpeed<T> {
        self.assist.as_ref().map_or(AtSpeed::none(), |law| law.at_speed(vehicle_speed))
    }

    /// Steer-by-wire's speed factors at vehicle speed `V` (None in the mechanical architecture).
    #[inline]
    pub(super) fn by_wire_speed_factors<T: Real>(&self, vehicle_speed: T) -> Option<ByWireAtSpeed<T>> {
        self.by_wire.as_ref().map(|sbw| sbw.at_speed(vehicle_speed))
    }

    /// What acts on the system with the steering wheel moving as `wheel` says under `loads`.
    #[inline]
    pub(in crate::model) fn actions<T: Real>(&self, wheel: WheelMotion<T>, loads: &LoadValues<T>, clutch: &Clutch) -> Actions<T> {
        let (driver, path_acceleration) = match wheel {
            WheelMotion::Prescribed { acceleration } => (None, acceleration),
            WheelMotion::Driven { torque } => (Some(torque), T::from(0.0)),
        };
        Actions {
            driver,
            path_acceleration,
            moments: (loads.left, loads.right),
            external: loads.external,
            speed: self.speed_factors(loads.vehicle_speed),
            by_wire_speed: self.by_wire_speed_factors(loads.vehicle_speed),
            loads: *loads,
            clutch: *clutch,
            command: None,
        }
    }

    /// Splits the assist torque by where it acts.
    #[inline]
    pub(super) fn split<T: Real>(&self, torque: T) -> AssistSplit<T> {
        let zero = T::from(0.0);
        let none = AssistSplit { column: zero, pinion: zero, rack: zero };
        match self.assist.as_ref().map(|a| a.location) {
            None => none,
            Some(AssistLocation::Column) => AssistSplit { column: torque, ..none },
            Some(AssistLocation::Pinion) => AssistSplit { pinion: torque, ..none },
            Some(AssistLocation::Rack) => AssistSplit { rack: torque, ..none },
        }
    }

    /// The torsion bar at twist `tw` and twist rate `tw_dot`: `k_tb tw + c_tb tw_dot` and its
    /// stop beyond `torsionBar.maxTwist`.
    #[inline]
    pub(super) fn torsion_bar<T: Real>(&self, twist: T, twist_rate: T) -> TorsionBar<T> {
        let p = &self.parameters;
        let measured = twist * p.torsion_bar_stiffness;
        let mut torque = measured + twist_rate * p.torsion_bar_damping;
        if let Some(stop) = &self.torsion_stop {
            torque = torque - stop.force(twist, twist_rate);
        }
        TorsionBar { torque, measured, twist_rate }
    }

    /// The full equations with state `y` (its bristle entries aside: the deflections are
    /// `bristles`), the Cardan kinematics at its lower-column angle and what acts on the
    /// system.
    #[inline(always)]
    pub(in crate::model) fn balance<T: Real>(&self, y: &Full<T>, kin: &CardanKinematics<T>, terms: &RackTerms<T>, bristles: &Bristles<T>, actions: &Actions<T>) -> Balance<T> {
        let omega_sw = y[slot::WHEEL_SPEED];
        let omega_c = if self.assist.is_some() { y[slot::COLUMN_SPEED] } else { omega_sw };
        let s_dot = y[slot::RACK_VELOCITY];
        let column_friction = self.column_friction.force(bristles.column, omega_c);
        let rack_friction = self.rack_friction.force(bristles.rack, s_dot);
        // The bristles are no integrated states: they follow the displacement (see SubstepAnchors).
        let mut rates = Full::<T>::from_element(T::from(0.0));
        rates[slot::WHEEL_ANGLE] = omega_sw;
        rates[slot::RACK_POSITION] = s_dot;
        let column = match (&self.assist, &self.motor, &self.by_wire) {
            (Some(law), Some(motor), None) => self.torsion_bar_column(law, motor, y, kin, terms, bristles, column_friction, rack_friction, actions, None),
            (Some(law), Some(motor), Some(sbw)) => self.by_wire_column(sbw, law, motor, y, kin, terms, bristles, column_friction, rack_friction, actions),
            _ => self.rigid_column(y, kin, terms, column_friction, rack_friction, actions),
        };
        rates[slot::WHEEL_SPEED] = match actions.driver {
            Some(_) => column.wheel_acceleration,
            None => actions.path_acceleration,
        };
        rates[slot::COLUMN_ANGLE] = column.column_speed;
        rates[slot::COLUMN_SPEED] = if self.assist.is_some() { column.column_acceleration } else { rates[slot::WHEEL_SPEED] };
        rates[slot::RACK_VELOCITY] = column.rack.acceleration;
        rates[slot::ASSIST] = column.assist_rate;
        rates[slot::MOTOR_ANGLE] = column.rotor_rates.0;
        rates[slot::MOTOR_SPEED] = match (column.rotor_rates.1, &self.assist, &self.motor) {
            (Some(acceleration), _, _) => acceleration,
            // A rigid gear: the rotor's acceleration is the driven shaft's times N.
            (None, Some(law), Some(motor)) => self.driven_shaft_acceleration(law.location, y, kin, &rates) * motor.reduction,
            _ => T::from(0.0),
        };
        rates[slot::SENSOR] = column.sensor_rate;
        if let (Some(by_wire), Some(sbw)) = (&column.by_wire, &self.by_wire) {
            rates[slot::RACK_MOTOR_ANGLE] = by_wire.rotor_rates.0;
            rates[slot::RACK_MOTOR_SPEED] = match by_wire.rotor_rates.1 {
                Some(acceleration) => acceleration,
                None => rates[slot::RACK_VELOCITY] * sbw.rack_rotor_scale,
            };
            for (i, rate) in super::by_wire_parts::LOOP_SLOTS.into_iter().zip(by_wire.loop_rates) {
                rates[i] = rate;
            }
        }
        Balance {
            rates,
            gear_torque: column.rack.gear_torque,
            torsion_bar_torque: column.torsion_bar_torque,
            assist_torque: column.assist_torque,
            motor_torque: column.motor_torque,
            sensor_torque: column.sensor_torque,
            column_friction,
            rack_friction,
            gear_friction: column.gear_friction,
            by_wire: column.by_wire,
        }
    }

    /// The driven shaft's acceleration from the column's and the rack's: `alpha_c`, `i_u
    /// alpha_c + i_u' omega_c^2` (the output shaft), or `s_ddot / r_p`.
    #[inline]
    fn driven_shaft_acceleration<T: Real>(&self, location: AssistLocation, y: &Full<T>, kin: &CardanKinematics<T>, rates: &Full<T>) -> T {
        match location {
            AssistLocation::Column => rates[slot::COLUMN_SPEED],
            AssistLocation::Pinion => {
                let omega_c = y[slot::COLUMN_SPEED];
                let (_, slope) = self.cardan.ratio_and_slope(y[slot::COLUMN_ANGLE]);
                kin.ratio * rates[slot::COLUMN_SPEED] + slope * omega_c * omega_c
            }
            AssistLocation::Rack => rates[slot::RACK_VELOCITY] * self.gear.inverse_radius(),
        }
    }

    /// [`Self::balance`] without assist: the steering wheel and the column are one body.
    #[inline]
    fn rigid_column<T: Real>(&self, y: &Full<T>, kin: &CardanKinematics<T>, terms: &RackTerms<T>, column_friction: T, rack_friction: T, actions: &Actions<T>) -> ColumnBalance<T> {
        let zero = T::from(0.0);
        let omega_sw = y[slot::WHEEL_SPEED];
        let rack = self.rack_balance(terms, kin.output_angle, kin.ratio * omega_sw, y[slot::RACK_POSITION], y[slot::RACK_VELOCITY], actions.moments, zero, rack_friction);
        let wheel_acceleration = match actions.driver {
            Some(torque) => (torque - omega_sw * self.parameters.steering_wheel_damping - column_friction - kin.ratio * rack.gear_torque) * self.inverse_wheel_inertia,
            None => zero,
        };
        let torsion_bar_torque = kin.ratio * rack.gear_torque;
        ColumnBalance {
            wheel_acceleration,
            column_speed: omega_sw,
            column_acceleration: zero,
            assist_rate: zero,
            sensor_rate: zero,
            torsion_bar_torque,
            assist_torque: zero,
            motor_torque: zero,
            sensor_torque: zero,
            gear_friction: zero,
            rotor_rates: (zero, Some(zero)),
            rack,
            by_wire: None,
        }
    }

    /// [`Self::balance`] with assist: steering wheel and lower column joined by the torsion
    /// bar, the assist from its law on the sensor's torque (lagged, if it has a lag) through
    /// the motor.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn torsion_bar_column<T: Real>(
        &self,
        law: &AssistLaw,
        motor: &Motor,
        y: &Full<T>,
        kin: &CardanKinematics<T>,
        terms: &RackTerms<T>,
        bristles: &Bristles<T>,
        column_friction: T,
        rack_friction: T,
        actions: &Actions<T>,
        rack_motor: Option<T>,
    ) -> ColumnBalance<T> {
        let p = &self.parameters;
        let zero = T::from(0.0);
        let (theta_sw, omega_sw, theta_c, omega_c) = (y[slot::WHEEL_ANGLE], y[slot::WHEEL_SPEED], y[slot::COLUMN_ANGLE], y[slot::COLUMN_SPEED]);
        let bar = self.torsion_bar(theta_sw - theta_c, omega_sw - omega_c);
        // The sensor reads the twist, through its filter; the controller adds the twist's rate.
        let (sensor_torque, sensor_rate) = if self.inverse_sensor_time_constant > 0.0 {
            (y[slot::SENSOR], (bar.measured - y[slot::SENSOR]) * self.inverse_sensor_time_constant)
        } else {
            (bar.measured, zero)
        };
        let controller_input = sensor_torque + bar.twist_rate * (p.torsion_bar_stiffness * p.assist_torque_derivative_time);
        let demand = law.demand_at(&actions.speed, &AssistInputs {
            torsion_bar_torque: controller_input,
            vehicle_speed: zero,
            column_angle: theta_c,
            column_speed: omega_c,
            external: actions.external,
        });
        let (command, assist_rate) = match law.lag_rate(y[slot::ASSIST], demand) {
            Some(rate) => (y[slot::ASSIST], rate),
            None => (demand, zero),
        };
        let actuation = self.actuate(&self.hand_mount(law, motor), y, kin, command, bristles.gear);
        let split = self.split(actuation.delivered);
        // Steer-by-wire clutched: the free-wheeling rack motor's torque on the rack too.
        let on_rack = match rack_motor {
            Some(torque) => split.rack + torque,
            None => split.rack,
        };
        let rack = self.rack_balance(terms, kin.output_angle, kin.ratio * omega_c, y[slot::RACK_POSITION], y[slot::RACK_VELOCITY], actions.moments, on_rack, rack_friction);
        let wheel_acceleration = match actions.driver {
            Some(torque) => (torque - omega_sw * p.steering_wheel_damping - bar.torque) * self.inverse_wheel_inertia,
            None => zero,
        };
        let load = bar.torque - omega_c * self.column_damping - column_friction + split.column - kin.ratio * (rack.gear_torque - split.pinion);
        let column_acceleration = if self.pinion_inertia > 0.0 || self.pinion_damping > 0.0 {
            // The rotor on the output shaft, seen through the joints: J_c + J_o i_u^2, its
            // slope's share J_o i_u i_u' omega_c^2, and the damping c_o i_u^2.
            let (_, slope) = self.cardan.ratio_and_slope(theta_c);
            let i2 = kin.ratio * kin.ratio;
            let inertia = i2 * self.pinion_inertia + 1.0 / self.inverse_column_inertia;
            (load - kin.ratio * slope * (omega_c * omega_c) * self.pinion_inertia - i2 * omega_c * self.pinion_damping) / inertia
        } else {
            load * self.inverse_column_inertia
        };
        let rotor_rates = match actuation.rotor_acceleration {
            Some(acceleration) => (y[slot::MOTOR_SPEED], Some(acceleration)),
            // A rigid gear: the rotor turns with the driven shaft (its acceleration follows
            // in `balance`, once the shaft's is known).
            None => (self.driven_shaft(law.location, y, kin).1 * motor.reduction, None),
        };
        ColumnBalance {
            wheel_acceleration,
            column_speed: omega_c,
            column_acceleration,
            assist_rate,
            sensor_rate,
            torsion_bar_torque: bar.torque,
            assist_torque: actuation.motor_torque * motor.reduction,
            motor_torque: actuation.motor_torque,
            sensor_torque,
            gear_friction: actuation.gear_friction,
            rotor_rates,
            rack,
            by_wire: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dynamics::testing::{presliding, ramp, run, system_with};
    use crate::model::{Drive, Loads, Outputs, Parameters, State};

    #[test]
    fn below_the_column_friction_the_wheel_sticks_and_above_it_it_moves() {
        let level = 0.5;
        let system = system_with(|p| p.column_friction_torque = level);
        let steady = level / Parameters::default().column_friction_stiffness;
        // The load ramps in smoothly over 2 s (no overshoot) and then holds.
        for (share, moves) in [(0.3, false), (0.9, false), (1.1, true)] {
            let mut state = State::default();
            let mut halfway = 0.0;
            run(&system, &mut state, 8.0, 1e-3, 0.0, |t| share * level * ramp(t), |t, out| {
                if (t - 5.0).abs() < 0.5e-3 {
                    halfway = out.steering_wheel_angle;
                }
            });
            if moves {
                assert!(state.steering_wheel_angle > 1000.0 * steady, "{share}: slides to {}", state.steering_wheel_angle);
                continue;
            }
            assert!(state.steering_wheel_speed.abs() < 1e-9, "{share}: at rest: {}", state.steering_wheel_speed);
            assert!((state.steering_wheel_angle - halfway).abs() < 1e-4 * steady, "{share}: no creep");
            assert!((state.steering_wheel_angle - presliding(share) * steady).abs() < 0.02 * steady, "{share}: {} vs {}", state.steering_wheel_angle / steady, presliding(share));
        }
    }

    /// The loop of steering-wheel torque over steering-wheel angle in a slow torque sweep
    /// against aligning moments: its width where the angle crosses zero.
    fn loop_width(system: &SteeringSystem) -> f64 {
        let (amplitude, frequency) = (4.0, 0.02);
        let mut state = State::default();
        let (mut previous, mut up, mut down) = (0.0, Vec::new(), Vec::new());
        run(&system, &mut state, 2.0 / frequency, 1e-3, 2250.0, |t| amplitude * (std::f64::consts::TAU * frequency * t).sin(), |t, out| {
            let angle = out.steering_wheel_angle;
            if t > 0.5 / frequency && previous < 0.0 && angle >= 0.0 {
                up.push(out.steering_wheel_torque);
            }
            if t > 0.5 / frequency && previous > 0.0 && angle <= 0.0 {
                down.push(out.steering_wheel_torque);
            }
            previous = angle;
        });
        up.last().unwrap() - down.last().unwrap()
    }

    #[test]
    fn a_slow_torque_sweep_draws_a_loop_twice_the_friction_wide() {
        let quiet = |p: &mut Parameters| {
            p.steering_wheel_damping = 0.0;
            p.rack_damping = 0.0;
        };
        let column = system_with(|p| {
            quiet(p);
            p.column_friction_torque = 0.5;
        });
        let width = loop_width(&column);
        assert!((width - 2.0 * 0.5).abs() < 0.05 * 1.0, "column friction loop {width} N.m, expected 1.0");
        let rack = system_with(|p| {
            quiet(p);
            p.rack_friction_force = 250.0;
        });
        // Referred to the steering wheel on centre, F r_p i_u; behind the gear compliance the
        // loop in steering-wheel angle narrows by k_g' / (k_g' + K_a') with the gear and the
        // aligning stiffness referred to the steering wheel (quasi-static series springs).
        let i_u = rack.cardan().drive_kinematics(0.0).ratio;
        let r_p = rack.gear().pinion_radius;
        let rates = rack.linkage().rates(0.0);
        let aligning = 2250.0 * (rates.left.rate.powi(2) + rates.right.rate.powi(2)) * (r_p * i_u).powi(2);
        let gear = rack.gear().stiffness * i_u * i_u;
        let expected = 2.0 * 250.0 * r_p * i_u * gear / (gear + aligning);
        let width = loop_width(&rack);
        assert!((width - expected).abs() < 0.05 * expected, "rack friction loop {width} N.m, expected {expected}");
    }

    #[test]
    fn at_steady_state_the_assist_divides_the_driver_torque_as_its_location_says() {
        for assist_type in [1.0, 2.0, 3.0] {
            let system = system_with(|p| {
                p.assist_type = assist_type;
                p.assist_gain = 3.0;
                p.assist_deadband = 0.0;
                // Rack assist needs a stiff pinion path (see the presets).
                p.gear_stiffness = 300.0;
            });
            let (gain, driver) = (3.0, 3.0);
            let mut state = State::default();
            let mut last = Outputs::default();
            run(&system, &mut state, 20.0, 1e-3, 2250.0, |_| driver, |_, out| last = *out);
            assert!(state.column_speed.abs() < 1e-10 && state.rack_velocity.abs() < 1e-12, "type {assist_type} at rest: {state:?}");
            assert!(last.stop_force == 0.0 && last.rack_position.abs() > 1e-3, "inside the travel: {}", last.rack_position);
            // The manual gear torque: what the rack needs against the kingpin moments.
            let manual_gear_torque = -last.rack_force * last.gear_ratio;
            let (i_u, tb) = (last.shaft_ratio, last.torsion_bar_torque);
            assert!((tb - driver).abs() < 1e-9, "the driver holds the torsion bar: {tb}");
            let left = if assist_type == 1.0 { tb * (1.0 + gain) } else { tb * (1.0 + gain * i_u) };
            let right = i_u * manual_gear_torque;
            assert!((left - right).abs() < 1e-6 * right.abs(), "type {assist_type}: {left} vs {right}");
            assert!((last.assist_torque - gain * tb).abs() < 1e-9, "T_a = G T_tb: {}", last.assist_torque);
        }
    }

    #[test]
    fn the_assist_lags_by_its_time_constant_and_holds_its_limit() {
        let system = system_with(|p| {
            p.assist_type = 2.0;
            p.assist_gain = 0.0;
            p.assist_time_constant = 0.005;
        });
        let mut moments = Loads::default();
        moments.external_assist = 5.0;
        let mut state = State::default();
        let drive = Drive::Angle { angle: 0.0, speed: 0.0, acceleration: 0.0 };
        let h = 1e-4;
        for k in 1..=200 {
            state = system.step(&state, drive, &moments, h).unwrap();
            let expected = 5.0 * (1.0 - (-(k as f64 * h) / 0.005).exp());
            assert!((state.assist_torque - expected).abs() < 1e-7, "t = {}: {} vs {expected}", k as f64 * h, state.assist_torque);
        }
        moments.external_assist = 500.0;
        for _ in 0..1000 {
            state = system.step(&state, drive, &moments, h).unwrap();
        }
        assert!((state.assist_torque - 60.0).abs() < 1e-6, "held at assist.maxTorque: {}", state.assist_torque);
    }
}

/// The torque sensor, the controller's derivative term and the torsion bar's stop.
#[cfg(test)]
mod sensor_and_stop_tests {
    use crate::model::dynamics::testing::system_with;
    use crate::model::states::{slot, Anchors, CONTINUOUS_STATES};
    use crate::model::{Drive, Loads, State, Steer};

    /// The sensor measures the twist only: a twist rate with no twist reads zero (the bar's
    /// own damping carries torque, which the sensor does not see).
    #[test]
    fn the_sensor_reads_the_twist_and_not_its_rate() {
        let system = system_with(|p| {
            p.assist_type = 1.0;
            p.torsion_bar_damping = 0.4;
        });
        let state = State { steering_wheel_speed: 2.0, column_speed: -1.0, ..State::default() };
        let out = system.outputs(&state, Drive::Torque { torque: 0.0, rate: 0.0 }, &Loads::default());
        assert_eq!(out.sensor_torque, 0.0);
        assert!((out.torsion_bar_torque - 0.4 * 3.0).abs() < 1e-12, "the bar's damping carries {}", out.torsion_bar_torque);
        let twisted = State { steering_wheel_angle: 0.02, ..state };
        let out = system.outputs(&twisted, Drive::Torque { torque: 0.0, rate: 0.0 }, &Loads::default());
        assert!((out.sensor_torque - 115.0 * 0.02).abs() < 1e-12, "{}", out.sensor_torque);
    }

    /// With a filter the sensor's reading follows a held twist as a first-order lag:
    /// `k_tb tw (1 - e^{-t / tau})`.
    #[test]
    fn the_sensor_filter_has_a_first_order_step_response() {
        let tau = 0.01;
        let system = system_with(|p| {
            p.assist_type = 1.0;
            p.assist_gain = 0.0;
            p.sensor_time_constant = tau;
            // A column too heavy to move in the test's time: the twist holds.
            p.column_inertia = 1e9;
        });
        let twist = 0.03;
        let mut state = system.rest_state(0.0, &Loads::default()).unwrap();
        let h = 1e-3;
        let drive = Drive::Angle { angle: twist, speed: 0.0, acceleration: 0.0 };
        let mut worst: f64 = 0.0;
        for k in 1..=50 {
            state = system.step(&state, drive, &Loads::default(), h).unwrap();
            let expected = 115.0 * twist * (1.0 - (-(k as f64 * h) / tau).exp());
            worst = worst.max((state.sensor_torque - expected).abs());
        }
        assert!(worst < 1e-5 * 115.0 * twist, "{worst:e}");
        // In the continuous form the filter's rate is its law exactly.
        let mut x = system.continuous_state(&state);
        x[slot::SENSOR] = 1.0;
        let dx = system.state_derivatives(&x, &Anchors::default(), Steer::Angle(twist), &Loads::default());
        let tw = x[slot::WHEEL_ANGLE] - x[slot::COLUMN_ANGLE];
        assert!((dx[slot::SENSOR] - (115.0 * tw - 1.0) / tau).abs() < 1e-9, "{:?}", &dx[..CONTINUOUS_STATES]);
    }

    /// The controller's torque-derivative term adds `G k_tb tau_d` of damping to the
    /// twist: the assist's demand moves by `G k_tb tau_d tw_dot` with the twist's rate.
    #[test]
    fn the_derivative_compensation_acts_on_the_twist_rate() {
        let demand = |tau_d: f64| {
            let system = system_with(|p| {
                p.assist_type = 1.0;
                p.assist_time_constant = 0.0;
                p.assist_deadband = 0.0;
                p.assist_torque_derivative_time = tau_d;
            });
            let state = State { steering_wheel_angle: 0.02, steering_wheel_speed: 1.5, column_speed: 0.5, ..State::default() };
            system.outputs(&state, Drive::Torque { torque: 0.0, rate: 0.0 }, &Loads::default()).assist_torque
        };
        let (without, with) = (demand(0.0), demand(0.01));
        assert!((without - 3.0 * 115.0 * 0.02).abs() < 1e-12, "{without}");
        assert!((with - without - 3.0 * 115.0 * 0.01 * 1.0).abs() < 1e-12, "{with} vs {without}");
    }

    /// With the rack at its end stop, a hand torque raised to 100 N.m over a second twists
    /// the bar to its stop and little beyond, `maxTwist + (T - k_tb maxTwist) / (k_tb +
    /// k_stop)`; without the stop it would twist 0.87 rad.
    #[test]
    fn the_torsion_bar_stop_bounds_the_twist() {
        let twist_under = |stop_stiffness: f64| {
            let system = system_with(|p| {
                p.assist_type = 1.0;
                p.assist_gain = 0.0;
                p.torsion_bar_stop_stiffness = stop_stiffness;
            });
            let mut state = system.rest_state(0.0, &Loads::default()).unwrap();
            let mut largest: f64 = 0.0;
            for k in 0..6000 {
                let torque = 100.0 * (k as f64 * 1e-3).min(1.0);
                state = system.step(&state, Drive::Torque { torque, rate: 0.0 }, &Loads::default(), 1e-3).unwrap();
                largest = largest.max(state.steering_wheel_angle - state.column_angle);
            }
            assert!(state.rack_position > system.parameters().travel_limit, "the rack is at its stop");
            (state.steering_wheel_angle - state.column_angle, largest)
        };
        let (settled, largest) = twist_under(1e4);
        let expected = 0.1 + (100.0 - 115.0 * 0.1) / (115.0 + 1e4);
        assert!((settled - expected).abs() < 1e-6, "{settled} vs {expected}");
        assert!(largest < 1.02 * expected, "bounded on the way: {largest}");
        let (free, _) = twist_under(0.0);
        assert!((free - 100.0 / 115.0).abs() < 1e-6, "without the stop: {free}");
    }
}
