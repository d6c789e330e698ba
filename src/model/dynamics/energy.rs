//! The system's energy, kinetic plus elastic with what the friction bristles hold: what the
//! undamped system without inputs keeps, and what damping and friction take out.

use crate::model::cardan::CardanKinematics;
use crate::model::linkage::LinkageKinematics;
use crate::model::motor::MotorGear;
use crate::model::scalar::Real;
use crate::model::states::slot;

use super::state::{Full, State};
use super::system::SteeringSystem;

impl SteeringSystem {
    /// Kinetic plus elastic energy, J: `J_sw omega_sw^2/2 + M s_dot^2/2 + k_g windup^2/2`,
    /// with assist `+ J_c omega_c^2/2 + k_tb (theta_sw - theta_c)^2/2`, the motor's rotor
    /// (with a rigid gear in `J_c`, on the output shaft or in `M`; with a compliant one
    /// `J_m omega_m^2/2` and its mesh's spring), the stops' springs, and the energy in the
    /// friction bristles (the gear's at the level of the motor's lagged torque).
    pub fn energy(&self, state: &State) -> f64 {
        let y = state.to_vector();
        let kin = match self.by_wire {
            None => self.cardan.drive_kinematics(self.column_of(state).0),
            Some(_) => self.joints_shown(&y, state.column_angle, &state.clutch),
        };
        let torque = self.motor.map_or(0.0, |m| state.assist_torque / m.reduction);
        // The rack motor's gear friction at its no-load level (its torque is no state).
        self.energy_at(&y, &kin, &self.linkage.rates(state.rack_position), torque, 0.0)
    }

    /// The lower column's angle and speed: its own with assist, the steering wheel's without.
    #[inline]
    pub(in crate::model) fn column_of(&self, state: &State) -> (f64, f64) {
        if self.assist.is_some() {
            (state.column_angle, state.column_speed)
        } else {
            (state.steering_wheel_angle, state.steering_wheel_speed)
        }
    }

    /// [`Self::energy`] of the full state `y` with the joints at `kin`, the linkage at it and
    /// the motor delivering `motor_torque` known.
    #[inline]
    pub(super) fn energy_at<T: Real>(&self, y: &Full<T>, kin: &CardanKinematics<T>, linkage: &LinkageKinematics<T>, motor_torque: T, rack_motor_torque: T) -> T {
        let p = &self.parameters;
        let (m, _) = self.rack_inertia(linkage);
        let (omega_sw, omega_c, s_dot) = (y[slot::WHEEL_SPEED], y[slot::COLUMN_SPEED], y[slot::RACK_VELOCITY]);
        let manual = omega_sw * omega_sw * (0.5 * p.steering_wheel_inertia)
            + m * 0.5 * (s_dot * s_dot)
            + self.gear.elastic_energy(kin.output_angle, y[slot::RACK_POSITION]);
        if self.is_plain() {
            return manual;
        }
        let (column_bristle, rack_bristle) = (self.column_friction.energy(y[slot::COLUMN_BRISTLE]), self.rack_friction.energy(y[slot::RACK_BRISTLE]));
        let (Some(law), Some(motor)) = (&self.assist, &self.motor) else { return manual + column_bristle + rack_bristle };
        let twist = y[slot::WHEEL_ANGLE] - y[slot::COLUMN_ANGLE];
        let output_speed = kin.ratio * omega_c;
        let mut column = omega_c * omega_c * (0.5 / self.inverse_column_inertia)
            + twist * twist * (0.5 * p.torsion_bar_stiffness)
            + output_speed * output_speed * (0.5 * self.pinion_inertia);
        if let Some(stop) = &self.torsion_stop {
            column = column + stop.energy(twist);
        }
        if let MotorGear::Compliant(_) = motor.gear {
            let shaft_angle = self.driven_shaft(law.location, y, kin).0;
            let rotor_speed = y[slot::MOTOR_SPEED];
            column = column + rotor_speed * rotor_speed * (0.5 * motor.inertia) + motor.mesh_energy(y[slot::MOTOR_ANGLE], shaft_angle);
        }
        let gear = self.gear_friction.energy(y[slot::GEAR_BRISTLE]) * (motor.gear_friction_level(motor_torque) * self.inverse_gear_friction_level);
        let by_wire = match &self.by_wire {
            None => T::from(0.0),
            Some(sbw) => {
                // The rack motor's rotor (a rigid one is in the rack's M), its gear's bristle
                // and the feel friction's (the feel's own springs are the controller's).
                let motor = &sbw.rack_motor;
                let mut e = sbw.rack_gear_friction.energy(y[slot::RACK_GEAR_BRISTLE])
                    * (motor.gear_friction_level(rack_motor_torque) * sbw.inverse_rack_gear_friction_level)
                    + sbw.feel.friction().energy(y[slot::FEEL_BRISTLE]);
                if let MotorGear::Compliant(_) = motor.gear {
                    let rotor_speed = y[slot::RACK_MOTOR_SPEED];
                    e = e + rotor_speed * rotor_speed * (0.5 * motor.inertia)
                        + motor.mesh_energy(y[slot::RACK_MOTOR_ANGLE], y[slot::RACK_POSITION] * self.gear.inverse_radius());
                }
                e
            }
        };
        manual + column + column_bristle + rack_bristle + gear + by_wire
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dynamics::testing::{run, system_with, variable_ratio};
    use crate::model::{Drive, Loads};

    #[test]
    fn energy_is_conserved_without_damping_and_inputs() {
        let system = system_with(|p| {
            p.steering_wheel_damping = 0.0;
            p.gear_damping = 0.0;
            p.rack_damping = 0.0;
        });
        // Start wound up: steering wheel turned 6 deg against a centred rack, both at rest.
        let mut state = State { steering_wheel_angle: 0.1, column_angle: 0.1, ..State::default() };
        let e0 = system.energy(&state);
        let moments = Loads::default();
        let mut worst: f64 = 0.0;
        // 0.1 ms steps: the undamped gear mode (about 210 rad/s) is resolved to |h lambda| = 0.02,
        // where RK4's amplitude error over 10 s is of order 1e-7.
        for _ in 0..100_000 {
            state = system.step(&state, Drive::Torque { torque: 0.0, rate: 0.0 }, &moments, 1e-4).unwrap();
            worst = worst.max((system.energy(&state) - e0).abs() / e0);
        }
        assert!(state.rack_position.abs() < system.parameters().travel_limit);
        assert!(worst < 1e-6, "relative energy drift {worst:e} over 10 s");
    }

    #[test]
    fn energy_drift_shrinks_with_fourth_order() {
        let system = system_with(|p| {
            p.steering_wheel_damping = 0.0;
            p.gear_damping = 0.0;
            p.rack_damping = 0.0;
        });
        let start = State { steering_wheel_angle: 0.1, column_angle: 0.1, ..State::default() };
        let drift = |dt: f64| {
            let mut state = start;
            let n = (0.5 / dt).round() as usize;
            for _ in 0..n {
                state = system.step(&state, Drive::Torque { torque: 0.0, rate: 0.0 }, &Loads::default(), dt).unwrap();
            }
            (system.energy(&state) - system.energy(&start)).abs()
        };
        let (coarse, fine) = (drift(1e-3), drift(0.5e-3));
        let order = (coarse / fine).log2();
        assert!(order > 3.5, "energy error order {order} ({coarse:e} -> {fine:e})");
    }

    #[test]
    fn with_friction_and_no_damping_the_energy_never_rises_after_a_pulse() {
        for assist_type in [0.0, 1.0] {
            let system = system_with(|p| {
                p.steering_wheel_damping = 0.0;
                p.gear_damping = 0.0;
                p.rack_damping = 0.0;
                p.torsion_bar_damping = 0.0;
                p.column_damping = 0.0;
                p.column_friction_torque = 0.3;
                p.rack_friction_force = 100.0;
                p.assist_type = assist_type;
                p.assist_gain = 0.0;
            });
            let mut state = State::default();
            let pulse = |t: f64| if t < 0.2 { 3.0 } else { 0.0 };
            let mut energies = Vec::new();
            run(&system, &mut state, 2.0, 1e-4, 0.0, pulse, |t, out| {
                if t > 0.2 + 1e-9 {
                    energies.push(out.energy);
                }
            });
            let start = energies[0];
            assert!(start > 1e-3, "the pulse put energy in: {start}");
            for pair in energies.windows(2) {
                assert!(pair[1] <= pair[0] + 1e-9 * start, "type {assist_type}: energy rose from {} to {}", pair[0], pair[1]);
            }
            assert!(*energies.last().unwrap() < 0.5 * start, "type {assist_type}: friction took energy out");
        }
    }

    #[test]
    fn the_variable_ratio_rack_conserves_energy_through_its_blend() {
        let system = system_with(|p| {
            variable_ratio(p);
            p.steering_wheel_damping = 0.0;
            p.gear_damping = 0.0;
            p.rack_damping = 0.0;
        });
        // Wound up 0.2 rad at 4 rad of steering wheel, the rack in the blend at rest.
        let rest = system.rest_state(4.0, &Loads::default()).unwrap();
        assert!(rest.rack_position > 0.02 && rest.rack_position < 0.05, "in the blend: {}", rest.rack_position);
        let mut state = State { steering_wheel_angle: 4.2, column_angle: 4.2, ..rest };
        let e0 = system.energy(&state);
        let mut worst: f64 = 0.0;
        for _ in 0..20_000 {
            state = system.step(&state, Drive::Torque { torque: 0.0, rate: 0.0 }, &Loads::default(), 1e-4).unwrap();
            worst = worst.max((system.energy(&state) - e0).abs() / e0);
        }
        assert!(worst < 1e-6, "relative energy drift {worst:e}");
    }
}
