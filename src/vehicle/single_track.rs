//! The 2-DOF single-track car (DESIGN.md sections 4 and 10): lateral velocity and yaw rate
//! at a constant forward speed, linear tyres, each front wheel with its own steer angle.
//!
//! ISO 8855 axes (x forward, y left, z up): a positive wheel angle, lateral velocity, yaw
//! rate and lateral acceleration all mean *to the left*. Equations, with `V` the forward
//! speed, `a`, `b` the distances from the centre of gravity to the axles:
//!
//! ```text
//! F_y,i = (C_f / 2) (delta_i - (v_y + a r) / V)     front tyre i = left, right
//! F_yr  = C_r (-(v_y - b r) / V)                     rear axle
//! m (v_y_dot + V r) = F_yf + F_yr                    lateral balance, F_yf = F_y,L + F_y,R
//! I_z r_dot         = a F_yf - b F_yr                yaw balance
//! a_y   = v_y_dot + V r = (F_yf + F_yr) / m          lateral acceleration
//! M_i   = -F_y,i (t_p + t_m)                         kingpin moment of front wheel i
//! ```
//!
//! The front stiffness is split half per wheel, so the motion depends on the two wheel
//! angles only through their mean `delta_m`, `F_yf = C_f (delta_m - (v_y + a r) / V)`,
//! while each kingpin moment sees its own wheel. The system is linear,
//! `x_dot = A x + B delta_m` with `x = (v_y, r)` ([`SingleTrack::state_space`]), and its
//! steady state is the textbook one ([`SingleTrack::steady_state`]).
//!
//! Two low-speed steering moments join the kingpin moments, as in the harness's car
//! (harness/README.md, "The car at low speed"): the weight's aligning moment from kingpin
//! inclination and caster ([`WeightMoment`], a function of each wheel's angle) and the tyre's
//! bore torque ([`BorePatch`], the moment of each front patch's deflection `z_i`, the car's
//! state beside `(v_y, r)` that [`Patches`] holds):
//!
//! ```text
//! M_i = -F_y,i (t_p + t_m) + M_weight,i(delta_i) - k_b z_i        i = left, right
//! F_z = m g b / (2 L)                                             static load of a front wheel
//! ```
//!
//! Both are off in the default car (kingpin inclination and caster angle 0, bore friction 0),
//! and then the moments are the tyres' alone, operation for operation. At standstill
//! (`V = 0`) the car stands still: no slip, no tyre force, `v_y = r = 0`, and only those two
//! moments act.

use nalgebra::{Matrix2, Vector2};

use super::bore_patch::BorePatch;
use super::parameters::{ParameterId, Parameters};
use super::weight_moment::WeightMoment;

/// Standard gravity `g`, m/s2 (the harness's `units.GRAVITY`).
pub const GRAVITY: f64 = 9.80665;

/// The car's motion in its body frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// Lateral velocity `v_y` of the centre of gravity, m/s, positive to the left.
    pub lateral_velocity: f64,
    /// Yaw rate `r`, rad/s, positive turning left.
    pub yaw_rate: f64,
}

impl State {
    /// Straight running: no lateral velocity, no yaw.
    pub const REST: State = State { lateral_velocity: 0.0, yaw_rate: 0.0 };

    pub fn vector(&self) -> Vector2<f64> {
        Vector2::new(self.lateral_velocity, self.yaw_rate)
    }

    pub fn from_vector(x: Vector2<f64>) -> State {
        State { lateral_velocity: x[0], yaw_rate: x[1] }
    }

    pub fn is_finite(&self) -> bool {
        self.lateral_velocity.is_finite() && self.yaw_rate.is_finite()
    }
}

/// The front wheels' steer angles, rad, positive steering left.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelAngles {
    pub left: f64,
    pub right: f64,
}

impl WheelAngles {
    /// The mean wheel angle `delta_m`, the only way the angles move the car.
    pub fn mean(&self) -> f64 {
        0.5 * (self.left + self.right)
    }
}

/// The two front patches' state: their deflections, and the wheel angles they belong to (the
/// angles the patches were last carried to; a host that sets the wheel angles moves the
/// wheels away from them, and the patches follow at once).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Patches {
    /// Deflection `z_L` of the left front tyre's patch, rad.
    pub left: f64,
    /// Deflection `z_R` of the right front tyre's patch, rad.
    pub right: f64,
    /// The wheel angles the deflections belong to, rad.
    pub wheels: WheelAngles,
}

impl Patches {
    /// Untwisted patches under wheels at `wheels`.
    pub fn untwisted(wheels: WheelAngles) -> Patches {
        Patches { left: 0.0, right: 0.0, wheels }
    }

    /// The patches after each wheel moves on a straight line from where they have it to
    /// `wheels` while the car rolls `rolled` (m): each by the exact map of `patch`, and
    /// untouched without one (no bore torque).
    #[inline]
    pub fn carried(&self, patch: Option<&BorePatch>, wheels: WheelAngles, rolled: f64) -> Patches {
        match patch {
            None => Patches { wheels, ..*self },
            Some(p) => Patches {
                left: p.deflect(self.left, wheels.left - self.wheels.left, rolled),
                right: p.deflect(self.right, wheels.right - self.wheels.right, rolled),
                wheels,
            },
        }
    }

    pub fn is_finite(&self) -> bool {
        self.left.is_finite() && self.right.is_finite()
    }
}

/// Lateral tyre forces, N, positive to the left.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreForces {
    pub left: f64,
    pub right: f64,
    pub rear: f64,
}

/// What the car reports at an instant, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// Moment about the left kingpin, N.m, positive when it steers the wheel left: the tyre's,
    /// the weight's and the bore patch's.
    pub moment_left: f64,
    /// Moment about the right kingpin, N.m.
    pub moment_right: f64,
    /// The weight's aligning moment about the left and right kingpins, N.m (0 when off).
    pub weight_moment_left: f64,
    pub weight_moment_right: f64,
    /// The bore patches' moments about the left and right kingpins, `-k_b z_i`, N.m (0 when off).
    pub bore_moment_left: f64,
    pub bore_moment_right: f64,
    /// The bore patches' deflections `z_L`, `z_R`, rad.
    pub bore_deflection_left: f64,
    pub bore_deflection_right: f64,
    /// Forward speed `V`, m/s.
    pub speed: f64,
    /// Lateral acceleration `a_y`, m/s2.
    pub lateral_acceleration: f64,
    /// Yaw rate `r`, rad/s.
    pub yaw_rate: f64,
    /// Sideslip angle `beta = atan2(v_y, V)` of the centre of gravity, rad.
    pub sideslip_angle: f64,
    /// Lateral velocity `v_y`, m/s.
    pub lateral_velocity: f64,
}

/// A single-track car whose parameters obey their rules and whose equations are finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingleTrack {
    parameters: Parameters,
    /// The weight's aligning moment, None when the kingpin axis is upright.
    weight: Option<WeightMoment>,
    /// A front tyre's bore patch, None when the bore friction is 0.
    patch: Option<BorePatch>,
}

impl Default for SingleTrack {
    fn default() -> Self {
        SingleTrack::new(Parameters::DEFAULT).expect("the harness car is a car")
    }
}

impl SingleTrack {
    /// The car of `parameters`, or why it is refused: the rule a parameter breaks (naming
    /// it and its value), or coefficients of the equations that overflow (values far outside
    /// any physical range).
    pub fn new(parameters: Parameters) -> Result<SingleTrack, String> {
        for id in ParameterId::ALL {
            let value = parameters.get(id);
            if let Some(why) = id.refusal(value) {
                return Err(format!("{} = {value} is refused: {why}", id.name()));
            }
        }
        let mut car = SingleTrack { parameters, weight: None, patch: None };
        let p = &parameters;
        let load = car.front_wheel_load();
        if p.kingpin_inclination != 0.0 || p.caster_angle != 0.0 {
            car.weight = Some(WeightMoment::new(p.kingpin_inclination, p.caster_angle, p.scrub_radius, p.caster_trail, p.wheel_radius, load));
        }
        if p.bore_friction != 0.0 {
            car.patch = Some(BorePatch::new(p.bore_friction, load, p.contact_patch_radius, p.bore_stiffness, p.bore_relaxation_length));
        }
        let lateral_finite = car.is_at_standstill() || {
            let (a, b) = car.state_space();
            a.iter().chain(b.iter()).all(|x| x.is_finite())
        };
        let moment_per_slip = 0.5 * parameters.front_cornering_stiffness * car.trail();
        if !(lateral_finite
            && moment_per_slip.is_finite()
            && car.weight.map_or(true, |w| w.is_finite())
            && car.patch.map_or(true, |patch| patch.is_usable()))
        {
            return Err("the car's equations overflow with these parameters (a value far outside any physical range)".into());
        }
        Ok(car)
    }

    /// Why the car cannot be in state `x`, if it cannot: at standstill it is at rest.
    pub fn refusal_of_state(&self, x: &State) -> Option<String> {
        (self.is_at_standstill() && *x != State::REST).then(|| {
            format!(
                "at standstill the car is at rest, and it moves (lateral velocity {} m/s, yaw rate {} rad/s)",
                x.lateral_velocity, x.yaw_rate
            )
        })
    }

    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    /// Wheelbase `L = a + b`, m.
    pub fn wheelbase(&self) -> f64 {
        self.parameters.front_axle_distance + self.parameters.rear_axle_distance
    }

    /// Total trail `t_p + t_m`, the lever of a front tyre's force about its kingpin, m.
    pub fn trail(&self) -> f64 {
        self.parameters.pneumatic_trail + self.parameters.caster_trail
    }

    /// True at forward speed 0: the car stands still.
    #[inline]
    pub fn is_at_standstill(&self) -> bool {
        self.parameters.forward_speed == 0.0
    }

    /// Static vertical load on each front wheel, `F_z = m g b / (2 L)`, N.
    pub fn front_wheel_load(&self) -> f64 {
        let p = &self.parameters;
        p.mass * GRAVITY * p.rear_axle_distance / (2.0 * self.wheelbase())
    }

    /// The weight's aligning moment, or None when the kingpin axis is upright (kingpin
    /// inclination and caster angle 0).
    pub fn weight_moment(&self) -> Option<&WeightMoment> {
        self.weight.as_ref()
    }

    /// A front tyre's bore patch, or None when the bore friction is 0.
    #[inline]
    pub fn bore_patch(&self) -> Option<&BorePatch> {
        self.patch.as_ref()
    }

    /// True when the weight's moment or the bore torque is on.
    pub fn has_low_speed_moments(&self) -> bool {
        self.weight.is_some() || self.patch.is_some()
    }

    /// The linear tyres (module equations): front forces from each wheel's own slip, the
    /// rear axle's from its kinematic slip; none at standstill.
    pub fn tyre_forces(&self, x: &State, wheels: WheelAngles) -> TyreForces {
        let p = &self.parameters;
        let v = p.forward_speed;
        if self.is_at_standstill() {
            return TyreForces { left: 0.0, right: 0.0, rear: 0.0 };
        }
        let front_slip = (x.lateral_velocity + p.front_axle_distance * x.yaw_rate) / v;
        let half = 0.5 * p.front_cornering_stiffness;
        TyreForces {
            left: half * (wheels.left - front_slip),
            right: half * (wheels.right - front_slip),
            rear: -p.rear_cornering_stiffness * (x.lateral_velocity - p.rear_axle_distance * x.yaw_rate) / v,
        }
    }

    /// `(v_y_dot, r_dot)` from the lateral and yaw balances.
    pub fn derivative(&self, x: &State, wheels: WheelAngles) -> State {
        let p = &self.parameters;
        let f = self.tyre_forces(x, wheels);
        let front = f.left + f.right;
        State {
            lateral_velocity: (front + f.rear) / p.mass - p.forward_speed * x.yaw_rate,
            yaw_rate: (p.front_axle_distance * front - p.rear_axle_distance * f.rear) / p.yaw_inertia,
        }
    }

    /// The outputs at state `x` with the wheels at `wheels` and the bore patches at `patches`
    /// (already carried to `wheels`). The kingpin moments sum the tyre's, the weight's and
    /// the patch's in that order, as the harness's master does; with both low-speed moments
    /// off they are the tyre's alone.
    pub fn outputs(&self, x: &State, wheels: WheelAngles, patches: &Patches) -> Outputs {
        let p = &self.parameters;
        let f = self.tyre_forces(x, wheels);
        let trail = self.trail();
        let (mut moment_left, mut moment_right) = (-f.left * trail, -f.right * trail);
        let (weight_left, weight_right) = self.weight.map_or((0.0, 0.0), |w| w.moments(wheels.left, wheels.right));
        let (bore_left, bore_right) = self.patch.map_or((0.0, 0.0), |b| (b.moment(patches.left), b.moment(patches.right)));
        if self.has_low_speed_moments() {
            moment_left = moment_left + weight_left + bore_left;
            moment_right = moment_right + weight_right + bore_right;
        }
        Outputs {
            moment_left,
            moment_right,
            weight_moment_left: weight_left,
            weight_moment_right: weight_right,
            bore_moment_left: bore_left,
            bore_moment_right: bore_right,
            bore_deflection_left: patches.left,
            bore_deflection_right: patches.right,
            speed: p.forward_speed,
            lateral_acceleration: (f.left + f.right + f.rear) / p.mass,
            yaw_rate: x.yaw_rate,
            sideslip_angle: x.lateral_velocity.atan2(p.forward_speed),
            lateral_velocity: x.lateral_velocity,
        }
    }

    /// `A` and `B` of `x_dot = A x + B delta_m`, `x = (v_y, r)`: the balances with the tyre
    /// forces written out (V > 0: at standstill there are no lateral dynamics, and
    /// [`super::Discretisation`] holds the car at rest).
    pub fn state_space(&self) -> (Matrix2<f64>, Vector2<f64>) {
        let p = &self.parameters;
        let (m, iz, v) = (p.mass, p.yaw_inertia, p.forward_speed);
        let (a, b) = (p.front_axle_distance, p.rear_axle_distance);
        let (cf, cr) = (p.front_cornering_stiffness, p.rear_cornering_stiffness);
        let state = Matrix2::new(
            -(cf + cr) / (m * v),
            -(a * cf - b * cr) / (m * v) - v,
            -(a * cf - b * cr) / (iz * v),
            -(a * a * cf + b * b * cr) / (iz * v),
        );
        (state, Vector2::new(cf / m, a * cf / iz))
    }

    /// Understeer gradient `K_us = (m / L) (b / C_f - a / C_r)`, rad/(m/s2).
    pub fn understeer_gradient(&self) -> f64 {
        let p = &self.parameters;
        p.mass / self.wheelbase()
            * (p.rear_axle_distance / p.front_cornering_stiffness - p.front_axle_distance / p.rear_cornering_stiffness)
    }

    /// The steady state at a held mean wheel angle `delta_m` (rad), in closed form: lateral
    /// acceleration `a_y = delta_m / (L / V^2 + K_us)`, yaw rate `r = a_y / V`, and the
    /// lateral velocity that makes the rear axle carry its share `F_yr = m a_y a / L`.
    /// (Above the critical speed of an oversteering car it exists but is unstable; V > 0.)
    pub fn steady_state(&self, mean_wheel_angle: f64) -> State {
        let p = &self.parameters;
        let (v, l) = (p.forward_speed, self.wheelbase());
        let lateral_acceleration = mean_wheel_angle / (l / (v * v) + self.understeer_gradient());
        let yaw_rate = lateral_acceleration / v;
        let rear_force = p.mass * lateral_acceleration * p.front_axle_distance / l;
        State { lateral_velocity: p.rear_axle_distance * yaw_rate - rear_force * v / p.rear_cornering_stiffness, yaw_rate }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn car() -> SingleTrack {
        SingleTrack::new(Parameters::DEFAULT).unwrap()
    }

    fn relative(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// The outputs with the bore patches untwisted under the wheels.
    fn outputs(car: &SingleTrack, x: &State, wheels: WheelAngles) -> Outputs {
        car.outputs(x, wheels, &Patches::untwisted(wheels))
    }

    /// The harness's `LOW_SPEED_CAR` at `speed` (m/s).
    fn low_speed(speed: f64) -> SingleTrack {
        SingleTrack::new(Parameters { forward_speed: speed, ..Parameters::DEFAULT.with_low_speed_moments() }).unwrap()
    }

    #[test]
    fn the_steady_state_is_the_textbook_one() {
        for speed in [5.0, 100.0 / 3.6, 60.0] {
            let car = SingleTrack::new(Parameters { forward_speed: speed, ..Parameters::DEFAULT }).unwrap();
            let delta = 0.02;
            let x = car.steady_state(delta);
            // Nothing changes there: both balances hold to rounding.
            let dx = car.derivative(&x, WheelAngles { left: delta, right: delta });
            assert!(dx.lateral_velocity.abs() < 1e-13 && dx.yaw_rate.abs() < 1e-13, "{dx:?} at {speed} m/s");
            // The linear system's own steady state, -A^-1 B delta_m, is the closed form.
            let (a, b) = car.state_space();
            let solved = -(a.try_inverse().unwrap() * b * delta);
            assert!(relative(solved[0], x.lateral_velocity) < 1e-12 && relative(solved[1], x.yaw_rate) < 1e-12);
            let out = outputs(&car, &x, WheelAngles { left: delta + 0.003, right: delta - 0.003 });
            let l = car.wheelbase();
            let textbook = delta / (l / (speed * speed) + car.understeer_gradient());
            assert!(relative(out.lateral_acceleration, textbook) < 1e-12, "{} against {textbook}", out.lateral_acceleration);
            assert!(relative(out.yaw_rate, textbook / speed) < 1e-12);
        }
        // The harness car understeers: K_us = (1920.25 / 2.72) (1.52 / 1e5 - 1.2 / 1.2e5).
        assert!(relative(car().understeer_gradient(), 1920.25 / 2.72 * (1.52e-5 - 1.0e-5)) < 1e-15);
    }

    #[test]
    fn the_state_space_is_the_balances() {
        let car = car();
        let (a, b) = car.state_space();
        let x = State { lateral_velocity: 0.3, yaw_rate: -0.2 };
        let wheels = WheelAngles { left: 0.05, right: 0.03 };
        let dx = car.derivative(&x, wheels);
        let linear = a * x.vector() + b * wheels.mean();
        assert!((linear[0] - dx.lateral_velocity).abs() < 1e-13 && (linear[1] - dx.yaw_rate).abs() < 1e-13);
    }

    #[test]
    fn kingpin_moments_oppose_each_wheels_force() {
        let car = car();
        let wheels = WheelAngles { left: 0.04, right: 0.01 };
        let out = outputs(&car, &State::REST, wheels);
        // At rest the slip is the wheel angle: M_i = -(C_f / 2) delta_i (t_p + t_m).
        assert!(relative(out.moment_left, -0.5 * 100e3 * 0.04 * 0.045) < 1e-15);
        assert!(relative(out.moment_right, -0.5 * 100e3 * 0.01 * 0.045) < 1e-15);
        // A left steer pulls the car left, and the tyres' moments try to straighten it.
        assert!(out.lateral_acceleration > 0.0 && out.moment_left < out.moment_right && out.moment_right < 0.0);
    }

    #[test]
    fn mirrored_inputs_give_mirrored_outputs() {
        let car = car();
        let x = State { lateral_velocity: 0.12, yaw_rate: 0.31 };
        let wheels = WheelAngles { left: 0.041, right: 0.027 };
        let (out, mirrored) = (
            outputs(&car, &x, wheels),
            outputs(&car, &State { lateral_velocity: -x.lateral_velocity, yaw_rate: -x.yaw_rate }, WheelAngles { left: -wheels.right, right: -wheels.left }),
        );
        assert_eq!(mirrored.moment_left, -out.moment_right);
        assert_eq!(mirrored.moment_right, -out.moment_left);
        assert_eq!(mirrored.lateral_acceleration, -out.lateral_acceleration);
        assert_eq!(mirrored.yaw_rate, -out.yaw_rate);
        assert_eq!(mirrored.sideslip_angle, -out.sideslip_angle);
        assert_eq!(mirrored.speed, out.speed);
    }

    #[test]
    fn refuses_what_is_not_a_car_and_allows_any_finite_trail() {
        for id in ParameterId::ALL {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut p = Parameters::DEFAULT;
                *p.field_mut(id) = bad;
                let message = SingleTrack::new(p).unwrap_err();
                assert!(message.starts_with(&format!("{} = {bad} is refused", id.name())), "{message}");
            }
        }
        for id in [ParameterId::Mass, ParameterId::YawInertia, ParameterId::FrontAxleDistance,
            ParameterId::RearAxleDistance, ParameterId::FrontCorneringStiffness, ParameterId::RearCorneringStiffness]
        {
            for bad in [0.0, -1.0] {
                let mut p = Parameters::DEFAULT;
                *p.field_mut(id) = bad;
                assert_eq!(SingleTrack::new(p).unwrap_err(), format!("{} = {bad} is refused: it must be greater than zero", id.name()));
            }
        }
        let trails = Parameters { pneumatic_trail: -0.01, caster_trail: 0.0, ..Parameters::DEFAULT };
        assert!(SingleTrack::new(trails).is_ok());
        let crawling = Parameters { forward_speed: 1e-310, ..Parameters::DEFAULT };
        assert!(SingleTrack::new(crawling).unwrap_err().contains("overflow"));
        for id in [ParameterId::WheelRadius, ParameterId::ContactPatchRadius, ParameterId::BoreStiffness, ParameterId::BoreRelaxationLength] {
            let mut p = Parameters::DEFAULT;
            *p.field_mut(id) = 0.0;
            assert_eq!(SingleTrack::new(p).unwrap_err(), format!("{} = 0 is refused: it must be greater than zero", id.name()));
        }
        for id in [ParameterId::ForwardSpeed, ParameterId::BoreFriction] {
            let mut p = Parameters::DEFAULT;
            *p.field_mut(id) = -0.5;
            assert_eq!(SingleTrack::new(p).unwrap_err(), format!("{} = -0.5 is refused: it must be 0 or greater", id.name()));
            *p.field_mut(id) = 0.0;
            assert!(SingleTrack::new(p).is_ok());
        }
        for id in [ParameterId::KingpinInclination, ParameterId::CasterAngle] {
            for bad in [std::f64::consts::FRAC_PI_4, -0.8] {
                let mut p = Parameters::DEFAULT;
                *p.field_mut(id) = bad;
                assert_eq!(SingleTrack::new(p).unwrap_err(), format!("{} = {bad} is refused: it must lie within +-0.7854 rad (45 deg)", id.name()));
            }
            let mut p = Parameters::DEFAULT;
            *p.field_mut(id) = -0.785;
            assert!(SingleTrack::new(p).is_ok());
        }
        let scrub = Parameters { scrub_radius: -0.015, ..Parameters::DEFAULT };
        assert!(SingleTrack::new(scrub).is_ok());
        let heavy = Parameters { mass: 1e308, bore_friction: 1.0, ..Parameters::DEFAULT };
        assert!(SingleTrack::new(heavy).unwrap_err().contains("overflow"));
    }

    #[test]
    fn the_default_car_has_no_low_speed_moments_and_its_moments_are_the_tyres() {
        let car = car();
        assert!(car.weight_moment().is_none() && car.bore_patch().is_none() && !car.has_low_speed_moments());
        let x = State { lateral_velocity: 0.12, yaw_rate: 0.31 };
        let wheels = WheelAngles { left: 0.041, right: -0.027 };
        let twisted = Patches { left: 0.01, right: -0.02, wheels };
        let out = car.outputs(&x, wheels, &twisted);
        let f = car.tyre_forces(&x, wheels);
        assert_eq!((out.moment_left, out.moment_right), (-f.left * car.trail(), -f.right * car.trail()));
        assert_eq!((out.weight_moment_left, out.weight_moment_right, out.bore_moment_left, out.bore_moment_right), (0.0, 0.0, 0.0, 0.0));
    }

    #[test]
    fn the_low_speed_moments_join_the_tyres_in_the_harness_order() {
        let car = low_speed(20.0 / 3.6);
        let load = car.front_wheel_load();
        assert!(relative(load, 1920.25 * 9.80665 * 1.52 / (2.0 * 2.72)) < 1e-15);
        let (weight, patch) = (car.weight_moment().unwrap(), car.bore_patch().unwrap());
        let x = State { lateral_velocity: 0.02, yaw_rate: 0.05 };
        let wheels = WheelAngles { left: 0.3, right: 0.25 };
        let patches = Patches { left: 0.04, right: 0.1, wheels };
        let out = car.outputs(&x, wheels, &patches);
        let f = car.tyre_forces(&x, wheels);
        let (wl, wr) = weight.moments(0.3, 0.25);
        assert_eq!(out.moment_left, -f.left * car.trail() + wl + patch.moment(0.04));
        assert_eq!(out.moment_right, -f.right * car.trail() + wr + patch.moment(0.1));
        assert_eq!((out.weight_moment_left, out.bore_moment_right, out.bore_deflection_right), (wl, -2500.0 * 0.1, 0.1));
        // Both steer the wheels back: the weight's moment centres (138 N.m/rad on both
        // wheels, beside its toe-in moments, -23.5 N.m on the left wheel, +23.5 on the right),
        // the patch opposes its twist.
        assert!(wl < -23.5 && wl + wr < 0.0 && out.bore_moment_left < 0.0, "{wl} {wr}");
    }

    #[test]
    fn at_standstill_the_car_stands_still_and_only_the_low_speed_moments_act() {
        let car = low_speed(0.0);
        assert!(car.is_at_standstill());
        let wheels = WheelAngles { left: 0.4, right: 0.35 };
        let patches = Patches { left: 0.1, right: 0.11, wheels };
        let out = car.outputs(&State::REST, wheels, &patches);
        let f = car.tyre_forces(&State::REST, wheels);
        assert_eq!((f.left, f.right, f.rear), (0.0, 0.0, 0.0));
        assert_eq!((out.lateral_acceleration, out.yaw_rate, out.sideslip_angle, out.speed), (0.0, 0.0, 0.0, 0.0));
        assert_eq!(out.moment_left, out.weight_moment_left + out.bore_moment_left);
        assert_eq!(out.moment_right, out.weight_moment_right + out.bore_moment_right);
        assert!(car.refusal_of_state(&State::REST).is_none());
        let moving = State { lateral_velocity: 0.0, yaw_rate: 1e-9 };
        assert!(car.refusal_of_state(&moving).unwrap().contains("at standstill the car is at rest"));
        assert!(low_speed(1.0).refusal_of_state(&moving).is_none());
        // Without the low-speed moments a car at standstill has no moments at all.
        let bare = SingleTrack::new(Parameters { forward_speed: 0.0, ..Parameters::DEFAULT }).unwrap();
        let out = outputs(&bare, &State::REST, wheels);
        assert_eq!((out.moment_left, out.moment_right), (0.0, 0.0));
    }

    #[test]
    fn without_a_patch_the_deflections_stay() {
        let wheels = WheelAngles { left: 0.2, right: -0.1 };
        let carried = Patches::untwisted(WheelAngles::default()).carried(None, wheels, 1.0);
        assert_eq!(carried, Patches::untwisted(wheels));
    }
}
