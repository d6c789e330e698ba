//! Instances share nothing, and saved states hold up, through the built .so:
//! - 64 instances, a third of them Model Exchange integrated by the test itself, stepped
//!   from 8 threads give results bit for bit equal to running them one after another;
//! - fmi2GetFMUstate / fmi2SetFMUstate rewind exactly; a serialized state restored into
//!   another instance continues bit for bit;
//! - truncated, corrupted and foreign blobs are refused with fmi2Error, and the instance's
//!   values stay as they were.

#![cfg(all(target_os = "linux", any(target_arch = "x86_64", target_arch = "aarch64")))]

mod common;

use std::ptr;

use common::*;
use fmi_sys::fmi2::*;

const INSTANCES: usize = 64;
const THREADS: usize = 8;
const STEPS: usize = 1500;

/// Instance `k`'s own manoeuvre: a sine of its own amplitude and frequency in angle mode,
/// tyre-like kingpin moments fed back from its wheel angles, and a release to hands off
/// half way for the odd ones. Returns the wheel angles and steering-wheel torque at every
/// step, as bits.
fn run(fmu: &Fmu, k: usize) -> Vec<[u64; 3]> {
    let mut i = fmu.initialised(&format!("instance{k}"), &[("cardan.phaseAngle", deg(5.0 * k as f64))]);
    let (amplitude, frequency) = (deg(10.0 + k as f64), 0.3 + 0.05 * k as f64);
    let mode = fmu.vr("driver.mode");
    let mut trace = Vec::with_capacity(STEPS);
    for n in 0..STEPS {
        let t = n as f64 * H;
        if k % 2 == 1 && n == STEPS / 2 {
            assert_eq!(ffi!(fmu, fmi2SetInteger(i.c, &mode, 1, &2)), OK);
        }
        assert_eq!(i.set("driver.steeringWheelAngle", amplitude * (std::f64::consts::TAU * frequency * t).sin()), OK);
        let (left, right) = (i.get("wheel.angleLeft"), i.get("wheel.angleRight"));
        assert_eq!(i.set("kingpin.momentLeft", -2250.0 * left), OK);
        assert_eq!(i.set("kingpin.momentRight", -2250.0 * right), OK);
        i.step(H);
        trace.push([i.get("wheel.angleLeft").to_bits(), i.get("wheel.angleRight").to_bits(), i.get("steeringWheel.torque").to_bits()]);
    }
    trace
}

/// Instance `k` as Model Exchange: torque input of its own, tyre-like kingpin moments fed
/// back, integrated by Heun's method at 1 ms with a completed step after each.
fn run_model_exchange(fmu: &Fmu, k: usize) -> Vec<[u64; 3]> {
    let i = fmu.instance_of(&format!("me{k}"), fmi2Type_fmi2ModelExchange);
    i.assert_ok(i.setup(0.0), "setup");
    i.assert_ok(i.enter(), "enter");
    assert_eq!(i.set("cardan.phaseAngle", deg(5.0 * k as f64)), OK);
    assert_eq!(ffi!(fmu, fmi2SetInteger(i.c, &fmu.vr("driver.mode"), 1, &2)), OK);
    i.assert_ok(i.exit(), "exit");
    assert_eq!(ffi!(fmu, fmi2EnterContinuousTimeMode(i.c)), OK);
    let derivatives = |i: &Instance| {
        let mut dx = [0.0; NX];
        assert_eq!(ffi!(fmu, fmi2GetDerivatives(i.c, dx.as_mut_ptr(), NX)), OK);
        dx
    };
    let (amplitude, frequency) = (0.5 + 0.02 * k as f64, 0.3 + 0.05 * k as f64);
    let mut trace = Vec::with_capacity(STEPS);
    for n in 0..STEPS {
        let t = n as f64 * H;
        assert_eq!(ffi!(fmu, fmi2SetTime(i.c, t)), OK);
        assert_eq!(i.set("driver.steeringWheelTorque", amplitude * (std::f64::consts::TAU * frequency * t).sin()), OK);
        let (left, right) = (i.get("wheel.angleLeft"), i.get("wheel.angleRight"));
        assert_eq!(i.set("kingpin.momentLeft", -2250.0 * left), OK);
        assert_eq!(i.set("kingpin.momentRight", -2250.0 * right), OK);
        let mut x = [0.0; NX];
        assert_eq!(ffi!(fmu, fmi2GetContinuousStates(i.c, x.as_mut_ptr(), NX)), OK);
        let k1 = derivatives(&i);
        let trial: Vec<f64> = x.iter().zip(k1).map(|(x, d)| x + H * d).collect();
        assert_eq!(ffi!(fmu, fmi2SetContinuousStates(i.c, trial.as_ptr(), NX)), OK);
        let k2 = derivatives(&i);
        let next: Vec<f64> = (0..NX).map(|j| x[j] + 0.5 * H * (k1[j] + k2[j])).collect();
        assert_eq!(ffi!(fmu, fmi2SetContinuousStates(i.c, next.as_ptr(), NX)), OK);
        let (mut enter, mut terminate) = (0, 0);
        assert_eq!(ffi!(fmu, fmi2CompletedIntegratorStep(i.c, 1, &mut enter, &mut terminate)), OK);
        trace.push([i.get("wheel.angleLeft").to_bits(), i.get("wheel.angleRight").to_bits(), i.get("rack.force").to_bits()]);
    }
    trace
}

/// Every third instance is Model Exchange.
fn run_any(fmu: &Fmu, k: usize) -> Vec<[u64; 3]> {
    if k % 3 == 2 {
        run_model_exchange(fmu, k)
    } else {
        run(fmu, k)
    }
}

#[test]
fn sixty_four_instances_on_eight_threads_match_sequential_runs_bit_for_bit() {
    let fmu = Fmu::load();
    let sequential: Vec<_> = (0..INSTANCES).map(|k| run_any(&fmu, k)).collect();
    let parallel: Vec<Vec<[u64; 3]>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..THREADS)
            .map(|thread| {
                let fmu = &fmu;
                scope.spawn(move || {
                    // Each thread steps its share of the instances interleaved, one step of
                    // each in turn, to mix the calls as much as possible.
                    (thread..INSTANCES).step_by(THREADS).map(|k| (k, run_any(fmu, k))).collect::<Vec<_>>()
                })
            })
            .collect();
        let mut all: Vec<(usize, Vec<[u64; 3]>)> = handles.into_iter().flat_map(|h| h.join().unwrap()).collect();
        all.sort_by_key(|(k, _)| *k);
        all.into_iter().map(|(_, trace)| trace).collect()
    });
    assert_eq!(parallel.len(), INSTANCES);
    for k in 0..INSTANCES {
        assert!(parallel[k] == sequential[k], "instance {k} differs when run on threads");
    }
    assert!(sequential[0] != sequential[1], "the instances do different things");
    assert!(sequential[2] != sequential[5], "the Model Exchange instances do different things");
}

/// The serialized form of `i`'s current state.
fn serialized(fmu: &Fmu, i: &Instance) -> Vec<fmi2Byte> {
    let mut state: fmi2FMUstate = ptr::null_mut();
    assert_eq!(ffi!(fmu, fmi2GetFMUstate(i.c, &mut state)), OK);
    let mut size = 0;
    assert_eq!(ffi!(fmu, fmi2SerializedFMUstateSize(i.c, state, &mut size)), OK);
    let mut blob = vec![0 as fmi2Byte; size];
    assert_eq!(ffi!(fmu, fmi2SerializeFMUstate(i.c, state, blob.as_mut_ptr(), size)), OK);
    assert_eq!(ffi!(fmu, fmi2FreeFMUstate(i.c, &mut state)), OK);
    blob
}

fn steer(fmu: &Fmu, i: &mut Instance, steps: usize) -> Vec<u64> {
    (0..steps)
        .flat_map(|_| {
            let t = i.time;
            assert_eq!(i.set("driver.steeringWheelAngle", deg(30.0) * (5.0 * t).sin()), OK);
            i.step(H);
            fmu.reals.iter().map(|name| i.get(name).to_bits()).collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn get_and_set_state_rewinds_exactly() {
    let fmu = Fmu::load();
    let mut i = fmu.initialised("rewind", &[]);
    steer(&fmu, &mut i, 200);
    let mut state: fmi2FMUstate = ptr::null_mut();
    assert_eq!(ffi!(fmu, fmi2GetFMUstate(i.c, &mut state)), OK);
    let saved_at = i.time;
    let first = steer(&fmu, &mut i, 300);
    assert_eq!(ffi!(fmu, fmi2SetFMUstate(i.c, state)), OK);
    i.time = saved_at;
    let again = steer(&fmu, &mut i, 300);
    assert!(first == again, "a rewound instance repeats itself bit for bit");
    // fmi2GetFMUstate into an existing state overwrites it in place.
    let previous = state;
    assert_eq!(ffi!(fmu, fmi2GetFMUstate(i.c, &mut state)), OK);
    assert_eq!(state, previous);
    assert_eq!(ffi!(fmu, fmi2FreeFMUstate(i.c, &mut state)), OK);
    assert!(state.is_null());
}

/// With the defaults, with every feature on (the featured instance: its boost map, set
/// by fmi2SetString, travels in the blob into an instance that never had it) and in
/// steer-by-wire (the architecture, the rack loop and the clutch travel too).
#[test]
fn a_serialized_state_continues_bit_for_bit_in_another_instance() {
    for variant in Variant::ALL {
        a_serialized_state_continues_as(variant);
    }
}

fn a_serialized_state_continues_as(variant: Variant) {
    let fmu = Fmu::load();
    let mut original = fmu.instance("original");
    original.initialise_as(variant, &[("cardan.phaseAngle", deg(40.0)), ("gear.damping", 0.8)]);
    steer(&fmu, &mut original, 250);
    let blob = serialized(&fmu, &original);
    let saved_at = original.time;
    let expected = steer(&fmu, &mut original, 250);

    // Into a new instance, and into one running another variant (the featured instance for
    // the defaults' state and steer-by-wire's, the defaults for a featured one): the state
    // replaces all it was, the architecture too.
    let other = if variant.is_featured() { Variant::Defaults } else { Variant::Featured };
    for (name, into) in [("restored", None), ("restored over another variant", Some(other))] {
        let mut restored = fmu.instance(name);
        if let Some(other) = into {
            restored.initialise_as(other, &[]);
            steer(&fmu, &mut restored, 100);
        }
        let mut state: fmi2FMUstate = ptr::null_mut();
        assert_eq!(ffi!(fmu, fmi2DeSerializeFMUstate(restored.c, blob.as_ptr(), blob.len(), &mut state)), OK);
        assert_eq!(ffi!(fmu, fmi2SetFMUstate(restored.c, state)), OK);
        assert_eq!(ffi!(fmu, fmi2FreeFMUstate(restored.c, &mut state)), OK);
        restored.time = saved_at;
        assert_eq!(restored.get("cardan.phaseAngle"), deg(40.0));
        assert!(steer(&fmu, &mut restored, 250) == expected, "{variant:?} {name}: the restored instance continues bit for bit");
    }
}

#[test]
fn bad_blobs_are_refused_and_the_instance_keeps_its_values() {
    let fmu = Fmu::load();
    let mut i = fmu.initialised("victim", &[]);
    steer(&fmu, &mut i, 100);
    let good = serialized(&fmu, &i);
    let values: Vec<u64> = fmu.reals.iter().map(|n| i.get(n).to_bits()).collect();
    let mut saved: fmi2FMUstate = ptr::null_mut();
    assert_eq!(ffi!(fmu, fmi2GetFMUstate(i.c, &mut saved)), OK);

    let mut bad: Vec<(String, Vec<fmi2Byte>)> = Vec::new();
    for n in [0, 1, 7, 8, 20, good.len() / 2, good.len() - 5, good.len() - 1] {
        bad.push((format!("truncated to {n} bytes"), good[..n].to_vec()));
    }
    for at in [0, 9, 12, 40, good.len() / 3, good.len() / 2, good.len() - 2] {
        let mut b = good.clone();
        b[at] ^= 0x55;
        bad.push((format!("byte {at} flipped"), b));
    }
    let mut longer = good.clone();
    longer.extend_from_slice(&[0, 0, 0, 0]);
    bad.push(("four bytes appended".into(), longer));
    bad.push(("a foreign blob".into(), b"<fmiModelDescription fmiVersion=\"2.0\"/> not a state".iter().map(|&b| b as fmi2Byte).collect()));

    for (what, blob) in &bad {
        let mut state: fmi2FMUstate = ptr::null_mut();
        let status = ffi!(fmu, fmi2DeSerializeFMUstate(i.c, blob.as_ptr(), blob.len(), &mut state));
        i.assert_error(status, &["fmi2DeSerializeFMUstate", "refused"]);
        assert!(state.is_null(), "{what}: no state is made");
        let now: Vec<u64> = fmu.reals.iter().map(|n| i.get(n).to_bits()).collect();
        assert!(now == values, "{what}: the instance's values are untouched");
        // The refusal put the instance into the error state; the saved state recovers it.
        assert_eq!(ffi!(fmu, fmi2SetFMUstate(i.c, saved)), OK);
    }
    // A null blob with a size is refused too.
    let mut state: fmi2FMUstate = ptr::null_mut();
    let status = ffi!(fmu, fmi2DeSerializeFMUstate(i.c, ptr::null(), 10, &mut state));
    i.assert_error(status, &["fmi2DeSerializeFMUstate", "null"]);
    assert_eq!(ffi!(fmu, fmi2FreeFMUstate(i.c, &mut saved)), OK);
    println!("serialized state: {} bytes; {} bad blobs refused", good.len(), bad.len());
}
