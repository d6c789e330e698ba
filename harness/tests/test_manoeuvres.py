"""The manoeuvres' own promises: the driver holds the radius, the sweep is coherent, the
release is bumpless, the signs are ISO 8855, the histories have their columns."""

import math

import numpy as np
import pytest

from steering_harness.manoeuvres import GRAVITY


def test_constant_radius_driver_holds_the_radius_within_one_percent(default_circle, compliant_circle, stiff_circle):
    for history, indices in (default_circle, compliant_circle, stiff_circle):
        ramp = history[history["time"] >= 10.0]
        path_radius = ramp["vehicle.speed"] ** 2 / ramp["vehicle.lateralAcceleration"]
        yaw_radius = ramp["vehicle.speed"] / ramp["vehicle.yawRate"]
        assert np.max(np.abs(path_radius / 100.0 - 1.0)) < 0.01
        assert np.max(np.abs(yaw_radius / 100.0 - 1.0)) < 0.01
        assert indices.radius_deviation_max < 1.0 and indices.yaw_rate_radius_deviation_max < 1.0
        # the whole range: from below 0.05 g to above 0.4 g
        assert ramp["vehicle.lateralAcceleration"].min() < 0.05 * GRAVITY
        assert ramp["vehicle.lateralAcceleration"].max() > 0.4 * GRAVITY


def test_sweep_coherence_is_above_0_9_in_the_band(default_sweep, compliant_sweep, stiff_sweep):
    for _, indices in (default_sweep, compliant_sweep, stiff_sweep):
        c = indices.coherence
        assert c["frequency"][0] == pytest.approx(0.2) and c["frequency"][-1] == pytest.approx(2.0)
        assert c["yawRate"].min() > 0.9 and c["lateralAcceleration"].min() > 0.9
        assert indices.coherence_yaw_rate_min > 0.9 and indices.coherence_lateral_acceleration_min > 0.9


def test_sweep_curve_covers_the_band(default_sweep):
    _, indices = default_sweep
    f = indices.curve["frequency"]
    assert f[0] == pytest.approx(0.2) and f[-1] == pytest.approx(2.0)
    assert np.all(indices.curve["yawRateGain"] > 0)
    assert -90 < indices.lateral_acceleration_phase < 0 and indices.lateral_acceleration_delay > 0


def test_left_turn_signs(default_circle):
    history, _ = default_circle
    late = history[history["time"] > 12.0]
    for column in ("vehicle.yawRate", "vehicle.lateralAcceleration", "wheel.angleLeft", "wheel.angleRight",
                   "steeringWheel.angle", "rack.position", "tyre.forceLeft", "tyre.forceRight", "tyre.forceRear"):
        assert np.all(late[column] > 0), column
    for column in ("kingpin.momentLeft", "kingpin.momentRight"):
        assert np.all(late[column] < 0), column
    # inner (left) wheel steers more: Ackermann
    assert np.all(late["wheel.angleLeft"] > late["wheel.angleRight"])


def test_steer_release_switches_bumplessly(default_release):
    history, indices = default_release
    k = int(np.searchsorted(history["time"], indices.release_time - 1e-9))
    mode = history["driver.mode"]
    assert np.all(mode[:k] == 1) and np.all(mode[k:] == 2)
    angle = history["steeringWheel.angle"]
    before = np.abs(np.diff(angle[k - 100:k])).max()
    assert before < 1e-12  # held still in angle mode
    assert abs(angle[k] - angle[k - 1]) < 1e-4  # no jump at the switch (rad)
    speed = history["steeringWheel.speed"]
    assert abs(speed[k]) < 0.05  # starts from rest: the rate builds up within the first steps
    assert indices.lateral_acceleration_at_release == pytest.approx(4.0, rel=1e-3)
    assert abs(indices.yaw_rate_final) < 1e-3 and indices.yaw_rate_magnitude_ratio > 1.0
    assert indices.yaw_rate_first_peak < 0 < indices.yaw_rate_at_release


def test_history_is_a_structured_array_with_named_columns(default_release):
    history, _ = default_release
    names = history.dtype.names
    for column in ("time", "driver.mode", "vehicle.speed", "wheel.angleLeft", "steeringWheel.torque", "rack.force",
                   "ratio.overall", "vehicle.yawRate", "vehicle.lateralAcceleration", "kingpin.momentLeft",
                   "tyre.slipAngleRear", "vehicle.pathCurvature", "vehicle.positionY"):
        assert column in names
    assert history["time"][1] - history["time"][0] == pytest.approx(1e-3)
    assert np.all(np.isfinite(history.view(np.float64)))


def test_indices_are_small_records(default_sweep, default_circle, default_release):
    for _, indices in (default_sweep, default_circle, default_release):
        rows = indices.rows()
        assert rows and all(isinstance(value, float) and math.isfinite(value) for _, value, _, _ in rows)
        assert all(unit for _, _, unit, _ in rows)
