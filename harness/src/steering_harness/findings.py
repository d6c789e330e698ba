"""The findings of a sweep, checked in numbers: period, opposite trends, best and worst, Pareto, recommendation.

From a sweep's results (:func:`steering_harness.sweeps.run_sweep` or ``results.json``) over its
design space (:mod:`steering_harness.design_spaces`, named in the results):

1. Period (a periodic space): every index at the designs shifted by a period (the joints:
   180 deg in the phase angle, the initial angle or both) against the design itself; the
   largest relative difference per index.
2. Opposite trends: the correlation coefficient (Pearson, over the grid) of the yaw-rate
   gain map with the release magnitude-ratio map, and of every pair of the study's indices.
3. Which parameter moves which index: the range over each axis of the index averaged over
   the others (main effects, in % of the mean) and what is left (interaction); for the
   joints also how much each index swings over the initial angle at each phase angle; for
   another space which way each parameter moves each index with the others held, and whether
   a parameter by itself trades the weighted indices off (:func:`directions`).
4. Best and worst design of each index, in the direction of :mod:`steering_harness.pareto`.
5. The Pareto set of the designs over the weighted indices and the recommended design under
   the weights, with each index's improvement over the reference design (the joints'
   original, another space's baseline), and how the recommendation moves if one weight is
   doubled; for the joints also what the recommended design does to the shaft ratio.

Nothing here assumes angles but the joints' own findings (the swing over the initial angle and
the shaft ratio's closed form, :func:`joint_findings`). :func:`write_findings` writes
``findings.json``, ``findings.md`` and the figures.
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
from .design_spaces import JOINTS, DesignSpace, space_of
from .output import format_number, json_ready
from .pareto import Objective
from .ratio_study import closed_form_half_turn, fluctuation, half_period_slope
from .units import to_display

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


class SweepTable:
    """Look-ups into a sweep's results over its space: by design, as a grid map, over the distinct designs.

    Designs are keys of the space (tuples in axis order, key units: the joints' (phase,
    initial) in deg); ``space`` defaults to the one the results name.
    """

    def __init__(self, results: Mapping, space: DesignSpace | None = None) -> None:
        self.results = results
        self.space = space_of(results) if space is None else space
        self.layout = self.space.read_grid(results["description"])
        self.values = [list(v) for v in self.layout.values]
        """Each axis's grid values, in axis order."""
        self.reference = self.layout.reference
        """The reference design: the joints' original, another space's baseline."""
        self.units = results["indices"]
        self.by_design = {self.space.from_dict(r): r for r in results["points"]}
        self.designs = sorted(k for k in self.by_design if self.space.in_domain(k))
        """Every distinct design that the sweep ran (grid, reference, lines, periodicity designs;
        not the designs shifted by a period)."""

    def value(self, design, index: str) -> float:
        return float(self.by_design[self.space.key(design)]["indices"][index])

    def grid(self, index: str) -> np.ndarray:
        """Map of ``index`` on the grid: an array with an axis per space axis (the joints: phase
        angles x initial angles), NaN where the grid has no design (a constraint keeps it out)."""
        shape = tuple(len(v) for v in self.values)
        z = np.full(shape, math.nan)
        for position in np.ndindex(*shape):
            row = self.by_design.get(self.space.key([v[k] for v, k in zip(self.values, position)]))
            if row is not None:
                z[position] = float(row["indices"][index])
        return z

    def over_designs(self, index: str) -> np.ndarray:
        return np.array([self.value(d, index) for d in self.designs])

    def unit(self, index: str) -> str:
        return self.units.get(index, {}).get("unit", "")


def periodicity(table: SweepTable) -> dict:
    """Largest difference of every index between a design and its shifts by a period (the joints: 180 deg)."""
    key = table.space.key
    worst: dict[str, dict] = {}
    pairs = []
    for base in table.layout.periodicity_points:
        for shift in table.layout.periodicity_shifts:
            shifted = tuple(a + b for a, b in zip(base, shift))
            if key(shifted) not in table.by_design or key(base) not in table.by_design:
                continue
            pairs.append({"design": list(base), "shifted": list(shifted)})
            a = table.by_design[key(base)]["indices"]
            b = table.by_design[key(shifted)]["indices"]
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


def _span(x) -> float:
    """Largest minus smallest value, NaN (a design the constraints keep out) left aside."""
    return float(np.nanmax(x) - np.nanmin(x))


def main_effects(table: SweepTable, indices: Sequence[str] = STUDY_INDICES) -> dict:
    """Range over each axis of the index averaged over the others, % of the grid mean; what is left
    when every main effect is taken off (interaction); which axis dominates (its label)."""
    axes = table.space.axes
    out = {}
    for index in indices:
        z = table.grid(index)
        mean = float(np.nanmean(z))
        effects = []
        interaction = z
        for k in range(len(axes)):
            by_axis = np.nanmean(z, axis=tuple(j for j in range(len(axes)) if j != k))
            effects.append(by_axis)
            interaction = interaction - by_axis.reshape([-1 if j == k else 1 for j in range(len(axes))])
        interaction = interaction + (len(axes) - 1) * mean
        scale = 100.0 / abs(mean) if mean else math.nan
        ranges = [_span(e) * scale for e in effects]
        entry = {f"{a.key}_range_percent": r for a, r in zip(axes, ranges)}
        dominant = 0
        for k, r in enumerate(ranges):
            if r > ranges[dominant]:
                dominant = k
        entry.update({"interaction_range_percent": _span(interaction) * scale,
                      "total_range_percent": float(np.nanmax(z) - np.nanmin(z)) * scale,
                      "dominant": axes[dominant].label})
        out[index] = entry
    return out


STEADY_SHARE = 0.9
"""A parameter moves an index one way when at least this share of its neighbour pairs agree."""

SMALL_PERCENT = 0.1
"""A parameter that moves an index by less than this (% of the grid mean, every pair) barely moves it."""


def directions(table: SweepTable, chosen: Sequence[Objective]) -> dict:
    """Which way each parameter moves each index, the others held: over every pair of grid designs
    that differ in that parameter only, by one grid step, both run.

    Per axis and index: the mean change per step summed over the steps (the change from the
    axis's lowest to its highest value, others held, in % of the grid mean), the share of pairs
    in which the index rises, a verdict (``rises``, ``falls``: at least :data:`STEADY_SHARE`
    of the pairs agree; ``does not move``: no pair differs by 1e-6 % of the mean; ``barely
    moves``: none by :data:`SMALL_PERCENT`; else ``either way``; ``not swept``: the axis has one
    value), and what that does under the objective
    (``improves``, ``worsens``, ``mixed``, ``none``; for a target: whether the pairs come nearer
    to it, as many of them as a verdict needs). Per axis the
    weighted indices it improves and those it worsens: a parameter that improves some and
    worsens others trades them off by itself, as the joints' phase and initial angle trade the
    yaw-rate gain against the release magnitude ratio. Unlike main effects this is not biased
    by a constraint that removes part of the grid (the law's ``speedLow < speedHigh``)."""
    axes = table.space.axes
    weighted = {o.index: o for o in chosen}
    out: dict = {"by_axis": {}, "steady_share": STEADY_SHARE}
    for k, axis in enumerate(axes):
        values = table.values[k]
        per_index = {}
        for index, o in weighted.items():
            z = table.grid(index)
            mean = float(np.nanmean(z))
            steps, rising, pairs, largest, nearer = [], 0, 0, 0.0, 0
            for j in range(len(values) - 1):
                a = np.take(z, j, axis=k)
                b = np.take(z, j + 1, axis=k)
                ok = np.isfinite(a) & np.isfinite(b)
                if ok.any():
                    steps.append(float(np.mean(b[ok] - a[ok])))
                    rising += int(np.sum(b[ok] > a[ok]))
                    pairs += int(ok.sum())
                    largest = max(largest, float(np.max(np.abs(b[ok] - a[ok]))))
                    if o.direction == "target":
                        nearer += int(np.sum(np.abs(b[ok] - o.target) < np.abs(a[ok] - o.target)))
            scale = 100.0 / abs(mean) if mean else math.nan
            change = sum(steps) * scale if steps else math.nan
            share = rising / pairs if pairs else math.nan
            if not pairs:
                verdict = "not swept"
            elif largest * scale < 1e-6:
                verdict = "does not move"
            elif largest * scale < SMALL_PERCENT:
                verdict = "barely moves"
            elif share >= STEADY_SHARE:
                verdict = "rises"
            elif share <= 1.0 - STEADY_SHARE:
                verdict = "falls"
            else:
                verdict = "either way"
            if verdict in ("rises", "falls") and o.direction != "target":
                better = (verdict == "rises") == (o.direction == "higher")
                effect = "improves" if better else "worsens"
            elif verdict in ("rises", "falls", "either way") and o.direction == "target":
                # Toward the target or away from it, pair by pair, as steady as a verdict.
                toward = nearer / pairs
                effect = ("improves" if toward >= STEADY_SHARE else "worsens" if toward <= 1.0 - STEADY_SHARE
                          else "mixed")
            else:
                effect = "none" if verdict in ("does not move", "barely moves", "not swept") else "mixed"
            per_index[index] = {"change_percent": change, "rising_share": share, "pairs": pairs,
                                "verdict": verdict, "effect": effect}
        improves = [i for i, e in per_index.items() if e["effect"] == "improves" and weighted[i].weight > 0]
        worsens = [i for i, e in per_index.items() if e["effect"] == "worsens" and weighted[i].weight > 0]
        out["by_axis"][axis.key] = {"label": axis.label, "values": list(values), "indices": per_index,
                                    "improves": improves, "worsens": worsens,
                                    "trades_off": bool(improves and worsens)}
    out["trading_axes"] = [a.key for a in axes if out["by_axis"][a.key]["trades_off"]]
    return out


def swing(table: SweepTable, chosen: Sequence[Objective]) -> dict:
    """How much each index swings over the initial angle at each phase angle (% of the grid mean), and
    where its best initial angle sits at each phase angle: the study's "phase sets how much, initial
    angle where", in the indices."""
    phases, initials = table.values
    out = {}
    for o in chosen:
        z = table.grid(o.index)
        mean = float(np.nanmean(z))
        by_phase = 100.0 * np.ptp(z, axis=1) / abs(mean) if mean else np.full(len(phases), math.nan)
        best = [initials[int(np.nanargmin(o.cost(row)))] for row in z]
        entry = {"swing_over_initial_percent": dict(zip((f"{p:g}" for p in phases), map(float, by_phase))),
                 "smallest": {"phase_angle": phases[int(np.nanargmin(by_phase))], "percent": float(np.nanmin(by_phase))},
                 "largest": {"phase_angle": phases[int(np.nanargmax(by_phase))], "percent": float(np.nanmax(by_phase))},
                 "best_initial_angle_by_phase": dict(zip((f"{p:g}" for p in phases), best))}
        if len(phases) >= 2:
            entry["best_initial_angle_slope_deg_per_deg"] = half_period_slope(phases, best)
        out[o.index] = entry
    return out


def line_correlations(table: SweepTable, a: str = YAW_GAIN, b: str = MAGNITUDE_RATIO) -> dict:
    """Correlation of two indices along each line of fixed phase angle (over the initial angle)."""
    za, zb = table.grid(a), table.grid(b)
    values = [float(np.corrcoef(x, y)[0, 1]) if len(x) > 2 and np.std(x) > 0 and np.std(y) > 0 else math.nan
              for x, y in zip(za, zb)]
    return {"by_phase": dict(zip((f"{p:g}" for p in table.values[0]), values)),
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
        original = table.value(table.reference, o.index)
        out[o.index] = {
            "direction": o.wording, "reason": o.reason, "weight": o.weight, "unit": table.unit(o.index),
            "best": {**table.space.as_dict(table.designs[best]), "value": float(values[best])},
            "worst": {**table.space.as_dict(table.designs[worst]), "value": float(values[worst])},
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
    design = table.space.as_dict
    reference = table.designs.index(table.reference)
    result = pareto.recommend(values, chosen, reference=reference)
    best = result["recommended"]
    pareto_designs = [{**design(table.designs[k]), "score": float(result["scores"][k]),
                       "values": {o.index: float(values[o.index][k]) for o in result["objectives"]}}
                      for k in np.flatnonzero(result["pareto"])]
    pareto_designs.sort(key=lambda d: d["score"])
    sensitivity = {}
    for o in result["objectives"]:
        doubled = [Objective(x.index, x.direction, x.weight * (2.0 if x.index == o.index else 1.0), x.target, x.reason)
                   for x in chosen]
        k = pareto.recommend(values, doubled, reference=reference)["recommended"]
        sensitivity[o.index] = design(table.designs[k])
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
        "recommended": {**design(table.designs[best]), "score": float(result["scores"][best]),
                        "values": {o.index: float(values[o.index][best]) for o in chosen}},
        "original": {**design(table.reference), "score": float(result["scores"][reference]),
                     "values": {o.index: float(values[o.index][reference]) for o in chosen}},
        "improvement_percent": result["improvement_percent"],
        "original_in_pareto_set": bool(result["pareto"][reference]),
        "if_one_weight_doubled": sensitivity,
        "_pareto_mask": result["pareto"], "_scores": result["scores"],
    }


def grid_edges(table: SweepTable, design) -> dict[str, str]:
    """The non-periodic axes (of two values or more) on which ``design`` sits at the grid's lowest or
    highest value: by axis key, ``lowest`` or ``highest``. A recommendation there is bounded by
    the grid, not by the indices: the optimum may lie beyond it."""
    edges = {}
    for k, axis in enumerate(table.space.axes):
        values = table.values[k]
        if axis.period is not None or len(values) < 2:
            continue
        if design[k] <= min(values):
            edges[axis.key] = "lowest"
        elif design[k] >= max(values):
            edges[axis.key] = "highest"
    return edges


def is_joints(space: DesignSpace) -> bool:
    """The joints' space, whose own findings (the swing over the initial angle, the shaft ratio) apply."""
    return space.name == JOINTS.name


def analyse(results: Mapping, chosen: Sequence[Objective] | None = None, space: DesignSpace | None = None) -> dict:
    """Every finding of the module docstring, as a JSON-ready dict (plus two arrays under ``_`` keys).

    ``space`` defaults to the one the results name; the period is checked for a periodic
    space, the joints' own findings only for the joints."""
    table = SweepTable(results, space)
    known = list(results["indices"])
    chosen = list(chosen) if chosen is not None else pareto.objectives(known=known, defaults=table.space.default_objectives())
    rec = recommendation(table, chosen)
    correlation = correlations(table)
    joints = is_joints(table.space)
    if joints:
        correlation["yaw_rate_gain_vs_magnitude_ratio_along_fixed_phase"] = line_correlations(table)
        rec["ratio"] = {
            "original": design_ratio(results, *table.reference),
            "recommended": design_ratio(results, *table.space.from_dict(rec["recommended"])),
        }
    findings = {"sweep": {"description": results["description"], "run": results["run"]}}
    if table.space.periodic_axes:
        findings["periodicity"] = periodicity(table)
    findings["correlation"] = correlation
    if joints:
        findings["swing"] = swing(table, [o for o in chosen if o.index in STUDY_INDICES] or chosen)
    findings["main_effects"] = main_effects(table)
    if not joints:
        findings["directions"] = directions(table, chosen)
        rec["at_grid_edge"] = grid_edges(table, table.space.from_dict(rec["recommended"]))
    findings["best_and_worst"] = best_and_worst(table, chosen)
    findings["recommendation"] = rec
    return findings


# --- writing ----------------------------------------------------------------------------------------

def _label(index: str) -> str:
    return LABELS.get(index, index)


def _displayed(unit: str):
    """The function that turns an SI value of ``unit`` into the unit the tables show (None stays None)."""
    return lambda value: None if value is None else to_display(value, unit)[0]


def _design(d: Mapping, space: DesignSpace = JOINTS) -> str:
    """``(0, 60)``: a design written as :meth:`DesignSpace.as_dict` (findings), values in axis order."""
    return space.short(space.from_dict(d))


def line_figures(space: DesignSpace) -> list[tuple[str, int, str]]:
    """``(file name, axis drawn along, caption)`` of the figures of the indices along one axis.

    Two axes: along each axis at a few fixed values of the other, the reference's bold
    (``lines_fixed_phase.png`` is over the initial angle). More axes: along each axis with
    the others at the reference design and at the recommended design (``lines_<tag>.png``):
    every parameter's own effect where the reader starts from and where the sweep ends up, in
    one figure per parameter instead of a map for every pair of parameters.
    """
    axes, role = space.axes, space.reference_role
    if len(axes) == 2:
        return [(f"lines_fixed_{axes[f].tag}.png", 1 - f, f"The indices over the {axes[1 - f].label} at fixed "
                 f"{axes[f].label}s (the {role} design marked).") for f in (0, 1)]
    return [(f"lines_{a.tag}.png", k, f"The indices over the {a.label}, the other parameters at the {role} design "
             f"and at the recommended design.") for k, a in enumerate(axes)]


def figure_names(chosen: Sequence[Objective], space: DesignSpace = JOINTS) -> dict[str, str]:
    """File name -> caption of the figures :func:`write_findings` draws."""
    names = {}
    if len(space.axes) >= 2:
        caption, _ = space.map_words
        others = ", the other parameters at the recommended design" if len(space.axes) > 2 else ""
        names = {f"map_{o.index.split('.', 1)[1]}.png": f"Map of the {_label(o.index)} over {caption}{others} "
                 f"({o.wording})." for o in chosen}
    for name, _, text in line_figures(space):
        names[name] = text
    names["pareto.png"] = (f"Pairs of the weighted indices over every design: the Pareto set, the {space.reference_role} "
                           "and the recommended design.")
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


def write_findings(results: Mapping, out, *, objectives: Sequence[Objective] | None = None, progress: bool = True,
                   space: DesignSpace | None = None) -> dict:
    """Analyses ``results`` (over ``space``, default the one they name) and writes ``findings.json``,
    ``findings.md`` and the figures to ``out``."""
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    table = SweepTable(results, space)
    space = table.space
    chosen = (list(objectives) if objectives is not None
              else pareto.objectives(known=list(results["indices"]), defaults=space.default_objectives()))
    findings = analyse(results, chosen, space)
    rec = findings["recommendation"]
    if progress:
        sys.stderr.write("sweep: writing findings and figures\n")
    marks = {"original": table.reference,
             "recommended": space.from_dict(rec["recommended"]),
             "pareto": [table.designs[k] for k in np.flatnonzero(rec["_pareto_mask"])]}
    active = [o for o in chosen if o.weight > 0.0]
    figures = [  # the dearest first, so that the cores finish together
        (parameter_plots.index_lines, (table, chosen, out / name), {"along": along, "labels": LABELS,
                                                                    "recommended": marks["recommended"]})
        for name, along, _ in line_figures(space)]
    figures.append(
        (parameter_plots.pareto_pairs,
         ({o.index: table.over_designs(o.index) for o in active}, active, rec["_pareto_mask"],
          table.designs.index(marks["recommended"]), table.designs.index(table.reference), out / "pareto.png"),
         {"labels": LABELS, "units": {o.index: table.unit(o.index) for o in active},
          "reference_label": f"{space.reference_role} design"}))
    for o in chosen if len(space.axes) >= 2 else ():  # a space of one axis has its lines only
        bw = findings["best_and_worst"][o.index]
        figures.append((parameter_plots.index_map, (table, o, out / f"map_{o.index.split('.', 1)[1]}.png"),
                        {"label": _label(o.index), "marks": marks,
                         "best": space.from_dict(bw["best"]), "worst": space.from_dict(bw["worst"])}))
    _draw(figures)
    clean = json_ready(findings)
    (out / "findings.json").write_text(json.dumps(clean, indent=1, allow_nan=False) + "\n")
    (out / "findings.md").write_text("\n".join(markdown(clean, figure_names(chosen, space), space)) + "\n")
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


def _markdown_header(findings: Mapping, space: DesignSpace) -> list[str]:
    """The header of a space other than the joints': what was swept, at which fixed values, and the run."""
    d, run = findings["sweep"]["description"], findings["sweep"]["run"]
    role = space.reference_role
    reference = space.from_dict(d[f"{role}_design"])
    axes = "; ".join(f"{a['label']} {', '.join(f'{v:g}' for v in a['values'])}" + ("" if a["unit"] == "1" else f" {a['unit']}")
                     for a in d["axes"])
    grid = d["grid_designs"]
    size = " x ".join(str(len(a["values"])) for a in d["axes"])
    constraints = (f"; the designs must meet {' and '.join(f'`{c}`' for c in d['constraints'])}"
                   if d["constraints"] else "")
    preset = f" (the preset `{d['preset']}`)" if d["preset"] else ""
    fixed = (" Fixed at every point: " + ", ".join(f"`{k}` = {v:g}" for k, v in d["fixed_parameters"].items()) + "."
             if d["fixed_parameters"] else "")
    return [
        f"# {space.title}: the sweep's findings",
        "",
        f"Space `{space.name}`: {space.description}. Grid: {size} values ({axes}){constraints}"
        + (f", {grid} grid designs do" if d["constraints"] and grid else "")
        + f"; {run['points']} designs run in all (the grid, the {role} design {space.with_unit(reference)}{preset}"
        + (" and the lines through it" if space.lines else "") + f").{fixed} Every point starts from the FMU's "
        f"start values{' and the preset' if d['preset'] else ''}. Manoeuvre settings `{d['settings_name']}`. "
        f"Run {run['generated']}: {run['computed']} points computed, {run['cached']} from the cache, "
        f"{run['wall_time_s']:.1f} s wall on {run['executor']['kind']} ({run['executor']['workers']} workers); "
        f"{format_number(run['mean_point_wall_time_s'], 3)} s per point, "
        f"{format_number(run['manoeuvres_per_second_per_worker'], 3)} manoeuvres per second per worker. "
        f"Designs are written {space.notation}.",
        *(["", f"**What these indices can say here.** {space.note}"] if space.note else []),
        "",
        "## The study's indices over the space",
    ]


def _markdown_correlation(findings: Mapping, space: DesignSpace = JOINTS) -> list[str]:
    """Yaw-rate gain against the magnitude ratio, and every pair of indices."""
    cor = findings["correlation"]
    lines: list[str] = []
    r = cor["yaw_rate_gain_vs_magnitude_ratio"]
    along = cor.get("yaw_rate_gain_vs_magnitude_ratio_along_fixed_phase")
    headline = ("**The yaw-rate gain and the release magnitude ratio run opposite.**" if is_joints(space) else
                "**Do the yaw-rate gain and the release magnitude ratio run opposite here, as over the joints' "
                "angles?**")
    lines += [
        "",
        f"{headline} Correlation coefficient of their maps "
        f"over the grid: r = {format_number(r, 3)}"
        + (" (they do run opposite" if r is not None and r < 0 else " (they do not run opposite here")
        + (f"; along every line of fixed phase angle r lies between {format_number(along['min'], 3)} and {format_number(along['max'], 3)}: "
           "over the initial angle the two curves have the same shape at every phase angle, their extremes offset, not "
           "mirror images). All pairs:" if along is not None else "). All pairs:"),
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


def _markdown_main_effects(findings: Mapping, space: DesignSpace) -> list[str]:
    """Which parameter moves which index: the main effects over every axis and the interaction."""
    eff = findings["main_effects"]
    lines = [
        "",
        "**Which parameter moves which index.** The range of each index over one parameter, averaged over the others "
        "(main effects), what is left when every main effect is taken off (interaction), and the range over the whole "
        "grid, each in % of the grid mean:",
        "",
        "| index | " + " | ".join(a.label for a in space.axes) + " | interaction | whole grid | moved most by |",
        "|---" * (len(space.axes) + 4) + "|",
    ]
    for index in STUDY_INDICES:
        e = eff[index]
        lines.append(f"| {_label(index)} | " + " | ".join(format_number(e[f"{a.key}_range_percent"], 3) for a in space.axes)
                     + f" | {format_number(e['interaction_range_percent'], 3)} | {format_number(e['total_range_percent'], 3)} | "
                     f"{e['dominant']} |")
    return lines


def _markdown_directions(findings: Mapping, space: DesignSpace) -> list[str]:
    """Which way each parameter moves each index, and which parameters trade indices off by themselves."""
    d = findings["directions"]
    by_axis = d["by_axis"]
    indices = list(next(iter(by_axis.values()))["indices"]) if by_axis else []
    lines = [
        "",
        "**How each parameter moves each index, the others held.** Over every pair of grid designs one step apart in "
        "that parameter and equal in the others: the change from its lowest to its highest grid value (the mean change "
        "per step, summed; % of the grid mean), in how many of the pairs the index rises, and whether that is better "
        f"(a direction counts when at least {100 * d['steady_share']:.0f} % of the pairs agree; an index no pair moves by "
        f"{SMALL_PERCENT:g} % of its mean is barely moved):",
        "",
        "| index | better | " + " | ".join(a.label for a in space.axes) + " |",
        "|---|---" + "|---" * len(space.axes) + "|",
    ]
    directions_of = findings["recommendation"]["directions"]
    for index in indices:
        cells = []
        for a in space.axes:
            e = by_axis[a.key]["indices"][index]
            if e["pairs"] == 0:
                cells.append("-")
                continue
            agree = round(e["rising_share"] * e["pairs"])
            cells.append(f"{format_number(e['change_percent'], 3)} %: {e['verdict']} ({agree} of {e['pairs']} pairs rise)"
                         + ("" if e["effect"] in ("none", "mixed") else f", {e['effect']}"))
        lines.append(f"| {_label(index)} | {directions_of.get(index, '')} | " + " | ".join(cells) + " |")
    lines += ["", "Raising each parameter, in the weighted indices:", ""]
    for a in space.axes:
        e = by_axis[a.key]
        better = ", ".join(_label(i) for i in e["improves"]) or "none"
        worse = ", ".join(_label(i) for i in e["worsens"]) or "none"
        if e["trades_off"]:
            verdict = " It trades them off by itself."
        elif e["improves"] or e["worsens"]:
            verdict = " It does not trade them off: every weighted index it moves steadily, it moves the same way."
        else:
            verdict = (" It moves no weighted index the same way across the grid: which way depends on the other "
                       "parameters (the interaction above).")
        lines.append(f"- {a.label} up ({', '.join(f'{v:g}' for v in e['values'])}"
                     f"{'' if a.unit == '1' else ' ' + a.unit}): improves {better}; worsens {worse}.{verdict}")
    trading = [space.axis(k).label for k in d["trading_axes"]]
    if len(trading) == len(space.axes):
        verdict = "Every parameter trades indices off by itself: none improves every weighted index at once."
    elif trading:
        verdict = (f"The {' and the '.join(trading)} trade{'s' if len(trading) == 1 else ''} indices off by "
                   f"{'itself' if len(trading) == 1 else 'themselves'}; the others move every weighted index they move "
                   "the same way (or none steadily).")
    else:
        verdict = "No parameter trades indices off by itself."
    lines += ["", verdict]
    r = findings["correlation"]["yaw_rate_gain_vs_magnitude_ratio"]
    pair = next((c for c in findings["recommendation"]["cost_correlations"]
                 if {c["a"], c["b"]} == {YAW_GAIN, MAGNITUDE_RATIO}), None)
    if pair is not None and r is not None and math.isfinite(r):
        together = pair["cost_correlation"] < 0.0
        lines += ["", f"The study's pair here: the yaw-rate gain and the release magnitude ratio correlate at r = "
                  f"{format_number(r, 3)} over the grid, so under these directions a more responsive design is "
                  + ("a less calm one after release (cost correlation "
                     if together else "also a calmer one after release (cost correlation ")
                  + f"{format_number(pair['cost_correlation'], 2)}): "
                  + ("this space trades them off, where over the joints' phase and initial angle they run opposite "
                     "in value (the study's finding), a more responsive design there also a calmer one."
                     if together else "this space does not trade them off, as over the joints' phase and initial angle, "
                     "where they run opposite in value too (the study's finding).")]
    return lines


def _markdown_best_and_worst(findings: Mapping, space: DesignSpace = JOINTS) -> list[str]:
    """Best and worst design of each index, and why the directions."""
    bw = findings["best_and_worst"]
    role = space.reference_role
    lines: list[str] = []
    lines += [
        "",
        f"**Best and worst design of each index** (over every design swept; improvement over the {role} design in %, "
        "positive = better):",
        "",
        f"| index | better | unit | {role} | best design | best value | improvement | worst design | worst value | change |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for index, e in bw.items():
        shown = _displayed(e["unit"])
        lines.append(f"| {_label(index)} | {e['direction']} | {to_display(0.0, e['unit'])[1]} | {format_number(shown(e['original']), 5)} | "
                     f"{_design(e['best'], space)} | {format_number(shown(e['best']['value']), 5)} | {format_number(e['best_improvement_percent'], 3)} % | "
                     f"{_design(e['worst'], space)} | {format_number(shown(e['worst']['value']), 5)} | {format_number(e['worst_improvement_percent'], 3)} % |")
    lines += ["", "Why these directions (change them with `--direction INDEX=higher|lower|target:VALUE`):", ""]
    for index, e in bw.items():
        lines.append(f"- {_label(index)}, {e['direction']}: {e['reason']}.")
    return lines


def _markdown_recommendation(findings: Mapping, space: DesignSpace = JOINTS) -> list[str]:
    """The weighted indices: cost correlations, Pareto set, recommended design (values in display units)."""
    rec = findings["recommendation"]
    role = space.reference_role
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
        f"one weighted index without losing in another ({', '.join(_label(i) for i in active)}). The {role} design "
        f"is {'in' if rec['original_in_pareto_set'] else 'not in'} the set.",
        "",
        f"**Recommended design: {space.long_text(space.from_dict(rec['recommended']))}** "
        f"(score {format_number(rec['recommended']['score'], 3)}; the {role} "
        f"scores {format_number(rec['original']['score'], 3)}; 0 would be best in every weighted index at once). Score: the "
        "weighted mean of each index's cost scaled to [0, 1] over the designs swept (0 = best, 1 = worst design of the "
        "sweep in that index). Weights (`--weight INDEX=VALUE`; 0 leaves an index out):",
        "",
        f"| index | better | weight | unit | {role} | recommended | improvement |",
        "|---|---|---|---|---|---|---|",
    ]
    for index, w in weights.items():
        unit = units.get(index, "")
        shown = _displayed(unit)
        lines.append(f"| {_label(index)} | {rec['directions'][index]} | {w:g} | {to_display(0.0, unit)[1]} | "
                     f"{format_number(shown(rec['original']['values'][index]), 5)} | "
                     f"{format_number(shown(rec['recommended']['values'][index]), 5)} | "
                     f"{format_number(rec['improvement_percent'][index], 3)} % |")
    flat = [i for i in active if findings["main_effects"].get(i, {}).get("total_range_percent", math.inf) < SMALL_PERCENT]
    if flat:
        lines += ["", "The space barely moves " + ", ".join(
            f"the {_label(i)} (range {format_number(findings['main_effects'][i]['total_range_percent'], 2)} % of its mean)"
            for i in flat) + f", below {SMALL_PERCENT:g} %; scaled to [0, 1] it still weighs as much as the others, so "
            "differences nobody would feel take part in the choice: `recommend --weight "
            + " --weight ".join(f"{i.split('.', 1)[1]}=0" for i in flat) + f"` leaves {'it' if len(flat) == 1 else 'them'} out."]
    edges = rec.get("at_grid_edge")
    if edges:
        lines += ["", "It sits at the edge of the grid in " + ", ".join(
            f"the {space.axis(k).label} (the {where} value swept)" for k, where in edges.items())
            + ": there the grid bounds the recommendation, not the indices, and a wider grid may move it further."]
    elif edges is not None:
        lines += ["", "It lies inside the grid in every parameter: the indices, not the grid's ends, bound it."]
    if "ratio" in rec:
        ro, rr = rec["ratio"]["original"], rec["ratio"]["recommended"]
        lines += ["", f"What the recommended design does to the shaft ratio (closed form of DESIGN.md 2.1): it fluctuates by "
                  f"{rr['amplitude_percent']:.1f} % over a half-turn (original {ro['amplitude_percent']:.1f} %), its most "
                  f"direct point sits at {rr['most_direct_at_deg']:.0f} deg of steering-wheel angle (original "
                  f"{ro['most_direct_at_deg']:.0f} deg), on centre i_u = {rr['shaft_ratio_on_centre']:.4f} (original "
                  f"{ro['shaft_ratio_on_centre']:.4f})."]
    lines += ["", "If one weight is doubled, the recommendation becomes:", ""]
    for index, design in rec["if_one_weight_doubled"].items():
        lines.append(f"- {_label(index)} x 2: {_design(design, space)}")
    shown = rec["pareto_designs"][:15]
    lines += ["", f"The Pareto designs by score ({len(shown)} of {rec['pareto_count']} shown; all in findings.json):", "",
              "| design | score | " + " | ".join(f"{_label(i)} ({to_display(0.0, units.get(i, ''))[1]})" for i in active) + " |",
              "|---" * (len(active) + 2) + "|"]
    for p in shown:
        lines.append(f"| {_design(p, space)} | {format_number(p['score'], 3)} | "
                     + " | ".join(format_number(_displayed(units.get(i, ""))(p["values"][i]), 5) for i in active) + " |")
    lines += ["", "`python -m steering_harness recommend --sweep DIR --weight INDEX=VALUE ...` recomputes the "
              "recommendation from this sweep's results under other weights, without running anything.", ""]
    return lines


def markdown(findings: Mapping, figures: Mapping[str, str] | None = None, space: DesignSpace | None = None) -> list[str]:
    """findings.md as lines (``space`` defaults to the one the findings' sweep names)."""
    space = space_of(findings["sweep"]) if space is None else space
    if is_joints(space):
        lines = _markdown_period(findings) + _markdown_correlation(findings, space) + _markdown_swing(findings)
    else:
        lines = _markdown_header(findings, space) + _markdown_correlation(findings, space)
        lines += _markdown_main_effects(findings, space) + _markdown_directions(findings, space)
    lines += _markdown_best_and_worst(findings, space) + _markdown_recommendation(findings, space)
    if figures:
        lines += ["## Figures", ""]
        for name, caption in figures.items():
            lines += [f"**{caption}**", "", f"![{caption}]({name})", ""]
    return lines
