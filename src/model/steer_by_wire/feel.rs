//! The steering feel of steer-by-wire (DESIGN.md section 11): the torque the hand-wheel
//! motor puts on the steering wheel so that the driver feels the road through a shaft that
//! is not there.
//!
//! Every term is a torque on the steering wheel (N.m, positive = toward the left), the
//! motor's reaction to the driver:
//!
//! ```text
//! T_feel = - g(V) F_est ds*/d theta         the rack force through the law's gear
//!          - c_f omega                        damping
//!          - T_fr(z, omega)                   friction (a presliding bristle, state z)
//!          - k_f theta                        centring
//!          - s(V) k_r theta                   active return, off at standstill
//!          + T_stop(theta, omega)             the virtual end stop beyond full lock
//!          + c_tw (omega_sw - omega_c)        twist damping, on the torsion bar's twist rate
//! g(V) = G_f / (1 + B / (1 + |V| / V_f))
//! s(V) = min(1, |V| / V_f)
//! ```
//!
//! The active return is section 5's `assist.activeReturn` for the hand wheel: a centring
//! scheduled with the speed so that it brings a released wheel back at manoeuvring speeds
//! without loading the driver at parking, where a constant `k_f` would add `k_f theta_fl` at
//! full lock (6 to 9 N.m with 1 N.m/rad). It shares `V_f` with the boost's schedule, as the
//! assist's active return shares `assist.referenceSpeed`.
//!
//! The twist damping is the hand-wheel controller's term on its torque sensor: with the
//! column cut the sensor (the torsion bar, `k_tb (theta_sw - theta_c)`) is the one place the
//! driver's hand shows, and a term on its rate, put on by the motor at the lower column,
//! is a damper across the bar that acts on the column only. It is zero at rest and when the
//! steering wheel and the column turn together (the quasi-static feel is the other terms'),
//! and it damps the steering wheel's mode on the bar against the column: in that mode the
//! column moves little, so the wheel feels about `c_tw J_sw / J_c` of damping and the mode
//! decays about `c_tw / (2 J_c)` faster (docs/steer-by-wire.md 3b). Unlike the other terms it
//! reads the steering wheel's speed as well as the column's (`omega_sw - omega_c`, the
//! input [`FeelInputs::twist_rate`]). It is not passive: as a damper on the column alone it can
//! put energy in through the bar, and far above the wheel's own damping the column's motion
//! it drives grows out of phase (docs/steer-by-wire.md 3b gives the range that helps).
//!
//! The rack term is virtual work on a rigid lossless shaft with the law's gear: a rack force
//! `F` moving the rack by `ds* = (ds*/d theta) d theta` does the work the steering wheel's
//! torque does over `d theta`, so the torque is `F ds*/d theta`, where `ds*/d theta` is the
//! law's slope over the linkage's `d delta_m / ds` ([`super::rack_command`]'s `gear`).
//! `F_est` is the rack force the road-wheel actuator sees (its force at the rack, less its
//! own inertia's, as the caller estimates it): positive when the actuator pushes the rack
//! left, as it does holding a left turn against the tyres' aligning moments, so the driver
//! holds `g F_est ds*/d theta` to the left, as on a mechanical steering.
//!
//! The schedule: section 5's boost gain `G(V) = B / (1 + V / V_f)` used as an EPS uses it.
//! A column EPS of that gain leaves the driver `1 / (1 + G(V))` of the manual torque, light
//! at parking and heavier with speed; `g(V) = G_f / (1 + G(V))` gives steer-by-wire that
//! feel (with `G_f = 1` and the column-EPS preset's gain and reference speed, the same
//! torque at the rim as that preset for the same rack force and gear). A schedule falling
//! with speed, `G / (1 + V / V_ref)` itself, would make the steering lighter on the motorway
//! than in a car park: the opposite of what drivers expect. `B = 0` is a constant gain.
//!
//! The friction is the event-free elasto-plastic contact of [`Friction`] (its state, the
//! bristle deflection `z`, is the caller's, moved by [`Friction::deflect`] with the steering
//! wheel). The end stop is [`Gap`]'s force-continuous contact, engaged beyond the law's
//! full-lock steering-wheel angle `theta_fl(V)` (where the command reaches the rack's full
//! travel, [`super::RatioLaw::full_lock_steering_wheel_angle`]): a spring `k_s p` on the
//! penetration `p = |theta| - theta_fl` and a damping ramped in over [`END_STOP_RAMP`],
//! at [`END_STOP_DAMPING_RATIO`] on the hand wheel's inertia. Generic over [`Real`].
//!
//! Defaults:
//!
//! | name | unit | default | meaning, and why this value |
//! |---|---|---|---|
//! | `sbw.feelGain` | 1 | 1 | `G_f`: the manual system's torque for the rack force and gear, before the boost |
//! | `sbw.feelBoost` | 1 | 3 | `B`: the column-EPS preset's `assist.gain` (0.25 of the manual torque at standstill, 0.49 at 100 km/h) |
//! | `sbw.feelReferenceSpeed` | m/s | 15 | `V_f`: the column-EPS preset's `assist.referenceSpeed` |
//! | `sbw.feelDamping` | N.m.s/rad | 0.1 | `c_f`: 0.6 N.m at 360 deg/s, the order of an EPS's active damping at low speed; the hand wheel's own damping comes on top |
//! | `sbw.feelFriction` | N.m | 0.5 | the column-EPS preset's column friction: the on-centre feel of a column |
//! | `sbw.feelFrictionStiffness` | N.m/rad | 2000 | the bristle's, as `column.frictionStiffness` |
//! | `sbw.feelStiffness` | N.m/rad | 1 | `k_f`: 1.6 N.m at 90 deg, more than the friction, so a released wheel returns at parking speed where the tyres give little centring |
//! | `sbw.feelActiveReturn` | N.m/rad | 0 | `k_r`: the speed-scheduled return, off by default (the sbw presets set 2.5, and their own gain, boost, reference speed, friction and centring: docs/steer-by-wire.md 3a) |
//! | `sbw.endStopStiffness` | N.m/rad | 300 | `k_s`: 20 N.m 3.8 deg past full lock, within the hand-wheel motor's 110 N.m (5 N.m through 22:1) |
//! | `sbw.feelTwistDamping` | N.m.s/rad | 0 | `c_tw`: the twist damping, off by default so that every result with the defaults stays (the sbw presets set their own: docs/steer-by-wire.md 3b) |

use crate::model::contact::Gap;
use crate::model::friction::Friction;
use crate::model::scalar::Real;

use super::ratio_law::{finite, refuse, LawError};

/// Damping ratio of the virtual end stop on the hand wheel's inertia: the stop's damping is
/// `2 zeta sqrt(k_s J)`, enough that the wheel does not bounce off it.
pub const END_STOP_DAMPING_RATIO: f64 = 0.5;
/// The penetration over which the end stop's damping comes in (1 deg), rad.
pub const END_STOP_RAMP: f64 = std::f64::consts::PI / 180.0;

/// The feel law's parameters as the interface names them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeelParameters {
    /// `sbw.feelGain` G_f, 1.
    pub gain: f64,
    /// `sbw.feelBoost` B, 1.
    pub boost: f64,
    /// `sbw.feelReferenceSpeed` V_f, m/s.
    pub reference_speed: f64,
    /// `sbw.feelDamping` c_f, N.m.s/rad.
    pub damping: f64,
    /// `sbw.feelFriction`, the sliding torque, N.m (0: none).
    pub friction: f64,
    /// `sbw.feelFrictionStiffness`, the bristle's stiffness, N.m/rad.
    pub friction_stiffness: f64,
    /// `sbw.feelStiffness` k_f, N.m/rad.
    pub stiffness: f64,
    /// `sbw.endStopStiffness` k_s, N.m/rad (0: no end stop).
    pub end_stop_stiffness: f64,
    /// `sbw.feelActiveReturn` k_r, N.m/rad, scheduled by `s(V) = min(1, |V| / V_f)`.
    pub active_return: f64,
    /// `sbw.feelTwistDamping` c_tw, N.m.s/rad, on the torsion bar's twist rate.
    pub twist_damping: f64,
}

impl FeelParameters {
    /// The defaults of the module's table.
    pub const DEFAULT: FeelParameters = FeelParameters {
        gain: 1.0,
        boost: 3.0,
        reference_speed: 15.0,
        damping: 0.1,
        friction: 0.5,
        friction_stiffness: 2000.0,
        stiffness: 1.0,
        end_stop_stiffness: 300.0,
        active_return: 0.0,
        twist_damping: 0.0,
    };
}

impl Default for FeelParameters {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A checked feel law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeelLaw {
    gain: f64,
    boost: f64,
    inverse_reference_speed: f64,
    damping: f64,
    stiffness: f64,
    active_return: f64,
    twist_damping: f64,
    friction: Friction,
    /// The end stop's contact, on the penetration (its gap is 0: the penetration is taken
    /// beyond the full-lock angle before it is asked).
    end_stop: Gap,
}

/// What the feel law reads at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FeelInputs<T = f64> {
    /// Steering-wheel angle `theta` (rad) and speed `omega` (rad/s).
    pub steering_wheel_angle: T,
    pub steering_wheel_speed: T,
    /// Vehicle speed `V`, m/s (its magnitude is used).
    pub vehicle_speed: T,
    /// The rack force the road-wheel actuator sees, `F_est`, N (positive: it pushes the rack
    /// left).
    pub rack_force: T,
    /// The law's gear `ds*/d theta`, m/rad ([`super::RackCommand::gear`]).
    pub gear: T,
    /// The full-lock steering-wheel angle `theta_fl(V)`, rad, at or above 0.
    pub full_lock_angle: T,
    /// The friction bristle's deflection `z`, rad (the caller's state).
    pub friction_deflection: T,
    /// The torsion bar's twist rate `omega_sw - omega_c`, rad/s: the steering wheel's speed
    /// less the column's (the torque sensor's rate over the bar's stiffness).
    pub twist_rate: T,
}

/// The feel law's factors at one vehicle speed ([`FeelLaw::at_speed`]): `g(V)` and `s(V)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeelAtSpeed<T = f64> {
    pub gain: T,
    pub schedule: T,
}

/// The feel torque and its parts, each on the steering wheel, N.m (positive = left).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeelTorque<T = f64> {
    pub rack: T,
    pub damping: T,
    pub friction: T,
    pub centring: T,
    pub active_return: T,
    pub end_stop: T,
    /// `c_tw (omega_sw - omega_c)`: at the column, like every term here.
    pub twist_damping: T,
    /// Their sum: what the hand-wheel motor is to put on the steering wheel (before its
    /// envelope).
    pub total: T,
}

impl FeelLaw {
    /// The law of `parameters` on a hand wheel of inertia `hand_wheel_inertia` (kg.m2, what
    /// turns with the steering wheel: wheel, column and the motor's rotor through its
    /// reduction; it sets the bristle's and the end stop's damping), or why there is none,
    /// naming the variable.
    pub fn new(parameters: &FeelParameters, hand_wheel_inertia: f64) -> Result<FeelLaw, LawError> {
        let p = parameters;
        for (variable, value) in [
            ("sbw.feelGain", p.gain),
            ("sbw.feelBoost", p.boost),
            ("sbw.feelDamping", p.damping),
            ("sbw.feelFriction", p.friction),
            ("sbw.feelStiffness", p.stiffness),
            ("sbw.endStopStiffness", p.end_stop_stiffness),
            ("sbw.feelActiveReturn", p.active_return),
            ("sbw.feelTwistDamping", p.twist_damping),
        ] {
            finite(variable, value, false)?;
            if value < 0.0 {
                return refuse(variable, value, "it must not be negative");
            }
        }
        finite("sbw.feelReferenceSpeed", p.reference_speed, true)?;
        finite("sbw.feelFrictionStiffness", p.friction_stiffness, true)?;
        if !(hand_wheel_inertia > 0.0 && hand_wheel_inertia.is_finite()) {
            return refuse("steeringWheel.inertia", hand_wheel_inertia, "the hand wheel's inertia (with the column and the motor's rotor) must be finite and above 0");
        }
        Ok(FeelLaw {
            gain: p.gain,
            boost: p.boost,
            inverse_reference_speed: 1.0 / p.reference_speed,
            damping: p.damping,
            stiffness: p.stiffness,
            active_return: p.active_return,
            twist_damping: p.twist_damping,
            friction: if p.friction > 0.0 { Friction::new(p.friction, p.friction_stiffness, hand_wheel_inertia) } else { Friction::NONE },
            end_stop: Gap::new(
                0.0,
                p.end_stop_stiffness,
                2.0 * END_STOP_DAMPING_RATIO * (p.end_stop_stiffness * hand_wheel_inertia).sqrt(),
                END_STOP_RAMP,
            ),
        })
    }

    /// The friction contact, whose bristle the caller moves with the steering wheel.
    pub fn friction(&self) -> &Friction {
        &self.friction
    }

    /// The scheduled gain `g(V) = G_f / (1 + B / (1 + |V| / V_f))`, as `G_f x / (x + B)` with
    /// `x = 1 + |V| / V_f` (one division where the speed changes, not two in a row).
    #[inline]
    pub fn gain_at<T: Real>(&self, vehicle_speed: T) -> T {
        let x = vehicle_speed.abs() * self.inverse_reference_speed + 1.0;
        x * self.gain / (x + self.boost)
    }

    /// The active return's schedule `s(V) = min(1, |V| / V_f)` (section 5's for the assist).
    #[inline]
    pub fn schedule<T: Real>(&self, vehicle_speed: T) -> T {
        (vehicle_speed.abs() * self.inverse_reference_speed).at_most(1.0)
    }

    /// The end stop's torque at `theta`, `omega` beyond the full-lock angle `theta_fl` (zero
    /// inside it): continuous at the onset at any speed, odd.
    #[inline]
    pub fn end_stop<T: Real>(&self, steering_wheel_angle: T, steering_wheel_speed: T, full_lock_angle: T) -> T {
        let penetration = steering_wheel_angle.abs() - full_lock_angle;
        if self.end_stop.stiffness == 0.0 || penetration.no_more_than(T::from(0.0)) {
            return T::from(0.0);
        }
        // Along the penetration: the contact's restoring force on it, turned back to theta.
        let side = steering_wheel_angle.signum();
        self.end_stop.force(penetration, steering_wheel_speed * side) * side
    }

    /// The end stop's stored energy, `k_s p^2 / 2` beyond full lock, J.
    #[inline]
    pub fn end_stop_energy<T: Real>(&self, steering_wheel_angle: T, full_lock_angle: T) -> T {
        let penetration = (steering_wheel_angle.abs() - full_lock_angle).at_least(0.0);
        penetration * penetration * (0.5 * self.end_stop.stiffness)
    }

    /// The law's factors at vehicle speed `V`: the scheduled gain and the active return's
    /// schedule, for [`Self::torque_at`] (the stepping takes them once where the speed holds).
    #[inline]
    pub fn at_speed<T: Real>(&self, vehicle_speed: T) -> FeelAtSpeed<T> {
        FeelAtSpeed { gain: self.gain_at(vehicle_speed), schedule: self.schedule(vehicle_speed) }
    }

    /// The feel torque on the steering wheel and its parts.
    #[inline]
    pub fn torque<T: Real>(&self, i: &FeelInputs<T>) -> FeelTorque<T> {
        self.torque_at(i, &self.at_speed(i.vehicle_speed))
    }

    /// [`Self::torque`] with the law's factors at the speed, `at` (its inputs' vehicle speed
    /// unread).
    #[inline]
    pub fn torque_at<T: Real>(&self, i: &FeelInputs<T>, at: &FeelAtSpeed<T>) -> FeelTorque<T> {
        let (theta, omega) = (i.steering_wheel_angle, i.steering_wheel_speed);
        let rack = -(at.gain * i.rack_force * i.gear);
        let damping = -(omega * self.damping);
        let friction = -self.friction.force(i.friction_deflection, omega);
        let centring = -(theta * self.stiffness);
        let active_return = -(at.schedule * theta * self.active_return);
        let end_stop = self.end_stop(theta, omega, i.full_lock_angle);
        let sum = rack + damping + friction + centring + active_return + end_stop;
        // Off (the default), the sum is what it was bit for bit (no -0 + 0, no NaN * 0).
        let (twist_damping, total) = if self.twist_damping == 0.0 {
            (T::from(0.0), sum)
        } else {
            let twist = i.twist_rate * self.twist_damping;
            (twist, sum + twist)
        };
        FeelTorque { rack, damping, friction, centring, active_return, end_stop, twist_damping, total }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::linkage::TieRodLinkage;
    use crate::model::scalar::dual;
    use crate::model::steer_by_wire::{rack_command, RatioLaw, RatioLawParameters};

    const INERTIA: f64 = 0.29;

    fn feel() -> FeelLaw {
        FeelLaw::new(&FeelParameters::DEFAULT, INERTIA).unwrap()
    }

    fn linkage() -> TieRodLinkage {
        TieRodLinkage::new(1.40, 0.72, 0.14, 0.14, 0.305, 0.075).unwrap()
    }

    fn law(n: f64) -> RatioLaw {
        RatioLaw::new(&RatioLawParameters { law: n, ..RatioLawParameters::DEFAULT }, None).unwrap()
    }

    /// The rack position of mean wheel angle `target` by plain bisection on the forward
    /// kinematics: the truth the feel's gear is checked against.
    fn bisect(l: &TieRodLinkage, target: f64) -> f64 {
        let (mut low, mut high) = (-l.travel(), l.travel());
        for _ in 0..200 {
            let mid = 0.5 * (low + high);
            if l.kinematics(mid).mean_angle() < target {
                low = mid;
            } else {
                high = mid;
            }
        }
        0.5 * (low + high)
    }

    fn inputs(l: &RatioLaw, linkage: &TieRodLinkage, theta: f64, v: f64, force: f64) -> FeelInputs {
        let command = rack_command(l, linkage, theta, v);
        FeelInputs {
            steering_wheel_angle: theta,
            vehicle_speed: v,
            rack_force: force,
            gear: command.gear,
            full_lock_angle: l.full_lock_steering_wheel_angle(v, linkage.mean_angle_range().1),
            ..Default::default()
        }
    }

    #[test]
    fn the_gain_is_the_driver_s_share_of_a_column_eps() {
        let f = feel();
        // 1 / (1 + G(V)), G(V) = 3 / (1 + V / 15).
        assert_eq!(f.gain_at(0.0), 0.25);
        assert!((f.gain_at(15.0) - 1.0 / 2.5).abs() < 1e-15);
        assert!((f.gain_at(-27.78) - 1.0 / (1.0 + 3.0 / (1.0 + 27.78 / 15.0))).abs() < 1e-15);
        assert!(f.gain_at(1e9) > 0.999_999);
        let constant = FeelLaw::new(&FeelParameters { boost: 0.0, gain: 0.7, ..FeelParameters::DEFAULT }, INERTIA).unwrap();
        assert_eq!((constant.gain_at(0.0), constant.gain_at(40.0)), (0.7, 0.7));
    }

    #[test]
    fn a_static_rack_load_is_felt_as_the_law_s_gear_says() {
        let linkage = linkage();
        let f = FeelLaw::new(&FeelParameters { stiffness: 0.0, friction: 0.0, ..FeelParameters::DEFAULT }, INERTIA).unwrap();
        for (n, v) in [(0.0, 20.0), (1.0, 0.0), (1.0, 12.0), (2.0, 15.0), (2.0, 33.0)] {
            let l = law(n);
            for theta in [-3.0, -0.8, 0.0, 0.1, 1.5, 4.0] {
                let force = 2500.0;
                let torque = f.torque(&inputs(&l, &linkage, theta, v, force));
                // The truth: the commanded rack position by bisection on the forward kinematics,
                // and its slope in theta by the chain rule on paper, (1 / i(V)) / delta_m'(s),
                // with i(V) the law's ratio; and by a difference of bisections.
                let ratio = l.ratio_at(0.0, v);
                let s = bisect(&linkage, theta / ratio);
                let gear = 1.0 / (ratio * linkage.kinematics(s).ratio());
                let h = 1e-5;
                let difference = (bisect(&linkage, (theta + h) / ratio) - bisect(&linkage, (theta - h) / ratio)) / (2.0 * h);
                assert!((gear - difference).abs() < 1e-7 * gear, "law {n}: {gear} vs {difference}");
                let held = f.gain_at(v) * force * gear;
                // The driver holds the wheel still against the feel: T_d = -T_feel.
                assert!((-torque.total - held).abs() < 1e-12 * held, "law {n}, {theta} rad, {v} m/s: {} vs {held}", -torque.total);
                assert_eq!(torque.total, torque.rack);
            }
        }
        // With centring: the driver holds the rack's part and k_f theta.
        let centred = feel().torque(&inputs(&law(0.0), &linkage, 1.2, 20.0, 0.0));
        assert!((centred.total + 1.0 * 1.2).abs() < 1e-15);
    }

    #[test]
    fn the_end_stop_begins_at_the_law_s_full_lock_angle() {
        let linkage = linkage();
        let f = feel();
        for (n, v) in [(0.0, 0.0), (1.0, 0.0), (1.0, 30.0), (2.0, 40.0)] {
            let l = law(n);
            let full_lock = l.full_lock_steering_wheel_angle(v, linkage.mean_angle_range().1);
            // Full lock: where the rack command reaches the travel.
            assert!((rack_command(&l, &linkage, full_lock * (1.0 - 1e-12), v).rack_position - linkage.travel()).abs() < 1e-12);
            assert!(rack_command(&l, &linkage, full_lock * (1.0 - 1e-6), v).rack_position < linkage.travel());
            for speed in [-5.0, 0.0, 5.0] {
                let at = |theta: f64| f.end_stop(theta, speed, full_lock);
                assert_eq!(at(full_lock * (1.0 - 1e-9)), 0.0, "inside full lock");
                assert_eq!(at(-full_lock * (1.0 - 1e-9)), 0.0);
                assert!(at(full_lock + 1e-9).abs() < 1e-5, "continuous at the onset at {speed} rad/s: {}", at(full_lock + 1e-9));
                // Beyond the ramp: the spring and the full damping, pushing back.
                let p = 0.05;
                let expected = -300.0 * p - 2.0 * 0.5 * (300.0 * INERTIA).sqrt() * speed;
                assert!((at(full_lock + p) - expected).abs() < 1e-12, "{} vs {expected}", at(full_lock + p));
                assert!((at(-full_lock - p) - (300.0 * p - 2.0 * 0.5 * (300.0 * INERTIA).sqrt() * speed)).abs() < 1e-12);
            }
            // Beyond full lock the rack's part is gone (the rack is held at its travel).
            let beyond = f.torque(&inputs(&l, &linkage, full_lock + 0.1, v, 3000.0));
            assert_eq!(beyond.rack, 0.0);
            assert!((beyond.end_stop + 300.0 * 0.1).abs() < 1e-9);
        }
    }

    /// The steering wheel driven through three cycles of `amplitude` (rad) at 0.7 Hz past a
    /// full lock of 5 rad with the feel `f`: the work its dissipative parts and the stop take,
    /// checked at every step never to fall below what their springs store (the friction's
    /// bristle, the stop), and returned with the least slack seen.
    fn cycle(f: &FeelLaw, amplitude: f64) -> (f64, f64) {
        let full_lock = 5.0;
        let w = 2.0 * std::f64::consts::PI * 0.7;
        let n = 200_000;
        let dt = 3.0 / 0.7 / n as f64;
        let (mut z, mut taken, mut slack) = (0.0, 0.0, f64::INFINITY);
        let theta_at = |t: f64| amplitude * (w * t).sin();
        let omega_at = |t: f64| amplitude * w * (w * t).cos();
        let power = |t: f64, z: f64| {
            let at = FeelInputs { steering_wheel_angle: theta_at(t), steering_wheel_speed: omega_at(t), full_lock_angle: full_lock, friction_deflection: z, ..Default::default() };
            let torque = f.torque(&at);
            // The power the wheel's motion puts into the dissipative parts and the stop.
            -(torque.damping + torque.friction + torque.end_stop) * omega_at(t)
        };
        let stored = |t: f64, z: f64| f.friction().energy(z) + f.end_stop_energy(theta_at(t), full_lock);
        for k in 0..n {
            let (t0, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
            let z1 = f.friction().deflect(z, theta_at(t1) - theta_at(t0));
            taken += 0.5 * (power(t0, z) + power(t1, z1)) * dt;
            z = z1;
            slack = slack.min(taken - stored(t1, z));
            assert!(taken >= stored(t1, z) - 1e-6, "at {t1} s the feel gave out {} J", stored(t1, z) - taken);
        }
        (taken, slack)
    }

    #[test]
    fn damping_friction_and_the_stop_never_put_energy_in() {
        let none = FeelParameters { damping: 0.0, friction: 0.0, stiffness: 0.0, end_stop_stiffness: 0.0, ..FeelParameters::DEFAULT };
        let only = |p: FeelParameters| FeelLaw::new(&p, INERTIA).unwrap();
        let amplitude = 5.3;
        let w = 2.0 * std::f64::consts::PI * 0.7;
        // Friction alone: it takes its sliding torque times the path, 4 A T_fr a cycle, less
        // the bristle's travel.
        let (taken, slack) = cycle(&only(FeelParameters { friction: 0.5, ..none }), amplitude);
        assert!((taken - 3.0 * 4.0 * amplitude * 0.5).abs() < 0.01 * taken, "friction took {taken} J");
        assert!(slack >= -1e-9, "{slack}");
        // Damping alone: c omega^2 over three cycles, 3 pi c A^2 w.
        let (taken, _) = cycle(&only(FeelParameters { damping: 0.1, ..none }), amplitude);
        let exact = 3.0 * std::f64::consts::PI * 0.1 * amplitude * amplitude * w;
        assert!((taken - exact).abs() < 1e-6 * exact, "damping took {taken} J, {exact} J");
        // The stop alone: its spring gives back what it stored, its damping takes some.
        let (taken, slack) = cycle(&only(FeelParameters { end_stop_stiffness: 300.0, ..none }), amplitude);
        assert!(taken > 0.0 && slack >= -1e-6, "the stop took {taken} J (slack {slack})");
        // All together.
        let (taken, _) = cycle(&feel(), amplitude);
        assert!(taken > exact, "{taken}");
    }

    #[test]
    fn the_feel_is_odd() {
        let linkage = linkage();
        let f = feel();
        for n in [0.0, 1.0, 2.0] {
            let l = law(n);
            for (theta, omega, force, z) in [(0.4, 1.0, 1500.0, 1e-4), (3.0, -2.0, -800.0, -2e-4), (6.5, 0.5, 300.0, 2.4e-4)] {
                let a = inputs(&l, &linkage, theta, 10.0, force);
                let a = FeelInputs { steering_wheel_speed: omega, friction_deflection: z, ..a };
                let b = inputs(&l, &linkage, -theta, 10.0, -force);
                let b = FeelInputs { steering_wheel_speed: -omega, friction_deflection: -z, ..b };
                let (ta, tb) = (f.torque(&a), f.torque(&b));
                assert!((ta.total + tb.total).abs() < 1e-12 * ta.total.abs().max(1.0), "law {n}, {theta}: {} vs {}", ta.total, tb.total);
                assert_eq!(ta.end_stop, -tb.end_stop);
            }
        }
    }

    #[test]
    fn dual_numbers_carry_the_feel_s_derivative_in_the_angle() {
        // d T / d theta through the gear (law and linkage inverse), the centring and the stop,
        // against a central difference.
        let linkage = linkage();
        let f = FeelLaw::new(&FeelParameters { friction: 0.0, ..FeelParameters::DEFAULT }, INERTIA).unwrap();
        let l = law(1.0);
        let full_lock = l.full_lock_steering_wheel_angle(3.0, linkage.mean_angle_range().1);
        let at = |theta: crate::model::scalar::Dual64| {
            let c = rack_command(&l, &linkage, theta, dual(3.0, 0.0));
            f.torque(&FeelInputs {
                steering_wheel_angle: theta,
                steering_wheel_speed: dual(0.3, 0.0),
                vehicle_speed: dual(3.0, 0.0),
                rack_force: dual(4000.0, 0.0),
                gear: c.gear,
                full_lock_angle: dual(full_lock, 0.0),
                friction_deflection: dual(0.0, 0.0),
                twist_rate: dual(0.0, 0.0),
            })
            .total
        };
        for theta in [0.5, 2.0, 5.0, full_lock + 0.2] {
            let h = 1e-6;
            let difference = (at(dual(theta + h, 0.0)).re - at(dual(theta - h, 0.0)).re) / (2.0 * h);
            let exact = at(dual(theta, 1.0)).eps;
            assert!((exact - difference).abs() < 1e-6 * difference.abs().max(1.0), "{theta}: {exact} vs {difference}");
        }
    }

    #[test]
    fn the_active_return_is_scheduled_with_the_speed() {
        // The closed form -min(1, |V| / V_f) k_r theta: off at standstill, full from V_f.
        let p = FeelParameters { active_return: 2.5, friction: 0.0, stiffness: 0.0, damping: 0.0, reference_speed: 2.5, ..FeelParameters::DEFAULT };
        let f = FeelLaw::new(&p, INERTIA).unwrap();
        for (v, s) in [(0.0, 0.0), (1.0, 0.4), (-2.0, 0.8), (2.5, 1.0), (30.0, 1.0), (-30.0, 1.0)] {
            assert_eq!(f.schedule(v), s);
            for theta in [-1.5, 0.0, 0.3, 6.0] {
                let t = f.torque(&FeelInputs { steering_wheel_angle: theta, vehicle_speed: v, full_lock_angle: 10.0, ..Default::default() });
                assert!((t.active_return + s * 2.5 * theta).abs() < 1e-14, "{v} m/s, {theta} rad: {}", t.active_return);
                assert_eq!(t.total, t.active_return);
            }
        }
        // At standstill it does not load parking; a constant centring of the same stiffness would.
        let parked = f.torque(&FeelInputs { steering_wheel_angle: 6.0, steering_wheel_speed: 1.57, full_lock_angle: 10.0, ..Default::default() });
        assert_eq!((parked.active_return, parked.total), (0.0, 0.0));
        let e = FeelLaw::new(&FeelParameters { active_return: -1.0, ..FeelParameters::DEFAULT }, INERTIA).unwrap_err();
        assert_eq!(e.variable, "sbw.feelActiveReturn");
        assert!(e.message.starts_with("sbw.feelActiveReturn"));
    }

    #[test]
    fn the_twist_damping_acts_on_the_twist_rate_alone() {
        // A pure twist rate (column and wheel otherwise at rest, nothing else in the law):
        // exactly c_tw (omega_sw - omega_c), at the column, for either sign.
        let none = FeelParameters { damping: 0.0, friction: 0.0, stiffness: 0.0, end_stop_stiffness: 0.0, ..FeelParameters::DEFAULT };
        let c = 0.3;
        let f = FeelLaw::new(&FeelParameters { twist_damping: c, ..none }, INERTIA).unwrap();
        for (omega_sw, omega_c) in [(1.0, 0.0), (-2.5, 0.0), (0.0, 0.7), (1.25, -0.5)] {
            let t = f.torque(&FeelInputs { steering_wheel_speed: omega_c, twist_rate: omega_sw - omega_c, full_lock_angle: 10.0, ..Default::default() });
            assert_eq!(t.twist_damping, c * (omega_sw - omega_c), "{omega_sw}, {omega_c}");
            assert_eq!(t.total, t.twist_damping, "no other term: {t:?}");
        }
        // A common rotation (no twist) leaves it out: the law's torque is the feel damping's
        // alone, the same as without the twist damping, bit for bit.
        let without = FeelParameters { friction: 0.0, ..FeelParameters::DEFAULT };
        let with = FeelLaw::new(&FeelParameters { twist_damping: c, ..without }, INERTIA).unwrap();
        let without = FeelLaw::new(&without, INERTIA).unwrap();
        for omega in [-3.0, 0.4, 2.0] {
            let at = FeelInputs { steering_wheel_angle: 0.2, steering_wheel_speed: omega, twist_rate: 0.0, full_lock_angle: 10.0, ..Default::default() };
            let (a, b) = (with.torque(&at), without.torque(&at));
            assert_eq!(a.twist_damping, 0.0);
            assert_eq!(a.total.to_bits(), b.total.to_bits(), "{omega} rad/s");
            assert_eq!(a.damping, -0.1 * omega);
        }
        // Off (the default) it adds nothing, not even a signed zero or a NaN's: the total is the
        // sum of the other parts as before.
        let off = feel();
        for twist_rate in [-1.0, f64::NAN] {
            let t = off.torque(&FeelInputs { steering_wheel_angle: -0.0, twist_rate, full_lock_angle: 10.0, ..Default::default() });
            assert_eq!(t.twist_damping.to_bits(), 0.0f64.to_bits());
            let sum = t.rack + t.damping + t.friction + t.centring + t.active_return + t.end_stop;
            assert_eq!(t.total.to_bits(), sum.to_bits());
        }
        // Dual numbers carry it: d T / d (omega_sw - omega_c) = c_tw.
        let zero = dual(0.0, 0.0);
        let d = f.torque(&FeelInputs {
            steering_wheel_angle: zero,
            steering_wheel_speed: zero,
            vehicle_speed: zero,
            rack_force: zero,
            gear: zero,
            full_lock_angle: dual(10.0, 0.0),
            friction_deflection: zero,
            twist_rate: dual(0.5, 1.0),
        });
        assert_eq!((d.total.re, d.total.eps), (c * 0.5, c));
        let e = FeelLaw::new(&FeelParameters { twist_damping: -0.2, ..FeelParameters::DEFAULT }, INERTIA).unwrap_err();
        assert_eq!(e.variable, "sbw.feelTwistDamping");
        assert!(e.message.starts_with("sbw.feelTwistDamping"), "{}", e.message);
    }

    #[test]
    fn refusals_name_the_variable() {
        let p = FeelParameters::DEFAULT;
        for (parameters, variable) in [
            (FeelParameters { gain: -1.0, ..p }, "sbw.feelGain"),
            (FeelParameters { damping: f64::NAN, ..p }, "sbw.feelDamping"),
            (FeelParameters { friction: -0.1, ..p }, "sbw.feelFriction"),
            (FeelParameters { end_stop_stiffness: -5.0, ..p }, "sbw.endStopStiffness"),
            (FeelParameters { reference_speed: 0.0, ..p }, "sbw.feelReferenceSpeed"),
            (FeelParameters { friction_stiffness: 0.0, ..p }, "sbw.feelFrictionStiffness"),
            (FeelParameters { twist_damping: -0.1, ..p }, "sbw.feelTwistDamping"),
            (FeelParameters { twist_damping: f64::INFINITY, ..p }, "sbw.feelTwistDamping"),
        ] {
            let e = FeelLaw::new(&parameters, INERTIA).unwrap_err();
            assert_eq!(e.variable, variable, "{e}");
            assert!(e.message.starts_with(variable));
        }
        let no_stop = FeelLaw::new(&FeelParameters { end_stop_stiffness: 0.0, ..p }, INERTIA).unwrap();
        assert_eq!(no_stop.end_stop(9.0, 1.0, 5.0), 0.0);
    }
}
