"""The examples under examples/ run against the built FMU, so they cannot rot."""

import importlib.util
import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "step_and_release.py"


@pytest.fixture(scope="module")
def step_and_release():
    spec = importlib.util.spec_from_file_location("step_and_release", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_step_and_release_runs_and_writes_its_plot(fmu_path, tmp_path):
    png = tmp_path / "step_and_release.png"
    run = subprocess.run([sys.executable, str(EXAMPLE), str(png), "--fmu", fmu_path],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 30_000, "a plot of five panels, not an empty figure"
    assert "wrote" in run.stdout


def test_step_and_release_is_physical(fmu_path, step_and_release):
    h = step_and_release.simulate(fmu_path)
    t, r, sw = h["time"], h["yawRate"], h["steeringWheelAngle"]
    release = h["release_at"]
    held = (t > 3.5) & (t < release)
    # A left step (positive angle) turns the car left: positive yaw rate and lateral
    # acceleration, both wheels steered left, and the driver twists left to hold it.
    assert np.all(r[held] > math.radians(5.0))
    assert np.all(h["lateralAcceleration"][held] > 2.0)
    assert np.all(h["wheelAngleLeft"][held] > 0.0) and np.all(h["wheelAngleRight"][held] > 0.0)
    assert np.all(h["steeringWheelTorque"][held] > 0.0)
    # Steady before the release: the yaw rate no longer changes.
    assert np.ptp(r[held]) < 0.02 * r[held].mean()
    # Aligning moments push the wheels back (negative kingpin moments in a left turn) ...
    assert np.all(h["kingpinMomentLeft"][held] < 0.0) and np.all(h["kingpinMomentRight"][held] < 0.0)
    # ... so hands off, the steering wheel returns to centre and the car to straight running.
    assert np.all(h["steeringWheelTorque"][t > release + 1e-9] == 0.0)
    assert abs(sw[-1]) < math.radians(1.0) and abs(r[-1]) < math.radians(0.5)
    assert abs(sw[t > release + 3.0]).max() < 0.1 * sw[held].mean()
