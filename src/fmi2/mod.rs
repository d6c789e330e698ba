//! The FMI 2.0 Co-Simulation C interface: every function of the standard, exported with
//! the signatures of the `fmi-sys` bindings (a mismatch fails to compile, see the bottom
//! of this file).
//!
//! This layer owns no physics. Each call is checked against the state table
//! (`state_machine.rs`), runs inside `catch_unwind` so no panic crosses the C boundary,
//! and reports every refusal through the host's logger with the function's name.

mod logging;
mod saved_state;
mod simulation;
mod state_machine;
mod values;

use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use fmi_sys::fmi2::*;

use logging::{Category, Logger};
use simulation::{Mode, Simulation, StepRefusal};
use state_machine::{Function, ModelState};
use values::{Kind, Refusal, Role, CAPABILITIES, GUID, MODEL_NAME};

const _: () = assert!(CAPABILITIES.can_get_and_set_fmu_state && CAPABILITIES.can_serialize_fmu_state);

/// Marks a live instance, so a stale or foreign pointer is refused instead of used.
const MAGIC: u64 = 0x5354_4545_5249_4e47; // "STEERING"

/// What an `fmi2Component` points to.
struct Component {
    magic: u64,
    logger: Logger,
    logging_on: bool,
    sim: Simulation,
}

impl Component {
    fn error(&mut self, function: &str, message: &str) -> fmi2Status {
        self.logger.log(Category::StatusError, fmi2Status_fmi2Error, &format!("{function}: {message}"));
        if self.sim.model_state != ModelState::Fatal {
            self.sim.model_state = ModelState::Error;
        }
        fmi2Status_fmi2Error
    }
}

/// The instance behind `c`, if it is one of ours and alive.
///
/// # Safety
/// `c` must be null or a pointer returned by fmi2Instantiate and not yet freed.
unsafe fn component<'a>(c: fmi2Component) -> Option<&'a mut Component> {
    let component = (c as *mut Component).as_mut()?;
    (component.magic == MAGIC).then_some(component)
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `body` for the instance `c` if `function` is allowed in its state; turns an `Err`
/// or a panic into a logged fmi2Error.
fn call(c: fmi2Component, function: Function, name: &str, body: impl FnOnce(&mut Component) -> Result<fmi2Status, String>) -> fmi2Status {
    // SAFETY: the standard requires c to come from fmi2Instantiate; null and foreign
    // pointers are refused.
    let Some(component) = (unsafe { component(c) }) else {
        return fmi2Status_fmi2Error;
    };
    let state = component.sim.model_state;
    if !function.is_allowed_in(state) {
        let message = format!("not allowed in state {state:?} (allowed in: {})", function.allowed_states());
        return component.error(name, &message);
    }
    if component.logger.is_enabled(Category::All) {
        component.logger.log(Category::All, fmi2Status_fmi2OK, &format!("{name} in state {state:?}"));
    }
    let component_ptr = component as *mut Component;
    match catch_unwind(AssertUnwindSafe(|| body(component))) {
        Ok(Ok(status)) => status,
        Ok(Err(message)) => {
            // SAFETY: the body has returned, so no other borrow of the instance is alive.
            unsafe { &mut *component_ptr }.error(name, &message)
        }
        Err(payload) => {
            let message = format!("internal error: {}", panic_message(payload.as_ref()));
            // SAFETY: as above; the panicking borrow has unwound.
            unsafe { &mut *component_ptr }.error(name, &message)
        }
    }
}

/// A slice from a C array, refusing null when elements are expected.
///
/// # Safety
/// `p` must point to `n` valid elements when not null.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("{what} is a null pointer for {n} elements"))
    } else {
        Ok(std::slice::from_raw_parts(p, n))
    }
}

/// # Safety
/// As [`slice`], for writing.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("{what} is a null pointer for {n} elements"))
    } else {
        Ok(std::slice::from_raw_parts_mut(p, n))
    }
}

/// # Safety
/// `p` must be null or a NUL-terminated string.
unsafe fn c_string<'a>(p: fmi2String) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        CStr::from_ptr(p).to_str().ok()
    }
}

/// Applies `set` to every value reference of `vrs` with its value `value_at(i)`, all or
/// nothing: a refused value leaves every variable as it was. A refused value is
/// fmi2Discard (the instance goes on as if the call had not been made); a call the
/// standard does not allow is fmi2Error.
///
/// A batch of inputs only (what a master sends every step) is applied in place, with the
/// few fields inputs touch saved to undo a refusal; any other batch runs on a copy of the
/// simulation, which is kept only if every value is accepted (a parameter may rebuild the
/// system and fail).
fn set_all<T: Copy>(
    component: &mut Component,
    function: &str,
    vrs: &[fmi2ValueReference],
    value_at: impl Fn(usize) -> T,
    kind: Kind,
    set: impl Fn(&mut Simulation, &values::Variable, T) -> Result<(), Refusal>,
) -> Result<fmi2Status, String> {
    let inputs_only = vrs.iter().all(|&vr| values::variable(vr, kind).is_ok_and(|v| matches!(v.role, Role::Input(_))));
    let outcome = if inputs_only && vrs.len() == 1 {
        // One input is refused before anything is written: nothing to undo.
        set_each(&mut component.sim, vrs, &value_at, kind, &set)
    } else if inputs_only {
        let saved = component.sim.input_snapshot();
        let outcome = set_each(&mut component.sim, vrs, &value_at, kind, &set);
        if outcome.is_err() {
            component.sim.restore_inputs(saved);
        }
        outcome
    } else {
        let mut trial = component.sim;
        let outcome = set_each(&mut trial, vrs, &value_at, kind, &set);
        if outcome.is_ok() {
            component.sim = trial;
        }
        outcome
    };
    match outcome {
        Ok(()) => Ok(fmi2Status_fmi2OK),
        Err(Refusal::Call(message)) => Err(message),
        Err(Refusal::Value(message)) => {
            let message = format!("{function}: {message}; nothing was changed");
            component.logger.log(Category::StatusDiscard, fmi2Status_fmi2Discard, &message);
            Ok(fmi2Status_fmi2Discard)
        }
    }
}

fn set_each<T: Copy>(
    sim: &mut Simulation,
    vrs: &[fmi2ValueReference],
    value_at: &impl Fn(usize) -> T,
    kind: Kind,
    set: &impl Fn(&mut Simulation, &values::Variable, T) -> Result<(), Refusal>,
) -> Result<(), Refusal> {
    for (i, &vr) in vrs.iter().enumerate() {
        set(sim, values::variable(vr, kind)?, value_at(i))?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Inquire version numbers and set debug logging
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    fmi2TypesPlatform.as_ptr() as *const c_char
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    fmi2Version.as_ptr() as *const c_char
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call(c, Function::SetDebugLogging, "fmi2SetDebugLogging", |component| {
        let pointers = slice(categories, n_categories, "categories")?;
        let mut names = Vec::with_capacity(pointers.len());
        for &p in pointers {
            names.push(c_string(p).ok_or("a category name is null or not UTF-8")?);
        }
        component.logger.set(logging_on != 0, &names)?;
        Ok(fmi2Status_fmi2OK)
    })
}

// ---------------------------------------------------------------------------------------
// Creation and destruction of instances
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    _fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // The callbacks are only valid during this call: copy them.
        let functions = functions.as_ref()?;
        let name = c_string(instance_name).unwrap_or("");
        let logger = Logger::new(
            functions.logger,
            functions.componentEnvironment,
            CString::new(name).unwrap_or_default(),
            logging_on != 0,
        );
        let refuse = |message: String| {
            logger.log(Category::StatusError, fmi2Status_fmi2Error, &format!("fmi2Instantiate: {message}"));
            None
        };
        if name.trim().is_empty() {
            return refuse("instanceName must be a non-empty string".into());
        }
        if fmu_type != fmi2Type_fmi2CoSimulation {
            return refuse(format!(
                "{MODEL_NAME} is a Co-Simulation FMU only; fmuType = {fmu_type} ({}) is refused",
                if fmu_type == fmi2Type_fmi2ModelExchange { "fmi2ModelExchange" } else { "unknown" }
            ));
        }
        match c_string(fmu_guid) {
            Some(guid) if guid == GUID => {}
            other => {
                let given = other.map_or("NULL".to_string(), |g| format!("\"{g}\""));
                return refuse(format!(
                    "fmuGUID {given} does not match this binary's GUID {GUID}: the modelDescription.xml and the binary are from different builds"
                ));
            }
        }
        let component = Box::new(Component { magic: MAGIC, logger, logging_on: logging_on != 0, sim: Simulation::default() });
        component.logger.event(&format!("instantiated {MODEL_NAME} {GUID}"));
        Some(Box::into_raw(component) as fmi2Component)
    }));
    result.ok().flatten().unwrap_or(ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if let Some(component) = component(c) {
            debug_assert!(Function::FreeInstance.is_allowed_in(component.sim.model_state));
            component.logger.event("freeing the instance");
            component.magic = 0;
            drop(Box::from_raw(component as *mut Component));
        }
    }));
}

// ---------------------------------------------------------------------------------------
// Initialisation, termination, reset
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    call(c, Function::SetupExperiment, "fmi2SetupExperiment", |component| {
        component.sim.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))?;
        Ok(fmi2Status_fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, Function::EnterInitializationMode, "fmi2EnterInitializationMode", |component| {
        component.sim.model_state = ModelState::InitializationMode;
        component.sim.invalidate_outputs();
        Ok(fmi2Status_fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, Function::ExitInitializationMode, "fmi2ExitInitializationMode", |component| {
        component.sim.exit_initialization()?;
        component.sim.model_state = ModelState::StepComplete;
        component.logger.event(&format!(
            "initialised at t = {} s: steering wheel {} rad, rack {} m, {:?} input",
            component.sim.time, component.sim.state.steering_wheel_angle, component.sim.state.rack_position, component.sim.inputs.mode
        ));
        Ok(fmi2Status_fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    call(c, Function::Terminate, "fmi2Terminate", |component| {
        component.sim.model_state = ModelState::Terminated;
        component.logger.event(&format!("terminated at t = {} s", component.sim.time));
        Ok(fmi2Status_fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    call(c, Function::Reset, "fmi2Reset", |component| {
        component.sim = Simulation::default();
        component.logger.reset(component.logging_on);
        component.logger.event("reset to the state after instantiation");
        Ok(fmi2Status_fmi2OK)
    })
}

// ---------------------------------------------------------------------------------------
// Getting and setting variable values
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status {
    call(c, Function::GetValues, "fmi2GetReal", |component| {
        let (vrs, out) = (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?);
        for (&vr, out) in vrs.iter().zip(out) {
            *out = values::get_real(&mut component.sim, values::variable(vr, Kind::Real)?)?;
        }
        Ok(fmi2Status_fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status {
    call(c, Function::GetValues, "fmi2GetInteger", |component| {
        let (vrs, out) = (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?);
        for (&vr, out) in vrs.iter().zip(out) {
            *out = values::get_integer(&component.sim, values::variable(vr, Kind::Integer)?)?;
        }
        Ok(fmi2Status_fmi2OK)
    })
}

/// The model has no Boolean and no String variables: any value reference is unknown.
fn no_variables_of(kind: &str, nvr: usize, vr: *const fmi2ValueReference) -> Result<fmi2Status, String> {
    // SAFETY: the caller passes the host's array and its length.
    let vrs = unsafe { slice(vr, nvr, "vr")? };
    match vrs.first() {
        None => Ok(fmi2Status_fmi2OK),
        Some(vr) => Err(format!("unknown value reference {vr}: {MODEL_NAME} has no {kind} variables")),
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, _value: *mut fmi2Boolean) -> fmi2Status {
    call(c, Function::GetValues, "fmi2GetBoolean", |_| no_variables_of("Boolean", nvr, vr))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, _value: *mut fmi2String) -> fmi2Status {
    call(c, Function::GetValues, "fmi2GetString", |_| no_variables_of("String", nvr, vr))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status {
    call(c, Function::SetValues, "fmi2SetReal", |component| {
        let (vrs, vals) = (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?);
        set_all(component, "fmi2SetReal", vrs, |i| vals[i], Kind::Real, values::set_real)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status {
    call(c, Function::SetValues, "fmi2SetInteger", |component| {
        let (vrs, vals) = (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?);
        set_all(component, "fmi2SetInteger", vrs, |i| vals[i], Kind::Integer, values::set_integer)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, _value: *const fmi2Boolean) -> fmi2Status {
    call(c, Function::SetValues, "fmi2SetBoolean", |_| no_variables_of("Boolean", nvr, vr))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, _value: *const fmi2String) -> fmi2Status {
    call(c, Function::SetValues, "fmi2SetString", |_| no_variables_of("String", nvr, vr))
}

// ---------------------------------------------------------------------------------------
// FMU state
// ---------------------------------------------------------------------------------------

/// What an `fmi2FMUstate` points to: a copy of an instance's whole simulation.
struct SavedState {
    magic: u64,
    sim: Simulation,
}

const SAVED_MAGIC: u64 = 0x5354_4545_5253_4156; // "STEERSAV"

/// The saved state behind `p`, if it is one of ours.
///
/// # Safety
/// `p` must be null or a pointer from fmi2GetFMUstate / fmi2DeSerializeFMUstate not yet freed.
unsafe fn saved<'a>(p: fmi2FMUstate) -> Result<&'a mut SavedState, String> {
    match (p as *mut SavedState).as_mut() {
        Some(s) if s.magic == SAVED_MAGIC => Ok(s),
        Some(_) => Err("the FMU state pointer is not a state of this FMU".into()),
        None => Err("the FMU state is a null pointer".into()),
    }
}

/// Stores `sim` in `*slot`: into the state already there, or a new one.
///
/// # Safety
/// `slot` must be null or point to a writable `fmi2FMUstate`.
unsafe fn store(slot: *mut fmi2FMUstate, sim: Simulation) -> Result<fmi2Status, String> {
    let slot = slot.as_mut().ok_or("FMUstate is a null pointer")?;
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(SavedState { magic: SAVED_MAGIC, sim })) as fmi2FMUstate;
    } else {
        saved(*slot)?.sim = sim;
    }
    Ok(fmi2Status_fmi2OK)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    call(c, Function::GetFmuState, "fmi2GetFMUstate", |component| store(state, component.sim))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    call(c, Function::SetFmuState, "fmi2SetFMUstate", |component| {
        let mut sim = saved(state)?.sim;
        sim.invalidate_outputs();
        component.sim = sim;
        Ok(fmi2Status_fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    call(c, Function::FreeFmuState, "fmi2FreeFMUstate", |_| {
        let Some(slot) = state.as_mut() else { return Ok(fmi2Status_fmi2OK) };
        if slot.is_null() {
            return Ok(fmi2Status_fmi2OK);
        }
        let s = saved(*slot)?;
        s.magic = 0;
        drop(Box::from_raw(s as *mut SavedState));
        *slot = ptr::null_mut();
        Ok(fmi2Status_fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    call(c, Function::SerializedFmuStateSize, "fmi2SerializedFMUstateSize", |_| {
        let n = saved_state::serialize(&saved(state)?.sim).len();
        answer(size, n)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, state: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> fmi2Status {
    call(c, Function::SerializeFmuState, "fmi2SerializeFMUstate", |_| {
        let blob = saved_state::serialize(&saved(state)?.sim);
        if size != blob.len() {
            return Err(format!("size = {size} does not match the serialized size {} (ask fmi2SerializedFMUstateSize)", blob.len()));
        }
        let out = slice_mut(bytes as *mut u8, size, "serializedState")?;
        out.copy_from_slice(&blob);
        Ok(fmi2Status_fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: fmi2Component, bytes: *const fmi2Byte, size: usize, state: *mut fmi2FMUstate) -> fmi2Status {
    call(c, Function::DeSerializeFmuState, "fmi2DeSerializeFMUstate", |_| {
        let blob = slice(bytes as *const u8, size, "serializedState")?;
        let sim = saved_state::deserialize(blob).map_err(|e| format!("the serialized state is refused: {e}"))?;
        store(state, sim)
    })
}

// ---------------------------------------------------------------------------------------
// Partial derivatives
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _unknowns: *const fmi2ValueReference,
    _n_unknowns: usize,
    _knowns: *const fmi2ValueReference,
    _n_knowns: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    debug_assert!(!CAPABILITIES.provides_directional_derivative);
    call(c, Function::GetDirectionalDerivative, "fmi2GetDirectionalDerivative", |_| {
        Err("directional derivatives are not provided (providesDirectionalDerivative = false)".into())
    })
}

// ---------------------------------------------------------------------------------------
// Co-Simulation: input derivatives, output derivatives, stepping, status
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    call(c, Function::SetRealInputDerivatives, "fmi2SetRealInputDerivatives", |component| {
        let (vrs, orders, vals) = (slice(vr, nvr, "vr")?, slice(order, nvr, "order")?, slice(value, nvr, "value")?);
        set_all(component, "fmi2SetRealInputDerivatives", vrs, |i| (orders[i], vals[i]), Kind::Real, |sim, v, (order, value)| {
            values::set_input_derivative(sim, v, order, value)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    call(c, Function::GetRealOutputDerivatives, "fmi2GetRealOutputDerivatives", |_| {
        Err(format!("output derivatives are not provided (maxOutputDerivativeOrder = {})", CAPABILITIES.max_output_derivative_order))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    call(c, Function::DoStep, "fmi2DoStep", |component| {
        let mode = component.sim.inputs.mode;
        if component.sim.last_mode.is_some_and(|last| last != mode) && component.logger.is_enabled(Category::Events) {
            let what = match mode {
                Mode::Angle => "angle input",
                Mode::Torque => "torque input",
            };
            component.logger.event(&format!("switching to {what} at t = {} s", component.sim.time));
        }
        match component.sim.do_step(current_communication_point, communication_step_size) {
            Ok(()) => Ok(fmi2Status_fmi2OK),
            Err(StepRefusal::Invalid(message)) => Err(message),
            Err(StepRefusal::Discarded(message)) => {
                component.sim.model_state = ModelState::StepFailed;
                component.logger.log(Category::StatusDiscard, fmi2Status_fmi2Discard, &format!("fmi2DoStep: {message}"));
                Ok(fmi2Status_fmi2Discard)
            }
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    call(c, Function::CancelStep, "fmi2CancelStep", |_| Err("no asynchronous step to cancel".into()))
}

/// Writes `value` to `out` and answers OK, or refuses a null pointer.
fn answer<T>(out: *mut T, value: T) -> Result<fmi2Status, String> {
    // SAFETY: the host passes a pointer to one T (checked for null).
    match unsafe { out.as_mut() } {
        Some(out) => {
            *out = value;
            Ok(fmi2Status_fmi2OK)
        }
        None => Err("value is a null pointer".into()),
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, _kind: fmi2StatusKind, _value: *mut fmi2Status) -> fmi2Status {
    // Only fmi2DoStepStatus is asked of fmi2GetStatus, and only after fmi2Pending.
    call(c, Function::GetStatus, "fmi2GetStatus", |_| Ok(fmi2Status_fmi2Discard))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    call(c, Function::GetStatus, "fmi2GetRealStatus", |component| match kind {
        k if k == fmi2StatusKind_fmi2LastSuccessfulTime => answer(value, component.sim.time),
        _ => Ok(fmi2Status_fmi2Discard),
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, _kind: fmi2StatusKind, _value: *mut fmi2Integer) -> fmi2Status {
    call(c, Function::GetStatus, "fmi2GetIntegerStatus", |_| Ok(fmi2Status_fmi2Discard))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    call(c, Function::GetStatus, "fmi2GetBooleanStatus", |component| match kind {
        k if k == fmi2StatusKind_fmi2Terminated => answer(value, component.sim.wants_to_terminate as fmi2Boolean),
        _ => Ok(fmi2Status_fmi2Discard),
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, _kind: fmi2StatusKind, _value: *mut fmi2String) -> fmi2Status {
    call(c, Function::GetStatus, "fmi2GetStringStatus", |_| Ok(fmi2Status_fmi2Discard))
}

// Every export against the function-pointer type of the standard's header: a wrong
// signature is a compile error here.
const _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
const _: fmi2GetVersionTYPE = Some(fmi2GetVersion);
const _: fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
const _: fmi2InstantiateTYPE = Some(fmi2Instantiate);
const _: fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
const _: fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
const _: fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
const _: fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
const _: fmi2TerminateTYPE = Some(fmi2Terminate);
const _: fmi2ResetTYPE = Some(fmi2Reset);
const _: fmi2GetRealTYPE = Some(fmi2GetReal);
const _: fmi2GetIntegerTYPE = Some(fmi2GetInteger);
const _: fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
const _: fmi2GetStringTYPE = Some(fmi2GetString);
const _: fmi2SetRealTYPE = Some(fmi2SetReal);
const _: fmi2SetIntegerTYPE = Some(fmi2SetInteger);
const _: fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
const _: fmi2SetStringTYPE = Some(fmi2SetString);
const _: fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
const _: fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
const _: fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
const _: fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
const _: fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
const _: fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
const _: fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
const _: fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
const _: fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
const _: fmi2DoStepTYPE = Some(fmi2DoStep);
const _: fmi2CancelStepTYPE = Some(fmi2CancelStep);
const _: fmi2GetStatusTYPE = Some(fmi2GetStatus);
const _: fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
const _: fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
const _: fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
const _: fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
