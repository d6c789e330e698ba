// The one source of truth for the FMU's variables.
//
// This file is plain data with no dependencies. build.rs includes it to write
// modelDescription.xml and the documentation page; the crate includes it for the
// value-reference dispatch (src/fmi2/values.rs). The value reference of a variable is
// its position in VARIABLES, which a compile-time check below pins to the `Var` enum, so
// the XML, the docs and the dispatch cannot drift apart.
//
// Names are an interface (DESIGN.md section 3): tools outside this repository use them.

#![allow(dead_code)]

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
}

/// A unit of the UnitDefinitions: its name, SI base-unit exponents (kg, m, s, rad) and
/// the display units offered for it as (name, factor) with display = factor * value.
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
    pub display: &'static [(&'static str, f64)],
}

const DEG: f64 = 180.0 / std::f64::consts::PI;
/// One degree in rad, as `f64::to_radians` computes it.
const RAD: f64 = std::f64::consts::PI / 180.0;

pub const UNITS: &[Unit] = &[
    Unit { name: "rad", kg: 0, m: 0, s: 0, rad: 1, display: &[("deg", DEG)] },
    Unit { name: "rad/s", kg: 0, m: 0, s: -1, rad: 1, display: &[("deg/s", DEG)] },
    Unit { name: "rad/m", kg: 0, m: -1, s: 0, rad: 1, display: &[("deg/mm", DEG / 1000.0)] },
    Unit { name: "m", kg: 0, m: 1, s: 0, rad: 0, display: &[("mm", 1000.0)] },
    Unit { name: "m/s", kg: 0, m: 1, s: -1, rad: 0, display: &[("mm/s", 1000.0)] },
    Unit { name: "N", kg: 1, m: 1, s: -2, rad: 0, display: &[] },
    Unit { name: "N.m", kg: 1, m: 2, s: -2, rad: 0, display: &[] },
    Unit { name: "J", kg: 1, m: 2, s: -2, rad: 0, display: &[] },
    Unit { name: "kg", kg: 1, m: 0, s: 0, rad: 0, display: &[] },
    Unit { name: "kg.m2", kg: 1, m: 2, s: 0, rad: 0, display: &[] },
    Unit { name: "N.m/rad", kg: 1, m: 2, s: -2, rad: -1, display: &[("N.m/deg", 1.0 / DEG)] },
    Unit { name: "N.m.s/rad", kg: 1, m: 2, s: -1, rad: -1, display: &[] },
    Unit { name: "N/m", kg: 1, m: 0, s: -2, rad: 0, display: &[] },
    Unit { name: "N.s/m", kg: 1, m: 0, s: -1, rad: 0, display: &[] },
    Unit { name: "1", kg: 0, m: 0, s: 0, rad: 0, display: &[] },
];

/// Every variable, in value-reference order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum Var {
    DriverMode,
    DriverSteeringWheelAngle,
    DriverSteeringWheelTorque,
    KingpinMomentLeft,
    KingpinMomentRight,
    WheelAngleLeft,
    WheelAngleRight,
    WheelAngleMean,
    SteeringWheelAngle,
    SteeringWheelSpeed,
    SteeringWheelTorque,
    CardanIntermediateAngle,
    CardanOutputAngle,
    PinionAngle,
    PinionTorque,
    RackPosition,
    RackVelocity,
    RackForce,
    RackStopForce,
    RatioShaft,
    RatioLinkage,
    RatioOverall,
    SystemEnergy,
    CardanBendAngle1,
    CardanBendAngle2,
    CardanPhaseAngle,
    CardanPlaneAngle,
    CardanInitialAngle,
    SteeringWheelInertia,
    SteeringWheelDamping,
    GearPinionRadius,
    GearStiffness,
    GearDamping,
    RackMass,
    RackDamping,
    RackTravelLimit,
    RackStopStiffness,
    RackStopDamping,
    WheelKingpinInertia,
    LinkageKingpinDistance,
    LinkageRackLength,
    LinkageRackOffset,
    LinkageArmLength,
    LinkageTieRodLength,
    LinkageBaseAngle,
}

pub struct Variable {
    pub var: Var,
    pub name: &'static str,
    pub kind: Kind,
    pub causality: Causality,
    pub variability: Variability,
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    /// Start value (inputs and parameters); None for calculated variables.
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: &'static str,
    /// For outputs: the inputs it depends on directly (no state in between) at a
    /// communication point; everything else an output shows comes from the state. For
    /// calculated parameters: the parameters it is calculated from.
    pub depends_on: &'static [Var],
}

const fn input(var: Var, name: &'static str, unit: &'static str, display_unit: Option<&'static str>, description: &'static str) -> Variable {
    Variable {
        var,
        name,
        kind: Kind::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        unit,
        display_unit,
        start: Some(0.0),
        min: None,
        max: None,
        description,
        depends_on: &[],
    }
}

const fn output(
    var: Var,
    name: &'static str,
    unit: &'static str,
    display_unit: Option<&'static str>,
    depends_on: &'static [Var],
    description: &'static str,
) -> Variable {
    Variable {
        var,
        name,
        kind: Kind::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit,
        display_unit,
        start: None,
        min: None,
        max: None,
        description,
        depends_on,
    }
}

const fn parameter(
    var: Var,
    name: &'static str,
    variability: Variability,
    unit: &'static str,
    display_unit: Option<&'static str>,
    start: f64,
    min: Option<f64>,
    description: &'static str,
) -> Variable {
    Variable {
        var,
        name,
        kind: Kind::Real,
        causality: Causality::Parameter,
        variability,
        unit,
        display_unit,
        start: Some(start),
        min,
        max: None,
        description,
        depends_on: &[],
    }
}

use Variability::{Fixed, Tunable};
use Var::*;

/// Direct feedthrough of the steering-wheel input: in angle mode the shaft kinematics
/// follow the driver's angle at once; the mode selects which input is used.
const ANGLE_PATH: &[Var] = &[DriverMode, DriverSteeringWheelAngle];
const ANGLE_OR_TORQUE: &[Var] = &[DriverMode, DriverSteeringWheelAngle, DriverSteeringWheelTorque];
const MOMENTS: &[Var] = &[KingpinMomentLeft, KingpinMomentRight];
const STATE_ONLY: &[Var] = &[];

pub const VARIABLES: &[Variable] = &[
    Variable {
        var: DriverMode,
        name: "driver.mode",
        kind: Kind::Integer,
        causality: Causality::Input,
        variability: Variability::Discrete,
        unit: "",
        display_unit: None,
        start: Some(1.0),
        min: Some(1.0),
        max: Some(2.0),
        description: "Driver input mode: 1 = steering-wheel angle prescribed, 2 = steering-wheel torque prescribed (0 N.m is hands off)",
        depends_on: &[],
    },
    input(DriverSteeringWheelAngle, "driver.steeringWheelAngle", "rad", Some("deg"),
        "Prescribed steering-wheel angle in angle mode, positive steers left; in torque mode its value at initialisation is the starting angle"),
    input(DriverSteeringWheelTorque, "driver.steeringWheelTorque", "N.m", None,
        "Driver torque on the steering wheel in torque mode, positive steers left"),
    input(KingpinMomentLeft, "kingpin.momentLeft", "N.m", None,
        "Moment about the left kingpin from the tyre, positive when it steers the wheel left"),
    input(KingpinMomentRight, "kingpin.momentRight", "N.m", None,
        "Moment about the right kingpin from the tyre, positive when it steers the wheel left"),
    output(WheelAngleLeft, "wheel.angleLeft", "rad", Some("deg"), STATE_ONLY, "Left wheel steer angle about its kingpin, positive left"),
    output(WheelAngleRight, "wheel.angleRight", "rad", Some("deg"), STATE_ONLY, "Right wheel steer angle about its kingpin, positive left"),
    output(WheelAngleMean, "wheel.angleMean", "rad", Some("deg"), STATE_ONLY, "Mean of the left and right wheel angles"),
    output(SteeringWheelAngle, "steeringWheel.angle", "rad", Some("deg"), ANGLE_PATH, "Steering-wheel angle, positive left"),
    output(SteeringWheelSpeed, "steeringWheel.speed", "rad/s", Some("deg/s"), ANGLE_PATH,
        "Steering-wheel angular speed (angle mode: the angle input's first derivative for the step, zero without one: the input is held)"),
    output(SteeringWheelTorque, "steeringWheel.torque", "N.m", None, ANGLE_OR_TORQUE,
        "Steering-wheel torque the driver applies, positive twisting to the left (the reaction felt in the hands is its opposite): what it takes to follow the angle input in angle mode, the torque input in torque mode"),
    output(CardanIntermediateAngle, "cardan.intermediateAngle", "rad", Some("deg"), ANGLE_PATH,
        "Intermediate-shaft angle phi relative to straight ahead"),
    output(CardanOutputAngle, "cardan.outputAngle", "rad", Some("deg"), ANGLE_PATH,
        "Output-shaft angle theta_o relative to straight ahead (pinion side of the compliance)"),
    output(PinionAngle, "pinion.angle", "rad", Some("deg"), STATE_ONLY, "Pinion angle s / r_p meshing with the rack"),
    output(PinionTorque, "pinion.torque", "N.m", None, ANGLE_PATH, "Gear torque T_g transmitted through the steering-gear compliance"),
    output(RackPosition, "rack.position", "m", Some("mm"), STATE_ONLY, "Rack position s, positive steers left"),
    output(RackVelocity, "rack.velocity", "m/s", Some("mm/s"), STATE_ONLY, "Rack velocity"),
    output(RackForce, "rack.force", "N", None, MOMENTS, "Rack force of the kingpin moments by virtual work, F_ext = M_L dDelta_L/ds + M_R dDelta_R/ds"),
    output(RackStopForce, "rack.stopForce", "N", None, STATE_ONLY, "Force of the rack end stops (zero inside the travel limit)"),
    output(RatioShaft, "ratio.shaft", "1", None, ANGLE_PATH, "Shaft ratio i_u of the universal gearing: output speed over steering-wheel speed"),
    output(RatioLinkage, "ratio.linkage", "rad/m", Some("deg/mm"), STATE_ONLY, "Linkage ratio d(delta_m)/ds of the mean wheel angle over rack travel"),
    output(RatioOverall, "ratio.overall", "1", None, ANGLE_PATH, "Overall steering ratio d(theta_sw)/d(delta_m) = 1 / (i_u r_p d(delta_m)/ds)"),
    output(SystemEnergy, "system.energy", "J", None, ANGLE_PATH,
        "Kinetic energy of steering wheel and rack (with wheels) plus elastic energy of the gear compliance"),
    parameter(CardanBendAngle1, "cardan.bendAngle1", Fixed, "rad", Some("deg"), 20.0 * RAD, None,
        "Bend angle beta1 between input shaft and intermediate shaft (below 90 deg)"),
    parameter(CardanBendAngle2, "cardan.bendAngle2", Fixed, "rad", Some("deg"), 30.0 * RAD, None,
        "Bend angle beta2 between intermediate shaft and output shaft (below 90 deg)"),
    parameter(CardanPhaseAngle, "cardan.phaseAngle", Fixed, "rad", Some("deg"), 0.0, None,
        "Phase angle alpha between the two yokes on the intermediate shaft (0 = in phase)"),
    parameter(CardanPlaneAngle, "cardan.planeAngle", Fixed, "rad", Some("deg"), 0.0, None,
        "Plane angle psi between the two bend planes (0 = coplanar)"),
    parameter(CardanInitialAngle, "cardan.initialAngle", Fixed, "rad", Some("deg"), 60.0 * RAD, None,
        "Initial angle theta0 of the input yoke from bend plane 1 at straight ahead"),
    parameter(SteeringWheelInertia, "steeringWheel.inertia", Tunable, "kg.m2", None, 0.04, None,
        "Inertia J_sw of steering wheel and input shaft (greater than 0)"),
    parameter(SteeringWheelDamping, "steeringWheel.damping", Tunable, "N.m.s/rad", None, 0.3, Some(0.0),
        "Damping c_sw of the steering column"),
    parameter(GearPinionRadius, "gear.pinionRadius", Fixed, "m", Some("mm"), 0.00875, None,
        "Pinion pitch radius r_p (C-factor 2 pi r_p; greater than 0)"),
    parameter(GearStiffness, "gear.stiffness", Tunable, "N.m/rad", None, 115.0, None,
        "Torsional stiffness k_g of the steering gear between output shaft and rack (greater than 0)"),
    parameter(GearDamping, "gear.damping", Tunable, "N.m.s/rad", None, 0.5, Some(0.0),
        "Torsional damping c_g of the steering gear"),
    parameter(RackMass, "rack.mass", Tunable, "kg", None, 3.0, None, "Rack mass m_r (greater than 0)"),
    parameter(RackDamping, "rack.damping", Tunable, "N.s/m", None, 2000.0, Some(0.0), "Rack damping c_r"),
    parameter(RackTravelLimit, "rack.travelLimit", Fixed, "m", Some("mm"), 0.075, None,
        "Rack travel s_max to either end stop (greater than 0; the linkage must stay clear of its toggle within it)"),
    parameter(RackStopStiffness, "rack.stopStiffness", Tunable, "N/m", None, 5.0e6, None,
        "Stiffness of the rack end stops beyond the travel limit (greater than 0)"),
    parameter(RackStopDamping, "rack.stopDamping", Tunable, "N.s/m", None, 5.0e3, Some(0.0),
        "Damping of the rack end stops, fully engaged 0.5 mm into the stop"),
    parameter(WheelKingpinInertia, "wheel.kingpinInertia", Tunable, "kg.m2", None, 0.3, Some(0.0),
        "Inertia J_kp of one wheel about its kingpin"),
    parameter(LinkageKingpinDistance, "linkage.kingpinDistance", Fixed, "m", Some("mm"), 1.40, None,
        "Distance n between the kingpins"),
    parameter(LinkageRackLength, "linkage.rackLength", Fixed, "m", Some("mm"), 0.72, None,
        "Rack length p between the inner ball joints"),
    parameter(LinkageRackOffset, "linkage.rackOffset", Fixed, "m", Some("mm"), 0.14, None,
        "Rack offset d from the kingpin line, positive behind it (not zero)"),
    parameter(LinkageArmLength, "linkage.armLength", Fixed, "m", Some("mm"), 0.14, None, "Knuckle-arm length q"),
    parameter(LinkageTieRodLength, "linkage.tieRodLength", Fixed, "m", Some("mm"), 0.305, None, "Tie-rod length j"),
    Variable {
        var: LinkageBaseAngle,
        name: "linkage.baseAngle",
        kind: Kind::Real,
        causality: Causality::CalculatedParameter,
        variability: Variability::Fixed,
        unit: "rad",
        display_unit: Some("deg"),
        start: None,
        min: None,
        max: None,
        description: "Trapezoid base angle gamma0 between knuckle arm and axle line at straight ahead, from the linkage geometry",
        depends_on: &[LinkageKingpinDistance, LinkageRackLength, LinkageRackOffset, LinkageArmLength, LinkageTieRodLength],
    },
];

// The value reference of every variable is its index: pin the enum to the table.
const _: () = {
    let mut i = 0;
    while i < VARIABLES.len() {
        assert!(VARIABLES[i].var as usize == i, "VARIABLES must list Var in declaration order");
        i += 1;
    }
    assert!(VARIABLES.len() == LinkageBaseAngle as usize + 1, "every Var needs a row in VARIABLES");
};

impl Var {
    /// The variable with value reference `vr`, if there is one.
    pub fn from_value_reference(vr: u32) -> Option<&'static Variable> {
        VARIABLES.get(vr as usize)
    }

    pub fn spec(self) -> &'static Variable {
        &VARIABLES[self as usize]
    }
}

/// Log categories declared in modelDescription.xml, with descriptions.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Mode switches, initialisation and resets"),
    ("logStatusDiscard", "Calls that return fmi2Discard: refused values (NaN, infinite, out of range), which change nothing, and steps that would leave the linkage's reach"),
    ("logStatusError", "Calls that return fmi2Error: calls in the wrong state, null pointers, unknown value references"),
    ("logAll", "Every call into the FMU"),
];

pub const MODEL_NAME: &str = "SteeringSystem";
pub const MODEL_DESCRIPTION: &str =
    "Steering system: steering wheel, double Cardan joint with intermediate shaft, compliant rack and pinion, exact tie-rod linkage";
/// Default experiment: 10 s at a 1 ms communication step.
pub const DEFAULT_STOP_TIME: f64 = 10.0;
pub const DEFAULT_STEP_SIZE: f64 = 1.0e-3;

/// What the FMU can do: written into the CoSimulation element and obeyed by the adapter.
pub struct Capabilities {
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

pub const CAPABILITIES: Capabilities = Capabilities {
    can_handle_variable_communication_step_size: true,
    can_interpolate_inputs: true,
    max_output_derivative_order: 0,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
    provides_directional_derivative: false,
};
