//! Shared by the tests that call the built FMU's C interface: the .fmu unpacked and its
//! .so opened with libloading, every function typed by the standard's header
//! (`fmi_sys::fmi2::fmi2XxxTYPE`), a per-instance logger that collects messages, and an
//! `Instance` that frees itself.
//!
//! The logger (see [`logger`]) relies on the C calling convention of variadic calls on
//! Linux x86_64 (System V) and aarch64; the tests that use this module build only there.

#![allow(dead_code)]

pub mod jacobian;
pub mod rng;

use std::collections::HashMap;
use std::ffi::{c_char, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::ptr;
use std::sync::Mutex;

use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use fmi_sys::fmi2::*;
use libloading::Library;

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const H: f64 = 1e-3;

/// The packaged FMU. build.rs writes it to `<target dir>/fmu/SteeringSystem.fmu` whenever
/// this test binary is built; the target dir is `CARGO_TARGET_DIR` (relative paths taken
/// from the manifest directory, as build.rs does) or `<manifest>/target`.
pub fn fmu_path() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let target_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .or_else(|| option_env!("CARGO_TARGET_DIR").map(PathBuf::from));
    let path = match target_dir {
        Some(dir) => manifest.join(dir).join("fmu").join("SteeringSystem.fmu"),
        None => PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/target/fmu/SteeringSystem.fmu")),
    };
    assert!(path.is_file(), "{} is missing: build.rs should have packaged it", path.display());
    path
}

// ---------------------------------------------------------------------------------------
// The logger
// ---------------------------------------------------------------------------------------

/// One call of the logger.
#[derive(Debug, Clone)]
#[allow(dead_code)] // every field shows in assertion messages
pub struct Message {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    pub format: String,
    pub text: String,
}

/// What `componentEnvironment` points to.
#[derive(Default)]
pub struct Log {
    pub messages: Mutex<Vec<Message>>,
}

impl Log {
    pub fn take(&self) -> Vec<Message> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }
}

/// # Safety
/// `p` must be null or a NUL-terminated string.
pub unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        "<null>".into()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}

/// The host's logger, `void logger(env, instanceName, status, category, message, ...)`.
///
/// Defining a C-variadic function is unstable in Rust, so this is an ordinary
/// `extern "C"` function with one extra pointer parameter, transmuted to the variadic
/// pointer type of `fmi2CallbackFunctions::logger` (see [`callbacks`]). That is sound
/// for the calls this FMU makes: on Linux x86_64 (System V) and aarch64 the variadic
/// arguments of a call are passed exactly like ordinary ones, so the first variadic
/// argument arrives in the sixth integer register, where this function reads `arg0`
/// (the x86_64 `%al` vector-register count is simply ignored). The FMU always calls
/// `logger(env, name, status, category, "%s", text)` (src/fmi2/logging.rs), so `arg0` is
/// the message. Any other format is recorded verbatim without reading arguments, and the
/// tests assert that it never happens.
pub unsafe extern "C" fn logger(
    environment: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    arg0: *const c_char,
) {
    // SAFETY: every instance here is created with componentEnvironment = a live &Log.
    let Some(log) = (unsafe { (environment as *const Log).as_ref() }) else { return };
    let format = unsafe { text(format) };
    let message = Message {
        instance: unsafe { text(instance_name) },
        status,
        category: unsafe { text(category) },
        text: if format == "%s" { unsafe { text(arg0) } } else { format.clone() },
        format,
    };
    log.messages.lock().unwrap().push(message);
}

pub type NonVariadicLogger = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, *const c_char);
pub type VariadicLogger = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);

/// Callbacks whose logger writes into `log`. The FMU declares
/// canNotUseMemoryManagementFunctions="true", so no allocator is passed.
pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    // SAFETY: both are pointers to extern "C" functions; see `logger` for why calling the
    // non-variadic one through the variadic type is sound on this platform.
    let logger = unsafe { std::mem::transmute::<NonVariadicLogger, VariadicLogger>(logger as NonVariadicLogger) };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

// ---------------------------------------------------------------------------------------
// The library
// ---------------------------------------------------------------------------------------

macro_rules! api {
    ($($name:ident: $ty:ident),* $(,)?) => {
        /// Every function of the FMI 2.0 interfaces (Co-Simulation and Model Exchange), with
        /// the header's types.
        #[allow(non_snake_case)]
        pub struct Api { $(pub $name: $ty,)* }

        impl Api {
            /// # Safety
            /// `library` must be an FMI 2.0 binary whose exports have the header's signatures.
            pub unsafe fn load(library: &Library) -> Api {
                Api { $($name: {
                    let symbol = unsafe { library.get::<$ty>(concat!(stringify!($name), "\0").as_bytes()) }
                        .unwrap_or_else(|e| panic!("{} is not exported: {e}", stringify!($name)));
                    assert!(symbol.is_some(), "{} is null", stringify!($name));
                    *symbol
                },)* }
            }
        }
    };
}

api! {
    fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE,
    fmi2GetVersion: fmi2GetVersionTYPE,
    fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE,
    fmi2Instantiate: fmi2InstantiateTYPE,
    fmi2FreeInstance: fmi2FreeInstanceTYPE,
    fmi2SetupExperiment: fmi2SetupExperimentTYPE,
    fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE,
    fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
    fmi2Terminate: fmi2TerminateTYPE,
    fmi2Reset: fmi2ResetTYPE,
    fmi2GetReal: fmi2GetRealTYPE,
    fmi2GetInteger: fmi2GetIntegerTYPE,
    fmi2GetBoolean: fmi2GetBooleanTYPE,
    fmi2GetString: fmi2GetStringTYPE,
    fmi2SetReal: fmi2SetRealTYPE,
    fmi2SetInteger: fmi2SetIntegerTYPE,
    fmi2SetBoolean: fmi2SetBooleanTYPE,
    fmi2SetString: fmi2SetStringTYPE,
    fmi2GetFMUstate: fmi2GetFMUstateTYPE,
    fmi2SetFMUstate: fmi2SetFMUstateTYPE,
    fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
    fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
    fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
    fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
    fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE,
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
    fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE,
    fmi2DoStep: fmi2DoStepTYPE,
    fmi2CancelStep: fmi2CancelStepTYPE,
    fmi2GetStatus: fmi2GetStatusTYPE,
    fmi2GetRealStatus: fmi2GetRealStatusTYPE,
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE,
    fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE,
    fmi2GetStringStatus: fmi2GetStringStatusTYPE,
    fmi2EnterEventMode: fmi2EnterEventModeTYPE,
    fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE,
    fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE,
    fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE,
    fmi2SetTime: fmi2SetTimeTYPE,
    fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE,
    fmi2GetDerivatives: fmi2GetDerivativesTYPE,
    fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE,
    fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE,
    fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE,
}

/// Calls an FMI function of `$fmu` (checked non-null when loaded).
#[macro_export]
macro_rules! ffi {
    ($fmu:expr, $name:ident($($arg:expr),* $(,)?)) => {
        // SAFETY: the arguments follow the header's contract or test the FMU's refusal of
        // arguments that break it in ways a robust FMU must survive (null pointers, values).
        unsafe { ($fmu.api.$name.unwrap())($($arg),*) }
    };
}

/// The unpacked FMU with its library open.
pub struct Fmu {
    pub api: Api,
    pub guid: CString,
    pub resources: CString,
    pub vrs: HashMap<String, u32>,
    /// Names of the Real variables.
    pub reals: Vec<String>,
    /// Names of the outputs.
    pub outputs: Vec<String>,
    /// Names of the variables in value-reference order (index = position + 1).
    pub names: Vec<String>,
    /// ModelStructure: every output and every state derivative (Model Exchange) by name,
    /// with the names of the knowns it depends on.
    pub dependencies: Vec<(String, Vec<String>)>,
    // Dropped last: the library is closed only after every function pointer is gone, then
    // the unpacked archive is removed.
    pub _library: Library,
    pub _unpacked: Fmi2Import,
}

impl Fmu {
    /// Unpacks the .fmu (the `fmi` crate's import is used only to unzip it into a temporary
    /// directory and parse modelDescription.xml) and opens the .so found inside.
    pub fn load() -> Fmu {
        let unpacked: Fmi2Import = fmi::import::from_path(fmu_path()).expect("unpack the FMU");
        let md = unpacked.model_description();
        let identifier = &md.co_simulation.as_ref().expect("Co-Simulation").model_identifier;
        assert_eq!(identifier, "SteeringSystem");
        let so = unpacked.archive_path().join("binaries").join("linux64").join(format!("{identifier}.so"));
        assert!(so.is_file(), "{} is not in the FMU", so.display());
        // SAFETY: loading the FMU runs no initialisers with preconditions.
        let library = unsafe { Library::new(&so) }.expect("dlopen the FMU's binary");
        // SAFETY: an FMI 2.0 binary, checked against the header's types at its build.
        let api = unsafe { Api::load(&library) };
        let vrs = md.get_model_variables().map(|v| (v.name.clone(), v.value_reference)).collect();
        let reals = md
            .get_model_variables()
            .filter(|v| matches!(v.elem, fmi::fmi2::schema::ScalarVariableElement::Real(_)))
            .map(|v| v.name.clone())
            .collect();
        let outputs = md
            .get_model_variables()
            .filter(|v| v.causality == fmi::fmi2::schema::Causality::Output)
            .map(|v| v.name.clone())
            .collect();
        let names: Vec<String> = md.get_model_variables().map(|v| v.name.clone()).collect();
        let structure = &md.model_structure;
        let dependencies = structure
            .outputs
            .unknowns
            .iter()
            .chain(structure.derivatives.unknowns.iter())
            .map(|u| {
                let name = |index: u32| names[index as usize - 1].clone();
                (name(u.index), u.dependencies.iter().map(|&d| name(d)).collect())
            })
            .collect();
        Fmu {
            outputs,
            names,
            dependencies,
            api,
            guid: CString::new(md.guid.clone()).unwrap(),
            resources: CString::new(unpacked.canonical_resource_path_string()).unwrap(),
            vrs,
            reals,
            _library: library,
            _unpacked: unpacked,
        }
    }

    pub fn vr(&self, name: &str) -> u32 {
        *self.vrs.get(name).unwrap_or_else(|| panic!("modelDescription.xml has no variable {name}"))
    }

    /// A value reference that names no variable.
    pub fn unknown_vr(&self) -> u32 {
        self.vrs.values().max().unwrap() + 17
    }

    /// fmi2Instantiate with the given arguments; returns the component (maybe null) and
    /// whatever was logged.
    pub fn instantiate_raw(
        &self,
        name: Option<&CStr>,
        fmu_type: fmi2Type,
        guid: Option<&CStr>,
        with_callbacks: bool,
    ) -> (fmi2Component, Vec<Message>) {
        let log = Log::default();
        let functions = callbacks(&log);
        let c = ffi!(self, fmi2Instantiate(
            name.map_or(ptr::null(), CStr::as_ptr),
            fmu_type,
            guid.map_or(ptr::null(), CStr::as_ptr),
            self.resources.as_ptr(),
            if with_callbacks { &functions } else { ptr::null() },
            0,
            0,
        ));
        if !c.is_null() {
            // The instance keeps `log` as its environment: free it while `log` lives.
            ffi!(self, fmi2FreeInstance(c));
        }
        let messages = log.take();
        (c, messages)
    }

    pub fn instance(&self, name: &str) -> Instance<'_> {
        self.instance_of(name, fmi2Type_fmi2CoSimulation)
    }

    /// An instance of the interface `fmu_type` (Co-Simulation or Model Exchange).
    pub fn instance_of(&self, name: &str, fmu_type: fmi2Type) -> Instance<'_> {
        let log = Box::<Log>::default();
        let functions = callbacks(&log);
        let name = CString::new(name).unwrap();
        let c = ffi!(self, fmi2Instantiate(
            name.as_ptr(),
            fmu_type,
            self.guid.as_ptr(),
            self.resources.as_ptr(),
            &functions,
            0,
            0,
        ));
        assert!(!c.is_null(), "fmi2Instantiate failed: {:?}", log.take());
        Instance { fmu: self, c, log, time: 0.0, me: fmu_type == fmi2Type_fmi2ModelExchange }
    }

    /// An instance in stepComplete at t = 0, with `values` (Real, by name) set during
    /// initialisation.
    pub fn initialised(&self, name: &str, values: &[(&str, f64)]) -> Instance<'_> {
        let mut instance = self.instance(name);
        instance.initialise(values);
        instance
    }
}

/// One instance; freed on drop. `log` is boxed so its address, the instance's
/// componentEnvironment, stays put.
pub struct Instance<'a> {
    pub fmu: &'a Fmu,
    pub c: fmi2Component,
    pub log: Box<Log>,
    pub time: f64,
    /// A Model Exchange instance.
    pub me: bool,
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        ffi!(self.fmu, fmi2FreeInstance(self.c));
    }
}

impl Instance<'_> {
    /// Messages logged since the last call. Every one must have come as "%s" plus text.
    pub fn messages(&self) -> Vec<Message> {
        let messages = self.log.take();
        for m in &messages {
            assert_eq!(m.format, "%s", "the FMU passes its text as an argument, never as the format: {m:?}");
        }
        messages
    }

    /// Asserts `status` is fmi2Error and an error was logged containing every needle.
    #[track_caller]
    pub fn assert_error(&self, status: fmi2Status, needles: &[&str]) {
        let messages = self.messages();
        assert_eq!(status, ERROR, "expected fmi2Error for {needles:?}; log: {messages:#?}");
        assert!(
            messages.iter().any(|m| m.status == ERROR && needles.iter().all(|n| m.text.contains(n))),
            "no error message containing all of {needles:?}; log: {messages:#?}"
        );
    }

    /// Asserts `status` is fmi2Discard and a discard was logged containing every needle.
    #[track_caller]
    pub fn assert_discard(&self, status: fmi2Status, needles: &[&str]) {
        let messages = self.messages();
        assert_eq!(status, DISCARD, "expected fmi2Discard for {needles:?}; log: {messages:#?}");
        assert!(
            messages.iter().any(|m| m.status == DISCARD && needles.iter().all(|n| m.text.contains(n))),
            "no discard message containing all of {needles:?}; log: {messages:#?}"
        );
    }

    #[track_caller]
    pub fn assert_ok(&self, status: fmi2Status, what: &str) {
        assert_eq!(status, OK, "{what}: log {:#?}", self.messages());
    }

    pub fn setup(&self, start: f64) -> fmi2Status {
        ffi!(self.fmu, fmi2SetupExperiment(self.c, 0, 0.0, start, 0, 0.0))
    }

    pub fn enter(&self) -> fmi2Status {
        ffi!(self.fmu, fmi2EnterInitializationMode(self.c))
    }

    pub fn exit(&self) -> fmi2Status {
        ffi!(self.fmu, fmi2ExitInitializationMode(self.c))
    }

    pub fn reset(&mut self) -> fmi2Status {
        self.time = 0.0;
        ffi!(self.fmu, fmi2Reset(self.c))
    }

    /// Setup at t = 0, initialisation with `values`, exit: all must succeed.
    #[track_caller]
    pub fn initialise(&mut self, values: &[(&str, f64)]) {
        self.assert_ok(self.setup(0.0), "fmi2SetupExperiment");
        self.assert_ok(self.enter(), "fmi2EnterInitializationMode");
        for &(name, value) in values {
            self.assert_ok(self.set(name, value), name);
        }
        self.assert_ok(self.exit(), "fmi2ExitInitializationMode");
        self.time = 0.0;
    }

    /// fmi2Reset and a fresh initialisation with `values`.
    #[track_caller]
    pub fn restart(&mut self, values: &[(&str, f64)]) {
        let status = self.reset();
        self.assert_ok(status, "fmi2Reset");
        self.initialise(values);
    }

    pub fn set_vr(&self, vr: u32, value: f64) -> fmi2Status {
        ffi!(self.fmu, fmi2SetReal(self.c, &vr, 1, &value))
    }

    pub fn set(&self, name: &str, value: f64) -> fmi2Status {
        self.set_vr(self.fmu.vr(name), value)
    }

    pub fn get_vr(&self, vr: u32) -> (fmi2Status, f64) {
        let mut value = f64::NAN;
        let status = ffi!(self.fmu, fmi2GetReal(self.c, &vr, 1, &mut value));
        (status, value)
    }

    #[track_caller]
    pub fn get(&self, name: &str) -> f64 {
        let (status, value) = self.get_vr(self.fmu.vr(name));
        self.assert_ok(status, name);
        value
    }

    pub fn do_step(&mut self, point: f64, h: f64) -> fmi2Status {
        let status = ffi!(self.fmu, fmi2DoStep(self.c, point, h, 1));
        if status == OK {
            self.time = point + h;
        }
        status
    }

    #[track_caller]
    pub fn step(&mut self, h: f64) {
        let status = self.do_step(self.time, h);
        self.assert_ok(status, "fmi2DoStep");
    }
}

// ---------------------------------------------------------------------------------------
// The standard's call-state table
// ---------------------------------------------------------------------------------------

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    EventMode,
    ContinuousTimeMode,
}

pub const STATES: [State; 6] =
    [State::Instantiated, State::InitializationMode, State::StepComplete, State::StepFailed, State::Terminated, State::Error];

/// The standard's call-state table (FMI 2.0.4 section 4.2.4), written out here apart
/// from the FMU's own table in src/fmi2/state_machine.rs: which of the reachable states allow the call. Columns in the order
/// of STATES: I, N, C, F, T, E.
pub const TABLE: &[(&str, [bool; 6])] = &[
    ("fmi2SetDebugLogging", [true, true, true, true, true, true]),
    ("fmi2SetupExperiment", [true, false, false, false, false, false]),
    ("fmi2EnterInitializationMode", [true, false, false, false, false, false]),
    ("fmi2ExitInitializationMode", [false, true, false, false, false, false]),
    ("fmi2Terminate", [false, false, true, true, false, false]),
    ("fmi2Reset", [true, true, true, true, true, true]),
    ("fmi2GetReal", [false, true, true, true, true, true]),
    ("fmi2GetInteger", [false, true, true, true, true, true]),
    ("fmi2GetBoolean", [false, true, true, true, true, true]),
    ("fmi2GetString", [false, true, true, true, true, true]),
    ("fmi2SetReal", [true, true, true, false, false, false]),
    ("fmi2SetInteger", [true, true, true, false, false, false]),
    ("fmi2SetBoolean", [true, true, true, false, false, false]),
    ("fmi2SetString", [true, true, true, false, false, false]),
    ("fmi2GetFMUstate", [true, true, true, true, true, true]),
    ("fmi2SetFMUstate", [true, true, true, true, true, true]),
    ("fmi2FreeFMUstate", [true, true, true, true, true, true]),
    ("fmi2SerializedFMUstateSize", [true, true, true, true, true, true]),
    ("fmi2SerializeFMUstate", [true, true, true, true, true, true]),
    ("fmi2DeSerializeFMUstate", [true, true, true, true, true, true]),
    ("fmi2GetDirectionalDerivative", [false, true, true, true, true, true]),
    ("fmi2SetRealInputDerivatives", [true, true, true, false, false, false]),
    ("fmi2GetRealOutputDerivatives", [false, false, true, true, true, true]),
    ("fmi2DoStep", [false, false, true, false, false, false]),
    ("fmi2CancelStep", [false, false, false, false, false, false]),
    ("fmi2GetStatus", [false, false, true, true, true, false]),
    ("fmi2GetRealStatus", [false, false, true, true, true, false]),
    ("fmi2GetIntegerStatus", [false, false, true, true, true, false]),
    ("fmi2GetBooleanStatus", [false, false, true, true, true, false]),
    ("fmi2GetStringStatus", [false, false, true, true, true, false]),
];

/// May `function` be called in `state` of a Co-Simulation instance, by the standard?
pub fn allowed(function: &str, state: State) -> bool {
    if ME_FUNCTIONS.contains(&function) {
        return false;
    }
    let row = TABLE.iter().find(|(f, _)| *f == function).unwrap_or_else(|| panic!("{function} is not in the table"));
    STATES.iter().position(|s| *s == state).is_some_and(|k| row.1[k])
}

/// The states of a Model Exchange instance.
pub const ME_STATES: [State; 6] =
    [State::Instantiated, State::InitializationMode, State::EventMode, State::ContinuousTimeMode, State::Terminated, State::Error];

/// The functions of Model Exchange only.
pub const ME_FUNCTIONS: [&str; 10] = [
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

/// The standard's Model Exchange call-state table (FMI 2.0.4 section 3.2.3), written out
/// apart from the FMU's own: columns in the order of ME_STATES: I, N, V (event mode), K
/// (continuous-time mode), T, E. Co-Simulation's own functions are allowed nowhere.
pub const ME_TABLE: &[(&str, [bool; 6])] = &[
    ("fmi2SetDebugLogging", [true, true, true, true, true, true]),
    ("fmi2SetupExperiment", [true, false, false, false, false, false]),
    ("fmi2EnterInitializationMode", [true, false, false, false, false, false]),
    ("fmi2ExitInitializationMode", [false, true, false, false, false, false]),
    ("fmi2Terminate", [false, false, true, true, false, false]),
    ("fmi2Reset", [true, true, true, true, true, true]),
    ("fmi2GetReal", [false, true, true, true, true, true]),
    ("fmi2GetInteger", [false, true, true, true, true, true]),
    ("fmi2GetBoolean", [false, true, true, true, true, true]),
    ("fmi2GetString", [false, true, true, true, true, true]),
    ("fmi2SetReal", [true, true, true, true, false, false]),
    ("fmi2SetInteger", [true, true, true, true, false, false]),
    ("fmi2SetBoolean", [true, true, true, true, false, false]),
    ("fmi2SetString", [true, true, true, true, false, false]),
    ("fmi2GetFMUstate", [true, true, true, true, true, true]),
    ("fmi2SetFMUstate", [true, true, true, true, true, true]),
    ("fmi2FreeFMUstate", [true, true, true, true, true, true]),
    ("fmi2SerializedFMUstateSize", [true, true, true, true, true, true]),
    ("fmi2SerializeFMUstate", [true, true, true, true, true, true]),
    ("fmi2DeSerializeFMUstate", [true, true, true, true, true, true]),
    ("fmi2GetDirectionalDerivative", [false, true, true, true, true, true]),
    ("fmi2EnterEventMode", [false, false, true, true, false, false]),
    ("fmi2NewDiscreteStates", [false, false, true, false, false, false]),
    ("fmi2EnterContinuousTimeMode", [false, false, true, false, false, false]),
    ("fmi2CompletedIntegratorStep", [false, false, false, true, false, false]),
    ("fmi2SetTime", [false, false, true, true, false, false]),
    ("fmi2SetContinuousStates", [false, false, false, true, false, false]),
    ("fmi2GetDerivatives", [false, false, true, true, true, true]),
    ("fmi2GetEventIndicators", [false, true, true, true, true, true]),
    ("fmi2GetContinuousStates", [false, true, true, true, true, true]),
    ("fmi2GetNominalsOfContinuousStates", [true, false, true, true, true, true]),
];

/// May `function` be called in `state` of a Model Exchange instance, by the standard?
pub fn allowed_me(function: &str, state: State) -> bool {
    let Some(row) = ME_TABLE.iter().find(|(f, _)| *f == function) else { return false };
    ME_STATES.iter().position(|s| *s == state).is_some_and(|k| row.1[k])
}

/// A number from the environment (the fuzzers' FUZZ_CALLS, FUZZ_SEED, FREE_CYCLES), or the
/// default.
pub fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

pub fn deg(x: f64) -> f64 {
    x.to_radians()
}

