"""SingleTrackCar.fmu's low-speed moments through fmpy (the weight's aligning moment and the tyres'
bore torque, harness/README.md "The car at low speed"): step by step against the harness's own
car (Vehicle.discretise, Vehicle.steering_moments and the low_speed_moments functions), against
the textbook's small-angle formula, passive, at standstill, and with them off the car before
them, bit for bit."""

import hashlib
import math
from dataclasses import replace

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from car_slave import (DISCARD, LOW_SPEED_OUTPUTS, OUTPUTS, Car, car, harness_parameters,  # noqa: F401 (car: a fixture)
                       unzipped)
from steering_harness.vehicle import LOW_SPEED_CAR, Vehicle

OTHER_CAR = replace(LOW_SPEED_CAR, kingpin_inclination=math.radians(14.0), caster_angle=math.radians(7.0),
                    scrub_radius=-0.012, caster_trail=0.035, wheel_radius=0.33, bore_friction=0.8,
                    contact_patch_radius=0.09, bore_stiffness=3000.0, bore_relaxation_length=0.1, mass=1700.0,
                    cg_to_rear_axle=1.4)
"""Every low-speed parameter away from its default (negative scrub radius, more caster, a bigger
wheel, another patch) and another wheel load."""

COLUMNS = ("vehicle.lateralVelocity", "vehicle.yawRate", "vehicle.lateralAcceleration", "kingpin.momentLeft",
           "kingpin.momentRight") + LOW_SPEED_OUTPUTS


def parking_angles(steps, h, amplitude):
    """The wheels swung to ``amplitude`` (rad) and back with a small wiggle on the way (the patches
    unload and reload), apart as by Ackermann: rad at the steps' ends."""
    t = np.arange(steps + 1) * h
    mean = amplitude * np.sin(2 * np.pi * 0.25 * t) + 0.02 * amplitude * np.sin(2 * np.pi * 3.0 * t)
    return mean * 1.08, mean * 0.93


def harness_record(vehicle, speed, h, left, right, derivatives):
    """The harness's car over the wheel angles, the reference: ``Vehicle.discretise`` for (v_y, r)
    (at rest at standstill), ``Vehicle.steering_moments`` for the kingpin moments, ``WeightMoment``
    and ``BorePatch.deflect`` for their parts. With ``derivatives`` each step carries the patches
    along the wheels' turn while rolling, as the master does; without, the wheels are held over the
    step and turn at the next communication point (the patch rolls, then turns)."""
    weight, patch = vehicle.weight_moment(), vehicle.bore_patch()
    d = vehicle.discretise(speed, h) if speed > 0.0 else None
    x, z = np.zeros(2), [0.0, 0.0]
    rows = []
    for k in range(len(left) - 1):
        if not derivatives and k > 0:
            z = [patch.deflect(z[0], left[k] - left[k - 1], 0.0), patch.deflect(z[1], right[k] - right[k - 1], 0.0)]
        moments = vehicle.steering_moments(x[0], x[1], left[k], right[k], speed, z[0], z[1])
        ay = vehicle.lateral_acceleration(x[0], x[1], left[k], right[k], speed) if speed > 0.0 else 0.0
        rows.append((x[0], x[1], ay, *moments, *weight.moments(left[k], right[k]), patch.moment(z[0]), patch.moment(z[1]),
                     z[0], z[1]))
        mean, next_mean = 0.5 * (left[k] + right[k]), 0.5 * (left[k + 1] + right[k + 1])
        if derivatives:
            if d is not None:
                x = d.transition @ x + d.input_start * mean + d.input_end * next_mean
            z = [patch.deflect(z[0], left[k + 1] - left[k], speed * h), patch.deflect(z[1], right[k + 1] - right[k], speed * h)]
        else:
            if d is not None:
                x = d.transition @ x + (d.input_start + d.input_end) * mean
            z = [patch.deflect(z[0], 0.0, speed * h), patch.deflect(z[1], 0.0, speed * h)]
    return np.array(rows)


def fmu_record(car, h, left, right, derivatives):
    """The FMU over the same wheel angles, the same columns."""
    rows = []
    for k in range(len(left) - 1):
        car.set({"wheel.angleLeft": left[k], "wheel.angleRight": right[k]})
        rows.append(car.get(*COLUMNS))
        if derivatives:
            car.rates((left[k + 1] - left[k]) / h, (right[k + 1] - right[k]) / h)
        car.slave.doStep(k * h, h)
    return np.array(rows)


CASES = [(0.0, 0.5), (20.0 / 3.6, 0.4), (100.0 / 3.6, 0.03)]
"""(speed m/s, wheel amplitude rad): parking, the returnability's 20 km/h, the study's 100 km/h."""


@pytest.mark.parametrize("derivatives", [True, False], ids=["first-order hold", "values only"])
@pytest.mark.parametrize("speed,amplitude", CASES, ids=["standstill", "20 km/h", "100 km/h"])
@pytest.mark.parametrize("vehicle", [LOW_SPEED_CAR, OTHER_CAR], ids=["LOW_SPEED_CAR", "other geometry"])
def test_the_fmu_is_the_harness_car_step_by_step(unzipped, car_model_description, car_vr, vehicle, speed, amplitude,
                                                  derivatives):
    """4 s at 1 ms, the wheels swung through the patches' slip and back: every column to rounding
    of its largest value. Measured: at standstill bit for bit, and the car does not move at all;
    at speed the weight's moments and the patches bit for bit without input derivatives and to
    2e-16 with them (the FMU turns the patches by the rate times the step), the lateral motion
    and the kingpin moments to 5e-14 (the two discretisations' rounding, nalgebra's exponential
    against the harness's series)."""
    h, steps = 1e-3, 4000
    left, right = parking_angles(steps, h, amplitude)
    car = Car(unzipped, car_model_description, car_vr, start_values=harness_parameters(vehicle, speed))
    try:
        got = fmu_record(car, h, left, right, derivatives)
    finally:
        car.free()
    expected = harness_record(vehicle, speed, h, left, right, derivatives)
    for j, name in enumerate(COLUMNS):
        scale = np.max(np.abs(expected[:, j]))
        if speed == 0.0 and name.startswith("vehicle."):
            assert scale == 0.0 and np.all(got[:, j] == 0.0), name
            continue
        worst = np.max(np.abs(got[:, j] - expected[:, j])) / scale
        tolerance = 2e-15 if name in LOW_SPEED_OUTPUTS else 2e-13
        assert worst < tolerance, f"{name}: {worst:.3g} of its largest value {scale:.3g}"
    patch = vehicle.bore_patch()
    assert np.max(np.abs(expected[:, COLUMNS.index("tyre.boreDeflectionLeft")])) > (
        0.9 * patch.steady if speed == 0.0 else 1e-4), "the patches twist"


@pytest.mark.parametrize("inclination,scrub", [(12.0, 0.005), (8.0, -0.01), (15.0, 0.02)])
def test_the_weight_moment_is_the_textbook_formula_at_small_angles(car, inclination, scrub):
    """No caster angle, no trail: M = -F_z d sin(sigma) sin(delta), d = (r_s + R_w tan sigma)
    cos sigma, to the share (R_w sin(sigma) cos^2(sigma) / d)(1 - cos delta) that the wheel's
    camber takes off (below 1e-4 at these angles). At standstill it is the whole kingpin moment."""
    sigma = math.radians(inclination)
    car.slave.reset()
    car.slave.setupExperiment(startTime=0.0)
    car.slave.enterInitializationMode()
    car.set({"vehicle.kingpinInclination": sigma, "vehicle.scrubRadius": scrub, "vehicle.casterTrail": 0.0,
             "vehicle.forwardSpeed": 0.0})
    car.slave.exitInitializationMode()
    load, radius = Vehicle().front_wheel_load, Vehicle().wheel_radius
    d = (scrub + radius * math.tan(sigma)) * math.cos(sigma)
    for delta in (0.002, 0.01, 0.03, -0.02):
        car.set({"wheel.angleLeft": delta, "wheel.angleRight": delta})
        left, right, total_left = car.get("kingpin.weightMomentLeft", "kingpin.weightMomentRight", "kingpin.momentLeft")
        textbook = -load * d * math.sin(sigma) * math.sin(delta)
        camber = radius * math.sin(sigma) * math.cos(sigma) ** 2 / d * (1.0 - math.cos(delta))
        assert left == right and total_left == left
        assert 0.0 <= 1.0 - left / textbook <= 1.02 * camber + 1e-15, (delta, left, textbook)


@pytest.mark.parametrize("speed", [0.0, 3.0])
@pytest.mark.parametrize("derivatives", [True, False], ids=["first-order hold", "values only"])
def test_the_bore_patch_is_passive(unzipped, car_model_description, car_vr, speed, derivatives):
    """The energy stored in a patch, k_b z^2 / 2 = M_bore^2 / (2 k_b), never grows by more than
    the work the wheel does on it, -M_bore d delta (trapezoidal over each step), and a patch
    turned back and forth inside its elastic range at standstill gives back all it took."""
    h, steps = 1e-3, 4000
    left, right = parking_angles(steps, h, 0.5)
    car = Car(unzipped, car_model_description, car_vr, start_values=harness_parameters(LOW_SPEED_CAR, speed))
    try:
        rows = []
        for k in range(steps):
            car.set({"wheel.angleLeft": left[k], "wheel.angleRight": right[k]})
            rows.append(car.get("kingpin.boreMomentLeft", "kingpin.boreMomentRight"))
            if derivatives:
                car.rates((left[k + 1] - left[k]) / h, (right[k + 1] - right[k]) / h)
            car.slave.doStep(k * h, h)
    finally:
        car.free()
    moments = np.array(rows)
    stiffness = LOW_SPEED_CAR.bore_stiffness
    energy = moments ** 2 / (2.0 * stiffness)
    turns = np.diff(np.stack([left[:steps], right[:steps]], axis=1), axis=0)
    work = -0.5 * (moments[1:] + moments[:-1]) * turns
    dissipated = work - np.diff(energy, axis=0)
    level = LOW_SPEED_CAR.bore_patch().level
    assert np.min(dissipated) > -1e-9 * level, np.min(dissipated)
    assert np.sum(dissipated) > 10.0, "sliding and rolling take energy out"

    # Elastic at standstill: a small swing returns every joule.
    if speed == 0.0:
        car = Car(unzipped, car_model_description, car_vr, start_values=harness_parameters(LOW_SPEED_CAR, 0.0))
        try:
            angles = 0.05 * np.sin(np.linspace(0.0, 4.0 * np.pi, 401))
            moments = []
            for k, a in enumerate(angles):
                car.set({"wheel.angleLeft": a})
                moments.append(car.get("kingpin.boreMomentLeft")[0])
                car.slave.doStep(k * h, h)
            assert moments[-1] == pytest.approx(-stiffness * angles[-1], abs=1e-12)
            assert np.max(np.abs(moments)) == pytest.approx(stiffness * 0.05, rel=1e-3)
        finally:
            car.free()


def test_at_standstill_the_car_stays_at_rest_and_leaves_it_only_with_speed(car):
    """Speed 0 set before initialisation ends: no lateral motion whatever the wheels do, the
    kingpin moments the weight's and the patches' alone, vehicle.speed 0 for the steering. Tuned
    to 5 m/s the car moves off in straight running; tuned back to 0 while it moves it is refused,
    naming the variable, and nothing changes."""
    car.slave.reset()
    car.slave.setupExperiment(startTime=0.0)
    car.slave.enterInitializationMode()
    car.set(harness_parameters(LOW_SPEED_CAR, 0.0))
    car.slave.exitInitializationMode()
    left, right = parking_angles(1000, 1e-3, 0.5)
    for k in range(1000):
        car.set({"wheel.angleLeft": left[k], "wheel.angleRight": right[k]})
        values = dict(zip(OUTPUTS + LOW_SPEED_OUTPUTS, car.get(*OUTPUTS, *LOW_SPEED_OUTPUTS)))
        for name in ("vehicle.speed", "vehicle.lateralAcceleration", "vehicle.yawRate", "vehicle.sideslipAngle",
                     "vehicle.lateralVelocity"):
            assert values[name] == 0.0, name
        for side in ("Left", "Right"):
            assert values["kingpin.moment" + side] == values["kingpin.weightMoment" + side] + values["kingpin.boreMoment" + side]
        car.slave.doStep(k * 1e-3, 1e-3)
    assert abs(values["kingpin.boreMomentLeft"]) > 0.9 * LOW_SPEED_CAR.bore_patch().level

    car.set({"vehicle.forwardSpeed": 5.0})
    for k in range(1000, 1100):
        car.slave.doStep(k * 1e-3, 1e-3)
    assert abs(car.get("vehicle.yawRate")[0]) > 1e-3, "steered at 5 m/s, the car turns"
    before = car.everything()
    with pytest.raises(FMICallException) as error:
        car.set({"vehicle.forwardSpeed": 0.0})
    assert error.value.status == DISCARD
    assert "vehicle.forwardSpeed = 0 is refused: at standstill the car is at rest, and it moves" in car.last_message()
    assert {n: x.hex() for n, x in car.everything().items()} == {n: x.hex() for n, x in before.items()}


def _study_run(car):
    """A run through the car's old interface: the swept sine at two speeds, with rates and without,
    a tuned speed, cornering stiffness and trail, steps from 1 ms to 0.3 s; every old output
    before and after each step, as hex."""
    rows = []
    t = 0.0
    rng = np.random.default_rng(7)
    segments = [(1e-3, 2000, True, {}), (1e-3, 1000, False, {}), (2.5e-3, 600, True, {"vehicle.forwardSpeed": 20.0}),
                (0.05, 100, True, {"vehicle.frontCorneringStiffness": 80e3, "vehicle.casterTrail": 0.03}),
                (1e-3, 500, False, {"vehicle.forwardSpeed": 35.0, "vehicle.pneumaticTrail": -0.01}), (0.3, 20, True, {})]
    for h, steps, rates, tuned in segments:
        if tuned:
            car.set(tuned)
        for _ in range(steps):
            mean = 0.03 * math.sin(2 * math.pi * (0.3 * t + 0.4 * t * t)) + 0.002 * rng.standard_normal()
            car.set({"wheel.angleLeft": 1.08 * mean, "wheel.angleRight": 0.93 * mean})
            rows.append([x.hex() for x in car.get(*OUTPUTS)])
            if rates:
                car.rates(0.3 * math.cos(t), -0.2 * math.sin(3 * t))
            car.slave.doStep(t, h)
            rows.append([x.hex() for x in car.get(*OUTPUTS)])
            t += h
    return hashlib.sha256("\n".join(" ".join(row) for row in rows).encode()).hexdigest()


STUDY_RUN_DIGEST = "ffb272456ae55d49820ffdc85319121651d1093daed471cdea4041bf4025d70e"
"""`_study_run`'s digest through SingleTrackCar.fmu as it was before the low-speed moments
(commit 4cc6d6c, linux64): with them off the car gives every old output bit for bit."""


def test_with_the_low_speed_moments_off_the_car_is_the_car_before_them(car):
    assert _study_run(car) == STUDY_RUN_DIGEST
