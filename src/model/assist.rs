//! Electric power assist (DESIGN.md section 5): the torque an EPS motor adds, from the
//! torsion-bar torque the driver applies, the vehicle speed and the lower column's motion.
//!
//! ```text
//! T_a* = sign(T_tb) min(T_max, G(V) max(0, |T_tb| - T_0)) + T_ext
//!        - c_a s(V) omega_c - k_a s(V) theta_c,      limited to +-T_max
//! G(V) = G_0 / (1 + V / V_ref),   s(V) = min(1, V / V_ref)
//! tau_a T_a_dot = T_a* - T_a
//! ```
//!
//! The boost falls with speed; active damping and active return grow with it and hold above
//! `V_ref`. `T_ext` is a host's own EPS controller. Where the torque acts (column, pinion or
//! rack, as the pinion-equivalent torque) is the system's business, not the law's. Generic
//! over the scalar ([`Real`]) for directional derivatives.

use super::scalar::Real;

/// Where the assist acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AssistLocation {
    /// On the lower column, above the Cardan joints: the joints' ratio shapes it.
    Column,
    /// On the pinion, below the joints.
    Pinion,
    /// On the rack (given as the pinion-equivalent torque).
    Rack,
}

/// The assist law's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AssistLaw {
    pub location: AssistLocation,
    /// `G_0`, N.m per N.m.
    pub gain: f64,
    /// `V_ref`, m/s.
    pub reference_speed: f64,
    /// `T_0`, N.m.
    pub deadband: f64,
    /// `T_max`, N.m.
    pub max_torque: f64,
    /// `tau_a`, s, and its inverse (0 without a lag).
    pub time_constant: f64,
    pub inverse_time_constant: f64,
    /// `c_a`, N.m.s/rad.
    pub active_damping: f64,
    /// `k_a`, N.m/rad.
    pub active_return: f64,
}

/// What the law reads at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AssistInputs<T = f64> {
    /// Torsion-bar torque `T_tb`, N.m.
    pub torsion_bar_torque: T,
    /// Vehicle speed `V`, m/s (its magnitude is used).
    pub vehicle_speed: T,
    /// Lower-column angle `theta_c` and speed `omega_c`, rad and rad/s.
    pub column_angle: T,
    pub column_speed: T,
    /// The host's own assist torque `T_ext`, N.m.
    pub external: T,
}

/// The speed-dependent factors of the law at one vehicle speed: `G(V)` and `s(V)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtSpeed<T = f64> {
    pub gain: T,
    pub schedule: T,
}

impl AssistLaw {
    /// `G(V)` and `s(V)` at the vehicle speed `V` (m/s).
    #[inline]
    pub fn at_speed<T: Real>(&self, vehicle_speed: T) -> AtSpeed<T> {
        AtSpeed { gain: self.gain_at(vehicle_speed), schedule: self.schedule(vehicle_speed) }
    }

    /// Boost gain `G(V) = G_0 / (1 + V / V_ref)`.
    #[inline]
    pub fn gain_at<T: Real>(&self, vehicle_speed: T) -> T {
        T::from(self.gain) / (vehicle_speed.abs() / self.reference_speed + 1.0)
    }

    /// Speed schedule of active damping and return, `s(V) = min(1, V / V_ref)`.
    #[inline]
    pub fn schedule<T: Real>(&self, vehicle_speed: T) -> T {
        (vehicle_speed.abs() / self.reference_speed).at_most(1.0)
    }

    /// The assist torque the law asks for, `T_a*` (before the lag), N.m.
    #[inline]
    pub fn demand<T: Real>(&self, i: &AssistInputs<T>) -> T {
        self.demand_at(&self.at_speed(i.vehicle_speed), i)
    }

    /// [`Self::demand`] with the speed factors known (they hold over a step).
    #[inline]
    pub fn demand_at<T: Real>(&self, at: &AtSpeed<T>, i: &AssistInputs<T>) -> T {
        let t = i.torsion_bar_torque;
        let boost = (at.gain * (t.abs() - self.deadband).at_least(0.0)).at_most(self.max_torque) * t.signum();
        let total = boost + i.external - at.schedule * (i.column_speed * self.active_damping + i.column_angle * self.active_return);
        total.clamp_to(-self.max_torque, self.max_torque)
    }

    /// The rate of the lagged assist torque `T_a`, or None when there is no lag (then
    /// `T_a = T_a*`).
    #[inline]
    pub fn lag_rate<T: Real>(&self, assist: T, demand: T) -> Option<T> {
        (self.time_constant > 0.0).then(|| (demand - assist) * self.inverse_time_constant)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> AssistLaw {
        AssistLaw {
            location: AssistLocation::Column,
            gain: 3.0,
            reference_speed: 15.0,
            deadband: 0.2,
            max_torque: 60.0,
            time_constant: 0.005,
            inverse_time_constant: 200.0,
            active_damping: 0.3,
            active_return: 2.0,
        }
    }

    #[test]
    fn boost_outside_the_dead_band_falls_with_speed_and_is_limited() {
        let l = law();
        let at = |t: f64, v: f64| l.demand(&AssistInputs { torsion_bar_torque: t, vehicle_speed: v, ..Default::default() });
        assert_eq!(at(0.15, 0.0), 0.0, "inside the dead band");
        assert!((at(2.2, 0.0) - 3.0 * 2.0).abs() < 1e-12);
        assert!((at(-2.2, 15.0) + 1.5 * 2.0).abs() < 1e-12, "half the gain at V_ref, odd in T_tb");
        assert_eq!(at(100.0, 0.0), 60.0, "limited");
        assert_eq!(l.demand(&AssistInputs { external: -500.0, ..Default::default() }), -60.0, "the total too");
    }

    #[test]
    fn active_damping_and_return_grow_with_speed_and_hold_above_the_reference() {
        let l = law();
        let at = |v: f64| l.demand(&AssistInputs { vehicle_speed: v, column_angle: 0.1, column_speed: 1.0, ..Default::default() });
        assert_eq!(at(0.0), 0.0);
        assert!((at(7.5) + 0.5 * (0.3 + 0.2)).abs() < 1e-12);
        assert_eq!(at(15.0), at(40.0));
    }

    #[test]
    fn the_lag_is_first_order() {
        let l = law();
        assert_eq!(l.lag_rate(1.0, 3.0), Some(2.0 / 0.005));
        assert_eq!(AssistLaw { time_constant: 0.0, ..l }.lag_rate(1.0, 3.0), None);
    }
}
