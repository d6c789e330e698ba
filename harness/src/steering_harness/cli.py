"""Command line: ``python -m steering_harness SUBCOMMAND [options]``, one subcommand per function.

Speeds are given in km/h and angles in degrees on the command line (the functions take
SI units); FMU parameters as ``--param NAME=VALUE`` in the FMU's own units (rad, N.m/rad),
vehicle parameters as ``--vehicle FIELD=VALUE`` (fields of :class:`Vehicle`). Errors in the
arguments print one line naming the argument and exit with status 2.

The parameter studies: ``ratio-study`` (the FMU alone), ``sweep`` (the grid over the phase
and initial angles, or with ``--space NAME`` over another design space of
:mod:`steering_harness.design_spaces`, on a local pool or ``--scheduler tcp://host:port``), ``recommend`` (the
Pareto set and the weighted recommendation from a finished sweep, ``--weight INDEX=VALUE``,
``--direction INDEX=higher|lower|target:VALUE``), ``law-comparison`` (the law sweep's recommended
steer-by-wire law beside the joint sweep's best phasing and the presets) and ``sweep-check`` (the
sweep's lighter manoeuvre settings against the study's).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import pathlib
import sys
from dataclasses import asdict, fields, replace

from . import coupling_step as cs
from . import hardpoints as hp
from . import plots
from . import theory as th
from .by_wire import clutch_closure
from .boost_maps import write_preset_maps
from .design_spaces import DEFAULT_SPACE, SPACES, JOINTS, space_named, space_of
from .findings import LABELS, SweepTable, recommendation, write_findings
from .feel import FEEL_PRESETS, feel_figures, feel_figures_markdown
from .fmu import FmuError, SteeringModel, default_fmu_path, read_steering_constants
from .law_comparison import compare
from .low_speed import parking, returnability
from .manoeuvres import constant_radius, released_steering, steer_release, step_steer, swept_sine, weave
from .output import json_ready
from .pareto import objectives
from .ratio_study import CURVE_ANGLES, ratio_study
from .study import describe_setup, study
from .sweeps import DEFAULT_SETTINGS, SweepError, compare_settings, index_table, load_results, sweep
from .units import DEG, GRAVITY, from_kmh, to_display, to_kmh
from .vehicle import LOW_SPEED_CAR, Vehicle

LOW_SPEED_COMMANDS = ("returnability", "parking")
"""Subcommands whose car has the low-speed moments on (``--vehicle`` changes that car)."""


def _key_values(items: list[str] | None, what: str, texts: bool = False) -> dict[str, float | str]:
    """NAME=VALUE items as a dict; a value that is not a number is refused, or with ``texts``
    kept as text (for a String parameter such as assist.boostTable; the FMU model checks it)."""
    out = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep:
            raise ValueError(f"{what} '{item}' is refused: write NAME=VALUE")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            if not texts:
                raise ValueError(f"{what} '{item}' is refused: {value!r} is not a number") from None
            out[name.strip()] = value.strip()
    return out


def _radians(angles_deg):
    """Angles typed in degrees, as the functions take them (rad); None stays None."""
    return None if angles_deg is None else tuple(a * DEG for a in angles_deg)


def _vehicle(items: list[str] | None, base: Vehicle = Vehicle()) -> Vehicle:
    """``base`` (the study's car) with the ``--vehicle FIELD=VALUE`` items."""
    values = _key_values(items, "--vehicle")
    known = {f.name for f in fields(Vehicle)}
    for name in values:
        if name not in known:
            raise ValueError(f"--vehicle {name}: not a vehicle parameter (known: {', '.join(sorted(known))})")
    return replace(base, **values)


def _print_indices(indices, as_json: bool) -> None:
    """JSON in SI (for programs), the table in km/h and degrees (for people)."""
    if as_json:
        print(json.dumps({n: {"value": json_ready(v), "unit": u} for n, v, u, _ in indices.rows()}, indent=2))
        return
    for name, value, unit, description in indices.display_rows():
        print(f"{name:40s} {value:14.6g} {unit:12s} {description}")


def _write_history(history, path: str | None) -> None:
    if not path:
        return
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(history.dtype.names)
        for row in history:
            writer.writerow([f"{x:.10g}" for x in row])


def _add_parameter_studies(sub, common, pool, weighing) -> None:
    """study, ratio-study, sweep, recommend and sweep-check."""
    p = sub.add_parser("study", parents=[common, pool], help="the three manoeuvres, figures and tables in a directory")
    p.add_argument("--out", default="study", help="output directory (default: study)")
    p.add_argument("--quiet", action="store_true", help="no progress line on stderr")
    p.add_argument("--sweep-step", type=float, default=None, metavar="DEG",
                   help="also the ratio study (OUT/ratio) and a coarse sweep with this step (OUT/coarse_sweep), e.g. 45")
    p.add_argument("--no-steer-by-wire", action="store_true",
                   help="leave out the steer-by-wire part (OUT/by_wire: the sbw presets beside the mechanical ones, the clutch closure)")

    p = sub.add_parser("ratio-study", parents=[common],
                       help="the FMU alone: ratio and torque ratio over the steering-wheel angle for several phase/initial angles")
    p.add_argument("--out", default="study/ratio", help="output directory (default: study/ratio)")
    p.add_argument("--angles", type=float, nargs="+", default=None, metavar="DEG",
                   help="phase and initial angles of the curves, deg (default 0 30 60 90 120 150)")
    p.add_argument("--summary-step", type=float, default=10.0, help="step of the amplitude/location summaries, deg (default 10)")
    p.add_argument("--span", type=float, nargs=2, default=(-360.0, 360.0), metavar=("LOW", "HIGH"),
                   help="steering-wheel angles of the curves, deg (default -360 360)")
    p.add_argument("--quiet", action="store_true", help="no progress line on stderr")

    p = sub.add_parser("sweep", parents=[common, pool, weighing],
                       help="grid over phase and initial angle (or --space), three manoeuvres per point: maps, findings, "
                            "recommendation")
    p.add_argument("--out", default="study/sweep", help="output directory; its points/ is the cache (default: study/sweep)")
    p.add_argument("--space", default=DEFAULT_SPACE, choices=list(SPACES),
                   help=f"the design space swept (default {DEFAULT_SPACE}: phase and initial angle); "
                        + "; ".join(f"{name}: {space.description}" for name, space in SPACES.items() if name != DEFAULT_SPACE))
    p.add_argument("--values", action="append", metavar="PARAMETER=V1,V2,...",
                   help="grid values of one swept parameter in its key unit (the joints' angles in deg, the "
                        "steer-by-wire speeds in m/s, the rack's travel in mm; repeatable; default the space's grid)")
    p.add_argument("--step", type=float, default=None,
                   help="grid step over the 180 deg period of the joints' angles, deg (default 10: 18 x 18)")
    p.add_argument("--phase-angles", type=float, nargs="+", default=None, metavar="DEG", help="phase angles instead of the grid")
    p.add_argument("--initial-angles", type=float, nargs="+", default=None, metavar="DEG",
                   help="initial angles instead of the grid")
    p.add_argument("--cache", default=None, metavar="DIR", help="cache directory (default: OUT/points)")
    p.add_argument("--quiet", action="store_true", help="no progress line on stderr")

    p = sub.add_parser("recommend", parents=[weighing],
                       help="Pareto set and recommended design from a finished sweep's results, under your weights")
    p.add_argument("--sweep", default="study/sweep", metavar="DIR", help="the sweep's output directory (default: study/sweep)")
    p.add_argument("--json", action="store_true", help="print the recommendation as JSON")
    p.add_argument("--write", action="store_true", help="also rewrite DIR/findings.md, findings.json and the figures")

    p = sub.add_parser("law-comparison", parents=[common, pool],
                       help="the law sweep's recommended law beside the joint sweep's best phasing and the presets: "
                            "indices and ratio over speed")
    p.add_argument("--law-sweep", default="study/sweep_law", metavar="DIR",
                   help="a finished sweep over --space sbw-speed-law (default: study/sweep_law)")
    p.add_argument("--joint-sweep", default="study/sweep", metavar="DIR",
                   help="a finished sweep over the joints with the same settings (default: study/sweep)")
    p.add_argument("--out", default="study/law_comparison", help="output directory (default: study/law_comparison)")
    p.add_argument("--quiet", action="store_true", help="no progress line on stderr")

    p = sub.add_parser("sweep-check", parents=[common],
                       help="the sweep's lighter manoeuvre settings against the study's at a few designs")
    p.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    p.add_argument("--design", action="append", metavar="PHASE,INITIAL", help="a design in deg (repeatable; default four)")
    p.add_argument("--json", action="store_true", help="print the comparison as JSON")



def _add_manoeuvres(sub, common, run) -> None:
    """The single manoeuvres, coupling-step and theory."""
    p = sub.add_parser("swept-sine", parents=[run], help="swept-sine steering: yaw-rate gain, delay times")
    p.add_argument("--speed", type=float, default=80.0, help="km/h (default 80)")
    p.add_argument("--amplitude", type=float, default=25.0, help="steering-wheel amplitude, deg (default 25)")
    p.add_argument("--band", type=float, nargs=2, default=(0.2, 2.0), metavar=("LOW", "HIGH"), help="Hz (default 0.2 2)")
    p.add_argument("--sweep-duration", type=float, default=60.0, help="s (default 60)")
    p.add_argument("--gain-frequency", type=float, default=0.2, help="Hz (default 0.2)")
    p.add_argument("--delay-frequency", type=float, default=1.0, help="Hz (default 1)")

    p = sub.add_parser("constant-radius", parents=[run], help="constant radius, speed raised slowly: SW angle gradient")
    p.add_argument("--radius", type=float, default=100.0, help="m (default 100)")
    p.add_argument("--speed-rate", type=float, default=0.15, help="speed rise, m/s^2 (default 0.15)")
    p.add_argument("--ay-range", type=float, nargs=2, default=(0.03, 0.45), metavar=("START", "END"),
                   help="lateral acceleration covered, g (default 0.03 0.45)")

    p = sub.add_parser("steer-release", parents=[run], help="steady cornering, then hands off: yaw-rate magnitude ratio")
    p.add_argument("--speed", type=float, default=100.0, help="km/h (default 100)")
    p.add_argument("--lateral-acceleration", type=float, default=4.0, help="m/s^2 (default 4)")
    p.add_argument("--after-release", type=float, default=6.0, help="s (default 6)")

    p = sub.add_parser("weave", parents=[run], help="on-centre weave (ISO 13674-1 style): torque and angle over a_y, indices")
    p.add_argument("--speed", type=float, default=100.0, help="km/h (default 100)")
    p.add_argument("--frequency", type=float, default=0.2, help="Hz (default 0.2)")
    p.add_argument("--lateral-acceleration", type=float, default=2.0, help="peak a_y the amplitude is sized for, m/s^2 (default 2)")
    p.add_argument("--amplitude", type=float, default=None, help="steering-wheel amplitude, deg (default: sized for the peak a_y)")
    p.add_argument("--cycles", type=int, nargs=2, default=(2, 4), metavar=("SETTLE", "MEASURED"),
                   help="cycles to settle and cycles measured (default 2 4)")
    p.add_argument("--plot", default=None, metavar="PNG", help="also draw the cross plots to this file")

    p = sub.add_parser("step-steer", parents=[run], help="steering-wheel angle step: steady a_y, yaw rate, torque; "
                                                         "yaw-rate rise time and overshoot")
    p.add_argument("--speed", type=float, default=100.0, help="km/h (default 100)")
    p.add_argument("--lateral-acceleration", type=float, default=4.0,
                   help="steady a_y the angle is sized for, m/s^2 (default 4)")
    p.add_argument("--angle", type=float, default=None, help="steering-wheel angle, deg (default: sized for the a_y)")
    p.add_argument("--ramp-time", type=float, default=0.1, help="s (default 0.1)")
    p.add_argument("--duration", type=float, default=8.0, help="held after the step, s (default 8)")
    p.add_argument("--plot", default=None, metavar="PNG", help="also draw the time histories to this file")

    p = sub.add_parser("clutch-closure", parents=[run],
                       help="steer-by-wire, steady turn, then the clutch closes (sbw.clutch = 1): yaw-rate and torque "
                            "transients (--preset default sbw-speed)")
    p.add_argument("--speed", type=float, default=100.0, help="km/h (default 100)")
    p.add_argument("--lateral-acceleration", type=float, default=4.0, help="m/s^2 (default 4)")
    p.add_argument("--driver", choices=("angle", "torque"), default="angle",
                   help="after the closure the driver holds the steering-wheel angle (default) or the torque")
    p.add_argument("--after-closure", type=float, default=6.0, help="s (default 6)")
    p.add_argument("--plot", default=None, metavar="PNG", help="also draw the transient to this file")

    p = sub.add_parser("returnability", parents=[run],
                       help="20 km/h, steering wheel held at 90 deg, then let go: how far and how fast it comes back "
                            "(the car with its low-speed moments)")
    p.add_argument("--speed", type=float, default=20.0, help="km/h (default 20; 0 lets go at standstill)")
    p.add_argument("--angle", type=float, default=90.0, help="steering-wheel angle let go from, deg (default 90)")
    p.add_argument("--steer-rate", type=float, default=30.0, help="turned to it at, deg/s (default 30)")
    p.add_argument("--hold", type=float, default=2.0, help="held there, s (default 2)")
    p.add_argument("--after-release", type=float, default=10.0, help="s (default 10)")
    p.add_argument("--plot", default=None, metavar="PNG", help="also draw the angle and torque to this file")

    p = sub.add_parser("parking", parents=[run],
                       help="standstill, centre to full lock at 90 deg/s: steering-wheel torque, rack force, motor "
                            "(the car with its low-speed moments)")
    p.add_argument("--steer-rate", type=float, default=90.0, help="deg/s (default 90)")
    p.add_argument("--lock-angle", type=float, default=None,
                   help="steering-wheel angle turned to, deg (default: full lock, from the FMU)")
    p.add_argument("--hold", type=float, default=0.5, help="held at lock, s (default 0.5)")
    p.add_argument("--plot", default=None, metavar="PNG", help="also draw torque and rack force to this file")

    p = sub.add_parser("feel-figures", parents=[common],
                       help="per preset: torque at 0.3 g at 100 km/h, weave torque at 0 g, returnability, parking "
                            "effort (the targets beside them)")
    p.add_argument("--presets", nargs="+", default=list(FEEL_PRESETS), metavar="NAME",
                   help=f"presets of the .fmu (default {' '.join(FEEL_PRESETS)})")
    p.add_argument("--json", action="store_true", help="print SI as JSON instead of the table")
    p.add_argument("--csv", default=None, metavar="CSV", help="also write the table (SI) to this file")
    p.add_argument("--quiet", action="store_true", help="no progress line on stderr")

    p = sub.add_parser("released-steering", parents=[run], help="free control from straight running: growth rate")
    p.add_argument("--speed", type=float, required=True, help="km/h")
    p.add_argument("--angle", type=float, default=5.0, help="initial steering-wheel angle, deg (default 5)")
    p.add_argument("--duration", type=float, default=8.0, help="s (default 8)")

    p = sub.add_parser("coupling-step", parents=[common],
                       help="hands-off release at 100 km/h over communication steps: growth rate, stability limit, plot")
    p.add_argument("--plot", default="coupling_step.png", metavar="PNG", help="figure to write (default coupling_step.png)")
    p.add_argument("--csv", default=None, metavar="CSV", help="table to write (default: the figure's path with .csv)")
    p.add_argument("--steps", type=float, nargs="+", default=None, metavar="MS",
                   help="communication steps, ms (default 12 log-spaced from 0.5 to 100)")
    p.add_argument("--json", action="store_true", help="print the points as JSON")

    p = sub.add_parser("phasing", help="column hardpoints -> bend, plane and best phase angle, and the i_u fluctuation left")
    p.add_argument("hardpoints", metavar="JSON",
                   help='{"steering_wheel_axis": {"point": [x,y,z], "direction": [x,y,z]}, "joint1": [x,y,z], '
                        '"joint2": [x,y,z], "pinion_axis": {"point": [x,y,z], "direction": [x,y,z]}} in m, vehicle axes; '
                        'optionally "tilt": {"pivot": [x,y,z], "axis": [x,y,z], "range_deg": [min, max]}')
    p.add_argument("--json", action="store_true", help="print SI (rad) as JSON")
    p.add_argument("--tilt-step", type=float, default=None, metavar="DEG",
                   help='with a "tilt" entry: the table\'s step over the tilt range, deg (default 1)')
    p.add_argument("--phase-angle", type=float, default=None, metavar="DEG",
                   help='with a "tilt" entry: the phase angle of the table\'s fluctuation column, deg (default: the minimax one)')

    p = sub.add_parser("theory", parents=[common], help="the linear theory for the FMU's parameters")
    p.add_argument("--speed", type=float, default=80.0, help="km/h (default 80)")

    p = sub.add_parser("boost-maps", help="write the presets' boost maps (steering_harness.boost_maps) as CSV files")
    p.add_argument("--out", default="resources", metavar="DIR",
                   help="the resources folder the .fmu packages (default resources; the maps go to DIR/boost/)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m steering_harness",
                                     description="Manoeuvres of the steering-system FMU with a single-track car (fmpy).")
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--fmu", default=None, help="path of SteeringSystem.fmu (default: target/fmu/SteeringSystem.fmu)")
    common.add_argument("--param", action="append", metavar="NAME=VALUE",
                        help="FMU parameter, SI units, e.g. gear.stiffness=1e5, cardan.phaseAngle=0.5236 or assist.boostTable=boost/column-eps.csv (repeatable)")
    common.add_argument("--vehicle", action="append", metavar="FIELD=VALUE",
                        help="vehicle parameter, e.g. mass=2000 (repeatable)")
    run = argparse.ArgumentParser(add_help=False, parents=[common])
    run.add_argument("--step-size", type=float, default=1e-3, help="communication step, s (default 0.001)")
    run.add_argument("--json", action="store_true", help="print the indices as JSON")
    run.add_argument("--history", metavar="CSV", help="also write the time histories to this CSV file")
    run.add_argument("--quiet", action="store_true", help="no progress line on stderr")
    run.add_argument("--preset", default=None, metavar="NAME",
                     help="parameter set from the .fmu's resources/presets.json (manual, column-eps, pinion-eps, "
                          "rack-eps, sbw-constant, sbw-speed, sbw-yaw-gain); --param overrides single values")
    run.add_argument("--hardpoints", default=None, metavar="JSON",
                     help="column hardpoints (see the phasing subcommand): set cardan.bendAngle1/2, planeAngle and "
                          "the best phaseAngle from them; --param overrides single values")
    sub = parser.add_subparsers(dest="command", required=True)

    pool = argparse.ArgumentParser(add_help=False)
    pool.add_argument("--settings", default=None, metavar="NAME",
                      help="manoeuvre settings of the sweep: sweep (lighter, the default) or study (the study's own)")
    pool.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    pool.add_argument("--scheduler", default=None, metavar="ADDRESS",
                      help="run on an existing Dask cluster, e.g. tcp://host:8786, instead of the local pool")
    weighing = argparse.ArgumentParser(add_help=False)
    weighing.add_argument("--weight", action="append", metavar="INDEX=VALUE",
                          help="weight of an index in the recommendation, e.g. yaw_rate_gain=2 (0 leaves it out; repeatable)")
    weighing.add_argument("--direction", action="append", metavar="INDEX=DIR",
                          help="which way an index is better: higher, lower or target:VALUE, VALUE in the index's SI unit "
                                "(rad, rad/(m/s^2), s; repeatable)")

    _add_parameter_studies(sub, common, pool, weighing)
    _add_manoeuvres(sub, common, run)
    return parser


def _weighing(args, known: list[str], space):
    weights = _key_values(args.weight, "--weight")
    directions = {}
    for item in args.direction or []:
        name, sep, value = item.partition("=")
        if not sep:
            raise ValueError(f"--direction '{item}' is refused: write INDEX=higher|lower|target:VALUE")
        directions[name.strip()] = value
    return objectives(weights, directions, known=known, defaults=space.default_objectives())


def _recommend(args) -> int:
    results = load_results(args.sweep)
    chosen = _weighing(args, list(results["indices"]), space_of(results))
    if args.write:
        write_findings(results, args.sweep, objectives=chosen, progress=False)
    table = SweepTable(results)  # the space the results name (none: the joints')
    space, role = table.space, table.space.reference_role
    rec = recommendation(table, chosen)
    rec = {k: v for k, v in rec.items() if not k.startswith("_")}
    if args.json:
        print(json.dumps(rec, indent=2, default=float))
        return 0
    r, o = rec["recommended"], rec["original"]
    print(f"sweep {args.sweep}: {rec['designs_considered']} designs, Pareto set {rec['pareto_count']} designs "
          f"({role} design {'in' if rec['original_in_pareto_set'] else 'not in'} it)")
    print(f"recommended: {space.long_text(space.from_dict(r))} "
          f"(score {r['score']:.4f}; {role} {space.with_unit(space.from_dict(o))} scores {o['score']:.4f})")
    print(f"{'index':44s} {'better':18s} {'weight':>6s} {role:>12s} {'recommended':>12s} {'improvement':>12s}  unit")
    for index, weight in rec["weights"].items():
        unit = results["indices"].get(index, {}).get("unit", "")
        (original, shown_unit), (recommended, _) = to_display(o["values"][index], unit), to_display(r["values"][index], unit)
        print(f"{LABELS.get(index, index):44s} {rec['directions'][index]:18s} {weight:6g} {original:12.6g} "
              f"{recommended:12.6g} {rec['improvement_percent'][index]:+11.3f}%  {shown_unit}")
    return 0


def _grid_values(args, space) -> dict[str, list[float]] | None:
    """``--values PARAMETER=V1,V2,...`` (key units) as :func:`run_sweep`'s grid (SI)."""
    grid = {}
    for item in args.values or []:
        name, sep, text = item.partition("=")
        if not sep:
            raise ValueError(f"--values '{item}' is refused: write PARAMETER=V1,V2,...")
        axis = space.axis(name.strip())
        try:
            values = [float(v) for v in text.split(",") if v.strip()]
        except ValueError:
            raise ValueError(f"--values '{item}' is refused: {text!r} is not a list of numbers") from None
        grid[axis.parameter] = [axis.to_si(v) for v in values]
    return grid or None


def _sweep(args, fmu, params, vehicle: Vehicle, progress: bool) -> int:
    space = space_named(args.space)
    if space is not JOINTS:
        for option, value in (("--phase-angles", args.phase_angles), ("--initial-angles", args.initial_angles),
                              ("--step", args.step)):
            if value is not None:
                raise ValueError(f"{option} is refused with --space {space.name}: it sets the joints' grid; "
                                 "give --values PARAMETER=V1,V2,...")
    chosen = _weighing(args, list(_sweep_index_names()), space)
    step = None if args.step is None else args.step * DEG
    findings = sweep(fmu, space=space, out=args.out, step=step, grid=_grid_values(args, space),
                     phase_angles=_radians(args.phase_angles), initial_angles=_radians(args.initial_angles),
                     settings=args.settings or DEFAULT_SETTINGS, vehicle=vehicle, steering_parameters=params,
                     workers=args.workers, scheduler=args.scheduler, cache_dir=args.cache, progress=progress,
                     objectives=chosen)
    rec = findings["recommendation"]["recommended"]
    print(f"sweep written to {args.out}/ (findings.md): recommended design {space.long_text(space.from_dict(rec))}")
    return 0


def _law_comparison(args, fmu, progress: bool) -> int:
    result = compare(args.law_sweep, args.joint_sweep, args.out, fmu_path=fmu, workers=args.workers,
                     scheduler=args.scheduler, progress=progress)
    print(f"law comparison written to {args.out}/ (comparison.md, law_against_joints.png):")
    for row in result["rows"]:
        gain = row["indices"]["swept_sine.yaw_rate_gain"]
        print(f"  {row['name']:20s} yaw-rate gain {gain:.4f} 1/s, yaw-gain-equivalent ratio {row['equivalent_ratio']:.3f}")
    return 0


def _sweep_check(args, fmu) -> int:
    designs = None
    if args.design:
        designs = []
        for item in args.design:
            try:
                phase, initial = (float(x) for x in item.split(","))
            except ValueError:
                raise ValueError(f"--design '{item}' is refused: write PHASE,INITIAL in deg") from None
            designs.append((phase * DEG, initial * DEG))
    keywords = {"designs": designs} if designs else {}
    result = compare_settings(fmu, workers=args.workers, **keywords)
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    cost = result["point_wall_time_s"]
    designs = ", ".join(f"({d['phase_angle']:g}, {d['initial_angle']:g})" for d in result["designs"])
    print(f"settings '{result['candidate']}' against '{result['reference']}' at the designs {designs} deg; wall time "
          f"per point {cost[result['reference']]:.2f} s -> {cost[result['candidate']]:.2f} s; largest change of each index:")
    for index, change in sorted(result["max_relative_change"].items(), key=lambda kv: -kv[1]):
        print(f"{index:60s} {100 * change:10.4f} %")
    return 0


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        if args.command == "recommend":
            return _recommend(args)
        if args.command == "phasing":
            return _phasing(args)
        if args.command == "boost-maps":
            for path in write_preset_maps(args.out):
                print(path)
            return 0
        fmu = args.fmu if args.fmu else default_fmu_path()
        params = _key_values(args.param, "--param", texts=True)
        vehicle = _vehicle(args.vehicle, LOW_SPEED_CAR if args.command in LOW_SPEED_COMMANDS else Vehicle())
        progress = not getattr(args, "quiet", False)
        if args.command == "study":
            parallel = {k: getattr(args, k) for k in ("workers", "scheduler") if getattr(args, k) is not None}
            if args.settings:
                parallel["sweep_settings"] = args.settings
            study(fmu, out=args.out, vehicle=vehicle, steering_parameters=params, progress=progress,
                  sweep_step=None if args.sweep_step is None else args.sweep_step * DEG,
                  steer_by_wire=not args.no_steer_by_wire, **parallel)
            return 0
        if args.command == "ratio-study":
            ratio_study(fmu, out=args.out, curve_angles=_radians(args.angles) if args.angles else CURVE_ANGLES,
                        summary_step=args.summary_step * DEG, span=_radians(args.span), steering_parameters=params,
                        progress=progress)
            return 0
        if args.command == "sweep":
            return _sweep(args, fmu, params, vehicle, progress)
        if args.command == "sweep-check":
            return _sweep_check(args, fmu)
        if args.command == "law-comparison":
            return _law_comparison(args, fmu, progress)
        if args.command == "theory":
            _print_theory(fmu, params, vehicle, from_kmh(args.speed))
            return 0
        if args.command == "coupling-step":
            return _coupling_step(args, fmu, params, vehicle)
        if args.command == "feel-figures":
            return _feel_figures(args, fmu, params)
        if getattr(args, "hardpoints", None):
            params = {**hp.column_geometry(**hp.load_hardpoints(args.hardpoints)).fmu_parameters(), **params}
        options = dict(vehicle=vehicle, steering_parameters=params, preset=args.preset, step_size=args.step_size,
                       progress=progress)
        if args.command == "swept-sine":
            history, indices = swept_sine(fmu, speed=from_kmh(args.speed), amplitude=args.amplitude * DEG,
                                          frequency_band=tuple(args.band), sweep_duration=args.sweep_duration,
                                          gain_frequency=args.gain_frequency, delay_frequency=args.delay_frequency, **options)
        elif args.command == "constant-radius":
            history, indices = constant_radius(fmu, radius=args.radius, speed_rate=args.speed_rate,
                                               start_lateral_acceleration=args.ay_range[0] * GRAVITY,
                                               end_lateral_acceleration=args.ay_range[1] * GRAVITY, **options)
        elif args.command == "steer-release":
            history, indices = steer_release(fmu, speed=from_kmh(args.speed), lateral_acceleration=args.lateral_acceleration,
                                             after_release=args.after_release, **options)
        elif args.command == "weave":
            history, indices = weave(fmu, speed=from_kmh(args.speed), frequency=args.frequency,
                                     lateral_acceleration=args.lateral_acceleration,
                                     amplitude=None if args.amplitude is None else args.amplitude * DEG,
                                     settle_cycles=args.cycles[0], measured_cycles=args.cycles[1], **options)
            if args.plot:
                label = args.preset or "defaults (manual)"
                plots.weave_cross_plots({label: (history, indices)}, args.plot,
                                        setup=f"{label}; " + describe_setup(SteeringModel(fmu), params, vehicle))
        elif args.command == "step-steer":
            history, indices = step_steer(fmu, speed=from_kmh(args.speed), lateral_acceleration=args.lateral_acceleration,
                                          angle=None if args.angle is None else args.angle * DEG,
                                          ramp_time=args.ramp_time, duration=args.duration, **options)
            if args.plot:
                plots.step_steer(history, indices, args.plot, setup=_setup(args, fmu, params, vehicle))
        elif args.command == "clutch-closure":
            driver = f"hold {args.driver}"
            history, indices = clutch_closure(fmu, speed=from_kmh(args.speed), driver=driver,
                                              lateral_acceleration=args.lateral_acceleration,
                                              after_closure=args.after_closure,
                                              **{**options, "preset": args.preset or "sbw-speed"})
            if args.plot:
                plots.clutch_closure({(args.preset or "sbw-speed", driver): (history, indices)}, args.plot,
                                     setup=_setup(args, fmu, params, vehicle))
        elif args.command == "returnability":
            history, indices = returnability(fmu, speed=from_kmh(args.speed), angle=args.angle * DEG,
                                             steer_rate=args.steer_rate * DEG, hold_time=args.hold,
                                             after_release=args.after_release, **options)
            if args.plot:
                plots.returnability({args.preset or "manual": (history, indices)}, args.plot,
                                    setup=_setup(args, fmu, params, vehicle))
        elif args.command == "parking":
            history, indices = parking(fmu, steer_rate=args.steer_rate * DEG,
                                       lock_angle=None if args.lock_angle is None else args.lock_angle * DEG,
                                       hold_time=args.hold, **options)
            if args.plot:
                plots.parking({args.preset or "manual": (history, indices)}, args.plot,
                              setup=_setup(args, fmu, params, vehicle))
        else:
            history, indices = released_steering(fmu, speed=from_kmh(args.speed), steering_wheel_angle=args.angle * DEG,
                                                 duration=args.duration, **options)
        _print_indices(indices, args.json)
        _write_history(history, args.history)
        return 0
    except (ValueError, FileNotFoundError, FmuError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except SweepError as e:  # some points failed, the others are cached
        print(f"error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


def _setup(args, fmu, params, vehicle: Vehicle) -> str:
    """The figure's set-up line: the preset and what differs from the defaults."""
    label = args.preset or "defaults (manual)"
    return f"{label}; " + describe_setup(SteeringModel(fmu), params, vehicle)


def _feel_figures(args, fmu, params) -> int:
    table = feel_figures(fmu, presets=args.presets, vehicle=_vehicle(args.vehicle),
                         low_speed_vehicle=_vehicle(args.vehicle, LOW_SPEED_CAR), steering_parameters=params,
                         progress=not args.quiet)
    if args.csv:
        figures = sorted({f for row in table.values() for f in row})
        with open(args.csv, "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(["preset"] + figures)
            for preset, row in table.items():
                writer.writerow([preset] + [f"{row.get(n, math.nan):.10g}" for n in figures])
    if args.json:
        print(json.dumps(json_ready(table), indent=2))
        return 0
    print("\n".join(feel_figures_markdown(table)))
    return 0


def _coupling_step(args, fmu, params, vehicle: Vehicle) -> int:
    steps = [1e-3 * h for h in args.steps] if args.steps else cs.COUPLING_STEPS
    points, limit = cs.coupling_step_study(fmu, steps, steering_parameters=params, vehicle=vehicle)
    csv_path = args.csv or str(pathlib.Path(args.plot).with_suffix(".csv"))
    cs.write_csv(points, csv_path)
    plots.coupling_step(points, limit, args.plot, setup=describe_setup(SteeringModel(fmu), params, vehicle))
    if args.json:
        print(json.dumps({"stability_limit_s": limit, "points": [asdict(p) for p in points]}, indent=2))
        return 0
    print(f"{'step, ms':>10s} {'sigma, 1/s':>11s} {'decrement':>10s} {'f, Hz':>7s}  status")
    for p in points:
        print(f"{1e3 * p.step_size:10.3f} {p.growth_rate:11.4f} {p.log_decrement:10.4f} {p.frequency:7.3f}  {p.status}")
    where = "none in the steps run" if math.isnan(limit) else f"{1e3 * limit:.1f} ms"
    print(f"stability limit (the released oscillation stops decaying): {where}; wrote {args.plot} and {csv_path}")
    return 0


def _phasing(args) -> int:
    points = hp.load_hardpoints(args.hardpoints)
    tilt = hp.load_tilt(args.hardpoints)
    if tilt is not None:
        return _phasing_tilt(args, points, tilt)
    for option, value in (("--tilt-step", args.tilt_step), ("--phase-angle", args.phase_angle)):
        if value is not None:
            raise ValueError(f"{option} is refused: the hardpoints file '{args.hardpoints}' has no \"tilt\" entry")
    geometry = hp.column_geometry(**points)
    if args.json:
        print(json.dumps({**geometry.as_dict(), "parameters": geometry.fmu_parameters()}, indent=2))
        return 0
    rows = [("bend angle beta1 (cardan.bendAngle1)", geometry.bend_angle_1 / DEG, "deg"),
            ("bend angle beta2 (cardan.bendAngle2)", geometry.bend_angle_2 / DEG, "deg"),
            ("plane angle psi (cardan.planeAngle)", geometry.plane_angle / DEG, "deg"),
            ("best phase angle alpha (cardan.phaseAngle)", geometry.phase_angle / DEG, "deg"),
            ("fluctuation of i_u left (max - min over a turn)", geometry.fluctuation, "1"),
            ("fluctuation of i_u with the yokes in phase (alpha = 0)", geometry.fluctuation_in_phase, "1"),
            ("mean i_u", geometry.mean_ratio, "1")]
    for name, value, unit in rows:
        print(f"{name:58s} {value:14.6g} {unit}")
    params = " ".join(f"--param {k}={v:.10g}" for k, v in geometry.fmu_parameters().items())
    print(f"for a manoeuvre: --hardpoints {args.hardpoints}  (or {params})")
    return 0


def _phasing_tilt(args, points: dict, tilt) -> int:
    """The column over its tilt range: a row a step, the minimax phase angle and the nominal one."""
    step = 1.0 if args.tilt_step is None else args.tilt_step
    if not (math.isfinite(step) and step > 0.0):
        raise ValueError(f"--tilt-step {args.tilt_step:g} is refused: it must be a step above 0 deg")
    if args.phase_angle is not None and not math.isfinite(args.phase_angle):
        raise ValueError(f"--phase-angle {args.phase_angle:g} is refused: it must be a finite angle in deg")
    result = hp.tilt_phasing(points, tilt, step=step * DEG,
                             phase_angle=None if args.phase_angle is None else args.phase_angle * DEG)
    if args.json:
        print(json.dumps(result.as_dict(), indent=2))
        return 0
    lo, hi = tilt.low / DEG, tilt.high / DEG
    print(f"tilt about the line through ({', '.join(f'{v:g}' for v in tilt.pivot)}) m along "
          f"({', '.join(f'{v:.6g}' for v in tilt.axis)}), {lo:g} to {hi:g} deg; tilt 0 is the file's points")
    chosen, nominal = result.phase_angle / DEG, result.nominal.phase_angle / DEG
    print(f"{'tilt':>7s} {'beta1':>9s} {'beta2':>9s} {'psi':>9s} {'shaft':>9s} {'fluctuation of i_u':>20s} {'fluctuation of i_u':>20s}")
    print(f"{'deg':>7s} {'deg':>9s} {'deg':>9s} {'deg':>9s} {'mm':>9s} {f'alpha {chosen:.4g} deg':>20s} "
          f"{f'alpha {nominal:.4g} deg':>20s}")
    for p in result.positions:
        print(f"{p.tilt / DEG:7.4g} {p.bend_angle_1 / DEG:9.4f} {p.bend_angle_2 / DEG:9.4f} {p.plane_angle / DEG:9.4f} "
              f"{1e3 * p.intermediate_shaft_length:9.2f} {p.fluctuation:20.6g} {p.fluctuation_nominal_phase:20.6g}")
    cases = [("minimax phase angle (smallest worst case over the range)", result.minimax),
             ("best phase angle at tilt 0 (nominal)", result.nominal_phase)]
    if args.phase_angle is not None:
        cases.append(("chosen phase angle", result.chosen))
    for title, case in cases:
        print(f"{title:58s} {case.phase_angle / DEG:14.6g} deg")
        rows = [(f"  worst fluctuation over the range (at tilt {case.worst_tilt / DEG:.4g} deg)", case.worst_fluctuation),
                (f"  fluctuation at tilt {lo:g} deg (min)", case.fluctuation_at_min),
                (f"  fluctuation at tilt {tilt.middle / DEG:g} deg (middle)", case.fluctuation_at_middle),
                (f"  fluctuation at tilt {hi:g} deg (max)", case.fluctuation_at_max)]
        for name, value in rows:
            print(f"{name:58s} {value:14.6g}")
    params = " ".join(f"--param {k}={v:.10g}" for k, v in result.fmu_parameters().items())
    print(f"for a manoeuvre at tilt 0 with the minimax phase angle: {params}")
    return 0


def _sweep_index_names() -> list[str]:
    return list(index_table())


def _print_theory(fmu, params, vehicle: Vehicle, speed: float) -> None:
    st = read_steering_constants(fmu, params)
    i = st.overall_ratio
    cf_eff = th.effective_front_cornering_stiffness(vehicle, st)
    kmh = to_kmh(speed)
    rows = [
        ("on-centre overall ratio i", i, "1"),
        ("gear stiffness at the wheels k_w", st.gear_stiffness_at_wheel, "N.m/rad"),
        ("effective front cornering stiffness C_f,eff", cf_eff, "N/rad"),
        ("stability factor K (rigid)", th.stability_factor(vehicle), "s^2/m^2"),
        ("stability factor K (compliant)", th.stability_factor(vehicle, cf_eff), "s^2/m^2"),
        (f"steady yaw-rate gain at {kmh:g} km/h (rigid)", th.steady_state_yaw_rate_gain(speed, vehicle, i), "1/s"),
        (f"steady yaw-rate gain at {kmh:g} km/h (compliant)", th.steady_state_yaw_rate_gain(speed, vehicle, i, cf_eff), "1/s"),
        ("SW angle gradient (rigid)", th.steering_wheel_angle_gradient(vehicle, i) / DEG, "deg/(m/s^2)"),
        ("SW angle gradient (compliant)", th.steering_wheel_angle_gradient(vehicle, i, cf_eff) / DEG, "deg/(m/s^2)"),
    ]
    for rigid in (True, False):
        v = th.free_control_critical_speed(vehicle, st, rigid=rigid)
        rows.append((f"free-control critical speed ({'rigid quartic' if rigid else 'full linear model'})",
                     math.nan if v is None else to_kmh(v), "km/h (nan: none below 360)"))
    a = th.free_control_polynomial(speed, vehicle, st)
    rows.append((f"free-control Routh Delta_3 at {kmh:g} km/h (> 0 stable)",
                 th.free_control_routh_condition(speed, vehicle, st), "-"))
    for name, value, unit in rows:
        print(f"{name:58s} {value:14.6g} {unit}")
    print("free-control quartic a4..a0:", " ".join(f"{c:.6g}" for c in a))


if __name__ == "__main__":
    sys.exit(main())
