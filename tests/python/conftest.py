"""Shared fixtures: the built FMU and its model description."""

import os
import pathlib

import pytest
from fmpy import read_model_description

from featured import CLUTCHED, by_wire_preset, by_wire_start_values, featured_start_values, locations

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def fmu_path() -> str:
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    path = target / "fmu" / "SteeringSystem.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo build --release` first (make test does)")
    return str(path)


@pytest.fixture(scope="session")
def model_description(fmu_path):
    return read_model_description(fmu_path)


@pytest.fixture(scope="session")
def vr(model_description):
    """Value reference by variable name."""
    return {v.name: v.valueReference for v in model_description.modelVariables}


def _beside(fmu_path, name: str) -> str:
    """The archive `name` build.rs packages beside SteeringSystem.fmu."""
    path = pathlib.Path(fmu_path).with_name(name)
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo build --release` first (make test does)")
    return str(path)


@pytest.fixture(scope="session")
def fmu3_path(fmu_path) -> str:
    """The FMI 3.0 .fmu build.rs packages beside the FMI 2.0 one."""
    return _beside(fmu_path, "SteeringSystem-fmi3.fmu")


@pytest.fixture(scope="session")
def car_fmu_path(fmu_path) -> str:
    """SingleTrackCar.fmu, the second FMU build.rs packages around the same binaries."""
    return _beside(fmu_path, "SingleTrackCar.fmu")


@pytest.fixture(scope="session")
def car_model_description(car_fmu_path):
    return read_model_description(car_fmu_path)


@pytest.fixture(scope="session")
def car_vr(car_model_description):
    """The car's value reference by variable name."""
    return {v.name: v.valueReference for v in car_model_description.modelVariables}


@pytest.fixture(scope="session")
def ssp_path(fmu_path) -> str:
    """SteeringCar.ssp, the closed loop of both FMUs build.rs writes beside them."""
    return _beside(fmu_path, "SteeringCar.ssp")


@pytest.fixture(scope="session")
def presets_folder(fmu_path) -> pathlib.Path:
    """target/fmu/presets/: each preset's .ssv beside presets.json."""
    return pathlib.Path(_beside(fmu_path, "presets"))


# The instances a test of a whole-FMU property runs, as start values: the defaults (the
# study's manual steering), every feature on (tests/common/featured.rs), the assist on
# the column ("featured") and on the pinion ("featured-pinion"), and steer-by-wire (the
# preset featured.rs names) with the column cut ("sbw-speed") and with the clutch closed
# mid-run (CLUTCHED: each test closes it at featured.clutch_time, see featured.with_clutch).
VARIANTS = {"defaults": {}, **{"featured" if location == "column" else f"featured-{location}": featured_start_values(location)
                               for location in locations()},
            by_wire_preset(): by_wire_start_values(), CLUTCHED: by_wire_start_values()}


@pytest.fixture(scope="session", params=list(VARIANTS))
def variant(request):
    """(name, start values) of each variant: a test that takes it runs for both."""
    return request.param, dict(VARIANTS[request.param])
