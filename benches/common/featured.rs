//! The featured instance of the benchmarks (benches/do_step.rs, examples/step_driver.rs):
//! the Real parameters and inputs that put every steering-feel feature on beside
//! `assist.type` = 1 (column assist at 80 km/h with active damping and return, friction at
//! column and rack, a variable-ratio rack).

/// (variable, value in its SI unit) set before initialisation ends.
pub const FEATURED_REALS: [(&str, f64); 6] = [
    ("column.frictionTorque", 0.5),
    ("rack.frictionForce", 250.0),
    ("assist.activeDamping", 0.3),
    ("assist.activeReturn", 2.0),
    ("gear.pinionRadiusEnd", 0.0065),
    ("vehicle.speed", 80.0 / 3.6),
];
