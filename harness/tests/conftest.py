"""Shared fixtures of the harness tests: the built FMU and the runs several tests read.

The manoeuvre runs are session-scoped: each runs once however many tests look at it.
"""

import os
import pathlib

import pytest

from steering_harness import constant_radius, read_steering_constants, steer_release, swept_sine

ROOT = pathlib.Path(__file__).resolve().parents[2]

NEUTRAL_JOINTS = {"cardan.bendAngle1": 0.0, "cardan.bendAngle2": 0.0}
STIFF_GEAR = {**NEUTRAL_JOINTS, "gear.stiffness": 1e5}
STIFF_STEP = 2.5e-4
"""A gear of 1e5 N.m/rad puts the rack mode near 6200 rad/s. The FMU shortens its own
internal step for that; the stiff runs also exchange with the car every 0.25 ms, which keeps
the co-simulation's exchange lag at the stiff gear's scale."""


@pytest.fixture(scope="session")
def fmu_path() -> str:
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    path = target / "fmu" / "SteeringSystem.fmu"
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
