//! The rack-and-pinion steering gear with its compliance (DESIGN.md sections 2.2 and 5).
//!
//! The pinion turns rack travel `s` through the pinion angle `theta_p(s)`. With a constant
//! ratio `theta_p = s / r_p`. A variable-ratio rack has the pinion angle per metre of rack
//! `q(s) = 1/r_0` for `|s| <= s_1`, `1/r_1` for `|s| >= s_2`, and between them a quintic
//! blend (C2: value, slope and curvature of `q` match at both ends), so `theta_p(s)`, the
//! integral of `q`, is a polynomial and exact. The one compliance of the model sits between
//! the output shaft of the universal gearing and the rack, as a torsional spring `k_g` and
//! damper `c_g` acting on the pinion; the rack feels `q(s) T_g`. Generic over the scalar
//! ([`Real`]) for directional derivatives.

use super::contact::{with_free_play, Gap};
use super::scalar::Real;

/// Rack and pinion with a compliant pinion shaft and, optionally, a variable ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RackAndPinion {
    /// Pinion pitch radius `r_0` on centre, m.
    pub pinion_radius: f64,
    /// Torsional stiffness `k_g` between output shaft and rack, N.m/rad.
    pub stiffness: f64,
    /// Torsional damping `c_g` between output shaft and rack, N.m.s/rad.
    pub damping: f64,
    /// `1 / r_0`, 1/m (what the equations multiply by).
    inverse_radius: f64,
    ratio: VariableRatio,
    /// Free play between the output shaft and the pinion (the joints' clearance and the
    /// mesh's backlash): the spring then carries torque only beyond it, damped only in
    /// contact. None: no play.
    play: Option<Gap>,
}

/// Fraction of the free play over which the gear's contact damping comes in (at least
/// [`PLAY_RAMP_FLOOR`]).
const PLAY_RAMP_FRACTION: f64 = 0.1;
/// The least windup over which the gear's contact damping comes in, rad.
const PLAY_RAMP_FLOOR: f64 = 1e-5;

/// The variable part of the ratio: none, or a blend from `1/r_0` to `1/r_1`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum VariableRatio {
    Constant,
    Blend(Blend),
}

/// The blend of a variable ratio, from `1/r_0` within `+-s_1` to `1/r_1` beyond `+-s_2`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Blend {
    /// `s_1`, `s_2`, m.
    start: f64,
    end: f64,
    /// `q_1 - q_0`, rad/m.
    step: f64,
    /// `1 / (s_2 - s_1)`, 1/m.
    inverse_width: f64,
}

/// The quintic smoothstep `S(u) = 10u^3 - 15u^4 + 6u^5` on [0, 1]: 0 to 1 with zero slope
/// and curvature at both ends.
#[inline]
fn smoothstep<T: Real>(u: T) -> T {
    u * u * u * ((u * 6.0 + -15.0) * u + 10.0)
}

/// `integral of S from 0 to u = 2.5u^4 - 3u^5 + u^6`.
#[inline]
fn smoothstep_integral<T: Real>(u: T) -> T {
    u * u * u * u * ((u + -3.0) * u + 2.5)
}

impl RackAndPinion {
    /// A constant-ratio gear.
    pub fn new(pinion_radius: f64, stiffness: f64, damping: f64) -> Self {
        RackAndPinion { pinion_radius, stiffness, damping, inverse_radius: 1.0 / pinion_radius, ratio: VariableRatio::Constant, play: None }
    }

    /// A gear whose pinion radius goes from `pinion_radius` within `+-start` to
    /// `end_radius` beyond `+-end` (m); `start < end`. Equal radii give a constant ratio.
    pub fn with_variable_ratio(pinion_radius: f64, stiffness: f64, damping: f64, end_radius: f64, start: f64, end: f64) -> Self {
        let mut gear = RackAndPinion::new(pinion_radius, stiffness, damping);
        if end_radius != pinion_radius {
            gear.ratio = VariableRatio::Blend(Blend { start, end, step: 1.0 / end_radius - 1.0 / pinion_radius, inverse_width: 1.0 / (end - start) });
        }
        gear
    }

    /// The gear with `lash` (rad) of free play between the output shaft and the pinion: a
    /// dead zone in its spring, its damping only in contact. No play leaves it as it is.
    pub fn with_play(mut self, lash: f64) -> Self {
        self.play = (lash > 0.0).then(|| Gap::new(0.5 * lash, self.stiffness, self.damping, (PLAY_RAMP_FRACTION * lash).max(PLAY_RAMP_FLOOR)));
        self
    }

    /// `1 / r_0`, the pinion's radius on centre inverted, 1/m.
    #[inline]
    pub fn inverse_radius(&self) -> f64 {
        self.inverse_radius
    }

    /// Half the free play, rad (0 without play).
    pub fn half_play(&self) -> f64 {
        self.play.map_or(0.0, |play| play.gap)
    }

    /// The torque of the gear's spring and damper at windup `w` and windup rate `v`:
    /// `k_g w + c_g v`, or with free play the spring beyond it, damped in contact.
    #[inline]
    fn spring<T: Real>(&self, windup: T, rate: T) -> T {
        match &self.play {
            None => windup * self.stiffness + rate * self.damping,
            Some(play) => with_free_play(play, windup, rate),
        }
    }

    /// Pinion angle `theta_p(s)` (rad) that meshes with rack position `s` (m).
    #[inline]
    pub fn pinion_angle<T: Real>(&self, rack_position: T) -> T {
        match self.ratio {
            VariableRatio::Constant => rack_position / self.pinion_radius,
            VariableRatio::Blend(blend) => self.blend(&blend, rack_position).0,
        }
    }

    /// Pinion angle per metre of rack `q(s) = d theta_p / ds`, rad/m.
    #[inline]
    pub fn ratio<T: Real>(&self, rack_position: T) -> T {
        match self.ratio {
            VariableRatio::Constant => T::from(self.inverse_radius),
            VariableRatio::Blend(blend) => self.blend(&blend, rack_position).1,
        }
    }

    /// Pinion angle `theta_p(s)` and its slope `q(s)` together, for a blend (one evaluation of
    /// where `s` is).
    #[inline]
    fn blend<T: Real>(&self, blend: &Blend, rack_position: T) -> (T, T) {
        let Blend { start, end, step, inverse_width } = *blend;
        let base = rack_position * self.inverse_radius;
        let base_ratio = self.inverse_radius;
        let x = rack_position.abs();
        if x.no_more_than(T::from(start)) {
            return (base, T::from(base_ratio));
        }
        let width = end - start;
        // (A NaN position gives NaN values whatever their sign.)
        let sign = rack_position.sign();
        if !T::from(end).no_more_than(x) {
            let u = (x - start) * inverse_width;
            (base + smoothstep_integral(u) * (sign * step * width), smoothstep(u) * step + base_ratio)
        } else {
            (base + (x - end + 0.5 * width) * (sign * step), T::from(base_ratio + step))
        }
    }

    /// Gear torque (see [`Self::torque`]) and the force it puts on the rack with a further
    /// pinion-equivalent torque `extra`, `(T_g, q(s) (T_g + extra))`: the rack equation's
    /// two uses of the gear at one evaluation of the ratio.
    #[inline]
    pub fn torque_and_rack_force<T: Real>(&self, output_angle: T, output_speed: T, rack_position: T, rack_velocity: T, extra: T) -> (T, T) {
        match self.ratio {
            VariableRatio::Constant => {
                let torque = self.torque(output_angle, output_speed, rack_position, rack_velocity);
                (torque, (torque + extra) / self.pinion_radius)
            }
            VariableRatio::Blend(blend) => {
                let (angle, q) = self.blend(&blend, rack_position);
                let torque = self.spring(output_angle - angle, output_speed - q * rack_velocity);
                (torque, q * (torque + extra))
            }
        }
    }

    /// Rack travel per pinion angle at `s`, `1/q(s)`, m/rad (the local pinion radius).
    pub fn local_radius<T: Real>(&self, rack_position: T) -> T {
        match self.ratio {
            VariableRatio::Constant => T::from(self.pinion_radius),
            VariableRatio::Blend(_) => T::from(1.0) / self.ratio(rack_position),
        }
    }

    /// Rack travel for one pinion revolution on centre, the C-factor `2 pi r_p`, m.
    pub fn c_factor(&self) -> f64 {
        std::f64::consts::TAU * self.pinion_radius
    }

    /// Torsional windup `theta_o - theta_p(s)` of the compliant pinion shaft, rad.
    #[inline]
    pub fn windup<T: Real>(&self, output_angle: T, rack_position: T) -> T {
        output_angle - self.pinion_angle(rack_position)
    }

    /// Gear torque `T_g = k_g (theta_o - theta_p(s)) + c_g (omega_o - q(s) s_dot)`, N.m,
    /// from the output-shaft angle and speed and the rack position and velocity.
    #[inline]
    pub fn torque<T: Real>(&self, output_angle: T, output_speed: T, rack_position: T, rack_velocity: T) -> T {
        match self.ratio {
            VariableRatio::Constant => {
                self.spring(output_angle - rack_position / self.pinion_radius, output_speed - rack_velocity / self.pinion_radius)
            }
            VariableRatio::Blend(_) => self.torque_and_rack_force(output_angle, output_speed, rack_position, rack_velocity, T::from(0.0)).0,
        }
    }

    /// Force on the rack of a torque on the pinion, `q(s) T`, N.
    #[inline]
    pub fn rack_force<T: Real>(&self, pinion_torque: T, rack_position: T) -> T {
        match self.ratio {
            VariableRatio::Constant => pinion_torque / self.pinion_radius,
            VariableRatio::Blend(_) => self.ratio(rack_position) * pinion_torque,
        }
    }

    /// The largest pinion angle per metre over the rack travel, rad/m.
    pub fn largest_ratio(&self) -> f64 {
        match self.ratio {
            VariableRatio::Constant => self.inverse_radius,
            VariableRatio::Blend(Blend { step, .. }) => self.inverse_radius.max(self.inverse_radius + step),
        }
    }

    /// Elastic energy stored in the pinion shaft (beyond the free play), J.
    pub fn elastic_energy<T: Real>(&self, output_angle: T, rack_position: T) -> T {
        let windup = self.windup(output_angle, rack_position);
        match &self.play {
            None => windup * windup * (0.5 * self.stiffness),
            Some(play) => play.energy(windup),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gear() -> RackAndPinion {
        RackAndPinion::new(0.00875, 115.0, 0.5)
    }

    fn variable() -> RackAndPinion {
        RackAndPinion::with_variable_ratio(0.00875, 115.0, 0.5, 0.0065, 0.02, 0.05)
    }

    #[test]
    fn variable_ratio_pinion_angle_is_the_integral_of_its_ratio() {
        let g = variable();
        // Composite Simpson over many panels against the closed-form polynomial.
        for &s in &[0.01, 0.02, 0.031, 0.049, 0.05, 0.07, -0.035, -0.075] {
            let n = 20_000;
            let h = s / n as f64;
            let mut sum = g.ratio(0.0) + g.ratio(s);
            for k in 1..n {
                sum += g.ratio(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
            }
            let quadrature = sum * h / 3.0;
            assert!((quadrature - g.pinion_angle(s)).abs() < 1e-10, "s = {s}: {quadrature} vs {}", g.pinion_angle(s));
        }
        // Ends of the blend: the two radii, continuous slope and curvature of q.
        assert_eq!(g.ratio(0.015), 1.0 / 0.00875);
        assert!((g.ratio(0.06) - 1.0 / 0.0065).abs() < 1e-9);
        let d = 1e-5;
        for edge in [0.02, 0.05] {
            let slope = |x: f64| (g.ratio(x + d) - g.ratio(x - d)) / (2.0 * d);
            assert!(slope(edge).abs() < 1e-3 * slope(0.035).abs(), "q' at {edge}");
        }
        assert_eq!(g.pinion_angle(-0.06), -g.pinion_angle(0.06));
    }

    #[test]
    fn torque_and_rack_force_together_are_the_two_apart() {
        for g in [gear(), variable()] {
            for s in [0.0, 0.012, 0.03, 0.049, 0.06, -0.04] {
                let (t, f) = g.torque_and_rack_force(0.3, 1.2, s, 0.05, 0.7);
                let apart = g.torque(0.3, 1.2, s, 0.05);
                assert!((t - apart).abs() <= 1e-12 * apart.abs().max(1.0), "{s}: {t} vs {apart}");
                assert!((f - g.rack_force(apart + 0.7, s)).abs() <= 1e-12 * f.abs().max(1.0), "{s}");
            }
        }
    }

    #[test]
    fn equal_radii_give_the_constant_gear_bit_for_bit() {
        let g = RackAndPinion::with_variable_ratio(0.00875, 115.0, 0.5, 0.00875, 0.02, 0.05);
        for s in [0.0, 0.01, 0.04, -0.07] {
            assert_eq!(g.pinion_angle(s).to_bits(), gear().pinion_angle(s).to_bits());
            assert_eq!(g.torque(0.3, 1.0, s, 0.2).to_bits(), gear().torque(0.3, 1.0, s, 0.2).to_bits());
        }
    }

    #[test]
    fn c_factor_is_rack_travel_per_pinion_turn() {
        let g = gear();
        assert!((g.c_factor() - g.pinion_radius * std::f64::consts::TAU).abs() < 1e-15);
        // One full pinion turn of rack travel meshes with a pinion angle of 2 pi.
        assert!((g.pinion_angle(g.c_factor()) - std::f64::consts::TAU).abs() < 1e-12);
    }

    #[test]
    fn torque_vanishes_when_rack_follows_the_shaft() {
        let g = gear();
        let theta = 0.3;
        let omega = -1.7;
        let t = g.torque(theta, omega, theta * g.pinion_radius, omega * g.pinion_radius);
        assert!(t.abs() < 1e-12);
    }

    #[test]
    fn spring_torque_is_stiffness_times_windup_and_energy_matches_work() {
        let g = RackAndPinion::new(0.00875, 115.0, 0.0);
        let windup = 0.02;
        let t = g.torque(windup, 0.0, 0.0, 0.0);
        assert!((t - g.stiffness * windup).abs() < 1e-12);
        // The work of the spring torque over the windup equals the stored energy.
        let n = 1000;
        let work: f64 = (0..n)
            .map(|k| g.torque((k as f64 + 0.5) * windup / n as f64, 0.0, 0.0, 0.0) * windup / n as f64)
            .sum();
        assert!((work - g.elastic_energy(windup, 0.0)).abs() < 1e-12);
    }

    #[test]
    fn damping_acts_on_relative_speed() {
        let g = gear();
        let t = g.torque(0.0, 2.0, 0.0, 0.0);
        assert!((t - 2.0 * g.damping).abs() < 1e-12);
        let t = g.torque(0.0, 0.0, 0.0, 2.0 * g.pinion_radius);
        assert!((t + 2.0 * g.damping).abs() < 1e-12);
    }
}
