//! Electric power assist (DESIGN.md sections 5 and 9): the torque an EPS motor adds, from
//! the torsion-bar torque the driver applies, the vehicle speed and the lower column's motion.
//!
//! ```text
//! T_a* = sign(T_tb) min(T_max, B(|T_tb|, V)) + T_ext
//!        - c_a s(V) omega_c - k_a s(V) theta_c,      limited to +-T_max
//! B(T, V) = G(V) max(0, T - T_0),   G(V) = G_0 / (1 + V / V_ref)     the law, or
//! B(T, V) = map(T, |V|)                                              a boost map
//! s(V) = min(1, V / V_ref)
//! tau_a T_a_dot = T_a* - T_a
//! ```
//!
//! The boost falls with speed; active damping and active return grow with it and hold above
//! `V_ref`, with a boost map too (the map replaces gain, dead band and the reference speed's
//! role in the gain, nothing else). `T_ext` is a host's own EPS controller. Where the torque
//! acts (column, pinion or rack, as the pinion-equivalent torque) is the system's business,
//! not the law's. Generic over the scalar ([`Real`]) for directional derivatives.

use std::sync::Arc;

use super::boost_map::{BoostMap, SpeedCell};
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

/// How the boost `B(|T_tb|, V)` follows the torsion-bar torque and the speed.
#[derive(Debug, Clone, PartialEq)]
pub enum Boost {
    /// `G(V) max(0, |T_tb| - T_0)` with `G(V) = G_0 / (1 + |V| / V_ref)`: `gain` is `G_0`
    /// (N.m per N.m), `deadband` `T_0` (N.m).
    Law { gain: f64, deadband: f64 },
    /// A map over torsion-bar torque and speed (`assist.boostTable`), shared by every copy of
    /// the system (saved FMU states among them).
    Map(Arc<BoostMap>),
}

/// The assist law's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct AssistLaw {
    pub location: AssistLocation,
    pub boost: Boost,
    /// `V_ref`, m/s: the law's gain halves there; active damping and return are fully on.
    pub reference_speed: f64,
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

/// The speed-dependent factors of the law at one vehicle speed: the boost's (the law's
/// `G(V)`, or where `V` falls in the map) and `s(V)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtSpeed<T = f64> {
    /// The law's gain `G(V)` (0 with a map).
    pub gain: T,
    /// With a map: where `|V|` falls between its speeds.
    pub map: SpeedCell<T>,
    pub schedule: T,
}

impl<T: Real> AtSpeed<T> {
    /// No assist: every factor zero.
    pub fn none() -> Self {
        AtSpeed { gain: T::from(0.0), map: SpeedCell::first(), schedule: T::from(0.0) }
    }
}

impl AssistLaw {
    /// The boost's factors and `s(V)` at the vehicle speed `V` (m/s).
    #[inline]
    pub fn at_speed<T: Real>(&self, vehicle_speed: T) -> AtSpeed<T> {
        let schedule = self.schedule(vehicle_speed);
        match &self.boost {
            Boost::Law { gain, .. } => AtSpeed { gain: self.gain_at(*gain, vehicle_speed), map: SpeedCell::first(), schedule },
            Boost::Map(map) => AtSpeed { gain: T::from(0.0), map: map.at_speed(vehicle_speed), schedule },
        }
    }

    /// The law's boost gain `G(V) = G_0 / (1 + V / V_ref)`.
    #[inline]
    fn gain_at<T: Real>(&self, gain: f64, vehicle_speed: T) -> T {
        T::from(gain) / (vehicle_speed.abs() / self.reference_speed + 1.0)
    }

    /// The steepest rise of the boost with the torsion-bar torque (N.m per N.m): `G_0`, or
    /// the map's steepest cell. It stiffens the torsion bar, so it sets the step size.
    pub fn steepest_gain(&self) -> f64 {
        match &self.boost {
            Boost::Law { gain, .. } => *gain,
            Boost::Map(map) => map.steepest_gain(),
        }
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
    #[inline(always)]
    pub fn demand_at<T: Real>(&self, at: &AtSpeed<T>, i: &AssistInputs<T>) -> T {
        let t = i.torsion_bar_torque;
        let magnitude = match &self.boost {
            Boost::Law { deadband, .. } => at.gain * (t.abs() - *deadband).at_least(0.0),
            Boost::Map(map) => map.assist(t.abs(), &at.map),
        };
        let boost = magnitude.at_most(self.max_torque) * t.signum();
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
            boost: Boost::Law { gain: 3.0, deadband: 0.2 },
            reference_speed: 15.0,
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

    /// The law's boost `min(T_max, G(V) max(0, T - T_0))` as a map at `speeds`, with torque
    /// breakpoints at 0, at the dead band, where each speed's boost meets the limit, and at a
    /// few torques between: the law is linear in the torque between them at each of the speeds.
    fn map_of(law: &AssistLaw, speeds: &[f64]) -> AssistLaw {
        let Boost::Law { gain, deadband } = law.boost else { panic!("a law") };
        let boost = |t: f64, v: f64| (law.gain_at(gain, v) * (t - deadband).max(0.0)).min(law.max_torque);
        let mut torques = vec![0.0, deadband, 1.0, 2.0, 5.0, 10.0];
        torques.extend(speeds.iter().map(|&v| deadband + law.max_torque / law.gain_at(gain, v)));
        torques.sort_by(f64::total_cmp);
        let mut text = format!("T_tb/V,{}\n", speeds.iter().map(|v| format!("{v:?}")).collect::<Vec<_>>().join(","));
        for t in torques {
            text += &format!("{t:?},{}\n", speeds.iter().map(|&v| format!("{:?}", boost(t, v))).collect::<Vec<_>>().join(","));
        }
        AssistLaw { boost: Boost::Map(Arc::new(BoostMap::parse(&text).unwrap())), ..law.clone() }
    }

    const SPEEDS: [f64; 8] = [0.0, 5.0, 10.0, 15.0, 20.0, 30.0, 40.0, 60.0];

    #[test]
    fn a_map_equal_to_the_law_reproduces_it_at_its_speeds_for_any_torque() {
        let l = law();
        let map = map_of(&l, &SPEEDS);
        for &v in SPEEDS.iter().chain(&[-15.0, 75.0]) {
            for k in -3000..=3000 {
                let t = k as f64 * 0.05 + 0.0123;
                let inputs = AssistInputs { torsion_bar_torque: t, vehicle_speed: v, column_angle: 0.01, column_speed: -0.2, external: 0.7 };
                // Beyond the last speed the map holds the law's boost at 60 m/s (where s(V)
                // is 1 already).
                let from_law = l.demand(&AssistInputs { vehicle_speed: v.abs().min(60.0), ..inputs });
                let from_map = map.demand(&inputs);
                assert!((from_map - from_law).abs() < 1e-12, "T = {t} N.m at {v} m/s: map {from_map}, law {from_law}");
            }
        }
        assert!((map.steepest_gain() - 3.0).abs() < 1e-12, "as steep as the law at standstill");
    }

    #[test]
    fn a_map_between_its_speeds_is_bilinear_odd_in_torque_and_limited() {
        let map = AssistLaw {
            boost: Boost::Map(Arc::new(BoostMap::parse("v,0,20\n0,0,0\n4,8,2\n10,50,10\n").unwrap())),
            max_torque: 30.0,
            ..law()
        };
        let boost = |t: f64, v: f64| map.demand(&AssistInputs { torsion_bar_torque: t, vehicle_speed: v, ..Default::default() });
        // T = 7 N.m, halfway from 4 to 10; V = 5 m/s, a quarter of the way to 20: at 0 m/s
        // 8 + 0.5 (50 - 8) = 29, at 20 m/s 2 + 0.5 (10 - 2) = 6; 29 + 0.25 (6 - 29) = 23.25.
        assert!((boost(7.0, 5.0) - 23.25).abs() < 1e-12, "{}", boost(7.0, 5.0));
        assert_eq!(boost(-7.0, 5.0), -boost(7.0, 5.0), "odd in torque");
        assert_eq!(boost(-7.0, -5.0), -boost(7.0, 5.0), "and read at the speed's magnitude");
        assert_eq!(boost(9.0, 0.0), 30.0, "limited to assist.maxTorque");
        assert_eq!(boost(-100.0, 0.0), -30.0);
        assert_eq!(boost(100.0, 100.0), 10.0, "held beyond both ends");
    }

    #[test]
    fn the_lag_is_first_order() {
        let l = law();
        assert_eq!(l.lag_rate(1.0, 3.0), Some(2.0 / 0.005));
        assert_eq!(AssistLaw { time_constant: 0.0, ..l.clone() }.lag_rate(1.0, 3.0), None);
    }
}
