//! The car over one communication step, exactly.
//!
//! At a constant forward speed the car is linear and time-invariant, `x_dot = A x + B
//! delta_m`, so a step of any length is solved exactly by the matrix exponential (the same
//! map as the harness's `Vehicle.discretise`). With the mean wheel angle following a
//! straight line over the step, `delta_m(t + tau) = delta_0 + rate tau` (the host's
//! order-1 input derivatives, a first-order hold; rate 0 holds the value):
//!
//! ```text
//! x(t + h) = Phi x(t) + Gamma_held delta_0 + Gamma_ramp (rate h)
//! exp([[A h, B h, 0], [0, 0, 1], [0, 0, 0]]) = [[Phi, Gamma_held, Gamma_ramp], [0, 1, 1], [0, 0, 1]]
//! ```
//!
//! `Gamma_held` is the response to a held unit input, `Gamma_ramp` to one that ramps from 0
//! to 1 over the step. The car then adds no integration error at all; the exponential is
//! computed once per step size and parameter set, and a step is two small products.

use nalgebra::{Matrix2, Matrix4, Vector2};

use super::single_track::{SingleTrack, State};

/// The largest scaled step `|A h|` (the row-sum norm of the exponential's matrix) a
/// step may have: about 5000 s at 1 m/s and 12000 s at 100 km/h with the harness car. The
/// exponential halves a longer step this many times and squares back (18 times at the
/// limit, each squaring doubling the relative rounding); no closed loop runs near it.
pub const MAX_SCALED_STEP: f64 = 1.0e6;

/// Why a step cannot be taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepError {
    /// The step is longer than [`MAX_SCALED_STEP`] allows; `longest` is the longest this car
    /// takes, s.
    TooLong { longest: f64 },
    /// The motion over the step overflows: an unstable car (an oversteering one above its
    /// critical speed) over a step long enough for its growth to leave the doubles.
    NonFinite,
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepError::TooLong { longest } => write!(f, "the car takes steps of at most {longest:.4e} s with these parameters"),
            StepError::NonFinite => f.write_str(
                "the car's motion over the step overflows (an unstable car, above its critical speed, over a long step)",
            ),
        }
    }
}

/// The exact map of one step of `step_size` for one car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discretisation {
    car: SingleTrack,
    step_size: f64,
    /// `Phi = exp(A h)`.
    transition: Matrix2<f64>,
    /// `Gamma_held`: the state a held unit mean wheel angle adds over the step.
    held: Vector2<f64>,
    /// `Gamma_ramp`: the state a mean wheel angle ramping from 0 to 1 over the step adds.
    ramp: Vector2<f64>,
}

impl Discretisation {
    /// The map of `car` over steps of `step_size` (s, finite and above zero); at standstill
    /// the identity, without input (the car stands still whatever the wheels do).
    pub fn new(car: &SingleTrack, step_size: f64) -> Result<Discretisation, StepError> {
        if car.is_at_standstill() {
            return Ok(Discretisation { car: *car, step_size, transition: Matrix2::identity(), held: Vector2::zeros(), ramp: Vector2::zeros() });
        }
        let (a, b) = car.state_space();
        let (a, b) = (a * step_size, b * step_size);
        let scaled = (a[(0, 0)].abs() + a[(0, 1)].abs() + b[0].abs()).max(a[(1, 0)].abs() + a[(1, 1)].abs() + b[1].abs());
        if !(scaled <= MAX_SCALED_STEP) {
            return Err(StepError::TooLong { longest: step_size * MAX_SCALED_STEP / scaled });
        }
        #[rustfmt::skip]
        let augmented = Matrix4::new(
            a[(0, 0)], a[(0, 1)], b[0], 0.0,
            a[(1, 0)], a[(1, 1)], b[1], 0.0,
            0.0,       0.0,       0.0,  1.0,
            0.0,       0.0,       0.0,  0.0,
        );
        let e = augmented.exp();
        let d = Discretisation {
            car: *car,
            step_size,
            transition: e.fixed_view::<2, 2>(0, 0).into_owned(),
            held: e.fixed_view::<2, 1>(0, 2).into_owned(),
            ramp: e.fixed_view::<2, 1>(0, 3).into_owned(),
        };
        if d.transition.iter().chain(d.held.iter()).chain(d.ramp.iter()).all(|x| x.is_finite()) {
            Ok(d)
        } else {
            Err(StepError::NonFinite)
        }
    }

    /// True when this is the map of `car` over `step_size`: the cache's test.
    #[inline]
    pub fn is_for(&self, car: &SingleTrack, step_size: f64) -> bool {
        self.step_size == step_size && self.car == *car
    }

    /// The state a step after `x`, with the mean wheel angle starting at `start` (rad) and
    /// changing at `rate` (rad/s) over the step: `Phi x + Gamma_held start + Gamma_ramp rate h`.
    #[inline]
    pub fn step(&self, x: &State, start: f64, rate: f64) -> State {
        State::from_vector(self.transition * x.vector() + self.held * start + self.ramp * (rate * self.step_size))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::parameters::Parameters;
    use crate::vehicle::single_track::WheelAngles;

    fn car(speed: f64) -> SingleTrack {
        SingleTrack::new(Parameters { forward_speed: speed, ..Parameters::DEFAULT }).unwrap()
    }

    /// Classical RK4 of the balances with the wheels on the line `start + rate tau`, in
    /// `n` steps over `h`: an independent reference (it never forms A or B).
    fn rk4(car: &SingleTrack, x: State, start: f64, rate: f64, h: f64, n: usize) -> State {
        let dt = h / n as f64;
        let f = |x: &State, tau: f64| {
            let delta = start + rate * tau;
            car.derivative(x, WheelAngles { left: delta, right: delta })
        };
        let add = |x: &State, k: &State, s: f64| State {
            lateral_velocity: x.lateral_velocity + s * k.lateral_velocity,
            yaw_rate: x.yaw_rate + s * k.yaw_rate,
        };
        let mut x = x;
        for i in 0..n {
            let tau = i as f64 * dt;
            let k1 = f(&x, tau);
            let k2 = f(&add(&x, &k1, dt / 2.0), tau + dt / 2.0);
            let k3 = f(&add(&x, &k2, dt / 2.0), tau + dt / 2.0);
            let k4 = f(&add(&x, &k3, dt), tau + dt);
            x = State {
                lateral_velocity: x.lateral_velocity + dt / 6.0 * (k1.lateral_velocity + 2.0 * k2.lateral_velocity + 2.0 * k3.lateral_velocity + k4.lateral_velocity),
                yaw_rate: x.yaw_rate + dt / 6.0 * (k1.yaw_rate + 2.0 * k2.yaw_rate + 2.0 * k3.yaw_rate + k4.yaw_rate),
            };
        }
        x
    }

    fn close(a: &State, b: &State, tolerance: f64) -> bool {
        let scale = b.lateral_velocity.abs().max(b.yaw_rate.abs());
        (a.lateral_velocity - b.lateral_velocity).abs() <= tolerance * scale && (a.yaw_rate - b.yaw_rate).abs() <= tolerance * scale
    }

    #[test]
    fn one_step_is_a_fine_rk4_of_the_balances() {
        let x0 = State { lateral_velocity: 0.2, yaw_rate: -0.1 };
        for (speed, h) in [(100.0 / 3.6, 1e-3), (100.0 / 3.6, 0.25), (3.0, 0.05), (60.0, 2.0)] {
            let car = car(speed);
            let d = Discretisation::new(&car, h).unwrap();
            for (start, rate) in [(0.0, 0.0), (0.03, 0.0), (0.03, -0.4)] {
                let exact = d.step(&x0, start, rate);
                let reference = rk4(&car, x0, start, rate, h, 20_000);
                assert!(close(&exact, &reference, 1e-12), "{speed} m/s, h = {h}: {exact:?} against {reference:?}");
            }
        }
    }

    #[test]
    fn the_first_order_hold_follows_the_ramp_and_the_hold_does_not() {
        let car = car(100.0 / 3.6);
        let h = 0.01;
        let d = Discretisation::new(&car, h).unwrap();
        let (start, rate) = (0.01, 0.5);
        let followed = d.step(&State::REST, start, rate);
        let held = d.step(&State::REST, start, 0.0);
        assert!(close(&followed, &rk4(&car, State::REST, start, rate, h, 10_000), 1e-12), "{followed:?}");
        assert!(close(&held, &rk4(&car, State::REST, start, 0.0, h, 10_000), 1e-12), "{held:?}");
        // The ramp adds a quarter to the start's effect here: a hold would lose it.
        assert!(!close(&held, &followed, 0.1), "{held:?} against {followed:?}");
    }

    #[test]
    fn two_half_steps_are_one_step() {
        let car = car(100.0 / 3.6);
        let (h, start, rate) = (0.02, 0.01, 0.3);
        let x0 = State { lateral_velocity: -0.05, yaw_rate: 0.07 };
        let whole = Discretisation::new(&car, h).unwrap().step(&x0, start, rate);
        let half = Discretisation::new(&car, h / 2.0).unwrap();
        let halves = half.step(&half.step(&x0, start, rate), start + rate * h / 2.0, rate);
        assert!(close(&halves, &whole, 1e-14), "{halves:?} against {whole:?}");
    }

    #[test]
    fn a_long_held_step_ends_in_the_steady_state() {
        for speed in [10.0, 100.0 / 3.6, 50.0] {
            let car = car(speed);
            let delta = 0.015;
            let d = Discretisation::new(&car, 1.0).unwrap();
            let mut x = State::REST;
            for _ in 0..60 {
                x = d.step(&x, delta, 0.0);
            }
            let steady = car.steady_state(delta);
            assert!(close(&x, &steady, 1e-12), "{speed} m/s: {x:?} against {steady:?}");
        }
    }

    #[test]
    fn mirrored_inputs_step_to_the_mirrored_state() {
        let d = Discretisation::new(&car(100.0 / 3.6), 1e-3).unwrap();
        let x = State { lateral_velocity: 0.12, yaw_rate: 0.31 };
        let next = d.step(&x, 0.04, 0.2);
        let mirrored = d.step(&State { lateral_velocity: -0.12, yaw_rate: -0.31 }, -0.04, -0.2);
        assert_eq!(mirrored, State { lateral_velocity: -next.lateral_velocity, yaw_rate: -next.yaw_rate });
    }

    #[test]
    fn absurd_steps_are_refused_and_say_how_long_a_step_may_be() {
        let car = car(100.0 / 3.6);
        let Err(StepError::TooLong { longest }) = Discretisation::new(&car, 1e9) else { panic!("a 1e9 s step was taken") };
        assert!(Discretisation::new(&car, longest).is_ok() && longest > 1e4, "{longest}");
        // An oversteering car far above its critical speed grows without bound: a long step
        // overflows and is refused rather than returning infinities.
        let unstable = SingleTrack::new(Parameters { forward_speed: 80.0, rear_cornering_stiffness: 20e3, ..Parameters::DEFAULT }).unwrap();
        assert!(unstable.understeer_gradient() < 0.0);
        assert_eq!(Discretisation::new(&unstable, 5000.0), Err(StepError::NonFinite));
        assert!(Discretisation::new(&unstable, 1e-3).is_ok());
    }
}
