//! The weight's aligning moment about each front kingpin: kingpin inclination and caster lift
//! the car as the wheels steer, so the weight steers them back (harness/README.md, "The car at
//! low speed"; the harness's `low_speed_moments.WeightMoment`, the same construction and the
//! same operations).
//!
//! The kingpin axis leans inward by the inclination `sigma` (front view) and rearward by the
//! caster angle `tau` (side view) and meets the ground at `G`, the scrub radius `r_s` inboard
//! of and the caster trail `t_m` ahead of the contact point. Left wheel, ISO axes, origin at
//! `G`:
//!
//! ```text
//! k = (-tan tau, -tan sigma, 1) / sqrt(1 + tan^2 tau + tan^2 sigma)    kingpin axis, up
//! c = (-t_m, r_s, R_w)                                                  wheel centre
//! c' = R(k, delta) c,  n' = R(k, delta) (0, 1, 0)                       turned centre and spin axis
//! z(delta) = c'_z - R_w sqrt(1 - n'_z^2)                                height of the lowest point
//! M = F_z dz/d delta                                                    moment, positive steering left
//! ```
//!
//! The wheel is a disc of radius `R_w` whose lowest point is its contact point; where it would
//! sink below the ground the body is lifted, so the wheel's load `F_z` has the potential
//! `-F_z z` and the moment is exact at any angle (the right wheel is the mirror image, `y ->
//! -y`). Rodrigues' rotation written out: `z = A (1 - cos delta) + B sin delta + R_w (1 -
//! sqrt(1 - n^2))` with the spin axis's height `n = P sin delta + Q (1 - cos delta)`, the right
//! wheel with `-B` and `-Q`. Small angles without caster or trail give the textbook
//! `M = -F_z d sin(sigma) sin(delta)`, `d = (r_s + R_w tan sigma) cos sigma`. Both axis angles
//! stay below 45 deg, so the spin axis never turns vertical and the root stays above zero.

/// The weight's moments about the two front kingpins of one car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightMoment {
    /// Vertical load `F_z` on each front wheel, N.
    load: f64,
    /// `R_w`, m.
    wheel_radius: f64,
    /// `A = k_z (k . c) - R_w`: the wheel centre's height per `(1 - cos delta)`, m.
    centre_versine: f64,
    /// `B = (k x c)_z` of the left wheel: the wheel centre's height per `sin delta`, m.
    centre_sine: f64,
    /// `P = k_x`: the spin axis's height per `sin delta` (both wheels).
    spin_sine: f64,
    /// `Q = k_z k_y` of the left wheel: the spin axis's height per `(1 - cos delta)`.
    spin_versine: f64,
}

impl WeightMoment {
    /// The moments of a kingpin axis leaning `kingpin_inclination` inward and `caster_angle`
    /// rearward (rad, each within +-45 deg), meeting the ground `scrub_radius` inboard of and
    /// `caster_trail` ahead of the contact point (m), for wheels of `wheel_radius` (m) each
    /// carrying `load` (N).
    pub fn new(kingpin_inclination: f64, caster_angle: f64, scrub_radius: f64, caster_trail: f64, wheel_radius: f64, load: f64) -> Self {
        let (tan_s, tan_t) = (kingpin_inclination.tan(), caster_angle.tan());
        let norm = (1.0 + tan_t * tan_t + tan_s * tan_s).sqrt();
        let (kx, ky, kz) = (-tan_t / norm, -tan_s / norm, 1.0 / norm);
        let (cx, cy, cz) = (-caster_trail, scrub_radius, wheel_radius);
        WeightMoment {
            load,
            wheel_radius,
            centre_versine: kz * (kx * cx + ky * cy + kz * cz) - cz,
            centre_sine: kx * cy - ky * cx,
            spin_sine: kx,
            spin_versine: kz * ky,
        }
    }

    /// True when every coefficient is finite (parameters far outside any physical range
    /// overflow them).
    pub fn is_finite(&self) -> bool {
        [self.load, self.wheel_radius, self.centre_versine, self.centre_sine, self.spin_sine, self.spin_versine]
            .iter()
            .all(|x| x.is_finite())
    }

    /// Height of the wheel's lowest point over the ground at steer `angle` (rad), m; `side`
    /// +1 for the left wheel, -1 for the right.
    pub fn height(&self, angle: f64, side: f64) -> f64 {
        let (s, versine) = (angle.sin(), 1.0 - angle.cos());
        let n = self.spin_sine * s + side * self.spin_versine * versine;
        self.centre_versine * versine + side * self.centre_sine * s + self.wheel_radius * (1.0 - (1.0 - n * n).sqrt())
    }

    /// The moments on the left and right wheels at their steer angles (rad), N.m, positive
    /// steering left: `F_z dz/d delta` of each wheel.
    #[inline]
    pub fn moments(&self, left: f64, right: f64) -> (f64, f64) {
        let (load, radius) = (self.load, self.wheel_radius);
        let (a, b, p, q) = (self.centre_versine, self.centre_sine, self.spin_sine, self.spin_versine);
        let (s, c) = (left.sin(), left.cos());
        let n = p * s + q * (1.0 - c);
        let moment_left = load * (a * s + b * c + radius * n * (p * c + q * s) / (1.0 - n * n).sqrt());
        let (s, c) = (right.sin(), right.cos());
        let n = p * s - q * (1.0 - c);
        let moment_right = load * (a * s - b * c + radius * n * (p * c - q * s) / (1.0 - n * n).sqrt());
        (moment_left, moment_right)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LOAD: f64 = 5000.0;

    /// research/steering-models.md section 5: 12 deg of inclination, the caster angle of an
    /// axis through the wheel centre, 5 mm of scrub radius, 20 mm of trail, R_w = 0.31 m.
    fn typical() -> WeightMoment {
        WeightMoment::new(12f64.to_radians(), (0.020f64 / 0.31).atan(), 0.005, 0.020, 0.31, LOAD)
    }

    /// The wheel in 3-D, independently: the rim (a circle of radius R_w about the centre in the
    /// wheel plane) turned about the axis by Rodrigues' formula as matrices, its lowest point
    /// found by sampling and refining the rim's angle.
    fn constructed_height(sigma: f64, tau: f64, scrub: f64, trail: f64, radius: f64, side: f64, angle: f64) -> f64 {
        let k = {
            let v = [-tau.tan(), -side * sigma.tan(), 1.0];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            [v[0] / n, v[1] / n, v[2] / n]
        };
        let turn = |p: [f64; 3]| {
            let (s, c) = (angle.sin(), angle.cos());
            let dot = k[0] * p[0] + k[1] * p[1] + k[2] * p[2];
            let cross = [k[1] * p[2] - k[2] * p[1], k[2] * p[0] - k[0] * p[2], k[0] * p[1] - k[1] * p[0]];
            [0, 1, 2].map(|i| p[i] * c + cross[i] * s + k[i] * dot * (1.0 - c))
        };
        let rim = |phi: f64| turn([-trail + radius * phi.cos(), side * scrub, radius + radius * phi.sin()])[2];
        // Golden-section search about the bottom of the rim.
        let (mut lo, mut hi) = (-std::f64::consts::FRAC_PI_2 - 0.6, -std::f64::consts::FRAC_PI_2 + 0.6);
        let g = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..200 {
            let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if rim(x1) < rim(x2) {
                hi = x2;
            } else {
                lo = x1;
            }
        }
        rim(0.5 * (lo + hi))
    }

    #[test]
    fn the_height_is_the_3d_construction_and_the_moment_its_derivative() {
        for (sigma, tau, scrub, trail, radius) in [
            (12f64.to_radians(), (0.020f64 / 0.31).atan(), 0.005, 0.020, 0.31),
            (14f64.to_radians(), 7f64.to_radians(), -0.012, 0.035, 0.33),
        ] {
            let weight = WeightMoment::new(sigma, tau, scrub, trail, radius, LOAD);
            for angle in [0.0, 0.03, 0.12, -0.25, 0.5, -0.7] {
                let (left, right) = weight.moments(angle, angle);
                for (side, moment) in [(1.0, left), (-1.0, right)] {
                    let built = constructed_height(sigma, tau, scrub, trail, radius, side, angle);
                    assert!((weight.height(angle, side) - built).abs() < 1e-12, "{angle}: {} against {built}", weight.height(angle, side));
                    let h = 1e-4;
                    let z = [-2.0, -1.0, 1.0, 2.0].map(|j| weight.height(angle + j * h, side));
                    let differenced = LOAD * (z[0] - 8.0 * z[1] + 8.0 * z[2] - z[3]) / (12.0 * h);
                    assert!((moment - differenced).abs() < 1e-7 * (1.0 + moment.abs()), "{angle}: {moment} against {differenced}");
                }
            }
        }
    }

    #[test]
    fn without_caster_it_is_the_textbook_formula() {
        // tau = 0, t_m = 0: M = -F_z d sin(sigma) sin(delta), d = (r_s + R_w tan sigma) cos sigma,
        // less the share (R_w sin(sigma) cos^2(sigma) / d) (1 - cos delta) the wheel's camber takes.
        for (sigma, scrub) in [(12f64.to_radians(), 0.005), (8f64.to_radians(), -0.01), (15f64.to_radians(), 0.02)] {
            let radius = 0.31;
            let weight = WeightMoment::new(sigma, 0.0, scrub, 0.0, radius, LOAD);
            let d = (scrub + radius * sigma.tan()) * sigma.cos();
            for angle in [0.01f64, 0.1, 0.3, -0.5] {
                let textbook = -LOAD * d * sigma.sin() * angle.sin();
                let (left, right) = weight.moments(angle, angle);
                let camber = radius * sigma.sin() * sigma.cos().powi(2) / d * (1.0 - angle.cos());
                assert_eq!(left, right);
                let short = 1.0 - left / textbook;
                assert!((0.0..=1.02 * camber).contains(&short), "{sigma} {angle}: {short} against {camber}");
            }
        }
    }

    #[test]
    fn the_wheels_are_mirror_images_and_toe_in_on_centre() {
        let weight = typical();
        for a in [0.05, 0.3, -0.45] {
            let (l, r) = (weight.moments(-a, 0.0).0, weight.moments(0.0, a).1);
            assert!((r + l).abs() < 1e-14 * l.abs(), "{a}: {l} {r}");
        }
        let (left, right) = weight.moments(0.0, 0.0);
        assert!(left < 0.0 && right == -left, "toe-in, cancelling through the tie rods: {left} {right}");
    }

    #[test]
    fn the_moment_is_conservative() {
        // It integrates to the potential: the work from -0.6 to 0.6 rad is F_z times the rise.
        let weight = WeightMoment::new(14f64.to_radians(), 7f64.to_radians(), -0.012, 0.035, 0.33, LOAD);
        let n = 12_000;
        let angle = |i: usize| -0.6 + 1.2 * i as f64 / n as f64;
        for (side, pick) in [(1.0, 0usize), (-1.0, 1usize)] {
            let moment = |a: f64| {
                let (l, r) = weight.moments(a, a);
                [l, r][pick]
            };
            let work: f64 = (0..n).map(|i| 0.5 * (moment(angle(i)) + moment(angle(i + 1))) * (angle(i + 1) - angle(i))).sum();
            let rise = LOAD * (weight.height(0.6, side) - weight.height(-0.6, side));
            assert!((work - rise).abs() < 1e-6 * rise.abs(), "{work} against {rise}");
        }
    }
}
