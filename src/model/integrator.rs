//! The time integrator: the classical fourth-order Runge-Kutta method on a small
//! fixed-size state.
//!
//! Why this method: the steering system is smooth between communication points and only
//! mildly stiff (its fastest mode, rack on gear compliance, sits near 200 rad/s; the end
//! stops near 400 rad/s), so at the internal step used here `|h lambda|` stays well inside
//! RK4's stability region, and a fourth-order explicit method gives the most accuracy per
//! derivative evaluation. An implicit method would pay a Jacobian and a linear solve per
//! step for stability this model does not need. Nothing here allocates.

use nalgebra::SVector;

/// Advances `y` by one step `h` of `dy/dt = f(tau, y)`, where `tau` is the time since the
/// start of the step. Returns the new state.
#[inline]
pub fn rk4_step<const N: usize>(y: &SVector<f64, N>, h: f64, f: impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>) -> SVector<f64, N> {
    let mut next = *y;
    rk4_step_leading::<N, N>(&mut next, h, f);
    next
}

/// [`rk4_step`] of the first `M` entries of `y` in place, the others held as they are (`f`
/// sees them so): for a state whose later entries have no rate over the step, which then
/// cost nothing to carry through the stages.
#[inline]
pub fn rk4_step_leading<const M: usize, const N: usize>(
    y: &mut SVector<f64, N>,
    h: f64,
    mut f: impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
) {
    const { assert!(M <= N, "the entries stepped are among the state's") };
    let (half, sixth) = (0.5 * h, h / 6.0);
    let start: [f64; M] = std::array::from_fn(|i| y[i]);
    // Each stage's state is y with its first M entries moved from the start along the
    // stage before's rates.
    let k1 = f(0.0, y);
    for i in 0..M {
        y[i] = start[i] + k1[i] * half;
    }
    let k2 = f(half, y);
    for i in 0..M {
        y[i] = start[i] + k2[i] * half;
    }
    let k3 = f(half, y);
    for i in 0..M {
        y[i] = start[i] + k3[i] * h;
    }
    let k4 = f(h, y);
    for i in 0..M {
        y[i] = start[i] + (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * sixth;
    }
}

/// Number of equal substeps so that none is longer than `max_step`.
#[inline]
pub fn substeps(interval: f64, max_step: f64) -> usize {
    // A step that is longer than max_step only by rounding stays one step.
    let steps = interval / max_step - 1e-9;
    if steps <= 1.0 {
        // The common case, without the rounding up (a libm call on baseline x86_64).
        return 1;
    }
    let n = steps.ceil();
    if n.is_finite() && n >= 1.0 {
        n as usize
    } else {
        1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector2, Vector3};

    /// Damped oscillator with a time-dependent force: a closed-form solution to compare with.
    fn integrate_oscillator(h: f64, t_end: f64) -> Vector2<f64> {
        // x'' + x = cos(2 t), x(0) = 1, x'(0) = 0  =>  x = (4/3) cos t - (1/3) cos 2t.
        let mut y = Vector2::new(1.0, 0.0);
        let n = (t_end / h).round() as usize;
        for k in 0..n {
            let t0 = k as f64 * h;
            y = rk4_step(&y, h, |tau, y| Vector2::new(y[1], -y[0] + (2.0 * (t0 + tau)).cos()));
        }
        y
    }

    fn exact(t: f64) -> Vector2<f64> {
        Vector2::new(4.0 / 3.0 * t.cos() - (2.0 * t).cos() / 3.0, -4.0 / 3.0 * t.sin() + 2.0 / 3.0 * (2.0 * t).sin())
    }

    #[test]
    fn converges_with_fourth_order() {
        let t_end = 5.0;
        let errors: Vec<f64> = [0.1, 0.05, 0.025, 0.0125]
            .iter()
            .map(|&h| (integrate_oscillator(h, t_end) - exact(t_end)).norm())
            .collect();
        for pair in errors.windows(2) {
            let order = (pair[0] / pair[1]).log2();
            assert!((order - 4.0).abs() < 0.15, "observed order {order} from errors {errors:?}");
        }
    }

    /// The leading entries step as the whole state does, bit for bit, when the others have
    /// no rate; those are held as they are (a negative zero too, which `y + 0 h` would not).
    #[test]
    fn the_leading_entries_step_alone_as_in_the_whole_state() {
        let oscillator = |tau: f64, y: &Vector3<f64>| Vector3::new(y[1], -y[0] + (2.0 * tau).cos(), 0.0);
        let y = Vector3::new(0.3, -1.2, -0.0);
        let whole = rk4_step(&y, 0.01, oscillator);
        let mut leading = y;
        rk4_step_leading::<2, 3>(&mut leading, 0.01, oscillator);
        assert_eq!((whole[0].to_bits(), whole[1].to_bits()), (leading[0].to_bits(), leading[1].to_bits()));
        assert_eq!((whole[2].to_bits(), leading[2].to_bits()), (0.0f64.to_bits(), (-0.0f64).to_bits()));
    }

    #[test]
    fn substeps_cover_the_interval() {
        assert_eq!(substeps(1e-3, 1e-3), 1);
        assert_eq!(substeps(1.0001e-3, 1e-3), 2);
        assert_eq!(substeps(10.0, 1e-3), 10_000);
        assert_eq!(substeps(0.0, 1e-3), 1);
        assert_eq!(substeps(0.1 + 0.2 - 0.3 + 1e-3, 1e-3), 1);
    }
}
