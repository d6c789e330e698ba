"""Shared fixtures of the harness tests: the built FMU and the runs several tests read.

The manoeuvre runs are session-scoped: each runs once however many tests look at it.
"""

import pathlib

import pytest

from steering_harness import constant_radius, read_steering_constants, steer_release, swept_sine
from steering_harness.fmu import default_fmu_path

ROOT = pathlib.Path(__file__).resolve().parents[2]

NEUTRAL_JOINTS = {"cardan.bendAngle1": 0.0, "cardan.bendAngle2": 0.0}
STIFF_GEAR = {**NEUTRAL_JOINTS, "gear.stiffness": 1e5}
STIFF_STEP = 2.5e-4
"""A gear of 1e5 N.m/rad puts the rack mode near 6200 rad/s. The FMU shortens its own
internal step for that; the stiff runs also exchange with the car every 0.25 ms, which keeps
the co-simulation's exchange lag at the stiff gear's scale."""

TINY = {
    "swept_sine": {"frequency_band": (0.4, 2.0), "gain_frequency": 0.4, "sweep_duration": 12.0,
                   "lead_out_cycles": 4, "tail": 2.0, "step_size": 2e-3},
    "constant_radius": {"settle_time": 2.0, "speed_rate": 1.0, "step_size": 2e-3},
    "steer_release": {"ramp_time": 1.0, "settle_time": 2.0, "hold_time": 0.5, "after_release": 2.0, "step_size": 2e-3},
}
"""Short, light manoeuvre settings (2 ms steps, about 0.3 s a point) for the sweep machinery's
tests: what they test holds for any settings."""


@pytest.fixture(scope="session")
def fmu_path() -> str:
    path = default_fmu_path(ROOT)
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo build --release` first (make test does)")
    return str(path)


@pytest.fixture(scope="session")
def stiff_sweep(fmu_path):
    return swept_sine(fmu_path, steering_parameters=STIFF_GEAR, step_size=STIFF_STEP)


@pytest.fixture(scope="session")
def stiff_circle(fmu_path):
    return constant_radius(fmu_path, steering_parameters=STIFF_GEAR, step_size=STIFF_STEP)


@pytest.fixture(scope="session")
def compliant_sweep(fmu_path):
    return swept_sine(fmu_path, steering_parameters=NEUTRAL_JOINTS)


@pytest.fixture(scope="session")
def compliant_circle(fmu_path):
    return constant_radius(fmu_path, steering_parameters=NEUTRAL_JOINTS)


@pytest.fixture(scope="session")
def default_sweep(fmu_path):
    return swept_sine(fmu_path)


@pytest.fixture(scope="session")
def default_circle(fmu_path):
    return constant_radius(fmu_path)


@pytest.fixture(scope="session")
def default_release(fmu_path):
    return steer_release(fmu_path)


@pytest.fixture(scope="session")
def constants(fmu_path):
    """On-centre steering constants by parameter set."""
    return {name: read_steering_constants(fmu_path, params)
            for name, params in (("stiff", STIFF_GEAR), ("compliant", NEUTRAL_JOINTS), ("default", {}))}
