//! The car's value references: its variable table (modelDescription/car.rs, the file
//! build.rs writes the car's modelDescription.xml from) mapped onto its simulation. The
//! matches are exhaustive over the table's roles, so a variable cannot be in the XML and
//! missing here. The rules of setting are the steering's (`adapter::values`).

// The table reads the car core's parameter list and the steering table's types.
use crate::adapter::values as variables;
use crate::vehicle::parameters as car_parameters;

#[path = "../../../modelDescription/car.rs"]
mod table;

pub use table::{Quantity, Role, Var, Variable, Wheel, CAPABILITIES, MODEL_NAME, VARIABLES};
#[cfg(test)]
use table::LOG_CATEGORIES;

use super::simulation::CarSimulation;
use crate::adapter::state_machine::ModelState;
use crate::adapter::values::{derivative_not_finite, no_input_derivatives, not_finite, not_settable, settable_states, Refusal};
use crate::vehicle::{Outputs, ParameterId, Patches, SingleTrack};

/// The GUID build.rs wrote into the car's modelDescription.xml.
pub const GUID: &str = include_str!(concat!(env!("OUT_DIR"), "/car_guid.txt"));

/// The variable behind a value reference, or an unknown value reference (fmi2Error).
pub fn variable(vr: u32) -> Result<&'static Variable, String> {
    Var::from_value_reference(vr).ok_or_else(|| format!("unknown value reference {vr} for a Real variable of {MODEL_NAME}"))
}

/// The value of `v` at this point, with `outputs` the car's outputs here.
pub fn get_real(sim: &CarSimulation, outputs: &Outputs, v: &Variable) -> f64 {
    match v.role {
        Role::Input(Wheel::Left) => sim.wheels.left,
        Role::Input(Wheel::Right) => sim.wheels.right,
        Role::Parameter(id) => sim.car.parameters().get(id),
        Role::Output(quantity) => match quantity {
            Quantity::MomentLeft => outputs.moment_left,
            Quantity::MomentRight => outputs.moment_right,
            Quantity::Speed => outputs.speed,
            Quantity::LateralAcceleration => outputs.lateral_acceleration,
            Quantity::YawRate => outputs.yaw_rate,
            Quantity::SideslipAngle => outputs.sideslip_angle,
            Quantity::LateralVelocity => outputs.lateral_velocity,
            Quantity::WeightMomentLeft => outputs.weight_moment_left,
            Quantity::WeightMomentRight => outputs.weight_moment_right,
            Quantity::BoreMomentLeft => outputs.bore_moment_left,
            Quantity::BoreMomentRight => outputs.bore_moment_right,
            Quantity::BoreDeflectionLeft => outputs.bore_deflection_left,
            Quantity::BoreDeflectionRight => outputs.bore_deflection_right,
        },
    }
}

/// May `v` be set in `state`? The steering's rule for its causality and variability.
fn settable(v: &Variable, state: ModelState) -> Result<(), Refusal> {
    if settable_states(v.causality, v.variability) & state.bit() != 0 {
        Ok(())
    } else {
        Err(Refusal::Call(not_settable(v.name, v.causality, v.variability, state)))
    }
}

/// Sets `v` to `value`: a wheel angle (before initialisation ends the bore patches stay
/// untwisted under it), or a parameter, which makes a new car (refused with the rule it
/// breaks, or when the car's state cannot be the new car's: a moving car set to standstill).
pub fn set_real(sim: &mut CarSimulation, v: &Variable, value: f64) -> Result<(), Refusal> {
    settable(v, sim.model_state)?;
    if !value.is_finite() {
        return Err(not_finite(v.name, value));
    }
    match v.role {
        Role::Input(wheel) => {
            match wheel {
                Wheel::Left => sim.wheels.left = value,
                Wheel::Right => sim.wheels.right = value,
            }
            if matches!(sim.model_state, ModelState::Instantiated | ModelState::InitializationMode) {
                sim.patches = Patches::untwisted(sim.wheels);
            }
        }
        Role::Parameter(id) => {
            let mut parameters = *sim.car.parameters();
            *parameters.field_mut(id) = value;
            let car = SingleTrack::new(parameters).map_err(|why| Refusal::Value(refused_parameter(v.name, value, why)))?;
            if let Some(why) = car.refusal_of_state(&sim.state) {
                debug_assert_eq!(id, ParameterId::ForwardSpeed);
                return Err(Refusal::Value(format!(
                    "{} = {value} is refused: {why}; set 0 before initialisation ends or while the car is at rest",
                    v.name
                )));
            }
            sim.car = car;
        }
        // Outputs are never settable: refused above.
        Role::Output(_) => return Err(Refusal::Call(format!("{} cannot be set", v.name))),
    }
    Ok(())
}

/// The car core's refusal, which names the parameter itself when one rule is broken.
fn refused_parameter(name: &str, value: f64, why: String) -> String {
    if why.starts_with(name) {
        why
    } else {
        format!("{name} = {value} is refused: {why}")
    }
}

/// fmi2SetRealInputDerivatives for one wheel angle: order 1, its rate over the next step.
pub fn set_input_derivative(sim: &mut CarSimulation, v: &Variable, order: i32, value: f64) -> Result<(), Refusal> {
    let Role::Input(wheel) = v.role else { return Err(no_input_derivatives(v.name)) };
    if !value.is_finite() {
        return Err(derivative_not_finite(v.name, order, value));
    }
    if order != 1 {
        return Err(Refusal::Value(format!(
            "derivative of order {order} of {} is not supported (order 1 only: the wheel angle follows a straight line over the step)",
            v.name
        )));
    }
    match wheel {
        Wheel::Left => sim.rates.left = Some(value),
        Wheel::Right => sim.rates.right = Some(value),
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::ParameterId;

    #[test]
    fn every_parameter_of_the_core_has_its_row_with_its_default() {
        let parameters: Vec<ParameterId> = VARIABLES
            .iter()
            .filter_map(|v| match v.role {
                Role::Parameter(id) => {
                    assert_eq!(v.name, id.name());
                    assert_eq!(v.start, Some(id.default_value()));
                    Some(id)
                }
                _ => None,
            })
            .collect();
        assert_eq!(parameters, ParameterId::ALL, "every parameter exactly once, in order");
        for (i, v) in VARIABLES.iter().enumerate() {
            assert_eq!(variable(i as u32).unwrap().name, v.name);
            let expected = match v.role {
                Role::Input(_) => variables::Causality::Input,
                Role::Output(_) => variables::Causality::Output,
                Role::Parameter(_) => variables::Causality::Parameter,
            };
            assert_eq!(v.causality, expected, "{}", v.name);
        }
        assert!(matches!(variable(VARIABLES.len() as u32), Err(m) if m.contains("unknown value reference")));
    }

    #[test]
    fn the_car_logs_under_the_steerings_categories() {
        let names = |list: &[(&str, &str)]| list.iter().map(|(n, _)| n.to_string()).collect::<Vec<_>>();
        assert_eq!(names(LOG_CATEGORIES), names(variables::LOG_CATEGORIES));
    }

    #[test]
    fn refused_values_name_the_variable_and_change_nothing() {
        let mut sim = CarSimulation::default();
        let before = sim;
        let mass = Var::VehicleMass.spec();
        assert_eq!(set_real(&mut sim, mass, -3.0), Err(Refusal::Value("vehicle.mass = -3 is refused: it must be greater than zero".into())));
        assert!(matches!(set_real(&mut sim, Var::WheelAngleLeft.spec(), f64::NAN), Err(Refusal::Value(m)) if m == "wheel.angleLeft = NaN is refused: it must be a finite number"));
        let speed = Var::VehicleForwardSpeed.spec();
        assert!(matches!(set_real(&mut sim, speed, 1e-310), Err(Refusal::Value(m)) if m.starts_with("vehicle.forwardSpeed = 0.0000") && m.contains("is refused: the car's equations overflow")));
        assert!(matches!(set_input_derivative(&mut sim, Var::WheelAngleRight.spec(), 2, 1.0), Err(Refusal::Value(m)) if m.contains("order 2")));
        assert!(matches!(set_input_derivative(&mut sim, mass, 1, 1.0), Err(Refusal::Call(_))));
        assert!(matches!(set_real(&mut sim, Var::VehicleYawRate.spec(), 1.0), Err(Refusal::Call(m)) if m.contains("is an output")));
        assert_eq!(sim, before);
        set_real(&mut sim, Var::VehiclePneumaticTrail.spec(), -0.05).unwrap();
        sim.model_state = ModelState::StepComplete;
        assert!(matches!(set_real(&mut sim, mass, 2000.0), Err(Refusal::Call(m)) if m.contains("fixed parameter")));
        set_real(&mut sim, speed, 20.0).unwrap();
        assert_eq!(sim.car.parameters().forward_speed, 20.0);
    }

    #[test]
    fn standstill_is_set_from_rest_only() {
        let mut sim = CarSimulation::default();
        let speed = Var::VehicleForwardSpeed.spec();
        set_real(&mut sim, speed, 0.0).unwrap();
        sim.exit_initialization();
        sim.model_state = ModelState::StepComplete;
        set_real(&mut sim, speed, 5.0).unwrap();
        sim.wheels.left = 0.05;
        sim.do_step(0.0, 1e-3).unwrap();
        let before = sim;
        assert!(matches!(set_real(&mut sim, speed, 0.0), Err(Refusal::Value(m))
            if m.starts_with("vehicle.forwardSpeed = 0 is refused: at standstill the car is at rest, and it moves (lateral velocity")));
        assert_eq!(sim, before);
        assert!(matches!(set_real(&mut sim, Var::VehicleBoreFriction.spec(), 1.0), Err(Refusal::Call(m)) if m.contains("fixed parameter")));
    }

    #[test]
    fn before_initialisation_ends_the_patches_sit_untwisted_under_the_wheels() {
        let mut sim = CarSimulation::default();
        set_real(&mut sim, Var::VehicleBoreFriction.spec(), 1.0).unwrap();
        set_real(&mut sim, Var::WheelAngleLeft.spec(), 0.3).unwrap();
        let out = sim.outputs();
        assert_eq!((out.bore_deflection_left, out.bore_moment_left), (0.0, 0.0));
        sim.exit_initialization();
        sim.model_state = ModelState::StepComplete;
        set_real(&mut sim, Var::WheelAngleLeft.spec(), 0.31).unwrap();
        assert!((sim.outputs().bore_deflection_left - 0.01).abs() < 1e-15, "a set twists it at once");
    }
}
