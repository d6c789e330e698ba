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

use super::outputs::OutputId;
use super::params::{MotorId, MotorParameter, ParameterId};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    /// Neither input nor output: the state derivatives, readable but never set.
    Local,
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
    /// Text; the adapter reads what it names (a file), the physics core never sees it.
    String,
}

/// A unit of the UnitDefinitions: its name, SI base-unit exponents (kg, m, s, rad, A) and
/// the display units offered for it as (name, factor) with display = factor * value.
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
    pub ampere: i32,
    pub display: &'static [(&'static str, f64)],
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// Every unit of either model (the steering's and the car's, modelDescription/car.rs); each
/// model description defines those its variables use.
pub const UNITS: &[Unit] = &[
    Unit { name: "rad", kg: 0, m: 0, s: 0, rad: 1, ampere: 0, display: &[("deg", DEG)] },
    Unit { name: "rad/s", kg: 0, m: 0, s: -1, rad: 1, ampere: 0, display: &[("deg/s", DEG)] },
    Unit { name: "rad/s2", kg: 0, m: 0, s: -2, rad: 1, ampere: 0, display: &[("deg/s2", DEG)] },
    Unit { name: "rad/m", kg: 0, m: -1, s: 0, rad: 1, ampere: 0, display: &[("deg/mm", DEG / 1000.0)] },
    Unit { name: "m", kg: 0, m: 1, s: 0, rad: 0, ampere: 0, display: &[("mm", 1000.0)] },
    Unit { name: "m/s", kg: 0, m: 1, s: -1, rad: 0, ampere: 0, display: &[("mm/s", 1000.0), ("km/h", 3.6)] },
    Unit { name: "m/s2", kg: 0, m: 1, s: -2, rad: 0, ampere: 0, display: &[("mm/s2", 1000.0)] },
    Unit { name: "m/rad", kg: 0, m: 1, s: 0, rad: -1, ampere: 0, display: &[("mm/deg", 1000.0 / DEG)] },
    Unit { name: "s", kg: 0, m: 0, s: 1, rad: 0, ampere: 0, display: &[] },
    Unit { name: "N", kg: 1, m: 1, s: -2, rad: 0, ampere: 0, display: &[] },
    Unit { name: "N.m", kg: 1, m: 2, s: -2, rad: 0, ampere: 0, display: &[] },
    Unit { name: "N.m/s", kg: 1, m: 2, s: -3, rad: 0, ampere: 0, display: &[] },
    Unit { name: "J", kg: 1, m: 2, s: -2, rad: 0, ampere: 0, display: &[] },
    Unit { name: "kg", kg: 1, m: 0, s: 0, rad: 0, ampere: 0, display: &[] },
    Unit { name: "kg.m2", kg: 1, m: 2, s: 0, rad: 0, ampere: 0, display: &[] },
    Unit { name: "N.m/rad", kg: 1, m: 2, s: -2, rad: -1, ampere: 0, display: &[("N.m/deg", 1.0 / DEG)] },
    Unit { name: "N.m.s/rad", kg: 1, m: 2, s: -1, rad: -1, ampere: 0, display: &[] },
    Unit { name: "N/m", kg: 1, m: 0, s: -2, rad: 0, ampere: 0, display: &[] },
    Unit { name: "N/rad", kg: 1, m: 1, s: -2, rad: -1, ampere: 0, display: &[("N/deg", 1.0 / DEG)] },
    Unit { name: "N.s/m", kg: 1, m: 0, s: -1, rad: 0, ampere: 0, display: &[] },
    Unit { name: "1", kg: 0, m: 0, s: 0, rad: 0, ampere: 0, display: &[] },
    Unit { name: "Hz", kg: 0, m: 0, s: -1, rad: 0, ampere: 0, display: &[] },
    Unit { name: "A", kg: 0, m: 0, s: 0, rad: 0, ampere: 1, display: &[] },
    Unit { name: "N.m/A", kg: 1, m: 2, s: -2, rad: 0, ampere: -1, display: &[] },
    Unit { name: "1/s", kg: 0, m: 0, s: -1, rad: 0, ampere: 0, display: &[] },
    Unit { name: "m.s", kg: 0, m: 1, s: 1, rad: 0, ampere: 0, display: &[] },
    Unit { name: "rad.s2/m", kg: 0, m: -1, s: 2, rad: 1, ampere: 0, display: &[("deg/g", DEG * 9.80665)] },
];


/// An input of the adapter (the driver's and the tyres').
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputId {
    Mode,
    SteeringWheelAngle,
    SteeringWheelTorque,
    MomentLeft,
    MomentRight,
    VehicleSpeed,
    AssistTorqueExternal,
    /// Steer-by-wire: the clutch back to the joints (Integer, 0 open, 1 closed).
    Clutch,
    /// Steer-by-wire: a host's mean road-wheel angle command (with `sbw.commandSource` 1).
    RoadWheelAngleExternal,
    /// Steer-by-wire: a host's feel torque for the hand-wheel motor (with `sbw.feelSource` 1).
    FeelTorqueExternal,
}

/// What a variable is bound to: an input, a quantity of the model's outputs, a parameter
/// of the physics core, the calculated base angle of the linkage, a continuous state that
/// no output quantity reports, a state derivative, or the boost map's file (a String).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Input(InputId),
    Output(OutputId),
    Parameter(ParameterId),
    LinkageBaseAngle,
    /// Element `i` of the continuous state vector (see [`STATES`]).
    State(usize),
    /// Derivative of element `i` of the continuous state vector: `der(STATES[i])`.
    Derivative(usize),
    /// A String parameter naming a map's CSV file (`assist.boostTable`, DESIGN.md 9;
    /// `sbw.ratioTable`, DESIGN.md 11); the adapter reads it and hands the core the map.
    Table(TableId),
}

/// The maps a String parameter names by their files: one path for both in the adapter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableId {
    /// `assist.boostTable`: the boost map over torsion-bar torque and speed.
    Boost,
    /// `sbw.ratioTable`: steer-by-wire law 3's map over steering-wheel angle and speed.
    Ratio,
}

pub struct Variable {
    pub var: Var,
    pub role: Role,
    pub name: &'static str,
    pub kind: Kind,
    pub causality: Causality,
    pub variability: Variability,
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    /// Start value (inputs and parameters); None for calculated variables and Strings
    /// (see [`Variable::start_string`]).
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: &'static str,
    /// For outputs: the inputs it depends on directly (no state in between) at a
    /// communication point; everything else an output shows comes from the state (the
    /// ModelStructure adds the states, see structure.rs). For state derivatives: every
    /// known (states and inputs) it depends on. For calculated parameters: the parameters
    /// it is calculated from.
    pub depends_on: &'static [Var],
}

/// A row's `var` before the table macro puts the row's own in.
const UNSET: Var = Var::DriverMode;

const fn input(input: InputId, name: &'static str, unit: &'static str, display_unit: Option<&'static str>, description: &'static str) -> Variable {
    Variable {
        var: UNSET,
        role: Role::Input(input),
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
    quantity: OutputId,
    name: &'static str,
    unit: &'static str,
    display_unit: Option<&'static str>,
    depends_on: &'static [Var],
    description: &'static str,
) -> Variable {
    Variable {
        var: UNSET,
        role: Role::Output(quantity),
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

/// A parameter row: name, start value and minimum are the physics core's
/// (src/model/params.rs), where each parameter is declared with its default and rule.
const fn parameter(
    id: ParameterId,
    variability: Variability,
    unit: &'static str,
    display_unit: Option<&'static str>,
    description: &'static str,
) -> Variable {
    Variable {
        var: UNSET,
        role: Role::Parameter(id),
        name: id.name(),
        kind: Kind::Real,
        causality: Causality::Parameter,
        variability,
        unit,
        display_unit,
        start: Some(id.default_value()),
        min: id.rule().min(),
        max: None,
        description,
        depends_on: &[],
    }
}

/// A motor parameter row (DESIGN.md 9 and 11): the one description of each parameter of a
/// motor, for either motor (`motor.*`, the assist or hand-wheel motor; `rackMotor.*`, the
/// rack motor of steer-by-wire); name, start value and range are the physics core's.
const fn motor_parameter(motor: MotorId, m: MotorParameter) -> Variable {
    use MotorParameter::*;
    let (unit, display_unit, description) = match m {
        Inertia => ("kg.m2", None, "Rotor inertia J_m of the motor (seen at the shaft it drives as N^2 J_m)"),
        Damping => ("N.m.s/rad", None, "Rotor damping c_m of the motor (seen at the shaft it drives as N^2 c_m)"),
        Reduction => ("1", None,
            "Reduction N of the motor's gear: rotor angle per angle of the shaft it drives (at the rack per pinion-equivalent angle s / r_p; greater than 0)"),
        GearStiffness => ("N.m/rad", None,
            "Stiffness of the motor's gear at the driven shaft; 0 = a rigid gear (the rotor turns with the shaft), above 0 the rotor is a body of its own"),
        GearLash => ("rad", Some("deg"), "Free play of the motor's compliant gear at the driven shaft"),
        GearFriction => ("N.m", None, "Friction T_0 of the motor's gear without load, at the driven shaft (event-free)"),
        GearEfficiency => ("1", None,
            "Forward efficiency eta of the motor's gear, in (0, 1]: its friction grows by (1 - eta) |N T_m| with the torque it carries"),
        PeakTorque => ("N.m", None, "Peak torque of the motor (its current limit; greater than 0)"),
        CornerSpeed => ("rad/s", None, "Rotor speed up to which the motor's peak torque is available (below the no-load speed)"),
        NoLoadSpeed => ("rad/s", None,
            "Rotor speed at which the supply leaves the motor no torque while it drives: its limit falls linearly from the corner speed to 0 here"),
        TorqueConstant => ("N.m/A", None, "Torque constant k_t of the motor: the current is the torque over k_t (greater than 0)"),
    };
    let id = ParameterId::Motor(motor, m);
    Variable { max: id.rule().max(), ..parameter(id, Variability::Tunable, unit, display_unit, description) }
}

/// An Integer parameter row (fixed): name, start value and range are the physics core's, as
/// for [`parameter`].
const fn integer_parameter(id: ParameterId, description: &'static str) -> Variable {
    Variable {
        var: UNSET,
        role: Role::Parameter(id),
        name: id.name(),
        kind: Kind::Integer,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        unit: "",
        display_unit: None,
        start: Some(id.default_value()),
        min: id.rule().min(),
        max: id.rule().max(),
        description,
        depends_on: &[],
    }
}

/// A state-derivative row `der(<state>)`: local (read, never set), continuous, in the
/// state's unit per second; `depends_on` lists every state and input it depends on.
const fn derivative(
    state: usize,
    name: &'static str,
    unit: &'static str,
    display_unit: Option<&'static str>,
    depends_on: &'static [Var],
    description: &'static str,
) -> Variable {
    Variable {
        var: UNSET,
        role: Role::Derivative(state),
        name,
        kind: Kind::Real,
        causality: Causality::Local,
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

/// Declares the table: each row's identifier becomes a variant of [`Var`] in row order,
/// which is the value reference, so a new variable is one row.
macro_rules! variables {
    ($( $var:ident => $row:expr, )*) => {
        /// Every variable, in value-reference order.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        #[repr(u32)]
        pub enum Var {
            $( $var, )*
        }

        pub const VARIABLES: &[Variable] = &[$( Variable { var: Var::$var, ..$row }, )*];
    };
}

use Variability::{Fixed, Tunable};
use Var::*;

/// Direct feedthrough of the steering-wheel input: in angle mode the shaft kinematics
/// follow the driver's angle at once; the mode selects which input is used.
const ANGLE_PATH: &[Var] = &[DriverMode, DriverSteeringWheelAngle];
const ANGLE_OR_TORQUE: &[Var] = &[DriverMode, DriverSteeringWheelAngle, DriverSteeringWheelTorque];
const MOMENTS: &[Var] = &[KingpinMomentLeft, KingpinMomentRight];
/// Without a lag, the assist follows the torsion bar (so the angle input), the speed and
/// the host's torque at once.
const ASSIST_INPUTS: &[Var] = &[DriverMode, DriverSteeringWheelAngle, VehicleSpeed, AssistTorqueExternal];
const STATE_ONLY: &[Var] = &[];

// What each state derivative depends on (states and inputs; parameters are not knowns in
// FMI 2.0). The steering wheel's and the rack's positions integrate their speeds; the
// steering wheel's acceleration sees the torsion bar (both bodies' angles and speeds), the
// gear (the rack) and the driver; the lower column, the rack and the assist see
// everything the assist reads as well, and the rack the kingpin moments.
const DER_SW_SPEED: &[Var] = &[
    SteeringWheelAngle, SteeringWheelSpeed, ColumnAngle, ColumnSpeed, RackPosition, RackVelocity,
    DriverMode, DriverSteeringWheelAngle, DriverSteeringWheelTorque,
];
const DER_COLUMN_ANGLE: &[Var] = &[SteeringWheelSpeed, ColumnSpeed];
// In steer-by-wire the hand-wheel motor's feel torque reads the rack force the rack motor
// sees (the rack, its motor and its loop, the road-wheel command and the kingpin moments)
// and the host's feel torque; the clutch switches between the two drive trains.
const DER_WITH_ASSIST: &[Var] = &[
    SteeringWheelAngle, SteeringWheelSpeed, ColumnAngle, ColumnSpeed, RackPosition, RackVelocity, AssistLaggedTorque,
    MotorAngle, MotorSpeed, TorqueSensorLaggedTorque, RackMotorAngle, RackMotorSpeed, SbwRackLoopIntegral,
    SbwRackReferencePosition, SbwRackReferenceVelocity,
    DriverMode, DriverSteeringWheelAngle, DriverSteeringWheelTorque, KingpinMomentLeft, KingpinMomentRight,
    VehicleSpeed, AssistTorqueExternal, SbwClutch, SbwRoadWheelAngleExternal, SbwFeelTorqueExternal,
];
const DER_RACK_VELOCITY: &[Var] = &[
    SteeringWheelAngle, SteeringWheelSpeed, ColumnAngle, ColumnSpeed, RackPosition, RackVelocity, AssistLaggedTorque,
    MotorAngle, MotorSpeed, TorqueSensorLaggedTorque, RackMotorAngle, RackMotorSpeed, SbwRackLoopIntegral,
    SbwRackReferencePosition, SbwRackReferenceVelocity,
    DriverMode, DriverSteeringWheelAngle, DriverSteeringWheelTorque, KingpinMomentLeft, KingpinMomentRight,
    VehicleSpeed, AssistTorqueExternal, SbwClutch, SbwRoadWheelAngleExternal,
];
// The rack motor's rotor turns with the rack (a rigid gear) or on its own; the rack loop's
// integral follows the tracking error (the command and the rack).
const DER_RACK_MOTOR_ANGLE: &[Var] = &[RackVelocity, RackMotorSpeed];
// The loop's states follow the command (the steering wheel, the speed, the host) and the
// rack; the reference is governed by the rack motor's limit (its rotor's speed).
const DER_RACK_LOOP: &[Var] = &[
    SteeringWheelAngle, SteeringWheelSpeed, RackPosition, RackVelocity, RackMotorAngle, RackMotorSpeed, SbwRackLoopIntegral,
    SbwRackReferencePosition, SbwRackReferenceVelocity,
    DriverMode, DriverSteeringWheelAngle, VehicleSpeed, SbwClutch, SbwRoadWheelAngleExternal,
];
/// The road-wheel command follows the steering-wheel angle input at once (angle mode), the
/// speed (the law's schedule) and the host's command; the rack loop's outputs the rack too.
const COMMAND_INPUTS: &[Var] = &[DriverMode, DriverSteeringWheelAngle, VehicleSpeed, SbwClutch, SbwRoadWheelAngleExternal];
const FEEL_INPUTS: &[Var] = &[
    DriverMode, DriverSteeringWheelAngle, DriverSteeringWheelTorque, KingpinMomentLeft, KingpinMomentRight, VehicleSpeed,
    AssistTorqueExternal, SbwClutch, SbwRoadWheelAngleExternal, SbwFeelTorqueExternal,
];
// The rotor turns with the shaft it drives (a rigid gear: the column, the output shaft or
// the rack) or on its own (a compliant gear); the sensor's filter follows the bar's twist.
const DER_MOTOR_ANGLE: &[Var] = &[ColumnAngle, ColumnSpeed, RackVelocity, MotorSpeed, SbwClutch];
const DER_SENSOR: &[Var] = &[SteeringWheelAngle, ColumnAngle, TorqueSensorLaggedTorque, DriverMode, DriverSteeringWheelAngle];

variables! {
    DriverMode => Variable {
        var: UNSET,
        role: Role::Input(InputId::Mode),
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
    DriverSteeringWheelAngle => input(InputId::SteeringWheelAngle, "driver.steeringWheelAngle", "rad", Some("deg"),
        "Prescribed steering-wheel angle in angle mode, positive steers left; in torque mode its value at initialisation is the starting angle"),
    DriverSteeringWheelTorque => input(InputId::SteeringWheelTorque, "driver.steeringWheelTorque", "N.m", None,
        "Driver torque on the steering wheel in torque mode, positive steers left"),
    KingpinMomentLeft => input(InputId::MomentLeft, "kingpin.momentLeft", "N.m", None,
        "Moment about the left kingpin from the tyre, positive when it steers the wheel left"),
    KingpinMomentRight => input(InputId::MomentRight, "kingpin.momentRight", "N.m", None,
        "Moment about the right kingpin from the tyre, positive when it steers the wheel left"),
    WheelAngleLeft => output(OutputId::WheelAngleLeft, "wheel.angleLeft", "rad", Some("deg"), STATE_ONLY, "Left wheel steer angle about its kingpin, positive left"),
    WheelAngleRight => output(OutputId::WheelAngleRight, "wheel.angleRight", "rad", Some("deg"), STATE_ONLY, "Right wheel steer angle about its kingpin, positive left"),
    WheelAngleMean => output(OutputId::WheelAngleMean, "wheel.angleMean", "rad", Some("deg"), STATE_ONLY, "Mean of the left and right wheel angles"),
    SteeringWheelAngle => output(OutputId::SteeringWheelAngle, "steeringWheel.angle", "rad", Some("deg"), ANGLE_PATH, "Steering-wheel angle, positive left"),
    SteeringWheelSpeed => output(OutputId::SteeringWheelSpeed, "steeringWheel.speed", "rad/s", Some("deg/s"), ANGLE_PATH,
        "Steering-wheel angular speed (angle mode: the angle input's first derivative for the step, zero without one: the input is held)"),
    SteeringWheelTorque => output(OutputId::SteeringWheelTorque, "steeringWheel.torque", "N.m", None, ANGLE_OR_TORQUE,
        "Steering-wheel torque the driver applies, positive twisting to the left (the reaction felt in the hands is its opposite): what it takes to follow the angle input in angle mode, the torque input in torque mode"),
    CardanIntermediateAngle => output(OutputId::IntermediateAngle, "cardan.intermediateAngle", "rad", Some("deg"), ANGLE_PATH,
        "Intermediate-shaft angle phi relative to straight ahead"),
    CardanOutputAngle => output(OutputId::OutputAngle, "cardan.outputAngle", "rad", Some("deg"), ANGLE_PATH,
        "Output-shaft angle theta_o relative to straight ahead (pinion side of the compliance)"),
    PinionAngle => output(OutputId::PinionAngle, "pinion.angle", "rad", Some("deg"), STATE_ONLY, "Pinion angle s / r_p meshing with the rack"),
    PinionTorque => output(OutputId::PinionTorque, "pinion.torque", "N.m", None, ANGLE_PATH, "Gear torque T_g transmitted through the steering-gear compliance"),
    RackPosition => output(OutputId::RackPosition, "rack.position", "m", Some("mm"), STATE_ONLY, "Rack position s, positive steers left"),
    RackVelocity => output(OutputId::RackVelocity, "rack.velocity", "m/s", Some("mm/s"), STATE_ONLY, "Rack velocity"),
    RackForce => output(OutputId::RackForce, "rack.force", "N", None, MOMENTS, "Rack force of the kingpin moments by virtual work, F_ext = M_L dDelta_L/ds + M_R dDelta_R/ds"),
    RackStopForce => output(OutputId::StopForce, "rack.stopForce", "N", None, STATE_ONLY, "Force of the rack end stops (zero inside the travel limit)"),
    RatioShaft => output(OutputId::ShaftRatio, "ratio.shaft", "1", None, ANGLE_PATH, "Shaft ratio i_u of the universal gearing: output speed over steering-wheel speed"),
    RatioLinkage => output(OutputId::LinkageRatio, "ratio.linkage", "rad/m", Some("deg/mm"), STATE_ONLY, "Linkage ratio d(delta_m)/ds of the mean wheel angle over rack travel"),
    RatioOverall => output(OutputId::OverallRatio, "ratio.overall", "1", None, ANGLE_PATH, "Overall steering ratio d(theta_sw)/d(delta_m) = 1 / (i_u r_p d(delta_m)/ds)"),
    SystemEnergy => output(OutputId::Energy, "system.energy", "J", None, ANGLE_PATH,
        "Kinetic energy of steering wheel and rack (with wheels) plus elastic energy of the gear compliance"),
    CardanBendAngle1 => parameter(ParameterId::BendAngle1, Fixed, "rad", Some("deg"),
        "Bend angle beta1 between input shaft and intermediate shaft (below 90 deg)"),
    CardanBendAngle2 => parameter(ParameterId::BendAngle2, Fixed, "rad", Some("deg"),
        "Bend angle beta2 between intermediate shaft and output shaft (below 90 deg)"),
    CardanPhaseAngle => parameter(ParameterId::PhaseAngle, Fixed, "rad", Some("deg"),
        "Phase angle alpha between the two yokes on the intermediate shaft (0 = in phase)"),
    CardanPlaneAngle => parameter(ParameterId::PlaneAngle, Fixed, "rad", Some("deg"),
        "Plane angle psi between the two bend planes (0 = coplanar)"),
    CardanInitialAngle => parameter(ParameterId::InitialAngle, Fixed, "rad", Some("deg"),
        "Initial angle theta0 of the input yoke from bend plane 1 at straight ahead"),
    SteeringWheelInertia => parameter(ParameterId::SteeringWheelInertia, Tunable, "kg.m2", None,
        "Inertia J_sw of steering wheel and input shaft (greater than 0)"),
    SteeringWheelDamping => parameter(ParameterId::SteeringWheelDamping, Tunable, "N.m.s/rad", None,
        "Damping c_sw of the steering column"),
    GearPinionRadius => parameter(ParameterId::PinionRadius, Fixed, "m", Some("mm"),
        "Pinion pitch radius r_p (C-factor 2 pi r_p; greater than 0)"),
    GearStiffness => parameter(ParameterId::GearStiffness, Tunable, "N.m/rad", None,
        "Torsional stiffness k_g of the steering gear between output shaft and rack (greater than 0)"),
    GearDamping => parameter(ParameterId::GearDamping, Tunable, "N.m.s/rad", None,
        "Torsional damping c_g of the steering gear"),
    RackMass => parameter(ParameterId::RackMass, Tunable, "kg", None, "Rack mass m_r (greater than 0)"),
    RackDamping => parameter(ParameterId::RackDamping, Tunable, "N.s/m", None, "Rack damping c_r"),
    RackTravelLimit => parameter(ParameterId::TravelLimit, Fixed, "m", Some("mm"),
        "Rack travel s_max to either end stop (greater than 0; the linkage must stay clear of its toggle within it)"),
    RackStopStiffness => parameter(ParameterId::StopStiffness, Tunable, "N/m", None,
        "Stiffness of the rack end stops beyond the travel limit (greater than 0)"),
    RackStopDamping => parameter(ParameterId::StopDamping, Tunable, "N.s/m", None,
        "Damping of the rack end stops, fully engaged 0.5 mm into the stop"),
    WheelKingpinInertia => parameter(ParameterId::KingpinInertia, Tunable, "kg.m2", None,
        "Inertia J_kp of one wheel about its kingpin"),
    LinkageKingpinDistance => parameter(ParameterId::KingpinDistance, Fixed, "m", Some("mm"),
        "Distance n between the kingpins"),
    LinkageRackLength => parameter(ParameterId::RackLength, Fixed, "m", Some("mm"),
        "Rack length p between the inner ball joints"),
    LinkageRackOffset => parameter(ParameterId::RackOffset, Fixed, "m", Some("mm"),
        "Rack offset d from the kingpin line, positive behind it (not zero)"),
    LinkageArmLength => parameter(ParameterId::ArmLength, Fixed, "m", Some("mm"), "Knuckle-arm length q"),
    LinkageTieRodLength => parameter(ParameterId::TieRodLength, Fixed, "m", Some("mm"), "Tie-rod length j"),
    LinkageBaseAngle => Variable {
        var: UNSET,
        role: Role::LinkageBaseAngle,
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
    // Power assist, torsion bar, friction and the variable-ratio rack (DESIGN.md 5).
    VehicleSpeed => input(InputId::VehicleSpeed, "vehicle.speed", "m/s", Some("km/h"),
        "Vehicle speed, read by the assist: the boost falls with it, active damping and return grow with it"),
    AssistTorqueExternal => input(InputId::AssistTorqueExternal, "assist.torqueExternal", "N.m", None,
        "Assist torque of a host's own EPS controller, added to the assist law's before its limit (positive steers left)"),
    TorsionBarTorque => output(OutputId::TorsionBarTorque, "torsionBar.torque", "N.m", None, ANGLE_PATH,
        "Torsion-bar torque k_tb (theta_sw - theta_c) + c_tb (omega_sw - omega_c) with assist; without, the torque the rigid column carries into the Cardan joints, i_u T_g"),
    AssistTorque => output(OutputId::AssistTorque, "assist.torque", "N.m", None, ASSIST_INPUTS,
        "Assist torque where it acts: on the lower column, on the pinion, or on the rack as the pinion-equivalent torque"),
    ColumnAngle => output(OutputId::ColumnAngle, "column.angle", "rad", Some("deg"), ANGLE_PATH,
        "Lower-column angle theta_c, the Cardan chain's input (the steering-wheel angle without assist)"),
    FrictionColumnTorque => output(OutputId::ColumnFrictionTorque, "friction.columnTorque", "N.m", None, ANGLE_PATH,
        "Column friction torque (on the lower column with assist, on the steering wheel without), opposing its motion when positive"),
    FrictionRackForce => output(OutputId::RackFrictionForce, "friction.rackForce", "N", None, STATE_ONLY,
        "Rack friction force, opposing the rack's motion when positive"),
    RatioGear => output(OutputId::GearRatio, "ratio.gear", "m/rad", Some("mm/deg"), STATE_ONLY,
        "Local pinion radius ds/d(theta_p) of the rack and pinion (constant, or the variable-ratio rack's)"),
    AssistType => integer_parameter(ParameterId::AssistType,
        "Power assist: 0 none (manual steering, rigid column), 1 on the column (above the Cardan joints), 2 on the pinion, 3 on the rack; with assist the column has a torsion bar"),
    AssistGain => parameter(ParameterId::AssistGain, Tunable, "1", None,
        "Assist gain G_0 at standstill: assist torque per N.m of torsion-bar torque beyond the dead band; G(V) = G_0 / (1 + V / V_ref)"),
    AssistReferenceSpeed => parameter(ParameterId::AssistReferenceSpeed, Tunable, "m/s", Some("km/h"),
        "Reference speed V_ref: the gain has halved there, and active damping and return are fully on (greater than 0)"),
    AssistDeadband => parameter(ParameterId::AssistDeadband, Tunable, "N.m", None, "Torsion-bar torque T_0 below which there is no boost"),
    AssistMaxTorque => parameter(ParameterId::AssistMaxTorque, Tunable, "N.m", None, "Limit T_max of the total assist torque"),
    AssistTimeConstant => parameter(ParameterId::AssistTimeConstant, Tunable, "s", None,
        "Time constant tau_a of the assist's first-order lag (0: no lag)"),
    AssistActiveDamping => parameter(ParameterId::AssistActiveDamping, Tunable, "N.m.s/rad", None,
        "Active damping c_a of the lower column's speed, scheduled with s(V) = min(1, V / V_ref)"),
    AssistActiveReturn => parameter(ParameterId::AssistActiveReturn, Tunable, "N.m/rad", None,
        "Active return k_a of the lower column toward centre, scheduled with s(V)"),
    TorsionBarStiffness => parameter(ParameterId::TorsionBarStiffness, Tunable, "N.m/rad", None,
        "Torsion-bar stiffness k_tb between steering wheel and lower column (with assist; greater than 0)"),
    TorsionBarDamping => parameter(ParameterId::TorsionBarDamping, Tunable, "N.m.s/rad", None, "Torsion-bar damping c_tb"),
    ColumnInertia => parameter(ParameterId::ColumnInertia, Tunable, "kg.m2", None,
        "Inertia J_c of the lower column with what turns with it (with assist; greater than 0)"),
    ColumnDamping => parameter(ParameterId::ColumnDamping, Tunable, "N.m.s/rad", None, "Damping c_c of the lower column to ground"),
    ColumnFrictionTorque => parameter(ParameterId::ColumnFrictionTorque, Tunable, "N.m", None,
        "Column friction level (sliding torque); on the lower column with assist, on the steering wheel without; 0 = none"),
    ColumnFrictionStiffness => parameter(ParameterId::ColumnFrictionStiffness, Tunable, "N.m/rad", None,
        "Presliding (bristle) stiffness of the column friction (greater than 0)"),
    RackFrictionForce => parameter(ParameterId::RackFrictionForce, Tunable, "N", None, "Rack friction level (sliding force); 0 = none"),
    RackFrictionStiffness => parameter(ParameterId::RackFrictionStiffness, Tunable, "N/m", None,
        "Presliding (bristle) stiffness of the rack friction (greater than 0)"),
    GearPinionRadiusEnd => parameter(ParameterId::PinionRadiusEnd, Fixed, "m", Some("mm"),
        "Pinion radius r_1 beyond gear.variableRatioEnd (variable-ratio rack); 0 = the same as gear.pinionRadius, a constant ratio"),
    GearVariableRatioStart => parameter(ParameterId::VariableRatioStart, Fixed, "m", Some("mm"),
        "Rack travel s_1 where the ratio blend starts (the pinion radius is gear.pinionRadius within +-s_1)"),
    GearVariableRatioEnd => parameter(ParameterId::VariableRatioEnd, Fixed, "m", Some("mm"),
        "Rack travel s_2 where the ratio blend ends (greater than s_1 when the ratio varies)"),
    // Model Exchange: the one state no output quantity reports, and the state derivatives
    // in state order (STATES). Appended: value references are positions.
    ColumnSpeed => Variable {
        var: UNSET,
        role: Role::State(3),
        name: "column.speed",
        kind: Kind::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: "rad/s",
        display_unit: Some("deg/s"),
        start: None,
        min: None,
        max: None,
        description: "Lower-column speed omega_c (the steering wheel's without assist)",
        depends_on: ANGLE_PATH,
    },
    DerSteeringWheelAngle => derivative(0, "der(steeringWheel.angle)", "rad/s", Some("deg/s"), &[SteeringWheelSpeed],
        "Derivative of the continuous state steeringWheel.angle"),
    DerSteeringWheelSpeed => derivative(1, "der(steeringWheel.speed)", "rad/s2", Some("deg/s2"), DER_SW_SPEED,
        "Derivative of the continuous state steeringWheel.speed: the steering wheel's angular acceleration"),
    DerColumnAngle => derivative(2, "der(column.angle)", "rad/s", Some("deg/s"), DER_COLUMN_ANGLE,
        "Derivative of the continuous state column.angle"),
    DerColumnSpeed => derivative(3, "der(column.speed)", "rad/s2", Some("deg/s2"), DER_WITH_ASSIST,
        "Derivative of the continuous state column.speed: the lower column's angular acceleration"),
    DerRackPosition => derivative(4, "der(rack.position)", "m/s", Some("mm/s"), &[RackVelocity],
        "Derivative of the continuous state rack.position"),
    DerRackVelocity => derivative(5, "der(rack.velocity)", "m/s2", Some("mm/s2"), DER_RACK_VELOCITY,
        "Derivative of the continuous state rack.velocity: the rack's acceleration"),
    DerAssistTorque => derivative(6, "der(assist.laggedTorque)", "N.m/s", None, DER_WITH_ASSIST,
        "Derivative of the continuous state assist.laggedTorque (the assist's first-order lag)"),
    DriverAngleFilterFrequency => parameter(ParameterId::AngleFilterFrequency, Tunable, "Hz", None,
        "Model Exchange, angle input: frequency f of the critically damped second-order filter the steering wheel follows driver.steeringWheelAngle through (w = 2 pi f; greater than 0)"),
    // The assist lag's state: assist.torque itself follows the demand at once when there is
    // no lag, so it cannot be the state.
    AssistLaggedTorque => Variable {
        var: UNSET,
        role: Role::State(6),
        name: "assist.laggedTorque",
        kind: Kind::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: "N.m",
        display_unit: None,
        start: None,
        min: None,
        max: None,
        description: "Assist torque after its first-order lag (assist.timeConstant), the lag's continuous state; it stays 0 without a lag, when assist.torque follows the demand at once",
        depends_on: STATE_ONLY,
    },
    // Inputs inside a Co-Simulation step (DESIGN.md 3.1).
    DriverAngleInterpolation => integer_parameter(ParameterId::AngleInterpolation,
        "Co-Simulation, angle input, a step without input derivatives: 1 = the steering wheel ramps from where it is to the value set, over the step (the rate a host that sends values only cannot send, one step late; never past the value), 0 = the value set is held over the step"),
    // The assist actuator: motor and gear, torque sensor, stops and lash (DESIGN.md 9).
    MotorInertia => motor_parameter(MotorId::Hand, MotorParameter::Inertia),
    MotorDamping => motor_parameter(MotorId::Hand, MotorParameter::Damping),
    MotorReduction => motor_parameter(MotorId::Hand, MotorParameter::Reduction),
    MotorGearStiffness => motor_parameter(MotorId::Hand, MotorParameter::GearStiffness),
    MotorGearLash => motor_parameter(MotorId::Hand, MotorParameter::GearLash),
    MotorGearFriction => motor_parameter(MotorId::Hand, MotorParameter::GearFriction),
    MotorGearEfficiency => motor_parameter(MotorId::Hand, MotorParameter::GearEfficiency),
    MotorPeakTorque => motor_parameter(MotorId::Hand, MotorParameter::PeakTorque),
    MotorCornerSpeed => motor_parameter(MotorId::Hand, MotorParameter::CornerSpeed),
    MotorNoLoadSpeed => motor_parameter(MotorId::Hand, MotorParameter::NoLoadSpeed),
    MotorTorqueConstant => motor_parameter(MotorId::Hand, MotorParameter::TorqueConstant),
    TorqueSensorTimeConstant => parameter(ParameterId::SensorTimeConstant, Tunable, "s", None,
        "Time constant of the torque sensor's first-order filter (0: none)"),
    AssistTorqueDerivativeTime => parameter(ParameterId::AssistTorqueDerivativeTime, Tunable, "s", None,
        "Torque-derivative compensation tau_d of the assist controller: the law boosts the sensor's torque plus k_tb tau_d times the twist's rate"),
    TorsionBarMaxTwist => parameter(ParameterId::TorsionBarMaxTwist, Tunable, "rad", Some("deg"),
        "Twist of the torsion bar at which it meets its stop"),
    TorsionBarStopStiffness => parameter(ParameterId::TorsionBarStopStiffness, Tunable, "N.m/rad", None,
        "Stiffness of the torsion bar's stop beyond torsionBar.maxTwist (0: no stop)"),
    GearLash => parameter(ParameterId::GearLash, Tunable, "rad", Some("deg"),
        "Total free play between the Cardan joints' output and the pinion (the joints' clearance and the mesh's backlash, lumped): a dead zone in the gear spring, damped only in contact"),
    MotorAngle => output(OutputId::MotorAngle, "motor.angle", "rad", Some("deg"), ANGLE_PATH,
        "Rotor angle of the assist motor (with a rigid gear the driven shaft's times motor.reduction; 0 without assist)"),
    MotorSpeed => output(OutputId::MotorSpeed, "motor.speed", "rad/s", Some("deg/s"), ANGLE_PATH, "Rotor speed of the assist motor"),
    MotorTorque => output(OutputId::MotorTorque, "motor.torque", "N.m", None, ASSIST_INPUTS,
        "Torque the assist motor delivers T_m, within its peak torque and the supply's speed-dependent limit (assist.torque = N T_m)"),
    MotorCurrent => output(OutputId::MotorCurrent, "motor.current", "A", None, ASSIST_INPUTS, "Current of the assist motor, motor.torque / motor.torqueConstant"),
    TorqueSensorTorque => output(OutputId::SensorTorque, "torqueSensor.torque", "N.m", None, ANGLE_PATH,
        "The torque sensor's reading: the torsion bar's twist times its stiffness (not its damping or its stop), through the sensor's filter"),
    FrictionGearTorque => output(OutputId::GearFrictionTorque, "friction.gearTorque", "N.m", None, ASSIST_INPUTS,
        "Friction of the motor's gear at the driven shaft, T_0 + (1 - eta) |N T_m| when it slides, opposing its turning when positive"),
    // The sensor filter's state: torqueSensor.torque itself follows the twist at once when
    // there is no filter, so it cannot be the state.
    TorqueSensorLaggedTorque => Variable {
        var: UNSET,
        role: Role::State(9),
        name: "torqueSensor.laggedTorque",
        kind: Kind::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: "N.m",
        display_unit: None,
        start: None,
        min: None,
        max: None,
        description: "The torque sensor's reading after its first-order filter (torqueSensor.timeConstant), the filter's continuous state; it stays 0 without a filter, when torqueSensor.torque follows the twist at once",
        depends_on: STATE_ONLY,
    },
    DerMotorAngle => derivative(7, "der(motor.angle)", "rad/s", Some("deg/s"), DER_MOTOR_ANGLE,
        "Derivative of the continuous state motor.angle"),
    DerMotorSpeed => derivative(8, "der(motor.speed)", "rad/s2", Some("deg/s2"), DER_RACK_VELOCITY,
        "Derivative of the continuous state motor.speed: the rotor's angular acceleration"),
    DerTorqueSensorLaggedTorque => derivative(9, "der(torqueSensor.laggedTorque)", "N.m/s", None, DER_SENSOR,
        "Derivative of the continuous state torqueSensor.laggedTorque (the sensor's first-order filter)"),
    // The boost map (DESIGN.md 9): a String parameter; the adapter reads its file.
    AssistBoostTable => Variable {
        var: UNSET,
        role: Role::Table(TableId::Boost),
        name: "assist.boostTable",
        kind: Kind::String,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        unit: "",
        display_unit: None,
        start: None,
        min: None,
        max: None,
        description: "Boost map: a CSV file, absolute or relative to the .fmu's resources folder (e.g. boost/column-eps.csv), read when set and checked when initialisation ends: first row the vehicle speeds (m/s), first column the torques the controller reads (N.m, from 0 up: the torque sensor's, with its derivative term), cells the assist torque (N.m) where the assist acts; bilinear, odd in torque, held beyond its ends. It replaces assist.gain, assist.deadband and the gain's reference speed (assist.referenceSpeed still schedules active damping and return); empty = the law",
        depends_on: &[],
    },
    // Steer-by-wire (DESIGN.md 11): the architecture, the ratio law, the rack loop, the feel,
    // the clutch and the rack motor. Appended: value references are positions.
    SteeringArchitecture => integer_parameter(ParameterId::Architecture,
        "Architecture: 0 mechanical (shaft and Cardan joints from the steering wheel to the rack), 1 steer-by-wire (the column cut: the ratio law drives the rack motor, the hand-wheel motor motor.* gives the feel, sbw.clutch joins the column to the joints)"),
    SbwRatioLaw => integer_parameter(ParameterId::RatioLaw,
        "Steer-by-wire ratio law: 0 constant (sbw.ratio), 1 speed-dependent (sbw.ratioLow to sbw.ratioHigh between sbw.speedLow and sbw.speedHigh), 2 constant yaw-rate gain (sbw.yawRateGain), 3 a map"),
    SbwRatio => parameter(ParameterId::Ratio, Tunable, "1", None, "Steer-by-wire, law 0: steering-wheel angle over mean road-wheel angle (greater than 0)"),
    SbwRatioLow => parameter(ParameterId::RatioLow, Tunable, "1", None, "Steer-by-wire, law 1: the ratio up to sbw.speedLow"),
    SbwRatioHigh => parameter(ParameterId::RatioHigh, Tunable, "1", None, "Steer-by-wire, law 1: the ratio from sbw.speedHigh"),
    SbwSpeedLow => parameter(ParameterId::SpeedLow, Tunable, "m/s", Some("km/h"), "Steer-by-wire, law 1: the speed up to which sbw.ratioLow holds (below sbw.speedHigh)"),
    SbwSpeedHigh => parameter(ParameterId::SpeedHigh, Tunable, "m/s", Some("km/h"), "Steer-by-wire, law 1: the speed from which sbw.ratioHigh holds; a C1 blend between"),
    SbwYawRateGain => parameter(ParameterId::YawRateGain, Tunable, "1/s", None,
        "Steer-by-wire, law 2: the steady yaw-rate gain K_r to steering-wheel angle; i(V) = V / (K_r (L + K_us V^2)) within [sbw.ratioMin, sbw.ratioMax]"),
    SbwWheelbase => parameter(ParameterId::Wheelbase, Tunable, "m", None, "Steer-by-wire, law 2: the wheelbase L of the single track"),
    SbwUndersteerGradient => parameter(ParameterId::UndersteerGradient, Tunable, "rad.s2/m", None,
        "Steer-by-wire, law 2: the understeer gradient K_us (delta = L / R + K_us a_y)"),
    SbwRatioMin => parameter(ParameterId::RatioMin, Tunable, "1", None, "Steer-by-wire, law 2: the smallest ratio"),
    SbwRatioMax => parameter(ParameterId::RatioMax, Tunable, "1", None, "Steer-by-wire, law 2: the largest ratio"),
    SbwCommandSource => Variable { variability: Tunable, ..integer_parameter(ParameterId::CommandSource,
        "Steer-by-wire: 0 the ratio law makes the road-wheel command, 1 the input sbw.roadWheelAngleExternal does (lane keeping, automated driving)") },
    SbwRackBandwidth => parameter(ParameterId::RackBandwidth, Tunable, "Hz", None,
        "Steer-by-wire: bandwidth (natural frequency) of the rack position loop, placed on the rack's effective mass with the rack motor's rotor"),
    SbwRackDampingRatio => parameter(ParameterId::RackDampingRatio, Tunable, "1", None, "Steer-by-wire: damping ratio of the rack position loop"),
    SbwFeelGain => parameter(ParameterId::FeelGain, Tunable, "1", None,
        "Steer-by-wire: the feel's gain G_f on the rack force the rack motor sees, times the law's gear ds/d(theta_sw); the torque is g(V) = G_f / (1 + B / (1 + |V| / V_f)) of that (1: the manual system's before the boost)"),
    SbwFeelDamping => parameter(ParameterId::FeelDamping, Tunable, "N.m.s/rad", None, "Steer-by-wire: the feel's damping of the steering wheel's speed"),
    SbwFeelFriction => parameter(ParameterId::FeelFriction, Tunable, "N.m", None, "Steer-by-wire: the feel's friction level (event-free)"),
    SbwFeelStiffness => parameter(ParameterId::FeelStiffness, Tunable, "N.m/rad", None, "Steer-by-wire: the feel's centring stiffness"),
    SbwEndStopStiffness => parameter(ParameterId::EndStopStiffness, Tunable, "N.m/rad", None,
        "Steer-by-wire: stiffness of the virtual end stop beyond the steering-wheel angle at which the ratio law reaches full rack travel"),
    SbwFeelSource => Variable { variability: Tunable, ..integer_parameter(ParameterId::FeelSource,
        "Steer-by-wire: 0 the feel law drives the hand-wheel motor, 1 the input sbw.feelTorqueExternal does") },
    RackMotorInertia => motor_parameter(MotorId::Rack, MotorParameter::Inertia),
    RackMotorDamping => motor_parameter(MotorId::Rack, MotorParameter::Damping),
    RackMotorReduction => motor_parameter(MotorId::Rack, MotorParameter::Reduction),
    RackMotorGearStiffness => motor_parameter(MotorId::Rack, MotorParameter::GearStiffness),
    RackMotorGearLash => motor_parameter(MotorId::Rack, MotorParameter::GearLash),
    RackMotorGearFriction => motor_parameter(MotorId::Rack, MotorParameter::GearFriction),
    RackMotorGearEfficiency => motor_parameter(MotorId::Rack, MotorParameter::GearEfficiency),
    RackMotorPeakTorque => motor_parameter(MotorId::Rack, MotorParameter::PeakTorque),
    RackMotorCornerSpeed => motor_parameter(MotorId::Rack, MotorParameter::CornerSpeed),
    RackMotorNoLoadSpeed => motor_parameter(MotorId::Rack, MotorParameter::NoLoadSpeed),
    RackMotorTorqueConstant => motor_parameter(MotorId::Rack, MotorParameter::TorqueConstant),
    SbwClutch => Variable {
        var: UNSET,
        role: Role::Input(InputId::Clutch),
        name: "sbw.clutch",
        kind: Kind::Integer,
        causality: Causality::Input,
        variability: Variability::Discrete,
        unit: "",
        display_unit: None,
        start: Some(0.0),
        min: Some(0.0),
        max: Some(1.0),
        description: "Steer-by-wire clutch: 0 open (steer-by-wire), 1 closed: the lower column joins the Cardan joints bumplessly (the joints take the offset the ratio law built up) and the hand-wheel motor assists as column EPS",
        depends_on: &[],
    },
    SbwRoadWheelAngleExternal => input(InputId::RoadWheelAngleExternal, "sbw.roadWheelAngleExternal", "rad", Some("deg"),
        "Steer-by-wire: a host's mean road-wheel angle command, used with sbw.commandSource 1"),
    SbwFeelTorqueExternal => input(InputId::FeelTorqueExternal, "sbw.feelTorqueExternal", "N.m", None,
        "Steer-by-wire: a host's torque for the hand-wheel motor at the column, used with sbw.feelSource 1 (positive steers left)"),
    SbwRoadWheelAngleCommand => output(OutputId::RoadWheelAngleCommand, "sbw.roadWheelAngleCommand", "rad", Some("deg"), COMMAND_INPUTS,
        "Steer-by-wire: the mean road-wheel angle commanded by the ratio law (or the host)"),
    SbwRackPositionCommand => output(OutputId::RackPositionCommand, "sbw.rackPositionCommand", "m", Some("mm"), COMMAND_INPUTS,
        "Steer-by-wire: the rack position of the command, through the linkage's exact inverse"),
    SbwRackForceEstimate => output(OutputId::RackForceEstimate, "sbw.rackForceEstimate", "N", None, FEEL_INPUTS,
        "Steer-by-wire: the rack force the rack motor sees, its torque through its reduction less its rotor's inertia"),
    SbwRatioOutput => output(OutputId::ByWireRatio, "sbw.ratioActual", "1", None, COMMAND_INPUTS,
        "Steer-by-wire: steering-wheel angle over mean road-wheel angle now (0 on centre; DESIGN.md 11 names it sbw.ratio, the name of law 0's parameter)"),
    SbwTrackingError => output(OutputId::TrackingError, "sbw.trackingError", "m", Some("mm"), COMMAND_INPUTS,
        "Steer-by-wire: rack position command less the rack position (a command the rack motor cannot follow shows here)"),
    RackMotorAngle => output(OutputId::RackMotorAngle, "rackMotor.angle", "rad", Some("deg"), STATE_ONLY,
        "Rotor angle of the rack motor (with a rigid gear the rack's pinion-equivalent angle times rackMotor.reduction; 0 without steer-by-wire)"),
    RackMotorSpeed => output(OutputId::RackMotorSpeed, "rackMotor.speed", "rad/s", Some("deg/s"), STATE_ONLY, "Rotor speed of the rack motor"),
    RackMotorTorque => output(OutputId::RackMotorTorque, "rackMotor.torque", "N.m", None, FEEL_INPUTS,
        "Torque the rack motor delivers, within its peak torque and its supply's speed-dependent limit"),
    RackMotorCurrent => output(OutputId::RackMotorCurrent, "rackMotor.current", "A", None, FEEL_INPUTS,
        "Current of the rack motor, rackMotor.torque / rackMotor.torqueConstant"),
    SbwFeelTorque => output(OutputId::FeelTorque, "sbw.feelTorque", "N.m", None, FEEL_INPUTS,
        "Steer-by-wire: the torque the hand-wheel motor is asked for at the column (feel law or host), before its lag and envelope"),
    SbwClutchOffset => output(OutputId::ClutchOffset, "sbw.clutchOffset", "rad", Some("deg"), &[SbwClutch],
        "Steer-by-wire with the clutch closed: column angle less the Cardan joints' input angle, taken when the clutch closed (0 while open)"),
    SbwRackLoopIntegral => Variable {
        var: UNSET,
        role: Role::State(12),
        name: "sbw.rackLoopIntegral",
        kind: Kind::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: "m.s",
        display_unit: None,
        start: None,
        min: None,
        max: None,
        description: "Steer-by-wire: the rack position loop's integral of the tracking error (with anti-windup), its continuous state",
        depends_on: STATE_ONLY,
    },
    DerRackMotorAngle => derivative(10, "der(rackMotor.angle)", "rad/s", Some("deg/s"), DER_RACK_MOTOR_ANGLE,
        "Derivative of the continuous state rackMotor.angle"),
    DerRackMotorSpeed => derivative(11, "der(rackMotor.speed)", "rad/s2", Some("deg/s2"), DER_RACK_VELOCITY,
        "Derivative of the continuous state rackMotor.speed: the rack motor rotor's angular acceleration"),
    DerSbwRackLoopIntegral => derivative(12, "der(sbw.rackLoopIntegral)", "m", None, DER_RACK_LOOP,
        "Derivative of the continuous state sbw.rackLoopIntegral"),
    SbwFeelBoost => parameter(ParameterId::FeelBoost, Tunable, "1", None,
        "Steer-by-wire: the feel's boost B, scheduled as assist.gain is: g(V) = G_f / (1 + B / (1 + |V| / V_f)), light at parking and heavier with speed (0: a constant gain)"),
    SbwFeelReferenceSpeed => parameter(ParameterId::FeelReferenceSpeed, Tunable, "m/s", Some("km/h"),
        "Steer-by-wire: the feel's reference speed V_f of the boost's schedule (greater than 0)"),
    SbwFeelFrictionStiffness => parameter(ParameterId::FeelFrictionStiffness, Tunable, "N.m/rad", None,
        "Steer-by-wire: presliding (bristle) stiffness of the feel's friction (greater than 0)"),
    // The rack loop's reference model (DESIGN.md 11): its position and velocity, states.
    SbwRackReferencePosition => Variable {
        var: UNSET,
        role: Role::State(13),
        name: "sbw.rackReferencePosition",
        kind: Kind::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: "m",
        display_unit: Some("mm"),
        start: None,
        min: None,
        max: None,
        description: "Steer-by-wire: the rack loop's reference model's position, the designed second order's response to the rack command (governed by the rack motor's limit), a continuous state",
        depends_on: STATE_ONLY,
    },
    SbwRackReferenceVelocity => Variable {
        var: UNSET,
        role: Role::State(14),
        name: "sbw.rackReferenceVelocity",
        kind: Kind::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: "m/s",
        display_unit: Some("mm/s"),
        start: None,
        min: None,
        max: None,
        description: "Steer-by-wire: the rack loop's reference model's velocity, a continuous state",
        depends_on: STATE_ONLY,
    },
    DerSbwRackReferencePosition => derivative(13, "der(sbw.rackReferencePosition)", "m/s", Some("mm/s"), &[SbwRackReferenceVelocity],
        "Derivative of the continuous state sbw.rackReferencePosition"),
    DerSbwRackReferenceVelocity => derivative(14, "der(sbw.rackReferenceVelocity)", "m/s2", Some("mm/s2"), DER_RACK_LOOP,
        "Derivative of the continuous state sbw.rackReferenceVelocity: the reference model's acceleration"),
    SbwFeelActiveReturn => parameter(ParameterId::FeelActiveReturn, Tunable, "N.m/rad", None,
        "Steer-by-wire: the feel's active return k_r, scheduled as assist.activeReturn is: -min(1, |V| / V_f) k_r theta, off at standstill (V_f: sbw.feelReferenceSpeed)"),
    // Steer-by-wire law 3's map (DESIGN.md 11): a String parameter like assist.boostTable.
    SbwRatioTable => Variable {
        var: UNSET,
        role: Role::Table(TableId::Ratio),
        name: "sbw.ratioTable",
        kind: Kind::String,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        unit: "",
        display_unit: None,
        start: None,
        min: None,
        max: None,
        description: "Steer-by-wire, law 3 (sbw.ratioLaw 3): the ratio map, a CSV file, absolute or relative to the .fmu's resources folder (e.g. ratio/variable-rack.csv), read when set and checked when initialisation ends: first row the vehicle speeds (m/s), first column the steering-wheel angles (rad, from 0 up), cells the mean road-wheel angle command (rad), 0 at angle 0 and rising strictly with the angle; bilinear, odd in the angle, held beyond its ends; empty = no map (law 3 is then refused)",
        depends_on: &[],
    },
    SbwFeelTwistDamping => parameter(ParameterId::FeelTwistDamping, Tunable, "N.m.s/rad", None,
        "Steer-by-wire: the feel's damping of the torsion bar's twist rate c_tw: the hand-wheel motor adds c_tw (omega_sw - omega_c) at the lower column (the torque sensor's rate; zero at rest and when wheel and column turn together), which damps the steering wheel's mode on the bar; part of the feel law (not with sbw.feelSource 1), within the motor's envelope"),
}

/// The start value of `assist.boostTable`: no map, the law of DESIGN.md 5.
pub const BOOST_TABLE_START: &str = "";
/// The start value of `sbw.ratioTable`: no map (laws 0 to 2 need none).
pub const RATIO_TABLE_START: &str = "";

impl Variable {
    /// The start value of a String variable; None for the others.
    pub const fn start_string(&self) -> Option<&'static str> {
        match self.role {
            Role::Table(TableId::Boost) => Some(BOOST_TABLE_START),
            Role::Table(TableId::Ratio) => Some(RATIO_TABLE_START),
            _ => None,
        }
    }
}

/// The continuous state vector of Model Exchange, in the order of fmi2GetContinuousStates
/// (and of ModelStructure's Derivatives): the variable each element is.
pub const STATES: [Var; 15] = [
    SteeringWheelAngle, SteeringWheelSpeed, ColumnAngle, ColumnSpeed, RackPosition, RackVelocity, AssistLaggedTorque,
    MotorAngle, MotorSpeed, TorqueSensorLaggedTorque, RackMotorAngle, RackMotorSpeed, SbwRackLoopIntegral,
    SbwRackReferencePosition, SbwRackReferenceVelocity,
];

/// The derivative variable of each state, in the same order.
pub const DERIVATIVES: [Var; 15] = [
    DerSteeringWheelAngle, DerSteeringWheelSpeed, DerColumnAngle, DerColumnSpeed, DerRackPosition, DerRackVelocity, DerAssistTorque,
    DerMotorAngle, DerMotorSpeed, DerTorqueSensorLaggedTorque, DerRackMotorAngle, DerRackMotorSpeed, DerSbwRackLoopIntegral,
    DerSbwRackReferencePosition, DerSbwRackReferenceVelocity,
];

/// FMI 3.0 declares the independent variable `time` as a variable of its own. It is not a
/// row of the table (FMI 2.0 leaves it implicit), so it takes a value reference outside
/// the table's range: rows appended later keep theirs, and time keeps its own.
pub const TIME_VALUE_REFERENCE: u32 = 1000;

// Compile-time checks: every state-derivative row is der(STATES[i]) at DERIVATIVES[i], a
// Role::State row sits where STATES says, every state is a continuous Real output, and the
// table stays below time's value reference.
const _: () = {
    assert!(VARIABLES.len() < TIME_VALUE_REFERENCE as usize, "the table has reached time's FMI 3.0 value reference");
    let mut i = 0;
    while i < VARIABLES.len() {
        match VARIABLES[i].role {
            Role::Derivative(k) => assert!(k < DERIVATIVES.len() && DERIVATIVES[k] as usize == i, "a derivative row out of place"),
            Role::State(k) => assert!(k < STATES.len() && STATES[k] as usize == i, "a state row out of place"),
            _ => {}
        }
        i += 1;
    }
    let mut k = 0;
    while k < STATES.len() {
        let state = &VARIABLES[STATES[k] as usize];
        assert!(matches!(state.kind, Kind::Real) && matches!(state.variability, Variability::Continuous));
        assert!(matches!(state.causality, Causality::Output), "every state is an output");
        assert!(matches!(VARIABLES[DERIVATIVES[k] as usize].role, Role::Derivative(j) if j == k));
        k += 1;
    }
};

/// The position of `var` in the continuous state vector, if it is a state.
pub fn state_index(var: Var) -> Option<usize> {
    STATES.iter().position(|&s| s == var)
}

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
    ("logStatusDiscard", "Calls that return Discard (fmi2Discard, fmi3Discard): refused values (NaN, infinite, out of range), which change nothing, and steps that would leave the linkage's reach"),
    ("logStatusError", "Calls that return Error (fmi2Error, fmi3Error): calls in the wrong state, null pointers, unknown value references"),
    ("logAll", "Every call into the FMU"),
];

pub const MODEL_NAME: &str = "SteeringSystem";
pub const MODEL_DESCRIPTION: &str =
    "Steering system: steering wheel, double Cardan joint with intermediate shaft, compliant rack and pinion, exact tie-rod linkage";
/// Default experiment: 10 s at a 1 ms communication step.
pub const DEFAULT_STOP_TIME: f64 = 10.0;
pub const DEFAULT_STEP_SIZE: f64 = 1.0e-3;

/// What the FMU can do: written into the ModelExchange and CoSimulation elements of both
/// model descriptions (FMI 2.0 and 3.0) and obeyed by the adapter. Co-Simulation flags that
/// FMI 3.0 dropped (canInterpolateInputs) are FMI 2.0 only; the FMI 3.0 ones this struct has
/// no field for are false (no intermediate update, no early return, no event mode).
pub struct Capabilities {
    /// Model Exchange: the FMU needs fmi2CompletedIntegratorStep / fmi3CompletedIntegratorStep
    /// after every accepted integrator step (FMI 2.0 writes the negation,
    /// completedIntegratorStepNotNeeded).
    pub needs_completed_integrator_step: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

pub const CAPABILITIES: Capabilities = Capabilities {
    needs_completed_integrator_step: true,
    can_handle_variable_communication_step_size: true,
    can_interpolate_inputs: true,
    max_output_derivative_order: 0,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
    provides_directional_derivative: true,
};
