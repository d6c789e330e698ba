//! Value references: the variable table of modelDescription/variables.rs mapped onto the
//! simulation. The table is the same file build.rs writes modelDescription.xml from, and the
//! matches below are exhaustive over its `Var` enum, so a variable cannot be in the XML and
//! missing here, or the other way round.

#[path = "../../modelDescription/variables.rs"]
mod table;

pub use table::{Causality, Kind, Var, Variability, Variable, CAPABILITIES, LOG_CATEGORIES};

use super::simulation::{Inputs, Mode, Simulation};
use super::state_machine::ModelState;
use crate::model::params::Rule;
use crate::model::Parameters;

/// Why a set call was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum Refusal {
    /// A value that is not a finite number or breaks its variable's rule: the call changes
    /// nothing and returns fmi2Discard, so the host can go on (FMI 2.0.2 section 2.1.3).
    Value(String),
    /// A call the standard does not allow (wrong state, an output, an unknown value
    /// reference or type): fmi2Error.
    Call(String),
}

impl From<String> for Refusal {
    fn from(message: String) -> Self {
        Refusal::Call(message)
    }
}

/// The GUID build.rs wrote into modelDescription.xml.
pub const GUID: &str = include_str!(concat!(env!("OUT_DIR"), "/guid.txt"));
pub const MODEL_NAME: &str = table::MODEL_NAME;

/// The field of `Parameters` behind a parameter variable.
fn parameter_field(p: &mut Parameters, var: Var) -> Option<&mut f64> {
    use Var::*;
    Some(match var {
        CardanBendAngle1 => &mut p.bend_angle_1,
        CardanBendAngle2 => &mut p.bend_angle_2,
        CardanPhaseAngle => &mut p.phase_angle,
        CardanPlaneAngle => &mut p.plane_angle,
        CardanInitialAngle => &mut p.initial_angle,
        SteeringWheelInertia => &mut p.steering_wheel_inertia,
        SteeringWheelDamping => &mut p.steering_wheel_damping,
        GearPinionRadius => &mut p.pinion_radius,
        GearStiffness => &mut p.gear_stiffness,
        GearDamping => &mut p.gear_damping,
        RackMass => &mut p.rack_mass,
        RackDamping => &mut p.rack_damping,
        RackTravelLimit => &mut p.travel_limit,
        RackStopStiffness => &mut p.stop_stiffness,
        RackStopDamping => &mut p.stop_damping,
        WheelKingpinInertia => &mut p.kingpin_inertia,
        LinkageKingpinDistance => &mut p.kingpin_distance,
        LinkageRackLength => &mut p.rack_length,
        LinkageRackOffset => &mut p.rack_offset,
        LinkageArmLength => &mut p.arm_length,
        LinkageTieRodLength => &mut p.tie_rod_length,
        DriverMode | DriverSteeringWheelAngle | DriverSteeringWheelTorque | KingpinMomentLeft | KingpinMomentRight
        | WheelAngleLeft | WheelAngleRight | WheelAngleMean | SteeringWheelAngle | SteeringWheelSpeed
        | SteeringWheelTorque | CardanIntermediateAngle | CardanOutputAngle | PinionAngle | PinionTorque
        | RackPosition | RackVelocity | RackForce | RackStopForce | RatioShaft | RatioLinkage | RatioOverall
        | SystemEnergy | LinkageBaseAngle => return None,
    })
}

/// The field of `Inputs` behind a Real input variable.
fn input_field(inputs: &mut Inputs, var: Var) -> Option<&mut f64> {
    Some(match var {
        Var::DriverSteeringWheelAngle => &mut inputs.steering_wheel_angle,
        Var::DriverSteeringWheelTorque => &mut inputs.steering_wheel_torque,
        Var::KingpinMomentLeft => &mut inputs.moment_left,
        Var::KingpinMomentRight => &mut inputs.moment_right,
        _ => return None,
    })
}

/// Every variable in value-reference order.
pub fn all_variables() -> &'static [Variable] {
    table::VARIABLES
}

pub fn parameter_value(parameters: &Parameters, var: Var) -> Option<f64> {
    let mut p = *parameters;
    parameter_field(&mut p, var).map(|f| *f)
}

pub fn set_parameter_value(parameters: &mut Parameters, var: Var, value: f64) {
    if let Some(field) = parameter_field(parameters, var) {
        *field = value;
    }
}

pub fn input_value(inputs: &Inputs, var: Var) -> Option<f64> {
    let mut i = *inputs;
    input_field(&mut i, var).map(|f| *f)
}

pub fn set_input_value(inputs: &mut Inputs, var: Var, value: f64) {
    if let Some(field) = input_field(inputs, var) {
        *field = value;
    }
}

/// The rule a parameter's value must obey, from the physics core's list.
fn parameter_rule(var: Var) -> Rule {
    let name = var.spec().name;
    Parameters::default()
        .checked_fields()
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, _, rule)| *rule)
        .unwrap_or(Rule::Finite)
}

/// Looks up a value reference of the wanted kind.
pub fn variable(vr: u32, kind: Kind) -> Result<&'static Variable, String> {
    match Var::from_value_reference(vr) {
        Some(v) if v.kind == kind => Ok(v),
        Some(v) => Err(format!("value reference {vr} is {} ({:?}), not of type {kind:?}", v.name, v.kind)),
        None => Err(format!("unknown value reference {vr} for a {kind:?} variable")),
    }
}

/// May the variable be set in `state`? (Conditions of the standard's state table.)
fn settable(v: &Variable, state: ModelState) -> Result<(), String> {
    let ok = match (state, v.causality) {
        (_, Causality::Output | Causality::CalculatedParameter) => false,
        (ModelState::Instantiated | ModelState::InitializationMode, _) => true,
        (ModelState::StepComplete, Causality::Input) => true,
        (ModelState::StepComplete, Causality::Parameter) => v.variability == Variability::Tunable,
        _ => false,
    };
    if ok {
        return Ok(());
    }
    Err(match v.causality {
        Causality::Output => format!("{} is an output and cannot be set", v.name),
        Causality::CalculatedParameter => format!("{} is calculated from the linkage geometry and cannot be set", v.name),
        Causality::Parameter if v.variability == Variability::Fixed => {
            format!("{} is a fixed parameter and cannot be set after initialisation (state {state:?})", v.name)
        }
        _ => format!("{} cannot be set in state {state:?}", v.name),
    })
}

pub fn get_real(sim: &mut Simulation, v: &Variable) -> Result<f64, String> {
    use Var::*;
    Ok(match v.var {
        LinkageBaseAngle => sim.system()?.linkage().base_angle(),
        var => {
            if let Some(value) = input_value(&sim.inputs, var).or_else(|| parameter_value(&sim.parameters, var)) {
                return Ok(value);
            }
            let o = sim.outputs()?;
            match var {
                WheelAngleLeft => o.wheel_angle_left,
                WheelAngleRight => o.wheel_angle_right,
                WheelAngleMean => o.wheel_angle_mean,
                SteeringWheelAngle => o.steering_wheel_angle,
                SteeringWheelSpeed => o.steering_wheel_speed,
                SteeringWheelTorque => o.steering_wheel_torque,
                CardanIntermediateAngle => o.intermediate_angle,
                CardanOutputAngle => o.output_angle,
                PinionAngle => o.pinion_angle,
                PinionTorque => o.pinion_torque,
                RackPosition => o.rack_position,
                RackVelocity => o.rack_velocity,
                RackForce => o.rack_force,
                RackStopForce => o.stop_force,
                RatioShaft => o.shaft_ratio,
                RatioLinkage => o.linkage_ratio,
                RatioOverall => o.overall_ratio,
                SystemEnergy => o.energy,
                _ => return Err(format!("{} has no Real value", v.name)),
            }
        }
    })
}

pub fn set_real(sim: &mut Simulation, v: &Variable, value: f64) -> Result<(), Refusal> {
    settable(v, sim.model_state)?;
    if !value.is_finite() {
        return Err(Refusal::Value(format!("{} = {value} is refused: it must be a finite number", v.name)));
    }
    if let Some(field) = input_field(&mut sim.inputs, v.var) {
        *field = value;
        if v.var == Var::DriverSteeringWheelAngle {
            sim.angle_input_fresh = true;
        }
        sim.invalidate_outputs();
        return Ok(());
    }
    parameter_rule(v.var).check(v.name, value).map_err(|e| Refusal::Value(e.message))?;
    let mut parameters = sim.parameters;
    let field = parameter_field(&mut parameters, v.var).ok_or_else(|| format!("{} cannot be set", v.name))?;
    *field = value;
    sim.set_parameters(parameters)
        .map_err(|why| Refusal::Value(format!("{} = {value} is refused: {why}", v.name)))?;
    sim.invalidate_outputs();
    Ok(())
}

pub fn get_integer(sim: &Simulation, v: &Variable) -> Result<i32, String> {
    match v.var {
        Var::DriverMode => Ok(sim.inputs.mode as i32),
        _ => Err(format!("{} has no Integer value", v.name)),
    }
}

pub fn set_integer(sim: &mut Simulation, v: &Variable, value: i32) -> Result<(), Refusal> {
    settable(v, sim.model_state)?;
    match v.var {
        Var::DriverMode => {
            sim.inputs.mode = match value {
                1 => Mode::Angle,
                2 => Mode::Torque,
                _ => {
                    return Err(Refusal::Value(format!("driver.mode = {value} is refused: 1 = angle input, 2 = torque input")))
                }
            };
            sim.invalidate_outputs();
            Ok(())
        }
        _ => Err(Refusal::Call(format!("{} has no Integer value", v.name))),
    }
}

/// fmi2SetRealInputDerivatives for one input.
pub fn set_input_derivative(sim: &mut Simulation, v: &Variable, order: i32, value: f64) -> Result<(), Refusal> {
    if v.causality != Causality::Input || v.kind != Kind::Real {
        return Err(Refusal::Call(format!("{} is not a Real input, so it has no input derivatives", v.name)));
    }
    if !value.is_finite() {
        return Err(Refusal::Value(format!("derivative of order {order} of {} = {value} is refused: it must be finite", v.name)));
    }
    let d = &mut sim.derivatives;
    let slot = match (v.var, order) {
        (Var::DriverSteeringWheelAngle, 1) => &mut d.steering_wheel_speed,
        (Var::DriverSteeringWheelAngle, 2) => &mut d.steering_wheel_acceleration,
        (Var::DriverSteeringWheelTorque, 1) => &mut d.torque_rate,
        (Var::KingpinMomentLeft, 1) => &mut d.moment_left_rate,
        (Var::KingpinMomentRight, 1) => &mut d.moment_right_rate,
        _ => {
            return Err(Refusal::Call(format!(
                "derivative of order {order} of {} is not supported (orders 1 and 2 for driver.steeringWheelAngle, \
                 order 1 for the other Real inputs)",
                v.name
            )))
        }
    };
    *slot = Some(value);
    sim.invalidate_outputs();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parameter_has_a_field_and_a_rule() {
        let checked = Parameters::default().checked_fields();
        for v in table::VARIABLES.iter().filter(|v| v.causality == Causality::Parameter) {
            let mut p = Parameters::default();
            let field = parameter_field(&mut p, v.var).unwrap_or_else(|| panic!("{} has no field", v.name));
            assert_eq!(Some(*field), v.start, "start value of {} matches the physics default", v.name);
            assert!(checked.iter().any(|(n, _, _)| *n == v.name), "{} has no rule", v.name);
        }
        assert_eq!(checked.len(), table::VARIABLES.iter().filter(|v| v.causality == Causality::Parameter).count());
    }

    #[test]
    fn value_references_are_positions() {
        for (i, v) in table::VARIABLES.iter().enumerate() {
            assert_eq!(v.var as usize, i);
            assert_eq!(Var::from_value_reference(i as u32).unwrap().name, v.name);
        }
        assert!(Var::from_value_reference(table::VARIABLES.len() as u32).is_none());
    }

    #[test]
    fn guid_is_braced_uuid() {
        assert_eq!(GUID.len(), 38);
        assert!(GUID.starts_with('{') && GUID.ends_with('}'));
    }
}
