//! A trivial FMI 2.0 Co-Simulation FMU: the Van der Pol oscillator
//! x0' = x1, x1' = mu (1 - x0^2) x1 - x0, stepped by forward Euler in fixed internal
//! steps of 1e-3 inside `fmi2DoStep`. Value references: 0 = x0, 1 = x1 (outputs),
//! 2 = mu (input). It is the yardstick of `scripts/bench_fmpy.py`, so it checks only
//! what is cheap (null pointers, value references) and nothing else. Every fmi2
//! function fmpy's FMU2Slave binds is exported; those the bench does not use return
//! fmi2Error.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::ffi::{c_char, c_int, c_void};

type Component = *mut c_void;
type Status = c_int;
const OK: Status = 0;
const ERROR: Status = 3;
const H: f64 = 1e-3;

struct Instance {
    x: [f64; 2],
    mu: f64,
    time: f64,
}

unsafe fn instance<'a>(c: Component) -> Option<&'a mut Instance> {
    (c as *mut Instance).as_mut()
}

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2Instantiate(
    _name: *const c_char,
    kind: c_int,
    _guid: *const c_char,
    _resources: *const c_char,
    _callbacks: *const c_void,
    _visible: c_int,
    _logging: c_int,
) -> Component {
    if kind != 1 {
        return std::ptr::null_mut(); // Co-Simulation only
    }
    Box::into_raw(Box::new(Instance { x: [2.0, 0.0], mu: 1.0, time: 0.0 })) as Component
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
    if !c.is_null() {
        drop(Box::from_raw(c as *mut Instance));
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Component, _tol_defined: c_int, _tol: f64, start: f64, _stop_defined: c_int, _stop: f64,
) -> Status {
    match instance(c) {
        Some(m) => {
            m.time = start;
            OK
        }
        None => ERROR,
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Component) -> Status {
    if c.is_null() { ERROR } else { OK }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Component) -> Status {
    if c.is_null() { ERROR } else { OK }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Component) -> Status {
    if c.is_null() { ERROR } else { OK }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(c: Component, vr: *const u32, n: usize, value: *mut f64) -> Status {
    let Some(m) = instance(c) else { return ERROR };
    if n > 0 && (vr.is_null() || value.is_null()) {
        return ERROR;
    }
    for i in 0..n {
        *value.add(i) = match *vr.add(i) {
            0 => m.x[0],
            1 => m.x[1],
            2 => m.mu,
            _ => return ERROR,
        };
    }
    OK
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(c: Component, vr: *const u32, n: usize, value: *const f64) -> Status {
    let Some(m) = instance(c) else { return ERROR };
    if n > 0 && (vr.is_null() || value.is_null()) {
        return ERROR;
    }
    for i in 0..n {
        let v = *value.add(i);
        match *vr.add(i) {
            0 => m.x[0] = v,
            1 => m.x[1] = v,
            2 => m.mu = v,
            _ => return ERROR,
        }
    }
    OK
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(c: Component, t: f64, step: f64, _no_set_prior: c_int) -> Status {
    let Some(m) = instance(c) else { return ERROR };
    let end = t + step;
    let [mut x0, mut x1] = m.x;
    let mut now = t;
    // Fixed internal steps of H; the last one is shortened to land on the end point.
    while now < end - 1e-6 * H {
        let h = H.min(end - now);
        let dx1 = m.mu * (1.0 - x0 * x0) * x1 - x0;
        x0 += h * x1;
        x1 += h * dx1;
        now += h;
    }
    m.x = [x0, x1];
    m.time = end;
    OK
}

// What the bench does not use: bound by fmpy, never called here.
macro_rules! unsupported {
    ($($name:ident($($arg:ty),*);)*) => {$(
        #[no_mangle]
        pub extern "C" fn $name($(_: $arg),*) -> Status { ERROR }
    )*};
}

unsupported! {
    fmi2SetDebugLogging(Component, c_int, usize, *const c_void);
    fmi2Reset(Component);
    fmi2GetInteger(Component, *const u32, usize, *mut c_int);
    fmi2GetBoolean(Component, *const u32, usize, *mut c_int);
    fmi2GetString(Component, *const u32, usize, *mut c_void);
    fmi2SetInteger(Component, *const u32, usize, *const c_int);
    fmi2SetBoolean(Component, *const u32, usize, *const c_int);
    fmi2SetString(Component, *const u32, usize, *const c_void);
    fmi2GetFMUstate(Component, *mut c_void);
    fmi2SetFMUstate(Component, *mut c_void);
    fmi2FreeFMUstate(Component, *mut c_void);
    fmi2SerializedFMUstateSize(Component, *mut c_void, *mut usize);
    fmi2SerializeFMUstate(Component, *mut c_void, *mut u8, usize);
    fmi2DeSerializeFMUstate(Component, *const u8, usize, *mut c_void);
    fmi2GetDirectionalDerivative(Component, *const u32, usize, *const u32, usize, *const f64, *mut f64);
    fmi2SetRealInputDerivatives(Component, *const u32, usize, *const c_int, *const f64);
    fmi2GetRealOutputDerivatives(Component, *const u32, usize, *const c_int, *mut f64);
    fmi2CancelStep(Component);
    fmi2GetStatus(Component, c_int, *mut c_int);
    fmi2GetRealStatus(Component, c_int, *mut f64);
    fmi2GetIntegerStatus(Component, c_int, *mut c_int);
    fmi2GetBooleanStatus(Component, c_int, *mut c_int);
    fmi2GetStringStatus(Component, c_int, *mut c_void);
}
