//! The rack: its equation of motion on the generalised inertia the wheels give it as they
//! turn about their kingpins, `M(s) = m_r + J_kp (delta_L'^2 + delta_R'^2)`, with the gear
//! force, the kingpin moments through the linkage, damping, friction and the end stops:
//!
//! ```text
//! M(s) s_ddot + M'(s) s_dot^2 / 2 = q(s) (T_g + T_a,rack) - c_r s_dot - F_fr + F_ext + F_stop(s, s_dot)
//! ```

use crate::model::linkage::LinkageKinematics;
use crate::model::scalar::Real;

use super::system::SteeringSystem;

/// Penetration into an end stop at which its damping is fully engaged, m. Ramping the
/// damping in keeps the stop force continuous at contact.
const STOP_DAMPING_RAMP: f64 = 0.5e-3;

/// The position-only terms of the rack equation at one rack position: the linkage's rates
/// `delta_L'`, `delta_R'` (rad/m), `1 / M(s)` (1/kg) and `M'(s) / 2` (kg/m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(in crate::model) struct RackTerms<T = f64> {
    rate_left: T,
    rate_right: T,
    inverse_inertia: T,
    half_inertia_slope: T,
}

impl<T: Real> RackTerms<T> {
    /// The kingpin moments' force on the rack, `M_L delta_L' + M_R delta_R'`, N.
    #[inline]
    pub(super) fn external_force(&self, moments: (T, T)) -> T {
        moments.0 * self.rate_left + moments.1 * self.rate_right
    }

    /// The inertia's slope term `M'(s) s_dot^2 / 2`, N.
    #[inline]
    pub(super) fn slope_force(&self, rack_velocity: T) -> T {
        self.half_inertia_slope * rack_velocity * rack_velocity
    }

    /// `1 / M(s)`, 1/kg.
    #[inline]
    pub(super) fn inverse_inertia(&self) -> T {
        self.inverse_inertia
    }
}

impl RackTerms {
    pub(super) fn to_array(self) -> [f64; 4] {
        [self.rate_left, self.rate_right, self.inverse_inertia, self.half_inertia_slope]
    }

    pub(super) fn from_array([rate_left, rate_right, inverse_inertia, half_inertia_slope]: [f64; 4]) -> Self {
        RackTerms { rate_left, rate_right, inverse_inertia, half_inertia_slope }
    }
}

/// Rack-side quantities at one instant.
pub(super) struct RackBalance<T> {
    pub(super) acceleration: T,
    pub(super) gear_torque: T,
}

impl SteeringSystem {
    /// The rack equation's position-only terms at `s`, exact.
    #[inline]
    pub(in crate::model) fn rack_terms<T: Real>(&self, rack_position: T) -> RackTerms<T> {
        let linkage = self.linkage.rates(rack_position);
        let (m, dm) = self.rack_inertia(&linkage);
        RackTerms { rate_left: linkage.left.rate, rate_right: linkage.right.rate, inverse_inertia: T::from(1.0) / m, half_inertia_slope: dm * 0.5 }
    }

    /// Rack positions across the travel, end stop to end stop: 21 of them, straight ahead
    /// among them.
    pub(super) fn across_travel(&self) -> impl Iterator<Item = f64> {
        let travel = self.parameters.travel_limit;
        (0..=20).map(move |k| travel * (k as f64 / 10.0 - 1.0))
    }

    /// The smallest generalised rack inertia over the travel, kg.
    pub(super) fn lightest_rack(&self) -> f64 {
        self.across_travel().map(|s| self.rack_inertia(&self.linkage.rates(s)).0).fold(f64::INFINITY, f64::min)
    }

    /// Generalised rack inertia `M(s)` and its slope `M'(s)`.
    #[inline]
    pub(super) fn rack_inertia<T: Real>(&self, linkage: &LinkageKinematics<T>) -> (T, T) {
        let j = self.parameters.kingpin_inertia;
        let (l, r) = (&linkage.left, &linkage.right);
        let m = (l.rate * l.rate + r.rate * r.rate) * j + self.rack_mass;
        let dm = (l.rate * l.curvature + r.rate * r.curvature) * (2.0 * j);
        (m, dm)
    }

    /// End-stop force `F_stop(s, s_dot)`: zero inside `+-s_max`, a stiff spring-damper beyond.
    #[inline]
    pub fn stop_force<T: Real>(&self, rack_position: T, rack_velocity: T) -> T {
        let p = &self.parameters;
        let penetration = rack_position.abs() - p.travel_limit;
        if penetration.no_more_than(T::from(0.0)) {
            return T::from(0.0);
        }
        let engagement = (penetration / STOP_DAMPING_RAMP).at_most(1.0);
        penetration * (-rack_position.signum() * p.stop_stiffness) - engagement * p.stop_damping * rack_velocity
    }

    /// Rack acceleration from the rack equation with its position-only `terms` at `s`,
    /// given the output-shaft angle and speed, a pinion-equivalent assist torque on the rack
    /// and the rack friction force. The kingpin moments act through the linkage's rates,
    /// `F_ext = M_L delta_L' + M_R delta_R'` (virtual work).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn rack_balance<T: Real>(&self, terms: &RackTerms<T>, output_angle: T, output_speed: T, s: T, s_dot: T, moments: (T, T), rack_assist: T, friction: T) -> RackBalance<T> {
        let (gear_torque, gear_force) = self.gear.torque_and_rack_force(output_angle, output_speed, s, s_dot, rack_assist);
        let force = gear_force - s_dot * self.rack_damping - friction
            + (moments.0 * terms.rate_left + moments.1 * terms.rate_right)
            + self.stop_force(s, s_dot)
            - terms.half_inertia_slope * s_dot * s_dot;
        RackBalance { acceleration: force * terms.inverse_inertia, gear_torque }
    }
}

#[cfg(test)]
mod tests {
    use crate::model::dynamics::testing::{presliding, ramp, run, system_with};
    use crate::model::{Drive, Loads, Parameters, State};

    #[test]
    fn static_torque_matches_virtual_work() {
        // Torque mode, constant kingpin moments, damped to equilibrium: the driver torque must
        // balance -i_u r_p (M_L delta_L' + M_R delta_R').
        let system = system_with(|_| {});
        let moments = Loads::new(-15.0, -10.0);
        let torque = 1.6;
        let mut state = system.rest_state(0.3, &moments).unwrap();
        for _ in 0..60_000 {
            state = system.step(&state, Drive::Torque { torque, rate: 0.0 }, &moments, 1e-3).unwrap();
        }
        assert!(state.steering_wheel_speed.abs() < 1e-12 && state.rack_velocity.abs() < 1e-12, "{state:?}");
        let kin = system.cardan().kinematics(state.steering_wheel_angle);
        let linkage = system.linkage().kinematics(state.rack_position);
        let virtual_work = -kin.ratio * system.gear().pinion_radius * linkage.rack_force(moments.left, moments.right);
        assert!((virtual_work - torque).abs() < 1e-6 * torque, "{virtual_work} vs {torque}");
    }

    #[test]
    fn end_stop_holds_the_rack_near_its_limit() {
        let system = system_with(|_| {});
        let moments = Loads::default();
        // A large steady driver torque drives the rack into the left stop.
        let mut state = State::default();
        for _ in 0..5_000 {
            state = system.step(&state, Drive::Torque { torque: 12.0, rate: 0.0 }, &moments, 1e-3).unwrap();
        }
        let limit = system.parameters().travel_limit;
        assert!(state.rack_position > limit, "rack at the stop");
        assert!(state.rack_position < limit + 2e-3, "the stop holds: s = {}", state.rack_position);
        // At rest, driver torque through the shafts balances the stop force.
        let out = system.outputs(&state, Drive::Torque { torque: 12.0, rate: 0.0 }, &moments);
        let balance = out.pinion_torque / system.gear().pinion_radius + out.stop_force;
        assert!(balance.abs() < 1e-6 * out.stop_force.abs(), "{balance}");
    }

    #[test]
    fn below_the_rack_friction_the_rack_sticks_and_above_it_it_moves() {
        let level = 250.0;
        let system = system_with(|p| p.rack_friction_force = level);
        let steady = level / Parameters::default().rack_friction_stiffness;
        // The driver torque that holds the rack friction on centre: F r_p i_u (T_in = i_u T_out).
        let breakaway = level * system.gear().pinion_radius * system.cardan().drive_kinematics(0.0).ratio;
        for (share, moves) in [(0.3, false), (0.9, false), (1.1, true)] {
            let mut state = State::default();
            let mut halfway = 0.0;
            run(&system, &mut state, 8.0, 1e-3, 0.0, |t| share * breakaway * ramp(t), |t, out| {
                if (t - 5.0).abs() < 0.5e-3 {
                    halfway = out.rack_position;
                }
            });
            if moves {
                assert!(state.rack_position > 100.0 * steady, "{share}: slides to {}", state.rack_position);
                continue;
            }
            assert!(state.rack_velocity.abs() < 1e-9, "{share}: at rest");
            // Settled between 5 s and 8 s: no creep (which would run on at the load).
            assert!((state.rack_position - halfway).abs() < 1e-4 * steady, "{share}: no creep: {} then {}", halfway, state.rack_position);
            // At rest the driver torque reaches the rack as T_d q / i_u(theta_sw), which the
            // bristle alone holds; the rack has moved by the presliding displacement of that.
            let i_u = system.cardan().drive_kinematics(state.steering_wheel_angle).ratio;
            let held = share * breakaway * system.gear().ratio(0.0) / i_u / level;
            assert!((state.rack_bristle / steady - held).abs() < 1e-6, "{share}: sigma_0 z = F: {} vs {held}", state.rack_bristle / steady);
            // Near the sliding level the displacement is 1 / (1 - z/z_ss), about 9, times as
            // sensitive as the deflection: the rack's small dynamic overshoot while the load
            // builds shows, hence 4 %.
            assert!((state.rack_position / steady - presliding(held)).abs() < 0.04 * presliding(held), "{share}: {} vs {}", state.rack_position / steady, presliding(held));
        }
    }
}

/// Free play between the Cardan joints' output and the pinion (`gear.lash`): a dead zone in
/// the gear's spring, damped only in contact.
#[cfg(test)]
mod lash_tests {
    use crate::model::dynamics::testing::system_with;
    use crate::model::{Drive, Loads, State};

    /// The windups the gear shows over a slow steering-wheel triangle (0.05 rad/s, two
    /// reversals), unloaded, at communication step `h`.
    fn windups(lash: f64, h: f64) -> Vec<f64> {
        let system = system_with(|p| p.gear_lash = lash);
        let mut state = system.rest_state(0.0, &Loads::default()).unwrap();
        let (rate, period) = (0.05, 8.0);
        let path = |t: f64| {
            let u = (t / period).fract();
            let (angle, speed) = if u < 0.25 { (u, 1.0) } else if u < 0.75 { (0.5 - u, -1.0) } else { (u - 1.0, 1.0) };
            (rate * period * angle, rate * speed)
        };
        let n = (period / h).round() as usize;
        (0..n)
            .map(|k| {
                let (angle, speed) = path(k as f64 * h);
                state = system.step(&state, Drive::Angle { angle, speed, acceleration: 0.0 }, &Loads::default(), h).unwrap();
                let output = system.cardan().drive_kinematics(state.steering_wheel_angle).output_angle;
                system.gear().windup(output, state.rack_position)
            })
            .collect()
    }

    /// A slow reversal crosses the play with the rack left standing: moving steadily one
    /// way and then the other, the gear's windup sits on either side of the play, a dead
    /// zone as wide as `gear.lash` (plus the windup the rack's damping asks for either way,
    /// `2 c_r s_dot r_p / k_g`), at 1 ms and 10 ms communication steps alike; it changes
    /// side once per reversal (no chatter).
    #[test]
    fn a_slow_reversal_shows_a_dead_zone_as_wide_as_the_lash() {
        let lash = 0.01;
        let p = crate::model::Parameters::default();
        let i0 = crate::model::SteeringSystem::build(&p).unwrap().cardan().drive_kinematics(0.0).ratio;
        let damping_windup = p.rack_damping * 0.05 * i0 * p.pinion_radius * p.pinion_radius / p.gear_stiffness;
        for h in [1e-3, 1e-2] {
            let w = windups(lash, h);
            // Steady stretches, away from the reversals at 2 s and 6 s: turning left, then right.
            let mean = |from: f64, to: f64| {
                let part = &w[(from / h) as usize..(to / h) as usize];
                part.iter().sum::<f64>() / part.len() as f64
            };
            let width = mean(0.5, 1.9) - mean(2.5, 5.9);
            let expected = lash + 2.0 * damping_windup;
            assert!((width - expected).abs() < 1e-3 * lash, "h = {h}: dead zone {width} rad, expected {expected}");
            let crossings = w[w.len() / 8..].windows(2).filter(|p| p[0].signum() != p[1].signum()).count();
            assert_eq!(crossings, 2, "h = {h}: the play is crossed once at each reversal");
        }
        // Without play the gear winds only by what the damping asks, either way.
        let tight = windups(0.0, 1e-3);
        let steady = tight[500..1900].iter().chain(&tight[2500..5900]);
        // (The shaft ratio and the linkage vary by a few per cent over the triangle.)
        assert!(steady.clone().all(|w| (w.abs() - damping_windup).abs() < 0.1 * damping_windup), "no dead zone without lash");
    }

    /// Undamped but for the gear's contact damping, the energy of a free oscillation across
    /// the play never rises: the dead zone is passive.
    #[test]
    fn the_lash_gives_no_energy() {
        let system = system_with(|p| {
            p.gear_lash = 0.02;
            p.steering_wheel_damping = 0.0;
            p.rack_damping = 0.0;
        });
        let mut state = State { steering_wheel_angle: 0.15, column_angle: 0.15, ..State::default() };
        let mut last = system.energy(&state);
        let start = last;
        for _ in 0..20_000 {
            state = system.step(&state, Drive::Torque { torque: 0.0, rate: 0.0 }, &Loads::default(), 1e-4).unwrap();
            let e = system.energy(&state);
            assert!(e <= last + 1e-9 * start, "energy rose from {last} to {e}");
            last = e;
        }
        assert!(last < 0.9 * start, "the contact damping took some: {last} of {start}");
    }
}
