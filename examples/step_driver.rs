//! A small driver for counting instructions per step with callgrind: loads the built FMU
//! binary and runs `STEPS` communication steps of 1 ms through the C interface, as
//! benches/do_step.rs does, with the swept sine's inputs computed before the loop.
//!
//! ```sh
//! cargo build --release --example step_driver
//! valgrind --tool=callgrind target/release/examples/step_driver step 10000
//! ```
//!
//! The loop is one of
//! - `step`: fmi2SetReal + fmi2SetRealInputDerivatives + fmi2DoStep (the manual default),
//! - `get`: the same, then fmi2GetReal of the two wheel angles,
//! - `featured`: `step` with every steering-feel feature on (column assist with the
//!   column-EPS preset's boost map, frictions, a variable-ratio rack, the whole actuator),
//! - `by-wire`: `step` in steer-by-wire as benches/do_step.rs times it (the speed-dependent
//!   law at 80 km/h, the column cut: rack loop, rack motor, feel, hand-wheel motor),
//! - `all`: `step`, then fmi2GetReal of every Real output.
//!
//! Instructions per step are the difference of two runs' totals over their difference in
//! steps (the set-up cancels). STEERING_BENCH_TARGET picks another build's target folder.

use std::ffi::CString;

use fmi_sys::fmi2::*;

#[path = "../tests/common/featured.rs"]
mod featured;

/// Communication step, s.
const STEP: f64 = 1e-3;
/// Amplitude of the swept sine, deg.
const AMPLITUDE_DEG: f64 = 25.0;
/// Start frequency of the sweep, Hz, and its rate of increase, Hz/s (the phase is
/// 2 pi (f0 t + rate t^2 / 2)).
const START_FREQUENCY: f64 = 0.2;
const SWEEP_RATE: f64 = 0.18;
/// The inputs computed whatever the number of steps (at least scripts/instructions.sh's
/// longer run).
const INPUTS: usize = 20_000;

type SetReal = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status;
type GetReal = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status;
type SetInteger = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer) -> fmi2Status;
type SetDerivatives = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer, *const fmi2Real) -> fmi2Status;
type DoStep = unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;

/// The value of attribute `name` in the first element of `text` that has it.
fn attribute(text: &str, name: &str) -> String {
    let start = text.find(&format!("{name}=\"")).expect("attribute") + name.len() + 2;
    text[start..start + text[start..].find('"').unwrap()].to_string()
}

/// The swept sine's angle (rad) and rate (rad/s) at step `k`.
fn input(k: usize) -> (f64, f64) {
    let time = k as f64 * STEP;
    let phase = std::f64::consts::TAU * (START_FREQUENCY * time + 0.5 * SWEEP_RATE * time * time);
    let amplitude = AMPLITUDE_DEG.to_radians();
    (amplitude * phase.sin(), amplitude * phase.cos() * std::f64::consts::TAU * (START_FREQUENCY + SWEEP_RATE * time))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map_or("step", String::as_str).to_string();
    let steps: usize = args.get(2).map_or(10_000, |s| s.parse().expect("STEPS"));
    let target = std::env::var_os("STEERING_BENCH_TARGET")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target"));
    let xml = std::fs::read_to_string(target.join("fmu/modelDescription.xml")).expect("build the FMU first");
    let vr = |variable: &str| -> u32 {
        let at = xml.find(&format!("name=\"{variable}\"")).unwrap_or_else(|| panic!("no variable {variable}"));
        attribute(&xml[at..], "valueReference").parse().unwrap()
    };
    let outputs: Vec<u32> = xml
        .split("<ScalarVariable")
        .skip(1)
        .filter(|v| v.contains("causality=\"output\"") && v.contains("<Real"))
        .map(|v| attribute(v, "valueReference").parse().unwrap())
        .collect();
    // The inputs of a fixed number of steps whatever `steps` is, so that computing them (a
    // sine and a cosine each) cancels in the difference of two runs with the set-up.
    let inputs: Vec<(f64, f64)> = (0..steps.max(INPUTS)).map(input).collect();
    unsafe {
        let library = libloading::Library::new(target.join("fmu-build/release/libsteering_fmu.so")).expect("load the FMU");
        let instantiate: libloading::Symbol<
            unsafe extern "C" fn(fmi2String, fmi2Type, fmi2String, fmi2String, *const fmi2CallbackFunctions, fmi2Boolean, fmi2Boolean) -> fmi2Component,
        > = library.get(b"fmi2Instantiate").unwrap();
        let setup: libloading::Symbol<unsafe extern "C" fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status> =
            library.get(b"fmi2SetupExperiment").unwrap();
        let enter: libloading::Symbol<unsafe extern "C" fn(fmi2Component) -> fmi2Status> = library.get(b"fmi2EnterInitializationMode").unwrap();
        let exit: libloading::Symbol<unsafe extern "C" fn(fmi2Component) -> fmi2Status> = library.get(b"fmi2ExitInitializationMode").unwrap();
        let set_real: libloading::Symbol<SetReal> = library.get(b"fmi2SetReal").unwrap();
        let set_integer: libloading::Symbol<SetInteger> = library.get(b"fmi2SetInteger").unwrap();
        let set_string: libloading::Symbol<unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2String) -> fmi2Status> =
            library.get(b"fmi2SetString").unwrap();
        let get_real: libloading::Symbol<GetReal> = library.get(b"fmi2GetReal").unwrap();
        let set_derivatives: libloading::Symbol<SetDerivatives> = library.get(b"fmi2SetRealInputDerivatives").unwrap();
        let do_step: libloading::Symbol<DoStep> = library.get(b"fmi2DoStep").unwrap();
        let callbacks = fmi2CallbackFunctions { logger: None, allocateMemory: None, freeMemory: None, stepFinished: None, componentEnvironment: std::ptr::null_mut() };
        let (name, guid) = (CString::new("driver").unwrap(), CString::new(attribute(&xml, "guid")).unwrap());
        let c = instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
        assert!(!c.is_null());
        assert_eq!(setup(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status_fmi2OK);
        assert_eq!(enter(c), fmi2Status_fmi2OK);
        if mode == "featured" {
            let (_, assist_type, _) = featured::FEATURED_LOCATIONS[0];
            assert_eq!(set_integer(c, &vr(featured::FEATURED_TYPE_VARIABLE), 1, &assist_type), fmi2Status_fmi2OK);
            for (variable, value) in featured::FEATURED_REALS {
                assert_eq!(set_real(c, &vr(variable), 1, &value), fmi2Status_fmi2OK, "{variable}");
            }
            if xml.contains(&format!("name=\"{}\"", featured::FEATURED_MAP_VARIABLE)) {
                let map = featured::featured_map();
                assert_eq!(set_string(c, &vr(featured::FEATURED_MAP_VARIABLE), 1, &map.as_ptr()), fmi2Status_fmi2OK);
            }
        }
        if mode == "by-wire" {
            assert_eq!(set_integer(c, &vr("steering.architecture"), 1, &1), fmi2Status_fmi2OK);
            assert_eq!(set_integer(c, &vr("sbw.ratioLaw"), 1, &1), fmi2Status_fmi2OK);
            assert_eq!(set_real(c, &vr("vehicle.speed"), 1, &(80.0 / 3.6)), fmi2Status_fmi2OK);
        }
        assert_eq!(exit(c), fmi2Status_fmi2OK);
        let (angle_vr, wheels) = (vr("driver.steeringWheelAngle"), [vr("wheel.angleLeft"), vr("wheel.angleRight")]);
        let read: &[u32] = match mode.as_str() {
            "get" => &wheels,
            "all" => &outputs,
            _ => &[],
        };
        let mut values = vec![0.0; read.len()];
        let mut sink = 0.0;
        for (k, (angle, rate)) in inputs.iter().take(steps).enumerate() {
            set_real(c, &angle_vr, 1, angle);
            set_derivatives(c, &angle_vr, 1, &1, rate);
            assert_eq!(do_step(c, k as f64 * STEP, STEP, 1), fmi2Status_fmi2OK);
            if !read.is_empty() {
                get_real(c, read.as_ptr(), read.len(), values.as_mut_ptr());
                sink += values[0];
            }
        }
        println!("{mode}: {steps} steps, sink {sink}");
    }
}
