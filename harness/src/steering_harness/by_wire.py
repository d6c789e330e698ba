"""The study's steer-by-wire part (issue 17): each steer-by-wire preset beside the mechanical
ones through the study's manoeuvres, and the clutch closing mid-turn.

Comparison (:func:`preset_indices`, :func:`comparison`): for every preset of
:data:`COMPARED_PRESETS` (the manual system, the three EPS cars, the three steer-by-wire laws)
the paper's three manoeuvres (swept sine at 80 km/h, constant radius R = 100 m, steer release
at 100 km/h; :mod:`steering_harness.manoeuvres`), the on-centre weave at 100 km/h, and at low
speed returnability (20 km/h from 90 deg) and parking (standstill to full lock at 90 deg/s;
:mod:`steering_harness.low_speed`, with the car's low-speed moments on). :data:`TABLE` names the
indices the table shows; every index of every run goes to the long CSV.

Clutch closure (:func:`clutch_closure`): 100 km/h, a steady 4 m/s^2 turn in steer-by-wire (the
steer release's driver brings the car there and then holds the steering wheel still), and at a
communication point the input ``sbw.clutch`` goes to 1: the lower column joins the Cardan
joints (DESIGN.md 11) and the hand-wheel motor becomes the column assist. The driver then does
one of two things (:data:`CLUTCH_DRIVERS`):

- ``hold angle`` (angle mode): keeps the steering wheel where it is. This is the production
  fallback's case, a driver who holds the wheel, and the one that answers both questions: the
  wheels stay where the joints now put them (the yaw rate moves only by what the rack's load
  does to the gear and the torsion bar once the rack motor lets go), and the steering-wheel
  torque is whatever the hands must now give, the jump from the feel law's torque to the
  mechanical column EPS's.
- ``hold torque`` (torque mode): keeps the torque it held in steer-by-wire (switched to torque
  mode 2 s before the closure at the held torque), a driver whose hands give way. The steering
  wheel then settles where column EPS balances that torque; the yaw-rate change measures how far
  the feel law's torque is from the mechanical system's at the same turn.

Indices (:class:`ClutchClosureIndices`): the yaw rate's and the steering-wheel torque's peak
change from their values before the closure, their final change, the peak torque, the settling
time, and the mean wheel angle's motion in the closing step beside the steps around it (no jump).
"""

from __future__ import annotations

import csv
import json
import math
import pathlib
import sys
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from . import plots
from .drivers import LateralAccelerationHold
from .feel import FEEL_PRESETS, ConstantTorque
from .fmu import ANGLE_MODE, TORQUE_MODE, SteeringModel
from .low_speed import parking, returnability
from .manoeuvres import (RELEASE_LATERAL_ACCELERATION, RELEASE_SPEED, SWEPT_SINE_SPEED, IndexRecord, _check_positive,
                         _driver_model, _progress, _unit, constant_radius, steer_release, swept_sine, weave)
from .master import CoSimulation
from .output import format_number, json_ready
from .units import DEG, to_display, to_kmh
from .vehicle import LOW_SPEED_CAR, Vehicle, check_speed

BY_WIRE_PRESETS = ("sbw-constant", "sbw-speed", "sbw-yaw-gain")
"""The steer-by-wire presets of the .fmu (DESIGN.md 11): laws 0, 1 and 2."""
COMPARED_PRESETS = FEEL_PRESETS + BY_WIRE_PRESETS
"""The systems of the comparison: the mechanical ones first."""

CIRCLE_SETTLE_TIME = 10.0
"""Straight-ahead settling on the circle before the speed ramp, s (the study's)."""

TABLE = (
    ("swept_sine", "yaw_rate_gain", "swept sine 80 km/h: yaw-rate gain at 0.2 Hz"),
    ("swept_sine", "lateral_acceleration_delay", "swept sine: lateral-acceleration delay at 1 Hz"),
    ("constant_radius", "steering_wheel_angle_gradient", "constant radius 100 m: steering-wheel angle gradient, 0.05 to 0.4 g"),
    ("constant_radius", "steering_wheel_angle_at_low", "constant radius: steering-wheel angle at 0.05 g"),
    ("steer_release", "yaw_rate_magnitude_ratio", "steer release 100 km/h, 4 m/s^2: yaw-rate magnitude ratio"),
    ("steer_release", "steering_wheel_angle_first_peak", "steer release: first steering-wheel angle peak"),
    ("weave", "torque_at_zero_ay", "weave 100 km/h: steering-wheel torque at 0 g"),
    ("weave", "torque_gradient_at_zero_ay", "weave: torque gradient at 0 g"),
    ("weave", "steering_sensitivity", "weave: steering sensitivity"),
    ("weave", "angle_hysteresis", "weave: steering-wheel angle hysteresis"),
    ("returnability", "angle_after_check_time", "returnability 20 km/h from 90 deg: angle 3 s after letting go"),
    ("returnability", "time_to_band", "returnability: time to come within 15 deg"),
    ("returnability", "residual_angle", "returnability: angle where it stopped"),
    ("parking", "full_lock_angle", "parking: steering-wheel angle at full lock"),
    ("parking", "peak_torque", "parking at 90 deg/s: peak steering-wheel torque"),
    ("parking", "torque_at_half_lock", "parking: steering-wheel torque at half lock"),
)
"""(manoeuvre, index, meaning) of the comparison's table, in this order."""


# --- the comparison -----------------------------------------------------------------------------

def preset_indices(fmu_path, preset: str, *, vehicle: Vehicle = Vehicle(), low_speed_vehicle: Vehicle = LOW_SPEED_CAR,
                   steering_parameters: Mapping[str, float] | None = None, progress: bool = False) -> dict:
    """The indices of the six manoeuvres for ``preset`` (``steering_parameters`` over its values):
    ``{manoeuvre: IndexRecord}``; the manoeuvres at speed with ``vehicle``, returnability and
    parking with ``low_speed_vehicle``."""
    model = SteeringModel.of(fmu_path)
    common = dict(preset=preset, steering_parameters=steering_parameters)
    if progress:
        sys.stderr.write(f"by wire: {preset}\n")
    return {
        "swept_sine": swept_sine(model, speed=SWEPT_SINE_SPEED, vehicle=vehicle, **common)[1],
        "constant_radius": constant_radius(model, settle_time=CIRCLE_SETTLE_TIME, vehicle=vehicle, **common)[1],
        "steer_release": steer_release(model, speed=RELEASE_SPEED, vehicle=vehicle, **common)[1],
        "weave": weave(model, vehicle=vehicle, **common)[1],
        "returnability": returnability(model, vehicle=low_speed_vehicle, **common)[1],
        "parking": parking(model, vehicle=low_speed_vehicle, **common)[1],
    }


def comparison(fmu_path, *, presets=COMPARED_PRESETS, vehicle: Vehicle = Vehicle(),
               low_speed_vehicle: Vehicle = LOW_SPEED_CAR, steering_parameters: Mapping[str, float] | None = None,
               progress: bool = False) -> dict[str, dict]:
    """:func:`preset_indices` for each of ``presets``: ``{preset: {manoeuvre: IndexRecord}}``."""
    model = SteeringModel.of(fmu_path)
    return {preset: preset_indices(model, preset, vehicle=vehicle, low_speed_vehicle=low_speed_vehicle,
                                   steering_parameters=steering_parameters, progress=progress) for preset in presets}


def comparison_markdown(table: Mapping[str, Mapping]) -> list[str]:
    """:data:`TABLE`'s indices of ``table`` (from :func:`comparison`, or its JSON summary) as
    Markdown lines, one column per preset, in the units people quote."""
    names = list(table)
    lines = ["| index | unit | " + " | ".join(names) + " |", "|---|---|" + "---|" * len(names)]
    for manoeuvre, index, meaning in TABLE:
        unit, values = "", []
        for name in names:
            value, si_unit = _value(table[name][manoeuvre], index)
            shown, unit = to_display(value, si_unit)
            values.append("never" if math.isnan(value) and index == "time_to_band" else format_number(shown, 4))
        lines.append(f"| {meaning} | {unit} | " + " | ".join(values) + " |")
    return lines


def _value(record, index: str) -> tuple[float, str]:
    """(value, SI unit) of ``index`` in an IndexRecord or its summary dict."""
    if isinstance(record, IndexRecord):
        for name, value, unit, _ in record.rows():
            if name == index:
                return value, unit
        raise KeyError(index)
    entry = record[index]
    return (math.nan if entry["value"] is None else entry["value"]), entry["unit"]


# --- the clutch closing mid-turn ---------------------------------------------------------------

CLUTCH_SPEED = RELEASE_SPEED
"""Speed of the clutch closure, m/s (100 km/h)."""
CLUTCH_DRIVERS = ("hold angle", "hold torque")
"""What the driver does as the clutch closes (module docstring)."""
SETTLE_FRACTION = 0.05
"""A transient has settled once it stays within this fraction of its peak change of its final value."""
SETTLE_FLOORS = {"vehicle.yawRate": 0.01 * DEG, "steeringWheel.torque": 0.02}
"""The settling bands' least widths (rad/s, N.m): below them a change is no transient."""
STEP_WINDOW = 100
"""Communication steps before and after the closing one whose wheel motion it is compared with."""


@dataclass(frozen=True)
class ClutchClosureIndices(IndexRecord):
    """The transient of the clutch closing mid-turn."""

    speed: float = _unit("m/s", "vehicle speed")
    driver_mode: float = _unit("1", "the driver after the closure: 1 holds the angle, 2 holds the torque")
    closing_time: float = _unit("s", "time of the closure (sbw.clutch set to 1 at that communication point)")
    lateral_acceleration_before: float = _unit("m/s^2", "lateral acceleration before the closure (mean of the last 0.5 s)")
    yaw_rate_before: float = _unit("rad/s", "yaw rate before the closure (mean of the last 0.5 s)")
    steering_wheel_angle_before: float = _unit("rad", "steering-wheel angle before the closure")
    steering_wheel_torque_before: float = _unit("N.m", "steering-wheel torque before the closure (the feel law's)")
    yaw_rate_peak_change: float = _unit("rad/s", "largest change of the yaw rate from its value before, after the closure")
    yaw_rate_peak_change_relative: float = _unit("1", "the same over the yaw rate before")
    time_to_yaw_rate_peak: float = _unit("s", "from the closure to the yaw rate's largest change")
    yaw_rate_final_change: float = _unit("rad/s", "final yaw rate (mean of the last second) less the one before")
    steering_wheel_torque_peak: float = _unit("N.m", "largest steering-wheel torque after the closure (signed)")
    steering_wheel_torque_peak_change: float = _unit("N.m", "largest change of the steering-wheel torque from its value before")
    steering_wheel_torque_final: float = _unit("N.m", "final steering-wheel torque (mean of the last second)")
    steering_wheel_angle_final_change: float = _unit("rad", "final steering-wheel angle less the one before")
    settle_time: float = _unit("s", "from the closure until yaw rate and torque stay within 5 % of their peak change of their final values")
    wheel_angle_step_at_closing: float = _unit("rad", "change of the mean wheel angle over the closing step")
    wheel_angle_step_before: float = _unit("rad", "largest change of the mean wheel angle over one of the 100 steps before")
    wheel_angle_step_after: float = _unit("rad", "largest change of the mean wheel angle over one of the 100 steps after the closing one")
    clutch_offset: float = _unit("rad", "sbw.clutchOffset: column angle less the joints' input angle taken at the closure")


def clutch_closure(fmu_path, *, preset: str | None = "sbw-speed", driver: str = "hold angle",
                   speed: float = CLUTCH_SPEED, lateral_acceleration: float = RELEASE_LATERAL_ACCELERATION,
                   ramp_time: float = 2.0, settle_time: float = 5.0, hold_time: float = 2.0, after_closure: float = 6.0,
                   vehicle: Vehicle = Vehicle(), steering_parameters: Mapping[str, float] | None = None,
                   step_size: float = 1e-3, progress: bool = False):
    """The clutch closing mid-turn in steer-by-wire (module docstring): the steer release's
    driver steers to ``lateral_acceleration`` (m/s^2) at ``speed`` (m/s) and holds the steering
    wheel for ``hold_time`` s (with ``driver`` ``"hold torque"``: then ``hold_time`` s more in
    torque mode at the torque held), the clutch closes, and ``after_closure`` s follow. Returns
    ``(history, ClutchClosureIndices)``."""
    check_speed(speed)
    if driver not in CLUTCH_DRIVERS:
        raise ValueError(f"driver = {driver!r} is refused: one of {', '.join(CLUTCH_DRIVERS)}")
    for name, value in (("lateral_acceleration", lateral_acceleration), ("settle_time", settle_time),
                        ("hold_time", hold_time), ("step_size", step_size)):
        _check_positive(name, value, "s" if name != "lateral_acceleration" else "m/s^2")
    _check_positive("ramp_time", ramp_time, "s", allow_zero=True)
    if not (isinstance(after_closure, (int, float)) and after_closure >= 2.0):
        raise ValueError(f"after_closure = {after_closure!r} s is refused: at least 2 s (the final values)")
    model = SteeringModel.of(fmu_path)
    parameters = model.parameter_set(preset, steering_parameters)
    if int(parameters.get("steering.architecture", model.integer_parameters.get("steering.architecture", 0))) != 1:
        raise ValueError(f"preset = {preset!r} with steering_parameters is not steer-by-wire "
                         f"(steering.architecture 1): there is no clutch to close")
    hold_from = ramp_time + settle_time
    held_steps = int(round((hold_from + hold_time) / step_size))
    torque_steps = int(round(hold_time / step_size)) if driver == "hold torque" else 0
    after_steps = int(round(after_closure / step_size))
    total = held_steps + torque_steps + after_steps
    with CoSimulation(model, speed=speed, duration=total * step_size, vehicle=vehicle, steering_parameters=parameters,
                      step_size=step_size, progress=_progress(progress, "clutch closure", total * step_size)) as sim:
        hold = LateralAccelerationHold(lateral_acceleration, _driver_model(sim, vehicle), speed=speed,
                                       step_size=step_size, ramp_time=ramp_time, hold_from=hold_from)
        sim.advance(held_steps, hold)
        after = hold
        if driver == "hold torque":
            so_far = sim.history()
            held = so_far["time"] >= so_far["time"][-1] - 0.5
            after = ConstantTorque(float(np.mean(so_far["steeringWheel.torque"][held])))
            sim.set_mode(TORQUE_MODE)
            sim.advance(torque_steps, after)
        closing = sim.step
        sim.set_integer_input("sbw.clutch", 1)
        sim.advance(after_steps, after)
        history = sim.history()
    if sim.progress:
        sim.progress.done()
    return history, clutch_closure_indices(history, closing_step=closing,
                                           driver_mode=TORQUE_MODE if driver == "hold torque" else ANGLE_MODE)


def settling_time(time, values, *, start: int, before: float, final: float, floor: float) -> float:
    """From ``time[start]`` until ``values`` stay within ``SETTLE_FRACTION`` of their largest
    change from ``before`` (at least ``floor``) of ``final``, s; 0 if they never leave the band."""
    after = np.asarray(values[start:], dtype=float)
    band = max(SETTLE_FRACTION * float(np.max(np.abs(after - before))), floor)
    outside = np.flatnonzero(np.abs(after - final) > band)
    if outside.size == 0:
        return 0.0
    last = min(int(outside[-1]) + 1, after.size - 1)
    return float(time[start + last] - time[start])


def clutch_closure_indices(history: np.ndarray, *, closing_step: int, driver_mode: int = ANGLE_MODE) -> ClutchClosureIndices:
    """The clutch closure's indices from its history (the clutch closed at row ``closing_step``)."""
    t, r = history["time"], history["vehicle.yawRate"]
    torque, angle = history["steeringWheel.torque"], history["steeringWheel.angle"]
    k = closing_step
    if not (STEP_WINDOW < k < len(t) - STEP_WINDOW - 1):
        raise ValueError(f"closing_step = {closing_step} leaves fewer than {STEP_WINDOW} steps on a side")
    held = (t >= t[k] - 0.5) & (t < t[k])
    last = t >= t[-1] - 1.0
    r_before, torque_before = float(np.mean(r[held])), float(np.mean(torque[held]))
    r_final, torque_final = float(np.mean(r[last])), float(np.mean(torque[last]))
    r_change, torque_change = r[k:] - r_before, torque[k:] - torque_before
    peak_r, peak_torque_change = int(np.argmax(np.abs(r_change))), int(np.argmax(np.abs(torque_change)))
    peak_torque = int(np.argmax(np.abs(torque[k:])))
    mean = history["wheel.angleMean"]
    steps = np.abs(np.diff(mean))  # steps[j]: row j to row j + 1, the step begun at t_j
    settle = max(settling_time(t, r, start=k, before=r_before, final=r_final, floor=SETTLE_FLOORS["vehicle.yawRate"]),
                 settling_time(t, torque, start=k, before=torque_before, final=torque_final,
                               floor=SETTLE_FLOORS["steeringWheel.torque"]))
    return ClutchClosureIndices(
        speed=float(history["vehicle.speed"][k]), driver_mode=float(driver_mode), closing_time=float(t[k]),
        lateral_acceleration_before=float(np.mean(history["vehicle.lateralAcceleration"][held])),
        yaw_rate_before=r_before, steering_wheel_angle_before=float(np.mean(angle[held])),
        steering_wheel_torque_before=torque_before,
        yaw_rate_peak_change=float(r_change[peak_r]), yaw_rate_peak_change_relative=float(r_change[peak_r]) / r_before,
        time_to_yaw_rate_peak=float(t[k + peak_r] - t[k]), yaw_rate_final_change=r_final - r_before,
        steering_wheel_torque_peak=float(torque[k + peak_torque]),
        steering_wheel_torque_peak_change=float(torque_change[peak_torque_change]),
        steering_wheel_torque_final=torque_final,
        steering_wheel_angle_final_change=float(np.mean(angle[last])) - float(np.mean(angle[held])),
        settle_time=settle,
        wheel_angle_step_at_closing=float(steps[k]),
        wheel_angle_step_before=float(np.max(steps[k - STEP_WINDOW:k])),
        wheel_angle_step_after=float(np.max(steps[k + 1:k + 1 + STEP_WINDOW])),
        clutch_offset=float(history["sbw.clutchOffset"][-1]))


def clutch_closures(fmu_path, *, presets=BY_WIRE_PRESETS, drivers=CLUTCH_DRIVERS, vehicle: Vehicle = Vehicle(),
                    steering_parameters: Mapping[str, float] | None = None, progress: bool = False) -> dict:
    """:func:`clutch_closure` for each preset and driver: ``{(preset, driver): (history, indices)}``."""
    model = SteeringModel.of(fmu_path)
    runs = {}
    for preset in presets:
        for driver in drivers:
            if progress:
                sys.stderr.write(f"by wire: clutch closure, {preset}, {driver}\n")
            runs[(preset, driver)] = clutch_closure(model, preset=preset, driver=driver, vehicle=vehicle,
                                                    steering_parameters=steering_parameters)
    return runs


CLUTCH_SHOWN = ("yaw_rate_before", "yaw_rate_peak_change", "yaw_rate_peak_change_relative", "time_to_yaw_rate_peak",
                "yaw_rate_final_change", "steering_wheel_torque_before", "steering_wheel_torque_peak",
                "steering_wheel_torque_peak_change", "steering_wheel_torque_final", "steering_wheel_angle_final_change",
                "settle_time", "wheel_angle_step_at_closing", "wheel_angle_step_before", "wheel_angle_step_after")
"""The clutch closure's indices the README's table shows."""


def clutch_markdown(rows: Mapping[str, Mapping]) -> list[str]:
    """The clutch closures' indices (``{label: {index: {value, unit, description}}}``) as Markdown."""
    labels = list(rows)
    lines = ["| index | unit | " + " | ".join(labels) + " |", "|---|---|" + "---|" * len(labels)]
    for index in CLUTCH_SHOWN:
        first = rows[labels[0]][index]
        unit = to_display(0.0, first["unit"])[1]
        values = [format_number(to_display(math.nan if rows[l][index]["value"] is None else rows[l][index]["value"],
                                           first["unit"])[0], 4) for l in labels]
        lines.append(f"| {first['description']} | {unit} | " + " | ".join(values) + " |")
    return lines


def by_wire_study(fmu_path, out, *, vehicle: Vehicle = Vehicle(), low_speed_vehicle: Vehicle = LOW_SPEED_CAR,
                  steering_parameters: Mapping[str, float] | None = None, setup: str = "",
                  progress: bool = False) -> dict:
    """Writes the steer-by-wire part into ``out`` (a directory, e.g. study/by_wire): the comparison
    (``comparison.csv`` wide, ``comparison.md``, ``indices.csv`` long, ``comparison.json``) and the
    clutch closures (``clutch_closure.csv``, ``.json``, ``clutch_closure.png``). Returns the summary (SI)."""
    model = SteeringModel.of(fmu_path)
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    table = comparison(model, vehicle=vehicle, low_speed_vehicle=low_speed_vehicle,
                       steering_parameters=steering_parameters, progress=progress)
    summary_table = {preset: {manoeuvre: {n: {"value": v, "unit": u, "description": d} for n, v, u, d in record.rows()}
                              for manoeuvre, record in records.items()} for preset, records in table.items()}
    with open(out / "indices.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["preset", "manoeuvre", "index", "value", "unit", "description"])
        for preset, records in table.items():
            for manoeuvre, record in records.items():
                for index, value, unit, description in record.display_rows():
                    writer.writerow([preset, manoeuvre, index, f"{value:.10g}", unit, description])
    with open(out / "comparison.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["manoeuvre", "index", "unit", *table])
        for manoeuvre, index, _ in TABLE:
            shown = [to_display(*_value(table[p][manoeuvre], index)) for p in table]
            writer.writerow([manoeuvre, index, shown[0][1], *[f"{v:.10g}" for v, _ in shown]])
    lines = comparison_markdown(table)
    (out / "comparison.md").write_text("\n".join(lines) + "\n")
    (out / "comparison.json").write_text(json.dumps(json_ready(summary_table), indent=2, allow_nan=False) + "\n")

    runs = clutch_closures(model, vehicle=vehicle, steering_parameters=steering_parameters, progress=progress)
    clutch_rows = {f"{preset}, {driver}": {n: {"value": v, "unit": u, "description": d} for n, v, u, d in ind.rows()}
                   for (preset, driver), (_, ind) in runs.items()}
    with open(out / "clutch_closure.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["preset", "driver", "index", "value", "unit", "description"])
        for (preset, driver), (_, ind) in runs.items():
            for index, value, unit, description in ind.display_rows():
                writer.writerow([preset, driver, index, f"{value:.10g}", unit, description])
    (out / "clutch_closure.json").write_text(json.dumps(json_ready(clutch_rows), indent=2, allow_nan=False) + "\n")
    plots.clutch_closure(runs, out / "clutch_closure.png",
                         setup=f"{to_kmh(CLUTCH_SPEED):.0f} km/h, steady {RELEASE_LATERAL_ACCELERATION:g} m/s^2 in "
                               f"steer-by-wire, then sbw.clutch = 1; " + setup)
    return {"comparison": summary_table, "clutch_closure": clutch_rows}


def readme_lines(summary: dict, folder: str = "by_wire") -> list[str]:
    """The study README's steer-by-wire section: the comparison and the clutch closure."""
    lines = ["## Steer-by-wire beside the mechanical systems", "",
             "Each preset of the .fmu through the paper's three manoeuvres, the on-centre weave, returnability "
             "and parking (the study's car at speed, the car with its low-speed moments for returnability and "
             "parking). `sbw-constant`: ratio 14.85 at every speed; `sbw-speed`: 9.5 up to 18 km/h, 14.85 from "
             "90 km/h, a C1 blend between; `sbw-yaw-gain`: the steady yaw-rate gain 0.33 1/s for the harness car "
             "(its wheelbase and understeer gradient in the law), the ratio held to 9.5..20. Clutched, each is "
             f"the column-EPS car. Every index of every run: [{folder}/indices.csv]({folder}/indices.csv).", ""]
    lines += comparison_markdown(summary["comparison"])
    lines += ["", "### The clutch closing mid-turn", "",
              f"{to_kmh(CLUTCH_SPEED):.0f} km/h, steady {RELEASE_LATERAL_ACCELERATION:g} m/s^2 in steer-by-wire "
              "(the steer release's driver, the steering wheel then held still 2 s), then `sbw.clutch` = 1: the "
              "lower column joins the Cardan joints and the hand-wheel motor becomes the column assist. `hold "
              "angle`: the driver keeps the steering wheel where it is (angle mode; the production fallback's "
              "driver holding the wheel), so the torque is what the hands must now give; `hold torque`: the "
              "driver keeps the torque held in steer-by-wire (torque mode from 2 s before the closure), so the "
              "steering wheel and the yaw rate move to where column EPS balances that torque. Settled: within "
              "5 % of the peak change of the final value (at least 0.01 deg/s and 0.02 N.m).", ""]
    lines += clutch_markdown(summary["clutch_closure"])
    lines += ["", f"![The clutch closing mid-turn]({folder}/clutch_closure.png)", ""]
    return lines
