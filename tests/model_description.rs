//! Both model descriptions (FMI 2.0 and FMI 3.0, each Model Exchange and Co-Simulation),
//! read back as XML the way an importer reads them, not through the table that wrote them:
//!
//! - `names_and_value_references_agree`: the same variables in both, with the same value
//!   references (FMI 2.0: their positions), FMI 3.0's `time` the only extra one, independent
//!   and outside the table's range.
//! - `every_state_is_listed_before_its_derivative`: in both, as readers that resolve
//!   `derivative` while they read need.
//! - `states_and_derivatives`: the 15 continuous states in the decided order, each with
//!   exactly one derivative, every `derivative` attribute pointing at a state, and the
//!   Model Exchange ModelStructure listing every derivative.
//! - `dependencies_reference_knowns`: Outputs and Derivatives depend on inputs and states
//!   only, InitialUnknowns on inputs, initial="exact" variables and time only; the lists
//!   are complete and sorted as the standards ask.
//! - `derivative_dependencies_are_the_decided_ones`: the dependencies of each derivative and
//!   of the outputs, spelled out by name.
//! - `both_structures_are_the_same`: FMI 2.0's by index and FMI 3.0's by value reference
//!   name the same unknowns and knowns.
//! - `capability_flags`: the ModelExchange and CoSimulation elements under each standard's
//!   attribute names.
//! - `the_boost_table_is_a_fixed_string_parameter`: `assist.boostTable` and `sbw.ratioTable`
//!   in both, the only Strings, with start "" (FMI 2.0 an attribute, FMI 3.0 a Start
//!   element), and the boost map on the docs page.
//! - `archives`: the two .fmu files carry these descriptions, the documentation, the
//!   presets, the presets' boost maps, the example ratio map and the same binaries under each standard's folder
//!   names.
//!
//! The XMLs come from OUT_DIR, where build.rs wrote them for this build.

use std::collections::{BTreeMap, BTreeSet};
use std::io::Read;
use std::path::{Path, PathBuf};

use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, XmlVersion};

const FMI2: &str = include_str!(concat!(env!("OUT_DIR"), "/modelDescription.xml"));
const FMI3: &str = include_str!(concat!(env!("OUT_DIR"), "/modelDescription-fmi3.xml"));

const STATES: [&str; 15] = [
    "steeringWheel.angle",
    "steeringWheel.speed",
    "column.angle",
    "column.speed",
    "rack.position",
    "rack.velocity",
    "assist.laggedTorque",
    "motor.angle",
    "motor.speed",
    "torqueSensor.laggedTorque",
    "rackMotor.angle",
    "rackMotor.speed",
    "sbw.rackLoopIntegral",
    "sbw.rackReferencePosition",
    "sbw.rackReferenceVelocity",
];

#[derive(Debug, Clone)]
struct Variable {
    name: String,
    vr: u32,
    /// Float64/Int32/String (FMI 3.0) or Real/Integer/String (FMI 2.0).
    kind: String,
    causality: String,
    variability: String,
    initial: Option<String>,
    /// Index (FMI 2.0) or value reference (FMI 3.0) of the variable this is the derivative of.
    derivative: Option<u32>,
    unit: Option<String>,
    /// A String's start value.
    start_text: Option<String>,
}

#[derive(Debug, Clone)]
struct Unknown {
    /// Index (FMI 2.0) or value reference (FMI 3.0).
    reference: u32,
    dependencies: Option<Vec<u32>>,
}

#[derive(Debug, Default)]
struct Description {
    version: String,
    root: BTreeMap<String, String>,
    /// Element name (ModelExchange, CoSimulation) -> attributes.
    interfaces: BTreeMap<String, BTreeMap<String, String>>,
    variables: Vec<Variable>,
    outputs: Vec<Unknown>,
    derivatives: Vec<Unknown>,
    initial_unknowns: Vec<Unknown>,
}

fn attributes(e: &BytesStart) -> BTreeMap<String, String> {
    e.attributes()
        .map(|a| {
            let a = a.expect("well-formed attribute");
            let key = a.key.as_ref().to_string();
            (key, a.normalized_value(XmlVersion::default()).unwrap().into_owned())
        })
        .collect()
}

fn numbers(list: &str) -> Vec<u32> {
    list.split_whitespace().map(|n| n.parse().unwrap_or_else(|_| panic!("not a number in dependencies: {n}"))).collect()
}

fn unknown(a: &BTreeMap<String, String>, key: &str) -> Unknown {
    Unknown { reference: a[key].parse().unwrap(), dependencies: a.get("dependencies").map(|d| numbers(d)) }
}

/// Reads either standard's model description into one shape.
fn parse(text: &str) -> Description {
    let mut reader = Reader::from_str(text);
    let mut md = Description::default();
    // FMI 2.0: the ScalarVariable being read and the ModelStructure list being read.
    let mut scalar: Option<BTreeMap<String, String>> = None;
    let mut list = String::new();
    loop {
        let event = reader.read_event().expect("well-formed XML");
        let (e, empty) = match &event {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(e) => {
                if e.name().as_ref() == "ScalarVariable" {
                    scalar = None;
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let name = e.name().as_ref().to_string();
        let a = attributes(e);
        match name.as_str() {
            "fmiModelDescription" => {
                md.version = a["fmiVersion"].clone();
                md.root = a;
            }
            "ModelExchange" | "CoSimulation" => {
                md.interfaces.insert(name, a);
            }
            "ScalarVariable" => {
                assert!(!empty, "a ScalarVariable has its type element");
                scalar = Some(a);
            }
            "Real" | "Integer" | "String" if scalar.is_some() => {
                let s = scalar.as_ref().unwrap();
                let start_text = (name == "String").then(|| a.get("start").cloned()).flatten();
                md.variables.push(Variable {
                    name: s["name"].clone(),
                    vr: s["valueReference"].parse().unwrap(),
                    kind: name,
                    causality: s.get("causality").cloned().unwrap_or("local".into()),
                    variability: s.get("variability").cloned().unwrap_or("continuous".into()),
                    initial: s.get("initial").cloned(),
                    derivative: a.get("derivative").map(|d| d.parse().unwrap()),
                    unit: a.get("unit").cloned(),
                    start_text,
                });
            }
            // FMI 3.0: a String's start value is an element of its own.
            "Start" => md.variables.last_mut().expect("a Start inside a variable").start_text = a.get("value").cloned(),
            "Float64" | "Int32" | "String" => md.variables.push(Variable {
                name: a["name"].clone(),
                vr: a["valueReference"].parse().unwrap(),
                kind: name,
                causality: a.get("causality").cloned().unwrap_or("local".into()),
                variability: a.get("variability").cloned().unwrap_or("continuous".into()),
                initial: a.get("initial").cloned(),
                derivative: a.get("derivative").map(|d| d.parse().unwrap()),
                unit: a.get("unit").cloned(),
                start_text: None,
            }),
            "Outputs" | "Derivatives" | "InitialUnknowns" => list = name,
            "Unknown" => {
                let u = unknown(&a, "index");
                match list.as_str() {
                    "Outputs" => md.outputs.push(u),
                    "Derivatives" => md.derivatives.push(u),
                    "InitialUnknowns" => md.initial_unknowns.push(u),
                    other => panic!("an Unknown outside the ModelStructure lists ({other})"),
                }
            }
            "Output" => md.outputs.push(unknown(&a, "valueReference")),
            "ContinuousStateDerivative" => md.derivatives.push(unknown(&a, "valueReference")),
            "InitialUnknown" => md.initial_unknowns.push(unknown(&a, "valueReference")),
            _ => {}
        }
    }
    md
}

/// One description with its references resolved to variables.
struct Model {
    md: Description,
}

impl Model {
    fn fmi2() -> Model {
        let md = parse(FMI2);
        assert_eq!(md.version, "2.0");
        Model { md }
    }

    fn fmi3() -> Model {
        let md = parse(FMI3);
        assert_eq!(md.version, "3.0");
        Model { md }
    }

    fn is_fmi3(&self) -> bool {
        self.md.version == "3.0"
    }

    /// The variable a ModelStructure or `derivative` reference names.
    fn resolve(&self, reference: u32) -> &Variable {
        if self.is_fmi3() {
            let found: Vec<_> = self.md.variables.iter().filter(|v| v.vr == reference).collect();
            assert_eq!(found.len(), 1, "value reference {reference} names {} variables", found.len());
            found[0]
        } else {
            assert!(reference >= 1, "indices are 1-based");
            self.md.variables.get(reference as usize - 1).unwrap_or_else(|| panic!("index {reference} out of range"))
        }
    }

    fn by_name(&self, name: &str) -> &Variable {
        self.md.variables.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}"))
    }

    fn names(&self, references: &[u32]) -> Vec<String> {
        references.iter().map(|&r| self.resolve(r).name.clone()).collect()
    }

    /// The states in state-vector order: what the listed derivatives are derivatives of.
    fn states(&self) -> Vec<&Variable> {
        self.md
            .derivatives
            .iter()
            .map(|u| {
                let d = self.resolve(u.reference);
                let target = d.derivative.unwrap_or_else(|| panic!("{} is listed as a derivative without a derivative attribute", d.name));
                self.resolve(target)
            })
            .collect()
    }

    /// A ModelStructure list as (unknown, dependencies) by name; None: depends on all knowns.
    fn named(&self, list: &[Unknown]) -> Vec<(String, Option<BTreeSet<String>>)> {
        list.iter()
            .map(|u| {
                (self.resolve(u.reference).name.clone(), u.dependencies.as_ref().map(|d| self.names(d).into_iter().collect()))
            })
            .collect()
    }
}

fn set(names: &[&str]) -> BTreeSet<String> {
    names.iter().map(|s| s.to_string()).collect()
}

#[test]
fn names_and_value_references_agree() {
    let (two, three) = (Model::fmi2(), Model::fmi3());
    // The value references are the table's positions: 0 to n - 1, each once (the listing
    // order differs from theirs only where a derivative waits for its state).
    let mut references: Vec<usize> = two.md.variables.iter().map(|v| v.vr as usize).collect();
    references.sort_unstable();
    assert_eq!(references, (0..two.md.variables.len()).collect::<Vec<_>>(), "FMI 2.0: value references are 0 to n - 1");
    let independent: Vec<_> = three.md.variables.iter().filter(|v| v.causality == "independent").collect();
    assert_eq!(independent.len(), 1, "FMI 3.0 declares exactly one independent variable");
    let time = independent[0];
    assert_eq!((time.name.as_str(), time.kind.as_str(), time.unit.as_deref()), ("time", "Float64", Some("s")));
    assert!(time.vr as usize >= two.md.variables.len(), "time's value reference {} is outside the table", time.vr);

    let table: Vec<_> = three.md.variables.iter().filter(|v| v.causality != "independent").collect();
    assert_eq!(table.len(), two.md.variables.len());
    for (a, b) in two.md.variables.iter().zip(&table) {
        assert_eq!((&a.name, a.vr), (&b.name, b.vr));
        let kind = match a.kind.as_str() {
            "Real" => "Float64",
            "Integer" => "Int32",
            "String" => "String",
            other => panic!("{other}"),
        };
        assert_eq!(kind, b.kind, "{}", a.name);
        assert_eq!((&a.causality, &a.variability, &a.initial, &a.unit), (&b.causality, &b.variability, &b.initial, &b.unit), "{}", a.name);
    }
    let unique: BTreeSet<_> = three.md.variables.iter().map(|v| v.vr).collect();
    assert_eq!(unique.len(), three.md.variables.len(), "FMI 3.0 value references are unique");
}

/// Every state is listed before its derivative (FMI 2.0 and 3.0 allow either order; readers
/// that resolve `derivative` as they read, OMSimulator's Python API among them, need this).
#[test]
fn every_state_is_listed_before_its_derivative() {
    for m in [Model::fmi2(), Model::fmi3()] {
        let position = |name: &str| m.md.variables.iter().position(|v| v.name == name).unwrap_or_else(|| panic!("no {name}"));
        for s in STATES {
            let (state, derivative) = (position(s), position(&format!("der({s})")));
            assert!(state < derivative, "FMI {}: {s} at {state}, its derivative at {derivative}", m.md.version);
        }
    }
}

#[test]
fn states_and_derivatives() {
    for m in [Model::fmi2(), Model::fmi3()] {
        let states: Vec<_> = m.states().iter().map(|v| v.name.clone()).collect();
        assert_eq!(states, STATES, "FMI {}: the state vector", m.md.version);

        // Every variable with a derivative attribute is listed, and it points at a state;
        // every state has exactly one derivative.
        let with_attribute: Vec<_> = m.md.variables.iter().filter(|v| v.derivative.is_some()).collect();
        let listed: BTreeSet<_> = m.md.derivatives.iter().map(|u| m.resolve(u.reference).name.clone()).collect();
        assert_eq!(listed.len(), m.md.derivatives.len(), "no derivative is listed twice");
        assert_eq!(with_attribute.len(), STATES.len());
        for d in &with_attribute {
            assert!(listed.contains(&d.name), "FMI {}: {} is not in the ModelStructure", m.md.version, d.name);
            let state = m.resolve(d.derivative.unwrap());
            assert!(STATES.contains(&state.name.as_str()), "{} points at {}, not a state", d.name, state.name);
            assert_eq!(d.name, format!("der({})", state.name));
            assert_eq!((d.causality.as_str(), d.variability.as_str(), d.initial.as_deref()), ("local", "continuous", Some("calculated")));
        }
        for s in STATES {
            let n = with_attribute.iter().filter(|d| m.resolve(d.derivative.unwrap()).name == s).count();
            assert_eq!(n, 1, "{s} has {n} derivatives");
            let v = m.by_name(s);
            assert!(matches!(v.kind.as_str(), "Real" | "Float64") && v.variability == "continuous", "{s}");
            assert_eq!((v.causality.as_str(), v.initial.as_deref()), ("output", Some("calculated")), "{s}");
        }
        // Units: the state's per second.
        let per_second = [("rad", "rad/s"), ("rad/s", "rad/s2"), ("m", "m/s"), ("m/s", "m/s2"), ("N.m", "N.m/s"), ("m.s", "m")];
        for d in &with_attribute {
            let state = m.resolve(d.derivative.unwrap());
            let expected = per_second.iter().find(|(s, _)| Some(*s) == state.unit.as_deref()).map(|(_, d)| *d);
            assert_eq!(d.unit.as_deref(), expected, "unit of {}", d.name);
        }
    }
}

#[test]
fn dependencies_reference_knowns() {
    for m in [Model::fmi2(), Model::fmi3()] {
        let v = |u: &Unknown| m.resolve(u.reference).clone();
        let states: BTreeSet<_> = m.states().iter().map(|s| s.name.clone()).collect();
        for (list, what) in [(&m.md.outputs, "Outputs"), (&m.md.derivatives, "Derivatives")] {
            for u in list.iter() {
                let deps = u.dependencies.as_ref().unwrap_or_else(|| panic!("{what}: {} lists its dependencies", v(u).name));
                assert!(deps.windows(2).all(|w| w[0] < w[1]), "{what}: {} sorted, no duplicates", v(u).name);
                for &d in deps {
                    let known = m.resolve(d);
                    assert!(
                        known.causality == "input" || states.contains(&known.name),
                        "FMI {} {what}: {} depends on {}, which is neither an input nor a state",
                        m.md.version,
                        v(u).name,
                        known.name
                    );
                }
            }
        }
        for u in &m.md.initial_unknowns {
            for &d in u.dependencies.iter().flatten() {
                let known = m.resolve(d);
                assert!(
                    known.causality == "input" || known.initial.as_deref() == Some("exact") || known.causality == "independent",
                    "InitialUnknowns: {} depends on {}, not a known at initialisation",
                    v(u).name,
                    known.name
                );
            }
        }
        // Completeness: every output in Outputs; InitialUnknowns are the outputs, the
        // calculated parameters and the calculated states and derivatives, in order.
        let outputs: Vec<_> = m.md.outputs.iter().map(|u| v(u).name).collect();
        let expected: Vec<_> = m.md.variables.iter().filter(|x| x.causality == "output").map(|x| x.name.clone()).collect();
        assert_eq!(outputs, expected);
        let derivatives: BTreeSet<_> = m.md.derivatives.iter().map(|u| v(u).name).collect();
        let expected: Vec<_> = m
            .md
            .variables
            .iter()
            .filter(|x| {
                x.causality == "output"
                    || x.causality == "calculatedParameter"
                    || ((states.contains(&x.name) || derivatives.contains(&x.name)) && x.initial.as_deref() == Some("calculated"))
            })
            .map(|x| x.name.clone())
            .collect();
        let initial: Vec<_> = m.md.initial_unknowns.iter().map(|u| v(u).name).collect();
        assert_eq!(initial, expected, "FMI {}: InitialUnknowns", m.md.version);
    }
}

#[test]
fn derivative_dependencies_are_the_decided_ones() {
    let inputs = ["driver.mode", "driver.steeringWheelAngle", "driver.steeringWheelTorque"];
    let assist = ["vehicle.speed", "assist.torqueExternal"];
    let moments = ["kingpin.momentLeft", "kingpin.momentRight"];
    // Steer-by-wire: the clutch, the host's command, the host's feel torque.
    let road = ["sbw.clutch", "sbw.roadWheelAngleExternal"];
    let feel = ["sbw.feelTorqueExternal"];
    let rack_loop = [
        "steeringWheel.angle", "steeringWheel.speed", "rack.position", "rack.velocity", "rackMotor.angle", "rackMotor.speed",
        "sbw.rackLoopIntegral", "sbw.rackReferencePosition", "sbw.rackReferenceVelocity",
        "driver.mode", "driver.steeringWheelAngle", "vehicle.speed", "sbw.clutch", "sbw.roadWheelAngleExternal",
    ];
    let all = |extra: &[&[&str]]| -> BTreeSet<String> {
        let mut s = set(&STATES);
        for list in extra {
            s.extend(set(list));
        }
        s
    };
    let expected: Vec<(&str, BTreeSet<String>)> = vec![
        ("der(steeringWheel.angle)", set(&["steeringWheel.speed"])),
        ("der(steeringWheel.speed)", {
            let mut s = set(&["steeringWheel.angle", "steeringWheel.speed", "column.angle", "column.speed", "rack.position", "rack.velocity"]);
            s.extend(set(&inputs));
            s
        }),
        ("der(column.angle)", set(&["steeringWheel.speed", "column.speed"])),
        // In steer-by-wire the column's motor gives the feel of the rack force the rack motor
        // sees: the column sees the rack's loads and command too.
        ("der(column.speed)", all(&[&inputs, &moments, &assist, &road, &feel])),
        ("der(rack.position)", set(&["rack.velocity"])),
        ("der(rack.velocity)", all(&[&inputs, &moments, &assist, &road])),
        ("der(assist.laggedTorque)", all(&[&inputs, &moments, &assist, &road, &feel])),
        // The rotor turns with the shaft it drives (column, output shaft or rack) or on its
        // own; it is driven by everything the column and the rack see.
        ("der(motor.angle)", set(&["column.angle", "column.speed", "rack.velocity", "motor.speed", "sbw.clutch"])),
        ("der(motor.speed)", all(&[&inputs, &moments, &assist, &road])),
        // The sensor's filter follows the bar's twist (the angle input in angle mode).
        ("der(torqueSensor.laggedTorque)", set(&["steeringWheel.angle", "column.angle", "torqueSensor.laggedTorque", "driver.mode", "driver.steeringWheelAngle"])),
        // Steer-by-wire: the rack motor's rotor with the rack or on its own; the loop's
        // integral follows the command (the steering wheel, the speed, the host) and the rack.
        ("der(rackMotor.angle)", set(&["rack.velocity", "rackMotor.speed"])),
        ("der(rackMotor.speed)", all(&[&inputs, &moments, &assist, &road])),
        ("der(sbw.rackLoopIntegral)", set(&rack_loop)),
        ("der(sbw.rackReferencePosition)", set(&["sbw.rackReferenceVelocity"])),
        ("der(sbw.rackReferenceVelocity)", set(&rack_loop)),
    ];
    for m in [Model::fmi2(), Model::fmi3()] {
        let got = m.named(&m.md.derivatives);
        assert_eq!(got.len(), expected.len());
        for ((name, deps), (want_name, want)) in got.iter().zip(&expected) {
            assert_eq!(name, want_name);
            assert_eq!(deps.as_ref(), Some(want), "FMI {}: dependencies of {name}", m.md.version);
        }
        // Outputs: a state output on itself (and its feedthrough), every other on every state.
        for (name, deps) in m.named(&m.md.outputs) {
            let deps = deps.unwrap();
            if STATES.contains(&name.as_str()) {
                assert!(deps.contains(&name), "{name} depends on itself");
                assert!(deps.iter().all(|d| d == &name || m.by_name(d).causality == "input"), "{name}: {deps:?}");
            } else {
                assert!(set(&STATES).is_subset(&deps), "{name} depends on every state: {deps:?}");
            }
        }
        // Two spot checks of the feedthrough: the wheel angles show the state only, the rack
        // force the kingpin moments at once.
        let outputs: BTreeMap<_, _> = m.named(&m.md.outputs).into_iter().collect();
        assert_eq!(outputs["wheel.angleLeft"].as_ref(), Some(&set(&STATES)));
        assert_eq!(outputs["rack.force"].as_ref(), Some(&all(&[&moments])));
        assert_eq!(outputs["column.speed"].as_ref(), Some(&set(&["column.speed", "driver.mode", "driver.steeringWheelAngle"])));
    }
}

#[test]
fn both_structures_are_the_same() {
    let (two, three) = (Model::fmi2(), Model::fmi3());
    assert_eq!(two.named(&two.md.outputs), three.named(&three.md.outputs));
    assert_eq!(two.named(&two.md.derivatives), three.named(&three.md.derivatives));
    assert_eq!(two.named(&two.md.initial_unknowns), three.named(&three.md.initial_unknowns));
}

#[test]
fn the_boost_table_is_a_fixed_string_parameter() {
    for m in [Model::fmi2(), Model::fmi3()] {
        for name in ["assist.boostTable", "sbw.ratioTable"] {
            let v = m.by_name(name);
            let got = (v.kind.as_str(), v.causality.as_str(), v.variability.as_str(), v.initial.as_deref(), v.start_text.as_deref());
            assert_eq!(got, ("String", "parameter", "fixed", Some("exact"), Some("")), "FMI {}: {name}", m.md.version);
        }
        let strings: Vec<_> = m.md.variables.iter().filter(|v| v.kind == "String").map(|v| v.name.as_str()).collect();
        assert_eq!(strings, ["assist.boostTable", "sbw.ratioTable"], "FMI {}: the two Strings, the table files", m.md.version);
    }
    let page = String::from_utf8(archive("SteeringSystem.fmu")["documentation/index.html"].clone()).unwrap();
    assert!(page.contains("<code>assist.boostTable</code>") && page.contains("<h3>Boost map</h3>"));
}

#[test]
fn capability_flags() {
    let (two, three) = (Model::fmi2(), Model::fmi3());
    assert_eq!(two.md.root["numberOfEventIndicators"], "0");
    assert!(two.md.root["guid"].starts_with('{'));
    assert!(three.md.root["instantiationToken"].starts_with('{'));
    assert!(!three.md.root.contains_key("guid") && !three.md.root.contains_key("numberOfEventIndicators"));
    let flags = |m: &Model, element: &str, expected: &[(&str, &str)]| {
        let a = m.md.interfaces.get(element).unwrap_or_else(|| panic!("FMI {}: no {element}", m.md.version));
        assert_eq!(a["modelIdentifier"], "SteeringSystem");
        for (k, v) in expected {
            assert_eq!(a.get(*k).map(String::as_str), Some(*v), "FMI {} {element} {k}", m.md.version);
        }
    };
    flags(&two, "ModelExchange", &[
        ("providesDirectionalDerivative", "true"),
        ("completedIntegratorStepNotNeeded", "false"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
    ]);
    flags(&two, "CoSimulation", &[
        ("providesDirectionalDerivative", "true"),
        ("canHandleVariableCommunicationStepSize", "true"),
        ("canInterpolateInputs", "true"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
    ]);
    flags(&three, "ModelExchange", &[
        ("providesDirectionalDerivatives", "true"),
        ("needsCompletedIntegratorStep", "true"),
        ("canGetAndSetFMUState", "true"),
        ("canSerializeFMUState", "true"),
    ]);
    flags(&three, "CoSimulation", &[
        ("providesDirectionalDerivatives", "true"),
        ("canHandleVariableCommunicationStepSize", "true"),
        ("canGetAndSetFMUState", "true"),
        ("canSerializeFMUState", "true"),
        ("providesIntermediateUpdate", "false"),
        ("hasEventMode", "false"),
    ]);
    assert!(!three.md.interfaces["CoSimulation"].contains_key("canInterpolateInputs"), "FMI 3.0 has no canInterpolateInputs");
}

/// `<target dir>/fmu`, where build.rs packages the archives (as tests/common finds it).
fn fmu_dir() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let target_dir = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).or_else(|| option_env!("CARGO_TARGET_DIR").map(PathBuf::from));
    match target_dir {
        Some(dir) => manifest.join(dir).join("fmu"),
        None => manifest.join("target").join("fmu"),
    }
}

fn archive(name: &str) -> BTreeMap<String, Vec<u8>> {
    let path = fmu_dir().join(name);
    let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("{}: {e} (build.rs should have packaged it)", path.display()));
    let mut zip = zip::ZipArchive::new(file).unwrap();
    let names: Vec<String> = zip.file_names().map(String::from).collect();
    names
        .into_iter()
        .map(|n| {
            let mut data = Vec::new();
            zip.by_name(&n).unwrap().read_to_end(&mut data).unwrap();
            (n, data)
        })
        .collect()
}

#[test]
fn archives() {
    let two = archive("SteeringSystem.fmu");
    let three = archive("SteeringSystem-fmi3.fmu");
    assert_eq!(two["modelDescription.xml"], FMI2.as_bytes());
    assert_eq!(three["modelDescription.xml"], FMI3.as_bytes());
    let maps = ["resources/boost/column-eps.csv", "resources/boost/pinion-eps.csv", "resources/boost/rack-eps.csv", "resources/ratio/variable-rack.csv"];
    for file in ["documentation/index.html", "resources/presets.json"].iter().chain(&maps) {
        assert_eq!(two[*file], three[*file], "{file} is the same in both");
    }
    for file in maps {
        let source = std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap();
        assert_eq!(two[file], source, "{file} is the repository's");
    }
    let binaries = |a: &BTreeMap<String, Vec<u8>>| -> BTreeMap<String, Vec<u8>> {
        a.iter().filter(|(n, _)| n.starts_with("binaries/")).map(|(n, d)| (n.clone(), d.clone())).collect()
    };
    let (b2, b3) = (binaries(&two), binaries(&three));
    let linux = cfg!(target_os = "linux");
    let pairs: &[(&str, &str)] = if linux {
        &[("binaries/linux64/SteeringSystem.so", "binaries/x86_64-linux/SteeringSystem.so"), ("binaries/win64/SteeringSystem.dll", "binaries/x86_64-windows/SteeringSystem.dll")]
    } else {
        &[]
    };
    for (a, b) in pairs {
        assert_eq!(b2.get(*a), b3.get(*b), "{a} and {b} are the same library");
        assert!(b2.contains_key(*a), "{a}");
    }
    if linux {
        assert_eq!(b2.len(), 2);
        assert_eq!(b3.len(), 2);
    }
    assert_eq!(two.len(), 9, "{:?}", two.keys().collect::<Vec<_>>());
    assert_eq!(three.len(), 9, "{:?}", three.keys().collect::<Vec<_>>());
    // The documentation page names both tokens.
    let page = String::from_utf8(two["documentation/index.html"].clone()).unwrap();
    let (guid, token) = (&Model::fmi2().md.root["guid"], &Model::fmi3().md.root["instantiationToken"]);
    assert!(page.contains(guid.as_str()) && page.contains(token.as_str()));
}
