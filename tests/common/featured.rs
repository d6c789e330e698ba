//! The featured instance, every feature on: the Real parameters and inputs that put every
//! steering-feel feature on beside the assist (on the column or on the pinion, with that
//! preset's boost map, at 80 km/h, with active damping and return; friction at column and
//! rack, a variable-ratio rack on the compliant gear) and every part of the assist actuator
//! (a compliant motor gear with lash and load friction, the torque sensor's filter, the
//! controller's derivative term, the torsion bar's stop within reach, the gear's lash).
//!
//! Steer-by-wire is a variant of its own beside it: a preset of modelDescription/presets.rs
//! by name ([`BY_WIRE_PRESET`]), run with the column cut and with the clutch closed mid-run
//! at [`BY_WIRE_CLUTCH_TIME`].
//!
//! One list for every user: the tests (`common::featured`, and the Python tests and
//! tests/win64/run.sh read the same list from this file, see tests/python/featured.py),
//! benches/do_step.rs and examples/step_driver.rs (both by `#[path]`). It depends on
//! nothing but std (and the presets' plain data), so that each can include it.

/// Where the featured instance's assist acts, each with its preset's boost map: (name,
/// `assist.type`, the map relative to the repository). The column is the featured instance
/// of the benches and the example; the tests run every location.
pub const FEATURED_LOCATIONS: [(&str, i32, &str); 2] = [
    ("column", 1, "resources/boost/column-eps.csv"),
    ("pinion", 2, "resources/boost/pinion-eps.csv"),
];

/// The Integer parameter that places the assist (set before initialisation ends).
pub const FEATURED_TYPE_VARIABLE: &str = "assist.type";

/// The String parameter that names the boost map (fmi2SetString before initialisation ends).
pub const FEATURED_MAP_VARIABLE: &str = "assist.boostTable";

/// The absolute path of the boost map of [`FEATURED_LOCATIONS`]`[location]`,
/// NUL-terminated for fmi2SetString (absolute: the benches' instances have no resources
/// folder).
pub fn featured_map_at(location: usize) -> std::ffi::CString {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(FEATURED_LOCATIONS[location].2);
    std::ffi::CString::new(path.to_str().expect("a UTF-8 checkout path")).unwrap()
}

/// The column's map, the featured instance of the benches.
pub fn featured_map() -> std::ffi::CString {
    featured_map_at(0)
}

/// (variable, value in its SI unit) set before initialisation ends.
pub const FEATURED_REALS: [(&str, f64); 17] = [
    ("column.frictionTorque", 0.5),
    ("rack.frictionForce", 250.0),
    ("assist.activeDamping", 0.3),
    ("assist.activeReturn", 2.0),
    ("gear.pinionRadiusEnd", 0.0065),
    // The ratio blends from 2 mm of rack travel to 12 mm (about 13 deg to 80 deg of steering),
    // so that the tests' manoeuvres cross it (the defaults, 20 to 50 mm, are beyond them).
    ("gear.variableRatioStart", 0.002),
    ("gear.variableRatioEnd", 0.012),
    ("vehicle.speed", 80.0 / 3.6),
    ("motor.gearStiffness", 3000.0),
    ("motor.gearLash", 0.002),
    ("motor.gearFriction", 0.2),
    ("motor.gearEfficiency", 0.9),
    ("torqueSensor.timeConstant", 0.002),
    ("assist.torqueDerivativeTime", 0.01),
    ("torsionBar.damping", 0.05),
    ("torsionBar.maxTwist", 0.05),
    ("gear.lash", 0.002),
];

/// The steer-by-wire variant of every whole-FMU property: this preset of
/// modelDescription/presets.rs (the speed-dependent law on the column-EPS car, its boost
/// map for the hand-wheel motor once clutched), at the preset's own vehicle speed unless a
/// test sets one.
#[allow(dead_code)] // the tests use it; the benches and the example time their own instance
pub const BY_WIRE_PRESET: &str = "sbw-speed";

/// When the clutched steer-by-wire variant closes `sbw.clutch` (s): mid-run, after the rack
/// loop and the feel have carried the car with the column cut for a while, and before any
/// property saves a state (the earliest at 0.2 s), so that a restored state carries it.
#[allow(dead_code)] // the tests use it; the benches and the example time their own instance
pub const BY_WIRE_CLUTCH_TIME: f64 = 0.1;

/// The preset's variables that are Integers (the rest are Reals).
#[allow(dead_code)] // the tests use it; the benches and the example time their own instance
pub const BY_WIRE_INTEGERS: [&str; 3] = ["steering.architecture", "assist.type", "sbw.ratioLaw"];

#[path = "../../modelDescription/presets.rs"]
#[allow(dead_code)]
mod presets;

/// What makes [`BY_WIRE_PRESET`]: its Integer and Real values (SI), and its boost map's
/// absolute path, NUL-terminated for fmi2SetString.
#[allow(dead_code)] // the tests use it; the benches and the example time their own instance
pub fn by_wire_values() -> (Vec<(&'static str, i32)>, Vec<(&'static str, f64)>, std::ffi::CString) {
    let preset = presets::PRESETS.iter().find(|p| p.name == BY_WIRE_PRESET).expect("the steer-by-wire preset");
    let (integers, reals): (Vec<_>, Vec<_>) = preset.values().into_iter().partition(|(n, _)| BY_WIRE_INTEGERS.contains(n));
    let map = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources").join(preset.map.expect("a boost map"));
    (
        integers.into_iter().map(|(n, v)| (n, v as i32)).collect(),
        reals,
        std::ffi::CString::new(map.to_str().expect("a UTF-8 checkout path")).unwrap(),
    )
}
