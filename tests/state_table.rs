//! The FMI 2.0 call-state tables, Co-Simulation (standard section 4.2.4) and Model Exchange
//! (section 3.2.3), checked through the built .so: every function called in every state the
//! FMU can reach (Co-Simulation: instantiated, initialisation mode, step complete, step
//! failed, terminated, error; Model Exchange: instantiated, initialisation mode, event
//! mode, continuous-time mode, terminated, error). A call the standard does not allow must
//! return fmi2Error with a message naming the function and the state; an allowed call must
//! not be refused for its state.
//!
//! The expected tables (tests/common) are written out from the standard, independently of
//! the FMU's own in src/adapter/state_machine.rs. Step in progress, step canceled and
//! fatal are never reached: the FMU does not run asynchronously and never returns
//! fmi2Fatal.

#![cfg(all(target_os = "linux", any(target_arch = "x86_64", target_arch = "aarch64")))]

mod common;

use std::ptr;

use common::*;
use fmi_sys::fmi2::*;

/// A fresh Model Exchange instance brought into `state`.
fn in_me_state<'a>(fmu: &'a Fmu, state: State) -> Instance<'a> {
    let mut i = fmu.instance_of("table", fmi2Type_fmi2ModelExchange);
    match state {
        State::Instantiated => {}
        State::InitializationMode => {
            i.assert_ok(i.setup(0.0), "setup");
            i.assert_ok(i.enter(), "enter");
        }
        State::EventMode => i.initialise(&[]),
        State::ContinuousTimeMode => {
            i.initialise(&[]);
            assert_eq!(ffi!(fmu, fmi2EnterContinuousTimeMode(i.c)), OK);
        }
        State::Terminated => {
            i.initialise(&[]);
            assert_eq!(ffi!(fmu, fmi2Terminate(i.c)), OK);
        }
        State::Error => assert_eq!(ffi!(fmu, fmi2DoStep(i.c, 0.0, H, 1)), ERROR),
        other => panic!("{other:?} is no Model Exchange state"),
    }
    i.messages();
    i
}

/// A fresh Co-Simulation instance brought into `state`.
fn in_state<'a>(fmu: &'a Fmu, state: State) -> Instance<'a> {
    let mut i = fmu.instance("table");
    match state {
        State::Instantiated => {}
        State::InitializationMode => {
            i.assert_ok(i.setup(0.0), "setup");
            i.assert_ok(i.enter(), "enter");
        }
        State::StepComplete => i.initialise(&[]),
        State::StepFailed => {
            // A driver torque no steering system survives: the rack passes the linkage's
            // toggle within one step, the state would turn non-finite, the step is discarded.
            i.initialise(&[]);
            let mode = fmu.vr("driver.mode");
            assert_eq!(ffi!(fmu, fmi2SetInteger(i.c, &mode, 1, &2)), OK);
            assert_eq!(i.set("driver.steeringWheelTorque", 1e9), OK);
            assert_eq!(i.do_step(0.0, H), fmi2Status_fmi2Discard, "{:?}", i.messages());
        }
        State::Terminated => {
            i.initialise(&[]);
            i.step(H);
            assert_eq!(ffi!(fmu, fmi2Terminate(i.c)), OK);
        }
        State::Error => {
            // Any refused call puts the instance into the error state.
            assert_eq!(ffi!(fmu, fmi2DoStep(i.c, 0.0, H, 1)), ERROR);
        }
        other => panic!("{other:?} is no Co-Simulation state"),
    }
    i.messages();
    i
}

/// Calls `function` on `i` with arguments that are valid for it; returns the status.
fn call(fmu: &Fmu, donor: &Instance, i: &Instance, function: &str) -> fmi2Status {
    let c = i.c;
    let (wheel, mode, angle) = (fmu.vr("wheel.angleLeft"), fmu.vr("driver.mode"), fmu.vr("driver.steeringWheelAngle"));
    let mut real = 0.0;
    let mut integer: fmi2Integer = 0;
    let mut boolean: fmi2Boolean = 0;
    let mut string: fmi2String = ptr::null();
    let mut status: fmi2Status = OK;
    // A saved state of another instance, for the calls that take one.
    let mut donor_state: fmi2FMUstate = ptr::null_mut();
    assert_eq!(ffi!(fmu, fmi2GetFMUstate(donor.c, &mut donor_state)), OK);
    let mut size = 0usize;
    assert_eq!(ffi!(fmu, fmi2SerializedFMUstateSize(donor.c, donor_state, &mut size)), OK);
    let mut blob = vec![0 as fmi2Byte; size];
    assert_eq!(ffi!(fmu, fmi2SerializeFMUstate(donor.c, donor_state, blob.as_mut_ptr(), size)), OK);
    let result = match function {
        "fmi2SetDebugLogging" => ffi!(fmu, fmi2SetDebugLogging(c, 1, 0, ptr::null())),
        "fmi2SetupExperiment" => ffi!(fmu, fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)),
        "fmi2EnterInitializationMode" => ffi!(fmu, fmi2EnterInitializationMode(c)),
        "fmi2ExitInitializationMode" => ffi!(fmu, fmi2ExitInitializationMode(c)),
        "fmi2Terminate" => ffi!(fmu, fmi2Terminate(c)),
        "fmi2Reset" => ffi!(fmu, fmi2Reset(c)),
        "fmi2GetReal" => ffi!(fmu, fmi2GetReal(c, &wheel, 1, &mut real)),
        "fmi2GetInteger" => ffi!(fmu, fmi2GetInteger(c, &mode, 1, &mut integer)),
        "fmi2GetBoolean" => ffi!(fmu, fmi2GetBoolean(c, ptr::null(), 0, &mut boolean)),
        "fmi2GetString" => ffi!(fmu, fmi2GetString(c, ptr::null(), 0, &mut string)),
        "fmi2SetReal" => ffi!(fmu, fmi2SetReal(c, &angle, 1, &0.1)),
        "fmi2SetInteger" => ffi!(fmu, fmi2SetInteger(c, &mode, 1, &1)),
        "fmi2SetBoolean" => ffi!(fmu, fmi2SetBoolean(c, ptr::null(), 0, &0)),
        "fmi2SetString" => ffi!(fmu, fmi2SetString(c, ptr::null(), 0, ptr::null())),
        "fmi2GetFMUstate" => {
            let mut s: fmi2FMUstate = ptr::null_mut();
            let status = ffi!(fmu, fmi2GetFMUstate(c, &mut s));
            if status == OK {
                assert_eq!(ffi!(fmu, fmi2FreeFMUstate(c, &mut s)), OK);
            }
            status
        }
        "fmi2SetFMUstate" => ffi!(fmu, fmi2SetFMUstate(c, donor_state)),
        "fmi2FreeFMUstate" => {
            let mut s: fmi2FMUstate = ptr::null_mut();
            assert_eq!(ffi!(fmu, fmi2GetFMUstate(donor.c, &mut s)), OK);
            let status = ffi!(fmu, fmi2FreeFMUstate(c, &mut s));
            if status != OK {
                assert_eq!(ffi!(fmu, fmi2FreeFMUstate(donor.c, &mut s)), OK);
            }
            status
        }
        "fmi2SerializedFMUstateSize" => ffi!(fmu, fmi2SerializedFMUstateSize(c, donor_state, &mut size)),
        "fmi2SerializeFMUstate" => ffi!(fmu, fmi2SerializeFMUstate(c, donor_state, blob.as_mut_ptr(), blob.len())),
        "fmi2DeSerializeFMUstate" => {
            let mut s: fmi2FMUstate = ptr::null_mut();
            let status = ffi!(fmu, fmi2DeSerializeFMUstate(c, blob.as_ptr(), blob.len(), &mut s));
            if status == OK {
                assert_eq!(ffi!(fmu, fmi2FreeFMUstate(donor.c, &mut s)), OK);
            }
            status
        }
        "fmi2GetDirectionalDerivative" => {
            ffi!(fmu, fmi2GetDirectionalDerivative(c, &wheel, 1, &angle, 1, &1.0, &mut real))
        }
        "fmi2SetRealInputDerivatives" => ffi!(fmu, fmi2SetRealInputDerivatives(c, &angle, 1, &1, &0.5)),
        "fmi2GetRealOutputDerivatives" => ffi!(fmu, fmi2GetRealOutputDerivatives(c, &wheel, 1, &1, &mut real)),
        "fmi2DoStep" => ffi!(fmu, fmi2DoStep(c, i.time, H, 1)),
        "fmi2CancelStep" => ffi!(fmu, fmi2CancelStep(c)),
        "fmi2GetStatus" => ffi!(fmu, fmi2GetStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut status)),
        "fmi2GetRealStatus" => ffi!(fmu, fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut real)),
        "fmi2GetIntegerStatus" => ffi!(fmu, fmi2GetIntegerStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut integer)),
        "fmi2GetBooleanStatus" => ffi!(fmu, fmi2GetBooleanStatus(c, fmi2StatusKind_fmi2Terminated, &mut boolean)),
        "fmi2GetStringStatus" => ffi!(fmu, fmi2GetStringStatus(c, fmi2StatusKind_fmi2PendingStatus, &mut string)),
        "fmi2EnterEventMode" => ffi!(fmu, fmi2EnterEventMode(c)),
        "fmi2NewDiscreteStates" => {
            let mut info = fmi2EventInfo {
                newDiscreteStatesNeeded: 1,
                terminateSimulation: 1,
                nominalsOfContinuousStatesChanged: 1,
                valuesOfContinuousStatesChanged: 1,
                nextEventTimeDefined: 1,
                nextEventTime: 0.0,
            };
            let status = ffi!(fmu, fmi2NewDiscreteStates(c, &mut info));
            if status == OK {
                assert_eq!((info.newDiscreteStatesNeeded, info.terminateSimulation, info.nextEventTimeDefined), (0, 0, 0));
            }
            status
        }
        "fmi2EnterContinuousTimeMode" => ffi!(fmu, fmi2EnterContinuousTimeMode(c)),
        "fmi2CompletedIntegratorStep" => {
            let (mut enter, mut terminate) = (1, 1);
            ffi!(fmu, fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate))
        }
        "fmi2SetTime" => ffi!(fmu, fmi2SetTime(c, 0.0)),
        "fmi2SetContinuousStates" => {
            let x = [0.0; 7];
            ffi!(fmu, fmi2SetContinuousStates(c, x.as_ptr(), 7))
        }
        "fmi2GetDerivatives" => {
            let mut dx = [0.0; 7];
            ffi!(fmu, fmi2GetDerivatives(c, dx.as_mut_ptr(), 7))
        }
        "fmi2GetEventIndicators" => ffi!(fmu, fmi2GetEventIndicators(c, ptr::null_mut(), 0)),
        "fmi2GetContinuousStates" => {
            let mut x = [0.0; 7];
            ffi!(fmu, fmi2GetContinuousStates(c, x.as_mut_ptr(), 7))
        }
        "fmi2GetNominalsOfContinuousStates" => {
            let mut x = [0.0; 7];
            ffi!(fmu, fmi2GetNominalsOfContinuousStates(c, x.as_mut_ptr(), 7))
        }
        other => panic!("no call for {other}"),
    };
    assert_eq!(ffi!(fmu, fmi2FreeFMUstate(donor.c, &mut donor_state)), OK);
    assert!(donor_state.is_null());
    result
}

/// What an allowed call returns: OK, except the capability the FMU does not have (output
/// derivatives, refused for that reason, not for the state) and the status queries a
/// synchronous FMU cannot answer (fmi2Discard, as section 4.2.3 asks).
fn expected_when_allowed(function: &str) -> fmi2Status {
    match function {
        "fmi2GetRealOutputDerivatives" => ERROR,
        "fmi2GetStatus" | "fmi2GetIntegerStatus" | "fmi2GetStringStatus" => fmi2Status_fmi2Discard,
        _ => OK,
    }
}

#[test]
fn every_function_in_every_reachable_state_follows_the_standard_table() {
    let fmu = Fmu::load();
    let donor = fmu.initialised("donor", &[]);
    let mut checked = 0;
    for (function, allowed) in TABLE {
        for (column, state) in STATES.iter().enumerate() {
            let i = in_state(&fmu, *state);
            let status = call(&fmu, &donor, &i, function);
            let messages = i.messages();
            let refused_for_state = messages.iter().any(|m| m.text.contains("not allowed in state"));
            if allowed[column] {
                assert!(!refused_for_state, "{function} must be allowed in {state:?}: {messages:#?}");
                assert_eq!(status, expected_when_allowed(function), "{function} in {state:?}: {messages:#?}");
            } else {
                assert_eq!(status, ERROR, "{function} must be refused in {state:?}");
                let state_name = format!("{state:?}");
                assert!(
                    messages.iter().any(|m| m.status == ERROR
                        && m.text.contains(function)
                        && m.text.contains(&format!("not allowed in state {state_name}"))),
                    "{function} in {state:?}: the refusal must name the function and the state: {messages:#?}"
                );
            }
            checked += 1;
        }
    }
    assert_eq!(checked, TABLE.len() * STATES.len());
}

#[test]
fn every_function_in_every_reachable_model_exchange_state_follows_the_standard_table() {
    let fmu = Fmu::load();
    let donor = fmu.instance_of("donor", fmi2Type_fmi2ModelExchange);
    let mut donor = donor;
    donor.initialise(&[]);
    let functions: Vec<&str> = TABLE.iter().map(|(f, _)| *f).chain(ME_FUNCTIONS).collect();
    for function in functions {
        for state in ME_STATES {
            let i = in_me_state(&fmu, state);
            let status = call(&fmu, &donor, &i, function);
            let messages = i.messages();
            let refused_for_state = messages.iter().any(|m| m.text.contains("not allowed in state"));
            if function == "fmi2SetInteger" && state == State::ContinuousTimeMode {
                // Allowed, but only for continuous-time inputs, and an Integer never is one:
                // the discrete driver.mode waits for event mode.
                assert!(!refused_for_state, "{messages:#?}");
                assert!(status == ERROR && messages.iter().any(|m| m.text.contains("driver.mode cannot be set in state ContinuousTimeMode")), "{messages:#?}");
            } else if allowed_me(function, state) {
                assert!(!refused_for_state, "{function} must be allowed in {state:?}: {messages:#?}");
                assert_eq!(status, OK, "{function} in {state:?}: {messages:#?}");
            } else {
                assert_eq!(status, ERROR, "{function} must be refused in {state:?}");
                assert!(
                    messages.iter().any(|m| m.status == ERROR
                        && m.text.contains(function)
                        && m.text.contains(&format!("not allowed in state {state:?}"))),
                    "{function} in {state:?}: the refusal must name the function and the state: {messages:#?}"
                );
            }
        }
    }
}

#[test]
fn reset_returns_to_instantiated_with_start_values() {
    let fmu = Fmu::load();
    let mut i = fmu.initialised("reset", &[("gear.stiffness", 300.0), ("driver.steeringWheelAngle", 0.4)]);
    for _ in 0..100 {
        i.step(H);
    }
    assert_eq!(i.reset(), OK);
    // Instantiated again: stepping is refused, setup and initialisation work as after
    // fmi2Instantiate, and every variable is back at its start value.
    assert_eq!(ffi!(fmu, fmi2DoStep(i.c, 0.0, H, 1)), ERROR);
    assert_eq!(i.reset(), OK);
    i.initialise(&[]);
    assert_eq!(i.get("gear.stiffness"), 115.0);
    assert_eq!(i.get("driver.steeringWheelAngle"), 0.0);
    assert_eq!(i.get("steeringWheel.angle"), 0.0);
    let fresh = fmu.initialised("fresh", &[]);
    for name in &fmu.reals {
        let (a, b) = (i.get(name), fresh.get(name));
        assert!(a == b || (a.is_nan() && b.is_nan()), "{name}: {a} after reset, {b} fresh");
    }
}

#[test]
fn the_instance_stays_usable_after_a_discard_through_a_saved_state() {
    let fmu = Fmu::load();
    let mut i = fmu.initialised("discard", &[]);
    for _ in 0..10 {
        i.step(H);
    }
    let mut good: fmi2FMUstate = ptr::null_mut();
    assert_eq!(ffi!(fmu, fmi2GetFMUstate(i.c, &mut good)), OK);
    let before = i.get("rack.position");
    let mode = fmu.vr("driver.mode");
    assert_eq!(ffi!(fmu, fmi2SetInteger(i.c, &mode, 1, &2)), OK);
    assert_eq!(i.set("driver.steeringWheelTorque", 1e9), OK);
    let t = i.time;
    assert_eq!(i.do_step(t, H), fmi2Status_fmi2Discard);
    let messages = i.messages();
    assert!(messages.iter().any(|m| m.status == fmi2Status_fmi2Discard && m.text.contains("discarded") && m.text.contains("driver.steeringWheelTorque = 1000000000 N.m")), "{messages:#?}");
    // The last good state is kept, the slave says it cannot go on, and its time stands.
    assert_eq!(i.get("rack.position"), before);
    let (mut terminated, mut last) = (0, 0.0);
    assert_eq!(ffi!(fmu, fmi2GetBooleanStatus(i.c, fmi2StatusKind_fmi2Terminated, &mut terminated)), OK);
    assert_eq!(ffi!(fmu, fmi2GetRealStatus(i.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut last)), OK);
    assert_eq!((terminated, last), (1, t));
    // Restoring the saved state brings the instance back to step complete.
    assert_eq!(ffi!(fmu, fmi2SetFMUstate(i.c, good)), OK);
    i.step(H);
    assert!(i.get("wheel.angleLeft").is_finite());
    assert_eq!(ffi!(fmu, fmi2FreeFMUstate(i.c, &mut good)), OK);
}
