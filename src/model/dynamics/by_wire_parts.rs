//! Steer-by-wire's parts as the system holds them (DESIGN.md 11): the rack motor, the ratio
//! law, the rack loop and the feel built from the parameters, and what the steer-by-wire
//! balance adds to the column's. Plain data and their build, so that the system, the column
//! and the drive train (by_wire.rs) all read them without importing each other.

use std::sync::Arc;

use crate::model::friction::Friction;
use crate::model::motor::Motor;
use crate::model::params::{ParameterError, ParameterId, Parameters};
use crate::model::scalar::Real;
use crate::model::states::slot;
use crate::model::steer_by_wire::rack_loop::{ERROR_INTEGRAL, REFERENCE_POSITION, REFERENCE_VELOCITY};
use crate::model::steer_by_wire::{FeelAtSpeed, FeelLaw, FeelParameters, LawAtSpeed, RackLoopDesign, RatioLaw, RatioLawParameters, RatioMap, RACK_LOOP_STATES};

/// The steer-by-wire parts of a system with `steering.architecture` 1.
#[derive(Debug, Clone, PartialEq)]
pub(in crate::model) struct ByWire {
    /// The rack motor and its gear (`rackMotor.*`).
    pub(in crate::model) rack_motor: Motor,
    /// The rack motor gear's load friction (at its largest level) and `1 / level`.
    pub(super) rack_gear_friction: Friction,
    pub(super) inverse_rack_gear_friction_level: f64,
    /// The rigid rack motor's rotor on the rack, `N^2 J_m / r_p^2` (kg), 0 with a compliant
    /// gear, and its damping there `N^2 c_m / r_p^2` (N.s/m).
    pub(super) rotor_mass: f64,
    pub(super) rotor_damping: f64,
    /// The rigid rack motor's rotor angle per metre of rack, `N / r_p`, rad/m.
    pub(in crate::model) rack_rotor_scale: f64,
    /// The ratio law (steer_by_wire::ratio_law).
    pub(super) law: RatioLaw,
    /// The rack position loop, placed on the rack's effective mass and damping.
    pub(super) rack_loop: RackLoopDesign,
    /// The feel law.
    pub(super) feel: FeelLaw,
    /// The host commands the road wheels (`sbw.commandSource` 1), the host gives the feel
    /// torque (`sbw.feelSource` 1).
    pub(super) external_command: bool,
    pub(super) external_feel: bool,
    /// The mean road-wheel angle at full rack travel (the smaller side's), rad: the
    /// law's full lock and the virtual end stop's.
    pub(super) full_lock_wheel_angle: f64,
}

/// What the steer-by-wire balance adds to the column's: the rack motor, the loop, the feel.
pub(in crate::model) struct ByWireBalance<T> {
    pub(in crate::model) wheel_angle_command: T,
    pub(in crate::model) rack_position_command: T,
    pub(in crate::model) force_estimate: T,
    pub(in crate::model) feel_torque: T,
    pub(in crate::model) rack_motor_torque: T,
    /// The rack motor's rotor speed and (compliant gear) acceleration.
    pub(in crate::model) rotor_rates: (T, Option<T>),
    /// The rack loop's states' rates (zeros clutched: the loop waits).
    pub(in crate::model) loop_rates: [T; RACK_LOOP_STATES],
}

/// The loop's states in the full state, in the order of [`RACK_LOOP_STATES`].
pub(in crate::model) const LOOP_SLOTS: [usize; RACK_LOOP_STATES] = {
    let mut slots = [0; RACK_LOOP_STATES];
    slots[REFERENCE_POSITION] = slot::RACK_REFERENCE_POSITION;
    slots[REFERENCE_VELOCITY] = slot::RACK_REFERENCE_VELOCITY;
    slots[ERROR_INTEGRAL] = slot::RACK_LOOP;
    slots
};

/// The parameter a steer-by-wire part names in its refusal.
fn culprit(variable: &str) -> Option<ParameterId> {
    ParameterId::ALL.iter().copied().find(|id| id.name() == variable)
}

/// The steer-by-wire parts the parameters describe (`steering.architecture` 1), the law's map
/// for law 3: a rack of generalised inertia `rack_mass_on_centre` on centre (its own mass,
/// the wheels through the linkage), its own damping `rack_damping`, full lock at mean wheel
/// angle `full_lock_wheel_angle`, a hand wheel of `hand_wheel_inertia` (what turns with the
/// steering wheel). Refusals name the parameter.
pub(super) fn by_wire_of(
    p: &Parameters,
    rack_motor: Motor,
    map: Option<Arc<RatioMap>>,
    rack_mass_on_centre: f64,
    rack_damping: f64,
    full_lock_wheel_angle: f64,
    hand_wheel_inertia: f64,
) -> Result<ByWire, ParameterError> {
    let refused = |variable: &str, message: String| ParameterError { message, culprit: culprit(variable) };
    let r2 = p.pinion_radius * p.pinion_radius;
    let rigid = rack_motor.gear.is_rigid();
    let rotor_mass = if rigid { rack_motor.reflected_inertia() / r2 } else { 0.0 };
    let rotor_damping = if rigid { rack_motor.reflected_damping() / r2 } else { 0.0 };
    let level = rack_motor.largest_gear_friction();
    let law_parameters = RatioLawParameters {
        law: p.ratio_law,
        ratio: p.ratio,
        ratio_low: p.ratio_low,
        ratio_high: p.ratio_high,
        speed_low: p.speed_low,
        speed_high: p.speed_high,
        yaw_rate_gain: p.yaw_rate_gain,
        wheelbase: p.wheelbase,
        understeer_gradient: p.understeer_gradient,
        ratio_min: p.ratio_min,
        ratio_max: p.ratio_max,
    };
    let law = RatioLaw::new(&law_parameters, map).map_err(|e| refused(e.variable, e.message))?;
    // Each value is finite; the rotor through its reduction may not be.
    let (mass, damping) = (rack_mass_on_centre + rotor_mass, rack_damping + rotor_damping);
    if !(mass.is_finite() && damping.is_finite()) {
        let variable = if rotor_mass.is_finite() && rotor_damping.is_finite() { "rack.mass" } else { "rackMotor.reduction" };
        let message = format!(
            "{variable} is refused with steering.architecture = 1: the rack with the rack motor's rotor through its reduction \
             makes an effective mass of {mass} kg and a damping of {damping} N.s/m, which the rack loop cannot be placed on"
        );
        return Err(refused(variable, message));
    }
    let rack_loop = RackLoopDesign::new(p.rack_bandwidth, p.rack_damping_ratio, mass, damping).map_err(|e| refused(e.variable, e.message))?;
    let feel_parameters = FeelParameters {
        gain: p.feel_gain,
        boost: p.feel_boost,
        reference_speed: p.feel_reference_speed,
        damping: p.feel_damping,
        friction: p.feel_friction,
        friction_stiffness: p.feel_friction_stiffness,
        stiffness: p.feel_stiffness,
        end_stop_stiffness: p.end_stop_stiffness,
        active_return: p.feel_active_return,
        twist_damping: p.feel_twist_damping,
    };
    let feel = FeelLaw::new(&feel_parameters, hand_wheel_inertia).map_err(|e| refused(e.variable, e.message))?;
    Ok(ByWire {
        rack_gear_friction: Friction::NONE,
        inverse_rack_gear_friction_level: if level > 0.0 { 1.0 / level } else { 0.0 },
        rotor_mass,
        rotor_damping,
        rack_rotor_scale: rack_motor.reduction / p.pinion_radius,
        law,
        rack_loop,
        feel,
        external_command: p.command_source == 1.0,
        external_feel: p.feel_source == 1.0,
        full_lock_wheel_angle,
        rack_motor,
    })
}

/// Steer-by-wire at one vehicle speed ([`ByWire::at_speed`]): the ratio law's and the feel's
/// factors and the virtual end stop's full-lock angle, which the speed alone sets (the
/// stepping takes them at each internal step's start when the speed holds over it).
#[derive(Clone, Copy)]
pub(in crate::model) struct ByWireAtSpeed<T> {
    pub(in crate::model) law: LawAtSpeed<T>,
    pub(in crate::model) feel: FeelAtSpeed<T>,
    pub(in crate::model) full_lock_angle: T,
}

impl ByWire {
    /// The law's and the feel's factors at vehicle speed `V` (m/s).
    #[inline]
    pub(in crate::model) fn at_speed<T: Real>(&self, vehicle_speed: T) -> ByWireAtSpeed<T> {
        let law = self.law.at_speed(vehicle_speed);
        ByWireAtSpeed { law, feel: self.feel.at_speed(vehicle_speed), full_lock_angle: self.law.full_lock_at(&law, self.full_lock_wheel_angle) }
    }

    /// The rack motor gear's largest friction level and the inertia it acts on, for its
    /// bristle (system.rs builds it).
    pub(super) fn set_rack_gear_friction(&mut self, body: f64, presliding: f64) {
        let level = self.rack_motor.largest_gear_friction();
        if level > 0.0 {
            self.rack_gear_friction = Friction::new(level, level / presliding, body);
        }
    }
}

