//! Dry friction with a presliding (bristle) state, event-free: the elasto-plastic model of
//! Dupont, Hayward, Armstrong and Altpeter (2002), with the bristle damping clamped so that
//! it never drives.
//!
//! A bristle of stiffness `sigma_0` deflects by `z` while the surface moves at `v`:
//!
//! ```text
//! z_dot = v (1 - g),   g = alpha(z) |z| / z_ss  when v z > 0, else 0
//! F     = sigma_0 z + sigma_1 v max(0, 1 - g)
//! ```
//!
//! with the steady deflection `z_ss = F_c / sigma_0` of the sliding level `F_c`. `alpha` is
//! 0 up to the breakaway deflection `z_ba = BREAKAWAY_FRACTION z_ss`, rises smoothly to 1 at
//! `z_ss` and stays 1 beyond. Below breakaway the bristle is a spring: under a constant load
//! below it nothing creeps. At `z_ss` the bristle stops deflecting and the contact slides
//! with `F = F_c`. Nothing switches, so fixed-step integration sees a smooth right-hand side
//! (no chatter), and the model is passive: the power it takes from the moving body, `F v`,
//! exceeds the rate of its stored energy `sigma_0 z^2 / 2` by
//! `sigma_0 z v g + sigma_1 v^2 max(0, 1 - g) >= 0` (g > 0 only when `v z > 0`).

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
}

impl Friction {
    /// A contact of sliding level `level` and bristle stiffness `stiffness` on a body of
    /// mass (or inertia) `mass`.
    pub fn new(level: f64, stiffness: f64, mass: f64) -> Self {
        Friction { level, stiffness, damping: 2.0 * BRISTLE_DAMPING_RATIO * (stiffness * mass).sqrt() }
    }

    /// No friction.
    pub const NONE: Friction = Friction { level: 0.0, stiffness: 1.0, damping: 0.0 };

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

    /// Friction force (opposing the motion when positive along `v`) and the bristle rate
    /// `z_dot`, at deflection `z` and surface speed `v`.
    #[inline]
    pub fn evaluate(&self, z: f64, v: f64) -> (f64, f64) {
        if !self.is_on() {
            return (0.0, 0.0);
        }
        let steady = self.level / self.stiffness;
        let g = if v * z > 0.0 {
            let w = z.abs() / steady;
            let alpha = if w <= BREAKAWAY_FRACTION {
                0.0
            } else if w >= 1.0 {
                1.0
            } else {
                let t = (w - BREAKAWAY_FRACTION) / (1.0 - BREAKAWAY_FRACTION);
                t * t * (3.0 - 2.0 * t)
            };
            alpha * w
        } else {
            0.0
        };
        let rate = v * (1.0 - g);
        (self.stiffness * z + self.damping * v * (1.0 - g).max(0.0), rate)
    }

    /// Energy stored in the bristle, `sigma_0 z^2 / 2`.
    #[inline]
    pub fn energy(&self, z: f64) -> f64 {
        if self.is_on() {
            0.5 * self.stiffness * z * z
        } else {
            0.0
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
    fn below_breakaway_the_bristle_is_a_spring_and_at_steady_deflection_it_slides() {
        let f = contact();
        let steady = 2.0 / 1000.0;
        let z = 0.5 * steady;
        let (force, rate) = f.evaluate(z, 0.3);
        assert_eq!(rate, 0.3, "elastic: the bristle follows the surface");
        assert!((force - (1000.0 * z + f.damping() * 0.3)).abs() < 1e-12);
        let (force, rate) = f.evaluate(steady, 0.3);
        assert_eq!(rate, 0.0, "sliding: the bristle holds its deflection");
        assert!((force - 2.0).abs() < 1e-12, "sliding at the friction level: {force}");
        // Moving back unloads elastically at once.
        assert_eq!(f.evaluate(steady, -0.3).1, -0.3);
    }

    #[test]
    fn the_contact_never_gives_out_more_power_than_its_bristle_stores() {
        let f = contact();
        let steady = 2.0 / 1000.0;
        for i in -40..=40 {
            for j in -20..=20 {
                let (z, v) = (i as f64 * 0.03 * steady, j as f64 * 0.1);
                let (force, rate) = f.evaluate(z, v);
                let dissipation = force * v - f.stiffness() * z * rate;
                assert!(dissipation >= -1e-15, "z = {z}, v = {v}: {dissipation}");
            }
        }
    }

    #[test]
    fn a_contact_without_level_does_nothing() {
        assert_eq!(Friction::NONE.evaluate(0.1, 2.0), (0.0, 0.0));
        assert_eq!(Friction::new(0.0, 2000.0, 0.04).energy(1.0), 0.0);
    }
}
