"""SingleTrackCar.fmu, the second FMU of the build, through fmpy: the harness's car as an FMI
2.0 Co-Simulation unit, checked against the harness's own Vehicle (its exact first-order-hold
discretisation), the textbook steady state, and the steering FMU beside it."""

import math
import shutil
import zipfile
from ctypes import POINTER, c_double, c_int, c_size_t, c_void_p

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Model
from fmpy.validation import validate_fmu

from car_slave import (DISCARD, ERROR, IDENTIFIER, INPUTS, LOW_SPEED_OUTPUTS, LOW_SPEED_PARAMETERS, OUTPUTS, PARAMETERS,
                       SPEED, Car, car, harness_parameters, logging_callbacks, restore_fmpy_logger, rust,
                       unzipped)  # noqa: F401 (car and unzipped are fixtures)
from steering_harness.engines import ENGINES, simulate_ssp
from steering_harness.fmu import SteeringInstance, SteeringModel
from steering_harness.master import CoSimulation
from steering_harness.vehicle import LOW_SPEED_CAR, Vehicle


def wheel_angles(steps, h):
    """A swept sine with the wheels apart (Ackermann-like), rad: the harness car's input."""
    t = np.arange(steps + 1) * h
    mean = np.radians(2.0) * np.sin(2 * np.pi * (0.3 * t + 0.4 * t * t))
    return mean * 1.08, mean * 0.93


# -- the archive and its model description -------------------------------------------------

def test_fmpy_validation_reports_zero_problems(car_fmu_path):
    assert validate_fmu(car_fmu_path) == []


def test_variables_units_and_defaults_are_the_harness_cars(car_model_description):
    md = car_model_description
    declared = {v.name: v for v in md.modelVariables}
    assert set(declared) == set(INPUTS + OUTPUTS + LOW_SPEED_OUTPUTS + tuple(PARAMETERS) + tuple(LOW_SPEED_PARAMETERS)
                                + ("vehicle.forwardSpeed",))
    assert md.coSimulation.modelIdentifier == IDENTIFIER and md.modelExchange is None
    assert md.coSimulation.canInterpolateInputs and md.coSimulation.maxOutputDerivativeOrder == 0
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    assert not md.coSimulation.providesDirectionalDerivative
    for v in declared.values():
        assert v.description and v.unit, v.name
        if v.unit == "rad":
            assert v.displayUnit == "deg", v.name
    assert {v.name for v in declared.values() if v.causality == "input"} == set(INPUTS)
    assert {v.name for v in declared.values() if v.causality == "output"} == set(OUTPUTS + LOW_SPEED_OUTPUTS)
    assert declared["vehicle.frontCorneringStiffness"].unit == "N/rad"
    assert declared["vehicle.lateralAcceleration"].unit == "m/s2"
    assert "km/h" in [u.name for u in next(u for u in md.unitDefinitions if u.name == "m/s").displayUnits]
    harness = Vehicle()
    for name, field in {**PARAMETERS, **LOW_SPEED_PARAMETERS}.items():
        assert float(declared[name].start) == getattr(harness, field), name
    assert not harness.has_low_speed_moments  # the study's car: off by default, in both
    for name in LOW_SPEED_PARAMETERS:
        assert declared[name].variability == "fixed", name
    assert declared["vehicle.kingpinInclination"].displayUnit == "deg"
    assert declared["vehicle.boreStiffness"].unit == "N.m/rad" and declared["vehicle.boreFriction"].unit == "1"
    assert float(declared["vehicle.forwardSpeed"].start) == SPEED
    # Direct feedthrough from the wheel angles, and none into the states.
    index = {v.name: i + 1 for i, v in enumerate(md.modelVariables)}
    depends = {u.variable.name: sorted(index[d.name] for d in u.dependencies) for u in md.outputs}
    for side in ("Left", "Right"):
        for name in ("kingpin.moment", "kingpin.weightMoment", "kingpin.boreMoment", "tyre.boreDeflection"):
            assert depends[name + side] == [index["wheel.angle" + side]], name + side
    assert depends["vehicle.lateralAcceleration"] == [index["wheel.angleLeft"], index["wheel.angleRight"]]
    for name in ("vehicle.yawRate", "vehicle.lateralVelocity", "vehicle.sideslipAngle", "vehicle.speed"):
        assert depends[name] == [], name


def test_the_archive_carries_the_steerings_library_under_the_cars_name(car_fmu_path, fmu_path, model_description,
                                                                       car_model_description):
    with zipfile.ZipFile(car_fmu_path) as car_zip, zipfile.ZipFile(fmu_path) as steering_zip:
        names = set(car_zip.namelist())
        assert {"modelDescription.xml", "documentation/index.html", "binaries/linux64/SingleTrackCar.so",
                "binaries/win64/SingleTrackCar.dll"} <= names
        assert car_zip.read("binaries/linux64/SingleTrackCar.so") == steering_zip.read("binaries/linux64/SteeringSystem.so")
        assert car_zip.read("binaries/win64/SingleTrackCar.dll") == steering_zip.read("binaries/win64/SteeringSystem.dll")
        page = car_zip.read("documentation/index.html").decode()
        assert car_model_description.guid in page and "K_us = (m / L) (b / C_f - a / C_r)" in page
    assert car_model_description.guid != model_description.guid


# -- physics against independent truths -------------------------------------------------------

def test_simulate_fmu_reaches_the_textbook_steady_state(car_fmu_path):
    left, right, speed = math.radians(1.2), math.radians(0.9), 20.0
    signal = np.array([(0.0, left, right), (10.0, left, right)],
                      dtype=[("time", np.float64), ("wheel.angleLeft", np.float64), ("wheel.angleRight", np.float64)])
    result = simulate_fmu(car_fmu_path, stop_time=10.0, step_size=1e-3, output_interval=0.1, input=signal,
                          start_values={"vehicle.forwardSpeed": speed}, output=list(OUTPUTS))
    v = Vehicle()
    understeer = v.mass / v.wheelbase * (v.cg_to_rear_axle / v.front_cornering_stiffness
                                         - v.cg_to_front_axle / v.rear_cornering_stiffness)
    textbook = 0.5 * (left + right) / (v.wheelbase / speed ** 2 + understeer)
    last = result[-1]
    assert last["vehicle.lateralAcceleration"] == pytest.approx(textbook, rel=1e-12)
    assert last["vehicle.yawRate"] == pytest.approx(textbook / speed, rel=1e-12)
    assert last["vehicle.speed"] == speed
    # The left wheel's moment is the larger: it is steered further.
    assert last["kingpin.momentLeft"] < last["kingpin.momentRight"] < 0.0


@pytest.mark.parametrize("derivatives", [True, False], ids=["first-order hold", "values only"])
def test_the_harness_cars_input_sequence_gives_the_harness_vehicles_results(car, derivatives):
    """Steps of 1 ms, then 2.5 ms at a tuned 20 m/s: the FMU against vehicle.py's discretise, step
    by step, to rounding (measured 4e-15 of each quantity's largest value)."""
    v = Vehicle()
    segments = [(SPEED, 1e-3, 1500), (20.0, 2.5e-3, 600)]
    t, x = 0.0, np.zeros(2)
    got, expected = [], []
    for speed, h, steps in segments:
        car.set({"vehicle.forwardSpeed": speed})
        d = v.discretise(speed, h)
        left, right = wheel_angles(steps, h)
        for k in range(steps):
            car.set({"wheel.angleLeft": left[k], "wheel.angleRight": right[k]})
            got.append(car.get("vehicle.lateralVelocity", "vehicle.yawRate", "vehicle.lateralAcceleration",
                               "kingpin.momentLeft", "kingpin.momentRight"))
            ay = v.lateral_acceleration(x[0], x[1], left[k], right[k], speed)
            moments = v.kingpin_moments(x[0], x[1], left[k], right[k], speed)
            expected.append((x[0], x[1], ay, *moments))
            mean, next_mean = 0.5 * (left[k] + right[k]), 0.5 * (left[k + 1] + right[k + 1])
            if derivatives:
                car.rates((left[k + 1] - left[k]) / h, (right[k + 1] - right[k]) / h)
                x = d.transition @ x + d.input_start * mean + d.input_end * next_mean
            else:
                x = d.transition @ x + (d.input_start + d.input_end) * mean
            car.slave.doStep(t, h)
            t += h
    got, expected = np.array(got), np.array(expected)
    scale = np.max(np.abs(expected), axis=0)
    assert np.all(scale > 0)
    worst = np.max(np.abs(got - expected) / scale)
    assert worst < 1e-13, f"largest difference {worst:.3g} of each column's largest value"


def test_mirrored_inputs_give_mirrored_outputs(unzipped, car_model_description, car_vr):
    cars = [Car(unzipped, car_model_description, car_vr, name=n) for n in ("a", "b")]
    try:
        left, right = wheel_angles(400, 1e-3)
        for k in range(400):
            cars[0].set({"wheel.angleLeft": left[k], "wheel.angleRight": right[k]})
            cars[1].set({"wheel.angleLeft": -right[k], "wheel.angleRight": -left[k]})
            a = dict(zip(OUTPUTS, cars[0].get(*OUTPUTS)))
            b = dict(zip(OUTPUTS, cars[1].get(*OUTPUTS)))
            assert b["kingpin.momentLeft"] == -a["kingpin.momentRight"] and b["kingpin.momentRight"] == -a["kingpin.momentLeft"]
            for name in ("vehicle.lateralAcceleration", "vehicle.yawRate", "vehicle.sideslipAngle", "vehicle.lateralVelocity"):
                assert b[name] == -a[name], name
            for c in cars:
                c.slave.doStep(k * 1e-3, 1e-3)
        assert abs(a["vehicle.yawRate"]) > 1e-3
    finally:
        for c in cars:
            c.free()


# -- refusals -------------------------------------------------------------------------------

REFUSED = [("vehicle.mass", 0.0), ("vehicle.mass", -1.0), ("vehicle.yawInertia", 0.0),
           ("vehicle.frontAxleDistance", -0.1), ("vehicle.rearAxleDistance", 0.0),
           ("vehicle.frontCorneringStiffness", 0.0), ("vehicle.rearCorneringStiffness", -5.0),
           ("vehicle.forwardSpeed", -1e-3), ("vehicle.forwardSpeed", -10.0), ("vehicle.forwardSpeed", math.nan),
           ("wheel.angleLeft", math.nan), ("wheel.angleRight", math.inf), ("vehicle.pneumaticTrail", math.nan),
           ("vehicle.casterTrail", -math.inf), ("vehicle.mass", math.inf),
           ("vehicle.kingpinInclination", math.pi / 4), ("vehicle.kingpinInclination", -0.8), ("vehicle.casterAngle", 1.0),
           ("vehicle.scrubRadius", math.nan), ("vehicle.wheelRadius", 0.0), ("vehicle.boreFriction", -0.1),
           ("vehicle.contactPatchRadius", -0.085), ("vehicle.boreStiffness", 0.0), ("vehicle.boreRelaxationLength", 0.0)]


def _refused(car, name, value):
    before = car.everything()
    with pytest.raises(FMICallException) as error:
        car.slave.setReal([car.vr[name]], [value])
    assert error.value.status == DISCARD
    assert f"{name} = {rust(value)} is refused" in car.last_message()
    assert "nothing was changed" in car.last_message()
    after = car.everything()
    assert {n: x.hex() for n, x in after.items()} == {n: x.hex() for n, x in before.items()}


@pytest.mark.parametrize("name,value", REFUSED, ids=[f"{n}={v}" for n, v in REFUSED])
def test_a_refused_value_is_a_discard_that_names_it_and_changes_nothing(unzipped, car_model_description, car_vr, name, value):
    car = Car(unzipped, car_model_description, car_vr, initialise=False)
    try:
        car.slave.setupExperiment(startTime=0.0)
        car.slave.enterInitializationMode()
        car.set({"wheel.angleLeft": 0.02, "wheel.angleRight": 0.015})
        _refused(car, name, value)
        car.slave.exitInitializationMode()
        steps = 0
        if name.startswith("wheel.") or name in ("vehicle.forwardSpeed", "vehicle.pneumaticTrail", "vehicle.casterTrail"):
            for steps in range(1, 51):
                car.slave.doStep((steps - 1) * 1e-3, 1e-3)
            _refused(car, name, value)  # in Step Mode too: inputs and tunable parameters
        car.slave.doStep(steps * 1e-3, 1e-3)  # and the instance goes on
    finally:
        car.free()


def test_any_finite_trail_is_allowed(car):
    car.set({"vehicle.pneumaticTrail": -0.03, "vehicle.casterTrail": 0.0, "wheel.angleLeft": 0.02, "wheel.angleRight": 0.02})
    left, = car.get("kingpin.momentLeft")
    assert left == pytest.approx(0.5 * 100e3 * 0.02 * 0.03, rel=1e-14)  # a negative trail turns the moment over


def test_a_refused_batch_changes_none_of_its_values(car):
    before = car.everything()
    with pytest.raises(FMICallException) as error:
        car.slave.setReal([car.vr["wheel.angleLeft"], car.vr["vehicle.forwardSpeed"]], [0.05, -1.0])
    assert error.value.status == DISCARD
    assert car.everything() == before


def test_refused_input_derivatives_change_nothing(car):
    car.set({"wheel.angleLeft": 0.03, "wheel.angleRight": 0.03})
    state = car.slave.getFMUstate()
    car.rates(0.4, 0.4)
    car.slave.doStep(0.0, 1e-3)
    expected = car.get(*OUTPUTS)
    car.slave.setFMUstate(state)
    car.rates(0.4, 0.4)
    for orders, values, text in [([2], [1.0], "order 2"), ([1], [math.nan], "= NaN is refused"), ([0], [1.0], "order 0")]:
        with pytest.raises(FMICallException) as error:
            car.slave.setRealInputDerivatives([car.vr["wheel.angleLeft"]], orders, values)
        assert error.value.status == DISCARD and text in car.last_message(), car.last_message()
    car.slave.doStep(0.0, 1e-3)
    assert car.get(*OUTPUTS) == expected
    car.slave.freeFMUstate(state)


@pytest.mark.parametrize("call,text", [
    (lambda car: car.slave.doStep(0.0, 1e9), "communicationStepSize = 1000000000 is refused"),
    (lambda car: car.slave.doStep(0.5, 1e-3), "currentCommunicationPoint = 0.5"),
    (lambda car: car.set({"vehicle.mass": 2000.0}), "vehicle.mass is a fixed parameter"),
    (lambda car: car.set({"vehicle.yawRate": 1.0}), "vehicle.yawRate is an output"),
    (lambda car: car.slave.setReal([999], [1.0]), "unknown value reference 999"),
    (lambda car: car.slave.getReal([32]), "unknown value reference 32"),
    (lambda car: car.slave.setInteger([0], [1]), "SingleTrackCar has no Integer variables"),
    (lambda car: car.slave.enterInitializationMode(), "not allowed in state StepComplete"),
], ids=["absurd step", "wrong time", "fixed parameter", "output", "unknown set", "unknown get", "Integer", "wrong state"])
def test_a_wrong_call_is_an_error_and_the_standards_error_state(car, call, text):
    with pytest.raises(FMICallException) as error:
        call(car)
    assert error.value.status == ERROR
    assert text in car.last_message(), car.last_message()
    with pytest.raises(FMICallException):
        car.slave.doStep(0.0, 1e-3)
    assert "not allowed in state Error" in car.last_message()
    car.slave.reset()
    car.slave.setupExperiment(startTime=0.0)
    car.slave.enterInitializationMode()
    car.slave.exitInitializationMode()
    car.slave.doStep(0.0, 1e-3)


def test_model_exchange_is_refused(unzipped, car_model_description):
    messages = []

    def logger(component, instance, status, category, message):
        messages.append(message.decode())

    callbacks = logging_callbacks(logger)
    model = FMU2Model(guid=car_model_description.guid, unzipDirectory=unzipped, modelIdentifier=IDENTIFIER)
    try:
        with pytest.raises(Exception, match="Failed to instantiate"):
            model.instantiate(callbacks=callbacks)
    finally:
        model.freeLibrary()
        restore_fmpy_logger()
    assert any("SingleTrackCar is a Co-Simulation FMU only" in m for m in messages), messages


def test_a_model_exchange_function_on_a_car_instance_is_an_error(car):
    get_derivatives = car.slave.dll.fmi2GetDerivatives
    get_derivatives.argtypes, get_derivatives.restype = [c_void_p, POINTER(c_double), c_size_t], c_int
    derivatives = (c_double * 2)()
    assert get_derivatives(car.slave.component, derivatives, 2) == ERROR
    assert "Co-Simulation FMU only" in car.last_message(), car.last_message()


# -- saved states -----------------------------------------------------------------------------

def _drive(car, start, steps, h=1e-3, scale=1.0):
    left, right = wheel_angles(start + steps, h)
    left, right = scale * left, scale * right
    rows = []
    for k in range(start, start + steps):
        car.set({"wheel.angleLeft": left[k], "wheel.angleRight": right[k]})
        car.rates((left[k + 1] - left[k]) / h, (right[k + 1] - right[k]) / h)
        car.slave.doStep(k * h, h)
        rows.append([x.hex() for x in car.get(*OUTPUTS, *LOW_SPEED_OUTPUTS)])
    return rows


@pytest.mark.parametrize("low_speed", [False, True], ids=["study's car", "low-speed moments at 2 m/s"])
def test_a_saved_state_continues_bit_for_bit_and_across_instances(unzipped, car_model_description, car_vr, low_speed):
    """With the low-speed moments on, the wheels swing 10 times as far (the patches slip) and the
    bore deflections are part of the state."""
    start_values = harness_parameters(LOW_SPEED_CAR, 2.0) if low_speed else None
    scale = 10.0 if low_speed else 1.0
    car = Car(unzipped, car_model_description, car_vr, start_values=start_values)
    other = Car(unzipped, car_model_description, car_vr, name="other", initialise=False)
    try:
        _drive(car, 0, 300, scale=scale)
        car.rates(0.2, -0.1)  # pending derivatives are part of the state
        if low_speed:
            deflections = car.get("tyre.boreDeflectionLeft", "tyre.boreDeflectionRight")
            assert min(map(abs, deflections)) > 0.01, deflections
        state = car.slave.getFMUstate()
        blob = car.slave.serializeFMUstate(state)
        expected = _drive(car, 300, 200, scale=scale)
        car.slave.setFMUstate(state)
        assert _drive(car, 300, 200, scale=scale) == expected
        car.slave.freeFMUstate(state)

        restored = other.slave.deSerializeFMUstate(blob)
        other.slave.setFMUstate(restored)
        other.slave.freeFMUstate(restored)
        copy = other.slave.getFMUstate()
        assert bytes(other.slave.serializeFMUstate(copy)) == bytes(blob)
        other.slave.freeFMUstate(copy)
        assert _drive(other, 300, 200, scale=scale) == expected
        corrupted = bytearray(blob)
        corrupted[len(corrupted) // 2] ^= 1
        with pytest.raises(FMICallException) as error:
            other.slave.deSerializeFMUstate(bytes(corrupted))
        assert error.value.status == ERROR and "checksum" in other.last_message()
    finally:
        other.free()
        car.free()


# -- beside the steering FMU --------------------------------------------------------------------

class SineDriver:
    """Steering-wheel angle ``amplitude`` (deg, 40 by default) at 0.5 Hz, with its rate."""

    def __init__(self, amplitude=40.0):
        self.amplitude = math.radians(amplitude)

    def command(self, step, time, yaw_rate, lateral_acceleration):
        w = 2 * math.pi * 0.5
        return self.amplitude * math.sin(w * time), self.amplitude * w * math.cos(w * time)


LOOPS = [(Vehicle(), SPEED, 40.0), (LOW_SPEED_CAR, 0.0, 400.0), (LOW_SPEED_CAR, 20.0 / 3.6, 200.0)]
"""The study's car at 100 km/h; the low-speed car parking (the steering wheel to 400 deg) and at
20 km/h."""


@pytest.mark.parametrize("vehicle,speed,amplitude", LOOPS, ids=["study's car", "parking", "low-speed car at 20 km/h"])
def test_the_steering_and_the_car_in_one_process_close_the_harness_loop(fmu_path, unzipped, car_model_description, car_vr,
                                                                        vehicle, speed, amplitude):
    """The study's loop with both FMUs, as any master would run it (the car a step behind the
    steering, the wheels' rates over the step as its input derivatives), against the harness's
    own loop with the Python car: the same to rounding (measured 2e-15; with the low-speed
    moments, their parts and the patches' deflections included, 0 parking and 1.5e-14 at
    20 km/h, where the patches see the wheels' turn as the rate times the step)."""
    h, steps = 1e-3, 3000
    with CoSimulation(fmu_path, speed=speed, duration=steps * h, vehicle=vehicle) as sim:
        sim.advance(steps, SineDriver(amplitude))
        reference = sim.history()

    model = SteeringModel.of(fmu_path)
    steering = SteeringInstance(model, steering_parameters={"driver.angleInterpolation": 0}, vehicle_speed=speed)
    car = Car(unzipped, car_model_description, car_vr, start_values=harness_parameters(vehicle, speed))
    try:
        vr, s = model.value_references, steering.slave
        driver = SineDriver(amplitude)
        left, right = s.getReal([vr["wheel.angleLeft"], vr["wheel.angleRight"]])
        names = ("vehicle.yawRate", "vehicle.lateralAcceleration", "kingpin.momentLeft", "kingpin.momentRight")
        rows = []
        for k in range(steps):
            t = k * h
            car.set({"wheel.angleLeft": left, "wheel.angleRight": right})
            r, ay, moment_left, moment_right, *low_speed = car.get(*names, *LOW_SPEED_OUTPUTS)
            car_speed, = car.get("vehicle.speed")
            rows.append((r, ay, moment_left, moment_right, left, *low_speed))
            angle, rate = driver.command(k, t, r, ay)
            s.setReal([vr["driver.steeringWheelAngle"], vr["kingpin.momentLeft"], vr["kingpin.momentRight"],
                       vr["vehicle.speed"]], [angle, moment_left, moment_right, car_speed])
            s.setRealInputDerivatives([vr["driver.steeringWheelAngle"]], [1], [rate])
            s.doStep(t, h)
            new_left, new_right = s.getReal([vr["wheel.angleLeft"], vr["wheel.angleRight"]])
            car.rates((new_left - left) / h, (new_right - right) / h)
            car.slave.doStep(t, h)
            left, right = new_left, new_right
        rows = np.array(rows)
        for i, name in enumerate(names + ("wheel.angleLeft",) + LOW_SPEED_OUTPUTS):
            scale = np.max(np.abs(reference[name]))
            if scale == 0.0:  # the car at standstill; the study's car's low-speed columns
                assert np.all(rows[:, i] == 0.0), name
                continue
            worst = np.max(np.abs(rows[:, i] - reference[name])) / scale
            assert worst < 1e-12, f"{name}: {worst:.3g} of its largest value {scale:.3g}"
        if speed > 0.0:
            assert np.max(np.abs(reference["vehicle.yawRate"])) > 0.1  # a real manoeuvre
        if vehicle.has_low_speed_moments:  # the patches slip, and the weight's moment is felt
            patch = vehicle.bore_patch()
            largest = np.max(np.abs(reference["tyre.boreDeflectionLeft"]))
            assert largest > (0.9 if speed == 0.0 else 0.05) * patch.steady, largest
            assert np.ptp(reference["kingpin.weightMomentLeft"]) > 5.0  # N.m, beyond its toe-in moment on centre

        # Each instance refuses the other model's saved state. (fmpy's logger proxy is one per
        # process: every message reaches the callbacks registered last, the car's.)
        car_state, steering_state = car.slave.getFMUstate(), s.getFMUstate()
        for slave, state, model in [(s, car_state, "SteeringSystem"), (car.slave, steering_state, "SingleTrackCar")]:
            with pytest.raises(FMICallException) as error:
                slave.setFMUstate(state)
            assert error.value.status == ERROR
            assert f"not a state of a {model} instance" in car.last_message() + steering.last_messages()
        car.slave.freeFMUstate(car_state)
    finally:
        car.free()
        steering.close()


# -- in the co-simulation engines -------------------------------------------------------------

LOOP_SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations" name="SteeringCar" version="1.0">
  <ssd:System name="SteeringCar">
    <ssd:Elements>
      <ssd:Component name="steering" source="resources/SteeringSystem.fmu">
        <ssd:Connectors>
          <ssd:Connector name="wheel.angleLeft" kind="output"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="wheel.angleRight" kind="output"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="kingpin.momentLeft" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="kingpin.momentRight" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="vehicle.speed" kind="input"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="parameters">
                <ssv:Parameters>
                  <ssv:Parameter name="driver.mode"><ssv:Integer value="2"/></ssv:Parameter>
                  <ssv:Parameter name="driver.steeringWheelTorque"><ssv:Real value="3"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="car" source="resources/SingleTrackCar.fmu">
        <ssd:Connectors>
          <ssd:Connector name="wheel.angleLeft" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="wheel.angleRight" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="kingpin.momentLeft" kind="output"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="kingpin.momentRight" kind="output"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="vehicle.speed" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="steering" startConnector="wheel.angleLeft" endElement="car" endConnector="wheel.angleLeft"/>
      <ssd:Connection startElement="steering" startConnector="wheel.angleRight" endElement="car" endConnector="wheel.angleRight"/>
      <ssd:Connection startElement="car" startConnector="kingpin.momentLeft" endElement="steering" endConnector="kingpin.momentLeft"/>
      <ssd:Connection startElement="car" startConnector="kingpin.momentRight" endElement="steering" endConnector="kingpin.momentRight"/>
      <ssd:Connection startElement="car" startConnector="vehicle.speed" endElement="steering" endConnector="vehicle.speed"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1">
    <ssd:Annotations>
      <ssc:Annotation type="com.opensimulationplatform">
        <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="0.001"/></osp:Algorithm>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"""
"""The study's loop, connected by the variables' names: the steering turned by 3 N.m in torque
mode, its wheel angles into the car, the car's kingpin moments and speed back."""

LOOP_OUTPUT = {"steering": ["wheel.angleLeft", "steeringWheel.angle"], "car": ["vehicle.yawRate", "kingpin.momentLeft"]}


def _values_only_loop(fmu_path, car_fmu_path, times, engine, car_outputs, car_start_values=None):
    """The SSP's system by hand with fmpy, values only, the way each engine runs it (measured:
    anything else differs in the last bits). At each communication point each FMU's inputs
    take the other's outputs there, then both step. Ecos steps by its fixed step from its
    clock and records after it has passed the new values on, so the car's direct feedthrough
    (its kingpin moments) already shows the new wheel angles; libcosim steps between its whole
    nanoseconds, turned into seconds, and records before. The car records ``car_outputs`` and
    starts from ``car_start_values``."""
    steering = SteeringInstance(SteeringModel.of(fmu_path), mode=2, steering_wheel_torque=3.0)
    md = read_model_description(car_fmu_path)
    unzipped = extract(car_fmu_path)
    car = Car(unzipped, md, {v.name: v.valueReference for v in md.modelVariables}, start_values=car_start_values)
    try:
        svr, s = steering.model.value_references, steering.slave
        rows = []
        for k in range(len(times)):
            wheels = s.getReal([svr["wheel.angleLeft"], svr["wheel.angleRight"]])
            angle, = s.getReal([svr["steeringWheel.angle"]])
            moments_speed = car.get("kingpin.momentLeft", "kingpin.momentRight", "vehicle.speed")
            if engine == "ecos":
                car.set({"wheel.angleLeft": wheels[0], "wheel.angleRight": wheels[1]})
            rows.append([wheels[0], angle, *car.get(*car_outputs)])
            if k == len(times) - 1:
                break
            car.set({"wheel.angleLeft": wheels[0], "wheel.angleRight": wheels[1]})
            s.setReal([svr["kingpin.momentLeft"], svr["kingpin.momentRight"], svr["vehicle.speed"]], moments_speed)
            step = 1e-3 if engine == "ecos" else times[k + 1] - times[k]
            s.doStep(times[k], step)
            car.slave.doStep(times[k], step)
        return np.array(rows)
    finally:
        car.free()
        steering.close()
        shutil.rmtree(unzipped, ignore_errors=True)


PARKING = harness_parameters(LOW_SPEED_CAR, 0.0)
"""The low-speed car at standstill: in an SSP, a parking manoeuvre's car."""


@pytest.mark.parametrize("parking", [False, True], ids=["at speed", "parking"])
@pytest.mark.parametrize("engine", ENGINES)
def test_the_loop_of_both_fmus_runs_in_every_engine(fmu_path, car_fmu_path, tmp_path, engine, parking):
    """Ecos and libcosim run the steering and the car connected by name as the hand loop does,
    bit for bit: the study's car at 100 km/h, and the low-speed car at standstill, where the
    3 N.m at the steering wheel twist the tyres' patches (a values-only host moves the wheels
    at each communication point, and the patches follow)."""
    ssp = tmp_path / "SteeringCar.ssp"
    with zipfile.ZipFile(ssp, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("SystemStructure.ssd", LOOP_SSD)
        archive.write(fmu_path, "resources/SteeringSystem.fmu")
        archive.write(car_fmu_path, "resources/SingleTrackCar.fmu")
    output = LOOP_OUTPUT if not parking else {**LOOP_OUTPUT, "car": LOOP_OUTPUT["car"] + ["tyre.boreDeflectionLeft"]}
    start_values = {"car": PARKING} if parking else None
    run = simulate_ssp(str(ssp), engine=engine, output=output, start_values=start_values)
    assert len(run) == 1001
    if parking:
        assert np.all(run["car.vehicle.yawRate"] == 0.0), "a car at standstill does not turn"
        assert run["steering.wheel.angleLeft"][-1] > 1e-3 and run["car.tyre.boreDeflectionLeft"][-1] > 1e-3
    else:
        assert run["car.vehicle.yawRate"][-1] > 0.02, "the car must turn left"
    reference = _values_only_loop(fmu_path, car_fmu_path, run["time"], engine, output["car"],
                                  car_start_values=PARKING if parking else None)
    for j, column in enumerate(f"{c}.{n}" for c, names in output.items() for n in names):
        assert np.array_equal(run[column], reference[:, j]), column
