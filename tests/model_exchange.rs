//! FMI 2.0 Model Exchange and the directional derivatives of both interfaces, through the
//! built .fmu's C functions:
//! - every directional derivative (state derivatives and outputs over states and inputs in
//!   Model Exchange, outputs over inputs in Co-Simulation) against central differences of
//!   the FMU's own values at random states, for the manual system, an assisted one with
//!   friction and a variable-ratio one, in torque and in angle input;
//! - the ModelStructure is true: a known a derivative or an output does not list has a
//!   zero partial derivative at every one of those points;
//! - refused states (NaN, a rack outside the linkage's reach) are Discard and change
//!   nothing; a saved state continues bit for bit, in its instance and in another, with
//!   friction and with every feature on.

#![cfg(all(target_os = "linux", any(target_arch = "x86_64", target_arch = "aarch64")))]

mod common;

use std::ptr;

use common::jacobian::*;
use common::rng::Rng;
use common::*;
use fmi_sys::fmi2::*;

/// An instance of `fmu_type` initialised with `values`; assist.type (NaN in the list)
/// is set to 1 (column) as an Integer.
fn started<'a>(fmu: &'a Fmu, fmu_type: fmi2Type, values: &[(&str, f64)], mode: i32) -> Instance<'a> {
    started_as(fmu, fmu_type, Variant::Defaults, values, mode)
}

/// [`started`] as `variant`: the featured instance's or steer-by-wire's values
/// (tests/common/featured.rs) first.
fn started_as<'a>(fmu: &'a Fmu, fmu_type: fmi2Type, variant: Variant, values: &[(&str, f64)], mode: i32) -> Instance<'a> {
    let mut i = fmu.instance_of("me", fmu_type);
    i.assert_ok(i.setup(0.0), "setup");
    i.assert_ok(i.enter(), "enter");
    i.set_variant(variant);
    for &(name, value) in values {
        let status = if value.is_nan() {
            ffi!(fmu, fmi2SetInteger(i.c, &fmu.vr(name), 1, &1))
        } else {
            i.set(name, value)
        };
        i.assert_ok(status, name);
    }
    i.assert_ok(ffi!(fmu, fmi2SetInteger(i.c, &fmu.vr("driver.mode"), 1, &mode)), "driver.mode");
    i.assert_ok(i.exit(), "exit");
    i.time = 0.0;
    i
}

fn model_exchange<'a>(fmu: &'a Fmu, values: &[(&str, f64)], mode: i32) -> Instance<'a> {
    let i = started(fmu, fmi2Type_fmi2ModelExchange, values, mode);
    i.assert_ok(ffi!(fmu, fmi2EnterContinuousTimeMode(i.c)), "fmi2EnterContinuousTimeMode");
    i
}

fn states(i: &Instance) -> [f64; NX] {
    let mut x = [0.0; NX];
    i.assert_ok(ffi!(i.fmu, fmi2GetContinuousStates(i.c, x.as_mut_ptr(), NX)), "fmi2GetContinuousStates");
    x
}

fn set_states(i: &Instance, x: &[f64; NX]) -> fmi2Status {
    ffi!(i.fmu, fmi2SetContinuousStates(i.c, x.as_ptr(), NX))
}

fn derivatives(i: &Instance) -> [f64; NX] {
    let mut dx = [0.0; NX];
    i.assert_ok(ffi!(i.fmu, fmi2GetDerivatives(i.c, dx.as_mut_ptr(), NX)), "fmi2GetDerivatives");
    dx
}

impl Probe for Instance<'_> {
    fn model_exchange(&self) -> bool {
        self.me
    }

    fn get(&self, name: &str) -> f64 {
        Instance::get(self, name)
    }

    fn set(&self, name: &str, value: f64) {
        self.assert_ok(Instance::set(self, name, value), name);
    }

    fn states(&self) -> [f64; NX] {
        states(self)
    }

    fn set_states(&self, x: &[f64; NX]) {
        self.assert_ok(set_states(self, x), "fmi2SetContinuousStates");
    }

    fn directional(&self, unknowns: &[String], known: &str) -> Vec<f64> {
        let vrs: Vec<u32> = unknowns.iter().map(|n| self.fmu.vr(n)).collect();
        let mut out = vec![f64::NAN; vrs.len()];
        let status = ffi!(self.fmu, fmi2GetDirectionalDerivative(self.c, vrs.as_ptr(), vrs.len(), &self.fmu.vr(known), 1, &1.0, out.as_mut_ptr()));
        self.assert_ok(status, "fmi2GetDirectionalDerivative");
        out
    }
}

#[test]
fn directional_derivatives_match_central_differences_and_the_model_structure_is_true() {
    let fmu = Fmu::load();
    let mut rng = Rng(0x00d1_ec7);
    let mut untrue = Vec::new();
    for (label, values) in systems() {
        for mode in [1, 2] {
            for model_exchange in [true, false] {
                let mut tally = Tally::default();
                let fmu_type = if model_exchange { fmi2Type_fmi2ModelExchange } else { fmi2Type_fmi2CoSimulation };
                let mut i = started(&fmu, fmu_type, &values, mode);
                if model_exchange {
                    i.assert_ok(ffi!(fmu, fmi2EnterContinuousTimeMode(i.c)), "fmi2EnterContinuousTimeMode");
                }
                i.assert_ok(i.set("driver.steeringWheelAngle", 0.3), "angle");
                for _ in 0..8 {
                    randomise(&i, &mut rng);
                    if !model_exchange {
                        // Co-Simulation reaches its random state by stepping.
                        for _ in 0..50 {
                            i.step(H);
                        }
                    }
                    check_point(&i, &fmu.outputs, &fmu.dependencies, &mut tally, &mut untrue);
                }
                println!(
                    "{label}, mode {mode}, {}: {} partial derivatives compared, largest relative error {:.2e} ({}); {} stencils across a kink",
                    if model_exchange { "ME" } else { "CS" },
                    tally.compared,
                    tally.worst,
                    tally.worst_at,
                    tally.kinks
                );
                assert!(tally.kinks * 20 <= tally.compared, "kinks are rare: {} of {}", tally.kinks, tally.compared);
            }
        }
    }
    assert!(untrue.is_empty(), "{untrue:#?}");
}

#[test]
fn refused_states_are_discarded_and_change_nothing() {
    let fmu = Fmu::load();
    let i = model_exchange(&fmu, &[], 2);
    let before = states(&i);
    let mut x = before;
    x[1] = f64::NAN;
    i.assert_discard(set_states(&i, &x), &["steeringWheel.speed", "NaN"]);
    assert_eq!(states(&i), before);
    x = before;
    x[4] = 0.5;
    i.assert_discard(set_states(&i, &x), &["rack.position = 0.5", "reaches only"]);
    assert_eq!(states(&i), before);
    // Wrong lengths and null pointers are errors that name the count.
    let status = ffi!(fmu, fmi2SetContinuousStates(i.c, x.as_ptr(), NX - 1));
    i.assert_error(status, &[&format!("nx = {}", NX - 1), &format!("{NX} continuous states")]);
}

#[test]
fn co_simulation_functions_are_refused_in_model_exchange_and_back() {
    let fmu = Fmu::load();
    let mut i = model_exchange(&fmu, &[], 2);
    let status = i.do_step(0.0, H);
    i.assert_error(status, &["fmi2DoStep", "not allowed"]);
    let cs = started(&fmu, fmi2Type_fmi2CoSimulation, &[], 2);
    let mut dx = [0.0; NX];
    let status = ffi!(fmu, fmi2GetDerivatives(cs.c, dx.as_mut_ptr(), NX));
    cs.assert_error(status, &["fmi2GetDerivatives", "not allowed"]);
}

/// Explicit Euler by hand over `steps` of 0.1 ms: enough to move the states and the
/// friction anchors. Returns the states and two outputs at the end.
fn euler(i: &Instance, steps: usize) -> ([f64; NX], f64, f64) {
    for _ in 0..steps {
        let (x, dx) = (states(i), derivatives(i));
        let next: Vec<f64> = x.iter().zip(dx).map(|(x, d)| x + 1e-4 * d).collect();
        i.assert_ok(set_states(i, &next.try_into().unwrap()), "set");
        let (mut enter, mut terminate) = (1, 1);
        i.assert_ok(ffi!(i.fmu, fmi2CompletedIntegratorStep(i.c, 1, &mut enter, &mut terminate)), "completed");
        assert_eq!((enter, terminate), (0, 0));
    }
    (states(i), i.get("wheel.angleMean"), i.get("friction.columnTorque"))
}

/// Model Exchange: `sbw.clutch` set to 1 in Event Mode, back to Continuous-Time Mode.
fn close_the_clutch_at_an_event(i: &Instance) {
    let fmu = i.fmu;
    i.assert_ok(ffi!(fmu, fmi2EnterEventMode(i.c)), "fmi2EnterEventMode");
    i.assert_ok(ffi!(fmu, fmi2SetInteger(i.c, &fmu.vr("sbw.clutch"), 1, &1)), "sbw.clutch");
    let mut info = fmi2EventInfo {
        newDiscreteStatesNeeded: 1,
        terminateSimulation: 0,
        nominalsOfContinuousStatesChanged: 0,
        valuesOfContinuousStatesChanged: 0,
        nextEventTimeDefined: 0,
        nextEventTime: 0.0,
    };
    while info.newDiscreteStatesNeeded != 0 {
        i.assert_ok(ffi!(fmu, fmi2NewDiscreteStates(i.c, &mut info)), "fmi2NewDiscreteStates");
    }
    i.assert_ok(ffi!(fmu, fmi2EnterContinuousTimeMode(i.c)), "fmi2EnterContinuousTimeMode");
}

/// With friction on, with every feature on, and in steer-by-wire (the column cut, and
/// clutched mid-run at an event), whose state (the rotor, the sensor's
/// filter, the gear's bristle, the boost map) must also carry into a new instance.
#[test]
fn a_saved_state_continues_bit_for_bit() {
    for variant in Variant::ALL {
        a_saved_state_continues_as(variant);
    }
}

fn a_saved_state_continues_as(variant: Variant) {
    let fmu = Fmu::load();
    let friction: &[(&str, f64)] = match variant {
        Variant::Defaults => &[("column.frictionTorque", 0.3), ("rack.frictionForce", 150.0)],
        Variant::Featured | Variant::FeaturedPinion | Variant::ByWire | Variant::ByWireClutched => &[],
    };
    let i = started_as(&fmu, fmi2Type_fmi2ModelExchange, variant, friction, 2);
    i.assert_ok(ffi!(fmu, fmi2EnterContinuousTimeMode(i.c)), "fmi2EnterContinuousTimeMode");
    i.assert_ok(i.set("driver.steeringWheelTorque", 3.0), "torque");
    let run = |steps: usize| euler(&i, steps);
    if variant.clutch_time().is_some() {
        // The clutch closes mid-run at an event (a discrete input), so the saved state is a
        // clutched one with its offset.
        run(50);
        close_the_clutch_at_an_event(&i);
        run(50);
        assert!(i.get("sbw.clutchOffset") != 0.0, "the clutch took an offset");
    } else {
        run(100);
    }
    let mut saved: fmi2FMUstate = ptr::null_mut();
    i.assert_ok(ffi!(fmu, fmi2GetFMUstate(i.c, &mut saved)), "get state");
    let mut size = 0;
    i.assert_ok(ffi!(fmu, fmi2SerializedFMUstateSize(i.c, saved, &mut size)), "size");
    let mut blob = vec![0 as fmi2Byte; size];
    i.assert_ok(ffi!(fmu, fmi2SerializeFMUstate(i.c, saved, blob.as_mut_ptr(), size)), "serialize");
    let first = run(100);
    let mut restored: fmi2FMUstate = ptr::null_mut();
    i.assert_ok(ffi!(fmu, fmi2DeSerializeFMUstate(i.c, blob.as_ptr(), size, &mut restored)), "deserialize");
    i.assert_ok(ffi!(fmu, fmi2SetFMUstate(i.c, restored)), "set state");
    let again = run(100);
    assert_eq!(first.0.map(f64::to_bits), again.0.map(f64::to_bits));
    assert_eq!(first.1.to_bits(), again.1.to_bits());
    assert_eq!(first.2.to_bits(), again.2.to_bits());
    // Restored into a new Model Exchange instance of the defaults, it continues the same.
    let other = model_exchange(&fmu, &[], 1);
    let mut moved: fmi2FMUstate = ptr::null_mut();
    other.assert_ok(ffi!(fmu, fmi2DeSerializeFMUstate(other.c, blob.as_ptr(), size, &mut moved)), "deserialize");
    other.assert_ok(ffi!(fmu, fmi2SetFMUstate(other.c, moved)), "set state in another instance");
    other.assert_ok(ffi!(fmu, fmi2FreeFMUstate(other.c, &mut moved)), "free");
    let elsewhere = euler(&other, 100);
    assert_eq!(first.0.map(f64::to_bits), elsewhere.0.map(f64::to_bits), "{variant:?}: in another instance");
    assert_eq!((first.1.to_bits(), first.2.to_bits()), (elsewhere.1.to_bits(), elsewhere.2.to_bits()));
    for mut s in [saved, restored] {
        i.assert_ok(ffi!(fmu, fmi2FreeFMUstate(i.c, &mut s)), "free");
    }
    // A Co-Simulation instance refuses a Model Exchange state.
    let cs = started(&fmu, fmi2Type_fmi2CoSimulation, &[], 2);
    let mut foreign: fmi2FMUstate = ptr::null_mut();
    cs.assert_ok(ffi!(fmu, fmi2DeSerializeFMUstate(cs.c, blob.as_ptr(), size, &mut foreign)), "deserialize");
    let status = ffi!(fmu, fmi2SetFMUstate(cs.c, foreign));
    cs.assert_error(status, &["Fmi2ModelExchange", "Fmi2CoSimulation"]);
    let keeper = fmu.instance("keeper");
    assert_eq!(ffi!(fmu, fmi2FreeFMUstate(keeper.c, &mut foreign)), OK);
}

/// The continuous states change at an event only where steer-by-wire's clutch opened at it:
/// a clutch toggled in Initialization Mode, after a reset from a steer-by-wire run, into a
/// mechanical instance, is no change at its first event (the fuzzer found the flag kept).
#[test]
fn only_a_clutch_opening_at_an_event_changes_the_continuous_states() {
    let fmu = Fmu::load();
    let new_discrete_states = |i: &Instance| {
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: 1,
            terminateSimulation: 1,
            nominalsOfContinuousStatesChanged: 1,
            valuesOfContinuousStatesChanged: 1,
            nextEventTimeDefined: 1,
            nextEventTime: 0.0,
        };
        i.assert_ok(ffi!(fmu, fmi2NewDiscreteStates(i.c, &mut info)), "fmi2NewDiscreteStates");
        info.valuesOfContinuousStatesChanged != 0
    };
    let clutch = |i: &Instance, closed: i32| i.assert_ok(ffi!(fmu, fmi2SetInteger(i.c, &fmu.vr("sbw.clutch"), 1, &closed)), "sbw.clutch");
    let mut i = started_as(&fmu, fmi2Type_fmi2ModelExchange, Variant::ByWire, &[], 2);
    // Steer-by-wire: closing moves no state; turned clutched, opening re-bases the law and
    // starts the loop where the rack is.
    clutch(&i, 1);
    assert!(!new_discrete_states(&i), "closing changes no continuous state");
    i.assert_ok(ffi!(fmu, fmi2EnterContinuousTimeMode(i.c)), "fmi2EnterContinuousTimeMode");
    i.assert_ok(i.set("driver.steeringWheelTorque", 3.0), "torque");
    euler(&i, 200);
    i.assert_ok(ffi!(fmu, fmi2EnterEventMode(i.c)), "fmi2EnterEventMode");
    clutch(&i, 0);
    assert!(new_discrete_states(&i), "opening starts the rack loop where the rack is");
    assert!(!new_discrete_states(&i), "reported once");
    // Reset, the clutch toggled while initialising, then the mechanical system.
    let status = i.reset();
    i.assert_ok(status, "fmi2Reset");
    i.assert_ok(i.setup(0.0), "setup");
    i.assert_ok(i.enter(), "enter");
    i.assert_ok(i.set_int("steering.architecture", 1), "steer-by-wire for now");
    clutch(&i, 1);
    clutch(&i, 0);
    i.assert_ok(i.set_int("steering.architecture", 0), "the mechanical system after all");
    i.assert_ok(i.exit(), "exit");
    assert!(!new_discrete_states(&i), "a mechanical instance's states never change at an event");
    // Nor when the host's states hold entries the mechanical system does not use (the rack
    // motor's): the clutch, ignored there, leaves them as they were set.
    i.assert_ok(ffi!(fmu, fmi2EnterContinuousTimeMode(i.c)), "fmi2EnterContinuousTimeMode");
    let mut x = states(&i);
    x[10] = 0.5;
    i.assert_ok(set_states(&i, &x), "a rack motor angle of the host's");
    i.assert_ok(ffi!(fmu, fmi2EnterEventMode(i.c)), "fmi2EnterEventMode");
    clutch(&i, 1);
    assert!(!new_discrete_states(&i), "the ignored clutch changes no state");
    assert_eq!(states(&i).map(f64::to_bits), x.map(f64::to_bits));
}
