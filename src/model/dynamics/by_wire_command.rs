//! Steer-by-wire's command path and the inverses it needs (DESIGN.md 11): the road-wheel
//! command through the linkage's inverse to a rack position (exact in dual numbers for the
//! equations and the outputs, from a table of the inverse for the step), the ratio
//! law's inverse (the re-base when the clutch opens), and the Cardan joints carried by the
//! rack with the column cut (the chain's inverse).

use crate::model::cardan::CardanKinematics;
use crate::model::scalar::Real;
use crate::model::states::Clutch;
use crate::model::steer_by_wire::{LawAtSpeed, RackCommand, RatioLaw};

use super::by_wire_parts::ByWire;
use super::inputs::LoadValues;
use super::system::SteeringSystem;

/// Newton iterations for the inverses.
pub(super) const INVERSE_ITERATIONS: usize = 60;

/// A stage's command kept for the next stage of the same step ([`SteeringSystem::stepping_command`]):
/// what it was made of (the re-based steering-wheel angle, the speed), and the linkage's
/// `ds / d delta_m` where it put the rack.
#[derive(Debug, Clone, Copy)]
pub(super) struct LastCommand {
    steering_wheel_angle: f64,
    vehicle_speed: f64,
    command: RackCommand<f64>,
    per_angle: f64,
}

impl SteeringSystem {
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
    pub(super) fn command<T: Real>(&self, sbw: &ByWire, theta_sw: T, loads: &LoadValues<T>, law: &LawAtSpeed<T>, clutch: &Clutch, rack_position: f64) -> RackCommand<T> {
        let theta = theta_sw - clutch.rebase;
        let wheel = if sbw.external_command { loads.road_wheel_angle_external } else { sbw.law.road_wheel_angle_at(theta, law) };
        let position = self.linkage.rack_position_for_mean_angle_from(wheel, Some(rack_position));
        // As steer_by_wire::rack_command, with the warm start: the law's gear over the
        // linkage's, zero where the travel's clamp holds the rack.
        let gear = if position.re().abs() >= self.linkage.travel() { T::from(0.0) } else { sbw.law.slope_at(theta, law) / self.linkage.rates(position).ratio() };
        RackCommand { road_wheel_angle: wheel, rack_position: position, gear }
    }

    /// [`Self::command`] for stepping (`f64`): the linkage's inverse from the command table
    /// (kinematics.rs: the exact inverse to 1e-15 m, one polynomial); where it has no cell,
    /// by Newton on the tabulated wheel angles and rack terms (the same tables the step and
    /// the outputs use, to 1e-14); exact where there is no table. `last` is the command of the step's stage
    /// before (None at a step's start): the same angle, speed and wheel angle give it again
    /// (RK4's two midpoint stages, whenever the angle has no second derivative), and Newton
    /// starts from its rack position moved by the linear step to the new wheel angle, else
    /// from the rack's position `rack_position`, where the command mostly is.
    #[inline]
    pub(super) fn stepping_command(&self, theta_sw: f64, loads: &LoadValues<f64>, law: &LawAtSpeed<f64>, clutch: &Clutch, rack_position: f64, last: &mut Option<LastCommand>) -> RackCommand<f64> {
        let Some(sbw) = &self.by_wire else { unreachable!("steer-by-wire only") };
        let tables = self.tables.0.as_ref().map(|t| &t.rack);
        let (Some(wheels), Some(terms)) = (tables.and_then(|t| t.wheels.as_ref()), tables.and_then(|t| t.terms.as_ref())) else {
            return self.command(sbw, theta_sw, loads, law, clutch, rack_position);
        };
        let theta = theta_sw - clutch.rebase;
        let speed = loads.vehicle_speed;
        let wheel = if sbw.external_command { loads.road_wheel_angle_external } else { sbw.law.road_wheel_angle_at(theta, law) };
        if let Some(l) = last {
            if l.steering_wheel_angle == theta && l.vehicle_speed == speed && l.command.road_wheel_angle == wheel {
                return l.command;
            }
        }
        let (low, high) = self.linkage.mean_angle_range();
        let travel = self.linkage.travel();
        if wheel <= low || wheel >= high {
            *last = None;
            return RackCommand { road_wheel_angle: wheel, rack_position: if wheel <= low { -travel } else { travel }, gear: 0.0 };
        }
        if let Some([s, per_angle]) = self.command_at(wheel) {
            let command = RackCommand { road_wheel_angle: wheel, rack_position: s.clamp(-travel, travel), gear: sbw.law.slope_at(theta, law) * per_angle };
            *last = Some(LastCommand { steering_wheel_angle: theta, vehicle_speed: speed, command, per_angle });
            return command;
        }
        let start = match last {
            Some(l) => l.command.rack_position + (wheel - l.command.road_wheel_angle) * l.per_angle,
            None => rack_position,
        };
        let mut s = start.clamp(-travel, travel);
        let mut rate = 0.0;
        for _ in 0..INVERSE_ITERATIONS {
            let (Some([left, right]), Some(t)) = (wheels.at(s), terms.at(s)) else {
                *last = None;
                return self.command(sbw, theta_sw, loads, law, clutch, rack_position);
            };
            rate = 0.5 * (t[0] + t[1]);
            let step = (wheel - 0.5 * (left + right)) / rate;
            s = (s + step).clamp(-travel, travel);
            if !(step.abs() > 1e-15 * travel) {
                break;
            }
        }
        let command = RackCommand { road_wheel_angle: wheel, rack_position: s, gear: sbw.law.slope_at(theta, law) / rate };
        *last = Some(LastCommand { steering_wheel_angle: theta, vehicle_speed: speed, command, per_angle: 1.0 / rate });
        command
    }

    /// The steering-wheel angle at which the law commands `wheel_angle` at speed `V` (Newton
    /// on the law, odd and rising in the angle), rad.
    pub(super) fn law_inverse(law: &RatioLaw, wheel_angle: f64, speed: f64) -> f64 {
        // The law at the speed, once: the speed holds over the iterations.
        let at = law.at_speed(speed);
        let mut theta = wheel_angle / law.slope_at(0.0, &at);
        for _ in 0..INVERSE_ITERATIONS {
            let slope = law.slope_at(theta, &at);
            if !(slope > 0.0) {
                break;
            }
            let step = (wheel_angle - law.road_wheel_angle_at(theta, &at)) / slope;
            theta += step;
            if !(step.abs() > 1e-15 * theta.abs().max(1.0)) {
                break;
            }
        }
        theta
    }

}
