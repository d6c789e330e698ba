"""Inputs inside a communication step (DESIGN.md 3.1), through fmpy as a host would send them.

A host that sends values only gets the steering-wheel angle ramped from where the wheel is
to the value set, over the step: the rate it cannot send, one step late, never past a
value. A host that sends input derivatives gets the polynomial exactly, for every Real
input (order 1) and the angle (order 2). The truths here are the derivative run itself
(the ramp's torque against it), closed forms of linear inputs through a first-order lag,
and the limit of ever finer held steps.
"""

import math

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from featured import clutch_time

H = 1e-3


@pytest.fixture(scope="module")
def unzipped(fmu_path):
    return extract(fmu_path)


class Host:
    """One Co-Simulation instance and the communication loop of a master."""

    def __init__(self, unzipped, model_description, name, integers=None, reals=None, strings=None):
        self.vr = {v.name: v.valueReference for v in model_description.modelVariables}
        self.slave = FMU2Slave(guid=model_description.guid, unzipDirectory=unzipped, modelIdentifier="SteeringSystem",
                               instanceName=name)
        self.slave.instantiate(loggingOn=False)
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()
        for n, v in (integers or {}).items():
            self.slave.setInteger([self.vr[n]], [v])
        for n, v in (reals or {}).items():
            self.slave.setReal([self.vr[n]], [v])
        for n, v in (strings or {}).items():
            self.slave.setString([self.vr[n]], [v])
        self.slave.exitInitializationMode()
        self.time = 0.0
        self.steps = 0

    def set(self, name, value, rate=None, acceleration=None):
        self.slave.setReal([self.vr[name]], [value])
        if rate is not None:
            self.slave.setRealInputDerivatives([self.vr[name]], [1], [rate])
        if acceleration is not None:
            self.slave.setRealInputDerivatives([self.vr[name]], [2], [acceleration])

    def get(self, *names):
        values = self.slave.getReal([self.vr[n] for n in names])
        return values[0] if len(names) == 1 else values

    def mode(self, mode):
        self.slave.setInteger([self.vr["driver.mode"]], [mode])

    def step(self, h=H):
        self.slave.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.steps += 1
        self.time = self.steps * h

    def free(self):
        self.slave.terminate()
        self.slave.freeInstance()


@pytest.fixture
def host(unzipped, model_description):
    made = []

    def make(name, **kwargs):
        h = Host(unzipped, model_description, name, **kwargs)
        made.append(h)
        return h

    yield make
    for h in made:
        h.free()


def ramp_run(host, name, *, derivatives, steps=1000, rate=0.3, integers=None):
    """A 0.3 rad/s ramp of the steering-wheel angle at 1 ms: (time, angle, torque) after each step."""
    sim = host(name, integers=integers)
    rows = []
    for k in range(steps):
        t = k * H
        sim.set("driver.steeringWheelAngle", rate * t, rate=rate if derivatives else None)
        sim.step()
        rows.append((sim.time, *sim.get("steeringWheel.angle", "steeringWheel.torque", "wheel.angleLeft")))
    return np.array(rows)


def test_the_values_only_ramp_gives_the_torque_of_the_derivative_run_a_step_late(host):
    exact = ramp_run(host, "derivatives", derivatives=True)
    ramped = ramp_run(host, "values", derivatives=False)
    held = ramp_run(host, "held", derivatives=False, integers={"driver.angleInterpolation": 0})
    late = exact[:, 0] > 0.05
    torque = exact[late, 2]
    assert torque.min() > 0.1, "the ramp needs a torque (damping and gear)"
    # The ramp reaches each value one step later: its torque at t is the derivative run's
    # at t - h, within 1 %; holding the angle loses most of it (76 % off at 0.3 rad/s).
    error = np.abs(ramped[late, 2] - exact[np.flatnonzero(late) - 1, 2]) / np.abs(torque)
    assert error.max() < 0.01, f"the ramp's torque is {error.max():.2%} off"
    held_error = np.abs(held[late, 2] - torque) / np.abs(torque)
    assert held_error.mean() > 0.5, "the hold is what the ramp mends"
    # The wheel angle within one step's delay: the ramp's angle at t is the exact one at t - h.
    assert np.max(np.abs(ramped[1:, 1] - exact[:-1, 1])) < 1e-12
    assert np.max(np.abs(ramped[late, 3] - exact[np.flatnonzero(late) - 1, 3])) < 0.05 * 0.3 * H


@pytest.mark.parametrize("h", [H, 0.01, 0.1])
def test_a_values_only_step_never_exceeds_its_value_and_a_ramp_never_passes_its_end(host, h):
    sim = host(f"step-{h}")
    command = math.radians(25.0)
    peak = 0.0
    for k in range(int(round(1.0 / h))):
        sim.set("driver.steeringWheelAngle", command if k * h >= 0.1 else 0.0)
        peak = max(peak, sim.get("steeringWheel.angle"))
        sim.step(h)
        peak = max(peak, sim.get("steeringWheel.angle"))
    assert peak == command
    sim = host(f"ramp-{h}")
    end = math.radians(90.0)
    seen = []
    for k in range(int(round(1.0 / h))):
        sim.set("driver.steeringWheelAngle", end * min(k * h / 0.5, 1.0))
        sim.step(h)
        seen.append(sim.get("steeringWheel.angle"))
    assert max(seen) == end and seen[-1] == end
    assert all(b >= a for a, b in zip(seen, seen[1:])), "a rising ramp never turns back"


def by_type(start_values):
    """Start values (name: value) as Host's integers, reals and strings."""
    kinds = {int: "integers", float: "reals", str: "strings"}
    split = {kind: {} for kind in kinds.values()}
    for name, value in start_values.items():
        split[kinds[type(value)]][name] = value
    return split


def test_a_host_that_switches_modes_mid_run_sees_no_jump(host, variant):
    """Angle, hands off, angle again, values only. Taking the wheel back, the host (a driver)
    steers on from where the wheel is: the wheel never jumps and never runs past a value.
    With the defaults, with every feature on and in steer-by-wire (the column cut, and the
    clutch closed mid-run)."""
    label, start_values = variant
    closing = clutch_time(label)
    sim = host(f"switches-{label}", **by_type(start_values))
    sine = lambda t: 0.5 * math.sin(2 * math.pi * 0.5 * t)
    angles, grabbed = [], None
    for k in range(3000):
        t = k * H
        if closing is not None and k == round(closing / H):
            sim.slave.setInteger([sim.vr["sbw.clutch"]], [1])
        if 1.0 <= t < 1.5:
            sim.mode(2)
            sim.set("driver.steeringWheelTorque", 0.0)
        else:
            if t >= 1.5 and grabbed is None:
                grabbed = angles[-1]
            command = sine(t) if grabbed is None else grabbed + 0.3 * (t - 1.5)
            sim.mode(1)
            sim.set("driver.steeringWheelAngle", command)
            # What the host reads at the point is where the wheel is, before the step.
            assert sim.get("steeringWheel.angle") == (angles[-1] if angles else 0.0), f"a jump at t = {t}"
        sim.step()
        angles.append(sim.get("steeringWheel.angle"))
    moves = np.abs(np.diff(np.array(angles)))
    print(f"{label}: largest move per step {moves[:999].max():.3g} rad steering, {moves[999:1500].max():.3g} released, "
          f"{moves[1500:].max():.3g} taken back")
    # The sine turns the wheel at up to 1.6 rad/s; released, it swings back faster (its
    # gear pulls it toward the rack), but never by a jump.
    assert moves[:999].max() <= 1.6 * H * 1.01
    assert moves[1500:].max() <= 0.3 * H * 1.01 + 1e-12, "taken back, the wheel follows the host's slow ramp"
    assert moves.max() < 20 * H, f"a jump of {moves.max()} rad"


def test_a_host_that_sends_derivatives_on_some_steps_only_sees_no_jump(host):
    sim = host("some-derivatives")
    rate = 0.4
    angles = []
    for k in range(1000):
        t = k * H
        sim.set("driver.steeringWheelAngle", rate * t, rate=rate if (k // 7) % 2 else None)
        sim.step()
        angles.append(sim.get("steeringWheel.angle"))
    angles = np.array(angles)
    moves = np.diff(angles)
    assert moves.min() >= -1e-15, "the wheel never turns back on a rising ramp"
    assert moves.max() <= 2 * rate * H + 1e-12, f"no jump: at most two steps' motion in one, saw {moves.max() / (rate * H):.3f}"
    assert np.all(angles <= rate * np.arange(1, 1001) * H + 1e-12), "never past the polynomial's end"


def test_the_derivative_run_is_the_exact_polynomial_whatever_the_interpolation(host):
    """With derivatives every step the ramp never acts: both settings give the same bits."""
    a = ramp_run(host, "ramp-setting", derivatives=True, steps=300)
    b = ramp_run(host, "hold-setting", derivatives=True, steps=300, integers={"driver.angleInterpolation": 0})
    assert np.array_equal(a, b)


def test_an_external_assist_torque_rate_is_followed_through_the_lag_exactly(host):
    """Assist with no boost: the lagged torque of a linear input a + r t has a closed form."""
    tau, a, r = 0.005, 2.0, 300.0
    sim = host("external", integers={"assist.type": 2}, reals={"assist.gain": 0.0, "assist.timeConstant": tau})
    h = 0.02
    sim.set("assist.torqueExternal", a, rate=r)
    sim.step(h)
    lagged = sim.get("assist.laggedTorque")
    decay = math.exp(-h / tau)
    exact = a * (1 - decay) + r * (h - tau * (1 - decay))
    held = a * (1 - decay)
    # RK4 at 1 ms on a 5 ms lag: a relative error of order (h / tau)^4 / 120 per step.
    assert abs(lagged - exact) < 1e-4 * abs(exact), f"{lagged} vs {exact}"
    assert abs(held - exact) > 0.5, "the rate matters here"


def test_a_vehicle_speed_rate_is_followed_as_the_limit_of_ever_finer_held_steps(host):
    """Pinion assist with its speed-dependent gain under a held driver torque. What the
    speed's rise does over one 20 ms step (with its rate, against the speed held) is what it
    does over the same 20 ms in 1000 steps, each holding the speed at its midpoint (against
    the speed held there too): the integration of the mechanics cancels in each pair, all
    but the one 20 ms step's own RK4 error on the lightly damped torsion-bar mode (1.3e-3 of
    the effect on the rack with the default torsionBar.damping 0.05, 2e-4 with 0.5). A rate
    ignored would be all of it wrong."""
    v0, rate, h, n = 5.0, 400.0, 0.02, 1000

    def run(name, speed_at, steps, with_rate):
        sim = host(name, integers={"assist.type": 2}, reals={"assist.timeConstant": 0.0, "vehicle.speed": v0})
        sim.mode(2)
        sim.set("driver.steeringWheelTorque", 2.0)
        for k in range(steps):
            sim.set("vehicle.speed", speed_at(k), rate=rate if with_rate else None)
            sim.step(h / steps)
        return np.array(sim.get("rack.position", "column.angle"))

    coarse = run("speed-rate", lambda k: v0, 1, True) - run("speed-held", lambda k: v0, 1, False)
    fine = run("speed-fine", lambda k: v0 + rate * (k + 0.5) * h / n, n, False) - run("speed-fine-held", lambda k: v0, n, False)
    assert np.all(np.abs(fine) > 1e-7), f"the speed's course matters: {fine}"
    assert np.all(np.abs(coarse - fine) < 2.5e-3 * np.abs(fine)), f"{coarse} with the rate, {fine} in the limit"


@pytest.mark.parametrize("name", ["driver.steeringWheelAngle", "driver.steeringWheelTorque", "kingpin.momentLeft",
                                  "kingpin.momentRight", "vehicle.speed", "assist.torqueExternal"])
def test_order_one_is_accepted_for_every_real_input_and_other_orders_are_discarded(host, name):
    sim = host(f"orders-{name}")
    sim.set(name, 0.0, rate=1.0)
    for order in ([0, 3, -1] if name == "driver.steeringWheelAngle" else [0, 2, 3]):
        before = sim.get("steeringWheel.speed", "steeringWheel.torque")
        with pytest.raises(FMICallException) as refused:
            sim.slave.setRealInputDerivatives([sim.vr[name]], [order], [1.0])
        assert "status 2" in str(refused.value), str(refused.value)
        assert sim.get("steeringWheel.speed", "steeringWheel.torque") == before, "nothing changed"
    sim.step()
