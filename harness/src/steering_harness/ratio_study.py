"""The steering-ratio study: what the universal gearing's phase and initial angles do to the ratio.

No vehicle: the FMU alone in angle mode, the steering wheel turned by a slow ramp from
one lock angle to the other (-360 to 360 deg by default), the kingpins unloaded. At each
communication point the FMU reports the shaft ratio ``i_u`` (``ratio.shaft``), the overall
ratio ``i = d theta_sw / d delta_m`` (``ratio.overall``) and the mean front-wheel angle
(``wheel.angleMean``). The ramp is slow against the rack-on-gear mode (about 200 rad/s,
time constant 6 ms, so the rack lags the wheel by a few hundredths of a degree at
10 deg/s) and the FMU gets the ramp's rate as the input derivative, so every sample is
quasi-static. The steering starts at rest in static equilibrium at the start of a short
lead-in before the recorded span.

Torque: a lossless joint passes power, ``T_sw omega_sw = T_pinion omega_o``, so quasi-statically
``T_pinion / T_sw = 1 / i_u``. That is shown from ``ratio.shaft`` and checked on one loaded
ramp (a constant kingpin moment on both wheels, so that the gear carries torque), slower
still: what is left between ``pinion.torque / steeringWheel.torque`` and ``1 / i_u`` is the
steering-wheel damping's drag ``c_sw omega_sw``, reported beside it.

The fluctuation of ``i_u(theta_sw)`` (period 180 deg) is quantified two ways over whole
half-turns: its amplitude ``(max - min) / mean`` and its second harmonic (period 180 deg in
the steering-wheel angle) fitted by least squares with the 4th and 6th,
``i_u ~ c0 + A2 cos(2 (theta_sw - theta_peak)) + ...``: ``A2 / c0`` says how much, and
``theta_peak`` (in (-90, 90] deg from straight ahead) where the most direct point sits.
The study's claim, in these terms: the phase angle sets the amplitude, the initial angle
only shifts the curve (``theta_peak`` moves by minus the initial angle's change, the
amplitude stays).
"""

from __future__ import annotations

import csv
import json
import math
import pathlib
import sys
import time as wallclock
from dataclasses import asdict, dataclass
from typing import Mapping, Sequence

import numpy as np

from . import parameter_plots
from .fmu import ANGLE_MODE, SteeringInstance, SteeringModel, default_fmu_path
from .units import DEG, round_degrees

ORIGINAL_DESIGN = (0.0, 60.0 * DEG)
"""(phase angle, initial angle) of the original design, rad: the FMU's defaults."""

RECORDED = ("steeringWheel.angle", "steeringWheel.speed", "steeringWheel.torque", "wheel.angleMean",
            "ratio.shaft", "ratio.linkage", "ratio.overall", "pinion.angle", "pinion.torque")
"""FMU outputs a ratio curve records, in this order after ``time``."""

RAMP_RATE = math.radians(10.0)
"""Steering-wheel speed of the ramps, rad/s."""
RAMP_STEP = 0.01
"""Communication step of the ramps, s (the FMU integrates in steps of at most 1 ms inside it)."""
LEAD_IN = math.radians(20.0)
"""Steering-wheel travel before the recorded span, rad: the start-up transient of the rack dies in it."""


# --- one curve ---------------------------------------------------------------------------

def ratio_curve(fmu_path, *, phase_angle: float, initial_angle: float,
                span: tuple[float, float] = (-2.0 * math.pi, 2.0 * math.pi), rate: float = RAMP_RATE,
                step_size: float = RAMP_STEP, kingpin_moment: float = 0.0,
                steering_parameters: Mapping[str, float] | None = None, model: SteeringModel | None = None) -> np.ndarray:
    """The FMU's ratios over a slow steering-wheel ramp through ``span`` (rad).

    ``phase_angle`` and ``initial_angle`` (rad) set ``cardan.phaseAngle`` and
    ``cardan.initialAngle`` over ``steering_parameters``; ``rate`` (rad/s) is the ramp's speed,
    ``step_size`` (s) the communication step (the FMU integrates in steps of at most 1 ms
    inside it), ``kingpin_moment`` (N.m) a constant moment on each wheel. Returns a numpy
    structured array with ``time`` and the outputs of :data:`RECORDED`, one row per
    communication point inside ``span``.
    """
    low, high = (float(x) for x in span)
    if not (math.isfinite(low) and math.isfinite(high) and low < high):
        raise ValueError(f"span = {span!r} rad is refused: it needs two finite angles, low < high")
    for name, value, unit in (("rate", rate, "rad/s"), ("step_size", step_size, "s")):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name} = {value!r} {unit} is refused: it must be a finite number above zero")
    if not (isinstance(kingpin_moment, (int, float)) and math.isfinite(kingpin_moment)):
        raise ValueError(f"kingpin_moment = {kingpin_moment!r} N.m is refused: it must be a finite number")
    model = SteeringModel.of(fmu_path) if model is None else model
    parameters = dict(steering_parameters or {})
    parameters.update({"cardan.phaseAngle": float(phase_angle), "cardan.initialAngle": float(initial_angle)})
    start = low - LEAD_IN
    increment = rate * step_size
    skip = int(math.ceil(LEAD_IN / increment - 1e-9))
    steps = skip + int(math.floor((high - low) / increment + 1e-9)) + 1
    vr = model.value_references
    angle_vr = [vr["driver.steeringWheelAngle"]]
    output_vr = [vr[name] for name in RECORDED]
    data = np.empty((steps, 1 + len(RECORDED)))
    with SteeringInstance(model, steering_parameters=parameters, mode=ANGLE_MODE, steering_wheel_angle=start,
                          kingpin_moments=(kingpin_moment, kingpin_moment), instance_name="ratio_curve") as instance:
        slave = instance.slave
        for k in range(steps):
            t = k * step_size
            slave.setReal(angle_vr, [start + rate * t])
            slave.setRealInputDerivatives(angle_vr, [1], [rate])
            data[k, 0] = t
            data[k, 1:] = slave.getReal(output_vr)
            slave.doStep(t, step_size)
    data = data[skip:]
    dtype = np.dtype([("time", np.float64)] + [(name, np.float64) for name in RECORDED])
    return np.ascontiguousarray(data).view(dtype).reshape(len(data))


# --- the fluctuation of a ratio ----------------------------------------------------------------

@dataclass(frozen=True)
class RatioFluctuation:
    """How much the shaft ratio i_u fluctuates over a half-turn, and where."""

    phase_angle: float
    """cardan.phaseAngle, deg."""
    initial_angle: float
    """cardan.initialAngle, deg."""
    mean: float
    """Mean of i_u over whole half-turns, 1."""
    minimum: float
    """Smallest i_u, 1."""
    maximum: float
    """Largest i_u, 1."""
    amplitude: float
    """(max - min) / mean over whole half-turns, %."""
    second_harmonic: float
    """Amplitude of the 2nd harmonic (period 180 deg of the steering wheel) over the mean, %."""
    peak_angle: float
    """Steering-wheel angle of the 2nd harmonic's maximum (the most direct point), deg in (-90, 90]."""
    minimum_angle: float
    """Steering-wheel angle of the smallest i_u (the most indirect point), deg in (-90, 90]."""


def _wrap_half_turn(angle_deg: float) -> float:
    """An angle of period 180 deg brought into (-90, 90]."""
    wrapped = (angle_deg + 90.0) % 180.0 - 90.0
    return 90.0 if wrapped == -90.0 else wrapped


def fluctuation(steering_wheel_angle, shaft_ratio, *, phase_angle: float = math.nan,
                initial_angle: float = math.nan) -> RatioFluctuation:
    """Amplitude and second harmonic of ``shaft_ratio`` over ``steering_wheel_angle`` (rad).

    Uses the samples within the largest whole number of half-turns from the first one
    (at least one half-turn is needed). ``phase_angle`` and ``initial_angle`` (deg) only label
    the result.
    """
    theta = np.asarray(steering_wheel_angle, dtype=float)
    ratio = np.asarray(shaft_ratio, dtype=float)
    half_turns = int(math.floor((theta[-1] - theta[0]) / math.pi + 1e-9))
    if half_turns < 1:
        raise ValueError(f"the curve spans {math.degrees(theta[-1] - theta[0]):.1f} deg of steering-wheel angle: "
                         f"at least one half-turn (180 deg) is needed")
    inside = theta < theta[0] + half_turns * math.pi - 1e-12
    theta, ratio = theta[inside], ratio[inside]
    columns = [np.ones_like(theta)]
    for k in (2, 4, 6):
        columns += [np.cos(k * theta), np.sin(k * theta)]
    coefficients, *_ = np.linalg.lstsq(np.column_stack(columns), ratio, rcond=None)
    c0, a2, b2 = coefficients[:3]
    peak = math.degrees(math.atan2(b2, a2)) / 2.0
    return RatioFluctuation(
        phase_angle=float(phase_angle), initial_angle=float(initial_angle),
        mean=float(np.mean(ratio)), minimum=float(ratio.min()), maximum=float(ratio.max()),
        amplitude=100.0 * float((ratio.max() - ratio.min()) / np.mean(ratio)),
        second_harmonic=100.0 * float(math.hypot(a2, b2) / c0),
        peak_angle=_wrap_half_turn(peak),
        minimum_angle=_wrap_half_turn(math.degrees(float(theta[np.argmin(ratio)]))))


def shaft_ratio_closed_form(steering_wheel_angle, *, bend_angle_1: float, bend_angle_2: float, phase_angle: float,
                            plane_angle: float = 0.0, initial_angle: float = 0.0) -> np.ndarray:
    """i_u(theta_sw) of DESIGN.md 2.1 (all angles in rad), for the figures' reference lines.

    ``i_u = c1 c2 / ((1 - s1^2 cos^2 theta)(1 - s2^2 sin^2(phi + alpha - psi)))`` with
    ``theta = theta_sw + theta0`` and ``tan phi = tan theta / c1``.
    """
    theta = np.asarray(steering_wheel_angle, dtype=float) + initial_angle
    c1, s1 = math.cos(bend_angle_1), math.sin(bend_angle_1)
    c2, s2 = math.cos(bend_angle_2), math.sin(bend_angle_2)
    phi = np.arctan2(np.sin(theta), c1 * np.cos(theta))
    x = phi + phase_angle - plane_angle
    return c1 * c2 / ((1.0 - s1 ** 2 * np.cos(theta) ** 2) * (1.0 - s2 ** 2 * np.sin(x) ** 2))


HALF_TURN_SAMPLES = 3601
"""Steering-wheel angles on the half-turn about straight ahead for the closed-form ratio (0.05 deg apart)."""


def closed_form_half_turn(*, bend_angle_1: float, bend_angle_2: float, plane_angle: float, phase_angle: float,
                          initial_angle: float) -> tuple[np.ndarray, np.ndarray]:
    """``(theta_sw, i_u)`` of the closed form over the half-turn about straight ahead (angles in rad)."""
    theta = np.linspace(-0.5 * math.pi, 0.5 * math.pi, HALF_TURN_SAMPLES)
    return theta, shaft_ratio_closed_form(theta, bend_angle_1=bend_angle_1, bend_angle_2=bend_angle_2,
                                          plane_angle=plane_angle, phase_angle=phase_angle, initial_angle=initial_angle)


def half_period_slope(x, angles_deg) -> float:
    """Slope of angles (deg) that repeat every 180 deg over ``x``: unwrapped over the half period, then a straight line."""
    unwrapped = np.degrees(np.unwrap(np.radians(2.0 * np.asarray(angles_deg, dtype=float)))) / 2.0
    return float(np.polyfit(x, unwrapped, 1)[0])


# --- the study -------------------------------------------------------------------------------

CURVE_ANGLES = tuple(a * DEG for a in (0.0, 30.0, 60.0, 90.0, 120.0, 150.0))
"""Phase angles and initial angles of the curves over the steering-wheel angle, rad."""
SUMMARY_STEP = 10.0 * DEG
"""Step of the amplitude and location summaries over the half period, rad."""
CURVE_SPAN = (-2.0 * math.pi, 2.0 * math.pi)
"""Steering-wheel angles the curves cover, rad (a turn either way)."""
LOADED_MOMENT = -50.0
"""Kingpin moment on each wheel of the torque check, N.m (a rack load that tends to steer right)."""
LOADED_RATE = math.radians(2.0)
"""Ramp speed of the torque check, rad/s: the damping drag c_sw omega stays near 0.1 % of the torque."""


def _progress(enabled: bool, done: int, total: int, started: float) -> None:
    if enabled and (done == total or done % 5 == 0):
        sys.stderr.write(f"\rratio study: {done}/{total} ramps, {wallclock.perf_counter() - started:5.1f} s")
        sys.stderr.flush()


def _claims(summary_angles, over_phase, over_initial, closed_phase, closed_initial, loaded, damping: float) -> dict:
    """The study's claims about the shaft ratio, measured: amplitude by phase, location by initial
    angle, the FMU against the closed form, and the torque ratio against 1/i_u."""
    amplitudes_phase = np.array([f.amplitude for f in over_phase])
    amplitudes_initial = np.array([f.amplitude for f in over_initial])
    peaks_initial = np.array([f.peak_angle for f in over_initial])
    # the location moves by minus the initial angle's change: unwrap over the half period and fit a slope
    location_slope = half_period_slope(summary_angles, peaks_initial)
    # the torque check: T_pinion / T_sw against 1 / i_u, and what the steering-wheel damping explains
    torque_ratio = loaded["pinion.torque"] / loaded["steeringWheel.torque"]
    inverse_shaft = 1.0 / loaded["ratio.shaft"]
    without_drag = loaded["pinion.torque"] / (loaded["steeringWheel.torque"] - damping * loaded["steeringWheel.speed"])
    return {
        "phase_angle_sets_the_amplitude": {
            "amplitude_range_percent": [float(amplitudes_phase.min()), float(amplitudes_phase.max())],
            "smallest_at_phase_deg": summary_angles[int(np.argmin(amplitudes_phase))],
            "largest_at_phase_deg": summary_angles[int(np.argmax(amplitudes_phase))],
        },
        "initial_angle_sets_the_location": {
            "amplitude_spread_percent_points": float(amplitudes_initial.max() - amplitudes_initial.min()),
            "location_slope_deg_per_deg": location_slope,
            "peak_angle_range_deg": [float(peaks_initial.min()), float(peaks_initial.max())],
        },
        "fmu_vs_closed_form": {
            "amplitude_max_difference_percent_points": float(max(
                abs(f.amplitude - g.amplitude) for f, g in zip(over_phase + over_initial, closed_phase + closed_initial))),
            "peak_angle_max_difference_deg": float(max(
                abs(_wrap_half_turn(f.peak_angle - g.peak_angle))
                for f, g in zip(over_phase + over_initial, closed_phase + closed_initial))),
        },
        "torque_ratio_is_inverse_shaft_ratio": {
            "max_relative_difference": float(np.max(np.abs(torque_ratio / inverse_shaft - 1.0))),
            "max_relative_difference_without_damping_drag": float(np.max(np.abs(without_drag / inverse_shaft - 1.0))),
        },
    }


def _write_fluctuation_csv(path, over_phase, over_initial, closed_phase, closed_initial) -> None:
    """ratio_fluctuation.csv: one row per summary curve, the FMU beside the closed form."""
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["varied", "phase_angle_deg", "initial_angle_deg", "mean_shaft_ratio", "min_shaft_ratio",
                         "max_shaft_ratio", "amplitude_percent", "second_harmonic_percent", "peak_angle_deg",
                         "closed_form_amplitude_percent", "closed_form_peak_angle_deg"])
        for varied, rows, closed in (("phase", over_phase, closed_phase), ("initial", over_initial, closed_initial)):
            for r, c in zip(rows, closed):
                writer.writerow([varied, f"{r.phase_angle:g}", f"{r.initial_angle:g}", f"{r.mean:.8f}", f"{r.minimum:.8f}",
                                 f"{r.maximum:.8f}", f"{r.amplitude:.6f}", f"{r.second_harmonic:.6f}", f"{r.peak_angle:.4f}",
                                 f"{c.amplitude:.6f}", f"{c.peak_angle:.4f}"])


def _summary(fmu_path, model: SteeringModel, parameters: Mapping[str, float], original, span, curves,
             fmu_summaries) -> dict:
    """What ratio_study.json holds besides the claims."""
    by_phase, by_initial = curves
    over_phase, over_initial = fmu_summaries
    phase0, initial0 = original
    return {
        "generated_in_s": None,
        "fmu": str(fmu_path), "guid": model.description.guid,
        "bend_angles_deg": [math.degrees(parameters["cardan.bendAngle1"]), math.degrees(parameters["cardan.bendAngle2"])],
        "plane_angle_deg": math.degrees(parameters["cardan.planeAngle"]),
        "original_design_deg": {"phase_angle": phase0, "initial_angle": initial0},
        "ramp": {"span_deg": list(span), "rate_deg_per_s": math.degrees(RAMP_RATE), "step_size_s": RAMP_STEP,
                 "torque_check_rate_deg_per_s": math.degrees(LOADED_RATE), "torque_check_kingpin_moment_Nm": LOADED_MOMENT},
        "overall_ratio_spread_on_centre_percent": {
            "by_phase_deg": {f"{a:g}": _on_centre_spread(c) for a, c in by_phase.items()},
            "by_initial_deg": {f"{a:g}": _on_centre_spread(c) for a, c in by_initial.items()},
        },
        "over_phase": [asdict(f) for f in over_phase],
        "over_initial": [asdict(f) for f in over_initial],
    }


def _on_centre_spread(curve) -> float:
    """(max - min)/mean of the overall ratio over the half-turn about straight ahead, %."""
    near = np.abs(curve["steeringWheel.angle"]) <= 0.5 * math.pi
    i = curve["ratio.overall"][near]
    return 100.0 * float((i.max() - i.min()) / i.mean())


def _ratio_figures(out: pathlib.Path, summary: dict, curves, fmu_summaries, closed_summaries, *,
                   original: tuple[float, float], damping: float) -> None:
    """ratio_phase.png, ratio_initial.png and ratio_fluctuation.png."""
    by_phase, by_initial, neutral, loaded = curves
    over_phase, over_initial = fmu_summaries
    closed_phase, closed_initial = closed_summaries
    phase0, initial0 = original
    setup = (f"bend angles {summary['bend_angles_deg'][0]:.0f}/{summary['bend_angles_deg'][1]:.0f} deg, plane angle "
             f"{summary['plane_angle_deg']:.0f} deg; FMU in angle mode, steering-wheel ramp at "
             f"{math.degrees(RAMP_RATE):g} deg/s, kingpins unloaded")
    parameter_plots.ratio_curves(by_phase, neutral, out / "ratio_phase.png", vary="phase", fixed=initial0, setup=setup)
    parameter_plots.ratio_curves(by_initial, neutral, out / "ratio_initial.png", vary="initial", fixed=phase0, setup=setup)
    parameter_plots.ratio_fluctuation(over_phase, over_initial, closed_phase, closed_initial, loaded,
                                      out / "ratio_fluctuation.png", original=original, setup=setup,
                                      damping=damping, moment=LOADED_MOMENT,
                                      rate_deg_per_s=math.degrees(LOADED_RATE))


def ratio_study(fmu_path=None, *, out="study/ratio", curve_angles: Sequence[float] = CURVE_ANGLES,
                summary_step: float = SUMMARY_STEP, original: tuple[float, float] = ORIGINAL_DESIGN,
                span: tuple[float, float] = CURVE_SPAN, steering_parameters: Mapping[str, float] | None = None,
                progress: bool = True) -> dict:
    """Ratio curves and fluctuation summaries over the phase and initial angles, written to ``out``.

    Angles in rad (``curve_angles``, ``summary_step``, ``original`` = (phase, initial), ``span``
    of the steering wheel); the summaries, the files and the figures label the designs in
    degrees. Writes ``ratio_phase.png``, ``ratio_initial.png``,
    ``ratio_fluctuation.png``, ``ratio_fluctuation.csv`` and ``ratio_study.json``; returns the
    summary that the JSON holds.
    """
    fmu_path = default_fmu_path() if fmu_path is None else pathlib.Path(fmu_path)
    model = SteeringModel(fmu_path)
    base = model.check_parameters(steering_parameters)
    for name in ("cardan.phaseAngle", "cardan.initialAngle"):
        base.pop(name, None)
    if not (isinstance(summary_step, (int, float)) and 0.0 < summary_step <= 0.5 * math.pi):
        raise ValueError(f"summary_step = {summary_step!r} rad is refused: it must lie in (0, pi/2]")
    # the designs as the summaries and files label them: deg, rounded
    curve_angles = [round_degrees(a / DEG) for a in curve_angles]
    original = (round_degrees(original[0] / DEG), round_degrees(original[1] / DEG))
    span_rad, span = (float(span[0]), float(span[1])), (span[0] / DEG, span[1] / DEG)
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    parameters = dict(model.parameters)
    parameters.update(base)
    phase0, initial0 = original
    rad = math.radians
    started = wallclock.perf_counter()
    summary_angles = [round_degrees(a) for a in np.arange(0.0, 180.0 - 1e-9, summary_step / DEG)]
    total = 2 * len(curve_angles) + 2 * len(summary_angles) + 2
    done = 0

    def curve(phase, initial, **kwargs):
        nonlocal done
        result = ratio_curve(fmu_path, phase_angle=rad(phase), initial_angle=rad(initial), model=model,
                             steering_parameters=base, **kwargs)
        done += 1
        _progress(progress, done, total, started)
        return result

    by_phase = {a: curve(a, initial0, span=span_rad) for a in curve_angles}
    by_initial = {a: curve(phase0, a, span=span_rad) for a in curve_angles}
    neutral_parameters = {**base, "cardan.bendAngle1": 0.0, "cardan.bendAngle2": 0.0}
    neutral = ratio_curve(fmu_path, phase_angle=0.0, initial_angle=0.0, span=span_rad, model=model,
                          steering_parameters=neutral_parameters)
    done += 1
    loaded = curve(phase0, initial0, span=span_rad, rate=LOADED_RATE, kingpin_moment=LOADED_MOMENT)
    half_turn = (-0.5 * math.pi, 0.5 * math.pi)
    over_phase = []
    for a in summary_angles:
        c = curve(a, initial0, span=half_turn)
        over_phase.append(fluctuation(c["steeringWheel.angle"], c["ratio.shaft"], phase_angle=a, initial_angle=initial0))
    over_initial = []
    for a in summary_angles:
        c = curve(phase0, a, span=half_turn)
        over_initial.append(fluctuation(c["steeringWheel.angle"], c["ratio.shaft"], phase_angle=phase0, initial_angle=a))
    if progress:
        sys.stderr.write("\n")

    bends = dict(bend_angle_1=parameters["cardan.bendAngle1"], bend_angle_2=parameters["cardan.bendAngle2"],
                 plane_angle=parameters["cardan.planeAngle"])

    def closed_form(phase, initial):
        theta, ratio = closed_form_half_turn(phase_angle=rad(phase), initial_angle=rad(initial), **bends)
        return fluctuation(theta, ratio, phase_angle=phase, initial_angle=initial)

    closed_phase = [closed_form(a, initial0) for a in summary_angles]
    closed_initial = [closed_form(phase0, a) for a in summary_angles]
    summary = _summary(fmu_path, model, parameters, original, span, (by_phase, by_initial), (over_phase, over_initial))
    summary["claims"] = _claims(summary_angles, over_phase, over_initial, closed_phase, closed_initial, loaded,
                                parameters["steeringWheel.damping"])
    _ratio_figures(out, summary, (by_phase, by_initial, neutral, loaded), (over_phase, over_initial),
                   (closed_phase, closed_initial), original=original, damping=parameters["steeringWheel.damping"])
    _write_fluctuation_csv(out / "ratio_fluctuation.csv", over_phase, over_initial, closed_phase, closed_initial)
    summary["generated_in_s"] = wallclock.perf_counter() - started
    (out / "ratio_study.json").write_text(json.dumps(summary, indent=2) + "\n")
    if progress:
        sys.stderr.write(f"ratio study: done in {summary['generated_in_s']:.1f} s, written to {out}/\n")
    return summary


def describe(summary: dict) -> list[str]:
    """Markdown lines that state the ratio study's findings in numbers."""
    claims = summary["claims"]
    p, i = claims["phase_angle_sets_the_amplitude"], claims["initial_angle_sets_the_location"]
    fmu, torque = claims["fmu_vs_closed_form"], claims["torque_ratio_is_inverse_shaft_ratio"]
    o = summary["original_design_deg"]
    return [
        f"- The phase angle sets how much the shaft ratio fluctuates: (max - min)/mean of i_u over a half-turn runs "
        f"from {p['amplitude_range_percent'][0]:.2f} % (phase {p['smallest_at_phase_deg']:g} deg) to "
        f"{p['amplitude_range_percent'][1]:.2f} % (phase {p['largest_at_phase_deg']:g} deg) at initial angle "
        f"{o['initial_angle']:g} deg.",
        f"- The initial angle sets where it sits: over the initial angle (phase {o['phase_angle']:g} deg) the amplitude "
        f"stays as it is (spread {i['amplitude_spread_percent_points']:.1e} percentage points), while the most direct "
        f"point (2nd harmonic's peak) moves by {i['location_slope_deg_per_deg']:.4f} deg per deg of initial angle.",
        f"- The FMU agrees with the closed form of DESIGN.md 2.1 to {fmu['amplitude_max_difference_percent_points']:.1e} "
        f"percentage points in amplitude and {fmu['peak_angle_max_difference_deg']:.1e} deg in location.",
        f"- Pinion torque over steering-wheel torque is 1/i_u (power balance) within "
        f"{100 * torque['max_relative_difference']:.2f} % on a loaded ramp; without the steering-wheel damping's drag "
        f"c_sw omega, within {torque['max_relative_difference_without_damping_drag']:.1e}.",
    ]
