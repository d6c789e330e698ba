//! A randomised call-sequence fuzzer over the built .so's FMI 3.0 C interface, Co-Simulation
//! and Model Exchange instances side by side: what tests/fuzz_calls.rs does for FMI 2.0.
//!
//! Random fmi3 functions (every one that takes an instance: getters and setters of every
//! type, FMU state save, restore, serialize and deserialize with intact and corrupted
//! blobs, directional derivatives with random knowns, unknowns and seeds, the Model
//! Exchange functions with trial states near the current ones, fmi3DoStep with odd step
//! sizes and communication points, clocks, configuration and discrete states) on up to four
//! instances of either kind (and null), with null pointers where the FMU must check them and
//! wrong nValues. Beside the FMU runs a shadow of the standard's FMI 3.0 state machines (the
//! tables in tests/common3/table.rs); FMI 3.0 has no error state, so after an fmi3Error the
//! shadow is Terminated. Every call is checked:
//! - it returns OK, Discard or Error, nothing else, and Discard only where a refused value
//!   or a discarded step can cause it;
//! - a call the standard does not allow in the shadow state returns fmi3Error;
//! - every fmi3Error and fmi3Discard of an instance whose logging of them is on was
//!   explained in the log, naming the function; an instance made with loggingOn = false
//!   (and not switched on since) logs nothing at all;
//! - every Float64 returned with OK is finite (values, states, derivatives, nominals,
//!   directional derivatives for finite seeds, lastSuccessfulTime);
//! - an intact blob deserializes, an altered one never does;
//! - a saved state is taken only by an instance of the kind that saved it.
//!
//! FUZZ_CALLS sets the number of calls (default 1,000,000), FUZZ_SEED the seed. The run
//! prints the calls, the statuses, the Model Exchange share and how many distinct
//! (kind, function, state) triples it covered. The same binary runs under valgrind in
//! scripts/memcheck.sh.

#![cfg(all(target_os = "linux", any(target_arch = "x86_64", target_arch = "aarch64")))]

mod common;
mod common3;

use std::collections::HashSet;
use std::ffi::{c_void, CString};
use std::ptr;

use common::env_number;
use common::rng::Rng;
use common3::table::{allowed3, Allow, State3, CS_STATES3, ME_STATES3, TABLE3};
use common3::*;
use fmi_sys::fmi3::*;

const VALUES: [f64; 16] = [
    0.0, 1.0, -1.0, 0.5, 1e-3, -0.3, 1.5707963267948966, 1.6, 2.0, 115.0, 1e6, -1e6, 1e300, f64::NAN, f64::INFINITY, f64::NEG_INFINITY,
];
/// Step sizes: mostly the master's 1 ms, and odd ones (none so long that the fuzzer spends
/// its time integrating).
const STEPS: [f64; 12] = [1e-3, 1e-3, 1e-3, 1e-3, 5e-4, 2e-3, 0.05, 0.2, 0.0, -1e-3, f64::NAN, 1e-9];

/// The functions that may return fmi3Discard: a refused value or a discarded step.
const DISCARDING: [&str; 7] = [
    "fmi3SetFloat64",
    "fmi3SetInt32",
    "fmi3DoStep",
    "fmi3SetContinuousStates",
    "fmi3SetTime",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetDirectionalDerivative",
];

/// The functions without an instance, or that make or free one, beside TABLE3's.
const LIFECYCLE: [&str; 5] =
    ["fmi3GetVersion", "fmi3InstantiateCoSimulation", "fmi3InstantiateModelExchange", "fmi3InstantiateScheduledExecution", "fmi3FreeInstance"];

/// One instance slot: the FMU's pointer, its log, and what the shadow knows of it.
struct Slot {
    c: fmi3Instance,
    /// A Model Exchange instance (else Co-Simulation).
    me: bool,
    log: Box<Log3>,
    state: State3,
    time: f64,
    /// loggingOn at instantiation (Reset goes back to it).
    logging_on: bool,
    /// logStatusDiscard and logStatusError are on, as far as the shadow knows.
    discards_logged: bool,
    errors_logged: bool,
    /// Nothing at all may be logged (loggingOn = false, nothing switched on since).
    silent: bool,
    /// The last calls on this instance, for failure messages.
    history: Vec<String>,
    /// A log-message callback was given (else nothing can be logged).
    has_logger: bool,
}

struct Saved {
    state: fmi3FMUState,
    shadow: State3,
    time: f64,
    me: bool,
}

struct Blob {
    bytes: Vec<u8>,
    shadow: State3,
    time: f64,
    me: bool,
}

struct Fuzzer<'a> {
    fmu: &'a Fmu3,
    rng: Rng,
    slots: Vec<Option<Slot>>,
    saved: Vec<Saved>,
    blobs: Vec<Blob>,
    n_variables: u32,
    /// Unknowns (outputs, derivatives) and knowns (states, Real inputs) of the directional
    /// derivatives, by value reference.
    unknown_vrs: Vec<u32>,
    known_vrs: Vec<u32>,
    n_outputs: usize,
    calls: u64,
    /// (Model Exchange, function, state) triples called.
    triples: HashSet<(bool, &'static str, State3)>,
    statuses: [u64; 3],
    me_calls: u64,
    /// Intact and altered blobs deserialized where the call is allowed.
    blobs_checked: [u64; 2],
    foreign_states_refused: u64,
}

fn all_functions() -> Vec<&'static str> {
    TABLE3.iter().map(|(f, _, _)| *f).chain(LIFECYCLE).collect()
}

impl<'a> Fuzzer<'a> {
    fn new(fmu: &'a Fmu3, seed: u64) -> Self {
        let fmu2 = &fmu.fmu2;
        const STATES: [&str; 7] =
            ["steeringWheel.angle", "steeringWheel.speed", "column.angle", "column.speed", "rack.position", "rack.velocity", "assist.laggedTorque"];
        const INPUTS: [&str; 6] =
            ["driver.steeringWheelAngle", "driver.steeringWheelTorque", "kingpin.momentLeft", "kingpin.momentRight", "vehicle.speed", "assist.torqueExternal"];
        let mut unknown_vrs: Vec<u32> = fmu2.outputs.iter().map(|n| fmu.vr(n)).collect();
        unknown_vrs.extend(STATES.iter().map(|s| fmu.vr(&format!("der({s})"))));
        let known_vrs = STATES.iter().chain(INPUTS.iter()).map(|n| fmu.vr(n)).collect();
        Fuzzer {
            fmu,
            rng: Rng(seed),
            slots: (0..4).map(|_| None).collect(),
            saved: Vec::new(),
            blobs: Vec::new(),
            n_variables: fmu2.vrs.len() as u32,
            n_outputs: fmu2.outputs.len(),
            unknown_vrs,
            known_vrs,
            calls: 0,
            triples: HashSet::new(),
            statuses: [0; 3],
            me_calls: 0,
            blobs_checked: [0; 2],
            foreign_states_refused: 0,
        }
    }

    fn vr(&mut self) -> u32 {
        if self.rng.chance(85) {
            self.rng.below(self.n_variables as usize) as u32
        } else {
            // Past the table, FMI 3.0's time (1000), and the largest.
            self.rng.pick(&[self.n_variables, self.n_variables + 1, 1000, u32::MAX])
        }
    }

    fn vrs(&mut self) -> Vec<u32> {
        let n = self.rng.below(4);
        (0..n).map(|_| self.vr()).collect()
    }

    /// Value references and nValues: nValues is wrong 5 % of the time.
    fn vrs_and_n(&mut self) -> (Vec<u32>, usize) {
        let vrs = self.vrs();
        let n = if self.rng.chance(5) { vrs.len() + self.rng.pick(&[1, 2]) } else { vrs.len() };
        (vrs, n)
    }

    fn value(&mut self) -> f64 {
        if self.rng.chance(20) {
            self.rng.unit()
        } else {
            self.rng.pick(&VALUES)
        }
    }

    /// A pointer to `items`, or null 3 % of the time when items are expected.
    fn ptr<T>(&mut self, items: &[T]) -> *const T {
        if !items.is_empty() && self.rng.chance(3) {
            ptr::null()
        } else {
            items.as_ptr()
        }
    }

    fn ptr_mut<T>(&mut self, items: &mut [T]) -> *mut T {
        if !items.is_empty() && self.rng.chance(3) {
            ptr::null_mut()
        } else {
            items.as_mut_ptr()
        }
    }

    /// A pointer to one value, null 3 % of the time.
    fn out<T>(&mut self, value: &mut T) -> *mut T {
        if self.rng.chance(3) {
            ptr::null_mut()
        } else {
            value as *mut T
        }
    }

    fn instantiate(&mut self, slot: usize) {
        let fmu = self.fmu;
        let log = Box::<Log3>::default();
        let environment = &*log as *const Log3 as *mut c_void;
        let name = CString::new(if self.rng.chance(96) { "fuzzed" } else { self.rng.pick(&["", " "]) }).unwrap();
        let token_kind = if self.rng.chance(92) { 0 } else { self.rng.pick(&[1, 2]) };
        let bad_token = CString::new("{not-the-token}").unwrap();
        let token = match token_kind {
            0 => fmu.token.as_ptr(),
            1 => bad_token.as_ptr(),
            _ => ptr::null(),
        };
        let logging_on = self.rng.chance(75);
        let with_logger = self.rng.chance(98);
        let logger: fmi3LogMessageCallback = if with_logger { Some(log_message) } else { None };
        let kind = self.rng.below(100);
        let resources = fmu.fmu2.resources.as_ptr();
        let (c, function, me, extra_ok) = if kind < 48 {
            let event_mode_used = self.rng.chance(3);
            let required = [self.vr()];
            let n_required = if self.rng.chance(3) { 1 } else { 0 };
            let c = ffi3!(fmu, fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token,
                resources,
                false,
                logging_on,
                event_mode_used,
                self.rng.chance(50),
                required.as_ptr(),
                n_required,
                environment,
                logger,
                if self.rng.chance(50) { Some(intermediate_update) } else { None },
            ));
            (c, "fmi3InstantiateCoSimulation", false, !event_mode_used && n_required == 0)
        } else if kind < 97 {
            let c = ffi3!(fmu, fmi3InstantiateModelExchange(name.as_ptr(), token, resources, false, logging_on, environment, logger));
            (c, "fmi3InstantiateModelExchange", true, true)
        } else {
            let c = ffi3!(fmu, fmi3InstantiateScheduledExecution(
                name.as_ptr(),
                token,
                resources,
                false,
                logging_on,
                environment,
                logger,
                None,
                None,
                None
            ));
            (c, "fmi3InstantiateScheduledExecution", false, false)
        };
        self.calls += 1;
        let valid = token_kind == 0 && !name.to_bytes().iter().all(u8::is_ascii_whitespace) && extra_ok;
        assert_eq!(!c.is_null(), valid, "{function} must succeed exactly for valid arguments");
        let messages = log.take();
        if c.is_null() {
            // A refused instantiation is always explained, whatever loggingOn says.
            if with_logger {
                assert!(messages.iter().any(|m| m.status == ERROR3 && m.text.contains(function)), "{function}: {messages:?}");
            }
            return;
        }
        if !logging_on {
            assert!(messages.is_empty(), "loggingOn = false: nothing is logged: {messages:?}");
        }
        let on = logging_on && with_logger;
        self.slots[slot] = Some(Slot {
            c,
            me,
            log,
            state: State3::Instantiated,
            time: 0.0,
            logging_on: on,
            discards_logged: on,
            errors_logged: on,
            silent: !on,
            history: vec![format!("{function} loggingOn {logging_on}, callback {with_logger}")],
            has_logger: with_logger,
        });
    }

    fn free(&mut self, slot: usize) {
        if let Some(s) = self.slots[slot].take() {
            ffi3!(self.fmu, fmi3FreeInstance(s.c));
        }
    }

    /// One random call; checks what it returned.
    fn step(&mut self, functions: &[&'static str]) {
        let slot = self.rng.below(self.slots.len());
        if self.slots[slot].is_none() {
            self.instantiate(slot);
            return;
        }
        let use_null = self.rng.chance(2);
        let (shadow, me, time, c, logging) = {
            let s = self.slots[slot].as_ref().unwrap();
            let logger = s.has_logger;
            (s.state, s.me, s.time, if use_null { ptr::null_mut() } else { s.c }, (s.silent || !logger, s.discards_logged && logger, s.errors_logged && logger))
        };
        // Half the time a call that moves this instance on, so that every state is visited
        // often; the other half anything at all.
        let onward: &[&'static str] = match shadow {
            State3::Instantiated => &["fmi3EnterInitializationMode", "fmi3EnterInitializationMode", "fmi3SetFloat64", "fmi3GetFloat64"],
            State3::InitializationMode => &["fmi3ExitInitializationMode", "fmi3ExitInitializationMode", "fmi3SetFloat64", "fmi3SetInt32", "fmi3GetFloat64"],
            State3::StepMode => &["fmi3DoStep", "fmi3DoStep", "fmi3DoStep", "fmi3SetFloat64", "fmi3GetFloat64", "fmi3GetFMUState", "fmi3GetDirectionalDerivative"],
            State3::EventMode => &[
                "fmi3EnterContinuousTimeMode",
                "fmi3EnterContinuousTimeMode",
                "fmi3UpdateDiscreteStates",
                "fmi3SetFloat64",
                "fmi3SetInt32",
                "fmi3GetContinuousStateDerivatives",
            ],
            State3::ContinuousTimeMode => &[
                "fmi3SetContinuousStates",
                "fmi3GetContinuousStateDerivatives",
                "fmi3SetTime",
                "fmi3CompletedIntegratorStep",
                "fmi3GetFloat64",
                "fmi3SetFloat64",
                "fmi3EnterEventMode",
                "fmi3GetDirectionalDerivative",
                "fmi3GetFMUState",
            ],
            State3::Terminated => &["fmi3Reset", "fmi3Reset", "fmi3SetFMUState", "fmi3GetFloat64", "fmi3FreeInstance"],
        };
        let function = if self.rng.chance(50) {
            self.rng.pick(onward)
        } else if self.rng.chance(30) {
            if me {
                self.rng.pick(&["fmi3SetContinuousStates", "fmi3GetContinuousStateDerivatives", "fmi3CompletedIntegratorStep", "fmi3GetContinuousStates"])
            } else {
                "fmi3DoStep"
            }
        } else if self.rng.chance(20) {
            self.rng.pick(&["fmi3SetFloat64", "fmi3GetFloat64", "fmi3SetInt32", "fmi3GetInt32"])
        } else {
            self.rng.pick(functions)
        };
        match function {
            "fmi3InstantiateCoSimulation" | "fmi3InstantiateModelExchange" | "fmi3InstantiateScheduledExecution" => {
                self.free(slot);
                self.instantiate(slot);
                return;
            }
            "fmi3FreeInstance" => {
                if use_null {
                    // Ignored, as the standard says.
                    ffi3!(self.fmu, fmi3FreeInstance(ptr::null_mut()));
                } else {
                    self.free(slot);
                }
                self.calls += 1;
                return;
            }
            "fmi3GetVersion" => {
                let version = ffi3!(self.fmu, fmi3GetVersion());
                // SAFETY: a static NUL-terminated string.
                assert_eq!(unsafe { common::text(version) }, "3.0");
                self.calls += 1;
                return;
            }
            _ => {}
        }
        let (status, next) = self.call(function, c, shadow, time, me);
        self.calls += 1;
        self.me_calls += me as u64;
        assert!(
            status == OK3 || status == ERROR3 || (status == DISCARD3 && DISCARDING.contains(&function)),
            "{function} returned {status} in {shadow:?}"
        );
        self.statuses[match status {
            OK3 => 0,
            DISCARD3 => 1,
            _ => 2,
        }] += 1;
        if c.is_null() {
            assert_eq!(status, ERROR3, "{function} with a null instance");
            return;
        }
        if allowed3(function, me, shadow) == Allow::No {
            assert_eq!(status, ERROR3, "{function} is not allowed in {shadow:?} ({}) and must be refused", if me { "ME" } else { "CS" });
        }
        self.triples.insert((me, function, shadow));
        let s = self.slots[slot].as_mut().unwrap();
        let messages = s.log.take();
        if s.history.len() > 40 {
            s.history.remove(0);
        }
        s.history.push(format!("{function} in {shadow:?}: {status}, {} messages, silent {}", messages.len(), s.silent));
        // What was logged was logged under the logging before the call; fmi3SetDebugLogging
        // and fmi3Reset change it on the way.
        let (silent, discards_logged, errors_logged) = logging;
        if silent && !matches!(function, "fmi3SetDebugLogging" | "fmi3Reset") {
            assert!(messages.is_empty(), "{function}: nothing may be logged with logging off: {messages:?}; {:#?}", s.history);
        }
        // The function named, or the inquiry the call began with.
        let named = |text: &str| {
            text.contains(function)
                || (function == "fmi3GetVariableDependencies" && text.contains("fmi3GetNumberOfVariableDependencies"))
                || (function == "fmi3SerializeFMUState" && text.contains("fmi3SerializedFMUStateSize"))
                || (function == "fmi3SetContinuousStates" && text.contains("fmi3GetContinuousStates"))
        };
        if status == ERROR3 && errors_logged {
            assert!(messages.iter().any(|m| m.status == ERROR3 && named(&m.text)), "{function}: unexplained fmi3Error: {messages:?}; {:#?}", s.history);
        }
        if status == DISCARD3 && discards_logged {
            assert!(
                messages.iter().any(|m| m.status == DISCARD3 && m.text.contains(function)),
                "{function}: unexplained fmi3Discard: {messages:?}"
            );
        }
        // The shadow: FMI 3.0 has no error state.
        if status == ERROR3 {
            s.state = State3::Terminated;
        } else if let Some((state, time)) = next {
            s.state = state;
            s.time = time;
        }
    }

    fn slot_of(&mut self, c: fmi3Instance) -> Option<&mut Slot> {
        self.slots.iter_mut().flatten().find(|s| s.c == c)
    }

    /// Is the call allowed on a live instance in `shadow`, by the standard?
    fn live_and_allowed(c: fmi3Instance, function: &str, me: bool, shadow: State3) -> bool {
        !c.is_null() && allowed3(function, me, shadow) == Allow::Yes
    }

    /// Makes the call; returns its status and, unless it is an error, the shadow's next
    /// (state, time).
    fn call(&mut self, function: &'static str, c: fmi3Instance, shadow: State3, time: f64, me: bool) -> (fmi3Status, Option<(State3, f64)>) {
        let fmu = self.fmu;
        let stay = Some((shadow, time));
        let allowed = Self::live_and_allowed(c, function, me, shadow);
        match function {
            "fmi3SetDebugLogging" => {
                let names: Vec<CString> = (0..self.rng.below(3))
                    .map(|_| CString::new(self.rng.pick(&["logEvents", "logAll", "logStatusError", "logStatusDiscard", "bogus"])).unwrap())
                    .collect();
                let pointers: Vec<*const std::ffi::c_char> = names.iter().map(|n| n.as_ptr()).collect();
                let on = self.rng.chance(60);
                let p = self.ptr(&pointers);
                let status = ffi3!(fmu, fmi3SetDebugLogging(c, on, pointers.len(), p));
                if status == OK3 {
                    let has = |name: &str| names.is_empty() || names.iter().any(|n| n.to_str() == Ok(name));
                    let (errors, discards) = (has("logStatusError"), has("logStatusDiscard"));
                    if let Some(s) = self.slot_of(c) {
                        if errors {
                            s.errors_logged = on;
                        }
                        if discards {
                            s.discards_logged = on;
                        }
                        if on {
                            s.silent = false;
                        } else if names.is_empty() {
                            s.silent = true;
                        }
                    }
                }
                (status, stay)
            }
            "fmi3EnterInitializationMode" => {
                let start = self.rng.pick(&[0.0, 0.0, 0.0, 1.0, f64::NAN]);
                let stop_defined = self.rng.chance(30);
                let stop = self.rng.pick(&[10.0, 0.5, -1.0]);
                let status = ffi3!(fmu, fmi3EnterInitializationMode(c, self.rng.chance(50), 1e-6, start, stop_defined, stop));
                (status, Some((State3::InitializationMode, start)))
            }
            "fmi3ExitInitializationMode" => {
                let next = if me { State3::EventMode } else { State3::StepMode };
                (ffi3!(fmu, fmi3ExitInitializationMode(c)), Some((next, time)))
            }
            "fmi3EnterEventMode" => {
                let status = ffi3!(fmu, fmi3EnterEventMode(c));
                if !me {
                    assert_eq!(status, ERROR3, "Co-Simulation without eventModeUsed never enters Event Mode");
                }
                (status, Some((State3::EventMode, time)))
            }
            "fmi3Terminate" => (ffi3!(fmu, fmi3Terminate(c)), Some((State3::Terminated, time))),
            "fmi3Reset" => {
                let status = ffi3!(fmu, fmi3Reset(c));
                if status == OK3 {
                    if let Some(s) = self.slot_of(c) {
                        (s.errors_logged, s.discards_logged, s.silent) = (s.logging_on, s.logging_on, !s.logging_on);
                    }
                }
                (status, Some((State3::Instantiated, 0.0)))
            }
            "fmi3GetFloat64" => {
                let (vrs, n) = self.vrs_and_n();
                let mut values = vec![0.0; vrs.len().max(n)];
                let (pv, pval) = (self.ptr(&vrs), self.ptr_mut(&mut values));
                let status = ffi3!(fmu, fmi3GetFloat64(c, pv, vrs.len(), pval, n));
                if allowed && n != vrs.len() {
                    assert_eq!(status, ERROR3, "fmi3GetFloat64 with nValues {n} for {} value references", vrs.len());
                }
                if status == OK3 {
                    assert!(values.iter().all(|v| v.is_finite()), "fmi3GetFloat64 gave {values:?} for {vrs:?} in {shadow:?}");
                }
                (status, stay)
            }
            "fmi3GetInt32" => {
                let (vrs, n) = self.vrs_and_n();
                let mut values = vec![0; vrs.len().max(n)];
                let (pv, pval) = (self.ptr(&vrs), self.ptr_mut(&mut values));
                let status = ffi3!(fmu, fmi3GetInt32(c, pv, vrs.len(), pval, n));
                if allowed && n != vrs.len() {
                    assert_eq!(status, ERROR3, "fmi3GetInt32 with nValues {n} for {} value references", vrs.len());
                }
                if status == OK3 {
                    // driver.mode (value reference 0) is 1 or 2, assist.type 0 to 3.
                    for (&vr, &m) in vrs.iter().zip(&values) {
                        let range = if vr == 0 { 1..=2 } else { 0..=3 };
                        assert!(range.contains(&m), "Int32 {vr} = {m}: {values:?}");
                    }
                }
                (status, stay)
            }
            "fmi3SetFloat64" => {
                let (vrs, n) = self.vrs_and_n();
                let values: Vec<f64> = (0..vrs.len().max(n)).map(|_| self.value()).collect();
                let (pv, pval) = (self.ptr(&vrs), self.ptr(&values));
                let status = ffi3!(fmu, fmi3SetFloat64(c, pv, vrs.len(), pval, n));
                if allowed && n != vrs.len() {
                    assert_eq!(status, ERROR3, "fmi3SetFloat64 with nValues {n} for {} value references", vrs.len());
                }
                (status, stay)
            }
            "fmi3SetInt32" => {
                let vrs: Vec<u32> = (0..self.rng.below(3)).map(|_| if self.rng.chance(70) { 0 } else { self.vr() }).collect();
                let n = if self.rng.chance(5) { vrs.len() + 1 } else { vrs.len() };
                let values: Vec<i32> = (0..n.max(vrs.len())).map(|_| self.rng.pick(&[1, 2, 2, 0, 3, -1])).collect();
                let (pv, pval) = (self.ptr(&vrs), self.ptr(&values));
                (ffi3!(fmu, fmi3SetInt32(c, pv, vrs.len(), pval, n)), stay)
            }
            "fmi3GetFloat32" | "fmi3GetInt8" | "fmi3GetUInt8" | "fmi3GetInt16" | "fmi3GetUInt16" | "fmi3GetUInt32" | "fmi3GetInt64"
            | "fmi3GetUInt64" | "fmi3GetBoolean" | "fmi3GetString" | "fmi3GetBinary" | "fmi3SetFloat32" | "fmi3SetInt8" | "fmi3SetUInt8"
            | "fmi3SetInt16" | "fmi3SetUInt16" | "fmi3SetUInt32" | "fmi3SetInt64" | "fmi3SetUInt64" | "fmi3SetBoolean" | "fmi3SetString"
            | "fmi3SetBinary" => {
                let (vrs, n) = self.vrs_and_n();
                let status = self.typeless(function, c, &vrs, n);
                // The model has no variables of these types: only an empty call succeeds.
                if status == OK3 {
                    assert!(vrs.is_empty() && n == 0, "{function} of {vrs:?} (nValues {n}) must be refused");
                }
                if allowed && (vrs.is_empty() && n == 0) {
                    assert_eq!(status, OK3, "{function} of nothing");
                }
                (status, stay)
            }
            "fmi3GetClock" | "fmi3SetClock" => {
                let vrs = self.vrs();
                let mut values = vec![false; vrs.len()];
                let (pv, pval) = (self.ptr(&vrs), self.ptr_mut(&mut values));
                let status = if function == "fmi3GetClock" {
                    ffi3!(fmu, fmi3GetClock(c, pv, vrs.len(), pval))
                } else {
                    ffi3!(fmu, fmi3SetClock(c, pv, vrs.len(), pval))
                };
                if status == OK3 {
                    assert!(vrs.is_empty(), "{function}: the model has no clocks");
                }
                (status, stay)
            }
            "fmi3GetIntervalDecimal" | "fmi3GetIntervalFraction" | "fmi3GetShiftDecimal" | "fmi3GetShiftFraction" | "fmi3SetIntervalDecimal"
            | "fmi3SetIntervalFraction" | "fmi3SetShiftDecimal" | "fmi3SetShiftFraction" => {
                let vrs = self.vrs();
                let n = vrs.len().max(1);
                let (mut reals, mut counters, mut resolutions, mut qualifiers) = (vec![0.0; n], vec![0u64; n], vec![1u64; n], vec![0; n]);
                let (v, k) = (vrs.as_ptr(), vrs.len());
                let status = match function {
                    "fmi3GetIntervalDecimal" => ffi3!(fmu, fmi3GetIntervalDecimal(c, v, k, reals.as_mut_ptr(), qualifiers.as_mut_ptr())),
                    "fmi3GetIntervalFraction" => ffi3!(fmu, fmi3GetIntervalFraction(
                        c,
                        v,
                        k,
                        counters.as_mut_ptr(),
                        resolutions.as_mut_ptr(),
                        qualifiers.as_mut_ptr()
                    )),
                    "fmi3GetShiftDecimal" => ffi3!(fmu, fmi3GetShiftDecimal(c, v, k, reals.as_mut_ptr())),
                    "fmi3GetShiftFraction" => ffi3!(fmu, fmi3GetShiftFraction(c, v, k, counters.as_mut_ptr(), resolutions.as_mut_ptr())),
                    "fmi3SetIntervalDecimal" => ffi3!(fmu, fmi3SetIntervalDecimal(c, v, k, reals.as_ptr())),
                    "fmi3SetIntervalFraction" => ffi3!(fmu, fmi3SetIntervalFraction(c, v, k, counters.as_ptr(), resolutions.as_ptr())),
                    "fmi3SetShiftDecimal" => ffi3!(fmu, fmi3SetShiftDecimal(c, v, k, reals.as_ptr())),
                    _ => ffi3!(fmu, fmi3SetShiftFraction(c, v, k, counters.as_ptr(), resolutions.as_ptr())),
                };
                assert_eq!(status, ERROR3, "{function}: the model has no clocks");
                (status, stay)
            }
            "fmi3GetNumberOfVariableDependencies" | "fmi3GetVariableDependencies" => {
                let vr = self.vr();
                let mut count = usize::MAX;
                let p = self.out(&mut count);
                let status = ffi3!(fmu, fmi3GetNumberOfVariableDependencies(c, vr, p));
                if status == OK3 {
                    assert!(count <= self.n_variables as usize, "{count} dependencies of {vr}");
                }
                if function == "fmi3GetNumberOfVariableDependencies" || status != OK3 {
                    return (status, if status == ERROR3 { None } else { stay });
                }
                let n = if self.rng.chance(10) { count + 1 } else { count };
                let m = n.max(1);
                let (mut dependent, mut independents, mut elements, mut kinds) = (vec![9usize; m], vec![0u32; m], vec![9usize; m], vec![9; m]);
                let (pd, pi) = (self.ptr_mut(&mut dependent), self.ptr_mut(&mut independents));
                let (pe, pk) = (self.ptr_mut(&mut elements), self.ptr_mut(&mut kinds));
                let status = ffi3!(fmu, fmi3GetVariableDependencies(c, vr, pd, pi, pe, pk, n));
                if status == OK3 {
                    assert_eq!(n, count, "nDependencies must match");
                    assert!(independents[..n].iter().all(|&v| v < self.n_variables), "{independents:?}");
                }
                (status, stay)
            }
            "fmi3GetFMUState" => {
                let reuse = !self.saved.is_empty() && self.rng.chance(30);
                let mut state = if reuse { self.saved[0].state } else { ptr::null_mut() };
                let target = self.out(&mut state);
                let status = ffi3!(fmu, fmi3GetFMUState(c, target));
                if status == OK3 {
                    assert!(!state.is_null());
                    let saved = Saved { state, shadow, time, me };
                    if reuse {
                        self.saved[0] = saved;
                    } else if self.saved.len() < 4 {
                        self.saved.push(saved);
                    } else {
                        let mut s = saved.state;
                        assert_eq!(ffi3!(fmu, fmi3FreeFMUState(c, &mut s)), OK3);
                    }
                }
                (status, stay)
            }
            "fmi3SetFMUState" => {
                if self.saved.is_empty() || self.rng.chance(5) {
                    let status = ffi3!(fmu, fmi3SetFMUState(c, ptr::null_mut()));
                    assert_eq!(status, ERROR3, "a null FMU state is refused");
                    return (status, None);
                }
                let k = self.rng.below(self.saved.len());
                let (state, next) = (self.saved[k].state, (self.saved[k].shadow, self.saved[k].time));
                let status = ffi3!(fmu, fmi3SetFMUState(c, state));
                if self.saved[k].me != me && !c.is_null() {
                    assert_eq!(status, ERROR3, "a state saved by the other kind of instance is refused");
                    self.foreign_states_refused += 1;
                }
                (status, Some(next))
            }
            "fmi3FreeFMUState" => {
                if self.saved.is_empty() || self.rng.chance(10) {
                    let mut null: fmi3FMUState = ptr::null_mut();
                    let target = if self.rng.chance(50) { &mut null as *mut fmi3FMUState } else { ptr::null_mut() };
                    return (ffi3!(fmu, fmi3FreeFMUState(c, target)), stay);
                }
                let k = self.rng.below(self.saved.len());
                let mut state = self.saved[k].state;
                let status = ffi3!(fmu, fmi3FreeFMUState(c, &mut state));
                if status == OK3 {
                    assert!(state.is_null());
                    self.saved.swap_remove(k);
                }
                (status, stay)
            }
            "fmi3SerializedFMUStateSize" => {
                let state = if self.saved.is_empty() { ptr::null_mut() } else { self.saved[self.rng.below(self.saved.len())].state };
                let mut size = 0;
                let p = self.out(&mut size);
                let status = ffi3!(fmu, fmi3SerializedFMUStateSize(c, state, p));
                if status == OK3 {
                    assert!(size > 0);
                }
                (status, stay)
            }
            "fmi3SerializeFMUState" => {
                if self.saved.is_empty() {
                    return (ffi3!(fmu, fmi3SerializeFMUState(c, ptr::null_mut(), ptr::null_mut(), 0)), stay);
                }
                let k = self.rng.below(self.saved.len());
                let (state, blob_shadow, blob_time, blob_me) = (self.saved[k].state, self.saved[k].shadow, self.saved[k].time, self.saved[k].me);
                let mut size = 0;
                let sized = ffi3!(fmu, fmi3SerializedFMUStateSize(c, state, &mut size));
                if sized != OK3 {
                    return (sized, None);
                }
                let wrong = self.rng.chance(5);
                let mut bytes = vec![0u8; if wrong { size / 2 } else { size }];
                let p = self.ptr_mut(&mut bytes);
                let status = ffi3!(fmu, fmi3SerializeFMUState(c, state, p, bytes.len()));
                assert!(status == ERROR3 || !wrong, "a buffer of the wrong size is refused");
                if status == OK3 && self.blobs.len() < 4 {
                    self.blobs.push(Blob { bytes, shadow: blob_shadow, time: blob_time, me: blob_me });
                }
                (status, stay)
            }
            "fmi3DeserializeFMUState" => {
                if self.blobs.is_empty() {
                    let mut state: fmi3FMUState = ptr::null_mut();
                    let status = ffi3!(fmu, fmi3DeserializeFMUState(c, ptr::null(), 8, &mut state));
                    assert_eq!(status, ERROR3, "null bytes are refused");
                    return (status, None);
                }
                let k = self.rng.below(self.blobs.len());
                let mut bytes = self.blobs[k].bytes.clone();
                let altered = self.rng.chance(50);
                if altered {
                    if self.rng.chance(50) {
                        let at = self.rng.below(bytes.len());
                        bytes[at] ^= 1 << self.rng.below(8);
                    } else {
                        bytes.truncate(self.rng.below(bytes.len()));
                    }
                }
                let mut state: fmi3FMUState = ptr::null_mut();
                let status = ffi3!(fmu, fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut state));
                if allowed {
                    let why = self.slot_of(c).map(|s| s.log.messages.lock().unwrap().clone()).unwrap_or_default();
                    assert_eq!(status == OK3, !altered, "an intact blob is read back, an altered one refused: {why:?}");
                    self.blobs_checked[altered as usize] += 1;
                }
                if status == OK3 {
                    let b = &self.blobs[k];
                    let saved = Saved { state, shadow: b.shadow, time: b.time, me: b.me };
                    if self.saved.len() < 4 {
                        self.saved.push(saved);
                    } else {
                        assert_eq!(ffi3!(fmu, fmi3FreeFMUState(c, &mut state)), OK3);
                    }
                }
                (status, stay)
            }
            "fmi3GetDirectionalDerivative" | "fmi3GetAdjointDerivative" => {
                let meaningful = self.rng.chance(60);
                let (unknowns, knowns) = if meaningful {
                    let (nu, nk) = (1 + self.rng.below(4), 1 + self.rng.below(4));
                    // Co-Simulation: the outputs over the inputs; Model Exchange: the
                    // derivatives too, over the states too.
                    let (unknown_pool, known_pool) = if me {
                        (&self.unknown_vrs[..], &self.known_vrs[..])
                    } else {
                        (&self.unknown_vrs[..self.n_outputs], &self.known_vrs[7..])
                    };
                    let unknowns: Vec<u32> = (0..nu).map(|_| self.rng.pick(unknown_pool)).collect();
                    let knowns: Vec<u32> = (0..nk).map(|_| self.rng.pick(known_pool)).collect();
                    (unknowns, knowns)
                } else {
                    (self.vrs(), self.vrs())
                };
                let n_seed = if self.rng.chance(4) { knowns.len() + 1 } else { knowns.len() };
                let n_sensitivity = if self.rng.chance(4) { unknowns.len() + 1 } else { unknowns.len() };
                let seeds: Vec<f64> = (0..n_seed.max(knowns.len())).map(|_| self.value()).collect();
                let mut out = vec![f64::NAN; n_sensitivity.max(unknowns.len())];
                let (pu, pk, ps, po) = (self.ptr(&unknowns), self.ptr(&knowns), self.ptr(&seeds), self.ptr_mut(&mut out));
                let status = if function == "fmi3GetDirectionalDerivative" {
                    ffi3!(fmu, fmi3GetDirectionalDerivative(c, pu, unknowns.len(), pk, knowns.len(), ps, n_seed, po, n_sensitivity))
                } else {
                    ffi3!(fmu, fmi3GetAdjointDerivative(c, pu, unknowns.len(), pk, knowns.len(), ps, n_seed, po, n_sensitivity))
                };
                if allowed && (n_seed != knowns.len() || n_sensitivity != unknowns.len()) {
                    assert_eq!(status, ERROR3, "{function}: nSeed {n_seed} / nSensitivity {n_sensitivity} against {} knowns, {} unknowns", knowns.len(), unknowns.len());
                }
                if status == OK3 {
                    assert_eq!(function, "fmi3GetDirectionalDerivative", "adjoint derivatives are not provided");
                    if seeds.iter().all(|s| s.abs() < 1e6) {
                        assert!(out.iter().all(|v| v.is_finite()), "directional derivative {out:?} for {unknowns:?} over {knowns:?} by {seeds:?}");
                    }
                }
                (status, stay)
            }
            "fmi3EnterConfigurationMode" => {
                let status = ffi3!(fmu, fmi3EnterConfigurationMode(c));
                assert_eq!(status, ERROR3, "no structural parameters, no Configuration Mode");
                (status, None)
            }
            "fmi3ExitConfigurationMode" => (ffi3!(fmu, fmi3ExitConfigurationMode(c)), stay),
            "fmi3EvaluateDiscreteStates" => (ffi3!(fmu, fmi3EvaluateDiscreteStates(c)), stay),
            "fmi3UpdateDiscreteStates" => {
                let mut flags = [true; 5];
                let mut next_time = f64::NAN;
                let [a, b, d, e, f] = &mut flags;
                let (pa, pb, pd, pe, pf) = (self.out(a), self.out(b), self.out(d), self.out(e), self.out(f));
                let status = ffi3!(fmu, fmi3UpdateDiscreteStates(c, pa, pb, pd, pe, pf, &mut next_time));
                if status == OK3 {
                    assert_eq!(flags, [false; 5], "nothing to update, no termination, no time event");
                }
                (status, stay)
            }
            "fmi3EnterStepMode" => (ffi3!(fmu, fmi3EnterStepMode(c)), Some((State3::StepMode, time))),
            "fmi3EnterContinuousTimeMode" => (ffi3!(fmu, fmi3EnterContinuousTimeMode(c)), Some((State3::ContinuousTimeMode, time))),
            "fmi3CompletedIntegratorStep" => {
                let (mut enter, mut terminate) = (true, true);
                let (pe, pt) = (self.out(&mut enter), self.out(&mut terminate));
                let status = ffi3!(fmu, fmi3CompletedIntegratorStep(c, self.rng.chance(50), pe, pt));
                if status == OK3 {
                    assert_eq!((enter, terminate), (false, false));
                }
                (status, stay)
            }
            "fmi3SetTime" => {
                let t = if self.rng.chance(90) { time + self.rng.pick(&[1e-3, 1e-4, 0.0]) } else { self.rng.pick(&[f64::NAN, f64::INFINITY, -1.0, 1e300]) };
                let status = ffi3!(fmu, fmi3SetTime(c, t));
                (status, Some((shadow, if status == OK3 { t } else { time })))
            }
            "fmi3SetContinuousStates" => {
                // Mostly near the current states (a solver's trial points), sometimes anything.
                let mut x = [0.0; 7];
                if Self::live_and_allowed(c, "fmi3GetContinuousStates", me, shadow) {
                    let status = ffi3!(fmu, fmi3GetContinuousStates(c, x.as_mut_ptr(), 7));
                    if status != OK3 {
                        // Before initialisation, states the parameters and inputs cannot
                        // give (the instance is Terminated now, and refuses the set too).
                        assert_eq!(status, ERROR3);
                        let status = ffi3!(fmu, fmi3SetContinuousStates(c, x.as_ptr(), 7));
                        assert_eq!(status, ERROR3, "fmi3SetContinuousStates in Terminated");
                        return (status, None);
                    }
                }
                for v in x.iter_mut() {
                    *v = if self.rng.chance(90) { *v + 1e-3 * self.rng.unit() } else { self.value() };
                }
                let n = if self.rng.chance(95) { 7 } else { self.rng.pick(&[0, 6, 8]) };
                let p = self.ptr(&x[..n.min(7)]);
                let status = ffi3!(fmu, fmi3SetContinuousStates(c, p, n));
                if allowed && n != 7 {
                    assert_eq!(status, ERROR3, "fmi3SetContinuousStates with {n} states");
                }
                (status, stay)
            }
            "fmi3GetContinuousStateDerivatives" | "fmi3GetContinuousStates" | "fmi3GetNominalsOfContinuousStates" => {
                let n = if self.rng.chance(95) { 7 } else { self.rng.pick(&[0, 6, 8]) };
                let mut out = vec![f64::NAN; n];
                let p = self.ptr_mut(&mut out);
                let status = match function {
                    "fmi3GetContinuousStateDerivatives" => ffi3!(fmu, fmi3GetContinuousStateDerivatives(c, p, n)),
                    "fmi3GetContinuousStates" => ffi3!(fmu, fmi3GetContinuousStates(c, p, n)),
                    _ => ffi3!(fmu, fmi3GetNominalsOfContinuousStates(c, p, n)),
                };
                if status == OK3 {
                    assert_eq!(n, 7, "{function} with {n} elements must be refused");
                    assert!(out.iter().all(|v| v.is_finite()), "{function} gave {out:?}");
                    if function == "fmi3GetNominalsOfContinuousStates" {
                        assert!(out.iter().all(|&v| v > 0.0), "nominals are positive: {out:?}");
                    }
                }
                (status, stay)
            }
            "fmi3GetEventIndicators" => {
                let n = self.rng.pick(&[0, 0, 1]);
                let mut out = [0.0; 1];
                let status = ffi3!(fmu, fmi3GetEventIndicators(c, out.as_mut_ptr(), n));
                if status == OK3 {
                    assert_eq!(n, 0, "no event indicators");
                }
                (status, stay)
            }
            "fmi3GetNumberOfEventIndicators" | "fmi3GetNumberOfContinuousStates" => {
                let mut count = usize::MAX;
                let p = self.out(&mut count);
                let status = if function == "fmi3GetNumberOfEventIndicators" {
                    ffi3!(fmu, fmi3GetNumberOfEventIndicators(c, p))
                } else {
                    ffi3!(fmu, fmi3GetNumberOfContinuousStates(c, p))
                };
                if status == OK3 {
                    assert_eq!(count, if function == "fmi3GetNumberOfEventIndicators" { 0 } else { 7 });
                }
                (status, stay)
            }
            "fmi3GetOutputDerivatives" => {
                let vrs = self.vrs();
                let orders: Vec<i32> = vrs.iter().map(|_| self.rng.pick(&[1, 2, 0, -1])).collect();
                let mut out = vec![0.0; vrs.len()];
                let status = ffi3!(fmu, fmi3GetOutputDerivatives(c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), out.as_mut_ptr(), vrs.len()));
                if status == OK3 {
                    assert!(vrs.is_empty(), "output derivatives are not provided");
                }
                (status, stay)
            }
            "fmi3DoStep" => {
                let point = if self.rng.chance(90) { time } else { self.rng.pick(&[time + 1.0, -1.0, f64::NAN, time + 1e-13]) };
                let h = self.rng.pick(&STEPS);
                let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
                let (pe, pt) = (self.out(&mut event), self.out(&mut terminate));
                let pr = self.out(&mut early);
                let pl = self.out(&mut last);
                let status = ffi3!(fmu, fmi3DoStep(c, point, h, self.rng.chance(50), pe, pt, pr, pl));
                match status {
                    OK3 => {
                        assert_eq!((event, terminate, early), (false, false, false), "no event, no termination, no early return");
                        assert_eq!(last, point + h, "lastSuccessfulTime is the end of the step");
                        (status, Some((State3::StepMode, point + h)))
                    }
                    DISCARD3 => {
                        // No Step Discarded state in FMI 3.0: Step Mode with the last good
                        // state, and the FMU asks to terminate.
                        assert!(terminate && !event && !early, "a discarded step sets terminateSimulation");
                        assert_eq!(last, time, "lastSuccessfulTime is where the discarded step started");
                        (status, stay)
                    }
                    _ => (status, None),
                }
            }
            "fmi3ActivateModelPartition" => (ffi3!(fmu, fmi3ActivateModelPartition(c, self.vr(), time)), stay),
            other => panic!("no call for {other}"),
        }
    }

    /// A getter or setter of a type the model has no variables of.
    fn typeless(&mut self, function: &str, c: fmi3Instance, vrs: &[u32], n: usize) -> fmi3Status {
        let fmu = self.fmu;
        let m = vrs.len().max(n);
        let pv = self.ptr(vrs);
        let (mut reals, mut bytes, mut strings, mut sizes, mut binaries) =
            (vec![0f32; m], vec![0u64; m], vec![ptr::null::<std::ffi::c_char>(); m], vec![0usize; m], vec![ptr::null::<u8>(); m]);
        let text = c"x";
        let (pr, pb) = (reals.as_mut_ptr(), bytes.as_mut_ptr() as *mut u8);
        let k = vrs.len();
        macro_rules! typed {
            ($name:ident, $t:ty) => {
                ffi3!(fmu, $name(c, pv, k, pb as _, n))
            };
        }
        match function {
            "fmi3GetFloat32" => ffi3!(fmu, fmi3GetFloat32(c, pv, k, pr, n)),
            "fmi3SetFloat32" => ffi3!(fmu, fmi3SetFloat32(c, pv, k, pr, n)),
            "fmi3GetInt8" => typed!(fmi3GetInt8, i8),
            "fmi3GetUInt8" => typed!(fmi3GetUInt8, u8),
            "fmi3GetInt16" => typed!(fmi3GetInt16, i16),
            "fmi3GetUInt16" => typed!(fmi3GetUInt16, u16),
            "fmi3GetUInt32" => typed!(fmi3GetUInt32, u32),
            "fmi3GetInt64" => typed!(fmi3GetInt64, i64),
            "fmi3GetUInt64" => typed!(fmi3GetUInt64, u64),
            "fmi3GetBoolean" => typed!(fmi3GetBoolean, bool),
            "fmi3SetInt8" => typed!(fmi3SetInt8, i8),
            "fmi3SetUInt8" => typed!(fmi3SetUInt8, u8),
            "fmi3SetInt16" => typed!(fmi3SetInt16, i16),
            "fmi3SetUInt16" => typed!(fmi3SetUInt16, u16),
            "fmi3SetUInt32" => typed!(fmi3SetUInt32, u32),
            "fmi3SetInt64" => typed!(fmi3SetInt64, i64),
            "fmi3SetUInt64" => typed!(fmi3SetUInt64, u64),
            "fmi3SetBoolean" => typed!(fmi3SetBoolean, bool),
            "fmi3GetString" => ffi3!(fmu, fmi3GetString(c, pv, k, strings.as_mut_ptr(), n)),
            "fmi3SetString" => {
                strings.fill(text.as_ptr());
                ffi3!(fmu, fmi3SetString(c, pv, k, strings.as_ptr(), n))
            }
            "fmi3GetBinary" => ffi3!(fmu, fmi3GetBinary(c, pv, k, sizes.as_mut_ptr(), binaries.as_mut_ptr(), n)),
            "fmi3SetBinary" => ffi3!(fmu, fmi3SetBinary(c, pv, k, sizes.as_ptr(), binaries.as_ptr(), n)),
            other => panic!("no call for {other}"),
        }
    }

    /// Frees every saved state and instance.
    fn finish(&mut self) {
        let keeper = self.fmu.instance("keeper");
        for saved in self.saved.drain(..) {
            let mut s = saved.state;
            assert_eq!(ffi3!(self.fmu, fmi3FreeFMUState(keeper.c, &mut s)), OK3);
        }
        for k in 0..self.slots.len() {
            self.free(k);
        }
    }
}

#[test]
fn a_million_random_fmi3_calls_never_crash_and_always_answer_by_the_standard() {
    let fmu = Fmu3::load();
    let calls = env_number("FUZZ_CALLS", 1_000_000);
    let seed = env_number("FUZZ_SEED", 0x5eed_0f_f00d_3);
    let functions = all_functions();
    let mut fuzzer = Fuzzer::new(&fmu, seed);
    let started = std::time::Instant::now();
    while fuzzer.calls < calls {
        fuzzer.step(&functions);
    }
    fuzzer.finish();
    let possible = TABLE3.len() * (CS_STATES3.len() + ME_STATES3.len());
    let me_triples = fuzzer.triples.iter().filter(|t| t.0).count();
    println!(
        "fuzzer3: {} calls (seed {seed:#x}) in {:.1} s, {} of them on Model Exchange instances ({:.0} %); OK {}, Discard {}, Error {}; {} of {} (kind, function, state) triples, {me_triples} of them Model Exchange; blobs deserialized intact {}, altered {}; foreign states refused {}",
        fuzzer.calls,
        started.elapsed().as_secs_f64(),
        fuzzer.me_calls,
        100.0 * fuzzer.me_calls as f64 / fuzzer.calls as f64,
        fuzzer.statuses[0],
        fuzzer.statuses[1],
        fuzzer.statuses[2],
        fuzzer.triples.len(),
        possible,
        fuzzer.blobs_checked[0],
        fuzzer.blobs_checked[1],
        fuzzer.foreign_states_refused,
    );
    assert!(fuzzer.me_calls > calls / 4, "Model Exchange instances get their share of the calls");
    assert!(fuzzer.statuses[0] > calls / 10, "the fuzzer mostly gets through to the model, not only refusals");
    assert!(fuzzer.statuses[1] > 0, "some values were refused or steps discarded");
    if calls >= 100_000 {
        assert!(fuzzer.triples.len() > possible * 3 / 4, "the state machines are covered");
        assert!(me_triples > TABLE3.len() * ME_STATES3.len() * 3 / 4, "the Model Exchange state machine is covered");
        assert!(fuzzer.blobs_checked.iter().all(|&n| n > 0) && fuzzer.foreign_states_refused > 0);
    }
}

#[test]
fn ten_thousand_fmi3_instantiate_and_free_cycles() {
    let fmu = Fmu3::load();
    let cycles = env_number("FREE_CYCLES", 10_000);
    for k in 0..cycles {
        let mut i = if k % 2 == 0 { fmu.instance("cycle") } else { fmu.me_instance("cycle") };
        if k % 10 == 0 {
            i.assert_ok(i.enter(0.0), "enter");
            i.assert_ok(i.exit(), "exit");
            if k % 20 == 0 {
                i.step(common::H);
            }
            let mut state: fmi3FMUState = ptr::null_mut();
            assert_eq!(ffi3!(fmu, fmi3GetFMUState(i.c, &mut state)), OK3);
            let mut size = 0;
            assert_eq!(ffi3!(fmu, fmi3SerializedFMUStateSize(i.c, state, &mut size)), OK3);
            let mut blob = vec![0u8; size];
            assert_eq!(ffi3!(fmu, fmi3SerializeFMUState(i.c, state, blob.as_mut_ptr(), size)), OK3);
            assert_eq!(ffi3!(fmu, fmi3FreeFMUState(i.c, &mut state)), OK3);
            assert_eq!(ffi3!(fmu, fmi3DeserializeFMUState(i.c, blob.as_ptr(), size, &mut state)), OK3);
            assert_eq!(ffi3!(fmu, fmi3FreeFMUState(i.c, &mut state)), OK3);
        }
    }
}
