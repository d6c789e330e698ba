//! The steering system as built from its parameters: its parts (the Cardan joints, the rack
//! and pinion, the linkage, the assist and the frictions), the checks a set of parameters
//! must pass together, and the internal step its fastest mode allows.

use std::sync::Arc;

use crate::model::assist::{AssistLaw, AssistLocation, Boost};
use crate::model::boost_map::BoostMap;
use crate::model::cardan::DoubleCardan;
use crate::model::contact::Gap;
use crate::model::friction::Friction;
use crate::model::gear::RackAndPinion;
use crate::model::linkage::TieRodLinkage;
use crate::model::motor::{Motor, MotorGear};
use crate::model::steer_by_wire::RatioMap;
use crate::model::params::{MotorId, MotorParameter, ParameterError, ParameterId, Parameters};

use super::by_wire_parts::{by_wire_of, ByWire};
use super::tables::Tables;

/// The longest internal integration step, s. A communication step longer than this is
/// split into equal substeps; stiff parameter sets shorten it further (see
/// [`SteeringSystem::max_internal_step`]).
pub const MAX_INTERNAL_STEP: f64 = 1.0e-3;

/// The shortest internal step a parameter set may demand, s: stiffer systems are refused
/// (their fastest mode would be above 4e6 rad/s, far outside any steering system).
pub const MIN_INTERNAL_STEP: f64 = 1.0e-7;

/// The largest `|h lambda|` allowed for the fastest oscillation of the system. RK4 is
/// stable up to 2.8 on the imaginary axis; at 0.4 its error per step is still of order 1e-5
/// of the mode's amplitude.
const MAX_STEP_TIMES_RATE: f64 = 0.4;

/// The largest `|h lambda|` allowed for the oscillation of a stop while it is in contact (the
/// rack's end stops, the torsion bar's stop): engaged now and then and briefly, where RK4's
/// error of about 1 % per step at `|h lambda| = 1` is a small part of a short contact, and its
/// stability (to 2.8) is what matters; a stiffer stop would otherwise shorten every step of a
/// run that never touches it.
const MAX_STEP_TIMES_CONTACT: f64 = 1.0;

/// The largest `h lambda` allowed for the fastest decay (a damping rate, the assist's lag).
/// RK4 is stable to 2.78 on the negative real axis; at 1 it damps a decaying mode by 0.375
/// per step where the exact solution gives 0.368: a mode that is gone within a few steps
/// either way.
const MAX_STEP_TIMES_DECAY: f64 = 1.0;

/// Presliding deflection of the motor gear's friction at the driven shaft, rad: its bristle
/// stiffness is its largest level over this (a worm mesh's asperities; the column friction's
/// default, 0.5 N.m over 2000 N.m/rad, presets a quarter of this).
pub const GEAR_PRESLIDING: f64 = 1e-3;

/// Damping ratio of the torsion bar's stop on the steering wheel, and the twist beyond the
/// stop over which its damping comes in (rad): a stop as force-continuous as the rack's.
const TORSION_STOP_DAMPING_RATIO: f64 = 0.3;
const TORSION_STOP_RAMP: f64 = 2e-3;

/// A steering system with validated parameters. Build it with [`SteeringSystem::build`];
/// [`SteeringSystem::tabulated`] adds the tables that make stepping cheap.
#[derive(Debug, Clone, PartialEq)]
pub struct SteeringSystem {
    pub(in crate::model) parameters: Parameters,
    pub(in crate::model) cardan: DoubleCardan,
    pub(super) gear: RackAndPinion,
    pub(super) linkage: TieRodLinkage,
    /// The power assist, if any (then the column has a torsion bar and the assist a motor).
    pub(in crate::model) assist: Option<AssistLaw>,
    /// The assist's motor and gear (with an assist).
    pub(in crate::model) motor: Option<Motor>,
    pub(super) column_friction: Friction,
    pub(super) rack_friction: Friction,
    /// The motor gear's load friction, its bristle at the largest level
    /// ([`Motor::largest_gear_friction`]): the force scales with the level the motor's
    /// torque sets, a load-independent presliding (LuGre with a varying normal load).
    pub(super) gear_friction: Friction,
    /// `1 / largest level` of the gear friction (0 without it).
    pub(super) inverse_gear_friction_level: f64,
    /// The torsion bar's stop beyond `torsionBar.maxTwist`, if it has one.
    pub(super) torsion_stop: Option<Gap>,
    /// `1 / J_sw` and `1 / J_c`, for the equations of motion; the column's with a rigid
    /// motor gear on it, the rotor's `N^2 J_m` included.
    pub(super) inverse_wheel_inertia: f64,
    pub(super) inverse_column_inertia: f64,
    /// The column's damping to ground, the rigid motor's `N^2 c_m` included on it.
    pub(super) column_damping: f64,
    /// The rigid pinion motor's `N^2 J_m` and `N^2 c_m` at the output shaft (zeros
    /// otherwise): the column sees them through the joints, as `i_u^2` of them.
    pub(super) pinion_inertia: f64,
    pub(super) pinion_damping: f64,
    /// The rack's own mass and damping, with a rigid rack motor's `N^2 J_m / r_p^2` and `N^2
    /// c_m / r_p^2`.
    pub(super) rack_mass: f64,
    pub(super) rack_damping: f64,
    /// `1 / torqueSensor.timeConstant` (0: the sensor has no filter).
    pub(super) inverse_sensor_time_constant: f64,
    pub(super) max_internal_step: f64,
    pub(super) tables: Tables,
    /// Steer-by-wire's parts (`steering.architecture` 1): the rack motor, the ratio law, the
    /// rack loop, the feel. The assist law is then the hand-wheel motor's column law.
    pub(in crate::model) by_wire: Option<ByWire>,
}

/// The rack and pinion the parameters describe.
fn gear_of(p: &Parameters, variable_ratio: bool) -> RackAndPinion {
    if variable_ratio {
        RackAndPinion::with_variable_ratio(
            p.pinion_radius,
            p.gear_stiffness,
            p.gear_damping,
            p.pinion_radius_end,
            p.variable_ratio_start,
            p.variable_ratio_end,
        )
    } else {
        RackAndPinion::new(p.pinion_radius, p.gear_stiffness, p.gear_damping)
    }
}

/// The assist law the parameters describe, if `assist.type` asks for one: its boost from
/// `map` when there is one (it replaces gain, dead band and the reference speed's role in
/// the gain), else the law.
fn assist_of(p: &Parameters, map: Option<Arc<BoostMap>>) -> Option<AssistLaw> {
    let location = match p.assist_type as i64 {
        // Steer-by-wire: the hand-wheel motor sits on the lower column, and its law assists
        // there while the clutch is closed.
        _ if p.architecture == 1.0 => AssistLocation::Column,
        1 => AssistLocation::Column,
        2 => AssistLocation::Pinion,
        3 => AssistLocation::Rack,
        _ => return None,
    };
    Some(AssistLaw {
        location,
        boost: map.map_or(Boost::Law { gain: p.assist_gain, deadband: p.assist_deadband }, Boost::Map),
        reference_speed: p.assist_reference_speed,
        max_torque: p.assist_max_torque,
        time_constant: p.assist_time_constant,
        inverse_time_constant: if p.assist_time_constant > 0.0 { 1.0 / p.assist_time_constant } else { 0.0 },
        active_damping: p.assist_active_damping,
        active_return: p.assist_active_return,
    })
}

/// The motor `id` the parameters describe (the assist's or hand-wheel motor, the rack motor).
pub(super) fn motor_of(p: &Parameters, id: MotorId) -> Motor {
    Motor::new(p.motor_parameters(id))
}

/// The rigid motor's rotor where the assist acts: `N^2 J_m` and `N^2 c_m` on the column,
/// on the output shaft (pinion), or on the rack over `r_p^2`; nothing for a compliant gear,
/// whose rotor is a body of its own.
#[derive(Default)]
struct Reflected {
    column: (f64, f64),
    pinion: (f64, f64),
    rack: (f64, f64),
}

fn reflected(law: Option<&AssistLaw>, motor: Option<&Motor>, pinion_radius: f64) -> Reflected {
    let (Some(law), Some(motor)) = (law, motor) else { return Reflected::default() };
    if !motor.gear.is_rigid() {
        return Reflected::default();
    }
    let rotor = (motor.reflected_inertia(), motor.reflected_damping());
    match law.location {
        AssistLocation::Column => Reflected { column: rotor, ..Reflected::default() },
        AssistLocation::Pinion => Reflected { pinion: rotor, ..Reflected::default() },
        AssistLocation::Rack => {
            let r2 = pinion_radius * pinion_radius;
            Reflected { rack: (rotor.0 / r2, rotor.1 / r2), ..Reflected::default() }
        }
    }
}

impl SteeringSystem {
    /// Checks every parameter and the geometry they make, and builds the system.
    pub fn build(parameters: &Parameters) -> Result<SteeringSystem, ParameterError> {
        Self::build_with_map(parameters, None)
    }

    /// [`Self::build`] with the boost from `map` (`assist.boostTable`), if one is given.
    pub fn build_with_map(parameters: &Parameters, map: Option<Arc<BoostMap>>) -> Result<SteeringSystem, ParameterError> {
        Self::build_with_maps(parameters, map, None)
    }

    /// [`Self::build_with_map`] with steer-by-wire's ratio map (`sbw.ratioTable`, law 3).
    pub fn build_with_maps(parameters: &Parameters, map: Option<Arc<BoostMap>>, ratio_map: Option<Arc<RatioMap>>) -> Result<SteeringSystem, ParameterError> {
        let p = parameters;
        p.check_each()?;
        if p.rack_offset == 0.0 {
            return Err(ParameterError {
                message: "linkage.rackOffset = 0 is refused: with the rack on the kingpin line the \
                          knuckle arms have no side to point to"
                    .into(),
                culprit: Some(ParameterId::RackOffset),
            });
        }
        let variable_ratio = p.pinion_radius_end != 0.0 && p.pinion_radius_end != p.pinion_radius;
        if variable_ratio && !(p.variable_ratio_end > p.variable_ratio_start) {
            return Err(ParameterError {
                message: format!(
                    "gear.variableRatioEnd = {} m is refused: the ratio blend must end after it starts \
                     (gear.variableRatioStart = {} m)",
                    p.variable_ratio_end, p.variable_ratio_start
                ),
                culprit: None,
            });
        }
        let linkage = TieRodLinkage::new(
            p.kingpin_distance,
            p.rack_length,
            p.rack_offset,
            p.arm_length,
            p.tie_rod_length,
            p.travel_limit,
        )
        .map_err(|e| ParameterError { message: e.to_string(), culprit: None })?;
        let cardan = DoubleCardan::new(p.bend_angle_1, p.bend_angle_2, p.phase_angle, p.plane_angle, p.initial_angle);
        let gear = gear_of(p, variable_ratio).with_play(p.gear_lash);
        if p.architecture == 1.0 && p.assist_type >= 2.0 {
            return Err(ParameterError {
                message: format!(
                    "assist.type = {} is refused with steering.architecture = 1: in steer-by-wire the hand-wheel motor sits on \
                     the lower column and assists there (0 or 1)",
                    p.assist_type
                ),
                culprit: Some(ParameterId::AssistType),
            });
        }
        let assist = assist_of(p, map);
        let motor = assist.as_ref().map(|_| motor_of(p, MotorId::Hand));
        let on = reflected(assist.as_ref(), motor.as_ref(), p.pinion_radius);
        let column_inertia = p.column_inertia + on.column.0;
        let assisted = assist.is_some();
        let torsion_stop = (assisted && p.torsion_bar_stop_stiffness > 0.0).then(|| {
            let damping = 2.0 * TORSION_STOP_DAMPING_RATIO * (p.torsion_bar_stop_stiffness * p.steering_wheel_inertia).sqrt();
            Gap::new(p.torsion_bar_max_twist, p.torsion_bar_stop_stiffness, damping, TORSION_STOP_RAMP)
        });
        let mut system = SteeringSystem {
            parameters: *p,
            cardan,
            gear,
            linkage,
            assist,
            motor,
            column_friction: Friction::NONE,
            rack_friction: Friction::NONE,
            gear_friction: Friction::NONE,
            inverse_gear_friction_level: 0.0,
            torsion_stop,
            inverse_wheel_inertia: 1.0 / p.steering_wheel_inertia,
            inverse_column_inertia: 1.0 / column_inertia,
            column_damping: p.column_damping + on.column.1,
            pinion_inertia: on.pinion.0,
            pinion_damping: on.pinion.1,
            rack_mass: p.rack_mass + on.rack.0,
            rack_damping: p.rack_damping + on.rack.1,
            inverse_sensor_time_constant: if p.sensor_time_constant > 0.0 { 1.0 / p.sensor_time_constant } else { 0.0 },
            max_internal_step: MAX_INTERNAL_STEP,
            tables: Tables::default(),
            by_wire: None,
        };
        if p.architecture == 1.0 {
            let (low, high) = system.linkage.mean_angle_range();
            let full_lock = high.min(-low);
            let on_centre = system.rack_inertia(&system.linkage.rates(0.0)).0;
            let hand_wheel = p.steering_wheel_inertia + column_inertia;
            if !hand_wheel.is_finite() {
                // Each inertia is finite; their sum (with the rotor through its reduction) may not be.
                let (culprit, name) = if !on.column.0.is_finite() {
                    (ParameterId::Motor(MotorId::Hand, MotorParameter::Reduction), "motor.reduction")
                } else {
                    (ParameterId::SteeringWheelInertia, "steeringWheel.inertia")
                };
                return Err(ParameterError {
                    message: format!(
                        "{name} is refused with steering.architecture = 1: steeringWheel.inertia {}, column.inertia {} and the \
                         hand-wheel motor's rotor through its reduction ({} kg.m2) make a hand wheel of {hand_wheel} kg.m2, \
                         which the feel cannot act on",
                        p.steering_wheel_inertia, p.column_inertia, on.column.0
                    ),
                    culprit: Some(culprit),
                });
            }
            let mut sbw = by_wire_of(p, motor_of(p, MotorId::Rack), ratio_map, on_centre, system.rack_damping, full_lock, hand_wheel)?;
            // The rigid rack motor's rotor rides on the rack.
            system.rack_mass += sbw.rotor_mass;
            system.rack_damping += sbw.rotor_damping;
            let body = if sbw.rack_motor.gear.is_rigid() {
                system.lightest_rack() * p.pinion_radius * p.pinion_radius
            } else {
                sbw.rack_motor.reflected_inertia()
            };
            sbw.set_rack_gear_friction(body, GEAR_PRESLIDING);
            system.by_wire = Some(sbw);
        }
        let column_body = if assisted { column_inertia } else { p.steering_wheel_inertia };
        system.column_friction = Friction::new(p.column_friction_torque, p.column_friction_stiffness, column_body);
        system.rack_friction = Friction::new(p.rack_friction_force, p.rack_friction_stiffness, system.lightest_rack());
        if let Some(motor) = &system.motor {
            let level = motor.largest_gear_friction();
            if level > 0.0 {
                system.gear_friction = Friction::new(level, level / GEAR_PRESLIDING, system.gear_body());
                system.inverse_gear_friction_level = 1.0 / level;
            }
        }
        let (allowed, rate, cause, culprit) = system.fastest_mode();
        system.max_internal_step = MAX_INTERNAL_STEP.min(allowed);
        if system.max_internal_step >= MIN_INTERNAL_STEP {
            Ok(system)
        } else {
            Err(ParameterError {
                message: format!(
                    "the parameters make the steering system too stiff to integrate: its fastest mode, {cause}, \
                     is {rate:.3e} rad/s, which would need internal steps below {MIN_INTERNAL_STEP} s"
                ),
                culprit,
            })
        }
    }

    /// The modes of the linearised system that limit the internal step, each as the step
    /// it allows (s), its rate (1/s), what sets it and the one parameter at fault if one is:
    /// oscillations (the gear mode of two inertias on the gear compliance, with assist the
    /// torsion bar stiffened by the boost and the motor's mesh, the friction bristles) at
    /// `|h lambda| <= MAX_STEP_TIMES_RATE`; the stops in contact at `MAX_STEP_TIMES_CONTACT`;
    /// decays (the dampings, the assist's lag, the
    /// bristle damping) at `|h lambda| <= MAX_STEP_TIMES_DECAY`. Each with the smallest rack
    /// inertia over the travel and the largest shaft and gear ratios. Returns the limiting
    /// one.
    fn fastest_mode(&self) -> (f64, f64, &'static str, Option<ParameterId>) {
        let p = &self.parameters;
        let lightest_rack = self.lightest_rack();
        // i_u peaks at 1 / (cos(beta1) cos(beta2)).
        let ratio = 1.0 / (p.bend_angle_1.cos() * p.bend_angle_2.cos());
        let q2 = self.gear.largest_ratio().powi(2);
        // The lower column with what turns with it, at its lightest (a rigid pinion motor's
        // rotor seen through the joints at their smallest ratio).
        let column_inertia = 1.0 / self.inverse_column_inertia + self.pinion_inertia / (ratio * ratio);
        let shaft_inertia = if self.assist.is_some() { column_inertia } else { p.steering_wheel_inertia };
        let column_bristle = self.column_friction.rates(shaft_inertia);
        let rack_bristle = self.rack_friction.rates(lightest_rack);
        let mut oscillations = vec![
            ((p.gear_stiffness * (ratio * ratio / shaft_inertia + q2 / lightest_rack)).sqrt(), "gear.stiffness on the rack and the column", Some(ParameterId::GearStiffness)),
            (column_bristle.0, "column.frictionStiffness", Some(ParameterId::ColumnFrictionStiffness)),
            (rack_bristle.0, "rack.frictionStiffness", Some(ParameterId::RackFrictionStiffness)),
        ];
        let mut contacts = vec![((p.stop_stiffness / lightest_rack).sqrt(), "rack.stopStiffness on the rack", Some(ParameterId::StopStiffness))];
        let mut decays = vec![
            ((p.rack_damping + p.stop_damping + p.gear_damping * q2) / lightest_rack, "the rack's dampings", None),
            ((p.steering_wheel_damping + p.gear_damping * ratio * ratio) / p.steering_wheel_inertia, "the steering wheel's dampings", None),
            (column_bristle.1, "column.frictionStiffness (its bristle damping)", Some(ParameterId::ColumnFrictionStiffness)),
            (rack_bristle.1, "rack.frictionStiffness (its bristle damping)", Some(ParameterId::RackFrictionStiffness)),
        ];
        if let (Some(assist), Some(motor)) = (&self.assist, &self.motor) {
            let boost = 1.0 + assist.steepest_gain() * if assist.location == AssistLocation::Column { 1.0 } else { ratio };
            let bodies = 1.0 / p.steering_wheel_inertia + 1.0 / column_inertia;
            let bar = boost * p.torsion_bar_stiffness * bodies;
            oscillations.push((bar.sqrt(), "torsionBar.stiffness with the assist gain", Some(ParameterId::TorsionBarStiffness)));
            let derivative = boost * p.torsion_bar_stiffness * p.assist_torque_derivative_time;
            let column_damping = self.column_damping
                + p.torsion_bar_damping * boost
                + derivative
                + assist.active_damping
                + (p.gear_damping + self.pinion_damping) * ratio * ratio;
            decays.push((column_damping / column_inertia, "the lower column's dampings", None));
            decays.push((derivative / column_inertia, "assist.torqueDerivativeTime with the assist gain", Some(ParameterId::AssistTorqueDerivativeTime)));
            decays.push((p.torsion_bar_damping / p.steering_wheel_inertia, "torsionBar.damping on the steering wheel", Some(ParameterId::TorsionBarDamping)));
            if let Some(stop) = &self.torsion_stop {
                let stopped = (boost * p.torsion_bar_stiffness + stop.stiffness) * bodies;
                contacts.push((stopped.sqrt(), "torsionBar.stopStiffness", Some(ParameterId::TorsionBarStopStiffness)));
                decays.push((stop.damping * bodies, "torsionBar.stopStiffness (its stop's damping)", Some(ParameterId::TorsionBarStopStiffness)));
            }
            if self.inverse_sensor_time_constant > 0.0 {
                decays.push((self.inverse_sensor_time_constant, "torqueSensor.timeConstant", Some(ParameterId::SensorTimeConstant)));
            }
            if let MotorGear::Compliant(mesh) = &motor.gear {
                // The rotor on the mesh against the shaft it drives.
                let rotor = motor.reflected_inertia();
                let shaft = match assist.location {
                    AssistLocation::Column => column_inertia,
                    AssistLocation::Pinion => column_inertia / (ratio * ratio),
                    AssistLocation::Rack => lightest_rack * p.pinion_radius * p.pinion_radius,
                };
                let (culprit, why) = if rotor > 0.0 {
                    (Some(ParameterId::Motor(MotorId::Hand, MotorParameter::GearStiffness)), "motor.gearStiffness on the rotor")
                } else {
                    (Some(ParameterId::Motor(MotorId::Hand, MotorParameter::Inertia)), "motor.inertia (a rotor of no inertia on a compliant gear)")
                };
                let on_mesh = 1.0 / rotor + 1.0 / shaft;
                oscillations.push(((mesh.stiffness * on_mesh).sqrt(), why, culprit));
                decays.push((mesh.damping * on_mesh, "motor.gearStiffness (its mesh's damping)", Some(ParameterId::Motor(MotorId::Hand, MotorParameter::GearStiffness))));
                decays.push((motor.reflected_damping() / rotor, "motor.damping on the rotor", Some(ParameterId::Motor(MotorId::Hand, MotorParameter::Damping))));
            }
            let gear_bristle = self.gear_friction.rates(self.gear_body());
            oscillations.push((gear_bristle.0, "motor.gearFriction (its bristle)", Some(ParameterId::Motor(MotorId::Hand, MotorParameter::GearFriction))));
            decays.push((gear_bristle.1, "motor.gearFriction (its bristle damping)", Some(ParameterId::Motor(MotorId::Hand, MotorParameter::GearFriction))));
            if assist.time_constant > 0.0 {
                decays.push((1.0 / assist.time_constant, "assist.timeConstant", Some(ParameterId::AssistTimeConstant)));
            }
        }
        if let Some(sbw) = &self.by_wire {
            self.by_wire_modes(sbw, lightest_rack, &mut oscillations, &mut contacts, &mut decays);
        }
        let limits = oscillations
            .into_iter()
            .map(|(rate, cause, culprit)| (MAX_STEP_TIMES_RATE / rate, rate, cause, culprit))
            .chain(contacts.into_iter().map(|(rate, cause, culprit)| (MAX_STEP_TIMES_CONTACT / rate, rate, cause, culprit)))
            .chain(decays.into_iter().map(|(rate, cause, culprit)| (MAX_STEP_TIMES_DECAY / rate, rate, cause, culprit)));
        limits.fold((f64::INFINITY, 0.0, "none", None), |best, mode| if mode.0 < best.0 { mode } else { best })
    }

    /// The longest internal step this system is integrated with, s: 1 ms, or less where
    /// the parameters make a mode faster than RK4 resolves at 1 ms.
    pub fn max_internal_step(&self) -> f64 {
        self.max_internal_step
    }

    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    pub fn cardan(&self) -> &DoubleCardan {
        &self.cardan
    }

    pub fn gear(&self) -> &RackAndPinion {
        &self.gear
    }

    pub fn linkage(&self) -> &TieRodLinkage {
        &self.linkage
    }

    /// The assist law, if the system has one.
    pub fn assist(&self) -> Option<&AssistLaw> {
        self.assist.as_ref()
    }

    /// The assist's motor, if the system has one.
    pub fn motor(&self) -> Option<&Motor> {
        self.motor.as_ref()
    }

    /// The inertia the motor gear's friction acts on, kg.m2 at the driven shaft: with a
    /// compliant gear the rotor's `N^2 J_m`; with a rigid one the driven shaft's (the column
    /// with the rotor, the output shaft's rotor with the column seen through the joints at
    /// their smallest ratio, the rack's mass times `r_p^2`).
    pub(super) fn gear_body(&self) -> f64 {
        let (Some(law), Some(motor)) = (&self.assist, &self.motor) else { return 0.0 };
        if !motor.gear.is_rigid() {
            return motor.reflected_inertia();
        }
        let p = &self.parameters;
        match law.location {
            AssistLocation::Column => 1.0 / self.inverse_column_inertia,
            AssistLocation::Pinion => self.pinion_inertia + p.column_inertia / (p.bend_angle_1.cos() * p.bend_angle_2.cos()).powi(-2),
            AssistLocation::Rack => self.lightest_rack() * p.pinion_radius * p.pinion_radius,
        }
    }

    /// True when the system is the manual one without friction or free play, integrated on
    /// its own small state.
    #[inline]
    pub(super) fn is_plain(&self) -> bool {
        self.assist.is_none() && !self.column_friction.is_on() && !self.rack_friction.is_on() && self.gear.half_play() == 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dynamics::testing::system_with;
    use crate::model::{Drive, Loads, StepError};

    #[test]
    fn defaults_build() {
        let system = SteeringSystem::build(&Parameters::default()).unwrap();
        assert!((system.linkage().base_angle().to_degrees() - 75.5).abs() < 0.05);
    }

    #[test]
    fn refusals_name_the_parameter_and_value() {
        let cases: [(fn(&mut Parameters), &str); 6] = [
            (|p| p.bend_angle_1 = 90f64.to_radians(), "cardan.bendAngle1"),
            (|p| p.bend_angle_2 = -f64::INFINITY, "cardan.bendAngle2"),
            (|p| p.rack_mass = -1.0, "rack.mass"),
            (|p| p.steering_wheel_inertia = 0.0, "steeringWheel.inertia"),
            (|p| p.gear_stiffness = f64::NAN, "gear.stiffness"),
            (|p| p.tie_rod_length = 0.01, "linkage.tieRodLength"),
        ];
        for (spoil, name) in cases {
            let mut p = Parameters::default();
            spoil(&mut p);
            let err = SteeringSystem::build(&p).unwrap_err();
            assert!(err.message.contains(name), "{}", err.message);
        }
    }

    #[test]
    fn feel_parameters_that_cannot_work_are_refused_naming_the_variable() {
        let refused = |f: fn(&mut Parameters), name: &str| {
            let mut p = Parameters::default();
            f(&mut p);
            let err = SteeringSystem::build(&p).unwrap_err();
            assert!(err.message.contains(name), "{}", err.message);
        };
        refused(|p| p.column_friction_torque = -0.1, "column.frictionTorque");
        refused(|p| p.rack_friction_force = -1.0, "rack.frictionForce");
        refused(|p| p.assist_type = 4.0, "assist.type");
        refused(|p| p.assist_time_constant = -0.01, "assist.timeConstant");
        refused(|p| {
            p.column_friction_torque = 0.5;
            p.column_friction_stiffness = 1e15;
        }, "column.frictionStiffness");
        refused(|p| {
            p.pinion_radius_end = 0.0065;
            p.variable_ratio_start = 0.05;
            p.variable_ratio_end = 0.05;
        }, "gear.variableRatioEnd");
    }

    /// The actuator's parameters that cannot work are refused naming the one at fault: a
    /// negative inertia or reduction, an efficiency outside (0, 1], negative lash or twist
    /// limits, a no-load speed at or below the corner speed, and a stiffness that would
    /// need internal steps below the floor.
    #[test]
    fn actuator_parameters_that_cannot_work_are_refused_naming_the_variable() {
        let refused = |f: fn(&mut Parameters), name: &str, why: &str| {
            let mut p = Parameters::default();
            p.assist_type = 1.0;
            f(&mut p);
            let err = SteeringSystem::build(&p).unwrap_err();
            assert!(err.message.contains(name) && err.message.contains(why), "{}", err.message);
        };
        refused(|p| p.motor.inertia = -1e-4, "motor.inertia", "must not be negative");
        refused(|p| p.motor.reduction = -22.0, "motor.reduction", "greater than zero");
        refused(|p| p.motor.reduction = 0.0, "motor.reduction", "greater than zero");
        refused(|p| p.motor.gear_efficiency = 0.0, "motor.gearEfficiency", "(0, 1]");
        refused(|p| p.motor.gear_efficiency = 1.2, "motor.gearEfficiency", "(0, 1]");
        refused(|p| p.motor.gear_lash = -0.001, "motor.gearLash", "must not be negative");
        refused(|p| p.gear_lash = -0.001, "gear.lash", "must not be negative");
        refused(|p| p.torsion_bar_max_twist = -0.1, "torsionBar.maxTwist", "must not be negative");
        refused(|p| p.motor.no_load_speed = 150.0, "motor.noLoadSpeed", "above motor.cornerSpeed");
        refused(|p| p.motor.gear_stiffness = 1e13, "motor.gearStiffness", "too stiff");
        refused(|p| {
            p.motor.gear_stiffness = 1e3;
            p.motor.inertia = 0.0;
        }, "motor.inertia", "too stiff");
        refused(|p| p.torsion_bar_stop_stiffness = 1e14, "torsionBar.stopStiffness", "too stiff");
        // Which of a pair is at fault is the one a host sets.
        let mut p = Parameters::default();
        p.motor.corner_speed = 500.0;
        let err = p.check_order_of(ParameterId::Motor(MotorId::Hand, MotorParameter::CornerSpeed)).unwrap_err();
        assert!(err.message.starts_with("motor.cornerSpeed = 500 is refused: it must lie below motor.noLoadSpeed = 400"), "{}", err.message);
        let err = p.check_order_of(ParameterId::Motor(MotorId::Hand, MotorParameter::NoLoadSpeed)).unwrap_err();
        assert!(err.message.starts_with("motor.noLoadSpeed = 400 is refused: it must lie above motor.cornerSpeed = 500"), "{}", err.message);
    }

    #[test]
    fn default_parameters_step_at_one_millisecond_and_a_stiff_gear_shortens_the_step() {
        assert_eq!(system_with(|_| {}).max_internal_step(), MAX_INTERNAL_STEP);
        let stiff = system_with(|p| p.gear_stiffness = 1e5);
        // Rack on gear: sqrt(k_g / (r_p^2 M)) is about 6000 rad/s with M near 36 kg.
        assert!(stiff.max_internal_step() < 0.1e-3, "{}", stiff.max_internal_step());
        // And the stiff system integrates stably at a 1 ms communication step.
        let mut state = stiff.rest_state(0.0, &Loads::default()).unwrap();
        for k in 0..2000 {
            let angle = 0.3 * (k as f64 * 1e-3 * 6.0).sin();
            state = stiff.step(&state, Drive::Angle { angle, speed: 1.8 * (k as f64 * 6e-3).cos(), acceleration: 0.0 }, &Loads::default(), 1e-3).unwrap();
        }
        let windup = stiff.gear().windup(stiff.cardan().kinematics(state.steering_wheel_angle).output_angle, state.rack_position);
        assert!(windup.abs() < 1e-3, "the stiff gear barely winds up: {windup}");
    }

    #[test]
    fn absurdly_stiff_parameters_are_refused_and_overlong_steps_too() {
        let mut p = Parameters::default();
        p.stop_stiffness = 1e300;
        let err = SteeringSystem::build(&p).unwrap_err();
        assert!(err.message.contains("rack.stopStiffness"), "{}", err.message);
        let stiff = system_with(|p| p.gear_stiffness = 1e7);
        let state = stiff.rest_state(0.0, &Loads::default()).unwrap();
        let drive = Drive::Torque { torque: 0.0, rate: 0.0 };
        assert!(matches!(stiff.step(&state, drive, &Loads::default(), 1e4), Err(StepError::TooLong { .. })));
    }
}
