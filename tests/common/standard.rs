//! [`Standard`]: one driver over the C calls of FMI 2.0 and FMI 3.0, so that a test or a
//! check is written once and runs for both. Each standard implements it over its own
//! functions (common/fmi2.rs, common/fmi3.rs); the arguments are the same for both, and where
//! one standard has an argument the other lacks (FMI 3.0's array sizes `nValues`, its
//! experiment in fmi3EnterInitializationMode, fmi3DoStep's out-arguments) the driver
//! says so in a constant or fills it in.
//!
//! The calls take raw pointers, as the C functions do: the fuzzer hands them null pointers
//! and wrong sizes on purpose, which a robust FMU must refuse. [`Instance`] wraps them for
//! the ordinary test that wants an instance, a value, a step.
//!
//! Every function of a standard is listed with the [`Op`] it performs
//! ([`Standard::CALLS`]): the ops both standards have are what shared checks are written
//! against; [`Op::Own`] marks a function only one standard has.

use std::ffi::{c_char, c_void, CStr, CString};

use super::featured;
use super::table::{Allow, State};
use super::{Fmu, Log, Message, Status, DISCARD, ERROR, OK};

/// An instance of either standard (fmi2Component and fmi3Instance are both `void*`).
pub type Handle = *mut c_void;
/// A saved FMU state of either standard (fmi2FMUstate and fmi3FMUState are both `void*`).
pub type Saved = *mut c_void;
/// An array the FMU reads, and one it writes: where and how long.
pub type In<T> = (*const T, usize);
pub type Out<T> = (*mut T, usize);

/// What a function does, in words both standards share.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// A call without an instance that answers a string: the version (and FMI 2.0's types
    /// platform).
    Inquiry,
    Instantiate,
    FreeInstance,
    SetDebugLogging,
    /// FMI 2.0's fmi2SetupExperiment (FMI 3.0 takes the experiment on entering
    /// Initialization Mode).
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    /// Get or set Real (FMI 3.0: Float64) values.
    GetReal,
    SetReal,
    /// Get or set Integer (FMI 3.0: Int32) values.
    GetInteger,
    SetInteger,
    /// Get or set String values (the boost map's file, `assist.boostTable`).
    GetString,
    SetString,
    /// A getter or setter of a type the model has no variables of.
    Typeless,
    GetState,
    SetState,
    FreeState,
    SerializedSize,
    Serialize,
    Deserialize,
    DirectionalDerivative,
    AdjointDerivative,
    OutputDerivatives,
    DoStep,
    EnterEventMode,
    /// fmi2NewDiscreteStates, fmi3UpdateDiscreteStates.
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetContinuousStates,
    GetNominals,
    GetEventIndicators,
    /// A function only this standard has.
    Own,
}

/// One driver over a standard's C calls. The calls return the standard's status as it
/// came; nothing is checked here.
pub trait Standard: Sized {
    /// "FMI 2.0", "FMI 3.0".
    const NAME: &'static str;
    /// Every function with what it does, in the order of the standard's header.
    const CALLS: &'static [(&'static str, Op)];
    /// The state a call returning Error leaves an instance in: FMI 2.0's Error, FMI 3.0's
    /// Terminated (FMI 3.0 has no error state).
    const ERROR_STATE: State;
    /// The state a discarded step leaves a Co-Simulation instance in: FMI 2.0's Step
    /// Failed, FMI 3.0's Step Mode (with the last good state).
    const DISCARDED_STEP_STATE: State;
    /// Arrays come with their sizes (FMI 3.0's nValues, nSeed, nSensitivity); without,
    /// the size arguments of the calls below are not passed on.
    const SIZED_ARRAYS: bool;
    /// The experiment (start time, tolerance, stop time) has a call of its own, FMI 2.0's
    /// fmi2SetupExperiment; without, fmi3EnterInitializationMode takes it.
    const SETUP_EXPERIMENT: bool;

    /// Unpacks the .fmu and opens the library.
    fn load() -> Self;
    /// The unpacked FMU: the variables (both standards share the table and the value
    /// references) and the resources.
    fn fmu(&self) -> &Fmu;
    /// May `function` be called in `state` of an instance of the kind, by the standard?
    fn allowed(function: &str, me: bool, state: State) -> Allow;
    /// The states an instance of the kind can be in, as the table's columns.
    fn states(me: bool) -> &'static [State];

    /// The op of `function`.
    fn op(function: &str) -> Op {
        Self::CALLS.iter().find(|(f, _)| *f == function).unwrap_or_else(|| panic!("{} has no {function}", Self::NAME)).1
    }

    /// The (first) function that performs `op`, if the standard has one.
    fn name(op: Op) -> Option<&'static str> {
        Self::CALLS.iter().find(|(_, o)| *o == op).map(|(f, _)| *f)
    }

    fn vr(&self, name: &str) -> u32 {
        self.fmu().vr(name)
    }

    // Without an instance.

    /// The answer of an Op::Inquiry function and the answer the FMU must give.
    fn inquire(&self, function: &str) -> (String, &'static str);
    /// An instance of the kind with the host's logger writing into `log` (null if
    /// refused): the given instance name, the right token, loggingOn as asked.
    fn instantiate(&self, name: &CStr, me: bool, logging_on: bool, log: &Log) -> Handle;
    fn free_instance(&self, c: Handle);

    // The common calls.

    fn set_debug_logging(&self, c: Handle, on: bool, n: usize, categories: *const *const c_char) -> Status;
    fn setup_experiment(&self, _c: Handle, _tolerance: Option<f64>, _start: f64, _stop: Option<f64>) -> Status {
        unreachable!("{} has no fmi2SetupExperiment", Self::NAME)
    }
    /// Without SETUP_EXPERIMENT the experiment goes with this call, with it it is not used.
    fn enter_initialization_mode(&self, c: Handle, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Status;
    fn exit_initialization_mode(&self, c: Handle) -> Status;
    fn terminate(&self, c: Handle) -> Status;
    fn reset(&self, c: Handle) -> Status;
    fn get_real(&self, c: Handle, vrs: *const u32, n_vrs: usize, values: *mut f64, n_values: usize) -> Status;
    fn set_real(&self, c: Handle, vrs: *const u32, n_vrs: usize, values: *const f64, n_values: usize) -> Status;
    fn get_integer(&self, c: Handle, vrs: *const u32, n_vrs: usize, values: *mut i32, n_values: usize) -> Status;
    fn set_integer(&self, c: Handle, vrs: *const u32, n_vrs: usize, values: *const i32, n_values: usize) -> Status;
    fn get_string(&self, c: Handle, vrs: *const u32, n_vrs: usize, values: *mut *const c_char, n_values: usize) -> Status;
    fn set_string(&self, c: Handle, vrs: *const u32, n_vrs: usize, values: *const *const c_char, n_values: usize) -> Status;
    /// An Op::Typeless `function` with buffers of max(n_vrs, n_values) values (zeros).
    fn typeless(&self, function: &str, c: Handle, vrs: *const u32, n_vrs: usize, n_values: usize) -> Status;
    fn get_state(&self, c: Handle, state: *mut Saved) -> Status;
    fn set_state(&self, c: Handle, state: Saved) -> Status;
    fn free_state(&self, c: Handle, state: *mut Saved) -> Status;
    fn serialized_size(&self, c: Handle, state: Saved, size: *mut usize) -> Status;
    fn serialize(&self, c: Handle, state: Saved, bytes: *mut u8, size: usize) -> Status;
    fn deserialize(&self, c: Handle, bytes: *const u8, size: usize, state: *mut Saved) -> Status;
    /// The directional derivative, or (`adjoint`, FMI 3.0 only) the adjoint one.
    fn derivative(&self, adjoint: bool, c: Handle, unknowns: In<u32>, knowns: In<u32>, seed: In<f64>, sensitivity: Out<f64>) -> Status;
    fn output_derivatives(&self, c: Handle, vrs: *const u32, n_vrs: usize, orders: *const i32, values: *mut f64, n_values: usize) -> Status;
    /// A step and what fmi3DoStep says beside its status, written where the pointers are
    /// not null: eventHandlingNeeded, terminateSimulation, earlyReturn,
    /// lastSuccessfulTime. FMI 2.0 has no such arguments: after a step that returned OK or
    /// Discard its driver asks fmi2GetBooleanStatus(fmi2Terminated) and
    /// fmi2GetRealStatus(fmi2LastSuccessfulTime) instead, and writes false for the rest.
    #[allow(clippy::too_many_arguments)]
    fn do_step(&self, c: Handle, point: f64, h: f64, no_prior: bool, flags: [*mut bool; 3], last: *mut f64) -> Status;
    fn enter_event_mode(&self, c: Handle) -> Status;
    /// The flags (newDiscreteStatesNeeded, terminateSimulation,
    /// nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged,
    /// nextEventTimeDefined) and nextEventTime. FMI 2.0 has them in one struct: any null
    /// pointer makes it null.
    fn update_discrete_states(&self, c: Handle, flags: [*mut bool; 5], next_time: *mut f64) -> Status;
    fn enter_continuous_time_mode(&self, c: Handle) -> Status;
    fn completed_integrator_step(&self, c: Handle, no_prior: bool, enter_event_mode: *mut bool, terminate: *mut bool) -> Status;
    fn set_time(&self, c: Handle, time: f64) -> Status;
    fn set_continuous_states(&self, c: Handle, x: *const f64, n: usize) -> Status;
    /// Op::GetDerivatives, GetContinuousStates, GetNominals or GetEventIndicators.
    fn get_vector(&self, op: Op, c: Handle, values: *mut f64, n: usize) -> Status;
}

/// Inside an `impl Standard`, the calls whose C arguments are the driver's, one to one:
/// `one_to_one! { ffi; terminate: fmi2Terminate, ... }` (`ffi` calls the standard's
/// functions). Every other method with only the instance takes `c`.
#[macro_export]
macro_rules! one_to_one {
    ($ffi:ident; $($method:ident: $function:ident),* $(,)?) => { $($crate::one_to_one!(@ $ffi $method $function);)* };
    (@ $ffi:ident free_instance $f:ident) => { fn free_instance(&self, c: Handle) { $ffi!(self, $f(c)); } };
    (@ $ffi:ident get_state $f:ident) => { fn get_state(&self, c: Handle, state: *mut Saved) -> Status { $ffi!(self, $f(c, state)) } };
    (@ $ffi:ident set_state $f:ident) => { fn set_state(&self, c: Handle, state: Saved) -> Status { $ffi!(self, $f(c, state)) } };
    (@ $ffi:ident free_state $f:ident) => { fn free_state(&self, c: Handle, state: *mut Saved) -> Status { $ffi!(self, $f(c, state)) } };
    (@ $ffi:ident serialized_size $f:ident) => {
        fn serialized_size(&self, c: Handle, state: Saved, size: *mut usize) -> Status { $ffi!(self, $f(c, state, size)) }
    };
    (@ $ffi:ident serialize $f:ident) => {
        fn serialize(&self, c: Handle, state: Saved, bytes: *mut u8, size: usize) -> Status { $ffi!(self, $f(c, state, bytes as _, size)) }
    };
    (@ $ffi:ident deserialize $f:ident) => {
        fn deserialize(&self, c: Handle, bytes: *const u8, size: usize, state: *mut Saved) -> Status { $ffi!(self, $f(c, bytes as _, size, state)) }
    };
    (@ $ffi:ident set_time $f:ident) => { fn set_time(&self, c: Handle, time: f64) -> Status { $ffi!(self, $f(c, time)) } };
    (@ $ffi:ident set_continuous_states $f:ident) => {
        fn set_continuous_states(&self, c: Handle, x: *const f64, n: usize) -> Status { $ffi!(self, $f(c, x, n)) }
    };
    (@ $ffi:ident $method:ident $f:ident) => { fn $method(&self, c: Handle) -> Status { $ffi!(self, $f(c)) } };
}

/// The instances a test of a whole-FMU property runs: the defaults (the study's manual
/// steering), the featured instance, every feature on (common/featured.rs), with its
/// assist on the column and on the pinion, and steer-by-wire (common/featured.rs's preset)
/// with the column cut throughout and with the clutch closed mid-run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    Defaults,
    Featured,
    FeaturedPinion,
    ByWire,
    ByWireClutched,
}

impl Variant {
    pub const ALL: [Variant; 5] = [Variant::Defaults, Variant::Featured, Variant::FeaturedPinion, Variant::ByWire, Variant::ByWireClutched];

    /// The featured instance's location (an index of `featured::FEATURED_LOCATIONS`), or
    /// None for the defaults and steer-by-wire.
    pub fn location(self) -> Option<usize> {
        match self {
            Variant::Defaults | Variant::ByWire | Variant::ByWireClutched => None,
            Variant::Featured => Some(0),
            Variant::FeaturedPinion => Some(1),
        }
    }

    /// Every feature on, wherever the assist acts.
    pub fn is_featured(self) -> bool {
        self.location().is_some()
    }

    /// Steer-by-wire, the column cut or clutched.
    pub fn is_by_wire(self) -> bool {
        matches!(self, Variant::ByWire | Variant::ByWireClutched)
    }

    /// A torsion bar between the steering wheel and the lower column (every variant but the
    /// defaults' rigid column).
    pub fn has_torsion_bar(self) -> bool {
        self != Variant::Defaults
    }

    /// When the variant closes `sbw.clutch` mid-run (s), if it does.
    pub fn clutch_time(self) -> Option<f64> {
        (self == Variant::ByWireClutched).then_some(featured::BY_WIRE_CLUTCH_TIME)
    }
}

/// What a step says beside its status (see [`Standard::do_step`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    pub event_handling_needed: bool,
    pub terminate: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// One instance of either standard; freed on drop. `log` is boxed so its address, the
/// instance's environment, stays put.
pub struct Instance<'a, S: Standard = Fmu> {
    pub fmu: &'a S,
    pub c: Handle,
    pub log: Box<Log>,
    pub time: f64,
    /// A Model Exchange instance.
    pub me: bool,
    /// When [`Self::step`] closes `sbw.clutch` (the clutched steer-by-wire variant), until it has.
    pub clutch_at: Option<f64>,
}

impl<S: Standard> Drop for Instance<'_, S> {
    fn drop(&mut self) {
        self.fmu.free_instance(self.c);
    }
}

impl<'a, S: Standard> Instance<'a, S> {
    /// An instance of the kind in Instantiated; what instantiation logged is dropped.
    #[track_caller]
    pub fn new(fmu: &'a S, name: &str, me: bool, logging_on: bool) -> Self {
        let log = Box::<Log>::default();
        let c = fmu.instantiate(&CString::new(name).unwrap(), me, logging_on, &log);
        assert!(!c.is_null(), "{} instantiation failed: {:?}", S::NAME, log.take());
        log.take();
        Instance { fmu, c, log, time: 0.0, me, clutch_at: None }
    }

    /// Messages logged since the last call. FMI 2.0's must all have come as "%s" plus text.
    pub fn messages(&self) -> Vec<Message> {
        let messages = self.log.take();
        for m in &messages {
            assert!(m.format.as_deref().is_none_or(|f| f == "%s"), "the FMU passes its text as an argument, never as the format: {m:?}");
        }
        messages
    }

    /// Messages other than the logAll trace of every call.
    pub fn refusals(&self) -> Vec<Message> {
        self.messages().into_iter().filter(|m| m.status != OK).collect()
    }

    /// Asserts `status` is `expected` and a message of that status was logged containing
    /// every needle.
    #[track_caller]
    pub fn assert_status(&self, status: Status, expected: Status, needles: &[&str]) {
        let messages = self.refusals();
        assert_eq!(status, expected, "expected status {expected} for {needles:?}; log: {messages:#?}");
        assert!(
            messages.iter().any(|m| m.status == expected && needles.iter().all(|n| m.text.contains(n))),
            "no message with status {expected} containing all of {needles:?}; log: {messages:#?}"
        );
    }

    #[track_caller]
    pub fn assert_error(&self, status: Status, needles: &[&str]) {
        self.assert_status(status, ERROR, needles);
    }

    #[track_caller]
    pub fn assert_discard(&self, status: Status, needles: &[&str]) {
        self.assert_status(status, DISCARD, needles);
    }

    #[track_caller]
    pub fn assert_ok(&self, status: Status, what: &str) {
        assert_eq!(status, OK, "{what}: log {:#?}", self.refusals());
    }

    /// Into Initialization Mode at `start` (FMI 2.0: fmi2SetupExperiment first).
    pub fn start(&self, start: f64) -> Status {
        if S::SETUP_EXPERIMENT {
            let status = self.fmu.setup_experiment(self.c, None, start, None);
            if status != OK {
                return status;
            }
        }
        self.fmu.enter_initialization_mode(self.c, None, start, None)
    }

    pub fn exit(&self) -> Status {
        self.fmu.exit_initialization_mode(self.c)
    }

    /// Initialisation at t = 0 with `values` (Real, by name): all must succeed.
    #[track_caller]
    pub fn initialise(&mut self, values: &[(&str, f64)]) {
        self.assert_ok(self.start(0.0), "into Initialization Mode");
        for &(name, value) in values {
            self.assert_ok(self.set(name, value), name);
        }
        self.assert_ok(self.exit(), "out of Initialization Mode");
        self.time = 0.0;
    }

    /// Sets what makes the featured instance with its assist at
    /// `featured::FEATURED_LOCATIONS[location]` (common/featured.rs: every feature on), in
    /// Initialization Mode: assist.type, every Real, and the boost map by fmi2SetString /
    /// fmi3SetString.
    #[track_caller]
    pub fn set_featured(&self, location: usize) {
        let (_, assist_type, _) = featured::FEATURED_LOCATIONS[location];
        self.assert_ok(self.set_int(featured::FEATURED_TYPE_VARIABLE, assist_type), featured::FEATURED_TYPE_VARIABLE);
        for (name, value) in featured::FEATURED_REALS {
            self.assert_ok(self.set(name, value), name);
        }
        let map = featured::featured_map_at(location);
        let vr = self.fmu.vr(featured::FEATURED_MAP_VARIABLE);
        self.assert_ok(self.fmu.set_string(self.c, &vr, 1, &map.as_ptr(), 1), featured::FEATURED_MAP_VARIABLE);
    }

    /// Sets what makes [`featured::BY_WIRE_PRESET`] in Initialization Mode: its Integers,
    /// its Reals and its boost map.
    #[track_caller]
    pub fn set_by_wire(&self) {
        let (integers, reals, map) = featured::by_wire_values();
        for (name, value) in integers {
            self.assert_ok(self.set_int(name, value), name);
        }
        for (name, value) in reals {
            self.assert_ok(self.set(name, value), name);
        }
        let vr = self.fmu.vr(featured::FEATURED_MAP_VARIABLE);
        self.assert_ok(self.fmu.set_string(self.c, &vr, 1, &map.as_ptr(), 1), featured::FEATURED_MAP_VARIABLE);
    }

    /// Sets what makes `variant` in Initialization Mode; a clutched steer-by-wire instance
    /// then closes its clutch in [`Self::step`] at the variant's time.
    #[track_caller]
    pub fn set_variant(&mut self, variant: Variant) {
        if let Some(location) = variant.location() {
            self.set_featured(location);
        }
        if variant.is_by_wire() {
            self.set_by_wire();
        }
        self.clutch_at = variant.clutch_time();
    }

    /// Initialisation at t = 0 as `variant`, then `values` (Real, by name): all must succeed.
    #[track_caller]
    pub fn initialise_as(&mut self, variant: Variant, values: &[(&str, f64)]) {
        self.assert_ok(self.start(0.0), "into Initialization Mode");
        self.set_variant(variant);
        for &(name, value) in values {
            self.assert_ok(self.set(name, value), name);
        }
        self.assert_ok(self.exit(), "out of Initialization Mode");
        self.time = 0.0;
    }

    pub fn reset(&mut self) -> Status {
        self.time = 0.0;
        self.fmu.reset(self.c)
    }

    /// Reset and a fresh initialisation with `values`.
    #[track_caller]
    pub fn restart(&mut self, values: &[(&str, f64)]) {
        let status = self.reset();
        self.assert_ok(status, "reset");
        self.initialise(values);
    }

    pub fn set_vr(&self, vr: u32, value: f64) -> Status {
        self.fmu.set_real(self.c, &vr, 1, &value, 1)
    }

    pub fn set(&self, name: &str, value: f64) -> Status {
        self.set_vr(self.fmu.vr(name), value)
    }

    pub fn set_int(&self, name: &str, value: i32) -> Status {
        self.fmu.set_integer(self.c, &self.fmu.vr(name), 1, &value, 1)
    }

    pub fn get_vr(&self, vr: u32) -> (Status, f64) {
        let mut value = f64::NAN;
        let status = self.fmu.get_real(self.c, &vr, 1, &mut value, 1);
        (status, value)
    }

    #[track_caller]
    pub fn get(&self, name: &str) -> f64 {
        let (status, value) = self.get_vr(self.fmu.vr(name));
        self.assert_ok(status, name);
        value
    }

    /// Every output in one call.
    #[track_caller]
    pub fn outputs(&self) -> Vec<f64> {
        let fmu = self.fmu.fmu();
        let vrs: Vec<u32> = fmu.outputs.iter().map(|n| fmu.vr(n)).collect();
        let mut values = vec![f64::NAN; vrs.len()];
        let status = self.fmu.get_real(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), values.len());
        self.assert_ok(status, "the outputs");
        values
    }

    /// A step from `point`; the time moves on if it returned OK.
    pub fn step_from(&mut self, point: f64, h: f64) -> (Status, StepInfo) {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        let status = self.fmu.do_step(self.c, point, h, true, [&mut event, &mut terminate, &mut early], &mut last);
        if status == OK {
            self.time = point + h;
        }
        (status, StepInfo { event_handling_needed: event, terminate, early_return: early, last_successful_time: last })
    }

    /// A step of `h` that must succeed with nothing to report.
    #[track_caller]
    pub fn step(&mut self, h: f64) {
        self.close_the_clutch_when_due();
        let (status, info) = self.step_from(self.time, h);
        self.assert_ok(status, "the step");
        assert_eq!((info.event_handling_needed, info.terminate, info.early_return), (false, false, false), "no event, no termination, no early return");
    }

    /// The clutched steer-by-wire variant: `sbw.clutch` set to 1 at the first communication
    /// point at or after its time (once; a state restored past it carries the clutch).
    #[track_caller]
    pub fn close_the_clutch_when_due(&mut self) {
        if let Some(at) = self.clutch_at {
            if self.time >= at - 1e-9 {
                self.assert_ok(self.set_int("sbw.clutch", 1), "sbw.clutch");
                self.clutch_at = None;
            }
        }
    }

    /// A saved state of the instance, which must succeed.
    #[track_caller]
    pub fn save(&self) -> Saved {
        let mut state: Saved = std::ptr::null_mut();
        self.assert_ok(self.fmu.get_state(self.c, &mut state), "save the state");
        assert!(!state.is_null());
        state
    }

    /// The serialized `state`, which must succeed.
    #[track_caller]
    pub fn serialize(&self, state: Saved) -> Vec<u8> {
        let mut size = 0;
        self.assert_ok(self.fmu.serialized_size(self.c, state, &mut size), "the serialized size");
        let mut bytes = vec![0u8; size];
        self.assert_ok(self.fmu.serialize(self.c, state, bytes.as_mut_ptr(), size), "serialize");
        bytes
    }

    /// Frees `state`, which must succeed.
    #[track_caller]
    pub fn free_state(&self, mut state: Saved) {
        self.assert_ok(self.fmu.free_state(self.c, &mut state), "free the state");
        assert!(state.is_null());
    }
}

/// Stamps a test out for both standards: `for_each_standard!(name: function)` makes the
/// tests `name::fmi2` and `name::fmi3`, calling `function::<Fmu>()` and
/// `function::<Fmu3>()` (with the arguments given after the function, if any, and the
/// attributes given before the name on both).
#[macro_export]
macro_rules! for_each_standard {
    ($(#[$meta:meta])* $name:ident: $function:ident $(($($arg:expr),*))?) => {
        mod $name {
            #[test]
            $(#[$meta])*
            fn fmi2() {
                super::$function::<crate::common::Fmu>($($($arg),*)?)
            }

            #[test]
            $(#[$meta])*
            fn fmi3() {
                super::$function::<crate::common::fmi3::Fmu3>($($($arg),*)?)
            }
        }
    };
}
