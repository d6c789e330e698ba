//! The dynamic state the system is stepped on (the steering wheel, the lower column, the
//! rack, the lagged assist torque, the assist motor's rotor, the torque sensor and the
//! friction bristles), as a struct and as the full state vector, and the flush of its tiny
//! components after each step.

use nalgebra::SVector;

use crate::model::states::{slot, Clutch};

/// The full state vector of the equations: the continuous states, then the bristles
/// ([`slot`]).
pub(in crate::model) type Full<T> = SVector<T, { slot::FULL }>;

/// The dynamic state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// Steering-wheel angle `theta_sw`, rad.
    pub steering_wheel_angle: f64,
    /// Steering-wheel speed `omega_sw`, rad/s.
    pub steering_wheel_speed: f64,
    /// Lower-column angle `theta_c`, rad: the Cardan chain's input. Without assist the
    /// column is rigid and this is the steering-wheel angle.
    pub column_angle: f64,
    /// Lower-column speed `omega_c`, rad/s.
    pub column_speed: f64,
    /// Rack position `s`, m (positive = steer left).
    pub rack_position: f64,
    /// Rack velocity `s_dot`, m/s.
    pub rack_velocity: f64,
    /// The assist's demand after its lag, at the shaft it acts on, N.m.
    pub assist_torque: f64,
    /// The assist motor's rotor angle and speed (rad, rad/s at the rotor): with a rigid gear
    /// the driven shaft's times the reduction, with a compliant one a body of their own;
    /// zero without assist.
    pub motor_angle: f64,
    pub motor_speed: f64,
    /// The torque sensor's filtered torque, N.m (zero without a filter).
    pub sensor_torque: f64,
    /// Presliding deflection of the column friction, rad.
    pub column_bristle: f64,
    /// Presliding deflection of the rack friction, m.
    pub rack_bristle: f64,
    /// Presliding deflection of the motor gear's friction, rad at the driven shaft.
    pub gear_bristle: f64,
    /// Steer-by-wire: the rack motor's rotor angle and speed (rad, rad/s at the rotor): with
    /// a rigid gear the rack's pinion-equivalent angle and speed times its reduction.
    pub rack_motor_angle: f64,
    pub rack_motor_speed: f64,
    /// Steer-by-wire: the rack loop's integral of its error (m.s) and its reference model's
    /// position (m) and velocity (m/s).
    pub rack_loop_integral: f64,
    pub rack_reference_position: f64,
    pub rack_reference_velocity: f64,
    /// Presliding deflection of the rack motor gear's friction, rad (pinion-equivalent).
    pub rack_gear_bristle: f64,
    /// Presliding deflection of steer-by-wire's feel friction, rad at the lower column.
    pub feel_bristle: f64,
    /// Steer-by-wire's clutch and its offsets (discrete).
    pub clutch: Clutch,
}

/// State components smaller than this are set to zero after each step. A system at rest
/// decays toward zero exponentially; below about 1e-154 the squares in the equations (the
/// rack's `M' s_dot^2 / 2`) turn subnormal, where the processor's arithmetic is some fifty
/// times slower, and fmi2DoStep went from 0.86 to 2.1 us. 1e-150 of a metre, a radian or a
/// newton-metre is no physical quantity.
const TINY: f64 = 1e-150;

impl State {
    /// Sets every component below [`TINY`] to zero and tells whether every one is finite
    /// (the clutch's numbers too): [`Self::is_finite`] after the flush, in the same pass.
    #[inline]
    pub(super) fn flush_tiny_and_check(&mut self) -> bool {
        let mut finite = self.clutch.offset.is_finite() && self.clutch.rebase.is_finite();
        for x in [
            &mut self.steering_wheel_angle,
            &mut self.steering_wheel_speed,
            &mut self.column_angle,
            &mut self.column_speed,
            &mut self.rack_position,
            &mut self.rack_velocity,
            &mut self.assist_torque,
            &mut self.motor_angle,
            &mut self.motor_speed,
            &mut self.sensor_torque,
            &mut self.column_bristle,
            &mut self.rack_bristle,
            &mut self.gear_bristle,
            &mut self.rack_motor_angle,
            &mut self.rack_motor_speed,
            &mut self.rack_loop_integral,
            &mut self.rack_reference_position,
            &mut self.rack_reference_velocity,
            &mut self.rack_gear_bristle,
            &mut self.feel_bristle,
        ] {
            finite &= x.is_finite();
            if x.abs() < TINY {
                *x = 0.0;
            }
        }
        finite
    }

    /// True when every component is a finite number.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.to_vector().iter().all(|x| x.is_finite()) && self.clutch.offset.is_finite() && self.clutch.rebase.is_finite()
    }

    /// [`Self::flush_tiny`] of the steering wheel, the column and the rack alone.
    #[inline]
    pub(super) fn flush_tiny_mechanics(&mut self) {
        for x in [
            &mut self.steering_wheel_angle,
            &mut self.steering_wheel_speed,
            &mut self.column_angle,
            &mut self.column_speed,
            &mut self.rack_position,
            &mut self.rack_velocity,
        ] {
            if x.abs() < TINY {
                *x = 0.0;
            }
        }
    }

    /// [`Self::is_finite`] of the steering wheel, the column and the rack alone.
    #[inline]
    pub(super) fn mechanics_are_finite(&self) -> bool {
        [self.steering_wheel_angle, self.steering_wheel_speed, self.column_angle, self.column_speed, self.rack_position, self.rack_velocity]
            .iter()
            .all(|x| x.is_finite())
    }

    #[inline]
    pub(in crate::model) fn to_vector(self) -> Full<f64> {
        Full::<f64>::from([
            self.steering_wheel_angle,
            self.steering_wheel_speed,
            self.column_angle,
            self.column_speed,
            self.rack_position,
            self.rack_velocity,
            self.assist_torque,
            self.motor_angle,
            self.motor_speed,
            self.sensor_torque,
            self.rack_motor_angle,
            self.rack_motor_speed,
            self.rack_loop_integral,
            self.rack_reference_position,
            self.rack_reference_velocity,
            self.column_bristle,
            self.rack_bristle,
            self.gear_bristle,
            self.rack_gear_bristle,
            self.feel_bristle,
        ])
    }

    /// The state of the full vector `y` (the clutch, no part of it, open).
    pub(in crate::model) fn from_vector(y: &Full<f64>) -> Self {
        State {
            steering_wheel_angle: y[slot::WHEEL_ANGLE],
            steering_wheel_speed: y[slot::WHEEL_SPEED],
            column_angle: y[slot::COLUMN_ANGLE],
            column_speed: y[slot::COLUMN_SPEED],
            rack_position: y[slot::RACK_POSITION],
            rack_velocity: y[slot::RACK_VELOCITY],
            assist_torque: y[slot::ASSIST],
            motor_angle: y[slot::MOTOR_ANGLE],
            motor_speed: y[slot::MOTOR_SPEED],
            sensor_torque: y[slot::SENSOR],
            column_bristle: y[slot::COLUMN_BRISTLE],
            rack_bristle: y[slot::RACK_BRISTLE],
            gear_bristle: y[slot::GEAR_BRISTLE],
            rack_motor_angle: y[slot::RACK_MOTOR_ANGLE],
            rack_motor_speed: y[slot::RACK_MOTOR_SPEED],
            rack_loop_integral: y[slot::RACK_LOOP],
            rack_reference_position: y[slot::RACK_REFERENCE_POSITION],
            rack_reference_velocity: y[slot::RACK_REFERENCE_VELOCITY],
            rack_gear_bristle: y[slot::RACK_GEAR_BRISTLE],
            feel_bristle: y[slot::FEEL_BRISTLE],
            clutch: Clutch::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Drive, Loads, Parameters, SteeringSystem};

    /// At rest the state decays to exact zeros, never into subnormal numbers.
    #[test]
    fn a_system_left_at_rest_settles_to_zeros_not_subnormals() {
        // Centred, a small disturbance decays toward exact zeros (off centre rounding keeps
        // a noise of 1e-17 instead, far above the subnormals).
        let system = SteeringSystem::build(&Parameters::default()).unwrap();
        let mut state = State { rack_velocity: 1e-3, ..State::default() };
        let drive = Drive::Angle { angle: 0.0, speed: 0.0, acceleration: 0.0 };
        for _ in 0..60_000 {
            state = system.step(&state, drive, &Loads::default(), 1e-3).unwrap();
            for x in [state.rack_velocity, state.rack_position] {
                assert!(x == 0.0 || x.abs() >= f64::MIN_POSITIVE, "subnormal {x:e}");
            }
        }
        assert_eq!((state.rack_position, state.rack_velocity), (0.0, 0.0), "settled to exactly zero");
    }
}
