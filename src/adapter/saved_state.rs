//! The serialized FMU state: a versioned, self-describing, checked byte format.
//!
//! Another process (or another build with the same interface) can read it back, unlike a
//! raw memory copy. Layout, all integers little-endian:
//!
//! ```text
//! magic    8 bytes  "STEERFMU"
//! format   u16      FORMAT_VERSION
//! model    u16 length + UTF-8   "SteeringSystem"
//! guid     u16 length + UTF-8   the GUID of modelDescription.xml
//! version  u16 length + UTF-8   the crate version that wrote it (information only)
//! count    u32      number of records
//! records  count x (u16 length + UTF-8 name, u8 tag, payload)
//!          tag 0 = f64, 1 = i64 (8 bytes each), 2 = absent (an unset optional value; 8
//!          zero bytes), 3 = text (u32 length + UTF-8)
//! crc      u32      CRC-32 of every byte before it
//! ```
//!
//! Records are named: parameters and inputs by their variable names, the rest by names of
//! their own. The maps travel as their CSV texts (`boostTable.map`, `sbw.ratioTable.map`),
//! so a state restores in another process bit for bit without the file. A blob is refused whole, leaving the
//! instance as it was, when it is truncated, fails its checksum, names another model or
//! GUID, misses a record, has one twice or one that is unknown, or carries values that do
//! not describe a steering system.
//!
//! The framing ([`write`], [`read`], [`Records`]) serves both models: the car's blob
//! (`car::saved_state`) has the same layout with its own model name, GUID, format version
//! and records.

use std::collections::HashMap;
use std::sync::Arc;

use super::simulation::{Mode, Simulation};
use crate::model::{Clutch, SteeringSystem, STATE_NAMES};
use super::state_machine::{Interface, ModelState};
use super::resources::{TableFile, TableMap};
use super::values::{self, InputId, Role, TableId, GUID, MODEL_NAME};

const MAGIC: &[u8; 8] = b"STEERFMU";
pub const FORMAT_VERSION: u16 = 7;

/// The oldest format version still read: version 6, before steer-by-wire, whose blobs lack
/// the records [`SINCE_7`] names (they read as an instance of the mechanical architecture
/// with those at their defaults).
pub const OLDEST_FORMAT_VERSION: u16 = 6;

/// The records format version 7 added (steer-by-wire's states, inputs, parameters and clutch),
/// by name or, for the parameters and inputs of the table, by prefix.
const SINCE_7: &[&str] = &[
    "continuous.rackMotor.angle", "continuous.rackMotor.speed", "continuous.sbw.rackLoopIntegral",
    "continuous.sbw.rackReferencePosition", "continuous.sbw.rackReferenceVelocity",
    "state.rackReferencePosition", "state.rackReferenceVelocity",
    "anchor.rackGearAngle", "anchor.rackGearBristle", "anchor.feelAngle", "anchor.feelBristle",
    "anchor.clutchClosed", "anchor.clutchOffset", "anchor.clutchRebase",
    "derivative.roadWheelAngleExternalRate", "derivative.feelTorqueExternalRate",
    "state.rackMotorAngle", "state.rackMotorSpeed", "state.rackLoopIntegral", "state.rackGearBristle", "state.feelBristle",
    "state.clutchClosed", "state.clutchOffset", "state.clutchRebase",
    "steering.architecture",
];

/// The variable-name prefixes of the records version 7 added.
const SINCE_7_PREFIXES: &[&str] = &["sbw.", "rackMotor."];

/// Which model a blob is of: the header's model name and GUID, and the version of that
/// model's records.
pub struct Format {
    pub model: &'static str,
    pub guid: &'static str,
    pub version: u16,
}

const STEERING: Format = Format { model: MODEL_NAME, guid: GUID, version: FORMAT_VERSION };

/// One record's value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Int(i64),
    Absent,
    Text(String),
}

impl Value {
    pub fn optional(x: Option<f64>) -> Value {
        x.map_or(Value::Absent, Value::Real)
    }

    fn optional_text(x: Option<String>) -> Value {
        x.map_or(Value::Absent, Value::Text)
    }
}


/// The records of a table file's map: `{prefix}.map`, its CSV text (absent without a map),
/// and `{prefix}.refusal`, why the file is none (absent when it is one or there is none).
fn push_table<M: TableMap>(push: &mut impl FnMut(&str, Value), prefix: &str, table: &TableFile<M>) {
    push(&format!("{prefix}.map"), Value::optional_text(table.map.as_ref().ok().and_then(|map| map.as_ref().map(|m| m.to_csv_text()))));
    push(&format!("{prefix}.refusal"), Value::optional_text(table.map.as_ref().err().cloned()));
}

/// The map of a table file from its records (see [`push_table`]).
fn read_table<M: TableMap>(text: impl Fn(&str) -> Result<Option<String>, String>, prefix: &str) -> Result<Result<Option<Arc<M>>, String>, String> {
    Ok(match (text(&format!("{prefix}.map"))?, text(&format!("{prefix}.refusal"))?) {
        (Some(csv), None) => Ok(Some(Arc::new(M::parse_csv(&csv).map_err(|e| format!("record {prefix}.map is refused: {e}"))?))),
        (None, Some(refusal)) => Err(refusal),
        (None, None) => Ok(None),
        (Some(_), Some(_)) => return Err(format!("records {prefix}.map and {prefix}.refusal exclude each other")),
    })
}

/// Every record of a simulation, in a fixed order.
fn records(sim: &Simulation) -> Vec<(String, Value)> {
    let mut r: Vec<(String, Value)> = Vec::with_capacity(64);
    let mut push = |name: &str, value: Value| r.push((name.to_string(), value));
    push("fmi.interface", Value::Int(sim.interface as i64));
    push("fmi.modelState", Value::Int(sim.model_state as i64));
    for (name, x) in STATE_NAMES.iter().zip(sim.continuous) {
        push(&format!("continuous.{name}"), Value::Real(x));
    }
    let a = &sim.anchors;
    push("anchor.columnAngle", Value::Real(a.column_angle));
    push("anchor.columnBristle", Value::Real(a.column_bristle));
    push("anchor.rackPosition", Value::Real(a.rack_position));
    push("anchor.rackBristle", Value::Real(a.rack_bristle));
    push("anchor.gearAngle", Value::Real(a.gear_angle));
    push("anchor.gearBristle", Value::Real(a.gear_bristle));
    push("anchor.rackGearAngle", Value::Real(a.rack_gear_angle));
    push("anchor.rackGearBristle", Value::Real(a.rack_gear_bristle));
    push("anchor.feelAngle", Value::Real(a.feel_angle));
    push("anchor.feelBristle", Value::Real(a.feel_bristle));
    push("anchor.clutchClosed", Value::Int(a.clutch.closed as i64));
    push("anchor.clutchOffset", Value::Real(a.clutch.offset));
    push("anchor.clutchRebase", Value::Real(a.clutch.rebase));
    push("fmi.initialised", Value::Int(sim.system.is_some() as i64));
    for v in values::all_variables() {
        match v.role {
            Role::Parameter(id) => push(v.name, Value::Real(sim.parameters.get(id))),
            Role::Input(InputId::Mode) => push(v.name, Value::Int(sim.inputs.mode as i64)),
            Role::Input(InputId::Clutch) => push(v.name, Value::Int(sim.inputs.clutch as i64)),
            Role::Input(input) => push(v.name, Value::Real(values::input_value(&sim.inputs, input).expect("a Real input has a field"))),
            Role::Table(TableId::Boost) => push(v.name, Value::Text(sim.boost_table.text.clone())),
            Role::Table(TableId::Ratio) => push(v.name, Value::Text(sim.ratio_table.text.clone())),
            Role::Output(_) | Role::LinkageBaseAngle | Role::State(_) | Role::Derivative(_) => {}
        }
    }
    push_table(&mut push, "boostTable", &sim.boost_table);
    push_table(&mut push, "sbw.ratioTable", &sim.ratio_table);
    let d = &sim.derivatives;
    push("derivative.steeringWheelSpeed", Value::optional(d.steering_wheel_speed));
    push("derivative.steeringWheelAcceleration", Value::optional(d.steering_wheel_acceleration));
    push("derivative.torqueRate", Value::optional(d.torque_rate));
    push("derivative.momentLeftRate", Value::optional(d.moment_left_rate));
    push("derivative.momentRightRate", Value::optional(d.moment_right_rate));
    push("derivative.vehicleSpeedRate", Value::optional(d.vehicle_speed_rate));
    push("derivative.externalAssistRate", Value::optional(d.external_assist_rate));
    push("derivative.roadWheelAngleExternalRate", Value::optional(d.road_wheel_angle_external_rate));
    push("derivative.feelTorqueExternalRate", Value::optional(d.feel_torque_external_rate));
    push("state.steeringWheelAngle", Value::Real(sim.state.steering_wheel_angle));
    push("state.steeringWheelSpeed", Value::Real(sim.state.steering_wheel_speed));
    push("state.rackPosition", Value::Real(sim.state.rack_position));
    push("state.rackVelocity", Value::Real(sim.state.rack_velocity));
    push("state.columnAngle", Value::Real(sim.state.column_angle));
    push("state.columnSpeed", Value::Real(sim.state.column_speed));
    push("state.assistTorque", Value::Real(sim.state.assist_torque));
    push("state.columnBristle", Value::Real(sim.state.column_bristle));
    push("state.rackBristle", Value::Real(sim.state.rack_bristle));
    push("state.motorAngle", Value::Real(sim.state.motor_angle));
    push("state.motorSpeed", Value::Real(sim.state.motor_speed));
    push("state.sensorTorque", Value::Real(sim.state.sensor_torque));
    push("state.gearBristle", Value::Real(sim.state.gear_bristle));
    push("state.rackMotorAngle", Value::Real(sim.state.rack_motor_angle));
    push("state.rackMotorSpeed", Value::Real(sim.state.rack_motor_speed));
    push("state.rackLoopIntegral", Value::Real(sim.state.rack_loop_integral));
    push("state.rackReferencePosition", Value::Real(sim.state.rack_reference_position));
    push("state.rackReferenceVelocity", Value::Real(sim.state.rack_reference_velocity));
    push("state.rackGearBristle", Value::Real(sim.state.rack_gear_bristle));
    push("state.feelBristle", Value::Real(sim.state.feel_bristle));
    push("state.clutchClosed", Value::Int(sim.state.clutch.closed as i64));
    push("state.clutchOffset", Value::Real(sim.state.clutch.offset));
    push("state.clutchRebase", Value::Real(sim.state.clutch.rebase));
    push("time.current", Value::Real(sim.time));
    push("time.start", Value::Real(sim.start_time));
    push("time.stop", Value::optional(sim.stop_time));
    push("step.pathAcceleration", Value::optional(sim.path_acceleration));
    push("status.angleInputFresh", Value::Int(sim.angle_input_fresh as i64));
    push("status.wheelOnPath", Value::Int(sim.wheel_on_path as i64));
    push("status.wantsToTerminate", Value::Int(sim.wants_to_terminate as i64));
    push("status.lastMode", sim.last_mode.map_or(Value::Absent, |m| Value::Int(m as i64)));
    r
}

fn put_str(out: &mut Vec<u8>, s: &str) {
    out.extend_from_slice(&(s.len() as u16).to_le_bytes());
    out.extend_from_slice(s.as_bytes());
}

/// The blob of `sim`.
pub fn serialize(sim: &Simulation) -> Vec<u8> {
    write(&STEERING, &records(sim))
}

/// The blob of `records` for the model `format` names.
pub fn write(format: &Format, records: &[(String, Value)]) -> Vec<u8> {
    let mut out = Vec::with_capacity(2048);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&format.version.to_le_bytes());
    put_str(&mut out, format.model);
    put_str(&mut out, format.guid);
    put_str(&mut out, env!("CARGO_PKG_VERSION"));
    out.extend_from_slice(&(records.len() as u32).to_le_bytes());
    for (name, value) in records {
        put_str(&mut out, name);
        let (tag, payload) = match value {
            Value::Real(x) => (0u8, x.to_bits().to_le_bytes().to_vec()),
            Value::Int(i) => (1u8, i.to_le_bytes().to_vec()),
            Value::Absent => (2u8, vec![0u8; 8]),
            Value::Text(s) => (3u8, [&(s.len() as u32).to_le_bytes()[..], s.as_bytes()].concat()),
        };
        out.push(tag);
        out.extend_from_slice(&payload);
    }
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

/// Reads a blob front to back, refusing to run past its end.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len()).ok_or_else(|| {
            format!("the state is truncated: {what} needs {n} bytes at offset {} of {}", self.at, self.bytes.len())
        })?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }

    fn u16(&mut self, what: &str) -> Result<u16, String> {
        Ok(u16::from_le_bytes(self.take(2, what)?.try_into().unwrap()))
    }

    fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4, what)?.try_into().unwrap()))
    }

    fn str(&mut self, what: &str) -> Result<&'a str, String> {
        let n = self.u16(what)? as usize;
        std::str::from_utf8(self.take(n, what)?).map_err(|_| format!("the state's {what} is not UTF-8"))
    }
}

/// Reads a blob back into a simulation, or says why it cannot.
pub fn deserialize(bytes: &[u8]) -> Result<Simulation, String> {
    let defaults = records(&Simulation::default());
    match read(&STEERING, bytes, &defaults) {
        Err(e) if e.starts_with(&format!("state format version {OLDEST_FORMAT_VERSION} ")) => {
            let old = Format { version: OLDEST_FORMAT_VERSION, ..STEERING };
            let mut found = read(&old, bytes, &defaults)?;
            found.fill_missing(&defaults, |name| SINCE_7.contains(&name) || SINCE_7_PREFIXES.iter().any(|p| name.starts_with(p)));
            simulation_from(&found)
        }
        other => simulation_from(&other?),
    }
}

/// Checks the header (that it is `format`'s model, GUID and version) and the checksum and
/// reads every named record; a name not among `expected` is refused.
pub fn read<'a>(format: &Format, bytes: &'a [u8], expected: &[(String, Value)]) -> Result<Records<'a>, String> {
    let (model, guid, version) = (format.model, format.guid, format.version);
    if bytes.len() < MAGIC.len() + 4 || &bytes[..MAGIC.len()] != MAGIC {
        return Err(format!("not a {model} FMU state (no STEERFMU header)"));
    }
    let (body, crc) = bytes.split_at(bytes.len() - 4);
    let stored = u32::from_le_bytes(crc.try_into().unwrap());
    if crc32fast::hash(body) != stored {
        return Err("the state is corrupted or truncated: its checksum does not match".into());
    }
    let mut reader = Reader { bytes: body, at: MAGIC.len() };
    let found_version = reader.u16("format version")?;
    let found_model = reader.str("model name")?;
    if found_model != model {
        return Err(format!("the state is of model \"{found_model}\", not {model}"));
    }
    if found_version != version {
        return Err(format!("state format version {found_version} is not supported (this FMU reads version {version})"));
    }
    let found_guid = reader.str("GUID")?;
    if found_guid != guid {
        return Err(format!("the state was saved by an FMU with GUID {found_guid}; this one is {guid}"));
    }
    let _writer_version = reader.str("writer version")?;
    let count = reader.u32("record count")? as usize;
    let mut found: HashMap<&str, Value> = HashMap::with_capacity(count.min(256));
    for _ in 0..count {
        let name = reader.str("record name")?;
        let tag = reader.take(1, "record tag")?[0];
        let mut payload = || -> Result<[u8; 8], String> { Ok(reader.take(8, "record value")?.try_into().unwrap()) };
        let value = match tag {
            0 => Value::Real(f64::from_bits(u64::from_le_bytes(payload()?))),
            1 => Value::Int(i64::from_le_bytes(payload()?)),
            2 => {
                payload()?;
                Value::Absent
            }
            3 => {
                let n = reader.u32("text length")? as usize;
                let text = std::str::from_utf8(reader.take(n, "text")?).map_err(|_| format!("record {name} is not UTF-8"))?;
                Value::Text(text.to_string())
            }
            _ => return Err(format!("record {name} has an unknown tag {tag}")),
        };
        if found.insert(name, value).is_some() {
            return Err(format!("record {name} appears twice"));
        }
    }
    if reader.at != body.len() {
        return Err(format!("{} bytes follow the last record", body.len() - reader.at));
    }
    for name in found.keys() {
        if !expected.iter().any(|(n, _)| n == name) {
            return Err(format!("unknown record {name}"));
        }
    }
    Ok(Records(found))
}

/// The records of a blob by name, read with the type each must have.
pub struct Records<'a>(HashMap<&'a str, Value>);

impl<'a> Records<'a> {
    /// Puts in the records of `defaults` that `added` names and the blob lacks (an older
    /// format's blob, which has none of them), with their default values.
    fn fill_missing(&mut self, defaults: &'a [(String, Value)], added: impl Fn(&str) -> bool) {
        for (name, value) in defaults {
            if added(name) && !self.0.contains_key(name.as_str()) {
                self.0.insert(name.as_str(), value.clone());
            }
        }
    }

    pub fn get(&self, name: &str) -> Result<Value, String> {
        self.0.get(name).cloned().ok_or_else(|| format!("record {name} is missing"))
    }

    pub fn real(&self, name: &str) -> Result<f64, String> {
        match self.get(name)? {
            Value::Real(x) if x.is_finite() => Ok(x),
            other => Err(format!("record {name} must be a finite number, found {other:?}")),
        }
    }

    pub fn optional(&self, name: &str) -> Result<Option<f64>, String> {
        match self.get(name)? {
            Value::Real(x) if x.is_finite() => Ok(Some(x)),
            Value::Absent => Ok(None),
            other => Err(format!("record {name} must be a finite number or absent, found {other:?}")),
        }
    }

    pub fn int(&self, name: &str) -> Result<i64, String> {
        match self.get(name)? {
            Value::Int(i) => Ok(i),
            other => Err(format!("record {name} must be an integer, found {other:?}")),
        }
    }

    pub fn text(&self, name: &str) -> Result<Option<String>, String> {
        match self.get(name)? {
            Value::Text(s) => Ok(Some(s)),
            Value::Absent => Ok(None),
            other => Err(format!("record {name} must be a text or absent, found {other:?}")),
        }
    }

    pub fn flag(&self, name: &str) -> Result<bool, String> {
        match self.int(name)? {
            0 => Ok(false),
            1 => Ok(true),
            other => Err(format!("record {name} must be 0 or 1, found {other}")),
        }
    }

    /// The model state a record names by its code.
    pub fn model_state(&self, name: &str) -> Result<ModelState, String> {
        let code = self.int(name)?;
        ModelState::ALL.iter().copied().find(|s| *s as i64 == code).ok_or_else(|| format!("record {name} names no state"))
    }
}

/// The simulation the records describe.
fn simulation_from(found: &Records) -> Result<Simulation, String> {
    let real = |name: &str| found.real(name);
    let optional = |name: &str| found.optional(name);
    let int = |name: &str| found.int(name);
    let flag = |name: &str| found.flag(name);
    let text = |name: &str| found.text(name);
    let mode = |code: i64| match code {
        1 => Some(Mode::Angle),
        2 => Some(Mode::Torque),
        _ => None,
    };

    let mut sim = Simulation::default();
    let interface = int("fmi.interface")?;
    sim.interface = Interface::ALL.iter().copied().find(|i| *i as i64 == interface).ok_or("record fmi.interface names no interface")?;
    for (i, name) in STATE_NAMES.iter().enumerate() {
        sim.continuous[i] = real(&format!("continuous.{name}"))?;
    }
    sim.anchors.column_angle = real("anchor.columnAngle")?;
    sim.anchors.column_bristle = real("anchor.columnBristle")?;
    sim.anchors.rack_position = real("anchor.rackPosition")?;
    sim.anchors.rack_bristle = real("anchor.rackBristle")?;
    sim.anchors.gear_angle = real("anchor.gearAngle")?;
    sim.anchors.gear_bristle = real("anchor.gearBristle")?;
    sim.anchors.rack_gear_angle = real("anchor.rackGearAngle")?;
    sim.anchors.rack_gear_bristle = real("anchor.rackGearBristle")?;
    sim.anchors.feel_angle = real("anchor.feelAngle")?;
    sim.anchors.feel_bristle = real("anchor.feelBristle")?;
    sim.anchors.clutch = Clutch { closed: flag("anchor.clutchClosed")?, offset: real("anchor.clutchOffset")?, rebase: real("anchor.clutchRebase")? };
    sim.model_state = found.model_state("fmi.modelState")?;
    for v in values::all_variables() {
        match v.role {
            Role::Parameter(id) => *sim.parameters.field_mut(id) = real(v.name)?,
            Role::Input(InputId::Mode) => sim.inputs.mode = mode(int(v.name)?).ok_or("record driver.mode must be 1 or 2")?,
            Role::Input(InputId::Clutch) => sim.inputs.clutch = flag(v.name)?,
            Role::Input(input) => values::set_input_value(&mut sim.inputs, input, real(v.name)?),
            Role::Table(TableId::Boost) => sim.boost_table.text = text(v.name)?.ok_or("record assist.boostTable must be a text")?,
            Role::Table(TableId::Ratio) => sim.ratio_table.text = text(v.name)?.ok_or("record sbw.ratioTable must be a text")?,
            Role::Output(_) | Role::LinkageBaseAngle | Role::State(_) | Role::Derivative(_) => {}
        }
    }
    sim.boost_table.map = read_table(&text, "boostTable")?;
    sim.ratio_table.map = read_table(&text, "sbw.ratioTable")?;
    sim.parameters.check_each().map_err(|e| e.message)?;
    sim.derivatives.steering_wheel_speed = optional("derivative.steeringWheelSpeed")?;
    sim.derivatives.steering_wheel_acceleration = optional("derivative.steeringWheelAcceleration")?;
    sim.derivatives.torque_rate = optional("derivative.torqueRate")?;
    sim.derivatives.moment_left_rate = optional("derivative.momentLeftRate")?;
    sim.derivatives.moment_right_rate = optional("derivative.momentRightRate")?;
    sim.derivatives.vehicle_speed_rate = optional("derivative.vehicleSpeedRate")?;
    sim.derivatives.external_assist_rate = optional("derivative.externalAssistRate")?;
    sim.derivatives.road_wheel_angle_external_rate = optional("derivative.roadWheelAngleExternalRate")?;
    sim.derivatives.feel_torque_external_rate = optional("derivative.feelTorqueExternalRate")?;
    sim.state.steering_wheel_angle = real("state.steeringWheelAngle")?;
    sim.state.steering_wheel_speed = real("state.steeringWheelSpeed")?;
    sim.state.rack_position = real("state.rackPosition")?;
    sim.state.rack_velocity = real("state.rackVelocity")?;
    sim.state.column_angle = real("state.columnAngle")?;
    sim.state.column_speed = real("state.columnSpeed")?;
    sim.state.assist_torque = real("state.assistTorque")?;
    sim.state.column_bristle = real("state.columnBristle")?;
    sim.state.rack_bristle = real("state.rackBristle")?;
    sim.state.motor_angle = real("state.motorAngle")?;
    sim.state.motor_speed = real("state.motorSpeed")?;
    sim.state.sensor_torque = real("state.sensorTorque")?;
    sim.state.gear_bristle = real("state.gearBristle")?;
    sim.state.rack_motor_angle = real("state.rackMotorAngle")?;
    sim.state.rack_motor_speed = real("state.rackMotorSpeed")?;
    sim.state.rack_loop_integral = real("state.rackLoopIntegral")?;
    sim.state.rack_reference_position = real("state.rackReferencePosition")?;
    sim.state.rack_reference_velocity = real("state.rackReferenceVelocity")?;
    sim.state.rack_gear_bristle = real("state.rackGearBristle")?;
    sim.state.feel_bristle = real("state.feelBristle")?;
    sim.state.clutch = Clutch { closed: flag("state.clutchClosed")?, offset: real("state.clutchOffset")?, rebase: real("state.clutchRebase")? };
    sim.time = real("time.current")?;
    sim.start_time = real("time.start")?;
    sim.stop_time = optional("time.stop")?;
    sim.path_acceleration = optional("step.pathAcceleration")?;
    sim.angle_input_fresh = flag("status.angleInputFresh")?;
    sim.wheel_on_path = flag("status.wheelOnPath")?;
    sim.wants_to_terminate = flag("status.wantsToTerminate")?;
    sim.last_mode = match found.get("status.lastMode")? {
        Value::Absent => None,
        Value::Int(code) => Some(mode(code).ok_or("record status.lastMode must be 1 or 2")?),
        other => return Err(format!("record status.lastMode must be an integer or absent, found {other:?}")),
    };
    let initialised = flag("fmi.initialised")?;
    if initialised {
        let (map, ratio_map) = (sim.boost_table.map()?, sim.ratio_table.map()?);
        sim.system = Some(
            SteeringSystem::build_with_maps(&sim.parameters, map, ratio_map).map_err(|e| format!("the state's parameters are refused: {}", e.message))?.tabulated(),
        );
    }
    Ok(sim)
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    fn stepped() -> Simulation {
        let mut sim = Simulation::default();
        sim.parameters.phase_angle = 0.3;
        sim.model_state = ModelState::InitializationMode;
        sim.exit_initialization().unwrap();
        sim.model_state = ModelState::StepComplete;
        for k in 0..50 {
            sim.inputs.steering_wheel_angle = 0.01 * k as f64;
            sim.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        sim.inputs.mode = Mode::Torque;
        sim.derivatives.torque_rate = Some(0.5);
        sim
    }

    #[test]
    fn round_trip_is_exact() {
        let sim = stepped();
        let mut back = deserialize(&serialize(&sim)).unwrap();
        let mut original = sim;
        original.outputs = None;
        back.outputs = None;
        assert_eq!(back, original);
    }

    #[test]
    fn a_boost_map_travels_in_the_state_and_steps_on_bit_for_bit() {
        use crate::adapter::resources::{BoostTable, ResourceFolder};
        let file = std::env::temp_dir().join(format!("steering-state-{}.csv", std::process::id()));
        std::fs::write(&file, "v,0,20\n0,0,0\n0.2,0,0\n4,9.5,4\n30,60,40\n").unwrap();
        let mut sim = Simulation::default();
        sim.parameters.assist_type = 1.0;
        sim.boost_table = BoostTable::load(file.to_str().unwrap(), &ResourceFolder::from_path(None));
        std::fs::remove_file(&file).unwrap();
        sim.model_state = ModelState::InitializationMode;
        sim.exit_initialization().unwrap();
        sim.model_state = ModelState::StepComplete;
        sim.inputs.vehicle_speed = 7.0;
        (sim.inputs.moment_left, sim.inputs.moment_right) = (-300.0, -300.0);
        let step = |sim: &mut Simulation, from: usize, to: usize| {
            for k in from..to {
                sim.inputs.steering_wheel_angle = 0.02 * k as f64;
                sim.do_step(k as f64 * 1e-3, 1e-3).unwrap();
            }
        };
        step(&mut sim, 0, 100);
        // Read back without the file, which is gone: the map is in the blob.
        let mut back = deserialize(&serialize(&sim)).unwrap();
        assert_eq!(back.boost_table, sim.boost_table);
        step(&mut sim, 100, 200);
        step(&mut back, 100, 200);
        assert_eq!(back.state, sim.state, "bit for bit");
        assert!(sim.state.assist_torque > 1.0, "the map assists: {}", sim.state.assist_torque);
        // And a state still in Initialization Mode with a file that is no map keeps its refusal.
        let mut pending = Simulation::default();
        pending.boost_table = BoostTable::load("boost/missing.csv", &ResourceFolder::from_path(None));
        let back = deserialize(&serialize(&pending)).unwrap();
        assert_eq!(back.boost_table, pending.boost_table);
        assert!(back.boost_table.map().unwrap_err().contains("no resourcePath"));
    }

    /// A steer-by-wire instance turned, clutched mid-turn and stepped on: its rack motor,
    /// loop and clutch travel in the blob, and the restored one steps on bit for bit.
    #[test]
    fn steer_by_wire_states_and_the_clutch_travel_bit_for_bit() {
        let mut sim = Simulation::default();
        sim.parameters.architecture = 1.0;
        sim.parameters.ratio = 8.0;
        sim.parameters.feel_twist_damping = 0.2;
        sim.model_state = ModelState::InitializationMode;
        sim.exit_initialization().unwrap();
        sim.model_state = ModelState::StepComplete;
        for k in 0..300 {
            sim.inputs.steering_wheel_angle = 0.004 * k as f64;
            sim.angle_input_fresh = true;
            sim.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        sim.inputs.clutch = true;
        for k in 300..400 {
            sim.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        assert!(sim.state.clutch.closed && sim.state.clutch.offset != 0.0, "{:?}", sim.state.clutch);
        assert!(sim.state.rack_motor_angle != 0.0);
        let mut back = deserialize(&serialize(&sim)).unwrap();
        assert_eq!(back, sim);
        for k in 400..500 {
            sim.do_step(k as f64 * 1e-3, 1e-3).unwrap();
            back.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        assert_eq!(back.state, sim.state);
    }

    /// A blob of format version 6 (before steer-by-wire: none of version 7's records) is
    /// still read, as the mechanical instance it was, and steps on bit for bit.
    #[test]
    fn the_format_before_steer_by_wire_is_still_read() {
        let sim = stepped();
        let old: Vec<(String, Value)> = records(&sim)
            .into_iter()
            .filter(|(name, _)| !(SINCE_7.contains(&name.as_str()) || SINCE_7_PREFIXES.iter().any(|p| name.starts_with(p))))
            .collect();
        assert!(old.len() < records(&sim).len());
        let blob = write(&Format { version: OLDEST_FORMAT_VERSION, ..STEERING }, &old);
        let mut back = deserialize(&blob).unwrap();
        let mut sim = sim;
        assert_eq!(back, sim);
        back.do_step(back.time, 1e-3).unwrap();
        sim.do_step(sim.time, 1e-3).unwrap();
        assert_eq!(back.state, sim.state);
        // A version older still is refused, naming it.
        let older = write(&Format { version: OLDEST_FORMAT_VERSION - 1, ..STEERING }, &old);
        assert!(deserialize(&older).unwrap_err().contains("version 5"));
    }

    #[test]
    fn every_truncation_and_every_flipped_byte_is_refused() {
        refuses_every_damage(&serialize(&stepped()), |bytes| deserialize(bytes).err());
    }

    /// `read` (a model's deserialize, its refusal if any) refuses `blob` cut short anywhere
    /// and with any one byte flipped: either model's test.
    pub fn refuses_every_damage(blob: &[u8], read: impl Fn(&[u8]) -> Option<String>) {
        for n in 0..blob.len() {
            assert!(read(&blob[..n]).is_some(), "truncated to {n} bytes");
        }
        for i in 0..blob.len() {
            let mut bad = blob.to_vec();
            bad[i] ^= 0x10;
            assert!(read(&bad).is_some(), "byte {i} flipped");
        }
    }

    #[test]
    fn a_stepping_simulation_steps_on_tables_after_initialisation_a_tuning_and_a_restore() {
        let sim = stepped();
        assert!(sim.system.as_ref().unwrap().is_tabulated());
        assert!(deserialize(&serialize(&sim)).unwrap().system.unwrap().is_tabulated());
        let mut tuned = sim.clone();
        let mut p = tuned.parameters;
        p.gear_damping *= 2.0;
        tuned.set_parameters(p, crate::model::ParameterId::GearDamping).unwrap();
        assert!(tuned.system.unwrap().is_tabulated());
        // Before initialisation ends a look at the system builds no tables.
        assert!(!Simulation::default().system().unwrap().is_tabulated());
    }

    #[test]
    fn foreign_blob_is_refused_with_reason() {
        let err = deserialize(b"this is not a state at all").unwrap_err();
        assert!(err.contains("STEERFMU"), "{err}");
    }
}
