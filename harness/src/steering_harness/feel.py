"""The study's "steering feel" part (issue 9): the on-centre weave on the manual system and the
three EPS presets, and the torque ripple the Cardan joints add when the assist acts above them.

Weave: :func:`~steering_harness.manoeuvres.weave` (100 km/h, 0.2 Hz, sized for 2 m/s^2) with
each preset; the indices go to ``weave_indices.csv``/``.json``, the loops to one figure of
cross plots.

Ripple: the FMU alone (:func:`~steering_harness.ratio_study.ratio_curve`), the steering wheel
turned by a slow ramp from -180 to +180 deg at 10 deg/s at standstill (``vehicle.speed`` 0, the
assist at its full gain) against a steady aligning load, a constant moment on each kingpin.
A lossless joint passes ``T_in = i_u T_out``: with column assist the driver holds
``i_u T_g / (1 + G)``, the ratio's fluctuation (period 180 deg) passes into the steering-wheel
torque; with pinion assist ``i_u T_g / (1 + G i_u)``, most of it cancels. The ripple is the
torque with its smooth trend taken out (:func:`~steering_harness.indices.ripple`), compared at
two phase angles.
"""

from __future__ import annotations

import csv
import json
import math
import pathlib
from typing import Mapping

import numpy as np

from . import indices as ix
from . import plots
from .fmu import SteeringModel
from .manoeuvres import weave
from .output import format_number, json_ready
from .ratio_study import ratio_curve
from .units import DEG, to_display
from .vehicle import Vehicle

FEEL_PRESETS = ("manual", "column-eps", "pinion-eps", "rack-eps")
"""The systems the weave compares."""
RIPPLE_CASES = (("column-eps", 0.0), ("column-eps", 90.0 * DEG), ("pinion-eps", 0.0), ("pinion-eps", 90.0 * DEG))
"""(preset, cardan.phaseAngle in rad) of the ripple ramps."""
RIPPLE_SPAN = (-math.pi, math.pi)
"""Steering-wheel angles of the ripple ramp, rad (-180 to +180 deg)."""
RIPPLE_RATE = 10.0 * DEG
"""Steering-wheel speed of the ripple ramp, rad/s."""
RIPPLE_KINGPIN_MOMENT = 100.0
"""Steady aligning load of the ripple ramp: the moment on each kingpin, N.m."""


def torque_ripple(fmu_path, *, preset: str | None, phase_angle: float, span: tuple[float, float] = RIPPLE_SPAN,
                  rate: float = RIPPLE_RATE, kingpin_moment: float = RIPPLE_KINGPIN_MOMENT,
                  steering_parameters: Mapping[str, float] | None = None) -> dict:
    """Steering-wheel torque over a slow ramp with ``preset`` at ``phase_angle`` (rad), and its
    ripple: ``{"angle", "torque", "ripple" (arrays: rad, N.m, N.m), "peak_to_peak" (N.m),
    "mean_torque" (N.m)}``."""
    model = SteeringModel.of(fmu_path)
    parameters = model.parameter_set(preset, steering_parameters)
    initial = parameters.get("cardan.initialAngle", model.parameters["cardan.initialAngle"])
    curve = ratio_curve(model, phase_angle=phase_angle, initial_angle=initial, span=span, rate=rate,
                        kingpin_moment=kingpin_moment, steering_parameters=parameters, model=model)
    angle, torque = curve["steeringWheel.angle"], curve["steeringWheel.torque"]
    residual, ptp = ix.ripple(angle, torque)
    return {"angle": angle, "torque": torque, "ripple": residual, "peak_to_peak": ptp,
            "mean_torque": float(np.mean(torque))}


def feel_study(fmu_path, out, *, vehicle: Vehicle = Vehicle(), steering_parameters: Mapping[str, float] | None = None,
               setup: str = "", progress: bool = False) -> dict:
    """Writes the steering-feel part into ``out`` (a directory, e.g. study/feel): weave indices
    (CSV, JSON), cross plots, torque ripple (CSV, JSON, figure). Returns the summary (SI)."""
    model = SteeringModel.of(fmu_path)
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    weaves = {name: weave(model, preset=name, vehicle=vehicle, steering_parameters=steering_parameters,
                          progress=progress) for name in FEEL_PRESETS}
    plots.weave_cross_plots(weaves, out / "weave_cross_plots.png", setup=setup)
    with open(out / "weave_indices.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["preset", "index", "value", "unit", "description"])
        for name, (_, indices) in weaves.items():
            for index, value, unit, description in indices.display_rows():
                writer.writerow([name, index, f"{value:.10g}", unit, description])

    ripples = {}
    for preset, phase in RIPPLE_CASES:
        ripples[f"{preset}, phase {phase / DEG:.0f} deg"] = (preset, phase, torque_ripple(
            model, preset=preset, phase_angle=phase, steering_parameters=steering_parameters))
    plots.torque_ripple({label: (r["angle"], r["torque"], r["ripple"]) for label, (_, _, r) in ripples.items()},
                        out / "torque_ripple.png",
                        setup=f"ramp {RIPPLE_SPAN[0] / DEG:.0f} to {RIPPLE_SPAN[1] / DEG:.0f} deg at "
                              f"{RIPPLE_RATE / DEG:.0f} deg/s, standstill, {RIPPLE_KINGPIN_MOMENT:g} N.m on each "
                              f"kingpin; ripple = torque less a cubic fitted with the 180-deg harmonics; " + setup)
    ripple_rows = [{"preset": preset, "phase_angle_deg": phase / DEG, "peak_to_peak_Nm": r["peak_to_peak"],
                    "mean_torque_Nm": r["mean_torque"]} for preset, phase, r in ripples.values()]
    with open(out / "torque_ripple.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(ripple_rows[0]))
        writer.writeheader()
        for row in ripple_rows:
            writer.writerow({k: (f"{v:.8g}" if isinstance(v, float) else v) for k, v in row.items()})
    summary = {"weave": {name: {n: {"value": v, "unit": u, "description": d} for n, v, u, d in ind.rows()}
                         for name, (_, ind) in weaves.items()},
               "torque_ripple": ripple_rows,
               "ripple_ramp": {"span_rad": list(RIPPLE_SPAN), "rate_rad_per_s": RIPPLE_RATE,
                               "kingpin_moment_Nm": RIPPLE_KINGPIN_MOMENT}}
    (out / "weave_indices.json").write_text(json.dumps(json_ready(summary["weave"]), indent=2, allow_nan=False) + "\n")
    (out / "torque_ripple.json").write_text(json.dumps(json_ready(ripple_rows), indent=2, allow_nan=False) + "\n")
    return summary


def readme_lines(summary: dict, folder: str = "feel") -> list[str]:
    """The study README's steering-feel section: the weave table and the ripple table."""
    weave_rows = summary["weave"]
    names = list(weave_rows)
    shown = ["torque_at_zero_ay", "torque_gradient_at_zero_ay", "ay_at_zero_torque", "steering_sensitivity",
             "angle_hysteresis", "peak_torque", "amplitude", "peak_lateral_acceleration"]
    lines = ["## Steering feel", "",
             "On-centre weave (ISO 13674-1 style): 100 km/h, steering-wheel sine at 0.2 Hz sized for a peak "
             "lateral acceleration of 2 m/s^2, 2 cycles to settle, 4 measured; the manual system (the defaults) "
             "against the three EPS presets of the .fmu.", "",
             "| index | unit | " + " | ".join(names) + " |", "|---|---|" + "---|" * len(names)]
    for index in shown:
        unit = to_display(0.0, weave_rows[names[0]][index]["unit"])[1]
        values = [format_number(to_display(weave_rows[n][index]["value"], weave_rows[n][index]["unit"])[0], 4)
                  for n in names]
        lines.append(f"| `{index}` | {unit} | " + " | ".join(values) + " |")
    lines += ["", f"![On-centre weave, cross plots]({folder}/weave_cross_plots.png)", "",
              "Torque ripple of the Cardan joints: the FMU alone, a ramp of the steering wheel from -180 to +180 deg "
              "at 10 deg/s at standstill against a steady aligning load; ripple = steering-wheel torque less its "
              "smooth trend, peak to peak.", "",
              "| preset | phase angle, deg | ripple peak to peak, N.m | mean torque, N.m |", "|---|---|---|---|"]
    for row in summary["torque_ripple"]:
        lines.append(f"| {row['preset']} | {row['phase_angle_deg']:.0f} | {format_number(row['peak_to_peak_Nm'], 4)} | "
                     f"{format_number(row['mean_torque_Nm'], 4)} |")
    lines += ["", f"![Torque ripple]({folder}/torque_ripple.png)", ""]
    return lines
