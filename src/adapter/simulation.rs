//! One instance's simulation as FMI sees it: parameters (the boost map's among them, read
//! when it was set), inputs, the model state, time and the call state, in one struct with no
//! C pointers, so a saved FMU state is a copy of it (the boost map shared, not copied). No C
//! types here; `mod.rs` does the pointer work and the logging.

use std::borrow::Cow;

use super::resources::{BoostTable, RatioTable};
use super::state_machine::{Interface, ModelState};
use crate::model::params::ORDERED_PAIRS;
use crate::model::{Anchors, ContinuousState, OutputId, RACK_POSITION, ParameterId, Drive, Loads, Outputs, Parameters, State, StepError, SteeringSystem};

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
    /// Vehicle speed for the assist, m/s.
    pub vehicle_speed: f64,
    /// A host's own assist torque, N.m.
    pub external_assist: f64,
    /// Steer-by-wire: the clutch back to the joints closed (sbw.clutch 1).
    pub clutch: bool,
    /// Steer-by-wire: a host's road-wheel angle command (rad) and feel torque (N.m).
    pub road_wheel_angle_external: f64,
    pub feel_torque_external: f64,
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs {
            mode: Mode::Angle,
            steering_wheel_angle: 0.0,
            steering_wheel_torque: 0.0,
            moment_left: 0.0,
            moment_right: 0.0,
            vehicle_speed: 0.0,
            external_assist: 0.0,
            clutch: false,
            road_wheel_angle_external: 0.0,
            feel_torque_external: 0.0,
        }
    }
}

/// Input derivatives from fmi2SetRealInputDerivatives, valid for the next step only: order
/// 1 of every Real input, order 2 of the steering-wheel angle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InputDerivatives {
    pub steering_wheel_speed: Option<f64>,
    pub steering_wheel_acceleration: Option<f64>,
    pub torque_rate: Option<f64>,
    pub moment_left_rate: Option<f64>,
    pub moment_right_rate: Option<f64>,
    pub vehicle_speed_rate: Option<f64>,
    pub external_assist_rate: Option<f64>,
    pub road_wheel_angle_external_rate: Option<f64>,
    pub feel_torque_external_rate: Option<f64>,
}

impl InputDerivatives {
    /// True when the host gave the steering-wheel angle's course for the step.
    #[inline]
    fn give_the_angle(&self) -> bool {
        self.steering_wheel_speed.is_some() || self.steering_wheel_acceleration.is_some()
    }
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

/// A step's refusals of its arguments, built out of line and from values (a message
/// formatted in place would keep the arguments in memory on the stepping path).
impl StepRefusal {
    #[cold]
    #[inline(never)]
    fn step_size(step_size: f64) -> Self {
        StepRefusal::Invalid(format!("communicationStepSize = {step_size} is refused: it must be a finite number above zero"))
    }

    #[cold]
    #[inline(never)]
    fn communication_point(communication_point: f64, time: f64) -> Self {
        StepRefusal::Invalid(format!("currentCommunicationPoint = {communication_point} does not match the instance's time {time}"))
    }

    #[cold]
    #[inline(never)]
    fn past_stop_time(end: f64, stop: f64) -> Self {
        StepRefusal::Invalid(format!("the step would end at {end} s, after stopTime = {stop} s"))
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// The standard and kind of instance the host asked for.
    pub interface: Interface,
    pub model_state: ModelState,
    pub parameters: Parameters,
    /// `assist.boostTable` and the map its file holds, read when it was set.
    pub boost_table: BoostTable,
    /// `sbw.ratioTable` (steer-by-wire law 3's map) and the map its file holds, read when set.
    pub ratio_table: RatioTable,
    /// Built from `parameters` (and the boost map) when initialisation ends; None before.
    pub(super) system: Option<SteeringSystem>,
    pub inputs: Inputs,
    pub derivatives: InputDerivatives,
    pub state: State,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// The steering-wheel acceleration at the end of the last angle-mode step's path
    /// (its second input derivative, zero without one); None before the first step and
    /// after a torque-mode step.
    pub(super) path_acceleration: Option<f64>,
    /// True after a discarded step: the slave cannot go on (fmi2Terminated status).
    pub wants_to_terminate: bool,
    /// The mode of the last completed step, to report switches.
    pub last_mode: Option<Mode>,
    /// True when the host has set the steering-wheel angle since the last step: until
    /// then the angle input is where the last step left the steering wheel.
    pub angle_input_fresh: bool,
    /// True when the steering wheel is where the host's angle input put it: after
    /// initialisation and after an angle-input step the host gave input derivatives for.
    /// False after a ramp (the wheel is a step behind the values), a hold and torque input:
    /// then a step with input derivatives starts from the wheel (DESIGN.md 3.1).
    pub wheel_on_path: bool,
    pub(super) outputs: Option<Outputs>,
    /// Model Exchange: the continuous states the host integrates, and the friction's
    /// anchors (moved at completed integrator steps and events).
    pub continuous: ContinuousState,
    pub anchors: Anchors,
    /// The wheel angles last read and the rack position (its bits) they are of, so the
    /// second of the two reads a master makes per step costs nothing.
    pub(super) last_wheel_angles: LastWheelAngles,
    /// Model Exchange: the continuous states changed at this event (steer-by-wire's rack
    /// loop taking the rack over when the clutch opens), for the event's discrete-state
    /// update to tell the host.
    pub states_changed_at_event: bool,
}

/// A function of its rack position alone: never makes two simulations differ.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct LastWheelAngles(Option<(u64, (f64, f64))>);

impl PartialEq for LastWheelAngles {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Simulation {
    /// A simulation just instantiated for `interface`.
    pub fn new(interface: Interface) -> Self {
        Simulation { interface, ..Simulation::default() }
    }
}

impl Default for Simulation {
    fn default() -> Self {
        Simulation {
            interface: Interface::Fmi2CoSimulation,
            model_state: ModelState::Instantiated,
            parameters: Parameters::default(),
            boost_table: BoostTable::default(),
            ratio_table: RatioTable::default(),
            system: None,
            inputs: Inputs::default(),
            derivatives: InputDerivatives::default(),
            state: State::default(),
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            path_acceleration: None,
            wants_to_terminate: false,
            last_mode: None,
            angle_input_fresh: true,
            wheel_on_path: true,
            outputs: None,
            continuous: ContinuousState::default(),
            anchors: Anchors::default(),
            last_wheel_angles: LastWheelAngles::default(),
            states_changed_at_event: false,
        }
    }
}

/// Communication points closer than this (relative to the time, s) are the same point:
/// hosts compute them as start + n h, which rounds differently from a running sum.
const TIME_TOLERANCE: f64 = 1e-9;

/// The rack travel available, for messages.
fn travel(system: &SteeringSystem) -> String {
    let (low, high) = system.linkage().reach();
    format!(
        "and the linkage reaches only from {low:.4} m to {high:.4} m of rack travel (end stops at +-{} m, \
         rack.travelLimit)",
        system.parameters().travel_limit
    )
}

/// `a.is_finite() && b.is_finite()` as two products, a sum and a comparison: `x * 0` is a
/// zero exactly when `x` is finite (NaN for infinities and NaN), and a sum with a NaN is
/// NaN. (The compiler turns each `is_finite` into integer masks and compares, twice the
/// instructions.)
#[inline]
fn both_finite(a: f64, b: f64) -> bool {
    a * 0.0 + b * 0.0 == 0.0
}

/// `|a - b| <= TIME_TOLERANCE max(|a|, |b|, 1)`. The maxima are plain comparisons, not
/// `f64::max`: a NaN makes the left side NaN, so `close` is false whichever maximum is taken.
#[inline]
fn close(a: f64, b: f64) -> bool {
    let max = |x: f64, y: f64| if x > y { x } else { y };
    (a - b).abs() <= TIME_TOLERANCE * max(max(a.abs(), b.abs()), 1.0)
}

/// fmi2SetupExperiment's times, checked (a finite start, a stop, if any, not before it): the
/// start time, stop time and current time of the experiment, for either model.
pub fn experiment(start_time: f64, stop_time: Option<f64>) -> Result<(f64, Option<f64>, f64), String> {
    if !start_time.is_finite() {
        return Err(format!("startTime = {start_time} is refused: it must be finite"));
    }
    match stop_time {
        Some(stop) if !(stop >= start_time) => Err(format!("stopTime = {stop} is refused: it must not be before startTime = {start_time}")),
        _ => Ok((start_time, stop_time, start_time)),
    }
}

/// The end of a step from `communication_point` over `step_size` for a simulation at
/// `time` that may run to `stop_time`, or why the arguments are refused (fmi2Error): both
/// models' steps, inlined into them, with every message built out of line.
#[inline(always)]
pub fn step_end(time: f64, stop_time: Option<f64>, communication_point: f64, step_size: f64) -> Result<f64, StepRefusal> {
    // Above zero and finite (NaN fails both comparisons), in two comparisons.
    if !(step_size > 0.0 && step_size <= f64::MAX) {
        return Err(StepRefusal::step_size(step_size));
    }
    // Mostly the point is the time exactly (a master adding the step sizes as this FMU
    // does), and the tolerance is not computed.
    if !communication_point.is_finite() || (communication_point != time && !close(communication_point, time)) {
        return Err(StepRefusal::communication_point(communication_point, time));
    }
    let end = communication_point + step_size;
    if let Some(stop) = stop_time {
        if end > stop && !close(end, stop) {
            return Err(StepRefusal::past_stop_time(end, stop));
        }
    }
    Ok(end)
}

/// What setting inputs (values, derivatives, the mode) may change: saved before a batch of
/// inputs is applied in place, to undo it if one value is refused.
#[derive(Clone, Copy)]
pub struct InputSnapshot {
    inputs: Inputs,
    derivatives: InputDerivatives,
    angle_input_fresh: bool,
    outputs: Option<Outputs>,
}

impl Simulation {
    pub fn input_snapshot(&self) -> InputSnapshot {
        InputSnapshot {
            inputs: self.inputs,
            derivatives: self.derivatives,
            angle_input_fresh: self.angle_input_fresh,
            outputs: self.outputs,
        }
    }

    pub fn restore_inputs(&mut self, saved: InputSnapshot) {
        self.inputs = saved.inputs;
        self.derivatives = saved.derivatives;
        self.angle_input_fresh = saved.angle_input_fresh;
        self.outputs = saved.outputs;
    }

    /// The system in use, or (before initialisation has ended) one built from the current
    /// parameters.
    pub fn system(&self) -> Result<Cow<'_, SteeringSystem>, String> {
        match &self.system {
            Some(system) => Ok(Cow::Borrowed(system)),
            None => SteeringSystem::build_with_maps(&self.parameters, self.boost_table.map()?, self.ratio_table.map()?).map(Cow::Owned).map_err(|e| e.message),
        }
    }

    /// Replaces the parameters after `changed` was set. After initialisation the system is
    /// rebuilt at once and a set that does not build is refused, keeping the old one. Before,
    /// a set is refused only when `changed` alone is at fault (a stiffness too high to
    /// integrate); faults of several together (a linkage, a ratio blend) wait for the end of
    /// initialisation, so the order in which a host sets them does not matter.
    pub fn set_parameters(&mut self, parameters: Parameters, changed: ParameterId) -> Result<(), String> {
        // A pair out of order (a motor's no-load speed at or below its corner speed) is the
        // fault of the one just set: at once for the upper one, and for the lower one after
        // initialisation (before, the host may be about to raise the upper one too).
        if self.system.is_some() || ORDERED_PAIRS.iter().any(|&(_, high)| high == changed) {
            parameters.check_order_of(changed).map_err(|e| e.message)?;
        }
        match (&self.system, SteeringSystem::build_with_maps(&parameters, self.boost_table.loaded(), self.ratio_table.loaded())) {
            (Some(_), Ok(system)) => self.system = Some(system.tabulated()),
            (Some(_), Err(e)) => return Err(e.message),
            (None, Err(e)) if e.culprit == Some(changed) => return Err(e.message),
            (None, _) => {}
        }
        self.parameters = parameters;
        Ok(())
    }

    /// After the host set sbw.clutch: in Model Exchange, once initialised, the clutch
    /// changes at once (at the host's event) on the states it integrates; Co-Simulation's
    /// changes at the next step's start (the outputs show it meanwhile).
    pub fn clutch_input_changed(&mut self) {
        if let (true, Some(system)) = (self.interface.is_model_exchange(), self.system.as_ref()) {
            let (x, anchors) = system.clutch_switched(&self.continuous, &self.anchors, self.inputs.clutch, &self.loads_now());
            self.states_changed_at_event |= x != self.continuous;
            (self.continuous, self.anchors) = (x, anchors);
        }
    }

    #[inline]
    pub fn invalidate_outputs(&mut self) {
        self.outputs = None;
    }

    fn moments(&self) -> Loads {
        let d = &self.derivatives;
        Loads {
            left: self.inputs.moment_left,
            right: self.inputs.moment_right,
            left_rate: d.moment_left_rate.unwrap_or(0.0),
            right_rate: d.moment_right_rate.unwrap_or(0.0),
            vehicle_speed: self.inputs.vehicle_speed,
            external_assist: self.inputs.external_assist,
            vehicle_speed_rate: d.vehicle_speed_rate.unwrap_or(0.0),
            external_assist_rate: d.external_assist_rate.unwrap_or(0.0),
            clutch: self.inputs.clutch,
            road_wheel_angle_external: self.inputs.road_wheel_angle_external,
            feel_torque_external: self.inputs.feel_torque_external,
            road_wheel_angle_external_rate: d.road_wheel_angle_external_rate.unwrap_or(0.0),
            feel_torque_external_rate: d.feel_torque_external_rate.unwrap_or(0.0),
        }
    }

    /// True when a step without input derivatives ramps the angle (driver.angleInterpolation
    /// 1) rather than holding it.
    #[inline]
    fn ramps(&self) -> bool {
        self.parameters.angle_interpolation != 0.0
    }

    /// The angle input's value for the next step: the value the host set, or, until it sets
    /// a new one, where the last step left the steering wheel.
    #[inline]
    fn angle_value(&self) -> f64 {
        if self.angle_input_fresh {
            self.inputs.steering_wheel_angle
        } else {
            self.state.steering_wheel_angle
        }
    }

    /// The angle input over a step of `step_size` (DESIGN.md 3.1), and the angle the step
    /// ends at exactly, when the path is not the drive's own polynomial.
    /// - Input derivatives given: the polynomial from the value set, exactly; but when the
    ///   steering wheel is not on the host's path (after a ramp, a hold or torque input) the
    ///   path starts where the wheel is and reaches the polynomial's end with the step.
    /// - None, ramping: from where the wheel is to the value set, over the step; it ends at
    ///   that value exactly, never past it. With no new value the wheel stands.
    /// - None, holding: the value set, held.
    #[inline]
    fn angle_drive(&self, step_size: f64) -> (Drive, Option<f64>) {
        let d = &self.derivatives;
        let value = self.angle_value();
        let (speed, acceleration) = (d.steering_wheel_speed.unwrap_or(0.0), d.steering_wheel_acceleration.unwrap_or(0.0));
        let wheel = self.state.steering_wheel_angle;
        if !self.ramps() || (d.give_the_angle() && self.wheel_on_path) {
            (Drive::Angle { angle: value, speed, acceleration }, None)
        } else if d.give_the_angle() {
            let end = value + speed * step_size + 0.5 * acceleration * step_size * step_size;
            (Drive::Angle { angle: wheel, speed: (end - wheel) / step_size - 0.5 * acceleration * step_size, acceleration }, Some(end))
        } else {
            (Drive::Angle { angle: wheel, speed: (value - wheel) / step_size, acceleration: 0.0 }, Some(value))
        }
    }

    /// The driver over a step of `step_size`, with the steering-wheel angle it ends at where
    /// [`Self::angle_drive`] gives one.
    #[inline]
    fn drive(&self, step_size: f64) -> (Drive, Option<f64>) {
        match self.inputs.mode {
            Mode::Angle => self.angle_drive(step_size),
            Mode::Torque => (self.torque_drive(), None),
        }
    }

    #[inline]
    fn torque_drive(&self) -> Drive {
        Drive::Torque { torque: self.inputs.steering_wheel_torque, rate: self.derivatives.torque_rate.unwrap_or(0.0) }
    }

    /// The driver as reported at this communication point (angle input: DESIGN.md 3.1).
    /// When the next step starts where the steering wheel is (a ramp, or input derivatives
    /// after a ramp, a hold or torque input), that is the wheel as it is: a value without
    /// derivatives takes effect over the next step. Otherwise, right after a step and until
    /// the host sets a new angle or its derivatives, it is where the step's path ended, with
    /// its speed and acceleration there; else the next step's drive at its start.
    fn reported_drive(&self) -> Drive {
        if self.inputs.mode == Mode::Torque {
            return self.torque_drive();
        }
        let d = &self.derivatives;
        let (speed, acceleration) = (d.steering_wheel_speed.unwrap_or(0.0), d.steering_wheel_acceleration.unwrap_or(0.0));
        let wheel = self.state.steering_wheel_angle;
        if self.system.is_some() && self.starts_from_the_wheel() {
            return if d.give_the_angle() {
                // The blend's speed needs the step's size: the host's rate stands for it.
                Drive::Angle { angle: wheel, speed, acceleration }
            } else {
                Drive::Angle { angle: wheel, speed: self.state.steering_wheel_speed, acceleration: self.path_acceleration.unwrap_or(0.0) }
            };
        }
        let untouched = !self.angle_input_fresh && !d.give_the_angle();
        match self.path_acceleration {
            Some(acceleration) if untouched => {
                Drive::Angle { angle: wheel, speed: self.state.steering_wheel_speed, acceleration }
            }
            _ => Drive::Angle { angle: self.angle_value(), speed, acceleration },
        }
    }

    /// True when the next angle-input step starts where the steering wheel is rather than
    /// at the value set ([`Self::angle_drive`]).
    #[inline]
    fn starts_from_the_wheel(&self) -> bool {
        self.ramps() && !(self.derivatives.give_the_angle() && self.wheel_on_path)
    }

    /// True when the outputs at this communication point show the angle input's value (it
    /// takes effect at once); false when the wheel ramps to it over the next step, so that
    /// no output depends on it here (Co-Simulation's directional derivatives).
    pub fn shows_the_angle_input(&self) -> bool {
        !(self.system.is_some() && self.starts_from_the_wheel())
    }

    /// The state shown before the first step: at rest, with the rack in equilibrium.
    fn initial_state(&self, system: &SteeringSystem) -> Result<State, String> {
        let mut state = system
            .rest_state(self.inputs.steering_wheel_angle, &self.moments())
            .map_err(|_| self.refused_initial_state(system))?;
        if let (Mode::Angle, Some(speed)) = (self.inputs.mode, self.derivatives.steering_wheel_speed) {
            state.steering_wheel_speed = speed;
        }
        Ok(state)
    }

    /// Why no rest state exists: the steering-wheel angle, when it alone needs the rack
    /// outside the linkage's reach, else the kingpin moments.
    fn refused_initial_state(&self, system: &SteeringSystem) -> String {
        let angle = self.inputs.steering_wheel_angle;
        let needed = system.unloaded_rack_position(angle);
        if !system.linkage().holds(needed) {
            format!(
                "driver.steeringWheelAngle = {angle} rad is refused at initialisation: through the Cardan joints \
                 and the pinion it needs the rack at {needed:.4} m, {}",
                travel(system)
            )
        } else {
            format!(
                "kingpin.momentLeft = {} N.m and kingpin.momentRight = {} N.m are refused at initialisation: with \
                 driver.steeringWheelAngle = {angle} rad (rack at {needed:.4} m without loads) no rack position \
                 balances them, {}",
                self.inputs.moment_left,
                self.inputs.moment_right,
                travel(system)
            )
        }
    }

    /// What drove a discarded step: the input named with its value, the steering wheel
    /// and the rack position it needs, and the travel available.
    fn discarded_step_cause(&self, system: &SteeringSystem, drive: Drive, step_size: f64) -> String {
        let moments = format!(
            "kingpin.momentLeft = {} N.m, kingpin.momentRight = {} N.m",
            self.inputs.moment_left, self.inputs.moment_right
        );
        match drive {
            Drive::Angle { angle, speed, acceleration } => {
                let end = angle + speed * step_size + 0.5 * acceleration * step_size * step_size;
                let needed = system.unloaded_rack_position(end);
                if system.linkage().holds(needed) {
                    format!(
                        "driven by the kingpin moments ({moments}); driver.steeringWheelAngle = {angle} rad needs the \
                         rack at {needed:.4} m, {}",
                        travel(system)
                    )
                } else {
                    format!(
                        "driven by driver.steeringWheelAngle = {angle} rad ({end} rad at the step's end), which needs \
                         the rack at {needed:.4} m, {}",
                        travel(system)
                    )
                }
            }
            Drive::Torque { torque, .. } => format!(
                "driven by driver.steeringWheelTorque = {torque} N.m with {moments}, from the steering wheel at \
                 {} rad (needing the rack at {:.4} m) and the rack at {:.4} m; {}",
                self.state.steering_wheel_angle,
                system.unloaded_rack_position(self.state.steering_wheel_angle),
                self.state.rack_position,
                travel(system)
            ),
        }
    }

    /// What the outputs are computed from at this point in Co-Simulation: the state, the
    /// drive as reported and the loads. Before initialisation has ended the state is the
    /// one initialisation would start from.
    ///
    /// Inlined, so that a caller that needs less (a state's value) does not compute or copy
    /// the rest.
    #[inline]
    pub(super) fn reported(&self, system: &SteeringSystem) -> Result<(State, Drive, Loads), String> {
        let state = if self.system.is_some() { self.state } else { self.initial_state(system)? };
        Ok((state, self.reported_drive(), self.moments()))
    }

    /// The wheel angles (left, right) at this point, rad: after initialisation the
    /// linkage's alone, bit for bit what [`Self::outputs`] reports; before, from the outputs.
    #[inline]
    pub fn wheel_angles(&mut self) -> Result<(f64, f64), String> {
        if let Some(outputs) = &self.outputs {
            return Ok((outputs.wheel_angle_left, outputs.wheel_angle_right));
        }
        if let Some(system) = &self.system {
            // Model Exchange reports the host's rack position.
            let s = if self.interface.is_model_exchange() { self.continuous[RACK_POSITION] } else { self.state.rack_position };
            let (left, right) = match self.last_wheel_angles.0 {
                Some((bits, angles)) if bits == s.to_bits() => angles,
                _ => system.wheel_angles(s),
            };
            self.last_wheel_angles.0 = Some((s.to_bits(), (left, right)));
            if both_finite(left, right) {
                return Ok((left, right));
            }
        }
        let outputs = self.outputs()?;
        Ok((outputs.wheel_angle_left, outputs.wheel_angle_right))
    }

    /// One output at this point: the wheel angles from the linkage alone, the others from
    /// every output at once (cached until an input or the state changes). Inlined into the
    /// getters with [`values::get_real`](super::values::get_real).
    #[inline(always)]
    pub fn output(&mut self, id: OutputId) -> Result<f64, String> {
        match id {
            OutputId::WheelAngleLeft => Ok(self.wheel_angles()?.0),
            OutputId::WheelAngleRight => Ok(self.wheel_angles()?.1),
            // As LinkageKinematics::mean_angle.
            OutputId::WheelAngleMean => self.wheel_angles().map(|(left, right)| (left + right) * 0.5),
            _ => Ok(self.outputs()?.get(id)),
        }
    }

    /// The outputs at the current communication point (cached until an input changes):
    /// the cache's check inlined, the computation out of line.
    #[inline]
    pub fn outputs(&mut self) -> Result<&Outputs, String> {
        if self.outputs.is_some() {
            return Ok(self.outputs.as_ref().expect("checked"));
        }
        self.compute_outputs()
    }

    #[inline(never)]
    fn compute_outputs(&mut self) -> Result<&Outputs, String> {
        // Before initialisation has ended the system is built for the look; after, it is
        // borrowed, not copied.
        let (outputs, state) = match &self.system {
            Some(system) if self.interface.is_model_exchange() => (self.continuous_outputs(system), self.state),
            Some(system) => (system.outputs(&self.state, self.reported_drive(), &self.moments()), self.state),
            None => {
                let system = self.system()?;
                let (state, drive, loads) = self.reported(&system)?;
                (system.outputs(&state, drive, &loads), state)
            }
        };
        if !outputs.is_finite() {
            return Err(format!(
                "the outputs are not finite at this point (steering wheel {} rad, rack {} m): the inputs or tunable parameters are outside any physical range",
                state.steering_wheel_angle, state.rack_position
            ));
        }
        Ok(self.outputs.insert(outputs))
    }

    /// Continuous state `i` at this point: the host's in Model Exchange, the one the
    /// Co-Simulation state carries otherwise. Out of line, as every value computed on
    /// demand, so that the getters inline only their lookups.
    #[inline(never)]
    pub fn continuous_state_value(&self, i: usize) -> Result<f64, String> {
        if self.interface.is_model_exchange() && self.system.is_some() {
            return Ok(self.continuous[i]);
        }
        let built;
        let system = match self.system.as_ref() {
            Some(system) => system,
            None => {
                built = self.system()?;
                &built
            }
        };
        let (mut state, drive, _) = self.reported(system)?;
        if let Drive::Angle { angle, speed, .. } = drive {
            state.steering_wheel_angle = angle;
            state.steering_wheel_speed = speed;
        }
        Ok(system.continuous_state(&state)[i])
    }

    /// The time derivatives of the states at this point (variables `der(...)`): in Model
    /// Exchange what the host integrates; in Co-Simulation those of the state reached, with
    /// the steering wheel's from the drive in angle input. Out of line, as
    /// [`Self::continuous_state_value`].
    #[inline(never)]
    pub fn state_derivatives(&mut self) -> Result<ContinuousState, String> {
        if let (true, Some(system)) = (self.interface.is_model_exchange(), self.system.as_ref()) {
            // Borrowed, not copied: this is the call a solver makes most.
            return Ok(system.state_derivatives(&self.continuous, &self.anchors, self.steer(), &self.loads_now()));
        }
        let system = self.system()?;
        let (mut state, drive, loads) = self.reported(&system)?;
        let path = match drive {
            Drive::Angle { angle, speed, acceleration } => {
                state.steering_wheel_angle = angle;
                state.steering_wheel_speed = speed;
                Some((speed, acceleration))
            }
            Drive::Torque { .. } => None,
        };
        let x = system.continuous_state(&state);
        let mut dx = system.state_derivatives(&x, &system.anchors(&state), self.steer(), &loads);
        if let Some((speed, acceleration)) = path {
            dx[0] = speed;
            dx[1] = acceleration;
            if system.assist().is_none() {
                (dx[2], dx[3]) = (speed, acceleration);
            }
        }
        Ok(dx)
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<(), String> {
        (self.start_time, self.stop_time, self.time) = experiment(start_time, stop_time)?;
        Ok(())
    }

    /// Ends initialisation: checks the parameters together (and the maps' files) and
    /// puts the rack at rest in equilibrium with the steering wheel at its input angle.
    pub fn exit_initialization(&mut self) -> Result<(), String> {
        let system = SteeringSystem::build_with_maps(&self.parameters, self.boost_table.map()?, self.ratio_table.map()?)
            .map_err(|e| format!("the parameters do not describe a steering system: {}", e.message))?
            .tabulated();
        self.state = self.initial_state(&system)?;
        self.start_continuous(&system);
        self.system = Some(system);
        self.time = self.start_time;
        self.path_acceleration = None;
        self.last_mode = None;
        self.angle_input_fresh = true;
        self.wheel_on_path = true;
        self.outputs = None;
        Ok(())
    }

    /// fmi2DoStep from `communication_point` over `step_size`; inlined into the exports,
    /// with every refusal's message built out of line.
    #[inline(always)]
    pub fn do_step(&mut self, communication_point: f64, step_size: f64) -> Result<(), StepRefusal> {
        let end = step_end(self.time, self.stop_time, communication_point, step_size)?;
        // Steer release: when the host set the angle at this point and it takes effect at
        // once (held, or with its rate), the steering wheel goes on from that angle and rate,
        // not from where the last step ended; a value it would have ramped to is not reached,
        // and the wheel goes on from where it is.
        if self.inputs.mode == Mode::Torque
            && self.last_mode == Some(Mode::Angle)
            && self.angle_input_fresh
            && !self.starts_from_the_wheel()
        {
            self.state.steering_wheel_angle = self.inputs.steering_wheel_angle;
            self.state.steering_wheel_speed = self.derivatives.steering_wheel_speed.unwrap_or(0.0);
        }
        let (drive, angle_end) = self.drive(end - self.time);
        // Taken before the step, which then is the drive's last use: it is built where the
        // core reads it, not copied there.
        let path_acceleration = match drive {
            Drive::Angle { acceleration, .. } => Some(acceleration),
            Drive::Torque { .. } => None,
        };
        let system = self.system.as_ref().expect("a stepping instance has finished initialisation");
        match system.step(&self.state, drive, &self.moments(), end - self.time) {
            Ok(mut next) => {
                if let Some(angle) = angle_end {
                    // The path's end exactly (a ramp's value, not its rounded integral).
                    next.steering_wheel_angle = angle;
                    if system.assist().is_none() {
                        next.column_angle = angle;
                    }
                }
                self.wheel_on_path = self.inputs.mode == Mode::Angle && self.derivatives.give_the_angle();
                self.path_acceleration = path_acceleration;
                self.angle_input_fresh = false;
                self.state = next;
                self.time = end;
                self.last_mode = Some(self.inputs.mode);
                self.derivatives = InputDerivatives::default();
                self.outputs = None;
                Ok(())
            }
            Err(e) => Err(self.refused_step(e, communication_point, step_size, end)),
        }
    }

    /// Why the core refused a step: a step too long for it (an error), or one that would
    /// leave the state non-finite (a discard; the slave cannot go on). A refused step has
    /// changed nothing, so the drive is the step's.
    #[cold]
    #[inline(never)]
    fn refused_step(&mut self, e: StepError, communication_point: f64, step_size: f64, end: f64) -> StepRefusal {
        if let StepError::TooLong { .. } = e {
            return StepRefusal::Invalid(format!("communicationStepSize = {step_size} is refused: {e}"));
        }
        self.wants_to_terminate = true;
        let system = self.system.as_ref().expect("a stepping instance has finished initialisation");
        let cause = self.discarded_step_cause(system, self.drive(end - self.time).0, end - self.time);
        StepRefusal::Discarded(format!("step from t = {communication_point} s over {step_size} s discarded: {e}; {cause}"))
    }
}
