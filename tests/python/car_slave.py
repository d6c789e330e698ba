"""SingleTrackCar.fmu through fmpy for the car's tests (test_car_fmu.py, test_car_low_speed.py):
one instance with its log kept, the FMU's variable names by group, its message format, and the
fixtures that unzip the archive and make an instance."""

import math
import shutil
from ctypes import byref

import fmpy
import pytest
from fmpy import extract
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                       fmi2CallbackLoggerTYPE, printLogMessage)
from fmpy.logging import addLoggerProxy

IDENTIFIER = "SingleTrackCar"
DISCARD, ERROR = 2, 3
INPUTS = ("wheel.angleLeft", "wheel.angleRight")
OUTPUTS = ("kingpin.momentLeft", "kingpin.momentRight", "vehicle.speed", "vehicle.lateralAcceleration",
           "vehicle.yawRate", "vehicle.sideslipAngle", "vehicle.lateralVelocity")
"""The outputs the car had before its low-speed moments."""
LOW_SPEED_OUTPUTS = ("kingpin.weightMomentLeft", "kingpin.weightMomentRight", "kingpin.boreMomentLeft",
                     "kingpin.boreMomentRight", "tyre.boreDeflectionLeft", "tyre.boreDeflectionRight")
"""The low-speed moments' parts, by the names of the harness master's record columns."""
PARAMETERS = {  # name: the harness Vehicle's field (the FMU's defaults are the harness car's)
    "vehicle.mass": "mass", "vehicle.yawInertia": "yaw_inertia", "vehicle.frontAxleDistance": "cg_to_front_axle",
    "vehicle.rearAxleDistance": "cg_to_rear_axle", "vehicle.frontCorneringStiffness": "front_cornering_stiffness",
    "vehicle.rearCorneringStiffness": "rear_cornering_stiffness", "vehicle.pneumaticTrail": "pneumatic_trail",
    "vehicle.casterTrail": "caster_trail",
}
LOW_SPEED_PARAMETERS = {  # the same for the low-speed moments' parameters
    "vehicle.kingpinInclination": "kingpin_inclination", "vehicle.casterAngle": "caster_angle",
    "vehicle.scrubRadius": "scrub_radius", "vehicle.wheelRadius": "wheel_radius",
    "vehicle.boreFriction": "bore_friction", "vehicle.contactPatchRadius": "contact_patch_radius",
    "vehicle.boreStiffness": "bore_stiffness", "vehicle.boreRelaxationLength": "bore_relaxation_length",
}
SPEED = 100.0 / 3.6

# fmpy's logger proxy formats every FMU's messages for one Python logger per process, the one
# registered last. A test's logger is handed back to fmpy's own when its instance is freed,
# so that no later FMU (one on fmpy's default callbacks) logs into a callback that is gone.
_FMPY_LOGGER = fmi2CallbackLoggerTYPE(printLogMessage)


def logging_callbacks(logger):
    """Callbacks with `logger` behind fmpy's proxy (which now sends every message to it)."""
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
    addLoggerProxy(byref(callbacks))
    return callbacks


def restore_fmpy_logger():
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _FMPY_LOGGER
    addLoggerProxy(byref(callbacks))


class Car:
    """One car instance through fmpy's FMU2Slave, with the FMU's log messages kept."""

    def __init__(self, unzipped, md, vr, name="car", initialise=True, start_values=None):
        self.vr, self.messages = vr, []

        def logger(component, instance, status, category, message):
            self.messages.append((status, message.decode("utf-8", "replace")))

        self._callbacks = callbacks = logging_callbacks(logger)
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=IDENTIFIER, instanceName=name)
        self.slave.instantiate(callbacks=callbacks)
        if initialise:
            self.slave.setupExperiment(startTime=0.0)
            self.slave.enterInitializationMode()
            if start_values:
                self.set(start_values)
            self.slave.exitInitializationMode()

    def set(self, values):
        self.slave.setReal([self.vr[n] for n in values], list(values.values()))

    def get(self, *names):
        return self.slave.getReal([self.vr[n] for n in names])

    def rates(self, left, right):
        self.slave.setRealInputDerivatives([self.vr["wheel.angleLeft"], self.vr["wheel.angleRight"]], [1, 1], [left, right])

    def everything(self):
        """Every variable's value, by name (to show that a refused call changed nothing)."""
        names = INPUTS + OUTPUTS + LOW_SPEED_OUTPUTS + tuple(PARAMETERS) + tuple(LOW_SPEED_PARAMETERS) + ("vehicle.forwardSpeed",)
        return dict(zip(names, self.get(*names)))

    def last_message(self):
        return self.messages[-1][1] if self.messages else ""

    def free(self):
        self.slave.freeInstance()
        restore_fmpy_logger()


@pytest.fixture()
def unzipped(car_fmu_path):
    directory = extract(car_fmu_path)
    yield directory
    shutil.rmtree(directory, ignore_errors=True)


@pytest.fixture()
def car(unzipped, car_model_description, car_vr):
    instance = Car(unzipped, car_model_description, car_vr)
    yield instance
    instance.free()


def rust(x: float) -> str:
    """``x`` as the FMU's messages print it (Rust's Display)."""
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return str(int(x)) if x.is_integer() else repr(x)


def harness_parameters(vehicle, speed):
    """The FMU's parameters of the harness's ``vehicle`` at ``speed`` (m/s), by name."""
    values = {name: getattr(vehicle, field) for name, field in {**PARAMETERS, **LOW_SPEED_PARAMETERS}.items()}
    return {"vehicle.forwardSpeed": speed, **values}
