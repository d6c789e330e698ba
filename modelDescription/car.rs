// The one source of truth for the variables of the second FMU, SingleTrackCar (DESIGN.md
// section 10): the harness's single-track car, from the same library as the steering.
//
// Plain data, as variables.rs is for the steering. build.rs includes it to write the car's
// modelDescription.xml and documentation page; the crate includes it for the car's
// value-reference dispatch (src/adapter/car/values.rs). The value reference of a variable is
// its position in VARIABLES, which a compile-time check below pins to the `Var` enum, so
// the XML and the dispatch cannot drift apart. Parameter names and start values come from
// the car core's parameter list (src/vehicle/parameters.rs).
//
// Names are an interface: the steering FMU's variables of the same names connect to them.

#![allow(dead_code)]

use super::car_parameters::ParameterId;
use super::variables::{Capabilities, Causality, Variability};

/// A front wheel, whose steer angle is an input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wheel {
    Left,
    Right,
}

/// A quantity the car reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    MomentLeft,
    MomentRight,
    Speed,
    LateralAcceleration,
    YawRate,
    SideslipAngle,
    LateralVelocity,
    WeightMomentLeft,
    WeightMomentRight,
    BoreMomentLeft,
    BoreMomentRight,
    BoreDeflectionLeft,
    BoreDeflectionRight,
}

/// What a variable is bound to: a wheel's angle input, a quantity of the car's outputs, or
/// a parameter of the car core.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Input(Wheel),
    Output(Quantity),
    Parameter(ParameterId),
}

/// Every variable, in value-reference order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum Var {
    WheelAngleLeft,
    WheelAngleRight,
    KingpinMomentLeft,
    KingpinMomentRight,
    VehicleSpeed,
    VehicleLateralAcceleration,
    VehicleYawRate,
    VehicleSideslipAngle,
    VehicleLateralVelocity,
    VehicleForwardSpeed,
    VehicleMass,
    VehicleYawInertia,
    VehicleFrontAxleDistance,
    VehicleRearAxleDistance,
    VehicleFrontCorneringStiffness,
    VehicleRearCorneringStiffness,
    VehiclePneumaticTrail,
    VehicleCasterTrail,
    VehicleKingpinInclination,
    VehicleCasterAngle,
    VehicleScrubRadius,
    VehicleWheelRadius,
    VehicleBoreFriction,
    VehicleContactPatchRadius,
    VehicleBoreStiffness,
    VehicleBoreRelaxationLength,
    KingpinWeightMomentLeft,
    KingpinWeightMomentRight,
    KingpinBoreMomentLeft,
    KingpinBoreMomentRight,
    TyreBoreDeflectionLeft,
    TyreBoreDeflectionRight,
}

/// Every variable is a Real.
pub struct Variable {
    pub var: Var,
    pub role: Role,
    pub name: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    /// Start value (inputs and parameters); None for outputs, which are calculated.
    pub start: Option<f64>,
    pub description: &'static str,
    /// For outputs: the inputs it depends on directly at a communication point (the
    /// ModelStructure's dependencies; everything else an output shows comes from the
    /// car's state, which a Co-Simulation-only FMU does not expose as knowns).
    pub depends_on: &'static [Var],
}

const fn input(var: Var, wheel: Wheel, name: &'static str, description: &'static str) -> Variable {
    Variable {
        var,
        role: Role::Input(wheel),
        name,
        causality: Causality::Input,
        variability: Variability::Continuous,
        unit: "rad",
        display_unit: Some("deg"),
        start: Some(0.0),
        description,
        depends_on: &[],
    }
}

const fn output(
    var: Var,
    quantity: Quantity,
    name: &'static str,
    unit: &'static str,
    display_unit: Option<&'static str>,
    depends_on: &'static [Var],
    description: &'static str,
) -> Variable {
    Variable {
        var,
        role: Role::Output(quantity),
        name,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit,
        display_unit,
        start: None,
        description,
        depends_on,
    }
}

/// A parameter row: name and start value are the car core's.
const fn parameter(
    var: Var,
    id: ParameterId,
    variability: Variability,
    unit: &'static str,
    display_unit: Option<&'static str>,
    description: &'static str,
) -> Variable {
    Variable {
        var,
        role: Role::Parameter(id),
        name: id.name(),
        causality: Causality::Parameter,
        variability,
        unit,
        display_unit,
        start: Some(id.default_value()),
        description,
        depends_on: &[],
    }
}

use Variability::{Fixed, Tunable};
use Var::*;

const BOTH_WHEELS: &[Var] = &[WheelAngleLeft, WheelAngleRight];
const LEFT_WHEEL: &[Var] = &[WheelAngleLeft];
const RIGHT_WHEEL: &[Var] = &[WheelAngleRight];
const STATE_ONLY: &[Var] = &[];

pub const VARIABLES: &[Variable] = &[
    input(WheelAngleLeft, Wheel::Left, "wheel.angleLeft",
        "Left front wheel steer angle, positive left (the steering FMU's output of the same name)"),
    input(WheelAngleRight, Wheel::Right, "wheel.angleRight",
        "Right front wheel steer angle, positive left (the steering FMU's output of the same name)"),
    output(KingpinMomentLeft, Quantity::MomentLeft, "kingpin.momentLeft", "N.m", None, LEFT_WHEEL,
        "Moment about the left kingpin, M_L = -F_y,L (t_p + t_m) + M_weight,L - k_b z_L (the tyre's, the weight's, the bore patch's), positive when it steers the wheel left (the steering FMU's input of the same name)"),
    output(KingpinMomentRight, Quantity::MomentRight, "kingpin.momentRight", "N.m", None, RIGHT_WHEEL,
        "Moment about the right kingpin, M_R = -F_y,R (t_p + t_m) + M_weight,R - k_b z_R, positive when it steers the wheel left (the steering FMU's input of the same name)"),
    Variable {
        variability: Variability::Discrete,
        ..output(VehicleSpeed, Quantity::Speed, "vehicle.speed", "m/s", Some("km/h"), STATE_ONLY,
            "Forward speed V, the parameter vehicle.forwardSpeed as an output (for the steering FMU's input of the same name); it changes only when that parameter is tuned")
    },
    output(VehicleLateralAcceleration, Quantity::LateralAcceleration, "vehicle.lateralAcceleration", "m/s2", None, BOTH_WHEELS,
        "Lateral acceleration of the centre of gravity a_y = v_y_dot + V r = (F_yf + F_yr) / m, positive to the left"),
    output(VehicleYawRate, Quantity::YawRate, "vehicle.yawRate", "rad/s", Some("deg/s"), STATE_ONLY,
        "Yaw rate r, positive turning left (a state)"),
    output(VehicleSideslipAngle, Quantity::SideslipAngle, "vehicle.sideslipAngle", "rad", Some("deg"), STATE_ONLY,
        "Sideslip angle of the centre of gravity, beta = atan2(v_y, V), positive when it moves to the left of its heading"),
    output(VehicleLateralVelocity, Quantity::LateralVelocity, "vehicle.lateralVelocity", "m/s", None, STATE_ONLY,
        "Lateral velocity v_y of the centre of gravity in the body frame, positive to the left (a state)"),
    parameter(VehicleForwardSpeed, ParameterId::ForwardSpeed, Tunable, "m/s", Some("km/h"),
        "Forward speed V, constant over a step (0 or greater; 0 stands the car still, which it may only from rest; default 100 km/h)"),
    parameter(VehicleMass, ParameterId::Mass, Fixed, "kg", None, "Vehicle mass m (greater than 0)"),
    parameter(VehicleYawInertia, ParameterId::YawInertia, Fixed, "kg.m2", None, "Yaw moment of inertia I_z (greater than 0)"),
    parameter(VehicleFrontAxleDistance, ParameterId::FrontAxleDistance, Fixed, "m", Some("mm"),
        "Distance a from the centre of gravity to the front axle (greater than 0)"),
    parameter(VehicleRearAxleDistance, ParameterId::RearAxleDistance, Fixed, "m", Some("mm"),
        "Distance b from the centre of gravity to the rear axle (greater than 0)"),
    parameter(VehicleFrontCorneringStiffness, ParameterId::FrontCorneringStiffness, Tunable, "N/rad", None,
        "Cornering stiffness C_f of the front axle, both wheels together, half per wheel (greater than 0)"),
    parameter(VehicleRearCorneringStiffness, ParameterId::RearCorneringStiffness, Tunable, "N/rad", None,
        "Cornering stiffness C_r of the rear axle (greater than 0)"),
    parameter(VehiclePneumaticTrail, ParameterId::PneumaticTrail, Tunable, "m", Some("mm"),
        "Pneumatic trail t_p of a front tyre (any finite length: it turns negative at large slip)"),
    parameter(VehicleCasterTrail, ParameterId::CasterTrail, Tunable, "m", Some("mm"),
        "Caster (mechanical) trail t_m of a front wheel: the kingpin axis meets the ground this far ahead of the contact point (any finite length; the tyre force's lever and the weight's moment's)"),
    parameter(VehicleKingpinInclination, ParameterId::KingpinInclination, Fixed, "rad", Some("deg"),
        "Kingpin inclination sigma: the kingpin axis leans inward by it (front view); with vehicle.casterAngle also 0 no weight's aligning moment (within +-45 deg; typical 12 deg)"),
    parameter(VehicleCasterAngle, ParameterId::CasterAngle, Fixed, "rad", Some("deg"),
        "Caster angle tau: the kingpin axis leans rearward by it (side view) (within +-45 deg; typical atan(t_m / R_w) = 3.7 deg, the axis through the wheel centre)"),
    parameter(VehicleScrubRadius, ParameterId::ScrubRadius, Fixed, "m", Some("mm"),
        "Scrub radius r_s, positive when the kingpin axis meets the ground inboard of the contact point (any finite length; the weight's moment only)"),
    parameter(VehicleWheelRadius, ParameterId::WheelRadius, Fixed, "m", Some("mm"),
        "Loaded radius R_w of the front wheels (greater than 0; the weight's moment only)"),
    parameter(VehicleBoreFriction, ParameterId::BoreFriction, Fixed, "1", None,
        "Friction coefficient mu of the tyre on the road in the bore torque, level M_bore = (2/3) mu F_z R_p (0 or greater; 0 switches the bore torque off; typical 1.0 on dry asphalt)"),
    parameter(VehicleContactPatchRadius, ParameterId::ContactPatchRadius, Fixed, "m", Some("mm"),
        "Radius R_p of the circular contact patch of the same area as a front tyre's (greater than 0)"),
    parameter(VehicleBoreStiffness, ParameterId::BoreStiffness, Fixed, "N.m/rad", None,
        "Torsional stiffness k_b of a front tyre's contact patch against the road (greater than 0)"),
    parameter(VehicleBoreRelaxationLength, ParameterId::BoreRelaxationLength, Fixed, "m", Some("mm"),
        "Distance L_b rolled over which a front tyre's patch loses its twist (greater than 0; about the patch's half length)"),
    output(KingpinWeightMomentLeft, Quantity::WeightMomentLeft, "kingpin.weightMomentLeft", "N.m", None, LEFT_WHEEL,
        "The weight's aligning moment about the left kingpin, F_z dz/d delta_L of the wheel's lowest point (a part of kingpin.momentLeft; 0 when the kingpin axis is upright)"),
    output(KingpinWeightMomentRight, Quantity::WeightMomentRight, "kingpin.weightMomentRight", "N.m", None, RIGHT_WHEEL,
        "The weight's aligning moment about the right kingpin (a part of kingpin.momentRight)"),
    output(KingpinBoreMomentLeft, Quantity::BoreMomentLeft, "kingpin.boreMomentLeft", "N.m", None, LEFT_WHEEL,
        "The left tyre's bore torque about its kingpin, -k_b z_L (a part of kingpin.momentLeft; 0 when vehicle.boreFriction is 0)"),
    output(KingpinBoreMomentRight, Quantity::BoreMomentRight, "kingpin.boreMomentRight", "N.m", None, RIGHT_WHEEL,
        "The right tyre's bore torque about its kingpin, -k_b z_R (a part of kingpin.momentRight)"),
    output(TyreBoreDeflectionLeft, Quantity::BoreDeflectionLeft, "tyre.boreDeflectionLeft", "rad", Some("deg"), LEFT_WHEEL,
        "Twist z_L of the left front tyre's contact patch against the road (a state; a wheel angle set moves it at once)"),
    output(TyreBoreDeflectionRight, Quantity::BoreDeflectionRight, "tyre.boreDeflectionRight", "rad", Some("deg"), RIGHT_WHEEL,
        "Twist z_R of the right front tyre's contact patch against the road (a state; a wheel angle set moves it at once)"),
];

// Compile-time check: every row sits at its own value reference.
const _: () = {
    let mut i = 0;
    while i < VARIABLES.len() {
        assert!(VARIABLES[i].var as usize == i, "a row out of place: value references are positions");
        i += 1;
    }
    assert!(VARIABLES.len() == TyreBoreDeflectionRight as usize + 1, "a Var without a row");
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

/// The steering's log categories by the same names (the one logger serves both models),
/// described for the car.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Initialisation, termination and resets"),
    ("logStatusDiscard", "Calls that return fmi2Discard: refused values (NaN, infinite, out of range), which change nothing, and steps whose motion would overflow"),
    ("logStatusError", "Calls that return fmi2Error: calls in the wrong state, null pointers, unknown value references, steps too long to take"),
    ("logAll", "Every call into the FMU"),
];

pub const MODEL_NAME: &str = "SingleTrackCar";
pub const MODEL_DESCRIPTION: &str =
    "Single-track car (2 DOF: lateral velocity and yaw rate) with linear tyres at a constant forward speed or at standstill, the weight's aligning moment and the tyres' bore torque, for the SteeringSystem FMU: wheel angles in, kingpin moments and speed out";
/// Default experiment: the steering's (10 s at a 1 ms communication step).
pub const DEFAULT_STOP_TIME: f64 = super::variables::DEFAULT_STOP_TIME;
pub const DEFAULT_STEP_SIZE: f64 = super::variables::DEFAULT_STEP_SIZE;

/// Co-Simulation only; the flags of Model Exchange are false.
pub const CAPABILITIES: Capabilities = Capabilities {
    needs_completed_integrator_step: false,
    can_handle_variable_communication_step_size: true,
    can_interpolate_inputs: true,
    max_output_derivative_order: 0,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
    provides_directional_derivative: false,
};
