"""Steer-by-wire in the harness (issue 17): the ratio laws in the harness car's steady turns
against their closed forms, law 2's yaw-rate gain, the speed-dependent preset's targets, the
clutch closing mid-turn, and the Integer input that closes it.

The truths are written out here from DESIGN.md 11 and the car's data, not taken from the
harness's own functions: the law's ratio in closed form, the harness car's wheelbase and
understeer gradient ``(m / L) (b / C_f - a / C_r)``, the yaw-rate gain as the steady yaw rate
over the steering-wheel angle.
"""

import json
import math

import numpy as np
import pytest

from steering_harness import SteeringModel
from steering_harness.by_wire import (ClutchClosureIndices, clutch_closure, clutch_closure_indices,
                                      settling_time)
from steering_harness.cli import main
from steering_harness.fmu import FmuError, SteeringInstance, read_steering_constants
from steering_harness.low_speed import full_lock_angle
from steering_harness.manoeuvres import step_steer
from steering_harness.master import CoSimulation
from steering_harness.theory import by_wire_ratio
from steering_harness.units import DEG, from_kmh
from steering_harness.vehicle import Vehicle


@pytest.fixture(scope="module")
def model(fmu_path):
    return SteeringModel(fmu_path)


def preset(model, name):
    return model.presets[name]["values"]


def closed_form_ratio(p, speed):
    """DESIGN.md 11's ratio laws, written out: 0 constant, 1 the smoothstep blend of the ratio
    in speed, 2 V / (K_r (L + K_us V^2)) held to [i_min, i_max]."""
    law = int(p["sbw.ratioLaw"])
    if law == 0:
        return p["sbw.ratio"]
    if law == 1:
        u = (speed - p["sbw.speedLow"]) / (p["sbw.speedHigh"] - p["sbw.speedLow"])
        u = 0.0 if u < 0.0 else 1.0 if u > 1.0 else u
        return p["sbw.ratioLow"] + (p["sbw.ratioHigh"] - p["sbw.ratioLow"]) * (3.0 * u * u - 2.0 * u ** 3)
    free = speed / (p["sbw.yawRateGain"] * (p["sbw.wheelbase"] + p["sbw.understeerGradient"] * speed ** 2))
    return min(max(free, p["sbw.ratioMin"]), p["sbw.ratioMax"])


def steady_turn(model, name, speed, angle, **extra):
    """A steering-wheel angle step held 4 s with the harness car: (indices, last row)."""
    history, indices = step_steer(model, speed=speed, angle=angle, duration=4.0, preset=name, **extra)
    return indices, history[-1]


# --- the laws' steady ratios and law 2's gain --------------------------------------------------

LAW_CASES = [
    ("sbw-constant", 15.0), ("sbw-constant", 33.0),
    ("sbw-speed", 3.0),     # below the blend: sbw.ratioLow
    ("sbw-speed", 12.0),    # inside the blend
    ("sbw-speed", 30.0),    # above it: sbw.ratioHigh
    ("sbw-yaw-gain", 5.0),  # the law's free ratio 5.4 is held at sbw.ratioMin
    ("sbw-yaw-gain", 30.0),
]


@pytest.mark.parametrize("name, speed", LAW_CASES)
def test_each_law_holds_its_closed_form_ratio_in_a_steady_turn(model, name, speed):
    p = preset(model, name)
    expected = closed_form_ratio(p, speed)
    angle = 20.0 * DEG
    indices, last = steady_turn(model, name, speed, angle)
    measured = indices.steering_wheel_angle / indices.wheel_angle_mean
    assert measured == pytest.approx(expected, rel=1e-6), f"{name} at {speed} m/s: {measured} against {expected}"
    assert last["sbw.ratioActual"] == pytest.approx(expected, rel=1e-6)
    assert abs(last["sbw.trackingError"]) < 1e-7, "the rack stands where the law commands it"
    # the drivers' idea of the ratio (theory.by_wire_ratio) is the same closed form
    full = {**model.integer_parameters, **model.parameters, **p}
    assert by_wire_ratio(full, speed) == pytest.approx(expected, rel=1e-12)


def test_the_clamped_case_is_clamped_and_the_blend_case_is_inside_the_blend(model):
    """The cases above test what they say: law 2 at 5 m/s asks for less than sbw.ratioMin, law 1
    at 12 m/s lies strictly between its two ratios."""
    p = preset(model, "sbw-yaw-gain")
    free = 5.0 / (p["sbw.yawRateGain"] * (p["sbw.wheelbase"] + p["sbw.understeerGradient"] * 25.0))
    assert free < p["sbw.ratioMin"] - 1.0
    s = preset(model, "sbw-speed")
    assert s["sbw.ratioLow"] + 0.5 < closed_form_ratio(s, 12.0) < s["sbw.ratioHigh"] - 0.5


def test_the_yaw_gain_preset_is_designed_for_the_harness_car(model):
    """Law 2 keeps the gain only for the car it is written for: the preset's L and K_us are the
    harness car's (K_us = (m / L)(b / C_f - a / C_r) = 3.671e-3 rad per m/s^2)."""
    car, p = Vehicle(), preset(model, "sbw-yaw-gain")
    wheelbase = car.cg_to_front_axle + car.cg_to_rear_axle
    understeer = car.mass / wheelbase * (car.cg_to_rear_axle / car.front_cornering_stiffness
                                         - car.cg_to_front_axle / car.rear_cornering_stiffness)
    assert p["sbw.wheelbase"] == pytest.approx(wheelbase, rel=1e-12)
    assert p["sbw.understeerGradient"] == pytest.approx(understeer, rel=1e-3)


@pytest.mark.parametrize("speed_kmh", [40.0, 80.0, 120.0])
def test_law_2_gives_the_harness_car_its_yaw_rate_gain(model, speed_kmh):
    """The steady yaw rate over the steering-wheel angle in the harness car within 1 % of
    sbw.yawRateGain, the steering wheel set for about 2 m/s^2."""
    gain = preset(model, "sbw-yaw-gain")["sbw.yawRateGain"]
    speed = from_kmh(speed_kmh)
    angle = 2.0 / (speed * gain)
    indices, _ = steady_turn(model, "sbw-yaw-gain", speed, angle)
    assert indices.steady_deviation < 1e-4, "the turn is steady (to far less than the 1 % asked)"
    measured = indices.yaw_rate / indices.steering_wheel_angle
    assert measured == pytest.approx(gain, rel=0.01), f"{speed_kmh} km/h: {measured:.6f} 1/s against {gain} 1/s"


# --- the speed-dependent preset's targets -------------------------------------------------------

def test_sbw_speed_turns_to_full_lock_within_about_one_turn_at_parking_speed(model):
    """From the FMU at standstill: the steering-wheel angle that puts the rack at its travel
    limit each way is within one turn (and the law's: sbw.ratioLow times the mean wheel angle
    there), against the manual system's 1.36 turns."""
    p = model.parameter_set("sbw-speed")
    limit = model.parameters["rack.travelLimit"]
    for side in (1.0, -1.0):
        lock = full_lock_angle(model, p, side=side)
        assert side * lock <= 2.0 * math.pi, f"{lock / DEG:.1f} deg to full lock"
        with SteeringInstance(model, steering_parameters=p, steering_wheel_angle=lock) as instance:
            rack, mean, wheel = instance.get("rack.position", "wheel.angleMean", "steeringWheel.angle")
        assert side * rack == pytest.approx(limit, rel=1e-8)
        assert wheel / mean == pytest.approx(p["sbw.ratioLow"], rel=1e-9)
        sbw_lock = side * lock
    manual = full_lock_angle(model, model.parameter_set("manual"))
    assert manual > 1.3 * 2.0 * math.pi and manual > 1.3 * sbw_lock, f"manual {manual / DEG:.0f} deg, sbw {sbw_lock / DEG:.0f} deg"


def test_sbw_speed_at_motorway_speed_has_the_manual_systems_on_centre_ratio(model):
    """At 120 km/h, a small steady turn: the steering-wheel angle over the mean wheel angle is
    the manual system's on-centre overall ratio (the FMU's ratio.overall at straight ahead)."""
    manual = read_steering_constants(model).overall_ratio
    indices, _ = steady_turn(model, "sbw-speed", from_kmh(120.0), 2.0 * DEG)
    measured = indices.steering_wheel_angle / indices.wheel_angle_mean
    assert measured == pytest.approx(manual, rel=2e-3), f"{measured:.4f} against the manual {manual:.4f}"


# --- the clutch closing mid-turn ---------------------------------------------------------------

SHORT = {"ramp_time": 1.0, "settle_time": 2.0, "hold_time": 1.0, "after_closure": 2.0}


@pytest.fixture(scope="module")
def closure(model):
    return clutch_closure(model, preset="sbw-speed", driver="hold angle", **SHORT)


def test_the_clutch_closes_mid_turn_with_no_jump_in_either_wheel_angle(closure):
    history, indices = closure
    k = int(round(indices.closing_time / (history["time"][1] - history["time"][0])))
    assert indices.lateral_acceleration_before == pytest.approx(4.0, rel=0.02), "mid-turn"
    assert abs(history["sbw.clutchOffset"][k]) > 1e-3, "the clutch did close (the joints took an offset)"
    assert abs(history["sbw.clutchOffset"][k - 1]) == 0.0, "and not before"
    for wheel in ("wheel.angleLeft", "wheel.angleRight", "wheel.angleMean"):
        steps = np.abs(np.diff(history[wheel]))
        closing = steps[k]
        around = max(np.max(steps[k - 100:k]), np.max(steps[k + 1:k + 101]))
        assert closing <= 1.5 * around, f"{wheel}: {closing:.3g} rad in the closing step against {around:.3g}"
    assert indices.wheel_angle_step_at_closing == pytest.approx(np.abs(np.diff(history["wheel.angleMean"]))[k])


def test_after_the_closure_the_hands_hold_what_column_eps_asks(closure):
    """The driver holds the angle: the steering wheel does not move, the torque changes, and
    the transient settles within the run."""
    history, indices = closure
    k = int(round(indices.closing_time / (history["time"][1] - history["time"][0])))
    assert np.ptp(history["steeringWheel.angle"][k:]) < 1e-12
    assert indices.steering_wheel_torque_peak_change != 0.0
    assert indices.settle_time < 1.5
    assert np.all(history["sbw.trackingError"][k + 1:] == 0.0), "no rack loop while clutched"


def test_the_master_sets_integer_inputs_and_refuses_what_is_not_one(model):
    p = model.parameter_set("sbw-speed")
    with CoSimulation(model, speed=10.0, duration=0.01, steering_parameters=p) as sim:
        sim.set_integer_input("sbw.clutch", 1)
        assert sim.instance.get_integer("sbw.clutch") == [1]
        with pytest.raises(ValueError, match="not an Integer input"):
            sim.set_integer_input("driver.mode", 2)
        with pytest.raises(ValueError, match="not an Integer input"):
            sim.set_integer_input("sbw.ratioLaw", 1)
        with pytest.raises(ValueError, match="whole number"):
            sim.set_integer_input("sbw.clutch", 1.0)
        with pytest.raises(FmuError, match="sbw.clutch = 3"):
            sim.set_integer_input("sbw.clutch", 3)


def test_a_mechanical_preset_has_no_clutch_to_close(model):
    with pytest.raises(ValueError, match="not steer-by-wire"):
        clutch_closure(model, preset="column-eps", **SHORT)


def test_the_closure_indices_read_a_known_transient():
    """A made-up record: the yaw rate steps away by a decaying oscillation, the torque by a first
    order; peak changes, final values and settling against their closed forms."""
    h = 1e-3
    t = np.arange(0.0, 6.0, h)
    k = 3000
    tau = t - t[k]
    on = tau >= 0.0
    r = 0.1 + np.where(on, 0.01 * np.exp(-tau / 0.2) * np.sin(2 * math.pi * tau), 0.0)
    torque = 2.0 + np.where(on, 1.5 * (1.0 - np.exp(-tau / 0.1)), 0.0)
    names = ("time", "vehicle.speed", "vehicle.yawRate", "vehicle.lateralAcceleration", "steeringWheel.angle",
             "steeringWheel.torque", "wheel.angleMean", "sbw.clutchOffset")
    history = np.zeros(t.size, dtype=[(n, "f8") for n in names])
    history["time"], history["vehicle.speed"], history["vehicle.yawRate"] = t, 27.0, r
    history["vehicle.lateralAcceleration"], history["steeringWheel.torque"] = 27.0 * r, torque
    history["wheel.angleMean"] = 0.05 + 1e-6 * t
    got = clutch_closure_indices(history, closing_step=k)
    assert isinstance(got, ClutchClosureIndices)
    peak_tau = math.atan(2 * math.pi * 0.2) / (2 * math.pi)  # d/dt e^(-t/T) sin(w t) = 0
    assert got.time_to_yaw_rate_peak == pytest.approx(peak_tau, abs=h)
    assert got.yaw_rate_peak_change == pytest.approx(0.01 * math.exp(-peak_tau / 0.2) * math.sin(2 * math.pi * peak_tau),
                                                     rel=1e-4)
    assert got.steering_wheel_torque_peak == pytest.approx(3.5, abs=1e-6)
    assert got.steering_wheel_torque_peak_change == pytest.approx(1.5, abs=1e-6)
    # the torque is within 5 % of 1.5 N.m of its end after 0.1 ln 20 s
    assert settling_time(t, torque, start=k, before=2.0, final=3.5, floor=0.0) == pytest.approx(0.1 * math.log(20.0), abs=2 * h)
    assert got.wheel_angle_step_at_closing == pytest.approx(1e-9, rel=1e-6)


def test_the_clutch_closure_subcommand_prints_its_indices(fmu_path, capsys, tmp_path):
    plot = tmp_path / "clutch.png"
    assert main(["clutch-closure", "--fmu", fmu_path, "--driver", "torque", "--after-closure", "2", "--quiet",
                 "--json", "--plot", str(plot)]) == 0
    indices = json.loads(capsys.readouterr().out)
    assert indices["driver_mode"]["value"] == 2.0 and indices["clutch_offset"]["value"] != 0.0
    assert plot.stat().st_size > 10_000
    assert main(["clutch-closure", "--fmu", fmu_path, "--preset", "manual", "--quiet"]) == 2
    assert "not steer-by-wire" in capsys.readouterr().err


# --- the presets' feel against issue 16's targets (DESIGN.md 9) --------------------------------

@pytest.fixture(scope="module")
def sbw_feel(model):
    from steering_harness.feel import feel_figures
    return feel_figures(model, presets=["sbw-constant", "sbw-speed", "sbw-yaw-gain"])


@pytest.mark.parametrize("name", ["sbw-constant", "sbw-speed", "sbw-yaw-gain"])
def test_each_sbw_preset_feels_like_a_production_car_at_speed_and_returns(sbw_feel, name):
    """Measured with the harness car (feel.feel_figures, as the EPS presets' figures): torque at
    0.3 g and 100 km/h 3 to 6 N.m, weave torque at 0 g 0.5 to 1.5 N.m, released at 20 km/h from
    90 deg back within 15 deg in 3 s. Before the presets' feel was tuned: 2.1 N.m weave torque,
    and the released wheel stopped at 21 to 30 deg."""
    f = sbw_feel[name]
    print(name, {k: round(v, 4) for k, v in f.items()})
    assert 3.0 <= f["torque_at_0_3g"] <= 6.0, f
    assert 0.5 <= f["weave_torque_at_0g"] <= 1.5, f
    assert abs(f["return_angle_at_3s"]) < 15.0 * DEG and f["return_time_to_15deg"] < 3.0, f


@pytest.mark.parametrize("name", ["sbw-constant", "sbw-speed", "sbw-yaw-gain"])
def test_each_sbw_presets_parking_is_under_the_target_with_the_motor_in_its_envelope(model, sbw_feel, name):
    """Parking at standstill to full lock at 90 deg/s under 6 N.m, the hand-wheel motor inside its
    envelope (docs/steer-by-wire.md 3a). With the column-EPS motor's 22:1 the hand-wheel motor's
    own rotor (its damping and inertia through N^2) cost 7.1 N.m with the feel law off; the
    presets' 11:1 motor costs a quarter of that, which the bare run shows: with the feel off the
    driver turns only the hand wheel, the column and that rotor."""
    from steering_harness.low_speed import parking
    from steering_harness.vehicle import LOW_SPEED_CAR
    f = sbw_feel[name]
    _, bare = parking(model, vehicle=LOW_SPEED_CAR, preset=name, steering_parameters={
        "sbw.feelGain": 0.0, "sbw.feelFriction": 0.0, "sbw.feelDamping": 0.0, "sbw.feelStiffness": 0.0,
        "sbw.feelTwistDamping": 0.0})
    print(name, "parking", f["parking_peak_torque"], "with the feel off", bare.peak_torque)
    assert f["parking_peak_torque"] < 6.0, f
    assert bare.peak_torque < 0.3 * 7.1 + 0.5      # a quarter of the 22:1 motor's drag, and the wheel's own
    assert f["parking_peak_torque"] > bare.peak_torque   # the feel does add the rack's share
    p = preset(model, name)
    assert p["motor.reduction"] == 11.0
    assert f["motor_peak_torque"] < p["motor.peakTorque"]
    assert f["motor_peak_speed"] < p.get("motor.cornerSpeed", model.parameters["motor.cornerSpeed"]), f
    assert p["sbw.feelStiffness"] == 0.0 and p["sbw.feelActiveReturn"] > 0.0
