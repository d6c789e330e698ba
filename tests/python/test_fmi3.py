"""SteeringSystem-fmi3.fmu through fmpy: valid, and the same results as the FMI 2.0 .fmu.

Both archives carry the same binary, which exports both standards' functions over one
simulation, so for the same input table the two must agree bit for bit, in Co-Simulation
(fmpy's fixed-step master) and in Model Exchange (fmpy's CVode).
"""

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from featured import clutch_time, with_clutch

OUTPUTS = ["wheel.angleLeft", "wheel.angleRight", "steeringWheel.torque", "rack.force", "pinion.torque"]


def test_fmpy_finds_no_problem_in_the_fmi3_fmu(fmu3_path):
    assert validate_fmu(fmu3_path) == []


def test_both_model_descriptions_name_the_same_variables_with_the_same_value_references(fmu_path, fmu3_path):
    two = {v.name: v.valueReference for v in read_model_description(fmu_path).modelVariables}
    three = {v.name: v.valueReference for v in read_model_description(fmu3_path).modelVariables}
    assert three.pop("time") == 1000
    assert two == three


@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_fmi3_gives_what_fmi2_gives_for_the_same_input_table(fmu_path, fmu3_path, fmi_type, variant):
    # A steering-wheel angle ramped out and back with a kingpin moment on the left wheel,
    # with the defaults, with every feature on (its boost map set by fmi2SetString and
    # fmi3SetString) and in steer-by-wire (the clutch closed mid-run by the table too).
    label, start_values = variant
    signal = with_clutch(label, np.array(
        [(0.0, 0.0, 0.0), (1.0, 0.5, 10.0), (2.0, -0.3, -20.0), (3.0, 0.0, 0.0)],
        dtype=[("time", np.float64), ("driver.steeringWheelAngle", np.float64), ("kingpin.momentLeft", np.float64)],
    ))
    runs = [
        simulate_fmu(path, fmi_type=fmi_type, start_values=start_values, input=signal, stop_time=3.0,
                     output_interval=1e-3, output=OUTPUTS)
        for path in (fmu_path, fmu3_path)
    ]
    two, three = runs
    # Model Exchange records the clutch's event twice (before and after it).
    events = int(fmi_type == "ModelExchange" and clutch_time(label) is not None)
    assert len(two) == len(three) == 3001 + events
    assert max(abs(two["wheel.angleLeft"])) > 0.03, "the wheels must move"
    for name in ["time", *OUTPUTS]:
        assert np.array_equal(two[name], three[name]), f"{label}: {name}"


def _fmi3_instance(path, kind):
    """An FMI 3.0 instance of `kind` (FMU3Slave or FMU3Model) of the archive at `path`."""
    from fmpy import extract
    from fmpy.fmi3 import FMU3Model, FMU3Slave

    md = read_model_description(path)
    cls = {"CoSimulation": FMU3Slave, "ModelExchange": FMU3Model}[kind]
    fmu = cls(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier)
    fmu.instantiate(logMessage=lambda *args: None)
    return fmu


def test_fmi3_time_reads_as_the_instance_time_wherever_a_get_is_allowed(fmu3_path):
    """FMI 3.0 lets the independent variable be inquired with fmi3GetFloat64 (OMSimulator does)."""
    time = 1000
    cs = _fmi3_instance(fmu3_path, "CoSimulation")
    cs.enterInitializationMode(startTime=0.25)
    assert cs.getFloat64([time]) == [0.25]
    cs.exitInitializationMode()
    for k in range(3):
        assert cs.getFloat64([time]) == [0.25 + k * 0.01]
        cs.doStep(currentCommunicationPoint=0.25 + k * 0.01, communicationStepSize=0.01)
    # Read with other variables in one call, and after termination.
    wheel = {v.name: v.valueReference for v in read_model_description(fmu3_path).modelVariables}["wheel.angleLeft"]
    assert cs.getFloat64([wheel, time])[1] == 0.25 + 3 * 0.01
    cs.terminate()
    assert cs.getFloat64([time]) == [0.25 + 3 * 0.01]
    cs.freeInstance()

    me = _fmi3_instance(fmu3_path, "ModelExchange")
    me.enterInitializationMode(startTime=0.0)
    me.exitInitializationMode()
    me.enterContinuousTimeMode()
    me.setTime(0.125)
    assert me.getFloat64([time]) == [0.125]
    me.terminate()
    me.freeInstance()


def test_fmi3_time_cannot_be_set(fmu3_path):
    from fmpy.fmi1 import FMICallException

    cs = _fmi3_instance(fmu3_path, "CoSimulation")
    cs.enterInitializationMode(startTime=0.0)
    with pytest.raises(FMICallException):
        cs.setFloat64([1000], [5.0])
