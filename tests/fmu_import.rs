//! The built `SteeringSystem.fmu`, driven through an independent importer: the `fmi` crate
//! (v0.8.0) unpacks the archive, parses its modelDescription.xml, loads
//! `binaries/linux64/SteeringSystem.so` and calls it through the FMI 2.0 C API, exactly as a
//! co-simulation master would. Nothing here links the crate's own physics: every expected
//! value is computed in this file from DESIGN.md sections 2-3 (closed-form Cardan and
//! tie-rod geometry, static equilibrium by virtual work), never taken from the model code.
//!
//! Value references are looked up by name in the modelDescription.xml inside the .fmu.
//!
//! Tests:
//! - `angle_ramp_matches_closed_form_kinematics`: slow ramp of the steering-wheel angle to
//!   90 deg; at rest the gear is unstrained, the output angle is the exact double-Cardan
//!   angle, the tie rods keep their length and the wheels show Ackermann steer; with every
//!   feature on too (the Cardan angle then of the lower column, behind the torsion bar).
//! - `torque_mode_equilibrium_obeys_virtual_work`: constant driver torque against constant
//!   kingpin moments; at rest `T_d = -i_u r_p F_ext`; with every feature on the steering
//!   wheel's own balance at rest, `T_d = T_tb`.
//! - `switch_to_hands_off_is_bumpless_and_comes_to_rest`: angle-mode sine (values only,
//!   ramped and held), then release (torque mode, zero torque) at a communication point: no
//!   jump, then rest; with the defaults and with every feature on (the featured instance of
//!   tests/common/featured.rs, the steering wheel released from its torsion bar, DESIGN.md 5).
//! - `two_instances_interleaved_match_solo_runs`: two instances from one import, stepped
//!   alternately with different inputs, reproduce their solo runs bit for bit.
//! - `a_values_only_host_never_sees_the_steering_wheel_run_past_its_command`: a step and
//!   ramps at 1 ms and 0.1 s without input derivatives, held and ramped: no overshoot, the
//!   torque of a held step is the gear's, a ramped step is one step late.
//!
//! The master loop of these tests sets the inputs of a communication point, reads the
//! outputs (the steering-wheel angle has direct feedthrough), then steps.

use std::collections::HashMap;
use std::f64::consts::PI;

mod common;

use common::{featured, Variant};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiImport;

/// Communication step of the tests, s.
const H: f64 = 1e-3;

/// The FMU as imported by the `fmi` crate, with its value references by name.
struct Fmu {
    import: Fmi2Import,
    vrs: HashMap<String, u32>,
}

impl Fmu {
    fn load() -> Fmu {
        let import: Fmi2Import = fmi::import::from_path(common::fmu_path()).expect("the fmi crate imports the FMU");
        let md = import.model_description();
        assert_eq!(md.fmi_version, "2.0");
        assert!(md.co_simulation.is_some(), "a Co-Simulation FMU");
        let vrs = md.get_model_variables().map(|v| (v.name.clone(), v.value_reference)).collect();
        Fmu { import, vrs }
    }

    fn vr(&self, name: &str) -> u32 {
        *self.vrs.get(name).unwrap_or_else(|| panic!("modelDescription.xml has no variable {name}"))
    }

    /// Instantiates, sets `parameters` and `inputs` (Real, by name) and `mode` in
    /// initialisation mode, and leaves initialisation at t = 0.
    fn start(&self, name: &str, mode: i32, values: &[(&str, f64)]) -> Sim<'_> {
        self.start_with(name, mode, &[], values)
    }

    /// [`Self::start`] with Integer parameters set too.
    fn start_with(&self, name: &str, mode: i32, integers: &[(&str, i32)], values: &[(&str, f64)]) -> Sim<'_> {
        self.start_as(name, mode, Variant::Defaults, integers, values)
    }

    /// [`Self::start_with`] as `variant`: for the featured instance and steer-by-wire its
    /// values (tests/common/featured.rs, the boost map by fmi2SetString) first, then the
    /// given ones; the clutched steer-by-wire variant closes its clutch in [`Sim::step`].
    fn start_as(&self, name: &str, mode: i32, variant: Variant, integers: &[(&str, i32)], values: &[(&str, f64)]) -> Sim<'_> {
        let mut instance = self.import.instantiate_cs(name, false, false).expect("fmi2Instantiate");
        Common::setup_experiment(&mut instance, None, 0.0, None).expect("fmi2SetupExperiment");
        Common::enter_initialization_mode(&mut instance).expect("fmi2EnterInitializationMode");
        let mut sim = Sim { fmu: self, instance, time: 0.0, steps: 0, clutch_at: variant.clutch_time() };
        sim.set_mode(mode);
        if let Some(location) = variant.location() {
            let (_, assist_type, _) = featured::FEATURED_LOCATIONS[location];
            Common::set_integer(&mut sim.instance, &[self.vr(featured::FEATURED_TYPE_VARIABLE)], &[assist_type]).expect("assist.type");
            for (n, v) in featured::FEATURED_REALS {
                sim.set(n, v);
            }
            let map = featured::featured_map_at(location);
            Common::set_string(&mut sim.instance, &[self.vr(featured::FEATURED_MAP_VARIABLE)], &[map]).expect("fmi2SetString of the boost map");
        }
        if variant.is_by_wire() {
            let (integers, reals, map) = featured::by_wire_values();
            for (n, v) in integers {
                Common::set_integer(&mut sim.instance, &[self.vr(n)], &[v]).unwrap_or_else(|e| panic!("set {n} = {v}: {e:?}"));
            }
            for (n, v) in reals {
                sim.set(n, v);
            }
            Common::set_string(&mut sim.instance, &[self.vr(featured::FEATURED_MAP_VARIABLE)], &[map]).expect("fmi2SetString of the boost map");
        }
        for &(n, v) in integers {
            let vr = self.vr(n);
            Common::set_integer(&mut sim.instance, &[vr], &[v]).unwrap_or_else(|e| panic!("set {n} = {v}: {e:?}"));
        }
        for &(n, v) in values {
            sim.set(n, v);
        }
        Common::exit_initialization_mode(&mut sim.instance).expect("fmi2ExitInitializationMode");
        sim
    }
}

/// One running instance and its communication time.
struct Sim<'a> {
    fmu: &'a Fmu,
    instance: InstanceCS,
    time: f64,
    steps: u64,
    /// When [`Self::step`] closes `sbw.clutch` (the clutched steer-by-wire variant), until it has.
    clutch_at: Option<f64>,
}

impl Sim<'_> {
    fn set(&mut self, name: &str, value: f64) {
        let vr = self.fmu.vr(name);
        Common::set_real(&mut self.instance, &[vr], &[value]).unwrap_or_else(|e| panic!("set {name} = {value}: {e:?}"));
    }

    fn set_mode(&mut self, mode: i32) {
        let vr = self.fmu.vr("driver.mode");
        Common::set_integer(&mut self.instance, &[vr], &[mode]).unwrap_or_else(|e| panic!("set driver.mode = {mode}: {e:?}"));
    }

    fn get(&mut self, name: &str) -> f64 {
        let vr = self.fmu.vr(name);
        let mut value = [f64::NAN];
        Common::get_real(&mut self.instance, &[vr], &mut value).unwrap_or_else(|e| panic!("get {name}: {e:?}"));
        value[0]
    }

    fn get_all(&mut self, names: &[&str]) -> Vec<f64> {
        let vrs: Vec<u32> = names.iter().map(|n| self.fmu.vr(n)).collect();
        let mut values = vec![f64::NAN; vrs.len()];
        Common::get_real(&mut self.instance, &vrs, &mut values).expect("fmi2GetReal");
        values
    }

    /// One communication step of `H`; the communication point is computed as n * H, the
    /// way masters do.
    fn step(&mut self) {
        if self.clutch_at.is_some_and(|at| self.time >= at - 1e-9) {
            Common::set_integer(&mut self.instance, &[self.fmu.vr("sbw.clutch")], &[1]).expect("sbw.clutch");
            self.clutch_at = None;
        }
        self.instance.do_step(self.time, H, true).unwrap_or_else(|e| panic!("fmi2DoStep at t = {}: {e:?}", self.time));
        self.steps += 1;
        self.time = self.steps as f64 * H;
    }
}

impl Drop for Sim<'_> {
    fn drop(&mut self) {
        // fmi2Terminate is allowed from stepComplete only; the fmi crate frees the instance.
        let _ = Common::terminate(&mut self.instance);
    }
}

fn deg(x: f64) -> f64 {
    x * PI / 180.0
}

/// The `x` in [`low`, `high`] where the rising `f` reaches `value`, by bisection to the last bit.
fn invert(f: impl Fn(f64) -> f64, value: f64, mut low: f64, mut high: f64) -> f64 {
    for _ in 0..200 {
        let middle = 0.5 * (low + high);
        if f(middle) < value {
            low = middle;
        } else {
            high = middle;
        }
    }
    0.5 * (low + high)
}

// ---------------------------------------------------------------------------------------
// Independent truths (DESIGN.md 2.1 and 2.3), written from the formulas, not the model code
// ---------------------------------------------------------------------------------------

/// `principal + k pi` closest to `reference`: the continuous branch of an `atan`.
fn unwrap(reference: f64, principal: f64) -> f64 {
    principal + PI * ((reference - principal) / PI).round()
}

/// Output-shaft angle of the double Cardan joint relative to straight ahead, from the
/// textbook tangent relations: tan(phi) = tan(theta)/cos(beta1),
/// tan(theta3) = cos(beta2) tan(phi + alpha - psi), theta = theta_sw + theta0,
/// theta_o = theta3(theta_sw + theta0) - theta3(theta0). Each `atan` is unwrapped to the
/// branch next to its argument angle (phi next to theta, theta3 next to phi + delta): the
/// corrections stay far below 90 deg for bend angles of 20 and 30 deg.
fn cardan_output_angle(theta_sw: f64, beta1: f64, beta2: f64, alpha: f64, psi: f64, theta0: f64) -> f64 {
    let theta3 = |theta: f64| {
        let phi = unwrap(theta, (theta.tan() / beta1.cos()).atan());
        let x = phi + alpha - psi;
        unwrap(x, (beta2.cos() * x.tan()).atan())
    };
    theta3(theta_sw + theta0) - theta3(theta0)
}

/// The planar tie-rod linkage of DESIGN.md 2.3 (x forward, y left, origin midway between
/// the kingpins): the lengths of both tie rods when the arms are turned by the given wheel
/// angles and the rack stands at `s`.
struct Linkage {
    n: f64,
    p: f64,
    d: f64,
    q: f64,
    gamma0: f64,
}

impl Linkage {
    /// Arm tip of the side `side` (+1 left, -1 right) turned by `delta` (positive = steer
    /// left = counter-clockwise seen from above) about its kingpin at (0, side n/2). At
    /// straight ahead the arm points back and inward, to (-q sin g0, side (n/2 - q cos g0)).
    fn arm_tip(&self, side: f64, delta: f64) -> (f64, f64) {
        let (ax, ay) = (-self.q * self.gamma0.sin(), -side * self.q * self.gamma0.cos());
        let (s, c) = delta.sin_cos();
        (c * ax - s * ay, side * self.n / 2.0 + s * ax + c * ay)
    }

    /// Rack inner joint of the side at rack position `s`: (-d, side p/2 - s); positive rack
    /// travel (steer left) moves the rack toward -y.
    fn rack_joint(&self, side: f64, s: f64) -> (f64, f64) {
        (-self.d, side * self.p / 2.0 - s)
    }

    fn tie_rod_length(&self, side: f64, delta: f64, s: f64) -> f64 {
        let (tx, ty) = self.arm_tip(side, delta);
        let (jx, jy) = self.rack_joint(side, s);
        (tx - jx).hypot(ty - jy)
    }
}

// ---------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------

/// With the defaults, with every feature on and in steer-by-wire: the kinematics are exact
/// whatever moves the chain (with the column cut the rack moves it, and the wheels stand
/// where the ratio law puts them; clutched mid-run the column moves it through the offset).
#[test]
fn angle_ramp_matches_closed_form_kinematics() {
    for variant in Variant::ALL {
        angle_ramp_as(variant);
    }
}

fn angle_ramp_as(variant: Variant) {
    let fmu = Fmu::load();
    // A torsion bar, frictions, and with steer-by-wire the rack loop: slower to settle.
    let featured = variant.has_torsion_bar();
    // DESIGN.md defaults, except a phase and a plane angle so that delta = alpha - psi
    // takes part in the closed form.
    let (beta1, beta2, alpha, psi, theta0) = (deg(20.0), deg(30.0), deg(35.0), deg(10.0), deg(60.0));
    let (r_p, n, p, d, q, j) = (0.00875, 1.40, 0.72, 0.14, 0.14, 0.305);
    let mut sim = fmu.start_as(
        "ramp",
        1,
        variant,
        &[],
        &[
            ("cardan.bendAngle1", beta1),
            ("cardan.bendAngle2", beta2),
            ("cardan.phaseAngle", alpha),
            ("cardan.planeAngle", psi),
            ("cardan.initialAngle", theta0),
            ("gear.pinionRadius", r_p),
            ("linkage.kingpinDistance", n),
            ("linkage.rackLength", p),
            ("linkage.rackOffset", d),
            ("linkage.armLength", q),
            ("linkage.tieRodLength", j),
            ("kingpin.momentLeft", 0.0),
            ("kingpin.momentRight", 0.0),
            ("driver.steeringWheelAngle", 0.0),
        ],
    );
    let end = deg(90.0);
    // 0 -> 90 deg over 2 s, then 0.5 s at 90 deg (2 s with every feature on: the assisted
    // chain settles into its friction more slowly, still at 5e-7 m/s after 0.5 s, below 1e-10
    // m/s after 1 s). The input is set at each communication
    // point before the step (and before reading, for the direct feedthrough of the angle).
    let ramp = |t: f64| end * (t / 2.0).min(1.0);
    let hold = if featured { 2.0 } else { 0.5 };
    for _ in 0..(2000 + (hold * 1000.0) as usize) {
        let t = sim.time;
        sim.set("driver.steeringWheelAngle", ramp(t));
        sim.step();
    }
    sim.set("driver.steeringWheelAngle", end);
    assert!((sim.time - 2.0 - hold).abs() < 1e-12);

    let theta_sw = sim.get("steeringWheel.angle");
    assert_eq!(theta_sw, end, "in angle mode the steering wheel shows the prescribed angle");
    assert!(sim.get("steeringWheel.speed").abs() < 1e-12, "constant input: zero speed");

    // Gear unstrained at rest without kingpin moments: s = r_p theta_o (with every feature
    // on the frictions hold the rack where it stopped, within the gear's lash: no such truth).
    // With the column cut the joints ride on the rack: their output shaft is the pinion.
    let s = sim.get("rack.position");
    let theta_o = sim.get("cardan.outputAngle");
    let r_p_reported = sim.get("gear.pinionRadius");
    assert_eq!(r_p_reported, r_p);
    if !featured || variant == Variant::ByWire {
        assert!((s - r_p_reported * theta_o).abs() < 1e-9, "rack {s} m vs r_p theta_o = {} m", r_p * theta_o);
    }
    if variant == Variant::ByWire {
        // The speed-dependent law at standstill: its low-speed ratio, written out from the
        // preset (modelDescription/presets.rs), the rack on its command.
        let low = featured::by_wire_values().1.iter().find(|(n, _)| *n == "sbw.ratioLow").unwrap().1;
        let mean = sim.get("wheel.angleMean");
        println!("{variant:?}, at rest at 90 deg: ratio {:.12} (law {low}), tracking error {:.1e} m", end / mean, sim.get("sbw.trackingError"));
        assert!((end / mean - low).abs() < 1e-9 * low, "steering-wheel angle over mean wheel angle {} vs the law's {low}", end / mean);
    }
    assert!(sim.get("rack.velocity").abs() < 1e-9, "{variant:?}: at rest, rack.velocity = {}", sim.get("rack.velocity"));

    // Exact double-Cardan output angle, computed here, of the chain's input shaft: the
    // steering wheel on a rigid column (the defaults), or with assist the lower column that
    // the torsion bar turns (DESIGN.md 5), a twist behind the wheel.
    // Clutched, the joints' input is the lower column's angle less the offset the clutch took;
    // with the column cut it is the chain's inverse of the pinion, found here by bisection on
    // the closed form (the closed form then checks the FMU's intermediate shaft).
    let theta_in = match variant {
        Variant::ByWire => invert(|theta| cardan_output_angle(theta, beta1, beta2, alpha, psi, theta0), theta_o, -PI, PI),
        Variant::ByWireClutched => sim.get("column.angle") - sim.get("sbw.clutchOffset"),
        _ if featured => sim.get("column.angle"),
        _ => theta_sw,
    };
    if variant == Variant::ByWire {
        let phi = unwrap(theta_in + theta0, ((theta_in + theta0).tan() / beta1.cos()).atan()) - unwrap(theta0, (theta0.tan() / beta1.cos()).atan());
        let shown = sim.get("cardan.intermediateAngle");
        println!("{variant:?}: the joints' intermediate shaft {shown:.12} rad, closed form {phi:.12} rad");
        assert!((shown - phi).abs() < 1e-9, "cardan.intermediateAngle {shown} vs closed form {phi}");
    }
    if featured {
        let twist = theta_sw - sim.get("column.angle");
        println!("{variant:?}, at rest at 90 deg: the lower column {twist:.3e} rad behind the steering wheel");
        assert!(twist.abs() > 1e-4, "the torsion bar is twisted at rest: {twist} rad");
    }
    let expected = cardan_output_angle(theta_in, beta1, beta2, alpha, psi, theta0);
    assert!((theta_o - expected).abs() < 1e-12, "{variant:?}: cardan.outputAngle {theta_o} vs closed form {expected}");
    // Sanity of the truth itself: near a quarter turn, but not equal to it (with the column cut
    // the pinion turns with the law's quicker ratio, about 1.6 times as far).
    if variant != Variant::ByWire {
        assert!((expected - end).abs() > 1e-3 && (expected - end).abs() < deg(10.0), "{expected}");
    }

    // Ackermann: steering left, the inner (left) wheel steers more than the outer one.
    let (left, right) = (sim.get("wheel.angleLeft"), sim.get("wheel.angleRight"));
    assert!(left > right && right > 0.0, "Ackermann, steer left: left {left} > right {right} > 0");
    let mean = sim.get("wheel.angleMean");
    assert!((mean - 0.5 * (left + right)).abs() < 1e-15);

    // Closed-form tie-rod geometry with the reported base angle and wheel angles.
    let linkage = Linkage { n, p, d, q, gamma0: sim.get("linkage.baseAngle") };
    assert!((linkage.gamma0 - deg(75.5)).abs() < deg(0.05), "DESIGN.md: about 75.5 deg, got {}", linkage.gamma0);
    for side in [1.0, -1.0] {
        let at_centre = linkage.tie_rod_length(side, 0.0, 0.0);
        assert!((at_centre - j).abs() < 1e-9, "the base angle closes the trapezoid: {at_centre} vs {j}");
    }
    let length_left = linkage.tie_rod_length(1.0, left, s);
    assert!((length_left - j).abs() < 1e-9, "left tie rod {length_left} m vs linkage.tieRodLength {j} m");
    let length_right = linkage.tie_rod_length(-1.0, right, s);
    assert!((length_right - j).abs() < 1e-9, "right tie rod {length_right} m vs {j} m");
    assert_eq!(sim.get("linkage.tieRodLength"), j);
}

/// With the defaults, and with every feature on, where the assist, the motor and the
/// frictions share the load past the torsion bar, so only the steering wheel's own balance
/// is a closed-form truth at rest; in steer-by-wire also the hand-wheel motor's hold on the
/// lower column and the law's ratio (clutched mid-run: as the featured instance).
#[test]
fn torque_mode_equilibrium_obeys_virtual_work() {
    for variant in Variant::ALL {
        torque_mode_equilibrium_as(variant);
    }
}

fn torque_mode_equilibrium_as(variant: Variant) {
    let fmu = Fmu::load();
    let torque = 2.0;
    let mut sim = fmu.start_as(
        "torque",
        2,
        variant,
        &[],
        &[("driver.steeringWheelTorque", torque), ("kingpin.momentLeft", -20.0), ("kingpin.momentRight", -12.0)],
    );
    // The moments outweigh 2 N.m at straight ahead, so the wheel settles somewhat to the
    // right, where the linkage and shaft ratios balance them. The only "stiffness" holding
    // that rest position is the variation of those ratios, so the last creep dies out
    // slowly: after 30 s the speeds are tiny but not zero, hence the tolerances below.
    for _ in 0..30_000 {
        sim.step();
    }
    let [t_d, i_u, r_p, force, speed, rack_velocity, gear_torque] = sim
        .get_all(&[
            "steeringWheel.torque",
            "ratio.shaft",
            "gear.pinionRadius",
            "rack.force",
            "steeringWheel.speed",
            "rack.velocity",
            "pinion.torque",
        ])
        .try_into()
        .unwrap();
    assert_eq!(t_d, torque, "in torque mode steeringWheel.torque is the applied torque");
    assert!(speed.abs() < 1e-6, "{variant:?}, at rest: steeringWheel.speed = {speed}");
    assert!(rack_velocity.abs() < 1e-8, "{variant:?}, at rest: rack.velocity = {rack_velocity}");
    if variant == Variant::ByWire {
        // The steering wheel at rest on the torsion bar, which carries T_d; the hand-wheel
        // motor holds the lower column against it (its friction aside), and the rack stands
        // where the law puts it: at standstill the low-speed ratio.
        let [bar, hand, friction, mean, angle, error] =
            sim.get_all(&["torsionBar.torque", "assist.torque", "column.frictionTorque", "wheel.angleMean", "steeringWheel.angle", "sbw.trackingError"]).try_into().unwrap();
        let low = featured::by_wire_values().1.iter().find(|(n, _)| *n == "sbw.ratioLow").unwrap().1;
        println!("{variant:?}, at rest: torsionBar.torque {bar} N.m for T_d = {torque} N.m, the hand-wheel motor {hand} N.m, ratio {}, angle {angle} mean {mean} error {error}", angle / mean);
        assert!(((bar - torque) / torque).abs() < 1e-6, "T_d = {torque} vs T_tb = {bar}");
        assert!((hand + bar).abs() <= friction + 1e-6, "the hand-wheel motor {hand} N.m holds the bar's {bar} N.m");
        assert!(error.abs() < 1e-9, "the rack where the command puts it: error {error}");
        // The command is the law's ratio exactly. With the presets' light feel at standstill (its
        // rack share 0.037, no centring) 2 N.m against these moments turns the hand wheel past
        // the law's full lock, where the virtual end stop holds it: the rack then stands at its
        // travel (the position command clamped there, tracked to the error above), the wheels
        // short of the command.
        let command = sim.get_all(&["sbw.roadWheelAngleCommand"])[0];
        assert!((angle / command - low).abs() < 1e-6 * low, "the law's ratio {} vs {low}", angle / command);
        let at_command = (mean - command).abs() < 1e-9;
        let at_lock = mean < command && sim.get_all(&["sbw.rackPositionCommand"])[0].abs() > 0.0;
        println!("{variant:?}: wheels at the command {at_command}, at full lock {at_lock}");
        assert!(at_command || at_lock, "the wheels {mean} rad for the command {command} rad");
        return;
    }
    if variant.has_torsion_bar() {
        // The steering wheel at rest on the torsion bar (DESIGN.md 5):
        // J_sw omega_sw_dot = T_d - c_sw omega_sw - T_tb = 0, so the bar carries T_d; the
        // assist carries a share of the rest of the chain's load.
        let [bar, assist] = sim.get_all(&["torsionBar.torque", "assist.torque"]).try_into().unwrap();
        println!("{variant:?}, at rest: torsionBar.torque {bar} N.m for T_d = {torque} N.m, assist {assist} N.m");
        assert!(((bar - torque) / torque).abs() < 1e-6, "T_d = {torque} vs T_tb = {bar}");
        assert!(assist * torque > 0.0 && assist.abs() > 0.1, "the assist helps: {assist} N.m");
        return;
    }
    // Virtual work through the lossless chain at rest: T_d dtheta = -F_ext ds with
    // ds = r_p i_u dtheta (the gear spring is in equilibrium, so it transmits).
    let balance = -i_u * r_p * force;
    assert!(((balance - torque) / torque).abs() < 1e-6, "T_d = {torque} vs -i_u r_p F_ext = {balance}");
    // And the steering wheel alone at rest: T_d = i_u T_g.
    assert!(((i_u * gear_torque - torque) / torque).abs() < 1e-6, "T_d = {torque} vs i_u T_g = {}", i_u * gear_torque);
}

/// Outputs compared across the switch.
const SWITCH_OUTPUTS: [&str; 10] = [
    "steeringWheel.angle",
    "steeringWheel.speed",
    "wheel.angleLeft",
    "wheel.angleRight",
    "wheel.angleMean",
    "pinion.torque",
    "ratio.shaft",
    "rack.velocity",
    "ratio.linkage",
    "torsionBar.torque",
];

struct Snapshot {
    angle: f64,
    speed: f64,
    left: f64,
    right: f64,
    mean: f64,
    gear_torque: f64,
    shaft_ratio: f64,
    rack_velocity: f64,
    linkage_ratio: f64,
    bar_torque: f64,
}

fn snapshot(sim: &mut Sim) -> Snapshot {
    let [angle, speed, left, right, mean, gear_torque, shaft_ratio, rack_velocity, linkage_ratio, bar_torque] =
        sim.get_all(&SWITCH_OUTPUTS).try_into().unwrap();
    Snapshot { angle, speed, left, right, mean, gear_torque, shaft_ratio, rack_velocity, linkage_ratio, bar_torque }
}

/// The angle ramped over each step (the default) and held (driver.angleInterpolation 0),
/// with the defaults, with every feature on and in steer-by-wire (the column cut, and
/// clutched mid-run).
#[test]
fn switch_to_hands_off_is_bumpless_and_comes_to_rest() {
    for variant in Variant::ALL {
        for interpolation in [1, 0] {
            release_from_a_values_only_sine(variant, interpolation);
        }
    }
}

fn release_from_a_values_only_sine(variant: Variant, interpolation: i32) {
    let fmu = Fmu::load();
    let amplitude = deg(20.0);
    let sine = |t: f64| amplitude * (2.0 * PI * t).sin();
    let mut sim = fmu.start_as("switch", 1, variant, &[("driver.angleInterpolation", interpolation)], &[("driver.steeringWheelAngle", 0.0)]);
    let (j_sw, c_sw) = (sim.get("steeringWheel.inertia"), sim.get("steeringWheel.damping"));
    let featured = variant.has_torsion_bar();

    // 1 s of angle input. At each communication point: set the input, read, step.
    let mut previous = None;
    while sim.steps < 1000 {
        let t = sim.time;
        sim.set("driver.steeringWheelAngle", sine(t));
        if sim.steps == 999 {
            previous = Some(snapshot(&mut sim));
        }
        sim.step();
    }
    let previous = previous.unwrap();
    sim.set("driver.steeringWheelAngle", sine(sim.time));
    let before = snapshot(&mut sim);
    // A values-only host (DESIGN.md 3.1): held, the angle stands still at the communication
    // point; ramped, the wheel turns at the last step's ramp, between the values set two and
    // one steps ago: the sine's slope 1.5 steps back, to its curvature over two steps.
    if interpolation == 0 {
        assert_eq!(before.speed, 0.0, "the held angle input has no speed");
    } else {
        let slope = amplitude * 2.0 * PI * (2.0 * PI * (sim.time - 1.5 * H)).cos();
        let curvature = amplitude * (2.0 * PI).powi(2);
        assert!((before.speed - slope).abs() <= curvature * 2.0 * H, "ramp speed {} vs the sine's {slope}", before.speed);
        assert!((before.angle - sine(sim.time - H)).abs() <= 1e-15, "the wheel is a step behind: {}", before.angle);
    }

    // Hands off at t = 1 s: torque input, zero torque.
    sim.set_mode(2);
    sim.set("driver.steeringWheelTorque", 0.0);
    sim.step();
    let after = snapshot(&mut sim);

    // Released from rest, the wheel is driven by J_sw alpha = T_d - c_sw omega - i_u T_g
    // with T_d = 0, evaluated with the shaft ratio and gear torque shown just before the
    // switch (with assist the steering wheel is its own body on the torsion bar:
    // J_sw alpha = T_d - c_sw omega - T_tb, the bar's torque shown). Over one 1 ms step those
    // change by well under half (the fastest mode of the system, rack on the gear
    // compliance, is near 200 rad/s, so about 20 % per step; the steering wheel on the
    // boosted bar about 54 rad/s), hence the factor 1.5: the angle moves by at most
    // alpha H^2 / 2, the speed by alpha H.
    let reaction = if featured { before.bar_torque } else { before.shaft_ratio * before.gear_torque };
    let release_acceleration = (0.0 - c_sw * before.speed - reaction) / j_sw;
    assert!(release_acceleration.abs() > 1.0, "the release is a real change of acceleration: {release_acceleration}");
    // Beyond the motion at the speed it had: d_angle = omega H + alpha H^2 / 2.
    let d_angle = after.angle - before.angle - before.speed * H;
    let angle_bound = 1.5 * 0.5 * H * H * release_acceleration.abs();
    assert!(d_angle.abs() <= angle_bound, "angle jumps by {d_angle} rad at the switch (bound {angle_bound})");
    assert!(d_angle * release_acceleration >= 0.0, "the wheel starts the way the gear pulls it");
    let d_speed = after.speed - before.speed;
    let speed_bound = 1.5 * H * release_acceleration.abs();
    assert!(d_speed.abs() <= speed_bound, "speed jumps by {d_speed} rad/s at the switch; the bound is {speed_bound}");

    // The wheels (driven by the rack, a state in both modes) move by about one step's
    // worth of motion: no more than 1.5 times their motion over the step before.
    for (what, b, p, a) in [
        ("wheel.angleLeft", before.left, previous.left, after.left),
        ("wheel.angleRight", before.right, previous.right, after.right),
        ("wheel.angleMean", before.mean, previous.mean, after.mean),
    ] {
        let (step_before, step_after) = (b - p, a - b);
        assert!(
            step_after.abs() <= 1.5 * step_before.abs() + 1e-9,
            "{what} moves by {step_after} rad in the first step after the switch, {step_before} in the step before"
        );
    }
    // The mean wheel angle moves by about rack velocity times linkage ratio times h.
    let expected_mean_step = before.rack_velocity * before.linkage_ratio * H;
    assert!(
        (after.mean - before.mean).abs() <= 1.5 * expected_mean_step.abs() + 1e-9,
        "mean wheel angle moves by {} rad; s_dot ddelta_m/ds h = {expected_mean_step}",
        after.mean - before.mean
    );

    // Hands off, no kingpin moments: the dampings bring everything to rest within 5 s.
    while sim.steps < 6000 {
        sim.step();
    }
    let (speed, rack_velocity) = (sim.get("steeringWheel.speed"), sim.get("rack.velocity"));
    println!(
        "{variant:?}, interpolation {interpolation}: at the release the angle is off by {d_angle:.2e} rad (bound {angle_bound:.2e}), \
         the speed by {d_speed:.2e} rad/s (bound {speed_bound:.2e}); 5 s later {speed:.1e} rad/s, rack {rack_velocity:.1e} m/s"
    );
    assert!(speed.abs() < 1e-6, "at rest 5 s after release: steeringWheel.speed = {speed}");
    assert!(rack_velocity.abs() < 1e-8, "at rest 5 s after release: rack.velocity = {rack_velocity}");
    if !featured {
        // (With every feature on the frictions hold the rest wherever it came, the lash
        // leaves the gear free within its play, and the ratio varies along the rack.)
        let (s, theta_o, r_p) = (sim.get("rack.position"), sim.get("cardan.outputAngle"), sim.get("gear.pinionRadius"));
        assert!((s - r_p * theta_o).abs() < 1e-9, "at rest without moments the gear is unstrained");
    }
}

/// Every Real output of a run, as bit patterns, one row per communication point.
fn record(sim: &mut Sim, names: &[&str]) -> Vec<u64> {
    sim.get_all(names).into_iter().map(f64::to_bits).collect()
}

fn all_outputs(fmu: &Fmu) -> Vec<&str> {
    fmu.import
        .model_description()
        .get_model_variables()
        .filter(|v| v.causality == fmi::fmi2::schema::Causality::Output)
        .map(|v| v.name.as_str())
        .collect()
}

/// Instance A: angle input, a 2 Hz sine with kingpin moments that follow it.
fn inputs_a(sim: &mut Sim) {
    let t = sim.time;
    let angle = deg(30.0) * (2.0 * PI * 2.0 * t).sin();
    sim.set("driver.steeringWheelAngle", angle);
    sim.set("kingpin.momentLeft", -40.0 * angle);
    sim.set("kingpin.momentRight", -30.0 * angle);
}

/// Instance B: torque input, a 1.5 Hz torque sine, other parameters.
fn inputs_b(sim: &mut Sim) {
    let t = sim.time;
    sim.set("driver.steeringWheelTorque", 3.0 * (2.0 * PI * 1.5 * t).sin());
    sim.set("kingpin.momentLeft", -5.0);
    sim.set("kingpin.momentRight", -8.0);
}

const A_START: &[(&str, f64)] = &[("cardan.phaseAngle", 0.4)];
const B_START: &[(&str, f64)] = &[("gear.stiffness", 90.0), ("cardan.initialAngle", 0.2), ("driver.steeringWheelAngle", 0.1)];
const INTERLEAVED_STEPS: u64 = 2000;

#[test]
fn two_instances_interleaved_match_solo_runs() {
    let fmu = Fmu::load();
    let names = all_outputs(&fmu);
    assert!(names.len() >= 18, "{names:?}");

    let solo = |name: &str, mode: i32, start: &[(&str, f64)], inputs: fn(&mut Sim)| {
        let mut sim = fmu.start(name, mode, start);
        let mut rows = Vec::new();
        while sim.steps < INTERLEAVED_STEPS {
            inputs(&mut sim);
            rows.push(record(&mut sim, &names));
            sim.step();
        }
        rows.push(record(&mut sim, &names));
        rows
    };
    let solo_a = solo("a", 1, A_START, inputs_a);
    let solo_b = solo("b", 2, B_START, inputs_b);
    assert_ne!(solo_a.last(), solo_b.last(), "the two runs differ");

    // Both alive at once from the same import, stepped alternately.
    let mut a = fmu.start("a", 1, A_START);
    let mut b = fmu.start("b", 2, B_START);
    let (mut rows_a, mut rows_b) = (Vec::new(), Vec::new());
    while a.steps < INTERLEAVED_STEPS {
        inputs_a(&mut a);
        inputs_b(&mut b);
        rows_b.push(record(&mut b, &names));
        rows_a.push(record(&mut a, &names));
        a.step();
        b.step();
    }
    rows_a.push(record(&mut a, &names));
    rows_b.push(record(&mut b, &names));
    for (k, (x, y)) in rows_a.iter().zip(&solo_a).enumerate() {
        assert_eq!(x, y, "instance a differs from its solo run at step {k}");
    }
    for (k, (x, y)) in rows_b.iter().zip(&solo_b).enumerate() {
        assert_eq!(x, y, "instance b differs from its solo run at step {k}");
    }
    assert_eq!((rows_a.len(), rows_b.len()), (solo_a.len(), solo_b.len()));
}

/// A host that sends values only (no input derivatives, as the fmi crate and
/// fmpy.simulate_fmu do) with driver.angleInterpolation 0 gets a zero-order hold (DESIGN.md
/// 3.1): a step in the command is a step and the end of a ramp is its end, at any
/// communication step. Nothing reported runs past the command, and the torque after a held
/// step is the gear's, with no inertia or damping term from an invented steering-wheel
/// speed. With the default ramp the same holds a step later: the wheel reaches each value
/// at the end of the step after it was set, never beyond it.
#[test]
fn a_values_only_host_never_sees_the_steering_wheel_run_past_its_command() {
    let fmu = Fmu::load();
    let command = deg(25.0);
    let hold = [("driver.angleInterpolation", 0)];
    let step_output = fmu.start("probe", 1, &[("driver.steeringWheelAngle", command)]).get("cardan.outputAngle").abs();
    let mut sim = fmu.start_with("step", 1, &hold, &[("driver.steeringWheelAngle", 0.0)]);
    let (k_g, c_g, r_p) = (sim.get("gear.stiffness"), sim.get("gear.damping"), sim.get("gear.pinionRadius"));
    let (mut peak_angle, mut peak_torque) = (0.0f64, 0.0f64);
    while sim.steps < 500 {
        let angle = if sim.steps >= 100 { command } else { 0.0 };
        sim.set("driver.steeringWheelAngle", angle);
        let [shown, speed, torque, i_u, gear_torque, output_angle, rack_velocity] = sim
            .get_all(&["steeringWheel.angle", "steeringWheel.speed", "steeringWheel.torque", "ratio.shaft", "pinion.torque",
                "cardan.outputAngle", "rack.velocity"])
            .try_into()
            .unwrap();
        assert_eq!((shown, speed), (angle, 0.0), "the held command, at rest, at step {}", sim.steps);
        // T_sw = J_sw alpha + c_sw omega + i_u T_g with alpha = omega = 0 held.
        assert!((torque - i_u * gear_torque).abs() <= 1e-12 * torque.abs(), "{torque} vs {}", i_u * gear_torque);
        // The gear winds up at most by the output-shaft angle the step commands.
        let bound = k_g * output_angle.abs().max(step_output) + c_g * rack_velocity.abs() / r_p;
        assert!(gear_torque.abs() <= bound, "gear torque {gear_torque} above {bound} at step {}", sim.steps);
        peak_angle = peak_angle.max(shown);
        peak_torque = peak_torque.max(torque.abs());
        sim.step();
    }
    assert_eq!(peak_angle, command, "the step never overshoots");
    assert!(peak_torque > 1.0, "the held step winds the gear up: {peak_torque} N.m");

    // The same step ramped: a step's delay, then the command exactly, never more.
    let mut sim = fmu.start("step-ramped", 1, &[("driver.steeringWheelAngle", 0.0)]);
    let mut peak_angle = 0.0f64;
    while sim.steps < 500 {
        let angle = if sim.steps >= 100 { command } else { 0.0 };
        sim.set("driver.steeringWheelAngle", angle);
        let (shown, speed) = (sim.get("steeringWheel.angle"), sim.get("steeringWheel.speed"));
        let (late, later) = (if sim.steps >= 101 { command } else { 0.0 }, if sim.steps == 101 { command / H } else { 0.0 });
        // The ramp's speed over the step's size as the FMU counts it (end - start), to rounding.
        assert!(shown == late && (speed - later).abs() <= 1e-12 * later, "a step behind the command at step {}: {shown}, {speed}", sim.steps);
        peak_angle = peak_angle.max(shown);
        sim.step();
    }
    assert_eq!(peak_angle, command, "the ramped step never overshoots");

    // A ramp to 90 deg over 0.5 s, then held, at 1 ms and at 0.1 s communication steps,
    // held and ramped.
    for interpolation in [0, 1] {
        for (h, name) in [(H, "ramp-1ms"), (0.1, "ramp-100ms")] {
            let mut sim = fmu.start_with(name, 1, &[("driver.angleInterpolation", interpolation)], &[("driver.steeringWheelAngle", 0.0)]);
            let mut peak = f64::NEG_INFINITY;
            for k in 0..=(1.0 / h).round() as usize {
                let t = k as f64 * h;
                sim.set("driver.steeringWheelAngle", deg(90.0) * (t / 0.5).min(1.0));
                peak = peak.max(sim.get("steeringWheel.angle"));
                sim.instance.do_step(t, h, true).expect("fmi2DoStep");
                peak = peak.max(sim.get("steeringWheel.angle"));
            }
            assert!(peak <= deg(90.0), "{name}: steering wheel at {} deg, past the 90 deg commanded", peak.to_degrees());
            assert_eq!(peak, deg(90.0), "{name}, interpolation {interpolation}: the ramp reaches its end");
        }
    }
}
