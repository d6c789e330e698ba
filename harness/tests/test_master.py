"""The co-simulation master: record layout, feedthrough alignment, input derivatives, the step-size guard."""

import math

import numpy as np
import pytest

from steering_harness import CoSimulation
from steering_harness.drivers import HandsOff, OpenLoop
from steering_harness.fmu import TORQUE_MODE
from steering_harness.vehicle import Vehicle


def test_row_k_holds_the_inputs_and_outputs_of_t_k(fmu_path):
    steps = 200
    angle = 0.2 * np.sin(2 * np.pi * 1.0 * np.arange(steps) * 1e-3)
    with CoSimulation(fmu_path, speed=20.0, duration=steps * 1e-3) as sim:
        sim.advance(steps, OpenLoop(angle, 1e-3))
        history = sim.history()
    assert history.size == steps
    np.testing.assert_allclose(history["time"], np.arange(steps) * 1e-3)
    # the steering-wheel angle output (direct feedthrough) is the angle set at that point
    np.testing.assert_array_equal(history["steeringWheel.angle"], angle)
    # the rack force the FMU reports is the virtual work of the kingpin moments set at that point
    expected = (history["kingpin.momentLeft"] + history["kingpin.momentRight"]) * history["ratio.linkage"]
    np.testing.assert_allclose(history["rack.force"], expected, rtol=0.02, atol=1e-9)


def test_advance_refuses_to_overrun_the_record(fmu_path):
    with CoSimulation(fmu_path, speed=20.0, duration=0.01) as sim:
        sim.advance(10, OpenLoop(np.zeros(10), 1e-3))
        with pytest.raises(ValueError, match="steps"):
            sim.advance(1, OpenLoop(np.zeros(11), 1e-3))


def test_a_stiff_gear_runs_at_the_default_step(fmu_path):
    """A gear 870 times stiffer than the default puts the rack mode near 6000 rad/s; the FMU
    shortens its internal step for it, so a 1 ms exchange stays stable and the pinion
    follows the output shaft within the small windup the stiff gear allows."""
    t = np.arange(1000) * 1e-3
    with CoSimulation(fmu_path, speed=20.0, duration=1.0, steering_parameters={"gear.stiffness": 1e5}) as sim:
        sim.advance(1000, OpenLoop(math.radians(20.0) * np.sin(2 * math.pi * t), 1e-3))
        history = sim.history()
    assert np.all(np.isfinite(history["wheel.angleLeft"]))
    # After the start (the first step has no input history, so the wheel jumps once),
    # the gear winds up by at most T_g / k_g of a rack that merely follows.
    windup = (history["cardan.outputAngle"] - history["pinion.angle"])[history["time"] > 0.1]
    assert np.max(np.abs(windup)) < 1e-4


def test_torque_mode_from_a_turned_wheel_returns_to_centre(fmu_path):
    with CoSimulation(fmu_path, speed=15.0, duration=3.0, mode=TORQUE_MODE,
                      steering_wheel_angle=math.radians(10.0)) as sim:
        sim.advance(3000, HandsOff())
        history = sim.history()
    assert history["steeringWheel.angle"][0] == pytest.approx(math.radians(10.0))
    assert abs(history["steeringWheel.angle"][-1]) < math.radians(0.5)
    np.testing.assert_array_equal(history["steeringWheel.torque"], 0.0)


def test_open_loop_rates_are_the_first_order_hold_to_the_next_sample():
    driver = OpenLoop([0.0, 0.01, 0.03, 0.03], 0.01)
    commands = np.array([driver.command(k, 0.01 * k, 0.0, 0.0) for k in range(4)])
    np.testing.assert_allclose(commands, [(0.0, 1.0), (0.01, 2.0), (0.03, 0.0), (0.03, 0.0)], atol=1e-12)
    assert HandsOff().command(0, 0.0, 0.0, 0.0) == (0.0, 0.0)


def test_the_master_sends_the_drivers_rate_as_the_input_derivative(fmu_path):
    """A ramp at 10 ms steps: the FMU reports the rate the master sent as the steering-wheel
    speed, the ramp's end is reached at the end of its last step and never passed."""
    h = 0.01
    t = np.arange(31) * h
    angle = np.minimum(t, 0.2)
    with CoSimulation(fmu_path, speed=20.0, duration=0.3, step_size=h) as sim:
        sim.advance(30, OpenLoop(angle, h))
        history = sim.history()
    np.testing.assert_allclose(history["steeringWheel.speed"], np.where(t[:30] < 0.2 - 1e-9, 1.0, 0.0), atol=1e-12)
    np.testing.assert_allclose(history["steeringWheel.angle"], angle[:30], atol=1e-15)
    assert history["steeringWheel.angle"].max() <= 0.2


def test_the_master_refuses_steps_above_its_limit(fmu_path):
    with pytest.raises(ValueError, match=r"step_size = 0.11 s is refused: the communication step must lie in \(0, 0.1\] s"):
        CoSimulation(fmu_path, speed=20.0, duration=1.0, step_size=0.11)


def test_the_loop_uses_the_vehicles_one_tyre_model(fmu_path):
    """Lateral acceleration and kingpin moments recorded by the hot loop are the vehicle
    model's own, evaluated on the recorded state and wheel angles."""
    steps, car = 500, Vehicle()
    angle = 0.3 * np.sin(2 * np.pi * 0.8 * np.arange(steps + 1) * 1e-3)
    with CoSimulation(fmu_path, speed=25.0, duration=steps * 1e-3, vehicle=car) as sim:
        sim.advance(steps, OpenLoop(angle, 1e-3))
        h = sim.history()
    state = (h["vehicle.lateralVelocity"], h["vehicle.yawRate"], h["wheel.angleLeft"], h["wheel.angleRight"], 25.0)
    np.testing.assert_allclose(h["vehicle.lateralAcceleration"], car.lateral_acceleration(*state), rtol=1e-12, atol=1e-12)
    left, right = car.kingpin_moments(*state)
    np.testing.assert_allclose(h["kingpin.momentLeft"], left, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(h["kingpin.momentRight"], right, rtol=1e-12, atol=1e-12)
