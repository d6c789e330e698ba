//! The fuzzer's calls of what both standards have: random arguments (through [`Gen`]) and
//! the checks each call's answer must pass; the shadow's next state. The checks every call
//! passes are in main.rs, the standards' own functions in fmi2.rs and fmi3.rs.

use std::ffi::{c_char, CString};
use std::ptr;

use super::common::*;
use super::{Blob, Fuzzed, Fuzzer, SavedState};

/// Step sizes: mostly the master's 1 ms, and odd ones, one as long as a whole run.
const STEPS: [f64; 12] = [1e-3, 1e-3, 1e-3, 1e-3, 5e-4, 2e-3, 0.05, 0.2, 0.0, -1e-3, f64::NAN, 1e-9];
const CATEGORIES: [&str; 5] = ["logEvents", "logAll", "logStatusError", "logStatusDiscard", "bogus"];

impl<S: Fuzzed> Fuzzer<'_, S> {
    /// Makes the call; returns its status and, unless it is an error, the shadow's next
    /// (state, time).
    ///
    /// `allowed`: the standard allows it there and `c` is live.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn call(&mut self, function: &'static str, op: Op, c: Handle, shadow: State, time: f64, me: bool, allowed: bool) -> (Status, Option<(State, f64)>) {
        let fmu = self.fmu;
        let stay = Some((shadow, time));
        let live_and_allowed = |function: &str| !c.is_null() && S::allowed(function, me, shadow) == Allow::Yes;
        let g = &mut self.g;
        match op {
            Op::SetDebugLogging => {
                let names: Vec<CString> = (0..g.rng.below(3)).map(|_| CString::new(g.rng.pick(&CATEGORIES)).unwrap()).collect();
                let pointers: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
                let on = g.rng.chance(60);
                let p = g.ptr(&pointers);
                let status = fmu.set_debug_logging(c, on, pointers.len(), p);
                if status == OK {
                    let has = |name: &str| names.is_empty() || names.iter().any(|n| n.to_str() == Ok(name));
                    let (errors, discards) = (has("logStatusError"), has("logStatusDiscard"));
                    if let Some(s) = self.slot_of(c) {
                        s.logging.set(on, names.is_empty(), errors, discards);
                    }
                }
                (status, stay)
            }
            Op::SetupExperiment | Op::EnterInitializationMode => {
                let start = g.rng.pick(&[0.0, 0.0, 0.0, 1.0, f64::NAN]);
                let stop = if g.rng.chance(30) { Some(g.rng.pick(&[10.0, 0.5, -1.0])) } else { None };
                let tolerance = if g.rng.chance(50) { Some(1e-6) } else { None };
                if op == Op::SetupExperiment {
                    (fmu.setup_experiment(c, tolerance, start, stop), Some((shadow, start)))
                } else {
                    let status = fmu.enter_initialization_mode(c, tolerance, start, stop);
                    // A third of the instances steer by wire (a fixed parameter, so mostly here;
                    // an assist.type already set that it cannot take refuses it), for the
                    // steps, the clutch and the new inputs to meet.
                    if status == OK && g.rng.chance(33) {
                        let _ = fmu.set_integer(c, &g.architecture_vr, 1, &1, 1);
                        // Half of them start clutched (the host sets the clutch later too).
                        if g.rng.chance(50) {
                            let _ = fmu.set_integer(c, &g.clutch_vr, 1, &1, 1);
                        }
                    }
                    (status, Some((State::InitializationMode, if S::SETUP_EXPERIMENT { time } else { start })))
                }
            }
            Op::ExitInitializationMode => {
                let next = if me { State::EventMode } else { State::StepComplete };
                (fmu.exit_initialization_mode(c), Some((next, time)))
            }
            Op::EnterEventMode => {
                let status = fmu.enter_event_mode(c);
                if !me {
                    assert_eq!(status, ERROR, "Co-Simulation without eventModeUsed never enters Event Mode");
                }
                (status, Some((State::EventMode, time)))
            }
            Op::Terminate => (fmu.terminate(c), Some((State::Terminated, time))),
            Op::Reset => {
                let status = fmu.reset(c);
                if status == OK {
                    if let Some(s) = self.slot_of(c) {
                        s.logging = S::logging_at_start(s.logging_on);
                    }
                }
                (status, Some((State::Instantiated, 0.0)))
            }
            Op::GetReal => {
                let (vrs, n) = g.vrs_and_n();
                let mut values = vec![0.0; vrs.len().max(n)];
                let (pv, pval) = (g.ptr(&vrs), g.ptr_mut(&mut values));
                let status = fmu.get_real(c, pv, vrs.len(), pval, n);
                if allowed && n != vrs.len() {
                    assert_eq!(status, ERROR, "{function} with nValues {n} for {} value references", vrs.len());
                }
                if status == OK {
                    assert!(values.iter().all(|v| v.is_finite()), "{function} gave {values:?} for {vrs:?} in {shadow:?}");
                }
                (status, stay)
            }
            Op::GetInteger => {
                let (vrs, n) = g.vrs_and_n();
                let mut values = vec![0; vrs.len().max(n)];
                let (pv, pval) = (g.ptr(&vrs), g.ptr_mut(&mut values));
                let status = fmu.get_integer(c, pv, vrs.len(), pval, n);
                if allowed && n != vrs.len() {
                    assert_eq!(status, ERROR, "{function} with nValues {n} for {} value references", vrs.len());
                }
                if status == OK {
                    // driver.mode is 1 or 2; assist.type and sbw.ratioLaw 0 to 3; the clutch,
                    // the architecture and the sources 0 or 1.
                    for (&vr, &m) in vrs.iter().zip(&values) {
                        let range = if vr == g.mode_vr { 1..=2 } else { 0..=3 };
                        assert!(range.contains(&m), "Integer {vr} = {m}: {values:?}");
                    }
                }
                (status, stay)
            }
            Op::SetReal => {
                let (mut vrs, n) = g.vrs_and_n();
                if g.rng.chance(30) {
                    // The inputs, so that steps meet every input the driver can give.
                    vrs.iter_mut().for_each(|vr| *vr = g.rng.pick(&g.known_vrs[NX..]));
                }
                let values: Vec<f64> = (0..vrs.len().max(n)).map(|_| g.value()).collect();
                let (pv, pval) = (g.ptr(&vrs), g.ptr(&values));
                let status = fmu.set_real(c, pv, vrs.len(), pval, n);
                if allowed && n != vrs.len() {
                    assert_eq!(status, ERROR, "{function} with nValues {n} for {} value references", vrs.len());
                }
                (status, stay)
            }
            Op::SetInteger => {
                let vrs: Vec<u32> = (0..g.rng.below(3))
                    .map(|_| match g.rng.below(10) {
                        0..=4 => g.mode_vr,
                        5 | 6 => g.clutch_vr,
                        7 => g.architecture_vr,
                        _ => g.vr(),
                    })
                    .collect();
                let n = g.size(vrs.len(), 5);
                // The clutch mostly 0 or 1, the rest of the values in and out of each range.
                let values: Vec<i32> = (0..n.max(vrs.len()))
                    .map(|i| if vrs.get(i) == Some(&g.clutch_vr) { g.rng.pick(&[1, 1, 0, 0, 2]) } else { g.rng.pick(&[1, 2, 2, 0, 3, -1]) })
                    .collect();
                let (pv, pval) = (g.ptr(&vrs), g.ptr(&values));
                let status = fmu.set_integer(c, pv, vrs.len(), pval, n);
                if allowed && n != vrs.len() {
                    assert_eq!(status, ERROR, "{function} with nValues {n} for {} value references", vrs.len());
                }
                (status, stay)
            }
            Op::GetString => {
                let vrs: Vec<u32> = (0..g.rng.below(3)).map(|_| g.string_or_any_vr()).collect();
                let n = g.size(vrs.len(), 5);
                let mut texts = vec![ptr::null::<c_char>(); vrs.len().max(n)];
                let (pv, pval) = (g.ptr(&vrs), g.ptr_mut(&mut texts));
                let status = fmu.get_string(c, pv, vrs.len(), pval, n);
                if allowed && n != vrs.len() {
                    assert_eq!(status, ERROR, "{function} with nValues {n} for {} value references", vrs.len());
                }
                if status == OK {
                    assert!(vrs.iter().all(|vr| g.string_vrs.contains(vr)), "{function} of {vrs:?}: only assist.boostTable and sbw.ratioTable are Strings");
                    assert!(texts.iter().take(vrs.len()).all(|t| !t.is_null()), "{function} left a null text");
                }
                (status, stay)
            }
            Op::SetString => {
                let vrs: Vec<u32> = (0..g.rng.below(3)).map(|_| g.string_or_any_vr()).collect();
                let n = g.size(vrs.len(), 5);
                // No map, a preset's map, the shipped ratio map, files that are not there, a
                // map of the other kind, and text that is no file name at all: the last ones
                // are refused when initialisation ends (when law 3 or assist reads them).
                let names = ["", "boost/column-eps.csv", "boost/rack-eps.csv", "ratio/variable-rack.csv", "x", "/no/such/map.csv", "../presets.json"];
                let texts: Vec<CString> = (0..vrs.len().max(n)).map(|_| CString::new(g.rng.pick(&names)).unwrap()).collect();
                let mut pointers: Vec<*const c_char> = texts.iter().map(|t| t.as_ptr()).collect();
                if !pointers.is_empty() && g.rng.chance(3) {
                    pointers[0] = ptr::null();
                }
                let (pv, pval) = (g.ptr(&vrs), g.ptr(&pointers));
                let status = fmu.set_string(c, pv, vrs.len(), pval, n);
                if allowed && n != vrs.len() {
                    assert_eq!(status, ERROR, "{function} with nValues {n} for {} value references", vrs.len());
                }
                if status == OK && !vrs.is_empty() {
                    assert!(vrs.iter().all(|vr| g.string_vrs.contains(vr)), "{function} of {vrs:?}: only assist.boostTable and sbw.ratioTable are Strings");
                    assert!(matches!(shadow, State::Instantiated | State::InitializationMode), "{function}: the table files are fixed in {shadow:?}");
                }
                (status, stay)
            }
            Op::Typeless => {
                let (vrs, n) = g.vrs_and_n();
                let pv = g.ptr(&vrs);
                let status = fmu.typeless(function, c, pv, vrs.len(), n);
                // The model has no variables of these types: only an empty call succeeds.
                if status == OK {
                    assert!(vrs.is_empty() && n == 0, "{function} of {vrs:?} (nValues {n}) must be refused");
                }
                if allowed && (vrs.is_empty() && n == 0) {
                    assert_eq!(status, OK, "{function} of nothing");
                }
                (status, stay)
            }
            Op::GetState => {
                let reuse = !self.saved.is_empty() && g.rng.chance(30);
                let mut state = if reuse { self.saved[0].state } else { ptr::null_mut() };
                let target = g.out(&mut state);
                let status = fmu.get_state(c, target);
                if status == OK {
                    assert!(!state.is_null());
                    let saved = SavedState { state, shadow, time, me };
                    if reuse {
                        self.saved[0] = saved;
                    } else if self.saved.len() < 4 {
                        self.saved.push(saved);
                    } else {
                        let mut s = saved.state;
                        assert_eq!(fmu.free_state(c, &mut s), OK);
                    }
                }
                (status, stay)
            }
            Op::SetState => {
                if self.saved.is_empty() || g.rng.chance(5) {
                    let status = fmu.set_state(c, ptr::null_mut());
                    assert_eq!(status, ERROR, "a null FMU state is refused");
                    return (status, None);
                }
                let k = g.rng.below(self.saved.len());
                let (state, next) = (self.saved[k].state, (self.saved[k].shadow, self.saved[k].time));
                let status = fmu.set_state(c, state);
                if self.saved[k].me != me && !c.is_null() {
                    assert_eq!(status, ERROR, "a state saved by the other kind of instance is refused");
                    self.seen.foreign_states_refused += 1;
                }
                (status, Some(next))
            }
            Op::FreeState => {
                if self.saved.is_empty() || g.rng.chance(10) {
                    let mut null: Saved = ptr::null_mut();
                    let target = if g.rng.chance(50) { &mut null as *mut Saved } else { ptr::null_mut() };
                    return (fmu.free_state(c, target), stay);
                }
                let k = g.rng.below(self.saved.len());
                let mut state = self.saved[k].state;
                let status = fmu.free_state(c, &mut state);
                if status == OK {
                    assert!(state.is_null());
                    self.saved.swap_remove(k);
                }
                (status, stay)
            }
            Op::SerializedSize => {
                let state = if self.saved.is_empty() { ptr::null_mut() } else { self.saved[g.rng.below(self.saved.len())].state };
                let mut size = 0;
                let p = g.out(&mut size);
                let status = fmu.serialized_size(c, state, p);
                if status == OK {
                    assert!(size > 0);
                }
                (status, stay)
            }
            Op::Serialize => {
                if self.saved.is_empty() {
                    return (fmu.serialize(c, ptr::null_mut(), ptr::null_mut(), 0), stay);
                }
                let k = g.rng.below(self.saved.len());
                let (state, blob_shadow, blob_time, blob_me) = (self.saved[k].state, self.saved[k].shadow, self.saved[k].time, self.saved[k].me);
                let mut size = 0;
                let sized = fmu.serialized_size(c, state, &mut size);
                if sized != OK {
                    return (sized, stay);
                }
                let wrong = g.rng.chance(5);
                let mut bytes = vec![0u8; if wrong { size / 2 } else { size }];
                let p = g.ptr_mut(&mut bytes);
                let status = fmu.serialize(c, state, p, bytes.len());
                assert!(status == ERROR || !wrong, "a buffer of the wrong size is refused");
                if status == OK && self.blobs.len() < 4 {
                    self.blobs.push(Blob { bytes, shadow: blob_shadow, time: blob_time, me: blob_me });
                }
                (status, stay)
            }
            Op::Deserialize => {
                if self.blobs.is_empty() {
                    let mut state: Saved = ptr::null_mut();
                    let status = fmu.deserialize(c, ptr::null(), 8, &mut state);
                    assert_eq!(status, ERROR, "null bytes are refused");
                    return (status, None);
                }
                let k = g.rng.below(self.blobs.len());
                let mut bytes = self.blobs[k].bytes.clone();
                let altered = g.rng.chance(50);
                if altered {
                    if g.rng.chance(50) {
                        let at = g.rng.below(bytes.len());
                        bytes[at] ^= 1 << g.rng.below(8);
                    } else {
                        bytes.truncate(g.rng.below(bytes.len()));
                    }
                }
                let mut state: Saved = ptr::null_mut();
                let status = fmu.deserialize(c, bytes.as_ptr(), bytes.len(), &mut state);
                if allowed {
                    let why = self.slot_of(c).map(|s| s.log.messages.lock().unwrap().clone()).unwrap_or_default();
                    assert_eq!(status == OK, !altered, "an intact blob is read back, an altered one refused: {why:?}");
                    self.seen.blobs_checked[altered as usize] += 1;
                }
                if status == OK {
                    let b = &self.blobs[k];
                    let saved = SavedState { state, shadow: b.shadow, time: b.time, me: b.me };
                    if self.saved.len() < 4 {
                        self.saved.push(saved);
                    } else {
                        assert_eq!(fmu.free_state(c, &mut state), OK);
                    }
                }
                (status, stay)
            }
            Op::DirectionalDerivative | Op::AdjointDerivative => {
                let (unknowns, knowns) = if g.rng.chance(60) {
                    // Meaningful ones. Co-Simulation: the outputs over the inputs; Model
                    // Exchange: the derivatives too, over the states too.
                    let (nu, nk) = (1 + g.rng.below(4), 1 + g.rng.below(4));
                    let (unknown_pool, known_pool) =
                        if me { (g.unknown_vrs.clone(), g.known_vrs.clone()) } else { (g.unknown_vrs[..g.n_outputs].to_vec(), g.known_vrs[NX..].to_vec()) };
                    let unknowns: Vec<u32> = (0..nu).map(|_| g.rng.pick(&unknown_pool)).collect();
                    let knowns: Vec<u32> = (0..nk).map(|_| g.rng.pick(&known_pool)).collect();
                    (unknowns, knowns)
                } else {
                    (g.vrs(), g.vrs())
                };
                let n_seed = g.size(knowns.len(), 4);
                let n_sensitivity = g.size(unknowns.len(), 4);
                let seeds: Vec<f64> = (0..n_seed.max(knowns.len())).map(|_| g.value()).collect();
                let mut out = vec![f64::NAN; n_sensitivity.max(unknowns.len())];
                let (pu, pk, ps, po) = (g.ptr(&unknowns), g.ptr(&knowns), g.ptr(&seeds), g.ptr_mut(&mut out));
                let adjoint = op == Op::AdjointDerivative;
                let status = fmu.derivative(adjoint, c, (pu, unknowns.len()), (pk, knowns.len()), (ps, n_seed), (po, n_sensitivity));
                if allowed && (n_seed != knowns.len() || n_sensitivity != unknowns.len()) {
                    assert_eq!(status, ERROR, "{function}: nSeed {n_seed} / nSensitivity {n_sensitivity} against {} knowns, {} unknowns", knowns.len(), unknowns.len());
                }
                if status == OK {
                    assert!(!adjoint, "adjoint derivatives are not provided");
                    if seeds.iter().all(|s| s.abs() < 1e6) {
                        assert!(out.iter().all(|v| v.is_finite()), "directional derivative {out:?} for {unknowns:?} over {knowns:?} by {seeds:?}");
                    }
                }
                (status, stay)
            }
            Op::OutputDerivatives => {
                let vrs = g.vrs();
                let orders: Vec<i32> = vrs.iter().map(|_| g.rng.pick(&[1, 2, 0, -1])).collect();
                let mut out = vec![0.0; vrs.len()];
                let status = fmu.output_derivatives(c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), out.as_mut_ptr(), vrs.len());
                if status == OK {
                    assert!(vrs.is_empty(), "output derivatives are not provided");
                }
                (status, stay)
            }
            Op::DoStep => {
                let point = if g.rng.chance(90) { time } else { g.rng.pick(&[time + 1.0, -1.0, f64::NAN, time + 1e-13]) };
                let h = g.rng.pick(&STEPS);
                let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
                let flags = [g.out(&mut event), g.out(&mut terminate), g.out(&mut early)];
                let pl = g.out(&mut last);
                let status = fmu.do_step(c, point, h, g.rng.chance(50), flags, pl);
                // What a pointer was given for (FMI 3.0 refuses null ones).
                let [given_event, given_terminate, given_early] = flags.map(|p| !p.is_null());
                match status {
                    OK => {
                        assert!(!(given_event && event || given_terminate && terminate || given_early && early), "no event, no termination, no early return");
                        if !pl.is_null() {
                            assert_eq!(last, point + h, "lastSuccessfulTime is the end of the step");
                        }
                        // Steps taken in steer-by-wire, and clutched, for the coverage.
                        let (mut architecture, mut clutch) = (0, 0);
                        if fmu.get_integer(c, &g.architecture_vr, 1, &mut architecture, 1) == OK && architecture == 1 {
                            self.seen.by_wire_steps[0] += 1;
                            if fmu.get_integer(c, &g.clutch_vr, 1, &mut clutch, 1) == OK && clutch == 1 {
                                self.seen.by_wire_steps[1] += 1;
                            }
                        }
                        (status, Some((State::StepComplete, point + h)))
                    }
                    DISCARD => {
                        // The last good state is kept, and the FMU asks to terminate.
                        assert!(!(given_terminate && !terminate || given_event && event || given_early && early), "a discarded step sets terminateSimulation");
                        if !pl.is_null() {
                            assert_eq!(last, time, "lastSuccessfulTime is where the discarded step started");
                        }
                        (status, Some((S::DISCARDED_STEP_STATE, time)))
                    }
                    _ => (status, None),
                }
            }
            Op::UpdateDiscreteStates => {
                let mut flags = [true; 5];
                let mut next_time = f64::NAN;
                let [a, b, d, e, f] = &mut flags;
                let pointers = [g.out(a), g.out(b), g.out(d), g.out(e), g.out(f)];
                let status = fmu.update_discrete_states(c, pointers, &mut next_time);
                if status == OK {
                    let [again, terminate, nominals, values, timed] = flags;
                    assert_eq!([again, terminate, nominals, timed], [false; 4], "nothing to update, no termination, no time event");
                    if values {
                        // Only where steer-by-wire's clutch opened: the rack loop took the rack over.
                        let mut architecture = 0;
                        assert_eq!(fmu.get_integer(c, &g.architecture_vr, 1, &mut architecture, 1), OK);
                        assert_eq!(architecture, 1, "the continuous states changed at an event of a mechanical instance");
                    }
                }
                (status, stay)
            }
            Op::EnterContinuousTimeMode => (fmu.enter_continuous_time_mode(c), Some((State::ContinuousTimeMode, time))),
            Op::CompletedIntegratorStep => {
                let (mut enter, mut terminate) = (true, true);
                let (pe, pt) = (g.out(&mut enter), g.out(&mut terminate));
                let status = fmu.completed_integrator_step(c, g.rng.chance(50), pe, pt);
                if status == OK {
                    assert_eq!((enter, terminate), (false, false));
                }
                (status, stay)
            }
            Op::SetTime => {
                let t = if g.rng.chance(90) { time + g.rng.pick(&[1e-3, 1e-4, 0.0]) } else { g.rng.pick(&[f64::NAN, f64::INFINITY, -1.0, 1e300]) };
                let status = fmu.set_time(c, t);
                (status, Some((shadow, if status == OK { t } else { time })))
            }
            Op::SetContinuousStates => {
                // Mostly near the current states (a solver's trial points), sometimes anything.
                let mut x = [0.0; NX];
                if live_and_allowed(S::name(Op::GetContinuousStates).unwrap()) {
                    let status = fmu.get_vector(Op::GetContinuousStates, c, x.as_mut_ptr(), NX);
                    if status != OK {
                        // Before initialisation, states the parameters and inputs cannot
                        // give (the instance is in the error state now, and refuses the
                        // set too).
                        assert_eq!(status, ERROR);
                        let status = fmu.set_continuous_states(c, x.as_ptr(), NX);
                        assert_eq!(status, ERROR, "{function} after an error");
                        return (status, None);
                    }
                }
                for v in x.iter_mut() {
                    *v = if g.rng.chance(90) { *v + 1e-3 * g.rng.unit() } else { g.value() };
                }
                let n = if g.rng.chance(95) { NX } else { g.rng.pick(&[0, NX - 1, NX + 1]) };
                let p = g.ptr(&x[..n.min(NX)]);
                let status = fmu.set_continuous_states(c, p, n);
                if allowed && n != NX {
                    assert_eq!(status, ERROR, "{function} with {n} states");
                }
                (status, stay)
            }
            Op::GetDerivatives | Op::GetContinuousStates | Op::GetNominals => {
                let n = if g.rng.chance(95) { NX } else { g.rng.pick(&[0, NX - 1, NX + 1]) };
                let mut out = vec![f64::NAN; n];
                let p = g.ptr_mut(&mut out);
                let status = fmu.get_vector(op, c, p, n);
                if status == OK {
                    assert_eq!(n, NX, "{function} with {n} elements must be refused");
                    assert!(out.iter().all(|v| v.is_finite()), "{function} gave {out:?}");
                    if op == Op::GetNominals {
                        assert!(out.iter().all(|&v| v > 0.0), "nominals are positive: {out:?}");
                    }
                }
                (status, stay)
            }
            Op::GetEventIndicators => {
                let n = g.rng.pick(&[0, 0, 1]);
                let mut out = [0.0; 1];
                let status = fmu.get_vector(op, c, out.as_mut_ptr(), n);
                if status == OK {
                    assert_eq!(n, 0, "no event indicators");
                }
                (status, stay)
            }
            Op::Own => fmu.own_call(g, function, c, (shadow, time)),
            Op::Inquiry | Op::Instantiate | Op::FreeInstance => unreachable!("{function} takes no instance"),
        }
    }
}
