//! The drive train's motors from their parameters: the assist's (steer-by-wire's hand-wheel)
//! motor and steer-by-wire's rack motor are one kind (`motor.*`, `rackMotor.*`), built here
//! once for both.

use crate::model::motor::{Motor, MotorGear};
use crate::model::params::{MotorId, Parameters};

/// Presliding deflection of the motor gear's friction at the driven shaft, rad: its bristle
/// stiffness is its largest level over this (a worm mesh's asperities; the column friction's
/// default, 0.5 N.m over 2000 N.m/rad, presets a quarter of this).
pub const GEAR_PRESLIDING: f64 = 1e-3;

/// The motor `id` the parameters describe (the assist's or hand-wheel motor, the rack motor).
pub(super) fn motor_of(p: &Parameters, id: MotorId) -> Motor {
    let m = p.motor_parameters(id);
    let mut motor = Motor {
        inertia: m.inertia,
        damping: m.damping,
        reduction: m.reduction,
        gear: MotorGear::Rigid,
        gear_friction: m.gear_friction,
        efficiency: m.gear_efficiency,
        peak_torque: m.peak_torque,
        corner_speed: m.corner_speed,
        no_load_speed: m.no_load_speed,
        torque_constant: m.torque_constant,
    };
    if m.gear_stiffness > 0.0 {
        motor.gear = motor.compliant_gear(m.gear_stiffness, m.gear_lash);
    }
    motor
}
