"""Free control: the theory's critical speed against the released steering in the FMU.

With a heavy, lightly damped steering (steering-wheel inertia 0.15 kg.m2, almost no
damping) the released steering's oscillation, coupled with the car's yaw through the
aligning moments, loses its damping above about 81 km/h. The FMU runs in torque mode with
zero torque from a 2 deg start; the growth rate of the steering-wheel oscillation must
have the sign the theory predicts, below and above the critical speed.
"""

import math

import pytest

from steering_harness import released_steering
from steering_harness import theory as th
from steering_harness.fmu import read_steering_constants
from steering_harness.vehicle import Vehicle

CAR = Vehicle()
HEAVY_LIGHTLY_DAMPED = {
    "cardan.bendAngle1": 0.0, "cardan.bendAngle2": 0.0,
    "steeringWheel.inertia": 0.15, "steeringWheel.damping": 0.005,
    "rack.damping": 50.0, "gear.damping": 0.01, "gear.stiffness": 2000.0,
}


@pytest.fixture(scope="module")
def critical(fmu_path):
    steering = read_steering_constants(fmu_path, HEAVY_LIGHTLY_DAMPED)
    rigid = th.free_control_critical_speed(CAR, steering, rigid=True)
    full = th.free_control_critical_speed(CAR, steering, rigid=False)
    return steering, rigid, full


def test_a_critical_speed_exists_and_both_models_agree(critical):
    _, rigid, full = critical
    assert rigid is not None and full is not None
    assert rigid == pytest.approx(full, rel=0.02)


@pytest.mark.parametrize("share", [0.8, 1.2])
def test_released_steering_decays_below_and_diverges_above(fmu_path, critical, share):
    steering, _, full = critical
    speed = share * full
    _, indices = released_steering(fmu_path, speed=speed, steering_wheel_angle=math.radians(2.0), duration=6.0,
                                   steering_parameters=HEAVY_LIGHTLY_DAMPED)
    predicted = th.free_control_eigenvalues(speed, CAR, steering, rigid=False)[0]
    assert (indices.growth_rate > 0) == (share > 1), indices
    assert (predicted.real > 0) == (share > 1)
    assert indices.growth_rate == pytest.approx(predicted.real, abs=0.05)
    assert indices.frequency == pytest.approx(abs(predicted.imag) / (2 * math.pi), rel=0.01)


def test_default_steering_is_stable_hands_off(fmu_path, default_release):
    steering = read_steering_constants(fmu_path)
    assert th.free_control_critical_speed(CAR, steering) is None
    assert th.free_control_critical_speed(CAR, steering, rigid=False) is None
    history, indices = default_release
    after = history[history["time"] > indices.release_time + 4.0]
    assert abs(after["vehicle.yawRate"]).max() < 1e-3 * abs(indices.yaw_rate_at_release)
