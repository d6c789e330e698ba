"""Bad arguments fail at once, with a message that names the argument and says why."""

import math
import time
import zipfile

import pytest

from steering_harness import constant_radius, released_steering, steer_release, swept_sine
from steering_harness.vehicle import Vehicle

QUICK = 2.0
"""Seconds within which a refusal must come (nothing is simulated)."""


def _refused(exception, match, function, *args, **kwargs):
    began = time.perf_counter()
    with pytest.raises(exception, match=match):
        function(*args, **kwargs)
    assert time.perf_counter() - began < QUICK


@pytest.mark.parametrize("manoeuvre", [swept_sine, steer_release, released_steering])
@pytest.mark.parametrize("speed", [-10.0, 0.0, math.nan])
def test_speed_must_be_a_forward_speed(fmu_path, manoeuvre, speed):
    _refused(ValueError, r"speed = .* refused", manoeuvre, fmu_path, speed=speed)


@pytest.mark.parametrize("radius", [0.0, -50.0, math.inf])
def test_radius_must_be_positive(fmu_path, radius):
    _refused(ValueError, r"radius = .* refused", constant_radius, fmu_path, radius=radius)


def test_a_band_the_run_is_too_short_to_resolve(fmu_path):
    _refused(ValueError, r"frequency_band = \(0\.2, 2\.0\) Hz cannot be resolved", swept_sine, fmu_path,
             sweep_duration=10.0, lead_in_cycles=1, lead_out_cycles=0, tail=1.0)
    _refused(ValueError, r"frequency_band", swept_sine, fmu_path, frequency_band=(2.0, 0.2))
    _refused(ValueError, r"delay_frequency", swept_sine, fmu_path, frequency_band=(0.2, 0.8))


def test_a_missing_fmu(tmp_path):
    missing = tmp_path / "nothing.fmu"
    for manoeuvre in (swept_sine, constant_radius, steer_release):
        _refused(FileNotFoundError, r"fmu_path = .*nothing\.fmu.*no such file", manoeuvre, missing)


def test_broken_fmus(tmp_path):
    not_zip = tmp_path / "text.fmu"
    not_zip.write_text("not an archive")
    _refused(ValueError, r"fmu_path = .*not a zip archive", swept_sine, not_zip)
    no_description = tmp_path / "empty.fmu"
    with zipfile.ZipFile(no_description, "w") as z:
        z.writestr("readme.txt", "nothing here")
    _refused(ValueError, r"fmu_path = .*broken FMU.*modelDescription", constant_radius, no_description)


def test_an_fmu_without_a_binary(tmp_path, fmu_path):
    stripped = tmp_path / "stripped.fmu"
    with zipfile.ZipFile(fmu_path) as source, zipfile.ZipFile(stripped, "w") as target:
        for name in source.namelist():
            if not name.startswith("binaries/"):
                target.writestr(name, source.read(name))
    _refused(ValueError, r"fmu_path = .*no binaries/", steer_release, stripped)


def test_steering_parameters_are_checked(fmu_path):
    _refused(ValueError, r"'gear\.stifness' is not a parameter", steer_release, fmu_path,
             steering_parameters={"gear.stifness": 100.0})
    _refused(ValueError, r"cardan\.bendAngle1", steer_release, fmu_path,
             steering_parameters={"cardan.bendAngle1": math.radians(95.0)})


def test_other_arguments_are_named(fmu_path):
    _refused(ValueError, "mass", Vehicle, mass=-5.0)
    _refused(ValueError, "gradient_range", constant_radius, fmu_path, gradient_range=(0.1, 9.0))
    _refused(ValueError, "after_release", steer_release, fmu_path, after_release=0.5)
    _refused(ValueError, "step_size", swept_sine, fmu_path, step_size=-1e-3)
