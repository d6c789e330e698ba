//! The directional-derivative check both Jacobian tests share (FMI 2.0 in
//! tests/model_exchange.rs, FMI 3.0 in tests/fmi3_directional_derivatives.rs): the three
//! systems, the random points, and every analytic partial derivative against
//! Richardson-extrapolated central differences of the FMU's own values, with the check that
//! the ModelStructure is true. The interface is reached through [`Probe`], which each test
//! implements over its standard's C calls.

#![allow(dead_code)]

use super::rng::Rng;

pub const STATE_NAMES: [&str; super::NX] = [
    "steeringWheel.angle",
    "steeringWheel.speed",
    "column.angle",
    "column.speed",
    "rack.position",
    "rack.velocity",
    "assist.laggedTorque",
    "motor.angle",
    "motor.speed",
    "torqueSensor.laggedTorque",
    "rackMotor.angle",
    "rackMotor.speed",
    "sbw.rackLoopIntegral",
    "sbw.rackReferencePosition",
    "sbw.rackReferenceVelocity",
];
pub const INPUTS: [&str; 8] = [
    "driver.steeringWheelAngle",
    "driver.steeringWheelTorque",
    "kingpin.momentLeft",
    "kingpin.momentRight",
    "vehicle.speed",
    "assist.torqueExternal",
    "sbw.roadWheelAngleExternal",
    "sbw.feelTorqueExternal",
];

/// The three systems: the study's manual one, column EPS with friction and an assist lag,
/// and a variable-ratio rack with rack friction. `assist.type` (NaN in the list) is set to 1
/// (column) as an integer.
pub fn systems() -> Vec<(&'static str, Vec<(&'static str, f64)>)> {
    vec![
        ("manual", vec![]),
        (
            "column EPS with friction",
            vec![
                ("assist.type", f64::NAN), // set as an integer
                ("assist.timeConstant", 0.01),
                ("column.frictionTorque", 0.3),
                ("rack.frictionForce", 150.0),
            ],
        ),
        (
            "variable ratio",
            vec![("gear.pinionRadiusEnd", 0.0065), ("gear.variableRatioStart", 0.01), ("gear.variableRatioEnd", 0.03), ("rack.frictionForce", 100.0)],
        ),
        (
            "column EPS, compliant motor gear, sensor filter, stops and lash",
            vec![
                ("assist.type", f64::NAN),
                ("assist.timeConstant", 0.005),
                ("motor.gearStiffness", 3000.0),
                ("motor.gearLash", 0.002),
                ("motor.gearFriction", 0.2),
                ("motor.gearEfficiency", 0.9),
                ("torqueSensor.timeConstant", 0.002),
                ("assist.torqueDerivativeTime", 0.01),
                ("torsionBar.maxTwist", 0.05),
                ("gear.lash", 0.002),
            ],
        ),
        // Steer-by-wire, the column cut and clutched (Integers, NaN in the list, set to 1).
        ("steer-by-wire", vec![("steering.architecture", f64::NAN), ("sbw.feelFriction", 0.3), ("rackMotor.gearFriction", 0.2)]),
        ("steer-by-wire, clutched", vec![("steering.architecture", f64::NAN), ("sbw.clutch", f64::NAN), ("column.frictionTorque", 0.3)]),
    ]
}

/// An initialised instance of either standard and kind, as the check needs it. Every call
/// asserts that the FMU answered OK.
pub trait Probe {
    fn model_exchange(&self) -> bool;
    fn get(&self, name: &str) -> f64;
    fn set(&self, name: &str, value: f64);
    fn states(&self) -> [f64; super::NX];
    fn set_states(&self, x: &[f64; super::NX]);
    /// The directional derivatives of `unknowns` for a unit seed of `known`.
    fn directional(&self, unknowns: &[String], known: &str) -> Vec<f64>;

    /// The unknowns' values now.
    fn values(&self, names: &[String]) -> Vec<f64> {
        names.iter().map(|n| self.get(n)).collect()
    }

    /// Sets known `name` (a state in Model Exchange, or an input) to `value`.
    fn set_known(&self, name: &str, value: f64) {
        match STATE_NAMES.iter().position(|s| *s == name) {
            Some(k) if self.model_exchange() => {
                let mut x = self.states();
                x[k] = value;
                self.set_states(&x);
            }
            _ => self.set(name, value),
        }
    }

    fn known_value(&self, name: &str) -> f64 {
        match STATE_NAMES.iter().position(|s| *s == name) {
            Some(k) if self.model_exchange() => self.states()[k],
            _ => self.get(name),
        }
    }
}

/// The unknowns of a directional derivative: every output, and in Model Exchange every
/// state derivative.
pub fn unknowns(outputs: &[String], model_exchange: bool) -> Vec<String> {
    let mut names = outputs.to_vec();
    if model_exchange {
        names.extend(STATE_NAMES.iter().map(|s| format!("der({s})")));
    }
    names
}

/// The knowns: the states (Model Exchange) and the Real inputs.
pub fn knowns(model_exchange: bool) -> Vec<&'static str> {
    if model_exchange {
        STATE_NAMES.iter().chain(INPUTS.iter()).copied().collect()
    } else {
        INPUTS.to_vec()
    }
}

/// A known's perturbation for the differences: 1e-4 of its range in a manoeuvre.
/// Richardson's extrapolation of two central differences (below) leaves a truncation error
/// of order h^4, some 1e-16 of the range, and a rounding error near 1e-12.
pub fn step_of(known: &str, value: f64) -> f64 {
    let range: f64 = match known {
        "rack.position" => 0.05,
        "rack.velocity" => 0.1,
        "kingpin.momentLeft" | "kingpin.momentRight" => 50.0,
        "vehicle.speed" => 20.0,
        "motor.angle" | "motor.speed" => 20.0,
        "torqueSensor.laggedTorque" => 10.0,
        _ => 1.0,
    };
    1e-4 * range.max(value.abs())
}

/// What the comparison found over a run of points.
#[derive(Default)]
pub struct Tally {
    /// The largest relative error of an analytic derivative against the differences, and
    /// where.
    pub worst: f64,
    pub worst_at: String,
    pub compared: usize,
    /// Entries whose difference stencil spans a kink.
    pub kinks: usize,
}

/// Checks one point: every analytic derivative against Richardson-extrapolated central
/// differences (where the stencil is smooth), and every partial derivative the
/// ModelStructure (`dependencies`: unknown -> listed knowns, by name) says is zero is
/// exactly zero; an unknown without a list may depend on anything.
pub fn check_point(p: &impl Probe, outputs: &[String], dependencies: &[(String, Vec<String>)], tally: &mut Tally, untrue: &mut Vec<String>) {
    let unknowns = unknowns(outputs, p.model_exchange());
    let mut columns = Vec::new();
    for known in knowns(p.model_exchange()) {
        let analytic = p.directional(&unknowns, known);
        let at = p.known_value(known);
        let h = step_of(known, at);
        let central = |h: f64| -> Vec<f64> {
            p.set_known(known, at + h);
            let up = p.values(&unknowns);
            p.set_known(known, at - h);
            let down = p.values(&unknowns);
            p.set_known(known, at);
            up.iter().zip(&down).map(|(u, d)| (u - d) / (2.0 * h)).collect()
        };
        let (coarse, fine) = (central(h), central(0.5 * h));
        let fd: Vec<f64> = coarse.iter().zip(&fine).map(|(c, f)| (4.0 * f - c) / 3.0).collect();
        // Where the two differences disagree beyond their truncation error, the stencil
        // spans a kink (an end stop's contact, friction's stick-slip switch): no derivative
        // to compare with there.
        let smooth: Vec<bool> = coarse.iter().zip(&fine).map(|(c, f)| (c - f).abs() <= 1e-7 * c.abs().max(f.abs()).max(1e-9)).collect();
        columns.push((known, analytic, fd, smooth));
    }
    for (row, unknown) in unknowns.iter().enumerate() {
        // The row's scale: its largest partial derivative, so the error is relative to what
        // the row's entries contribute.
        let scale = columns.iter().map(|(_, a, fd, _)| a[row].abs().max(fd[row].abs())).fold(0.0, f64::max);
        let listed = dependencies.iter().find(|(n, _)| n == unknown).map(|(_, d)| d);
        for (known, analytic, fd, smooth) in &columns {
            if smooth[row] {
                // Relative to the entry, or to a millionth of the row's largest entry, or
                // (for a row that is zero to rounding, as friction in sliding) to 1e-6: the
                // bristle damping, tens of N.m.s/rad with the motor's rotor on the column,
                // times the rounding of its sliding factor (1 - |z| / z_ss) is some 1e-13.
                let error = (analytic[row] - fd[row]).abs() / fd[row].abs().max(1e-6 * scale).max(1e-6);
                if error > tally.worst {
                    tally.worst = error;
                    tally.worst_at = format!("d {unknown} / d {known}");
                }
                tally.compared += 1;
                assert!(error <= 1e-5, "d {unknown} / d {known}: analytic {} vs central difference {}", analytic[row], fd[row]);
            } else {
                tally.kinks += 1;
            }
            if let Some(listed) = listed {
                if !listed.iter().any(|d| d == known) && analytic[row] != 0.0 {
                    untrue.push(format!("{unknown} depends on {known} ({}) but the ModelStructure does not list it", analytic[row]));
                }
            }
        }
    }
}

/// Random points near a steering manoeuvre's: inputs anywhere in a manoeuvre's range,
/// states (Model Exchange) off their rest values.
pub fn randomise(p: &impl Probe, rng: &mut Rng) {
    p.set("driver.steeringWheelTorque", 4.0 * rng.unit());
    p.set("kingpin.momentLeft", 40.0 * rng.unit());
    p.set("kingpin.momentRight", 40.0 * rng.unit());
    p.set("vehicle.speed", 15.0 + 10.0 * rng.unit());
    p.set("assist.torqueExternal", rng.unit());
    if p.model_exchange() {
        let mut x = p.states();
        let spread = [0.05, 0.5, 0.05, 0.5, 0.5e-3, 0.01, 0.5];
        for (x, s) in x.iter_mut().zip(spread) {
            *x += s * rng.unit();
        }
        p.set_states(&x);
    }
}
