"""Steering feel in the harness (issue 9): presets and the vehicle speed, the on-centre weave, the
joints' ripple with the assist motor's rotor in the loop."""

import json
import math

import numpy as np
import pytest

from steering_harness import SteeringModel
from steering_harness.boost_maps import PRESET_MAPS
from steering_harness.cli import main
from steering_harness.feel import MOTOR_VARIANTS, friction_hysteresis, rotor_ripple, steering_ramp, torque_step
from steering_harness.hardpoints import shaft_ratio
from steering_harness.manoeuvres import steer_release_history, weave
from steering_harness.master import CoSimulation
from steering_harness.units import GRAVITY, from_kmh


@pytest.fixture(scope="module")
def model(fmu_path):
    return SteeringModel(fmu_path)


def test_the_fmu_carries_the_four_presets(model):
    assert {"manual", "column-eps", "pinion-eps", "rack-eps"} <= set(model.presets)
    assert "assist.type" in model.integer_parameters


def test_a_preset_sets_its_values_and_param_overrides_one(model):
    values = model.parameter_set("pinion-eps", {"assist.activeReturn": 2.0})
    assert values["assist.type"] == 2 and isinstance(values["assist.type"], int)
    with CoSimulation(model, speed=from_kmh(80.0), duration=0.01, steering_parameters=values) as sim:
        assert sim.instance.get_integer("assist.type") == [2]
        preset = model.presets["pinion-eps"]["values"]
        reals = [n for n in preset if n not in ("assist.type", "assist.boostTable")]
        got = dict(zip(reals, sim.instance.get(*reals)))
        for name in reals:
            assert got[name] == pytest.approx(2.0 if name == "assist.activeReturn" else preset[name]), name
        table = model.value_references["assist.boostTable"]
        assert sim.instance.slave.getString([table]) == [preset["assist.boostTable"].encode()]
        assert sim.instance.get("vehicle.speed") == [pytest.approx(from_kmh(80.0))]
        sim.set_speed(30.0)
        assert sim.instance.get("vehicle.speed") == [pytest.approx(30.0)]


def test_an_unknown_preset_is_refused_with_the_known_ones(model, fmu_path, capsys):
    with pytest.raises(ValueError, match="column-eps.*manual.*pinion-eps.*rack-eps"):
        model.parameter_set("sporty")
    assert main(["weave", "--fmu", fmu_path, "--preset", "sporty", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "sporty" in err and "column-eps" in err
    with pytest.raises(ValueError, match="Integer"):
        model.check_parameters({"assist.type": 1.5})


def test_a_boost_map_is_a_string_parameter_of_the_harness_too(model, fmu_path, capsys):
    assert model.string_parameters == {"assist.boostTable": "", "sbw.ratioTable": ""}
    map_name = model.presets["column-eps"]["values"]["assist.boostTable"]
    values = model.parameter_set("column-eps")
    assert values["assist.boostTable"] == map_name == "boost/column-eps.csv"
    with CoSimulation(model, speed=from_kmh(80.0), duration=0.01, steering_parameters=values) as sim:
        assert sim.instance.slave.getString([model.value_references["assist.boostTable"]]) == [map_name.encode()]
    with pytest.raises(ValueError, match="String parameter"):
        model.check_parameters({"assist.boostTable": 1.0})
    with pytest.raises(ValueError, match="finite number"):
        model.check_parameters({"assist.gain": "three"})
    with pytest.raises(ValueError, match="refuses the parameter set.*boost/none.csv.*cannot be read"):
        CoSimulation(model, speed=10.0, duration=0.01, steering_parameters={"assist.type": 1, "assist.boostTable": "boost/none.csv"})
    assert main(["weave", "--fmu", fmu_path, "--preset", "column-eps", "--param", "assist.boostTable=boost/none.csv", "--quiet"]) == 2
    assert "boost/none.csv" in capsys.readouterr().err


def test_column_eps_assists_in_a_steady_turn_at_80_kmh(model):
    history, release = steer_release_history(model, preset="column-eps", speed=from_kmh(80.0),
                                             lateral_acceleration=0.3 * GRAVITY, ramp_time=1.0, settle_time=3.0,
                                             hold_time=0.5, after_release=2.0)
    held = history[(history["time"] > release - 0.4) & (history["time"] < release)]
    assert np.all(np.abs(held["assist.torque"]) > 1.0)  # N.m, where the manual system has none
    # the assist is the preset's map at the sensor's torque, less the active return (fully on at
    # 80 km/h, above the reference speed); the map by its formula (boost_maps), which the FMU's
    # bilinear interpolation of the samples meets exactly past the knee
    curve = PRESET_MAPS["column-eps"]
    sensor = np.mean(held["torqueSensor.torque"])
    assert abs(sensor) > curve.knee
    expected = curve.assist(sensor, from_kmh(80.0)) - 4.0 * np.mean(held["column.angle"])
    assert np.mean(held["assist.torque"]) == pytest.approx(expected, rel=0.01)


@pytest.fixture(scope="module")
def weaves(model):
    return {p: weave(model, preset=p) for p in (None, "column-eps")}


def test_weave_reaches_its_lateral_acceleration_and_period(weaves):
    for preset, (history, indices) in weaves.items():
        assert indices.peak_lateral_acceleration == pytest.approx(2.0, rel=0.05), preset
        assert history["time"][-1] == pytest.approx(30.0, abs=0.01)
        assert indices.measured_from == 10.0


def test_weave_friction_and_assist_widen_the_loop_and_lighten_the_gradient(weaves):
    manual, eps = weaves[None][1], weaves["column-eps"][1]
    assert eps.torque_at_zero_ay > manual.torque_at_zero_ay
    assert eps.torque_gradient_at_zero_ay < manual.torque_gradient_at_zero_ay
    assert eps.angle_hysteresis > manual.angle_hysteresis
    # sensitivity ~ the steady a_y per steering-wheel angle of the car: 1/(0.2 .. 0.3 rad per 2 m/s^2)
    assert 5.0 < manual.steering_sensitivity < 12.0


def test_weave_subcommand_prints_json(fmu_path, capsys):
    assert main(["weave", "--fmu", fmu_path, "--preset", "column-eps", "--cycles", "1", "2", "--quiet", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["torque_at_zero_ay"]["unit"] == "N.m" and out["torque_at_zero_ay"]["value"] > 0.5


def test_slow_sweep_hysteresis_is_twice_the_column_friction(model):
    base = friction_hysteresis(model)  # the dampings' share at 2 deg/s
    width = friction_hysteresis(model, steering_parameters={"column.frictionTorque": 0.5})
    assert width - base == pytest.approx(1.0, rel=0.02)


def test_a_hand_torque_step_overshoots_less_with_column_eps(model):
    manual = torque_step(model, speed=from_kmh(100.0), duration=6.0)
    eps = torque_step(model, speed=from_kmh(100.0), duration=6.0, preset="column-eps")
    assert eps["final"] > manual["final"] > 0  # the assist turns the wheel further for the same hand torque
    assert eps["overshoot"] < 0.5 * manual["overshoot"]


# --- the ripple with the motor's rotor in the loop -------------------------------------------

FAST = 2.0 * math.pi
"""A steady 360 deg/s ramp, rad/s."""
ROTOR = 22.0 ** 2 * 4.5e-4
"""N^2 J_m, kg.m2."""
RIGID_COLUMN = {"assist.gain": 0.0, "assist.referenceSpeed": 15.0, "assist.deadband": 0.0, "assist.timeConstant": 0.0,
                "assist.activeDamping": 0.0, "assist.activeReturn": 0.0, "motor.inertia": 4.5e-4, "motor.damping": 0.0,
                "motor.reduction": 22.0, "torsionBar.stiffness": 1e5, "torsionBar.damping": 10.0,
                "column.inertia": 0.03, "cardan.phaseAngle": math.radians(90.0)}
"""Set explicitly: a stiff, well-damped torsion bar (the column follows the prescribed steering
wheel within 1e-4 rad; the column-on-bar mode near 100 Hz is far above the ramp's ripple, 2 to 8 Hz,
and its start transient dies within 0.1 s), no lag, the rotor without damping, phase 90 deg (the
largest fluctuation)."""


def _rotor_torque(model, parameters, angle):
    """N^2 J_m i_u i_u' omega^2: the slope over the angle of the rotor's kinetic energy
    N^2 J_m (i_u omega)^2 / 2 at a steady column speed, from the joints' closed form (hardpoints.py),
    i_u' by central differences."""
    p = {**model.parameters, **parameters}
    b1, b2, delta = p["cardan.bendAngle1"], p["cardan.bendAngle2"], p["cardan.phaseAngle"] - p["cardan.planeAngle"]
    theta = np.asarray(angle) + p["cardan.initialAngle"]
    h = 1e-5
    iu = shaft_ratio(theta, b1, b2, delta)
    slope = (shaft_ratio(theta + h, b1, b2, delta) - shaft_ratio(theta - h, b1, b2, delta)) / (2.0 * h)
    return ROTOR * iu * slope * FAST ** 2, iu


@pytest.mark.parametrize("gain", [0.0, 3.0])
def test_the_rotor_on_the_pinion_asks_the_slope_of_its_kinetic_energy(model, gain):
    """Pinion assist, a steady fast ramp: the steering-wheel torque with the rotor less that without
    it is N^2 J_m i_u i_u' omega^2, of which the driver holds 1 / (1 + G i_u) (the assist boosts
    the bar's torque and acts at the pinion, i_u times at the column)."""
    parameters = {**RIGID_COLUMN, "assist.type": 2, "assist.gain": gain}
    with_rotor = steering_ramp(model, rate=FAST, steering_parameters=parameters)
    without = steering_ramp(model, rate=FAST, steering_parameters={**parameters, "motor.inertia": 0.0})
    angle = with_rotor["steeringWheel.angle"]
    np.testing.assert_array_equal(angle, without["steeringWheel.angle"])
    truth, iu = _rotor_torque(model, parameters, angle)
    felt = truth / (1.0 + gain * iu)
    difference = with_rotor["steeringWheel.torque"] - without["steeringWheel.torque"]
    assert np.max(np.abs(felt)) > 0.5  # N.m: a torque worth testing
    assert np.max(np.abs(difference - felt)) < 0.02 * np.max(np.abs(felt))


def test_the_rotor_on_the_column_asks_nothing_at_a_steady_speed(model):
    """Column assist: the rotor turns with the column at its steady speed, so its inertia adds
    (almost) nothing; the rotor on the pinion asks the full slope."""
    parameters = {**RIGID_COLUMN, "assist.type": 1}
    with_rotor = steering_ramp(model, rate=FAST, steering_parameters=parameters)
    without = steering_ramp(model, rate=FAST, steering_parameters={**parameters, "motor.inertia": 0.0})
    truth, _ = _rotor_torque(model, parameters, with_rotor["steeringWheel.angle"])
    difference = with_rotor["steeringWheel.torque"] - without["steeringWheel.torque"]
    assert np.max(np.abs(difference)) < 0.02 * np.max(np.abs(truth))


def test_the_ripple_table_has_every_case_and_the_rack_side(model):
    """rotor_ripple on one explicitly set pinion assist at one phase: two motor variants on both
    ramps, the rack's ripple from the gear's force, the stops never touched, and the rotor's
    inertia raising the fast ramp's ripple at the steering wheel (not the slow one's)."""
    parameters = {**RIGID_COLUMN, "assist.type": 2, "assist.gain": 3.0, "torsionBar.stiffness": 115.0,
                  "torsionBar.damping": 0.5, "motor.damping": 3.3e-3}
    rows, curves = rotor_ripple(model, presets=(None,), phases=(math.radians(90.0),),
                                variants=MOTOR_VARIANTS[:2], steering_parameters=parameters)
    assert len(rows) == 4 and len(curves) == 4
    by = {(r["motor"], round(r["rate_deg_per_s"])): r for r in rows}
    for row in rows:
        assert row["rack_stop_force_max_N"] == 0.0 and row["rack_ripple_N"] > 0.0
        assert row["loop_decay_per_s"] > 0.0
    slow = by[("rotor", 10)]["steering_wheel_ripple_Nm"] / by[("no rotor inertia", 10)]["steering_wheel_ripple_Nm"]
    fast = by[("rotor", 360)]["steering_wheel_ripple_Nm"] / by[("no rotor inertia", 360)]["steering_wheel_ripple_Nm"]
    assert slow == pytest.approx(1.0, abs=0.02)
    assert fast > 1.5
