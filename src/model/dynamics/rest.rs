//! The system at rest: where the steering wheel puts the rack without loads, and the state
//! in which gear, kingpin moments and end stops (with assist also the torsion bar and the
//! assist) balance for a steering-wheel angle, where a simulation starts.

use crate::model::assist::AssistInputs;
use crate::model::gear::RackAndPinion;
use crate::model::motor::MotorGear;
use crate::model::states::slot;

use super::inputs::Loads;
use super::state::State;
use super::stepping::StepError;
use super::system::SteeringSystem;

/// Newton iterations allowed for the rest position of the rack.
const REST_NEWTON_ITERATIONS: usize = 50;
/// Newton stops when its step falls below this fraction of the rack position.
const REST_STEP_TOLERANCE: f64 = 1e-15;
/// Rack position scale below which the step tolerance is absolute, m.
const REST_POSITION_SCALE: f64 = 1e-3;
/// The rest position is accepted when the rack forces balance to this fraction of their
/// scale.
const REST_FORCE_TOLERANCE: f64 = 1e-9;
/// Iterations allowed for the lower column's rest angle (with assist).
const REST_COLUMN_ITERATIONS: usize = 60;
/// The column's rest angle is accepted when its torques balance to this, N.m.
const REST_COLUMN_TOLERANCE: f64 = 1e-10;

/// The root of a falling function `f` near `x0`: the bracket found by steps from `x0`
/// doubling from `step` toward the sign change, then the Illinois method within it, until
/// `|f| <= tolerance` (or the bracket closes to rounding).
fn bracketed_root(f: impl Fn(f64) -> Result<f64, StepError>, x0: f64, step: f64, tolerance: f64) -> Result<f64, StepError> {
    let f0 = f(x0)?;
    if f0.abs() <= tolerance {
        return Ok(x0);
    }
    // A falling function: its root lies above x0 where it is positive.
    let direction = f0.signum();
    let (mut a, mut fa) = (x0, f0);
    let (mut b, mut fb) = (x0, f0);
    let mut width = step;
    for _ in 0..REST_COLUMN_ITERATIONS {
        b = x0 + direction * width;
        fb = f(b)?;
        if fb.signum() != fa.signum() {
            break;
        }
        (a, fa) = (b, fb);
        width *= 2.0;
    }
    if fb.signum() == fa.signum() {
        return Err(StepError::NonFinite);
    }
    let mut side = 0;
    for _ in 0..4 * REST_COLUMN_ITERATIONS {
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = f(c)?;
        if fc.abs() <= tolerance || c == a || c == b {
            return Ok(c);
        }
        if fc.signum() == fb.signum() {
            (b, fb) = (c, fc);
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            (a, fa) = (c, fc);
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    Ok(if fa.abs() < fb.abs() { a } else { b })
}

impl SteeringSystem {
    /// The rack position (m) at which the gear is unwound for a steering-wheel angle (rad)
    /// through a rigid column: `theta_p(s) = theta_o(theta_sw)`, where the steering wheel
    /// puts the rack without loads.
    pub fn unloaded_rack_position(&self, steering_wheel_angle: f64) -> f64 {
        self.pinion_meets(self.cardan.drive_kinematics(steering_wheel_angle).output_angle)
    }

    /// The rack position where gear torque (with a pinion-equivalent rack assist), kingpin
    /// moments and end stops balance for an output-shaft angle (Newton on the static rack
    /// equation), if one exists within the linkage's range. With free play in the gear, the
    /// rack rests where the pinion meshes unloaded when nothing else pushes it, and otherwise
    /// with the play taken up on the side the load pushes it to (the gear then a spring
    /// without play whose output angle is shifted by half the play).
    fn rack_at_rest(&self, output_angle: f64, rack_assist: f64, moments: &Loads) -> Option<f64> {
        let half_play = self.gear.half_play();
        if half_play == 0.0 {
            return self.rack_at_rest_on(&self.gear, output_angle, rack_assist, moments);
        }
        let unloaded = self.pinion_meets(output_angle);
        let load = self.gear.rack_force(rack_assist, unloaded)
            + self.linkage.kinematics(unloaded).rack_force(moments.left, moments.right)
            + self.stop_force(unloaded, 0.0);
        if load == 0.0 {
            return Some(unloaded);
        }
        let without_play = self.gear.with_play(0.0);
        let shifted = output_angle + load.signum() * half_play;
        let s = self.rack_at_rest_on(&without_play, shifted, rack_assist, moments)?;
        // The play is taken up on the side the load pushes to (else no rest exists: the load
        // changes sign within the play, which the unloaded mesh would have balanced).
        (load * (self.gear.pinion_angle(s) - output_angle) >= 0.0).then_some(s)
    }

    /// The rack position where the pinion meets output angle `theta_o` unloaded:
    /// `theta_p(s) = theta_o` (Newton from the constant-ratio guess).
    fn pinion_meets(&self, output_angle: f64) -> f64 {
        let mut s = self.gear.pinion_radius * output_angle;
        for _ in 0..REST_NEWTON_ITERATIONS {
            let ds = (output_angle - self.gear.pinion_angle(s)) / self.gear.ratio(s);
            s += ds;
            if !(ds.abs() > REST_STEP_TOLERANCE * s.abs().max(REST_POSITION_SCALE)) {
                break;
            }
        }
        s
    }

    /// [`Self::rack_at_rest`] with the gear `gear` (without play).
    fn rack_at_rest_on(&self, gear: &RackAndPinion, output_angle: f64, rack_assist: f64, moments: &Loads) -> Option<f64> {
        let residual = |s: f64| {
            gear.torque_and_rack_force(output_angle, 0.0, s, 0.0, rack_assist).1
                + self.linkage.kinematics(s).rack_force(moments.left, moments.right)
                + self.stop_force(s, 0.0)
        };
        let mut s = gear.pinion_radius * output_angle;
        for _ in 0..REST_NEWTON_ITERATIONS {
            let linkage = self.linkage.kinematics(s);
            let q = gear.ratio(s);
            let stop_slope = if s.abs() > self.parameters.travel_limit { -self.parameters.stop_stiffness } else { 0.0 };
            let slope = -gear.stiffness * q * q
                + moments.left * linkage.left.curvature
                + moments.right * linkage.right.curvature
                + stop_slope;
            let ds = -residual(s) / slope;
            if !ds.is_finite() {
                break;
            }
            s += ds;
            if ds.abs() <= REST_STEP_TOLERANCE * s.abs().max(REST_POSITION_SCALE) {
                break;
            }
        }
        // Newton may stop at its iteration limit: the rest position is one only if the rack
        // forces balance, to a tolerance relative to the gear force at this windup scale.
        let r_p = gear.pinion_radius;
        let force_scale = gear.stiffness / r_p * (output_angle.abs() + REST_POSITION_SCALE / r_p)
            + rack_assist.abs() / r_p
            + (moments.left.abs() + moments.right.abs()) * self.linkage.kinematics(0.0).ratio().abs();
        (s.is_finite() && self.linkage.closes_at(s) && residual(s).abs() <= REST_FORCE_TOLERANCE * force_scale).then_some(s)
    }

    /// The state at rest with the steering wheel at `steering_wheel_angle`: the rack where
    /// gear torque, kingpin moments and end stops balance, and with assist the lower column
    /// where torsion bar, assist and gear balance, the motor delivering the assist's demand
    /// (the rotor, with a compliant gear, where its mesh carries it), the sensor reading the
    /// twist; friction bristles relaxed. Fails when no such rack position exists within the
    /// linkage's range.
    pub fn rest_state(&self, steering_wheel_angle: f64, moments: &Loads) -> Result<State, StepError> {
        if let (Some(sbw), Some(law), Some(motor)) = (&self.by_wire, &self.assist, &self.motor) {
            if !moments.clutch {
                return self.by_wire_rest(sbw, law, motor, steering_wheel_angle, moments);
            }
            // Clutched from the start: the mechanical system, its joints without offset.
            let state = self.mechanical_rest(steering_wheel_angle, moments)?;
            return Ok(State { clutch: crate::model::states::Clutch { closed: true, ..Default::default() }, ..state });
        }
        self.mechanical_rest(steering_wheel_angle, moments)
    }

    /// [`Self::rest_state`] of the shaft from the steering wheel to the rack.
    fn mechanical_rest(&self, steering_wheel_angle: f64, moments: &Loads) -> Result<State, StepError> {
        let (Some(law), Some(motor)) = (&self.assist, self.motor) else {
            let output_angle = self.cardan.drive_kinematics(steering_wheel_angle).output_angle;
            let s = self.rack_at_rest(output_angle, 0.0, moments).ok_or(StepError::NonFinite)?;
            return Ok(State {
                steering_wheel_angle,
                column_angle: steering_wheel_angle,
                rack_position: s,
                ..State::default()
            });
        };
        // The column's torque balance at rest as a function of its angle, with the rack at
        // rest for it and the motor delivering the assist's demand.
        let column = |theta_c: f64| -> Option<(f64, f64, f64)> {
            let bar = self.torsion_bar(steering_wheel_angle - theta_c, 0.0);
            let demand = law.demand(&AssistInputs {
                torsion_bar_torque: bar.measured,
                vehicle_speed: moments.vehicle_speed,
                column_angle: theta_c,
                column_speed: 0.0,
                external: moments.external_assist,
            });
            let delivered = motor.deliver(demand / motor.reduction, 0.0) * motor.reduction;
            let split = self.split(delivered);
            let kin = self.cardan.drive_kinematics(theta_c);
            let s = self.rack_at_rest(kin.output_angle, split.rack, moments)?;
            let gear_torque = self.gear.torque(kin.output_angle, 0.0, s, 0.0);
            Some((bar.torque + split.column - kin.ratio * (gear_torque - split.pinion), s, demand))
        };
        // The residual falls with theta_c at the rate of the torsion bar and the gear together
        // (faster where the bar meets its stop): bracket its root from the rigid column, then
        // close in by the Illinois method (a secant that keeps the bracket, so the stop's kink
        // cannot throw it).
        let tolerance = REST_COLUMN_TOLERANCE.max(1e-9 * self.parameters.torsion_bar_stiffness);
        let residual = |theta_c: f64| column(theta_c).map(|r| r.0).ok_or(StepError::NonFinite);
        let b = bracketed_root(residual, steering_wheel_angle, 1e-3, REST_COLUMN_TOLERANCE)?;
        let (residual, s, demand) = column(b).ok_or(StepError::NonFinite)?;
        if !(residual.abs() <= tolerance) {
            return Err(StepError::NonFinite);
        }
        let mut state = State {
            steering_wheel_angle,
            column_angle: b,
            rack_position: s,
            assist_torque: if law.time_constant > 0.0 { demand } else { 0.0 },
            sensor_torque: if self.inverse_sensor_time_constant > 0.0 { self.torsion_bar(steering_wheel_angle - b, 0.0).measured } else { 0.0 },
            ..State::default()
        };
        let kin = self.cardan.drive_kinematics(b);
        let mut y = state.to_vector();
        let (shaft, _) = self.driven_shaft(law.location, &y, &kin);
        y[slot::MOTOR_ANGLE] = match motor.gear {
            MotorGear::Rigid => shaft * motor.reduction,
            // The mesh wound by what it carries, beyond half its play.
            MotorGear::Compliant(mesh) => {
                let delivered = motor.deliver(demand / motor.reduction, 0.0) * motor.reduction;
                let windup = if delivered == 0.0 { 0.0 } else { delivered / mesh.stiffness + delivered.signum() * mesh.gap };
                (shaft + windup) * motor.reduction
            }
        };
        state.motor_angle = y[slot::MOTOR_ANGLE];
        Ok(state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dynamics::testing::system_with;
    use crate::model::Drive;

    #[test]
    fn rest_state_balances_the_rack() {
        let system = system_with(|_| {});
        let moments = Loads::new(30.0, -10.0);
        let state = system.rest_state(0.8, &moments).unwrap();
        let out = system.outputs(&state, Drive::Angle { angle: 0.8, speed: 0.0, acceleration: 0.0 }, &moments);
        let residual = out.pinion_torque / system.gear().pinion_radius + out.rack_force;
        assert!(residual.abs() < 1e-9, "residual rack force {residual}");
    }
}
