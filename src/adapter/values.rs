//! Value references: the variable table of modelDescription/variables.rs mapped onto the
//! simulation. The table is the same file build.rs writes modelDescription.xml from. Each
//! row carries its [`Role`]: the parameter, output quantity or input it is bound to, by
//! identifier. The matches below are exhaustive over those identifiers, with no catch-all
//! arm, so a variable cannot be in the XML and missing here.

// The table reads the physics core's parameter and output lists through these names.
use crate::model::{outputs, params};

#[path = "../../modelDescription/variables.rs"]
mod table;

pub use table::{
    state_index, Capabilities, Causality, InputId, Kind, Role, TableId, Var, Variability, Variable, CAPABILITIES, DEFAULT_STEP_SIZE, DEFAULT_STOP_TIME,
    LOG_CATEGORIES, TIME_VALUE_REFERENCE,
};

use super::resources::{BoostTable, RatioTable, ResourceFolder};
use super::simulation::{Inputs, Mode, Simulation};
use super::state_machine::ModelState;
use crate::model::{ParameterId, Parameters};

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
/// The instantiationToken build.rs wrote into the FMI 3.0 modelDescription.xml.
pub const INSTANTIATION_TOKEN: &str = include_str!(concat!(env!("OUT_DIR"), "/instantiation_token.txt"));
pub const MODEL_NAME: &str = table::MODEL_NAME;

/// The field of `Inputs` behind a Real input; None for the Integer driver.mode.
#[inline]
fn input_field(inputs: &mut Inputs, input: InputId) -> Option<&mut f64> {
    match input {
        InputId::Mode | InputId::Clutch => None,
        InputId::SteeringWheelAngle => Some(&mut inputs.steering_wheel_angle),
        InputId::SteeringWheelTorque => Some(&mut inputs.steering_wheel_torque),
        InputId::MomentLeft => Some(&mut inputs.moment_left),
        InputId::MomentRight => Some(&mut inputs.moment_right),
        InputId::VehicleSpeed => Some(&mut inputs.vehicle_speed),
        InputId::AssistTorqueExternal => Some(&mut inputs.external_assist),
        InputId::RoadWheelAngleExternal => Some(&mut inputs.road_wheel_angle_external),
        InputId::FeelTorqueExternal => Some(&mut inputs.feel_torque_external),
    }
}

/// Every variable in value-reference order.
pub fn all_variables() -> &'static [Variable] {
    table::VARIABLES
}

/// The value of a Real input.
pub fn input_value(inputs: &Inputs, input: InputId) -> Option<f64> {
    let mut i = *inputs;
    input_field(&mut i, input).map(|f| *f)
}

pub fn set_input_value(inputs: &mut Inputs, input: InputId, value: f64) {
    if let Some(field) = input_field(inputs, input) {
        *field = value;
    }
}

/// Looks up a value reference of the wanted kind: an index into the variable table and a
/// comparison, inlined into the getters and setters; the refusal's message is built out of
/// line.
#[inline]
pub fn variable(vr: u32, kind: Kind) -> Result<&'static Variable, String> {
    match Var::from_value_reference(vr) {
        Some(v) if v.kind == kind => Ok(v),
        found => Err(not_a_variable_of(vr, kind, found)),
    }
}

#[cold]
#[inline(never)]
fn not_a_variable_of(vr: u32, kind: Kind, found: Option<&Variable>) -> String {
    match found {
        Some(v) => format!("value reference {vr} is {} ({:?}), not of type {kind:?}", v.name, v.kind),
        None if vr == TIME_VALUE_REFERENCE => format!(
            "value reference {vr} is FMI 3.0's independent variable time: fmi3GetFloat64 reads it, and only the \
             steps and fmi3SetTime move it"
        ),
        None => format!("unknown value reference {vr} for a {kind:?} variable"),
    }
}

/// The input of the wanted kind behind a value reference; None for anything else.
#[inline]
pub fn input_variable(vr: u32, kind: Kind) -> Option<&'static Variable> {
    Var::from_value_reference(vr).filter(|v| v.kind == kind && matches!(v.role, Role::Input(_)))
}

/// May the variable be set in `state`? (Conditions of the standard's state table.)
#[inline]
fn settable(v: &Variable, state: ModelState) -> Result<(), String> {
    if may_be_set(v, state) {
        Ok(())
    } else {
        Err(not_settable(v.name, v.causality, v.variability, state))
    }
}

#[inline]
fn may_be_set(v: &Variable, state: ModelState) -> bool {
    SETTABLE_STATES[v.var as usize] & state.bit() != 0
}

/// [`settable_states`] of every variable, by value reference: one load per set.
static SETTABLE_STATES: [u16; table::VARIABLES.len()] = {
    let mut masks = [0; table::VARIABLES.len()];
    let mut i = 0;
    while i < masks.len() {
        masks[i] = settable_states(table::VARIABLES[i].causality, table::VARIABLES[i].variability);
        i += 1;
    }
    masks
};

/// The states in which a variable may be set, as a mask of [`ModelState::bit`]s, as the
/// call tables of `state_machine.rs`: before the end of initialisation inputs and
/// parameters, after it inputs and tunable parameters in Step Mode and at events (Model
/// Exchange), and continuous inputs between events. Either model's variables.
pub(super) const fn settable_states(causality: Causality, variability: Variability) -> u16 {
    use ModelState::*;
    const BEFORE_INITIALISED: u16 = Instantiated.bit() | InitializationMode.bit();
    const STEP_OR_EVENT: u16 = StepComplete.bit() | EventMode.bit();
    match (causality, variability) {
        (Causality::Output | Causality::CalculatedParameter | Causality::Local, _) => 0,
        (Causality::Input, Variability::Continuous) => BEFORE_INITIALISED | STEP_OR_EVENT | ContinuousTimeMode.bit(),
        (Causality::Input, _) => BEFORE_INITIALISED | STEP_OR_EVENT,
        (Causality::Parameter, Variability::Tunable) => BEFORE_INITIALISED | STEP_OR_EVENT,
        (Causality::Parameter, _) => BEFORE_INITIALISED,
    }
}

/// Why [`settable_states`] said no to the variable `name` (either model's).
#[cold]
#[inline(never)]
pub(super) fn not_settable(name: &str, causality: Causality, variability: Variability, state: ModelState) -> String {
    match causality {
        Causality::Output => format!("{name} is an output and cannot be set"),
        Causality::Local => format!("{name} is computed by the model and cannot be set"),
        Causality::CalculatedParameter => format!("{name} is calculated from the linkage geometry and cannot be set"),
        Causality::Parameter if variability == Variability::Fixed => {
            format!("{name} is a fixed parameter and cannot be set after initialisation (state {state:?})")
        }
        _ => format!("{name} cannot be set in state {state:?}"),
    }
}

/// `"{name} has no {what} value"`, the refusal of a getter or setter of the wrong type.
#[cold]
#[inline(never)]
fn no_value(v: &Variable, what: &str) -> String {
    format!("{} has no {what} value", v.name)
}

/// Inlined into the getters (always: left to itself the compiler keeps it a call, with a
/// frame of its own, some thirty instructions a value).
#[inline(always)]
pub fn get_real(sim: &mut Simulation, v: &Variable) -> Result<f64, String> {
    match v.role {
        Role::Parameter(_) if v.kind == Kind::Integer => Err(no_value(v, "Real")),
        Role::Parameter(id) => Ok(sim.parameters.get(id)),
        Role::Input(input) => input_value(&sim.inputs, input).ok_or_else(|| no_value(v, "Real")),
        // In Model Exchange a state reads as the state the host set.
        Role::Output(_) if sim.interface.is_model_exchange() && sim.system.is_some() && state_index(v.var).is_some() => {
            Ok(sim.continuous[state_index(v.var).unwrap_or_default()])
        }
        Role::Output(quantity) => sim.output(quantity),
        Role::LinkageBaseAngle => linkage_base_angle(sim),
        Role::State(i) => Ok(sim.continuous_state_value(i)?),
        Role::Derivative(i) => derivative_value(sim, v, i),
        Role::Table(_) => Err(no_value(v, "Real")),
    }
}

/// A state derivative read as a value: refused, as fmi2GetDerivatives refuses it, when it is
/// not finite. Out of line, as the other values computed on demand.
#[inline(never)]
fn derivative_value(sim: &mut Simulation, v: &Variable, i: usize) -> Result<f64, String> {
    let value = sim.state_derivatives()?[i];
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!(
            "{} = {value} at t = {} s is not finite: the states or inputs are outside any physical range",
            v.name, sim.time
        ))
    }
}

/// fmi3GetFloat64 of one value reference: FMI 3.0's independent variable `time` (no row of
/// the table; the standard lets it be inquired like any variable) or a Real variable.
#[inline(always)]
pub fn get_float64(sim: &mut Simulation, vr: u32) -> Result<f64, String> {
    if vr == TIME_VALUE_REFERENCE {
        return Ok(sim.time);
    }
    get_real(sim, variable(vr, Kind::Real)?)
}

/// Out of line, as the other values computed on demand: [`get_real`], inlined into the
/// getters, keeps to the lookups.
#[inline(never)]
fn linkage_base_angle(sim: &Simulation) -> Result<f64, String> {
    Ok(sim.system()?.linkage().base_angle())
}

/// Inlined into the setters through [`SetValue`]: setting an input is what a master does
/// every step.
#[inline(always)]
pub fn set_real(sim: &mut Simulation, v: &Variable, value: f64) -> Result<(), Refusal> {
    settable(v, sim.model_state)?;
    if !value.is_finite() {
        return Err(not_finite(v.name, value));
    }
    match v.role {
        Role::Input(input) => {
            let field = input_field(&mut sim.inputs, input).ok_or_else(|| no_value(v, "Real"))?;
            *field = value;
            if input == InputId::SteeringWheelAngle {
                sim.angle_input_fresh = true;
            }
        }
        Role::Parameter(id) => set_parameter(sim, id, value)?,
        Role::Output(_) | Role::LinkageBaseAngle | Role::State(_) | Role::Derivative(_) => return Err(cannot_be_set(v)),
        Role::Table(_) => return Err(Refusal::Call(no_value(v, "Real"))),
    }
    sim.invalidate_outputs();
    Ok(())
}

/// The refusal of a non-finite value of the variable `name` (either model's).
#[cold]
#[inline(never)]
pub(super) fn not_finite(name: &str, value: f64) -> Refusal {
    Refusal::Value(format!("{name} = {value} is refused: it must be a finite number"))
}

#[cold]
#[inline(never)]
fn cannot_be_set(v: &Variable) -> Refusal {
    Refusal::Call(format!("{} cannot be set", v.name))
}

/// Sets one parameter after checking its rule; after initialisation the system is rebuilt
/// and a set that no longer describes a steering system is refused. Out of line: it builds
/// the system, and [`set_real`] stays small enough to inline.
#[inline(never)]
fn set_parameter(sim: &mut Simulation, id: ParameterId, value: f64) -> Result<(), Refusal> {
    id.rule().check(id.name(), value).map_err(|e| Refusal::Value(e.message))?;
    let mut parameters: Parameters = sim.parameters;
    *parameters.field_mut(id) = value;
    sim.set_parameters(parameters, id)
        .map_err(|why| Refusal::Value(format!("{} = {value} is refused: {why}", id.name())))
}

pub fn get_integer(sim: &Simulation, v: &Variable) -> Result<i32, String> {
    match v.role {
        Role::Input(InputId::Mode) => Ok(sim.inputs.mode as i32),
        Role::Input(InputId::Clutch) => Ok(sim.inputs.clutch as i32),
        Role::Parameter(id) if v.kind == Kind::Integer => Ok(sim.parameters.get(id) as i32),
        _ => Err(no_value(v, "Integer")),
    }
}

pub fn set_integer(sim: &mut Simulation, v: &Variable, value: i32) -> Result<(), Refusal> {
    settable(v, sim.model_state)?;
    match v.role {
        Role::Input(InputId::Mode) => {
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
        Role::Input(InputId::Clutch) => {
            sim.inputs.clutch = match value {
                0 => false,
                1 => true,
                _ => return Err(Refusal::Value(format!("sbw.clutch = {value} is refused: 0 = open (steer-by-wire), 1 = closed"))),
            };
            sim.clutch_input_changed();
            sim.invalidate_outputs();
            Ok(())
        }
        Role::Parameter(id) if v.kind == Kind::Integer => {
            set_parameter(sim, id, value as f64)?;
            sim.invalidate_outputs();
            Ok(())
        }
        _ => Err(Refusal::Call(no_value(v, "Integer"))),
    }
}

/// The text of a String variable.
pub fn get_string<'s>(sim: &'s Simulation, v: &Variable) -> Result<&'s str, String> {
    match v.role {
        Role::Table(TableId::Boost) => Ok(&sim.boost_table.text),
        Role::Table(TableId::Ratio) => Ok(&sim.ratio_table.text),
        Role::Input(_) | Role::Output(_) | Role::Parameter(_) | Role::LinkageBaseAngle | Role::State(_) | Role::Derivative(_) => {
            Err(no_value(v, "String"))
        }
    }
}

/// Sets a String variable: `assist.boostTable` and `sbw.ratioTable` read the file they name
/// now (relative names in `resources`); a file that cannot be a map is refused when
/// initialisation ends.
pub fn set_string(sim: &mut Simulation, v: &Variable, text: &str, resources: &ResourceFolder) -> Result<(), Refusal> {
    settable(v, sim.model_state)?;
    match v.role {
        Role::Table(TableId::Boost) => sim.boost_table = BoostTable::load(text, resources),
        Role::Table(TableId::Ratio) => sim.ratio_table = RatioTable::load(text, resources),
        Role::Input(_) | Role::Output(_) | Role::Parameter(_) | Role::LinkageBaseAngle | Role::State(_) | Role::Derivative(_) => {
            return Err(Refusal::Call(no_value(v, "String")))
        }
    }
    sim.invalidate_outputs();
    Ok(())
}

/// One value of a set call and how it is applied to its variable: a Real, an Integer, a
/// String, or a Real input's derivative. `set_all` is generic over it, so each export inlines its setter
/// (a setter passed in as a function or closure stays a call, a fifth of what setting an
/// input costs).
pub trait SetValue: Copy {
    /// The type of the variables it is for.
    const KIND: Kind;
    fn set(self, sim: &mut Simulation, v: &Variable) -> Result<(), Refusal>;
}

impl SetValue for f64 {
    const KIND: Kind = Kind::Real;
    #[inline(always)]
    fn set(self, sim: &mut Simulation, v: &Variable) -> Result<(), Refusal> {
        set_real(sim, v, self)
    }
}

impl SetValue for i32 {
    const KIND: Kind = Kind::Integer;
    #[inline(always)]
    fn set(self, sim: &mut Simulation, v: &Variable) -> Result<(), Refusal> {
        set_integer(sim, v, self)
    }
}

/// The value of a String set call, with the resources folder a relative file name is
/// found in.
#[derive(Debug, Clone, Copy)]
pub struct Text<'a> {
    pub value: &'a str,
    pub resources: &'a ResourceFolder,
}

impl SetValue for Text<'_> {
    const KIND: Kind = Kind::String;
    fn set(self, sim: &mut Simulation, v: &Variable) -> Result<(), Refusal> {
        set_string(sim, v, self.value, self.resources)
    }
}

/// A derivative of a Real input (fmi2SetRealInputDerivatives): its order and value.
#[derive(Debug, Clone, Copy)]
pub struct InputDerivative {
    pub order: i32,
    pub value: f64,
}

impl SetValue for InputDerivative {
    const KIND: Kind = Kind::Real;
    #[inline(always)]
    fn set(self, sim: &mut Simulation, v: &Variable) -> Result<(), Refusal> {
        set_input_derivative(sim, v, self.order, self.value)
    }
}

/// fmi2SetRealInputDerivatives for one input; inlined, as [`set_real`].
#[inline(always)]
pub fn set_input_derivative(sim: &mut Simulation, v: &Variable, order: i32, value: f64) -> Result<(), Refusal> {
    // By role, which is causality Input exactly for inputs (a test below checks the table):
    // the set call's own lookup of an input has just asked the same.
    if !matches!(v.role, Role::Input(_)) || v.kind != Kind::Real {
        return Err(no_input_derivatives(v.name));
    }
    if !value.is_finite() {
        return Err(derivative_not_finite(v.name, order, value));
    }
    let d = &mut sim.derivatives;
    let slot = match (v.role, order) {
        (Role::Input(InputId::SteeringWheelAngle), 1) => &mut d.steering_wheel_speed,
        (Role::Input(InputId::SteeringWheelAngle), 2) => &mut d.steering_wheel_acceleration,
        (Role::Input(InputId::SteeringWheelTorque), 1) => &mut d.torque_rate,
        (Role::Input(InputId::MomentLeft), 1) => &mut d.moment_left_rate,
        (Role::Input(InputId::MomentRight), 1) => &mut d.moment_right_rate,
        (Role::Input(InputId::VehicleSpeed), 1) => &mut d.vehicle_speed_rate,
        (Role::Input(InputId::AssistTorqueExternal), 1) => &mut d.external_assist_rate,
        (Role::Input(InputId::RoadWheelAngleExternal), 1) => &mut d.road_wheel_angle_external_rate,
        (Role::Input(InputId::FeelTorqueExternal), 1) => &mut d.feel_torque_external_rate,
        // driver.mode is an Integer: refused above.
        _ => return Err(unsupported_order(v, order)),
    };
    *slot = Some(value);
    sim.invalidate_outputs();
    Ok(())
}

/// The refusals of input derivatives that are the same in either model: of a variable that
/// is no Real input, and of a non-finite value.
#[cold]
#[inline(never)]
pub(super) fn no_input_derivatives(name: &str) -> Refusal {
    Refusal::Call(format!("{name} is not a Real input, so it has no input derivatives"))
}

#[cold]
#[inline(never)]
pub(super) fn derivative_not_finite(name: &str, order: i32, value: f64) -> Refusal {
    Refusal::Value(format!("derivative of order {order} of {name} = {value} is refused: it must be finite"))
}

#[cold]
#[inline(never)]
fn unsupported_order(v: &Variable, order: i32) -> Refusal {
    Refusal::Value(format!(
        "derivative of order {order} of {} is not supported (orders 1 and 2 for driver.steeringWheelAngle, \
         order 1 for the other Real inputs)",
        v.name
    ))
}

#[cfg(test)]
#[path = "../../modelDescription/presets.rs"]
mod presets;

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    use crate::model::{BoostMap, Drive, Loads, SteeringSystem};

    /// The parameters a preset sets, checked to be parameters of the table.
    fn parameters_of(preset: &presets::Preset) -> Parameters {
        let mut p = Parameters::default();
        for (name, value) in preset.values() {
            let v = table::VARIABLES.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("{}: no variable {name}", preset.name));
            let Role::Parameter(id) = v.role else { panic!("{}: {name} is not a parameter", preset.name) };
            assert!(v.kind == Kind::Real || value.fract() == 0.0, "{}: {name} is an Integer", preset.name);
            *p.field_mut(id) = value;
        }
        p
    }

    /// The boost map a preset ships (resources/ of the repository, packaged as it is).
    fn map_of(preset: &presets::Preset) -> Option<Arc<BoostMap>> {
        let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources").join(preset.map?);
        let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        Some(Arc::new(BoostMap::parse(&text).unwrap_or_else(|e| panic!("{}: {e}", file.display()))))
    }

    /// Every preset names parameters only, builds with the map it runs, and released from 20
    /// deg of steering at 100 km/h against tyre-like aligning moments comes back to rest.
    #[test]
    fn every_preset_is_a_stable_steering_system() {
        for preset in presets::PRESETS {
            assert_eq!(preset.eps, preset.map.is_some(), "{}: every EPS preset runs a map", preset.name);
            let p = parameters_of(preset);
            let system = SteeringSystem::build_with_map(&p, map_of(preset)).unwrap_or_else(|e| panic!("{}: {}", preset.name, e.message));
            let mut loads = Loads { vehicle_speed: 100.0 / 3.6, ..Default::default() };
            let mut state = system.rest_state(20f64.to_radians(), &loads).unwrap();
            let drive = Drive::Torque { torque: 0.0, rate: 0.0 };
            let mut peak_late: f64 = 0.0;
            for k in 0..8000 {
                let out = system.outputs(&state, drive, &loads);
                loads.left = -2250.0 * out.wheel_angle_left;
                loads.right = -2250.0 * out.wheel_angle_right;
                state = system.step(&state, drive, &loads, 1e-3).unwrap();
                if k >= 6000 {
                    peak_late = peak_late.max(state.steering_wheel_speed.abs());
                }
            }
            assert!(peak_late < 1e-2, "{}: still moving at {peak_late} rad/s 6 s after the release", preset.name);
        }
    }

    #[test]
    fn roles_agree_with_causality_and_bind_each_parameter_and_quantity_once() {
        let mut parameters = Vec::new();
        let mut quantities = Vec::new();
        for v in table::VARIABLES {
            let expected = match v.role {
                Role::Input(_) => Causality::Input,
                Role::Output(q) => {
                    quantities.push(q);
                    Causality::Output
                }
                Role::Parameter(id) => {
                    parameters.push(id);
                    assert_eq!(v.name, id.name());
                    assert_eq!(v.start, Some(Parameters::default().get(id)));
                    Causality::Parameter
                }
                Role::LinkageBaseAngle => Causality::CalculatedParameter,
                Role::State(_) => Causality::Output,
                Role::Derivative(_) => Causality::Local,
                Role::Table(TableId::Boost) => {
                    assert_eq!(v.start_string(), Some(BoostTable::default().text.as_str()), "the start value is the adapter's");
                    Causality::Parameter
                }
                Role::Table(TableId::Ratio) => {
                    assert_eq!(v.start_string(), Some(RatioTable::default().text.as_str()), "the start value is the adapter's");
                    Causality::Parameter
                }
            };
            assert_eq!(v.causality, expected, "{}", v.name);
        }
        assert_eq!(parameters, ParameterId::ALL, "every parameter of the core has exactly one row, in order");
        let mut unique = quantities.clone();
        unique.dedup();
        assert_eq!(unique.len(), quantities.len(), "no quantity is reported twice");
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
    fn the_core_names_its_states_as_the_variable_table_does() {
        for (i, var) in table::STATES.iter().enumerate() {
            assert_eq!(crate::model::STATE_NAMES[i], var.spec().name);
        }
    }

    /// The mask of [`settable_states`] against the state table's conditions written out.
    #[test]
    fn settable_states_follow_the_state_table() {
        use Causality::*;
        use ModelState::*;
        for causality in [Parameter, CalculatedParameter, Input, Output, Local] {
            for variability in [Variability::Fixed, Variability::Tunable, Variability::Discrete, Variability::Continuous] {
                for state in ModelState::ALL {
                    let expected = match (state, causality) {
                        (_, Output | CalculatedParameter | Local) => false,
                        (Instantiated | InitializationMode, _) => true,
                        (StepComplete | EventMode, Input) => true,
                        (StepComplete | EventMode, Parameter) => variability == Variability::Tunable,
                        (ContinuousTimeMode, Input) => variability == Variability::Continuous,
                        _ => false,
                    };
                    let allowed = settable_states(causality, variability) & state.bit() != 0;
                    assert_eq!(allowed, expected, "{causality:?} {variability:?} in {state:?}");
                }
            }
        }
    }

    #[test]
    fn guid_is_braced_uuid() {
        assert_eq!(GUID.len(), 38);
        assert!(GUID.starts_with('{') && GUID.ends_with('}'));
    }
}
