//! The FMI 3.0 C interface, Co-Simulation and Model Exchange: every function of
//! fmi3Functions.h, exported from the same cdylib as the FMI 2.0 functions and checked
//! against the header's function-pointer types (a mismatch fails to compile, see the
//! bottom of this file).
//!
//! Like `crate::fmi2`, this layer owns no physics and no state of its own: each function
//! converts the C arguments and calls the interface-neutral adapter (`crate::adapter`),
//! which checks the state table, catches panics and reports every refusal through the
//! host's logger. What differs from FMI 2.0:
//! - no input derivatives: FMI 3.0 has no fmi3SetInputDerivatives (input approximation
//!   moved to the importer, through Intermediate Update Mode, which this FMU does not
//!   provide), so an input holds over a step (zero-order hold);
//! - a call returning fmi3Error leaves the instance in Terminated (there is no error
//!   state), and a discarded step leaves it in Step Mode as it was;
//! - `loggingOn = false` means no logging at all, as the standard says; only a refused
//!   instantiation is always logged (the standard requires a reason for a NULL instance).

use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use fmi_sys::fmi3::*;

use crate::adapter::logging::{Category, Logger, Sink};
use crate::adapter::resources::ResourceFolder;
use crate::adapter::simulation::StepRefusal;
use crate::adapter::state_machine::{Function, Interface, ModelState};
use crate::adapter::values::{self, Causality, Kind, CAPABILITIES, INSTANTIATION_TOKEN, MODEL_NAME};
use crate::adapter::continuous;
use crate::adapter::{self as adapter, answer, c_string, set_all, slice, slice_mut, Instance, Status};

const _: () = assert!(CAPABILITIES.can_get_and_set_fmu_state && CAPABILITIES.can_serialize_fmu_state);

/// The FMI 3.0 status of an adapter status.
fn status(s: Status) -> fmi3Status {
    s as fmi3Status
}

/// [`adapter::call`] with the FMI 3.0 status.
fn call(c: fmi3Instance, function: Function, name: &str, body: impl FnOnce(&mut Instance) -> Result<Status, String>) -> fmi3Status {
    status(adapter::call(c, function, name, body))
}

/// Refuses `nValues` unless it equals the number of value references: every variable of
/// this FMU is a scalar, so there is exactly one value per value reference.
fn check_n_values(n_value_references: usize, n_values: usize) -> Result<(), String> {
    if n_values == n_value_references {
        Ok(())
    } else {
        Err(format!(
            "nValues = {n_values} does not match nValueReferences = {n_value_references}: every variable of {MODEL_NAME} is a scalar, so there is one value per value reference"
        ))
    }
}

/// Writes `value` to every out-flag, refusing null pointers before anything is written.
///
/// # Safety
/// Every pointer must be null or point to one writable `bool`.
unsafe fn flags(out: &[(*mut fmi3Boolean, &str)], value: bool) -> Result<(), String> {
    if let Some((_, name)) = out.iter().find(|(p, _)| p.is_null()) {
        return Err(format!("{name} is a null pointer"));
    }
    for (p, _) in out {
        **p = value;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Inquire version number and set debug logging
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    fmi3Version.as_ptr() as *const c_char
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    call(instance, Function::SetDebugLogging, "fmi3SetDebugLogging", |instance| {
        let pointers = slice(categories, n_categories, "categories")?;
        let mut names = Vec::with_capacity(pointers.len());
        for &p in pointers {
            names.push(c_string(p).ok_or("a category name is null or not UTF-8")?);
        }
        instance.logger.set(logging_on, &names)?;
        Ok(Status::Ok)
    })
}

// ---------------------------------------------------------------------------------------
// Creation and destruction of instances
// ---------------------------------------------------------------------------------------

/// The checks every instantiation makes, then the instance; a refusal is logged (whatever
/// `loggingOn` says: the standard requires a reason for a NULL instance) and gives NULL.
///
/// # Safety
/// The strings must be null or NUL-terminated.
unsafe fn instantiate(
    function: &str,
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    logging_on: bool,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    interface: Interface,
    extra_check: impl FnOnce() -> Result<(), String>,
) -> fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let mut logger = Logger::new(Sink::Fmi3 { callback: log_message, environment }, true);
        let refuse = |message: String| {
            logger.log(Category::StatusError, Status::Error, &format!("{function}: {message}"));
            None
        };
        let name = c_string(instance_name).unwrap_or("");
        if name.trim().is_empty() {
            return refuse("instanceName must be a non-empty string".into());
        }
        match c_string(instantiation_token) {
            Some(token) if token == INSTANTIATION_TOKEN => {}
            other => {
                let given = other.map_or("NULL".to_string(), |g| format!("\"{g}\""));
                return refuse(format!(
                    "instantiationToken {given} does not match this binary's token {INSTANTIATION_TOKEN}: the modelDescription.xml and the binary are from different builds"
                ));
            }
        }
        if let Err(message) = extra_check() {
            return refuse(message);
        }
        // loggingOn = false: "any logging is disabled" (FMI 3.0.2 section 2.3.1).
        logger.reset(logging_on);
        if !logging_on {
            logger.set(false, &[]).expect("all categories");
        }
        logger.event(&format!("instantiated {MODEL_NAME} {INSTANTIATION_TOKEN} ({name}) for {interface:?}"));
        let resources = ResourceFolder::from_path(native_path(resource_path));
        Some(Instance::create(logger, logging_on, interface, resources))
    }));
    result.ok().flatten().unwrap_or(ptr::null_mut())
}

/// FMI 3.0's `resourcePath`: a native path (any bytes on Unix), or None for NULL.
///
/// # Safety
/// `p` must be null or a NUL-terminated string.
unsafe fn native_path(p: fmi3String) -> Option<std::path::PathBuf> {
    if p.is_null() {
        return None;
    }
    let bytes = std::ffi::CStr::from_ptr(p).to_bytes();
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        Some(std::ffi::OsStr::from_bytes(bytes).into())
    }
    #[cfg(not(unix))]
    {
        std::str::from_utf8(bytes).ok().map(Into::into)
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    instantiate(
        "fmi3InstantiateModelExchange",
        instance_name,
        instantiation_token,
        resource_path,
        logging_on,
        instance_environment,
        log_message,
        Interface::Fmi3ModelExchange,
        || Ok(()),
    )
}

/// Event Mode is refused (hasEventMode = false: the standard requires an error for
/// eventModeUsed = true then). earlyReturnAllowed only permits early returns, so it is
/// accepted and the FMU never returns early (mightReturnEarlyFromDoStep = false). The
/// intermediate-update callback is accepted and never called (providesIntermediateUpdate
/// = false); no variable has intermediateUpdate = true, so required intermediate variables
/// are refused.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    instantiate(
        "fmi3InstantiateCoSimulation",
        instance_name,
        instantiation_token,
        resource_path,
        logging_on,
        instance_environment,
        log_message,
        Interface::Fmi3CoSimulation,
        || {
            if event_mode_used {
                return Err(format!(
                    "eventModeUsed = true is refused: {MODEL_NAME} has no events (hasEventMode = false), so it runs in Step Mode only; instantiate with eventModeUsed = false"
                ));
            }
            if n_required_intermediate_variables != 0 {
                return Err(format!(
                    "nRequiredIntermediateVariables = {n_required_intermediate_variables} is refused: {MODEL_NAME} provides no intermediate update (no variable has intermediateUpdate = true)"
                ));
            }
            Ok(())
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instance_name: fmi3String,
    _instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _clock_update: fmi3ClockUpdateCallback,
    _lock_preemption: fmi3LockPreemptionCallback,
    _unlock_preemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let logger = Logger::new(Sink::Fmi3 { callback: log_message, environment: instance_environment }, true);
        logger.log(
            Category::StatusError,
            Status::Error,
            &format!(
                "fmi3InstantiateScheduledExecution: {MODEL_NAME} is not a Scheduled Execution FMU (it has no clocks and no model partitions); use fmi3InstantiateCoSimulation or fmi3InstantiateModelExchange"
            ),
        );
    }));
    ptr::null_mut()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    Instance::free(instance);
}

// ---------------------------------------------------------------------------------------
// Initialisation, events, termination, reset
// ---------------------------------------------------------------------------------------

/// FMI 2.0's fmi2SetupExperiment and fmi2EnterInitializationMode in one call.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    call(instance, Function::EnterInitializationMode, "fmi3EnterInitializationMode", |instance| {
        instance.sim.setup_experiment(start_time, stop_time_defined.then_some(stop_time))?;
        instance.enter_initialization()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    call(instance, Function::ExitInitializationMode, "fmi3ExitInitializationMode", |instance| {
        instance.exit_initialization()
    })
}

/// Model Exchange: from Continuous-Time Mode into Event Mode. Co-Simulation: only for
/// instances with eventModeUsed, which this FMU never creates.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    call(instance, Function::EnterEventMode, "fmi3EnterEventMode", |instance| {
        if !instance.sim.interface.is_model_exchange() {
            return Err(format!(
                "the instance was created with eventModeUsed = false ({MODEL_NAME} has hasEventMode = false), so the standard forbids Event Mode in Co-Simulation; stay in Step Mode"
            ));
        }
        continuous::run(instance, "fmi3EnterEventMode", |sim| continuous::enter_event_mode(sim))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    call(instance, Function::Terminate, "fmi3Terminate", |instance| {
        instance.terminate()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    call(instance, Function::Reset, "fmi3Reset", |instance| {
        instance.reset();
        // As after instantiation: with loggingOn = false nothing is logged.
        if !instance.logging_on {
            instance.logger.set(false, &[])?;
        }
        Ok(Status::Ok)
    })
}

// ---------------------------------------------------------------------------------------
// Getting and setting variable values
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    call(instance, Function::GetValues, "fmi3GetFloat64", |instance| {
        check_n_values(n_value_references, n_values)?;
        let (vrs, out) = (slice(value_references, n_value_references, "valueReferences")?, slice_mut(values, n_values, "values")?);
        for (&vr, out) in vrs.iter().zip(out) {
            *out = values::get_float64(&mut instance.sim, vr)?;
        }
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    call(instance, Function::GetValues, "fmi3GetInt32", |instance| {
        check_n_values(n_value_references, n_values)?;
        let (vrs, out) = (slice(value_references, n_value_references, "valueReferences")?, slice_mut(values, n_values, "values")?);
        for (&vr, out) in vrs.iter().zip(out) {
            *out = values::get_integer(&instance.sim, values::variable(vr, Kind::Integer)?)?;
        }
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    call(instance, Function::SetValues, "fmi3SetFloat64", |instance| {
        check_n_values(n_value_references, n_values)?;
        let (vrs, vals) = (slice(value_references, n_value_references, "valueReferences")?, slice(values, n_values, "values")?);
        set_all(instance, "fmi3SetFloat64", vrs, |i| vals[i])
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    call(instance, Function::SetValues, "fmi3SetInt32", |instance| {
        check_n_values(n_value_references, n_values)?;
        let (vrs, vals) = (slice(value_references, n_value_references, "valueReferences")?, slice(values, n_values, "values")?);
        set_all(instance, "fmi3SetInt32", vrs, |i| vals[i])
    })
}

/// The model has no variables of `kind`: any value reference is unknown (after the
/// `nValues` check, for the functions that take it).
///
/// # Safety
/// `vr` must point to `n` value references when not null.
unsafe fn no_variables_of(kind: &str, vr: *const fmi3ValueReference, n: usize, n_values: Option<usize>) -> Result<Status, String> {
    if let Some(n_values) = n_values {
        check_n_values(n, n_values)?;
    }
    adapter::no_variables_of(MODEL_NAME, kind, slice(vr, n, "valueReferences")?)
}

/// Getters and setters of the types the model has no variables of.
macro_rules! no_variables {
    ($($get:ident $set:ident $t:ty, $kind:literal;)*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: fmi3Instance,
            value_references: *const fmi3ValueReference,
            n_value_references: usize,
            _values: *mut $t,
            n_values: usize,
        ) -> fmi3Status {
            call(instance, Function::GetValues, stringify!($get), |_| {
                no_variables_of($kind, value_references, n_value_references, Some(n_values))
            })
        }

        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: fmi3Instance,
            value_references: *const fmi3ValueReference,
            n_value_references: usize,
            _values: *const $t,
            n_values: usize,
        ) -> fmi3Status {
            call(instance, Function::SetValues, stringify!($set), |_| {
                no_variables_of($kind, value_references, n_value_references, Some(n_values))
            })
        }
    )*};
}

no_variables! {
    fmi3GetFloat32 fmi3SetFloat32 fmi3Float32, "Float32";
    fmi3GetInt8 fmi3SetInt8 fmi3Int8, "Int8";
    fmi3GetUInt8 fmi3SetUInt8 fmi3UInt8, "UInt8";
    fmi3GetInt16 fmi3SetInt16 fmi3Int16, "Int16";
    fmi3GetUInt16 fmi3SetUInt16 fmi3UInt16, "UInt16";
    fmi3GetUInt32 fmi3SetUInt32 fmi3UInt32, "UInt32";
    fmi3GetInt64 fmi3SetInt64 fmi3Int64, "Int64";
    fmi3GetUInt64 fmi3SetUInt64 fmi3UInt64, "UInt64";
    fmi3GetBoolean fmi3SetBoolean fmi3Boolean, "Boolean";
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetString(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *mut fmi3String,
    n_values: usize,
) -> fmi3Status {
    call(instance, Function::GetValues, "fmi3GetString", |instance| {
        check_n_values(n_value_references, n_values)?;
        let (vrs, out) = (slice(value_references, n_value_references, "valueReferences")?, slice_mut(values, n_values, "values")?);
        adapter::get_strings(instance, vrs, out)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetString(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *const fmi3String,
    n_values: usize,
) -> fmi3Status {
    call(instance, Function::SetValues, "fmi3SetString", |instance| {
        check_n_values(n_value_references, n_values)?;
        let (vrs, texts) = (slice(value_references, n_value_references, "valueReferences")?, slice(values, n_values, "values")?);
        adapter::set_strings(instance, "fmi3SetString", vrs, texts)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _value_sizes: *mut usize,
    _values: *mut fmi3Binary,
    n_values: usize,
) -> fmi3Status {
    call(instance, Function::GetValues, "fmi3GetBinary", |_| {
        no_variables_of("Binary", value_references, n_value_references, Some(n_values))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _value_sizes: *const usize,
    _values: *const fmi3Binary,
    n_values: usize,
) -> fmi3Status {
    call(instance, Function::SetValues, "fmi3SetBinary", |_| {
        no_variables_of("Binary", value_references, n_value_references, Some(n_values))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *mut fmi3Clock,
) -> fmi3Status {
    call(instance, Function::Clocks, "fmi3GetClock", |_| no_variables_of("Clock", value_references, n_value_references, None))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *const fmi3Clock,
) -> fmi3Status {
    call(instance, Function::Clocks, "fmi3SetClock", |_| no_variables_of("Clock", value_references, n_value_references, None))
}

// ---------------------------------------------------------------------------------------
// Variable dependencies
// ---------------------------------------------------------------------------------------

/// The variables `vr` depends on, from the variable table: before the end of
/// initialisation an output depends on every input and parameter (the rack starts in
/// static equilibrium under them); after, on the inputs it follows at once (its
/// `depends_on`; everything else comes through the state, which Co-Simulation does not
/// expose). A calculated parameter depends on the parameters it is calculated from;
/// inputs and parameters depend on nothing.
fn dependencies(instance: &Instance, vr: u32) -> Result<Vec<u32>, String> {
    if instance.sim.interface.is_model_exchange() {
        return Err(format!(
            "the dependencies of a Model Exchange instance run through its continuous states; they are listed in modelDescription.xml (ModelStructure), which this function does not repeat"
        ));
    }
    let v = values::all_variables().get(vr as usize).ok_or_else(|| format!("unknown value reference {vr}"))?;
    let initial = matches!(instance.sim.model_state, ModelState::Instantiated | ModelState::InitializationMode);
    Ok(match v.causality {
        Causality::Output if initial => values::all_variables()
            .iter()
            .filter(|u| matches!(u.causality, Causality::Input | Causality::Parameter))
            .map(|u| u.var as u32)
            .collect(),
        // A state derivative's list names the states and inputs it depends on.
        Causality::Output | Causality::CalculatedParameter | Causality::Local => v.depends_on.iter().map(|&u| u as u32).collect(),
        Causality::Input | Causality::Parameter => Vec::new(),
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    value_reference: fmi3ValueReference,
    n_dependencies: *mut usize,
) -> fmi3Status {
    call(instance, Function::GetVariableDependencies, "fmi3GetNumberOfVariableDependencies", |instance| {
        answer(n_dependencies, dependencies(instance, value_reference)?.len())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    element_indices_of_dependent: *mut usize,
    independents: *mut fmi3ValueReference,
    element_indices_of_independents: *mut usize,
    dependency_kinds: *mut fmi3DependencyKind,
    n_dependencies: usize,
) -> fmi3Status {
    call(instance, Function::GetVariableDependencies, "fmi3GetVariableDependencies", |instance| {
        let list = dependencies(instance, dependent)?;
        if n_dependencies != list.len() {
            return Err(format!(
                "nDependencies = {n_dependencies} does not match the {} dependencies of value reference {dependent} (ask fmi3GetNumberOfVariableDependencies first)",
                list.len()
            ));
        }
        let n = list.len();
        let dependent_elements = slice_mut(element_indices_of_dependent, n, "elementIndicesOfDependent")?;
        let independent_vrs = slice_mut(independents, n, "independents")?;
        let independent_elements = slice_mut(element_indices_of_independents, n, "elementIndicesOfIndependents")?;
        let kinds = slice_mut(dependency_kinds, n, "dependencyKinds")?;
        for (i, vr) in list.into_iter().enumerate() {
            // Every variable is a scalar: element index 0, the whole variable.
            dependent_elements[i] = 0;
            independent_vrs[i] = vr;
            independent_elements[i] = 0;
            // Nonlinear (Cardan kinematics, the linkage): no particular structure.
            kinds[i] = fmi3DependencyKind_fmi3Dependent;
        }
        Ok(Status::Ok)
    })
}

// ---------------------------------------------------------------------------------------
// FMU state
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(instance: fmi3Instance, fmu_state: *mut fmi3FMUState) -> fmi3Status {
    call(instance, Function::GetFmuState, "fmi3GetFMUState", |instance| instance.store_state(fmu_state))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(instance: fmi3Instance, fmu_state: fmi3FMUState) -> fmi3Status {
    call(instance, Function::SetFmuState, "fmi3SetFMUState", |instance| instance.restore_state(fmu_state))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(instance: fmi3Instance, fmu_state: *mut fmi3FMUState) -> fmi3Status {
    call(instance, Function::FreeFmuState, "fmi3FreeFMUState", |instance| instance.free_state(fmu_state))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(instance: fmi3Instance, fmu_state: fmi3FMUState, size: *mut usize) -> fmi3Status {
    call(instance, Function::SerializedFmuStateSize, "fmi3SerializedFMUStateSize", |instance| {
        instance.serialized_size(fmu_state, size)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    fmu_state: fmi3FMUState,
    serialized_state: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    call(instance, Function::SerializeFmuState, "fmi3SerializeFMUState", |instance| instance.serialize_state(fmu_state, serialized_state, size))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serialized_state: *const fmi3Byte,
    size: usize,
    fmu_state: *mut fmi3FMUState,
) -> fmi3Status {
    call(instance, Function::DeSerializeFmuState, "fmi3DeserializeFMUState", |instance| instance.deserialize_state(serialized_state, size, fmu_state))
}

// ---------------------------------------------------------------------------------------
// Partial derivatives
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> fmi3Status {
    call(instance, Function::GetDirectionalDerivative, "fmi3GetDirectionalDerivative", |instance| {
        if n_seed != n_knowns || n_sensitivity != n_unknowns {
            return Err(format!(
                "nSeed = {n_seed} and nSensitivity = {n_sensitivity} must equal nKnowns = {n_knowns} and nUnknowns = {n_unknowns}: every variable of {MODEL_NAME} is a scalar"
            ));
        }
        let unknowns = slice(unknowns, n_unknowns, "unknowns")?;
        let knowns = slice(knowns, n_knowns, "knowns")?;
        let seed = slice(seed, n_seed, "seed")?;
        let sensitivity = slice_mut(sensitivity, n_sensitivity, "sensitivity")?;
        continuous::run(instance, "fmi3GetDirectionalDerivative", |sim| continuous::directional_derivative(sim, unknowns, knowns, seed, sensitivity))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _n_unknowns: usize,
    _knowns: *const fmi3ValueReference,
    _n_knowns: usize,
    _seed: *const fmi3Float64,
    _n_seed: usize,
    _sensitivity: *mut fmi3Float64,
    _n_sensitivity: usize,
) -> fmi3Status {
    call(instance, Function::GetDirectionalDerivative, "fmi3GetAdjointDerivative", |_| {
        Err("adjoint derivatives are not provided (providesAdjointDerivatives = false)".into())
    })
}

// ---------------------------------------------------------------------------------------
// Configuration Mode, clocks, discrete states
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    call(instance, Function::EnterConfigurationMode, "fmi3EnterConfigurationMode", |_| {
        Err(format!(
            "{MODEL_NAME} has no structural parameters, so it has no Configuration Mode (the standard forbids this call then)"
        ))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    // Allowed only in Configuration and Reconfiguration Mode, which this FMU never enters:
    // the state table refuses it.
    call(instance, Function::ExitConfigurationMode, "fmi3ExitConfigurationMode", |_| Ok(Status::Ok))
}

/// The model has no clocks.
fn no_clocks(function: &str) -> Result<Status, String> {
    Err(format!("{MODEL_NAME} has no clocks, so {function} has nothing to act on"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetIntervalDecimal(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _intervals: *mut fmi3Float64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    call(instance, Function::Clocks, "fmi3GetIntervalDecimal", |_| no_clocks("fmi3GetIntervalDecimal"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetIntervalFraction(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    call(instance, Function::Clocks, "fmi3GetIntervalFraction", |_| no_clocks("fmi3GetIntervalFraction"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetShiftDecimal(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _shifts: *mut fmi3Float64,
) -> fmi3Status {
    call(instance, Function::Clocks, "fmi3GetShiftDecimal", |_| no_clocks("fmi3GetShiftDecimal"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetShiftFraction(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
) -> fmi3Status {
    call(instance, Function::Clocks, "fmi3GetShiftFraction", |_| no_clocks("fmi3GetShiftFraction"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetIntervalDecimal(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _intervals: *const fmi3Float64,
) -> fmi3Status {
    call(instance, Function::Clocks, "fmi3SetIntervalDecimal", |_| no_clocks("fmi3SetIntervalDecimal"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetIntervalFraction(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> fmi3Status {
    call(instance, Function::Clocks, "fmi3SetIntervalFraction", |_| no_clocks("fmi3SetIntervalFraction"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetShiftDecimal(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _shifts: *const fmi3Float64,
) -> fmi3Status {
    call(instance, Function::Clocks, "fmi3SetShiftDecimal", |_| no_clocks("fmi3SetShiftDecimal"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetShiftFraction(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> fmi3Status {
    call(instance, Function::Clocks, "fmi3SetShiftFraction", |_| no_clocks("fmi3SetShiftFraction"))
}

/// providesEvaluateDiscreteStates = false: "else function is ignored" (3.0.2 section
/// 2.3.6, Event Mode).
#[no_mangle]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    call(instance, Function::EvaluateDiscreteStates, "fmi3EvaluateDiscreteStates", |_| Ok(Status::Ok))
}

/// No discrete states, no time events, no re-initialised states: nothing to do, and the
/// host may leave Event Mode. nextEventTime is undefined with nextEventTimeDefined =
/// false and is not written.
#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    nominals_of_continuous_states_changed: *mut fmi3Boolean,
    values_of_continuous_states_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    _next_event_time: *mut fmi3Float64,
) -> fmi3Status {
    call(instance, Function::UpdateDiscreteStates, "fmi3UpdateDiscreteStates", |instance| {
        flags(
            &[
                (discrete_states_need_update, "discreteStatesNeedUpdate"),
                (terminate_simulation, "terminateSimulation"),
                (nominals_of_continuous_states_changed, "nominalsOfContinuousStatesChanged"),
                (values_of_continuous_states_changed, "valuesOfContinuousStatesChanged"),
                (next_event_time_defined, "nextEventTimeDefined"),
            ],
            false,
        )?;
        // The continuous states changed at this event only when steer-by-wire's clutch
        // opened (the rack loop took the rack over).
        *values_of_continuous_states_changed = std::mem::take(&mut instance.sim.states_changed_at_event);
        Ok(Status::Ok)
    })
}

// ---------------------------------------------------------------------------------------
// Model Exchange
// ---------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    call(instance, Function::EnterContinuousTimeMode, "fmi3EnterContinuousTimeMode", |instance| {
        continuous::run(instance, "fmi3EnterContinuousTimeMode", |sim| continuous::enter_continuous_time_mode(sim))
    })
}

/// No step events and no reason to stop: enterEventMode and terminateSimulation are false.
#[no_mangle]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    enter_event_mode: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
) -> fmi3Status {
    call(instance, Function::CompletedIntegratorStep, "fmi3CompletedIntegratorStep", |instance| {
        let out = [(enter_event_mode, "enterEventMode"), (terminate_simulation, "terminateSimulation")];
        flags(&out, false)?;
        continuous::run(instance, "fmi3CompletedIntegratorStep", |sim| continuous::completed_integrator_step(sim))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    call(instance, Function::SetTime, "fmi3SetTime", |instance| {
        continuous::run(instance, "fmi3SetTime", |sim| continuous::set_time(sim, time))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    continuous_states: *const fmi3Float64,
    n_continuous_states: usize,
) -> fmi3Status {
    call(instance, Function::SetContinuousStates, "fmi3SetContinuousStates", |instance| {
        let x = slice(continuous_states, n_continuous_states, "continuousStates")?;
        continuous::run(instance, "fmi3SetContinuousStates", |sim| continuous::set_continuous_states(sim, x))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    n_continuous_states: usize,
) -> fmi3Status {
    call(instance, Function::GetDerivatives, "fmi3GetContinuousStateDerivatives", |instance| {
        let out = slice_mut(derivatives, n_continuous_states, "derivatives")?;
        continuous::run(instance, "fmi3GetContinuousStateDerivatives", |sim| continuous::get_derivatives(sim, out))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    _event_indicators: *mut fmi3Float64,
    n_event_indicators: usize,
) -> fmi3Status {
    call(instance, Function::GetEventIndicators, "fmi3GetEventIndicators", |_| match n_event_indicators {
        0 => Ok(Status::Ok),
        n => Err(format!("nEventIndicators = {n} is refused: {MODEL_NAME} has no event indicators")),
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    continuous_states: *mut fmi3Float64,
    n_continuous_states: usize,
) -> fmi3Status {
    call(instance, Function::GetContinuousStates, "fmi3GetContinuousStates", |instance| {
        let out = slice_mut(continuous_states, n_continuous_states, "continuousStates")?;
        continuous::run(instance, "fmi3GetContinuousStates", |sim| continuous::get_continuous_states(sim, out))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    n_continuous_states: usize,
) -> fmi3Status {
    call(instance, Function::GetNominalsOfContinuousStates, "fmi3GetNominalsOfContinuousStates", |instance| {
        let out = slice_mut(nominals, n_continuous_states, "nominals")?;
        continuous::run(instance, "fmi3GetNominalsOfContinuousStates", |sim| continuous::get_nominals(sim, out))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(instance: fmi3Instance, n_event_indicators: *mut usize) -> fmi3Status {
    call(instance, Function::GetNumberOfEventIndicators, "fmi3GetNumberOfEventIndicators", |_| answer(n_event_indicators, 0))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(instance: fmi3Instance, n_continuous_states: *mut usize) -> fmi3Status {
    call(instance, Function::GetNumberOfContinuousStates, "fmi3GetNumberOfContinuousStates", |_| {
        answer(n_continuous_states, continuous::STATES)
    })
}

// ---------------------------------------------------------------------------------------
// Co-Simulation
// ---------------------------------------------------------------------------------------

/// Only in Event Mode, which a Co-Simulation instance of this FMU never enters.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    call(instance, Function::EnterStepMode, "fmi3EnterStepMode", |instance| {
        instance.sim.model_state = ModelState::StepComplete;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    call(instance, Function::GetRealOutputDerivatives, "fmi3GetOutputDerivatives", |_| {
        check_n_values(n_value_references, n_values)?;
        let vrs = slice(value_references, n_value_references, "valueReferences")?;
        let orders = slice(orders, n_value_references, "orders")?;
        match (vrs.first(), orders.first()) {
            (Some(vr), Some(order)) => Err(format!(
                "output derivatives are not provided (maxOutputDerivativeOrder = {}): derivative of order {order} of value reference {vr} refused",
                CAPABILITIES.max_output_derivative_order
            )),
            _ => Ok(Status::Ok),
        }
    })
}

/// The step as fmi2DoStep takes it, with the out-arguments filled: no events, never an
/// early return, lastSuccessfulTime the time reached. A discarded step (the rack would
/// leave the linkage's reach) keeps the last good state in Step Mode, with
/// terminateSimulation = true: the FMU cannot go on from there with these inputs.
#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    call(instance, Function::DoStep, "fmi3DoStep", |instance| {
        if last_successful_time.is_null() {
            return Err("lastSuccessfulTime is a null pointer".into());
        }
        let out = [
            (event_handling_needed, "eventHandlingNeeded"),
            (terminate_simulation, "terminateSimulation"),
            (early_return, "earlyReturn"),
        ];
        flags(&out, false)?;
        instance.log_mode_switch();
        let outcome = instance.sim.do_step(current_communication_point, communication_step_size);
        *last_successful_time = instance.sim.time;
        match outcome {
            Ok(()) => Ok(Status::Ok),
            Err(StepRefusal::Invalid(message)) => Err(message),
            Err(StepRefusal::Discarded(message)) => {
                *terminate_simulation = true;
                Ok(instance.discard("fmi3DoStep", &message))
            }
        }
    })
}

// ---------------------------------------------------------------------------------------
// Scheduled Execution
// ---------------------------------------------------------------------------------------

/// Only for Scheduled Execution instances, which this FMU refuses to create.
#[no_mangle]
pub unsafe extern "C" fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    _clock_reference: fmi3ValueReference,
    _activation_time: fmi3Float64,
) -> fmi3Status {
    call(instance, Function::ActivateModelPartition, "fmi3ActivateModelPartition", |_| {
        Err(format!("{MODEL_NAME} has no model partitions"))
    })
}

// Every export against the function-pointer type of the standard's header: a wrong
// signature is a compile error here.
const _: fmi3GetVersionTYPE = Some(fmi3GetVersion);
const _: fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
const _: fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);
const _: fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);
const _: fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);
const _: fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
const _: fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);
const _: fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);
const _: fmi3EnterEventModeTYPE = Some(fmi3EnterEventMode);
const _: fmi3TerminateTYPE = Some(fmi3Terminate);
const _: fmi3ResetTYPE = Some(fmi3Reset);
const _: fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
const _: fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
const _: fmi3GetInt8TYPE = Some(fmi3GetInt8);
const _: fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
const _: fmi3GetInt16TYPE = Some(fmi3GetInt16);
const _: fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
const _: fmi3GetInt32TYPE = Some(fmi3GetInt32);
const _: fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
const _: fmi3GetInt64TYPE = Some(fmi3GetInt64);
const _: fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
const _: fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
const _: fmi3GetStringTYPE = Some(fmi3GetString);
const _: fmi3GetBinaryTYPE = Some(fmi3GetBinary);
const _: fmi3GetClockTYPE = Some(fmi3GetClock);
const _: fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
const _: fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
const _: fmi3SetInt8TYPE = Some(fmi3SetInt8);
const _: fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
const _: fmi3SetInt16TYPE = Some(fmi3SetInt16);
const _: fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
const _: fmi3SetInt32TYPE = Some(fmi3SetInt32);
const _: fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
const _: fmi3SetInt64TYPE = Some(fmi3SetInt64);
const _: fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
const _: fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
const _: fmi3SetStringTYPE = Some(fmi3SetString);
const _: fmi3SetBinaryTYPE = Some(fmi3SetBinary);
const _: fmi3SetClockTYPE = Some(fmi3SetClock);
const _: fmi3GetNumberOfVariableDependenciesTYPE = Some(fmi3GetNumberOfVariableDependencies);
const _: fmi3GetVariableDependenciesTYPE = Some(fmi3GetVariableDependencies);
const _: fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
const _: fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
const _: fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
const _: fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);
const _: fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
const _: fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
const _: fmi3GetDirectionalDerivativeTYPE = Some(fmi3GetDirectionalDerivative);
const _: fmi3GetAdjointDerivativeTYPE = Some(fmi3GetAdjointDerivative);
const _: fmi3EnterConfigurationModeTYPE = Some(fmi3EnterConfigurationMode);
const _: fmi3ExitConfigurationModeTYPE = Some(fmi3ExitConfigurationMode);
const _: fmi3GetIntervalDecimalTYPE = Some(fmi3GetIntervalDecimal);
const _: fmi3GetIntervalFractionTYPE = Some(fmi3GetIntervalFraction);
const _: fmi3GetShiftDecimalTYPE = Some(fmi3GetShiftDecimal);
const _: fmi3GetShiftFractionTYPE = Some(fmi3GetShiftFraction);
const _: fmi3SetIntervalDecimalTYPE = Some(fmi3SetIntervalDecimal);
const _: fmi3SetIntervalFractionTYPE = Some(fmi3SetIntervalFraction);
const _: fmi3SetShiftDecimalTYPE = Some(fmi3SetShiftDecimal);
const _: fmi3SetShiftFractionTYPE = Some(fmi3SetShiftFraction);
const _: fmi3EvaluateDiscreteStatesTYPE = Some(fmi3EvaluateDiscreteStates);
const _: fmi3UpdateDiscreteStatesTYPE = Some(fmi3UpdateDiscreteStates);
const _: fmi3EnterContinuousTimeModeTYPE = Some(fmi3EnterContinuousTimeMode);
const _: fmi3CompletedIntegratorStepTYPE = Some(fmi3CompletedIntegratorStep);
const _: fmi3SetTimeTYPE = Some(fmi3SetTime);
const _: fmi3SetContinuousStatesTYPE = Some(fmi3SetContinuousStates);
const _: fmi3GetContinuousStateDerivativesTYPE = Some(fmi3GetContinuousStateDerivatives);
const _: fmi3GetEventIndicatorsTYPE = Some(fmi3GetEventIndicators);
const _: fmi3GetContinuousStatesTYPE = Some(fmi3GetContinuousStates);
const _: fmi3GetNominalsOfContinuousStatesTYPE = Some(fmi3GetNominalsOfContinuousStates);
const _: fmi3GetNumberOfEventIndicatorsTYPE = Some(fmi3GetNumberOfEventIndicators);
const _: fmi3GetNumberOfContinuousStatesTYPE = Some(fmi3GetNumberOfContinuousStates);
const _: fmi3EnterStepModeTYPE = Some(fmi3EnterStepMode);
const _: fmi3GetOutputDerivativesTYPE = Some(fmi3GetOutputDerivatives);
const _: fmi3DoStepTYPE = Some(fmi3DoStep);
const _: fmi3ActivateModelPartitionTYPE = Some(fmi3ActivateModelPartition);
