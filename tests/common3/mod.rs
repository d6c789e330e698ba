//! Shared by the tests of the FMI 3.0 interface: the FMI 3.0 functions of the same binary
//! the FMI 2.0 tests load (the .fmu's binaries/linux64/SteeringSystem.so, unpacked by
//! `common::Fmu`; the FMI 3.0 .fmu is packaged elsewhere), every function typed by the
//! header (`fmi_sys::fmi3::fmi3XxxTYPE`), an FMI 3.0 logger that collects messages, and an
//! instance that frees itself.
//!
//! The value references and the instantiation token are those of the FMI 2.0
//! modelDescription.xml: the variable table and the token scheme are shared.

#![allow(dead_code)]

pub mod table;

use std::ffi::{c_void, CString};
use std::ptr;
use std::sync::Mutex;

use fmi_sys::fmi3::*;

use crate::common::{self, text};

pub const OK3: fmi3Status = fmi3Status_fmi3OK;
pub const DISCARD3: fmi3Status = fmi3Status_fmi3Discard;
pub const ERROR3: fmi3Status = fmi3Status_fmi3Error;

/// One call of the FMI 3.0 logger.
#[derive(Debug, Clone)]
#[allow(dead_code)] // every field shows in assertion messages
pub struct Message3 {
    pub status: fmi3Status,
    pub category: String,
    pub text: String,
}

/// What `instanceEnvironment` points to.
#[derive(Default)]
pub struct Log3 {
    pub messages: Mutex<Vec<Message3>>,
    /// Calls of the intermediate-update callback (the FMU must never make one).
    pub intermediate_updates: Mutex<usize>,
}

impl Log3 {
    pub fn take(&self) -> Vec<Message3> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }
}

/// The host's `fmi3LogMessageCallback`.
pub unsafe extern "C" fn log_message(environment: fmi3InstanceEnvironment, status: fmi3Status, category: fmi3String, message: fmi3String) {
    // SAFETY: every instance here is created with instanceEnvironment = a live &Log3.
    let Some(log) = (unsafe { (environment as *const Log3).as_ref() }) else { return };
    let entry = Message3 { status, category: unsafe { text(category) }, text: unsafe { text(message) } };
    log.messages.lock().unwrap().push(entry);
}

/// The host's `fmi3IntermediateUpdateCallback`: counts the calls.
pub unsafe extern "C" fn intermediate_update(
    environment: fmi3InstanceEnvironment,
    _time: fmi3Float64,
    _set_requested: fmi3Boolean,
    _get_allowed: fmi3Boolean,
    _step_finished: fmi3Boolean,
    _can_return_early: fmi3Boolean,
    _early_return_requested: *mut fmi3Boolean,
    _early_return_time: *mut fmi3Float64,
) {
    if let Some(log) = unsafe { (environment as *const Log3).as_ref() } {
        *log.intermediate_updates.lock().unwrap() += 1;
    }
}

macro_rules! api3 {
    ($($name:ident: $ty:ident),* $(,)?) => {
        /// Every function of fmi3Functions.h, with the header's types.
        #[allow(non_snake_case)]
        pub struct Api3 { $(pub $name: $ty,)* }

        impl Api3 {
            /// # Safety
            /// `library` must export the FMI 3.0 functions with the header's signatures.
            pub unsafe fn load(library: &libloading::Library) -> Api3 {
                Api3 { $($name: {
                    let symbol = unsafe { library.get::<$ty>(concat!(stringify!($name), "\0").as_bytes()) }
                        .unwrap_or_else(|e| panic!("{} is not exported: {e}", stringify!($name)));
                    assert!(symbol.is_some(), "{} is null", stringify!($name));
                    *symbol
                },)* }
            }
        }
    };
}

api3! {
    fmi3GetVersion: fmi3GetVersionTYPE,
    fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE,
    fmi3InstantiateModelExchange: fmi3InstantiateModelExchangeTYPE,
    fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE,
    fmi3InstantiateScheduledExecution: fmi3InstantiateScheduledExecutionTYPE,
    fmi3FreeInstance: fmi3FreeInstanceTYPE,
    fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE,
    fmi3ExitInitializationMode: fmi3ExitInitializationModeTYPE,
    fmi3EnterEventMode: fmi3EnterEventModeTYPE,
    fmi3Terminate: fmi3TerminateTYPE,
    fmi3Reset: fmi3ResetTYPE,
    fmi3GetFloat32: fmi3GetFloat32TYPE,
    fmi3GetFloat64: fmi3GetFloat64TYPE,
    fmi3GetInt8: fmi3GetInt8TYPE,
    fmi3GetUInt8: fmi3GetUInt8TYPE,
    fmi3GetInt16: fmi3GetInt16TYPE,
    fmi3GetUInt16: fmi3GetUInt16TYPE,
    fmi3GetInt32: fmi3GetInt32TYPE,
    fmi3GetUInt32: fmi3GetUInt32TYPE,
    fmi3GetInt64: fmi3GetInt64TYPE,
    fmi3GetUInt64: fmi3GetUInt64TYPE,
    fmi3GetBoolean: fmi3GetBooleanTYPE,
    fmi3GetString: fmi3GetStringTYPE,
    fmi3GetBinary: fmi3GetBinaryTYPE,
    fmi3GetClock: fmi3GetClockTYPE,
    fmi3SetFloat32: fmi3SetFloat32TYPE,
    fmi3SetFloat64: fmi3SetFloat64TYPE,
    fmi3SetInt8: fmi3SetInt8TYPE,
    fmi3SetUInt8: fmi3SetUInt8TYPE,
    fmi3SetInt16: fmi3SetInt16TYPE,
    fmi3SetUInt16: fmi3SetUInt16TYPE,
    fmi3SetInt32: fmi3SetInt32TYPE,
    fmi3SetUInt32: fmi3SetUInt32TYPE,
    fmi3SetInt64: fmi3SetInt64TYPE,
    fmi3SetUInt64: fmi3SetUInt64TYPE,
    fmi3SetBoolean: fmi3SetBooleanTYPE,
    fmi3SetString: fmi3SetStringTYPE,
    fmi3SetBinary: fmi3SetBinaryTYPE,
    fmi3SetClock: fmi3SetClockTYPE,
    fmi3GetNumberOfVariableDependencies: fmi3GetNumberOfVariableDependenciesTYPE,
    fmi3GetVariableDependencies: fmi3GetVariableDependenciesTYPE,
    fmi3GetFMUState: fmi3GetFMUStateTYPE,
    fmi3SetFMUState: fmi3SetFMUStateTYPE,
    fmi3FreeFMUState: fmi3FreeFMUStateTYPE,
    fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE,
    fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE,
    fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE,
    fmi3GetDirectionalDerivative: fmi3GetDirectionalDerivativeTYPE,
    fmi3GetAdjointDerivative: fmi3GetAdjointDerivativeTYPE,
    fmi3EnterConfigurationMode: fmi3EnterConfigurationModeTYPE,
    fmi3ExitConfigurationMode: fmi3ExitConfigurationModeTYPE,
    fmi3GetIntervalDecimal: fmi3GetIntervalDecimalTYPE,
    fmi3GetIntervalFraction: fmi3GetIntervalFractionTYPE,
    fmi3GetShiftDecimal: fmi3GetShiftDecimalTYPE,
    fmi3GetShiftFraction: fmi3GetShiftFractionTYPE,
    fmi3SetIntervalDecimal: fmi3SetIntervalDecimalTYPE,
    fmi3SetIntervalFraction: fmi3SetIntervalFractionTYPE,
    fmi3SetShiftDecimal: fmi3SetShiftDecimalTYPE,
    fmi3SetShiftFraction: fmi3SetShiftFractionTYPE,
    fmi3EvaluateDiscreteStates: fmi3EvaluateDiscreteStatesTYPE,
    fmi3UpdateDiscreteStates: fmi3UpdateDiscreteStatesTYPE,
    fmi3EnterContinuousTimeMode: fmi3EnterContinuousTimeModeTYPE,
    fmi3CompletedIntegratorStep: fmi3CompletedIntegratorStepTYPE,
    fmi3SetTime: fmi3SetTimeTYPE,
    fmi3SetContinuousStates: fmi3SetContinuousStatesTYPE,
    fmi3GetContinuousStateDerivatives: fmi3GetContinuousStateDerivativesTYPE,
    fmi3GetEventIndicators: fmi3GetEventIndicatorsTYPE,
    fmi3GetContinuousStates: fmi3GetContinuousStatesTYPE,
    fmi3GetNominalsOfContinuousStates: fmi3GetNominalsOfContinuousStatesTYPE,
    fmi3GetNumberOfEventIndicators: fmi3GetNumberOfEventIndicatorsTYPE,
    fmi3GetNumberOfContinuousStates: fmi3GetNumberOfContinuousStatesTYPE,
    fmi3EnterStepMode: fmi3EnterStepModeTYPE,
    fmi3GetOutputDerivatives: fmi3GetOutputDerivativesTYPE,
    fmi3DoStep: fmi3DoStepTYPE,
    fmi3ActivateModelPartition: fmi3ActivateModelPartitionTYPE,
}

/// Calls an FMI 3.0 function of `$fmu` (checked non-null when loaded).
#[macro_export]
macro_rules! ffi3 {
    ($fmu:expr, $name:ident($($arg:expr),* $(,)?)) => {
        // SAFETY: the arguments follow the header's contract or test the FMU's refusal of
        // arguments that break it in ways a robust FMU must survive.
        unsafe { ($fmu.api3.$name.unwrap())($($arg),*) }
    };
}

/// The FMU (its FMI 2.0 side, for value references, the token and comparisons) with the
/// FMI 3.0 functions of the same library.
pub struct Fmu3 {
    pub api3: Api3,
    pub fmu2: common::Fmu,
    /// The instantiationToken of SteeringSystem-fmi3.fmu's modelDescription.xml.
    pub token: CString,
}

/// The instantiationToken of the FMI 3.0 .fmu packaged beside the FMI 2.0 one.
fn instantiation_token() -> CString {
    let path = common::fmu_path().with_file_name("SteeringSystem-fmi3.fmu");
    let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut archive = zip::ZipArchive::new(file).expect("the FMI 3.0 .fmu is a zip archive");
    let mut xml = String::new();
    std::io::Read::read_to_string(&mut archive.by_name("modelDescription.xml").expect("modelDescription.xml"), &mut xml).unwrap();
    let start = xml.find("instantiationToken=\"").expect("an instantiationToken") + "instantiationToken=\"".len();
    let end = start + xml[start..].find('"').unwrap();
    CString::new(&xml[start..end]).unwrap()
}

impl Fmu3 {
    pub fn load() -> Fmu3 {
        let fmu2 = common::Fmu::load();
        // SAFETY: the FMU's binary, its FMI 3.0 exports checked against the header at build.
        let api3 = unsafe { Api3::load(&fmu2._library) };
        Fmu3 { api3, fmu2, token: instantiation_token() }
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.fmu2.vr(name)
    }

    /// fmi3InstantiateCoSimulation with the given arguments into `log`.
    pub fn instantiate_cs_raw(&self, log: &Log3, name: &str, token: Option<&str>, event_mode_used: bool, early_return_allowed: bool) -> fmi3Instance {
        let name = CString::new(name).unwrap();
        let token = token.map(|t| CString::new(t).unwrap());
        ffi3!(self, fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ref().map_or(ptr::null(), |t| t.as_ptr()),
            self.fmu2.resources.as_ptr(),
            false,
            true,
            event_mode_used,
            early_return_allowed,
            ptr::null(),
            0,
            log as *const Log3 as *mut c_void,
            Some(log_message),
            Some(intermediate_update),
        ))
    }

    /// A Co-Simulation instance in Instantiated, logging on, with the intermediate-update
    /// callback given and early return allowed.
    pub fn instance(&self, name: &str) -> Instance3<'_> {
        let log = Box::<Log3>::default();
        let token = self.token.to_str().unwrap();
        let c = self.instantiate_cs_raw(&log, name, Some(token), false, true);
        assert!(!c.is_null(), "fmi3InstantiateCoSimulation failed: {:?}", log.take());
        log.take();
        Instance3 { fmu: self, c, log, time: 0.0 }
    }

    /// A Model Exchange instance in Instantiated, logging on.
    pub fn me_instance(&self, name: &str) -> Instance3<'_> {
        let log = Box::<Log3>::default();
        let name = CString::new(name).unwrap();
        let c = ffi3!(self, fmi3InstantiateModelExchange(
            name.as_ptr(),
            self.token.as_ptr(),
            self.fmu2.resources.as_ptr(),
            false,
            true,
            &*log as *const Log3 as *mut c_void,
            Some(log_message),
        ));
        assert!(!c.is_null(), "fmi3InstantiateModelExchange failed: {:?}", log.take());
        log.take();
        Instance3 { fmu: self, c, log, time: 0.0 }
    }

    /// A Co-Simulation instance in Step Mode at t = 0, with `values` set in
    /// Initialization Mode.
    pub fn initialised(&self, name: &str, values: &[(&str, f64)]) -> Instance3<'_> {
        let mut i = self.instance(name);
        i.initialise(values);
        i
    }
}

/// One FMI 3.0 instance; freed on drop. `log` is boxed so its address, the instance's
/// environment, stays put.
pub struct Instance3<'a> {
    pub fmu: &'a Fmu3,
    pub c: fmi3Instance,
    pub log: Box<Log3>,
    pub time: f64,
}

impl Drop for Instance3<'_> {
    fn drop(&mut self) {
        ffi3!(self.fmu, fmi3FreeInstance(self.c));
    }
}

impl Instance3<'_> {
    pub fn messages(&self) -> Vec<Message3> {
        self.log.take()
    }

    /// Messages other than the logAll trace of every call.
    pub fn refusals(&self) -> Vec<Message3> {
        self.messages().into_iter().filter(|m| m.status != OK3).collect()
    }

    #[track_caller]
    pub fn assert_status(&self, status: fmi3Status, expected: fmi3Status, needles: &[&str]) {
        let messages = self.refusals();
        assert_eq!(status, expected, "{messages:#?}");
        assert!(
            messages.iter().any(|m| m.status == expected && needles.iter().all(|n| m.text.contains(n))),
            "no message with status {expected} containing {needles:?}: {messages:#?}"
        );
    }

    #[track_caller]
    pub fn assert_ok(&self, status: fmi3Status, what: &str) {
        assert_eq!(status, OK3, "{what}: {:#?}", self.refusals());
    }

    pub fn enter(&self, start: f64) -> fmi3Status {
        ffi3!(self.fmu, fmi3EnterInitializationMode(self.c, false, 0.0, start, false, 0.0))
    }

    pub fn exit(&self) -> fmi3Status {
        ffi3!(self.fmu, fmi3ExitInitializationMode(self.c))
    }

    #[track_caller]
    pub fn initialise(&mut self, values: &[(&str, f64)]) {
        self.assert_ok(self.enter(0.0), "fmi3EnterInitializationMode");
        for (name, value) in values {
            self.assert_ok(self.set(name, *value), name);
        }
        self.assert_ok(self.exit(), "fmi3ExitInitializationMode");
        self.time = 0.0;
    }

    pub fn set_vr(&self, vr: u32, value: f64) -> fmi3Status {
        ffi3!(self.fmu, fmi3SetFloat64(self.c, &vr, 1, &value, 1))
    }

    pub fn set(&self, name: &str, value: f64) -> fmi3Status {
        self.set_vr(self.fmu.vr(name), value)
    }

    pub fn set_int(&self, name: &str, value: i32) -> fmi3Status {
        let vr = self.fmu.vr(name);
        ffi3!(self.fmu, fmi3SetInt32(self.c, &vr, 1, &value, 1))
    }

    pub fn get_vr(&self, vr: u32) -> (fmi3Status, f64) {
        let mut value = f64::NAN;
        let status = ffi3!(self.fmu, fmi3GetFloat64(self.c, &vr, 1, &mut value, 1));
        (status, value)
    }

    #[track_caller]
    pub fn get(&self, name: &str) -> f64 {
        let (status, value) = self.get_vr(self.fmu.vr(name));
        self.assert_ok(status, name);
        value
    }

    /// Every output in one fmi3GetFloat64 call.
    #[track_caller]
    pub fn outputs(&self) -> Vec<f64> {
        let vrs: Vec<u32> = self.fmu.fmu2.outputs.iter().map(|n| self.fmu.vr(n)).collect();
        let mut values = vec![f64::NAN; vrs.len()];
        let status = ffi3!(self.fmu, fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), values.len()));
        self.assert_ok(status, "fmi3GetFloat64 of the outputs");
        values
    }

    /// fmi3DoStep with every out-argument; returns the status and (eventHandlingNeeded,
    /// terminateSimulation, earlyReturn, lastSuccessfulTime).
    pub fn do_step(&mut self, point: f64, h: f64) -> (fmi3Status, (bool, bool, bool, f64)) {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        let status = ffi3!(self.fmu, fmi3DoStep(self.c, point, h, true, &mut event, &mut terminate, &mut early, &mut last));
        if status == OK3 {
            self.time = point + h;
        }
        (status, (event, terminate, early, last))
    }

    #[track_caller]
    pub fn step(&mut self, h: f64) {
        let (status, flags) = self.do_step(self.time, h);
        self.assert_ok(status, "fmi3DoStep");
        assert_eq!((flags.0, flags.1, flags.2), (false, false, false), "no event, no termination, no early return");
    }
}
