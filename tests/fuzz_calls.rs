//! A randomised call-sequence fuzzer over the built .so's FMI 2.0 C interface, Co-Simulation
//! and Model Exchange instances side by side.
//!
//! Random functions on up to four instances of either kind (and null), random value references, counts,
//! values (NaN, infinities, huge and tiny numbers), step sizes and communication points,
//! null arrays where the FMU must check for them, saved states and serialized blobs (some
//! corrupted), instances freed and made anew. Beside the FMU runs a shadow of the
//! standard's state machine of the instance's kind (the tables in tests/common), and every
//! call is checked:
//! - it returns OK, Discard or Error, nothing else, and Discard only where a refused value
//!   or a discarded step can cause it;
//! - a call the standard does not allow in the shadow state returns fmi2Error;
//! - every fmi2Error of an instance whose error logging is on was explained in the log,
//!   through the "%s" format;
//! - every value fmi2GetReal, fmi2GetDerivatives or fmi2GetContinuousStates returns with
//!   OK is finite;
//! - a saved state is taken only by an instance of the kind that saved it;
//! - an intact blob deserializes, an altered one never does.
//!
//! FUZZ_CALLS sets the number of calls (default 1,000,000), FUZZ_SEED the seed. The run
//! prints how many calls it made and how many distinct call sequences (function triples
//! on one instance) and (function, state) pairs it covered. The same binary runs under
//! valgrind in scripts/memcheck.sh.

#![cfg(all(target_os = "linux", any(target_arch = "x86_64", target_arch = "aarch64")))]

mod common;

use std::collections::HashSet;
use std::ffi::{c_char, CString};
use std::ptr;

use common::rng::Rng;
use common::*;
use fmi_sys::fmi2::*;

const VALUES: [f64; 16] = [
    0.0, 1.0, -1.0, 0.5, 1e-3, -0.3, 1.5707963267948966, 1.6, 2.0, 115.0, 1e6, -1e6, 1e300, f64::NAN, f64::INFINITY, f64::NEG_INFINITY,
];
const STEPS: [f64; 12] = [1e-3, 1e-3, 1e-3, 1e-3, 5e-4, 2e-3, 0.05, 5.0, 0.0, -1e-3, f64::NAN, 1e-9];

/// One instance slot: the FMU's pointer, its log, and what the shadow knows of it.
struct Slot {
    c: fmi2Component,
    /// A Model Exchange instance (else Co-Simulation).
    me: bool,
    log: Box<Log>,
    state: State,
    time: f64,
    errors_logged: bool,
    last: [usize; 2],
}

struct Saved {
    state: fmi2FMUstate,
    shadow: State,
    time: f64,
    me: bool,
}

struct Blob {
    bytes: Vec<fmi2Byte>,
    shadow: State,
    time: f64,
    me: bool,
}

const FUNCTIONS: [&str; 44] = [
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate", "fmi2FreeInstance",
    "fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset",
    "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger",
    "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate", "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus",
    "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus", "fmi2GetStringStatus",
    "fmi2EnterEventMode", "fmi2NewDiscreteStates", "fmi2EnterContinuousTimeMode", "fmi2CompletedIntegratorStep",
    "fmi2SetTime", "fmi2SetContinuousStates", "fmi2GetDerivatives", "fmi2GetEventIndicators",
    "fmi2GetContinuousStates", "fmi2GetNominalsOfContinuousStates",
];

/// The shadow's states, Co-Simulation's and Model Exchange's, for the coverage count.
const ALL_STATES: [State; 8] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepFailed,
    State::Terminated,
    State::Error,
    State::EventMode,
    State::ContinuousTimeMode,
];

fn function_index(name: &str) -> usize {
    FUNCTIONS.iter().position(|f| *f == name).unwrap()
}

struct Fuzzer<'a> {
    fmu: &'a Fmu,
    rng: Rng,
    slots: Vec<Option<Slot>>,
    saved: Vec<Saved>,
    blobs: Vec<Blob>,
    n_variables: u32,
    calls: u64,
    sequences: HashSet<[usize; 3]>,
    /// (Model Exchange, function, state) triples called.
    pairs: HashSet<(bool, usize, usize)>,
    statuses: [u64; 3],
    /// Calls on Model Exchange instances.
    me_calls: u64,
}

impl<'a> Fuzzer<'a> {
    fn new(fmu: &'a Fmu, seed: u64) -> Self {
        Fuzzer {
            fmu,
            rng: Rng(seed),
            slots: (0..4).map(|_| None).collect(),
            saved: Vec::new(),
            blobs: Vec::new(),
            n_variables: fmu.vrs.len() as u32,
            calls: 0,
            sequences: HashSet::new(),
            pairs: HashSet::new(),
            statuses: [0; 3],
            me_calls: 0,
        }
    }

    fn vr(&mut self) -> u32 {
        if self.rng.chance(85) {
            self.rng.below(self.n_variables as usize) as u32
        } else {
            self.rng.pick(&[self.n_variables, self.n_variables + 1, 1000, u32::MAX])
        }
    }

    fn vrs(&mut self) -> Vec<u32> {
        let n = self.rng.below(4);
        (0..n).map(|_| self.vr()).collect()
    }

    fn value(&mut self) -> f64 {
        if self.rng.chance(20) {
            (self.rng.next() as f64 / u64::MAX as f64 - 0.5) * 2.0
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

    fn instantiate(&mut self, slot: usize) {
        let log = Box::<Log>::default();
        let functions = callbacks(&log);
        let good = self.rng.chance(90);
        let name = CString::new(if self.rng.chance(95) { "fuzzed" } else { "" }).unwrap();
        let guid = if good { self.fmu.guid.clone() } else { CString::new("{not-the-guid}").unwrap() };
        let fmu_type = if self.rng.chance(97) {
            self.rng.pick(&[fmi2Type_fmi2CoSimulation, fmi2Type_fmi2ModelExchange])
        } else {
            self.rng.pick(&[7, u32::MAX as fmi2Type])
        };
        let logging_on = self.rng.chance(10) as fmi2Boolean;
        let c = ffi!(self.fmu, fmi2Instantiate(name.as_ptr(), fmu_type, guid.as_ptr(), self.fmu.resources.as_ptr(), &functions, 0, logging_on));
        self.calls += 1;
        let me = fmu_type == fmi2Type_fmi2ModelExchange;
        let valid = good && !name.as_bytes().is_empty() && (me || fmu_type == fmi2Type_fmi2CoSimulation);
        assert_eq!(!c.is_null(), valid, "fmi2Instantiate must succeed exactly for valid arguments");
        if c.is_null() {
            let messages = log.take();
            assert!(messages.iter().any(|m| m.status == ERROR && m.text.contains("fmi2Instantiate")), "{messages:?}");
            return;
        }
        self.slots[slot] = Some(Slot { c, me, log, state: State::Instantiated, time: 0.0, errors_logged: true, last: [99, 99] });
    }

    fn free(&mut self, slot: usize) {
        if let Some(s) = self.slots[slot].take() {
            ffi!(self.fmu, fmi2FreeInstance(s.c));
        }
    }

    /// One random call; checks what it returned.
    fn step(&mut self) {
        let slot = self.rng.below(self.slots.len());
        if self.slots[slot].is_none() {
            self.instantiate(slot);
            return;
        }
        let use_null = self.rng.chance(2);
        let (shadow_now, me) = {
            let s = self.slots[slot].as_ref().unwrap();
            (s.state, s.me)
        };
        // Half the time, a call that moves this instance on, so that every state is visited
        // often; the other half anything at all.
        let onward: &[&str] = match shadow_now {
            State::Instantiated => &["fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2SetReal"],
            State::InitializationMode => &["fmi2ExitInitializationMode", "fmi2SetReal", "fmi2GetReal"],
            State::StepComplete => &["fmi2DoStep", "fmi2DoStep", "fmi2SetReal", "fmi2GetReal", "fmi2GetFMUstate"],
            State::StepFailed | State::Terminated => &["fmi2Reset", "fmi2SetFMUstate", "fmi2GetReal", "fmi2Terminate"],
            State::Error => &["fmi2Reset", "fmi2SetFMUstate", "fmi2FreeInstance"],
            State::EventMode => &["fmi2EnterContinuousTimeMode", "fmi2NewDiscreteStates", "fmi2SetReal", "fmi2SetInteger", "fmi2GetDerivatives"],
            State::ContinuousTimeMode => &[
                "fmi2SetContinuousStates",
                "fmi2GetDerivatives",
                "fmi2SetTime",
                "fmi2CompletedIntegratorStep",
                "fmi2GetReal",
                "fmi2SetReal",
                "fmi2EnterEventMode",
                "fmi2GetDirectionalDerivative",
            ],
        };
        let function = if self.rng.chance(50) {
            self.rng.pick(onward)
        } else if self.rng.chance(30) {
            if me { self.rng.pick(&["fmi2SetContinuousStates", "fmi2GetDerivatives", "fmi2CompletedIntegratorStep"]) } else { "fmi2DoStep" }
        } else if self.rng.chance(20) {
            self.rng.pick(&["fmi2SetReal", "fmi2GetReal", "fmi2SetInteger"])
        } else {
            self.rng.pick(&FUNCTIONS)
        };
        if function == "fmi2Instantiate" {
            self.free(slot);
            self.instantiate(slot);
            return;
        }
        if function == "fmi2FreeInstance" {
            if use_null {
                ffi!(self.fmu, fmi2FreeInstance(ptr::null_mut()));
            } else {
                self.free(slot);
            }
            self.calls += 1;
            return;
        }
        let (c, shadow, time) = {
            let s = self.slots[slot].as_ref().unwrap();
            (if use_null { ptr::null_mut() } else { s.c }, s.state, s.time)
        };
        let (status, next) = self.call(function, c, shadow, time, me);
        self.calls += 1;
        self.me_calls += me as u64;
        if function == "fmi2GetTypesPlatform" || function == "fmi2GetVersion" {
            return;
        }
        assert!(
            status == OK
                || status == ERROR
                || (status == fmi2Status_fmi2Discard
                    && (function == "fmi2DoStep"
                        || function.ends_with("Status")
                        || matches!(
                            function,
                            "fmi2SetReal"
                                | "fmi2SetInteger"
                                | "fmi2SetRealInputDerivatives"
                                | "fmi2SetContinuousStates"
                                | "fmi2SetTime"
                                | "fmi2GetDerivatives"
                                | "fmi2GetDirectionalDerivative"
                        ))),
            "{function} returned {status} in {shadow:?}"
        );
        match status {
            s if s == OK => self.statuses[0] += 1,
            s if s == fmi2Status_fmi2Discard => self.statuses[1] += 1,
            _ => self.statuses[2] += 1,
        }
        if c.is_null() {
            assert_eq!(status, ERROR, "{function} with a null instance");
            return;
        }
        let allowed_here = if me { allowed_me(function, shadow) } else { allowed(function, shadow) };
        if !allowed_here {
            assert_eq!(status, ERROR, "{function} is not allowed in {shadow:?} and must be refused");
        }
        let s = self.slots[slot].as_mut().unwrap();
        let messages = s.log.take();
        for m in &messages {
            assert_eq!(m.format, "%s");
            assert!(!m.text.is_empty());
        }
        if status == ERROR && s.errors_logged {
            assert!(messages.iter().any(|m| m.status == ERROR && m.text.contains(function)), "{function}: unexplained fmi2Error");
        }
        let f = function_index(function);
        self.sequences.insert([s.last[0], s.last[1], f]);
        self.pairs.insert((me, f, ALL_STATES.iter().position(|x| *x == shadow).unwrap()));
        s.last = [s.last[1], f];
        // The shadow state machine.
        if status == ERROR {
            s.state = State::Error;
        } else if let Some((state, time)) = next {
            s.state = state;
            s.time = time;
        }
    }

    /// Makes the call; returns its status and, for OK, the shadow's next (state, time).
    fn call(&mut self, function: &str, c: fmi2Component, shadow: State, time: f64, me: bool) -> (fmi2Status, Option<(State, f64)>) {
        let fmu = self.fmu;
        let stay = Some((shadow, time));
        match function {
            "fmi2GetTypesPlatform" => {
                let p = ffi!(fmu, fmi2GetTypesPlatform());
                assert!(!p.is_null());
                (OK, stay)
            }
            "fmi2GetVersion" => {
                let p = ffi!(fmu, fmi2GetVersion());
                assert!(!p.is_null());
                (OK, stay)
            }
            "fmi2SetDebugLogging" => {
                let names: Vec<CString> = (0..self.rng.below(3))
                    .map(|_| CString::new(self.rng.pick(&["logEvents", "logAll", "logStatusError", "logStatusDiscard", "bogus"])).unwrap())
                    .collect();
                let pointers: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
                let on = self.rng.chance(60);
                let p = self.ptr(&pointers);
                let status = ffi!(fmu, fmi2SetDebugLogging(c, on as fmi2Boolean, pointers.len(), p));
                if status == OK {
                    let touches_errors = names.is_empty() || names.iter().any(|n| n.to_str() == Ok("logStatusError"));
                    if touches_errors {
                        self.slot_of(c).map(|s| s.errors_logged = on);
                    }
                }
                (status, stay)
            }
            "fmi2SetupExperiment" => {
                let start = self.rng.pick(&[0.0, 0.0, 0.0, 1.0, f64::NAN]);
                let stop_defined = self.rng.chance(30);
                let stop = self.rng.pick(&[10.0, 0.5, -1.0]);
                let status = ffi!(fmu, fmi2SetupExperiment(c, 0, 0.0, start, stop_defined as fmi2Boolean, stop));
                (status, Some((shadow, start)))
            }
            "fmi2EnterInitializationMode" => (ffi!(fmu, fmi2EnterInitializationMode(c)), Some((State::InitializationMode, time))),
            "fmi2ExitInitializationMode" => {
                let next = if me { State::EventMode } else { State::StepComplete };
                (ffi!(fmu, fmi2ExitInitializationMode(c)), Some((next, time)))
            }
            "fmi2Terminate" => (ffi!(fmu, fmi2Terminate(c)), Some((State::Terminated, time))),
            "fmi2Reset" => {
                let status = ffi!(fmu, fmi2Reset(c));
                if status == OK {
                    self.slot_of(c).map(|s| s.errors_logged = true);
                }
                (status, Some((State::Instantiated, 0.0)))
            }
            "fmi2GetReal" => {
                let vrs = self.vrs();
                let mut values = vec![0.0; vrs.len()];
                let (pv, pval) = (self.ptr(&vrs), self.ptr_mut(&mut values));
                let status = ffi!(fmu, fmi2GetReal(c, pv, vrs.len(), pval));
                if status == OK {
                    assert!(values.iter().all(|v| v.is_finite()), "fmi2GetReal gave {values:?} for {vrs:?}");
                }
                (status, stay)
            }
            "fmi2GetInteger" => {
                let vrs = self.vrs();
                let mut values = vec![0; vrs.len()];
                let (pv, pval) = (self.ptr(&vrs), self.ptr_mut(&mut values));
                let status = ffi!(fmu, fmi2GetInteger(c, pv, vrs.len(), pval));
                if status == OK {
                    // driver.mode (value reference 0) is 1 or 2, assist.type 0 to 3.
                    for (&vr, &m) in vrs.iter().zip(&values) {
                        let allowed = if vr == 0 { 1..=2 } else { 0..=3 };
                        assert!(allowed.contains(&m), "Integer {vr} = {m}: {values:?}");
                    }
                }
                (status, stay)
            }
            "fmi2GetBoolean" => {
                let vrs = self.vrs();
                let mut values = vec![0; vrs.len()];
                let (pv, pval) = (self.ptr(&vrs), self.ptr_mut(&mut values));
                (ffi!(fmu, fmi2GetBoolean(c, pv, vrs.len(), pval)), stay)
            }
            "fmi2GetString" => {
                let vrs = self.vrs();
                let mut values = vec![ptr::null(); vrs.len()];
                let (pv, pval) = (self.ptr(&vrs), self.ptr_mut(&mut values));
                (ffi!(fmu, fmi2GetString(c, pv, vrs.len(), pval)), stay)
            }
            "fmi2SetReal" => {
                let vrs = self.vrs();
                let values: Vec<f64> = vrs.iter().map(|_| self.value()).collect();
                let (pv, pval) = (self.ptr(&vrs), self.ptr(&values));
                (ffi!(fmu, fmi2SetReal(c, pv, vrs.len(), pval)), stay)
            }
            "fmi2SetInteger" => {
                let vrs: Vec<u32> = (0..self.rng.below(3)).map(|_| if self.rng.chance(70) { 0 } else { self.vr() }).collect();
                let values: Vec<i32> = vrs.iter().map(|_| self.rng.pick(&[1, 2, 2, 0, 3, -1])).collect();
                let (pv, pval) = (self.ptr(&vrs), self.ptr(&values));
                (ffi!(fmu, fmi2SetInteger(c, pv, vrs.len(), pval)), stay)
            }
            "fmi2SetBoolean" => {
                let vrs = self.vrs();
                let values = vec![1; vrs.len()];
                (ffi!(fmu, fmi2SetBoolean(c, vrs.as_ptr(), vrs.len(), values.as_ptr())), stay)
            }
            "fmi2SetString" => {
                let vrs = self.vrs();
                let text = CString::new("x").unwrap();
                let values = vec![text.as_ptr(); vrs.len()];
                (ffi!(fmu, fmi2SetString(c, vrs.as_ptr(), vrs.len(), values.as_ptr())), stay)
            }
            "fmi2GetFMUstate" => {
                let reuse = !self.saved.is_empty() && self.rng.chance(30);
                let mut state = if reuse { self.saved[0].state } else { ptr::null_mut() };
                let target: *mut fmi2FMUstate = if self.rng.chance(3) { ptr::null_mut() } else { &mut state };
                let status = ffi!(fmu, fmi2GetFMUstate(c, target));
                if status == OK {
                    let saved = Saved { state, shadow, time, me };
                    if reuse {
                        self.saved[0] = saved;
                    } else if self.saved.len() < 4 {
                        self.saved.push(saved);
                    } else {
                        let mut s = saved.state;
                        assert_eq!(ffi!(fmu, fmi2FreeFMUstate(c, &mut s)), OK);
                    }
                }
                (status, stay)
            }
            "fmi2SetFMUstate" => {
                if self.saved.is_empty() || self.rng.chance(5) {
                    return (ffi!(fmu, fmi2SetFMUstate(c, ptr::null_mut())), stay);
                }
                let k = self.rng.below(self.saved.len());
                let (state, next) = (self.saved[k].state, (self.saved[k].shadow, self.saved[k].time));
                let status = ffi!(fmu, fmi2SetFMUstate(c, state));
                if self.saved[k].me != me && !c.is_null() {
                    assert_eq!(status, ERROR, "a state saved by the other kind of instance is refused");
                }
                (status, Some(next))
            }
            "fmi2FreeFMUstate" => {
                if self.saved.is_empty() || self.rng.chance(10) {
                    let mut null: fmi2FMUstate = ptr::null_mut();
                    return (ffi!(fmu, fmi2FreeFMUstate(c, &mut null)), stay);
                }
                let k = self.rng.below(self.saved.len());
                let mut state = self.saved[k].state;
                let status = ffi!(fmu, fmi2FreeFMUstate(c, &mut state));
                if status == OK {
                    assert!(state.is_null());
                    self.saved.swap_remove(k);
                }
                (status, stay)
            }
            "fmi2SerializedFMUstateSize" => {
                let state = if self.saved.is_empty() { ptr::null_mut() } else { self.saved[self.rng.below(self.saved.len())].state };
                let mut size = 0;
                (ffi!(fmu, fmi2SerializedFMUstateSize(c, state, &mut size)), stay)
            }
            "fmi2SerializeFMUstate" => {
                if self.saved.is_empty() {
                    return (ffi!(fmu, fmi2SerializeFMUstate(c, ptr::null_mut(), ptr::null_mut(), 0)), stay);
                }
                let k = self.rng.below(self.saved.len());
                let (state, blob_shadow, blob_time, blob_me) = (self.saved[k].state, self.saved[k].shadow, self.saved[k].time, self.saved[k].me);
                let mut size = 0;
                let sized = ffi!(fmu, fmi2SerializedFMUstateSize(c, state, &mut size));
                if sized != OK {
                    return (sized, stay);
                }
                let wrong = self.rng.chance(5);
                let mut bytes = vec![0 as fmi2Byte; if wrong { size / 2 } else { size }];
                let status = ffi!(fmu, fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), bytes.len()));
                assert!(status == ERROR || !wrong, "a buffer of the wrong size is refused");
                if status == OK && self.blobs.len() < 4 {
                    self.blobs.push(Blob { bytes, shadow: blob_shadow, time: blob_time, me: blob_me });
                }
                (status, stay)
            }
            "fmi2DeSerializeFMUstate" => {
                if self.blobs.is_empty() {
                    let mut state: fmi2FMUstate = ptr::null_mut();
                    return (ffi!(fmu, fmi2DeSerializeFMUstate(c, ptr::null(), 8, &mut state)), stay);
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
                let mut state: fmi2FMUstate = ptr::null_mut();
                let status = ffi!(fmu, fmi2DeSerializeFMUstate(c, bytes.as_ptr(), bytes.len(), &mut state));
                let allowed_here = if me { allowed_me(function, shadow) } else { allowed(function, shadow) };
                if allowed_here && c != ptr::null_mut() {
                    let why = self.slot_of(c).map(|s| s.log.messages.lock().unwrap().clone()).unwrap_or_default();
                    assert_eq!(status == OK, !altered, "an intact blob is read back, an altered one refused: {why:?}");
                }
                if status == OK {
                    if self.saved.len() < 4 {
                        self.saved.push(Saved { state, shadow: self.blobs[k].shadow, time: self.blobs[k].time, me: self.blobs[k].me });
                    } else {
                        assert_eq!(ffi!(fmu, fmi2FreeFMUstate(c, &mut state)), OK);
                    }
                }
                (status, stay)
            }
            "fmi2GetDirectionalDerivative" => {
                let (unknowns, knowns) = (self.vrs(), self.vrs());
                let seeds: Vec<f64> = knowns.iter().map(|_| self.value()).collect();
                let mut out = vec![0.0; unknowns.len()];
                let (pu, pk, ps, po) = (self.ptr(&unknowns), self.ptr(&knowns), self.ptr(&seeds), self.ptr_mut(&mut out));
                let status = ffi!(fmu, fmi2GetDirectionalDerivative(c, pu, unknowns.len(), pk, knowns.len(), ps, po));
                if status == OK && seeds.iter().all(|s| s.abs() < 1e6) {
                    assert!(out.iter().all(|v| v.is_finite()), "directional derivative {out:?} for {unknowns:?} over {knowns:?}");
                }
                (status, stay)
            }
            "fmi2SetRealInputDerivatives" => {
                let vrs = self.vrs();
                let orders: Vec<i32> = vrs.iter().map(|_| self.rng.pick(&[1, 1, 2, 0, 3, -1])).collect();
                let values: Vec<f64> = vrs.iter().map(|_| self.value()).collect();
                let (pv, po, pval) = (self.ptr(&vrs), self.ptr(&orders), self.ptr(&values));
                (ffi!(fmu, fmi2SetRealInputDerivatives(c, pv, vrs.len(), po, pval)), stay)
            }
            "fmi2GetRealOutputDerivatives" => {
                let mut out = [0.0];
                (ffi!(fmu, fmi2GetRealOutputDerivatives(c, &5, 1, &1, out.as_mut_ptr())), stay)
            }
            "fmi2DoStep" => {
                let point = if self.rng.chance(90) { time } else { self.rng.pick(&[time + 1.0, -1.0, f64::NAN, time + 1e-13]) };
                let h = self.rng.pick(&STEPS);
                let status = ffi!(fmu, fmi2DoStep(c, point, h, 1));
                let next = if status == fmi2Status_fmi2Discard { (State::StepFailed, time) } else { (State::StepComplete, point + h) };
                (status, Some(next))
            }
            "fmi2CancelStep" => (ffi!(fmu, fmi2CancelStep(c)), stay),
            "fmi2GetStatus" => {
                let mut value: fmi2Status = 0;
                (ffi!(fmu, fmi2GetStatus(c, self.rng.below(5) as fmi2StatusKind, &mut value)), stay)
            }
            "fmi2GetRealStatus" => {
                let mut value = 0.0;
                let p: *mut f64 = if self.rng.chance(5) { ptr::null_mut() } else { &mut value };
                let status = ffi!(fmu, fmi2GetRealStatus(c, self.rng.below(5) as fmi2StatusKind, p));
                if status == OK {
                    assert!(value.is_finite());
                }
                (status, stay)
            }
            "fmi2GetIntegerStatus" => {
                let mut value = 0;
                (ffi!(fmu, fmi2GetIntegerStatus(c, self.rng.below(5) as fmi2StatusKind, &mut value)), stay)
            }
            "fmi2GetBooleanStatus" => {
                let mut value = 0;
                let p: *mut fmi2Boolean = if self.rng.chance(5) { ptr::null_mut() } else { &mut value };
                (ffi!(fmu, fmi2GetBooleanStatus(c, self.rng.below(5) as fmi2StatusKind, p)), stay)
            }
            "fmi2GetStringStatus" => {
                let mut value: fmi2String = ptr::null();
                (ffi!(fmu, fmi2GetStringStatus(c, self.rng.below(5) as fmi2StatusKind, &mut value)), stay)
            }
            "fmi2EnterEventMode" => (ffi!(fmu, fmi2EnterEventMode(c)), Some((State::EventMode, time))),
            "fmi2EnterContinuousTimeMode" => (ffi!(fmu, fmi2EnterContinuousTimeMode(c)), Some((State::ContinuousTimeMode, time))),
            "fmi2NewDiscreteStates" => {
                let mut info = fmi2EventInfo {
                    newDiscreteStatesNeeded: 1,
                    terminateSimulation: 1,
                    nominalsOfContinuousStatesChanged: 1,
                    valuesOfContinuousStatesChanged: 1,
                    nextEventTimeDefined: 1,
                    nextEventTime: f64::NAN,
                };
                let p: *mut fmi2EventInfo = if self.rng.chance(5) { ptr::null_mut() } else { &mut info };
                (ffi!(fmu, fmi2NewDiscreteStates(c, p)), stay)
            }
            "fmi2CompletedIntegratorStep" => {
                let (mut enter, mut terminate) = (1, 1);
                let p: *mut fmi2Boolean = if self.rng.chance(3) { ptr::null_mut() } else { &mut enter };
                let status = ffi!(fmu, fmi2CompletedIntegratorStep(c, 1, p, &mut terminate));
                if status == OK {
                    assert_eq!((enter, terminate), (0, 0));
                }
                (status, stay)
            }
            "fmi2SetTime" => {
                let t = if self.rng.chance(90) { time + self.rng.pick(&[1e-3, 1e-4, 0.0]) } else { self.rng.pick(&[f64::NAN, -1.0, 1e300]) };
                let status = ffi!(fmu, fmi2SetTime(c, t));
                (status, Some((shadow, if status == OK { t } else { time })))
            }
            "fmi2SetContinuousStates" => {
                // Mostly near the current states (a solver's trial points), sometimes anything.
                let mut x = [0.0; 7];
                let _ = ffi!(fmu, fmi2GetContinuousStates(c, x.as_mut_ptr(), 7));
                for v in x.iter_mut() {
                    *v = if self.rng.chance(90) { *v + 1e-3 * self.value().clamp(-1.0, 1.0) } else { self.value() };
                }
                let n = if self.rng.chance(95) { 7 } else { self.rng.pick(&[0, 6, 8]) };
                let p = self.ptr(&x[..n.min(7)]);
                (ffi!(fmu, fmi2SetContinuousStates(c, p, n)), stay)
            }
            "fmi2GetDerivatives" | "fmi2GetContinuousStates" | "fmi2GetNominalsOfContinuousStates" => {
                let n = if self.rng.chance(95) { 7 } else { self.rng.pick(&[0, 6, 8]) };
                let mut out = vec![0.0; n];
                let p = self.ptr_mut(&mut out);
                let status = match function {
                    "fmi2GetDerivatives" => ffi!(fmu, fmi2GetDerivatives(c, p, n)),
                    "fmi2GetContinuousStates" => ffi!(fmu, fmi2GetContinuousStates(c, p, n)),
                    _ => ffi!(fmu, fmi2GetNominalsOfContinuousStates(c, p, n)),
                };
                if status == OK {
                    assert_eq!(n, 7, "{function} with {n} elements must be refused");
                    assert!(out.iter().all(|v| v.is_finite()), "{function} gave {out:?}");
                }
                (status, stay)
            }
            "fmi2GetEventIndicators" => {
                let n = self.rng.pick(&[0, 0, 1]);
                let mut out = [0.0; 1];
                (ffi!(fmu, fmi2GetEventIndicators(c, out.as_mut_ptr(), n)), stay)
            }
            other => panic!("no call for {other}"),
        }
    }

    fn slot_of(&mut self, c: fmi2Component) -> Option<&mut Slot> {
        self.slots.iter_mut().flatten().find(|s| s.c == c)
    }

    /// Frees every saved state and instance.
    fn finish(&mut self) {
        let keeper = self.fmu.instance("keeper");
        for saved in self.saved.drain(..) {
            let mut s = saved.state;
            assert_eq!(ffi!(self.fmu, fmi2FreeFMUstate(keeper.c, &mut s)), OK);
        }
        for k in 0..self.slots.len() {
            self.free(k);
        }
    }
}

#[test]
fn a_million_random_calls_never_crash_and_always_answer_by_the_standard() {
    let fmu = Fmu::load();
    let calls = env_number("FUZZ_CALLS", 1_000_000);
    let seed = env_number("FUZZ_SEED", 0x5eed_0f_f00d);
    let mut fuzzer = Fuzzer::new(&fmu, seed);
    while fuzzer.calls < calls {
        fuzzer.step();
    }
    fuzzer.finish();
    let possible_pairs = FUNCTIONS.len() * (STATES.len() + ME_STATES.len());
    let me_pairs = fuzzer.pairs.iter().filter(|p| p.0).count();
    println!(
        "fuzzer: {} calls (seed {seed:#x}), {} of them on Model Exchange instances; OK {}, Discard {}, Error {}; {} distinct call sequences (function triples on one instance); {} of {} (kind, function, state) triples, {me_pairs} of them Model Exchange",
        fuzzer.calls, fuzzer.me_calls, fuzzer.statuses[0], fuzzer.statuses[1], fuzzer.statuses[2], fuzzer.sequences.len(), fuzzer.pairs.len(), possible_pairs
    );
    assert!(fuzzer.me_calls > calls / 4, "Model Exchange instances get their share of the calls");
    assert!(me_pairs > FUNCTIONS.len() * ME_STATES.len() / 2, "the Model Exchange state machine is covered");
    assert!(fuzzer.statuses[0] > calls / 10, "the fuzzer mostly gets through to the model, not only refusals");
    assert!(fuzzer.statuses[1] > 0, "some steps were discarded");
    assert!(fuzzer.pairs.len() > possible_pairs / 2);
}

#[test]
fn ten_thousand_instantiate_and_free_cycles() {
    let fmu = Fmu::load();
    let cycles = env_number("FREE_CYCLES", 10_000);
    for k in 0..cycles {
        let mut i = fmu.instance("cycle");
        if k % 10 == 0 {
            i.initialise(&[]);
            i.step(H);
            let mut state: fmi2FMUstate = ptr::null_mut();
            assert_eq!(ffi!(fmu, fmi2GetFMUstate(i.c, &mut state)), OK);
            assert_eq!(ffi!(fmu, fmi2FreeFMUstate(i.c, &mut state)), OK);
        }
    }
}
