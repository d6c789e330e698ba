"""A first look at the built FMU with fmpy: steer a 1 Hz sine of 30 deg, then let go.

Prints the steering-wheel angle and both wheel angles every 0.25 s. Usage:
    .venv/bin/python scripts/first_look.py target/fmu/SteeringSystem.fmu
"""

import math
import shutil
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def main(path: str) -> None:
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = extract(path)
    try:
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="SteeringSystem", instanceName="look")
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        shown = [vr[n] for n in ("steeringWheel.angle", "wheel.angleLeft", "wheel.angleRight", "steeringWheel.torque")]
        print(f"{'t [s]':>6} {'mode':>6} {'wheel [deg]':>12} {'left [deg]':>11} {'right [deg]':>12} {'torque [N.m]':>13}")
        h, t_release = 1e-3, 2.0
        for k in range(3001):
            t = k * h
            if k == round(t_release / h):
                fmu.setInteger([vr["driver.mode"]], [2])  # hands off
                fmu.setReal([vr["driver.steeringWheelTorque"]], [0.0])
            if t < t_release:
                fmu.setReal([vr["driver.steeringWheelAngle"]], [math.radians(30.0) * math.sin(2 * math.pi * t)])
            if k % 250 == 0:
                sw, left, right, torque = fmu.getReal(shown)
                mode = "angle" if t < t_release else "free"
                print(f"{t:6.2f} {mode:>6} {math.degrees(sw):12.3f} {math.degrees(left):11.4f} "
                      f"{math.degrees(right):12.4f} {torque:13.4f}")
            fmu.doStep(t, h)
        fmu.terminate()
        fmu.freeInstance()
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "target/fmu/SteeringSystem.fmu")
