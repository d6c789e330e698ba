"""Opening SteeringSystem.fmu: checks, value references by name, one FMU2Slave instance.

Everything that touches the .fmu file lives here: the checks that turn a missing or
broken file into an error naming ``fmu_path``, the table of value references read from
modelDescription.xml (never hard-coded), the parameters and their start values, the
instance's life cycle (instantiate, parameters before fmi2ExitInitializationMode,
terminate, free) and the FMU's log messages, kept so that an error can quote them.
The hot loop of the co-simulation is in :mod:`steering_harness.master`.
"""

from __future__ import annotations

import collections
import json
import math
import os
import pathlib
import shutil
import weakref
import zipfile
from ctypes import byref
from typing import Mapping

import fmpy
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.logging import addLoggerProxy  # formats the variadic log message in C
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

from .boost_maps import slopes_at_zero
from .theory import AssistConstants, SteeringConstants

ANGLE_MODE = 1
"""driver.mode: the steering-wheel angle is prescribed."""
TORQUE_MODE = 2
"""driver.mode: the steering-wheel torque is prescribed (0 N.m = hands off)."""

INPUTS = ("driver.mode", "driver.steeringWheelAngle", "driver.steeringWheelTorque",
          "kingpin.momentLeft", "kingpin.momentRight")
"""The FMU inputs the harness drives."""

REQUIRED_OUTPUTS = ("wheel.angleLeft", "wheel.angleRight", "wheel.angleMean", "steeringWheel.angle",
                    "steeringWheel.speed", "steeringWheel.torque", "rack.position", "rack.force",
                    "ratio.shaft", "ratio.linkage", "ratio.overall")
"""Outputs the manoeuvres and the theory read; every other Real output is recorded too."""

THEORY_PARAMETERS = {
    "pinion_radius": "gear.pinionRadius", "gear_stiffness": "gear.stiffness", "gear_damping": "gear.damping",
    "steering_wheel_inertia": "steeringWheel.inertia", "steering_wheel_damping": "steeringWheel.damping",
    "rack_mass": "rack.mass", "rack_damping": "rack.damping", "kingpin_inertia": "wheel.kingpinInertia",
}
"""SteeringConstants field -> FMU parameter."""

ASSIST_THEORY_PARAMETERS = {
    "torsion_bar_stiffness": "torsionBar.stiffness", "torsion_bar_damping": "torsionBar.damping",
    "column_inertia": "column.inertia", "column_damping": "column.damping", "gain": "assist.gain",
    "reference_speed": "assist.referenceSpeed", "deadband": "assist.deadband", "time_constant": "assist.timeConstant",
    "sensor_time_constant": "torqueSensor.timeConstant", "derivative_time": "assist.torqueDerivativeTime",
    "active_damping": "assist.activeDamping", "active_return": "assist.activeReturn",
}
"""AssistConstants field -> FMU parameter (those an older FMU lacks read as 0)."""


def assist_constants(parameters: Mapping[str, float], resources=None) -> AssistConstants | None:
    """The assist's constants for the linear theory from a full parameter set (the FMU's start
    values updated with what is set; ``assist.type`` among them), None for the manual system.
    A boost map (``assist.boostTable``) is read from its file, a relative name in ``resources``
    (the unzipped .fmu's resources folder)."""
    location = int(parameters.get("assist.type", 0))
    if location == 0:
        return None
    reduction = parameters.get("motor.reduction", 0.0)
    values = {field: float(parameters.get(name, 0.0)) for field, name in ASSIST_THEORY_PARAMETERS.items()}
    table = parameters.get("assist.boostTable", "")
    slopes = slopes_at_zero(pathlib.Path(resources or ".", table)) if table else ()
    return AssistConstants(location=location, rotor_inertia=reduction ** 2 * parameters.get("motor.inertia", 0.0),
                           rotor_damping=reduction ** 2 * parameters.get("motor.damping", 0.0),
                           rigid_gear=parameters.get("motor.gearStiffness", 0.0) == 0.0, map_slopes=slopes, **values)

MODEL_IDENTIFIER = "SteeringSystem"


def binary_path(model_identifier: str = MODEL_IDENTIFIER) -> str:
    """Where an .fmu keeps its binary for this platform (a path inside the zip archive)."""
    return f"binaries/{fmpy.platform}/{model_identifier}{fmpy.sharedLibraryExtension}"


def default_fmu_path(root=".") -> pathlib.Path:
    """fmu/SteeringSystem.fmu under $CARGO_TARGET_DIR, else under ``root``/target (where
    ``cargo build --release`` leaves it)."""
    target = os.environ.get("CARGO_TARGET_DIR") or pathlib.Path(root) / "target"
    return pathlib.Path(target) / "fmu" / f"{MODEL_IDENTIFIER}.fmu"


class FmuError(RuntimeError):
    """The FMU refused a call during a run; the message carries its log."""


class SteeringModel:
    """The checked model description of a steering-system .fmu.

    Raises FileNotFoundError when ``fmu_path`` does not exist and ValueError when it is not
    a usable FMU (not a zip archive, no readable modelDescription.xml, not FMI 2.0
    Co-Simulation, no binary for this platform, variables of the interface missing).
    """

    def __init__(self, fmu_path) -> None:
        path = pathlib.Path(fmu_path)
        if not path.exists():
            raise FileNotFoundError(
                f"fmu_path = '{path}': no such file (build it with `cargo build --release`, "
                f"which leaves target/fmu/SteeringSystem.fmu)")
        if not path.is_file() or not zipfile.is_zipfile(path):
            raise ValueError(f"fmu_path = '{path}' is not an FMU: it is not a zip archive")
        try:
            md = read_model_description(str(path))
        except Exception as e:  # fmpy raises plain exceptions for missing or malformed XML
            raise ValueError(f"fmu_path = '{path}' is a broken FMU: its modelDescription.xml cannot be read ({e})") from e
        if md.fmiVersion != "2.0" or md.coSimulation is None:
            raise ValueError(f"fmu_path = '{path}' is not an FMI 2.0 Co-Simulation FMU (fmiVersion {md.fmiVersion})")
        identifier = md.coSimulation.modelIdentifier
        binary = binary_path(identifier)
        with zipfile.ZipFile(path) as archive:
            if binary not in archive.namelist():
                raise ValueError(f"fmu_path = '{path}' is a broken FMU: it has no {binary} for this platform")
        self.path = path
        self.description = md
        self.model_identifier = identifier
        self.variables = {v.name: v for v in md.modelVariables}
        missing = [n for n in INPUTS + REQUIRED_OUTPUTS if n not in self.variables]
        if missing:
            raise ValueError(f"fmu_path = '{path}' is not the steering-system FMU: it lacks {', '.join(missing)}")
        self.value_references = {name: v.valueReference for name, v in self.variables.items()}
        self.real_outputs = tuple(v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real")
        self.parameters = {v.name: float(v.start) for v in md.modelVariables
                           if v.causality == "parameter" and v.type == "Real" and v.start is not None}
        self.integer_parameters = {v.name: int(v.start) for v in md.modelVariables
                                   if v.causality == "parameter" and v.type == "Integer" and v.start is not None}
        """Integer parameters (``assist.type``) and their start values; set with fmi2SetInteger."""
        self.string_parameters = {v.name: v.start or "" for v in md.modelVariables
                                  if v.causality == "parameter" and v.type == "String"}
        """String parameters (``assist.boostTable``) and their start values; set with fmi2SetString."""
        self._unzipped: str | None = None
        self._presets: dict | None = None

    @classmethod
    def of(cls, fmu) -> "SteeringModel":
        """``fmu`` itself if it is an open SteeringModel, else the model of the .fmu at that path.

        Every manoeuvre takes either, so a sweep opens (and extracts) the FMU once per
        worker instead of once per manoeuvre.
        """
        return fmu if isinstance(fmu, cls) else cls(fmu)

    @property
    def unzip_directory(self) -> str:
        """The .fmu extracted once for this model (removed when the model is collected or at exit)."""
        if self._unzipped is None:
            self._unzipped = extract(str(self.path))
            weakref.finalize(self, shutil.rmtree, self._unzipped, True)
        return self._unzipped

    def binary_path(self) -> str:
        """The binary for this platform inside the .fmu (a path in the zip archive)."""
        return binary_path(self.model_identifier)

    def check_parameters(self, parameters: Mapping[str, float | str] | None) -> dict[str, float | str]:
        """The FMU parameters to set, checked by name and value (ValueError naming the offender).

        Real parameters come back as float, Integer ones (``assist.type``) as int; an Integer
        parameter takes only a whole number (3 or 3.0, not 2.5); a String one
        (``assist.boostTable``, a file relative to the .fmu's resources or absolute) only text.
        """
        checked: dict[str, float | str] = {}
        for name, value in (parameters or {}).items():
            if name not in self.parameters and name not in self.integer_parameters and name not in self.string_parameters:
                known = ", ".join(sorted([*self.parameters, *self.integer_parameters, *self.string_parameters]))
                raise ValueError(f"steering_parameters: '{name}' is not a parameter of the FMU (known: {known})")
            if name in self.string_parameters:
                if not isinstance(value, str):
                    raise ValueError(f"steering_parameters: {name} = {value!r} is refused: it is a String parameter")
                checked[name] = value
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"steering_parameters: {name} = {value!r} is refused: it must be a finite number")
            if name in self.integer_parameters:
                if value != int(value):
                    raise ValueError(f"steering_parameters: {name} = {value!r} is refused: it is an Integer parameter")
                checked[name] = int(value)
            else:
                checked[name] = float(value)
        return checked

    @property
    def presets(self) -> dict[str, dict]:
        """The parameter sets the .fmu carries in resources/presets.json:
        ``{name: {"description": str, "values": {variable: value}}}`` (empty when it has none)."""
        if self._presets is None:
            with zipfile.ZipFile(self.path) as archive:
                try:
                    text = archive.read("resources/presets.json")
                except KeyError:
                    text = b"{}"
            try:
                self._presets = json.loads(text)
            except ValueError as e:
                raise ValueError(f"fmu_path = '{self.path}' is a broken FMU: resources/presets.json is not JSON ({e})") from e
        return self._presets

    def parameter_set(self, preset: str | None = None,
                      parameters: Mapping[str, float] | None = None) -> dict[str, float]:
        """The values of ``preset`` (a name in :attr:`presets`; None: none) overridden by
        ``parameters``, checked. ValueError for an unknown preset, listing the known ones."""
        values: dict[str, float] = {}
        if preset is not None:
            if preset not in self.presets:
                known = ", ".join(sorted(self.presets)) or "none: the .fmu has no resources/presets.json"
                raise ValueError(f"preset = {preset!r} is not a preset of the FMU (known: {known})")
            values.update(self.presets[preset]["values"])
        values.update(parameters or {})
        return self.check_parameters(values)


class SteeringInstance:
    """One initialised instance of the FMU (a context manager; ``close`` frees it).

    Parameters are set in initialisation mode; the steering wheel starts at
    ``steering_wheel_angle`` with the rack at rest in equilibrium under ``kingpin_moments``.
    """

    def __init__(self, model: SteeringModel, *, steering_parameters: Mapping[str, float] | None = None,
                 mode: int = ANGLE_MODE, steering_wheel_angle: float = 0.0, steering_wheel_torque: float = 0.0,
                 kingpin_moments: tuple[float, float] = (0.0, 0.0), start_time: float = 0.0,
                 vehicle_speed: float = 0.0, instance_name: str = "steering_harness") -> None:
        if mode not in (ANGLE_MODE, TORQUE_MODE):
            raise ValueError(f"mode = {mode!r} is refused: 1 (angle input) or 2 (torque input)")
        self.model = model
        self.parameters = dict(model.parameters)
        self.parameters.update(model.check_parameters(steering_parameters))
        self.messages: collections.deque[str] = collections.deque(maxlen=20)
        self._unzipped = model.unzip_directory
        self.slave = None
        try:
            self._instantiate(instance_name)
            self._initialise(model.check_parameters(steering_parameters), mode, steering_wheel_angle,
                             steering_wheel_torque, kingpin_moments, start_time, vehicle_speed)
        except BaseException:
            self.close()
            raise

    # -- life cycle --------------------------------------------------------------------

    def _instantiate(self, instance_name: str) -> None:
        def logger(component, instance, status, category, message):
            text = message.decode("utf-8", "replace") if message else ""
            label = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"][status] if 0 <= status <= 5 else str(status)
            self.messages.append(f"[{label}] {text}")

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
        addLoggerProxy(byref(callbacks))
        self._callbacks = callbacks  # the C side keeps pointers into it: keep it alive
        md = self.model.description
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=self._unzipped,
                               modelIdentifier=self.model.model_identifier, instanceName=instance_name)
        self.slave.instantiate(callbacks=callbacks)

    def _initialise(self, parameters, mode, steering_wheel_angle, steering_wheel_torque, kingpin_moments, start_time,
                    vehicle_speed):
        vr = self.model.value_references
        s = self.slave
        s.setupExperiment(startTime=start_time)
        s.enterInitializationMode()
        for name, value in parameters.items():
            try:
                if name in self.model.integer_parameters:
                    s.setInteger([vr[name]], [value])
                elif name in self.model.string_parameters:
                    s.setString([vr[name]], [value])
                else:
                    s.setReal([vr[name]], [value])
            except FMICallException as e:
                raise ValueError(f"steering_parameters: the FMU refuses {name} = {value!r}: {self.last_messages()}") from e
        s.setInteger([vr["driver.mode"]], [mode])
        s.setReal([vr["driver.steeringWheelAngle"], vr["driver.steeringWheelTorque"],
                   vr["kingpin.momentLeft"], vr["kingpin.momentRight"]],
                  [steering_wheel_angle, steering_wheel_torque, kingpin_moments[0], kingpin_moments[1]])
        self.set_vehicle_speed(vehicle_speed)
        try:
            s.exitInitializationMode()
        except FMICallException as e:
            raise ValueError(f"steering_parameters: the FMU refuses the parameter set: {self.last_messages()}") from e
        self.mode = mode

    def close(self) -> None:
        """Terminates and frees the instance (idempotent); the extracted files belong to the model."""
        if self.slave is not None:
            try:
                self.slave.terminate()
            except Exception:
                pass
            try:
                self.slave.freeInstance()
            except Exception:
                pass
            self.slave = None

    def __enter__(self) -> "SteeringInstance":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- values --------------------------------------------------------------------------

    def last_messages(self) -> str:
        """The FMU's recent log messages, one line, for error texts."""
        return " | ".join(self.messages) if self.messages else "(the FMU logged nothing)"

    def get(self, *names: str) -> list[float]:
        """Real values by name (not for the hot loop)."""
        vr = self.model.value_references
        return self.slave.getReal([vr[n] for n in names])

    def get_integer(self, *names: str) -> list[int]:
        """Integer values by name (``assist.type``, ``driver.mode``)."""
        vr = self.model.value_references
        return self.slave.getInteger([vr[n] for n in names])

    def set_vehicle_speed(self, speed: float) -> None:
        """Sets the input ``vehicle.speed`` (m/s, read by the assist), if the FMU has it."""
        vr = self.model.value_references.get("vehicle.speed")
        if vr is not None:
            self.slave.setReal([vr], [float(speed)])

    def set_integer_input(self, name: str, value: int) -> None:
        """Sets an Integer input other than ``driver.mode`` (``sbw.clutch``) at the current
        communication point; ValueError for a name that is not one, FmuError with the FMU's
        log when it refuses the value."""
        variable = self.model.variables.get(name)
        if variable is None or variable.causality != "input" or variable.type != "Integer" or name == "driver.mode":
            known = ", ".join(n for n, v in self.model.variables.items()
                              if v.causality == "input" and v.type == "Integer" and n != "driver.mode") or "none"
            raise ValueError(f"{name!r} is not an Integer input of the FMU besides driver.mode (known: {known})")
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"{name} = {value!r} is refused: an Integer input takes a whole number")
        try:
            self.slave.setInteger([variable.valueReference], [value])
        except FMICallException as e:
            raise FmuError(f"the FMU refuses {name} = {value}: {self.last_messages()}") from e

    def set_mode(self, mode: int) -> None:
        """Switches driver.mode at the current communication point."""
        if mode not in (ANGLE_MODE, TORQUE_MODE):
            raise ValueError(f"mode = {mode!r} is refused: 1 (angle input) or 2 (torque input)")
        self.slave.setInteger([self.model.value_references["driver.mode"]], [mode])
        self.mode = mode

    def steering_constants(self) -> SteeringConstants:
        """The on-centre constants for the linear theory, read from this instance's outputs and
        parameters (with the assist's when ``assist.type`` > 0).

        Meaningful right after initialisation at straight ahead with zero kingpin moments.
        """
        overall, shaft, linkage = self.get("ratio.overall", "ratio.shaft", "ratio.linkage")
        values = {field: self.parameters[name] for field, name in THEORY_PARAMETERS.items()}
        assist = assist_constants({**self.model.integer_parameters, **self.parameters},
                                  pathlib.Path(self._unzipped, "resources"))
        return SteeringConstants(overall_ratio=overall, shaft_ratio=shaft, linkage_ratio=linkage, assist=assist, **values)


def read_steering_constants(fmu_path, steering_parameters: Mapping[str, float] | None = None) -> SteeringConstants:
    """On-centre constants of the FMU with ``steering_parameters``, from a fresh instance at straight ahead."""
    with SteeringInstance(SteeringModel.of(fmu_path), steering_parameters=steering_parameters,
                          instance_name="constants") as instance:
        return instance.steering_constants()
