//! Accuracy of the time integration on the study's swept-sine manoeuvre, through the
//! physics core exactly as the FMU steps it: 1 ms communication steps, the steering-wheel
//! angle extrapolated with its backward-difference rate, kingpin moments from a linear
//! aligning stiffness exchanged at each communication point.
//!
//! The truth is the same co-simulation with internal steps of 1 microsecond.

use steering_fmu::model::integrator::substeps;
use steering_fmu::model::{Drive, KingpinMoments, Parameters, SteeringSystem};

const STEP: f64 = 1e-3;
const DURATION: f64 = 10.0;
/// Self-aligning moment per wheel per rad of wheel angle (about a 50 kN/rad tyre with
/// 45 mm of trail), N.m/rad.
const ALIGNING_STIFFNESS: f64 = 2250.0;

/// Swept sine, 25 deg amplitude, frequency rising linearly from 0.2 Hz to 2 Hz.
fn steering_wheel_angle(t: f64) -> f64 {
    let (f0, f1) = (0.2, 2.0);
    25f64.to_radians() * (std::f64::consts::TAU * (f0 * t + 0.5 * (f1 - f0) / DURATION * t * t)).sin()
}

/// Left and right wheel angles at every communication point.
fn run(system: &SteeringSystem, substeps: usize) -> Vec<(f64, f64)> {
    let mut state = system.rest_state(0.0, &KingpinMoments::default()).unwrap();
    let mut previous = 0.0;
    let mut moments = KingpinMoments::default();
    let n = (DURATION / STEP).round() as usize;
    let mut wheels = Vec::with_capacity(n);
    for k in 0..n {
        let angle = steering_wheel_angle(k as f64 * STEP);
        let drive = Drive::Angle { angle, speed: (angle - previous) / STEP, acceleration: 0.0 };
        previous = angle;
        let out = system.outputs(&state, drive, &moments);
        wheels.push((out.wheel_angle_left, out.wheel_angle_right));
        moments = KingpinMoments::new(-ALIGNING_STIFFNESS * out.wheel_angle_left, -ALIGNING_STIFFNESS * out.wheel_angle_right);
        state = system.step_with_substeps(&state, drive, &moments, STEP, substeps).unwrap();
    }
    wheels
}

fn max_difference(a: &[(f64, f64)], b: &[(f64, f64)]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x.0 - y.0).abs().max((x.1 - y.1).abs())).fold(0.0, f64::max)
}

#[test]
fn swept_sine_wheel_angles_within_1e_7_rad_of_microsecond_reference_and_fourth_order() {
    let system = Parameters::default().build().unwrap();
    let reference = run(&system, 1000);
    // The FMU takes one internal step per 1 ms communication step: `coarse` is what it does.
    assert_eq!(substeps(STEP, system.max_internal_step()), 1);
    let coarse = run(&system, 1);
    let fine = run(&system, 2);
    let (e1, e2) = (max_difference(&coarse, &reference), max_difference(&fine, &reference));
    let peak = reference.iter().map(|w| w.0.abs()).fold(0.0, f64::max);
    assert!(peak > 0.02, "the manoeuvre steers the wheels ({peak} rad)");
    assert!(e1 < 1e-7, "wheel angles {e1:e} rad from the reference at a 1 ms internal step");
    let order = (e1 / e2).log2();
    assert!((order - 4.0).abs() < 0.5, "observed order {order} ({e1:e} -> {e2:e})");
}
