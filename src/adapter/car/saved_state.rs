//! The car's serialized FMU state: the steering's framing (`adapter::saved_state`: magic,
//! format version, model name, GUID, named records, CRC-32) with the car's own records and
//! format version. Inputs and parameters are named by their variables, the rest by names of
//! their own; a blob is refused whole when it is truncated, corrupted, of another model or
//! GUID, misses a record or has an unknown one, or describes no car.

use super::simulation::CarSimulation;
use super::values::{Role, Wheel, GUID, MODEL_NAME, VARIABLES};
use crate::adapter::saved_state::{self, Format, Records, Value};
use crate::vehicle::SingleTrack;

pub const FORMAT_VERSION: u16 = 2;

const FORMAT: Format = Format { model: MODEL_NAME, guid: GUID, version: FORMAT_VERSION };

/// Every record of a simulation, in a fixed order.
fn records(sim: &CarSimulation) -> Vec<(String, Value)> {
    let mut r: Vec<(String, Value)> = Vec::with_capacity(32);
    let mut push = |name: &str, value: Value| r.push((name.to_string(), value));
    push("fmi.modelState", Value::Int(sim.model_state as i64));
    for v in VARIABLES {
        match v.role {
            Role::Input(Wheel::Left) => push(v.name, Value::Real(sim.wheels.left)),
            Role::Input(Wheel::Right) => push(v.name, Value::Real(sim.wheels.right)),
            Role::Parameter(id) => push(v.name, Value::Real(sim.car.parameters().get(id))),
            Role::Output(_) => {}
        }
    }
    push("derivative.wheelAngleLeftRate", Value::optional(sim.rates.left));
    push("derivative.wheelAngleRightRate", Value::optional(sim.rates.right));
    push("state.lateralVelocity", Value::Real(sim.state.lateral_velocity));
    push("state.yawRate", Value::Real(sim.state.yaw_rate));
    push("state.boreDeflectionLeft", Value::Real(sim.patches.left));
    push("state.boreDeflectionRight", Value::Real(sim.patches.right));
    push("state.boreWheelAngleLeft", Value::Real(sim.patches.wheels.left));
    push("state.boreWheelAngleRight", Value::Real(sim.patches.wheels.right));
    push("time.current", Value::Real(sim.time));
    push("time.start", Value::Real(sim.start_time));
    push("time.stop", Value::optional(sim.stop_time));
    push("status.wantsToTerminate", Value::Int(sim.wants_to_terminate as i64));
    r
}

/// The blob of `sim`.
pub fn serialize(sim: &CarSimulation) -> Vec<u8> {
    saved_state::write(&FORMAT, &records(sim))
}

/// Reads a blob back into a simulation, or says why it cannot.
pub fn deserialize(bytes: &[u8]) -> Result<CarSimulation, String> {
    let found = saved_state::read(&FORMAT, bytes, &records(&CarSimulation::default()))?;
    simulation_from(&found)
}

fn simulation_from(found: &Records) -> Result<CarSimulation, String> {
    let mut sim = CarSimulation::default();
    sim.model_state = found.model_state("fmi.modelState")?;
    let mut parameters = *sim.car.parameters();
    for v in VARIABLES {
        match v.role {
            Role::Input(Wheel::Left) => sim.wheels.left = found.real(v.name)?,
            Role::Input(Wheel::Right) => sim.wheels.right = found.real(v.name)?,
            Role::Parameter(id) => *parameters.field_mut(id) = found.real(v.name)?,
            Role::Output(_) => {}
        }
    }
    sim.car = SingleTrack::new(parameters).map_err(|why| format!("the state's parameters are refused: {why}"))?;
    sim.rates.left = found.optional("derivative.wheelAngleLeftRate")?;
    sim.rates.right = found.optional("derivative.wheelAngleRightRate")?;
    sim.state.lateral_velocity = found.real("state.lateralVelocity")?;
    sim.state.yaw_rate = found.real("state.yawRate")?;
    if let Some(why) = sim.car.refusal_of_state(&sim.state) {
        return Err(format!("the state is refused: {why}"));
    }
    sim.patches.left = found.real("state.boreDeflectionLeft")?;
    sim.patches.right = found.real("state.boreDeflectionRight")?;
    sim.patches.wheels.left = found.real("state.boreWheelAngleLeft")?;
    sim.patches.wheels.right = found.real("state.boreWheelAngleRight")?;
    sim.time = found.real("time.current")?;
    sim.start_time = found.real("time.start")?;
    sim.stop_time = found.optional("time.stop")?;
    sim.wants_to_terminate = found.flag("status.wantsToTerminate")?;
    Ok(sim)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::adapter::state_machine::ModelState;
    use crate::vehicle::{Parameters, WheelAngles};

    fn stepped() -> CarSimulation {
        let mut sim = CarSimulation::default();
        let low_speed = Parameters { kingpin_inclination: 0.2, caster_angle: 0.06, bore_friction: 1.0, ..Parameters::DEFAULT };
        sim.car = SingleTrack::new(Parameters { forward_speed: 2.0, pneumatic_trail: -0.01, ..low_speed }).unwrap();
        sim.setup_experiment(0.5, Some(9.0)).unwrap();
        sim.exit_initialization();
        sim.model_state = ModelState::StepComplete;
        for k in 0..40 {
            sim.wheels = WheelAngles { left: 0.001 * k as f64, right: 0.0008 * k as f64 };
            sim.rates.left = Some(0.5);
            let t = sim.time;
            sim.do_step(t, 1e-3).unwrap();
        }
        sim.rates.right = Some(-0.25);
        sim.wheels.left += 0.01; // a value set after the last step: the patch follows it
        assert!(sim.patches.left > 0.0 && sim.patches.right > 0.0 && sim.patches_now() != sim.patches);
        sim
    }

    #[test]
    fn a_state_of_a_moving_car_at_standstill_is_refused() {
        let mut sim = stepped();
        sim.car = SingleTrack::new(Parameters { forward_speed: 0.0, ..*sim.car.parameters() }).unwrap();
        let err = deserialize(&serialize(&sim)).unwrap_err();
        assert!(err.contains("the state is refused: at standstill the car is at rest"), "{err}");
    }

    #[test]
    fn round_trip_is_exact() {
        let sim = stepped();
        let back = deserialize(&serialize(&sim)).unwrap();
        assert_eq!(back, sim);
        assert_eq!(back.state.yaw_rate.to_bits(), sim.state.yaw_rate.to_bits());
        assert_eq!(back.patches.left.to_bits(), sim.patches.left.to_bits());
        assert_eq!(back.outputs(), sim.outputs());
        assert_eq!(serialize(&back), serialize(&sim));
    }

    #[test]
    fn every_truncation_and_every_flipped_byte_is_refused() {
        crate::adapter::saved_state::tests::refuses_every_damage(&serialize(&stepped()), |bytes| deserialize(bytes).err());
    }

    #[test]
    fn the_other_models_state_is_refused_with_reason() {
        let steering = crate::adapter::saved_state::serialize(&crate::adapter::simulation::Simulation::default());
        let err = deserialize(&steering).unwrap_err();
        assert!(err.contains("of model \"SteeringSystem\", not SingleTrackCar"), "{err}");
        let err = crate::adapter::saved_state::deserialize(&serialize(&stepped())).unwrap_err();
        assert!(err.contains("of model \"SingleTrackCar\", not SteeringSystem"), "{err}");
    }
}
