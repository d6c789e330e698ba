//! The FMI side of the second model, SingleTrackCar (`crate::vehicle`): a [`CarInstance`]
//! beside the steering's instance, FMI 2.0 Co-Simulation only. It reuses what the steering
//! has: the call wrapper with the FMI 2.0 Co-Simulation state table, the logger and its
//! categories, all-or-nothing set calls (a refused value is an fmi2Discard that changes
//! nothing), and the saved-state framing. `crate::fmi2` sends each call to the steering's or
//! the car's body by what the pointer is.

pub mod saved_state;
pub mod simulation;
pub mod values;

use std::ffi::c_void;

pub use simulation::CarSimulation;

use super::logging::Logger;
use super::resources::ResourceFolder;
use super::simulation::Simulation;
use super::state_machine::{Function, Interface, ModelState};
use super::values::Refusal;
use super::{handle, Handle, Instance, Model, Status};
use values::{Variable, MODEL_NAME};

/// A single-track-car instance.
pub type CarInstance = Handle<CarSimulation>;

/// `adapter::call` for a function both models export (FMI 2.0): `steering` for a steering
/// instance, `car` for a car instance. The steering's test comes first and the car's path
/// is out of line, so the steering's calls cost what they did before there was a car.
#[inline(always)]
pub fn call_either(
    c: *mut c_void,
    function: Function,
    name: &str,
    steering: impl FnOnce(&mut Instance) -> Result<Status, String>,
    car: impl FnOnce(&mut CarInstance) -> Result<Status, String>,
) -> Status {
    // SAFETY: the standard requires c to come from Instantiate; null and foreign pointers
    // are refused.
    match unsafe { handle::<Simulation>(c) } {
        Some(instance) => instance.run(function, name, steering),
        None => call_car(c, function, name, car),
    }
}

#[inline(never)]
fn call_car(c: *mut c_void, function: Function, name: &str, body: impl FnOnce(&mut CarInstance) -> Result<Status, String>) -> Status {
    // SAFETY: as in call_either.
    match unsafe { handle::<CarSimulation>(c) } {
        Some(instance) => instance.run(function, name, body),
        None => Status::Error,
    }
}

impl Model for CarSimulation {
    const MAGIC: u64 = 0x5354_4545_5243_4152; // "STEERCAR"
    const SAVED_MAGIC: u64 = 0x4341_5253_5441_5445; // "CARSTATE"
    const NAME: &'static str = MODEL_NAME;

    fn instantiated(&self) -> Self {
        CarSimulation::default()
    }

    fn interface(&self) -> Interface {
        Interface::Fmi2CoSimulation
    }

    fn model_state(&self) -> ModelState {
        self.model_state
    }

    fn set_model_state(&mut self, state: ModelState) {
        self.model_state = state;
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn wants_to_terminate(&self) -> bool {
        self.wants_to_terminate
    }

    fn serialize(&self) -> Vec<u8> {
        saved_state::serialize(self)
    }

    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        saved_state::deserialize(bytes)
    }

    fn restored(self, _current: &Self) -> Result<Self, String> {
        Ok(self)
    }

    /// The Co-Simulation table's, saying why a function has no state at all.
    fn allowed_states(&self, function: Function) -> String {
        if function.allowed(Interface::Fmi2CoSimulation) == 0 {
            format!("none: {MODEL_NAME} is a Co-Simulation FMU only, without Model Exchange, and never runs a step asynchronously")
        } else {
            function.allowed_states(Interface::Fmi2CoSimulation)
        }
    }
}

impl CarInstance {
    /// A new car instance on the heap, as the host's pointer.
    pub fn create(logger: Logger, logging_on: bool) -> *mut c_void {
        Handle::create_with(logger, logging_on, CarSimulation::default(), ResourceFolder::none(MODEL_NAME))
    }

    /// Initialisation Mode: the parameters and start values may be set.
    pub fn enter_initialization(&mut self) -> Result<Status, String> {
        self.sim.model_state = ModelState::InitializationMode;
        Ok(Status::Ok)
    }

    /// Ends initialisation: the car in straight running, in Step Mode.
    pub fn exit_initialization(&mut self) -> Result<Status, String> {
        self.sim.exit_initialization();
        self.sim.model_state = ModelState::StepComplete;
        let car = &self.sim.car;
        let motion = if car.is_at_standstill() {
            "at rest (standstill)".to_string()
        } else {
            format!("straight running at {} m/s", car.parameters().forward_speed)
        };
        self.logger.event(&format!(
            "initialised at t = {} s: {motion}, wheels at {} rad and {} rad; weight's moment {}, bore torque {}",
            self.sim.time,
            self.sim.wheels.left,
            self.sim.wheels.right,
            if car.weight_moment().is_some() { "on" } else { "off" },
            if car.bore_patch().is_some() { "on" } else { "off" },
        ));
        Ok(Status::Ok)
    }

    /// fmi2GetReal: every value of `vrs` into `out`, the outputs computed once.
    pub fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> Result<Status, String> {
        let outputs = self.sim.outputs();
        for (&vr, out) in vrs.iter().zip(out) {
            *out = values::get_real(&self.sim, &outputs, values::variable(vr)?);
        }
        Ok(Status::Ok)
    }

    /// Applies `set(sim, variable, i)` for the `i`-th value reference of `vrs`, all or
    /// nothing: on a copy of the simulation (a small plain struct), kept only if every value
    /// is accepted.
    pub fn set_all(
        &mut self,
        function: &str,
        vrs: &[u32],
        set: impl Fn(&mut CarSimulation, &Variable, usize) -> Result<(), Refusal>,
    ) -> Result<Status, String> {
        let mut trial = self.sim;
        let outcome = vrs.iter().enumerate().try_for_each(|(i, &vr)| set(&mut trial, values::variable(vr)?, i));
        match outcome {
            Ok(()) => {
                self.sim = trial;
                Ok(Status::Ok)
            }
            Err(refusal) => self.refused(function, refusal),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_exchange_functions_are_refused_by_name() {
        let sim = CarSimulation::default();
        assert!(sim.allowed_states(Function::GetDerivatives).contains("Co-Simulation FMU only"));
        assert_eq!(sim.allowed_states(Function::DoStep), "StepComplete");
    }
}
