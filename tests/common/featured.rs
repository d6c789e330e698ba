//! The featured instance, every feature on: the Real parameters and inputs that put every
//! steering-feel feature on beside `assist.type` = 1 (column assist at 80 km/h with active
//! damping and return, friction at column and rack, a variable-ratio rack on the compliant
//! gear) and every part of the assist actuator (a compliant motor gear with lash and load
//! friction, the torque sensor's filter, the controller's derivative term, the torsion bar's
//! stop within reach, the gear's lash) and the column-EPS preset's boost map.
//!
//! One list for every user: the tests (`common::featured`, and the Python tests and
//! tests/win64/run.sh read the same list from this file, see tests/python/featured.py),
//! benches/do_step.rs and examples/step_driver.rs (both by `#[path]`). It depends on
//! nothing but std, so that each can include it.

/// The boost map the featured instance runs (the column-EPS preset's), relative to the
/// repository: its absolute path is set, the instances having no resources folder.
pub const FEATURED_MAP: &str = "resources/boost/column-eps.csv";

/// The absolute path of [`FEATURED_MAP`], NUL-terminated for fmi2SetString.
pub fn featured_map() -> std::ffi::CString {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(FEATURED_MAP);
    std::ffi::CString::new(path.to_str().expect("a UTF-8 checkout path")).unwrap()
}

/// The Integer parameters (variable, value) set before initialisation ends: column assist.
pub const FEATURED_INTEGERS: [(&str, i32); 1] = [("assist.type", 1)];

/// The String parameter that names the boost map (fmi2SetString before initialisation ends).
pub const FEATURED_MAP_VARIABLE: &str = "assist.boostTable";

/// (variable, value in its SI unit) set before initialisation ends.
pub const FEATURED_REALS: [(&str, f64); 15] = [
    ("column.frictionTorque", 0.5),
    ("rack.frictionForce", 250.0),
    ("assist.activeDamping", 0.3),
    ("assist.activeReturn", 2.0),
    ("gear.pinionRadiusEnd", 0.0065),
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
