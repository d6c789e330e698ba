"""Sweeps: the same indices on the local pool and on a Dask cluster, a resumed sweep recomputes
nothing, every index repeats every 180 deg, and the findings and the recommend command work.

The points run with short, light manoeuvres (TINY, 2 ms steps, about 0.3 s a point): what is
tested here is the sweep's machinery and the period, which hold for any manoeuvre settings.
"""

import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest
from conftest import TINY

from steering_harness import sweeps
from steering_harness.cli import main
from steering_harness.design_spaces import JOINTS, space_of
from steering_harness.findings import STUDY_INDICES, SweepTable, periodicity
from steering_harness.sweeps import PointCache, make_task, manoeuvre_settings, run_sweep, task_key

GRID = {"phase_angles": [0.0, math.radians(90.0)], "initial_angles": [0.0, math.radians(60.0)]}
PERIODICITY = [(0.0, math.radians(60.0)), (math.radians(110.0), math.radians(20.0))]
"""Designs in rad as the functions take them; the results key them in deg."""


@pytest.fixture(scope="module")
def tiny_sweep(fmu_path, tmp_path_factory):
    """2 x 2 grid with the original design, two designs and their 180 deg shifts: 11 points, findings written."""
    out = tmp_path_factory.mktemp("sweep")
    findings = sweeps.sweep(fmu_path, out=out, settings=TINY, periodicity_points=PERIODICITY, workers=2,
                            progress=False, **GRID)
    return out, sweeps.load_results(out), findings


def _indices_by_design(results):
    return {(r["phase_angle"], r["initial_angle"]): r["indices"] for r in results["points"]}


def _same(a: dict, b: dict) -> bool:
    """Equal indices, NaN equal to NaN."""
    return a.keys() == b.keys() and all(a[k] == b[k] or (math.isnan(a[k]) and math.isnan(b[k])) for k in a)


def test_the_sweep_runs_the_grid_the_original_design_and_the_shifts(tiny_sweep):
    out, results, _ = tiny_sweep
    designs = {(r["phase_angle"], r["initial_angle"]): r["roles"] for r in results["points"]}
    assert len(designs) == 11
    assert "original" in designs[(0.0, 60.0)] and "grid" in designs[(0.0, 60.0)]
    assert "shifted" in designs[(180.0, 240.0)] and "periodicity" in designs[(110.0, 20.0)]
    assert results["run"]["computed"] == 11 and results["run"]["cached"] == 0
    assert results["run"]["executor"] == {"kind": "local process pool", "workers": 2}
    assert len(list((out / "points").glob("*.json"))) == 11
    for name in ("results.json", "results.csv", "findings.json", "findings.md", "pareto.png", "lines_fixed_phase.png",
                 "lines_fixed_initial.png", "map_yaw_rate_gain.png", "map_yaw_rate_magnitude_ratio.png"):
        assert (out / name).stat().st_size > 0, name
    for row in results["points"]:
        for index in STUDY_INDICES:
            assert math.isfinite(row["indices"][index]), (index, row["phase_angle"], row["initial_angle"])


def test_the_joints_results_keep_their_layout_and_name_no_space(tiny_sweep):
    """A results.json without a space is the joints' (every sweep before design spaces wrote one)."""
    _, results, _ = tiny_sweep
    d = results["description"]
    assert "space" not in d and space_of(results) is JOINTS
    assert list(d)[2:8] == ["phase_angles_deg", "initial_angles_deg", "step_deg", "original_design_deg",
                            "periodicity_points_deg", "periodicity_shifts_deg"]
    assert list(results["points"][0])[:3] == ["phase_angle", "initial_angle", "roles"]


def test_every_index_repeats_every_180_deg(tiny_sweep):
    """The joints' kinematics is exactly periodic; what differs is the round-off of sin and cos of
    angles 180 deg apart (1e-16), which the stable manoeuvres carry through as such: 1e-9 relative
    leaves six orders of magnitude for the near-zero indices (final yaw rate after release)."""
    _, results, findings = tiny_sweep
    check = periodicity(SweepTable(results))
    assert len(check["pairs"]) == 6
    assert set(check["by_index"]) == set(results["indices"])
    for index, entry in check["by_index"].items():
        assert entry["max_relative"] <= 1e-9, (index, entry)
    assert findings["periodicity"]["max_relative"] <= 1e-9


def test_local_pool_and_dask_cluster_give_the_same_indices(fmu_path, tiny_sweep, tmp_path):
    from distributed import LocalCluster

    _, local, _ = tiny_sweep
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None) as cluster:
        remote = run_sweep(fmu_path, out=tmp_path, settings=TINY, periodicity_points=(), progress=False,
                           scheduler=cluster.scheduler_address, **GRID)
    assert remote["run"]["executor"]["kind"] == "dask distributed" and remote["run"]["computed"] == 4
    on_pool, on_dask = _indices_by_design(local), _indices_by_design(remote)
    keys = {(r["phase_angle"], r["initial_angle"]): r["key"] for r in local["points"]}
    for row in remote["points"]:
        design = (row["phase_angle"], row["initial_angle"])
        assert row["key"] == keys[design]  # the same task
        assert _same(on_dask[design], on_pool[design]), design  # bit for bit


def test_a_resumed_sweep_recomputes_nothing(fmu_path, tiny_sweep, monkeypatch):
    out, first, _ = tiny_sweep
    stamps = {p: p.stat().st_mtime_ns for p in (out / "points").glob("*.json")}

    def no_executor(*args, **kwargs):
        raise AssertionError("a finished sweep opened an executor")

    monkeypatch.setattr(sweeps, "open_executor", no_executor)
    again = run_sweep(fmu_path, out=out, settings=TINY, periodicity_points=PERIODICITY, workers=2, progress=False, **GRID)
    assert again["run"]["computed"] == 0 and again["run"]["cached"] == 11
    for design, values in _indices_by_design(again).items():
        assert _same(values, _indices_by_design(first)[design]), design
    assert {p: p.stat().st_mtime_ns for p in (out / "points").glob("*.json")} == stamps  # nothing rewritten


def test_an_interrupted_sweep_computes_only_what_is_missing(fmu_path, tiny_sweep, tmp_path):
    out, first, _ = tiny_sweep
    shutil.copytree(out / "points", tmp_path / "points")
    lost = sorted((tmp_path / "points").glob("phase90_*.json"))
    assert len(lost) == 2
    for path in lost:
        path.unlink()
    (tmp_path / "points" / sorted(os.listdir(tmp_path / "points"))[0]).write_text("{ half a file")  # corrupted
    kept = {p.name: p.stat().st_mtime_ns for p in (tmp_path / "points").glob("*.json")}
    resumed = run_sweep(fmu_path, out=tmp_path, settings=TINY, periodicity_points=PERIODICITY, workers=2,
                        progress=False, **GRID)
    assert resumed["run"]["computed"] == 3 and resumed["run"]["cached"] == 8
    rewritten = {name for name, stamp in kept.items() if (tmp_path / "points" / name).stat().st_mtime_ns != stamp}
    assert len(rewritten) == 1  # only the corrupted one
    for design, values in _indices_by_design(resumed).items():
        assert _same(values, _indices_by_design(first)[design]), design


INTERRUPTED = """
import signal, sys
signal.signal(signal.SIGINT, signal.default_int_handler)
from steering_harness.sweeps import run_sweep
settings, out, fmu = {settings!r}, {out!r}, {fmu!r}
try:
    run_sweep(fmu, out=out, settings=settings, periodicity_points={periodicity!r}, workers=2, progress=False, **{grid!r})
except KeyboardInterrupt:
    sys.exit(130)
"""


def test_ctrl_c_stops_the_sweep_cleanly_and_it_resumes(fmu_path, tmp_path):
    """Ctrl-C reaches the submitting process and its workers alike (a terminal signals the whole
    process group), twice here: the sweep stops within seconds, keeps what is finished, resumes."""
    script = INTERRUPTED.format(settings=TINY, out=str(tmp_path), fmu=str(fmu_path), periodicity=PERIODICITY, grid=GRID)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
    child = subprocess.Popen([sys.executable, "-c", script], env=env, start_new_session=True,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    points = tmp_path / "points"
    deadline = time.monotonic() + 60.0
    while time.monotonic() < deadline and len(list(points.glob("*.json"))) < 2 and child.poll() is None:
        time.sleep(0.05)
    assert child.poll() is None, child.stderr.read().decode()
    os.killpg(child.pid, signal.SIGINT)
    time.sleep(0.05)
    os.killpg(child.pid, signal.SIGINT)
    try:
        code = child.wait(timeout=20.0)
    except subprocess.TimeoutExpired:
        os.killpg(child.pid, signal.SIGKILL)
        raise AssertionError("the interrupted sweep hangs")
    stderr = child.stderr.read().decode()
    assert code in (130, -signal.SIGINT), stderr  # exit 130, or the second Ctrl-C ends the interpreter's exit
    assert "interrupted" in stderr
    finished = len(list(points.glob("*.json")))
    assert 2 <= finished < 11
    resumed = run_sweep(fmu_path, out=tmp_path, settings=TINY, periodicity_points=PERIODICITY, workers=2,
                        progress=False, **GRID)
    assert resumed["run"]["cached"] == finished and resumed["run"]["computed"] == 11 - finished


def test_the_cache_key_covers_parameters_settings_and_the_fmu(fmu_path, tmp_path):
    fingerprint = sweeps.fmu_fingerprint(fmu_path)
    assert len(fingerprint["binary_sha256"]) == 64 and fingerprint["guid"].startswith("{")
    base = dict(fmu_path=fmu_path, fingerprint=fingerprint, parameters={"gear.stiffness": 115.0},
                vehicle=sweeps.Vehicle(), settings=manoeuvre_settings("sweep"))
    key = task_key(make_task(10.0, 20.0, **base))
    assert key == task_key(make_task(10.0, 20.0, **base))
    assert key == task_key(make_task(10.0, 20.0, **{**base, "fmu_path": tmp_path / "moved.fmu"}))  # the path is not in it
    others = [make_task(10.0, 20.0 + 1e-6, **base),
              make_task(10.0, 20.0, **{**base, "parameters": {"gear.stiffness": 116.0}}),
              make_task(10.0, 20.0, **{**base, "settings": manoeuvre_settings("study")}),
              make_task(10.0, 20.0, **{**base, "vehicle": sweeps.Vehicle(mass=2000.0)}),
              make_task(10.0, 20.0, **{**base, "fingerprint": {**fingerprint, "binary_sha256": "0" * 64}})]
    assert len({key} | {task_key(t) for t in others}) == 6
    # the defaults are spelled out, so a changed default would change the key
    assert manoeuvre_settings("study")["swept_sine"]["sweep_duration"] == 60.0
    assert manoeuvre_settings("sweep")["constant_radius"]["speed_rate"] == 0.3
    cache = PointCache(tmp_path / "cache")
    task = make_task(10.0, 20.0, **base)
    assert cache.load(task) is None
    cache.store(task, {"indices": {}, "wall_time_s": {}})
    assert cache.load(task) == {"indices": {}, "wall_time_s": {}}
    assert cache.load(others[1]) is None


def test_run_point_refuses_a_different_fmu(fmu_path, tmp_path):
    task = make_task(0.0, 60.0, fmu_path=fmu_path, fingerprint={"guid": "{x}", "binary_sha256": "0" * 64},
                     parameters={}, vehicle=sweeps.Vehicle(), settings=manoeuvre_settings(TINY))
    with pytest.raises(ValueError, match="not the FMU of the task"):
        sweeps.run_point(task)


def test_bad_sweep_arguments_are_named(fmu_path, tmp_path):
    with pytest.raises(ValueError, match="step"):
        run_sweep(fmu_path, out=tmp_path, step=0.0)
    with pytest.raises(ValueError, match="settings"):
        run_sweep(fmu_path, out=tmp_path, settings="fastest")
    with pytest.raises(ValueError, match="cardan.phaseAngle"):
        run_sweep(fmu_path, out=tmp_path, steering_parameters={"cardan.phaseAngle": 0.1})
    with pytest.raises(ValueError, match="initial_angles"):
        run_sweep(fmu_path, out=tmp_path, initial_angles=[math.radians(200.0)])
    with pytest.raises(ValueError, match="swept_sine has no keyword"):
        manoeuvre_settings({"swept_sine": {"sweep_time": 3.0}})


def test_findings_report_correlation_best_worst_pareto_and_recommendation(tiny_sweep):
    out, results, findings = tiny_sweep
    stored = json.loads((out / "findings.json").read_text())
    assert stored["recommendation"]["recommended"] == findings["recommendation"]["recommended"]
    r = findings["correlation"]["yaw_rate_gain_vs_magnitude_ratio"]
    assert -1.0 <= r <= 1.0
    best = findings["best_and_worst"]["swept_sine.yaw_rate_gain"]
    gains = [row["indices"]["swept_sine.yaw_rate_gain"] for row in results["points"]]
    assert best["best"]["value"] == pytest.approx(max(gains), rel=1e-12)
    assert best["worst"]["value"] == pytest.approx(min(gains), rel=1e-12)
    rec = findings["recommendation"]
    assert 1 <= rec["pareto_count"] <= rec["designs_considered"] == 5
    design = (rec["recommended"]["phase_angle"], rec["recommended"]["initial_angle"])
    assert design in {(p["phase_angle"], p["initial_angle"]) for p in rec["pareto_designs"]}
    text = (out / "findings.md").read_text()
    assert "repeats every 180 deg" in text and "Recommended design" in text and "![" in text


def test_recommend_reads_a_finished_sweep(tiny_sweep, capsys):
    out, _, findings = tiny_sweep
    assert main(["recommend", "--sweep", str(out), "--json"]) == 0
    default = json.loads(capsys.readouterr().out)
    assert default["recommended"] == findings["recommendation"]["recommended"]
    # all the weight on the yaw-rate gain: the recommendation is the design with the highest gain
    assert main(["recommend", "--sweep", str(out), "--json", "--weight", "yaw_rate_gain=1",
                 "--weight", "lateral_acceleration_delay=0", "--weight", "steering_wheel_angle_gradient=0",
                 "--weight", "yaw_rate_magnitude_ratio=0"]) == 0
    only_gain = json.loads(capsys.readouterr().out)
    best = findings["best_and_worst"]["swept_sine.yaw_rate_gain"]["best"]
    assert (only_gain["recommended"]["phase_angle"], only_gain["recommended"]["initial_angle"]) == \
        (best["phase_angle"], best["initial_angle"])
    assert only_gain["improvement_percent"]["swept_sine.yaw_rate_gain"] >= 0.0
    assert main(["recommend", "--sweep", str(out), "--direction", "steering_wheel_angle_gradient=target:0.0785"]) == 0
    assert "recommended: phase angle" in capsys.readouterr().out
    assert main(["recommend", "--sweep", str(out), "--weight", "no_such_index=1"]) == 2
    assert "no_such_index" in capsys.readouterr().err
    assert main(["recommend", "--sweep", str(out / "nothing")]) == 2
    assert "no finished sweep" in capsys.readouterr().err
