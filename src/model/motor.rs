//! An electric steering motor with its reduction gear (DESIGN.md section 9): the assist
//! actuator of EPS, and in steer-by-wire the hand-wheel and the road-wheel actuators.
//!
//! The motor drives a shaft through a reduction `N` (motor angle per angle of the shaft it
//! drives; at the rack, per pinion-equivalent angle `s / r_p`), so its torque `T_m` reaches
//! the shaft as `N T_m`, and its rotor inertia `J_m` and damping `c_m` are seen there as
//! `N^2 J_m` and `N^2 c_m`. The gear is rigid (the motor then adds no body of its own) or
//! compliant: a spring of stiffness `k_m` at the driven shaft with free play `b_m` (lash),
//! which makes the rotor a body of its own.
//!
//! What the motor can deliver is limited twice:
//!
//! ```text
//! |T_m| <= T_peak                                          the current limit
//! |T_m| <= T_peak (w_nl - |w|) / (w_nl - w_c)   for w_c < |w| < w_nl, 0 beyond w_nl
//! ```
//!
//! the second only while it drives in the direction it turns (motoring): the supply's
//! voltage, against the back EMF that grows with the speed `w`, leaves less current the
//! faster the rotor turns, down to none at the no-load speed `w_nl`; braking, the back EMF
//! helps and the current limit alone holds. The current is `T_m / k_t`.
//!
//! The gear's friction (a worm gear's is load friction) has the level `T_0 + (1 - eta) |N
//! T_m|` at the driven shaft: at forward efficiency `eta` the shaft gets `eta N T_m` of a
//! motor that drives it, and a shaft that back-drives the motor pays `(2 - eta) N T_m`.
//! Generic over the scalar ([`Real`]) for directional derivatives.

use super::contact::{with_free_play, Gap};
use super::params::MotorParameters;
use super::scalar::Real;

/// Damping ratio of the compliant gear's contact on the rotor referred to the shaft: it sets
/// the contact damping `2 zeta sqrt(k_m N^2 J_m)`, enough to settle the mesh's oscillation
/// within a few cycles (a steel worm mesh alone is nearly undamped; lubricant and the
/// bearings give it this order of damping).
pub const MESH_DAMPING_RATIO: f64 = 0.3;

/// Fraction of the lash over which the mesh's contact damping comes in (and at least
/// [`MESH_RAMP_FLOOR`]): enough to keep the torque continuous when the teeth meet at speed.
pub const MESH_RAMP_FRACTION: f64 = 0.1;
/// The least penetration over which the mesh's damping comes in, rad.
pub const MESH_RAMP_FLOOR: f64 = 1e-5;

/// The motor's reduction gear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotorGear {
    /// Rigid: the rotor turns with the shaft, `theta_m = N theta_shaft`.
    Rigid,
    /// Compliant with free play: the mesh's windup `theta_m / N - theta_shaft` carries
    /// torque through this contact (at the driven shaft).
    Compliant(Gap),
}

impl MotorGear {
    /// True for a rigid gear (a test of the variant alone: the derived `==` would compare a
    /// compliant gear's numbers too).
    #[inline]
    pub fn is_rigid(&self) -> bool {
        matches!(self, MotorGear::Rigid)
    }
}

/// A motor and its gear, its quantities in its own units (N.m, rad/s at the rotor) unless
/// they say "at the shaft".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motor {
    /// Rotor inertia `J_m`, kg.m2.
    pub inertia: f64,
    /// Rotor damping `c_m`, N.m.s/rad.
    pub damping: f64,
    /// Reduction `N`: rotor angle per angle of the driven shaft.
    pub reduction: f64,
    pub gear: MotorGear,
    /// Gear friction `T_0` at the driven shaft without load, N.m.
    pub gear_friction: f64,
    /// Forward efficiency `eta` of the gear, in (0, 1].
    pub efficiency: f64,
    /// Peak torque `T_peak`, N.m.
    pub peak_torque: f64,
    /// Speed `w_c` up to which the peak torque is available, rad/s.
    pub corner_speed: f64,
    /// Speed `w_nl` at which the supply leaves no torque, rad/s (above `w_c`).
    pub no_load_speed: f64,
    /// Torque constant `k_t`, N.m/A.
    pub torque_constant: f64,
    /// Derived from the fields above by [`Motor::new`]: `1 / N`, `1 / J_m`, and the supply's
    /// fall past the corner speed, `T_peak / (w_nl - w_c)` (N.m per rad/s), which the
    /// equations would otherwise divide out at every evaluation.
    inverse_reduction: f64,
    inverse_inertia: f64,
    supply_fall: f64,
}

impl Motor {
    /// The motor and gear `m` describes (a compliant gear when `m.gear_stiffness` > 0).
    pub fn new(m: &MotorParameters) -> Motor {
        let mut motor = Motor {
            inertia: m.inertia,
            damping: m.damping,
            reduction: m.reduction,
            gear: MotorGear::Rigid,
            gear_friction: m.gear_friction,
            efficiency: m.gear_efficiency,
            peak_torque: m.peak_torque,
            corner_speed: m.corner_speed,
            no_load_speed: m.no_load_speed,
            torque_constant: m.torque_constant,
            inverse_reduction: 1.0 / m.reduction,
            inverse_inertia: 1.0 / m.inertia,
            supply_fall: m.peak_torque / (m.no_load_speed - m.corner_speed),
        };
        if m.gear_stiffness > 0.0 {
            motor.gear = motor.compliant_gear(m.gear_stiffness, m.gear_lash);
        }
        motor
    }

    /// `1 / N`.
    #[inline]
    pub fn inverse_reduction(&self) -> f64 {
        self.inverse_reduction
    }

    /// `1 / J_m`, 1/(kg.m2).
    #[inline]
    pub fn inverse_inertia(&self) -> f64 {
        self.inverse_inertia
    }

    /// A motor with a compliant gear of stiffness `stiffness` and total free play `lash` at
    /// the driven shaft (N.m/rad, rad), its contact damped at [`MESH_DAMPING_RATIO`].
    pub fn compliant_gear(&self, stiffness: f64, lash: f64) -> MotorGear {
        let damping = 2.0 * MESH_DAMPING_RATIO * (stiffness * self.reflected_inertia()).sqrt();
        MotorGear::Compliant(Gap::new(0.5 * lash, stiffness, damping, (MESH_RAMP_FRACTION * lash).max(MESH_RAMP_FLOOR)))
    }

    /// The rotor inertia seen at the driven shaft, `N^2 J_m`, kg.m2.
    #[inline]
    pub fn reflected_inertia(&self) -> f64 {
        self.reduction * self.reduction * self.inertia
    }

    /// The rotor damping seen at the driven shaft, `N^2 c_m`, N.m.s/rad.
    #[inline]
    pub fn reflected_damping(&self) -> f64 {
        self.reduction * self.reduction * self.damping
    }

    /// The torque the supply leaves at rotor speed `w` (rad/s) while motoring: the peak up
    /// to the corner speed, then falling linearly to zero at the no-load speed.
    #[inline]
    pub fn supply_limit<T: Real>(&self, speed: T) -> T {
        let w = speed.abs();
        let fall = (T::from(self.no_load_speed) - w) * self.supply_fall;
        fall.clamp_to(0.0, self.peak_torque)
    }

    /// The torque the motor can deliver toward `torque`'s sign at rotor speed `w`: the
    /// supply's limit while motoring (torque and speed of one sign), the peak when braking.
    #[inline]
    pub fn torque_limit<T: Real>(&self, torque: T, speed: T) -> T {
        if torque.re() * speed.re() > 0.0 {
            self.supply_limit(speed)
        } else {
            T::from(self.peak_torque)
        }
    }

    /// The torque the motor delivers when `commanded` (N.m at the rotor) is asked of it at
    /// rotor speed `w`: the command within the limits of [`Self::torque_limit`].
    #[inline]
    pub fn deliver<T: Real>(&self, commanded: T, speed: T) -> T {
        let limit = self.torque_limit(commanded, speed);
        if limit.no_more_than(commanded.abs()) {
            limit * commanded.signum()
        } else {
            commanded
        }
    }

    /// The motor current for torque `T_m`, A.
    #[inline]
    pub fn current<T: Real>(&self, torque: T) -> T {
        torque / self.torque_constant
    }

    /// The gear friction's level at the driven shaft while the motor delivers `T_m`:
    /// `T_0 + (1 - eta) |N T_m|`, N.m.
    #[inline]
    pub fn gear_friction_level<T: Real>(&self, torque: T) -> T {
        (torque * self.reduction).abs() * (1.0 - self.efficiency) + self.gear_friction
    }

    /// The largest level the gear friction reaches: at the peak torque, N.m.
    pub fn largest_gear_friction(&self) -> f64 {
        self.gear_friction + (1.0 - self.efficiency) * self.reduction * self.peak_torque
    }

    /// The torque the compliant gear carries to the driven shaft at rotor angle `theta_m`
    /// and speed `w_m` with the shaft at `theta` and `omega` (N.m at the shaft); zero for a
    /// rigid gear, whose torque follows from the shaft's balance instead.
    #[inline]
    pub fn mesh_torque<T: Real>(&self, rotor_angle: T, rotor_speed: T, shaft_angle: T, shaft_speed: T) -> T {
        match &self.gear {
            MotorGear::Rigid => T::from(0.0),
            MotorGear::Compliant(mesh) => {
                let inverse = self.inverse_reduction;
                with_free_play(mesh, rotor_angle * inverse - shaft_angle, rotor_speed * inverse - shaft_speed)
            }
        }
    }

    /// The compliant mesh's elastic energy at that windup, J.
    #[inline]
    pub fn mesh_energy<T: Real>(&self, rotor_angle: T, shaft_angle: T) -> T {
        match &self.gear {
            MotorGear::Rigid => T::from(0.0),
            MotorGear::Compliant(mesh) => mesh.energy(rotor_angle * self.inverse_reduction - shaft_angle),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// CJME's EPS motor (research/steering-models.md section 5) with DESIGN.md 9's defaults.
    fn motor() -> Motor {
        Motor::new(&MotorParameters {
            inertia: 4.5e-4,
            damping: 3.3e-3,
            reduction: 22.0,
            gear_stiffness: 0.0,
            gear_lash: 0.0,
            gear_friction: 0.3,
            gear_efficiency: 0.9,
            peak_torque: 5.0,
            corner_speed: 150.0,
            no_load_speed: 400.0,
            torque_constant: 0.06,
        })
    }

    #[test]
    fn the_rotor_is_seen_at_the_shaft_through_the_square_of_the_reduction() {
        let m = motor();
        assert!((m.reflected_inertia() - 22.0 * 22.0 * 4.5e-4).abs() < 1e-15);
        assert!((m.reflected_inertia() - 0.2178).abs() < 1e-12, "five times a steering wheel's 0.04");
        assert!((m.reflected_damping() - 484.0 * 3.3e-3).abs() < 1e-15);
    }

    #[test]
    fn above_the_corner_speed_the_torque_follows_the_line_to_the_no_load_speed() {
        let m = motor();
        for w in [0.0, 100.0, 150.0] {
            assert_eq!(m.deliver(9.0, w), 5.0, "the peak up to the corner, at {w} rad/s");
        }
        for w in [200.0, 275.0, 399.0] {
            let line = 5.0 * (400.0 - w) / (400.0 - 150.0);
            assert!((m.deliver(9.0, w) - line).abs() < 1e-12, "{w} rad/s: {} vs {line}", m.deliver(9.0, w));
            assert!((m.deliver(-9.0, -w) + line).abs() < 1e-12, "the same turning the other way");
        }
        assert_eq!(m.deliver(9.0, 450.0), 0.0, "nothing beyond the no-load speed");
        // Within the envelope the command is delivered as it is.
        assert_eq!(m.deliver(1.5, 300.0), 1.5);
        // Braking (torque against the speed) the current limit alone holds.
        assert_eq!(m.deliver(-9.0, 300.0), -5.0);
        assert_eq!(m.deliver(4.0, -450.0), 4.0);
    }

    #[test]
    fn the_current_is_the_torque_over_the_torque_constant() {
        let m = motor();
        assert!((m.current(3.0) - 50.0).abs() < 1e-12);
        assert!((m.current(-1.2) + 20.0).abs() < 1e-12);
    }

    #[test]
    fn gear_friction_grows_with_the_torque_carried_and_sets_the_efficiency() {
        let m = motor();
        assert_eq!(m.gear_friction_level(0.0), 0.3);
        let t = 4.0;
        let level = m.gear_friction_level(t);
        assert!((level - (0.3 + 0.1 * 22.0 * 4.0)).abs() < 1e-12);
        // Driving forward, what reaches the shaft beyond the idle friction is eta N T_m.
        assert!(((22.0 * t - (level - 0.3)) - 0.9 * 22.0 * t).abs() < 1e-12);
        assert_eq!(m.gear_friction_level(-t), level, "the same either way");
        assert!((m.largest_gear_friction() - (0.3 + 0.1 * 22.0 * 5.0)).abs() < 1e-12);
    }

    #[test]
    fn the_compliant_gear_has_its_lash_as_a_dead_zone_at_the_shaft() {
        let mut m = motor();
        m.gear = m.compliant_gear(2e4, 0.01);
        let n = m.reduction;
        // Windup at the shaft inside half the lash: no torque.
        assert_eq!(m.mesh_torque(0.004 * n, 0.0, 0.0, 0.0), 0.0);
        // Beyond it, the spring of the windup past the half lash (the damping at rest: none).
        assert!((m.mesh_torque(0.02 * n, 0.0, 0.0, 0.0) - 2e4 * 0.015).abs() < 1e-9);
        assert!((m.mesh_torque(0.0, 0.0, 0.02, 0.0) + 2e4 * 0.015).abs() < 1e-9);
        // The rigid gear carries nothing of its own.
        assert_eq!(motor().mesh_torque(1.0, 1.0, 0.0, 0.0), 0.0);
        assert!((m.mesh_energy(0.02 * n, 0.0) - 0.5 * 2e4 * 0.015f64.powi(2)).abs() < 1e-12);
    }
}
