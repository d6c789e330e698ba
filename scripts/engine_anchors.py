"""What fmusim and OMSimulator do with the FMU: input derivatives, fmi2Discard, fmi2Error, recovery.

docs/integration.md sections 9.4 and 9.5 report what this measured. Neither engine is in a package
registry (CI reaches only crates.io, PyPI and Debian's packages), so nothing runs this in CI
or in `make test`: run it by hand on a machine that has one or both of them built.

    .venv/bin/python scripts/engine_anchors.py [--fmusim PATH/TO/fmusim] \
        [--omsimulator PATH/TO/libOMSimulator.so] [--omsimulator-python PATH/TO/lib/.../site-packages]

It reads target/fmu/SteeringSystem.fmu and SteeringSystem-fmi3.fmu (`cargo build --release`),
and, where it exists, target/fmu/SteeringCar.ssp. The calls an engine makes are counted with a
call-logging copy of the FMU (tests/python/fmi2_call_log.c, compiled with the system's cc
against fmpy's FMI headers, as tests/python/test_engines.py does), and the results compared
with fmpy's own FMU2Slave loop fed the same values. Each measurement prints one line,
``name: result``; a failed expectation is printed as ``UNEXPECTED`` and the exit status is 1.
OMSimulator is driven through its C API with ctypes (libOMSimulator.so), its Python package
(the `OMSimulator` folder of an install, which needs lxml) only to load the model descriptions.
"""

from __future__ import annotations

import argparse
import collections
import csv
import ctypes
import math
import os
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import fmpy
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parent.parent
FMU = ROOT / "target" / "fmu" / "SteeringSystem.fmu"
FMU3 = ROOT / "target" / "fmu" / "SteeringSystem-fmi3.fmu"
SSP = ROOT / "target" / "fmu" / "SteeringCar.ssp"
H = 1e-3
RATE = 0.3
"""The steering-wheel ramp of DESIGN.md 3.1: 0.3 rad/s, sampled every 1 ms."""

failures: list[str] = []


def report(name: str, result, expected=None) -> None:
    """Prints ``name: result``; with ``expected`` (a bool), UNEXPECTED when it is False."""
    flag = "" if expected is None or expected else "   UNEXPECTED"
    if flag:
        failures.append(name)
    print(f"{name}: {result}{flag}", flush=True)


# -- the call-logging copy of the FMU ------------------------------------------------------


def logged_copy(fmu: Path, folder: Path) -> Path:
    """A copy of ``fmu`` whose linux64 binary logs every FMI 2.0 call to $FMI2_CALL_LOG."""
    compiler = shutil.which("cc") or shutil.which("gcc")
    if not compiler:
        raise SystemExit("a C compiler (cc) is needed for the call-logging binary")
    unzipped = folder / "logged"
    with zipfile.ZipFile(fmu) as archive:
        archive.extractall(unzipped)
    binaries = unzipped / "binaries" / "linux64"
    (binaries / "SteeringSystem.so").rename(binaries / "SteeringSystem.real.so")
    headers = Path(fmpy.__file__).parent / "c-code"
    subprocess.run([compiler, "-shared", "-fPIC", "-O1", "-I", str(headers), "-o", str(binaries / "SteeringSystem.so"),
                    str(ROOT / "tests" / "python" / "fmi2_call_log.c"), "-ldl"], check=True)
    path = folder / "SteeringSystem.fmu"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        for file in sorted(unzipped.rglob("*")):
            if file.is_file():
                archive.write(file, file.relative_to(unzipped).as_posix())
    return path


class CallLog:
    """The FMI 2.0 calls made while it is active: a Counter of 'function status'."""

    def __init__(self, folder: Path) -> None:
        self.path = folder / "calls.log"

    def __enter__(self):
        self.path.unlink(missing_ok=True)
        os.environ["FMI2_CALL_LOG"] = str(self.path)
        return self

    def __exit__(self, *_):
        os.environ.pop("FMI2_CALL_LOG", None)

    def calls(self) -> collections.Counter:
        return collections.Counter(self.path.read_text().splitlines() if self.path.exists() else [])

    def functions(self) -> set[str]:
        return {line.split()[0] for line in self.calls()}


# -- fmpy's references -----------------------------------------------------------------------


def fmpy_loop(fmu: Path, times, values, outputs, derivatives=False, start=None):
    """fmpy's FMU2Slave fed ``values(t)`` (a dict) at each time of ``times`` before the step
    from it, the outputs read after initialisation and after every step; with ``derivatives``
    the ramp's rate goes with the steering-wheel angle."""
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = extract(str(fmu))
    try:
        slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="SteeringSystem")
        slave.instantiate()
        slave.setupExperiment(startTime=times[0])
        slave.enterInitializationMode()

        def apply(named):
            for name, value in named.items():
                (slave.setInteger if name == "driver.mode" else slave.setReal)([vr[name]], [value])

        apply({**(start or {}), **values(times[0])})
        slave.exitInitializationMode()
        rows = [slave.getReal([vr[n] for n in outputs])]
        for k in range(len(times) - 1):
            apply(values(times[k]))
            if derivatives:
                slave.setRealInputDerivatives([vr["driver.steeringWheelAngle"]], [1], [RATE])
            slave.doStep(times[k], times[k + 1] - times[k])
            rows.append(slave.getReal([vr[n] for n in outputs]))
        slave.terminate()
        slave.freeInstance()
        return np.array(rows)
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)


def ramp(t: float) -> dict[str, float]:
    return {"driver.steeringWheelAngle": RATE * t}


def compare_ramp(engine: str, times, rows, fmu: Path = FMU) -> None:
    """rows: wheel.angleLeft and steeringWheel.torque at ``times`` from a values-only ramp."""
    outputs = ["wheel.angleLeft", "steeringWheel.torque"]
    same = fmpy_loop(fmu, times, ramp, outputs)
    report(f"{engine}: values-only ramp against fmpy's loop fed the same values",
           f"max |difference| {np.max(np.abs(rows - same)):.1e}", np.max(np.abs(rows - same)) < 1e-12)
    exact = fmpy_loop(fmu, times, ramp, outputs, derivatives=True)
    late = times > 0.05
    index = np.flatnonzero(late)
    torque = np.max(np.abs(rows[late, 1] - exact[index - 1, 1]) / np.abs(exact[index - 1, 1]))
    held = np.max(np.abs(rows[late, 1] - exact[late, 1]) / np.abs(exact[late, 1]))
    report(f"{engine}: steering-wheel torque on the 0.3 rad/s ramp against the derivative run",
           f"a step later within {100 * torque:.2g} %, at the same time within {100 * held:.2g} %", torque < 0.01)


# -- fmusim ------------------------------------------------------------------------------------


def write_csv(path: Path, header, rows) -> Path:
    with open(path, "w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(header)
        writer.writerows(rows)
    return path


def read_csv(path: Path):
    with open(path) as file:
        rows = list(csv.reader(file))
    return rows[0], np.array([[float(x) for x in row] for row in rows[1:]]) if len(rows) > 1 else np.zeros((0, len(rows[0])))


def fmusim_run(fmusim: str, fmu: Path, folder: Path, name: str, *arguments, outputs=("wheel.angleLeft", "steeringWheel.torque")):
    """Runs ``fmusim simulate``; returns (exit status, stderr, header, rows or None)."""
    out = folder / f"out-{name}.csv"
    out.unlink(missing_ok=True)
    command = [fmusim, "simulate", str(fmu), "--output-file", str(out), *arguments]
    for output in outputs:
        command += ["--output-variable", output]
    done = subprocess.run(command, capture_output=True, text=True, timeout=600)
    header, rows = read_csv(out) if out.exists() else (None, None)
    return done.returncode, (done.stderr + done.stdout).strip(), header, rows


def last_line(text: str) -> str:
    lines = [line for line in text.splitlines() if line.strip()]
    return " | ".join(lines[-2:]) if lines else "(no message)"


def count(calls: collections.Counter, function: str) -> int:
    return sum(n for line, n in calls.items() if line.split()[0] == function)


def rows_text(rows) -> str:
    if rows is None:
        return "no output file"
    return f"output file with {len(rows)} rows" + (f", the last at {rows[-1, 0]:g} s" if len(rows) else "")


def measure_fmusim(fmusim: str, logged: Path, folder: Path, log: CallLog) -> None:
    version = subprocess.run([fmusim, "--version"], capture_output=True, text=True).stdout.strip()
    report("fmusim: version", version)
    grid = ["--stop-time", "1", "--output-interval", "0.001"]
    table = write_csv(folder / "ramp.csv", ["time", "driver.steeringWheelAngle"], [[0, 0], [1, RATE]])

    with log:
        status, text, header, rows = fmusim_run(fmusim, logged, folder, "ramp", "--interface-type", "cs",
                                                "--input-file", str(table), *grid)
    calls = log.calls()
    report("fmusim CS: the ramp runs", f"exit {status}, {0 if rows is None else len(rows)} rows", status == 0)
    report("fmusim CS: fmi2SetRealInputDerivatives calls", calls["fmi2SetRealInputDerivatives 0"],
           "fmi2SetRealInputDerivatives" not in log.functions())
    report("fmusim CS: fmi2DoStep / fmi2SetReal calls", f"{calls['fmi2DoStep 0']} / {calls['fmi2SetReal 0']}")
    if rows is not None and status == 0:
        compare_ramp("fmusim CS", rows[:, 0], rows[:, 1:])

    status, text, header, rows = fmusim_run(fmusim, FMU3, folder, "ramp3", "--interface-type", "cs",
                                            "--input-file", str(table), *grid)
    report("fmusim CS, FMI 3.0: the ramp runs", f"exit {status}, {0 if rows is None else len(rows)} rows"
           + ("" if status == 0 else f": {last_line(text)}"), status == 0)
    if rows is not None and status == 0:
        compare_ramp("fmusim CS, FMI 3.0", rows[:, 0], rows[:, 1:], fmu=FMU)

    torque = ["--start-value", "driver.mode=2", "--start-value", "driver.steeringWheelTorque=3",
              "--start-value", "kingpin.momentLeft=-20", "--start-value", "kingpin.momentRight=-20"]
    cs_status, _, _, cs_rows = fmusim_run(fmusim, FMU, folder, "torque-cs", "--interface-type", "cs", *torque, *grid)
    for fmu, label in ((logged, "FMI 2.0"), (FMU3, "FMI 3.0")):
        with log:
            status, text, header, rows = fmusim_run(fmusim, fmu, folder, "torque-me", "--interface-type", "me",
                                                    "--tolerance", "1e-10", *torque, *grid)
        if status == 0 and cs_status == 0 and rows is not None and len(rows) == len(cs_rows):
            difference = np.max(np.abs(rows[:, 1] - cs_rows[:, 1]))
            report(f"fmusim ME ({label}, CVode, tolerance 1e-10): torque input against CS at 1 ms",
                   f"wheel angle within {difference:.1e} rad", difference < 1e-6)
        else:  # fmusim 0.8.0, FMI 3.0: fmi-rs tests the instance before it stores it, so every
            # fmi3InstantiateModelExchange counts as failed ("FMI call failed")
            report(f"fmusim ME ({label})", f"exit {status}: {last_line(text)}", label == "FMI 3.0" or None)

    # A refused value: a NaN steering-wheel angle from 0.5 s on.
    nan = write_csv(folder / "nan.csv", ["time", "driver.steeringWheelAngle"],
                    [[0, 0.1], [0.5, 0.1], [0.5, "nan"], [1, "nan"]])
    with log:
        status, text, header, rows = fmusim_run(fmusim, logged, folder, "nan", "--interface-type", "cs",
                                                "--input-file", str(nan), *grid)
    calls = log.calls()
    report("fmusim CS, a NaN input (fmi2SetReal returns fmi2Discard)",
           f"exit {status}, fmi2SetReal 2 x{calls['fmi2SetReal 2']}, fmi2DoStep 0 x{calls['fmi2DoStep 0']}, "
           f"fmi2Terminate x{count(calls, 'fmi2Terminate')}, fmi2FreeInstance x{count(calls, 'fmi2FreeInstance')}, "
           f"{rows_text(rows)}: {last_line(text)}", status != 0)

    # A discarded step: kingpin moments far beyond any tyre from 0.5 s on.
    huge = write_csv(folder / "huge.csv", ["time", "kingpin.momentLeft"], [[0, 0], [0.5, 0], [0.5, 1e7], [1, 1e7]])
    with log:
        status, text, header, rows = fmusim_run(fmusim, logged, folder, "huge", "--interface-type", "cs",
                                                "--input-file", str(huge), *grid)
    calls = log.calls()
    report("fmusim CS, a discarded step (fmi2DoStep returns fmi2Discard)",
           f"exit {status}, fmi2DoStep 2 x{calls['fmi2DoStep 2']}, fmi2DoStep 3 x{calls['fmi2DoStep 3']}, "
           f"fmi2GetRealStatus x{count(calls, 'fmi2GetRealStatus')}, "
           f"fmi2GetBooleanStatus x{count(calls, 'fmi2GetBooleanStatus')}, "
           f"fmi2Terminate x{count(calls, 'fmi2Terminate')}, {rows_text(rows)}: {last_line(text)}", status == 0)

    # fmi2Error: a fixed parameter in the input file (fmusim sets it before every step).
    fixed = write_csv(folder / "fixed.csv", ["time", "cardan.bendAngle1"], [[0, math.radians(20)], [1, math.radians(20)]])
    with log:
        status, text, header, rows = fmusim_run(fmusim, logged, folder, "fixed", "--interface-type", "cs",
                                                "--input-file", str(fixed), *grid)
    calls = log.calls()
    report("fmusim CS, fmi2Error (a fixed parameter set after initialisation)",
           f"exit {status}, fmi2SetReal 3 x{calls['fmi2SetReal 3']}, fmi2DoStep 0 x{calls['fmi2DoStep 0']}, "
           f"fmi2Terminate x{count(calls, 'fmi2Terminate')}, fmi2FreeInstance x{count(calls, 'fmi2FreeInstance')}, "
           f"{rows_text(rows)}: {last_line(text)}", status != 0)

    # Recovery: the state at 0.5 s saved by one run, a second run from it.
    state = folder / "state.bin"
    status, text, _, first = fmusim_run(fmusim, FMU, folder, "first", "--interface-type", "cs", "--input-file", str(table),
                                        "--stop-time", "0.5", "--output-interval", "0.001",
                                        "--final-fmu-state-file", str(state))
    status2, text2, _, second = fmusim_run(fmusim, FMU, folder, "second", "--interface-type", "cs",
                                           "--input-file", str(table), "--start-time", "0.5", "--stop-time", "1",
                                           "--output-interval", "0.001", "--initial-fmu-state-file", str(state))
    _, _, _, whole = fmusim_run(fmusim, FMU, folder, "whole", "--interface-type", "cs", "--input-file", str(table), *grid)
    if status == 0 and status2 == 0 and second is not None and whole is not None:
        difference = np.max(np.abs(second[:, 1:] - whole[-len(second):, 1:]))
        report("fmusim CS: a run from a saved state (--final-fmu-state-file, then --initial-fmu-state-file)",
               f"continues the whole run within {difference:.1e}", difference < 1e-12)
    else:
        report("fmusim CS: a run from a saved state", f"exit {status} / {status2}: {last_line(text + text2)}", False)


def without_dependencies(fmu: Path, folder: Path) -> Path:
    """A copy of ``fmu`` whose ModelStructure has no dependencies attributes (so every
    unknown depends on every known, as FMI 3.0 says when the attribute is absent)."""
    import re

    path = folder / f"{fmu.stem}-no-dependencies.fmu"
    with zipfile.ZipFile(fmu) as source, zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as target:
        for item in source.infolist():
            data = source.read(item.filename)
            if item.filename == "modelDescription.xml":
                head, structure = data.decode().split("<ModelStructure>")
                structure = re.sub(r'\s+dependencies(Kind)?="[^"]*"', "", structure)
                data = (head + "<ModelStructure>" + structure).encode()
            target.writestr(item, data)
    return path


# -- OMSimulator ---------------------------------------------------------------------------


class OMS:
    """OMSimulator's C API (include/OMSimulator/OMSimulator.h) through ctypes."""

    WC, WC_MA = 1, 6  # oms_system_wc, oms_solver_wc_ma
    STATUS = ("ok", "warning", "discard", "error", "fatal", "pending")

    def __init__(self, library: str) -> None:
        self.lib = ctypes.CDLL(library)
        self.lib.oms_getVersion.restype = ctypes.c_char_p
        self.messages: list[str] = []
        callback = ctypes.CFUNCTYPE(None, ctypes.c_int, ctypes.c_char_p)
        self._callback = callback(lambda kind, text: self.messages.append(
            ("info", "warning", "error", "debug", "trace")[kind] + ": " + text.decode(errors="replace")))
        self.lib.oms_setLoggingCallback(self._callback)
        for name in ("oms_setReal", "oms_setRealInputDerivative", "oms_setFixedStepSize", "oms_setStopTime",
                     "oms_setStartTime", "oms_stepUntil", "oms_setTolerance"):
            getattr(self.lib, name).argtypes = [ctypes.c_char_p, ctypes.c_double]

    def version(self) -> str:
        return self.lib.oms_getVersion().decode()

    def __call__(self, name: str, *arguments) -> str:
        encoded = [a.encode() if isinstance(a, str) else a for a in arguments]
        return self.STATUS[getattr(self.lib, name)(*encoded)]

    def get_real(self, cref: str) -> float:
        value = ctypes.c_double()
        status = self.lib.oms_getReal(cref.encode(), ctypes.byref(value))
        return value.value if status == 0 else math.nan

    def model(self, fmu: Path, folder: Path, name="m", start=None, ma=True) -> str:
        """A model with one FMU, ``name.root.steering``, instantiated, start values set."""
        self.messages.clear()
        assert self("oms_setTempDirectory", str(folder)) == "ok"
        assert self("oms_newModel", name) == "ok", self.messages
        assert self("oms_addSystem", f"{name}.root", self.WC) == "ok", self.messages
        status = self("oms_addSubModel", f"{name}.root.steering", str(fmu))
        if status != "ok":
            return status
        self("oms_setResultFile", name, "", 0)
        self("oms_setFixedStepSize", f"{name}.root", H)
        if ma:
            self("oms_setSolver", f"{name}.root", self.WC_MA)
        self("oms_setStopTime", name, 10.0)
        status = self("oms_instantiate", name)
        for variable, value in (start or {}).items():
            self("oms_setReal" if variable != "driver.mode" else "oms_setInteger", f"{name}.root.steering.{variable}", value)
        return status

    def delete(self, name="m") -> None:
        self("oms_terminate", name)
        self("oms_delete", name)


def oms_ramp(oms: OMS, fmu: Path, folder: Path, derivatives=False, name="m"):
    """The 0.3 rad/s ramp, values set before each step (and with ``derivatives`` the rate
    through oms_setRealInputDerivative); rows of wheel.angleLeft, steeringWheel.torque."""
    status = oms.model(fmu, folder, name)
    if status != "ok":
        oms.delete(name)
        return status, None
    prefix = f"{name}.root.steering."
    oms("oms_setReal", prefix + "driver.steeringWheelAngle", 0.0)
    status = oms("oms_initialize", name)
    if status != "ok":
        oms.delete(name)
        return status, None
    read = lambda: [oms.get_real(prefix + "wheel.angleLeft"), oms.get_real(prefix + "steeringWheel.torque")]
    rows = [read()]
    for k in range(1000):
        oms("oms_setReal", prefix + "driver.steeringWheelAngle", RATE * k * H)
        if derivatives:
            oms("oms_setRealInputDerivative", prefix + "driver.steeringWheelAngle", RATE)
        status = oms("oms_stepUntil", name, (k + 1) * H)
        if status != "ok":
            oms.delete(name)
            return status, np.array(rows)
        rows.append(read())
    oms.delete(name)
    return "ok", np.array(rows)


def measure_omsimulator(library: str, python_path: str | None, logged: Path, folder: Path, log: CallLog) -> None:
    oms = OMS(library)
    report("OMSimulator: version", oms.version())
    times = np.arange(1001) * H

    with log:
        status, rows = oms_ramp(oms, logged, folder)
    calls = log.calls()
    report("OMSimulator: the ramp (values only) runs", status, status == "ok")
    report("OMSimulator: fmi2SetRealInputDerivatives calls, values only", calls["fmi2SetRealInputDerivatives 0"],
           "fmi2SetRealInputDerivatives" not in log.functions())
    if status == "ok":
        compare_ramp("OMSimulator", times, rows)

    with log:
        status, rows = oms_ramp(oms, logged, folder, derivatives=True)
    calls = log.calls()
    if status == "ok":
        exact = fmpy_loop(FMU, times, ramp, ["wheel.angleLeft", "steeringWheel.torque"], derivatives=True)
        report("OMSimulator: oms_setRealInputDerivative before each step",
               f"fmi2SetRealInputDerivatives x{calls['fmi2SetRealInputDerivatives 0']}; against fmpy's derivative "
               f"run: max |difference| {np.max(np.abs(rows - exact)):.1e}", np.max(np.abs(rows - exact)) < 1e-12)
    else:
        report("OMSimulator: oms_setRealInputDerivative", status, False)

    # FMI 3.0, and a copy of it without the ModelStructure's dependencies: OMSimulator reads
    # FMI 3.0 dependencies (value references) as FMI 2.0's 1-based indices, and value
    # reference 0 (driver.mode) is then "a bad dependency" that stops oms_addSubModel.
    status, rows = oms_ramp(oms, FMU3, folder, name="m3")
    report("OMSimulator, FMI 3.0: the ramp runs", f"{status}: {' | '.join(oms.messages[-3:-1])}" if status != "ok" else status)
    if status == "ok":
        compare_ramp("OMSimulator, FMI 3.0", times, rows)
    stripped = without_dependencies(FMU3, folder)
    status, rows = oms_ramp(oms, stripped, folder, name="m3")
    report("OMSimulator, FMI 3.0 without ModelStructure dependencies: the ramp runs", status, status == "ok")
    if status == "ok":
        compare_ramp("OMSimulator, FMI 3.0 without dependencies", times, rows)
    oms.model(stripped, folder, "t3")
    oms("oms_initialize", "t3")
    oms("oms_stepUntil", "t3", 0.25)
    report("OMSimulator, FMI 3.0: time (value reference 1000) read with fmi3GetFloat64",
           oms.get_real("t3.root.steering.time"), math.isclose(oms.get_real("t3.root.steering.time"), 0.25))
    oms.delete("t3")

    # Model Exchange: the FMU in a strongly coupled system, CVode, torque input.
    torque = {"driver.mode": 2, "driver.steeringWheelTorque": 3.0, "kingpin.momentLeft": -20.0,
              "kingpin.momentRight": -20.0}
    oms.messages.clear()
    oms("oms_newModel", "me")
    oms("oms_addSystem", "me.root", 2)  # oms_system_sc
    added = oms("oms_addSubModel", "me.root.steering", str(FMU))
    oms("oms_setResultFile", "me", "", 0)
    oms("oms_setTolerance", "me.root", 1e-10)
    oms.lib.oms_setVariableStepSize.argtypes = [ctypes.c_char_p] + [ctypes.c_double] * 3
    oms("oms_setVariableStepSize", "me.root", 1e-6, 1e-12, H)  # initial, minimum, maximum
    oms("oms_setStopTime", "me", 1.0)
    oms("oms_instantiate", "me")
    for variable, value in torque.items():
        oms("oms_setInteger" if variable == "driver.mode" else "oms_setReal", f"me.root.steering.{variable}", value)
    initialized = oms("oms_initialize", "me")
    stepped = oms("oms_stepUntil", "me", 1.0)
    angle = oms.get_real("me.root.steering.wheel.angleLeft")
    oms.delete("me")
    reference = fmpy_loop(FMU, np.arange(1001) * H, lambda t: {}, ["wheel.angleLeft"], start=torque)[-1, 0]
    report("OMSimulator ME (CVode, tolerance 1e-10): torque input against fmpy's CS at 1 ms",
           f"addSubModel {added}, initialize {initialized}, stepUntil {stepped}: wheel angle at 1 s within "
           f"{abs(angle - reference):.1e} rad", abs(angle - reference) < 1e-6)

    # A NaN input: oms_setReal's status, then whether the run goes on.
    prefix = "m.root.steering."
    with log:
        oms.model(logged, folder)
        oms("oms_initialize", "m")
        oms("oms_stepUntil", "m", 0.5)
        before = oms.get_real(prefix + "wheel.angleLeft")
        status = oms("oms_setReal", prefix + "driver.steeringWheelAngle", math.nan)
        message = next((m for m in reversed(oms.messages) if "NaN" in m or "nan" in m), oms.messages[-1:] or "")
        go_on = oms("oms_stepUntil", "m", 1.0)
        time = ctypes.c_double()
        oms.lib.oms_getTime(b"m", ctypes.byref(time))
        after = oms.get_real(prefix + "steeringWheel.angle")
        oms.delete()
    calls = log.calls()
    report("OMSimulator, a NaN input (fmi2SetReal returns fmi2Discard)",
           f"oms_setReal returns {status}; fmi2SetReal 2 x{calls['fmi2SetReal 2']}; the next oms_stepUntil: {go_on}, "
           f"time {time.value:g} s, fmi2DoStep 0 x{calls['fmi2DoStep 0']}; message: {message}")

    # A discarded step: a huge kingpin moment at 0.5 s.
    with log:
        oms.model(logged, folder)
        oms("oms_initialize", "m")
        oms("oms_stepUntil", "m", 0.5)
        oms("oms_setReal", prefix + "kingpin.momentLeft", 1e7)
        status = oms("oms_stepUntil", "m", 1.0)
        oms.lib.oms_getTime(b"m", ctypes.byref(time))
        stop = ctypes.c_double()
        oms.lib.oms_getStopTime(b"m", ctypes.byref(stop))
        again = oms("oms_stepUntil", "m", 2.0)
        messages = [m for m in oms.messages if "discard" in m.lower() or "error" in m.lower()]
        oms.delete()
    calls = log.calls()
    report("OMSimulator, a discarded step (fmi2DoStep returns fmi2Discard)",
           f"oms_stepUntil returns {status} at {time.value:g} s (the model's stop time set to {stop.value:g} s), "
           f"fmi2DoStep 2 x{calls['fmi2DoStep 2']}, 3 x{calls['fmi2DoStep 3']}; a further oms_stepUntil: {again}; "
           f"messages: {' | '.join(messages[:2])}")

    # fmi2Error: a fixed parameter after initialisation; then the recovery by the saved state or by oms_reset.
    with log:
        oms.model(logged, folder, start={"driver.mode": 2, "driver.steeringWheelTorque": 1.0})
        oms("oms_initialize", "m")
        oms("oms_stepUntil", "m", 0.5)
        saved = oms("oms_getState", "m.root.steering")
        reference = oms.get_real(prefix + "wheel.angleLeft")
        status = oms("oms_setReal", prefix + "cardan.bendAngle1", 0.4)
        step = oms("oms_stepUntil", "m", 0.6)
        oms.lib.oms_getTime(b"m", ctypes.byref(time))
        restored = oms("oms_setState", "m.root.steering")
        restored_angle = oms.get_real(prefix + "wheel.angleLeft")
        step_after = oms("oms_stepUntil", "m", 0.6)
        reset = oms("oms_reset", "m")
        oms("oms_setInteger", prefix + "driver.mode", 2)
        oms("oms_setReal", prefix + "driver.steeringWheelTorque", 1.0)
        again = oms("oms_initialize", "m")
        step_reset = oms("oms_stepUntil", "m", 0.5)
        reset_angle = oms.get_real(prefix + "wheel.angleLeft")
        messages = [m for m in oms.messages if "error" in m.lower()]
        oms.delete()
    calls = log.calls()
    report("OMSimulator, fmi2Error (a fixed parameter set after initialisation)",
           f"oms_setReal returns {status}; the next oms_stepUntil: {step} (time {time.value:g} s, fmi2DoStep 3 "
           f"x{calls['fmi2DoStep 3']}); messages: {' | '.join(messages[:3])}")
    report("OMSimulator: recovery by oms_getState / oms_setState (fmi2GetFMUstate / fmi2SetFMUstate)",
           f"getState {saved}, setState {restored} (wheel angle back: {restored_angle == reference}), "
           f"stepping again: {step_after}", saved == "ok" and restored == "ok" and step_after == "ok")
    report("OMSimulator: recovery by oms_reset (fmi2Reset) and a new oms_initialize",
           f"reset {reset}, initialize {again}, stepping to 0.5 s {step_reset}, same wheel angle: "
           f"{reset_angle == reference}", reset == "ok" and again == "ok" and reset_angle == reference)

    if SSP.exists():  # SteeringCar.ssp: imported and run to its default experiment's stop time
        oms.messages.clear()
        cref = ctypes.c_char_p()
        status = OMS.STATUS[oms.lib.oms_importFile(str(SSP).encode(), ctypes.byref(cref))]
        if status == "ok":
            name = cref.value.decode()
            oms("oms_setResultFile", name, "", 0)
            status = " / ".join(oms(call, name) for call in ("oms_instantiate", "oms_initialize", "oms_simulate"))
            oms.delete(name)
        report(f"OMSimulator: {SSP.name} imported and simulated", status,
               None if status.startswith("ok / ok / ok") else False)
        if not status.startswith("ok"):
            print("  " + " | ".join(m for m in oms.messages if m.startswith("error"))[:600])
        else:
            oms_step_steer(oms)

    if python_path:
        sys.path.insert(0, python_path)
        try:
            from OMSimulator import FMU as OmsFMU  # noqa: N811
            for fmu in (FMU, FMU3, ROOT / "target" / "fmu" / "SingleTrackCar.fmu"):
                loaded = OmsFMU(str(fmu))
                report(f"OMSimulator Python API: FMU('{fmu.name}')",
                       f"FMI {loaded.fmiVersion}, {len(loaded.variables)} variables, {len(loaded.states)} states: "
                       f"{[s.name for s in loaded.states][:3]}...")
        except Exception as error:  # noqa: BLE001 - the finding is the exception
            report("OMSimulator Python API", f"{type(error).__name__}: {error}", False)
        if SSP.exists():  # as OMSimulatorPython3 SteeringCar.ssp does it
            try:
                from OMSimulator import SSP as OmsSSP

                model = OmsSSP(str(SSP)).instantiate()
                model.setResultFile(str(folder / "SteeringCar.csv"))
                model.initialize()
                model.simulate()
                model.terminate()
                model.delete()
                report(f"OMSimulator Python API: {SSP.name} simulated",
                       f"result file {(folder / 'SteeringCar.csv').stat().st_size} bytes")
            except Exception as error:  # noqa: BLE001
                report(f"OMSimulator Python API: {SSP.name}", f"{type(error).__name__}: {error}", False)


def oms_step_steer(oms: OMS) -> None:
    """SteeringCar.ssp's manual system (its default SSD) in OMSimulator: the harness's step steer
    (straight for 0.5 s, the angle ramped in 0.1 s, held to 8.6 s), the angle set before each step,
    values only; the steady lateral acceleration, yaw rate and steering-wheel torque (means over
    the harness's window) against the harness's own loop of the same FMUs."""
    sys.path.insert(0, str(ROOT / "harness" / "src"))
    from steering_harness.manoeuvres import STEADY_WINDOW, step_steer

    _, indices = step_steer(FMU)
    angle, before, ramp, stop = indices.steering_wheel_angle, 0.5, 0.1, 8.6
    with zipfile.ZipFile(SSP) as archive:
        system = archive.read("SystemStructure.ssd").decode().split("<ssd:System", 1)[1].split('name="', 1)[1].split('"', 1)[0]
    cref = ctypes.c_char_p()
    assert OMS.STATUS[oms.lib.oms_importFile(str(SSP).encode(), ctypes.byref(cref))] == "ok", oms.messages
    name = cref.value.decode()
    steering, car = f"{name}.{system}.steering.", f"{name}.{system}.car."
    oms("oms_setResultFile", name, "", 0)
    oms("oms_setStopTime", name, stop)
    statuses = {oms("oms_instantiate", name), oms("oms_initialize", name)}
    columns = ("vehicle.lateralAcceleration", "vehicle.yawRate", "steeringWheel.torque")
    rows = []
    for k in range(1, round(stop / H) + 1):
        t = k * H
        oms("oms_setReal", steering + "driver.steeringWheelAngle", angle * min(max((t - before) / ramp, 0.0), 1.0))
        statuses.add(oms("oms_stepUntil", name, t))
        if t >= stop - STEADY_WINDOW + 1e-9:
            rows.append([oms.get_real(car + columns[0]), oms.get_real(car + columns[1]), oms.get_real(steering + columns[2])])
    oms.delete(name)
    steady = np.mean(np.array(rows), axis=0)
    expected = (indices.lateral_acceleration, indices.yaw_rate, indices.steering_wheel_torque)
    relative = [abs(g / e - 1.0) for g, e in zip(steady, expected)]
    report(f"OMSimulator: {SSP.name} step steer (values only) against the harness's loop, steady "
           + ", ".join(columns), f"{', '.join(f'{g:.9g}' for g in steady)}; relative {', '.join(f'{r:.1e}' for r in relative)}"
           f" (calls: {' / '.join(sorted(statuses))})", statuses == {"ok"} and max(relative) < 1e-6)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmusim", help="the fmusim program")
    parser.add_argument("--omsimulator", help="libOMSimulator.so")
    parser.add_argument("--omsimulator-python", help="the folder that holds OMSimulator's Python package")
    arguments = parser.parse_args()
    if not (arguments.fmusim or arguments.omsimulator):
        parser.error("nothing to measure: give --fmusim, --omsimulator or both")
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        logged = logged_copy(FMU, folder)
        log = CallLog(folder)
        if arguments.fmusim:
            measure_fmusim(arguments.fmusim, logged, folder, log)
        if arguments.omsimulator:
            measure_omsimulator(arguments.omsimulator, arguments.omsimulator_python, logged, folder, log)
    if failures:
        print(f"{len(failures)} unexpected: {', '.join(failures)}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
