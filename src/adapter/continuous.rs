//! Model Exchange, whichever standard: the host integrates the continuous states with its
//! own solver, and the FMU gives their derivatives, the outputs at any state and time, and
//! directional derivatives of both. The physics is the core's continuous-time form
//! (`crate::model::continuous`); here are the FMI-side rules: which values are accepted,
//! when the friction is re-anchored, what each value reference means as a known or an
//! unknown.
//!
//! The model has no event indicators: nothing in it switches on a state crossing a
//! threshold that a solver must locate. The end stops and the friction's stick and slip
//! are continuous (the stop force and the bristle map are continuous in the states), the
//! mode is a discrete input that changes only at the host's events, and the friction's
//! anchors move at each completed integrator step.

use super::simulation::{Mode, Simulation};
use super::values::{self, Kind, Refusal, Role};
use super::{Instance, Status};
use crate::model::{Direction, Loads, Outputs, Steer, SteeringSystem, CONTINUOUS_STATES, RACK_POSITION, STATE_NAMES};

/// The number of continuous states.
pub const STATES: usize = CONTINUOUS_STATES;

/// Typical magnitudes of the states, for the solver's error weights: rad, rad/s, rad,
/// rad/s, m, m/s, N.m, then the rotor (rad and rad/s at the rotor: some twenty times the
/// column's) and the sensor (N.m).
/// Then steer-by-wire's rack motor's rotor (rad, rad/s: some 2500 times the rack's metres)
/// and the rack loop's integral (m.s) and reference model (m, m/s, as the rack's).
const NOMINALS: [f64; STATES] = [1.0, 1.0, 1.0, 1.0, 0.01, 0.1, 1.0, 20.0, 20.0, 1.0, 20.0, 20.0, 1e-3, 0.01, 0.1];

impl Simulation {
    /// The built system; Model Exchange calls come only after initialisation.
    fn initialised_system(&self) -> Result<&SteeringSystem, String> {
        self.system.as_ref().ok_or_else(|| "initialisation has not ended (fmi2ExitInitializationMode / fmi3ExitInitializationMode)".to_string())
    }

    /// What the driver does now, held by the host (Model Exchange has no input derivatives).
    pub(super) fn steer(&self) -> Steer {
        match self.inputs.mode {
            Mode::Angle => Steer::Angle(self.inputs.steering_wheel_angle),
            Mode::Torque => Steer::Torque(self.inputs.steering_wheel_torque),
        }
    }

    /// The loads now, without rates.
    pub(super) fn loads_now(&self) -> Loads {
        Loads {
            vehicle_speed: self.inputs.vehicle_speed,
            external_assist: self.inputs.external_assist,
            clutch: self.inputs.clutch,
            road_wheel_angle_external: self.inputs.road_wheel_angle_external,
            feel_torque_external: self.inputs.feel_torque_external,
            ..Loads::new(self.inputs.moment_left, self.inputs.moment_right)
        }
    }

    /// Model Exchange's outputs at the current states, inputs and time.
    pub(super) fn continuous_outputs(&self, system: &SteeringSystem) -> Outputs {
        system.continuous_outputs(&self.continuous, &self.anchors, self.steer(), &self.loads_now())
    }

    /// Takes the continuous states and anchors from the CS-form state (at initialisation).
    pub(super) fn start_continuous(&mut self, system: &SteeringSystem) {
        self.continuous = system.continuous_state(&self.state);
        self.anchors = system.anchors(&self.state);
    }
}

/// The outcome of a Model Exchange call as the exports return it: a refused value is
/// logged and answered with Discard (nothing was changed), a refused call is an error.
pub fn settle(instance: &mut Instance, function: &str, outcome: Result<Status, Refusal>) -> Result<Status, String> {
    match outcome {
        Ok(status) => Ok(status),
        Err(Refusal::Value(message)) => Ok(instance.discard(function, &message)),
        Err(Refusal::Call(message)) => Err(message),
    }
}

/// Runs a Model Exchange `body` on the instance's simulation and settles its outcome
/// (see [`settle`]): what every export of both standards does.
pub fn run(instance: &mut Instance, function: &str, body: impl FnOnce(&mut Simulation) -> Result<Status, Refusal>) -> Result<Status, String> {
    let outcome = body(&mut instance.sim);
    settle(instance, function, outcome)
}

pub fn set_time(sim: &mut Simulation, time: f64) -> Result<Status, Refusal> {
    if !time.is_finite() {
        return Err(Refusal::Value(format!("time = {time} is refused: it must be finite; the time stays {}", sim.time)));
    }
    sim.time = time;
    sim.invalidate_outputs();
    Ok(Status::Ok)
}

/// The host's states, all or nothing: a non-finite value, or a rack outside the
/// linkage's reach, is refused and the states stay as they were.
pub fn set_continuous_states(sim: &mut Simulation, x: &[f64]) -> Result<Status, Refusal> {
    let system = sim.initialised_system()?;
    let x: [f64; STATES] = x
        .try_into()
        .map_err(|_| format!("nx = {} does not match the {STATES} continuous states ({})", x.len(), STATE_NAMES.join(", ")))?;
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(Refusal::Value(format!("{} = {} is refused: the states must be finite numbers; nothing was changed", STATE_NAMES[i], x[i])));
    }
    if !system.linkage().holds(x[RACK_POSITION]) {
        let (low, high) = system.linkage().reach();
        return Err(Refusal::Value(format!(
            "rack.position = {} m is refused: the linkage reaches only from {low:.4} m to {high:.4} m; nothing was changed",
            x[RACK_POSITION]
        )));
    }
    sim.continuous = x;
    sim.invalidate_outputs();
    Ok(Status::Ok)
}

/// Checks the host's array length against the number of states.
fn check_length(n: usize, what: &str) -> Result<(), Refusal> {
    if n == STATES {
        Ok(())
    } else {
        Err(Refusal::Call(format!("{what} has {n} elements; the model has {STATES} continuous states ({})", STATE_NAMES.join(", "))))
    }
}

/// The states: the host's once initialisation has ended, before that the ones it will
/// start from.
pub fn get_continuous_states(sim: &mut Simulation, out: &mut [f64]) -> Result<Status, Refusal> {
    check_length(out.len(), "x")?;
    for (i, out) in out.iter_mut().enumerate() {
        *out = sim.continuous_state_value(i)?;
    }
    Ok(Status::Ok)
}

pub fn get_nominals(_sim: &mut Simulation, out: &mut [f64]) -> Result<Status, Refusal> {
    check_length(out.len(), "x_nominal")?;
    out.copy_from_slice(&NOMINALS);
    Ok(Status::Ok)
}

/// The state derivatives at the current states, inputs and time (before initialisation has
/// ended, at the states it will start from).
pub fn get_derivatives(sim: &mut Simulation, out: &mut [f64]) -> Result<Status, Refusal> {
    check_length(out.len(), "derivatives")?;
    let dx = sim.state_derivatives()?;
    if let Some(i) = dx.iter().position(|v| !v.is_finite()) {
        return Err(Refusal::Value(format!(
            "der({}) is not finite at t = {} s (rack at {} m, steering wheel at {} rad): the inputs are outside any physical range",
            STATE_NAMES[i], sim.time, sim.continuous[RACK_POSITION], sim.continuous[0]
        )));
    }
    out.copy_from_slice(&dx);
    Ok(Status::Ok)
}

/// The host accepted its step: the friction is re-anchored at the states reached.
pub fn completed_integrator_step(sim: &mut Simulation) -> Result<Status, Refusal> {
    let anchors = sim.initialised_system()?.complete_integrator_step(&sim.continuous, &sim.anchors);
    sim.anchors = anchors;
    sim.invalidate_outputs();
    Ok(Status::Ok)
}

/// Events re-anchor the friction like a completed step: the inputs may jump there.
pub fn enter_event_mode(sim: &mut Simulation) -> Result<Status, Refusal> {
    completed_integrator_step(sim)?;
    sim.model_state = super::state_machine::ModelState::EventMode;
    Ok(Status::Ok)
}

pub fn enter_continuous_time_mode(sim: &mut Simulation) -> Result<Status, Refusal> {
    sim.model_state = super::state_machine::ModelState::ContinuousTimeMode;
    Ok(Status::Ok)
}

/// A known of a directional derivative: a state (Model Exchange) or an input.
fn seed(direction: &mut Direction, v: &values::Variable, model_exchange: bool, value: f64) -> Result<(), Refusal> {
    if model_exchange {
        if let Some(i) = values::state_index(v.var) {
            direction.state[i] += value;
            return Ok(());
        }
    }
    use crate::adapter::values::InputId;
    let slot = match v.role {
        Role::Input(InputId::SteeringWheelAngle) => &mut direction.steering_wheel_angle,
        Role::Input(InputId::SteeringWheelTorque) => &mut direction.steering_wheel_torque,
        Role::Input(InputId::MomentLeft) => &mut direction.moment_left,
        Role::Input(InputId::MomentRight) => &mut direction.moment_right,
        Role::Input(InputId::VehicleSpeed) => &mut direction.vehicle_speed,
        Role::Input(InputId::AssistTorqueExternal) => &mut direction.external_assist,
        Role::Input(InputId::RoadWheelAngleExternal) => &mut direction.road_wheel_angle_external,
        Role::Input(InputId::FeelTorqueExternal) => &mut direction.feel_torque_external,
        _ => {
            let knowns = if model_exchange { "continuous states and Real inputs" } else { "Real inputs" };
            return Err(Refusal::Call(format!("{} is not a known of the directional derivatives here (they are the {knowns})", v.name)));
        }
    };
    *slot += value;
    Ok(())
}

/// `sensitivity = J seed` for the unknowns (derivatives and outputs) over the knowns
/// (states in Model Exchange, and Real inputs), exact: the core differentiates its own
/// equations with dual numbers.
pub fn directional_derivative(sim: &mut Simulation, unknowns: &[u32], knowns: &[u32], seeds: &[f64], sensitivity: &mut [f64]) -> Result<Status, Refusal> {
    if knowns.len() != seeds.len() || unknowns.len() != sensitivity.len() {
        return Err(Refusal::Call(format!(
            "{} knowns with {} seeds and {} unknowns with {} sensitivities: each needs one value",
            knowns.len(),
            seeds.len(),
            unknowns.len(),
            sensitivity.len()
        )));
    }
    let model_exchange = sim.interface.is_model_exchange();
    let mut direction = Direction::default();
    for (&vr, &value) in knowns.iter().zip(seeds) {
        if !value.is_finite() {
            return Err(Refusal::Value(format!("seed {value} of value reference {vr} is refused: it must be finite")));
        }
        seed(&mut direction, values::variable(vr, Kind::Real)?, model_exchange, value)?;
    }
    let (d_derivatives, d_outputs) = match sim.system.as_ref() {
        Some(system) if model_exchange => {
            system.continuous_directional_derivative(&sim.continuous, &sim.anchors, sim.steer(), &sim.loads_now(), &direction)
        }
        _ => {
            if !sim.shows_the_angle_input() {
                // The wheel ramps to the value set over the next step: nothing shows it yet.
                direction.steering_wheel_angle = 0.0;
            }
            let system = sim.system()?;
            let (state, drive, loads) = sim.reported(&system)?;
            let loads = &loads;
            ([0.0; STATES], system.output_directional_derivative(&state, drive, loads, &direction))
        }
    };
    for (&vr, out) in unknowns.iter().zip(sensitivity.iter_mut()) {
        let v = values::variable(vr, Kind::Real)?;
        let state = values::state_index(v.var).filter(|_| model_exchange);
        *out = match (v.role, state) {
            // In Model Exchange a state is a known itself.
            (Role::Output(_) | Role::State(_), Some(i)) => direction.state[i],
            (Role::Output(quantity), _) => d_outputs.get(quantity),
            (Role::Derivative(i), _) if model_exchange => d_derivatives[i],
            // In Co-Simulation a state depends on the inputs only through the steps.
            (Role::State(_), None) => 0.0,
            _ => {
                let unknowns = if model_exchange { "the outputs and the state derivatives" } else { "the outputs" };
                return Err(Refusal::Call(format!("{} is not an unknown of the directional derivatives (they are {unknowns})", v.name)));
            }
        };
    }
    Ok(Status::Ok)
}
