//! Contacts that engage beyond a gap: a stiff spring with damping that comes in with the
//! penetration (DESIGN.md sections 2.4 and 9). One law serves the rack's end stops, the
//! torsion bar's stop and the free play (lash) of a gear, which is a spring with a gap on
//! both sides of its centre.
//!
//! ```text
//! p = |x| - g                      penetration beyond the gap g (no force while p <= 0)
//! F = -sign(x) k p - e(p) c v      e(p) = min(1, p / p_ramp)
//! ```
//!
//! The restoring force `F` acts on the body at `x` moving at `v`. The damping is ramped in
//! over the first `p_ramp` of penetration, so the force is continuous at contact (no jump
//! when the contact closes at speed, no chatter at any step); the spring part is
//! conservative (energy `k p^2 / 2`) and the damping part never gives energy back, so the
//! contact is passive. Generic over the scalar ([`Real`]) for directional derivatives.

use super::scalar::Real;

/// A contact beyond a gap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gap {
    /// Half the free play, or the distance to the stop, `g` (m or rad).
    pub gap: f64,
    /// Contact stiffness `k` (N/m or N.m/rad).
    pub stiffness: f64,
    /// Contact damping `c` (N.s/m or N.m.s/rad), fully engaged at `ramp` of penetration.
    pub damping: f64,
    /// Penetration over which the damping comes in, `p_ramp` (m or rad).
    pub ramp: f64,
    /// `1 / p_ramp`, set by [`Gap::new`].
    inverse_ramp: f64,
}

impl Gap {
    /// A contact beyond `gap` of stiffness `stiffness`, its damping `damping` fully engaged
    /// at `ramp` of penetration.
    pub fn new(gap: f64, stiffness: f64, damping: f64, ramp: f64) -> Gap {
        Gap { gap, stiffness, damping, ramp, inverse_ramp: 1.0 / ramp }
    }

    /// The penetration beyond the gap at `x` (zero or negative: no contact).
    #[inline]
    pub fn penetration<T: Real>(&self, x: T) -> T {
        x.abs() - self.gap
    }

    /// The restoring force on the body at `x` moving at `v`: zero inside the gap.
    #[inline]
    pub fn force<T: Real>(&self, x: T, v: T) -> T {
        let penetration = self.penetration(x);
        if penetration.no_more_than(T::from(0.0)) {
            return T::from(0.0);
        }
        let engagement = (penetration * self.inverse_ramp).at_most(1.0);
        // (A NaN x has a NaN penetration: the force is NaN whatever its sign.)
        penetration * (-x.sign() * self.stiffness) - engagement * self.damping * v
    }

    /// The energy in the contact's spring, `k p^2 / 2`.
    #[inline]
    pub fn energy<T: Real>(&self, x: T) -> T {
        let penetration = self.penetration(x).at_least(0.0);
        penetration * penetration * (0.5 * self.stiffness)
    }
}

/// A gear spring with free play: the torque it carries at windup `x` and windup rate `v`,
/// `k (x - sign(x) b / 2)` beyond the half play `b / 2`, with its damping only in contact
/// (ramped in over `ramp`), zero inside the play. (A gear without play is the plain spring
/// and damper `k x + c v`, which the callers use as it is.)
#[inline]
pub fn with_free_play<T: Real>(play: &Gap, x: T, v: T) -> T {
    -play.force(x, v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stop() -> Gap {
        Gap::new(0.075, 5e6, 5e3, 0.5e-3)
    }

    #[test]
    fn no_force_inside_the_gap_and_the_spring_beyond_it() {
        let g = stop();
        assert_eq!(g.force(0.07, 3.0), 0.0);
        assert_eq!(g.force(-0.075, -3.0), 0.0);
        // Well past the ramp, at rest: -k p toward the gap.
        assert!((g.force(0.077, 0.0) + 5e6 * 0.002).abs() < 1e-6);
        assert!((g.force(-0.077, 0.0) - 5e6 * 0.002).abs() < 1e-6);
    }

    #[test]
    fn the_force_is_continuous_at_contact_at_any_speed() {
        let g = stop();
        for v in [-10.0, -0.1, 0.0, 0.1, 10.0] {
            let just_in = g.force(0.075 + 1e-12, v);
            assert!(just_in.abs() < 1e-3, "at {v} m/s the contact starts at {just_in} N");
        }
    }

    #[test]
    fn damping_comes_in_over_the_ramp_and_opposes_the_motion() {
        let g = stop();
        let quarter = g.force(0.075 + 0.125e-3, 1.0) - g.force(0.075 + 0.125e-3, 0.0);
        assert!((quarter + 0.25 * 5e3).abs() < 1e-9, "{quarter}");
        let full = g.force(0.076, 1.0) - g.force(0.076, 0.0);
        assert!((full + 5e3).abs() < 1e-9, "{full}");
    }

    #[test]
    fn the_spring_force_is_minus_the_slope_of_its_energy() {
        let g = stop();
        for x in [0.0751, 0.08, -0.09] {
            let h = 1e-7;
            let slope = (g.energy(x + h) - g.energy(x - h)) / (2.0 * h);
            assert!((g.force(x, 0.0) + slope).abs() < 1e-6 * slope.abs(), "{x}");
        }
        assert_eq!(g.energy(0.05), 0.0);
    }

    /// A mass bouncing into the contact and out again leaves with less energy than it came
    /// with, never more: the contact is passive.
    #[test]
    fn a_bounce_takes_energy_and_never_gives_it() {
        let g = stop();
        let mass = 30.0;
        let (mut x, mut v) = (0.07, 1.0);
        let h = 1e-6;
        let energy = |x: f64, v: f64| 0.5 * mass * v * v + g.energy(x);
        let e0 = energy(x, v);
        let mut last = e0;
        for _ in 0..40_000 {
            // Semi-implicit Euler is symplectic for the spring: the drift it leaves is far
            // below what the damping takes.
            v += h * g.force(x, v) / mass;
            x += h * v;
            let e = energy(x, v);
            assert!(e <= last * (1.0 + 1e-6), "energy rose from {last} to {e}");
            last = e;
        }
        assert!(v < 0.0, "bounced back");
        assert!(last < e0, "the damping took some: {last} of {e0}");
    }

    #[test]
    fn free_play_is_a_dead_zone_as_wide_as_the_play() {
        let play = Gap::new(0.01, 115.0, 0.5, 1e-4);
        assert_eq!(with_free_play(&play, 0.009, 2.0), 0.0);
        assert!((with_free_play(&play, 0.03, 0.0) - 115.0 * 0.02).abs() < 1e-12);
        assert!((with_free_play(&play, -0.03, 0.0) + 115.0 * 0.02).abs() < 1e-12);
        // Beyond the ramp, the spring and damper of the windup past the play.
        let (x, v) = (0.02, -0.3);
        assert!((with_free_play(&play, x, v) - (115.0 * (x - 0.01) + 0.5 * v)).abs() < 1e-12);
    }
}
