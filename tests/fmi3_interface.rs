//! The FMI 3.0 C interface of the built binary, Co-Simulation against FMI 2.0 of the same
//! library bit for bit, and the refusals: discarded values, wrong states, wrong tokens,
//! mismatched nValues, null pointers, what the FMU does not provide. Saved states round
//! trip through serialization. The Model Exchange calls that do not need the continuous
//! adapter (counts, event indicators, discrete-state update) are checked too.

#![cfg(all(target_os = "linux", any(target_arch = "x86_64", target_arch = "aarch64")))]

mod common;

use std::ptr;

use common::{Log, Variant, H};
use common::fmi3::*;
use fmi_sys::fmi2::*;
use fmi_sys::fmi3::*;

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// Every output through fmi2GetReal.
fn outputs2(i: &common::Instance) -> Vec<f64> {
    let fmu = i.fmu;
    let vrs: Vec<u32> = fmu.outputs.iter().map(|n| fmu.vr(n)).collect();
    let mut values = vec![f64::NAN; vrs.len()];
    assert_eq!(ffi!(fmu, fmi2GetReal(i.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())), fmi2Status_fmi2OK);
    values
}

#[test]
fn version_is_3_0() {
    let fmu = Fmu3::load();
    let version = ffi3!(fmu, fmi3GetVersion());
    // SAFETY: the FMU returns a static NUL-terminated string.
    let version = unsafe { common::text(version) };
    assert_eq!(version, "3.0");
}

/// The same 1000 steps of 1 ms with an angle ramp through fmi2 and fmi3: every output at
/// every communication point is the same double; with the defaults, with every feature on
/// (the featured instance, its boost map set by fmi2SetString and fmi3SetString) and in
/// steer-by-wire (the column cut, and the clutch closed mid-run).
#[test]
fn co_simulation_matches_fmi2_bit_for_bit() {
    for variant in Variant::ALL {
        co_simulation_matches_fmi2_bit_for_bit_as(variant);
    }
}

fn co_simulation_matches_fmi2_bit_for_bit_as(variant: Variant) {
    let fmu = Fmu3::load();
    let moments = [("kingpin.momentLeft", -20.0), ("kingpin.momentRight", -20.0)];
    let mut two = fmu.fmu2.instance("fmi2");
    two.initialise_as(variant, &moments);
    let mut three = fmu.instance("fmi3");
    three.initialise_as(variant, &moments);
    assert_eq!(bits(&outputs2(&two)), bits(&three.outputs()), "after initialisation");
    let angle = fmu.vr("driver.steeringWheelAngle");
    for k in 0..1000 {
        let value = 0.785 * k as f64 / 1000.0;
        assert_eq!(two.set_vr(angle, value), fmi2Status_fmi2OK);
        three.assert_ok(three.set_vr(angle, value), "fmi3SetFloat64");
        two.step(H);
        // The same communication points as the FMI 2.0 host (a running sum of the steps).
        three.close_the_clutch_when_due();
        let (status, (event, terminate, early, last)) = three.do_step(three.time, H);
        three.assert_ok(status, "fmi3DoStep");
        assert_eq!((event, terminate, early), (false, false, false));
        assert_eq!(last.to_bits(), two.time.to_bits(), "lastSuccessfulTime is the end of the step");
        assert_eq!(bits(&outputs2(&two)), bits(&three.outputs()), "{variant:?}, step {k}");
    }
    assert!(three.get("wheel.angleLeft") > 0.01, "the ramp steered left");
    assert_eq!(*three.log.intermediate_updates.lock().unwrap(), 0, "the intermediate-update callback is never called");
    // Integer variables read the same through both.
    let (mode, mut m2, mut m3) = (fmu.vr("driver.mode"), 0, 0);
    assert_eq!(ffi!(fmu.fmu2, fmi2GetInteger(two.c, &mode, 1, &mut m2)), fmi2Status_fmi2OK);
    assert_eq!(ffi3!(fmu, fmi3GetInt32(three.c, &mode, 1, &mut m3, 1)), OK3);
    assert_eq!((m2, m3), (1, 1));
    if variant.is_featured() {
        assert!(three.get("assist.torque").abs() > 0.5 && three.get("motor.speed") != 0.0, "the assist and its motor work");
    }
    match variant {
        Variant::ByWire => assert!(three.get("rackMotor.torque") != 0.0 && three.get("sbw.roadWheelAngleCommand") > 0.01, "the rack loop steers"),
        Variant::ByWireClutched => assert!(three.get("sbw.clutchOffset") != 0.0 && three.get("assist.torque") != 0.0, "clutched, the column assist works"),
        _ => {}
    }
}

/// A refused value is fmi3Discard, names the variable and changes nothing, alone or in a
/// batch.
#[test]
fn refused_values_discard_and_change_nothing() {
    let fmu = Fmu3::load();
    let mut i = fmu.initialised("discard", &[]);
    i.assert_ok(i.set("driver.steeringWheelAngle", 0.2), "angle");
    i.step(H);
    let before = bits(&i.outputs());
    let angle_before = i.get("driver.steeringWheelAngle");
    i.assert_status(i.set("driver.steeringWheelAngle", f64::NAN), DISCARD3, &["fmi3SetFloat64", "driver.steeringWheelAngle", "NaN"]);
    let batch = [fmu.vr("driver.steeringWheelAngle"), fmu.vr("kingpin.momentLeft")];
    let status = ffi3!(fmu, fmi3SetFloat64(i.c, batch.as_ptr(), 2, [0.5, f64::INFINITY].as_ptr(), 2));
    i.assert_status(status, DISCARD3, &["kingpin.momentLeft", "nothing was changed"]);
    i.assert_status(i.set("gear.stiffness", -1.0), DISCARD3, &["gear.stiffness"]);
    i.assert_status(i.set_int("driver.mode", 3), DISCARD3, &["driver.mode = 3"]);
    assert_eq!(i.get("driver.steeringWheelAngle").to_bits(), angle_before.to_bits());
    assert_eq!(bits(&i.outputs()), before, "nothing was changed");
    // Still in Step Mode: the next step goes on.
    i.step(H);
}

/// A call in the wrong state is fmi3Error naming the function and the state; FMI 3.0 has
/// no error state, so the instance is then Terminated, from which Reset leads out.
#[test]
fn wrong_states_are_errors_naming_the_state() {
    let fmu = Fmu3::load();
    let mut i = fmu.instance("states");
    let (status, _) = i.do_step(0.0, H);
    i.assert_status(status, ERROR3, &["fmi3DoStep", "not allowed in state Instantiated"]);
    // Now Terminated: getters work, Terminate and DoStep do not.
    let (status, _) = i.get_vr(fmu.vr("gear.stiffness"));
    i.assert_ok(status, "fmi3GetFloat64 in Terminated");
    let status = ffi3!(fmu, fmi3Terminate(i.c));
    i.assert_status(status, ERROR3, &["fmi3Terminate", "not allowed in state Terminated"]);
    i.assert_ok(ffi3!(fmu, fmi3Reset(i.c)), "fmi3Reset");
    i.initialise(&[]);
    let status = ffi3!(fmu, fmi3ExitInitializationMode(i.c));
    i.assert_status(status, ERROR3, &["fmi3ExitInitializationMode", "not allowed in state StepComplete", "InitializationMode"]);
    // A fixed parameter after initialisation is an error of the call, not of the value.
    i.assert_ok(ffi3!(fmu, fmi3Reset(i.c)), "fmi3Reset");
    i.initialise(&[]);
    i.assert_status(i.set("cardan.bendAngle1", 0.1), ERROR3, &["cardan.bendAngle1", "fixed parameter"]);
    // Getting is allowed in Instantiated in FMI 3.0 (start values).
    i.assert_ok(ffi3!(fmu, fmi3Reset(i.c)), "fmi3Reset");
    assert_eq!(i.get("gear.stiffness"), 115.0);
    i.initialise(&[]);
    i.step(H);
    i.assert_ok(ffi3!(fmu, fmi3Terminate(i.c)), "fmi3Terminate");
    assert!(i.get("wheel.angleLeft").is_finite(), "final values can be read in Terminated");
}

/// get/serialize/deserialize/set: the continuation from a restored state is the same
/// double at every step as the continuation from the state itself, in the same instance
/// and in another; with the defaults and with every feature on.
#[test]
fn saved_state_round_trip_through_serialization_continues_bit_for_bit() {
    for variant in Variant::ALL {
        saved_state_round_trip_as(variant);
    }
}

/// The round trip for `variant`; the featured instance's state carries its boost map into
/// an instance that never had one set.
fn saved_state_round_trip_as(variant: Variant) {
    let fmu = Fmu3::load();
    let mut i = fmu.instance("saved");
    i.initialise_as(variant, &[]);
    let angle = fmu.vr("driver.steeringWheelAngle");
    let run = |i: &mut Instance3, from: usize, to: usize| -> Vec<Vec<u64>> {
        (from..to)
            .map(|k| {
                i.assert_ok(i.set_vr(angle, 0.3 * (k as f64 * 0.01).sin()), "angle");
                i.step(H);
                bits(&i.outputs())
            })
            .collect()
    };
    run(&mut i, 0, 200);
    let mut state: fmi3FMUState = ptr::null_mut();
    i.assert_ok(ffi3!(fmu, fmi3GetFMUState(i.c, &mut state)), "fmi3GetFMUState");
    let mut size = 0usize;
    i.assert_ok(ffi3!(fmu, fmi3SerializedFMUStateSize(i.c, state, &mut size)), "size");
    let mut blob = vec![0u8; size];
    i.assert_ok(ffi3!(fmu, fmi3SerializeFMUState(i.c, state, blob.as_mut_ptr(), size)), "serialize");
    let status = ffi3!(fmu, fmi3SerializeFMUState(i.c, state, blob.as_mut_ptr(), size - 1));
    i.assert_status(status, ERROR3, &["size"]);
    i.assert_ok(ffi3!(fmu, fmi3Reset(i.c)), "reset after the refused call");
    let mut restored: fmi3FMUState = ptr::null_mut();
    i.assert_ok(ffi3!(fmu, fmi3DeserializeFMUState(i.c, blob.as_ptr(), size, &mut restored)), "deserialize");

    i.assert_ok(ffi3!(fmu, fmi3SetFMUState(i.c, state)), "set the original");
    i.time = 200.0 * H;
    let original = run(&mut i, 200, 500);
    i.assert_ok(ffi3!(fmu, fmi3SetFMUState(i.c, restored)), "set the deserialized");
    i.time = 200.0 * H;
    let again = run(&mut i, 200, 500);
    assert_eq!(original, again, "{variant:?}: continuation from the deserialized state");
    let mut other = fmu.instance("other");
    other.assert_ok(ffi3!(fmu, fmi3SetFMUState(other.c, restored)), "set in another instance");
    other.time = 200.0 * H;
    assert_eq!(run(&mut other, 200, 500), original, "{variant:?}: continuation in another instance");
    // An FMI 2.0 blob's state is an FMI 2.0 instance's: refused by an FMI 3.0 instance.
    let two = fmu.fmu2.initialised("fmi2", &[]);
    let mut s2: fmi2FMUstate = ptr::null_mut();
    assert_eq!(ffi!(fmu.fmu2, fmi2GetFMUstate(two.c, &mut s2)), fmi2Status_fmi2OK);
    let status = ffi3!(fmu, fmi3SetFMUState(other.c, s2));
    other.assert_status(status, ERROR3, &["Fmi2CoSimulation"]);
    assert_eq!(ffi!(fmu.fmu2, fmi2FreeFMUstate(two.c, &mut s2)), fmi2Status_fmi2OK);
    for s in [&mut state, &mut restored] {
        i.assert_ok(ffi3!(fmu, fmi3FreeFMUState(i.c, s)), "free");
        assert!(s.is_null());
    }
}

#[test]
fn instantiation_refusals_are_logged() {
    let fmu = Fmu3::load();
    let token = fmu.token.to_str().unwrap().to_string();
    let log = Log::default();
    let c = fmu.instantiate_cs_raw(&log, "wrong", Some("{00000000-0000-0000-0000-000000000000}"), false, false);
    assert!(c.is_null());
    let messages = log.take();
    assert!(
        messages.iter().any(|m| m.status == ERROR3 && m.text.contains("instantiationToken") && m.text.contains(&token)),
        "{messages:#?}"
    );
    assert!(fmu.instantiate_cs_raw(&log, "null", None, false, false).is_null());
    assert!(log.take().iter().any(|m| m.text.contains("NULL")));
    assert!(fmu.instantiate_cs_raw(&log, " ", Some(&token), false, false).is_null());
    assert!(log.take().iter().any(|m| m.text.contains("instanceName")));
    assert!(fmu.instantiate_cs_raw(&log, "events", Some(&token), true, false).is_null());
    assert!(log.take().iter().any(|m| m.text.contains("eventModeUsed = true") && m.text.contains("hasEventMode = false")));
    // Scheduled Execution is not offered.
    let name = c"se";
    let c = ffi3!(fmu, fmi3InstantiateScheduledExecution(
        name.as_ptr(),
        fmu.token.as_ptr(),
        ptr::null(),
        false,
        true,
        &log as *const Log as *mut std::ffi::c_void,
        Some(log_message),
        None,
        None,
        None,
    ));
    assert!(c.is_null());
    assert!(log.take().iter().any(|m| m.status == ERROR3 && m.text.contains("Scheduled Execution")));
    // earlyReturnAllowed is accepted (the FMU never returns early).
    let c = fmu.instantiate_cs_raw(&log, "early", Some(&token), false, true);
    assert!(!c.is_null());
    ffi3!(fmu, fmi3FreeInstance(c));
}

#[test]
fn n_values_must_match_the_value_references() {
    let fmu = Fmu3::load();
    let i = fmu.initialised("nvalues", &[]);
    let vrs = [fmu.vr("wheel.angleLeft"), fmu.vr("wheel.angleRight")];
    let mut out = [0.0; 3];
    let status = ffi3!(fmu, fmi3GetFloat64(i.c, vrs.as_ptr(), 2, out.as_mut_ptr(), 3));
    i.assert_status(status, ERROR3, &["fmi3GetFloat64", "nValues = 3", "nValueReferences = 2"]);
    ffi3!(fmu, fmi3Reset(i.c));
    let mut i = i;
    i.initialise(&[]);
    let angle = fmu.vr("driver.steeringWheelAngle");
    let status = ffi3!(fmu, fmi3SetFloat64(i.c, &angle, 1, [0.1, 0.2].as_ptr(), 2));
    i.assert_status(status, ERROR3, &["fmi3SetFloat64", "nValues = 2"]);
    ffi3!(fmu, fmi3Reset(i.c));
    i.initialise(&[]);
    let mode = fmu.vr("driver.mode");
    let mut m = [0i32; 2];
    let status = ffi3!(fmu, fmi3GetInt32(i.c, &mode, 1, m.as_mut_ptr(), 0));
    i.assert_status(status, ERROR3, &["fmi3GetInt32", "nValues = 0"]);
}

#[test]
fn do_step_refuses_null_out_arguments() {
    let fmu = Fmu3::load();
    let mut i = fmu.initialised("nulls", &[]);
    let (mut a, mut b, mut c, mut t) = (true, true, true, 0.0);
    let status = ffi3!(fmu, fmi3DoStep(i.c, 0.0, H, false, ptr::null_mut(), &mut b, &mut c, &mut t));
    i.assert_status(status, ERROR3, &["eventHandlingNeeded is a null pointer"]);
    ffi3!(fmu, fmi3Reset(i.c));
    i.initialise(&[]);
    let status = ffi3!(fmu, fmi3DoStep(i.c, 0.0, H, false, &mut a, &mut b, &mut c, ptr::null_mut()));
    i.assert_status(status, ERROR3, &["lastSuccessfulTime is a null pointer"]);
    ffi3!(fmu, fmi3Reset(i.c));
    i.initialise(&[]);
    // A wrong communication point is an error of the call.
    let (status, _) = i.do_step(0.5, H);
    i.assert_status(status, ERROR3, &["currentCommunicationPoint = 0.5"]);
}

/// A step that would drive the rack out of the linkage's reach is discarded: FMI 3.0 has
/// no Step Discarded state, so the instance stays in Step Mode with the last good state,
/// and says it cannot go on (terminateSimulation).
#[test]
fn a_discarded_step_keeps_step_mode_and_the_last_good_state() {
    let fmu = Fmu3::load();
    let mut i = fmu.initialised("discarded", &[]);
    i.assert_ok(i.set("driver.steeringWheelAngle", 0.05), "angle");
    i.step(H);
    let rack = i.get("rack.position");
    i.assert_ok(i.set_int("driver.mode", 2), "torque mode");
    i.assert_ok(i.set("driver.steeringWheelTorque", 1e9), "torque");
    let (status, (event, terminate, early, last)) = i.do_step(H, H);
    i.assert_status(status, DISCARD3, &["fmi3DoStep", "discarded", "driver.steeringWheelTorque = 1000000000 N.m"]);
    assert_eq!((event, terminate, early, last), (false, true, false, H));
    i.assert_ok(i.set_int("driver.mode", 1), "angle mode");
    assert_eq!(i.get("rack.position").to_bits(), rack.to_bits(), "the last good state");
    i.assert_ok(i.set("driver.steeringWheelAngle", 0.1), "angle");
    // Step Mode still: the host may go on with other inputs.
    i.step(H);
    assert!(i.get("wheel.angleLeft").is_finite());
}

#[test]
fn types_without_variables_and_unprovided_capabilities_are_refused_with_reasons() {
    let fmu = Fmu3::load();
    let mut i = fmu.initialised("refusals", &[]);
    let vr = fmu.vr("wheel.angleLeft");
    let mut b = false;
    i.assert_ok(ffi3!(fmu, fmi3GetBoolean(i.c, ptr::null(), 0, &mut b, 0)), "no values asked");
    let refusals: Vec<(&str, Box<dyn Fn(&Instance3) -> fmi3Status>, &[&str])> = vec![
        ("Boolean", Box::new(|i: &Instance3| ffi3!(fmu, fmi3GetBoolean(i.c, &vr, 1, &mut false, 1))), &["has no Boolean variables"]),
        ("Float32", Box::new(|i: &Instance3| ffi3!(fmu, fmi3SetFloat32(i.c, &vr, 1, &1.0f32, 1))), &["has no Float32 variables"]),
        ("UInt64", Box::new(|i: &Instance3| ffi3!(fmu, fmi3GetUInt64(i.c, &vr, 1, &mut 0u64, 1))), &["has no UInt64 variables"]),
        ("String of a Real", Box::new(|i: &Instance3| ffi3!(fmu, fmi3GetString(i.c, &vr, 1, &mut ptr::null(), 1))), &["wheel.angleLeft (Real), not of type String"]),
        ("Clock", Box::new(|i: &Instance3| ffi3!(fmu, fmi3GetClock(i.c, &vr, 1, &mut false))), &["has no Clock variables"]),
        ("Int32 of a Real", Box::new(|i: &Instance3| ffi3!(fmu, fmi3GetInt32(i.c, &vr, 1, &mut 0, 1))), &["wheel.angleLeft"]),
        (
            "output derivatives",
            Box::new(|i: &Instance3| ffi3!(fmu, fmi3GetOutputDerivatives(i.c, &vr, 1, &1, &mut 0.0, 1))),
            &["maxOutputDerivativeOrder = 0"],
        ),
        ("event mode", Box::new(|i: &Instance3| ffi3!(fmu, fmi3EnterEventMode(i.c))), &["eventModeUsed = false"]),
        ("configuration", Box::new(|i: &Instance3| ffi3!(fmu, fmi3EnterConfigurationMode(i.c))), &["no structural parameters"]),
        (
            "adjoint",
            Box::new(|i: &Instance3| ffi3!(fmu, fmi3GetAdjointDerivative(i.c, &vr, 1, &vr, 1, &1.0, 1, &mut 0.0, 1))),
            &["providesAdjointDerivatives = false"],
        ),
        ("interval", Box::new(|i: &Instance3| ffi3!(fmu, fmi3GetShiftDecimal(i.c, &vr, 1, &mut 0.0))), &["no clocks"]),
        ("step mode", Box::new(|i: &Instance3| ffi3!(fmu, fmi3EnterStepMode(i.c))), &["not allowed in state StepComplete"]),
        ("discrete states", Box::new(|i: &Instance3| {
            let mut f = [true; 5];
            let [a, b, c, d, e] = &mut f;
            ffi3!(fmu, fmi3UpdateDiscreteStates(i.c, a, b, c, d, e, &mut 0.0))
        }), &["not allowed in state StepComplete"]),
        ("continuous states", Box::new(|i: &Instance3| ffi3!(fmu, fmi3GetNumberOfContinuousStates(i.c, &mut 0))), &["not allowed in state StepComplete"]),
        ("partition", Box::new(|i: &Instance3| ffi3!(fmu, fmi3ActivateModelPartition(i.c, 0, 0.0))), &["not allowed in state StepComplete"]),
    ];
    for (what, f, needles) in refusals {
        let status = f(&i);
        let messages = i.refusals();
        assert_eq!(status, ERROR3, "{what}: {messages:#?}");
        assert!(messages.iter().any(|m| needles.iter().all(|n| m.text.contains(n))), "{what}: {needles:?} in {messages:#?}");
        assert_eq!(ffi3!(fmu, fmi3Reset(i.c)), OK3);
        i.initialise(&[]);
    }
}

fn dependencies(fmu: &Fmu3, i: &Instance3, name: &str) -> Vec<u32> {
    let vr = fmu.vr(name);
    let mut n = usize::MAX;
    i.assert_ok(ffi3!(fmu, fmi3GetNumberOfVariableDependencies(i.c, vr, &mut n)), "number");
    let (mut dep, mut ind, mut ind_el, mut kinds) = (vec![9; n], vec![0u32; n], vec![9; n], vec![9; n]);
    let status = ffi3!(fmu, fmi3GetVariableDependencies(
        i.c, vr, dep.as_mut_ptr(), ind.as_mut_ptr(), ind_el.as_mut_ptr(), kinds.as_mut_ptr(), n
    ));
    i.assert_ok(status, "dependencies");
    assert!(dep.iter().chain(&ind_el).all(|&e| e == 0), "scalars: element index 0");
    assert!(kinds.iter().all(|&k| k == fmi3DependencyKind_fmi3Dependent));
    ind
}

#[test]
fn variable_dependencies_follow_the_variable_table() {
    let fmu = Fmu3::load();
    let mut i = fmu.instance("dependencies");
    // Before initialisation ends, an output depends on every input and parameter.
    let initial = dependencies(&fmu, &i, "column.angle");
    assert!(initial.contains(&fmu.vr("gear.stiffness")) && initial.contains(&fmu.vr("kingpin.momentLeft")));
    assert!(!initial.contains(&fmu.vr("linkage.baseAngle")) && !initial.contains(&fmu.vr("wheel.angleLeft")));
    i.initialise(&[]);
    let mut runtime = dependencies(&fmu, &i, "column.angle");
    runtime.sort();
    let mut expected = vec![fmu.vr("driver.mode"), fmu.vr("driver.steeringWheelAngle")];
    expected.sort();
    assert_eq!(runtime, expected);
    assert!(dependencies(&fmu, &i, "wheel.angleLeft").is_empty(), "through the state only");
    assert!(dependencies(&fmu, &i, "driver.steeringWheelAngle").is_empty(), "an input depends on nothing");
    assert_eq!(dependencies(&fmu, &i, "linkage.baseAngle").len(), 5);
    let vr = fmu.vr("column.angle");
    let status = ffi3!(fmu, fmi3GetVariableDependencies(i.c, vr, ptr::null_mut(), ptr::null_mut(), ptr::null_mut(), ptr::null_mut(), 1));
    i.assert_status(status, ERROR3, &["nDependencies = 1"]);
}

#[test]
fn model_exchange_counts_events_and_discrete_states() {
    let fmu = Fmu3::load();
    let i = fmu.me_instance("me");
    let (mut states, mut indicators) = (0usize, 99usize);
    i.assert_ok(ffi3!(fmu, fmi3GetNumberOfContinuousStates(i.c, &mut states)), "states");
    i.assert_ok(ffi3!(fmu, fmi3GetNumberOfEventIndicators(i.c, &mut indicators)), "indicators");
    assert_eq!((states, indicators), (common::NX, 0));
    i.assert_ok(i.enter(0.0), "enter");
    i.assert_ok(i.exit(), "exit into Event Mode");
    let mut f = [true; 5];
    let mut next = 0.0;
    let [a, b, c, d, e] = &mut f;
    i.assert_ok(ffi3!(fmu, fmi3UpdateDiscreteStates(i.c, a, b, c, d, e, &mut next)), "update");
    assert_eq!(f, [false; 5], "nothing to update, no termination, no changed states, no time event");
    i.assert_ok(ffi3!(fmu, fmi3EvaluateDiscreteStates(i.c)), "ignored without providesEvaluateDiscreteStates");
    i.assert_ok(ffi3!(fmu, fmi3GetEventIndicators(i.c, ptr::null_mut(), 0)), "no event indicators");
    let status = ffi3!(fmu, fmi3GetEventIndicators(i.c, &mut next, 1));
    i.assert_status(status, ERROR3, &["no event indicators"]);
    // Co-Simulation functions are not Model Exchange's.
    let mut j = fmu.me_instance("me2");
    let (status, _) = j.do_step(0.0, H);
    j.assert_status(status, ERROR3, &["fmi3DoStep", "not allowed in state Instantiated"]);
}
