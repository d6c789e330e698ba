//! One instance's simulation as FMI sees it: parameters, inputs, the model state, time and
//! the call state, in one plain `Copy` struct with no pointers, so a saved FMU state is a
//! copy of it. No C types here; `mod.rs` does the pointer work and the logging.

use super::state_machine::ModelState;
use crate::model::{Drive, KingpinMoments, Outputs, Parameters, State, StepError, SteeringSystem};

/// The driver's input mode (variable driver.mode).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Angle = 1,
    Torque = 2,
}

/// Input values as last set by the host.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    pub mode: Mode,
    pub steering_wheel_angle: f64,
    pub steering_wheel_torque: f64,
    pub moment_left: f64,
    pub moment_right: f64,
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs { mode: Mode::Angle, steering_wheel_angle: 0.0, steering_wheel_torque: 0.0, moment_left: 0.0, moment_right: 0.0 }
    }
}

/// Input derivatives from fmi2SetRealInputDerivatives, valid for the next step only.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InputDerivatives {
    pub steering_wheel_speed: Option<f64>,
    pub steering_wheel_acceleration: Option<f64>,
    pub torque_rate: Option<f64>,
    pub moment_left_rate: Option<f64>,
    pub moment_right_rate: Option<f64>,
}

/// The steering wheel at the previous communication point, for the rate of an angle input
/// when the host gives no derivative, and the acceleration of the path stepped from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct History {
    pub time: f64,
    pub angle: f64,
    pub speed: f64,
    pub acceleration: f64,
}

/// Why fmi2DoStep did not complete.
#[derive(Debug, Clone, PartialEq)]
pub enum StepRefusal {
    /// Bad arguments: nothing was done (fmi2Error).
    Invalid(String),
    /// The step would have left the state non-finite; the last good state is kept
    /// (fmi2Discard).
    Discarded(String),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Simulation {
    pub model_state: ModelState,
    pub parameters: Parameters,
    /// Built from `parameters` when initialisation ends; None before.
    pub(super) system: Option<SteeringSystem>,
    pub inputs: Inputs,
    pub derivatives: InputDerivatives,
    pub state: State,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub(super) history: Option<History>,
    /// True after a discarded step: the slave cannot go on (fmi2Terminated status).
    pub wants_to_terminate: bool,
    /// The mode of the last completed step, to report switches.
    pub last_mode: Option<Mode>,
    /// True when the host has set the steering-wheel angle (or its derivatives) since the
    /// last step: until then the steering wheel shown is where the last step left it.
    pub angle_input_fresh: bool,
    pub(super) outputs: Option<Outputs>,
}

impl Default for Simulation {
    fn default() -> Self {
        Simulation {
            model_state: ModelState::Instantiated,
            parameters: Parameters::default(),
            system: None,
            inputs: Inputs::default(),
            derivatives: InputDerivatives::default(),
            state: State::default(),
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            history: None,
            wants_to_terminate: false,
            last_mode: None,
            angle_input_fresh: true,
            outputs: None,
        }
    }
}

/// Communication points closer than this (relative to the time, s) are the same point:
/// hosts compute them as start + n h, which rounds differently from a running sum.
const TIME_TOLERANCE: f64 = 1e-9;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_TOLERANCE * a.abs().max(b.abs()).max(1.0)
}

impl Simulation {
    /// The system in use, or (before initialisation has ended) one built from the current
    /// parameters.
    pub fn system(&self) -> Result<SteeringSystem, String> {
        match self.system {
            Some(system) => Ok(system),
            None => self.parameters.build().map_err(|e| e.message),
        }
    }

    /// Replaces the parameters; after initialisation the system is rebuilt at once and a
    /// set that does not build is refused, keeping the old one.
    pub fn set_parameters(&mut self, parameters: Parameters) -> Result<(), String> {
        if self.system.is_some() {
            self.system = Some(parameters.build().map_err(|e| e.message)?);
        }
        self.parameters = parameters;
        Ok(())
    }

    pub fn invalidate_outputs(&mut self) {
        self.outputs = None;
    }

    fn moments(&self) -> KingpinMoments {
        let d = &self.derivatives;
        KingpinMoments {
            left: self.inputs.moment_left,
            right: self.inputs.moment_right,
            left_rate: d.moment_left_rate.unwrap_or(0.0),
            right_rate: d.moment_right_rate.unwrap_or(0.0),
        }
    }

    /// The rate of the angle input: its derivative if given, else its change since the
    /// previous communication point, else zero.
    fn angle_speed(&self) -> f64 {
        let angle = self.inputs.steering_wheel_angle;
        match (self.derivatives.steering_wheel_speed, self.history) {
            (Some(speed), _) => speed,
            (None, Some(h)) if self.time > h.time => (angle - h.angle) / (self.time - h.time),
            _ => 0.0,
        }
    }

    /// The driver over the next step. The angle path is extrapolated with the second
    /// derivative only when the host gives it.
    fn drive(&self) -> Drive {
        match self.inputs.mode {
            Mode::Angle => Drive::Angle {
                angle: self.inputs.steering_wheel_angle,
                speed: self.angle_speed(),
                acceleration: self.derivatives.steering_wheel_acceleration.unwrap_or(0.0),
            },
            Mode::Torque => Drive::Torque {
                torque: self.inputs.steering_wheel_torque,
                rate: self.derivatives.torque_rate.unwrap_or(0.0),
            },
        }
    }

    /// The driver as reported at this communication point. Right after a step, until the
    /// host sets a new angle, that is where the step's path ended. Otherwise it is the input,
    /// with the steering-wheel acceleration its second derivative if given, else the change
    /// of its rate since the previous communication point.
    fn reported_drive(&self) -> Drive {
        match (self.drive(), self.history) {
            (Drive::Angle { .. }, Some(h)) if !self.angle_input_fresh => Drive::Angle {
                angle: self.state.steering_wheel_angle,
                speed: self.state.steering_wheel_speed,
                acceleration: h.acceleration,
            },
            (Drive::Angle { angle, speed, acceleration }, history) => {
                let acceleration = match (self.derivatives.steering_wheel_acceleration, history) {
                    (Some(_), _) => acceleration,
                    (None, Some(h)) if self.time > h.time => (speed - h.speed) / (self.time - h.time),
                    _ => 0.0,
                };
                Drive::Angle { angle, speed, acceleration }
            }
            (torque, _) => torque,
        }
    }

    /// The angle drive from the angle input and its history, as if in angle mode.
    fn reported_angle_drive(&self) -> Drive {
        let mut angle_mode = *self;
        angle_mode.inputs.mode = Mode::Angle;
        angle_mode.reported_drive()
    }

    /// The state shown before the first step: at rest, with the rack in equilibrium.
    fn initial_state(&self, system: &SteeringSystem) -> Result<State, String> {
        let mut state = system.rest_state(self.inputs.steering_wheel_angle, &self.moments()).map_err(|_| {
            format!(
                "no rest position of the rack balances kingpin moments of {} N.m and {} N.m within the linkage's range",
                self.inputs.moment_left, self.inputs.moment_right
            )
        })?;
        if let Drive::Angle { speed, .. } = self.drive() {
            state.steering_wheel_speed = speed;
        }
        Ok(state)
    }

    /// The outputs at the current communication point (cached until an input changes).
    pub fn outputs(&mut self) -> Result<Outputs, String> {
        if let Some(outputs) = self.outputs {
            return Ok(outputs);
        }
        let system = self.system()?;
        let state = match self.system {
            Some(_) => self.state,
            None => self.initial_state(&system)?,
        };
        let outputs = system.outputs(&state, self.reported_drive(), &self.moments());
        if !outputs.is_finite() {
            return Err(format!(
                "the outputs are not finite at this point (steering wheel {} rad, rack {} m): the inputs or tunable parameters are outside any physical range",
                state.steering_wheel_angle, state.rack_position
            ));
        }
        self.outputs = Some(outputs);
        Ok(outputs)
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<(), String> {
        if !start_time.is_finite() {
            return Err(format!("startTime = {start_time} is refused: it must be finite"));
        }
        if let Some(stop) = stop_time {
            if !(stop >= start_time) {
                return Err(format!("stopTime = {stop} is refused: it must not be before startTime = {start_time}"));
            }
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.time = start_time;
        Ok(())
    }

    /// Ends initialisation: checks the parameters together and puts the rack at rest in
    /// equilibrium with the steering wheel at its input angle.
    pub fn exit_initialization(&mut self) -> Result<(), String> {
        let system = self.parameters.build().map_err(|e| format!("the parameters do not describe a steering system: {}", e.message))?;
        self.state = self.initial_state(&system)?;
        self.system = Some(system);
        self.time = self.start_time;
        self.history = None;
        self.last_mode = None;
        self.angle_input_fresh = true;
        self.outputs = None;
        Ok(())
    }

    /// fmi2DoStep from `communication_point` over `step_size`.
    pub fn do_step(&mut self, communication_point: f64, step_size: f64) -> Result<(), StepRefusal> {
        if !(step_size > 0.0) || !step_size.is_finite() {
            return Err(StepRefusal::Invalid(format!("communicationStepSize = {step_size} is refused: it must be a finite number above zero")));
        }
        if !communication_point.is_finite() || !close(communication_point, self.time) {
            return Err(StepRefusal::Invalid(format!(
                "currentCommunicationPoint = {communication_point} does not match the instance's time {}",
                self.time
            )));
        }
        let end = communication_point + step_size;
        if let Some(stop) = self.stop_time {
            if end > stop && !close(end, stop) {
                return Err(StepRefusal::Invalid(format!("the step would end at {end} s, after stopTime = {stop} s")));
            }
        }
        // Steer release: the steering wheel goes on from the angle and rate the host last
        // prescribed, not from where the previous step's extrapolation ended.
        if self.inputs.mode == Mode::Torque && self.last_mode == Some(Mode::Angle) && self.angle_input_fresh {
            if let Drive::Angle { angle, speed, .. } = self.reported_angle_drive() {
                self.state.steering_wheel_angle = angle;
                self.state.steering_wheel_speed = speed;
            }
        }
        let drive = self.drive();
        let system = self.system.as_ref().expect("a stepping instance has finished initialisation");
        match system.step(&self.state, drive, &self.moments(), end - self.time) {
            Ok(next) => {
                self.history = Some(History {
                    time: self.time,
                    angle: match drive {
                        Drive::Angle { angle, .. } => angle,
                        Drive::Torque { .. } => self.state.steering_wheel_angle,
                    },
                    speed: match drive {
                        Drive::Angle { speed, .. } => speed,
                        Drive::Torque { .. } => self.state.steering_wheel_speed,
                    },
                    acceleration: match drive {
                        Drive::Angle { acceleration, .. } => acceleration,
                        Drive::Torque { .. } => 0.0,
                    },
                });
                self.angle_input_fresh = false;
                self.state = next;
                self.time = end;
                self.last_mode = Some(self.inputs.mode);
                self.derivatives = InputDerivatives::default();
                self.outputs = None;
                Ok(())
            }
            Err(e @ StepError::TooLong { .. }) => Err(StepRefusal::Invalid(format!("communicationStepSize = {step_size} is refused: {e}"))),
            Err(e) => {
                self.wants_to_terminate = true;
                Err(StepRefusal::Discarded(format!("step from t = {communication_point} s over {step_size} s discarded: {e}")))
            }
        }
    }
}
