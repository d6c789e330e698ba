//! A randomised call-sequence fuzzer over the built .so's C interfaces, FMI 2.0 and FMI 3.0,
//! Co-Simulation and Model Exchange instances side by side: one fuzzer, run once per
//! standard through the driver (`common::Standard`), with the standard's own functions and
//! its instantiation in fmi2.rs and fmi3.rs beside this file.
//!
//! Random functions (every one the standard has: getters and setters of every type, saved
//! states, serialized blobs, directional derivatives, the Model Exchange functions with
//! trial states near the current ones, steps with odd sizes and communication points, and
//! each standard's own) on up to four instances of either kind (and null), with random value
//! references, counts, values (NaN, infinities, huge and tiny numbers), null pointers where
//! the FMU must check for them and wrong array sizes where the standard has them; saved
//! states and serialized blobs (some corrupted); instances freed and made anew. Beside the
//! FMU runs a shadow of the standard's state machine of the instance's kind (the tables in
//! tests/common/table.rs), and every call is checked:
//! - it returns OK, Discard or Error, nothing else, and Discard only where a refused value
//!   or a discarded step can cause it;
//! - a call the standard does not allow in the shadow state returns Error (FMI 2.0's Error
//!   state follows, FMI 3.0's Terminated: it has no error state);
//! - every Error and every Discard of an instance whose logging of them is on was
//!   explained in the log, naming the function, FMI 2.0's through the "%s" format; an
//!   instance with all logging off logs nothing at all;
//! - every Real returned with OK is finite (values, states, derivatives, positive nominals,
//!   directional derivatives for finite seeds, the last successful time);
//! - Integers are in range; a step that succeeded asks for nothing and ends where it
//!   should, a discarded one asks to terminate and stays where it started;
//! - a saved state is taken only by an instance of the kind that saved it;
//! - an intact blob deserializes, an altered one never does; a buffer of the wrong size is
//!   refused;
//! - instantiation succeeds exactly for valid arguments, and a refusal is explained.
//!
//! FUZZ_CALLS sets the number of calls (default 1,000,000 a standard), FUZZ_SEED the seed.
//! Each run prints (`fuzzer: ...` for FMI 2.0, `fuzzer3: ...` for FMI 3.0) how many calls it
//! made, the statuses, the Model Exchange share, how many distinct call sequences (function
//! triples on one instance) and (kind, function, state) triples it covered, and how many
//! steps it completed in steer-by-wire and of those clutched (a third of the instances set
//! steering.architecture 1 when they enter Initialization Mode, half of those the clutch;
//! sbw.clutch is then set at random, and the Real inputs include sbw.roadWheelAngleExternal
//! and sbw.feelTorqueExternal); from 100,000 calls both must be there. The same binary runs
//! under valgrind in scripts/memcheck.sh.

#![cfg(all(target_os = "linux", any(target_arch = "x86_64", target_arch = "aarch64")))]

#[path = "../common/mod.rs"]
mod common;
mod arguments;
mod calls;
mod fmi2;
mod fmi3;

use std::collections::VecDeque;
use std::panic::{self, AssertUnwindSafe};
use std::ptr;
use std::time::Instant;

use arguments::Gen;
use common::jacobian::{INPUTS, STATE_NAMES};
use common::rng::Rng;
use common::*;

/// The ops that may return Discard: a refused value or a discarded step.
const DISCARDING: [Op; 7] =
    [Op::SetReal, Op::SetInteger, Op::DoStep, Op::SetContinuousStates, Op::SetTime, Op::GetDerivatives, Op::DirectionalDerivative];

/// Half the time a call that moves the instance on from its state, so that every state is
/// visited often (an op the standard lacks is left out).
fn onward(state: State) -> &'static [Op] {
    use Op::*;
    match state {
        State::Instantiated => &[SetupExperiment, EnterInitializationMode, EnterInitializationMode, SetReal, GetReal],
        State::InitializationMode => &[ExitInitializationMode, ExitInitializationMode, SetReal, SetInteger, GetReal],
        State::StepComplete => &[DoStep, DoStep, DoStep, SetReal, GetReal, GetState, DirectionalDerivative, Terminate],
        State::StepFailed => &[Reset, SetState, GetReal, GetReal, GetInteger, GetState, DirectionalDerivative, Terminate],
        State::EventMode => &[EnterContinuousTimeMode, EnterContinuousTimeMode, UpdateDiscreteStates, SetReal, SetInteger, GetDerivatives, Terminate],
        State::ContinuousTimeMode => {
            &[SetContinuousStates, GetDerivatives, SetTime, CompletedIntegratorStep, GetReal, SetReal, EnterEventMode, DirectionalDerivative, GetState, Terminate]
        }
        State::Terminated => &[Reset, Reset, SetState, GetReal, Terminate, FreeInstance],
        State::Error => &[Reset, SetState, FreeInstance],
    }
}

/// Of the rest, 30 % the kind's own work, then 20 % values.
const MODEL_EXCHANGE_WORK: [Op; 4] = [Op::SetContinuousStates, Op::GetDerivatives, Op::CompletedIntegratorStep, Op::GetContinuousStates];
const VALUE_WORK: [Op; 4] = [Op::SetReal, Op::GetReal, Op::SetInteger, Op::GetInteger];

/// The standard's part of the fuzzer: its instantiation and its own functions.
pub trait Fuzzed: Standard {
    /// The prefix of the summary line (scripts/memcheck.sh reads it) and the default seed.
    const TAG: &'static str;
    const SEED: u64;
    /// The standard's own functions that may return Discard: a refused value, explained
    /// in the log.
    const OWN_DISCARDING: &'static [&'static str];
    /// Its own functions whose Discard is the answer "not available", not a refusal:
    /// nothing to explain.
    const NOT_AVAILABLE: &'static [&'static str];

    /// The logging an instance starts with, and Reset goes back to.
    fn logging_at_start(logging_on: bool) -> Logging;
    /// A random instantiation, now and then with wrong arguments: checks that it succeeds
    /// exactly for valid ones and that a refusal is explained.
    fn instantiate_randomly(&self, g: &mut Gen) -> Option<Born>;
    /// A random call of one of the standard's own functions on `c` (maybe null) in the
    /// shadow's (state, time), with its checks; the status and, unless unchanged by an
    /// error, the shadow's next (state, time).
    fn own_call(&self, g: &mut Gen, function: &'static str, c: Handle, at: (State, f64)) -> (Status, Option<(State, f64)>);
    /// The inquiry an own function's call begins with, whose name its errors may carry.
    fn prelude(_function: &str) -> Option<&'static str> {
        None
    }
}

/// What the shadow knows of an instance's logging.
#[derive(Debug, Clone, Copy)]
pub struct Logging {
    /// Errors and discards are logged.
    pub errors: bool,
    pub discards: bool,
    /// Nothing at all may be logged.
    pub silent: bool,
}

impl Logging {
    /// After fmi*SetDebugLogging(on, categories) returned OK (`all`: no categories named).
    fn set(&mut self, on: bool, all: bool, errors: bool, discards: bool) {
        if errors {
            self.errors = on;
        }
        if discards {
            self.discards = on;
        }
        if on {
            self.silent = false;
        } else if all {
            self.silent = true;
        }
    }
}

/// A new instance, as the standard's instantiation made it.
pub struct Born {
    pub c: Handle,
    pub me: bool,
    pub log: Box<Log>,
    pub logging_on: bool,
    /// A logger callback was given (else nothing can be logged).
    pub has_logger: bool,
    pub how: String,
}

/// One instance slot: the FMU's pointer, its log, and what the shadow knows of it.
struct Slot {
    c: Handle,
    me: bool,
    log: Box<Log>,
    state: State,
    time: f64,
    /// loggingOn at instantiation (Reset goes back to it).
    logging_on: bool,
    has_logger: bool,
    logging: Logging,
    /// The last two functions called on it, for the call sequences.
    last: [usize; 2],
    /// How it was made and its last calls, for failure messages.
    how: String,
    history: VecDeque<Call>,
}

/// One call in an instance's history.
#[derive(Debug, Clone, Copy)]
struct Call {
    function: usize,
    state: State,
    status: Status,
    messages: usize,
    logging: Logging,
}

/// A function of the standard, with what the checks need to know of it.
struct Function {
    name: &'static str,
    op: Op,
    /// It may return Discard, and if so the log must explain it.
    may_discard: bool,
    explains_discard: bool,
    /// By kind (Model Exchange second) and state.
    allowed: [[Allow; STATES]; 2],
}

const STATES: usize = State::ALL.len();
/// The calls an instance's history keeps.
const HISTORY: usize = 40;

/// A set of small numbers below a bound, counted.
struct Seen {
    members: Vec<bool>,
    count: usize,
}

impl Seen {
    fn new(bound: usize) -> Self {
        Seen { members: vec![false; bound], count: 0 }
    }

    fn insert(&mut self, k: usize) {
        if !self.members[k] {
            self.members[k] = true;
            self.count += 1;
        }
    }
}

struct SavedState {
    state: Saved,
    shadow: State,
    time: f64,
    me: bool,
}

struct Blob {
    bytes: Vec<u8>,
    shadow: State,
    time: f64,
    me: bool,
}

struct Coverage {
    calls: u64,
    /// Calls on Model Exchange instances.
    me_calls: u64,
    statuses: [u64; 3],
    /// Function triples called on one instance (functions numbered from 1, 0 for none).
    sequences: Seen,
    /// (Model Exchange, function, state) triples called.
    triples: Seen,
    /// Intact and altered blobs deserialized where the call is allowed.
    blobs_checked: [u64; 2],
    foreign_states_refused: u64,
    /// Steps completed in steer-by-wire, and of those clutched.
    by_wire_steps: [u64; 2],
}

struct Fuzzer<'a, S: Fuzzed> {
    fmu: &'a S,
    g: Gen,
    slots: Vec<Option<Slot>>,
    saved: Vec<SavedState>,
    blobs: Vec<Blob>,
    seen: Coverage,
    functions: Vec<Function>,
    /// The functions to pick from, by number: the lists above, by state.
    onward: [Vec<usize>; STATES],
    model_exchange_work: Vec<usize>,
    do_step: usize,
    value_work: Vec<usize>,
}

/// The numbers of the functions that perform `ops`, where the standard has them.
fn numbers<S: Standard>(ops: &[Op]) -> Vec<usize> {
    ops.iter().filter_map(|&op| S::CALLS.iter().position(|(_, o)| *o == op)).collect()
}

fn takes_instance(op: Op) -> bool {
    !matches!(op, Op::Inquiry | Op::Instantiate | Op::FreeInstance)
}

/// (Model Exchange, function, state) as a number.
fn triple(me: bool, function: usize, state: State) -> usize {
    (function * 2 + me as usize) * STATES + state as usize
}

impl<'a, S: Fuzzed> Fuzzer<'a, S> {
    fn new(fmu: &'a S, seed: u64) -> Self {
        let variables = fmu.fmu();
        let mut unknown_vrs: Vec<u32> = variables.outputs.iter().map(|n| fmu.vr(n)).collect();
        unknown_vrs.extend(STATE_NAMES.iter().map(|s| fmu.vr(&format!("der({s})"))));
        let known_vrs = STATE_NAMES.iter().chain(INPUTS.iter()).map(|n| fmu.vr(n)).collect();
        let functions: Vec<Function> = S::CALLS
            .iter()
            .map(|&(name, op)| Function {
                name,
                op,
                may_discard: DISCARDING.contains(&op) || S::OWN_DISCARDING.contains(&name) || S::NOT_AVAILABLE.contains(&name),
                explains_discard: !S::NOT_AVAILABLE.contains(&name),
                allowed: [false, true].map(|me| State::ALL.map(|state| if takes_instance(op) { S::allowed(name, me, state) } else { Allow::Yes })),
            })
            .collect();
        let n = functions.len();
        Fuzzer {
            fmu,
            g: Gen {
                rng: Rng(seed),
                n_variables: variables.vrs.len() as u32,
                sized: S::SIZED_ARRAYS,
                unknown_vrs,
                known_vrs,
                n_outputs: variables.outputs.len(),
                mode_vr: fmu.vr("driver.mode"),
                clutch_vr: fmu.vr("sbw.clutch"),
                architecture_vr: fmu.vr("steering.architecture"),
                string_vrs: vec![fmu.vr("assist.boostTable"), fmu.vr("sbw.ratioTable")],
            },
            slots: (0..4).map(|_| None).collect(),
            saved: Vec::new(),
            blobs: Vec::new(),
            seen: Coverage {
                calls: 0,
                me_calls: 0,
                statuses: [0; 3],
                sequences: Seen::new((n + 1).pow(3)),
                triples: Seen::new(triple(true, n, State::Instantiated)),
                blobs_checked: [0; 2],
                foreign_states_refused: 0,
                by_wire_steps: [0; 2],
            },
            functions,
            onward: State::ALL.map(|s| numbers::<S>(onward(s))),
            model_exchange_work: numbers::<S>(&MODEL_EXCHANGE_WORK),
            do_step: numbers::<S>(&[Op::DoStep])[0],
            value_work: numbers::<S>(&VALUE_WORK),
        }
    }

    fn instantiate(&mut self, slot: usize) {
        self.seen.calls += 1;
        let Some(born) = self.fmu.instantiate_randomly(&mut self.g) else { return };
        let logging = S::logging_at_start(born.logging_on);
        self.slots[slot] = Some(Slot {
            c: born.c,
            me: born.me,
            log: born.log,
            state: State::Instantiated,
            time: 0.0,
            logging_on: born.logging_on,
            has_logger: born.has_logger,
            logging,
            last: [0, 0],
            how: born.how,
            history: VecDeque::with_capacity(HISTORY),
        });
    }

    fn free(&mut self, slot: usize) {
        if let Some(s) = self.slots[slot].take() {
            self.fmu.free_instance(s.c);
        }
    }

    fn slot_of(&mut self, c: Handle) -> Option<&mut Slot> {
        self.slots.iter_mut().flatten().find(|s| s.c == c)
    }

    /// The number of the next function for an instance in `state`.
    fn pick(&mut self, state: State, me: bool) -> usize {
        let rng = &mut self.g.rng;
        if rng.chance(50) {
            rng.pick(&self.onward[state as usize])
        } else if rng.chance(30) {
            if me {
                rng.pick(&self.model_exchange_work)
            } else {
                self.do_step
            }
        } else if rng.chance(20) {
            rng.pick(&self.value_work)
        } else {
            rng.below(self.functions.len())
        }
    }

    /// The slot's instantiation and last calls, for a failure message.
    fn history(&self, slot: usize) -> Vec<String> {
        let Some(s) = &self.slots[slot] else { return vec![] };
        let calls = s.history.iter().map(|c| format!("{} in {:?}: {}, {} messages, logging {:?}", self.functions[c.function].name, c.state, c.status, c.messages, c.logging));
        std::iter::once(s.how.clone()).chain(calls).collect()
    }

    /// One random call; checks what it returned.
    fn step(&mut self) {
        let slot = self.g.rng.below(self.slots.len());
        let Some(s) = &self.slots[slot] else {
            self.instantiate(slot);
            return;
        };
        let use_null = self.g.rng.chance(2);
        let (shadow, me, time, c) = (s.state, s.me, s.time, if use_null { ptr::null_mut() } else { s.c });
        // What is logged is logged under the logging before the call (fmi*SetDebugLogging
        // and fmi*Reset change it on the way).
        let logging = Logging { errors: s.logging.errors && s.has_logger, discards: s.logging.discards && s.has_logger, silent: s.logging.silent || !s.has_logger };
        let f = self.pick(shadow, me);
        let (function, op) = (self.functions[f].name, self.functions[f].op);
        match op {
            Op::Instantiate => {
                self.free(slot);
                self.instantiate(slot);
                return;
            }
            Op::FreeInstance => {
                if use_null {
                    // Ignored, as the standards say.
                    self.fmu.free_instance(ptr::null_mut());
                } else {
                    self.free(slot);
                }
                self.seen.calls += 1;
                return;
            }
            Op::Inquiry => {
                let (answer, expected) = self.fmu.inquire(function);
                assert_eq!(answer, expected, "{function}");
                self.seen.calls += 1;
                return;
            }
            _ => {}
        }
        // A check inside the call that fails shows the instance's last calls.
        let allowed = self.functions[f].allowed[me as usize][shadow as usize];
        let outcome = panic::catch_unwind(AssertUnwindSafe(|| self.call(function, op, c, shadow, time, me, !c.is_null() && allowed == Allow::Yes)));
        let (status, next) = outcome.unwrap_or_else(|failure| {
            eprintln!("{function} in {shadow:?} failed; the instance: {:#?}", self.history(slot));
            panic::resume_unwind(failure)
        });
        self.seen.calls += 1;
        self.seen.me_calls += me as u64;
        let may_discard = self.functions[f].may_discard;
        assert!(status == OK || status == ERROR || (status == DISCARD && may_discard), "{function} returned {status} in {shadow:?}");
        self.seen.statuses[match status {
            OK => 0,
            DISCARD => 1,
            _ => 2,
        }] += 1;
        if c.is_null() {
            assert_eq!(status, ERROR, "{function} with a null instance");
            return;
        }
        if allowed == Allow::No {
            assert_eq!(status, ERROR, "{function} is not allowed in {shadow:?} ({}) and must be refused", if me { "ME" } else { "CS" });
        }
        self.seen.triples.insert(triple(me, f, shadow));
        let n = self.functions.len() + 1;
        let s = self.slots[slot].as_mut().unwrap();
        self.seen.sequences.insert((s.last[0] * n + s.last[1]) * n + f + 1);
        s.last = [s.last[1], f + 1];
        let messages = s.log.take();
        if s.history.len() == HISTORY {
            s.history.pop_front();
        }
        s.history.push_back(Call { function: f, state: shadow, status, messages: messages.len(), logging });
        let explains_discard = self.functions[f].explains_discard;
        let history = || self.history(slot);
        for m in &messages {
            assert!(m.format.as_deref().is_none_or(|f| f == "%s"), "{function}: the text is passed as an argument: {m:?}");
            assert!(!m.text.is_empty(), "{function}: an empty message: {m:?}");
        }
        if logging.silent && !matches!(op, Op::SetDebugLogging | Op::Reset) {
            assert!(messages.is_empty(), "{function}: nothing may be logged with logging off: {messages:?}; {:#?}", history());
        }
        // The function named, or the inquiry its call began with.
        let prelude = match op {
            Op::Serialize => S::name(Op::SerializedSize),
            Op::SetContinuousStates => S::name(Op::GetContinuousStates),
            _ => S::prelude(function),
        };
        let named = |text: &str| text.contains(function) || prelude.is_some_and(|p| text.contains(p));
        if status == ERROR && logging.errors {
            assert!(messages.iter().any(|m| m.status == ERROR && named(&m.text)), "{function}: unexplained Error: {messages:?}; {:#?}", history());
        }
        if status == DISCARD && logging.discards && explains_discard {
            assert!(messages.iter().any(|m| m.status == DISCARD && m.text.contains(function)), "{function}: unexplained Discard: {messages:?}; {:#?}", history());
        }
        // The shadow.
        let s = self.slots[slot].as_mut().unwrap();
        if status == ERROR {
            s.state = S::ERROR_STATE;
        } else if let Some((state, time)) = next {
            s.state = state;
            s.time = time;
        }
    }

    /// Frees every saved state and instance.
    fn finish(&mut self) {
        let keeper = Instance::new(self.fmu, "keeper", false, false);
        for saved in self.saved.drain(..) {
            keeper.free_state(saved.state);
        }
        for k in 0..self.slots.len() {
            self.free(k);
        }
    }
}

fn a_million_random_calls<S: Fuzzed>() {
    let fmu = S::load();
    let calls = env_number("FUZZ_CALLS", 1_000_000);
    let seed = env_number("FUZZ_SEED", S::SEED);
    let mut fuzzer = Fuzzer::new(&fmu, seed);
    let started = Instant::now();
    while fuzzer.seen.calls < calls {
        fuzzer.step();
    }
    fuzzer.finish();
    let seen = &fuzzer.seen;
    let kinds = [false, true].map(|me| S::states(me).iter().map(move |&state| (me, state)));
    let possible: Vec<(bool, State, usize)> = kinds
        .into_iter()
        .flatten()
        .flat_map(|(me, state)| (0..fuzzer.functions.len()).map(move |f| (me, state, f)))
        .filter(|&(_, _, f)| takes_instance(fuzzer.functions[f].op))
        .collect();
    let covered = |&&(me, state, f): &&(bool, State, usize)| seen.triples.members[triple(me, f, state)];
    let me_triples = possible.iter().filter(|t| t.0).filter(covered).count();
    let me_possible = possible.iter().filter(|t| t.0).count();
    println!(
        "{}: {} calls (seed {seed:#x}) in {:.1} s, {} of them on Model Exchange instances ({:.0} %); OK {}, Discard {}, Error {}; {} distinct call sequences (function triples on one instance); {} of {} (kind, function, state) triples, {me_triples} of them Model Exchange; blobs deserialized intact {}, altered {}; foreign states refused {}; steps in steer-by-wire {}, clutched {}",
        S::TAG,
        seen.calls,
        started.elapsed().as_secs_f64(),
        seen.me_calls,
        100.0 * seen.me_calls as f64 / seen.calls as f64,
        seen.statuses[0],
        seen.statuses[1],
        seen.statuses[2],
        seen.sequences.count,
        seen.triples.count,
        possible.len(),
        seen.blobs_checked[0],
        seen.blobs_checked[1],
        seen.foreign_states_refused,
        seen.by_wire_steps[0],
        seen.by_wire_steps[1],
    );
    if std::env::var_os("FUZZ_MISSING").is_some() {
        let missing = possible.iter().filter(|t| !covered(t));
        let missing: Vec<String> = missing.map(|&(me, state, f)| format!("{} {} in {state:?}", if me { "ME" } else { "CS" }, fuzzer.functions[f].name)).collect();
        println!("{}: not covered: {missing:?}", S::TAG);
    }
    assert!(seen.me_calls > calls / 4, "Model Exchange instances get their share of the calls");
    assert!(seen.statuses[0] > calls / 10, "the fuzzer mostly gets through to the model, not only refusals");
    assert!(seen.statuses[1] > 0, "some values were refused or steps discarded");
    if calls >= 100_000 {
        assert!(seen.triples.count > possible.len() * 3 / 4, "the state machines are covered");
        assert!(me_triples > me_possible * 3 / 4, "the Model Exchange state machine is covered");
        assert!(seen.blobs_checked.iter().all(|&n| n > 0) && seen.foreign_states_refused > 0);
        assert!(seen.by_wire_steps.iter().all(|&n| n > 0), "steps are taken in steer-by-wire, open and clutched: {:?}", seen.by_wire_steps);
    }
}

/// Instances of both kinds made and freed; every tenth initialised, with a saved state
/// serialized, read back and freed.
fn ten_thousand_instantiate_and_free_cycles<S: Standard>() {
    let fmu = S::load();
    let cycles = env_number("FREE_CYCLES", 10_000);
    for k in 0..cycles {
        let mut i = Instance::new(&fmu, "cycle", (k / 10) % 2 == 1, true);
        if k % 10 == 0 {
            i.initialise(&[]);
            if !i.me {
                i.step(H);
            }
            let state = i.save();
            let bytes = i.serialize(state);
            i.free_state(state);
            let mut restored: Saved = ptr::null_mut();
            i.assert_ok(fmu.deserialize(i.c, bytes.as_ptr(), bytes.len(), &mut restored), "deserialize");
            i.free_state(restored);
        }
    }
}

for_each_standard!(a_million_random_calls_never_crash_and_always_answer_by_the_standard: a_million_random_calls);
for_each_standard!(instantiate_and_free_cycles: ten_thousand_instantiate_and_free_cycles);

/// What the fuzzer found, pinned: in Model Exchange, at states whose derivatives the FMU
/// refuses (fmi2GetDerivatives and fmi3GetContinuousStateDerivatives return Discard:
/// der(rack.velocity) is not finite), the same derivative read as a value through
/// fmi2GetReal / fmi3GetFloat64 came back +inf with OK; now it is refused too.
fn a_derivative_read_as_a_value_is_finite_or_refused<S: Standard>() {
    let fmu = S::load();
    let mut i = Instance::new(&fmu, "derivative", true, true);
    i.initialise(&[]);
    i.assert_ok(fmu.enter_continuous_time_mode(i.c), "into Continuous-Time Mode");
    let mut x = [0.0; NX];
    (x[4], x[5]) = (-7.7e-5, 1e300);
    i.assert_ok(fmu.set_continuous_states(i.c, x.as_ptr(), NX), "states the FMU accepts");
    let mut dx = [0.0; NX];
    assert_eq!(fmu.get_vector(Op::GetDerivatives, i.c, dx.as_mut_ptr(), NX), DISCARD, "{:?}", i.refusals());
    let (status, value) = i.get_vr(fmu.vr("der(rack.velocity)"));
    assert!(status != OK || value.is_finite(), "der(rack.velocity) = {value} with OK");
}

for_each_standard!(
    a_derivative_read_as_a_value_is_finite_or_refused: a_derivative_read_as_a_value_is_finite_or_refused
);
