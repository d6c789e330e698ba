// Parameter sets a user sets in one call (DESIGN.md 5 and 11): the study's manual steering
// (the defaults), a typical column-EPS car, pinion- and rack-EPS variants, and that car's
// steer-by-wire with each ratio law.
//
// Plain data with no dependencies. build.rs includes it to write resources/presets.json
// into the .fmu (the manoeuvre harness and any host read it there) and the presets table
// of the documentation page; the crate's tests check that every name is a variable and
// every set builds.
//
// Why these values (docs/model.md section 12.6 gives the measurements): every EPS preset runs
// a boost map (resources/boost/<preset>.csv, made by the harness's steering_harness.boost_maps
// from a dead band, a knee, an on-centre gain and a boost gain per speed), a torsion bar with
// its own material damping (0.05 N.m.s/rad, the default) and the controller's
// torque-derivative term, which is what keeps the boosted loop stable: 20 ms on column and
// pinion, 15 ms on the rack. The on-centre gain gives the derivative term something to act
// through at rest (a map flat on centre leaves the steering wheel's mode against the column
// to the passive damping, 4.5 1/s). Rack assist closes its loop around the gear's compliance,
// stable under load only with a stiff pinion path (gear.stiffness 1e4 N.m/rad: the torsion
// bar is then the compliance of the column). The reference speed of 5 m/s puts active
// damping and return fully on from 18 km/h, where returnability is judged; friction is what
// production racks and columns show with EPS (120 N, 0.2 N.m), low enough for the active
// return to bring the wheel back within 15 deg.
//
// Measured with the harness (`python -m steering_harness feel-figures`): torque at 0.3 g and
// 100 km/h 4.0 to 4.2 N.m, weave torque at 0 g 1.2 to 1.3 N.m, back within 15 deg 1.4 s after
// a release from 90 deg at 20 km/h, parking peak 5.3 to 5.6 N.m with the motor under 3.2 N.m
// and 38 rad/s; every oscillatory mode decays at 6.3 1/s or faster at 0, 20 and 100 km/h.

#![allow(dead_code)]

pub struct Preset {
    pub name: &'static str,
    pub description: &'static str,
    /// Whether the preset is an EPS car: it then takes EPS_CAR after its own values.
    pub eps: bool,
    /// (variable name, value) in SI units; Integer variables as whole numbers. They win over
    /// the shared EPS values of the same name.
    pub own: &'static [(&'static str, f64)],
    /// The boost map the preset runs, relative to the .fmu's resources folder: the value it
    /// gives the String parameter assist.boostTable.
    pub map: Option<&'static str>,
}

/// What every EPS preset shares: the assist's controller (limit, current loop's lag, the
/// torque-derivative term, active damping and return over their reference speed), the torsion
/// bar and lower column, friction at column and rack. The boost is the preset's map.
const EPS_CAR: &[(&str, f64)] = &[
    ("assist.referenceSpeed", 5.0),
    ("assist.maxTorque", 90.0),
    ("assist.timeConstant", 0.005),
    ("assist.torqueDerivativeTime", 0.02),
    ("assist.activeDamping", 0.3),
    ("assist.activeReturn", 4.0),
    ("torsionBar.stiffness", 115.0),
    ("torsionBar.damping", 0.05),
    ("column.inertia", 0.03),
    ("column.damping", 0.05),
    ("column.frictionTorque", 0.2),
    ("column.frictionStiffness", 2000.0),
    ("rack.frictionForce", 120.0),
    ("rack.frictionStiffness", 2.0e6),
];

/// The steer-by-wire presets' hand-wheel motor: the column-EPS motor at half its reduction
/// (11:1) with twice its peak torque (10 N.m), so that clutched it assists as much as column
/// EPS does (110 N.m at the column) while by wire the rotor the driver turns weighs a quarter
/// (`N^2 J_m`, `N^2 c_m`): at 22:1 its damping and inertia alone cost 7.1 N.m at parking.
const SBW_HAND_MOTOR: [(&str, f64); 2] = [("motor.reduction", 11.0), ("motor.peakTorque", 10.0)];

/// The steer-by-wire presets' feel (docs/steer-by-wire.md sections 3a and 3b give the reasoning
/// and the measurements): the rack force's share g(V) = G_f / (1 + B / (1 + V / V_f)) scheduled
/// from 0.037 at standstill (parking: the quick ratio's lever on the rack force) to 0.30 at
/// 100 km/h (3 to 6 N.m at 0.3 g, the weave's 0.5 to 1.5 N.m at 0 g), no constant centring
/// (it would load parking by k_f theta_fl), a light friction, and the active return (off at
/// standstill, full from V_f = 9 km/h) that brings a released wheel back within 15 deg at
/// 20 km/h. The damping of DESIGN.md 9's rule (3b): the feel damping at the EPS presets'
/// active damping, 0.3 N.m.s/rad, keeps the hand wheel's return mode on the active return
/// overdamped at every speed (at 0.1 it rang, decaying at 4.1 to 4.5 1/s between 9 and
/// 20 km/h), and the twist damping, 0.2 N.m.s/rad on the torsion bar's twist rate, lifts the
/// steering wheel's mode on the bar from 4.9 to 5.4 1/s to 6.1 to 6.6 1/s at 0, 20 and
/// 100 km/h (about c_tw / (2 J_c) more), well inside the 1.8 N.m.s/rad up to which the hand
/// wheel stays passive in the two-body sketch.
const SBW_FEEL: [(&str, f64); 8] = [
    ("sbw.feelGain", 0.843),
    ("sbw.feelBoost", 21.9),
    ("sbw.feelReferenceSpeed", 2.5),
    ("sbw.feelStiffness", 0.0),
    ("sbw.feelFriction", 0.1),
    ("sbw.feelActiveReturn", 2.5),
    ("sbw.feelDamping", 0.3),
    ("sbw.feelTwistDamping", 0.2),
];

pub const PRESETS: &[Preset] = &[
    Preset { name: "manual", description: "The study's manual steering with a rigid column (the defaults)", eps: false, own: &[], map: None },
    Preset {
        name: "column-eps",
        description: "A typical column-EPS car: assist on the lower column, above the Cardan joints, with active damping and return; friction at column and rack",
        eps: true,
        own: &[("assist.type", 1.0)],
        map: Some("boost/column-eps.csv"),
    },
    Preset {
        name: "pinion-eps",
        description: "The same assist on the pinion, below the Cardan joints",
        eps: true,
        own: &[("assist.type", 2.0)],
        map: Some("boost/pinion-eps.csv"),
    },
    Preset {
        name: "rack-eps",
        description: "The same assist on the rack (pinion-equivalent torque), with a stiff pinion path and more boost at standstill",
        eps: true,
        own: &[("assist.type", 3.0), ("gear.stiffness", 1.0e4), ("assist.torqueDerivativeTime", 0.015), ("assist.maxTorque", 100.0)],
        map: Some("boost/rack-eps.csv"),
    },
    // Steer-by-wire (DESIGN.md 11): the column-EPS car with its column cut. Clutched, the
    // hand-wheel motor is that preset's column assist (its map and controller); open, the
    // ratio law drives the rack motor and the feel law the hand-wheel motor, with the
    // sbw-laws defaults (docs in src/model/steer_by_wire/).
    Preset {
        name: "sbw-constant",
        description: "Steer-by-wire with a constant ratio, the manual system's on-centre 14.85; clutched, the column-EPS car",
        eps: true,
        own: &[
            ("steering.architecture", 1.0),
            ("assist.type", 1.0),
            ("sbw.ratioLaw", 0.0),
            ("sbw.ratio", 14.85),
            SBW_FEEL[0], SBW_FEEL[1], SBW_FEEL[2], SBW_FEEL[3], SBW_FEEL[4], SBW_FEEL[5], SBW_FEEL[6], SBW_FEEL[7],
            SBW_HAND_MOTOR[0], SBW_HAND_MOTOR[1],
        ],
        map: Some("boost/column-eps.csv"),
    },
    Preset {
        name: "sbw-speed",
        description: "Steer-by-wire with a speed-dependent ratio: 9.5 up to 18 km/h (full lock within one turn each way), the manual 14.85 from 90 km/h; clutched, the column-EPS car",
        eps: true,
        own: &[
            ("steering.architecture", 1.0),
            ("assist.type", 1.0),
            ("sbw.ratioLaw", 1.0),
            ("sbw.ratioLow", 9.5),
            ("sbw.ratioHigh", 14.85),
            ("sbw.speedLow", 5.0),
            ("sbw.speedHigh", 25.0),
            SBW_FEEL[0], SBW_FEEL[1], SBW_FEEL[2], SBW_FEEL[3], SBW_FEEL[4], SBW_FEEL[5], SBW_FEEL[6], SBW_FEEL[7],
            SBW_HAND_MOTOR[0], SBW_HAND_MOTOR[1],
        ],
        map: Some("boost/column-eps.csv"),
    },
    Preset {
        name: "sbw-yaw-gain",
        description: "Steer-by-wire with a constant steady yaw-rate gain of 0.33 1/s for the harness car (ratio held within 9.5 to 20); clutched, the column-EPS car",
        eps: true,
        own: &[
            ("steering.architecture", 1.0),
            ("assist.type", 1.0),
            ("sbw.ratioLaw", 2.0),
            ("sbw.yawRateGain", 0.33),
            ("sbw.wheelbase", 2.72),
            ("sbw.understeerGradient", 3.671e-3),
            ("sbw.ratioMin", 9.5),
            ("sbw.ratioMax", 20.0),
            SBW_FEEL[0], SBW_FEEL[1], SBW_FEEL[2], SBW_FEEL[3], SBW_FEEL[4], SBW_FEEL[5], SBW_FEEL[6], SBW_FEEL[7],
            SBW_HAND_MOTOR[0], SBW_HAND_MOTOR[1],
        ],
        map: Some("boost/column-eps.csv"),
    },
];

impl Preset {
    /// Every number the preset sets: its own, then the shared EPS ones it does not set.
    pub fn values(&self) -> Vec<(&'static str, f64)> {
        let shared: &[(&str, f64)] = if self.eps { EPS_CAR } else { &[] };
        let not_own = |(name, _): &&(&str, f64)| !self.own.iter().any(|(own, _)| own == name);
        self.own.iter().chain(shared.iter().filter(not_own)).copied().collect()
    }
}

/// presets.json: `{"name": {"description": "...", "values": {"variable": value, ...}}, ...}`,
/// the values numbers but assist.boostTable's, a string (the map the preset runs).
pub fn presets_json() -> String {
    let mut out = String::from("{\n");
    for (i, p) in PRESETS.iter().enumerate() {
        out.push_str(&format!("  \"{}\": {{\n    \"description\": \"{}\",\n    \"values\": {{", p.name, p.description));
        // Whole numbers as JSON integers (assist.type is an Integer variable), others in full.
        let number = |v: f64| if v.fract() == 0.0 && v.abs() < 1e15 { format!("{}", v as i64) } else { format!("{v:?}") };
        let mut values: Vec<String> = p.values().iter().map(|(n, v)| format!("\"{n}\": {}", number(*v))).collect();
        if let Some(map) = p.map {
            values.push(format!("\"assist.boostTable\": \"{map}\""));
        }
        if !values.is_empty() {
            out.push_str(&format!("\n      {}\n    ", values.join(",\n      ")));
        }
        out.push('}');
        out.push_str(&format!("\n  }}{}\n", if i + 1 < PRESETS.len() { "," } else { "" }));
    }
    out.push_str("}\n");
    out
}
