//! The road-wheel actuator's rack position loop (DESIGN.md section 11): the force at the
//! rack that makes the rack follow its commanded position, placed from a bandwidth and a
//! damping ratio.
//!
//! The plant is the rack with everything rigidly geared to it, an effective mass `m` (rack,
//! the rack motor's rotor `N^2 J_m / r_p^2` through its reduction, the wheels' inertia
//! about the kingpins through the linkage, as the caller adds them up) and an effective
//! viscous damping `c` (the rack's and the rotor's, likewise), loaded by the tyres:
//!
//! ```text
//! m x'' + c x' = F + F_load
//! ```
//!
//! The design is two degrees of freedom: a reference model shapes the response to the
//! command, a feedback on the error from the reference model rejects the load.
//!
//! ```text
//! reference model   a_r   = w_n^2 (x* - x_r) - 2 zeta w_n v_r              (states x_r, v_r)
//! position loop     v_cmd = v_r + K_p e + K_i q,   e = x_r - x,  q' = e    (PI, state q)
//! speed loop        F*    = m a_r + c v_r + K_v (v_cmd - v)                (P, feedforward)
//! limit             F     = F* held to +-F_max
//! reference         x_r' = v_r,  v_r' = a_r - (F* - F) / m                 (governed)
//! ```
//!
//! Command to position: the feedforward `m a_r + c v_r` is exactly the force that moves the
//! plant along the reference, so without load the error stays zero from a zero start and
//! the rack follows `x_r`: the response from command to position *is* the designed second
//! order `w_n^2 / (s^2 + 2 zeta w_n s + w_n^2)`, whatever the feedback gains.
//!
//! Load to error: with `F*` into the plant, the error obeys
//! `m e''' + (c + K_v) e'' + K_v K_p e' + K_v K_i e = -F_load'`, placed on the same pair of
//! poles as the reference model and a real pole `p = w_n / 2` for the integrator. Half the
//! natural frequency keeps the integrator off the loop's own pair (the load's error shows
//! the pair's damping, then a tail decaying at `p`), and is fast enough for the tyres: their
//! aligning stiffness is a spring on the rack (about 2.5e5 N/m for the harness car's front
//! axle) whose static deficit without the integrator, `k / (K_v K_p)`, is some 2 % of a step,
//! so a slower integrator (a quarter, say) leaves it in the 2 % band for longer than the
//! loop's own settling time (the test `a_plant_off_the_design_still_answers_near_it`
//! measures it). The gains:
//!
//! ```text
//! m (s + p)(s^2 + 2 zeta w_n s + w_n^2)  =  m s^3 + (c + K_v) s^2 + K_v K_p s + K_v K_i
//! K_v = m (2 zeta w_n + p) - c
//! K_p = m (w_n^2 + 2 zeta w_n p) / K_v
//! K_i = m p w_n^2 / K_v
//! ```
//!
//! A steady load then leaves no steady error (the integrator holds `q = -F_load / (K_v
//! K_i)`). The natural frequency follows from the -3 dB bandwidth `f_b` (Hz) of the second
//! order: `|H(j w_b)|^2 = 1/2` at
//!
//! ```text
//! w_b = w_n sqrt(1 - 2 zeta^2 + sqrt((1 - 2 zeta^2)^2 + 1)),   w_n = 2 pi f_b / that root
//! ```
//!
//! (`w_b = w_n` at `zeta = 1/sqrt 2`, `0.644 w_n` at `zeta = 1`).
//!
//! Anti-windup, twice. The reference model is governed by the limit: while the force is held
//! below the demand, the reference accelerates by `a_r - (F* - F) / m`, what the force the
//! actuator gives allows. Then `m a_r' + c v_r + K_v (v_cmd - v) = F` exactly, so the error
//! from the reference obeys the same unforced equation as without the limit: the rack keeps
//! following the reference, and it is the reference, not the integrator, that falls behind
//! the command. The tracking error `x* - x` persists as long as the limit holds (the caller
//! reports it as `sbw.trackingError`); when the limit lets go, the reference resumes the
//! designed second order from where the rack is, so nothing overshoots more than that second
//! order does. And by conditional integration: while the demand lies beyond the limit and the
//! error has the sign that pushes it farther (`dF*/dq = K_v K_i > 0`), `q' = 0`, so a load
//! the actuator cannot hold (the error then grows) does not wind the integrator up either.
//! The limit is the caller's: the rack motor's envelope in the direction of the demand, which
//! is why it is asked for with the demand in hand.
//!
//! The loop's three states (`x_r`, `v_r`, `q`) are the caller's state variables;
//! [`RackLoopDesign::control`] returns their derivatives. Generic over [`Real`].
//!
//! Defaults:
//!
//! | name | unit | default | meaning, and why this value |
//! |---|---|---|---|
//! | `sbw.rackBandwidth` | Hz | 8 | the closed loop's -3 dB bandwidth: production road-wheel actuators reach 5 to 10 Hz; 8 Hz keeps the phase lag at 1 Hz of steering near 10 deg (w_n = 57.72 rad/s) and the loop's fastest pole well inside RK4's region at a 1 ms step |
//! | `sbw.rackDampingRatio` | 1 | 0.8 | 1.5 % overshoot of the road wheels: no visible ringing of the wheels, little lag more than 0.7 |
//! | `rackMotor.*` | | as `motor.*` (DESIGN 9) | the same kind of motor at the rack: inertia 4.5e-4 kg.m2, damping 3.3e-3 N.m.s/rad, reduction 22 per pinion-equivalent angle, peak 5 N.m (12.6 kN at the rack with r_p = 8.75 mm), corner and no-load speeds 150 and 400 rad/s, 0.06 N.m/A; rigid gear, no friction |
//!
//! With those defaults the effective mass is about 2880 kg (3 kg of rack, 33 kg of wheels
//! through the linkage, 2845 kg of rotor through `N / r_p = 2514 rad/m`) and the damping
//! about 22.9 kN.s/m (2 kN.s/m of rack, 20.9 kN.s/m of rotor): a rack motor's rotor dominates
//! the rack's inertia, as it does on a rack EPS.

use crate::model::scalar::Real;

/// Where the integrator's pole sits beside the natural frequency: `p = w_n / 2`.
pub const INTEGRATOR_POLE_FRACTION: f64 = 0.5;

/// The number of the loop's own states, and their places in its state array.
pub const RACK_LOOP_STATES: usize = 3;
/// The reference model's position `x_r`, m.
pub const REFERENCE_POSITION: usize = 0;
/// The reference model's velocity `v_r`, m/s.
pub const REFERENCE_VELOCITY: usize = 1;
/// The integral of the position error `q`, m.s.
pub const ERROR_INTEGRAL: usize = 2;

/// The design's defaults (see the module's table).
pub const DEFAULT_BANDWIDTH: f64 = 8.0;
pub const DEFAULT_DAMPING_RATIO: f64 = 0.8;

/// Why a rack loop cannot be designed: the variable at fault and a sentence naming it.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignError {
    pub variable: &'static str,
    pub message: String,
}

impl std::fmt::Display for DesignError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for DesignError {}

/// The natural frequency `w_n` (rad/s) of the second order `w_n^2 / (s^2 + 2 zeta w_n s +
/// w_n^2)` whose -3 dB bandwidth is `bandwidth` Hz.
pub fn natural_frequency(bandwidth: f64, damping_ratio: f64) -> f64 {
    let a = 1.0 - 2.0 * damping_ratio * damping_ratio;
    2.0 * std::f64::consts::PI * bandwidth / (a + (a * a + 1.0).sqrt()).sqrt()
}

/// The rack loop's gains and its plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RackLoopDesign {
    /// Effective mass `m`, kg, and damping `c`, N.s/m, of the plant.
    pub mass: f64,
    pub damping: f64,
    /// The designed second order: natural frequency `w_n`, rad/s, and damping ratio `zeta`.
    pub natural_frequency: f64,
    pub damping_ratio: f64,
    /// The integrator's pole `p`, 1/s.
    pub integrator_pole: f64,
    /// Position gain `K_p`, 1/s; integral gain `K_i`, 1/s^2; speed gain `K_v`, N.s/m.
    pub position_gain: f64,
    pub integral_gain: f64,
    pub speed_gain: f64,
}

/// What the loop reads at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RackLoopInputs<T = f64> {
    /// The commanded rack position `x*`, m.
    pub command: T,
    /// The rack's position `x`, m, and velocity `v`, m/s.
    pub position: T,
    pub velocity: T,
}

/// What the loop gives at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RackLoopOutput<T = f64> {
    /// The force at the rack, within the limit, N (positive pushes the rack left).
    pub force: T,
    /// The demand before the limit `F*`, N.
    pub demand: T,
    /// True while the limit holds the force below the demand.
    pub saturated: bool,
    /// The command less the position, `x* - x`, m (`sbw.trackingError`).
    pub tracking_error: T,
    /// The reference model's acceleration `a_r` (governed by the limit), m/s^2.
    pub reference_acceleration: T,
    /// The derivatives of the loop's states, in the order of [`REFERENCE_POSITION`],
    /// [`REFERENCE_VELOCITY`], [`ERROR_INTEGRAL`].
    pub derivatives: [T; RACK_LOOP_STATES],
}

impl RackLoopDesign {
    /// The loop of `bandwidth` (Hz, the -3 dB bandwidth from command to position) and
    /// `damping_ratio` on a plant of effective `mass` (kg) and `damping` (N.s/m), or why
    /// there is none (naming `sbw.rackBandwidth` or `sbw.rackDampingRatio`).
    pub fn new(bandwidth: f64, damping_ratio: f64, mass: f64, damping: f64) -> Result<RackLoopDesign, DesignError> {
        let fail = |variable: &'static str, value: f64, why: &str| Err(DesignError { variable, message: format!("{variable} = {value} is refused: {why}") });
        if !(bandwidth.is_finite() && bandwidth > 0.0) {
            return fail("sbw.rackBandwidth", bandwidth, "the rack loop's bandwidth must be a finite number greater than zero");
        }
        if !(damping_ratio.is_finite() && damping_ratio > 0.0) {
            return fail("sbw.rackDampingRatio", damping_ratio, "the rack loop's damping ratio must be a finite number greater than zero");
        }
        assert!(mass > 0.0 && mass.is_finite() && damping >= 0.0 && damping.is_finite(), "the rack's effective mass and damping are checked parameters");
        let w = natural_frequency(bandwidth, damping_ratio);
        let p = INTEGRATOR_POLE_FRACTION * w;
        let speed_gain = mass * (2.0 * damping_ratio * w + p) - damping;
        if speed_gain <= 0.0 {
            return fail(
                "sbw.rackBandwidth",
                bandwidth,
                &format!("the rack's own damping ({damping} N.s/m on {mass} kg) is already more than a loop this slow asks for; raise the bandwidth"),
            );
        }
        Ok(RackLoopDesign {
            mass,
            damping,
            natural_frequency: w,
            damping_ratio,
            integrator_pole: p,
            position_gain: mass * (w * w + 2.0 * damping_ratio * w * p) / speed_gain,
            integral_gain: mass * p * w * w / speed_gain,
            speed_gain,
        })
    }

    /// The loop's states that take over a rack at `position` (m) moving at `velocity` (m/s)
    /// under a steady `load` (N, `F_load`): the reference where the rack is, the integrator
    /// carrying `-F_load`. A rack at rest on its command stays there; a moving one is taken
    /// on from its motion, with no jump in the force beyond the reference's own
    /// acceleration. Where the loop starts, or takes over when the clutch opens.
    pub fn start(&self, position: f64, velocity: f64, load: f64) -> [f64; RACK_LOOP_STATES] {
        let mut state = [0.0; RACK_LOOP_STATES];
        state[REFERENCE_POSITION] = position;
        state[REFERENCE_VELOCITY] = velocity;
        state[ERROR_INTEGRAL] = -load / (self.speed_gain * self.integral_gain);
        state
    }

    /// The force the loop asks at the rack and its states' derivatives. `force_limit` gets the
    /// demand `F*` and returns the largest force the actuator can give in its direction (N, at
    /// or above 0): the rack motor's envelope, which the caller knows.
    #[inline(always)]
    pub fn control<T: Real>(&self, inputs: &RackLoopInputs<T>, state: &[T; RACK_LOOP_STATES], force_limit: impl FnOnce(T) -> T) -> RackLoopOutput<T> {
        let (w, zeta) = (self.natural_frequency, self.damping_ratio);
        let (x_r, v_r, q) = (state[REFERENCE_POSITION], state[REFERENCE_VELOCITY], state[ERROR_INTEGRAL]);
        // The reference model, free.
        let a_free = (inputs.command - x_r) * (w * w) - v_r * (2.0 * zeta * w);
        // The position loop (PI on the error from the reference) gives the speed command,
        // the speed loop (P) the force, with the reference's own force fed forward.
        let error = x_r - inputs.position;
        let speed_command = v_r + error * self.position_gain + q * self.integral_gain;
        let demand = a_free * self.mass + v_r * self.damping + (speed_command - inputs.velocity) * self.speed_gain;
        let limit = force_limit(demand);
        let saturated = limit.re() < demand.re().abs();
        let force = if saturated { limit * demand.signum() } else { demand };
        // Governed: the reference accelerates as the force given allows.
        let a_r = if saturated { a_free - (demand - force) * (1.0 / self.mass) } else { a_free };
        // Conditional integration: held while beyond the limit and the error pushes farther.
        let winds_up = saturated && error.re() * demand.re() > 0.0;
        let integral_rate = if winds_up { T::from(0.0) } else { error };
        RackLoopOutput { force, demand, saturated, tracking_error: inputs.command - inputs.position, reference_acceleration: a_r, derivatives: [v_r, a_r, integral_rate] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::integrator::rk4_step;
    use nalgebra::SVector;

    /// The plant and the loop together: `[x, v, x_r, v_r, q]`.
    type Closed = SVector<f64, 5>;

    /// The default plant (see the module's table).
    const MASS: f64 = 2880.0;
    const DAMPING: f64 = 22_900.0;

    /// The loop on the plant `m x'' + c x' = F + load(t, x)` (`m` the plant's mass, `c` the
    /// design's damping) with the command `command(t)`,
    /// the force limit `limit(t)` (the windup variant integrates the error even while
    /// saturated, as a loop without anti-windup would), by RK4 at `h` to `t_end`, calling
    /// `record(t, y, output)` after each step.
    #[allow(clippy::too_many_arguments)]
    fn simulate(
        design: &RackLoopDesign,
        plant_mass: f64,
        y0: Closed,
        command: impl Fn(f64) -> f64,
        load: impl Fn(f64, f64) -> f64,
        limit: impl Fn(f64) -> f64,
        windup: bool,
        (h, t_end): (f64, f64),
        mut record: impl FnMut(f64, &Closed, &RackLoopOutput),
    ) -> Closed {
        let rates = |t: f64, y: &Closed| {
            let inputs = RackLoopInputs { command: command(t), position: y[0], velocity: y[1] };
            let out = design.control(&inputs, &[y[2], y[3], y[4]], |_| limit(t));
            let integral_rate = if windup { y[2] - y[0] } else { out.derivatives[2] };
            let acceleration = (out.force + load(t, y[0]) - design.damping * y[1]) / plant_mass;
            (Closed::from([y[1], acceleration, out.derivatives[0], out.derivatives[1], integral_rate]), out)
        };
        let mut y = y0;
        let n = (t_end / h).round() as usize;
        for k in 0..n {
            let t0 = k as f64 * h;
            y = rk4_step(&y, h, |tau, y| rates(t0 + tau, y).0);
            let t = t0 + h;
            record(t, &y, &rates(t, &y).1);
        }
        y
    }

    /// The unit step response of `w^2 / (s^2 + 2 zeta w s + w^2)` in closed form.
    fn second_order_step(w: f64, zeta: f64, t: f64) -> f64 {
        if zeta < 1.0 {
            let wd = w * (1.0 - zeta * zeta).sqrt();
            1.0 - (-zeta * w * t).exp() * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin())
        } else {
            1.0 - (-w * t).exp() * (1.0 + w * t)
        }
    }

    /// Overshoot (fraction), peak time (s) and 2 % settling time (s) of a sampled unit step.
    fn indices(samples: &[(f64, f64)]) -> (f64, f64, f64) {
        let (peak_time, peak) = samples.iter().copied().fold((0.0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
        let settling = samples.iter().rev().find(|(_, y)| (y - 1.0).abs() > 0.02).map_or(0.0, |s| s.0);
        (peak - 1.0, peak_time, settling)
    }

    const STEP: f64 = 2e-3;
    const H: f64 = 1e-5;

    #[test]
    fn the_step_response_is_the_designed_second_order() {
        for zeta in [0.5, std::f64::consts::FRAC_1_SQRT_2, 0.8, 1.0] {
            let design = RackLoopDesign::new(8.0, zeta, MASS, DAMPING).unwrap();
            let w = design.natural_frequency;
            let mut simulated = Vec::new();
            let mut worst: f64 = 0.0;
            simulate(&design, design.mass, Closed::zeros(), |_| STEP, |_, _| 0.0, |_| f64::INFINITY, false, (H, 0.5), |t, y, _| {
                simulated.push((t, y[0] / STEP));
                worst = worst.max((y[0] / STEP - second_order_step(w, zeta, t)).abs());
            });
            let exact: Vec<(f64, f64)> = simulated.iter().map(|&(t, _)| (t, second_order_step(w, zeta, t))).collect();
            let (overshoot, peak_time, settling) = indices(&simulated);
            let (overshoot_0, peak_time_0, settling_0) = indices(&exact);
            assert!(worst < 1e-9, "zeta {zeta}: the response leaves the closed form by {worst}");
            assert!((settling - settling_0).abs() < 1e-4 * settling_0, "zeta {zeta}: settling {settling} s vs {settling_0} s");
            if zeta < 1.0 {
                // Textbook overshoot and peak time of the second order.
                let textbook = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
                let peak_textbook = std::f64::consts::PI / (w * (1.0 - zeta * zeta).sqrt());
                assert!((overshoot_0 - textbook).abs() < 1e-6 && (peak_time_0 - peak_textbook).abs() < 2.0 * H);
                assert!((overshoot - textbook).abs() < 1e-4 * textbook, "zeta {zeta}: overshoot {overshoot} vs {textbook}");
                assert!((peak_time - peak_textbook).abs() < 1e-3 * peak_textbook, "zeta {zeta}: peak {peak_time} s vs {peak_textbook} s");
                // The damping ratio measured from the overshoot.
                let measured = -overshoot.ln() / (std::f64::consts::PI.powi(2) + overshoot.ln().powi(2)).sqrt();
                assert!((measured - zeta).abs() < 1e-4 * zeta, "zeta {zeta}: measured {measured}");
                eprintln!("zeta {zeta}: overshoot {overshoot:.6} (design {textbook:.6}), peak {peak_time:.5} s ({peak_textbook:.5}), settling {settling:.5} s ({settling_0:.5}), damping ratio measured {measured:.6}");
            } else {
                assert!(overshoot < 1e-9, "critically damped: no overshoot, {overshoot}");
                eprintln!("zeta 1: overshoot {overshoot:e}, settling {settling:.5} s ({settling_0:.5})");
            }
        }
    }

    /// The step's overshoot, peak time, 2 % settling time, the damping ratio from the
    /// overshoot and the -3 dB bandwidth (Hz) of the loop `design` on a plant of mass
    /// `plant_mass` loaded by `load`.
    fn measured(design: &RackLoopDesign, plant_mass: f64, load: impl Fn(f64, f64) -> f64 + Copy) -> [f64; 5] {
        let mut simulated = Vec::new();
        simulate(design, plant_mass, Closed::zeros(), |_| STEP, load, |_| f64::INFINITY, false, (1e-5, 1.0), |t, y, _| simulated.push((t, y[0] / STEP)));
        let (overshoot, peak, settling) = indices(&simulated);
        let damping_ratio = -overshoot.ln() / (std::f64::consts::PI.powi(2) + overshoot.ln().powi(2)).sqrt();
        let target = 0.5f64.sqrt();
        let (mut low, mut high) = (2.0, 20.0);
        for _ in 0..16 {
            let mid = 0.5 * (low + high);
            if gain_at(design, plant_mass, load, mid) > target {
                low = mid;
            } else {
                high = mid;
            }
        }
        [overshoot, peak, settling, damping_ratio, 0.5 * (low + high)]
    }

    #[test]
    fn a_plant_off_the_design_still_answers_near_it() {
        // What the drive train's rack is beside the design's: the wheels' inertia through the
        // linkage grows toward full lock (33 kg on centre, some 20 kg more at the travel's
        // ends: +0.8 % of the mass; 3 % here), and the tyres' aligning stiffness is a spring
        // on the rack (2.5e5 N/m: the harness car's front axle, 100 kN/rad with 45 mm of trail,
        // through 7.4 rad/m of linkage squared). The feedback keeps the bandwidth and the
        // times within 5 %; the damping ratio read from so small an overshoot is the most
        // sensitive index (the spring drags the rack back while the integrator catches up).
        let design = RackLoopDesign::new(8.0, 0.8, MASS, DAMPING).unwrap();
        let spring = |_: f64, x: f64| -2.5e5 * x;
        let nominal = measured(&design, MASS, |_, _| 0.0);
        for (name, mass, sprung, damping_tolerance) in [("3 % heavier", 1.03 * MASS, false, 0.02), ("tyre spring", MASS, true, 0.08), ("both", 1.03 * MASS, true, 0.08)] {
            let m = if sprung { measured(&design, mass, spring) } else { measured(&design, mass, |_, _| 0.0) };
            eprintln!(
                "{name}: overshoot {:.5} ({:.5}), peak {:.5} s ({:.5}), settling {:.5} s ({:.5}), damping ratio {:.4} (0.8), bandwidth {:.4} Hz ({:.4})",
                m[0], nominal[0], m[1], nominal[1], m[2], nominal[2], m[3], m[4], nominal[4]
            );
            assert!((m[1] / nominal[1] - 1.0).abs() < 0.05 && (m[2] / nominal[2] - 1.0).abs() < 0.05, "{name}: times");
            assert!((m[4] / 8.0 - 1.0).abs() < 0.05, "{name}: bandwidth {}", m[4]);
            assert!((m[3] / 0.8 - 1.0).abs() < damping_tolerance, "{name}: damping ratio {}", m[3]);
        }
    }

    /// The amplitude ratio from a sine command of `frequency` (Hz) to the position, from the
    /// last whole periods of a run long enough for the start to have died out.
    fn gain_at(design: &RackLoopDesign, plant_mass: f64, load: impl Fn(f64, f64) -> f64, frequency: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * frequency;
        let period = 1.0 / frequency;
        let settle = (10.0 / (design.damping_ratio * design.natural_frequency)).max(2.0 * period);
        let periods = 4.0;
        let start = (settle / period).ceil() * period;
        let h = period / 2000.0;
        let (mut sine, mut cosine) = (0.0, 0.0);
        simulate(design, plant_mass, Closed::zeros(), |t| (w * t).sin(), load, |_| f64::INFINITY, false, (h, start + periods * period), |t, y, _| {
            if t > start + 0.5 * h {
                sine += y[0] * (w * t).sin() * h;
                cosine += y[0] * (w * t).cos() * h;
            }
        });
        2.0 * (sine * sine + cosine * cosine).sqrt() / (periods * period)
    }

    #[test]
    fn the_measured_bandwidth_is_the_designed_one() {
        for (bandwidth, zeta) in [(8.0, 0.8), (5.0, 1.0), (10.0, std::f64::consts::FRAC_1_SQRT_2)] {
            let design = RackLoopDesign::new(bandwidth, zeta, MASS, DAMPING).unwrap();
            // Bisection on the sweep for the frequency where the amplitude ratio is 1/sqrt 2.
            let target = 0.5f64.sqrt();
            let (mut low, mut high) = (0.2 * bandwidth, 3.0 * bandwidth);
            assert!(gain_at(&design, MASS, |_, _| 0.0, low) > target && gain_at(&design, MASS, |_, _| 0.0, high) < target);
            for _ in 0..18 {
                let mid = 0.5 * (low + high);
                if gain_at(&design, MASS, |_, _| 0.0, mid) > target {
                    low = mid;
                } else {
                    high = mid;
                }
            }
            let measured = 0.5 * (low + high);
            assert!((measured - bandwidth).abs() < 1e-3 * bandwidth, "designed {bandwidth} Hz at zeta {zeta}: measured {measured} Hz");
            eprintln!("bandwidth designed {bandwidth} Hz (zeta {zeta}): measured {measured:.5} Hz");
        }
    }

    #[test]
    fn the_error_dynamics_have_the_placed_poles() {
        // The characteristic polynomial's coefficients, m s^3 + (c + K_v) s^2 + K_v K_p s +
        // K_v K_i, against m (s + p)(s^2 + 2 zeta w s + w^2) expanded by hand.
        let d = RackLoopDesign::new(8.0, 0.8, MASS, DAMPING).unwrap();
        let (m, w, z, p) = (d.mass, d.natural_frequency, d.damping_ratio, d.integrator_pole);
        assert!(((d.damping + d.speed_gain) - m * (2.0 * z * w + p)).abs() < 1e-9 * m * w);
        assert!((d.speed_gain * d.position_gain - m * (w * w + 2.0 * z * w * p)).abs() < 1e-9 * m * w * w);
        assert!((d.speed_gain * d.integral_gain - m * p * w * w).abs() < 1e-9 * m * w * w * p);
        assert!((p - w * INTEGRATOR_POLE_FRACTION).abs() < 1e-12);
        // 8 Hz at zeta 0.8: w_n = 2 pi 8 / sqrt(1 - 1.28 + sqrt(0.0784 + 1)) = 57.72 rad/s.
        assert!((w - 2.0 * std::f64::consts::PI * 8.0 / (-0.28f64 + 1.0784f64.sqrt()).sqrt()).abs() < 1e-12);
        assert!((w - 57.72).abs() < 0.01, "{w}");
        // At zeta = 1/sqrt 2 the bandwidth is the natural frequency.
        assert!((natural_frequency(1.0, 0.5f64.sqrt()) - 2.0 * std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn a_steady_load_leaves_no_steady_error() {
        let design = RackLoopDesign::new(8.0, 0.8, MASS, DAMPING).unwrap();
        // A constant load, and a tyre-like spring toward centre with a constant part, from
        // rest on the command.
        let x0 = 0.01;
        let start = Closed::from([x0, 0.0, x0, 0.0, 0.0]);
        for (name, load) in [("constant", Box::new(|_: f64, _: f64| -3000.0) as Box<dyn Fn(f64, f64) -> f64>), ("spring", Box::new(|_: f64, x: f64| -2.5e5 * x - 800.0))] {
            let mut peak: f64 = 0.0;
            let end = simulate(&design, design.mass, start, |_| x0, &load, |_| f64::INFINITY, false, (1e-4, 3.0), |_, _, out| peak = peak.max(out.tracking_error.abs()));
            let error = x0 - end[0];
            assert!(error.abs() < 1e-12, "{name}: steady error {error} m after 3 s (peak {peak} m)");
            // The integrator carries the load: K_v K_i q = -F_load.
            let carried = design.speed_gain * design.integral_gain * end[4];
            assert!((carried + load(3.0, end[0])).abs() < 1e-6, "{name}: {carried}");
            assert!(peak > 1e-6, "{name}: the load did move the rack ({peak} m)");
            eprintln!("{name} load: peak error {:.3} mm, after 3 s {error:e} m", peak * 1e3);
        }
        // Started from `start`, a loaded rack at rest on its command does not move at all.
        let held = design.start(x0, 0.0, -3000.0);
        let end = simulate(&design, design.mass, Closed::from([x0, 0.0, held[0], held[1], held[2]]), |_| x0, |_, _| -3000.0, |_| f64::INFINITY, false, (1e-4, 0.5), |_, _, _| {});
        assert!((end[0] - x0).abs() < 1e-15 && end[1].abs() < 1e-12, "{end:?}");
        // Taking over a moving, loaded rack (the clutch opening mid-turn): from there the
        // designed second order toward the command, in closed form.
        let (x1, v1, command) = (0.004, 0.05, 0.006);
        let taken = design.start(x1, v1, -3000.0);
        let (w, zeta) = (design.natural_frequency, design.damping_ratio);
        let mut worst: f64 = 0.0;
        simulate(&design, design.mass, Closed::from([x1, v1, taken[0], taken[1], taken[2]]), |_| command, |_, _| -3000.0, |_| f64::INFINITY, false, (1e-4, 0.5), |t, y, _| {
            worst = worst.max((y[0] - second_order_from(w, zeta, command, (x1, v1), t)).abs());
        });
        assert!(worst < 1e-12, "{worst}");
    }

    /// The response of the designed second order to a command `target` from position `x0`
    /// and velocity `v0` (zeta < 1), in closed form.
    fn second_order_from(w: f64, zeta: f64, target: f64, (x0, v0): (f64, f64), t: f64) -> f64 {
        let wd = w * (1.0 - zeta * zeta).sqrt();
        let a = x0 - target;
        let b = (v0 + zeta * w * a) / wd;
        target + (-zeta * w * t).exp() * (a * (wd * t).cos() + b * (wd * t).sin())
    }

    #[test]
    fn under_the_force_limit_the_error_persists_and_nothing_winds_up() {
        let design = RackLoopDesign::new(8.0, 0.8, MASS, DAMPING).unwrap();
        let (w, zeta) = (design.natural_frequency, design.damping_ratio);
        let step = 0.01;
        // The limit holds for 0.3 s, far below what the designed response asks (m w^2 x* =
        // 96 kN at the start), then lets go.
        let release = 0.3;
        let h = 1e-4;
        let limit = |t: f64| if t < release - 0.5 * h { 500.0 } else { f64::INFINITY };
        let mut smallest_error = f64::INFINITY;
        let mut integral: f64 = 0.0;
        let mut all_saturated = true;
        let mut at_release = None;
        let (mut overshoot, mut worst): (f64, f64) = (0.0, 0.0);
        simulate(&design, design.mass, Closed::zeros(), |_| step, |_, _| 0.0, limit, false, (h, 1.5), |t, y, out| {
            if t < release - 0.5 * h {
                smallest_error = smallest_error.min(out.tracking_error);
                integral = integral.max(y[4].abs());
                all_saturated &= out.saturated && (out.force - 500.0).abs() < 1e-9;
                assert!((y[2] - y[0]).abs() < 1e-12, "the rack follows the governed reference: {} m", y[2] - y[0]);
            } else {
                let start = *at_release.get_or_insert((t, y[0], y[1]));
                let closed_form = second_order_from(w, zeta, step, (start.1, start.2), t - start.0);
                worst = worst.max((y[0] - closed_form).abs());
                overshoot = overshoot.max(y[0] - step);
            }
        });
        let (_, x_release, _) = at_release.unwrap();
        assert!(all_saturated, "the limit holds the force throughout");
        assert!(smallest_error > 0.5 * step, "the tracking error persists under the limit: at least {smallest_error} m");
        assert!(integral < 1e-12, "nothing in the integrator: {integral}");
        assert!(worst < 1e-9 * step, "after the limit lets go, the designed second order from where the rack is: {worst} m off");
        let textbook = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
        assert!(overshoot <= 1.05 * textbook * (step - x_release), "overshoot {overshoot} m on {} m to go", step - x_release);
        eprintln!(
            "limited to 500 N for 0.3 s: tracking error at least {:.2} mm, {:.2} mm at release; overshoot after release {:.4} mm ({:.2} % of the rest, design {:.2} %)",
            smallest_error * 1e3,
            (step - x_release) * 1e3,
            overshoot * 1e3,
            overshoot / (step - x_release) * 100.0,
            textbook * 100.0
        );
        // A persistent limit and a load: the rack gets there at the limit's pace and settles on
        // the command without steady error or overshoot.
        let mut most: f64 = 0.0;
        let mut saturated_for = 0.0;
        let end = simulate(&design, design.mass, Closed::zeros(), |_| step, |_, _| -1000.0, |_| 3000.0, false, (h, 4.0), |_, y, out| {
            most = most.max(y[0]);
            if out.saturated {
                saturated_for += h;
            }
        });
        assert!(saturated_for > 0.05, "the limit held for {saturated_for} s");
        assert!((end[0] - step).abs() < 1e-9, "{}", end[0] - step);
        assert!(most < step * (1.0 + 1.05 * textbook), "overshoot under a persistent limit {}", most / step - 1.0);
        eprintln!("limited to 3 kN against a 1 kN load: saturated {saturated_for:.3} s, overshoot {:.3} %, steady error {:e} m", (most / step - 1.0) * 100.0, end[0] - step);
        // A load beyond the limit: the rack is pushed away, the error grows, the integrator
        // does not follow it.
        let mut q_most: f64 = 0.0;
        simulate(&design, design.mass, Closed::zeros(), |_| 0.0, |_, _| -5000.0, |_| 3000.0, false, (h, 1.0), |_, y, out| {
            assert!(out.saturated || y[0].abs() < 1e-3);
            q_most = q_most.max(y[4].abs());
        });
        let holds = 3000.0 / (design.speed_gain * design.integral_gain);
        assert!(q_most <= holds * 1.001, "the integrator stops where it gives the limit: {q_most} vs {holds}");
    }

    #[test]
    fn dual_numbers_carry_the_loop_s_derivatives() {
        use crate::model::scalar::dual;
        let design = RackLoopDesign::new(8.0, 0.8, MASS, DAMPING).unwrap();
        let inputs = RackLoopInputs { command: dual(0.01, 1.0), position: dual(0.002, 0.0), velocity: dual(0.05, 0.0) };
        let state = [dual(0.004, 0.0), dual(0.1, 0.0), dual(1e-4, 0.0)];
        let out = design.control(&inputs, &state, |_| dual(1e9, 0.0));
        // dF*/dx* = m w^2 (through the reference's acceleration).
        let w = design.natural_frequency;
        assert!((out.force.eps - MASS * w * w).abs() < 1e-6 * MASS * w * w);
        let limited = design.control(&inputs, &state, |_| dual(100.0, 0.0));
        assert!(limited.saturated && limited.force.eps == 0.0 && limited.force.re == 100.0 * out.demand.re.signum());
    }

    #[test]
    fn refuses_a_bandwidth_or_damping_ratio_at_or_below_zero() {
        for (b, z, variable) in [(0.0, 0.8, "sbw.rackBandwidth"), (-1.0, 0.8, "sbw.rackBandwidth"), (f64::NAN, 0.8, "sbw.rackBandwidth"), (8.0, 0.0, "sbw.rackDampingRatio"), (8.0, -0.5, "sbw.rackDampingRatio")] {
            let e = RackLoopDesign::new(b, z, MASS, DAMPING).unwrap_err();
            assert_eq!(e.variable, variable);
            assert!(e.message.starts_with(variable), "{e}");
        }
        let slow = RackLoopDesign::new(0.1, 0.8, MASS, DAMPING).unwrap_err();
        assert!(slow.message.contains("raise the bandwidth"), "{slow}");
    }
}
