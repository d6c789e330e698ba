"""The single-track car: exact discretisation, signs, parameter checks."""

import math

import numpy as np
import pytest

from steering_harness.vehicle import Vehicle, matrix_exponential


def test_series_discretisation_equals_the_matrix_exponential():
    car = Vehicle()
    for speed in (0.5, 5.0, 22.2, 60.0):
        for step in (1e-4, 1e-3, 1e-2, 0.2):
            a, b = car.discretise(speed, step), car.discretise_by_exponential(speed, step)
            np.testing.assert_allclose(a.transition, b.transition, rtol=1e-13, atol=1e-15)
            np.testing.assert_allclose(a.input_start, b.input_start, rtol=1e-12, atol=1e-18)
            np.testing.assert_allclose(a.input_end, b.input_end, rtol=1e-12, atol=1e-18)


def test_matrix_exponential_of_a_rotation():
    w = 3.0
    e = matrix_exponential(np.array([[0.0, -w], [w, 0.0]]))
    np.testing.assert_allclose(e, [[math.cos(w), -math.sin(w)], [math.sin(w), math.cos(w)]], atol=1e-14)


def test_discretisation_matches_fine_rk4_with_a_ramped_wheel_angle():
    """The first-order hold is exact: compare one 10 ms step with 10 000 RK4 substeps."""
    car, speed, h = Vehicle(), 20.0, 1e-2
    a_matrix, b_vector = car.state_space(speed)
    x0, u0, u1 = np.array([0.1, -0.05]), 0.01, 0.03
    d = car.discretise(speed, h)
    exact = d.transition @ x0 + d.input_start * u0 + d.input_end * u1

    def f(t, x):
        return a_matrix @ x + b_vector * (u0 + (u1 - u0) * t / h)

    x, n = x0.copy(), 10000
    dt = h / n
    for k in range(n):
        t = k * dt
        k1 = f(t, x)
        k2 = f(t + dt / 2, x + dt / 2 * k1)
        k3 = f(t + dt / 2, x + dt / 2 * k2)
        k4 = f(t + dt, x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    np.testing.assert_allclose(exact, x, rtol=1e-12)


def test_steady_state_is_the_textbook_single_track():
    """x_ss = -A^-1 B delta gives r = V / (L (1 + K V^2)) delta."""
    car, speed = Vehicle(), 25.0
    a_matrix, b_vector = car.state_space(speed)
    vy, r = -np.linalg.solve(a_matrix, b_vector)
    length = car.wheelbase
    k = car.mass / length ** 2 * (car.cg_to_rear_axle / car.front_cornering_stiffness
                                  - car.cg_to_front_axle / car.rear_cornering_stiffness)
    assert r == pytest.approx(speed / (length * (1 + k * speed ** 2)), rel=1e-12)


def test_a_left_steer_pushes_left_and_the_tyres_resist_the_steer():
    car = Vehicle()
    left, right = car.front_tyre_forces(0.0, 0.0, 0.02, 0.018, 20.0)
    assert left > 0 and right > 0
    moment_left, moment_right = car.kingpin_moments(0.0, 0.0, 0.02, 0.018, 20.0)
    assert moment_left < 0 and moment_right < 0
    assert moment_left == pytest.approx(-car.trail * left)
    assert car.lateral_acceleration(0.0, 0.0, 0.02, 0.018, 20.0) > 0
    # a car yawing left with no steer: the front tyres push right, the rear ones left
    assert car.front_tyre_forces(0.0, 0.1, 0.0, 0.0, 20.0)[0] < 0
    assert car.rear_tyre_force(0.0, 0.1, 20.0) > 0


def test_defaults_are_the_study_car():
    car = Vehicle()
    assert car.mass == 1920.25 and car.wheelbase == pytest.approx(2.72)
    assert (car.cg_to_front_axle, car.cg_to_rear_axle, car.yaw_inertia) == (1.20, 1.52, 3000.0)
    assert (car.front_cornering_stiffness, car.rear_cornering_stiffness) == (100e3, 120e3)
    assert car.trail == pytest.approx(0.045)


@pytest.mark.parametrize("name, value", [("mass", -1.0), ("yaw_inertia", 0.0), ("rear_cornering_stiffness", math.nan),
                                         ("cg_to_front_axle", -0.1)])
def test_bad_vehicle_parameters_are_named(name, value):
    with pytest.raises(ValueError, match=name):
        Vehicle(**{name: value})


def test_speed_must_be_forward():
    with pytest.raises(ValueError, match="speed"):
        Vehicle().state_space(-1.0)
