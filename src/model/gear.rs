//! The rack-and-pinion steering gear with its compliance (DESIGN.md section 2.2).
//!
//! The pinion of pitch radius `r_p` turns rack travel `s = r_p theta_p`. The one compliance
//! of the model sits between the output shaft of the universal gearing and the rack, as a
//! torsional spring `k_g` and damper `c_g` acting on the pinion.

/// Rack and pinion with a compliant pinion shaft.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RackAndPinion {
    /// Pinion pitch radius `r_p`, m.
    pub pinion_radius: f64,
    /// Torsional stiffness `k_g` between output shaft and rack, N.m/rad.
    pub stiffness: f64,
    /// Torsional damping `c_g` between output shaft and rack, N.m.s/rad.
    pub damping: f64,
}

impl RackAndPinion {
    /// Pinion angle `theta_p = s / r_p` (rad) that meshes with rack position `s` (m).
    #[inline]
    pub fn pinion_angle(&self, rack_position: f64) -> f64 {
        rack_position / self.pinion_radius
    }

    /// Rack travel for one pinion revolution, the C-factor `2 pi r_p`, m.
    pub fn c_factor(&self) -> f64 {
        std::f64::consts::TAU * self.pinion_radius
    }

    /// Torsional windup `theta_o - s / r_p` of the compliant pinion shaft, rad.
    #[inline]
    pub fn windup(&self, output_angle: f64, rack_position: f64) -> f64 {
        output_angle - self.pinion_angle(rack_position)
    }

    /// Gear torque `T_g = k_g (theta_o - s/r_p) + c_g (theta_o_dot - s_dot/r_p)`, N.m,
    /// from the output-shaft angle and speed and the rack position and velocity.
    #[inline]
    pub fn torque(&self, output_angle: f64, output_speed: f64, rack_position: f64, rack_velocity: f64) -> f64 {
        self.stiffness * self.windup(output_angle, rack_position)
            + self.damping * (output_speed - rack_velocity / self.pinion_radius)
    }

    /// Elastic energy stored in the pinion shaft, J.
    pub fn elastic_energy(&self, output_angle: f64, rack_position: f64) -> f64 {
        0.5 * self.stiffness * self.windup(output_angle, rack_position).powi(2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gear() -> RackAndPinion {
        RackAndPinion { pinion_radius: 0.00875, stiffness: 115.0, damping: 0.5 }
    }

    #[test]
    fn c_factor_is_rack_travel_per_pinion_turn() {
        let g = gear();
        assert!((g.c_factor() - g.pinion_radius * std::f64::consts::TAU).abs() < 1e-15);
        // One full pinion turn of rack travel meshes with a pinion angle of 2 pi.
        assert!((g.pinion_angle(g.c_factor()) - std::f64::consts::TAU).abs() < 1e-12);
    }

    #[test]
    fn torque_vanishes_when_rack_follows_the_shaft() {
        let g = gear();
        let theta = 0.3;
        let omega = -1.7;
        let t = g.torque(theta, omega, theta * g.pinion_radius, omega * g.pinion_radius);
        assert!(t.abs() < 1e-12);
    }

    #[test]
    fn spring_torque_is_stiffness_times_windup_and_energy_matches_work() {
        let g = RackAndPinion { damping: 0.0, ..gear() };
        let windup = 0.02;
        let t = g.torque(windup, 0.0, 0.0, 0.0);
        assert!((t - g.stiffness * windup).abs() < 1e-12);
        // The work of the spring torque over the windup equals the stored energy.
        let n = 1000;
        let work: f64 = (0..n)
            .map(|k| g.torque((k as f64 + 0.5) * windup / n as f64, 0.0, 0.0, 0.0) * windup / n as f64)
            .sum();
        assert!((work - g.elastic_energy(windup, 0.0)).abs() < 1e-12);
    }

    #[test]
    fn damping_acts_on_relative_speed() {
        let g = gear();
        let t = g.torque(0.0, 2.0, 0.0, 0.0);
        assert!((t - 2.0 * g.damping).abs() < 1e-12);
        let t = g.torque(0.0, 0.0, 0.0, 2.0 * g.pinion_radius);
        assert!((t + 2.0 * g.damping).abs() < 1e-12);
    }
}
