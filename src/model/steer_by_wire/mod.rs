//! Steer-by-wire's physics and control core (DESIGN.md section 11): the parts the
//! steer-by-wire drive train calls, in plain Rust and generic over [`Real`] where they are
//! evaluated inside the equations.
//!
//! - [`ratio_law`]: the road-wheel angle command from the steering-wheel angle and speed.
//! - [`rack_loop`]: the road-wheel actuator's rack position loop.
//! - [`feel`]: the hand-wheel motor's feel torque.
//! - [`rack_command`] (here): that command through the linkage's exact inverse to a rack
//!   position, and the gear `ds / d theta_sw` the law and the linkage make together.
//!
//! The command path, from the hand wheel down:
//!
//! ```text
//! theta_sw, V  --ratio law-->  delta_m*  --linkage inverse-->  s*  --rack loop-->  F_rack
//! F_est, ds*/d theta_sw, theta_fl(V)  --feel-->  T_feel on the hand wheel
//! ```
//!
//! How a drive train calls them at one evaluation (all generic, so the same lines serve
//! `f64` and dual numbers):
//!
//! ```text
//! let command = rack_command(&law, &linkage, theta_sw, speed);                  // s*, ds*/dtheta
//! let out = design.control(&RackLoopInputs { command: command.rack_position, position: s,
//!                          velocity: s_dot }, &loop_states, |demand| limit_at_rack(demand));
//! // out.force at the rack (the rack motor's torque out.force r_p / N), out.derivatives the
//! // loop's three states' rates, out.tracking_error for sbw.trackingError
//! let full_lock = law.full_lock_steering_wheel_angle(speed, linkage.mean_angle_range().1);
//! let feel = feel_law.torque(&FeelInputs { gear: command.gear, full_lock_angle: full_lock,
//!                            rack_force: f_est, .. });                          // on the wheel
//! ```
//!
//! The states these parts need from the caller: the rack loop's [`RACK_LOOP_STATES`] (start
//! them with [`RackLoopDesign::start`]) and the feel friction's bristle deflection (moved by
//! [`FeelLaw::friction`]'s `deflect` with the steering wheel, as the other bristles are).

pub mod feel;
pub mod rack_loop;
pub mod ratio_law;

pub use feel::{FeelAtSpeed, FeelInputs, FeelLaw, FeelParameters, FeelTorque};
pub use rack_loop::{RackLoopDesign, RackLoopInputs, RackLoopOutput, RACK_LOOP_STATES};
pub use ratio_law::{ClampedSpeeds, LawAtSpeed, LawError, RatioLaw, RatioLawParameters, RatioMap};

use super::linkage::TieRodLinkage;
use super::scalar::Real;

/// The command path at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RackCommand<T = f64> {
    /// The law's mean road-wheel angle command `delta_m*`, rad (before the travel's clamp).
    pub road_wheel_angle: T,
    /// The rack position whose mean wheel angle is that command, held to the travel, m.
    pub rack_position: T,
    /// `ds* / d theta_sw`, m/rad: the law's slope over the linkage's `d delta_m / ds` at the
    /// commanded rack position; zero where the travel's clamp holds the rack. By virtual
    /// work the rack force `F` is felt at the hand wheel as `F ds*/d theta_sw`.
    pub gear: T,
}

/// The rack command of `law` and `linkage` at steering-wheel angle `theta_sw` (rad) and
/// vehicle speed `V` (m/s). Dual numbers carry the exact derivatives through the law and the
/// inverse (the implicit function theorem's), so `gear`'s own derivative is exact too.
#[inline]
pub fn rack_command<T: Real>(law: &RatioLaw, linkage: &TieRodLinkage, steering_wheel_angle: T, speed: T) -> RackCommand<T> {
    let road_wheel_angle = law.road_wheel_angle(steering_wheel_angle, speed);
    let rack_position = linkage.rack_position_for_mean_angle(road_wheel_angle);
    let travel = linkage.travel();
    let gear = if rack_position.re().abs() >= travel {
        T::from(0.0)
    } else {
        law.slope(steering_wheel_angle, speed) / linkage.rates(rack_position).ratio()
    };
    RackCommand { road_wheel_angle, rack_position, gear }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::scalar::dual;

    fn linkage() -> TieRodLinkage {
        TieRodLinkage::new(1.40, 0.72, 0.14, 0.14, 0.305, 0.075).unwrap()
    }

    #[test]
    fn the_gear_is_the_derivative_of_the_commanded_rack_position() {
        let l = linkage();
        for n in [0.0, 1.0, 2.0] {
            let law = RatioLaw::new(&RatioLawParameters { law: n, ..RatioLawParameters::DEFAULT }, None).unwrap();
            for theta in [-4.0, -1.0, 0.0, 0.3, 2.0, 5.0] {
                for v in [0.0, 8.0, 30.0] {
                    let c = rack_command(&law, &l, theta, v);
                    let h = 1e-6;
                    let difference = (rack_command(&law, &l, theta + h, v).rack_position - rack_command(&law, &l, theta - h, v).rack_position) / (2.0 * h);
                    assert!((c.gear - difference).abs() < 1e-8 * difference.abs().max(1e-3), "law {n}, {theta} rad, {v} m/s: {} vs {difference}", c.gear);
                    let exact = rack_command(&law, &l, dual(theta, 1.0), dual(v, 0.0));
                    assert!((exact.rack_position.eps - c.gear).abs() < 1e-15, "the dual derivative is the gear");
                    assert!((l.kinematics(c.rack_position).mean_angle() - c.road_wheel_angle).abs() < 1e-14);
                }
            }
        }
        // Along the speed too (law 1 between its speeds, law 2, a map): the dual derivative of
        // the command and of the gear against fourth-order central differences. At h = 1 cm/s
        // their truncation, (h / V)^4, is below 1e-13 of the derivative and the positions'
        // rounding (1e-17 m) over 12 h about 1e-11 of it; a second-order difference at 1e-5
        // m/s had its rounding near 1e-8, where this test used to ask for 1e-8.
        let map = std::sync::Arc::new(RatioMap::parse("theta/V,0,20,40\n0,0,0,0\n1,0.105,0.0667,0.0667\n6,0.63,0.4,0.4\n").unwrap());
        let laws = [
            RatioLaw::new(&RatioLawParameters { law: 1.0, ..RatioLawParameters::DEFAULT }, None).unwrap(),
            RatioLaw::new(&RatioLawParameters { law: 2.0, ..RatioLawParameters::DEFAULT }, None).unwrap(),
            RatioLaw::new(&RatioLawParameters { law: 3.0, ..RatioLawParameters::DEFAULT }, Some(map)).unwrap(),
        ];
        for law in &laws {
            for (theta, v) in [(1.5, 12.0), (-2.5, 18.0), (3.3, 30.0)] {
                let exact = rack_command(law, &l, dual(theta, 0.0), dual(v, 1.0));
                let h = 1e-2;
                let at = |k: f64| rack_command(law, &l, theta, v + k * h);
                let (up2, up, down, down2) = (at(2.0), at(1.0), at(-1.0), at(-2.0));
                let difference = |f: fn(&RackCommand) -> f64| (f(&down2) - f(&up2) + 8.0 * (f(&up) - f(&down))) / (12.0 * h);
                let (position, gear) = (difference(|c| c.rack_position), difference(|c| c.gear));
                assert!((exact.rack_position.eps - position).abs() < 1e-10 * position.abs().max(1e-6), "{law:?} at {theta}, {v}: {} vs {position}", exact.rack_position.eps);
                assert!((exact.gear.eps - gear).abs() < 1e-8 * gear.abs().max(1e-6), "{law:?} at {theta}, {v}: {} vs {gear}", exact.gear.eps);
            }
        }
        // Beyond full lock the rack is held at the travel's end and the gear is zero.
        let law = RatioLaw::new(&RatioLawParameters::DEFAULT, None).unwrap();
        let c = rack_command(&law, &l, 12.0, 0.0);
        assert_eq!((c.rack_position, c.gear), (0.075, 0.0));
    }
}
