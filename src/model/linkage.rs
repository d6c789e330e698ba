//! The tie-rod linkage: rack travel to left and right wheel angles, in exact planar
//! geometry (DESIGN.md section 2.3).
//!
//! Top view, origin midway between the kingpins, x forward, y left. Each side is a
//! triangle kingpin - arm tip - rack joint with two fixed sides (arm `q`, tie rod `j`) and
//! one that the rack changes (kingpin to rack joint, length `r(s)`). The angle at the
//! kingpin follows from the law of cosines, so the wheel angle has a closed form, and so do
//! its first and second derivatives in `s` (needed for the generalised rack inertia and
//! its rate). Both sides are computed from their own coordinates: the mirror symmetry of
//! the result is a property of the geometry, not of the code. The wheel angles and their
//! derivatives are generic over the scalar ([`Real`]) for directional derivatives.

use nalgebra::Vector2;

use super::scalar::{small_rotation, Real};

/// The smallest angle allowed between tie rod and knuckle arm anywhere in the rack travel.
/// Near the toggle (0 or 180 deg) the linkage ratio goes to infinity.
pub const MIN_TRANSMISSION_ANGLE: f64 = 10.0 * std::f64::consts::PI / 180.0;

/// Wheel angle of one side and its derivatives with respect to rack position.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelKinematics<T = f64> {
    /// Wheel angle `delta` about the kingpin, rad, positive = steer left.
    pub angle: T,
    /// `d delta / ds`, rad/m.
    pub rate: T,
    /// `d^2 delta / ds^2`, rad/m^2.
    pub curvature: T,
}

/// Both wheels at one rack position.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinkageKinematics<T = f64> {
    pub left: WheelKinematics<T>,
    pub right: WheelKinematics<T>,
}

impl<T: Real> LinkageKinematics<T> {
    /// Mean wheel angle `delta_m = (delta_L + delta_R) / 2`, rad.
    pub fn mean_angle(&self) -> T {
        (self.left.angle + self.right.angle) * 0.5
    }

    /// Linkage ratio `d delta_m / ds`, rad/m.
    pub fn ratio(&self) -> T {
        (self.left.rate + self.right.rate) * 0.5
    }

    /// Rack force of the two kingpin moments by virtual work,
    /// `F_ext = M_L delta_L' + M_R delta_R'`, N.
    pub fn rack_force(&self, moment_left: T, moment_right: T) -> T {
        moment_left * self.left.rate + moment_right * self.right.rate
    }
}

/// Why a linkage geometry was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum LinkageError {
    /// The four lengths cannot form the trapezoid at straight ahead.
    CannotClose { reach: f64 },
    /// Somewhere in `+-travel` the tie rod and arm come within the minimum angle of collinear.
    NearToggle { rack_position: f64, transmission_angle: f64 },
}

impl std::fmt::Display for LinkageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LinkageError::CannotClose { reach } => write!(
                f,
                "the linkage cannot close: linkage.armLength, linkage.tieRodLength, \
                 linkage.kingpinDistance, linkage.rackLength and linkage.rackOffset admit no \
                 straight-ahead position (|sin| = {reach:.4} > 1)"
            ),
            LinkageError::NearToggle { rack_position, transmission_angle } => write!(
                f,
                "the linkage reaches the toggle within the rack travel: at rack position \
                 {rack_position:.4} m the angle between tie rod and knuckle arm is \
                 {:.2} deg (at least {:.0} deg needed); reduce rack.travelLimit or change \
                 linkage.armLength / linkage.tieRodLength",
                transmission_angle.to_degrees(),
                MIN_TRANSMISSION_ANGLE.to_degrees()
            ),
        }
    }
}

/// One side: kingpin, arm and the rack joint that drives it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Side {
    kingpin: Vector2<f64>,
    /// Unit vector along the knuckle arm at straight ahead.
    arm_direction_at_centre: Vector2<f64>,
    /// Rack joint at straight ahead.
    rack_joint_at_centre: Vector2<f64>,
    /// Which way the arm lies from the kingpin-to-rack-joint line: +1 counter-clockwise.
    branch: f64,
    /// `c = rack joint - kingpin` at straight ahead, m: the rack moves it along -y.
    offset: Vector2<f64>,
}

/// The steering trapezoid with rack, tie rods and knuckle arms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TieRodLinkage {
    arm_length: f64,
    tie_rod_length: f64,
    /// The law of cosines at the kingpin as `cos(mu) = a / r + r / (2 q)`: `a = (q^2 - j^2) /
    /// (2 q)` and `1 / (2 q)`, m and 1/m.
    cosine_offset: f64,
    half_inverse_arm: f64,
    /// The rack travel `+-s_max` the linkage was checked over, m.
    travel: f64,
    /// Trapezoid base angle `gamma0` between arm and axle line at straight ahead, rad.
    base_angle: f64,
    left: Side,
    right: Side,
    /// The mean wheel angles at `-travel` and `+travel` (rad), and `d delta_m / ds` at
    /// straight ahead (rad/m): what the inverse starts from, computed once.
    mean_angle_range: (f64, f64),
    on_centre_rate: f64,
}

/// Direction the rack joints move for positive rack position (steer left): toward -y.
const RACK_DIRECTION: Vector2<f64> = Vector2::new(0.0, -1.0);

#[inline]
fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Anchors of the wheel angles per metre of rack travel: a wheel angle is evaluated from the
/// anchor at most one spacing (2 mm) away, over which a wheel turns by less than 0.03 rad
/// anywhere in the travel, well inside what [`small_rotation`] takes
/// ([`super::scalar::SMALL_ANGLE`]).
pub const WHEEL_ANCHORS_PER_METRE: f64 = 500.0;
/// The spacing of the wheel-angle anchors, m.
pub const WHEEL_ANCHOR_SPACING: f64 = 1.0 / WHEEL_ANCHORS_PER_METRE;

/// The triangle kingpin - arm tip - rack joint of one side at one rack position.
struct Triangle<T> {
    /// `c = rack joint - kingpin`, m.
    cx: T,
    cy: T,
    /// `1 / |c|`, 1/m.
    inverse_r: T,
    /// `cos(mu)` and `sin(mu)` of the angle `mu` at the kingpin between arm and `c`.
    g: T,
    sin_mu: T,
}

/// One arm at an anchor's rack position: its angle from straight ahead (rad) and its unit
/// vector.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ArmAnchor {
    angle: f64,
    x: f64,
    y: f64,
}

/// Both arms at one grid point of the rack travel (see [`TieRodLinkage::wheel_anchor`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelAnchor {
    index: i64,
    left: ArmAnchor,
    right: ArmAnchor,
}

/// The angle of the arm `(x, y)` of `side` from its straight-ahead direction, rad (one
/// `atan2`).
#[inline]
fn angle_from_centre<T: Real>(side: &Side, (x, y): (T, T)) -> T {
    let a0 = side.arm_direction_at_centre;
    (y * a0.x - x * a0.y).atan2(x * a0.x + y * a0.y)
}

/// The angle of the arm `(x, y)` of `side` from straight ahead: the anchor's angle plus the
/// rotation from the anchor's arm, the argument of `arm conj(anchor)`, a small angle taken by
/// series. Farther (or not finite), [`angle_from_centre`].
#[inline]
fn angle_near<T: Real>(side: &Side, anchor: &ArmAnchor, (x, y): (T, T)) -> T {
    match small_rotation(x, y, anchor.x, anchor.y) {
        Some(change) => change + anchor.angle,
        None => angle_from_centre(side, (x, y)),
    }
}

impl TieRodLinkage {
    /// Builds the linkage from kingpin distance `n`, rack length between inner joints `p`,
    /// rack offset behind the kingpin line `d`, arm length `q` and tie-rod length `j` (m),
    /// and checks it over the rack travel `+-travel` (m).
    pub fn new(
        kingpin_distance: f64,
        rack_length: f64,
        rack_offset: f64,
        arm_length: f64,
        tie_rod_length: f64,
        travel: f64,
    ) -> Result<Self, LinkageError> {
        let (n, p, d, q, j) = (kingpin_distance, rack_length, rack_offset, arm_length, tie_rod_length);
        // Arm tip at straight ahead, left side: (-sign(d) q sin g, n/2 - q cos g); rack joint at
        // (-d, p/2). |tip - joint| = j gives |d| sin g + e cos g = k with e = (n - p)/2.
        let e = 0.5 * (n - p);
        let k = (d * d + e * e + q * q - j * j) / (2.0 * q);
        let rho = d.hypot(e);
        let reach = k / rho;
        if !(reach.abs() <= 1.0) {
            return Err(LinkageError::CannotClose { reach });
        }
        // Of the two assemblies take the conventional one (the larger base angle, arm tip
        // outside the kingpin-to-rack-joint line).
        let base_angle = std::f64::consts::PI - reach.asin() - e.atan2(d.abs());
        let toward_rack = -d.signum();
        let build_side = |y_sign: f64| {
            let kingpin = Vector2::new(0.0, y_sign * 0.5 * n);
            let arm = Vector2::new(toward_rack * base_angle.sin(), -y_sign * base_angle.cos());
            let rack_joint = Vector2::new(-d, y_sign * 0.5 * p);
            let to_joint = rack_joint - kingpin;
            Side {
                kingpin,
                arm_direction_at_centre: arm,
                rack_joint_at_centre: rack_joint,
                branch: cross(&to_joint, &arm).signum(),
                offset: to_joint,
            }
        };
        let mut linkage = TieRodLinkage {
            arm_length: q,
            tie_rod_length: j,
            cosine_offset: (q * q - j * j) / (2.0 * q),
            half_inverse_arm: 0.5 / q,
            travel,
            base_angle,
            left: build_side(1.0),
            right: build_side(-1.0),
            mean_angle_range: (f64::NAN, f64::NAN),
            on_centre_rate: f64::NAN,
        };
        // The reference arm direction is the one the wheel-angle formula itself gives at
        // s = 0, so the wheel angles at straight ahead are exactly zero, not a rounding
        // error of 1e-16 rad.
        linkage.left.arm_direction_at_centre = linkage.arm_direction(&linkage.left, 0.0);
        linkage.right.arm_direction_at_centre = linkage.arm_direction(&linkage.right, 0.0);
        linkage.check_travel(travel)?;
        linkage.mean_angle_range = (linkage.kinematics(-travel).mean_angle(), linkage.kinematics(travel).mean_angle());
        linkage.on_centre_rate = linkage.rates(0.0).ratio();
        Ok(linkage)
    }

    /// Trapezoid base angle `gamma0`, rad.
    pub fn base_angle(&self) -> f64 {
        self.base_angle
    }

    /// Interior angle at the arm tip between arm and tie rod for kingpin-to-joint distance r.
    fn tip_angle(&self, r: f64) -> f64 {
        let (q, j) = (self.arm_length, self.tie_rod_length);
        ((q * q + j * j - r * r) / (2.0 * q * j)).clamp(-1.0, 1.0).acos()
    }

    /// The tip angle is monotonic in r and r(s) is convex, so its extremes over the travel
    /// sit at the ends or where the rack joint passes closest to the kingpin.
    fn check_travel(&self, travel: f64) -> Result<(), LinkageError> {
        for side in [&self.left, &self.right] {
            let c0 = side.rack_joint_at_centre - side.kingpin;
            let closest = -c0.dot(&RACK_DIRECTION);
            let mut candidates = vec![-travel, travel];
            if closest.abs() < travel {
                candidates.push(closest);
            }
            for s in candidates {
                let r = (c0 + RACK_DIRECTION * s).norm();
                let tip = self.tip_angle(r);
                let transmission = tip.min(std::f64::consts::PI - tip);
                if !(transmission >= MIN_TRANSMISSION_ANGLE) {
                    return Err(LinkageError::NearToggle { rack_position: s, transmission_angle: transmission });
                }
            }
        }
        Ok(())
    }

    /// True when both triangles kingpin - arm tip - rack joint close at rack position `s`
    /// (beyond, the wheel angles do not exist). Cheaper than [`Self::kinematics`].
    #[inline]
    pub fn closes_at(&self, rack_position: f64) -> bool {
        // Within the travel the linkage was checked to close, clear of its toggle.
        if rack_position.abs() <= self.travel {
            return true;
        }
        let (q, j) = (self.arm_length, self.tie_rod_length);
        [&self.left, &self.right].iter().all(|side| {
            let r = (side.rack_joint_at_centre + RACK_DIRECTION * rack_position - side.kingpin).norm();
            r > (j - q).abs() && r < j + q
        })
    }

    /// The unit vector along the knuckle arm of `side` at rack position `s`.
    fn arm_direction(&self, side: &Side, rack_position: f64) -> Vector2<f64> {
        let (x, y) = Self::arm(side, &self.triangle(side, rack_position));
        Vector2::new(x, y)
    }

    /// The rack positions (m) between which both triangles close, around straight ahead:
    /// the reach of the linkage, beyond which no wheel angle exists. Each triangle closes
    /// while its kingpin-to-rack-joint distance `r(s)` lies between `|j - q|` and `j + q`,
    /// and `|r(s)|^2 = c_x^2 + (c_y - s)^2` has closed-form crossings.
    pub fn reach(&self) -> (f64, f64) {
        let (q, j) = (self.arm_length, self.tie_rod_length);
        let (mut low, mut high) = (f64::NEG_INFINITY, f64::INFINITY);
        for side in [&self.left, &self.right] {
            let c0 = side.rack_joint_at_centre - side.kingpin;
            // s along -y: c(s) = (c0.x, c0.y - s)
            for limit in [j + q, (j - q).abs()] {
                let h2 = limit * limit - c0.x * c0.x;
                if h2 < 0.0 {
                    continue;
                }
                for crossing in [c0.y - h2.sqrt(), c0.y + h2.sqrt()] {
                    if crossing > 0.0 {
                        high = high.min(crossing);
                    } else if crossing < 0.0 {
                        low = low.max(crossing);
                    }
                }
            }
        }
        (low, high)
    }

    /// True when `rack_position` lies strictly inside [`Self::reach`].
    pub fn holds(&self, rack_position: f64) -> bool {
        let (low, high) = self.reach();
        rack_position > low && rack_position < high
    }

    /// The triangle of `side` at rack position `s`.
    #[inline]
    fn triangle<T: Real>(&self, side: &Side, rack_position: T) -> Triangle<T> {
        // c = rack joint - kingpin; the rack moves the joint along RACK_DIRECTION = -y.
        let (cx, cy) = (T::from(side.offset.x), -rack_position + side.offset.y);
        let r = (cx * cx + cy * cy).sqrt();
        let inverse_r = T::from(1.0) / r;
        // Law of cosines at the kingpin: cos(mu) = g = (q^2 + r^2 - j^2) / (2 q r).
        let g = inverse_r * self.cosine_offset + r * self.half_inverse_arm;
        let sin_mu = (T::from(1.0) - g * g).sqrt();
        Triangle { cx, cy, inverse_r, g, sin_mu }
    }

    /// The unit vector along the arm of `side` in its triangle `t`: the unit vector toward
    /// the rack joint turned by `branch * mu`.
    #[inline]
    fn arm<T: Real>(side: &Side, t: &Triangle<T>) -> (T, T) {
        let (ux, uy) = (t.cx * t.inverse_r, t.cy * t.inverse_r);
        (ux * t.g - uy * side.branch * t.sin_mu, uy * t.g + ux * side.branch * t.sin_mu)
    }

    /// `delta'(s)` and `delta''(s)` of `side` in its triangle `t`, in closed form:
    /// `delta(s) = theta_c(s) + branch * mu(s) + const`, with `c x m = -c_x` and `c . m = -c_y`.
    #[inline]
    fn slopes<T: Real>(&self, side: &Side, t: &Triangle<T>) -> (T, T) {
        let (inverse_r, g) = (t.inverse_r, t.g);
        let inverse_r2 = inverse_r * inverse_r;
        let a = self.cosine_offset;
        let (c_cross_m, c_dot_m) = (-side.offset.x, -t.cy);
        let theta_c_1 = inverse_r2 * c_cross_m;
        let theta_c_2 = c_dot_m * (2.0 * side.offset.x) * inverse_r2 * inverse_r2;
        let r_1 = c_dot_m * inverse_r;
        let r_2 = (T::from(1.0) - r_1 * r_1) * inverse_r;
        let g_r = inverse_r2 * -a + self.half_inverse_arm;
        let g_rr = inverse_r2 * (2.0 * a) * inverse_r;
        let g_1 = g_r * r_1;
        let g_2 = g_rr * r_1 * r_1 + g_r * r_2;
        let inverse_sin = T::from(1.0) / t.sin_mu;
        let mu_1 = -g_1 * inverse_sin;
        let mu_2 = -(g_2 + g * g_1 * g_1 * inverse_sin * inverse_sin) * inverse_sin;
        (theta_c_1 + mu_1 * side.branch, theta_c_2 + mu_2 * side.branch)
    }

    /// One wheel at rack position `s`; its angle only with an `anchor` (else NaN).
    #[inline]
    fn wheel<T: Real>(&self, side: &Side, rack_position: T, anchor: Option<&ArmAnchor>) -> WheelKinematics<T> {
        let t = self.triangle(side, rack_position);
        let angle = match anchor {
            Some(anchor) => angle_near(side, anchor, Self::arm(side, &t)),
            None => T::from(f64::NAN),
        };
        let (rate, curvature) = self.slopes(side, &t);
        WheelKinematics { angle, rate, curvature }
    }

    /// The arm of `side` at rack position `s` with its exact angle (one `atan2`).
    fn arm_anchor(&self, side: &Side, rack_position: f64) -> ArmAnchor {
        let (x, y) = Self::arm(side, &self.triangle(side, rack_position));
        ArmAnchor { angle: angle_from_centre(side, (x, y)), x, y }
    }

    /// The grid point of the wheel-angle anchors for rack position `s`: `s` in units of
    /// [`WHEEL_ANCHOR_SPACING`], truncated toward zero, so `s` lies within one spacing of it.
    #[inline]
    fn anchor_index(rack_position: f64) -> i64 {
        (rack_position * WHEEL_ANCHORS_PER_METRE) as i64
    }

    /// The anchors of both wheels at the grid point of rack position `s`: a function of that
    /// grid point alone, so the wheel angles never depend on which anchor was used before.
    pub fn wheel_anchor(&self, rack_position: f64) -> WheelAnchor {
        let index = Self::anchor_index(rack_position);
        let at = index as f64 / WHEEL_ANCHORS_PER_METRE;
        WheelAnchor { index, left: self.arm_anchor(&self.left, at), right: self.arm_anchor(&self.right, at) }
    }

    /// Both wheel angles and their derivatives at rack position `s` (m, positive = left).
    /// Each angle is its anchor's (at the grid point of `s`) plus the small rotation from
    /// there by series ([`small_rotation`]), exact to rounding.
    pub fn kinematics<T: Real>(&self, rack_position: T) -> LinkageKinematics<T> {
        let anchor = self.wheel_anchor(rack_position.re());
        LinkageKinematics {
            left: self.wheel(&self.left, rack_position, Some(&anchor.left)),
            right: self.wheel(&self.right, rack_position, Some(&anchor.right)),
        }
    }

    /// The rack travel `+-s_max` the linkage was checked over (m): where the rack's end stops
    /// are.
    pub fn travel(&self) -> f64 {
        self.travel
    }

    /// The mean wheel angles `delta_m` at the ends of the travel, `-s_max` and `+s_max` (rad):
    /// the range of mean angles the rack can give.
    pub fn mean_angle_range(&self) -> (f64, f64) {
        self.mean_angle_range
    }

    /// The rack position `s` (m) whose mean wheel angle `(delta_L + delta_R) / 2` is
    /// `mean_angle` (rad): the exact inverse of the forward kinematics, the command clamped to
    /// the travel's range [`Self::mean_angle_range`] (beyond it, the end of the travel, and no
    /// derivative). The mean angle rises with `s` through the travel, so the root is unique:
    /// Newton's method on the exact kinematics finds it, kept inside a bracket that shrinks
    /// with every evaluation and bisecting where a step would leave it. A dual number's
    /// derivative is the implicit
    /// function theorem's, `ds = d delta_m / delta_m'(s)`, exact, not the derivative of the
    /// iterations.
    pub fn rack_position_for_mean_angle<T: Real>(&self, mean_angle: T) -> T {
        self.rack_position_for_mean_angle_from(mean_angle, None)
    }

    /// [`Self::rack_position_for_mean_angle`] with Newton's method started from `guess` (m,
    /// e.g. the last command), else from the on-centre ratio's: the same root, in fewer
    /// evaluations when the guess is close.
    pub fn rack_position_for_mean_angle_from<T: Real>(&self, mean_angle: T, guess: Option<f64>) -> T {
        let (low, high) = self.mean_angle_range();
        if mean_angle.no_more_than(T::from(low)) {
            return T::from(-self.travel);
        }
        if T::from(high).no_more_than(mean_angle) {
            return T::from(self.travel);
        }
        let target = mean_angle.re();
        let s = self.solve_mean_angle(target, guess);
        // The value is s; the direction's part is (mean_angle - its value) / delta_m'(s): zero
        // for f64, so the f64 result is s itself.
        T::from(s) + (mean_angle - target) * (1.0 / self.rates(s).ratio())
    }

    /// The root of `delta_m(s) = target` in the travel (target within its range): Newton's
    /// method on the exact kinematics, kept inside a bracket that shrinks with every
    /// evaluation, and a bisection wherever Newton's step would leave the bracket. Quadratic
    /// near the root, so about five evaluations from the on-centre guess.
    fn solve_mean_angle(&self, target: f64, guess: Option<f64>) -> f64 {
        let (mut low, mut high) = (-self.travel, self.travel);
        let start = guess.filter(|g| g.is_finite()).unwrap_or_else(|| target / self.on_centre_rate);
        let mut s = start.clamp(low, high);
        // Each pass halves the bracket at worst: 2 s_max / 2^80 is far below rounding.
        for _ in 0..80 {
            let kin = self.kinematics(s);
            let miss = kin.mean_angle() - target;
            if miss == 0.0 {
                return s;
            }
            if miss > 0.0 {
                high = s;
            } else {
                low = s;
            }
            let newton = s - miss / kin.ratio();
            let next = if newton > low && newton < high { newton } else { 0.5 * (low + high) };
            let step = (next - s).abs();
            s = next;
            if step <= f64::EPSILON * self.travel || high - low <= f64::EPSILON * self.travel {
                break;
            }
        }
        s
    }

    /// Like [`Self::kinematics`] but without the wheel angles (left NaN): what the
    /// equations of motion need, one `atan2` per wheel cheaper.
    #[inline]
    pub fn rates<T: Real>(&self, rack_position: T) -> LinkageKinematics<T> {
        LinkageKinematics {
            left: self.wheel(&self.left, rack_position, None),
            right: self.wheel(&self.right, rack_position, None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn default_linkage() -> TieRodLinkage {
        TieRodLinkage::new(1.40, 0.72, 0.14, 0.14, 0.305, 0.075).unwrap()
    }

    /// Arm tip position by rotating the straight-ahead arm about the kingpin.
    fn tip(side: &Side, q: f64, delta: f64) -> Vector2<f64> {
        let (s, c) = delta.sin_cos();
        let a = side.arm_direction_at_centre;
        side.kingpin + q * Vector2::new(c * a.x - s * a.y, s * a.x + c * a.y)
    }

    #[test]
    fn reach_is_where_the_triangles_stop_closing() {
        let l = default_linkage();
        let (low, high) = l.reach();
        assert!(low < -0.075 && high > 0.075, "{low} {high}");
        for edge in [low, high] {
            assert!(l.closes_at(edge * (1.0 - 1e-9)), "closes just inside {edge}");
            assert!(!l.closes_at(edge * (1.0 + 1e-9)), "open just outside {edge}");
        }
    }

    #[test]
    fn wheel_angles_are_exactly_zero_at_straight_ahead() {
        let kin = default_linkage().kinematics(0.0);
        assert_eq!((kin.left.angle, kin.right.angle, kin.mean_angle()), (0.0, 0.0, 0.0));
    }

    #[test]
    fn base_angle_matches_design_value() {
        let l = default_linkage();
        assert!((l.base_angle().to_degrees() - 75.5).abs() < 0.05, "{}", l.base_angle().to_degrees());
    }

    #[test]
    fn tie_rod_keeps_its_length_over_the_travel() {
        let l = default_linkage();
        for k in -75..=75 {
            let s = k as f64 * 1e-3;
            let kin = l.kinematics(s);
            for (side, w) in [(&l.left, kin.left), (&l.right, kin.right)] {
                let joint = side.rack_joint_at_centre + RACK_DIRECTION * s;
                let length = (tip(side, l.arm_length, w.angle) - joint).norm();
                assert!((length - l.tie_rod_length).abs() < 1e-13, "s={s}: {length}");
            }
        }
    }

    #[test]
    fn straight_ahead_is_zero_and_on_centre_ratio_matches_design() {
        let l = default_linkage();
        let kin = l.kinematics(0.0);
        assert!(kin.left.angle.abs() < 1e-15 && kin.right.angle.abs() < 1e-15);
        // DESIGN.md: pinion angle over mean wheel angle about 15.4 on centre.
        let ratio = 1.0 / (0.00875 * kin.ratio());
        assert!((ratio - 15.4).abs() < 0.1, "on-centre ratio {ratio}");
    }

    #[test]
    fn mirror_symmetry_left_right() {
        let l = default_linkage();
        for k in -75..=75 {
            let s = k as f64 * 1e-3;
            let a = l.kinematics(s);
            let b = l.kinematics(-s);
            assert!((a.left.angle + b.right.angle).abs() < 1e-14, "s={s}");
            assert!((a.left.rate - b.right.rate).abs() < 1e-11);
            assert!((a.left.curvature + b.right.curvature).abs() < 1e-8);
        }
    }

    #[test]
    fn positive_rack_steers_left_and_inner_wheel_steers_more() {
        let l = default_linkage();
        for k in 1..=75 {
            let s = k as f64 * 1e-3;
            let kin = l.kinematics(s);
            assert!(kin.left.angle > 0.0 && kin.right.angle > 0.0, "steer left for s > 0");
            assert!(kin.left.angle > kin.right.angle, "Ackermann: inner (left) wheel steers more at s={s}");
            let kin = l.kinematics(-s);
            assert!(kin.right.angle < kin.left.angle && kin.right.angle < 0.0);
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let l = default_linkage();
        let h = 1e-6;
        for k in -70..=70 {
            let s = k as f64 * 1e-3;
            let (lo, mid, hi) = (l.kinematics(s - h), l.kinematics(s), l.kinematics(s + h));
            for (lo, mid, hi) in [(lo.left, mid.left, hi.left), (lo.right, mid.right, hi.right)] {
                let rate = (hi.angle - lo.angle) / (2.0 * h);
                let curvature = (hi.rate - lo.rate) / (2.0 * h);
                assert!((rate - mid.rate).abs() < 1e-7 * mid.rate.abs().max(1.0), "rate at {s}");
                assert!((curvature - mid.curvature).abs() < 1e-5 * mid.curvature.abs().max(1.0), "curvature at {s}");
            }
        }
    }

    #[test]
    fn anchored_wheel_angles_are_the_direct_ones_to_rounding() {
        let l = default_linkage();
        let positions: Vec<f64> = (-800..=800).map(|k| k as f64 * 1e-4).chain((0..400).map(|k| ((k * 37) % 161 - 80) as f64 * 1e-3 + 1e-7)).collect();
        for s in positions {
            let kin = l.kinematics(s);
            for (side, angle) in [(&l.left, kin.left.angle), (&l.right, kin.right.angle)] {
                let direct = angle_from_centre(side, TieRodLinkage::arm(side, &l.triangle(side, s)));
                assert!((angle - direct).abs() <= 1e-15 * direct.abs().max(1.0), "s = {s}: {angle} vs {direct}");
            }
        }
    }

    #[test]
    fn rates_agree_with_full_kinematics() {
        let l = default_linkage();
        for k in -75..=75 {
            let s = k as f64 * 1e-3;
            let (full, rates) = (l.kinematics(s), l.rates(s));
            assert_eq!((full.left.rate, full.left.curvature), (rates.left.rate, rates.left.curvature));
            assert_eq!((full.right.rate, full.right.curvature), (rates.right.rate, rates.right.curvature));
        }
    }

    #[test]
    fn closes_within_the_travel_and_not_far_beyond() {
        let l = default_linkage();
        assert!((-75..=75).all(|k| l.closes_at(k as f64 * 1e-3)));
        // At 90 mm the left joint is farther from its kingpin than arm and tie rod reach.
        assert!(!l.closes_at(0.09) && !l.closes_at(-0.09));
        assert!(l.kinematics(0.09).left.angle.is_nan());
    }

    /// The root of `delta_m(s) = target` by plain bisection on the forward kinematics alone,
    /// to the last bit: the truth the inverse is checked against.
    fn bisect_mean_angle(l: &TieRodLinkage, target: f64) -> f64 {
        let (mut low, mut high) = (-l.travel(), l.travel());
        while high - low > 0.0 {
            let mid = 0.5 * (low + high);
            if mid == low || mid == high {
                break;
            }
            if l.kinematics(mid).mean_angle() < target {
                low = mid;
            } else {
                high = mid;
            }
        }
        0.5 * (low + high)
    }

    #[test]
    fn the_inverse_returns_the_rack_position_of_a_mean_angle() {
        let l = default_linkage();
        assert!((-75..=75).all(|k| l.kinematics(k as f64 * 1e-3).ratio() > 0.0), "the mean angle rises through the travel");
        for k in -750..=750 {
            let s = k as f64 * 1e-4 + 3.7e-6 * (k % 7) as f64;
            let s = s.clamp(-l.travel(), l.travel());
            let mean = l.kinematics(s).mean_angle();
            let back = l.rack_position_for_mean_angle(mean);
            assert!((back - s).abs() < 1e-12, "s = {s}: back {back}");
            assert!((l.kinematics(back).mean_angle() - mean).abs() < 1e-14, "s = {s}");
        }
        assert_eq!(l.rack_position_for_mean_angle(0.0), 0.0, "straight ahead exactly");
        // From any guess in the travel (and a useless one), the same root.
        for (target, guess) in [(0.3, 0.04), (0.3, -0.075), (-0.6, 0.075), (0.1, f64::NAN), (0.55, 1.0)] {
            let from = l.rack_position_for_mean_angle_from(target, Some(guess));
            assert!((from - l.rack_position_for_mean_angle(target)).abs() < 1e-15, "{target} from {guess}: {from}");
        }
    }

    #[test]
    fn the_inverse_agrees_with_a_brute_force_bisection() {
        let l = default_linkage();
        let (low, high) = l.mean_angle_range();
        assert_eq!((low, high), (l.kinematics(-0.075).mean_angle(), l.kinematics(0.075).mean_angle()));
        assert!((high.to_degrees() - 36.42).abs() < 0.01 && (low + high).abs() < 1e-14, "full lock: {low} {high}");
        for k in 0..=400 {
            let target = low + (high - low) * (k as f64 + 0.31) / 401.0;
            let (newton, bisection) = (l.rack_position_for_mean_angle(target), bisect_mean_angle(&l, target));
            assert!((newton - bisection).abs() < 1e-13, "{target}: {newton} vs {bisection}");
        }
    }

    #[test]
    fn the_inverse_is_clamped_to_the_travel_and_its_derivative_is_the_inverse_rate() {
        use crate::model::scalar::dual;
        let l = default_linkage();
        let (low, high) = l.mean_angle_range();
        assert_eq!(l.rack_position_for_mean_angle(high + 0.1), l.travel());
        assert_eq!(l.rack_position_for_mean_angle(low - 0.1), -l.travel());
        assert_eq!(l.rack_position_for_mean_angle(dual(high + 0.1, 1.0)).eps, 0.0, "clamped: no derivative");
        for target in [-0.5, -0.2, 0.0, 0.05, 0.3, 0.55] {
            let s = l.rack_position_for_mean_angle(dual(target, 1.0));
            assert_eq!(s.re, l.rack_position_for_mean_angle(target));
            // The implicit function theorem against a central difference of the inverse.
            let h = 1e-6;
            let difference = (l.rack_position_for_mean_angle(target + h) - l.rack_position_for_mean_angle(target - h)) / (2.0 * h);
            assert!((s.eps - difference).abs() < 1e-8 * difference, "{target}: {} vs {difference}", s.eps);
            assert!((s.eps * l.kinematics(s.re).ratio() - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn refuses_a_linkage_that_cannot_close() {
        // Tie rods far too short to reach from the rack to the arms.
        let err = TieRodLinkage::new(1.40, 0.72, 0.14, 0.14, 0.05, 0.075).unwrap_err();
        assert!(matches!(err, LinkageError::CannotClose { .. }));
        assert!(err.to_string().contains("linkage.tieRodLength"));
    }

    #[test]
    fn refuses_a_travel_that_reaches_the_toggle() {
        // The default geometry clears the toggle at 75 mm but not at 83 mm of travel.
        let err = TieRodLinkage::new(1.40, 0.72, 0.14, 0.14, 0.305, 0.083).unwrap_err();
        match err {
            LinkageError::NearToggle { transmission_angle, .. } => assert!(transmission_angle < MIN_TRANSMISSION_ANGLE),
            other => panic!("expected toggle, got {other:?}"),
        }
        assert!(err.to_string().contains("rack.travelLimit"));
    }
}
