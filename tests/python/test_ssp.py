"""SteeringCar.ssp, the closed loop of both FMUs as the build writes it (DESIGN.md section 10).

- every XML in it (and every preset's .ssv beside presets.json) validates against the SSP 1.0
  schemas fmpy ships, through fmpy's own validation;
- its layout: the two components with their FMUs (the build's, byte for byte), the five
  connections by name, the driver's inputs left for the host, the 1 ms step in the Open
  Simulation Platform's annotation, each .ssd binding its preset's .ssv and the car's speed
  under the preset's name;
- the parameter sets are presets.json, value for value and typed as the variables are;
- in Ecos and libcosim, values only, the step steer of the harness gives the harness loop's
  steady state, and the car's is the textbook single track's.
"""

import csv
import json
import os
import shutil
import subprocess
import zipfile

import ecospy

import numpy as np
import pytest
from fmpy.ssp.ssd import read_ssd, validate_tree
from lxml import etree

from steering_harness.engines import ENGINES, simulate_ssp
from steering_harness.manoeuvres import STEADY_WINDOW, step_steer

SSD_NS = "http://ssp-standard.org/SSP1/SystemStructureDescription"
NS = {"ssd": SSD_NS, "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
      "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations"}
CONNECTIONS = [("steering", "car", "wheel.angleLeft"), ("steering", "car", "wheel.angleRight"),
               ("car", "steering", "kingpin.momentLeft"), ("car", "steering", "kingpin.momentRight"),
               ("car", "steering", "vehicle.speed")]
DRIVER_INPUTS = {"driver.mode", "driver.steeringWheelAngle", "driver.steeringWheelTorque"}
SPEED = 100.0 / 3.6


@pytest.fixture(scope="session")
def presets(fmu_path):
    with zipfile.ZipFile(fmu_path) as archive:
        return json.loads(archive.read("resources/presets.json"))


@pytest.fixture(scope="session")
def ssp_files(ssp_path):
    """Every file of the archive but the FMUs: name -> bytes."""
    with zipfile.ZipFile(ssp_path) as archive:
        return {name: archive.read(name) for name in archive.namelist() if not name.endswith(".fmu")}


def _ssds(ssp_files):
    return {name: etree.fromstring(data) for name, data in ssp_files.items() if name.endswith(".ssd")}


# -- validity and layout ------------------------------------------------------------------------


def test_every_xml_validates_against_fmpys_ssp_schemas(ssp_path, ssp_files, presets_folder, presets):
    """fmpy's validate_tree with its SSP 1.0 schemas: each .ssd, each .ssv, and each parameter set
    written inline in an .ssd (which the SSD schema admits without checking it)."""
    read_ssd(ssp_path, validate=True)                                    # fmpy's own reader of the archive
    checked = {"ssd": 0, "inline ssv": 0, "ssv": 0, "ssv beside presets.json": 0}
    for name, data in ssp_files.items():
        root = etree.fromstring(data)
        if name.endswith(".ssd"):
            validate_tree(root, "SystemStructureDescription.xsd")
            checked["ssd"] += 1
            for inline in root.iterfind(".//ssd:ParameterValues/ssv:ParameterSet", NS):
                validate_tree(inline, "SystemStructureParameterValues.xsd")
                checked["inline ssv"] += 1
        else:
            assert name.endswith(".ssv"), name
            validate_tree(root, "SystemStructureParameterValues.xsd")
            checked["ssv"] += 1
    for ssv in presets_folder.glob("*.ssv"):
        validate_tree(etree.parse(str(ssv)).getroot(), "SystemStructureParameterValues.xsd")
        checked["ssv beside presets.json"] += 1
    # One .ssd per preset and the default one, each with its set inline; one .ssv per preset.
    n = len(presets)
    assert n == 7, sorted(presets)
    assert checked == {"ssd": n + 1, "inline ssv": n + 1, "ssv": n, "ssv beside presets.json": n}


def test_the_archive_holds_the_builds_fmus_an_ssd_per_preset_and_an_ssv_per_preset(ssp_path, fmu_path, car_fmu_path,
                                                                                 presets, ssp_files):
    with zipfile.ZipFile(ssp_path) as archive:
        assert archive.read("resources/SteeringSystem.fmu") == open(fmu_path, "rb").read()
        assert archive.read("resources/SingleTrackCar.fmu") == open(car_fmu_path, "rb").read()
        fmus = {n for n in archive.namelist() if n.endswith(".fmu")}
    assert fmus == {"resources/SteeringSystem.fmu", "resources/SingleTrackCar.fmu"}
    assert set(ssp_files) == ({"SystemStructure.ssd"} | {f"{p}.ssd" for p in presets}
                              | {f"resources/presets/{p}.ssv" for p in presets})
    ssds = _ssds(ssp_files)
    # The manual system twice: the default and its variant, alike but for the variant's name.
    assert ssds["manual.ssd"].get("name") == "SteeringCar-manual" and ssds["SystemStructure.ssd"].get("name") == "SteeringCar"
    assert ssp_files["SystemStructure.ssd"].replace(b'name="SteeringCar" ', b'name="SteeringCar-manual" ', 1) == ssp_files["manual.ssd"]
    # Every variant its own name (OMSimulator's Python package refuses an SSP whose variants
    # share one), and the same System inside, which hosts address variables by.
    assert len({ssd.get("name") for ssd in ssds.values()}) == len(ssds)
    assert {ssd.find("ssd:System", NS).get("name") for ssd in ssds.values()} == {"SteeringCar"}


def test_each_ssd_connects_by_name_leaves_the_driver_to_the_host_and_binds_its_preset(ssp_files, model_description,
                                                                                   car_model_description):
    descriptions = {"steering": model_description, "car": car_model_description}
    types = {"Real": "Real", "Integer": "Integer"}
    for name, root in _ssds(ssp_files).items():
        preset = "manual" if name == "SystemStructure.ssd" else name.removesuffix(".ssd")
        assert root.get("version") == "1.0"
        components = {c.get("name"): c for c in root.iterfind("ssd:System/ssd:Elements/ssd:Component", NS)}
        assert {n: c.get("source") for n, c in components.items()} == {
            "steering": "resources/SteeringSystem.fmu", "car": "resources/SingleTrackCar.fmu"}
        connections = [(c.get("startElement"), c.get("endElement"), c.get("startConnector"))
                       for c in root.iterfind("ssd:System/ssd:Connections/ssd:Connection", NS)]
        assert connections == CONNECTIONS
        assert all(c.get("startConnector") == c.get("endConnector")
                   for c in root.iterfind("ssd:System/ssd:Connections/ssd:Connection", NS))
        assert root.find("ssd:System/ssd:Connectors", NS) is None   # no system inputs: no engine connects them
        for component, element in components.items():
            variables = {v.name: v for v in descriptions[component].modelVariables}
            connectors = {c.get("name"): c for c in element.iterfind("ssd:Connectors/ssd:Connector", NS)}
            connected = {n for start, end, n in CONNECTIONS if component in (start, end)}
            assert set(connectors) == connected | (DRIVER_INPUTS if component == "steering" else set()), component
            for connector_name, connector in connectors.items():
                variable = variables[connector_name]
                assert connector.get("kind") == variable.causality, connector_name
                assert etree.QName(connector[0]).localname == types[variable.type], connector_name
            bindings = element.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS)
            assert len(bindings) == 1, component
            if component == "steering":
                assert bindings[0].get("source") == f"resources/presets/{preset}.ssv"
                assert etree.fromstring(ssp_files[bindings[0].get("source")]).get("name") == preset
            else:
                inline = bindings[0].find("ssd:ParameterValues/ssv:ParameterSet", NS)
                assert inline.get("name") == preset                 # Ecos applies one name to every component
                [(parameter, value)] = [(p.get("name"), p.find("ssv:Real", NS).get("value"))
                                        for p in inline.iterfind("ssv:Parameters/ssv:Parameter", NS)]
                assert parameter == "vehicle.forwardSpeed" and float(value) == SPEED
        experiment = root.find("ssd:DefaultExperiment", NS)
        assert float(experiment.get("startTime")) == 0.0 and float(experiment.get("stopTime")) > 0.0
        [annotation] = experiment.findall("ssd:Annotations/ssc:Annotation", NS)
        assert annotation.get("type") == "com.opensimulationplatform"
        [step] = annotation.findall("osp:Algorithm/osp:FixedStepAlgorithm", NS)
        assert float(step.get("baseStepSize")) == 1e-3
        # Both engines match element names as written: the prefixes must be these.
        assert {p: root.nsmap.get(p) for p in NS} == NS


def _ssv_values(root):
    return {p.get("name"): (etree.QName(p[0]).localname, p[0].get("value"))
            for p in root.iterfind("ssv:Parameters/ssv:Parameter", NS)}


def test_the_parameter_sets_are_presets_json_exactly_and_typed(presets, ssp_files, presets_folder, model_description):
    assert json.loads((presets_folder.parent / "presets.json").read_text()) == presets
    assert {p.stem for p in presets_folder.glob("*.ssv")} == set(presets)
    kinds = {v.name: v.type for v in model_description.modelVariables}
    for name, preset in presets.items():
        data = (presets_folder / f"{name}.ssv").read_bytes()
        assert data == ssp_files[f"resources/presets/{name}.ssv"], name
        root = etree.fromstring(data)
        assert root.get("name") == name and root.get("description") == preset["description"]
        values = _ssv_values(root)
        assert list(values) == list(preset["values"]), name
        for variable, (kind, text) in values.items():
            expected = preset["values"][variable]
            assert kind == kinds[variable], variable
            if kind == "Integer":
                assert int(text) == expected and isinstance(expected, int), variable
            elif kind == "String":
                assert text == expected, variable
            else:
                assert float(text) == expected, variable                 # the same double, not just close
    assert _ssv_values(etree.fromstring(ssp_files["resources/presets/column-eps.ssv"]))["assist.type"] == ("Integer", "1")


# -- the step steer in each engine --------------------------------------------------------------

STEERING_OUTPUT = ["wheel.angleMean", "steeringWheel.torque"]
CAR_OUTPUT = ["vehicle.lateralAcceleration", "vehicle.yawRate", "vehicle.speed"]
STEADY = [("car.vehicle.lateralAcceleration", "lateral_acceleration"), ("car.vehicle.yawRate", "yaw_rate"),
          ("steering.steeringWheel.torque", "steering_wheel_torque")]
"""The SSP's columns and the harness's steady values they must give."""
BEFORE, RAMP, STOP_TIME = 0.5, 0.1, 8.6
"""step_steer's defaults: straight for 0.5 s, the ramp in 0.1 s, held for 8 s."""
NO_FRICTION = {"column.frictionTorque": 0.0, "rack.frictionForce": 0.0}
CASES = {
    "manual": ("SystemStructure.ssd", None, {}),
    "column-eps without friction": ("column-eps.ssd", "column-eps", NO_FRICTION),
    "column-eps": ("column-eps.ssd", "column-eps", {}),
}
"""(the .ssd, the harness's preset, steering values over the preset's) per case. With dry
friction the steady state is where the friction lets the system come to rest, which depends on
the way there (see the last test); without it the column-EPS preset's assist, dampings and
column are all there and the steady state is unique."""


@pytest.fixture(scope="session")
def step_steers(fmu_path, ssp_path):
    """Per case: the harness's own step steer (its loop sends the angle's rate and the car's
    input derivatives) as (history, indices), and the same angle steered in each engine through
    the SSP, values only, by the steering's unconnected inputs."""
    runs = {}

    def run(case):
        if case not in runs:
            ssd, preset, overrides = CASES[case]
            _, indices = step_steer(fmu_path, preset=preset, steering_parameters=overrides)
            angle = indices.steering_wheel_angle
            steer = np.array([(0.0, 0.0, 1), (BEFORE, 0.0, 1), (BEFORE + RAMP, angle, 1), (STOP_TIME, angle, 1)],
                             dtype=[("time", np.float64), ("driver.steeringWheelAngle", np.float64),
                                    ("driver.mode", np.int32)])
            runs[case] = indices, {engine: simulate_ssp(
                ssp_path, engine=engine, ssd=ssd, stop_time=STOP_TIME, input={"steering": steer},
                start_values={"steering": overrides}, output={"steering": STEERING_OUTPUT, "car": CAR_OUTPUT})
                for engine in ENGINES}
        return runs[case]
    return run


def _steady(record, column):
    """The mean over the last STEADY_WINDOW s, as step_steer's indices take it."""
    t = record["time"]
    return float(np.mean(record[column][t >= t[-1] - STEADY_WINDOW + 1e-9]))


def _textbook_lateral_acceleration(car_model_description, wheel_angle_mean):
    """a_y = delta_m / (L / V^2 + K_us), K_us = (m / L) (b / C_f - a / C_r), from the car FMU's own
    parameters and the SSD's speed."""
    p = {v.name: float(v.start) for v in car_model_description.modelVariables if v.causality == "parameter"}
    mass, a, b = p["vehicle.mass"], p["vehicle.frontAxleDistance"], p["vehicle.rearAxleDistance"]
    wheelbase = a + b
    understeer = mass / wheelbase * (b / p["vehicle.frontCorneringStiffness"] - a / p["vehicle.rearCorneringStiffness"])
    return wheel_angle_mean / (wheelbase / SPEED ** 2 + understeer)


@pytest.mark.parametrize("case", ["manual", "column-eps without friction"])
@pytest.mark.parametrize("engine", ENGINES)
def test_the_step_steer_in_each_engine_gives_the_harness_loops_steady_state(step_steers, car_model_description,
                                                                           engine, case):
    """Measured: 2e-14 of each value in both engines, for both cases."""
    indices, runs = step_steers(case)
    run = runs[engine]
    assert len(run) == round(STOP_TIME / 1e-3) + 1 and np.all(run["car.vehicle.speed"] == SPEED)
    for column, index in STEADY:
        got, expected = _steady(run, column), getattr(indices, index)
        assert got == pytest.approx(expected, rel=1e-6), f"{column}: {got!r} against the harness's {expected!r}"
    assert _steady(run, "car.vehicle.lateralAcceleration") == pytest.approx(4.0, rel=0.1)
    textbook = _textbook_lateral_acceleration(car_model_description, _steady(run, "steering.wheel.angleMean"))
    assert _steady(run, "car.vehicle.lateralAcceleration") == pytest.approx(textbook, rel=1e-9)


def test_with_dry_friction_the_rest_state_remembers_the_way_there(step_steers, car_model_description):
    """The full column-EPS preset in both engines: the car's textbook steady state, and both engines
    alike; but the friction at column and rack holds the system where it came to rest, and values
    only (the wheel a step behind, the car holding the wheel angles over a step) is another way
    there than the harness's input derivatives. Measured: 1.0e-4 of the lateral acceleration and
    yaw rate, 8.9e-4 of the steering-wheel torque; the harness moves as far by itself with half the
    step (3.5e-5, 2.4e-4) or a ramp 1 ms longer (1.8e-5, 1.1e-3)."""
    indices, runs = step_steers("column-eps")
    for run in runs.values():
        textbook = _textbook_lateral_acceleration(car_model_description, _steady(run, "steering.wheel.angleMean"))
        assert _steady(run, "car.vehicle.lateralAcceleration") == pytest.approx(textbook, rel=1e-9)
        assert _steady(run, "steering.steeringWheel.torque") == pytest.approx(indices.steering_wheel_torque, rel=2e-3)
        for column, index in STEADY[:2]:
            assert _steady(run, column) == pytest.approx(getattr(indices, index), rel=3e-4)
    for column, _ in STEADY:
        assert _steady(runs["ecos"], column) == pytest.approx(_steady(runs["libcosim"], column), rel=1e-12), column


# -- Ecos's command line ------------------------------------------------------------------------

SCENARIO = """<?xml version="1.0" encoding="UTF-8"?>
<ecos:Scenario xmlns:ecos="http://github.com/Ecos-platform/libecos/resources/schema/ScenarioConfig">
  <ecos:action t="0.5"><ecos:variable id="steering::driver.steeringWheelAngle"><ecos:real value="0.5"/></ecos:variable></ecos:action>
</ecos:Scenario>
"""
"""The README's scenario: the steering wheel to 0.5 rad at 0.5 s (the FMU ramps it over the step)."""


@pytest.mark.parametrize("ssd", ["SystemStructure.ssd", "column-eps.ssd"])
def test_ecos_command_line_runs_the_ssp_as_the_readme_says(ssp_path, tmp_path, ssd):
    """`ecos simulate` with the scenario, the archive for the manual system and an extracted folder
    with the variant as SystemStructure.ssd, against the library run of the same step: the same to
    the 6 decimals of Ecos's CSV."""
    ecos = os.path.join(os.path.dirname(ecospy.__file__), "binaries", "ecos")
    (tmp_path / "steer.xml").write_text(SCENARIO)
    preset = "manual" if ssd == "SystemStructure.ssd" else ssd.removesuffix(".ssd")
    path = ssp_path
    if ssd != "SystemStructure.ssd":
        path = tmp_path / "SteeringCar"
        zipfile.ZipFile(ssp_path).extractall(path)
        shutil.copyfile(path / ssd, path / "SystemStructure.ssd")
    done = subprocess.run([ecos, "simulate", "--path", str(path), "--stepSize", "0.001", "--stopTime", "3",
                           "--parameterSet", preset, "--scenarioConfig", "steer.xml"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    with open(tmp_path / "SteeringCar.csv", newline="") as file:
        rows = list(csv.reader(file, skipinitialspace=True))
    columns = {name: j for j, name in enumerate(rows[0])}
    last = rows[-1]
    steer = np.array([(0.0, 0.0), (0.5, 0.0), (0.5, 0.5), (3.0, 0.5)],
                     dtype=[("time", np.float64), ("driver.steeringWheelAngle", np.float64)])
    run = simulate_ssp(ssp_path, engine="ecos", ssd=ssd, stop_time=3.0, input={"steering": steer},
                       output={"car": ["vehicle.yawRate", "vehicle.lateralAcceleration"],
                               "steering": ["assist.torque"]})
    row = run[int(last[columns["iterations"]])]
    assert float(last[columns["time"]]) == pytest.approx(row["time"], abs=1e-9)
    for column in ("car.vehicle.yawRate", "car.vehicle.lateralAcceleration", "steering.assist.torque"):
        component, name = column.split(".", 1)
        assert float(last[columns[f"{component}::{name}[REAL]"]]) == pytest.approx(row[column], abs=1e-6), column
    assert row["car.vehicle.yawRate"] > 0.1
    assert (row["steering.assist.torque"] != 0.0) == (preset != "manual")   # the preset's assist is applied
