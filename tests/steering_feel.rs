//! The steering-feel features through the built .so (DESIGN.md 5), as a host uses them:
//! - refused values at the set call, naming the variable (fmi2Discard), and the faults of
//!   several parameters together at the end of initialisation (fmi2Error);
//! - angle input, torque input and the bumpless release with every feature on (the
//!   featured instance of tests/common/featured.rs);
//! - saved states that carry the new states (torsion bar, assist lag, friction bristles,
//!   the motor's rotor, the sensor's filter) and the boost map: restored into another
//!   instance, a run continues bit for bit.

#![cfg(all(target_os = "linux", any(target_arch = "x86_64", target_arch = "aarch64")))]

mod common;

use std::ptr;

use common::*;
use fmi_sys::fmi2::*;

fn set_integer(fmu: &Fmu, i: &Instance, name: &str, value: i32) -> fmi2Status {
    let vr = fmu.vr(name);
    ffi!(fmu, fmi2SetInteger(i.c, &vr, 1, &value))
}

/// Instantiates the featured instance (tests/common/featured.rs: every feature on, the
/// boost map of the assist's location at 80 km/h), column or pinion assist as `variant`
/// says, and ends initialisation.
fn everything_on<'a>(fmu: &'a Fmu, name: &str, variant: Variant) -> Instance<'a> {
    assert!(variant.is_featured());
    let mut i = fmu.instance(name);
    i.initialise_as(variant, &[]);
    i
}

const FEATURED: [Variant; 2] = [Variant::Featured, Variant::FeaturedPinion];

#[test]
fn feel_values_that_cannot_work_are_refused_naming_the_variable() {
    let fmu = Fmu::load();
    let i = fmu.instance("refusals");
    i.assert_ok(i.setup(0.0), "fmi2SetupExperiment");
    i.assert_ok(i.enter(), "fmi2EnterInitializationMode");
    let status = i.set("column.frictionTorque", -0.2);
    i.assert_discard(status, &["column.frictionTorque = -0.2 is refused", "not be negative"]);
    let status = i.set("rack.frictionForce", -1.0);
    i.assert_discard(status, &["rack.frictionForce = -1 is refused"]);
    let status = i.set("assist.timeConstant", -0.001);
    i.assert_discard(status, &["assist.timeConstant = -0.001 is refused"]);
    let status = set_integer(&fmu, &i, "assist.type", 4);
    i.assert_discard(status, &["assist.type = 4 is refused"]);
    // A bristle too stiff to integrate is refused at its own set call, the friction on.
    i.assert_ok(i.set("column.frictionTorque", 0.5), "friction on");
    let status = i.set("column.frictionStiffness", 1e15);
    i.assert_discard(status, &["column.frictionStiffness", "too stiff to integrate"]);
    // A blend that ends where it starts: the two are set in any order, and refused together
    // when initialisation ends.
    i.assert_ok(i.set("gear.pinionRadiusEnd", 0.0065), "radius");
    i.assert_ok(i.set("gear.variableRatioStart", 0.05), "start after end, for now");
    let status = i.exit();
    i.assert_error(status, &["gear.variableRatioEnd = 0.05 m is refused", "gear.variableRatioStart = 0.05 m"]);
    // After initialisation a tunable stiffness is checked at once.
    let mut i = everything_on(&fmu, "tunable", Variant::Featured);
    let status = i.set("rack.frictionStiffness", 1e16);
    i.assert_discard(status, &["rack.frictionStiffness", "too stiff to integrate"]);
    assert_eq!(i.get("rack.frictionStiffness"), 2e6, "nothing changed");
    i.step(H);
}

#[test]
fn angle_torque_and_the_release_hold_with_every_feature_on() {
    for variant in FEATURED {
        angle_torque_and_the_release_as(variant);
    }
}

fn angle_torque_and_the_release_as(variant: Variant) {
    let fmu = Fmu::load();
    let mut i = everything_on(&fmu, "modes", variant);
    let mode = fmu.vr("driver.mode");
    let (amplitude, omega) = (deg(60.0), 2.0);
    let mut peak_bar = 0.0f64;
    for k in 0..2000 {
        let t = k as f64 * H;
        let (angle, rate) = (amplitude * (omega * t).sin(), amplitude * omega * (omega * t).cos());
        i.assert_ok(i.set("driver.steeringWheelAngle", angle), "angle");
        let vr = fmu.vr("driver.steeringWheelAngle");
        assert_eq!(ffi!(fmu, fmi2SetRealInputDerivatives(i.c, &vr, 1, &1, &rate)), OK);
        let moments = -2250.0 * i.get("wheel.angleLeft");
        i.assert_ok(i.set("kingpin.momentLeft", moments), "moment");
        i.assert_ok(i.set("kingpin.momentRight", -2250.0 * i.get("wheel.angleRight")), "moment");
        assert_eq!(i.get("steeringWheel.angle"), angle, "angle input followed");
        i.step(H);
        peak_bar = peak_bar.max(i.get("torsionBar.torque").abs());
    }
    println!("{variant:?}, angle input: torsion bar up to {peak_bar:.2} N.m, assist {:.2} N.m at the end", i.get("assist.torque"));
    let torque_before = i.get("steeringWheel.torque");
    let assist = i.get("assist.torque");
    assert!(assist.abs() > 0.5, "the assist works: {assist} N.m");
    // Release: hands off; the steering wheel goes on from where it stands, then returns.
    let before = i.get("steeringWheel.angle");
    assert_eq!(ffi!(fmu, fmi2SetInteger(i.c, &mode, 1, &2)), OK);
    i.assert_ok(i.set("driver.steeringWheelTorque", 0.0), "hands off");
    i.step(H);
    let after = i.get("steeringWheel.angle");
    let speed_bound = amplitude * omega;
    assert!((after - before).abs() <= 1.5 * speed_bound * H, "no jump at the release: {before} -> {after}");
    assert!(torque_before.abs() > 0.1 && i.get("steeringWheel.torque") == 0.0);
    for _ in 0..8000 {
        i.assert_ok(i.set("kingpin.momentLeft", -2250.0 * i.get("wheel.angleLeft")), "moment");
        i.assert_ok(i.set("kingpin.momentRight", -2250.0 * i.get("wheel.angleRight")), "moment");
        i.step(H);
    }
    let rest = i.get("steeringWheel.angle");
    // The aligning moments bring it most of the way back; friction holds it short of centre.
    assert!(rest.abs() < 0.25 * before.abs(), "released from {} deg, the wheel comes back toward centre: {} deg", before.to_degrees(), rest.to_degrees());
    assert!(rest * before > 0.0, "and friction holds it on the side it came from");
    assert!(i.get("steeringWheel.speed").abs() < 1e-3);
}

#[test]
fn saved_states_carry_the_torsion_bar_the_assist_and_the_bristles() {
    for variant in FEATURED {
        saved_states_carry_as(variant);
    }
}

fn saved_states_carry_as(variant: Variant) {
    let fmu = Fmu::load();
    let steer = |i: &mut Instance, steps: usize| -> Vec<u64> {
        (0..steps)
            .flat_map(|_| {
                let t = i.time;
                assert_eq!(i.set("driver.steeringWheelAngle", deg(40.0) * (3.0 * t).sin()), OK);
                i.step(H);
                // Every output: the torsion bar, the assist, the frictions, the motor, the sensor.
                i.outputs().into_iter().map(f64::to_bits).collect::<Vec<_>>()
            })
            .collect()
    };
    let mut a = everything_on(&fmu, "a", variant);
    steer(&mut a, 700);
    assert!(a.get("friction.rackForce").abs() > 10.0, "the rack friction is working");
    let mut state: fmi2FMUstate = ptr::null_mut();
    assert_eq!(ffi!(fmu, fmi2GetFMUstate(a.c, &mut state)), OK);
    let mut size = 0;
    assert_eq!(ffi!(fmu, fmi2SerializedFMUstateSize(a.c, state, &mut size)), OK);
    let mut blob = vec![0 as fmi2Byte; size];
    assert_eq!(ffi!(fmu, fmi2SerializeFMUstate(a.c, state, blob.as_mut_ptr(), size)), OK);
    let time = a.time;
    let continued = steer(&mut a, 500);
    // Rewound in place.
    assert_eq!(ffi!(fmu, fmi2SetFMUstate(a.c, state)), OK);
    a.time = time;
    assert!(steer(&mut a, 500) == continued, "rewound, the run repeats bit for bit");
    assert_eq!(ffi!(fmu, fmi2FreeFMUstate(a.c, &mut state)), OK);
    // Restored into a fresh manual instance: it becomes the assisted one.
    let mut b = fmu.initialised("b", &[]);
    let mut restored: fmi2FMUstate = ptr::null_mut();
    assert_eq!(ffi!(fmu, fmi2DeSerializeFMUstate(b.c, blob.as_ptr(), size, &mut restored)), OK);
    assert_eq!(ffi!(fmu, fmi2SetFMUstate(b.c, restored)), OK);
    b.time = time;
    assert!(steer(&mut b, 500) == continued, "restored elsewhere, the run continues bit for bit");
    assert_eq!(ffi!(fmu, fmi2FreeFMUstate(b.c, &mut restored)), OK);
}
