"""The study: the three manoeuvres at one parameter set, written to a directory.

``study(out="study")`` runs the swept sine, constant-radius cornering and steer release
(:mod:`steering_harness.manoeuvres`), and writes

- ``indices.csv`` and ``indices.json``: every index with unit and meaning;
- ``theory_check.csv``: simulated indices beside the linear theory of
  :mod:`steering_harness.theory` (rigid steering, gear compliance as C_f,eff, full linear
  steering model) and the free-control stability verdict;
- ``frequency_response.csv``: the swept sine's gain and phase curves;
- four PNG figures and ``README.md`` that shows them with the tables.

With ``sweep_step`` (``study --sweep-step 45``) it also runs the parameter studies: the
ratio study into ``ratio/`` (:mod:`steering_harness.ratio_study`) and a coarse sweep over the
phase and initial angles into ``coarse_sweep/`` (:mod:`steering_harness.sweeps`, findings
and recommendation by :mod:`steering_harness.findings`), and links them from README.md.
"""

from __future__ import annotations

import csv
import datetime
import json
import math
import pathlib
import sys
import time as wallclock
from dataclasses import asdict
from typing import Mapping

import numpy as np

from . import by_wire
from . import feel
from . import law_comparison
from . import indices as ix
from . import plots
from . import ratio_study as rs
from . import sweeps
from . import theory as th
from .design_spaces import SBW_SPEED_LAW, SBW_SPEED_LAW_COARSE
from .drivers import SweptSine
from .fmu import SteeringModel, default_fmu_path, read_steering_constants
from .manoeuvres import RELEASE_SPEED, SWEPT_SINE_SPEED, constant_radius, steer_release, swept_sine
from .output import format_number, json_ready
from .units import DEG, to_display, to_kmh
from .vehicle import Vehicle

CIRCLE_SETTLE_TIME = 10.0
"""Straight-ahead settling on the circle before the speed ramp, s."""


def describe_setup(model: SteeringModel, steering_parameters: Mapping[str, float] | None, vehicle: Vehicle) -> str:
    """One line naming the parameters a reader of a figure needs."""
    p = dict(model.parameters)
    p.update(steering_parameters or {})
    deg = math.degrees
    return (f"joints: bend {deg(p['cardan.bendAngle1']):.0f}/{deg(p['cardan.bendAngle2']):.0f} deg, phase "
            f"{deg(p['cardan.phaseAngle']):.0f} deg, plane {deg(p['cardan.planeAngle']):.0f} deg, initial "
            f"{deg(p['cardan.initialAngle']):.0f} deg; gear {p['gear.stiffness']:g} N.m/rad; car {vehicle.mass:.0f} kg, "
            f"a/b {vehicle.cg_to_front_axle:.2f}/{vehicle.cg_to_rear_axle:.2f} m, C_f/C_r "
            f"{vehicle.front_cornering_stiffness / 1e3:.0f}/{vehicle.rear_cornering_stiffness / 1e3:.0f} kN/rad, "
            f"trail {1000 * vehicle.trail:.0f} mm" + _low_speed_setup(vehicle))


def _low_speed_setup(vehicle: Vehicle) -> str:
    """The car's low-speed moments for the set-up line, when they are on."""
    parts = []
    if vehicle.weight_moment() is not None:
        parts.append(f"kingpin inclination {math.degrees(vehicle.kingpin_inclination):.1f} deg, caster "
                     f"{math.degrees(vehicle.caster_angle):.1f} deg, scrub radius {1000 * vehicle.scrub_radius:.0f} mm")
    if vehicle.bore_patch() is not None:
        parts.append(f"bore torque {vehicle.bore_patch().level:.0f} N.m per wheel (mu {vehicle.bore_friction:g})")
    return "; " + ", ".join(parts) if parts else ""


def theory_check(swept, radius_indices, steering: th.SteeringConstants, vehicle: Vehicle,
                 release_speed: float = RELEASE_SPEED) -> list[dict]:
    """Rows (quantity, unit, simulated, rigid, compliance, full linear) comparing the run with the theory."""
    i = steering.overall_ratio
    cf_eff = th.effective_front_cornering_stiffness(vehicle, steering)
    v = swept.speed
    fg, fd = swept.gain_frequency, swept.delay_frequency

    def responses(f):
        rigid = (th.yaw_rate_transfer_function(v, vehicle, i).frequency_response(f),
                 th.lateral_acceleration_transfer_function(v, vehicle, i).frequency_response(f))
        comp = (th.yaw_rate_transfer_function(v, vehicle, i, cf_eff).frequency_response(f),
                th.lateral_acceleration_transfer_function(v, vehicle, i, cf_eff).frequency_response(f))
        full = th.compliant_angle_input_response(f, v, vehicle, steering)
        return rigid, comp, full

    g_rigid, g_comp, g_full = (abs(x[0]) for x in responses(fg))
    p_rigid, p_comp, p_full = (float(np.angle(x[1])) for x in responses(fd))
    grad_rigid = th.steering_wheel_angle_gradient(vehicle, i)
    grad_comp = th.steering_wheel_angle_gradient(vehicle, i, cf_eff)
    low = radius_indices.gradient_low
    sw_rigid = th.steady_state_steering_wheel_angle(radius_indices.radius, low, vehicle, i)
    sw_comp = th.steady_state_steering_wheel_angle(radius_indices.radius, low, vehicle, i, cf_eff)
    v_rigid = th.free_control_critical_speed(vehicle, steering)
    v_full = th.free_control_critical_speed(vehicle, steering, rigid=False)
    ev_rigid = _steering_mode(th.free_control_eigenvalues(release_speed, vehicle, steering))
    ev_full = _steering_mode(th.free_control_eigenvalues(release_speed, vehicle, steering, rigid=False))
    nan = math.nan

    def row(quantity, unit, simulated, rigid, compliance, full):
        """A table row: SI values in, the units people quote out."""
        values = [to_display(x, unit)[0] for x in (simulated, rigid, compliance, full)]
        return dict(quantity=quantity, unit=to_display(0.0, unit)[1], simulated=values[0], rigid_theory=values[1],
                    compliance_theory=values[2], full_linear_model=values[3])

    kmh, release_kmh = to_kmh(swept.speed), to_kmh(release_speed)
    return [
        row(f"yaw-rate gain at {fg:g} Hz, {kmh:.0f} km/h", "1/s", swept.yaw_rate_gain, g_rigid, g_comp, g_full),
        row(f"steady-state yaw-rate gain, {kmh:.0f} km/h", "1/s", nan,
            th.steady_state_yaw_rate_gain(v, vehicle, i), th.steady_state_yaw_rate_gain(v, vehicle, i, cf_eff),
            abs(th.compliant_angle_input_response(1e-6, v, vehicle, steering)[0])),
        row(f"lateral-acceleration phase at {fd:g} Hz", "rad", swept.lateral_acceleration_phase, p_rigid, p_comp, p_full),
        row(f"lateral-acceleration delay at {fd:g} Hz", "s", swept.lateral_acceleration_delay,
            ix.delay_time(p_rigid, fd), ix.delay_time(p_comp, fd), ix.delay_time(p_full, fd)),
        row("steering-wheel angle gradient, R = %g m" % radius_indices.radius, "rad/(m/s^2)",
            radius_indices.steering_wheel_angle_gradient, grad_rigid, grad_comp, nan),
        row("steering-wheel angle at 0.05 g", "rad", radius_indices.steering_wheel_angle_at_low, sw_rigid, sw_comp, nan),
        row("stability factor K", "s^2/m^2", nan, th.stability_factor(vehicle), th.stability_factor(vehicle, cf_eff), nan),
        row("effective front cornering stiffness", "N/rad", nan, vehicle.front_cornering_stiffness, cf_eff, nan),
        row("free control: critical speed (none below 100 m/s = NaN)", "m/s", nan,
            nan if v_rigid is None else v_rigid, nan, nan if v_full is None else v_full),
        row(f"free control at {release_kmh:.0f} km/h: steering-mode frequency", "Hz", nan,
            ev_rigid[0], nan, ev_full[0]),
        row(f"free control at {release_kmh:.0f} km/h: steering-mode damping ratio", "1", nan,
            ev_rigid[1], nan, ev_full[1]),
    ]


def _steering_mode(eigenvalues) -> tuple[float, float]:
    """(frequency Hz, damping ratio) of the slowest-decaying oscillatory mode."""
    oscillatory = [e for e in eigenvalues if e.imag > 1e-6]
    if not oscillatory:
        return math.nan, math.nan
    e = max(oscillatory, key=lambda z: z.real)
    return abs(e) / (2 * math.pi), -e.real / abs(e)


def _figures(out: pathlib.Path, setup: str, steering: th.SteeringConstants, vehicle: Vehicle, swept, circle, release,
             *, sweep: SweptSine, ramp_start: float) -> dict[str, str]:
    """The study's four figures, with the linear theory drawn beside the runs; returns name -> caption."""
    sine_history, sine = swept
    radius_history, radius = circle
    release_history, release = release
    i = steering.overall_ratio
    cf_eff = th.effective_front_cornering_stiffness(vehicle, steering)
    f = sine.curve["frequency"]
    v = sine.speed
    sine_theory = {
        "rigid steering, on-centre ratio": (f, th.yaw_rate_transfer_function(v, vehicle, i).frequency_response(f),
                                            th.lateral_acceleration_transfer_function(v, vehicle, i).frequency_response(f)),
        "gear compliance as C_f,eff": (f, th.yaw_rate_transfer_function(v, vehicle, i, cf_eff).frequency_response(f),
                                       th.lateral_acceleration_transfer_function(v, vehicle, i, cf_eff).frequency_response(f)),
        "full linear steering model": (f, *th.compliant_angle_input_response(f, v, vehicle, steering)),
    }
    ay = np.linspace(radius.gradient_low * 0.5, radius.gradient_high * 1.1, 50)
    radius_theory = {
        "rigid steering, on-centre ratio": (ay, th.steady_state_steering_wheel_angle(radius.radius, ay, vehicle, i)),
        "gear compliance as C_f,eff": (ay, th.steady_state_steering_wheel_angle(radius.radius, ay, vehicle, i, cf_eff)),
    }
    figures = {
        "swept_sine_time.png": "Swept sine: steering input and the car's responses over time.",
        "swept_sine_frequency_response.png": "Swept sine: yaw-rate and lateral-acceleration gain and phase over frequency, "
                                             "coherence, and the linear theory. Ripple on the co-simulated curves is the "
                                             "harmonic distortion of the universal joints' fluctuating ratio (neutral "
                                             "joints give smooth curves).",
        "constant_radius.png": "Constant radius: steering-wheel angle over lateral acceleration, and the radius held.",
        "steer_release.png": "Steer release: yaw rate, steering-wheel angle and torque around the release.",
    }
    plots.swept_sine_time(sine_history, sine, out / "swept_sine_time.png", setup=setup, sweep=sweep)
    plots.swept_sine_frequency_response(sine, out / "swept_sine_frequency_response.png", setup=setup, theory=sine_theory)
    plots.constant_radius(radius_history, radius, out / "constant_radius.png", setup=setup, ramp_start=ramp_start,
                          theory=radius_theory)
    plots.steer_release(release_history, release, out / "steer_release.png", setup=setup)
    return figures


def study(fmu_path=None, *, out="study", vehicle: Vehicle = Vehicle(), steering_parameters: Mapping[str, float] | None = None,
          progress: bool = True, sweep_step: float | None = None, sweep_settings: str | None = None,
          workers: int | None = None, scheduler: str | None = None, steering_feel: bool = True,
          steer_by_wire: bool = True) -> dict:
    """Runs the three manoeuvres and writes the study directory ``out``; returns the indices by manoeuvre.

    ``steering_feel`` adds the steering-feel part in ``out``/feel (:mod:`steering_harness.feel`:
    the weave on the manual system and the three EPS presets, the joints' torque ripple with the
    assist motor's rotor in the loop and out of it, the free-control steering mode in theory and
    simulation).

    ``steer_by_wire`` adds the steer-by-wire part in ``out``/by_wire (:mod:`steering_harness.by_wire`:
    each steer-by-wire preset beside the mechanical ones through the three manoeuvres, the weave,
    returnability and parking, and the clutch closing mid-turn).

    ``sweep_step`` (rad) adds the ratio study and a coarse sweep (module docstring) with
    ``sweep_settings`` (default: the sweep's), on ``workers`` local processes or the Dask
    cluster at ``scheduler``.
    """
    fmu_path = default_fmu_path() if fmu_path is None else pathlib.Path(fmu_path)
    model = SteeringModel(fmu_path)
    model.check_parameters(steering_parameters)
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    started = wallclock.perf_counter()
    setup = describe_setup(model, steering_parameters, vehicle)
    steering = read_steering_constants(model, steering_parameters)

    sweep = SweptSine()
    t0 = wallclock.perf_counter()
    sine_history, sine = swept_sine(model, speed=SWEPT_SINE_SPEED, vehicle=vehicle,
                                    steering_parameters=steering_parameters, progress=progress)
    t1 = wallclock.perf_counter()
    radius_history, radius = constant_radius(model, settle_time=CIRCLE_SETTLE_TIME, vehicle=vehicle,
                                             steering_parameters=steering_parameters, progress=progress)
    t2 = wallclock.perf_counter()
    release_history, release = steer_release(model, speed=RELEASE_SPEED, vehicle=vehicle,
                                             steering_parameters=steering_parameters, progress=progress)
    t3 = wallclock.perf_counter()
    ramp_start = CIRCLE_SETTLE_TIME

    if progress:
        sys.stderr.write("study: writing figures and tables\n")
    figures = _figures(out, setup, steering, vehicle, (sine_history, sine), (radius_history, radius),
                       (release_history, release), sweep=sweep, ramp_start=ramp_start)

    manoeuvres = {"swept_sine": sine, "constant_radius": radius, "steer_release": release}
    check = theory_check(sine, radius, steering, vehicle)
    wall = {"swept_sine": t1 - t0, "constant_radius": t2 - t1, "steer_release": t3 - t2}
    _write_indices(out, manoeuvres)
    _write_theory_check(out / "theory_check.csv", check)
    _write_frequency_response(out / "frequency_response.csv", sine)
    t4 = wallclock.perf_counter()
    feel_summary = (feel.feel_study(model, out / "feel", vehicle=vehicle, steering_parameters=steering_parameters,
                                    setup=setup) if steering_feel else None)
    if feel_summary is not None:
        wall["steering_feel"] = wallclock.perf_counter() - t4
    t5 = wallclock.perf_counter()
    by_wire_summary = (by_wire.by_wire_study(model, out / "by_wire", vehicle=vehicle,
                                             steering_parameters=steering_parameters, setup=setup, progress=progress)
                       if steer_by_wire else None)
    if by_wire_summary is not None:
        wall["steer_by_wire"] = wallclock.perf_counter() - t5
    total = wallclock.perf_counter() - started
    parameters = dict(model.parameters)
    parameters.update(steering_parameters or {})
    summary = {
        "generated": datetime.datetime.now().isoformat(timespec="seconds"),
        "fmu": str(fmu_path), "guid": model.description.guid,
        "steering_parameters": parameters, "vehicle": asdict(vehicle),
        "steering_constants": asdict(steering),
        "wall_time_s": {"total": total, **wall},
        "indices": {name: {n: {"value": val, "unit": unit, "description": d} for n, val, unit, d in ix.rows()}
                    for name, ix in manoeuvres.items()},
        "theory_check": check,
    }
    if feel_summary is not None:
        summary["steering_feel"] = feel_summary
    if by_wire_summary is not None:
        summary["steer_by_wire"] = by_wire_summary
    (out / "indices.json").write_text(json.dumps(json_ready(summary), indent=2, allow_nan=False) + "\n")
    _write_readme(out / "README.md", summary, manoeuvres, check, figures, setup,
                  (feel.readme_lines(feel_summary) if feel_summary is not None else [])
                  + (by_wire.readme_lines(by_wire_summary) if by_wire_summary is not None else []))
    if sweep_step is not None:
        _parameter_studies(fmu_path, out, vehicle=vehicle, steering_parameters=steering_parameters, step=sweep_step,
                           settings=sweep_settings, workers=workers, scheduler=scheduler, progress=progress)
        total = wallclock.perf_counter() - started
    if progress:
        sys.stderr.write(f"study: done in {total:.1f} s, written to {out}/\n")
    return {name: ix.as_dict() for name, ix in manoeuvres.items()}


def _parameter_studies(fmu_path, out: pathlib.Path, *, vehicle: Vehicle, steering_parameters, step: float,
                       settings: str | None, workers: int | None, scheduler: str | None, progress: bool) -> None:
    """The ratio study, a coarse sweep over the joints' angles and one over the speed-dependent
    steer-by-wire law (:data:`~steering_harness.design_spaces.SBW_SPEED_LAW_COARSE`) with its
    recommended law beside the joints' best phasing and the presets
    (:mod:`steering_harness.law_comparison`), beside the study, and README sections that link them."""
    started = wallclock.perf_counter()
    ratio = rs.ratio_study(fmu_path, out=out / "ratio", steering_parameters=steering_parameters, progress=progress)
    findings = sweeps.sweep(fmu_path, out=out / "coarse_sweep", step=step, settings=settings or sweeps.DEFAULT_SETTINGS,
                            vehicle=vehicle, steering_parameters=steering_parameters, workers=workers,
                            scheduler=scheduler, progress=progress)
    run = findings["sweep"]["run"]
    rec = findings["recommendation"]
    per, cor = findings["periodicity"], findings["correlation"]
    lines = [
        "",
        "## Parameter studies: phase angle and initial angle",
        "",
        f"Run in {wallclock.perf_counter() - started:.1f} s with the study. The ratio study (FMU alone, "
        "[ratio/](ratio/ratio_study.json)):",
        "",
        *rs.describe(ratio),
        "",
        "![Ratio curves over the phase angle](ratio/ratio_phase.png)",
        "",
        "![Fluctuation amplitude and location](ratio/ratio_fluctuation.png)",
        "",
        f"A coarse sweep, step {math.degrees(step):g} deg ({run['points']} designs, {run['computed']} computed, {run['cached']} from "
        f"the cache, {run['wall_time_s']:.1f} s on {run['executor']['kind']}); all its findings in "
        "[coarse_sweep/findings.md](coarse_sweep/findings.md):",
        "",
        f"- every index repeats every 180 deg: largest relative difference {per['study_indices_max_relative']:.2g} over "
        f"the study's indices, {per['max_relative']:.2g} over all ({per['worst_index']});",
        f"- yaw-rate gain against release magnitude ratio over the grid: r = {cor['yaw_rate_gain_vs_magnitude_ratio']:.3f};",
        f"- Pareto set: {rec['pareto_count']} of {rec['designs_considered']} designs; recommended design under the "
        f"default weights: phase angle {rec['recommended']['phase_angle']:g} deg, initial angle "
        f"{rec['recommended']['initial_angle']:g} deg.",
        "",
        "The full sweep (18 x 18): `python -m steering_harness sweep --step 10 --out study/sweep`; other weights: "
        "`python -m steering_harness recommend --sweep study/sweep --weight yaw_rate_gain=2`.",
        "",
    ]
    # The study's question asked of the steer-by-wire law: a coarse sweep over its four parameters,
    # then its recommended law beside the joints' best phasing and the presets.
    law_started = wallclock.perf_counter()
    space = SBW_SPEED_LAW
    law_grid = {space.axis(k).parameter: [space.axis(k).to_si(v) for v in values]
                for k, values in SBW_SPEED_LAW_COARSE.items()}
    law = sweeps.sweep(fmu_path, space=space, out=out / "law_sweep", grid=law_grid,
                       settings=settings or sweeps.DEFAULT_SETTINGS, vehicle=vehicle,
                       steering_parameters=steering_parameters, workers=workers, scheduler=scheduler, progress=progress)
    law_sweep_wall = wallclock.perf_counter() - law_started
    comparison = law_comparison.compare(out / "law_sweep", out / "coarse_sweep", out / "law_comparison",
                                        fmu_path=fmu_path, workers=workers, scheduler=scheduler, progress=progress)
    law_run, law_rec = law["sweep"]["run"], law["recommendation"]
    trading = [space.axis(k).label for k in law["directions"]["trading_axes"]]
    lines += [
        "## Parameter studies: the speed-dependent steer-by-wire law",
        "",
        f"The same question asked of the ratio law (`sbw.ratioLaw` 1 on the preset `sbw-speed`): a coarse sweep over "
        + ", ".join(f"{space.axis(k).label} {{{', '.join(f'{x:g}' for x in v)}}}" for k, v in SBW_SPEED_LAW_COARSE.items())
        + " "
        f"(m/s for the speeds; {law_run['points']} designs with the baseline and the lines through it, "
        f"{law_run['computed']} computed, {law_run['wall_time_s']:.1f} s on {law_run['executor']['kind']}), then the "
        f"comparison ({wallclock.perf_counter() - law_started - law_sweep_wall:.1f} s, presets "
        f"{', '.join(law_comparison.PRESETS)} run at the sweep's settings); {wallclock.perf_counter() - law_started:.1f} s "
        "in all. Findings in [law_sweep/findings.md](law_sweep/findings.md).",
        "",
        f"- Recommended law under the default weights: {space.long_text(space.from_dict(law_rec['recommended']))} "
        f"(Pareto set: {law_rec['pareto_count']} of {law_rec['designs_considered']} designs; the baseline "
        f"{'is' if law_rec['original_in_pareto_set'] else 'is not'} in it);",
        f"- yaw-rate gain against release magnitude ratio over the law's grid: r = "
        f"{format_number(law['correlation']['yaw_rate_gain_vs_magnitude_ratio'], 3)} (over the joints' grid above: "
        f"{format_number(cor['yaw_rate_gain_vs_magnitude_ratio'], 3)});",
        "- parameters that trade the weighted indices off by themselves: "
        + (", ".join(trading) if trading else "none") + ".",
        "",
        *law_comparison.summary_lines(comparison, "law_comparison"),
        "",
        "The full law sweep (4 x 4 x 4 x 4 less the 48 designs whose blend does not start below its end: 208, with the "
        "baseline and its lines 223 designs): `make sweep-law`, which also sets its recommended law beside the full "
        "joint sweep's best phasing (`make sweep`).",
        "",
    ]
    with open(out / "README.md", "a") as f:
        f.write("\n".join(lines))


def _write_indices(out: pathlib.Path, manoeuvres: dict) -> None:
    with open(out / "indices.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["manoeuvre", "index", "value", "unit", "description"])
        for name, indices in manoeuvres.items():
            for index, value, unit, description in indices.display_rows():
                writer.writerow([name, index, f"{value:.10g}", unit, description])


def _write_theory_check(path: pathlib.Path, rows: list[dict]) -> None:
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (f"{v:.10g}" if isinstance(v, float) else v) for k, v in row.items()})


def _write_frequency_response(path: pathlib.Path, indices) -> None:
    c = indices.curve
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["frequency_Hz", "yaw_rate_gain_1_per_s", "yaw_rate_phase_deg",
                         "lateral_acceleration_gain_m_per_s2_per_rad", "lateral_acceleration_phase_deg"])
        for row in c:
            f, gain_r, phase_r, gain_ay, phase_ay = row
            writer.writerow([f"{x:.8g}" for x in (f, gain_r, phase_r / DEG, gain_ay, phase_ay / DEG)])


def _setup_table(summary: dict) -> list[str]:
    """The README's set-up section: FMU parameters and on-centre constants beside the car."""
    p = summary["steering_parameters"]
    vehicle = summary["vehicle"]
    st = summary["steering_constants"]
    deg = math.degrees
    lines = [
        "## Set-up",
        "",
        "| steering (FMU parameters) | value | car | value |",
        "|---|---|---|---|",
    ]
    left = [
        ("bend angles beta1 / beta2", f"{deg(p['cardan.bendAngle1']):.1f} / {deg(p['cardan.bendAngle2']):.1f} deg"),
        ("phase angle alpha", f"{deg(p['cardan.phaseAngle']):.1f} deg"),
        ("plane angle psi", f"{deg(p['cardan.planeAngle']):.1f} deg"),
        ("initial angle theta0", f"{deg(p['cardan.initialAngle']):.1f} deg"),
        ("gear stiffness k_g", f"{p['gear.stiffness']:g} N.m/rad"),
        ("on-centre overall ratio i", f"{st['overall_ratio']:.4f}"),
        ("on-centre shaft ratio i_u", f"{st['shaft_ratio']:.4f}"),
        ("gear stiffness at the wheels k_w", f"{st['gear_stiffness'] / (st['pinion_radius'] * st['linkage_ratio']) ** 2:.0f} N.m/rad"),
    ]
    right = [
        ("mass m", f"{vehicle['mass']:g} kg"),
        ("a / b", f"{vehicle['cg_to_front_axle']:g} / {vehicle['cg_to_rear_axle']:g} m"),
        ("yaw inertia I_z", f"{vehicle['yaw_inertia']:g} kg.m2"),
        ("C_f / C_r (axle)", f"{vehicle['front_cornering_stiffness'] / 1e3:g} / {vehicle['rear_cornering_stiffness'] / 1e3:g} kN/rad"),
        ("trails t_p / t_m", f"{1e3 * vehicle['pneumatic_trail']:g} / {1e3 * vehicle['caster_trail']:g} mm"),
        ("", ""), ("", ""), ("", ""),
    ]
    for (a, b), (c, d) in zip(left, right):
        lines.append(f"| {a} | {b} | {c} | {d} |")
    return lines


def _write_readme(path: pathlib.Path, summary: dict, manoeuvres: dict, check: list[dict], figures: dict, setup: str,
                  feel_lines: list[str]) -> None:
    """The study's README.md: set-up, indices, the theory check, figures and how the indices are obtained."""
    wall = summary["wall_time_s"]
    lines = [
        "# Steering-system study: swept sine, constant radius, steer release",
        "",
        f"Generated by `python -m steering_harness study` on {summary['generated']} from `{summary['fmu']}` "
        f"(guid {summary['guid']}) in {wall['total']:.1f} s wall time "
        f"(swept sine {wall['swept_sine']:.1f} s, constant radius {wall['constant_radius']:.1f} s, "
        f"steer release {wall['steer_release']:.1f} s"
        + (f", steering feel {wall['steering_feel']:.1f} s" if "steering_feel" in wall else "")
        + (f", steer-by-wire {wall['steer_by_wire']:.1f} s" if "steer_by_wire" in wall else "") + ").",
        "",
        "Sign convention ISO 8855: positive angles, yaw rate and lateral acceleration mean left. "
        "Each manoeuvre co-simulates the steering FMU with a 2-DOF single-track car at 1 ms; every index "
        "below comes from the FMU's outputs and the car's response.",
        "",
    ]
    lines += _setup_table(summary)
    lines += ["", "## Indices", "", "| manoeuvre | index | value | unit | meaning |", "|---|---|---|---|---|"]
    for name, indices in manoeuvres.items():
        for index, value, unit, description in indices.display_rows():
            lines.append(f"| {name.replace('_', ' ')} | `{index}` | {format_number(value, 5)} | {unit} | {description} |")
    lines += ["", "## Cross-check with the linear theory", "",
              "Rigid: single track with the FMU's on-centre overall ratio. Compliance: the gear stiffness folded "
              "into the front axle, C_f,eff = C_f / (1 + C_f (t_p + t_m) / k_w). Full linear model: the steering "
              "system linearised on centre (rack inertia, gear compliance and dampings) with the single track. "
              "The universal joints make the real ratio vary with the steering-wheel angle, which the on-centre "
              "theory does not see: the differences measure that effect.", "",
              "| quantity | unit | simulated | rigid | compliance | full linear |", "|---|---|---|---|---|---|"]
    for row in check:
        lines.append(f"| {row['quantity']} | {row['unit']} | {format_number(row['simulated'], 5)} | {format_number(row['rigid_theory'], 5)} | "
                     f"{format_number(row['compliance_theory'], 5)} | {format_number(row['full_linear_model'], 5)} |")
    lines += ["", "## Figures", ""]
    for name, caption in figures.items():
        lines += [f"**{caption}**", "", f"![{caption}]({name})", ""]
    lines += feel_lines
    lines += [
        "## How the indices are obtained", "",
        "- Swept sine (ISO 7401 style): angle input, 4 cycles at the lowest frequency, a linear sweep, 10 cycles "
        "at the highest, then straight ahead until the response has died away. The transfer functions are the "
        "H1 estimate P_xy/P_xx over the whole record (a complete transient, so no leakage); the coherence comes "
        "from Welch averaging of Hann segments (4 cycles of the lowest frequency, 50 % overlap). Delay time "
        "tau = -phase / (360 f).",
        "- Constant radius (ISO 4138 style): a driver holds R with feedforward from the steady-state need and PI "
        "feedback on the curvature r/V; the speed rises at 0.15 m/s^2. Gradient: least-squares slope of the "
        "steering-wheel angle over the lateral acceleration (m/s^2) between 0.05 g and 0.4 g, in deg/(m/s^2) "
        "(also per g, g = 9.80665 m/s^2).",
        "- Steer release (ISO 17288 style): angle mode to a steady 4 m/s^2, the wheel held still, then torque "
        "mode with 0 N.m at a communication point. Yaw-rate magnitude ratio = (first peak after release - value "
        "at release) / (final steady value - value at release); above 1 means the yaw rate overshoots through "
        "straight running.",
        "",
        f"Set-up in one line: {setup}.",
        "",
    ]
    path.write_text("\n".join(lines))
