// Writes SteeringCar.ssp (SSP 1.0, DESIGN.md section 10): the steering FMU and the car FMU
// as components `steering` and `car`, connected by the variables' own names, with the
// presets as SSV parameter sets. Used by build.rs, which zips what `entries` returns.
//
// The archive:
//
//     SystemStructure.ssd             the manual system (the steering's defaults)
//     <preset>.ssd                    one variant per preset (manual.ssd is SystemStructure.ssd)
//     resources/SteeringSystem.fmu    the FMI 2.0 archive of the same build
//     resources/SingleTrackCar.fmu
//     resources/presets/<preset>.ssv  each preset's values, typed as the variable table says
//
// Why it is shaped so, from the engines' sources (libcosim 0.11, Ecos 0.7):
// - Every .ssd binds its preset's .ssv to `steering` and an inline set with the car's speed
//   to `car`, both under the preset's name: libcosim applies the first set bound to each
//   component and takes no name, Ecos applies the one set a user names to every component
//   that has a set of that name.
// - The driver's inputs are connectors of `steering` with no connection: the engine sets
//   them (Ecos by "steering::driver.steeringWheelAngle", libcosim by value reference). Both
//   engines refuse a connection from the system's own connectors (each looks up its
//   startElement as a component), so the system has none.
// - Only the literal prefixes ssd:, ssc:, ssv: and osp: work: both engines match element
//   names as written, not by namespace.
// - The default experiment's step is the Open Simulation Platform's FixedStepAlgorithm
//   annotation, which libcosim reads; Ecos is given its step by the caller.

use std::io;

use super::car;
use super::presets::{Preset, PRESETS};
use super::variables::{self, Causality, Kind};
use super::xml::{causality, number, xml_document as document, Xml};

/// The archive's file name, beside the .fmu files.
pub const ARCHIVE: &str = "SteeringCar.ssp";
/// The file a host runs by default: the manual system.
const DEFAULT_SSD: &str = "SystemStructure.ssd";
/// The preset SystemStructure.ssd holds: the steering's defaults.
const DEFAULT_PRESET: &str = "manual";
/// The components' names and the FMUs in the archive.
const STEERING: &str = "steering";
const CAR: &str = "car";
pub const STEERING_FMU: &str = "resources/SteeringSystem.fmu";
pub const CAR_FMU: &str = "resources/SingleTrackCar.fmu";

/// The default experiment: a 1 ms fixed step (the study's), 10 s.
const STEP_SIZE: f64 = 1e-3;
const STOP_TIME: f64 = 10.0;
/// The car's speed as the SSD binds it: 100 km/h (in m/s), the step steer's and the release's.
const CAR_SPEED_KMH: f64 = 100.0;
const CAR_SPEED: f64 = CAR_SPEED_KMH / 3.6;
const CAR_SPEED_PARAMETER: &str = "vehicle.forwardSpeed";

/// The connections, each between variables of one name: (from, to, variable).
const CONNECTIONS: &[(&str, &str, &str)] = &[
    (STEERING, CAR, "wheel.angleLeft"),
    (STEERING, CAR, "wheel.angleRight"),
    (CAR, STEERING, "kingpin.momentLeft"),
    (CAR, STEERING, "kingpin.momentRight"),
    (CAR, STEERING, "vehicle.speed"),
];

/// The steering's inputs a user drives, declared as connectors and left unconnected.
const DRIVER_INPUTS: &[&str] = &["driver.mode", "driver.steeringWheelAngle", "driver.steeringWheelTorque"];

const NAMESPACES: &[(&str, &str)] = &[
    ("xmlns:ssd", "http://ssp-standard.org/SSP1/SystemStructureDescription"),
    ("xmlns:ssc", "http://ssp-standard.org/SSP1/SystemStructureCommon"),
    ("xmlns:ssv", "http://ssp-standard.org/SSP1/SystemStructureParameterValues"),
    ("xmlns:osp", "http://opensimulationplatform.com/SSP/OSPAnnotations"),
    ("xmlns:oms", "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"),
];
const GENERATION_TOOL: (&str, &str) = ("generationTool", "steering-fmu build.rs");

/// A parameter's value, typed as SSV types it.
enum Value {
    Real(f64),
    Integer(i64),
    String(&'static str),
}

/// A connector: a variable's name, its causality and type.
struct Connector {
    name: &'static str,
    causality: Causality,
    kind: Kind,
}

/// The steering variable `name` of the variable table; a name that is not one stops the build.
fn steering_variable(name: &str) -> &'static variables::Variable {
    variables::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("while writing {ARCHIVE}: {name} is not a variable of the steering FMU"))
}

fn car_connector(name: &'static str) -> Connector {
    let v = car::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("while writing {ARCHIVE}: {name} is not a variable of the car FMU"));
    Connector { name, causality: v.causality, kind: Kind::Real }
}

fn steering_connector(name: &'static str) -> Connector {
    let v = steering_variable(name);
    Connector { name, causality: v.causality, kind: v.kind }
}

/// A preset's values, typed by the steering's variable table.
fn preset_values(preset: &Preset) -> Vec<(&'static str, Value)> {
    let typed = |(name, value): (&'static str, f64)| match steering_variable(name).kind {
        Kind::Real => (name, Value::Real(value)),
        Kind::Integer => {
            assert!(value.fract() == 0.0, "while writing {ARCHIVE}: preset {}: {name} = {value} is not a whole number", preset.name);
            (name, Value::Integer(value as i64))
        }
        Kind::String => panic!("while writing {ARCHIVE}: preset {}: {name} is a String, not a number", preset.name),
    };
    let mut values: Vec<_> = preset.values().into_iter().map(typed).collect();
    // The boost map, relative to the steering FMU's own resources folder.
    if let Some(map) = preset.map {
        assert!(steering_variable("assist.boostTable").kind == Kind::String);
        values.push(("assist.boostTable", Value::String(map)));
    }
    values
}

/// An ssv:ParameterSet element named `name` (with `attributes` after its own).
fn parameter_set(w: &mut Xml, attributes: &[(&str, &str)], name: &str, values: &[(&str, Value)]) -> io::Result<()> {
    w.create_element("ssv:ParameterSet")
        .with_attributes([("version", "1.0"), ("name", name)])
        .with_attributes(attributes.iter().copied())
        .write_inner_content(|w| {
            w.create_element("ssv:Parameters").write_inner_content(|w| {
                for (parameter, value) in values {
                    let (kind, text) = match value {
                        Value::Real(x) => ("ssv:Real", number(*x)),
                        Value::Integer(n) => ("ssv:Integer", n.to_string()),
                        Value::String(t) => ("ssv:String", t.to_string()),
                    };
                    w.create_element("ssv:Parameter")
                        .with_attribute(("name", *parameter))
                        .write_inner_content(|w| w.create_element(kind).with_attribute(("value", text.as_str())).write_empty().map(drop))?;
                }
                Ok(())
            })?;
            Ok(())
        })?;
    Ok(())
}

/// The folder of the presets' parameter sets in the archive.
pub const PRESETS_DIR: &str = "resources/presets/";

/// `resources/presets/<name>.ssv`: where a preset's parameter set lies in the archive.
pub fn parameter_set_path(preset: &str) -> String {
    format!("{PRESETS_DIR}{preset}.ssv")
}

/// The SSV 1.0 document of a preset: its values, Real or Integer as the variables are.
pub fn preset_parameter_set(preset: &Preset) -> io::Result<String> {
    document(|w| {
        let attributes = [NAMESPACES[2], ("description", preset.description), GENERATION_TOOL];
        parameter_set(w, &attributes, preset.name, &preset_values(preset))
    })
}

fn connectors(w: &mut Xml, list: &[Connector]) -> io::Result<()> {
    w.create_element("ssd:Connectors").write_inner_content(|w| {
        for c in list {
            let kind = match c.kind {
                Kind::Real => "ssc:Real",
                Kind::Integer => "ssc:Integer",
                Kind::String => "ssc:String",
            };
            w.create_element("ssd:Connector")
                .with_attributes([("name", c.name), ("kind", causality(c.causality))])
                .write_inner_content(|w| w.create_element(kind).write_empty().map(drop))?;
        }
        Ok(())
    })?;
    Ok(())
}

/// One component: its connectors, then its parameter binding (written by `binding`).
fn component(
    w: &mut Xml,
    name: &str,
    source: &str,
    list: &[Connector],
    binding: impl FnOnce(&mut Xml) -> io::Result<()>,
) -> io::Result<()> {
    // The type is SSP's default, written out: OMSimulator's Python importer skips a
    // component without it.
    let attributes = [("type", "application/x-fmu-sharedlibrary"), ("name", name), ("source", source)];
    w.create_element("ssd:Component").with_attributes(attributes).write_inner_content(|w| {
        connectors(w, list)?;
        w.create_element("ssd:ParameterBindings").write_inner_content(binding)?;
        Ok(())
    })?;
    Ok(())
}

/// The SSD of the system with `preset` bound to the steering, named `name`.
pub fn system_structure(preset: &Preset, name: &str) -> io::Result<String> {
    document(|w| {
        let mut attributes = NAMESPACES.to_vec();
        attributes.extend([("version", "1.0"), ("name", name), GENERATION_TOOL]);
        w.create_element("ssd:SystemStructureDescription").with_attributes(attributes).write_inner_content(|w| {
            system(w, preset)?;
            default_experiment(w)
        })?;
        Ok(())
    })
}

/// The System: both components and their connections.
fn system(w: &mut Xml, preset: &Preset) -> io::Result<()> {
    let description = format!(
        "The steering system ({}: {}) and the single-track car at {CAR_SPEED_KMH} km/h, connected by the variables' names; \
         the steering's driver inputs are set by the host",
        preset.name, preset.description
    );
    w.create_element("ssd:System").with_attributes([("name", "SteeringCar"), ("description", description.as_str())]).write_inner_content(
        |w| {
            w.create_element("ssd:Elements").write_inner_content(|w| elements(w, preset))?;
            w.create_element("ssd:Connections").write_inner_content(connections)?;
            oms_annotation(w)
        },
    )?;
    Ok(())
}

/// The steering with its preset's .ssv and the car with its speed, both sets under the
/// preset's name.
fn elements(w: &mut Xml, preset: &Preset) -> io::Result<()> {
    let connected =
        |side: &'static str| CONNECTIONS.iter().filter(move |(from, to, _)| *from == side || *to == side).map(|(_, _, name)| *name);
    let steering: Vec<Connector> = connected(STEERING).chain(DRIVER_INPUTS.iter().copied()).map(steering_connector).collect();
    let car: Vec<Connector> = connected(CAR).map(car_connector).collect();
    component(w, STEERING, STEERING_FMU, &steering, |w| {
        w.create_element("ssd:ParameterBinding").with_attribute(("source", parameter_set_path(preset.name).as_str())).write_empty().map(drop)
    })?;
    component(w, CAR, CAR_FMU, &car, |w| {
        let speed = [(CAR_SPEED_PARAMETER, Value::Real(CAR_SPEED))];
        w.create_element("ssd:ParameterBinding").write_inner_content(|w| {
            w.create_element("ssd:ParameterValues").write_inner_content(|w| parameter_set(w, &[], preset.name, &speed)).map(drop)
        })?;
        Ok(())
    })
}

fn connections(w: &mut Xml) -> io::Result<()> {
    for (from, to, name) in CONNECTIONS {
        w.create_element("ssd:Connection")
            .with_attributes([("startElement", *from), ("startConnector", name), ("endElement", to), ("endConnector", name)])
            .write_empty()?;
    }
    Ok(())
}

/// OMSimulator's master on the system (its C++ importer refuses a system without one): the
/// same fixed step as the Open Simulation Platform's annotation.
fn oms_annotation(w: &mut Xml) -> io::Result<()> {
    w.create_element("ssd:Annotations").write_inner_content(|w| {
        w.create_element("ssc:Annotation").with_attribute(("type", "org.openmodelica")).write_inner_content(|w| {
            w.create_element("oms:Annotations").write_inner_content(|w| {
                w.create_element("oms:SimulationInformation").write_inner_content(|w| {
                    w.create_element("oms:FixedStepMaster")
                        .with_attributes([("description", "oms-ma"), ("stepSize", number(STEP_SIZE).as_str())])
                        .write_empty()
                        .map(drop)
                })?;
                Ok(())
            })?;
            Ok(())
        })?;
        Ok(())
    })?;
    Ok(())
}

/// The default experiment with the Open Simulation Platform's step annotation.
fn default_experiment(w: &mut Xml) -> io::Result<()> {
    w.create_element("ssd:DefaultExperiment")
        .with_attributes([("startTime", number(0.0).as_str()), ("stopTime", number(STOP_TIME).as_str())])
        .write_inner_content(|w| {
            w.create_element("ssd:Annotations").write_inner_content(|w| {
                w.create_element("ssc:Annotation").with_attribute(("type", "com.opensimulationplatform")).write_inner_content(|w| {
                    w.create_element("osp:Algorithm").write_inner_content(|w| {
                        w.create_element("osp:FixedStepAlgorithm")
                            .with_attribute(("baseStepSize", number(STEP_SIZE).as_str()))
                            .write_empty()
                            .map(drop)
                    })?;
                    Ok(())
                })?;
                Ok(())
            })?;
            Ok(())
        })?;
    Ok(())
}

/// Every file of the archive but the FMUs, as (path in the archive, content): the default
/// SSD, one SSD and one SSV per preset.
pub fn documents() -> io::Result<Vec<(String, String)>> {
    let default = PRESETS.iter().find(|p| p.name == DEFAULT_PRESET).expect("the manual preset exists");
    // Each variant its own name (OMSimulator's Python package refuses an SSP whose variants
    // share one); the System inside each keeps the one name hosts address variables by.
    let mut files = vec![(DEFAULT_SSD.to_string(), system_structure(default, "SteeringCar")?)];
    for preset in PRESETS {
        files.push((format!("{}.ssd", preset.name), system_structure(preset, &format!("SteeringCar-{}", preset.name))?));
        files.push((parameter_set_path(preset.name), preset_parameter_set(preset)?));
    }
    Ok(files)
}
