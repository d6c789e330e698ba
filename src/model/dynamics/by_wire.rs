//! Steer-by-wire (DESIGN.md 11): the drive train with the column cut, and the clutch back to
//! the Cardan joints.
//!
//! With the clutch open the system is two drive trains that only the controllers join:
//!
//! ```text
//! hand side:  J_sw omega_sw_dot = T_d - c_sw omega_sw - T_tb
//!             J_c omega_c_dot   = T_tb - c_c omega_c - T_fc + T_hand        (no joints)
//! road side:  M s_ddot + M' s_dot^2/2 = T_r / r_p - c_r s_dot - F_fr + F_ext + F_stop
//! ```
//!
//! `T_hand` is the hand-wheel motor's torque at the lower column (`motor.*`, the same motor
//! and actuator code as column EPS), asked for the feel torque; `T_r` the rack motor's at the
//! pinion-equivalent angle `s / r_p` (`rackMotor.*`), asked for by the rack position loop
//! toward the command the ratio law makes of the steering-wheel angle. The Cardan chain and
//! the pinion are carried by the rack: the pinion at `theta_p(s)`, the output shaft with it,
//! the joints' input at the chain's inverse of that (massless, so no equation of their own).
//!
//! The clutch closes bumplessly at any angle and speed: it takes the offset
//! `theta_c - theta_j(s)` (the column angle less the joints' input angle where the rack
//! stands) and then the mechanical equations of column EPS run with the joints' input at
//! `theta_c - offset`, so the gear closes unwound and no wheel angle jumps; the hand-wheel
//! motor assists by the column law of DESIGN.md 5 and 9, the rack motor free-wheels (its
//! rotor on the rack, no torque, its gear's friction at no load). Opening re-bases the ratio
//! law: it reads `theta_sw - rebase`, the rebase chosen so that its command is the mean
//! road-wheel angle where the rack stands, so the wheels do not jump either.

use crate::model::assist::AssistLaw;
use crate::model::cardan::CardanKinematics;
use crate::model::motor::{Motor, MotorGear};
use crate::model::params::{MotorId, MotorParameter, ParameterId};
use crate::model::scalar::Real;
use crate::model::states::{slot, Clutch};
use crate::model::steer_by_wire::{FeelInputs, RackCommand, RackLoopInputs, RACK_LOOP_STATES};

use super::actuator::Mount;
use super::column::{Actions, Bristles, ColumnBalance};
use super::inputs::{LoadValues, Loads};
use super::state::State;
use super::stepping::StepError;
use super::rack::{RackBalance, RackTerms};
use super::state::Full;
use super::by_wire_parts::{ByWire, ByWireAtSpeed, ByWireBalance, LOOP_SLOTS};
use super::system::SteeringSystem;

/// What the road side gives at one instant (clutch open), for the equations and the outputs.
pub(in crate::model) struct RoadSide<T> {
    pub(in crate::model) command: RackCommand<T>,
    /// The rack motor's torque (at its rotor) and what reaches the rack (pinion-equivalent).
    pub(in crate::model) motor_torque: T,
    pub(in crate::model) delivered: T,
    pub(in crate::model) rotor_acceleration: Option<T>,
    pub(in crate::model) loop_rates: [T; RACK_LOOP_STATES],
    pub(in crate::model) rack: RackBalance<T>,
}


/// A mode that limits the internal step: its rate (1/s), what sets it, the parameter at fault.
type Mode = (f64, &'static str, Option<ParameterId>);

impl SteeringSystem {
    /// Steer-by-wire's modes for the internal step (system.rs's `fastest_mode`): the rack
    /// loop on the lightest rack, the compliant rack motor's mesh, the gear's and the feel's
    /// friction bristles, the virtual end stop on the steering wheel.
    pub(super) fn by_wire_modes(&self, sbw: &ByWire, lightest_rack: f64, oscillations: &mut Vec<Mode>, contacts: &mut Vec<Mode>, decays: &mut Vec<Mode>) {
        let p = &self.parameters;
        // The loop's speed and position feedback on the lightest rack, and its reference model.
        let design = &sbw.rack_loop;
        oscillations.push(((design.speed_gain * design.position_gain / lightest_rack).sqrt(), "sbw.rackBandwidth on the rack", Some(ParameterId::RackBandwidth)));
        oscillations.push((design.natural_frequency, "sbw.rackBandwidth (the loop's reference model)", Some(ParameterId::RackBandwidth)));
        decays.push((design.speed_gain / lightest_rack, "sbw.rackDampingRatio on the rack", Some(ParameterId::RackDampingRatio)));
        // The feel on the steering wheel alone (the lightest body it can move).
        let wheel = p.steering_wheel_inertia;
        contacts.push(((p.end_stop_stiffness / wheel).sqrt(), "sbw.endStopStiffness on the steering wheel", Some(ParameterId::EndStopStiffness)));
        oscillations.push(((p.feel_stiffness / wheel).sqrt(), "sbw.feelStiffness on the steering wheel", Some(ParameterId::FeelStiffness)));
        decays.push((p.feel_damping / wheel, "sbw.feelDamping on the steering wheel", Some(ParameterId::FeelDamping)));
        // The twist damping on the twist rate, the column's alone: the lower column with the
        // rotor (the lightest body it moves).
        decays.push((p.feel_twist_damping * self.inverse_column_inertia, "sbw.feelTwistDamping on the lower column", Some(ParameterId::FeelTwistDamping)));
        let feel = sbw.feel.friction().rates(wheel);
        oscillations.push((feel.0, "sbw.feelFrictionStiffness (the feel friction's bristle)", Some(ParameterId::FeelFrictionStiffness)));
        decays.push((feel.1, "sbw.feelFrictionStiffness (its bristle damping)", Some(ParameterId::FeelFrictionStiffness)));
        let motor = &sbw.rack_motor;
        let body = lightest_rack * p.pinion_radius * p.pinion_radius;
        let bristle = sbw.rack_gear_friction.rates(if motor.gear.is_rigid() { body } else { motor.reflected_inertia() });
        oscillations.push((bristle.0, "rackMotor.gearFriction (its bristle)", Some(ParameterId::Motor(MotorId::Rack, MotorParameter::GearFriction))));
        decays.push((bristle.1, "rackMotor.gearFriction (its bristle damping)", Some(ParameterId::Motor(MotorId::Rack, MotorParameter::GearFriction))));
        if let MotorGear::Compliant(mesh) = &motor.gear {
            let rotor = motor.reflected_inertia();
            let culprit = if rotor > 0.0 { MotorParameter::GearStiffness } else { MotorParameter::Inertia };
            let on_mesh = 1.0 / rotor + 1.0 / body;
            oscillations.push(((mesh.stiffness * on_mesh).sqrt(), "rackMotor.gearStiffness on the rotor", Some(ParameterId::Motor(MotorId::Rack, culprit))));
            decays.push((mesh.damping * on_mesh, "rackMotor.gearStiffness (its mesh's damping)", Some(ParameterId::Motor(MotorId::Rack, MotorParameter::GearStiffness))));
            decays.push((motor.reflected_damping() / rotor, "rackMotor.damping on the rotor", Some(ParameterId::Motor(MotorId::Rack, MotorParameter::Damping))));
        }
    }

    /// The steer-by-wire parts, if the system has them.
    #[inline]
    pub(in crate::model) fn by_wire(&self) -> Option<&ByWire> {
        self.by_wire.as_ref()
    }

    /// The joints' offset under `clutch`: the one taken at closure in steer-by-wire with the
    /// clutch closed, else 0 (the joints turn with the column).
    #[inline]
    pub(in crate::model) fn joint_offset(&self, clutch: &Clutch) -> f64 {
        if self.by_wire.is_some() && clutch.closed {
            clutch.offset
        } else {
            0.0
        }
    }

    /// True when the column is cut: steer-by-wire with the clutch open.
    #[inline]
    pub(in crate::model) fn is_cut(&self, clutch: &Clutch) -> bool {
        self.by_wire.is_some() && !clutch.closed
    }

    /// The rack motor's mount at the rack, for the actuator.
    #[inline]
    pub(super) fn rack_mount<'a>(&'a self, sbw: &'a ByWire) -> Mount<'a> {
        Mount {
            motor: &sbw.rack_motor,
            location: crate::model::assist::AssistLocation::Rack,
            angle: slot::RACK_MOTOR_ANGLE,
            speed: slot::RACK_MOTOR_SPEED,
            friction: &sbw.rack_gear_friction,
            inverse_level: sbw.inverse_rack_gear_friction_level,
        }
    }

    /// The rack loop's states in the full state `y`.
    #[inline]
    fn loop_state<T: Real>(y: &Full<T>) -> [T; RACK_LOOP_STATES] {
        LOOP_SLOTS.map(|i| y[i])
    }

    /// The road side with the column cut: the rack motor driven by the rack loop toward the
    /// command, within its envelope (the loop's limit: the torque the motor can give in the
    /// demand's direction at its rotor's speed, through its reduction, at the rack).
    #[inline(always)]
    fn road_side<T: Real>(&self, sbw: &ByWire, y: &Full<T>, terms: &RackTerms<T>, bristles: &Bristles<T>, rack_friction: T, actions: &Actions<T>) -> RoadSide<T> {
        let (s, s_dot) = (y[slot::RACK_POSITION], y[slot::RACK_VELOCITY]);
        let command = match &actions.command {
            Some(command) => *command,
            None => self.command(sbw, y[slot::WHEEL_ANGLE], &actions.loads, &Self::at_speed_of(actions).law, &actions.clutch, s.re()),
        };
        let motor = &sbw.rack_motor;
        let r_p = self.gear.pinion_radius;
        let rotor_speed = self.rack_rotor_of(y).1;
        let inputs = RackLoopInputs { command: command.rack_position, position: s, velocity: s_dot };
        let out = sbw.rack_loop.control(&inputs, &Self::loop_state(y), |demand| motor.torque_limit(demand, rotor_speed) * sbw.rack_rotor_scale);
        let kin = CardanKinematics { intermediate_angle: T::from(0.0), output_angle: T::from(0.0), ratio: T::from(1.0) };
        let actuation = self.actuate(&self.rack_mount(sbw), y, &kin, out.force * r_p, bristles.rack_gear);
        let rack = self.free_rack_balance(terms, s, s_dot, actions.moments, actuation.delivered * self.gear.inverse_radius(), rack_friction);
        RoadSide {
            command,
            motor_torque: actuation.motor_torque,
            delivered: actuation.delivered,
            rotor_acceleration: actuation.rotor_acceleration,
            loop_rates: out.derivatives,
            rack,
        }
    }

    /// The feel torque asked of the hand-wheel motor at the column, N.m: the feel law at the
    /// re-based angle, or the host's. The law reads the lower column's angle and speed, where
    /// the motor acts (its rotor's sensor): a friction, a damping or a stop put through the
    /// motor on the far side of the torsion bar, which is far softer than the friction's
    /// bristle, would hunt (a limit cycle near centre). Its twist damping reads the bar's
    /// twist rate `omega_sw - omega_c` (the torque sensor's rate), and acts at the column too.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn feel_torque<T: Real>(&self, sbw: &ByWire, y: &Full<T>, command: &RackCommand<T>, force_estimate: T, loads: &LoadValues<T>, at: &ByWireAtSpeed<T>, clutch: &Clutch, bristles: &Bristles<T>) -> T {
        if sbw.external_feel {
            return loads.feel_torque_external;
        }
        let inputs = FeelInputs {
            steering_wheel_angle: y[slot::COLUMN_ANGLE] - clutch.rebase,
            steering_wheel_speed: y[slot::COLUMN_SPEED],
            vehicle_speed: loads.vehicle_speed,
            rack_force: force_estimate,
            gear: command.gear,
            full_lock_angle: at.full_lock_angle,
            friction_deflection: bristles.feel,
            twist_rate: y[slot::WHEEL_SPEED] - y[slot::COLUMN_SPEED],
        };
        sbw.feel.torque_at(&inputs, &at.feel).total
    }

    /// Steer-by-wire's speed factors in `actions` (steer-by-wire's actions have them).
    #[inline]
    fn at_speed_of<T: Real>(actions: &Actions<T>) -> ByWireAtSpeed<T> {
        actions.by_wire_speed.expect("steer-by-wire's actions carry its speed factors")
    }

    /// The column's balance with the column cut or clutched (see the module's comment).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn by_wire_column<T: Real>(
        &self,
        sbw: &ByWire,
        law: &AssistLaw,
        motor: &Motor,
        y: &Full<T>,
        kin: &CardanKinematics<T>,
        terms: &RackTerms<T>,
        bristles: &Bristles<T>,
        column_friction: T,
        rack_friction: T,
        actions: &Actions<T>,
    ) -> ColumnBalance<T> {
        let zero = T::from(0.0);
        let rack_mount = self.rack_mount(sbw);
        if actions.clutch.closed {
            // Column EPS through the joints; the rack motor free-wheels: no torque asked, its
            // gear's friction (and a compliant gear's mesh) on the rack.
            let free = self.actuate(&rack_mount, y, kin, zero, bristles.rack_gear);
            let mut column = self.torsion_bar_column(law, motor, y, kin, terms, bristles, column_friction, rack_friction, actions, Some(free.delivered));
            let rotor_rates = match free.rotor_acceleration {
                Some(acceleration) => (y[slot::RACK_MOTOR_SPEED], Some(acceleration)),
                None => (y[slot::RACK_VELOCITY] * sbw.rack_rotor_scale, None),
            };
            column.by_wire = Some(ByWireBalance {
                wheel_angle_command: zero,
                rack_position_command: zero,
                force_estimate: zero,
                feel_torque: zero,
                rack_motor_torque: free.motor_torque,
                rotor_rates,
                loop_rates: [zero; RACK_LOOP_STATES],
            });
            return column;
        }
        let road = self.road_side(sbw, y, terms, bristles, rack_friction, actions);
        // The rack force the rack motor sees: what it delivers to the rack, less what
        // accelerates its own rotor (a rigid gear's; a compliant one's mesh is that already).
        let force_estimate = road.delivered * self.gear.inverse_radius() - road.rack.acceleration * sbw.rotor_mass;
        let feel_torque = self.feel_torque(sbw, y, &road.command, force_estimate, &actions.loads, &Self::at_speed_of(actions), &actions.clutch, bristles);
        let p = &self.parameters;
        let (omega_sw, theta_c, omega_c) = (y[slot::WHEEL_SPEED], y[slot::COLUMN_ANGLE], y[slot::COLUMN_SPEED]);
        let bar = self.torsion_bar(y[slot::WHEEL_ANGLE] - theta_c, omega_sw - omega_c);
        let (sensor_torque, sensor_rate) = if self.inverse_sensor_time_constant > 0.0 {
            (y[slot::SENSOR], (bar.measured - y[slot::SENSOR]) * self.inverse_sensor_time_constant)
        } else {
            (bar.measured, zero)
        };
        let (command, assist_rate) = match law.lag_rate(y[slot::ASSIST], feel_torque) {
            Some(rate) => (y[slot::ASSIST], rate),
            None => (feel_torque, zero),
        };
        let hand = self.actuate(&self.hand_mount(law, motor), y, kin, command, bristles.gear);
        let wheel_acceleration = match actions.driver {
            Some(torque) => (torque - omega_sw * p.steering_wheel_damping - bar.torque) * self.inverse_wheel_inertia,
            None => zero,
        };
        let column_acceleration = (bar.torque - omega_c * self.column_damping - column_friction + hand.delivered) * self.inverse_column_inertia;
        let rotor_rates = match hand.rotor_acceleration {
            Some(acceleration) => (y[slot::MOTOR_SPEED], Some(acceleration)),
            None => (omega_c * motor.reduction, None),
        };
        let rack_rotor = match road.rotor_acceleration {
            Some(acceleration) => (y[slot::RACK_MOTOR_SPEED], Some(acceleration)),
            None => (y[slot::RACK_VELOCITY] * sbw.rack_rotor_scale, None),
        };
        ColumnBalance {
            wheel_acceleration,
            column_speed: omega_c,
            column_acceleration,
            assist_rate,
            sensor_rate,
            torsion_bar_torque: bar.torque,
            assist_torque: hand.motor_torque * motor.reduction,
            motor_torque: hand.motor_torque,
            sensor_torque,
            gear_friction: hand.gear_friction,
            rotor_rates,
            rack: road.rack,
            by_wire: Some(ByWireBalance {
                wheel_angle_command: road.command.road_wheel_angle,
                rack_position_command: road.command.rack_position,
                force_estimate,
                feel_torque,
                rack_motor_torque: road.motor_torque,
                rotor_rates: rack_rotor,
                loop_rates: road.loop_rates,
            }),
        }
    }

    /// The rack's acceleration with no gear on it (the column cut): the rack motor's force,
    /// damping, friction, the kingpin moments through the linkage and the end stops.
    #[inline]
    fn free_rack_balance<T: Real>(&self, terms: &RackTerms<T>, s: T, s_dot: T, moments: (T, T), motor_force: T, friction: T) -> RackBalance<T> {
        let force = motor_force - s_dot * self.rack_damping - friction + terms.external_force(moments) + self.stop_force(s, s_dot)
            - terms.slope_force(s_dot);
        RackBalance { acceleration: force * terms.inverse_inertia(), gear_torque: T::from(0.0) }
    }

    /// The state at rest with the column cut and the steering wheel at `theta_sw`: the rack
    /// on its command, held there by the rack loop against the kingpin moments (its
    /// integrator carrying the load), the hand-wheel motor delivering the feel torque of that
    /// load, the column where the torsion bar carries it.
    pub(super) fn by_wire_rest(&self, sbw: &ByWire, law: &AssistLaw, motor: &Motor, steering_wheel_angle: f64, loads: &Loads) -> Result<State, StepError> {
        let values = LoadValues {
            left: loads.left,
            right: loads.right,
            vehicle_speed: loads.vehicle_speed,
            external: loads.external_assist,
            road_wheel_angle_external: loads.road_wheel_angle_external,
            feel_torque_external: loads.feel_torque_external,
        };
        let clutch = Clutch::default();
        let at = sbw.at_speed(values.vehicle_speed);
        let command = self.command(sbw, steering_wheel_angle, &values, &at.law, &clutch, 0.0);
        let s = command.rack_position;
        if !(s.is_finite() && self.linkage.closes_at(s)) {
            return Err(StepError::NonFinite);
        }
        let load = self.linkage.kinematics(s).rack_force(loads.left, loads.right) + self.stop_force(s, 0.0);
        let mut y = State { steering_wheel_angle, column_angle: steering_wheel_angle, rack_position: s, ..State::default() }.to_vector();
        for (i, x) in LOOP_SLOTS.into_iter().zip(sbw.rack_loop.start(s, 0.0, load)) {
            y[i] = x;
        }
        // The rack motor holds the load: its force is the loop's at rest, nothing to accelerate.
        let force_estimate = -load;
        let feel_torque = self.feel_torque(sbw, &y, &command, force_estimate, &values, &at, &clutch, &Bristles::of(&y));
        let delivered = motor.deliver(feel_torque / motor.reduction, 0.0) * motor.reduction;
        // The column rests where the torsion bar carries what the motor delivers.
        let theta_c = steering_wheel_angle + delivered / self.parameters.torsion_bar_stiffness;
        y[slot::COLUMN_ANGLE] = theta_c;
        y[slot::ASSIST] = if law.time_constant > 0.0 { feel_torque } else { 0.0 };
        y[slot::SENSOR] = if self.inverse_sensor_time_constant > 0.0 { self.torsion_bar(steering_wheel_angle - theta_c, 0.0).measured } else { 0.0 };
        // Compliant gears wound by what they carry, beyond half their play.
        let wound = |m: &Motor, shaft: f64, torque: f64| match m.gear {
            MotorGear::Rigid => shaft * m.reduction,
            MotorGear::Compliant(mesh) => {
                let windup = if torque == 0.0 { 0.0 } else { torque / mesh.stiffness + torque.signum() * mesh.gap };
                (shaft + windup) * m.reduction
            }
        };
        y[slot::MOTOR_ANGLE] = wound(motor, theta_c, delivered);
        y[slot::RACK_MOTOR_ANGLE] = wound(&sbw.rack_motor, s / self.gear.pinion_radius, -load * self.gear.pinion_radius);
        self.settle_dependents(&mut y, &clutch);
        // Loads a double cannot carry through the linkage (moments of 1e308 each way) give
        // no rest: refused, as the mechanical rest refuses them, not a state with a NaN.
        let rest = State::from_vector(&y);
        if !rest.is_finite() {
            return Err(StepError::NonFinite);
        }
        Ok(rest)
    }

    /// The clutch after `closed` is asked of it at state `y` (full, `f64`): closing takes
    /// the joints' offset; opening re-bases the law where the wheels stand and lets the rack
    /// loop take the rack over as it moves, under the load it carries (its states in `y`
    /// set so: no jump in the command or the loop's force). Unchanged when it already is so,
    /// and in the mechanical architecture.
    pub(in crate::model) fn clutch_after(&self, y: &mut Full<f64>, clutch: &Clutch, closed: bool, loads: &Loads) -> Clutch {
        let Some(sbw) = &self.by_wire else { return *clutch };
        if clutch.closed == closed {
            return *clutch;
        }
        let (s, s_dot) = (y[slot::RACK_POSITION], y[slot::RACK_VELOCITY]);
        if closed {
            let (joints, _) = self.joints_on_rack(s);
            return Clutch { closed, offset: y[slot::COLUMN_ANGLE] - joints, rebase: clutch.rebase };
        }
        let (left, right) = self.wheel_angles(s);
        let wheel_angle = 0.5 * (left + right);
        let speed = loads.vehicle_speed;
        let rebase = if sbw.external_command { clutch.rebase } else { y[slot::WHEEL_ANGLE] - Self::law_inverse(&sbw.law, wheel_angle, speed) };
        let load = self.linkage.kinematics(s).rack_force(loads.left, loads.right) + self.stop_force(s, s_dot);
        for (i, x) in LOOP_SLOTS.into_iter().zip(sbw.rack_loop.start(s, s_dot, load)) {
            y[i] = x;
        }
        Clutch { closed, offset: 0.0, rebase }
    }

    /// The joints' input angle and kinematics for the outputs at state `y` under `clutch`:
    /// carried by the rack with the column cut, the column's less the offset clutched.
    #[inline]
    pub(in crate::model) fn joints_shown<T: Real>(&self, y: &Full<T>, column_angle: T, clutch: &Clutch) -> CardanKinematics<T> {
        if self.is_cut(clutch) {
            self.joints_on_rack(y[slot::RACK_POSITION]).1
        } else {
            self.cardan.kinematics(column_angle - self.joint_offset(clutch))
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::model::dynamics::testing::system_with;
    use crate::model::states::Clutch;
    use crate::model::{Drive, Loads, Parameters, State, SteeringSystem};

    /// Steer-by-wire with the defaults.
    fn by_wire(p: &mut Parameters) {
        p.architecture = 1.0;
    }

    fn angle(angle: f64, speed: f64) -> Drive {
        Drive::Angle { angle, speed, acceleration: 0.0 }
    }

    /// With the column cut the rack follows the ratio law: held at a steering-wheel angle,
    /// the mean road-wheel angle settles at that angle over the ratio.
    #[test]
    fn the_rack_settles_where_the_ratio_law_puts_the_wheels() {
        let system = system_with(by_wire);
        let loads = Loads::default();
        let mut state = system.rest_state(0.0, &loads).unwrap();
        let h = 1e-3;
        for k in 0..3000 {
            let theta = (0.6 * k as f64 * h).min(0.6);
            state = system.step(&state, angle(theta, if theta < 0.6 { 0.6 } else { 0.0 }), &loads, h).unwrap();
        }
        let out = system.outputs(&state, angle(0.6, 0.0), &loads);
        let ratio = system.parameters().ratio;
        assert!((out.wheel_angle_mean - 0.6 / ratio).abs() < 1e-9, "{} vs {}", out.wheel_angle_mean, 0.6 / ratio);
        assert!((out.by_wire_ratio - ratio).abs() < 1e-6 * ratio, "{}", out.by_wire_ratio);
        assert!(out.tracking_error.abs() < 1e-9 && (out.road_wheel_angle_command - 0.6 / ratio).abs() < 1e-15);
        // The joints ride on the rack: their output shaft is the pinion.
        assert!((out.output_angle - out.pinion_angle).abs() < 1e-12, "{} vs {}", out.output_angle, out.pinion_angle);
    }

    /// A vehicle speed with a rate over the step reaches the speed-dependent law and the feel
    /// at each stage (their speed factors are taken once per internal step only when the speed
    /// holds): across the law's blend, one 10 ms step with the speed's rate lands where a
    /// thousand 10 us steps with the speed held at each one's midpoint land, far closer than
    /// the step with the speed held at its start.
    #[test]
    fn a_speed_with_a_rate_reaches_the_law_and_the_feel_within_the_step() {
        let system = system_with(|p| {
            by_wire(p);
            p.ratio_law = 1.0;
        });
        let (theta, v0, rate, dt) = (0.6, 10.0, 400.0, 0.01);
        let start = system.rest_state(theta, &Loads { vehicle_speed: v0, ..Loads::default() }).unwrap();
        let ramped = system.step(&start, angle(theta, 0.0), &Loads { vehicle_speed: v0, vehicle_speed_rate: rate, ..Loads::default() }, dt).unwrap();
        let held = system.step(&start, angle(theta, 0.0), &Loads { vehicle_speed: v0, ..Loads::default() }, dt).unwrap();
        let (mut fine, n) = (start, 1000);
        let h = dt / n as f64;
        for k in 0..n {
            let loads = Loads { vehicle_speed: v0 + rate * (k as f64 + 0.5) * h, ..Loads::default() };
            fine = system.step(&fine, angle(theta, 0.0), &loads, h).unwrap();
        }
        for (name, of) in [("rack position", (|s: &State| s.rack_position) as fn(&State) -> f64), ("column speed", |s: &State| s.column_speed)] {
            let (ramp_error, held_error) = ((of(&ramped) - of(&fine)).abs(), (of(&held) - of(&fine)).abs());
            assert!(held_error > 0.0 && ramp_error < 0.05 * held_error, "{name}: {ramp_error:e} with the rate, {held_error:e} held");
        }
    }

    /// The feel's twist damping (`sbw.feelTwistDamping` c_tw) with the column cut: a pure
    /// twist rate, the steering wheel and the column otherwise at rest, puts exactly
    /// `c_tw (omega_sw - omega_c)` on the column through the hand-wheel motor (the column's
    /// acceleration rises by that over the column's inertia with the rotor,
    /// `J_c = column.inertia + N^2 motor.inertia`) and nothing on the steering wheel; a
    /// common rotation of both, nothing at all. Through the current loop's lag it is the lag's
    /// rate that takes it (`c_tw (omega_sw - omega_c) / tau`); the exact directional
    /// derivatives and the outputs carry it; clutched it is gone (the column assist).
    #[test]
    fn the_twist_damping_puts_the_twist_rate_on_the_column_alone() {
        use crate::model::states::{slot, Direction};
        use crate::model::Steer;
        let c = 0.4;
        let with = |c_tw: f64, lag: f64| {
            system_with(move |p| {
                by_wire(p);
                p.assist_type = 1.0;
                p.assist_time_constant = lag;
                p.feel_friction = 0.0;
                p.feel_twist_damping = c_tw;
            })
        };
        let loads = Loads::default();
        let torque = Steer::Torque(0.0);
        for lag in [0.0, 0.005] {
            let (off, on) = (with(0.0, lag), with(c, lag));
            let p = on.parameters();
            let column = p.column_inertia + p.motor.reduction * p.motor.reduction * p.motor.inertia;
            let rest = off.rest_state(0.0, &loads).unwrap();
            assert_eq!(rest, on.rest_state(0.0, &loads).unwrap(), "at rest the twist rate is 0");
            let anchors = off.anchors(&rest);
            let at = |omega_sw: f64, omega_c: f64| {
                let mut x = off.continuous_state(&rest);
                (x[slot::WHEEL_SPEED], x[slot::COLUMN_SPEED]) = (omega_sw, omega_c);
                x
            };
            for (omega_sw, omega_c) in [(1.0, 0.0), (-0.6, 0.0), (0.0, 0.5), (0.9, -0.3)] {
                let x = at(omega_sw, omega_c);
                let (a, b) = (off.state_derivatives(&x, &anchors, torque, &loads), on.state_derivatives(&x, &anchors, torque, &loads));
                let twist = c * (omega_sw - omega_c);
                assert_eq!(a[slot::WHEEL_SPEED].to_bits(), b[slot::WHEEL_SPEED].to_bits(), "nothing on the wheel");
                if lag == 0.0 {
                    let on_column = (b[slot::COLUMN_SPEED] - a[slot::COLUMN_SPEED]) * column;
                    assert!((on_column - twist).abs() < 1e-12 * twist.abs(), "{omega_sw}, {omega_c}: {on_column} vs {twist}");
                } else {
                    // The lag holds the motor's torque at the instant; its rate takes the demand.
                    assert_eq!(a[slot::COLUMN_SPEED].to_bits(), b[slot::COLUMN_SPEED].to_bits());
                    let rate = (b[slot::ASSIST] - a[slot::ASSIST]) * lag;
                    assert!((rate - twist).abs() < 1e-12 * twist.abs(), "{omega_sw}, {omega_c}: {rate} vs {twist}");
                }
                // The output sbw.feelTorque, what the motor is asked for, has it.
                let (fa, fb) = (off.continuous_outputs(&x, &anchors, torque, &loads), on.continuous_outputs(&x, &anchors, torque, &loads));
                assert!((fb.feel_torque - fa.feel_torque - twist).abs() < 1e-12, "{} vs {}", fb.feel_torque, fa.feel_torque);
                // A common rotation at the column's speed: no twist, nothing changes.
                let x = at(omega_c, omega_c);
                let (a, b) = (off.state_derivatives(&x, &anchors, torque, &loads), on.state_derivatives(&x, &anchors, torque, &loads));
                assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "a common rotation at {omega_c} rad/s");
            }
            // The exact directional derivatives: along the steering wheel's speed the column's
            // acceleration (or the lag's rate) takes c_tw / J_c (c_tw / tau) more, along the
            // column's speed as much less; the wheel's the same; the feel torque's c_tw.
            let x = at(0.2, 0.1);
            for (j, sign) in [(slot::WHEEL_SPEED, 1.0), (slot::COLUMN_SPEED, -1.0)] {
                let mut direction = Direction::default();
                direction.state[j] = 1.0;
                let (ra, oa) = off.continuous_directional_derivative(&x, &anchors, torque, &loads, &direction);
                let (rb, ob) = on.continuous_directional_derivative(&x, &anchors, torque, &loads, &direction);
                assert_eq!(ra[slot::WHEEL_SPEED], rb[slot::WHEEL_SPEED]);
                let (k, expected) = if lag == 0.0 { (slot::COLUMN_SPEED, sign * c / column) } else { (slot::ASSIST, sign * c / lag) };
                assert!((rb[k] - ra[k] - expected).abs() < 1e-12 * expected.abs(), "state {j}: {} vs {expected}", rb[k] - ra[k]);
                assert!((ob.feel_torque - oa.feel_torque - sign * c).abs() < 1e-14);
            }
            // Clutched, the hand-wheel motor is the column assist: the twist damping is gone.
            let closed = Loads { clutch: true, ..loads };
            let rest = off.rest_state(0.0, &closed).unwrap();
            let (x, anchors) = (off.continuous_state(&rest), off.anchors(&rest));
            let mut x = x;
            (x[slot::WHEEL_SPEED], x[slot::COLUMN_SPEED]) = (1.0, 0.0);
            let (a, b) = (off.state_derivatives(&x, &anchors, torque, &closed), on.state_derivatives(&x, &anchors, torque, &closed));
            assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "clutched");
        }
    }

    /// Architecture 0 has no steer-by-wire part, and ignores the clutch input.
    #[test]
    fn the_mechanical_architecture_ignores_the_clutch() {
        let system = system_with(|_| {});
        assert!(system.by_wire().is_none());
        let closed = Loads { clutch: true, ..Loads::default() };
        let state = system.rest_state(0.3, &Loads::default()).unwrap();
        let a = system.step(&state, angle(0.3, 0.1), &Loads::default(), 1e-3).unwrap();
        let b = system.step(&state, angle(0.3, 0.1), &closed, 1e-3).unwrap();
        assert_eq!(a, b);
    }

    /// The inverses: the joints' input for an output angle, the rack for a wheel angle.
    #[test]
    fn the_joints_and_the_linkage_invert_exactly() {
        let system = system_with(by_wire);
        for theta in [-7.0, -2.0, -0.3, 0.0, 0.4, 3.3, 8.0] {
            let output = system.cardan().drive_kinematics(theta).output_angle;
            assert!((system.joint_input_angle(output) - theta).abs() < 1e-12, "{theta}");
        }
        for s in [-0.07, -0.02, 0.0, 0.013, 0.07] {
            let mean = system.linkage().kinematics(s).mean_angle();
            assert!((system.linkage().rack_position_for_mean_angle(mean) - s).abs() < 1e-14, "{s}");
        }
    }

    /// The clutch closes mid-turn at speed: no wheel angle jumps, the joints take the offset
    /// (the gear closes unwound), and the clutched system is the mechanical one with column
    /// EPS through the joints: undamped without inputs its energy stays (RK4's drift aside),
    /// and with the frictions on it never rises (DESIGN.md 5's passivity test).
    #[test]
    fn the_clutch_closes_mid_turn_without_a_jump_and_the_mechanics_are_passive_after() {
        for friction in [false, true] {
            let system = system_with(|p| {
                by_wire(p);
                // A quick ratio, far from the joints' 15: the law builds up an offset.
                p.ratio = 8.0;
                p.assist_gain = 0.0;
                p.assist_time_constant = 0.0;
                p.steering_wheel_damping = 0.0;
                p.gear_damping = 0.0;
                p.rack_damping = 0.0;
                p.torsion_bar_damping = 0.0;
                p.column_damping = 0.0;
                p.motor.damping = 0.0;
                p.rack_motor.damping = 0.0;
                p.torsion_bar_max_twist = 1.0;
                p.stop_damping = 0.0;
                if friction {
                    p.column_friction_torque = 0.3;
                    p.rack_friction_force = 100.0;
                }
            });
            let open = Loads::default();
            let mut state = system.rest_state(0.0, &open).unwrap();
            let h = 1e-4;
            // Turning at 2 rad/s through 1 rad.
            for k in 0..5000 {
                state = system.step(&state, angle(2.0 * k as f64 * h, 2.0), &open, h).unwrap();
            }
            let before = system.outputs(&state, angle(1.0, 2.0), &open);
            let closed = Loads { clutch: true, ..open };
            let hands_off = Drive::Torque { torque: 0.0, rate: 0.0 };
            let next = system.step(&state, hands_off, &closed, h).unwrap();
            assert!(next.clutch.closed);
            // The offset puts the joints where the rack has them: the gear is unwound at closure.
            let joints = system.joint_input_angle(system.gear().pinion_angle(state.rack_position));
            assert!((next.clutch.offset - (state.column_angle - joints)).abs() < 1e-15);
            assert!(next.clutch.offset.abs() > 0.1, "the law built up an offset: {}", next.clutch.offset);
            let after = system.outputs(&next, hands_off, &closed);
            // One step's motion at the wheels' speed, no more.
            let step_motion = 2.0 / 8.0 * h;
            for (b, a) in [(before.wheel_angle_left, after.wheel_angle_left), (before.wheel_angle_right, after.wheel_angle_right)] {
                assert!((a - b).abs() < 1.5 * step_motion, "a wheel jumped from {b} to {a}");
            }
            let mut state = next;
            let (mut last, start) = (system.energy(&state), system.energy(&state));
            let mut worst: f64 = 0.0;
            for _ in 0..20_000 {
                state = system.step(&state, hands_off, &closed, h).unwrap();
                let e = system.energy(&state);
                if friction {
                    assert!(e <= last + 1e-9 * start, "energy rose from {last} to {e}");
                }
                worst = worst.max((e - start).abs() / start);
                last = e;
            }
            if friction {
                assert!(last < 0.9 * start, "the friction took energy out: {last} of {start}");
            } else {
                assert!(worst < 1e-6, "relative energy drift {worst:e}");
            }
            assert!(state.clutch.closed && state.clutch.offset == next.clutch.offset);
        }
    }

    /// Opening again re-bases the law where the wheels stand: no jump, the command is the
    /// wheels' angle.
    #[test]
    fn the_clutch_opens_without_a_jump() {
        let system = system_with(by_wire);
        let closed = Loads { clutch: true, ..Loads::default() };
        let mut state = system.rest_state(0.0, &closed).unwrap();
        assert!(state.clutch.closed);
        let h = 1e-3;
        for k in 0..1000 {
            state = system.step(&state, angle(0.8 * k as f64 * h, 0.8), &closed, h).unwrap();
        }
        let open = Loads::default();
        let shown = system.outputs(&state, angle(0.8, 0.0), &open);
        let before = system.outputs(&state, angle(0.8, 0.0), &closed);
        assert!((shown.road_wheel_angle_command - before.wheel_angle_mean).abs() < 1e-12, "{} vs {}", shown.road_wheel_angle_command, before.wheel_angle_mean);
        let next = system.step(&state, angle(0.8, 0.0), &open, h).unwrap();
        assert!(!next.clutch.closed && next.clutch.rebase != 0.0);
        let after = system.outputs(&next, angle(0.8, 0.0), &open);
        assert!((after.wheel_angle_mean - before.wheel_angle_mean).abs() < 1e-4, "{} vs {}", after.wheel_angle_mean, before.wheel_angle_mean);
    }

    /// Inertias each finite whose sum is not (the fuzzer's 1e308s) are refused when the
    /// system is built, naming the variable; the feel law no longer asserts on them.
    #[test]
    fn a_hand_wheel_whose_inertia_does_not_add_up_is_refused_naming_the_variable() {
        let mut p = Parameters::default();
        by_wire(&mut p);
        p.assist_type = 1.0;
        p.steering_wheel_inertia = 1e308;
        p.column_inertia = 1e308;
        let e = SteeringSystem::build(&p).unwrap_err();
        assert_eq!(e.culprit, Some(crate::model::params::ParameterId::SteeringWheelInertia), "{}", e.message);
        assert!(e.message.starts_with("steeringWheel.inertia is refused") && e.message.contains("inf kg.m2"), "{}", e.message);
    }

    /// Kingpin moments whose rack force overflows (each finite, opposite and huge) give no
    /// rest state with the column cut: refused, never a state with a NaN in it (the fuzzer
    /// read one as the loop's integral, through fmi3GetContinuousStates before the end of
    /// initialisation).
    #[test]
    fn a_rest_the_loads_cannot_give_is_refused() {
        let system = system_with(by_wire);
        let loads = Loads { left: 1e308, right: -1e308, ..Loads::default() };
        assert!(system.rest_state(0.0, &loads).is_err());
        assert!(system.rest_state(0.0, &Loads { left: -30.0, right: -20.0, ..Loads::default() }).unwrap().is_finite());
    }

    /// A rack motor whose rotor through its reduction weighs more than a double holds is
    /// refused naming the reduction (the rack loop asserted on it).
    #[test]
    fn a_rack_motor_too_heavy_for_a_double_is_refused_naming_the_variable() {
        let mut p = Parameters::default();
        by_wire(&mut p);
        p.rack_motor.reduction = 1e200;
        let e = SteeringSystem::build(&p).unwrap_err();
        assert!(e.message.starts_with("rackMotor.reduction is refused") && e.message.contains("inf kg"), "{}", e.message);
        assert_eq!(e.culprit.map(|c| c.name()), Some("rackMotor.reduction"));
    }

    /// At rest on centre (the mean wheel angle exactly 0) every output's directional
    /// derivative along every state and input is finite: sbw.ratioActual, 0 there, has a
    /// zero derivative (it divided the angle by a dual zero with a nonzero derivative, NaN).
    #[test]
    fn every_output_has_a_finite_derivative_on_centre() {
        use crate::model::states::{Direction, CONTINUOUS_STATES};
        use crate::model::Steer;
        for clutch in [false, true] {
            let system = system_with(by_wire);
            let loads = Loads { clutch, ..Loads::default() };
            let rest = system.rest_state(0.0, &loads).unwrap();
            let (x, anchors) = (system.continuous_state(&rest), system.anchors(&rest));
            for j in 0..CONTINUOUS_STATES {
                let mut direction = Direction::default();
                direction.state[j] = 1.0;
                for steer in [Steer::Torque(0.0), Steer::Angle(0.0)] {
                    let (rates, outputs) = system.continuous_directional_derivative(&x, &anchors, steer, &loads, &direction);
                    assert!(outputs.is_finite() && rates.iter().all(|r| r.is_finite()), "clutch {clutch}, state {j}: {outputs:?}");
                }
            }
        }
    }

    /// A saved clutch travels in the state: a state closed mid-turn stepped on is what the
    /// one it was copied from steps to.
    #[test]
    fn the_clutch_is_part_of_the_state() {
        let system = system_with(by_wire);
        let state = State { clutch: Clutch { closed: true, offset: 0.2, rebase: 0.0 }, ..system.rest_state(0.0, &Loads::default()).unwrap() };
        let loads = Loads { clutch: true, ..Loads::default() };
        let a = system.step(&state, angle(0.0, 0.0), &loads, 1e-3).unwrap();
        assert_eq!(a.clutch, state.clutch);
        let _: &SteeringSystem = &system;
    }
}
