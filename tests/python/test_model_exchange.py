"""FMI 2.0 Model Exchange through fmpy: its CVode run against the Co-Simulation run.

In torque input with constant inputs the two interfaces integrate the same equations,
one with the FMU's own fourth-order steps at 1 ms, one with CVode at a tight tolerance, so
their wheel angles agree to the Co-Simulation's integration error. In angle input Model
Exchange has no input derivatives: the steering wheel follows the angle input through a
critically damped filter (docs/model.md), whose step response is known in closed form.
"""

import math

import numpy as np
from fmpy import simulate_fmu

from featured import featured_start_values, with_clutch

WHEELS = ["wheel.angleLeft", "wheel.angleRight", "wheel.angleMean"]


def run(fmu_path, fmi_type, start_values, stop_time=1.0, outputs=WHEELS, signal=None):
    options = dict(
        fmi_type=fmi_type,
        start_values=start_values,
        stop_time=stop_time,
        output_interval=1e-3,
        output=outputs,
        input=signal,
    )
    if fmi_type == "ModelExchange":
        options.update(solver="CVode", relative_tolerance=1e-10)
    else:
        options.update(step_size=1e-3)
    return simulate_fmu(fmu_path, **options)


def _after_events(result):
    """The result with one row per time: at an event fmpy records the values before and
    after it at the same time; the last is what the run goes on from."""
    return result[np.r_[np.diff(result["time"]) > 0, True]]


def test_model_exchange_with_cvode_matches_co_simulation_in_torque_input(fmu_path, variant):
    # A steady pull on the steering wheel against aligning moments: the wheels swing out
    # and settle, 1 s of transient through every mode of the system; with the defaults,
    # with every feature on (the featured instance: the assist with its boost map, motor,
    # lash, frictions, sensor filter, variable ratio) and in steer-by-wire (the column cut,
    # and the clutch closed mid-run: a time event in Model Exchange).
    label, start = variant
    signal = with_clutch(label, stop_time=1.0)
    start.update({
        "driver.mode": 2,
        "driver.steeringWheelTorque": 3.0,
        "kingpin.momentLeft": -20.0,
        "kingpin.momentRight": -20.0,
    })
    cs = run(fmu_path, "CoSimulation", start, signal=signal)
    me = _after_events(run(fmu_path, "ModelExchange", start, signal=signal))
    assert len(cs) == len(me)
    np.testing.assert_allclose(me["time"], cs["time"], atol=1e-12)
    moved = max(abs(cs["wheel.angleMean"]))
    assert moved > 0.01, "the wheels must move for the comparison to mean something"
    for name in WHEELS:
        difference = max(abs(me[name] - cs[name]))
        print(f"{label}: {name}: ME (CVode, rtol 1e-10) vs CS (1 ms): {difference:.2e} rad of {moved:.3f} rad")
        assert difference <= 1e-6


def test_model_exchange_matches_co_simulation_into_the_torsion_bar_stop(fmu_path):
    # Every feature on and a 7 N.m pull against 60 N.m per kingpin: the steering wheel runs
    # into the torsion bar's stop (torsionBar.maxTwist 0.05 rad, 5.75 N.m of bar torque) and
    # the bar carries up to 24 N.m. The FMU integrates a stop in contact at up to
    # |h lambda| = 1 (src/model/dynamics/system.rs, MAX_STEP_TIMES_CONTACT: about 1 % per
    # step of the contact, so that a stop never touched costs nothing), here 0.54 at 1 ms: the
    # 1 ms run is off by its contact's integration error, and with the step at a tenth that
    # error goes, faster than second order (RK4 keeps less than its fourth through the stop's
    # kinks), and Co-Simulation meets Model Exchange to the tolerance of the test above.
    label, start = "featured", dict(featured_start_values())
    start.update({
        "driver.mode": 2,
        "driver.steeringWheelTorque": 7.0,
        "kingpin.momentLeft": -60.0,
        "kingpin.momentRight": -60.0,
    })
    outputs = [*WHEELS, "torsionBar.torque"]
    me = run(fmu_path, "ModelExchange", start, outputs=outputs)
    assert max(abs(me["torsionBar.torque"])) > 2 * 115 * 0.05, "the bar must be in its stop"
    differences = {}
    for h in (1e-3, 1e-4):
        cs = simulate_fmu(fmu_path, fmi_type="CoSimulation", start_values=start, stop_time=1.0,
                          output_interval=h, step_size=h, output=outputs)[:: round(1e-3 / h)]
        assert len(cs) == len(me)
        differences[h] = max(max(abs(me[name] - cs[name])) for name in WHEELS)
        bar = max(abs(me["torsionBar.torque"] - cs["torsionBar.torque"]))
        print(f"{label}, into the bar's stop: ME vs CS at {h * 1e3:g} ms: {differences[h]:.2e} rad, bar torque {bar:.3g} N.m")
    assert differences[1e-3] <= 5e-5, "at 1 ms, the contact's integration error"
    assert differences[1e-4] <= min(1e-6, 1e-2 * differences[1e-3]), "a tenth of the step: the error goes"


def test_model_exchange_with_an_assisted_column_matches_co_simulation(fmu_path):
    start = {
        "assist.type": 1,
        "assist.timeConstant": 0.01,
        "driver.mode": 2,
        "driver.steeringWheelTorque": 1.5,
        "kingpin.momentLeft": -20.0,
        "kingpin.momentRight": -20.0,
        "vehicle.speed": 20.0,
    }
    cs = run(fmu_path, "CoSimulation", start)
    me = run(fmu_path, "ModelExchange", start)
    difference = max(abs(me["wheel.angleMean"] - cs["wheel.angleMean"]))
    print(f"column EPS: ME vs CS {difference:.2e} rad")
    assert difference <= 1e-6


def test_angle_input_in_model_exchange_follows_the_filter_closed_form(fmu_path):
    # At rest at 0 rad, the angle input jumps to 0.2 rad at t0 = 0.01 s (two table rows at
    # the same time: fmpy makes it a time event); the steering wheel follows
    # theta(t) = u (1 - (1 + w tau) exp(-w tau)), tau = t - t0, w = 2 pi f.
    f, u, t0 = 200.0, 0.2, 0.01
    signal = np.array(
        [(0.0, 0.0), (t0, 0.0), (t0, u), (1.0, u)],
        dtype=[("time", np.float64), ("driver.steeringWheelAngle", np.float64)],
    )
    me = simulate_fmu(
        fmu_path,
        fmi_type="ModelExchange",
        solver="CVode",
        relative_tolerance=1e-10,
        start_values={"driver.mode": 1, "driver.angleFilterFrequency": f},
        input=signal,
        stop_time=0.05,
        output_interval=1e-4,
        output=["steeringWheel.angle"],
    )
    w = 2 * math.pi * f
    tau = np.maximum(me["time"] - t0, 0.0)
    expected = np.where(me["time"] < t0, 0.0, u * (1 - (1 + w * tau) * np.exp(-w * tau)))
    after = me["time"] > t0 + 1e-9
    assert max(me["steeringWheel.angle"]) > 0.9 * u, "the wheel must follow the step"
    error = max(abs(me["steeringWheel.angle"][after] - expected[after]))
    print(f"filter step response: {error:.2e} rad of {u} rad")
    assert error <= 1e-6
