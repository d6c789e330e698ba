//! The tyre's bore (scrub) torque: each front tyre's contact patch twisted against the road,
//! an elasto-plastic bristle in the wheel's steer angle that the rolling wheel carries away
//! (harness/README.md, "The car at low speed"; the harness's `low_speed_moments.BorePatch`,
//! the same law and the same operations; Sharp, R. S. and Granger, R., "On car steering
//! torques at parking speeds", Proc. IMechE Part D 217, 2003).
//!
//! The patch has torsional stiffness `k_b`, deflection `z`, moment `-k_b z` and the sliding
//! level of a circular patch of radius `R_p` under uniform pressure in pure spin,
//! `M_bore = (2/3) mu F_z R_p`. As the wheel turns by `d delta` and rolls `dx`:
//!
//! ```text
//! dz = s(z, d delta) d delta - z dx / L_b
//! s  = 1                  below the breakaway deflection 0.7 z_ss, or moving back
//! s  = 1 - |z| / z_ss     beyond it, moving on;  z_ss = M_bore / k_b
//! ```
//!
//! the slope law of the steering's friction (src/model/friction.rs), with the tread leaving
//! the patch with its twist over the relaxation length `L_b`. For a step at constant steer
//! rate and speed [`BorePatch::deflect`] is the exact flow of that law: written along the turn
//! (`w = z sign(turn)`, `u = |turn|`, `a = rolled / L_b`, `f` the share of the step gone),
//! below breakaway `dw/df = u - a w`, beyond it `dw/df = u - (u / z_ss + a) w`, each an
//! exponential relaxation to its own equilibrium, the crossing of the breakaway deflection a
//! logarithm. Nothing switches, so there is no event and no chatter at any step; at
//! standstill it is the steering friction's displacement map. Passive: the power taken,
//! `k_b z omega`, exceeds the stored energy's rate by `k_b z omega (1 - s) + k_b z^2 V / L_b`,
//! never negative.

/// Deflection at which the patch starts to slip, as a fraction of its steady deflection (the
/// steering friction's, src/model/friction.rs).
pub const BREAKAWAY_FRACTION: f64 = 0.7;

/// One front tyre's patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BorePatch {
    /// Sliding level `M_bore`, N.m.
    level: f64,
    /// Torsional stiffness `k_b`, N.m/rad.
    stiffness: f64,
    /// Steady (sliding) deflection `z_ss = M_bore / k_b`, rad.
    steady: f64,
    /// Breakaway deflection `0.7 z_ss`, rad.
    breakaway: f64,
    /// `1 / L_b`, 1/m.
    per_length: f64,
}

impl BorePatch {
    /// The patch of radius `patch_radius` (m) under `load` (N) with friction coefficient
    /// `friction`, level `(2/3) mu F_z R_p`, torsional stiffness `stiffness` (N.m/rad), losing
    /// its twist over `relaxation_length` (m) rolled.
    pub fn new(friction: f64, load: f64, patch_radius: f64, stiffness: f64, relaxation_length: f64) -> Self {
        let level = 2.0 / 3.0 * friction * load * patch_radius;
        let steady = level / stiffness;
        BorePatch { level, stiffness, steady, breakaway: BREAKAWAY_FRACTION * steady, per_length: 1.0 / relaxation_length }
    }

    /// True when every coefficient is finite and the patch has a level (parameters far
    /// outside any physical range overflow or underflow them).
    pub fn is_usable(&self) -> bool {
        [self.level, self.stiffness, self.steady, self.per_length].iter().all(|x| x.is_finite()) && self.steady > 0.0
    }

    /// Sliding level `M_bore`, N.m.
    pub fn level(&self) -> f64 {
        self.level
    }

    /// Steady (sliding) deflection `z_ss`, rad.
    pub fn steady(&self) -> f64 {
        self.steady
    }

    /// The patch's moment on the wheel at `deflection` (rad), N.m, positive steering left.
    #[inline]
    pub fn moment(&self, deflection: f64) -> f64 {
        -self.stiffness * deflection
    }

    /// Energy stored in the twisted patch, J.
    pub fn energy(&self, deflection: f64) -> f64 {
        0.5 * self.stiffness * deflection * deflection
    }

    /// The deflection (rad) after the wheel turns by `turn` (rad) while rolling `rolled` (m),
    /// both at constant rates: the exact flow of the module's law.
    pub fn deflect(&self, deflection: f64, turn: f64, rolled: f64) -> f64 {
        let (steady, breakaway) = (self.steady, self.breakaway);
        let relax = rolled * self.per_length;
        if turn == 0.0 {
            return if relax > 0.0 { deflection * (-relax).exp() } else { deflection };
        }
        let direction = if turn > 0.0 { 1.0 } else { -1.0 };
        let (w, u) = (deflection * direction, turn.abs());
        if w < breakaway {
            // Elastic: dw/df = u - relax w.
            let rest = if relax == 0.0 {
                if w + u <= breakaway {
                    return (w + u) * direction;
                }
                1.0 - (breakaway - w) / u
            } else {
                let target = u / relax;
                let end = w * (-relax).exp() - target * (-relax).exp_m1();
                if end <= breakaway {
                    return end * direction; // it never reaches the breakaway deflection in this step
                }
                1.0 - ((breakaway - w) / (target - breakaway)).ln_1p() / relax
            };
            // From the breakaway deflection on: dw/df = u - rate w.
            let rate = u / steady + relax;
            let target = u / rate;
            if target < breakaway {
                return breakaway * direction; // the two flows meet at the breakaway deflection
            }
            return (breakaway * (-rate * rest).exp() - target * (-rate * rest).exp_m1()) * direction;
        }
        // Slipping: dw/df = u - rate w.
        let rate = u / steady + relax;
        let target = u / rate;
        let end = w * (-rate).exp() - target * (-rate).exp_m1();
        if target >= breakaway || end >= breakaway {
            return end * direction;
        }
        // Back at the breakaway deflection; relax > 0 here (without rolling the slipping
        // equilibrium is z_ss, beyond it).
        let rest = 1.0 - ((w - target) / (breakaway - target)).ln() / rate;
        let target = u / relax;
        if target > breakaway {
            return breakaway * direction;
        }
        (breakaway * (-relax * rest).exp() - target * (-relax * rest).exp_m1()) * direction
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The harness's typical patch: mu = 1, the harness car's front wheel load, R_p = 85 mm,
    /// k_b = 2500 N.m/rad, L_b = 85 mm.
    fn patch() -> BorePatch {
        BorePatch::new(1.0, 1920.25 * 9.80665 * 1.52 / (2.0 * 2.72), 0.085, 2500.0, 0.085)
    }

    /// Euler on the slope law in `n` substeps: an independent reference.
    fn slope_law(p: &BorePatch, mut z: f64, turn: f64, rolled: f64, n: usize) -> f64 {
        let (steady, breakaway) = (p.steady(), BREAKAWAY_FRACTION * p.steady());
        for _ in 0..n {
            let (du, dx) = (turn / n as f64, rolled / n as f64);
            let slips = du * z > 0.0 && z.abs() >= breakaway;
            z += du * if slips { 1.0 - z.abs() / steady } else { 1.0 } - z * dx / 0.085;
        }
        z
    }

    #[test]
    fn the_level_is_a_circular_patch_sliding_in_pure_spin() {
        let p = patch();
        assert!((p.level() - 298.0).abs() < 0.5, "{}", p.level());
        assert!((p.steady().to_degrees() - 6.83).abs() < 0.01, "{}", p.steady().to_degrees());
        assert!(p.is_usable());
    }

    #[test]
    fn the_map_is_the_flow_of_its_slope_law() {
        let p = patch();
        let s = p.steady();
        for (z0, turn, rolled) in [
            (0.0, 3.0 * s, 0.0),
            (0.5 * s, 0.8 * s, 0.0),
            (-0.9 * s, 2.0 * s, 0.0),
            (0.95 * s, -3.0 * s, 0.0),
            (0.0, 0.5 * s, 0.02),
            (0.0, 3.0 * s, 0.05),
            (0.6 * s, 0.2 * s, 0.3),
            (0.99 * s, 0.05 * s, 0.3),
            (0.9 * s, 0.3 * s, 0.01),
            (-0.4 * s, 0.0, 0.1),
            (0.3 * s, -2.0 * s, 0.2),
        ] {
            let exact = p.deflect(z0, turn, rolled);
            let euler = slope_law(&p, z0, turn, rolled, 400_000);
            assert!((exact - euler).abs() < 2e-5 * s, "({z0}, {turn}, {rolled}): {exact} against Euler {euler}");
            // Many small steps give what one gives.
            let n = 1000;
            let mut z = z0;
            for _ in 0..n {
                z = p.deflect(z, turn / n as f64, rolled / n as f64);
            }
            assert!((z - exact).abs() < 1e-10 * s, "({z0}, {turn}, {rolled}): {z} in steps against {exact}");
        }
    }

    #[test]
    fn at_standstill_the_patch_holds_the_level_and_rolling_carries_it_away() {
        let p = patch();
        let held = p.deflect(0.0, 3.0, 0.0);
        assert!((p.moment(held) + p.level()).abs() < 1e-9 * p.level(), "{}", p.moment(held));
        // Rolled by its relaxation length, the patch keeps 1/e of its twist.
        let rolled = p.deflect(held, 0.0, 0.085);
        assert!((rolled - held * (-1f64).exp()).abs() < 1e-16);
        // Turning steadily at speed, it holds k_b omega L_b / V: 0.1 rad/s at 20 km/h.
        let (omega, speed, h) = (0.1, 20.0 / 3.6, 1e-3);
        let mut z = 0.0;
        for _ in 0..5000 {
            z = p.deflect(z, omega * h, speed * h);
        }
        let viscous = omega * 0.085 / speed;
        assert!((z - viscous).abs() < 1e-6 * viscous, "{z} against {viscous}");
    }

    #[test]
    fn the_patch_never_gives_out_more_than_it_was_given() {
        // Over any small move, the stored energy grows by no more than the work the wheel does
        // on the patch, k_b z d delta (the midpoint of the move).
        let p = patch();
        let s = p.steady();
        for i in -40..=40 {
            for j in -20..=20 {
                for rolled in [0.0, 1e-4] {
                    let (z, turn) = (i as f64 * 0.03 * s, j as f64 * 1e-6);
                    let z1 = p.deflect(z, turn, rolled);
                    let work = 2500.0 * 0.5 * (z + z1) * turn;
                    let dissipated = work - (p.energy(z1) - p.energy(z));
                    assert!(dissipated >= -1e-12, "z = {z}, turn = {turn}, rolled = {rolled}: {dissipated}");
                }
            }
        }
    }
}
