//! The FMI 3.0 Co-Simulation call-state machine (FMI 3.0.2 sections 2.3 and 4.2), checked
//! through the built binary the way tests/state_table.rs checks FMI 2.0's: every function
//! called in every state the FMU can reach (Instantiated, Initialization Mode, Step Mode,
//! Terminated, and Terminated entered through an error, since FMI 3.0 has no error
//! state). A call the standard does not allow must return fmi3Error with a message naming
//! the function and the state; an allowed call must not be refused for its state.
//!
//! The expected table is written out from the standard in tests/common3/table.rs (shared
//! with the FMI 3.0 fuzzer), apart from the FMU's own in src/adapter/state_machine.rs.
//! Event Mode, Configuration and Reconfiguration Mode,
//! Intermediate Update Mode are never reached (no eventModeUsed, no structural
//! parameters, no intermediate update).

#![cfg(all(target_os = "linux", any(target_arch = "x86_64", target_arch = "aarch64")))]

mod common;
mod common3;

use std::ptr;

use common::H;
use common3::table::{allowed3, Allow, State3};
use common3::*;
use fmi_sys::fmi3::*;

#[derive(Debug, Clone, Copy, PartialEq)]
enum State {
    Instantiated,
    InitializationMode,
    StepMode,
    Terminated,
    /// Terminated, entered because a call returned fmi3Error.
    TerminatedByError,
}

const STATES: [State; 5] = [State::Instantiated, State::InitializationMode, State::StepMode, State::Terminated, State::TerminatedByError];

/// The name the FMU's messages give the state.
fn state_name(state: State) -> &'static str {
    match state {
        State::Instantiated => "Instantiated",
        State::InitializationMode => "InitializationMode",
        State::StepMode => "StepComplete",
        State::Terminated | State::TerminatedByError => "Terminated",
    }
}

/// The functions walked through every state; which states allow them is the shared table
/// of the standard (tests/common3/table.rs, Co-Simulation columns).
const FUNCTIONS: &[&str] = &[
    "fmi3SetDebugLogging",
    "fmi3Reset",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3Terminate",
    "fmi3GetFloat64",
    "fmi3GetInt32",
    "fmi3GetBoolean",
    "fmi3GetBinary",
    "fmi3SetFloat64",
    "fmi3SetInt32",
    "fmi3SetString",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3EnterEventMode",
    "fmi3EnterStepMode",
    "fmi3UpdateDiscreteStates",
    "fmi3EvaluateDiscreteStates",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3SetTime",
    "fmi3GetContinuousStates",
    "fmi3GetNumberOfContinuousStates",
    "fmi3CompletedIntegratorStep",
    "fmi3ActivateModelPartition",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetClock",
    "fmi3GetIntervalDecimal",
];

/// The standard's answer for `function` in `state` (Terminated after an error is Terminated).
fn allowed(function: &str, state: State) -> Allow {
    let state = match state {
        State::Instantiated => State3::Instantiated,
        State::InitializationMode => State3::InitializationMode,
        State::StepMode => State3::StepMode,
        State::Terminated | State::TerminatedByError => State3::Terminated,
    };
    allowed3(function, false, state)
}

/// What an allowed call returns; None where it depends on a module not written here
/// (directional derivatives come from adapter::continuous).
fn expected_when_allowed(function: &str) -> Option<fmi3Status> {
    match function {
        "fmi3GetDirectionalDerivative" => None,
        // Refused for what the FMU does not have, not for the state.
        "fmi3GetAdjointDerivative" | "fmi3GetOutputDerivatives" | "fmi3EnterEventMode" | "fmi3EnterConfigurationMode"
        | "fmi3GetClock" | "fmi3GetIntervalDecimal" => Some(ERROR3),
        _ => Some(OK3),
    }
}

fn in_state<'a>(fmu: &'a Fmu3, state: State) -> Instance3<'a> {
    let mut i = fmu.instance("table3");
    match state {
        State::Instantiated => {}
        State::InitializationMode => i.assert_ok(i.enter(0.0), "enter"),
        State::StepMode => i.initialise(&[]),
        State::Terminated => {
            i.initialise(&[]);
            i.step(H);
            i.assert_ok(ffi3!(fmu, fmi3Terminate(i.c)), "terminate");
        }
        State::TerminatedByError => {
            let (status, _) = i.do_step(0.0, H);
            assert_eq!(status, ERROR3);
        }
    }
    i.messages();
    i
}

fn call(fmu: &Fmu3, donor: &Instance3, i: &Instance3, function: &str) -> fmi3Status {
    let c = i.c;
    let (wheel, mode, angle) = (fmu.vr("wheel.angleLeft"), fmu.vr("driver.mode"), fmu.vr("driver.steeringWheelAngle"));
    let (mut real, mut integer, mut boolean, mut size) = (0.0, 0i32, false, 0usize);
    let mut donor_state: fmi3FMUState = ptr::null_mut();
    assert_eq!(ffi3!(fmu, fmi3GetFMUState(donor.c, &mut donor_state)), OK3);
    assert_eq!(ffi3!(fmu, fmi3SerializedFMUStateSize(donor.c, donor_state, &mut size)), OK3);
    let mut blob = vec![0u8; size];
    assert_eq!(ffi3!(fmu, fmi3SerializeFMUState(donor.c, donor_state, blob.as_mut_ptr(), size)), OK3);
    let (mut f1, mut f2, mut f3, mut f4, mut f5) = (true, true, true, true, true);
    let result = match function {
        "fmi3SetDebugLogging" => ffi3!(fmu, fmi3SetDebugLogging(c, true, 0, ptr::null())),
        "fmi3Reset" => ffi3!(fmu, fmi3Reset(c)),
        "fmi3GetFMUState" => {
            let mut s: fmi3FMUState = ptr::null_mut();
            let status = ffi3!(fmu, fmi3GetFMUState(c, &mut s));
            if status == OK3 {
                assert_eq!(ffi3!(fmu, fmi3FreeFMUState(donor.c, &mut s)), OK3);
            }
            status
        }
        "fmi3SetFMUState" => ffi3!(fmu, fmi3SetFMUState(c, donor_state)),
        "fmi3FreeFMUState" => {
            let mut s: fmi3FMUState = ptr::null_mut();
            assert_eq!(ffi3!(fmu, fmi3GetFMUState(donor.c, &mut s)), OK3);
            let status = ffi3!(fmu, fmi3FreeFMUState(c, &mut s));
            if status != OK3 {
                assert_eq!(ffi3!(fmu, fmi3FreeFMUState(donor.c, &mut s)), OK3);
            }
            status
        }
        "fmi3SerializedFMUStateSize" => ffi3!(fmu, fmi3SerializedFMUStateSize(c, donor_state, &mut size)),
        "fmi3SerializeFMUState" => ffi3!(fmu, fmi3SerializeFMUState(c, donor_state, blob.as_mut_ptr(), blob.len())),
        "fmi3DeserializeFMUState" => {
            let mut s: fmi3FMUState = ptr::null_mut();
            let status = ffi3!(fmu, fmi3DeserializeFMUState(c, blob.as_ptr(), blob.len(), &mut s));
            if status == OK3 {
                assert_eq!(ffi3!(fmu, fmi3FreeFMUState(donor.c, &mut s)), OK3);
            }
            status
        }
        "fmi3EnterInitializationMode" => i.enter(0.0),
        "fmi3ExitInitializationMode" => i.exit(),
        "fmi3Terminate" => ffi3!(fmu, fmi3Terminate(c)),
        "fmi3GetFloat64" => ffi3!(fmu, fmi3GetFloat64(c, &wheel, 1, &mut real, 1)),
        "fmi3GetInt32" => ffi3!(fmu, fmi3GetInt32(c, &mode, 1, &mut integer, 1)),
        "fmi3GetBoolean" => ffi3!(fmu, fmi3GetBoolean(c, ptr::null(), 0, &mut boolean, 0)),
        "fmi3GetBinary" => ffi3!(fmu, fmi3GetBinary(c, ptr::null(), 0, ptr::null_mut(), ptr::null_mut(), 0)),
        "fmi3SetFloat64" => ffi3!(fmu, fmi3SetFloat64(c, &angle, 1, &0.1, 1)),
        "fmi3SetInt32" => ffi3!(fmu, fmi3SetInt32(c, &mode, 1, &1, 1)),
        "fmi3SetString" => ffi3!(fmu, fmi3SetString(c, ptr::null(), 0, ptr::null(), 0)),
        "fmi3GetDirectionalDerivative" => {
            ffi3!(fmu, fmi3GetDirectionalDerivative(c, &wheel, 1, &angle, 1, &1.0, 1, &mut real, 1))
        }
        "fmi3GetAdjointDerivative" => ffi3!(fmu, fmi3GetAdjointDerivative(c, &wheel, 1, &angle, 1, &1.0, 1, &mut real, 1)),
        "fmi3GetOutputDerivatives" => ffi3!(fmu, fmi3GetOutputDerivatives(c, &wheel, 1, &1, &mut real, 1)),
        "fmi3DoStep" => {
            let (mut a, mut b, mut e, mut t) = (true, true, true, 0.0);
            ffi3!(fmu, fmi3DoStep(c, i.time, H, true, &mut a, &mut b, &mut e, &mut t))
        }
        "fmi3EnterEventMode" => ffi3!(fmu, fmi3EnterEventMode(c)),
        "fmi3EnterStepMode" => ffi3!(fmu, fmi3EnterStepMode(c)),
        "fmi3UpdateDiscreteStates" => {
            ffi3!(fmu, fmi3UpdateDiscreteStates(c, &mut f1, &mut f2, &mut f3, &mut f4, &mut f5, &mut real))
        }
        "fmi3EvaluateDiscreteStates" => ffi3!(fmu, fmi3EvaluateDiscreteStates(c)),
        "fmi3EnterConfigurationMode" => ffi3!(fmu, fmi3EnterConfigurationMode(c)),
        "fmi3ExitConfigurationMode" => ffi3!(fmu, fmi3ExitConfigurationMode(c)),
        "fmi3SetTime" => ffi3!(fmu, fmi3SetTime(c, 0.0)),
        "fmi3GetContinuousStates" => {
            let mut x = [0.0; 7];
            ffi3!(fmu, fmi3GetContinuousStates(c, x.as_mut_ptr(), 7))
        }
        "fmi3GetNumberOfContinuousStates" => ffi3!(fmu, fmi3GetNumberOfContinuousStates(c, &mut size)),
        "fmi3CompletedIntegratorStep" => ffi3!(fmu, fmi3CompletedIntegratorStep(c, true, &mut f1, &mut f2)),
        "fmi3ActivateModelPartition" => ffi3!(fmu, fmi3ActivateModelPartition(c, 0, 0.0)),
        "fmi3GetNumberOfVariableDependencies" => ffi3!(fmu, fmi3GetNumberOfVariableDependencies(c, wheel, &mut size)),
        "fmi3GetClock" => ffi3!(fmu, fmi3GetClock(c, &wheel, 1, &mut boolean)),
        "fmi3GetIntervalDecimal" => {
            let mut q: fmi3IntervalQualifier = 0;
            ffi3!(fmu, fmi3GetIntervalDecimal(c, &wheel, 1, &mut real, &mut q))
        }
        other => panic!("no call for {other}"),
    };
    assert_eq!(ffi3!(fmu, fmi3FreeFMUState(donor.c, &mut donor_state)), OK3);
    result
}

#[test]
fn every_function_in_every_reachable_state_follows_the_fmi3_table() {
    let fmu = Fmu3::load();
    let donor = fmu.initialised("donor", &[]);
    let mut checked = 0;
    for function in FUNCTIONS {
        for state in &STATES {
            let i = in_state(&fmu, *state);
            let status = call(&fmu, &donor, &i, function);
            let messages = i.refusals();
            let refused_for_state = messages.iter().any(|m| m.text.contains("not allowed in state"));
            let allowed = allowed(function, *state);
            if allowed == Allow::Yes {
                assert!(!refused_for_state, "{function} must be allowed in {state:?}: {messages:#?}");
                if let Some(expected) = expected_when_allowed(function) {
                    assert_eq!(status, expected, "{function} in {state:?}: {messages:#?}");
                }
            } else if allowed == Allow::No {
                assert_eq!(status, ERROR3, "{function} must be refused in {state:?}");
                let needle = format!("not allowed in state {}", state_name(*state));
                assert!(
                    messages.iter().any(|m| m.status == ERROR3 && m.text.contains(function) && m.text.contains(&needle)),
                    "{function} in {state:?}: the refusal must name the function and the state: {messages:#?}"
                );
            }
            checked += 1;
        }
    }
    assert_eq!(checked, FUNCTIONS.len() * STATES.len());
}

/// An error leaves the instance Terminated (FMI 3.0 has no error state): only the
/// functions of Terminated work, and Reset leads back to Instantiated.
#[test]
fn an_error_leads_to_terminated_and_reset_out_of_it() {
    let fmu = Fmu3::load();
    let mut i = fmu.initialised("error", &[]);
    i.step(H);
    let status = ffi3!(fmu, fmi3ExitInitializationMode(i.c));
    i.assert_status(status, ERROR3, &["not allowed in state StepComplete"]);
    let (status, _) = i.do_step(i.time, H);
    i.assert_status(status, ERROR3, &["fmi3DoStep", "not allowed in state Terminated"]);
    assert!(i.get("wheel.angleLeft").is_finite());
    i.assert_ok(ffi3!(fmu, fmi3Reset(i.c)), "reset");
    i.initialise(&[]);
    i.step(H);
}
