"""The recommended ratio law beside the best joint phasing and the presets: the indices and the ratio over speed.

The study asks how the steering ratio, through the joints' fluctuation, shapes handling;
steer-by-wire makes the ratio a design function of speed (issue 17). This module sets the two
answers side by side, from two finished sweeps run with the same manoeuvre settings and car:

- the sweep over the speed-dependent law (``sbw-speed-law``): its recommended law and its
  baseline, the preset ``sbw-speed``;
- the sweep over the joints' phase and initial angle (``joints``): its recommended design (the
  best joint phasing) and its original design, the manual system of the FMU's defaults;
- presets run here with the same settings (:data:`PRESETS`: ``sbw-constant``, ``sbw-yaw-gain``
  and ``column-eps``, the mechanical car the by-wire presets cut the column of), each one
  point of the three manoeuvres, cached under ``<out>/points`` like a sweep's, on the same
  local pool or Dask cluster (:func:`steering_harness.sweeps.open_executor`).

Every row carries the study's indices and two ratios:

- its **ratio over speed**: a law's ratio ``i(V)`` (:func:`law_ratio`, the FMU's laws 0 to 2 of
  DESIGN.md section 11); for the mechanical system the on-centre overall ratio ``i`` (output
  ``ratio.overall``) and its **effective ratio** ``i_eff(V) = i (1 + K_eff V^2) / (1 + K V^2)``:
  the ratio a car with rigid steering would need for the mechanical system's steady yaw-rate
  gain, whose gear compliance adds understeer (``K_eff`` with ``C_f,eff``,
  :func:`steering_harness.theory.effective_front_cornering_stiffness`). By wire the rack is held
  in position by its actuator, so no compliance steer is expected: the law's ratio is its
  effective ratio;
- its **yaw-gain-equivalent ratio**, measured: the rigid single track's yaw-rate gain at the
  swept sine's gain frequency and speed with ratio 1, over the swept sine's measured yaw-rate
  gain: the ratio at which the linear car would give the gain the run gave. It checks the
  curves above at the swept sine's speed.

:func:`compare` writes ``comparison.json``, ``comparison.csv``, ``comparison.md`` and
``law_against_joints.png`` (:func:`steering_harness.parameter_plots.law_against_joints`), with
every ratio also at the speeds where the indices are measured (:func:`manoeuvre_speeds`): a
speed-dependent law can give each manoeuvre a ratio of its own.
"""

from __future__ import annotations

import csv
import datetime
import json
import math
import pathlib
import sys
from dataclasses import asdict
from typing import Mapping, Sequence

import numpy as np

from . import parameter_plots
from . import theory as th
from .design_spaces import JOINTS, SBW_SPEED_LAW, space_of
from .findings import LABELS, STUDY_INDICES
from .fmu import SteeringModel, read_steering_constants
from .output import format_number, json_ready
from .sweeps import CACHE_FORMAT, PointCache, load_results, open_executor, task_key
from .units import to_display, to_kmh
from .vehicle import Vehicle
from .worker import MANOEUVRES, fmu_fingerprint

PRESETS = ("sbw-constant", "sbw-yaw-gain", "column-eps")
"""Presets run beside the two sweeps' designs (the manual system and sbw-speed come from the sweeps)."""

SPEEDS = np.linspace(0.5, 40.0, 160)
"""Speeds of the ratio-over-speed curves, m/s (0 to 144 km/h)."""


def law_ratio(parameters: Mapping[str, float], speed) -> np.ndarray:
    """The ratio law's ratio at ``speed`` (m/s, its magnitude), DESIGN.md section 11: law 0
    ``sbw.ratio``; law 1 ``sbw.ratioLow`` to ``sbw.ratioHigh`` by the cubic smoothstep
    ``h(u) = u^2 (3 - 2 u)``, ``u = (V - V_lo) / (V_hi - V_lo)`` held to [0, 1]; law 2
    ``V / (K_r (L + K_us V^2))`` held to [``sbw.ratioMin``, ``sbw.ratioMax``]. ValueError for
    a map (law 3: its ratio depends on the angle too)."""
    v = np.abs(np.asarray(speed, dtype=float))
    law = int(parameters["sbw.ratioLaw"])
    if law == 0:
        return np.full_like(v, float(parameters["sbw.ratio"]))
    if law == 1:
        low, high = float(parameters["sbw.ratioLow"]), float(parameters["sbw.ratioHigh"])
        v_low, v_high = float(parameters["sbw.speedLow"]), float(parameters["sbw.speedHigh"])
        u = np.clip((v - v_low) / (v_high - v_low), 0.0, 1.0)
        return low + (high - low) * u * u * (3.0 - 2.0 * u)
    if law == 2:
        ratio = v / (float(parameters["sbw.yawRateGain"]) * (float(parameters["sbw.wheelbase"])
                                                             + float(parameters["sbw.understeerGradient"]) * v * v))
        return np.clip(ratio, float(parameters["sbw.ratioMin"]), float(parameters["sbw.ratioMax"]))
    raise ValueError(f"sbw.ratioLaw = {law}: a map's ratio depends on the steering-wheel angle, not on speed alone")


def manoeuvre_speeds(settings: Mapping[str, Mapping]) -> dict[str, float]:
    """Where the indices are measured, m/s: the swept sine's and the release's speed, and the
    circle's at the ends of its gradient range (``V = sqrt(R a_y)``)."""
    circle = settings["constant_radius"]
    low, high = (math.sqrt(float(circle["radius"]) * a) for a in circle["gradient_range"])
    return {"swept sine": float(settings["swept_sine"]["speed"]), "release": float(settings["steer_release"]["speed"]),
            "circle from": low, "circle to": high}


def _improvement(value: float, reference: float, direction: str) -> float:
    """How much better ``value`` is than ``reference`` in % (positive = better) under
    ``direction``'s wording (the objectives' own: higher, lower, closest to TARGET; for a target
    the distance to it shrinking, in % of the target)."""
    if direction.startswith("closest to "):
        target = float(direction.removeprefix("closest to "))
        return 100.0 * (abs(reference - target) - abs(value - target)) / abs(target) if target else math.nan
    change = 100.0 * (value - reference) / abs(reference) if reference else math.nan
    if direction.startswith("higher"):
        return change
    if direction.startswith("lower"):
        return -change
    return math.nan


def is_by_wire(parameters: Mapping[str, float]) -> bool:
    return int(parameters.get("steering.architecture", 0)) == 1


def mechanical_ratios(model: SteeringModel, parameters: Mapping[str, float], vehicle: Vehicle,
                      speed) -> tuple[float, np.ndarray]:
    """The mechanical system's on-centre overall ratio and its effective ratio over ``speed``
    (module docstring): ``i (1 + K_eff V^2) / (1 + K V^2)``."""
    steering = read_steering_constants(model, parameters)
    v = np.asarray(speed, dtype=float)
    k = th.stability_factor(vehicle)
    k_eff = th.stability_factor(vehicle, th.effective_front_cornering_stiffness(vehicle, steering))
    return steering.overall_ratio, steering.overall_ratio * (1.0 + k_eff * v * v) / (1.0 + k * v * v)


def equivalent_ratio(yaw_rate_gain: float, vehicle: Vehicle, speed: float, frequency: float) -> float:
    """The ratio at which the rigid single track gives ``yaw_rate_gain`` (1/s) at ``frequency`` Hz and ``speed`` m/s."""
    unit = abs(complex(th.yaw_rate_transfer_function(speed, vehicle, 1.0).frequency_response(frequency)))
    return unit / yaw_rate_gain if yaw_rate_gain > 0.0 else math.nan


class PresetCache(PointCache):
    """A preset's point in the comparison's cache, named ``preset-<name>_<key>.json``."""

    def path(self, task: Mapping) -> pathlib.Path:
        return self.directory / f"preset-{task['preset']}_{task_key(task)[:24]}.json"


def preset_task(model: SteeringModel, preset: str, *, fingerprint: Mapping[str, str], vehicle: Vehicle,
                settings: Mapping[str, Mapping]) -> dict:
    """One preset's task for :func:`steering_harness.worker.run_point` (as a sweep point's, named by the preset)."""
    steering = {**model.parameters, **model.parameter_set(preset)}
    return {"format": CACHE_FORMAT, "fmu_path": str(pathlib.Path(model.path).resolve()), "fmu": dict(fingerprint),
            "preset": preset, "steering_parameters": {k: steering[k] for k in sorted(steering)},
            "vehicle": asdict(vehicle), "manoeuvres": {name: dict(settings[name]) for name in MANOEUVRES}}


def run_presets(model: SteeringModel, presets: Sequence[str], out: pathlib.Path, *, vehicle: Vehicle,
                settings: Mapping[str, Mapping], workers: int | None, scheduler: str | None) -> dict[str, dict]:
    """Each preset's flat indices (``manoeuvre.index``) and parameters, from the cache or run."""
    fingerprint = fmu_fingerprint(model.path)
    cache = PresetCache(out / "points")
    tasks = {p: preset_task(model, p, fingerprint=fingerprint, vehicle=vehicle, settings=settings) for p in presets}
    results = {p: cache.load(t) for p, t in tasks.items()}
    pending = [p for p, r in results.items() if r is None]
    if pending:
        with open_executor(model.path, workers, scheduler) as (submit, _):
            futures = {p: submit(tasks[p]) for p in pending}
            for p, future in futures.items():
                results[p] = future.result()
                cache.store(tasks[p], results[p])
    return {p: {"parameters": tasks[p]["steering_parameters"],
                "indices": {f"{m}.{i}": (math.nan if v is None else v)
                            for m, values in r["indices"].items() for i, v in values.items()},
                "cached": p not in pending} for p, r in results.items()}


def _row_of(results: Mapping, design: Mapping) -> tuple[dict, dict]:
    """The indices of a sweep's design (as the findings write it) and its full FMU parameters."""
    space = space_of(results)
    key = space.from_dict(design)
    row = next(r for r in results["points"] if space.from_dict(r) == key)
    parameters = dict(results["description"]["steering_parameters"])
    parameters.update(space.steering_values(key))
    return dict(row["indices"]), parameters


def _same_runs(law: Mapping, joints: Mapping) -> None:
    """ValueError unless both sweeps ran the same manoeuvres on the same car and FMU."""
    a, b = law["description"], joints["description"]
    for what in ("settings", "vehicle", "fingerprint"):
        if a[what] != b[what]:
            raise ValueError(f"the law sweep and the joint sweep differ in their {what}: run both with the same "
                             "settings, car and FMU to compare them")


def compare(law_dir, joint_dir, out, *, fmu_path=None, presets: Sequence[str] = PRESETS, workers: int | None = None,
            scheduler: str | None = None, progress: bool = True) -> dict:
    """The comparison of the module docstring from the finished sweeps in ``law_dir`` and
    ``joint_dir`` (their ``results.json`` and ``findings.json``), written to ``out``; returns it."""
    law, joints = load_results(law_dir), load_results(joint_dir)
    if space_of(law) is not SBW_SPEED_LAW or space_of(joints) is not JOINTS:
        raise ValueError(f"compare needs a sweep over {SBW_SPEED_LAW.name} in law_dir = '{law_dir}' and one over "
                         f"{JOINTS.name} in joint_dir = '{joint_dir}'")
    _same_runs(law, joints)
    law_findings = json.loads((pathlib.Path(law_dir) / "findings.json").read_text())
    joint_findings = json.loads((pathlib.Path(joint_dir) / "findings.json").read_text())
    fmu_path = pathlib.Path(law["description"]["fmu"]) if fmu_path is None else pathlib.Path(fmu_path)
    model = SteeringModel(fmu_path)
    if fmu_fingerprint(model.path) != law["description"]["fingerprint"]:
        raise ValueError(f"fmu_path = '{fmu_path}' is not the FMU the sweeps ran (its fingerprint differs): the "
                         "presets run here must use the sweeps' FMU")
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    vehicle = Vehicle(**law["description"]["vehicle"])
    settings = law["description"]["settings"]
    sine = settings["swept_sine"]
    speed, frequency = float(sine["speed"]), float(sine["gain_frequency"])
    speeds = manoeuvre_speeds(settings)

    rows = []

    def add(name, role, indices, parameters, design=None):
        rows.append({"name": name, "role": role, "design": design, "indices": indices, "parameters": parameters})

    law_rec, law_base = law_findings["recommendation"]["recommended"], law_findings["recommendation"]["original"]
    joint_rec, joint_orig = joint_findings["recommendation"]["recommended"], joint_findings["recommendation"]["original"]
    add("recommended law", "the law sweep's recommendation", *_row_of(law, law_rec), SBW_SPEED_LAW.as_dict(SBW_SPEED_LAW.from_dict(law_rec)))
    base = SBW_SPEED_LAW.from_dict(law_base)
    is_preset = base == SBW_SPEED_LAW.reference_design(model)
    add(SBW_SPEED_LAW.preset if is_preset else "law baseline",
        "the law sweep's baseline" + (" (the preset)" if is_preset else " (given, not the preset)"),
        *_row_of(law, law_base), SBW_SPEED_LAW.as_dict(base))
    add("best joint phasing", "the joint sweep's recommendation", *_row_of(joints, joint_rec), JOINTS.as_dict(JOINTS.from_dict(joint_rec)))
    add("manual", "the joint sweep's original design (the FMU's defaults, preset manual)", *_row_of(joints, joint_orig),
        JOINTS.as_dict(JOINTS.from_dict(joint_orig)))
    if progress and presets:
        sys.stderr.write(f"law comparison: presets {', '.join(presets)}\n")
    for name, entry in run_presets(model, presets, out, vehicle=vehicle, settings=settings, workers=workers,
                                   scheduler=scheduler).items():
        add(name, "preset, run here", entry["indices"], entry["parameters"])

    curves = {}
    for row in rows:
        p = row["parameters"]
        gain = row["indices"].get("swept_sine.yaw_rate_gain", math.nan)
        row["equivalent_ratio"] = equivalent_ratio(gain, vehicle, speed, frequency)
        at = list(speeds.values())
        if is_by_wire(p):
            row["kind"] = "steer-by-wire"
            row["on_centre_ratio"] = math.nan
            ratios = law_ratio(p, at)
            curves[row["name"]] = {"speed": SPEEDS, "ratio": law_ratio(p, SPEEDS), "by_wire": True}
        else:
            row["kind"] = "mechanical"
            on_centre, ratios = mechanical_ratios(model, p, vehicle, at)
            row["on_centre_ratio"] = on_centre
            if int(p.get("assist.type", 0)) == 0:  # the compliance theory is the manual system's
                curves[row["name"]] = {"speed": SPEEDS, "ratio": mechanical_ratios(model, p, vehicle, SPEEDS)[1],
                                       "on_centre": on_centre, "by_wire": False}
            else:
                ratios = np.full(len(at), math.nan)
        row["ratios"] = dict(zip(speeds, map(float, ratios)))
        row["ratio_at_sine_speed"] = row["ratios"]["swept sine"]
    reference = next(r for r in rows if r["name"] == "manual")
    directions = law_findings["recommendation"]["directions"]
    for row in rows:
        row["change_percent"] = {i: 100.0 * (row["indices"][i] - reference["indices"][i]) / abs(reference["indices"][i])
                                 if reference["indices"][i] else math.nan for i in STUDY_INDICES}
        row["improvement_percent"] = {i: _improvement(row["indices"][i], reference["indices"][i], directions[i])
                                      for i in STUDY_INDICES}
    comparison = {
        "generated": datetime.datetime.now().isoformat(timespec="seconds"),
        "law_sweep": str(law_dir), "joint_sweep": str(joint_dir),
        "settings_name": law["description"]["settings_name"], "swept_sine_speed": speed, "gain_frequency": frequency,
        "directions": directions, "manoeuvre_speeds": speeds,
        "weights": law_findings["recommendation"]["weights"],
        "law_correlation": law_findings["correlation"]["yaw_rate_gain_vs_magnitude_ratio"],
        "joint_correlation": joint_findings["correlation"]["yaw_rate_gain_vs_magnitude_ratio"],
        "rows": [{k: v for k, v in r.items() if k != "parameters"} for r in rows],
        "units": {i: law["indices"][i]["unit"] for i in STUDY_INDICES},
    }
    parameter_plots.law_against_joints(comparison, curves, out / "law_against_joints.png", labels=LABELS)
    (out / "comparison.json").write_text(json.dumps(json_ready(comparison), indent=1, allow_nan=False) + "\n")
    _write_csv(out / "comparison.csv", comparison)
    (out / "comparison.md").write_text("\n".join(markdown(comparison)) + "\n")
    return json_ready(comparison)


def _write_csv(path: pathlib.Path, comparison: Mapping) -> None:
    """One row per design: name, kind, the ratios, every study index in SI."""
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        places = list(comparison["manoeuvre_speeds"])
        writer.writerow(["design", "kind", *(f"ratio_{p.replace(' ', '_')}" for p in places), "yaw_gain_equivalent_ratio",
                         *STUDY_INDICES])
        for row in comparison["rows"]:
            writer.writerow([row["name"], row["kind"], *(f"{row['ratios'][p]:.6g}" for p in places),
                             f"{row['equivalent_ratio']:.6g}", *(f"{row['indices'][i]:.10g}" for i in STUDY_INDICES)])


def _design_text(row: Mapping) -> str:
    d = row["design"]
    if d is None:
        return ""
    space = SBW_SPEED_LAW if "ratio_low" in d else JOINTS
    return space.long_text(space.from_dict(d))


def markdown(comparison: Mapping) -> list[str]:
    """comparison.md: the table of indices and ratios, and what it shows."""
    units = comparison["units"]
    speed_kmh = to_kmh(comparison["swept_sine_speed"])
    at = comparison["manoeuvre_speeds"]
    lines = [
        "# The recommended ratio law beside the best joint phasing and the presets",
        "",
        f"Manoeuvre settings `{comparison['settings_name']}` for every row (the sweeps' own and the presets run here). "
        "The ratios where the indices are measured: a law's ratio; the manual system's effective ratio (its on-centre "
        "ratio with the gear compliance's understeer; a mechanical system with assist: -); at the swept sine's "
        f"{speed_kmh:.0f} km/h, the release's {to_kmh(at['release']):.0f} km/h and on the circle from "
        f"{to_kmh(at['circle from']):.0f} to {to_kmh(at['circle to']):.0f} km/h (its gradient's range). "
        "Yaw-gain-equivalent: the ratio at which the rigid single track gives the measured yaw-rate gain at "
        f"{comparison['gain_frequency']:g} Hz and {speed_kmh:.0f} km/h.",
        "",
        "| design | what | ratio: swept sine, release, circle | yaw-gain-equivalent ratio | "
        + " | ".join(f"{LABELS[i]} [{to_display(0.0, units[i])[1]}]" for i in STUDY_INDICES) + " |",
        "|---|---|---|---" + "|---" * len(STUDY_INDICES) + "|",
    ]
    for row in comparison["rows"]:
        design = _design_text(row)
        r = row["ratios"]
        lines.append(f"| {row['name']} | {row['role']}{': ' + design if design else ''} | "
                     f"{format_number(r['swept sine'], 4)}, {format_number(r['release'], 4)}, "
                     f"{format_number(r['circle from'], 4)} to {format_number(r['circle to'], 4)} | "
                     f"{format_number(row['equivalent_ratio'], 4)} | "
                     + " | ".join(f"{format_number(to_display(row['indices'][i], units[i])[0], 4)} "
                                  f"({format_number(row['improvement_percent'][i] + 0.0, 2)} %)" for i in STUDY_INDICES) + " |")
    lines += [
        "",
        "In brackets: the improvement over the manual system in % of its value (positive = better). Better is "
        + "; ".join(f"{LABELS[i]} {comparison['directions'][i]} (weight {comparison['weights'][i]:g})" for i in STUDY_INDICES)
        + f". The yaw-rate gain and the release magnitude ratio correlate at r = "
        f"{format_number(comparison['law_correlation'], 3)} over the law sweep and r = "
        f"{format_number(comparison['joint_correlation'], 3)} over the joint sweep.",
        "",
        "![The indices side by side and the ratio over speed](law_against_joints.png)",
        "",
    ]
    return lines


def summary_lines(comparison: Mapping, directory: str) -> list[str]:
    """A short table of the weighted indices and the ratios for a README one level up (``directory``
    is the comparison's, relative to it)."""
    units = comparison["units"]
    weighted = [i for i in STUDY_INDICES if comparison["weights"].get(i, 0.0) > 0.0]
    speed_kmh = to_kmh(comparison["swept_sine_speed"])
    lines = [
        f"| design | ratio at {speed_kmh:.0f} km/h | yaw-gain-equivalent ratio | "
        + " | ".join(f"{LABELS[i]} [{to_display(0.0, units[i])[1]}] ({comparison['directions'][i]})" for i in weighted) + " |",
        "|---|---|---" + "|---" * len(weighted) + "|",
    ]
    for row in comparison["rows"]:
        design = _design_text(row)
        lines.append(f"| {row['name']}{' (' + design + ')' if design else ''} | {format_number(row['ratio_at_sine_speed'], 4)} | "
                     f"{format_number(row['equivalent_ratio'], 4)} | "
                     + " | ".join(f"{format_number(to_display(row['indices'][i], units[i])[0], 4)} "
                                  f"({format_number(row['improvement_percent'][i] + 0.0, 2)} %)" for i in weighted) + " |")
    lines += ["", f"In brackets: the improvement over the manual system (positive = better). The table with every index: [{directory}/comparison.md]"
              f"({directory}/comparison.md).", "",
              f"![The recommended law beside the best joint phasing and the presets]({directory}/law_against_joints.png)"]
    return lines
