//! Steer-by-wire's equations (DESIGN.md 11): its modes for the internal step, the road side
//! (ratio law, rack loop, rack motor), the feel at the hand wheel, the rest state and the
//! clutch (the parts they run on: the parent module).

use crate::model::assist::AssistLaw;
use crate::model::cardan::CardanKinematics;
use crate::model::motor::{Motor, MotorGear};
use crate::model::params::{MotorId, MotorParameter, ParameterId};
use crate::model::scalar::Real;
use crate::model::states::{slot, Clutch};
use crate::model::steer_by_wire::{FeelInputs, RackCommand, RackLoopInputs, RatioLaw, RACK_LOOP_STATES};

use crate::model::dynamics::actuator::Mount;
use crate::model::dynamics::column::{Actions, Bristles, ColumnBalance};
use crate::model::dynamics::inputs::{LoadValues, Loads};
use crate::model::dynamics::rack::{RackBalance, RackTerms};
use crate::model::dynamics::state::{Full, State};
use crate::model::dynamics::stepping::StepError;
use crate::model::dynamics::system::SteeringSystem;

use super::{ByWire, ByWireBalance, LOOP_SLOTS};

/// Newton iterations for the joints' inverse.
const INVERSE_ITERATIONS: usize = 60;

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
    pub(in crate::model::dynamics) fn by_wire_modes(&self, sbw: &ByWire, lightest_rack: f64, oscillations: &mut Vec<Mode>, contacts: &mut Vec<Mode>, decays: &mut Vec<Mode>) {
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
        let feel = sbw.feel.friction().rates(wheel);
        oscillations.push((feel.0, "sbw.feelFrictionStiffness (the feel friction's bristle)", Some(ParameterId::FeelFrictionStiffness)));
        decays.push((feel.1, "sbw.feelFrictionStiffness (its bristle damping)", Some(ParameterId::FeelFrictionStiffness)));
        let motor = &sbw.rack_motor;
        let body = lightest_rack * p.pinion_radius * p.pinion_radius;
        let bristle = sbw.rack_gear_friction.rates(if motor.gear == MotorGear::Rigid { body } else { motor.reflected_inertia() });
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
    pub(in crate::model::dynamics) fn rack_mount<'a>(&'a self, sbw: &'a ByWire) -> Mount<'a> {
        Mount {
            motor: &sbw.rack_motor,
            location: crate::model::assist::AssistLocation::Rack,
            angle: slot::RACK_MOTOR_ANGLE,
            speed: slot::RACK_MOTOR_SPEED,
            friction: &sbw.rack_gear_friction,
            inverse_level: sbw.inverse_rack_gear_friction_level,
        }
    }

    /// The joints' input angle that puts the output shaft at `theta_o` (the chain's inverse,
    /// Newton on the exact kinematics), rad.
    pub fn joint_input_angle(&self, output_angle: f64) -> f64 {
        let mut theta = output_angle;
        for _ in 0..INVERSE_ITERATIONS {
            let kin = self.cardan.drive_kinematics(theta);
            let step = (output_angle - kin.output_angle) / kin.ratio;
            theta += step;
            if !(step.abs() > 1e-15 * theta.abs().max(1.0)) {
                break;
            }
        }
        theta
    }

    /// The joints carried by the rack at `s`: the output shaft at the pinion's angle, the
    /// input at the chain's inverse of it. Exact in dual numbers (a Newton step in `T` from
    /// the converged `f64` inverse).
    #[inline]
    pub(in crate::model) fn joints_on_rack<T: Real>(&self, rack_position: T) -> (T, CardanKinematics<T>) {
        let output = self.gear.pinion_angle(rack_position);
        let theta0 = self.joint_input_angle(output.re());
        let at = self.cardan.kinematics(T::from(theta0));
        let theta = T::from(theta0) + (output - at.output_angle) / at.ratio;
        (theta, self.cardan.kinematics(theta))
    }

    /// The road-wheel command under `clutch`: the law's at the re-based steering-wheel angle,
    /// or the host's (with the law's gear for the feel), through the linkage's exact inverse
    /// (Newton started from the rack's position `s`, where the command mostly is).
    #[inline]
    fn command<T: Real>(&self, sbw: &ByWire, theta_sw: T, loads: &LoadValues<T>, clutch: &Clutch, rack_position: f64) -> RackCommand<T> {
        let theta = theta_sw - clutch.rebase;
        let speed = loads.vehicle_speed;
        let wheel = if sbw.external_command { loads.road_wheel_angle_external } else { sbw.law.road_wheel_angle(theta, speed) };
        let position = self.linkage.rack_position_for_mean_angle_from(wheel, Some(rack_position));
        // As steer_by_wire::rack_command, with the warm start: the law's gear over the
        // linkage's, zero where the travel's clamp holds the rack.
        let gear = if position.re().abs() >= self.linkage.travel() { T::from(0.0) } else { sbw.law.slope(theta, speed) / self.linkage.rates(position).ratio() };
        RackCommand { road_wheel_angle: wheel, rack_position: position, gear }
    }

    /// [`Self::command`] for stepping (`f64`): the linkage's inverse by Newton on the
    /// tabulated wheel angles and rack terms (the same tables the step and the outputs use,
    /// to 1e-14), started from the rack's position; exact where there is no table.
    #[inline]
    pub(in crate::model::dynamics) fn stepping_command(&self, theta_sw: f64, loads: &LoadValues<f64>, clutch: &Clutch, rack_position: f64) -> RackCommand<f64> {
        let Some(sbw) = &self.by_wire else { unreachable!("steer-by-wire only") };
        let tables = self.tables.0.as_ref().map(|t| &t.rack);
        let (Some(wheels), Some(terms)) = (tables.and_then(|t| t.wheels.as_ref()), tables.and_then(|t| t.terms.as_ref())) else {
            return self.command(sbw, theta_sw, loads, clutch, rack_position);
        };
        let theta = theta_sw - clutch.rebase;
        let speed = loads.vehicle_speed;
        let wheel = if sbw.external_command { loads.road_wheel_angle_external } else { sbw.law.road_wheel_angle(theta, speed) };
        let (low, high) = self.linkage.mean_angle_range();
        let travel = self.linkage.travel();
        if wheel <= low || wheel >= high {
            return RackCommand { road_wheel_angle: wheel, rack_position: if wheel <= low { -travel } else { travel }, gear: 0.0 };
        }
        let mut s = rack_position.clamp(-travel, travel);
        let mut rate = 0.0;
        for _ in 0..INVERSE_ITERATIONS {
            let (Some([left, right]), Some(t)) = (wheels.at(s), terms.at(s)) else {
                return self.command(sbw, theta_sw, loads, clutch, rack_position);
            };
            rate = 0.5 * (t[0] + t[1]);
            let step = (wheel - 0.5 * (left + right)) / rate;
            s = (s + step).clamp(-travel, travel);
            if !(step.abs() > 1e-15 * travel) {
                break;
            }
        }
        RackCommand { road_wheel_angle: wheel, rack_position: s, gear: sbw.law.slope(theta, speed) / rate }
    }

    /// The rack loop's states in the full state `y`.
    #[inline]
    fn loop_state<T: Real>(y: &Full<T>) -> [T; RACK_LOOP_STATES] {
        LOOP_SLOTS.map(|i| y[i])
    }

    /// The road side with the column cut: the rack motor driven by the rack loop toward the
    /// command, within its envelope (the loop's limit: the torque the motor can give in the
    /// demand's direction at its rotor's speed, through its reduction, at the rack).
    #[inline]
    fn road_side<T: Real>(&self, sbw: &ByWire, y: &Full<T>, terms: &RackTerms<T>, bristles: &Bristles<T>, rack_friction: T, actions: &Actions<T>) -> RoadSide<T> {
        let (s, s_dot) = (y[slot::RACK_POSITION], y[slot::RACK_VELOCITY]);
        let command = match &actions.command {
            Some(command) => *command,
            None => self.command(sbw, y[slot::WHEEL_ANGLE], &actions.loads, &actions.clutch, s.re()),
        };
        let motor = &sbw.rack_motor;
        let r_p = self.gear.pinion_radius;
        let rotor_speed = self.rack_rotor_of(y).1;
        let inputs = RackLoopInputs { command: command.rack_position, position: s, velocity: s_dot };
        let out = sbw.rack_loop.control(&inputs, &Self::loop_state(y), |demand| motor.torque_limit(demand, rotor_speed) * (motor.reduction / r_p));
        let kin = CardanKinematics { intermediate_angle: T::from(0.0), output_angle: T::from(0.0), ratio: T::from(1.0) };
        let actuation = self.actuate(&self.rack_mount(sbw), y, &kin, out.force * r_p, bristles.rack_gear);
        let rack = self.free_rack_balance(terms, s, s_dot, actions.moments, actuation.delivered * (1.0 / r_p), rack_friction);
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
    /// bristle, would hunt (a limit cycle near centre).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn feel_torque<T: Real>(&self, sbw: &ByWire, y: &Full<T>, command: &RackCommand<T>, force_estimate: T, loads: &LoadValues<T>, clutch: &Clutch, bristles: &Bristles<T>) -> T {
        if sbw.external_feel {
            return loads.feel_torque_external;
        }
        let speed = loads.vehicle_speed;
        sbw.feel
            .torque(&FeelInputs {
                steering_wheel_angle: y[slot::COLUMN_ANGLE] - clutch.rebase,
                steering_wheel_speed: y[slot::COLUMN_SPEED],
                vehicle_speed: speed,
                rack_force: force_estimate,
                gear: command.gear,
                full_lock_angle: sbw.law.full_lock_steering_wheel_angle(speed, sbw.full_lock_wheel_angle),
                friction_deflection: bristles.feel,
            })
            .total
    }

    /// The steering-wheel angle at which the law commands `wheel_angle` at speed `V` (Newton
    /// on the law, odd and rising in the angle), rad.
    fn law_inverse(law: &RatioLaw, wheel_angle: f64, speed: f64) -> f64 {
        let mut theta = wheel_angle / law.slope(0.0, speed);
        for _ in 0..INVERSE_ITERATIONS {
            let slope = law.slope(theta, speed);
            if !(slope > 0.0) {
                break;
            }
            let step = (wheel_angle - law.road_wheel_angle(theta, speed)) / slope;
            theta += step;
            if !(step.abs() > 1e-15 * theta.abs().max(1.0)) {
                break;
            }
        }
        theta
    }

    /// The column's balance with the column cut or clutched (see the module's comment).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(in crate::model::dynamics) fn by_wire_column<T: Real>(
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
                None => (y[slot::RACK_VELOCITY] * (sbw.rack_motor.reduction / self.gear.pinion_radius), None),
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
        let force_estimate = road.delivered * (1.0 / self.gear.pinion_radius) - road.rack.acceleration * sbw.rotor_mass;
        let feel_torque = self.feel_torque(sbw, y, &road.command, force_estimate, &actions.loads, &actions.clutch, bristles);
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
            None => (y[slot::RACK_VELOCITY] * (sbw.rack_motor.reduction / self.gear.pinion_radius), None),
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
    pub(in crate::model::dynamics) fn by_wire_rest(&self, sbw: &ByWire, law: &AssistLaw, motor: &Motor, steering_wheel_angle: f64, loads: &Loads) -> Result<State, StepError> {
        let values = LoadValues {
            left: loads.left,
            right: loads.right,
            vehicle_speed: loads.vehicle_speed,
            external: loads.external_assist,
            road_wheel_angle_external: loads.road_wheel_angle_external,
            feel_torque_external: loads.feel_torque_external,
        };
        let clutch = Clutch::default();
        let command = self.command(sbw, steering_wheel_angle, &values, &clutch, 0.0);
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
        let feel_torque = self.feel_torque(sbw, &y, &command, force_estimate, &values, &clutch, &Bristles::of(&y));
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
        Ok(State::from_vector(&y))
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
