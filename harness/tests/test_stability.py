"""The modes about rest from the FMU's Model Exchange Jacobian (DESIGN.md 9's rule)."""

import numpy as np
import pytest

from steering_harness import stability
from steering_harness import theory as th
from steering_harness.fmu import SteeringModel, read_steering_constants
from steering_harness.units import from_kmh


@pytest.fixture(scope="module")
def model(fmu_path):
    return SteeringModel(fmu_path)


@pytest.mark.parametrize("preset", ["manual", "column-eps", "pinion-eps", "rack-eps"])
def test_the_exact_jacobian_is_the_difference_jacobian(model, preset):
    parameters = model.parameter_set(preset)
    states, exact = stability.jacobian(model, parameters, speed=10.0)
    differences = stability.difference_jacobian(model, parameters, speed=10.0)
    scale = np.abs(exact).max(axis=1, keepdims=True) + 1e-12
    assert np.max(np.abs(exact - differences) / scale) < 1e-5, states
    assert states[:2] == ["steeringWheel.angle", "steeringWheel.speed"]


def test_the_manual_systems_modes_are_the_free_chain_and_the_gear_mode(model):
    """Hands off with no tyre load the manual chain turns freely: a zero, a real decay, and
    the steering-wheel-on-rack oscillation through the gear compliance, well damped."""
    found = stability.modes(model, {})
    assert len(found.oscillatory) >= 1
    assert min(abs(r) for r in found.real) < 1e-9, "the free rotation"
    assert found.least_decay > stability.LEAST_DECAY
    assert stability.check_rule(model, {}).holds


# --- the linear theory against the FMU's Jacobian --------------------------------------------

EPS = {"assist.gain": 3.0, "assist.referenceSpeed": 15.0, "assist.deadband": 0.0, "assist.maxTorque": 60.0,
       "assist.timeConstant": 0.005, "assist.activeDamping": 0.3, "assist.activeReturn": 2.0,
       "torsionBar.stiffness": 115.0, "torsionBar.damping": 0.05, "column.inertia": 0.03, "column.damping": 0.05,
       "motor.inertia": 4.5e-4, "motor.damping": 3.3e-3, "motor.reduction": 22.0, "motor.gearStiffness": 0.0,
       "torqueSensor.timeConstant": 0.002, "assist.torqueDerivativeTime": 0.01}
"""An assist set explicitly (no preset): lag, sensor filter, derivative term, active damping and return, the rotor."""
NO_ROTOR = {"motor.inertia": 0.0, "motor.damping": 0.0}


def _theory_beside_jacobian(model, parameters, speed):
    states, jacobian = stability.jacobian(model, parameters, speed=speed)
    constants = read_steering_constants(model, {**parameters, **stability.FRICTION_OFF})
    linear = th.linear_steering(speed, constants)
    rows = [states.index(name) for name in linear.states]
    others = [k for k in range(len(states)) if k not in rows]
    return jacobian[np.ix_(rows, rows)], linear.matrix, jacobian[np.ix_(rows, others)]


@pytest.mark.parametrize("location", [0, 1, 2, 3])
@pytest.mark.parametrize("speed", [0.0, 27.0])
def test_the_full_linear_theory_is_the_fmus_jacobian(model, location, speed):
    """linear_steering, built from the bodies and the law (docs/model.md 10 and 12), is the FMU's
    exact Model Exchange Jacobian about rest on the states it models; the states it leaves out
    (the rotor of a rigid gear, which follows its shaft) feed none of them."""
    parameters = {"assist.type": location, "cardan.phaseAngle": 0.5, **(EPS if location else {})}
    found, theory, leak = _theory_beside_jacobian(model, parameters, speed)
    scale = np.abs(found).max(axis=1, keepdims=True)
    assert np.max(np.abs(found - theory) / scale) < 1e-12
    assert not leak.size or np.max(np.abs(leak)) == 0.0


@pytest.mark.parametrize("location", [1, 2, 3])
@pytest.mark.parametrize("rotor", [True, False])
def test_the_rigid_theory_is_the_fmus_steering_mode_with_a_stiff_bar(model, location, rotor):
    """With the torsion bar and the gear stiff (1e5 N.m/rad) and no lag, the FMU's two slowest
    modes are the rigid steering's J s^2 + c s + k = 0 at the wheel (theory.rigid_at_wheel): the
    rotor where its location puts it, the active damping and return, and the steering wheel's
    inertia and damping counted 1 + G n_d times, because hands off the sensor reads the torque
    that accelerates the steering wheel and the assist adds G times it. Without that factor the
    modes are missed by far more than the stiff bar leaves."""
    parameters = {**EPS, "assist.type": location, "assist.timeConstant": 0.0, "torqueSensor.timeConstant": 0.0,
                  "assist.torqueDerivativeTime": 0.0, "assist.activeReturn": 30.0, "torsionBar.stiffness": 1e5,
                  "gear.stiffness": 1e5, "cardan.phaseAngle": 0.5, **({} if rotor else NO_ROTOR)}
    speed = 10.0
    found = stability.modes(model, parameters, speed=speed)
    slow = sorted((z for z in found.eigenvalues if abs(z) > 1e-6), key=abs)[:2]
    constants = read_steering_constants(model, {**parameters, **stability.FRICTION_OFF})
    j, c, k = constants.rigid_at_wheel(speed)
    roots = np.roots([j, c, k])
    assert roots[0].imag != 0.0  # an oscillation: frequency and damping both checked
    miss = max(min(abs(z - r) for z in slow) / abs(r) for r in roots)
    assert miss < 1e-4, (roots, slow)
    # the same without the boost's share of the steering wheel's inertia and damping
    g = constants.assist.boost_slope(speed) * constants.driven_shaft_ratio
    share = g * constants.overall_ratio ** 2
    unboosted = np.roots([j - share * constants.steering_wheel_inertia,
                          c - share * constants.steering_wheel_damping, k])
    assert max(min(abs(z - r) for z in slow) / abs(r) for r in unboosted) > 100 * miss


# --- the presets against DESIGN.md 9's rule ------------------------------------------------

SBW_PRESETS = ["sbw-constant", "sbw-speed", "sbw-yaw-gain"]


@pytest.mark.parametrize("preset", SBW_PRESETS)
def test_the_sbw_presets_keep_the_rule_at_rest(model, preset):
    """DESIGN.md 9's rule, as the EPS presets keep it: about rest at 0, 20 and 100 km/h, friction
    off (the feel's too), every oscillatory mode decays at 5 1/s or faster and no real eigenvalue
    is positive. The least damped, the steering wheel's mode on the torsion bar against the
    hand-wheel column, decays at 6.1 to 6.6 1/s with the presets' twist damping
    (sbw.feelTwistDamping 0.2 N.m.s/rad) and their feel damping 0.3; at 4.6 to 5.0 1/s before
    (and the hand wheel's return mode rang at 4.5 1/s at 20 km/h, sbw-constant), docs/steer-by-wire.md 3b.

    With the feel friction left in, sticking, its 2000 N.m/rad bristle holds the column: the mode
    is then the steering wheel's alone on the bar, (c_sw + c_tb) / (2 J_sw) = 4.4 1/s in the
    one-body sketch, which no torque at the column raises; the twist damping, pushing a column
    held below its own resonance, costs a little there (4.5 to 4.4 1/s) and nothing grows."""
    parameters = model.parameter_set(preset)
    rule = stability.check_rule(model, parameters)
    print(preset, "least decay at rest", rule.least_decay)
    assert rule.holds, rule
    assert min(rule.least_decay) >= 6.0, rule
    bare = stability.check_rule(model, {**parameters, "sbw.feelTwistDamping": 0.0, "sbw.feelDamping": 0.1})
    assert not bare.holds and min(bare.least_decay) < 5.0, bare
    held_off = {k: v for k, v in stability.FRICTION_OFF.items() if k != "sbw.feelFriction"}
    held = stability.check_rule(model, parameters, friction_off=held_off)
    held_bare = stability.check_rule(model, {**parameters, "sbw.feelTwistDamping": 0.0}, friction_off=held_off)
    print(preset, "with the feel friction sticking", held.least_decay, "without the twist damping", held_bare.least_decay)
    p = {**model.parameters, **parameters}
    j, c = p["steeringWheel.inertia"], p["torsionBar.damping"] + p["steeringWheel.damping"]
    assert all(abs(d - c / (2.0 * j)) < 0.1 * c / (2.0 * j) for d in held_bare.least_decay), (held_bare, c / (2.0 * j))
    assert all(a < b for a, b in zip(held.least_decay, held_bare.least_decay)) and min(held.least_decay) > 4.0, held
    assert max(held.largest_real) <= 1e-6, held


def _hand_wheel_two_body(p: dict, twist_damping: float) -> complex:
    """The steering wheel's mode on the torsion bar from the two-body sketch (docs/steer-by-wire.md
    3b), by numpy from the parameters alone: the steering wheel J_sw (its damping c_sw to ground)
    on the bar k_tb, c_tb against the lower column J_c = column.inertia + N^2 motor.inertia (its
    damping column.damping + N^2 motor.damping to ground), which the hand-wheel motor drives
    through the current loop's lag tau with -c_f omega_c + c_tw (omega_sw - omega_c). States
    theta_sw, omega_sw, theta_c, omega_c and the motor's torque at the column."""
    j_sw, n = p["steeringWheel.inertia"], p["motor.reduction"]
    j_c = p["column.inertia"] + n * n * p["motor.inertia"]
    k, c_tb, c_sw = p["torsionBar.stiffness"], p["torsionBar.damping"], p["steeringWheel.damping"]
    c_c, c_f, tau = p["column.damping"] + n * n * p["motor.damping"], p["sbw.feelDamping"], p["assist.timeConstant"]
    a = np.array([[0.0, 1.0, 0.0, 0.0, 0.0],
                  [-k / j_sw, -(c_sw + c_tb) / j_sw, k / j_sw, c_tb / j_sw, 0.0],
                  [0.0, 0.0, 0.0, 1.0, 0.0],
                  [k / j_c, c_tb / j_c, -k / j_c, -(c_tb + c_c) / j_c, 1.0 / j_c],
                  [0.0, twist_damping / tau, 0.0, -(c_f + twist_damping) / tau, -1.0 / tau]])
    (mode,) = [z for z in np.linalg.eigvals(a) if z.imag > 1.0]
    return complex(mode)


@pytest.mark.parametrize("preset", SBW_PRESETS)
def test_the_two_body_sketch_is_the_fmus_least_damped_mode_and_its_twist_damping(model, preset):
    """The FMU's least damped mode (its exact Jacobian) is the two-body sketch's steering wheel on
    the bar against the column within 1 % at standstill and 3 % at 20 and 100 km/h (where the rack
    force's share through the feel adds a little damping), at the preset's twist damping, without
    it and at twice it; and the decay the twist damping adds is the sketch's first-order
    c_tw / (2 J_c) (a damping c_tw J_sw / J_c felt at the wheel) within 10 %."""
    parameters = model.parameter_set(preset)
    p = {**model.parameters, **parameters}
    c_tw = parameters["sbw.feelTwistDamping"]
    j_c = p["column.inertia"] + p["motor.reduction"] ** 2 * p["motor.inertia"]
    assert c_tw > 0.0
    for kmh, within in ((0.0, 0.01), (20.0, 0.03), (100.0, 0.03)):
        decays = {}
        for twist_damping in (0.0, c_tw, 2.0 * c_tw):
            sketch = _hand_wheel_two_body(p, twist_damping)
            found = stability.modes(model, {**parameters, "sbw.feelTwistDamping": twist_damping}, speed=from_kmh(kmh))
            least = max(found.oscillatory, key=lambda z: z.real)
            print(preset, kmh, twist_damping, "FMU", least, "sketch", sketch)
            assert abs(least - sketch) < within * abs(sketch), (kmh, twist_damping, least, sketch)
            decays[twist_damping] = (-least.real, -sketch.real)
        first_order = c_tw / (2.0 * j_c)
        for k in (0, 1):
            assert abs(decays[c_tw][k] - decays[0.0][k] - first_order) < 0.1 * first_order, (kmh, decays, first_order)
            assert abs(decays[2.0 * c_tw][k] - decays[0.0][k] - 2.0 * first_order) < 0.1 * 2.0 * first_order, (kmh, decays)


@pytest.mark.parametrize("preset", ["column-eps", "pinion-eps", "rack-eps"])
def test_every_preset_keeps_the_rule_at_rest_and_stays_stable_under_load(model, preset):
    """About rest at 0, 20 and 100 km/h every oscillatory mode decays at 5 1/s or faster, no real
    eigenvalue is positive; about a loaded rest (150 N.m on each kingpin, where the boost map is
    steep: 8 to 17 N.m of assist per N.m at standstill) nothing grows either. The torque-derivative
    term is what holds the boosted loop: without it the loaded column is unstable at standstill."""
    parameters = model.parameter_set(preset)
    rule = stability.check_rule(model, parameters)
    print(preset, "least decay at rest", rule.least_decay)
    assert rule.holds, rule
    loaded = stability.check_rule(model, parameters, kingpin_moment=-150.0)
    print(preset, "least decay under load", loaded.least_decay)
    assert min(loaded.least_decay) > 3.0 and max(loaded.largest_real) <= 1e-6, loaded
    bare = stability.modes(model, {**parameters, "assist.torqueDerivativeTime": 0.0}, kingpin_moment=-150.0)
    assert bare.least_decay < 0.0, "without the derivative term the boosted loop grows"
