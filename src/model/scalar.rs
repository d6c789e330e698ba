//! The scalar the exact physics is written in: `f64` for the simulation, [`Dual64`] (a
//! forward-mode dual number, `re + eps ε` with `ε² = 0`) for its directional derivatives.
//!
//! The kinematics, the gear, the friction map, the assist law and the equations of motion are
//! generic over [`Real`], so the derivatives come from the same source as the values: one
//! evaluation in `Dual64` gives the value and the exact derivative along the direction seeded
//! in the `eps` parts. For `f64` every method is the `f64` operation itself, so the
//! simulation's arithmetic (and its results, bit for bit) is what it was before the physics
//! was made generic.
//!
//! Non-smooth functions (`abs`, `signum`, the floors and ceilings, the branches of the friction
//! map and of the stops) are taken on the side the value's real part selects: their derivative
//! is the one-sided derivative of the branch the code takes.

use std::fmt::Debug;
use std::ops::{Add, Div, Mul, Neg, Sub};

pub use num_dual::Dual64;
use num_dual::DualNum;

/// A real scalar of the physics: `f64` or [`Dual64`]. Constants enter as `f64` on the right
/// of an operator (`x * 0.5`) or through `From<f64>`.
pub trait Real:
    Copy
    + Debug
    + PartialEq
    + 'static
    + From<f64>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// The value (the real part of a dual number).
    fn re(self) -> f64;
    /// `|x|`.
    fn abs(self) -> Self;
    /// `sign(x)` as `f64::signum` has it (+-1, a constant: no derivative).
    fn signum(self) -> f64;
    /// `sign(x)` as `copysign(1, x)` has it: [`Self::signum`] but for a NaN, which gets the
    /// sign of its sign bit; for callers whose result is NaN for a NaN `x` whatever the sign,
    /// or refused elsewhere (the step's check of the state). Two instructions where `signum`
    /// takes six.
    fn sign(self) -> f64;
    /// True when `x` is zero (a dual number: value and derivative).
    fn is_zero(self) -> bool;
    /// `x <= y`; dual numbers compare as `x + t eps` does for small `t > 0` (values first,
    /// then derivatives), so a tie takes the branch the direction leads into.
    fn no_more_than(self, other: Self) -> bool;
    /// `sqrt(x)`.
    fn sqrt(self) -> Self;
    /// `e^x`.
    fn exp(self) -> Self;
    /// `(sin x, cos x)`.
    fn sin_cos(self) -> (Self, Self);
    /// `atan2(self, x)`, the angle of the point `(x, self)`.
    fn atan2(self, x: Self) -> Self;
    /// `max(x, floor)` as `f64::max` has it (the floor for NaN).
    fn at_least(self, floor: f64) -> Self;
    /// `max(x, y)` as `f64::max` has it.
    fn larger(self, other: Self) -> Self;
    /// `min(x, ceiling)` as `f64::min` has it (the ceiling for NaN).
    fn at_most(self, ceiling: f64) -> Self;
    /// `x` limited to `[low, high]` as `f64::clamp` has it (NaN stays NaN).
    fn clamp_to(self, low: f64, high: f64) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn re(self) -> f64 {
        self
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn signum(self) -> f64 {
        f64::signum(self)
    }
    #[inline(always)]
    fn sign(self) -> f64 {
        1f64.copysign(self)
    }
    #[inline(always)]
    fn is_zero(self) -> bool {
        self == 0.0
    }
    #[inline(always)]
    fn no_more_than(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        f64::exp(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
    #[inline(always)]
    fn at_least(self, floor: f64) -> Self {
        f64::max(self, floor)
    }
    #[inline(always)]
    fn larger(self, other: Self) -> Self {
        f64::max(self, other)
    }
    #[inline(always)]
    fn at_most(self, ceiling: f64) -> Self {
        f64::min(self, ceiling)
    }
    #[inline(always)]
    fn clamp_to(self, low: f64, high: f64) -> Self {
        f64::clamp(self, low, high)
    }
}

impl Real for Dual64 {
    #[inline]
    fn re(self) -> f64 {
        self.re
    }
    #[inline]
    fn abs(self) -> Self {
        self * Real::signum(self)
    }
    #[inline]
    fn signum(self) -> f64 {
        // At zero, the sign of the direction: |x| then has its one-sided derivative.
        if self.re == 0.0 && self.eps != 0.0 { self.eps.signum() } else { self.re.signum() }
    }
    #[inline]
    fn sign(self) -> f64 {
        if self.re == 0.0 && self.eps != 0.0 { Real::sign(self.eps) } else { Real::sign(self.re) }
    }
    #[inline]
    fn is_zero(self) -> bool {
        self.re == 0.0 && self.eps == 0.0
    }
    #[inline]
    fn no_more_than(self, other: Self) -> bool {
        self.re < other.re || (self.re == other.re && self.eps <= other.eps)
    }
    #[inline]
    fn sqrt(self) -> Self {
        DualNum::sqrt(&self)
    }
    #[inline]
    fn exp(self) -> Self {
        DualNum::exp(&self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        DualNum::sin_cos(&self)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        DualNum::atan2(&self, x)
    }
    #[inline]
    fn at_least(self, floor: f64) -> Self {
        if Dual64::from(floor).no_more_than(self) { self } else { Dual64::from(floor) }
    }
    #[inline]
    fn larger(self, other: Self) -> Self {
        if other.no_more_than(self) { self } else { other }
    }
    #[inline]
    fn at_most(self, ceiling: f64) -> Self {
        if self.no_more_than(Dual64::from(ceiling)) { self } else { Dual64::from(ceiling) }
    }
    #[inline]
    fn clamp_to(self, low: f64, high: f64) -> Self {
        self.at_least(low).at_most(high)
    }
}

/// The largest `|x|` [`small_atan`] takes: there its series is exact to rounding.
pub const SMALL_ANGLE: f64 = 0.05;

/// `atan(x)` for `|x| <= SMALL_ANGLE` by its Taylor series to `x^13`: the first term left out,
/// `x^15 / 15`, is below 3e-21 there, far under the rounding of any angle it is added to. The
/// coefficients are reciprocals (a product, not a division, per term), summed from the
/// highest (Horner); no trigonometric call, and the same in `f64` and in dual numbers.
#[inline]
pub fn small_atan<T: Real>(x: T) -> T {
    const A: [f64; 6] = [1.0 / 3.0, 1.0 / 5.0, 1.0 / 7.0, 1.0 / 9.0, 1.0 / 11.0, 1.0 / 13.0];
    let x2 = x * x;
    // 1 - x2 (A0 - x2 (A1 - ... (A4 - x2 A5))), each `c - t` written `-t + c` (exactly equal).
    let mut sum = -(x2 * A[5]) + A[4];
    for c in [A[3], A[2], A[1], A[0], 1.0] {
        sum = -(x2 * sum) + c;
    }
    x * sum
}

/// The angle from the direction `(anchor_re, anchor_im)` to the direction `(re, im)` (neither
/// need be a unit vector), the argument of `(re + i im) conj(anchor_re + i anchor_im)`, by
/// [`small_atan`]: None when it is not within [`SMALL_ANGLE`] (or not finite), for the caller's
/// full evaluation.
#[inline]
pub fn small_rotation<T: Real>(re: T, im: T, anchor_re: f64, anchor_im: f64) -> Option<T> {
    let quotient_re = re * anchor_re + im * anchor_im;
    let quotient_im = im * anchor_re - re * anchor_im;
    let x = quotient_im / quotient_re;
    (quotient_re.re() > 0.0 && x.re().abs() <= SMALL_ANGLE).then(|| small_atan(x))
}

/// A dual number with value `re` and derivative `eps`.
#[inline]
pub fn dual(re: f64, eps: f64) -> Dual64 {
    Dual64::new(re, eps)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dual_methods_carry_the_textbook_derivatives() {
        let x = dual(0.7, 1.0);
        let (s, c) = Real::sin_cos(x);
        assert!((s.eps - 0.7f64.cos()).abs() < 1e-15 && (c.eps + 0.7f64.sin()).abs() < 1e-15);
        assert!((Real::exp(x).eps - 0.7f64.exp()).abs() < 1e-15);
        assert!((Real::sqrt(x).eps - 0.5 / 0.7f64.sqrt()).abs() < 1e-15);
        // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2), here along (dy, dx) = (1, -2).
        let (y0, x0) = (0.3, -1.2);
        let a = Real::atan2(dual(y0, 1.0), dual(x0, -2.0));
        assert!((a.re - f64::atan2(y0, x0)).abs() < 1e-15);
        assert!((a.eps - (x0 * 1.0 - y0 * -2.0) / (x0 * x0 + y0 * y0)).abs() < 1e-15);
        assert_eq!(Real::abs(dual(-2.0, 3.0)).eps, -3.0);
        assert_eq!(Real::signum(dual(-2.0, 3.0)), -1.0);
        assert_eq!((Real::sign(dual(-2.0, 3.0)), Real::sign(dual(0.0, -3.0)), Real::sign(dual(0.0, 3.0))), (-1.0, -1.0, 1.0));
        assert_eq!((Real::sign(-0.0f64), Real::sign(0.0f64), Real::sign(f64::NEG_INFINITY)), (-1.0, 1.0, -1.0));
        // At zero, |x| along a direction grows: its one-sided derivative.
        assert_eq!(Real::abs(dual(0.0, -3.0)), dual(0.0, 3.0));
        assert!(dual(1.0, 2.0).no_more_than(dual(1.0, 2.5)) && !dual(1.0, 2.0).no_more_than(dual(1.0, 1.0)));
        assert_eq!(dual(0.5, 1.0).at_least(1.0), dual(1.0, 0.0));
        assert_eq!(dual(0.5, 1.0).at_most(1.0), dual(0.5, 1.0));
        assert_eq!(dual(5.0, 1.0).clamp_to(-1.0, 2.0), dual(2.0, 0.0));
    }
}
