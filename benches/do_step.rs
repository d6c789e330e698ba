//! Native timing of the built FMU binary: fmi2DoStep at a 1 ms communication step on the
//! study's swept sine, beside a trivial exported call (fmi2GetTypesPlatform) timed in the
//! same run, and a count of heap allocations made inside fmi2DoStep.
//!
//! Run with `cargo bench --bench do_step`. The machine is shared and noisy: each figure is
//! the median of several rounds, and the ratio to the trivial call is what to compare.
//!
//! Allocations are counted by interposing malloc and friends in this executable (exported
//! dynamically, see build.rs), so the FMU's own calls into the C allocator are seen too.

use std::ffi::{c_char, c_void, CString};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use fmi_sys::fmi2::*;

#[path = "../tests/common/featured.rs"]
mod featured;

static COUNTING: AtomicBool = AtomicBool::new(false);
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

extern "C" {
    fn __libc_malloc(size: usize) -> *mut c_void;
    fn __libc_calloc(n: usize, size: usize) -> *mut c_void;
    fn __libc_realloc(p: *mut c_void, size: usize) -> *mut c_void;
    fn __libc_memalign(align: usize, size: usize) -> *mut c_void;
}

fn count() {
    if COUNTING.load(Ordering::Relaxed) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

#[no_mangle]
pub unsafe extern "C" fn malloc(size: usize) -> *mut c_void {
    count();
    __libc_malloc(size)
}

#[no_mangle]
pub unsafe extern "C" fn calloc(n: usize, size: usize) -> *mut c_void {
    count();
    __libc_calloc(n, size)
}

#[no_mangle]
pub unsafe extern "C" fn realloc(p: *mut c_void, size: usize) -> *mut c_void {
    count();
    __libc_realloc(p, size)
}

#[no_mangle]
pub unsafe extern "C" fn posix_memalign(out: *mut *mut c_void, align: usize, size: usize) -> i32 {
    count();
    let p = __libc_memalign(align, size);
    if p.is_null() {
        return 12; // ENOMEM
    }
    *out = p;
    0
}

#[no_mangle]
pub unsafe extern "C" fn aligned_alloc(align: usize, size: usize) -> *mut c_void {
    count();
    __libc_memalign(align, size)
}

struct Fmu {
    _library: libloading::Library,
    instantiate: unsafe extern "C" fn(fmi2String, fmi2Type, fmi2String, fmi2String, *const fmi2CallbackFunctions, fmi2Boolean, fmi2Boolean) -> fmi2Component,
    setup: unsafe extern "C" fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status,
    enter: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    exit: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    set_real: unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status,
    set_integer: unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer) -> fmi2Status,
    set_string: unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2String) -> fmi2Status,
    get_real: unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status,
    do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
    set_derivatives: unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer, *const fmi2Real) -> fmi2Status,
    types_platform: unsafe extern "C" fn() -> *const c_char,
    get_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    set_state: unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status,
    free_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    state_size: unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status,
    free: unsafe extern "C" fn(fmi2Component),
    // Model Exchange (absent from FMUs built before it, which scripts/bench_against.sh times).
    enter_continuous_time_mode: Option<unsafe extern "C" fn(fmi2Component) -> fmi2Status>,
    get_derivatives: Option<unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status>,
    directional_derivative: Option<unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
        *mut fmi2Real,
    ) -> fmi2Status>,
}

fn load(path: &std::path::Path) -> Fmu {
    unsafe {
        let library = libloading::Library::new(path).unwrap_or_else(|e| panic!("loading {}: {e}", path.display()));
        macro_rules! f {
            ($name:literal) => {
                *library.get($name).unwrap()
            };
        }
        Fmu {
            instantiate: f!(b"fmi2Instantiate"),
            setup: f!(b"fmi2SetupExperiment"),
            enter: f!(b"fmi2EnterInitializationMode"),
            exit: f!(b"fmi2ExitInitializationMode"),
            set_real: f!(b"fmi2SetReal"),
            set_integer: f!(b"fmi2SetInteger"),
            set_string: f!(b"fmi2SetString"),
            get_real: f!(b"fmi2GetReal"),
            do_step: f!(b"fmi2DoStep"),
            set_derivatives: f!(b"fmi2SetRealInputDerivatives"),
            types_platform: f!(b"fmi2GetTypesPlatform"),
            get_state: f!(b"fmi2GetFMUstate"),
            set_state: f!(b"fmi2SetFMUstate"),
            free_state: f!(b"fmi2FreeFMUstate"),
            state_size: f!(b"fmi2SerializedFMUstateSize"),
            free: f!(b"fmi2FreeInstance"),
            enter_continuous_time_mode: library.get(b"fmi2EnterContinuousTimeMode").ok().map(|f| *f),
            get_derivatives: library.get(b"fmi2GetDerivatives").ok().map(|f| *f),
            directional_derivative: library.get(b"fmi2GetDirectionalDerivative").ok().map(|f| *f),
            _library: library,
        }
    }
}

/// The GUID and the value references by name (None for a variable the FMU lacks), from
/// the packaged modelDescription.xml.
fn model_description(target: &std::path::Path) -> (String, impl Fn(&str) -> Option<u32>) {
    let xml = std::fs::read_to_string(target.join("fmu/modelDescription.xml")).expect("run cargo build --release first");
    let attribute = |text: &str, name: &str| -> String {
        let start = text.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        text[start..start + text[start..].find('"').unwrap()].to_string()
    };
    let guid = attribute(&xml, "guid");
    let lookup = move |variable: &str| -> Option<u32> {
        let at = xml.find(&format!("name=\"{variable}\""))?;
        Some(attribute(&xml[at..], "valueReference").parse().unwrap())
    };
    (guid, lookup)
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    xs[xs.len() / 2]
}

fn main() {
    // STEERING_BENCH_TARGET times the FMU of another build (scripts/bench_against.sh).
    let target = std::env::var_os("STEERING_BENCH_TARGET")
        .or_else(|| std::env::var_os("CARGO_TARGET_DIR"))
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target"));
    println!("FMU: {}", target.join("fmu-build/release/libsteering_fmu.so").display());
    let fmu = load(&target.join("fmu-build/release/libsteering_fmu.so"));
    let (guid, lookup) = model_description(&target);
    let vr = |name: &str| lookup(name).unwrap_or_else(|| panic!("no variable {name}"));
    let has_feel = lookup("assist.type").is_some();
    let (angle_vr, left_vr, right_vr) = (vr("driver.steeringWheelAngle"), vr("wheel.angleLeft"), vr("wheel.angleRight"));

    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let (name, guid) = (CString::new("bench").unwrap(), CString::new(guid).unwrap());
    let h = 1e-3;
    let steps_per_round = 100_000;
    let rounds = 7;
    let mut step_ns = Vec::new();
    let mut call_ns = Vec::new();
    let mut state_ns = Vec::new();
    let mut state_bytes = 0usize;
    let mut trivial_ns = Vec::new();
    let mut featured_ns = Vec::new();
    let mut by_wire_ns = Vec::new();
    let mut allocations = 0;
    let control;
    unsafe {
        let c = (fmu.instantiate)(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
        assert!(!c.is_null());
        assert_eq!((fmu.setup)(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status_fmi2OK);
        assert_eq!((fmu.enter)(c), fmi2Status_fmi2OK);
        assert_eq!((fmu.exit)(c), fmi2Status_fmi2OK);
        // The same swept sine with every feature on: column assist at 80 km/h with active
        // damping and return, friction at column and rack, a variable-ratio rack.
        let featured = (fmu.instantiate)(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
        assert_eq!((fmu.setup)(featured, 0, 0.0, 0.0, 0, 0.0), fmi2Status_fmi2OK);
        assert_eq!((fmu.enter)(featured), fmi2Status_fmi2OK);
        if has_feel {
            let (_, assist_type, _) = featured::FEATURED_LOCATIONS[0];
            assert_eq!((fmu.set_integer)(featured, &vr(featured::FEATURED_TYPE_VARIABLE), 1, &assist_type), fmi2Status_fmi2OK);
            for (variable, value) in featured::FEATURED_REALS {
                assert_eq!((fmu.set_real)(featured, &vr(variable), 1, &value), fmi2Status_fmi2OK, "{variable}");
            }
            // The boost map, where the FMU has one (an older build under comparison may not).
            if let Some(table) = lookup(featured::FEATURED_MAP_VARIABLE) {
                let map = featured::featured_map();
                assert_eq!((fmu.set_string)(featured, &table, 1, &map.as_ptr()), fmi2Status_fmi2OK);
            }
        }
        assert_eq!((fmu.exit)(featured), fmi2Status_fmi2OK);
        // Steer-by-wire, where the FMU has it: the speed-dependent law at 80 km/h with the
        // column cut (rack loop, rack motor, feel law, hand-wheel motor), on the same sine.
        let has_by_wire = lookup("steering.architecture").is_some();
        let by_wire = (fmu.instantiate)(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
        assert_eq!((fmu.setup)(by_wire, 0, 0.0, 0.0, 0, 0.0), fmi2Status_fmi2OK);
        assert_eq!((fmu.enter)(by_wire), fmi2Status_fmi2OK);
        if has_by_wire {
            assert_eq!((fmu.set_integer)(by_wire, &vr("steering.architecture"), 1, &1), fmi2Status_fmi2OK);
            assert_eq!((fmu.set_integer)(by_wire, &vr("sbw.ratioLaw"), 1, &1), fmi2Status_fmi2OK);
            assert_eq!((fmu.set_real)(by_wire, &vr("vehicle.speed"), 1, &(80.0 / 3.6)), fmi2Status_fmi2OK);
        }
        assert_eq!((fmu.exit)(by_wire), fmi2Status_fmi2OK);
        let mut t = 0.0;
        let mut k = 0u64;
        let mut sink = 0.0;
        for round in 0..rounds {
            // fmi2DoStep, with the input and its rate set before each step as the harness
            // does; timed alone and together with the two set calls.
            let (mut in_step, mut in_calls) = (0.0, 0.0);
            for _ in 0..steps_per_round {
                let time = k as f64 * h;
                let phase = std::f64::consts::TAU * (0.2 * time + 0.09 * time * time);
                let amplitude = 25f64.to_radians();
                let (angle, rate) = (amplitude * phase.sin(), amplitude * phase.cos() * std::f64::consts::TAU * (0.2 + 0.18 * time));
                COUNTING.store(round == 0, Ordering::Relaxed);
                let with_sets = Instant::now();
                (fmu.set_real)(c, &angle_vr, 1, &angle);
                (fmu.set_derivatives)(c, &angle_vr, 1, &1, &rate);
                let start = Instant::now();
                let status = (fmu.do_step)(c, t, h, 1);
                let end = Instant::now();
                in_step += (end - start).as_nanos() as f64;
                in_calls += (end - with_sets).as_nanos() as f64;
                COUNTING.store(false, Ordering::Relaxed);
                assert_eq!(status, fmi2Status_fmi2OK);
                t = (k + 1) as f64 * h;
                k += 1;
                let mut wheels = [0.0; 2];
                (fmu.get_real)(c, [left_vr, right_vr].as_ptr(), 2, wheels.as_mut_ptr());
                sink += wheels[0] - wheels[1];
            }
            if round == 0 {
                allocations = ALLOCATIONS.load(Ordering::Relaxed);
            }
            step_ns.push(in_step / steps_per_round as f64);
            call_ns.push(in_calls / steps_per_round as f64);
            // The featured and the steer-by-wire instances over the same inputs, timed the
            // same way: ns per step of the set calls and the step.
            let mut timed = |instance: fmi2Component| -> f64 {
                let mut elapsed = 0.0;
                for j in 0..steps_per_round as u64 {
                    let time = j as f64 * h;
                    let phase = std::f64::consts::TAU * (0.2 * time + 0.09 * time * time);
                    let amplitude = 25f64.to_radians();
                    let (angle, rate) = (amplitude * phase.sin(), amplitude * phase.cos() * std::f64::consts::TAU * (0.2 + 0.18 * time));
                    let point = (round as u64 * steps_per_round as u64 + j) as f64 * h;
                    let with_sets = Instant::now();
                    (fmu.set_real)(instance, &angle_vr, 1, &angle);
                    (fmu.set_derivatives)(instance, &angle_vr, 1, &1, &rate);
                    let status = (fmu.do_step)(instance, point, h, 1);
                    elapsed += with_sets.elapsed().as_nanos() as f64;
                    assert_eq!(status, fmi2Status_fmi2OK);
                    let mut wheels = [0.0; 2];
                    (fmu.get_real)(instance, [left_vr, right_vr].as_ptr(), 2, wheels.as_mut_ptr());
                    sink += wheels[0] - wheels[1];
                }
                elapsed / steps_per_round as f64
            };
            let in_featured = if has_feel { timed(featured) } else { 0.0 };
            let in_by_wire = if has_by_wire { timed(by_wire) } else { 0.0 };
            if has_by_wire {
                by_wire_ns.push(in_by_wire);
            }
            if has_feel {
                featured_ns.push(in_featured);
            }
            // The trivial call, timed the same way (one Instant pair per call).
            let mut in_trivial = 0.0;
            for _ in 0..steps_per_round {
                let start = Instant::now();
                let p = (fmu.types_platform)();
                in_trivial += start.elapsed().as_nanos() as f64;
                sink += p as usize as f64 * 0.0;
            }
            trivial_ns.push(in_trivial / steps_per_round as f64);
            // A get/set FMU-state round trip, into a state kept from the previous round.
            let mut saved: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!((fmu.get_state)(c, &mut saved), fmi2Status_fmi2OK);
            let mut in_state = 0.0;
            for _ in 0..steps_per_round {
                let start = Instant::now();
                (fmu.get_state)(c, &mut saved);
                (fmu.set_state)(c, saved);
                in_state += start.elapsed().as_nanos() as f64;
            }
            state_ns.push(in_state / steps_per_round as f64);
            assert_eq!((fmu.state_size)(c, saved, &mut state_bytes), fmi2Status_fmi2OK);
            assert_eq!((fmu.free_state)(c, &mut saved), fmi2Status_fmi2OK);
        }
        (fmu.free)(c);
        (fmu.free)(featured);
        (fmu.free)(by_wire);
        std::hint::black_box(sink);
        // Control: the counter does see the FMU's allocations (an instance is a Box).
        ALLOCATIONS.store(0, Ordering::Relaxed);
        COUNTING.store(true, Ordering::Relaxed);
        let other = (fmu.instantiate)(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
        COUNTING.store(false, Ordering::Relaxed);
        control = ALLOCATIONS.load(Ordering::Relaxed);
        (fmu.free)(other);
    }
    let (step, trivial, state, calls) = (median(step_ns), median(trivial_ns), median(state_ns), median(call_ns));
    println!("fmi2DoStep (h = 1 ms, swept sine, angle input with its rate): {step:.0} ns per call (median of {rounds} rounds of {steps_per_round})");
    println!("fmi2SetReal + fmi2SetRealInputDerivatives + fmi2DoStep: {calls:.0} ns per step");
    if has_feel {
        let featured = median(featured_ns);
        println!(
            "the same with every feature on (column assist with its boost map, frictions, variable ratio, the actuator): {featured:.0} ns per step, {:.2} x the manual default",
            featured / calls
        );
    }
    if !by_wire_ns.is_empty() {
        let by_wire = median(by_wire_ns);
        println!(
            "steer-by-wire (speed-dependent law at 80 km/h, the column cut: rack loop, rack motor, feel, hand-wheel motor): {by_wire:.0} ns per step, {:.2} x the manual default",
            by_wire / calls
        );
    }
    println!("fmi2GetTypesPlatform (trivial call, same timing loop): {trivial:.0} ns per call");
    println!("ratio fmi2DoStep / trivial call: {:.1}", step / trivial);
    println!("fmi2GetFMUstate + fmi2SetFMUstate round trip: {state:.0} ns ({:.2} x fmi2DoStep); serialized state: {state_bytes} bytes", state / step);
    println!("heap allocations inside {steps_per_round} fmi2DoStep calls: {allocations} (counter control: fmi2Instantiate made {control})");
    // Issue 11: the angle input, its derivative and the step at 1 ms, manual default.
    println!("target: at most 300 ns for fmi2SetReal + fmi2SetRealInputDerivatives + fmi2DoStep: {}", if calls <= 300.0 { "met" } else { "NOT met" });
    if lookup("der(steeringWheel.angle)").is_some() {
        model_exchange_costs(&fmu, &name, &guid, &callbacks, &vr);
    }
}

/// Model Exchange: what one evaluation of the state derivatives costs beside one
/// directional derivative (a column of the Jacobian) and the whole Jacobian of the
/// derivatives over the 7 states and 6 Real inputs, at a state off rest in torque input.
fn model_exchange_costs(fmu: &Fmu, name: &CString, guid: &CString, callbacks: &fmi2CallbackFunctions, vr: &impl Fn(&str) -> u32) {
    const STATES: [&str; 7] =
        ["steeringWheel.angle", "steeringWheel.speed", "column.angle", "column.speed", "rack.position", "rack.velocity", "assist.laggedTorque"];
    const INPUTS: [&str; 6] =
        ["driver.steeringWheelAngle", "driver.steeringWheelTorque", "kingpin.momentLeft", "kingpin.momentRight", "vehicle.speed", "assist.torqueExternal"];
    let derivatives: Vec<u32> = STATES.iter().map(|s| vr(&format!("der({s})"))).collect();
    let knowns: Vec<u32> = STATES.iter().chain(INPUTS.iter()).map(|s| vr(s)).collect();
    let calls = 100_000;
    let (mut plain, mut column, mut jacobian) = (Vec::new(), Vec::new(), Vec::new());
    let (Some(enter_continuous_time_mode), Some(get_derivatives), Some(directional_derivative)) =
        (fmu.enter_continuous_time_mode, fmu.get_derivatives, fmu.directional_derivative)
    else {
        return;
    };
    unsafe {
        let c = (fmu.instantiate)(name.as_ptr(), fmi2Type_fmi2ModelExchange, guid.as_ptr(), std::ptr::null(), callbacks, 0, 0);
        assert!(!c.is_null());
        assert_eq!((fmu.setup)(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status_fmi2OK);
        assert_eq!((fmu.enter)(c), fmi2Status_fmi2OK);
        assert_eq!((fmu.set_integer)(c, &vr("driver.mode"), 1, &2), fmi2Status_fmi2OK);
        for (variable, value) in [("driver.steeringWheelTorque", 2.0), ("kingpin.momentLeft", -20.0), ("kingpin.momentRight", -20.0)] {
            assert_eq!((fmu.set_real)(c, &vr(variable), 1, &value), fmi2Status_fmi2OK);
        }
        assert_eq!((fmu.exit)(c), fmi2Status_fmi2OK);
        assert_eq!(enter_continuous_time_mode(c), fmi2Status_fmi2OK);
        let (mut dx, mut sink) = ([0.0; 7], 0.0);
        for _ in 0..7 {
            let start = Instant::now();
            for _ in 0..calls {
                get_derivatives(c, dx.as_mut_ptr(), 7);
                sink += dx[5];
            }
            plain.push(start.elapsed().as_nanos() as f64 / calls as f64);
            let start = Instant::now();
            for _ in 0..calls {
                directional_derivative(c, derivatives.as_ptr(), 7, &knowns[4], 1, &1.0, dx.as_mut_ptr());
                sink += dx[5];
            }
            column.push(start.elapsed().as_nanos() as f64 / calls as f64);
            let start = Instant::now();
            for _ in 0..calls / 10 {
                for known in &knowns {
                    directional_derivative(c, derivatives.as_ptr(), 7, known, 1, &1.0, dx.as_mut_ptr());
                    sink += dx[5];
                }
            }
            jacobian.push(start.elapsed().as_nanos() as f64 / (calls / 10) as f64);
        }
        std::hint::black_box(sink);
        (fmu.free)(c);
    }
    let (plain, column, jacobian) = (median(plain), median(column), median(jacobian));
    println!("Model Exchange: fmi2GetDerivatives {plain:.0} ns; one directional derivative (7 derivatives along one known) {column:.0} ns ({:.1} x); the Jacobian of the derivatives over 7 states and 6 inputs (13 calls) {jacobian:.0} ns ({:.1} x)", column / plain, jacobian / plain);
}
