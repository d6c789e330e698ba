//! The FMI 2.0 C interface, Co-Simulation and Model Exchange: every function of the
//! standard, exported with the signatures of the `fmi-sys` bindings (a mismatch fails to
//! compile, see the bottom of this file).
//!
//! This layer owns no physics and no state of its own: each function converts the C
//! arguments and calls the interface-neutral adapter (`crate::adapter`), which checks the
//! state table, catches panics and reports every refusal through the host's logger.
//!
//! The library serves two models: the steering system and, from the same binary renamed
//! in SingleTrackCar.fmu, the single-track car (Co-Simulation only). fmi2Instantiate tells
//! them apart by the GUID; every other function sends its call by what the instance
//! pointer is, the steering's test first (its hot path is as it was), then the car's.

use std::ffi::{c_char, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use fmi_sys::fmi2::*;

use crate::adapter::car::{self as car_instance, values as car, CarInstance};
use crate::adapter::continuous;
use crate::adapter::logging::{Category, Logger, Sink};
use crate::adapter::resources::ResourceFolder;
use crate::adapter::simulation::StepRefusal;
use crate::adapter::state_machine::{Function, Interface, ModelState};
use crate::adapter::values::{self, InputDerivative, Kind, CAPABILITIES, GUID, MODEL_NAME};
use crate::adapter::{self as adapter, answer, c_string, set_all, slice, slice_mut, Handle, Instance, Model, Status};

const _: () = assert!(CAPABILITIES.can_get_and_set_fmu_state && CAPABILITIES.can_serialize_fmu_state);
const _: () = assert!(car::CAPABILITIES.can_get_and_set_fmu_state && car::CAPABILITIES.can_serialize_fmu_state);
const _: () = assert!(!car::CAPABILITIES.provides_directional_derivative);
const _: () = assert!(CAPABILITIES.max_output_derivative_order == 0 && car::CAPABILITIES.max_output_derivative_order == 0);

/// The FMI 2.0 status of an adapter status.
fn status(s: Status) -> fmi2Status {
    s as fmi2Status
}

/// [`car_instance::call_either`] with the FMI 2.0 status: `steering` runs for a steering
/// instance, `car` for a car instance.
fn call(
    c: fmi2Component,
    function: Function,
    name: &str,
    steering: impl FnOnce(&mut Instance) -> Result<Status, String>,
    car: impl FnOnce(&mut CarInstance) -> Result<Status, String>,
) -> fmi2Status {
    status(car_instance::call_either(c, function, name, steering, car))
}

/// [`call`] with one body for either model: methods and fields both instances have.
macro_rules! either {
    ($c:expr, $function:expr, $name:expr, |$i:ident| $body:expr) => {
        call($c, $function, $name, |$i| $body, |$i| $body)
    };
}

/// A Model Exchange function: the steering's `body`. The car is Co-Simulation only, so its
/// state table allows the function in no state and refuses it, naming why, before any body.
fn model_exchange(c: fmi2Component, function: Function, name: &str, body: impl FnOnce(&mut Instance) -> Result<Status, String>) -> fmi2Status {
    call(c, function, name, body, |_| Err(format!("{} has no Model Exchange", car::MODEL_NAME)))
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
    either!(c, Function::SetDebugLogging, "fmi2SetDebugLogging", |instance| set_debug_logging(&mut instance.logger, logging_on, n_categories, categories))
}

/// fmi2SetDebugLogging's body, the same for either model.
unsafe fn set_debug_logging(logger: &mut Logger, logging_on: fmi2Boolean, n_categories: usize, categories: *const fmi2String) -> Result<Status, String> {
    let pointers = slice(categories, n_categories, "categories")?;
    let mut names = Vec::with_capacity(pointers.len());
    for &p in pointers {
        names.push(c_string(p).ok_or("a category name is null or not UTF-8")?);
    }
    logger.set(logging_on != 0, &names)?;
    Ok(Status::Ok)
}

// ---------------------------------------------------------------------------------------
// Creation and destruction of instances
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // The callbacks are only valid during this call: copy them.
        let functions = functions.as_ref()?;
        let name = c_string(instance_name).unwrap_or("");
        let sink = Sink::Fmi2 {
            callback: functions.logger,
            environment: functions.componentEnvironment,
            instance_name: CString::new(name).unwrap_or_default(),
        };
        let logger = Logger::new(sink, logging_on != 0);
        let refuse = |message: String| {
            logger.log(Category::StatusError, Status::Error, &format!("fmi2Instantiate: {message}"));
            None
        };
        if name.trim().is_empty() {
            return refuse("instanceName must be a non-empty string".into());
        }
        let interface = match fmu_type {
            t if t == fmi2Type_fmi2CoSimulation => Interface::Fmi2CoSimulation,
            t if t == fmi2Type_fmi2ModelExchange => Interface::Fmi2ModelExchange,
            other => return refuse(format!("fmuType = {other} is neither fmi2ModelExchange nor fmi2CoSimulation")),
        };
        match c_string(fmu_guid) {
            Some(guid) if guid == GUID => {
                logger.event(&format!("instantiated {MODEL_NAME} {GUID} for {interface:?}"));
                let resources = ResourceFolder::from_uri(c_string(fmu_resource_location));
                Some(Instance::create(logger, logging_on != 0, interface, resources))
            }
            Some(guid) if guid == car::GUID => {
                if interface != Interface::Fmi2CoSimulation {
                    return refuse(format!(
                        "fmuType = fmi2ModelExchange is refused: {} is a Co-Simulation FMU only (its modelDescription.xml has no ModelExchange element)",
                        car::MODEL_NAME
                    ));
                }
                logger.event(&format!("instantiated {} {} for {interface:?}", car::MODEL_NAME, car::GUID));
                Some(CarInstance::create(logger, logging_on != 0))
            }
            other => {
                let given = other.map_or("NULL".to_string(), |g| format!("\"{g}\""));
                refuse(format!(
                    "fmuGUID {given} does not match this binary's GUID {GUID} ({MODEL_NAME}) or {} ({}): the modelDescription.xml and the binary are from different builds",
                    car::GUID,
                    car::MODEL_NAME
                ))
            }
        }
    }));
    result.ok().flatten().unwrap_or(ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if !Instance::free(c) {
        CarInstance::free(c);
    }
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
    either!(c, Function::SetupExperiment, "fmi2SetupExperiment", |instance| {
        instance.sim.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    either!(c, Function::EnterInitializationMode, "fmi2EnterInitializationMode", |instance| instance.enter_initialization())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    either!(c, Function::ExitInitializationMode, "fmi2ExitInitializationMode", |instance| instance.exit_initialization())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    either!(c, Function::Terminate, "fmi2Terminate", |instance| instance.terminate())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    either!(c, Function::Reset, "fmi2Reset", |instance| {
        instance.reset();
        Ok(Status::Ok)
    })
}

// ---------------------------------------------------------------------------------------
// Getting and setting variable values
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status {
    call(
        c,
        Function::GetValues,
        "fmi2GetReal",
        |instance| {
            let (vrs, out) = (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?);
            for (&vr, out) in vrs.iter().zip(out) {
                *out = values::get_real(&mut instance.sim, values::variable(vr, Kind::Real)?)?;
            }
            Ok(Status::Ok)
        },
        |car| car.get_real(slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?),
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status {
    call(
        c,
        Function::GetValues,
        "fmi2GetInteger",
        |instance| {
            let (vrs, out) = (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?);
            for (&vr, out) in vrs.iter().zip(out) {
                *out = values::get_integer(&instance.sim, values::variable(vr, Kind::Integer)?)?;
            }
            Ok(Status::Ok)
        },
        |car| no_variables_of(car, "Integer", nvr, vr),
    )
}

/// The instance's model has no variables of `kind` (neither has Booleans or Strings, the
/// car no Integers): any value reference is unknown.
fn no_variables_of<S: Model>(_instance: &Handle<S>, kind: &str, nvr: usize, vr: *const fmi2ValueReference) -> Result<Status, String> {
    // SAFETY: the caller passes the host's array and its length.
    adapter::no_variables_of(S::NAME, kind, unsafe { slice(vr, nvr, "vr")? })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, _value: *mut fmi2Boolean) -> fmi2Status {
    either!(c, Function::GetValues, "fmi2GetBoolean", |instance| no_variables_of(instance, "Boolean", nvr, vr))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status {
    call(
        c,
        Function::GetValues,
        "fmi2GetString",
        |instance| {
            let (vrs, out) = (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?);
            adapter::get_strings(instance, vrs, out)
        },
        |car| no_variables_of(car, "String", nvr, vr),
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status {
    call(
        c,
        Function::SetValues,
        "fmi2SetReal",
        |instance| {
            let (vrs, vals) = (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?);
            set_all(instance, "fmi2SetReal", vrs, |i| vals[i])
        },
        |car| {
            let (vrs, vals) = (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?);
            car.set_all("fmi2SetReal", vrs, |sim, v, i| car::set_real(sim, v, vals[i]))
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status {
    call(
        c,
        Function::SetValues,
        "fmi2SetInteger",
        |instance| {
            let (vrs, vals) = (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?);
            set_all(instance, "fmi2SetInteger", vrs, |i| vals[i])
        },
        |car| no_variables_of(car, "Integer", nvr, vr),
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, _value: *const fmi2Boolean) -> fmi2Status {
    either!(c, Function::SetValues, "fmi2SetBoolean", |instance| no_variables_of(instance, "Boolean", nvr, vr))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status {
    call(
        c,
        Function::SetValues,
        "fmi2SetString",
        |instance| {
            let (vrs, texts) = (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?);
            adapter::set_strings(instance, "fmi2SetString", vrs, texts)
        },
        |car| no_variables_of(car, "String", nvr, vr),
    )
}

// ---------------------------------------------------------------------------------------
// FMU state
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    either!(c, Function::GetFmuState, "fmi2GetFMUstate", |instance| instance.store_state(state))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    either!(c, Function::SetFmuState, "fmi2SetFMUstate", |instance| instance.restore_state(state))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    either!(c, Function::FreeFmuState, "fmi2FreeFMUstate", |instance| instance.free_state(state))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    either!(c, Function::SerializedFmuStateSize, "fmi2SerializedFMUstateSize", |instance| instance.serialized_size(state, size))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, state: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> fmi2Status {
    either!(c, Function::SerializeFmuState, "fmi2SerializeFMUstate", |instance| instance.serialize_state(state, bytes as *mut u8, size))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: fmi2Component, bytes: *const fmi2Byte, size: usize, state: *mut fmi2FMUstate) -> fmi2Status {
    either!(c, Function::DeSerializeFmuState, "fmi2DeSerializeFMUstate", |instance| instance.deserialize_state(bytes as *const u8, size, state))
}

// ---------------------------------------------------------------------------------------
// Partial derivatives
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    unknowns: *const fmi2ValueReference,
    n_unknowns: usize,
    knowns: *const fmi2ValueReference,
    n_knowns: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    debug_assert!(CAPABILITIES.provides_directional_derivative);
    call(
        c,
        Function::GetDirectionalDerivative,
        "fmi2GetDirectionalDerivative",
        |instance| {
            let (unknowns, knowns) = (slice(unknowns, n_unknowns, "vUnknown_ref")?, slice(knowns, n_knowns, "vKnown_ref")?);
            let (seeds, out) = (slice(dv_known, n_knowns, "dvKnown")?, slice_mut(dv_unknown, n_unknowns, "dvUnknown")?);
            continuous::run(instance, "fmi2GetDirectionalDerivative", |sim| continuous::directional_derivative(sim, unknowns, knowns, seeds, out))
        },
        |_| Err(format!("{} provides no directional derivatives (providesDirectionalDerivative = false)", car::MODEL_NAME)),
    )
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
    call(
        c,
        Function::SetRealInputDerivatives,
        "fmi2SetRealInputDerivatives",
        |instance| {
            let (vrs, orders, vals) = (slice(vr, nvr, "vr")?, slice(order, nvr, "order")?, slice(value, nvr, "value")?);
            set_all(instance, "fmi2SetRealInputDerivatives", vrs, |i| InputDerivative { order: orders[i], value: vals[i] })
        },
        |car| {
            let (vrs, orders, vals) = (slice(vr, nvr, "vr")?, slice(order, nvr, "order")?, slice(value, nvr, "value")?);
            car.set_all("fmi2SetRealInputDerivatives", vrs, |sim, v, i| car::set_input_derivative(sim, v, orders[i], vals[i]))
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    either!(c, Function::GetRealOutputDerivatives, "fmi2GetRealOutputDerivatives", |_instance| {
        Err("output derivatives are not provided (maxOutputDerivativeOrder = 0)".to_string())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    call(
        c,
        Function::DoStep,
        "fmi2DoStep",
        |instance| {
            instance.log_mode_switch();
            match instance.sim.do_step(current_communication_point, communication_step_size) {
                Ok(()) => Ok(Status::Ok),
                Err(refusal) => step_refused(instance, refusal),
            }
        },
        |car| match car.sim.do_step(current_communication_point, communication_step_size) {
            Ok(()) => Ok(Status::Ok),
            Err(refusal) => step_refused(car, refusal),
        },
    )
}

/// fmi2DoStep's answer to a refused step: an error, or a discard that leaves the slave in
/// Step Failed.
#[cold]
fn step_refused<S: Model>(instance: &mut Handle<S>, refusal: StepRefusal) -> Result<Status, String> {
    match refusal {
        StepRefusal::Invalid(message) => Err(message),
        StepRefusal::Discarded(message) => {
            instance.sim.set_model_state(ModelState::StepFailed);
            Ok(instance.discard("fmi2DoStep", &message))
        }
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    either!(c, Function::CancelStep, "fmi2CancelStep", |_instance| Err("no asynchronous step to cancel".into()))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, _kind: fmi2StatusKind, _value: *mut fmi2Status) -> fmi2Status {
    // Only fmi2DoStepStatus is asked of fmi2GetStatus, and only after fmi2Pending.
    either!(c, Function::GetStatus, "fmi2GetStatus", |_instance| Ok(Status::Discard))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    either!(c, Function::GetStatus, "fmi2GetRealStatus", |instance| instance.real_status(kind == fmi2StatusKind_fmi2LastSuccessfulTime, value))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, _kind: fmi2StatusKind, _value: *mut fmi2Integer) -> fmi2Status {
    either!(c, Function::GetStatus, "fmi2GetIntegerStatus", |_instance| Ok(Status::Discard))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    either!(c, Function::GetStatus, "fmi2GetBooleanStatus", |instance| instance.boolean_status(kind == fmi2StatusKind_fmi2Terminated, value))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, _kind: fmi2StatusKind, _value: *mut fmi2String) -> fmi2Status {
    either!(c, Function::GetStatus, "fmi2GetStringStatus", |_instance| Ok(Status::Discard))
}

// ---------------------------------------------------------------------------------------
// Model Exchange
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    model_exchange(c, Function::EnterEventMode, "fmi2EnterEventMode", |instance| {
        continuous::run(instance, "fmi2EnterEventMode", |sim| continuous::enter_event_mode(sim))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(c: fmi2Component, event_info: *mut fmi2EventInfo) -> fmi2Status {
    model_exchange(c, Function::NewDiscreteStates, "fmi2NewDiscreteStates", |instance| {
        // No time events: the event iteration ends at once. The continuous states changed
        // at this event only when steer-by-wire's clutch opened (the rack loop took over).
        let changed = std::mem::take(&mut instance.sim.states_changed_at_event);
        let info = fmi2EventInfo {
            newDiscreteStatesNeeded: 0,
            terminateSimulation: 0,
            nominalsOfContinuousStatesChanged: 0,
            valuesOfContinuousStatesChanged: changed as fmi2Boolean,
            nextEventTimeDefined: 0,
            nextEventTime: 0.0,
        };
        answer(event_info, info)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    model_exchange(c, Function::EnterContinuousTimeMode, "fmi2EnterContinuousTimeMode", |instance| {
        continuous::run(instance, "fmi2EnterContinuousTimeMode", |sim| continuous::enter_continuous_time_mode(sim))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    model_exchange(c, Function::CompletedIntegratorStep, "fmi2CompletedIntegratorStep", |instance| {
        answer(enter_event_mode, 0)?;
        answer(terminate_simulation, 0)?;
        continuous::run(instance, "fmi2CompletedIntegratorStep", |sim| continuous::completed_integrator_step(sim))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    model_exchange(c, Function::SetTime, "fmi2SetTime", |instance| {
        continuous::run(instance, "fmi2SetTime", |sim| continuous::set_time(sim, time))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    model_exchange(c, Function::SetContinuousStates, "fmi2SetContinuousStates", |instance| {
        continuous::run(instance, "fmi2SetContinuousStates", |sim| continuous::set_continuous_states(sim, slice(x, nx, "x")?))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status {
    model_exchange(c, Function::GetDerivatives, "fmi2GetDerivatives", |instance| {
        continuous::run(instance, "fmi2GetDerivatives", |sim| continuous::get_derivatives(sim, slice_mut(derivatives, nx, "derivatives")?))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(c: fmi2Component, _event_indicators: *mut fmi2Real, ni: usize) -> fmi2Status {
    model_exchange(c, Function::GetEventIndicators, "fmi2GetEventIndicators", |_| match ni {
        0 => Ok(Status::Ok),
        n => Err(format!("ni = {n}: the model has no event indicators (numberOfEventIndicators = 0)")),
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
    model_exchange(c, Function::GetContinuousStates, "fmi2GetContinuousStates", |instance| {
        continuous::run(instance, "fmi2GetContinuousStates", |sim| continuous::get_continuous_states(sim, slice_mut(x, nx, "x")?))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(c: fmi2Component, x_nominal: *mut fmi2Real, nx: usize) -> fmi2Status {
    model_exchange(c, Function::GetNominalsOfContinuousStates, "fmi2GetNominalsOfContinuousStates", |instance| {
        continuous::run(instance, "fmi2GetNominalsOfContinuousStates", |sim| continuous::get_nominals(sim, slice_mut(x_nominal, nx, "x_nominal")?))
    })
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
const _: fmi2EnterEventModeTYPE = Some(fmi2EnterEventMode);
const _: fmi2NewDiscreteStatesTYPE = Some(fmi2NewDiscreteStates);
const _: fmi2EnterContinuousTimeModeTYPE = Some(fmi2EnterContinuousTimeMode);
const _: fmi2CompletedIntegratorStepTYPE = Some(fmi2CompletedIntegratorStep);
const _: fmi2SetTimeTYPE = Some(fmi2SetTime);
const _: fmi2SetContinuousStatesTYPE = Some(fmi2SetContinuousStates);
const _: fmi2GetDerivativesTYPE = Some(fmi2GetDerivatives);
const _: fmi2GetEventIndicatorsTYPE = Some(fmi2GetEventIndicators);
const _: fmi2GetContinuousStatesTYPE = Some(fmi2GetContinuousStates);
const _: fmi2GetNominalsOfContinuousStatesTYPE = Some(fmi2GetNominalsOfContinuousStates);


#[cfg(test)]
mod tests {
    //! The two models behind one library, at the C boundary: which instance each GUID makes,
    //! and that neither model's pointer is ever taken for the other's (nor by FMI 3.0).
    use super::*;
    use std::ffi::CString;

    fn callbacks() -> fmi2CallbackFunctions {
        fmi2CallbackFunctions { logger: None, allocateMemory: None, freeMemory: None, stepFinished: None, componentEnvironment: ptr::null_mut() }
    }

    unsafe fn instantiate(guid: &str, kind: fmi2Type) -> fmi2Component {
        let (name, guid) = (CString::new("test").unwrap(), CString::new(guid).unwrap());
        fmi2Instantiate(name.as_ptr(), kind, guid.as_ptr(), ptr::null(), &callbacks(), 0, 0)
    }

    unsafe fn initialised(guid: &str) -> fmi2Component {
        let c = instantiate(guid, fmi2Type_fmi2CoSimulation);
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2ExitInitializationMode(c), 0);
        c
    }

    #[test]
    fn each_guid_makes_its_model_and_the_car_only_for_co_simulation() {
        unsafe {
            assert!(instantiate(car::GUID, fmi2Type_fmi2ModelExchange).is_null());
            assert!(instantiate("{00000000-0000-0000-0000-000000000000}", fmi2Type_fmi2CoSimulation).is_null());
            let (steering, car) = (initialised(GUID), initialised(car::GUID));
            // Value reference 0 is driver.mode of the steering (an Integer) and wheel.angleLeft
            // of the car (a Real): each pointer reaches its own table.
            let (vr, mut x, mut i) = (0u32, 1.0, 0);
            assert_eq!(fmi2GetInteger(steering, &vr, 1, &mut i), 0);
            assert_eq!(i, 1);
            assert_eq!(fmi2GetReal(car, &vr, 1, &mut x), 0);
            assert_eq!(x, 0.0);
            assert_eq!(fmi2DoStep(car, 0.0, 1e-3, 1), 0);
            assert_eq!(fmi2DoStep(steering, 0.0, 1e-3, 1), 0);
            assert_eq!(fmi2GetInteger(car, &vr, 1, &mut i), 3);
            assert_eq!(fmi2Reset(car), 0);
            // A Model Exchange function is refused by the car's state table, in any state.
            let mut dx = [0.0; 2];
            assert_eq!(fmi2GetDerivatives(car, dx.as_mut_ptr(), 2), 3);
            assert_eq!(fmi2Reset(car), 0);
            // FMI 3.0 knows only the steering: a car's pointer is refused, not used.
            assert_eq!(crate::fmi3::fmi3Terminate(car), 3);
            fmi2FreeInstance(steering);
            fmi2FreeInstance(car);
        }
    }

    #[test]
    fn a_saved_state_goes_back_to_its_own_model_only() {
        unsafe {
            let (steering, car) = (initialised(GUID), initialised(car::GUID));
            let (mut steering_state, mut car_state): (fmi2FMUstate, fmi2FMUstate) = (ptr::null_mut(), ptr::null_mut());
            assert_eq!(fmi2GetFMUstate(steering, &mut steering_state), 0);
            assert_eq!(fmi2GetFMUstate(car, &mut car_state), 0);
            assert_eq!(fmi2SetFMUstate(steering, car_state), 3);
            assert_eq!(fmi2SetFMUstate(car, steering_state), 3);
            let mut size = 0;
            assert_eq!(fmi2SerializedFMUstateSize(car, steering_state, &mut size), 3);
            // The error state holds until a state of its own model is restored.
            assert_eq!(fmi2DoStep(car, 0.0, 1e-3, 1), 3);
            assert_eq!(fmi2SetFMUstate(car, car_state), 0);
            assert_eq!(fmi2DoStep(car, 0.0, 1e-3, 1), 0);
            assert_eq!(fmi2FreeFMUstate(car, &mut car_state), 0);
            assert_eq!(fmi2FreeFMUstate(steering, &mut steering_state), 0);
            assert!(car_state.is_null() && steering_state.is_null());
            fmi2FreeInstance(steering);
            fmi2FreeInstance(car);
        }
    }
}
