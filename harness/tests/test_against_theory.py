"""The co-simulated indices against the linear theory.

Neutral universal joints (both bend angles 0) make the shaft ratio exactly 1, so the
on-centre theory applies. Achieved agreement (for the record; the asserts use the issue's
1 % and a tighter bound against the full linear model):

- stiff gear (1e5 N.m/rad): yaw-rate gain at 0.2 Hz 0.005 %, a_y phase at 1 Hz 0.01 %,
  steering-wheel angle gradient 0.05 % from the rigid theory;
- default gear (115 N.m/rad): gain 0.02 %, phase 0.6 %, gradient 0.03 % from the theory
  with C_f,eff; the phase differs by 0.6 % because C_f,eff folds the compliance in
  quasi-statically, while the rack's inertia and dampings add a little lag at 1 Hz, which
  the full linear steering model carries (0.04 % from it).

What is left is the co-simulation itself (kingpin moments held over a step), the
linkage's curvature at the wheel angles reached (about 2 deg) and, on the circle, the
quasi-steady sideslip change of the slowly rising speed.
"""

import numpy as np
import pytest

from steering_harness import indices as ix
from steering_harness import theory as th
from steering_harness.manoeuvres import SWEPT_SINE_SPEED as SPEED
from steering_harness.vehicle import Vehicle

CAR = Vehicle()


def _sweep_theory(steering, cf=None):
    i = steering.overall_ratio
    gain = abs(th.yaw_rate_transfer_function(SPEED, CAR, i, cf).frequency_response(0.2))
    phase = float(np.angle(th.lateral_acceleration_transfer_function(SPEED, CAR, i, cf).frequency_response(1.0)))
    return gain, phase


def test_neutral_joints_give_a_constant_unit_shaft_ratio(stiff_sweep, constants):
    history, _ = stiff_sweep
    np.testing.assert_allclose(history["ratio.shaft"], 1.0, atol=1e-12)
    assert constants["stiff"].shaft_ratio == pytest.approx(1.0, abs=1e-12)


def test_stiff_gear_sweep_matches_rigid_theory(stiff_sweep, constants):
    _, indices = stiff_sweep
    gain, phase = _sweep_theory(constants["stiff"])
    assert indices.yaw_rate_gain == pytest.approx(gain, rel=0.01)
    assert indices.lateral_acceleration_phase == pytest.approx(phase, rel=0.01)
    assert indices.lateral_acceleration_delay == pytest.approx(ix.delay_time(phase, 1.0), rel=0.01)
    # what is achieved, as a guard against regressions
    assert indices.yaw_rate_gain == pytest.approx(gain, rel=1e-3)
    assert indices.lateral_acceleration_phase == pytest.approx(phase, rel=1e-3)


def test_stiff_gear_circle_matches_rigid_theory(stiff_circle, constants):
    _, indices = stiff_circle
    i = constants["stiff"].overall_ratio
    gradient = th.steering_wheel_angle_gradient(CAR, i)
    assert indices.steering_wheel_angle_gradient == pytest.approx(gradient, rel=0.01)
    at_low = th.steady_state_steering_wheel_angle(100.0, indices.gradient_low, CAR, i)
    assert indices.steering_wheel_angle_at_low == pytest.approx(at_low, rel=0.01)


def test_default_gear_sweep_matches_compliance_corrected_theory(compliant_sweep, constants):
    _, indices = compliant_sweep
    steering = constants["compliant"]
    cf_eff = th.effective_front_cornering_stiffness(CAR, steering)
    gain, phase = _sweep_theory(steering, cf_eff)
    assert indices.yaw_rate_gain == pytest.approx(gain, rel=0.01)
    assert indices.lateral_acceleration_phase == pytest.approx(phase, rel=0.01)
    rigid_gain, _ = _sweep_theory(steering)
    assert indices.yaw_rate_gain < 0.9 * rigid_gain  # the compliance matters: 16 % less gain
    r_full, ay_full = th.compliant_angle_input_response(np.array([0.2, 1.0]), SPEED, CAR, steering)
    assert indices.yaw_rate_gain == pytest.approx(abs(r_full[0]), rel=2e-3)
    assert indices.lateral_acceleration_phase == pytest.approx(float(np.angle(ay_full[1])), rel=2e-3)


def test_default_gear_circle_matches_compliance_corrected_theory(compliant_circle, constants):
    _, indices = compliant_circle
    steering = constants["compliant"]
    cf_eff = th.effective_front_cornering_stiffness(CAR, steering)
    gradient = th.steering_wheel_angle_gradient(CAR, steering.overall_ratio, cf_eff)
    assert indices.steering_wheel_angle_gradient == pytest.approx(gradient, rel=0.01)
    rigid = th.steering_wheel_angle_gradient(CAR, steering.overall_ratio)
    assert indices.steering_wheel_angle_gradient > 1.3 * rigid
