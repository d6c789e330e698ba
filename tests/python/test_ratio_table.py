"""Steer-by-wire law 3's map (sbw.ratioTable, a String parameter) through fmpy, in both
standards: the map the .fmu ships (ratio/variable-rack.csv), named relative to its resources
folder, commands the road wheels as the CSV says (bilinear, odd in the angle); FMI 3.0 gives
the same run to the bit; a relative name that is not in the resources is refused when
initialisation ends, naming the file.
"""

import pathlib

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

from test_boost_table import Slave2

TABLE = "sbw.ratioTable"
SHIPPED = "ratio/variable-rack.csv"


@pytest.fixture(scope="module")
def unpacked(fmu_path, tmp_path_factory):
    folder = tmp_path_factory.mktemp("ratio") / "an fmu 100% #2"
    extract(fmu_path, str(folder))
    return str(folder)


@pytest.fixture(scope="module")
def unpacked3(fmu3_path, tmp_path_factory):
    folder = tmp_path_factory.mktemp("ratio3") / "fmi3 unpacked"
    extract(fmu3_path, str(folder))
    return str(folder)


def shipped_map(unzipped):
    """The shipped map's speeds, angles and cells, read here from the unpacked resources."""
    lines = (pathlib.Path(unzipped) / "resources" / SHIPPED).read_text().splitlines()
    rows = [line.split(",") for line in lines if line.strip() and not line.lstrip().startswith("#")]
    speeds = np.array([float(x) for x in rows[0][1:]])
    angles = np.array([float(r[0]) for r in rows[1:]])
    cells = np.array([[float(x) for x in r[1:]] for r in rows[1:]])
    return speeds, angles, cells


def bilinear(speeds, angles, cells, theta, v):
    """The command the map gives: bilinear, odd in the angle, held at its ends."""
    a, s = np.clip(abs(theta), angles[0], angles[-1]), np.clip(abs(v), speeds[0], speeds[-1])
    along_speed = np.array([np.interp(s, speeds, row) for row in cells])
    return np.sign(theta) * np.interp(a, angles, along_speed)


ANGLES = [0.0, 0.3, -0.7, 1.2, 2.5, -3.5, 5.0, 9.0, 12.0]


def run2(unzipped, speed):
    md = read_model_description(unzipped)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="SteeringSystem", instanceName="ratio")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setInteger([vr["steering.architecture"], vr["sbw.ratioLaw"]], [1, 3])
    fmu.setString([vr[TABLE]], [SHIPPED])
    fmu.setReal([vr["vehicle.speed"]], [speed])
    fmu.exitInitializationMode()
    assert fmu.getString([vr[TABLE]]) == [SHIPPED.encode()]
    commands, t = [], 0.0
    for theta in ANGLES:
        fmu.setReal([vr["driver.steeringWheelAngle"]], [theta])
        fmu.doStep(t, 1e-3)
        t += 1e-3
        commands.append(fmu.getReal([vr["sbw.roadWheelAngleCommand"], vr["wheel.angleMean"]]))
    fmu.terminate()
    fmu.freeInstance()
    return np.array(commands)


def run3(unzipped, speed):
    md = read_model_description(unzipped)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU3Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="SteeringSystem", instanceName="ratio3")
    fmu.instantiate()
    fmu.enterInitializationMode(startTime=0.0)
    fmu.setInt32([vr["steering.architecture"], vr["sbw.ratioLaw"]], [1, 3])
    fmu.setString([vr[TABLE]], [SHIPPED])
    fmu.setFloat64([vr["vehicle.speed"]], [speed])
    fmu.exitInitializationMode()
    commands, t = [], 0.0
    for theta in ANGLES:
        fmu.setFloat64([vr["driver.steeringWheelAngle"]], [theta])
        fmu.doStep(t, 1e-3)
        t += 1e-3
        commands.append(fmu.getFloat64([vr["sbw.roadWheelAngleCommand"], vr["wheel.angleMean"]]))
    fmu.terminate()
    fmu.freeInstance()
    return np.array(commands)


@pytest.mark.parametrize("speed", [0.0, 5.0, 10.0, 25.0, 33.0, 50.0])
def test_the_shipped_map_commands_the_wheels_as_its_csv_says(unpacked, speed):
    speeds, angles, cells = shipped_map(unpacked)
    got = run2(unpacked, speed)
    want = [bilinear(speeds, angles, cells, theta, speed) for theta in ANGLES]
    np.testing.assert_allclose(got[:, 0], want, rtol=0, atol=1e-12)


def test_the_shipped_map_is_quicker_off_centre_at_low_speed(unpacked):
    speeds, angles, cells = shipped_map(unpacked)
    assert np.all(np.diff(cells, axis=0) > 0), "rising strictly with the angle at every speed"
    on_centre, off_centre = angles[1] / cells[1, 0], (angles[-1] - angles[-2]) / (cells[-1, 0] - cells[-2, 0])
    assert on_centre > 11.5 and off_centre < 8.5, (on_centre, off_centre)
    assert np.allclose(angles[1:] / cells[1:, -1], 15.0, atol=1e-3), "the manual ratio at motorway speed"


def test_fmi3_gives_the_same_run(unpacked, unpacked3):
    for speed in (3.0, 20.0):
        np.testing.assert_array_equal(run2(unpacked, speed), run3(unpacked3, speed))


def test_a_relative_name_not_in_the_resources_is_refused_naming_the_file(unpacked):
    s = Slave2(unpacked, name="missing ratio map")
    s.start(reals=[("steering.architecture", 1), ("sbw.ratioLaw", 3)], strings=[(TABLE, "ratio/none.csv")])
    missing = pathlib.Path(unpacked) / "resources" / "ratio" / "none.csv"
    s.refused(s.fmu.exitInitializationMode, f'sbw.ratioTable = "ratio/none.csv" is refused: the file {missing} cannot be read')
    s.close()
