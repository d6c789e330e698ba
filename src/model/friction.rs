//! Dry friction with a presliding (bristle) state, event-free: an elasto-plastic model in
//! the sense of Dupont, Hayward, Armstrong and Altpeter (2002), written as a map of the
//! contact's displacement so that it is exact and stable at any step.
//!
//! A bristle of stiffness `sigma_0` deflects by `z` as the contact moves by `dx`:
//!
//! ```text
//! dz/dx = 1                       while |z| < z_ba, or when moving back toward z = 0
//! dz/dx = 1 - |z| / z_ss          beyond z_ba, moving on in the direction of z
//! F     = sigma_0 z + sigma_1 v max(0, 1 - |z| / z_ss)
//! ```
//!
//! with the steady deflection `z_ss = F_c / sigma_0` of the sliding level `F_c` and the
//! breakaway deflection `z_ba = BREAKAWAY_FRACTION z_ss`. Below breakaway the bristle is a
//! spring: under a constant load below it nothing creeps, and a load below `F_c` comes to
//! rest after a finite presliding displacement. Sliding on, `z` tends to `z_ss` and `F` to
//! `F_c`. The deflection is a function of the displacement alone, so over a displacement
//! `dx` it has a closed form (elastic, then an exponential approach to `z_ss` over the
//! length `z_ss`): [`Friction::deflect`] is exact for motion in one direction, and the
//! integrator never has to resolve the bristle's relaxation, which in time runs at `|v| /
//! z_ss`, 5e4 /s at 14 rad/s of steering speed. Nothing switches, so there is no chatter at
//! any step. The contact is passive: the power it takes, `F v`, exceeds the rate of its
//! stored energy `sigma_0 z^2 / 2` by `sigma_0 z v (1 - dz/dx) + sigma_1 v^2 max(0, 1 -
//! |z|/z_ss)`, both never negative (`1 - dz/dx > 0` only when `z` and `v` agree).

use super::scalar::Real;

/// Deflection at which the bristle starts to slip, as a fraction of the steady deflection.
pub const BREAKAWAY_FRACTION: f64 = 0.7;

/// Damping ratio of the bristle on the body it holds; it sets `sigma_1 = 2 zeta sqrt(sigma_0
/// m)`, enough to settle the presliding oscillation within a few cycles.
pub const BRISTLE_DAMPING_RATIO: f64 = 0.5;

/// One friction contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    /// Sliding level `F_c` (N or N.m); 0 switches the contact off.
    level: f64,
    /// Bristle stiffness `sigma_0` (N/m or N.m/rad).
    stiffness: f64,
    /// Bristle damping `sigma_1` (N.s/m or N.m.s/rad).
    damping: f64,
    /// Steady deflection `z_ss = F_c / sigma_0`, its inverse and the breakaway deflection.
    steady: f64,
    inverse_steady: f64,
    breakaway: f64,
}

impl Friction {
    /// A contact of sliding level `level` and bristle stiffness `stiffness` on a body of
    /// mass (or inertia) `mass`.
    pub fn new(level: f64, stiffness: f64, mass: f64) -> Self {
        let steady = level / stiffness;
        Friction {
            level,
            stiffness,
            damping: 2.0 * BRISTLE_DAMPING_RATIO * (stiffness * mass).sqrt(),
            steady,
            inverse_steady: if steady > 0.0 { 1.0 / steady } else { 0.0 },
            breakaway: BREAKAWAY_FRACTION * steady,
        }
    }

    /// No friction.
    pub const NONE: Friction = Friction { level: 0.0, stiffness: 1.0, damping: 0.0, steady: 0.0, inverse_steady: 0.0, breakaway: 0.0 };

    /// True when the contact has a sliding level.
    #[inline]
    pub fn is_on(&self) -> bool {
        self.level > 0.0
    }

    /// Bristle stiffness `sigma_0`.
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// Bristle damping `sigma_1`.
    pub fn damping(&self) -> f64 {
        self.damping
    }

    /// The deflection after the contact moves by `dx` from deflection `z`, exactly for
    /// motion in one direction. (A NaN `dx`, which only a state that is not finite gives and
    /// the step refuses, may leave the steady deflection rather than a NaN.)
    #[inline]
    pub fn deflect<T: Real>(&self, z: T, dx: T) -> T {
        if !self.is_on() || dx.is_zero() {
            return z;
        }
        let (steady, breakaway) = (self.steady, self.breakaway);
        // Along the motion: w is the deflection in the direction of dx, travel its length.
        let direction = dx.sign();
        let (w, travel) = (z * direction, dx.abs());
        // Elastic up to the breakaway deflection (from wherever behind it w starts).
        let elastic = (T::from(breakaway) - w).at_least(0.0);
        let w1 = if travel.no_more_than(elastic) {
            w + travel
        } else if T::from(steady).no_more_than(w) {
            // Sliding on at the steady deflection: it stays there (and exp is not needed).
            T::from(steady)
        } else {
            // Then dw/dx = 1 - w/z_ss: w approaches z_ss exponentially over the length z_ss.
            let start = w.at_least(breakaway);
            T::from(steady) - (T::from(steady) - start) * (-(travel - elastic) * self.inverse_steady).exp()
        };
        w1 * direction
    }

    /// Friction force (opposing the motion when positive along `v`) at deflection `z` and
    /// surface speed `v`.
    #[inline]
    pub fn force<T: Real>(&self, z: T, v: T) -> T {
        if !self.is_on() {
            return T::from(0.0);
        }
        z * self.stiffness + v * self.damping * (T::from(1.0) - z.abs() * self.inverse_steady).at_least(0.0)
    }

    /// Energy stored in the bristle, `sigma_0 z^2 / 2`.
    #[inline]
    pub fn energy<T: Real>(&self, z: T) -> T {
        if self.is_on() {
            z * (0.5 * self.stiffness) * z
        } else {
            T::from(0.0)
        }
    }

    /// The rates (1/s) the contact adds on a body of mass `mass`: the frequency of its
    /// presliding mode and the decay rate of the bristle damping (zeros when off).
    pub fn rates(&self, mass: f64) -> (f64, f64) {
        if self.is_on() {
            ((self.stiffness / mass).sqrt(), self.damping / mass)
        } else {
            (0.0, 0.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact() -> Friction {
        Friction::new(2.0, 1000.0, 0.1)
    }

    #[test]
    fn below_breakaway_the_bristle_is_a_spring_and_sliding_on_it_holds_the_level() {
        let f = contact();
        let steady = 2.0 / 1000.0;
        assert_eq!(f.deflect(0.0, 0.5 * steady), 0.5 * steady, "elastic");
        assert!((f.deflect(0.3 * steady, -0.5 * steady) + 0.2 * steady).abs() < 1e-18, "back through zero, elastic");
        let far = f.deflect(0.0, 40.0 * steady);
        assert!((far - steady).abs() < 1e-12 * steady, "sliding: {far}");
        assert!((f.force(far, 0.0) - 2.0).abs() < 1e-9, "at the friction level");
        // Moving back unloads elastically at once.
        assert_eq!(f.deflect(far, -0.1 * steady), far - 0.1 * steady);
    }

    #[test]
    fn the_map_is_the_flow_of_its_slope_law() {
        // Many small moves give what one move gives: the closed form is the flow of dz/dx.
        let f = contact();
        let steady = 2.0 / 1000.0;
        for (z0, dx) in [(0.0, 3.0 * steady), (0.5 * steady, 0.8 * steady), (-0.9 * steady, 2.0 * steady), (0.95 * steady, -3.0 * steady)] {
            let n = 100_000;
            let mut z = z0;
            for _ in 0..n {
                z = f.deflect(z, dx / n as f64);
            }
            let slope_law = {
                let mut w = z0;
                for _ in 0..n {
                    let step = dx / n as f64;
                    let slips = step * w > 0.0 && w.abs() >= BREAKAWAY_FRACTION * steady;
                    w += step * if slips { 1.0 - w.abs() / steady } else { 1.0 };
                }
                w
            };
            assert!((z - f.deflect(z0, dx)).abs() < 1e-12 * steady, "({z0}, {dx}): {z} vs {}", f.deflect(z0, dx));
            assert!((z - slope_law).abs() < 1e-4 * steady, "({z0}, {dx}): {z} vs Euler {slope_law}");
        }
    }

    #[test]
    fn the_contact_never_gives_out_more_power_than_its_bristle_stores() {
        let f = contact();
        let steady = 2.0 / 1000.0;
        for i in -40..=40 {
            for j in -20..=20 {
                let (z, v) = (i as f64 * 0.03 * steady, j as f64 * 0.1);
                let dx = 1e-9 * v;
                let rate = (f.deflect(z, dx) - z) / 1e-9;
                let dissipation = f.force(z, v) * v - f.stiffness() * z * rate;
                assert!(dissipation >= -1e-9, "z = {z}, v = {v}: {dissipation}");
            }
        }
    }

    #[test]
    fn a_contact_without_level_does_nothing() {
        assert_eq!(Friction::NONE.force(0.1, 2.0), 0.0);
        assert_eq!(Friction::NONE.deflect(0.1, 2.0), 0.1);
        assert_eq!(Friction::new(0.0, 2000.0, 0.04).energy(1.0), 0.0);
    }
}
