"""The findings of a sweep, checked in numbers: period, opposite trends, best and worst, Pareto, recommendation.

From a sweep's results (:func:`steering_harness.sweeps.run_sweep` or ``results.json``):

1. Period: every index at the designs shifted by 180 deg in the phase angle, the initial
   angle or both, against the design itself; the largest relative difference per index.
2. Opposite trends: the correlation coefficient (Pearson, over the grid) of the yaw-rate
   gain map with the release magnitude-ratio map, and of every pair of the study's indices.
3. Which angle moves which index: the range over the phase angle of the index averaged
   over the initial angle, and the other way round (main effects, in % of the mean).
4. Best and worst design of each index, in the direction of :mod:`steering_harness.pareto`.
5. The Pareto set of the designs over the weighted indices and the recommended design under
   the weights, with each index's improvement over the original design, and how the
   recommendation moves if one weight is doubled.

:func:`write_findings` writes ``findings.json``, ``findings.md`` and the figures.
"""

from __future__ import annotations

import concurrent.futures
import json
import math
import os
import pathlib
import sys
from typing import Mapping, Sequence

import numpy as np

from . import parameter_plots, pareto
from .output import format_number, json_ready
from .pareto import Objective
from .ratio_study import closed_form_half_turn, fluctuation, half_period_slope
from .units import round_degrees, to_display

STUDY_INDICES = tuple(o.index for o in pareto.DEFAULT_OBJECTIVES)
"""The indices mapped and reported: the study's handling indices."""

LABELS = {
    "swept_sine.yaw_rate_gain": "yaw-rate gain at 0.2 Hz",
    "swept_sine.lateral_acceleration_delay": "lateral-acceleration delay at 1 Hz",
    "swept_sine.yaw_rate_delay": "yaw-rate delay at 1 Hz",
    "constant_radius.steering_wheel_angle_gradient": "steering-wheel angle gradient",
    "constant_radius.steering_wheel_angle_at_low": "steering-wheel angle at 0.05 g",
    "steer_release.yaw_rate_magnitude_ratio": "release yaw-rate magnitude ratio",
}
"""How the figures and tables name the study's indices."""

YAW_GAIN, MAGNITUDE_RATIO = "swept_sine.yaw_rate_gain", "steer_release.yaw_rate_magnitude_ratio"


def _key(phase: float, initial: float) -> tuple[float, float]:
    return round_degrees(phase), round_degrees(initial)


class SweepTable:
    """Look-ups into a sweep's results: by design, as a grid map, over the designs of one period."""

    def __init__(self, results: Mapping) -> None:
        self.results = results
        d = results["description"]
        self.phases = [float(a) for a in d["phase_angles_deg"]]
        self.initials = [float(a) for a in d["initial_angles_deg"]]
        self.original = _key(d["original_design_deg"]["phase_angle"], d["original_design_deg"]["initial_angle"])
        self.units = results["indices"]
        self.by_design = {_key(r["phase_angle"], r["initial_angle"]): r for r in results["points"]}
        self.designs = sorted(k for k in self.by_design if 0.0 <= k[0] < 180.0 and 0.0 <= k[1] < 180.0)
        """Every distinct design of one period that the sweep ran (grid, lines, periodicity designs)."""

    def value(self, phase: float, initial: float, index: str) -> float:
        return float(self.by_design[_key(phase, initial)]["indices"][index])

    def grid(self, index: str) -> np.ndarray:
        """(phase angles x initial angles) map of ``index`` on the grid."""
        return np.array([[self.value(p, i, index) for i in self.initials] for p in self.phases])

    def over_designs(self, index: str) -> np.ndarray:
        return np.array([self.value(p, i, index) for p, i in self.designs])

    def unit(self, index: str) -> str:
        return self.units.get(index, {}).get("unit", "")


def periodicity(table: SweepTable) -> dict:
    """Largest difference of every index between a design and its 180 deg shifts."""
    d = table.results["description"]
    worst: dict[str, dict] = {}
    pairs = []
    for base in d["periodicity_points_deg"]:
        for shift in d["periodicity_shifts_deg"]:
            shifted = (base[0] + shift[0], base[1] + shift[1])
            if _key(*shifted) not in table.by_design or _key(*base) not in table.by_design:
                continue
            pairs.append({"design": list(base), "shifted": list(shifted)})
            a = table.by_design[_key(*base)]["indices"]
            b = table.by_design[_key(*shifted)]["indices"]
            for index, x in a.items():
                y = b.get(index, math.nan)
                if not (math.isfinite(x) and math.isfinite(y)):
                    continue
                absolute = abs(y - x)
                relative = absolute / abs(x) if x != 0.0 else (0.0 if y == 0.0 else math.inf)
                entry = worst.setdefault(index, {"max_relative": 0.0, "max_absolute": 0.0, "at": None})
                if relative >= entry["max_relative"]:
                    entry.update(max_relative=relative, at={"design": list(base), "shifted": list(shifted)})
                entry["max_absolute"] = max(entry["max_absolute"], absolute)
    overall = max(worst.items(), key=lambda kv: kv[1]["max_relative"]) if worst else (None, {"max_relative": math.nan})
    return {"pairs": pairs, "by_index": worst, "max_relative": overall[1]["max_relative"], "worst_index": overall[0],
            "study_indices_max_relative": max((worst[i]["max_relative"] for i in STUDY_INDICES if i in worst),
                                              default=math.nan)}


def correlations(table: SweepTable, indices: Sequence[str] = STUDY_INDICES) -> dict:
    """Pearson correlation of the grid maps: yaw gain with magnitude ratio, and every pair."""
    maps = {i: table.grid(i).ravel() for i in indices}
    matrix = {}
    for a in indices:
        matrix[a] = {}
        for b in indices:
            x, y = maps[a], maps[b]
            ok = np.isfinite(x) & np.isfinite(y)
            matrix[a][b] = (float(np.corrcoef(x[ok], y[ok])[0, 1])
                            if ok.sum() > 2 and np.std(x[ok]) > 0 and np.std(y[ok]) > 0 else math.nan)
    return {"yaw_rate_gain_vs_magnitude_ratio": matrix.get(YAW_GAIN, {}).get(MAGNITUDE_RATIO, math.nan),
            "matrix": matrix}


def main_effects(table: SweepTable, indices: Sequence[str] = STUDY_INDICES) -> dict:
    """Range over each angle of the index averaged over the other, % of the grid mean; which angle dominates."""
    out = {}
    for index in indices:
        z = table.grid(index)
        mean = float(np.nanmean(z))
        by_phase, by_initial = np.nanmean(z, axis=1), np.nanmean(z, axis=0)
        interaction = z - by_phase[:, None] - by_initial[None, :] + mean
        scale = 100.0 / abs(mean) if mean else math.nan
        phase_range = float(np.ptp(by_phase)) * scale
        initial_range = float(np.ptp(by_initial)) * scale
        out[index] = {"phase_angle_range_percent": phase_range, "initial_angle_range_percent": initial_range,
                      "interaction_range_percent": float(np.ptp(interaction)) * scale,
                      "total_range_percent": float(np.nanmax(z) - np.nanmin(z)) * scale,
                      "dominant": "phase angle" if phase_range >= initial_range else "initial angle"}
    return out


def swing(table: SweepTable, chosen: Sequence[Objective]) -> dict:
    """How much each index swings over the initial angle at each phase angle (% of the grid mean), and
    where its best initial angle sits at each phase angle: the study's "phase sets how much, initial
    angle where", in the indices."""
    out = {}
    for o in chosen:
        z = table.grid(o.index)
        mean = float(np.nanmean(z))
        by_phase = 100.0 * np.ptp(z, axis=1) / abs(mean) if mean else np.full(len(table.phases), math.nan)
        best = [table.initials[int(np.nanargmin(o.cost(row)))] for row in z]
        entry = {"swing_over_initial_percent": dict(zip((f"{p:g}" for p in table.phases), map(float, by_phase))),
                 "smallest": {"phase_angle": table.phases[int(np.nanargmin(by_phase))], "percent": float(np.nanmin(by_phase))},
                 "largest": {"phase_angle": table.phases[int(np.nanargmax(by_phase))], "percent": float(np.nanmax(by_phase))},
                 "best_initial_angle_by_phase": dict(zip((f"{p:g}" for p in table.phases), best))}
        if len(table.phases) >= 2:
            entry["best_initial_angle_slope_deg_per_deg"] = half_period_slope(table.phases, best)
        out[o.index] = entry
    return out


def line_correlations(table: SweepTable, a: str = YAW_GAIN, b: str = MAGNITUDE_RATIO) -> dict:
    """Correlation of two indices along each line of fixed phase angle (over the initial angle)."""
    za, zb = table.grid(a), table.grid(b)
    values = [float(np.corrcoef(x, y)[0, 1]) if len(x) > 2 and np.std(x) > 0 and np.std(y) > 0 else math.nan
              for x, y in zip(za, zb)]
    return {"by_phase": dict(zip((f"{p:g}" for p in table.phases), values)),
            "min": float(np.nanmin(values)) if np.any(np.isfinite(values)) else math.nan,
            "max": float(np.nanmax(values)) if np.any(np.isfinite(values)) else math.nan}


def design_ratio(results: Mapping, phase: float, initial: float) -> dict:
    """Amplitude and most direct point of i_u for a design, from the closed form of DESIGN.md 2.1."""
    p = results["description"]["steering_parameters"]
    theta, ratio = closed_form_half_turn(bend_angle_1=p["cardan.bendAngle1"], bend_angle_2=p["cardan.bendAngle2"],
                                         plane_angle=p["cardan.planeAngle"], phase_angle=math.radians(phase),
                                         initial_angle=math.radians(initial))
    f = fluctuation(theta, ratio)
    return {"amplitude_percent": f.amplitude, "most_direct_at_deg": f.peak_angle, "mean_shaft_ratio": f.mean,
            "shaft_ratio_on_centre": float(np.interp(0.0, theta, ratio))}


def best_and_worst(table: SweepTable, chosen: Sequence[Objective]) -> dict:
    """Per index: best and worst design over the swept designs, and the original design's value."""
    out = {}
    for o in chosen:
        values = table.over_designs(o.index)
        cost = o.cost(values)
        ok = np.isfinite(cost)
        if not ok.any():
            continue
        best = int(np.nanargmin(np.where(ok, cost, np.nan)))
        worst = int(np.nanargmax(np.where(ok, cost, np.nan)))
        original = table.value(*table.original, o.index)
        out[o.index] = {
            "direction": o.wording, "reason": o.reason, "weight": o.weight, "unit": table.unit(o.index),
            "best": {"phase_angle": table.designs[best][0], "initial_angle": table.designs[best][1],
                     "value": float(values[best])},
            "worst": {"phase_angle": table.designs[worst][0], "initial_angle": table.designs[worst][1],
                      "value": float(values[worst])},
            "original": original,
            "best_improvement_percent": o.improvement_percent(float(values[best]), original),
            "worst_improvement_percent": o.improvement_percent(float(values[worst]), original),
            "range_percent_of_original": 100.0 * float(np.nanmax(values) - np.nanmin(values)) / abs(original)
            if original else math.nan,
        }
    return out


def recommendation(table: SweepTable, chosen: Sequence[Objective]) -> dict:
    """Pareto set and weighted recommendation over the swept designs; one-weight-doubled sensitivity."""
    values = {o.index: table.over_designs(o.index) for o in chosen}
    reference = table.designs.index(table.original)
    result = pareto.recommend(values, chosen, reference=reference)
    best = result["recommended"]
    pareto_designs = [{"phase_angle": table.designs[k][0], "initial_angle": table.designs[k][1],
                       "score": float(result["scores"][k]),
                       "values": {o.index: float(values[o.index][k]) for o in result["objectives"]}}
                      for k in np.flatnonzero(result["pareto"])]
    pareto_designs.sort(key=lambda d: d["score"])
    sensitivity = {}
    for o in result["objectives"]:
        doubled = [Objective(x.index, x.direction, x.weight * (2.0 if x.index == o.index else 1.0), x.target, x.reason)
                   for x in chosen]
        k = pareto.recommend(values, doubled, reference=reference)["recommended"]
        sensitivity[o.index] = {"phase_angle": table.designs[k][0], "initial_angle": table.designs[k][1]}
    conflicts = []
    for k, a in enumerate(result["objectives"]):
        for b in result["objectives"][k + 1:]:
            x, y = a.cost(values[a.index]), b.cost(values[b.index])
            ok = np.isfinite(x) & np.isfinite(y)
            if ok.sum() > 2 and np.std(x[ok]) > 0 and np.std(y[ok]) > 0:
                conflicts.append({"a": a.index, "b": b.index, "cost_correlation": float(np.corrcoef(x[ok], y[ok])[0, 1])})
    conflicts.sort(key=lambda c: c["cost_correlation"])
    return {
        "weights": {o.index: o.weight for o in chosen},
        "cost_correlations": conflicts,
        "directions": {o.index: o.wording for o in chosen},
        "designs_considered": len(table.designs),
        "pareto_count": int(result["pareto"].sum()),
        "pareto_designs": pareto_designs,
        "recommended": {"phase_angle": table.designs[best][0], "initial_angle": table.designs[best][1],
                        "score": float(result["scores"][best]),
                        "values": {o.index: float(values[o.index][best]) for o in chosen}},
        "original": {"phase_angle": table.original[0], "initial_angle": table.original[1],
                     "score": float(result["scores"][reference]),
                     "values": {o.index: float(values[o.index][reference]) for o in chosen}},
        "improvement_percent": result["improvement_percent"],
        "original_in_pareto_set": bool(result["pareto"][reference]),
        "if_one_weight_doubled": sensitivity,
        "_pareto_mask": result["pareto"], "_scores": result["scores"],
    }


def analyse(results: Mapping, chosen: Sequence[Objective] | None = None) -> dict:
    """Every finding of the module docstring, as a JSON-ready dict (plus two arrays under ``_`` keys)."""
    table = SweepTable(results)
    known = list(results["indices"])
    chosen = list(chosen) if chosen is not None else pareto.objectives(known=known)
    rec = recommendation(table, chosen)
    correlation = correlations(table)
    correlation["yaw_rate_gain_vs_magnitude_ratio_along_fixed_phase"] = line_correlations(table)
    rec["ratio"] = {
        "original": design_ratio(results, *table.original),
        "recommended": design_ratio(results, rec["recommended"]["phase_angle"], rec["recommended"]["initial_angle"]),
    }
    return {
        "sweep": {"description": results["description"], "run": results["run"]},
        "periodicity": periodicity(table),
        "correlation": correlation,
        "swing": swing(table, [o for o in chosen if o.index in STUDY_INDICES] or chosen),
        "main_effects": main_effects(table),
        "best_and_worst": best_and_worst(table, chosen),
        "recommendation": rec,
    }


# --- writing ----------------------------------------------------------------------------------------

def _label(index: str) -> str:
    return LABELS.get(index, index)


def _displayed(unit: str):
    """The function that turns an SI value of ``unit`` into the unit the tables show (None stays None)."""
    return lambda value: None if value is None else to_display(value, unit)[0]


def _design(d: Mapping) -> str:
    return f"({d['phase_angle']:g}, {d['initial_angle']:g})"


def figure_names(chosen: Sequence[Objective]) -> dict[str, str]:
    """File name -> caption of the figures :func:`write_findings` draws."""
    names = {f"map_{o.index.split('.', 1)[1]}.png": f"Map of the {_label(o.index)} over the phase and initial angles "
             f"({o.wording})." for o in chosen}
    names["lines_fixed_phase.png"] = "The indices over the initial angle at fixed phase angles (the original design marked)."
    names["lines_fixed_initial.png"] = "The indices over the phase angle at fixed initial angles (the original design marked)."
    names["pareto.png"] = "Pairs of the weighted indices over every design: the Pareto set, the original and the recommended design."
    return names


def _cores() -> int:
    """Cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _draw(figures: Sequence[tuple]) -> None:
    """Draws ``(function, args, keywords)`` figures, on every core this process may use.

    matplotlib draws on one core, and the nine figures of a full sweep took 5 s there, the
    longest stretch of a sweep with a core idle; a process pool of the cores draws them side
    by side (each figure is its own file: nothing comes back).
    """
    count = min(_cores(), len(figures))
    if count < 2:
        for function, args, keywords in figures:
            function(*args, **keywords)
        return
    with concurrent.futures.ProcessPoolExecutor(max_workers=count) as pool:
        for future in [pool.submit(function, *args, **keywords) for function, args, keywords in figures]:
            future.result()


def write_findings(results: Mapping, out, *, objectives: Sequence[Objective] | None = None, progress: bool = True) -> dict:
    """Analyses ``results`` and writes ``findings.json``, ``findings.md`` and the figures to ``out``."""
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    table = SweepTable(results)
    chosen = list(objectives) if objectives is not None else pareto.objectives(known=list(results["indices"]))
    findings = analyse(results, chosen)
    rec = findings["recommendation"]
    if progress:
        sys.stderr.write("sweep: writing findings and figures\n")
    marks = {"original": table.original,
             "recommended": (rec["recommended"]["phase_angle"], rec["recommended"]["initial_angle"]),
             "pareto": [table.designs[k] for k in np.flatnonzero(rec["_pareto_mask"])]}
    active = [o for o in chosen if o.weight > 0.0]
    figures = [  # the dearest first, so that the cores finish together
        (parameter_plots.index_lines, (table, chosen, out / "lines_fixed_phase.png"), {"fixed": "phase", "labels": LABELS}),
        (parameter_plots.index_lines, (table, chosen, out / "lines_fixed_initial.png"), {"fixed": "initial", "labels": LABELS}),
        (parameter_plots.pareto_pairs,
         ({o.index: table.over_designs(o.index) for o in active}, active, rec["_pareto_mask"],
          table.designs.index(marks["recommended"]), table.designs.index(table.original), out / "pareto.png"),
         {"labels": LABELS, "units": {o.index: table.unit(o.index) for o in active}}),
    ]
    for o in chosen:
        bw = findings["best_and_worst"][o.index]
        figures.append((parameter_plots.index_map, (table, o, out / f"map_{o.index.split('.', 1)[1]}.png"),
                        {"label": _label(o.index), "marks": marks,
                         "best": (bw["best"]["phase_angle"], bw["best"]["initial_angle"]),
                         "worst": (bw["worst"]["phase_angle"], bw["worst"]["initial_angle"])}))
    _draw(figures)
    clean = json_ready(findings)
    (out / "findings.json").write_text(json.dumps(clean, indent=1, allow_nan=False) + "\n")
    (out / "findings.md").write_text("\n".join(markdown(clean, figure_names(chosen))) + "\n")
    return clean


def _markdown_period(findings: Mapping) -> list[str]:
    """The header and the period check."""
    d, run = findings["sweep"]["description"], findings["sweep"]["run"]
    per = findings["periodicity"]
    o = d["original_design_deg"]
    phases, initials = d["phase_angles_deg"], d["initial_angles_deg"]
    lines = [
        "# Phase angle and initial angle: the sweep's findings",
        "",
        f"Grid: {len(phases)} phase angles x {len(initials)} initial angles "
        f"({phases[0]:g}..{phases[-1]:g} deg and {initials[0]:g}..{initials[-1]:g} deg), {run['points']} designs run in all "
        f"(grid, the original design ({o['phase_angle']:g}, {o['initial_angle']:g}) deg and the lines through it, "
        f"180 deg shifts for the period). Manoeuvre settings `{d['settings_name']}`. "
        f"Run {run['generated']}: {run['computed']} points computed, {run['cached']} from the cache, "
        f"{run['wall_time_s']:.1f} s wall on {run['executor']['kind']} ({run['executor']['workers']} workers); "
        f"{format_number(run['mean_point_wall_time_s'], 3)} s per point, "
        f"{format_number(run['manoeuvres_per_second_per_worker'], 3)} manoeuvres per second per worker. "
        "Designs are written (phase angle, initial angle) in deg.",
        "",
        "## The study's findings, checked",
        "",
        f"**Every index repeats every 180 deg.** Largest relative difference between a design and its shift by 180 deg "
        f"in the phase angle, the initial angle or both, over {len(per['pairs'])} pairs and every index: "
        f"{format_number(per['max_relative'], 3)} ({per['worst_index']}); over the study's indices "
        f"{format_number(per['study_indices_max_relative'], 3)}.",
        "",
        "| index | largest relative difference | largest absolute difference |",
        "|---|---|---|",
    ]
    for index in STUDY_INDICES:
        if index in per["by_index"]:
            e = per["by_index"][index]
            lines.append(f"| {_label(index)} | {format_number(e['max_relative'], 3)} | {format_number(e['max_absolute'], 3)} |")
    return lines


def _markdown_correlation(findings: Mapping) -> list[str]:
    """Yaw-rate gain against the magnitude ratio, and every pair of indices."""
    cor = findings["correlation"]
    lines: list[str] = []
    r = cor["yaw_rate_gain_vs_magnitude_ratio"]
    along = cor["yaw_rate_gain_vs_magnitude_ratio_along_fixed_phase"]
    lines += [
        "",
        f"**The yaw-rate gain and the release magnitude ratio run opposite.** Correlation coefficient of their maps "
        f"over the grid: r = {format_number(r, 3)}"
        + (" (they do run opposite" if r is not None and r < 0 else " (they do not run opposite here")
        + f"; along every line of fixed phase angle r lies between {format_number(along['min'], 3)} and {format_number(along['max'], 3)}: "
        "over the initial angle the two curves have the same shape at every phase angle, their extremes offset, not "
        "mirror images). All pairs:",
        "",
        "| r | " + " | ".join(_label(i) for i in STUDY_INDICES) + " |",
        "|---" * (len(STUDY_INDICES) + 1) + "|",
    ]
    for a in STUDY_INDICES:
        lines.append(f"| {_label(a)} | " + " | ".join(format_number(cor["matrix"][a][b], 2) for b in STUDY_INDICES) + " |")
    return lines


def _markdown_swing(findings: Mapping) -> list[str]:
    """How much each index swings over the initial angle, and the main effects."""
    o = findings["sweep"]["description"]["original_design_deg"]
    swings, eff = findings["swing"], findings["main_effects"]
    lines: list[str] = []
    lines += [
        "",
        "**The phase angle sets how much, the initial angle where.** How far each index swings over the initial "
        "angle at a fixed phase angle (range in % of the grid mean), and how the best initial angle moves with the "
        "phase angle:",
        "",
        f"| index | swing at phase {o['phase_angle']:g} deg | smallest swing | largest swing | best initial angle moves |",
        "|---|---|---|---|---|",
    ]
    for index, e in swings.items():
        at_original = e["swing_over_initial_percent"].get(f"{o['phase_angle']:g}")
        slope = e.get("best_initial_angle_slope_deg_per_deg")
        lines.append(f"| {_label(index)} | {format_number(at_original, 3)} % | {format_number(e['smallest']['percent'], 3)} % at "
                     f"{e['smallest']['phase_angle']:g} deg | {format_number(e['largest']['percent'], 3)} % at "
                     f"{e['largest']['phase_angle']:g} deg | {format_number(slope, 3)} deg per deg of phase |")
    lines += [
        "",
        "The same in the shaft ratio (ratio study): its fluctuation over a half-turn grows from the in-phase design "
        "to 90 deg, and its most direct point moves with both angles. Averaged over every initial angle, the phase "
        "angle alone changes next to nothing; what it changes is how much the initial angle matters (main effects and "
        "interaction, % of the grid mean):",
        "",
        "| index | phase angle | initial angle | interaction | whole map |",
        "|---|---|---|---|---|",
    ]
    for index in STUDY_INDICES:
        e = eff[index]
        lines.append(f"| {_label(index)} | {format_number(e['phase_angle_range_percent'], 3)} | "
                     f"{format_number(e['initial_angle_range_percent'], 3)} | {format_number(e['interaction_range_percent'], 3)} | "
                     f"{format_number(e['total_range_percent'], 3)} |")
    return lines


def _markdown_best_and_worst(findings: Mapping) -> list[str]:
    """Best and worst design of each index, and why the directions."""
    bw = findings["best_and_worst"]
    lines: list[str] = []
    lines += [
        "",
        "**Best and worst design of each index** (over every design swept; improvement over the original design in %, "
        "positive = better):",
        "",
        "| index | better | unit | original | best design | best value | improvement | worst design | worst value | change |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for index, e in bw.items():
        shown = _displayed(e["unit"])
        lines.append(f"| {_label(index)} | {e['direction']} | {to_display(0.0, e['unit'])[1]} | {format_number(shown(e['original']), 5)} | "
                     f"{_design(e['best'])} | {format_number(shown(e['best']['value']), 5)} | {format_number(e['best_improvement_percent'], 3)} % | "
                     f"{_design(e['worst'])} | {format_number(shown(e['worst']['value']), 5)} | {format_number(e['worst_improvement_percent'], 3)} % |")
    lines += ["", "Why these directions (change them with `--direction INDEX=higher|lower|target:VALUE`):", ""]
    for index, e in bw.items():
        lines.append(f"- {_label(index)}, {e['direction']}: {e['reason']}.")
    return lines


def _markdown_recommendation(findings: Mapping) -> list[str]:
    """The weighted indices: cost correlations, Pareto set, recommended design (values in display units)."""
    rec = findings["recommendation"]
    units = {index: e["unit"] for index, e in findings["best_and_worst"].items()}
    lines: list[str] = []
    weights = rec["weights"]
    active = [i for i, w in weights.items() if w > 0]
    lines += [
        "",
        "## Beyond the study: weighing the indices together",
        "",
        "**Why no design is best in all of them.** Correlation over the designs of the weighted indices turned into "
        "costs (each oriented so that lower is better): negative means one gets better where the other gets worse.",
        "",
        "| pair | cost correlation |",
        "|---|---|",
        *[f"| {_label(c['a'])} / {_label(c['b'])} | {format_number(c['cost_correlation'], 2)} |" for c in rec["cost_correlations"]],
        "",
        f"**Pareto set.** Of {rec['designs_considered']} designs, {rec['pareto_count']} are not beaten by another in "
        f"one weighted index without losing in another ({', '.join(_label(i) for i in active)}). The original design "
        f"is {'in' if rec['original_in_pareto_set'] else 'not in'} the set.",
        "",
        f"**Recommended design: phase angle {rec['recommended']['phase_angle']:g} deg, initial angle "
        f"{rec['recommended']['initial_angle']:g} deg** (score {format_number(rec['recommended']['score'], 3)}; the original "
        f"scores {format_number(rec['original']['score'], 3)}; 0 would be best in every weighted index at once). Score: the "
        "weighted mean of each index's cost scaled to [0, 1] over the designs swept (0 = best, 1 = worst design of the "
        "sweep in that index). Weights (`--weight INDEX=VALUE`; 0 leaves an index out):",
        "",
        "| index | better | weight | unit | original | recommended | improvement |",
        "|---|---|---|---|---|---|---|",
    ]
    for index, w in weights.items():
        unit = units.get(index, "")
        shown = _displayed(unit)
        lines.append(f"| {_label(index)} | {rec['directions'][index]} | {w:g} | {to_display(0.0, unit)[1]} | "
                     f"{format_number(shown(rec['original']['values'][index]), 5)} | "
                     f"{format_number(shown(rec['recommended']['values'][index]), 5)} | "
                     f"{format_number(rec['improvement_percent'][index], 3)} % |")
    ro, rr = rec["ratio"]["original"], rec["ratio"]["recommended"]
    lines += ["", f"What the recommended design does to the shaft ratio (closed form of DESIGN.md 2.1): it fluctuates by "
              f"{rr['amplitude_percent']:.1f} % over a half-turn (original {ro['amplitude_percent']:.1f} %), its most "
              f"direct point sits at {rr['most_direct_at_deg']:.0f} deg of steering-wheel angle (original "
              f"{ro['most_direct_at_deg']:.0f} deg), on centre i_u = {rr['shaft_ratio_on_centre']:.4f} (original "
              f"{ro['shaft_ratio_on_centre']:.4f})."]
    lines += ["", "If one weight is doubled, the recommendation becomes:", ""]
    for index, design in rec["if_one_weight_doubled"].items():
        lines.append(f"- {_label(index)} x 2: {_design(design)}")
    shown = rec["pareto_designs"][:15]
    lines += ["", f"The Pareto designs by score ({len(shown)} of {rec['pareto_count']} shown; all in findings.json):", "",
              "| design | score | " + " | ".join(f"{_label(i)} ({to_display(0.0, units.get(i, ''))[1]})" for i in active) + " |",
              "|---" * (len(active) + 2) + "|"]
    for p in shown:
        lines.append(f"| {_design(p)} | {format_number(p['score'], 3)} | "
                     + " | ".join(format_number(_displayed(units.get(i, ""))(p["values"][i]), 5) for i in active) + " |")
    lines += ["", "`python -m steering_harness recommend --sweep DIR --weight INDEX=VALUE ...` recomputes the "
              "recommendation from this sweep's results under other weights, without running anything.", ""]
    return lines


def markdown(findings: Mapping, figures: Mapping[str, str] | None = None) -> list[str]:
    """findings.md as lines."""
    lines = (_markdown_period(findings) + _markdown_correlation(findings) + _markdown_swing(findings)
             + _markdown_best_and_worst(findings) + _markdown_recommendation(findings))
    if figures:
        lines += ["## Figures", ""]
        for name, caption in figures.items():
            lines += [f"**{caption}**", "", f"![{caption}]({name})", ""]
    return lines
