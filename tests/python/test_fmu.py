"""The packaged FMU through fmpy, the way most users will first meet it."""

import math
import shutil

import numpy as np
import pytest
from fmpy import extract, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from featured import clutch_time

DESIGN_VARIABLES = {
    "driver.mode", "driver.steeringWheelAngle", "driver.steeringWheelTorque",
    "kingpin.momentLeft", "kingpin.momentRight",
    "wheel.angleLeft", "wheel.angleRight", "wheel.angleMean",
    "steeringWheel.angle", "steeringWheel.speed", "steeringWheel.torque",
    "cardan.intermediateAngle", "cardan.outputAngle", "pinion.angle", "pinion.torque",
    "rack.position", "rack.velocity", "rack.force",
    "ratio.shaft", "ratio.linkage", "ratio.overall",
    "cardan.bendAngle1", "cardan.bendAngle2", "cardan.phaseAngle", "cardan.planeAngle", "cardan.initialAngle",
    "steeringWheel.inertia", "steeringWheel.damping",
    "gear.pinionRadius", "gear.stiffness", "gear.damping",
    "rack.mass", "rack.damping", "rack.travelLimit", "wheel.kingpinInertia",
    "linkage.kingpinDistance", "linkage.rackLength", "linkage.rackOffset",
    "linkage.armLength", "linkage.tieRodLength", "linkage.baseAngle",
}


def test_fmpy_validation_reports_zero_problems(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_every_design_variable_is_declared_with_unit_and_description(model_description):
    declared = {v.name: v for v in model_description.modelVariables}
    missing = DESIGN_VARIABLES - declared.keys()
    assert not missing, f"variables of DESIGN.md section 3 missing: {sorted(missing)}"
    for v in declared.values():
        assert v.description, v.name
        if v.type == "Real":
            assert v.unit, f"{v.name} has no unit"
        if v.unit == "rad":
            assert v.displayUnit == "deg", v.name
    assert model_description.coSimulation.modelIdentifier == "SteeringSystem"
    experiment = model_description.defaultExperiment
    assert float(experiment.stopTime) == 10.0 and float(experiment.stepSize) == 1e-3


def test_simulate_default_experiment(fmu_path):
    result = simulate_fmu(fmu_path, output=["wheel.angleLeft", "wheel.angleRight", "ratio.overall"])
    assert math.isclose(result["time"][-1], 10.0)
    for name in ("wheel.angleLeft", "wheel.angleRight", "ratio.overall"):
        assert np.all(np.isfinite(result[name])), name
    # Straight ahead with no input: the on-centre overall ratio of DESIGN.md (about 14.9).
    assert abs(result["ratio.overall"][0] - 14.9) < 0.15


def test_simulate_with_an_angle_input_steers_left(fmu_path):
    t = np.linspace(0.0, 2.0, 201)
    signal = np.array(list(zip(t, np.radians(30.0) * np.minimum(t, 1.0))),
                      dtype=[("time", np.float64), ("driver.steeringWheelAngle", np.float64)])
    result = simulate_fmu(fmu_path, stop_time=2.0, step_size=1e-3, output_interval=1e-2, input=signal,
                          output=["wheel.angleLeft", "wheel.angleRight", "steeringWheel.angle"])
    assert math.isclose(result["steeringWheel.angle"][-1], np.radians(30.0), rel_tol=1e-6)
    left, right = result["wheel.angleLeft"][-1], result["wheel.angleRight"][-1]
    # 30 deg at the wheel over an overall ratio near 15 is about 2 deg at the road wheels.
    assert 0.0 < right < left < np.radians(3.0)


def _run(slave, vr, angle_of_time, steps, h=1e-3):
    wheels = []
    for k in range(steps):
        slave.setReal([vr["driver.steeringWheelAngle"]], [angle_of_time(k * h)])
        slave.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        wheels.append(slave.getReal([vr["wheel.angleLeft"], vr["wheel.angleRight"]]))
    return np.array(wheels)


def _slave(unzipped, model_description, name, start_values=None):
    """An initialised Co-Simulation instance, `start_values` (name: int, float or str) set
    in Initialization Mode."""
    slave = FMU2Slave(guid=model_description.guid, unzipDirectory=unzipped,
                      modelIdentifier="SteeringSystem", instanceName=name)
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    vr = {v.name: v.valueReference for v in model_description.modelVariables}
    setters = {int: slave.setInteger, float: slave.setReal, str: slave.setString}
    for variable, value in (start_values or {}).items():
        setters[type(value)]([vr[variable]], [value])
    slave.exitInitializationMode()
    return slave


def test_two_instances_in_one_process_do_not_influence_each_other(fmu_path, model_description, vr):
    unzipped = extract(fmu_path)
    try:
        def sine(t):
            return np.radians(40.0) * math.sin(2 * math.pi * 0.7 * t)

        def ramp(t):
            return -np.radians(90.0) * t

        alone_a = _slave(unzipped, model_description, "alone_a")
        expected_a = _run(alone_a, vr, sine, 500)
        alone_a.terminate()
        alone_a.freeInstance()
        alone_b = _slave(unzipped, model_description, "alone_b")
        expected_b = _run(alone_b, vr, ramp, 500)
        alone_b.terminate()
        alone_b.freeInstance()

        # A slave's freeInstance unloads the library, so keep the interleaved pair in a
        # fresh load each.
        a = _slave(unzipped, model_description, "a")
        b = FMU2Slave(guid=model_description.guid, unzipDirectory=unzipped,
                      modelIdentifier="SteeringSystem", instanceName="b")
        b.instantiate()
        b.setupExperiment(startTime=0.0)
        b.enterInitializationMode()
        b.exitInitializationMode()
        got_a, got_b = [], []
        h = 1e-3
        for k in range(500):
            a.setReal([vr["driver.steeringWheelAngle"]], [sine(k * h)])
            b.setReal([vr["driver.steeringWheelAngle"]], [ramp(k * h)])
            a.doStep(k * h, h)
            b.doStep(k * h, h)
            got_a.append(a.getReal([vr["wheel.angleLeft"], vr["wheel.angleRight"]]))
            got_b.append(b.getReal([vr["wheel.angleLeft"], vr["wheel.angleRight"]]))
        np.testing.assert_array_equal(np.array(got_a), expected_a)
        np.testing.assert_array_equal(np.array(got_b), expected_b)
        assert not np.array_equal(expected_a, expected_b)
        for slave in (a, b):
            slave.terminate()
            slave.freeInstance()
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)


def test_input_derivatives_are_used(fmu_path, model_description, vr):
    """With canInterpolateInputs the FMU follows the input's slope within each step: the
    steering wheel ends each step at angle + rate h, and reports the rate it was given."""
    unzipped = extract(fmu_path)
    try:
        slave = _slave(unzipped, model_description, "derivatives")
        angle, rate, h = 0.1, 2.0, 0.05
        slave.setReal([vr["driver.steeringWheelAngle"]], [angle])
        slave.setRealInputDerivatives([vr["driver.steeringWheelAngle"]], [1], [rate])
        assert slave.getReal([vr["steeringWheel.speed"]]) == [rate]
        slave.doStep(0.0, h)
        # Torque mode now shows the state the angle path left behind.
        slave.setInteger([vr["driver.mode"]], [2])
        speed, end_angle = slave.getReal([vr["steeringWheel.speed"], vr["steeringWheel.angle"]])
        assert speed == pytest.approx(rate, rel=1e-12)
        assert end_angle == pytest.approx(angle + rate * h, rel=1e-12)
        slave.terminate()
        slave.freeInstance()
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)


@pytest.mark.parametrize("bad", [float("nan"), float("inf")])
def test_non_finite_input_is_refused_without_crashing(fmu_path, model_description, vr, bad):
    unzipped = extract(fmu_path)
    try:
        slave = _slave(unzipped, model_description, "bad")
        with pytest.raises(Exception, match="fmi2SetReal"):
            slave.setReal([vr["driver.steeringWheelAngle"]], [bad])
        slave.reset()
        slave.freeInstance()
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)


_CONTINUE = r"""
import sys, json, shutil
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
fmu_path, blob_path, start, steps = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
md = read_model_description(fmu_path)
vr = {v.name: v.valueReference for v in md.modelVariables}
d = extract(fmu_path)
s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="SteeringSystem", instanceName="restored")
s.instantiate()
state = s.deSerializeFMUstate(open(blob_path, "rb").read())
s.setFMUstate(state)
s.freeFMUstate(state)
out = []
h = 1e-3
for k in range(start, start + steps):
    s.doStep(k * h, h)
    out.append(s.getReal([vr["wheel.angleLeft"], vr["rack.position"], vr["steeringWheel.angle"]]))
print(json.dumps([[x.hex() for x in row] for row in out]))
s.freeInstance()
shutil.rmtree(d, ignore_errors=True)
"""


def test_state_serialized_here_continues_bit_for_bit_in_a_fresh_process(fmu_path, model_description, vr, tmp_path, variant):
    """Steer, release, save the state after 300 ms; a new process restores it and must
    produce exactly the uninterrupted run's next 200 steps. With the defaults, with every
    feature on (the new process sets no parameter: the state brings them, the map too) and
    in steer-by-wire (the column cut, and clutched mid-run: the clutch travels too)."""
    import json
    import subprocess
    import sys

    label, start_values = variant
    closing = clutch_time(label)
    unzipped = extract(fmu_path)
    try:
        slave = _slave(unzipped, model_description, "original", start_values)
        h = 1e-3
        for k in range(300):
            if closing is not None and k == round(closing / h):
                slave.setInteger([vr["sbw.clutch"]], [1])
            slave.setReal([vr["driver.steeringWheelAngle"]], [math.radians(60.0) * math.sin(2 * math.pi * k * h)])
            slave.doStep(k * h, h)
        slave.setInteger([vr["driver.mode"]], [2])
        slave.setReal([vr["kingpin.momentLeft"], vr["kingpin.momentRight"]], [-8.0, -6.0])
        state = slave.getFMUstate()
        blob = slave.serializeFMUstate(state)
        slave.freeFMUstate(state)
        (tmp_path / "state.bin").write_bytes(bytes(blob))
        expected = []
        for k in range(300, 500):
            slave.doStep(k * h, h)
            expected.append(slave.getReal([vr["wheel.angleLeft"], vr["rack.position"], vr["steeringWheel.angle"]]))
        slave.freeInstance()
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)
    run = subprocess.run([sys.executable, "-c", _CONTINUE, fmu_path, str(tmp_path / "state.bin"), "300", "200"],
                         capture_output=True, text=True, check=True)
    restored = [[float.fromhex(x) for x in row] for row in json.loads(run.stdout)]
    assert restored == expected, label
