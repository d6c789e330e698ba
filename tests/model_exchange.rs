//! FMI 2.0 Model Exchange and the directional derivatives of both interfaces, through the
//! built .fmu's C functions:
//! - every directional derivative (state derivatives and outputs over states and inputs in
//!   Model Exchange, outputs over inputs in Co-Simulation) against central differences of
//!   the FMU's own values at random states, for the manual system, an assisted one with
//!   friction and a variable-ratio one, in torque and in angle input;
//! - the ModelStructure is true: a known a derivative or an output does not list has a
//!   zero partial derivative at every one of those points;
//! - refused states (NaN, a rack outside the linkage's reach) are Discard and change
//!   nothing; a saved state continues bit for bit.

#![cfg(all(target_os = "linux", any(target_arch = "x86_64", target_arch = "aarch64")))]

mod common;

use std::ptr;

use common::*;
use fmi_sys::fmi2::*;

const STATE_NAMES: [&str; 7] =
    ["steeringWheel.angle", "steeringWheel.speed", "column.angle", "column.speed", "rack.position", "rack.velocity", "assist.laggedTorque"];
const INPUTS: [&str; 6] = [
    "driver.steeringWheelAngle",
    "driver.steeringWheelTorque",
    "kingpin.momentLeft",
    "kingpin.momentRight",
    "vehicle.speed",
    "assist.torqueExternal",
];

/// The three systems: the study's manual one, column EPS with friction and an assist lag,
/// and a variable-ratio rack with rack friction.
fn systems() -> Vec<(&'static str, Vec<(&'static str, f64)>)> {
    vec![
        ("manual", vec![]),
        (
            "column EPS with friction",
            vec![
                ("assist.type", f64::NAN), // set as Integer below
                ("assist.timeConstant", 0.01),
                ("column.frictionTorque", 0.3),
                ("rack.frictionForce", 150.0),
            ],
        ),
        (
            "variable ratio",
            vec![("gear.pinionRadiusEnd", 0.0065), ("gear.variableRatioStart", 0.01), ("gear.variableRatioEnd", 0.03), ("rack.frictionForce", 100.0)],
        ),
    ]
}

/// splitmix64, for reproducible random points.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [-1, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// An instance of `fmu_type` initialised with `values`; assist.type (NaN in the list)
/// is set to 1 (column) as an Integer.
fn started<'a>(fmu: &'a Fmu, fmu_type: fmi2Type, values: &[(&str, f64)], mode: i32) -> Instance<'a> {
    let mut i = fmu.instance_of("me", fmu_type);
    i.assert_ok(i.setup(0.0), "setup");
    i.assert_ok(i.enter(), "enter");
    for &(name, value) in values {
        let status = if value.is_nan() {
            ffi!(fmu, fmi2SetInteger(i.c, &fmu.vr(name), 1, &1))
        } else {
            i.set(name, value)
        };
        i.assert_ok(status, name);
    }
    i.assert_ok(ffi!(fmu, fmi2SetInteger(i.c, &fmu.vr("driver.mode"), 1, &mode)), "driver.mode");
    i.assert_ok(i.exit(), "exit");
    i.time = 0.0;
    i
}

fn model_exchange<'a>(fmu: &'a Fmu, values: &[(&str, f64)], mode: i32) -> Instance<'a> {
    let i = started(fmu, fmi2Type_fmi2ModelExchange, values, mode);
    i.assert_ok(ffi!(fmu, fmi2EnterContinuousTimeMode(i.c)), "fmi2EnterContinuousTimeMode");
    i
}

fn states(i: &Instance) -> [f64; 7] {
    let mut x = [0.0; 7];
    i.assert_ok(ffi!(i.fmu, fmi2GetContinuousStates(i.c, x.as_mut_ptr(), 7)), "fmi2GetContinuousStates");
    x
}

fn set_states(i: &Instance, x: &[f64; 7]) -> fmi2Status {
    ffi!(i.fmu, fmi2SetContinuousStates(i.c, x.as_ptr(), 7))
}

fn derivatives(i: &Instance) -> [f64; 7] {
    let mut dx = [0.0; 7];
    i.assert_ok(ffi!(i.fmu, fmi2GetDerivatives(i.c, dx.as_mut_ptr(), 7)), "fmi2GetDerivatives");
    dx
}

/// The unknowns of a directional derivative: every output, and in Model Exchange every
/// state derivative.
fn unknowns(fmu: &Fmu, model_exchange: bool) -> Vec<String> {
    let mut names = fmu.outputs.clone();
    if model_exchange {
        names.extend(STATE_NAMES.iter().map(|s| format!("der({s})")));
    }
    names
}

/// The unknowns' values now.
fn values(i: &Instance, names: &[String]) -> Vec<f64> {
    names.iter().map(|n| i.get(n)).collect()
}

fn directional(i: &Instance, unknowns: &[String], known: &str) -> Vec<f64> {
    let vrs: Vec<u32> = unknowns.iter().map(|n| i.fmu.vr(n)).collect();
    let mut out = vec![f64::NAN; vrs.len()];
    let status = ffi!(i.fmu, fmi2GetDirectionalDerivative(i.c, vrs.as_ptr(), vrs.len(), &i.fmu.vr(known), 1, &1.0, out.as_mut_ptr()));
    i.assert_ok(status, "fmi2GetDirectionalDerivative");
    out
}

/// A known's perturbation for the differences: 1e-4 of its range in a manoeuvre.
/// Richardson's extrapolation of two central differences (below) leaves a truncation error
/// of order h^4, some 1e-16 of the range, and a rounding error near 1e-12.
fn step_of(known: &str, value: f64) -> f64 {
    let range: f64 = match known {
        "rack.position" => 0.05,
        "rack.velocity" => 0.1,
        "kingpin.momentLeft" | "kingpin.momentRight" => 50.0,
        "vehicle.speed" => 20.0,
        _ => 1.0,
    };
    1e-4 * range.max(value.abs())
}

/// Sets known `name` to `value` (a state or an input).
fn set_known(i: &Instance, name: &str, value: f64, model_exchange: bool) {
    match STATE_NAMES.iter().position(|s| *s == name) {
        Some(k) if model_exchange => {
            let mut x = states(i);
            x[k] = value;
            i.assert_ok(set_states(i, &x), "fmi2SetContinuousStates");
        }
        _ => i.assert_ok(i.set(name, value), name),
    }
}

fn known_value(i: &Instance, name: &str, model_exchange: bool) -> f64 {
    match STATE_NAMES.iter().position(|s| *s == name) {
        Some(k) if model_exchange => states(i)[k],
        _ => i.get(name),
    }
}

/// What the comparison found over a run of points.
#[derive(Default)]
struct Tally {
    /// The largest relative error of an analytic derivative against the differences.
    worst: f64,
    compared: usize,
    /// Entries whose difference stencil spans a kink.
    kinks: usize,
}

/// Checks one point: every analytic derivative against Richardson-extrapolated central
/// differences (where the stencil is smooth), and every partial derivative the
/// ModelStructure says is zero is exactly zero.
fn check_point(i: &Instance, model_exchange: bool, tally: &mut Tally, untrue: &mut Vec<String>) {
    let unknowns = unknowns(i.fmu, model_exchange);
    let knowns: Vec<&str> = if model_exchange { STATE_NAMES.iter().chain(INPUTS.iter()).copied().collect() } else { INPUTS.to_vec() };
    let mut columns = Vec::new();
    for &known in &knowns {
        let analytic = directional(i, &unknowns, known);
        let at = known_value(i, known, model_exchange);
        let h = step_of(known, at);
        let central = |h: f64| -> Vec<f64> {
            set_known(i, known, at + h, model_exchange);
            let up = values(i, &unknowns);
            set_known(i, known, at - h, model_exchange);
            let down = values(i, &unknowns);
            set_known(i, known, at, model_exchange);
            up.iter().zip(&down).map(|(u, d)| (u - d) / (2.0 * h)).collect()
        };
        let (coarse, fine) = (central(h), central(0.5 * h));
        let fd: Vec<f64> = coarse.iter().zip(&fine).map(|(c, f)| (4.0 * f - c) / 3.0).collect();
        // Where the two differences disagree beyond their truncation error, the stencil
        // spans a kink (an end stop's contact, friction's stick-slip switch): no derivative
        // to compare with there.
        let smooth: Vec<bool> = coarse.iter().zip(&fine).map(|(c, f)| (c - f).abs() <= 1e-7 * c.abs().max(f.abs()).max(1e-9)).collect();
        columns.push((known, analytic, fd, smooth));
    }
    for (row, unknown) in unknowns.iter().enumerate() {
        // The row's scale: its largest partial derivative, times the known's perturbation
        // scale, so the error is relative to what the row's entries contribute.
        let scale = columns.iter().map(|(_, a, fd, _)| a[row].abs().max(fd[row].abs())).fold(0.0, f64::max);
        let listed = i.fmu.dependencies.iter().find(|(n, _)| n == unknown).map(|(_, d)| d.clone());
        for (known, analytic, fd, smooth) in &columns {
            if smooth[row] {
                // Relative to the entry, or to a millionth of the row's largest entry, or
                // (for a row that is zero to rounding, as friction in sliding) to 1e-8.
                let error = (analytic[row] - fd[row]).abs() / fd[row].abs().max(1e-6 * scale).max(1e-8);
                tally.worst = tally.worst.max(error);
                tally.compared += 1;
                assert!(error <= 1e-5, "d {unknown} / d {known}: analytic {} vs central difference {}", analytic[row], fd[row]);
            } else {
                tally.kinks += 1;
            }
            if let Some(listed) = &listed {
                let is_listed = listed.iter().any(|d| d == known);
                if !is_listed && analytic[row] != 0.0 {
                    untrue.push(format!("{unknown} depends on {known} ({}) but the ModelStructure does not list it", analytic[row]));
                }
            }
        }
    }
}

/// Random points near a steering manoeuvre's: inputs anywhere in a manoeuvre's range,
/// states off their rest values.
fn randomise(i: &Instance, rng: &mut Rng, model_exchange: bool) {
    i.assert_ok(i.set("driver.steeringWheelTorque", 4.0 * rng.unit()), "torque");
    i.assert_ok(i.set("kingpin.momentLeft", 40.0 * rng.unit()), "moment");
    i.assert_ok(i.set("kingpin.momentRight", 40.0 * rng.unit()), "moment");
    i.assert_ok(i.set("vehicle.speed", 15.0 + 10.0 * rng.unit()), "speed");
    i.assert_ok(i.set("assist.torqueExternal", rng.unit()), "external");
    if model_exchange {
        let mut x = states(i);
        let spread = [0.05, 0.5, 0.05, 0.5, 0.5e-3, 0.01, 0.5];
        for (x, s) in x.iter_mut().zip(spread) {
            *x += s * rng.unit();
        }
        i.assert_ok(set_states(i, &x), "fmi2SetContinuousStates");
    }
}

#[test]
fn directional_derivatives_match_central_differences_and_the_model_structure_is_true() {
    let fmu = Fmu::load();
    let mut rng = Rng(0x00d1_ec7);
    let mut untrue = Vec::new();
    for (label, values) in systems() {
        for mode in [1, 2] {
            for model_exchange in [true, false] {
                let mut tally = Tally::default();
                let fmu_type = if model_exchange { fmi2Type_fmi2ModelExchange } else { fmi2Type_fmi2CoSimulation };
                let mut i = started(&fmu, fmu_type, &values, mode);
                if model_exchange {
                    i.assert_ok(ffi!(fmu, fmi2EnterContinuousTimeMode(i.c)), "fmi2EnterContinuousTimeMode");
                }
                i.assert_ok(i.set("driver.steeringWheelAngle", 0.3), "angle");
                for _ in 0..8 {
                    randomise(&i, &mut rng, model_exchange);
                    if !model_exchange {
                        // Co-Simulation reaches its random state by stepping.
                        for _ in 0..50 {
                            i.step(H);
                        }
                    }
                    check_point(&i, model_exchange, &mut tally, &mut untrue);
                }
                println!(
                    "{label}, mode {mode}, {}: {} partial derivatives compared, largest relative error {:.2e}; {} stencils across a kink",
                    if model_exchange { "ME" } else { "CS" },
                    tally.compared,
                    tally.worst,
                    tally.kinks
                );
                assert!(tally.kinks * 20 <= tally.compared, "kinks are rare: {} of {}", tally.kinks, tally.compared);
            }
        }
    }
    assert!(untrue.is_empty(), "{untrue:#?}");
}

#[test]
fn refused_states_are_discarded_and_change_nothing() {
    let fmu = Fmu::load();
    let i = model_exchange(&fmu, &[], 2);
    let before = states(&i);
    let mut x = before;
    x[1] = f64::NAN;
    i.assert_discard(set_states(&i, &x), &["steeringWheel.speed", "NaN"]);
    assert_eq!(states(&i), before);
    x = before;
    x[4] = 0.5;
    i.assert_discard(set_states(&i, &x), &["rack.position = 0.5", "reaches only"]);
    assert_eq!(states(&i), before);
    // Wrong lengths and null pointers are errors that name the count.
    let status = ffi!(fmu, fmi2SetContinuousStates(i.c, x.as_ptr(), 6));
    i.assert_error(status, &["nx = 6", "7 continuous states"]);
}

#[test]
fn co_simulation_functions_are_refused_in_model_exchange_and_back() {
    let fmu = Fmu::load();
    let mut i = model_exchange(&fmu, &[], 2);
    let status = i.do_step(0.0, H);
    i.assert_error(status, &["fmi2DoStep", "not allowed"]);
    let cs = started(&fmu, fmi2Type_fmi2CoSimulation, &[], 2);
    let mut dx = [0.0; 7];
    let status = ffi!(fmu, fmi2GetDerivatives(cs.c, dx.as_mut_ptr(), 7));
    cs.assert_error(status, &["fmi2GetDerivatives", "not allowed"]);
}

#[test]
fn a_saved_state_continues_bit_for_bit() {
    let fmu = Fmu::load();
    let values = [("column.frictionTorque", 0.3), ("rack.frictionForce", 150.0)];
    let i = model_exchange(&fmu, &values, 2);
    i.assert_ok(i.set("driver.steeringWheelTorque", 3.0), "torque");
    // Explicit Euler by hand: enough to move the states and the friction anchors.
    let run = |steps: usize| {
        for _ in 0..steps {
            let (x, dx) = (states(&i), derivatives(&i));
            let next: Vec<f64> = x.iter().zip(dx).map(|(x, d)| x + 1e-4 * d).collect();
            i.assert_ok(set_states(&i, &next.try_into().unwrap()), "set");
            let (mut enter, mut terminate) = (1, 1);
            i.assert_ok(ffi!(fmu, fmi2CompletedIntegratorStep(i.c, 1, &mut enter, &mut terminate)), "completed");
            assert_eq!((enter, terminate), (0, 0));
        }
        (states(&i), i.get("wheel.angleMean"), i.get("friction.columnTorque"))
    };
    run(100);
    let mut saved: fmi2FMUstate = ptr::null_mut();
    i.assert_ok(ffi!(fmu, fmi2GetFMUstate(i.c, &mut saved)), "get state");
    let mut size = 0;
    i.assert_ok(ffi!(fmu, fmi2SerializedFMUstateSize(i.c, saved, &mut size)), "size");
    let mut blob = vec![0 as fmi2Byte; size];
    i.assert_ok(ffi!(fmu, fmi2SerializeFMUstate(i.c, saved, blob.as_mut_ptr(), size)), "serialize");
    let first = run(100);
    let mut restored: fmi2FMUstate = ptr::null_mut();
    i.assert_ok(ffi!(fmu, fmi2DeSerializeFMUstate(i.c, blob.as_ptr(), size, &mut restored)), "deserialize");
    i.assert_ok(ffi!(fmu, fmi2SetFMUstate(i.c, restored)), "set state");
    let again = run(100);
    assert_eq!(first.0.map(f64::to_bits), again.0.map(f64::to_bits));
    assert_eq!(first.1.to_bits(), again.1.to_bits());
    assert_eq!(first.2.to_bits(), again.2.to_bits());
    for mut s in [saved, restored] {
        i.assert_ok(ffi!(fmu, fmi2FreeFMUstate(i.c, &mut s)), "free");
    }
    // A Co-Simulation instance refuses a Model Exchange state.
    let cs = started(&fmu, fmi2Type_fmi2CoSimulation, &[], 2);
    let mut foreign: fmi2FMUstate = ptr::null_mut();
    cs.assert_ok(ffi!(fmu, fmi2DeSerializeFMUstate(cs.c, blob.as_ptr(), size, &mut foreign)), "deserialize");
    let status = ffi!(fmu, fmi2SetFMUstate(cs.c, foreign));
    cs.assert_error(status, &["Fmi2ModelExchange", "Fmi2CoSimulation"]);
    let keeper = fmu.instance("keeper");
    assert_eq!(ffi!(fmu, fmi2FreeFMUstate(keeper.c, &mut foreign)), OK);
}
