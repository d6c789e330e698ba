"""Sweeps over a design space: every point runs the three manoeuvres.

A sweep runs over a :class:`~steering_harness.design_spaces.DesignSpace` (default
:data:`~steering_harness.design_spaces.JOINTS`): the grid of its axes less the designs that break
its constraints, its reference design (the joints' original, another space's baseline) and the
lines through it, and for a periodic space a few designs shifted by a period. The joints' sweep
is a grid over ``cardan.phaseAngle`` and ``cardan.initialAngle`` across their 180 deg period
(default step 10 deg: 18 x 18 points at 0, 10, ..., 170 deg), plus

- the original design (phase 0 deg, initial angle 60 deg) and the two lines through it
  (its phase angle with every grid initial angle, its initial angle with every grid phase
  angle), so that it is marked and compared on any grid;
- a few designs shifted by 180 deg in either angle or both, to check the period.

The functions take the parameters in SI units like everything else (the angles in rad); a
design's key (in the task, the cache file's name, ``results.json`` and the findings) is its
values in the space's key units (the joints' angles in degrees) rounded to 1e-9, so 0.1 + 0.2
and 0.3 name the same design and a reader sees degrees.

Each point is one call of :func:`~steering_harness.worker.run_point` on one task: a plain dict holding everything
that decides the result (the FMU's fingerprint, every FMU parameter, the vehicle and every
keyword of the three manoeuvres). The same function is submitted to a local
``concurrent.futures.ProcessPoolExecutor`` (default: all cores) or, given a scheduler
address, to an existing Dask distributed cluster through ``Client.get_executor()``, which
is a ``concurrent.futures`` executor as well: one code path.

Results are cached on disk, one JSON file per point under ``<out>/points/``, named by a
SHA-256 of the task (without the .fmu's path, so that moving the file keeps the cache).
The FMU's fingerprint is its GUID and the SHA-256 of its binary: the GUID fingerprints the
model description only, the binary the physics. Only the submitting process writes the
cache (atomically: a temporary file renamed into place), as results arrive, so an
interrupted sweep resumes where it stopped. Remote workers need no shared disk: the .fmu
reaches them as bytes, scattered once and cached per worker by hash
(:mod:`steering_harness.worker`); they need this package installed, which is checked
once before anything is submitted (:func:`check_cluster`).

Settings: ``"study"`` runs the study's own manoeuvres (the functions' defaults). ``"sweep"``
is lighter, about 2.5 times cheaper: 2 ms communication steps (the FMU still integrates in
1 ms steps inside them), and on the circle 5 s settling with the speed raised at 0.3 m/s^2
instead of 10 s and 0.15 m/s^2. Measured against ``"study"`` at four designs
(:func:`compare_settings`, ``python -m steering_harness sweep-check``) every index of the
sweep's maps changes by less than 0.3 % (harness/README.md gives the table).
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import csv
import datetime
import importlib.util
import hashlib
import inspect
import json
import math
import os
import pathlib
import signal
import sys
import threading
import time as wallclock
from dataclasses import asdict, fields
from typing import Iterable, Mapping, Sequence

try:  # optional: only sweeps on a Dask cluster need it (pip install './harness[cluster]')
    import distributed
except ImportError:  # pragma: no cover - depends on the environment
    distributed = None

from .design_spaces import JOINTS, DesignSpace, Grid, SweepPoint, space_of
from .findings import write_findings
from .fmu import SteeringModel, default_fmu_path
from .manoeuvres import ConstantRadiusIndices, SteerReleaseIndices, SweptSineIndices
from .output import json_ready
from .units import DEG, round_degrees
from .vehicle import Vehicle
from .worker import MANOEUVRES, content_hash, fmu_fingerprint, run_point

CACHE_FORMAT = 2
"""Version of the task and cache-file layout; part of every key (2: indices in SI units)."""

INDEX_RECORDS = {"swept_sine": SweptSineIndices, "constant_radius": ConstantRadiusIndices,
                 "steer_release": SteerReleaseIndices}
"""The indices dataclass of each manoeuvre (units and meanings)."""

NOT_SETTINGS = ("vehicle", "steering_parameters", "progress")
"""Keywords of the manoeuvres that a task carries elsewhere or not at all."""

SETTINGS = {
    "study": {"swept_sine": {}, "constant_radius": {}, "steer_release": {}},
    "sweep": {"swept_sine": {"step_size": 2e-3},
              "constant_radius": {"step_size": 2e-3, "settle_time": 5.0, "speed_rate": 0.3},
              "steer_release": {"step_size": 2e-3}},
}
"""Named manoeuvre settings: keyword overrides of each manoeuvre's defaults (SI units)."""

DEFAULT_SETTINGS = "sweep"
"""The settings of ``python -m steering_harness sweep`` unless told otherwise."""

PERIODICITY_POINTS = tuple((p * DEG, i * DEG) for p, i in JOINTS.periodicity_points)
"""(phase, initial) designs, rad, whose 180 deg shifts are run to check the period."""
PERIODICITY_SHIFTS = JOINTS.periodicity_shifts
"""Shifts of the phase and initial angle, deg, applied to each periodicity design."""

PERIOD = 180.0
"""Period of the phase and initial angles, deg (the designs' keys)."""

GRID_STEP = JOINTS.default_step * DEG
"""Default step of the grid over the phase and initial angles, rad (18 x 18)."""

JOINT_SHORTHANDS = {"phase_angles": "cardan.phaseAngle", "initial_angles": "cardan.initialAngle"}
"""Keywords of :func:`run_sweep` that give the joints' grid values (rad) without ``grid``."""

CHECK_DESIGNS = tuple((p * DEG, i * DEG) for p, i in ((0.0, 60.0), (90.0, 0.0), (45.0, 135.0), (150.0, 100.0)))
"""(phase, initial) designs, rad, at which ``sweep-check`` compares the settings."""


class SweepError(RuntimeError):
    """Some points of a sweep failed; the others are cached and a rerun retries only the failed ones."""


# --- settings and tasks -------------------------------------------------------------------------

def manoeuvre_settings(settings: str | Mapping[str, Mapping] = DEFAULT_SETTINGS) -> dict[str, dict]:
    """Every keyword of each manoeuvre (its default, or the override in ``settings``), JSON-ready.

    ``settings`` is a name of :data:`SETTINGS` or a mapping manoeuvre -> keyword overrides.
    Spelling out the defaults puts them into the cache key: a changed default recomputes.
    """
    if isinstance(settings, str):
        if settings not in SETTINGS:
            raise ValueError(f"settings = {settings!r} is refused: known settings are {', '.join(SETTINGS)}")
        overrides = SETTINGS[settings]
    else:
        overrides = settings
    unknown = set(overrides) - set(MANOEUVRES)
    if unknown:
        raise ValueError(f"settings: {', '.join(sorted(unknown))} is not a manoeuvre (known: {', '.join(MANOEUVRES)})")
    out = {}
    for name, function in MANOEUVRES.items():
        keywords = {p.name: p.default for p in inspect.signature(function).parameters.values()
                    if p.kind is inspect.Parameter.KEYWORD_ONLY and p.name not in NOT_SETTINGS}
        given = dict(overrides.get(name, {}))
        bad = set(given) - set(keywords)
        if bad:
            raise ValueError(f"settings: {name} has no keyword {', '.join(sorted(bad))} (known: {', '.join(keywords)})")
        keywords.update(given)
        out[name] = {k: json_ready(v) for k, v in keywords.items()}
    return out


def make_task(*design: float, space: DesignSpace = JOINTS, fmu_path, fingerprint: Mapping[str, str],
              parameters: Mapping[str, float], vehicle: Vehicle, settings: Mapping[str, Mapping]) -> dict:
    """The task of one point: everything that decides its indices.

    ``design`` is its values in the space's key units (the joints: phase and initial angle in
    deg), written into the task by axis (``phase_angle_deg``, ...) rounded as keys; the FMU gets
    them in SI over ``parameters`` (every other FMU parameter of the point).
    """
    if len(design) != len(space.axes):
        raise ValueError(f"a design of the space {space.name} has {len(space.axes)} values, not {len(design)}")
    steering = dict(parameters)
    steering.update(space.steering_values(design))
    return {
        "format": CACHE_FORMAT,
        "fmu_path": str(pathlib.Path(fmu_path).resolve()),
        "fmu": dict(fingerprint),
        **{axis.column: value for axis, value in zip(space.axes, space.key(design))},
        "steering_parameters": {k: steering[k] for k in sorted(steering)},
        "vehicle": asdict(vehicle),
        "manoeuvres": {name: dict(settings[name]) for name in MANOEUVRES},
    }


def task_key(task: Mapping) -> str:
    """SHA-256 (hex) of the task without the .fmu's path."""
    content = {k: v for k, v in task.items() if k != "fmu_path"}
    return hashlib.sha256(json.dumps(content, sort_keys=True, allow_nan=False).encode()).hexdigest()


# --- the cache ------------------------------------------------------------------------------------

class PointCache:
    """One JSON file per finished point of a space's sweep under ``directory``, named by the task's key."""

    def __init__(self, directory, space: DesignSpace = JOINTS) -> None:
        self.directory = pathlib.Path(directory)
        self.space = space
        self.directory.mkdir(parents=True, exist_ok=True)

    def path(self, task: Mapping) -> pathlib.Path:
        """The file of ``task``: its design for a reader (``phase0_initial60_``), its key for the cache."""
        design = "_".join(f"{axis.tag}{task[axis.column]:g}" for axis in self.space.axes)
        return self.directory / f"{design}_{task_key(task)[:24]}.json"

    def load(self, task: Mapping) -> dict | None:
        """The stored result of ``task``, or None (missing, unreadable, or made for another task)."""
        path = self.path(task)
        try:
            stored = json.loads(path.read_text())
        except FileNotFoundError:
            return None
        except (OSError, ValueError):
            sys.stderr.write(f"sweep: {path} is unreadable, recomputing it\n")
            return None
        expected = {k: v for k, v in task.items() if k != "fmu_path"}
        if stored.get("key") != task_key(task) or stored.get("task") != expected:
            return None
        return stored["result"]

    def store(self, task: Mapping, result: Mapping) -> pathlib.Path:
        """Writes ``result`` of ``task`` atomically."""
        path = self.path(task)
        record = {"key": task_key(task), "task": {k: v for k, v in task.items() if k != "fmu_path"},
                  "result": dict(result), "stored": datetime.datetime.now().isoformat(timespec="seconds")}
        temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        temporary.write_text(json.dumps(record, indent=1, allow_nan=False) + "\n")
        os.replace(temporary, path)
        return path


# --- the points -----------------------------------------------------------------------------------

def grid_angles(step: float) -> list[float]:
    """0, step, 2 step, ... below 180 deg (the joints' grid of ``step`` deg)."""
    return JOINTS.periodic_values(JOINTS.axes[0], step)


# --- where it runs ---------------------------------------------------------------------------------

def available_cores() -> int:
    """Cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


INSTALL_HINT = "install the harness on the scheduler and every worker: pip install ./harness"
"""The fix for a cluster that cannot import steering_harness (harness/README.md, "Sweep on a cluster")."""

CLUSTER_TIMEOUT = "20s"
"""How long the client waits for the scheduler."""


def check_cluster(client, scheduler: str) -> int:
    """Raises one ValueError naming the fix if the scheduler or a worker cannot import the
    harness (dask would otherwise fail every point with its own deserialisation traceback);
    returns the number of worker threads."""
    missing = []
    if client.run_on_scheduler(importlib.util.find_spec, "steering_harness") is None:
        missing.append("the scheduler")
    workers = client.run(importlib.util.find_spec, "steering_harness")
    missing += [f"worker {address}" for address, spec in sorted(workers.items()) if spec is None]
    if not workers:
        raise ValueError(f"scheduler = {scheduler!r} has no workers: start some with `dask worker {scheduler}`")
    if missing:
        raise ValueError(f"scheduler = {scheduler!r}: steering_harness cannot be imported on {', '.join(missing)}; "
                         f"{INSTALL_HINT}")
    return sum(client.nthreads().values())


@contextlib.contextmanager
def open_executor(fmu_path, workers: int | None = None, scheduler: str | None = None):
    """``(submit, description)``: ``submit(task)`` runs :func:`~steering_harness.worker.run_point`
    on ``task`` and returns a ``concurrent.futures`` future.

    Without ``scheduler``: a local process pool of ``workers`` processes (default: all
    cores), which reads the .fmu at ``fmu_path``. With ``scheduler`` (an address such as
    ``tcp://host:8786``): an existing Dask distributed cluster, checked first
    (:func:`check_cluster`); the .fmu's bytes are scattered once to every worker, which
    caches them by hash, so the workers need no shared path.
    """
    if scheduler is None:
        count = available_cores() if workers is None else int(workers)
        if count < 1:
            raise ValueError(f"workers = {workers!r} is refused: at least 1")
        pool = concurrent.futures.ProcessPoolExecutor(max_workers=count, initializer=_ignore_interrupts)
        try:
            yield (lambda task: pool.submit(run_point, task)), {"kind": "local process pool", "workers": count}
        except BaseException:
            _abandon(pool)
            raise
        pool.shutdown(wait=True)
        return
    if distributed is None:
        raise ValueError(f"scheduler = {scheduler!r} needs the distributed package: pip install './harness[cluster]'")
    try:
        client = distributed.Client(scheduler, timeout=CLUSTER_TIMEOUT)
    except OSError as e:
        raise ValueError(f"scheduler = {scheduler!r}: cannot connect ({e})") from None
    try:
        threads = check_cluster(client, scheduler)
        content = pathlib.Path(fmu_path).read_bytes()
        digest = content_hash(content)
        scattered = client.scatter(content, broadcast=True, hash=False)
        executor = client.get_executor(pure=False)
        yield ((lambda task: executor.submit(run_point, task, digest, scattered)),
               {"kind": "dask distributed", "scheduler": str(scheduler), "workers": threads})
    finally:
        client.close()


def _ignore_interrupts() -> None:
    """Pool workers leave Ctrl-C to the submitting process (a worker interrupted inside the
    pool's queue would leave it locked and the pool hanging)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _abandon(pool: concurrent.futures.ProcessPoolExecutor) -> None:
    """Stops a pool at once after an interrupt or an error in the submitting process.

    Waiting for the workers to drain their queue is what hangs when a second Ctrl-C cuts
    the pool's own shutdown short (the queue's feeder thread dies before the workers get
    their stop signal). So: further Ctrl-C held off meanwhile, the queued points dropped and
    the workers terminated; their points in flight are lost, as the submitting process no
    longer collects them, and everything finished is in the cache already. (The pool keeps
    its processes in the private ``_processes``; there is no public handle.)
    """
    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main_thread else None
    try:
        processes = list((getattr(pool, "_processes", None) or {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            if process.is_alive():
                process.terminate()
        for process in processes:
            process.join(timeout=5.0)
    finally:
        if main_thread:
            signal.signal(signal.SIGINT, previous)


class SweepProgress:
    """Points done / total, rate and ETA on one line of stderr, rewritten at most every ``interval`` s."""

    def __init__(self, total: int, cached: int, *, enabled: bool = True, stream=None, interval: float = 1.0) -> None:
        self.total, self.cached, self.enabled = total, cached, enabled
        self.stream = stream or sys.stderr
        self.interval = interval
        self.computed = 0
        self.started = wallclock.perf_counter()
        self._last = -math.inf

    def line(self) -> str:
        elapsed = wallclock.perf_counter() - self.started
        done = self.cached + self.computed
        rate = self.computed / elapsed if elapsed > 0 else 0.0
        remaining = self.total - done
        eta = remaining / rate if rate > 0 else math.inf
        eta_text = "-" if not math.isfinite(eta) else f"{int(eta // 60)} min {eta % 60:02.0f} s"
        return (f"sweep: {done}/{self.total} points ({self.cached} from the cache), {rate:.2f} points/s, "
                f"ETA {eta_text}, {elapsed:.0f} s so far")

    def update(self, force: bool = False) -> None:
        now = wallclock.perf_counter()
        if self.enabled and (force or now - self._last >= self.interval):
            self._last = now
            self.stream.write("\r" + self.line() + "   ")
            self.stream.flush()

    def done(self) -> None:
        if self.enabled:
            self.update(force=True)
            self.stream.write("\n")
            self.stream.flush()


# --- the sweep ---------------------------------------------------------------------------------------

def index_table() -> dict[str, dict[str, str]]:
    """Unit and meaning of every index, by qualified name ``manoeuvre.index``."""
    table = {}
    for name, record in INDEX_RECORDS.items():
        for f in fields(record):
            if "unit" in f.metadata:
                table[f"{name}.{f.name}"] = {"unit": f.metadata["unit"], "description": f.metadata["description"]}
    return table


def _key_units(space: DesignSpace, values: Mapping[str, Sequence[float]] | None) -> dict[str, list[float]] | None:
    """Grid values in SI by axis (key, tag or parameter) -> key units by axis key; None stays None."""
    if values is None:
        return None
    out = {}
    for name, given in values.items():
        axis = space.axis(name)
        out[axis.key] = [axis.from_si(v) for v in given]
    return out


def _make_grid(space: DesignSpace, model: SteeringModel, *, grid, step, reference, periodicity_points,
               shorthands: Mapping[str, Sequence[float] | None]) -> Grid:
    """The sweep's :class:`Grid` from the SI arguments of :func:`run_sweep`, checked."""
    values = dict(grid or {})
    names = {}
    for keyword, given in shorthands.items():
        if given is None:
            continue
        if space is not JOINTS:
            raise ValueError(f"{keyword} is refused: it gives the joints' grid; the space {space.name} takes grid=")
        values[JOINT_SHORTHANDS[keyword]] = given
        names[space.axis(JOINT_SHORTHANDS[keyword]).key] = keyword
    periodic = [space.axes[k] for k in space.periodic_axes]
    step_key = None if step is None else (periodic[0].from_si(step) if periodic else step)
    reference_key = (space.reference_design(model) if reference is None
                     else space.key([a.from_si(v) for a, v in zip(space.axes, reference)]))
    points = None if periodicity_points is None else [[a.from_si(v) for a, v in zip(space.axes, p)]
                                                       for p in periodicity_points]
    return space.make_grid(_key_units(space, values) or None, step=step_key, reference=reference_key,
                           periodicity_points=points, names=names)


def _run_pending(fmu_path, space: DesignSpace, tasks: list[dict], points: list[SweepPoint], pending: list[int],
                 results: dict, cache: PointCache, meter: SweepProgress, workers, scheduler) -> tuple[dict, list[str]]:
    """Runs the pending tasks, storing each result in ``results`` and the cache as it arrives.

    Returns the executor's description and the failures (a point's failure loses no other).
    """
    failures: list[str] = []
    with open_executor(fmu_path, workers, scheduler) as (submit, executor_info):
        futures = {submit(tasks[k]): k for k in pending}
        meter.update(force=True)
        try:
            for future in concurrent.futures.as_completed(futures):
                k = futures[future]
                try:
                    result = future.result()
                except Exception as e:  # a point's failure must not lose the others
                    failures.append(f"{space.text(points[k].design)}: {type(e).__name__}: {e}")
                    continue
                cache.store(tasks[k], result)
                results[k] = result
                meter.computed += 1
                meter.update()
        except BaseException as e:
            for future in futures:
                future.cancel()
            if isinstance(e, KeyboardInterrupt):
                meter.done()
                sys.stderr.write(f"sweep: interrupted; {len(results)} of {len(tasks)} points are in the cache "
                                 f"{cache.directory}, the same command resumes from there\n")
            raise
    return executor_info, failures


def _point_rows(space: DesignSpace, points: list[SweepPoint], tasks: list[dict], results: dict,
                from_cache: set[int]) -> list[dict]:
    """One row per design: its values by axis key, roles, key, cost, worker and flat ``manoeuvre.index`` values."""
    rows = []
    for k, (point, task) in enumerate(zip(points, tasks)):
        result = results[k]
        flat = {f"{m}.{i}": (math.nan if v is None else v) for m, values in result["indices"].items() for i, v in values.items()}
        rows.append({**space.as_dict(point.design), "roles": list(point.roles),
                     "key": task_key(task), "cached": k in from_cache, "wall_time_s": sum(result["wall_time_s"].values()),
                     "manoeuvre_wall_time_s": result["wall_time_s"], "worker": result.get("worker", ""),
                     "indices": flat})
    return rows


def run_sweep(fmu_path=None, *, space: DesignSpace = JOINTS, out="study/sweep", step: float | None = None,
              grid: Mapping[str, Sequence[float]] | None = None, phase_angles: Sequence[float] | None = None,
              initial_angles: Sequence[float] | None = None, settings: str | Mapping[str, Mapping] = DEFAULT_SETTINGS,
              vehicle: Vehicle = Vehicle(), steering_parameters: Mapping[str, float] | None = None,
              workers: int | None = None, scheduler: str | None = None, reference: Sequence[float] | None = None,
              periodicity_points: Iterable[Sequence[float]] | None = None, cache_dir=None,
              progress: bool = True) -> dict:
    """Runs (or takes from the cache) every point of the sweep over ``space``; returns the results (module docstring).

    Values in SI (the joints' angles in rad): ``grid`` maps an axis (parameter, key or tag) to
    its values, the others take a periodic axis's ``step`` (default the space's: 10 deg for the
    joints) or the space's defaults; ``phase_angles`` / ``initial_angles`` are the joints'
    shorthand for their two axes. ``reference`` (default the space's: the joints' original
    design, else the preset's values) and ``periodicity_points`` (default the space's) are
    designs in axis order. The designs are keyed and reported in the space's key units
    rounded to 1e-9 (the cache files, ``results.json``, the findings). Every point gets the
    FMU's start values, the space's preset and fixed parameters, ``steering_parameters``
    (none of the swept or fixed ones), then its design; :meth:`DesignSpace.check
    <steering_harness.design_spaces.DesignSpace.check>` refuses an FMU without the space's
    variables first.
    ``workers`` sizes the local pool (default all cores); ``scheduler`` sends the points to a
    Dask cluster instead. The cache is ``cache_dir`` (default ``<out>/points``). The result is
    a dict: ``description`` (what was swept), ``points`` (one row per design with its
    indices, flat ``manoeuvre.index`` names), ``indices`` (units and meanings) and ``run``
    (counts, wall time, executor). Raises :class:`SweepError` if points failed, after every
    other point is cached.
    """
    fmu_path = default_fmu_path() if fmu_path is None else pathlib.Path(fmu_path)
    model = SteeringModel(fmu_path)
    parameters = space.base_parameters(model, steering_parameters)
    chosen = manoeuvre_settings(settings)
    swept = _make_grid(space, model, grid=grid, step=step, reference=reference, periodicity_points=periodicity_points,
                       shorthands={"phase_angles": phase_angles, "initial_angles": initial_angles})
    points = space.points(swept)
    fingerprint = fmu_fingerprint(fmu_path)
    cache = PointCache(pathlib.Path(out) / "points" if cache_dir is None else cache_dir, space)
    tasks = [make_task(*p.design, space=space, fmu_path=fmu_path, fingerprint=fingerprint, parameters=parameters,
                       vehicle=vehicle, settings=chosen) for p in points]

    started = wallclock.perf_counter()
    results = {k: stored for k, stored in ((k, cache.load(task)) for k, task in enumerate(tasks)) if stored is not None}
    from_cache = set(results)
    pending = [k for k in range(len(tasks)) if k not in results]
    meter = SweepProgress(len(tasks), len(from_cache), enabled=progress)
    executor_info, failures = {"kind": "none (all points from the cache)", "workers": 0}, []
    if pending:
        executor_info, failures = _run_pending(fmu_path, space, tasks, points, pending, results, cache, meter, workers,
                                               scheduler)
    meter.done()
    wall = wallclock.perf_counter() - started
    if failures:
        raise SweepError(f"{len(failures)} of {len(tasks)} points failed (the other points are cached in "
                         f"{cache.directory}; running the sweep again retries only these):\n  " + "\n  ".join(failures))

    rows = _point_rows(space, points, tasks, results, from_cache)
    computed = [r for r in rows if not r["cached"]]
    point_cost = (sum(r["wall_time_s"] for r in computed) / len(computed)) if computed else math.nan
    return {
        "description": {
            "fmu": str(fmu_path), "fingerprint": fingerprint, **space.describe_grid(swept),
            "settings_name": settings if isinstance(settings, str) else "custom",
            "settings": chosen, "steering_parameters": parameters, "vehicle": asdict(vehicle),
        },
        "indices": index_table(),
        "points": rows,
        "run": {
            "generated": datetime.datetime.now().isoformat(timespec="seconds"),
            "points": len(rows), "computed": len(computed), "cached": len(rows) - len(computed),
            "wall_time_s": wall, "executor": executor_info,
            "mean_point_wall_time_s": point_cost,
            "manoeuvres_per_second_per_worker": (len(MANOEUVRES) / point_cost) if computed else math.nan,
            "points_per_second": (len(computed) / wall) if computed and wall > 0 else math.nan,
            "cache": str(cache.directory),
        },
    }


# --- results on disk -----------------------------------------------------------------------------------

def write_results(results: Mapping, out, space: DesignSpace | None = None) -> None:
    """``results.json`` (everything, for ``recommend``) and ``results.csv`` (one row per design:
    its values by axis, e.g. ``phase_angle_deg``, its roles and every index); ``space``
    defaults to the one the results name."""
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    space = space_of(results) if space is None else space
    (out / "results.json").write_text(json.dumps(json_ready(dict(results)), indent=1, allow_nan=False) + "\n")
    names = list(results["indices"])
    with open(out / "results.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow([axis.column for axis in space.axes] + ["roles"] + names)
        for row in results["points"]:
            writer.writerow([f"{row[axis.key]:g}" for axis in space.axes] + [" ".join(row["roles"])]
                            + [f"{row['indices'].get(n, math.nan):.10g}" for n in names])


def load_results(directory) -> dict:
    """The ``results.json`` of a finished sweep in ``directory`` (null values back to NaN)."""
    path = pathlib.Path(directory) / "results.json"
    if not path.exists():
        raise FileNotFoundError(f"{path}: no finished sweep there (run `python -m steering_harness sweep --out "
                                f"{directory}`; an interrupted one resumes from its cache)")
    results = json.loads(path.read_text())
    for row in results["points"]:
        row["indices"] = {k: (math.nan if v is None else v) for k, v in row["indices"].items()}
    return results


def sweep(fmu_path=None, *, out="study/sweep", objectives=None, **keywords) -> dict:
    """:func:`run_sweep`, then ``results.json``/``.csv``, the findings and the figures in ``out``.

    ``objectives`` (see :mod:`steering_harness.pareto`) weigh the indices for the
    recommendation; the other keywords go to :func:`run_sweep`. Returns the findings.
    """
    results = run_sweep(fmu_path, out=out, **keywords)
    space = keywords.get("space", JOINTS)
    write_results(results, out, space)
    return write_findings(results, out, objectives=objectives, progress=keywords.get("progress", True), space=space)


# --- lighter settings, checked -----------------------------------------------------------------------

def compare_settings(fmu_path=None, *, designs: Sequence[tuple[float, float]] = CHECK_DESIGNS,
                     reference: str = "study", candidate: str = DEFAULT_SETTINGS, workers: int | None = None,
                     progress: bool = True) -> dict:
    """Runs ``designs`` ((phase, initial) in rad) with both settings; relative change of each index and cost
    (the designs reported in deg).

    Returns ``{"designs": [...], "max_relative_change": {index: value}, "point_wall_time_s":
    {reference: s, candidate: s}}``; indices whose reference value is zero are compared
    absolutely.
    """
    fmu_path = default_fmu_path() if fmu_path is None else pathlib.Path(fmu_path)
    model = SteeringModel(fmu_path)
    fingerprint = fmu_fingerprint(fmu_path)
    table = {}
    designs = [(round_degrees(p / DEG), round_degrees(i / DEG)) for p, i in designs]
    for name in (reference, candidate):
        chosen = manoeuvre_settings(name)
        tasks = [make_task(p, i, space=JOINTS, fmu_path=fmu_path, fingerprint=fingerprint,
                           parameters=model.parameters, vehicle=Vehicle(), settings=chosen) for p, i in designs]
        with open_executor(fmu_path, workers) as (submit, _):
            table[name] = [future.result() for future in [submit(task) for task in tasks]]
        if progress:
            sys.stderr.write(f"sweep-check: {name} done\n")
    changes: dict[str, float] = {}
    rows = []
    for design, ref, cand in zip(designs, table[reference], table[candidate]):
        row = {"phase_angle": design[0], "initial_angle": design[1], "relative_change": {}}
        for m, values in ref["indices"].items():
            for i, v in values.items():
                w = cand["indices"][m][i]
                if v is None or w is None:
                    continue
                change = (w - v) / abs(v) if v != 0.0 else w - v
                row["relative_change"][f"{m}.{i}"] = change
                changes[f"{m}.{i}"] = max(changes.get(f"{m}.{i}", 0.0), abs(change))
        rows.append(row)
    cost = {name: sum(sum(r["wall_time_s"].values()) for r in table[name]) / len(designs) for name in table}
    return {"reference": reference, "candidate": candidate, "designs": rows, "max_relative_change": changes,
            "point_wall_time_s": cost}
