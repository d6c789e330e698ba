//! Steer-by-wire through the built library (DESIGN.md 11), with both standards' C calls
//! (FMI 2.0 and FMI 3.0 Co-Simulation), against independent truths:
//! - the rack loop's step response against the closed-form second order placed from
//!   `sbw.rackBandwidth` and `sbw.rackDampingRatio` (within 5 % of the step), and a step
//!   the rack motor cannot follow showing as `sbw.trackingError`, never as a refusal;
//! - each ratio law's ratio at steady state, from its formula written out here;
//! - the feel torque balancing a static rack load by virtual work through the law's gear;
//! - the virtual end stop where the law reaches full rack travel;
//! - the clutch closing mid-turn with no jump in either wheel angle, the column assist on;
//! - a steer-by-wire state (clutched mid-turn) serialized and restored into another
//!   instance, both stepping on bit for bit.

#![cfg(all(target_os = "linux", any(target_arch = "x86_64", target_arch = "aarch64")))]

mod common;

use common::*;

/// An initialised steer-by-wire instance with `integers` and `reals` set before the end of
/// initialisation.
fn by_wire<'a, S: Standard>(fmu: &'a S, name: &str, integers: &[(&str, i32)], reals: &[(&str, f64)]) -> Instance<'a, S> {
    let mut i = Instance::new(fmu, name, false, false);
    i.assert_ok(i.start(0.0), "into Initialization Mode");
    i.assert_ok(i.set_int("steering.architecture", 1), "steering.architecture");
    for &(n, v) in integers {
        i.assert_ok(i.set_int(n, v), n);
    }
    for &(n, v) in reals {
        i.assert_ok(i.set(n, v), n);
    }
    i.assert_ok(i.exit(), "out of Initialization Mode");
    i.time = 0.0;
    i
}

/// The unit step response of `w^2 / (s^2 + 2 zeta w s + w^2)` (zeta < 1).
fn second_order_step(w: f64, zeta: f64, t: f64) -> f64 {
    let wd = w * (1.0 - zeta * zeta).sqrt();
    1.0 - (-zeta * w * t).exp() * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin())
}

/// The natural frequency of the second order whose -3 dB bandwidth is `f_b` (Hz) at damping
/// ratio `zeta`: `|H(j w_b)|^2 = 1/2` solved for `w_n`.
fn natural_frequency(f_b: f64, zeta: f64) -> f64 {
    let a = 1.0 - 2.0 * zeta * zeta;
    std::f64::consts::TAU * f_b / (a + (a * a + 1.0).sqrt()).sqrt()
}

/// A host's road-wheel command steps by 4 mrad (the rack motor within its envelope): the
/// rack follows the designed second order to within 5 % of the step at every 1 ms point;
/// its overshoot and peak time are the design's.
fn the_rack_loop_follows_its_designed_second_order<S: Standard>() {
    let fmu = S::load();
    let (bandwidth, zeta) = (8.0, 0.8);
    let mut i = by_wire(&fmu, "step", &[("sbw.commandSource", 1)], &[("sbw.rackBandwidth", bandwidth), ("sbw.rackDampingRatio", zeta)]);
    i.step(H);
    let step = 0.004;
    i.assert_ok(i.set("sbw.roadWheelAngleExternal", step), "the command");
    i.step(H);
    let target = i.get("sbw.rackPositionCommand");
    assert!(target > 0.0);
    let w = natural_frequency(bandwidth, zeta);
    let (mut worst, mut peak, mut peak_time) = (0.0f64, 0.0f64, 0.0);
    let start = i.time - H;
    for _ in 0..800 {
        i.step(H);
        let t = i.time - start;
        let s = i.get("rack.position") / target;
        worst = worst.max((s - second_order_step(w, zeta, t)).abs());
        if s > peak {
            (peak, peak_time) = (s, t);
        }
        assert!(i.get("rackMotor.torque").abs() < 5.0, "within the envelope");
    }
    let overshoot = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
    let designed_peak = std::f64::consts::PI / (w * (1.0 - zeta * zeta).sqrt());
    println!(
        "{}: rack step response {worst:.2e} of the step from the design (w_n {w:.2} rad/s, zeta {zeta}); overshoot {:.3} % (design {:.3} %), peak at {peak_time:.3} s (design {designed_peak:.3} s)",
        S::NAME,
        100.0 * (peak - 1.0),
        100.0 * overshoot
    );
    assert!(worst < 0.05, "{worst}");
    assert!((peak - 1.0 - overshoot).abs() < 0.05 * overshoot.max(0.01) + 2e-3, "overshoot {} vs {overshoot}", peak - 1.0);
    assert!((peak_time - designed_peak).abs() < 0.05 * designed_peak, "peak at {peak_time} s vs {designed_peak} s");
    assert!((i.get("rack.position") - target).abs() < 1e-6 * target, "settled on the command");
}
for_each_standard!(the_rack_loop_follows_its_designed_second_order: the_rack_loop_follows_its_designed_second_order);

/// A command to full lock in one step asks more than the rack motor has: every step is
/// taken, the motor stays in its envelope, the lag shows as sbw.trackingError and is gone
/// once the rack has arrived.
fn a_command_the_rack_motor_cannot_follow_is_a_tracking_error<S: Standard>() {
    let fmu = S::load();
    let mut i = by_wire(&fmu, "saturated", &[("sbw.commandSource", 1)], &[]);
    i.step(H);
    i.assert_ok(i.set("sbw.roadWheelAngleExternal", 0.5), "a command to full lock");
    let mut largest: f64 = 0.0;
    for _ in 0..3000 {
        i.step(H);
        largest = largest.max(i.get("sbw.trackingError"));
        assert!(i.get("rackMotor.torque").abs() <= 5.0 + 1e-12, "within the envelope: {}", i.get("rackMotor.torque"));
        assert!((i.get("sbw.trackingError") - (i.get("sbw.rackPositionCommand") - i.get("rack.position"))).abs() < 1e-15);
    }
    println!("{}: largest tracking error {largest:.4} m", S::NAME);
    assert!(largest > 0.02, "the motor's limit shows: {largest} m");
    assert!(i.get("sbw.trackingError").abs() < 1e-6, "arrived: {}", i.get("sbw.trackingError"));
}
for_each_standard!(a_command_the_rack_motor_cannot_follow_is_a_tracking_error: a_command_the_rack_motor_cannot_follow_is_a_tracking_error);

/// Each law's ratio, written out here from DESIGN.md 11 with the defaults.
fn law_ratio(law: i32, v: f64) -> f64 {
    match law {
        0 => 15.0,
        1 => {
            let u = ((v - 5.0) / (25.0 - 5.0)).clamp(0.0, 1.0);
            9.5 + (15.0 - 9.5) * u * u * (3.0 - 2.0 * u)
        }
        _ => (v / (0.33 * (2.72 + 3.671e-3 * v * v))).clamp(9.5, 20.0),
    }
}

/// Held at a steering-wheel angle at a speed, the wheels settle where each law puts them:
/// steering-wheel angle over mean wheel angle is the law's ratio.
fn each_law_gives_its_ratio_at_steady_state<S: Standard>() {
    let fmu = S::load();
    for law in [0, 1, 2] {
        for v in [2.0, 12.0, 30.0] {
            let mut i = by_wire(&fmu, "law", &[("sbw.ratioLaw", law)], &[("vehicle.speed", v), ("driver.steeringWheelAngle", 1.2)]);
            for _ in 0..2500 {
                i.step(H);
            }
            let ratio = 1.2 / i.get("wheel.angleMean");
            let expected = law_ratio(law, v);
            assert!((ratio - expected).abs() < 1e-9 * expected, "law {law} at {v} m/s: {ratio} vs {expected}");
            assert!((i.get("sbw.ratioActual") - expected).abs() < 1e-9 * expected);
        }
    }
}
for_each_standard!(each_law_gives_its_ratio_at_steady_state: each_law_gives_its_ratio_at_steady_state);

/// Held at 1 rad against steady kingpin moments, the driver holds the rack load through the
/// law's gear, scaled by the feel's schedule: `T_sw = -g(V) F_ext ds*/dtheta` with the rack
/// force by virtual work (rack.force) and the gear from the command's own slope (centring,
/// friction and damping off).
fn the_feel_torque_balances_a_static_rack_load<S: Standard>() {
    let fmu = S::load();
    let v = 10.0;
    let values = [("vehicle.speed", v), ("sbw.feelStiffness", 0.0), ("sbw.feelFriction", 0.0), ("kingpin.momentLeft", -40.0), ("kingpin.momentRight", -35.0)];
    let command_at = |theta: f64| {
        let mut values = values.to_vec();
        values.push(("driver.steeringWheelAngle", theta));
        by_wire(&fmu, "gear", &[("sbw.ratioLaw", 1)], &values).get("sbw.rackPositionCommand")
    };
    let h = 1e-5;
    let gear = (command_at(1.0 + h) - command_at(1.0 - h)) / (2.0 * h);
    let mut values = values.to_vec();
    values.push(("driver.steeringWheelAngle", 1.0));
    let mut i = by_wire(&fmu, "feel", &[("sbw.ratioLaw", 1)], &values);
    for _ in 0..3000 {
        i.step(H);
    }
    let schedule = 1.0 / (1.0 + 3.0 / (1.0 + v / 15.0));
    let expected = -schedule * i.get("rack.force") * gear;
    let torque = i.get("steeringWheel.torque");
    println!("{}: steering-wheel torque {torque:.6} N.m, by virtual work {expected:.6} N.m", S::NAME);
    assert!(expected > 0.5, "a left turn held against the tyres: {expected}");
    assert!((torque - expected).abs() < 1e-6 * expected, "{torque} vs {expected}");
    assert!((i.get("sbw.rackForceEstimate") + i.get("rack.force")).abs() < 1e-6 * i.get("rack.force").abs(), "the motor holds the load");
}
for_each_standard!(the_feel_torque_balances_a_static_rack_load: the_feel_torque_balances_a_static_rack_load);

/// Twisted by 10 N.m at parking speed, the steering wheel stops at the virtual end stop,
/// beyond the law's full lock (ratio 9.5 times the mean wheel angle at full travel) by
/// what the stop's stiffness and the centring give: `T = k_s (theta - theta_fl) + k_f theta`.
fn the_virtual_end_stop_holds_at_the_laws_full_lock<S: Standard>() {
    let fmu = S::load();
    let torque = 10.0;
    let mut i = by_wire(&fmu, "stop", &[("sbw.ratioLaw", 1), ("driver.mode", 2)], &[("sbw.feelFriction", 0.0), ("driver.steeringWheelTorque", torque)]);
    for _ in 0..6000 {
        i.step(H);
    }
    let full_lock = 9.5 * i.get("wheel.angleMean");
    let theta_c = i.get("column.angle");
    let expected = (torque + 300.0 * full_lock) / (300.0 + 1.0);
    println!("{}: column at {theta_c:.5} rad, full lock {full_lock:.5} rad, expected {expected:.5} rad", S::NAME);
    assert!((i.get("rack.position") - 0.075).abs() < 1e-9, "the rack at full travel: {}", i.get("rack.position"));
    assert!((theta_c - expected).abs() < 1e-6, "{theta_c} vs {expected}");
    assert!(i.get("steeringWheel.speed").abs() < 1e-8);
}
for_each_standard!(the_virtual_end_stop_holds_at_the_laws_full_lock: the_virtual_end_stop_holds_at_the_laws_full_lock);

/// Turning at 1 rad/s with the quick parking ratio, the clutch closes: neither wheel angle
/// jumps (each moves by a step's motion), the joints take the offset, and the hand-wheel
/// motor assists as column EPS.
fn the_clutch_closes_mid_turn_without_a_jump<S: Standard>() {
    let fmu = S::load();
    let mut i = by_wire(&fmu, "clutch", &[("sbw.ratioLaw", 1), ("assist.type", 1)], &[]);
    let mut angle = 0.0;
    let mut turn = |i: &mut Instance<S>| {
        angle += 1.0 * H;
        i.assert_ok(i.set("driver.steeringWheelAngle", angle), "the angle");
        i.step(H);
    };
    for _ in 0..800 {
        turn(&mut i);
    }
    let before = (i.get("wheel.angleLeft"), i.get("wheel.angleRight"));
    let motion = 1.0 / 9.5 * H;
    i.assert_ok(i.set_int("sbw.clutch", 1), "sbw.clutch");
    let shown = (i.get("wheel.angleLeft"), i.get("wheel.angleRight"));
    assert_eq!(shown, before, "closing changes no wheel angle at the communication point");
    assert!(i.get("sbw.clutchOffset").abs() > 0.1, "the law built up an offset: {}", i.get("sbw.clutchOffset"));
    turn(&mut i);
    let after = (i.get("wheel.angleLeft"), i.get("wheel.angleRight"));
    assert!((after.0 - before.0).abs() < 2.0 * motion && (after.1 - before.1).abs() < 2.0 * motion, "{before:?} to {after:?}");
    for _ in 0..500 {
        turn(&mut i);
    }
    assert!(i.get("assist.torque") > 0.1, "the column assist works: {}", i.get("assist.torque"));
    assert_eq!(i.get("sbw.trackingError"), 0.0, "no rack loop while clutched");
}
for_each_standard!(the_clutch_closes_mid_turn_without_a_jump: the_clutch_closes_mid_turn_without_a_jump);

/// The instance's state, serialized.
fn serialized<S: Standard>(i: &mut Instance<'_, S>) -> Vec<u8> {
    let saved = i.save();
    let bytes = i.serialize(saved);
    i.free_state(saved);
    bytes
}

/// A new steer-by-wire instance (the defaults otherwise) with the serialized state `bytes`
/// restored into it at `time`.
fn restored_elsewhere<'a, S: Standard>(fmu: &'a S, bytes: &[u8], time: f64) -> Instance<'a, S> {
    let mut b = by_wire(fmu, "b", &[], &[]);
    let mut restored: Saved = std::ptr::null_mut();
    b.assert_ok(fmu.deserialize(b.c, bytes.as_ptr(), bytes.len(), &mut restored), "deserialize");
    b.assert_ok(fmu.set_state(b.c, restored), "set the state");
    b.free_state(restored);
    b.time = time;
    b
}

/// A steer-by-wire instance clutched mid-turn, serialized and restored into another one:
/// both step on with every output the same to the bit, through the clutch opening again.
fn a_steer_by_wire_state_restores_in_another_instance<S: Standard>() {
    let fmu = S::load();
    let mut a = by_wire(&fmu, "a", &[("sbw.ratioLaw", 2)], &[("vehicle.speed", 20.0), ("kingpin.momentLeft", -20.0)]);
    for k in 0..300 {
        a.assert_ok(a.set("driver.steeringWheelAngle", 0.003 * k as f64), "angle");
        a.step(H);
    }
    a.assert_ok(a.set_int("sbw.clutch", 1), "clutch");
    for _ in 0..200 {
        a.step(H);
    }
    let mut b = restored_elsewhere(&fmu, &serialized(&mut a), a.time);
    assert_eq!(bits(&a.outputs()), bits(&b.outputs()));
    for k in 0..300 {
        if k == 100 {
            a.assert_ok(a.set_int("sbw.clutch", 0), "open");
            b.assert_ok(b.set_int("sbw.clutch", 0), "open");
        }
        a.step(H);
        b.step(H);
        assert_eq!(bits(&a.outputs()), bits(&b.outputs()), "step {k}");
    }
}
for_each_standard!(a_steer_by_wire_state_restores_in_another_instance: a_steer_by_wire_state_restores_in_another_instance);

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// Bad steer-by-wire values are refused at the set call, naming the variable; nothing
/// changes.
fn bad_values_are_refused_naming_the_variable<S: Standard>() {
    let fmu = S::load();
    let mut i = Instance::new(&fmu, "refusals", false, true);
    i.assert_ok(i.start(0.0), "into Initialization Mode");
    let status = i.set_int("steering.architecture", 2);
    i.assert_discard(status, &["steering.architecture = 2 is refused"]);
    i.assert_ok(i.set_int("steering.architecture", 1), "steer-by-wire");
    let status = i.set("sbw.ratio", 0.0);
    i.assert_discard(status, &["sbw.ratio = 0 is refused"]);
    let status = i.set("sbw.rackBandwidth", -1.0);
    i.assert_discard(status, &["sbw.rackBandwidth = -1 is refused"]);
    let status = i.set_int("sbw.clutch", 3);
    i.assert_discard(status, &["sbw.clutch = 3 is refused"]);
    let status = i.set("rackMotor.peakTorque", -5.0);
    i.assert_discard(status, &["rackMotor.peakTorque = -5 is refused"]);
    let status = i.set("rackMotor.noLoadSpeed", 100.0);
    i.assert_discard(status, &["rackMotor.noLoadSpeed = 100 is refused", "rackMotor.cornerSpeed"]);
    assert_eq!(i.get("rackMotor.noLoadSpeed"), 400.0, "nothing changed");
    let status = i.set_int("assist.type", 3);
    i.assert_discard(status, &["assist.type = 3 is refused with steering.architecture = 1"]);
    let status = i.set("sbw.feelTwistDamping", -0.2);
    i.assert_discard(status, &["sbw.feelTwistDamping = -0.2 is refused", "must not be negative"]);
    assert_eq!(i.get("sbw.feelTwistDamping"), 0.0, "nothing changed");
    i.assert_ok(i.exit(), "out of Initialization Mode");
    i.time = 0.0;
    i.step(H);
    // Tunable: refused the same way while stepping, a value at or above 0 taken.
    let status = i.set("sbw.feelTwistDamping", -1.0);
    i.assert_discard(status, &["sbw.feelTwistDamping = -1 is refused"]);
    assert_eq!(i.get("sbw.feelTwistDamping"), 0.0, "nothing changed");
    i.assert_ok(i.set("sbw.feelTwistDamping", 0.2), "a twist damping");
    assert_eq!(i.get("sbw.feelTwistDamping"), 0.2);
    i.step(H);
}
for_each_standard!(bad_values_are_refused_naming_the_variable: bad_values_are_refused_naming_the_variable);

// Law 3, the map `sbw.ratioTable` names (DESIGN.md 11, issue 17), through the C calls.

/// Law 1 of the sbw-speed preset: its ratios and speeds.
const LAW_1: [(&str, f64); 4] = [("sbw.ratioLow", 9.5), ("sbw.ratioHigh", 14.85), ("sbw.speedLow", 5.0), ("sbw.speedHigh", 25.0)];

/// Law 1's ratio at `v`, written out: the smoothstep of the ratio between the two speeds.
fn law_1_ratio(v: f64) -> f64 {
    let u = ((v - 5.0) / (25.0 - 5.0)).clamp(0.0, 1.0);
    9.5 + (14.85 - 9.5) * u * u * (3.0 - 2.0 * u)
}

/// A map file in a folder of this test's own, named absolute; `text` is its CSV.
fn map_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("steering-ratio-table-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(name);
    std::fs::write(&file, text).unwrap();
    file
}

/// A map equal to law 1 at its grid's speeds: linear in the angle (a law of laws 0 to 2 is),
/// so bilinear interpolation reproduces it exactly at those speeds, up to rounding.
fn law_1_map() -> std::path::PathBuf {
    let speeds = [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 40.0];
    let angles = [0.0, 4.0, 12.0];
    let mut text = String::from("theta/V");
    for v in speeds {
        text += &format!(",{v:?}");
    }
    text += "\n";
    for theta in angles {
        text += &format!("{theta:?}");
        for v in speeds {
            text += &format!(",{:?}", theta / law_1_ratio(v));
        }
        text += "\n";
    }
    map_file("law-1.csv", &text)
}

/// Sets `sbw.ratioTable` to `file`, which must succeed.
#[track_caller]
fn set_ratio_table<S: Standard>(i: &Instance<'_, S>, file: &str) {
    let (vr, text) = (i.fmu.fmu().vr("sbw.ratioTable"), std::ffi::CString::new(file).unwrap());
    i.assert_ok(i.fmu.set_string(i.c, &vr, 1, &text.as_ptr(), 1), "sbw.ratioTable");
}

/// `sbw.ratioTable`'s text as the instance gives it.
fn ratio_table_of<S: Standard>(i: &Instance<'_, S>) -> String {
    let (vr, mut text) = (i.fmu.fmu().vr("sbw.ratioTable"), std::ptr::null());
    i.assert_ok(i.fmu.get_string(i.c, &vr, 1, &mut text, 1), "get sbw.ratioTable");
    unsafe { std::ffi::CStr::from_ptr(text) }.to_str().unwrap().to_string()
}

/// An initialised steer-by-wire instance with law 3 and the map `file`, at `speed`.
fn by_map<'a, S: Standard>(fmu: &'a S, name: &str, file: &str, speed: f64) -> Instance<'a, S> {
    let mut i = Instance::new(fmu, name, false, false);
    i.assert_ok(i.start(0.0), "into Initialization Mode");
    i.assert_ok(i.set_int("steering.architecture", 1), "steering.architecture");
    i.assert_ok(i.set_int("sbw.ratioLaw", 3), "sbw.ratioLaw");
    set_ratio_table(&i, file);
    i.assert_ok(i.set("vehicle.speed", speed), "vehicle.speed");
    i.assert_ok(i.exit(), "out of Initialization Mode");
    i.time = 0.0;
    i
}

/// The wheel angles and the commands a run of `steps` steps gives while the driver weaves.
fn weave<S: Standard>(i: &mut Instance<'_, S>, steps: usize) -> Vec<[f64; 5]> {
    (0..steps)
        .map(|k| {
            let t = k as f64 * H;
            i.assert_ok(i.set("driver.steeringWheelAngle", 1.5 * (std::f64::consts::TAU * 0.5 * t).sin()), "angle");
            i.step(H);
            ["wheel.angleLeft", "wheel.angleRight", "wheel.angleMean", "sbw.roadWheelAngleCommand", "sbw.rackPositionCommand"].map(|n| i.get(n))
        })
        .collect()
}

/// Law 3 with a map equal to law 1 reproduces law 1's wheel angles and commands to 1e-12
/// over a run, at speeds of the map's grid on both sides of the blend and inside it.
fn a_map_equal_to_law_1_reproduces_it<S: Standard>() {
    let fmu = S::load();
    let file = law_1_map();
    for speed in [0.0, 10.0, 20.0, 40.0] {
        let mut law = by_wire(&fmu, "law 1", &[("sbw.ratioLaw", 1)], &[LAW_1[0], LAW_1[1], LAW_1[2], LAW_1[3], ("vehicle.speed", speed)]);
        let mut map = by_map(&fmu, "law 3", file.to_str().unwrap(), speed);
        assert_eq!(ratio_table_of(&map), file.to_str().unwrap());
        let (a, b) = (weave(&mut law, 1500), weave(&mut map, 1500));
        let mut peak: f64 = 0.0;
        for (k, (x, y)) in a.iter().zip(&b).enumerate() {
            for (n, (p, q)) in x.iter().zip(y).enumerate() {
                assert!((p - q).abs() <= 1e-12, "at {speed} m/s, step {k}, output {n}: law 1 {p}, the map {q}");
                peak = peak.max(p.abs());
            }
        }
        assert!(peak > 0.05, "the run steers: {peak}");
    }
}
for_each_standard!(a_map_equal_to_law_1_reproduces_it: a_map_equal_to_law_1_reproduces_it);

/// A map that falls with the angle is refused when initialisation ends, naming the file,
/// the row and the column; a file that is not there is refused naming it.
fn maps_that_cannot_work_are_refused_naming_the_file<S: Standard>() {
    let fmu = S::load();
    let bad = map_file("falls.csv", "theta/V,0,20\n0,0,0\n1,0.1,0.06\n2,0.2,0.05\n");
    let missing = bad.with_file_name("no-such-map.csv");
    for (file, needles) in [
        (&bad, vec![format!("sbw.ratioTable = \"{}\" is refused: the file {}, row 4, column 3", bad.display(), bad.display()), "not monotone in angle".into()]),
        (&missing, vec![format!("sbw.ratioTable = \"{}\" is refused: the file {} cannot be read", missing.display(), missing.display())]),
    ] {
        let i = Instance::new(&fmu, "refused", false, true);
        i.assert_ok(i.start(0.0), "into Initialization Mode");
        i.assert_ok(i.set_int("steering.architecture", 1), "steering.architecture");
        i.assert_ok(i.set_int("sbw.ratioLaw", 3), "sbw.ratioLaw");
        set_ratio_table(&i, file.to_str().unwrap());
        let status = i.exit();
        let needles: Vec<&str> = needles.iter().map(String::as_str).collect();
        i.assert_error(status, &needles);
    }
    // Law 3 without a map names the variable that would give it.
    let i = Instance::new(&fmu, "no map", false, true);
    i.assert_ok(i.start(0.0), "into Initialization Mode");
    i.assert_ok(i.set_int("steering.architecture", 1), "steering.architecture");
    i.assert_ok(i.set_int("sbw.ratioLaw", 3), "sbw.ratioLaw");
    let status = i.exit();
    i.assert_error(status, &["sbw.ratioTable, which names no table"]);
}
for_each_standard!(maps_that_cannot_work_are_refused_naming_the_file: maps_that_cannot_work_are_refused_naming_the_file);

/// A law-3 state carries its map: serialized, the file removed, and restored into another
/// instance (law 0, no map), both step on to the bit and the text is the map's name.
fn a_law_3_state_carries_its_map<S: Standard>() {
    let fmu = S::load();
    let file = map_file(&format!("carried-{}.csv", S::NAME.replace(' ', "")), "theta/V,0,20,40\n0,0,0,0\n1,0.105,0.0667,0.0667\n6,0.63,0.4,0.4\n");
    let mut a = by_map(&fmu, "a", file.to_str().unwrap(), 12.0);
    weave(&mut a, 400);
    let bytes = serialized(&mut a);
    std::fs::remove_file(&file).unwrap();
    let mut b = restored_elsewhere(&fmu, &bytes, a.time);
    assert_eq!(ratio_table_of(&b), file.to_str().unwrap());
    assert_eq!(bits(&a.outputs()), bits(&b.outputs()));
    for k in 0..400 {
        let angle = 2.0 * (k as f64 * 0.01).sin();
        a.assert_ok(a.set("driver.steeringWheelAngle", angle), "angle");
        b.assert_ok(b.set("driver.steeringWheelAngle", angle), "angle");
        a.step(H);
        b.step(H);
        assert_eq!(bits(&a.outputs()), bits(&b.outputs()), "step {k}");
    }
}
for_each_standard!(a_law_3_state_carries_its_map: a_law_3_state_carries_its_map);

/// FMI 3.0 gives law 3 the same run as FMI 2.0, to the bit.
#[test]
fn law_3_is_the_same_in_both_standards() {
    let (two, three) = (Fmu::load(), common::fmi3::Fmu3::load());
    let file = map_file("both.csv", "theta/V,0,20,40\n0,0,0,0\n1,0.105,0.0667,0.0667\n6,0.63,0.4,0.4\n");
    let a = weave(&mut by_map(&two, "fmi2", file.to_str().unwrap(), 15.0), 800);
    let b = weave(&mut by_map(&three, "fmi3", file.to_str().unwrap(), 15.0), 800);
    let bits_of = |runs: &[[f64; 5]]| runs.iter().flat_map(|r| r.map(f64::to_bits)).collect::<Vec<_>>();
    assert_eq!(bits_of(&a), bits_of(&b));
    assert!(a.iter().any(|r| r[2].abs() > 0.05), "the run steers");
}
