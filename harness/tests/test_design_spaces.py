"""Design spaces: the joints keep their keys, a second space (the variable-ratio rack on the
column-eps preset) runs through the same machinery on the local pool and on a Dask cluster with
its constraint, preset baseline and fixed parameter, and a space whose variables the FMU lacks is
refused, naming them (test_law_sweep.py runs the steer-by-wire law's space).

The points run with TINY settings (2 ms steps, short manoeuvres): what is tested is the
machinery over a space; the one physical check is that the swept parameters reach the FMU.
"""

import json
import math
from dataclasses import asdict

import numpy as np
import pytest
from conftest import TINY

from steering_harness import sweeps
from steering_harness.cli import main
from steering_harness.design_spaces import (JOINTS, RACK_RATIO, SBW_SPEED_LAW, SPACES, Axis, DesignSpace, LessThan,
                                            space_named, space_of)
from steering_harness.findings import SweepTable, recommendation, write_findings
from steering_harness.fmu import SteeringModel
from steering_harness.pareto import objectives
from steering_harness.sweeps import PointCache, make_task, manoeuvre_settings, run_sweep, task_key
from steering_harness.units import DEG
from steering_harness.vehicle import Vehicle

MM = 1e-3
RACK_GRID = {"gear.variableRatioStart": [1.0 * MM, 3.0 * MM], "gear.variableRatioEnd": [2.0 * MM, 6.0 * MM]}
"""2 x 2 in SI; (3, 2) mm breaks start < end, so 3 grid designs run."""
BASELINE = (20.0, 50.0)
"""The column-eps preset names no blend, so the baseline is the FMU's start values, in mm."""
ANGLE_AT_LOW = "constant_radius.steering_wheel_angle_at_low"


@pytest.fixture(scope="module")
def rack_sweep(fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("rack")
    findings = sweeps.sweep(fmu_path, space=RACK_RATIO, out=out, grid=RACK_GRID, settings=TINY, workers=2,
                            progress=False)
    return out, sweeps.load_results(out), findings


def _rows(results, space):
    return {space.from_dict(r): r for r in results["points"]}


def test_the_joint_space_keeps_the_tasks_and_cache_names_of_before(tmp_path):
    """The task main's make_task wrote, field for field, and the same file name: old caches keep working."""
    fingerprint = {"guid": "{x}", "binary_sha256": "0" * 64}
    settings = manoeuvre_settings("sweep")
    task = make_task(10.0, 20.0 + 1e-12, fmu_path="/some/SteeringSystem.fmu", fingerprint=fingerprint,
                     parameters={"gear.stiffness": 115.0}, vehicle=Vehicle(), settings=settings)
    steering = {"gear.stiffness": 115.0, "cardan.phaseAngle": math.radians(10.0),
                "cardan.initialAngle": math.radians(20.0 + 1e-12)}
    before = {"format": sweeps.CACHE_FORMAT, "fmu_path": "/some/SteeringSystem.fmu", "fmu": fingerprint,
              "phase_angle_deg": 10.0, "initial_angle_deg": 20.0,
              "steering_parameters": {k: steering[k] for k in sorted(steering)}, "vehicle": asdict(Vehicle()),
              "manoeuvres": settings}
    assert json.dumps(task) == json.dumps(before)  # the same fields in the same order
    assert PointCache(tmp_path).path(task).name == f"phase10_initial20_{task_key(task)[:24]}.json"
    assert JOINTS.key((0.1 + 0.2, -0.0)) == (0.3, 0.0)
    assert JOINTS.describe_grid(JOINTS.make_grid(step=45.0, reference=(0.0, 60.0)))["phase_angles_deg"] == \
        [0.0, 45.0, 90.0, 135.0]


def test_a_second_space_runs_its_grid_constraint_baseline_and_lines(rack_sweep, fmu_path):
    out, results, findings = rack_sweep
    d = results["description"]
    assert d["space"] == "rack-ratio" and space_of(results) is RACK_RATIO
    assert d["constraints"] == ["gear.variableRatioStart < gear.variableRatioEnd"] and d["grid_designs"] == 3
    assert d["baseline_design"] == {"ratio_start": 20.0, "ratio_end": 50.0}
    roles = {RACK_RATIO.from_dict(r): r["roles"] for r in results["points"]}
    # the grid less (3, 2), the baseline, and the lines through it that meet the constraint
    assert roles == {(1.0, 2.0): ["grid"], (1.0, 6.0): ["grid"], (3.0, 6.0): ["grid"], BASELINE: ["baseline"],
                     (1.0, 50.0): ["line"], (3.0, 50.0): ["line"]}
    assert results["run"]["computed"] == 6 and results["run"]["executor"] == {"kind": "local process pool", "workers": 2}
    names = sorted(p.name.rsplit("_", 1)[0] for p in (out / "points").glob("*.json"))
    assert names == ["start1_end2", "start1_end50", "start1_end6", "start20_end50", "start3_end50", "start3_end6"]
    # every point: the preset, the fixed parameter, then its design (mm -> m)
    for path in (out / "points").glob("*.json"):
        task = json.loads(path.read_text())["task"]
        p = task["steering_parameters"]
        assert p["assist.type"] == 1 and p["assist.boostTable"] == "boost/column-eps.csv"
        assert p["gear.pinionRadiusEnd"] == 0.0105
        assert p["gear.variableRatioStart"] == task["ratio_start_mm"] * MM
        assert p["gear.variableRatioEnd"] == task["ratio_end_mm"] * MM
    with open(out / "results.csv") as f:
        assert f.readline().startswith("ratio_start_mm,ratio_end_mm,roles,")
    # the swept blend reaches the FMU: a ratio 20 % more direct from 1 mm of rack travel on holds the
    # 100 m circle with less steering-wheel angle than the baseline, whose blend starts beyond the manoeuvres
    rows = _rows(results, RACK_RATIO)
    assert rows[(1.0, 2.0)]["indices"][ANGLE_AT_LOW] < 0.95 * rows[BASELINE]["indices"][ANGLE_AT_LOW]
    for row in rows.values():
        assert all(math.isfinite(v) for v in row["indices"].values() if v is not None)


def test_a_second_run_takes_every_point_from_the_cache(rack_sweep, fmu_path, monkeypatch):
    out, first, _ = rack_sweep
    stamps = {p: p.stat().st_mtime_ns for p in (out / "points").glob("*.json")}

    def no_executor(*args, **kwargs):
        raise AssertionError("a finished sweep opened an executor")

    monkeypatch.setattr(sweeps, "open_executor", no_executor)
    again = run_sweep(fmu_path, space=RACK_RATIO, out=out, grid=RACK_GRID, settings=TINY, workers=2, progress=False)
    assert again["run"]["computed"] == 0 and again["run"]["cached"] == 6
    assert [r["key"] for r in again["points"]] == [r["key"] for r in first["points"]]
    assert [r["indices"] for r in again["points"]] == [r["indices"] for r in first["points"]]
    assert {p: p.stat().st_mtime_ns for p in (out / "points").glob("*.json")} == stamps


def test_the_findings_and_recommend_work_over_the_second_space(rack_sweep, capsys):
    out, results, findings = rack_sweep
    assert "periodicity" not in findings and "swing" not in findings  # no period, not the joints
    assert set(findings["main_effects"]["swept_sine.yaw_rate_gain"]) >= {"ratio_start_range_percent",
                                                                         "ratio_end_range_percent"}
    rec = findings["recommendation"]
    assert rec["designs_considered"] == 6 and set(rec["recommended"]) >= {"ratio_start", "ratio_end", "score"}
    assert rec["original"]["ratio_start"] == 20.0  # the baseline is what the improvements are against
    for name in ("findings.md", "findings.json", "pareto.png", "lines_fixed_start.png", "lines_fixed_end.png",
                 "map_yaw_rate_gain.png"):
        assert (out / name).stat().st_size > 0, name
    text = (out / "findings.md").read_text()
    assert "`gear.variableRatioStart < gear.variableRatioEnd`" in text and "baseline design (20, 50) mm" in text
    assert "repeats every 180 deg" not in text
    assert main(["recommend", "--sweep", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["recommended"] == rec["recommended"]
    assert main(["recommend", "--sweep", str(out)]) == 0
    assert "recommended: ratio change start" in capsys.readouterr().out
    table = SweepTable(results)
    assert table.grid(ANGLE_AT_LOW).shape == (2, 2) and math.isnan(table.grid(ANGLE_AT_LOW)[1, 0])  # (3, 2) left out


def test_the_second_space_on_a_dask_cluster_gives_the_pool_s_indices(rack_sweep, fmu_path, tmp_path):
    from distributed import LocalCluster

    _, local, _ = rack_sweep
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None) as cluster:
        remote = run_sweep(fmu_path, space=RACK_RATIO, out=tmp_path, settings=TINY, progress=False,
                           grid={"start": [1.0 * MM], "end": [2.0 * MM, 6.0 * MM]}, scheduler=cluster.scheduler_address)
    assert remote["run"]["executor"]["kind"] == "dask distributed" and remote["run"]["computed"] == 4
    on_pool = _rows(local, RACK_RATIO)
    for row in remote["points"]:
        design = RACK_RATIO.from_dict(row)
        assert row["key"] == on_pool[design]["key"]
        assert row["indices"] == on_pool[design]["indices"], design  # bit for bit


def test_the_command_line_runs_another_space(fmu_path, tmp_path, capsys, monkeypatch):
    """--space and --values reach run_sweep in SI (the rack's mm as m); the joints' options are refused there."""
    seen = {}

    def fake_sweep(fmu, **keywords):
        seen.update(keywords)
        return {"recommendation": {"recommended": {"ratio_start": 1.0, "ratio_end": 2.0}}}

    monkeypatch.setattr("steering_harness.cli.sweep", fake_sweep)
    assert main(["sweep", "--fmu", fmu_path, "--space", "rack-ratio", "--out", str(tmp_path),
                 "--values", "gear.variableRatioStart=1,3", "--values", "end=2,6", "--quiet"]) == 0
    assert seen["space"] is RACK_RATIO and seen["step"] is None
    assert seen["grid"] == {"gear.variableRatioStart": [1.0 * MM, 3.0 * MM], "gear.variableRatioEnd": [2.0 * MM, 6.0 * MM]}
    assert "recommended design ratio change start 1 mm, ratio change end 2 mm" in capsys.readouterr().out
    assert main(["sweep", "--fmu", fmu_path, "--space", "rack-ratio", "--step", "10"]) == 2
    assert "--step is refused with --space rack-ratio" in capsys.readouterr().err
    assert main(["sweep", "--fmu", fmu_path, "--space", "rack-ratio", "--values", "gear.stiffness=1,2"]) == 2
    assert "not an axis of the space rack-ratio" in capsys.readouterr().err


def test_a_space_refuses_what_breaks_it(fmu_path, tmp_path):
    with pytest.raises(ValueError, match="baseline design .* breaks gear.variableRatioStart < gear.variableRatioEnd"):
        run_sweep(fmu_path, space=RACK_RATIO, out=tmp_path, grid=RACK_GRID, reference=(6.0 * MM, 2.0 * MM))
    with pytest.raises(ValueError, match="gear.pinionRadiusEnd is fixed"):
        run_sweep(fmu_path, space=RACK_RATIO, out=tmp_path, steering_parameters={"gear.pinionRadiusEnd": 0.01})
    with pytest.raises(ValueError, match="gear.variableRatioEnd is what the sweep varies"):
        run_sweep(fmu_path, space=RACK_RATIO, out=tmp_path, steering_parameters={"gear.variableRatioEnd": 0.01})
    with pytest.raises(ValueError, match="step is refused"):
        run_sweep(fmu_path, space=RACK_RATIO, out=tmp_path, step=10 * DEG)
    with pytest.raises(ValueError, match="phase_angles is refused"):
        run_sweep(fmu_path, space=RACK_RATIO, out=tmp_path, phase_angles=[0.0])
    with pytest.raises(ValueError, match=r"gear.variableRatioStart must be >= 0"):
        run_sweep(fmu_path, space=RACK_RATIO, out=tmp_path, grid={"start": [-1.0 * MM]})
    assert not (tmp_path / "points").exists()
    with pytest.raises(ValueError, match="known spaces are joints, rack-ratio, sbw-speed-law"):
        space_named("sbw")


def test_an_fmu_without_a_space_s_variables_is_refused_naming_them(fmu_path, tmp_path, capsys):
    """What an FMU built before steer-by-wire met with sbw-speed-law: every missing variable named, and
    what the space needs; the built FMU has the law's variables and preset."""
    later = DesignSpace(name="sbw-later", title="A later law", description="a made-up space (no such variables)",
                        axes=(Axis("sbw.notYetA", "a", "a", "a"), Axis("sbw.notYetB", "b", "b", "b")),
                        fixed={"sbw.notYetLaw": 1}, reference=(1.0, 2.0), needs="a later steer-by-wire law")
    with pytest.raises(ValueError) as raised:
        run_sweep(fmu_path, space=later, out=tmp_path, progress=False)
    message = str(raised.value)
    assert message.startswith("space 'sbw-later' needs the FMU parameters sbw.notYetA, sbw.notYetB, sbw.notYetLaw")
    assert "modelDescription.xml (a later steer-by-wire law)" in message
    assert not (tmp_path / "points").exists()
    SBW_SPEED_LAW.check(SteeringModel(fmu_path))  # no refusal: the built FMU has steer-by-wire
    assert SBW_SPEED_LAW.reference_design(SteeringModel(fmu_path)) == (9.5, 14.85, 5.0, 25.0)  # preset sbw-speed


def test_the_steer_by_wire_space_s_grid_constraint_keys_and_tasks(tmp_path):
    """Its grid, constraint, keys and tasks, without an FMU (the baseline given)."""
    space = SBW_SPEED_LAW
    assert space.parameters == ("sbw.ratioLow", "sbw.ratioHigh", "sbw.speedLow", "sbw.speedHigh")
    assert dict(space.fixed) == {"steering.architecture": 1, "sbw.ratioLaw": 1} and space.preset == "sbw-speed"
    assert [a.unit for a in space.axes] == ["1", "1", "m/s", "m/s"] and not space.periodic_axes
    grid = space.make_grid(reference=(10.0, 16.0, 8.0, 22.0))
    assert [len(v) for v in grid.values] == [4, 4, 4, 4]
    points = space.points(grid)
    in_grid = [p for p in points if "grid" in p.roles]
    assert len(in_grid) == 208 == space.describe_grid(grid)["grid_designs"]  # 256 less 48 with speedLow >= speedHigh
    assert all(p.design[2] < p.design[3] for p in points)
    # the lines through the baseline: 4 values on each axis; 10 and 16 are its own, so it is on two of them
    assert [p.roles for p in points if p.design == (10.0, 16.0, 8.0, 22.0)] == [("baseline", "line")]
    assert sum("line" in p.roles for p in points) == 4 * 4 - 1
    task = make_task(10.0, 16.0, 8.0, 22.0, space=space, fmu_path="x.fmu", fingerprint={"guid": "{x}"},
                     parameters={"steering.architecture": 1, "sbw.ratioLaw": 1}, vehicle=Vehicle(),
                     settings=manoeuvre_settings("sweep"))
    assert (task["ratio_low"], task["ratio_high"], task["speed_low_m_s"], task["speed_high_m_s"]) == (10.0, 16.0, 8.0, 22.0)
    assert task["steering_parameters"]["sbw.speedHigh"] == 22.0 and task["steering_parameters"]["steering.architecture"] == 1
    assert PointCache(tmp_path, space).path(task).name.startswith("ratioLow10_ratioHigh16_speedLow8_speedHigh22_")
    with pytest.raises(ValueError, match="baseline design .* breaks sbw.speedLow < sbw.speedHigh"):
        space.make_grid(reference=(10.0, 16.0, 25.0, 20.0))
    with pytest.raises(ValueError, match="sbw.ratioLow must be > 0"):
        space.make_grid({"ratio_low": [0.0, 10.0]}, reference=(10.0, 16.0, 8.0, 22.0))


def test_a_space_is_checked_when_it_is_made():
    axis = Axis("a.x", "x", "x", "x")
    with pytest.raises(ValueError, match="own key"):
        DesignSpace("s", "S", "s", axes=(axis, axis))
    with pytest.raises(ValueError, match="periodic axis"):
        DesignSpace("s", "S", "s", axes=(axis, Axis("a.y", "y", "y", "y")), periodicity_points=((0.0, 0.0),))
    assert LessThan("a.x", "a.y").holds({"a.x": 1.0, "a.y": 2.0}) and LessThan("a.x", "a.y").text == "a.x < a.y"
    assert set(SPACES) == {"joints", "rack-ratio", "sbw-speed-law"}


THREE = DesignSpace(
    name="three-axes", title="Three axes", description="a made-up space of three parameters (no FMU)",
    axes=(Axis("p.a", "a", "a", "a"), Axis("p.b", "b", "b", "b", "m/s"), Axis("p.c", "c", "c", "c", "mm", 1e-3)),
    constraints=(LessThan("p.a", "p.b"),), reference=(1.5, 3.5, 0.5), map_axes=("a", "b"))
"""Three axes, a constraint and an off-grid baseline: what the steer-by-wire law's four axes will need."""


def _made_up_indices(a, b, c) -> dict:
    return {"swept_sine.yaw_rate_gain": 0.3 - 0.02 * (a - 2.0) ** 2 + 0.001 * b,
            "swept_sine.lateral_acceleration_delay": 0.1 + 0.001 * c + 0.0001 * a,
            "swept_sine.yaw_rate_delay": 0.1 + 0.0001 * b,
            "constant_radius.steering_wheel_angle_gradient": 0.08 + 0.005 * b,
            "constant_radius.steering_wheel_angle_at_low": 0.4 - 0.01 * a,
            "steer_release.yaw_rate_magnitude_ratio": 1.5 + 0.01 * a + 0.02 * c}


def test_findings_and_figures_over_more_than_two_axes(tmp_path):
    """Made-up indices of known shape over three axes, the figures drawn: main effects, best designs and
    the recommendation come out where the shapes put them; maps are slices, lines one per axis."""
    grid = THREE.make_grid({"a": [1.0, 2.0, 3.0], "b": [2.0, 3.0, 4.0], "c": [0.0, 1.0]}, reference=THREE.reference)
    points = THREE.points(grid)
    assert sum("grid" in p.roles for p in points) == 12  # 18 less (2, 2), (3, 2), (3, 3) at both c
    results = {"description": {**THREE.describe_grid(grid), "settings_name": "none", "steering_parameters": {}},
               "indices": sweeps.index_table(),
               "points": [{**THREE.as_dict(p.design), "roles": list(p.roles), "indices": _made_up_indices(*p.design)}
                          for p in points],
               "run": {"generated": "now", "points": len(points), "computed": len(points), "cached": 0,
                       "wall_time_s": 1.0, "executor": {"kind": "none", "workers": 0}, "mean_point_wall_time_s": 1.0,
                       "manoeuvres_per_second_per_worker": 3.0}}
    findings = write_findings(results, tmp_path, space=THREE, progress=False)
    effects = findings["main_effects"]
    assert effects["constant_radius.steering_wheel_angle_gradient"]["dominant"] == "b"
    assert effects["steer_release.yaw_rate_magnitude_ratio"]["c_range_percent"] > 0.0
    assert effects["swept_sine.yaw_rate_delay"]["c_range_percent"] == pytest.approx(0.0, abs=1e-9)
    assert findings["best_and_worst"]["swept_sine.yaw_rate_gain"]["best"]["a"] == 2.0
    # which way each axis moves each index, the others held: the shapes' signs
    by_axis = findings["directions"]["by_axis"]
    gain = {k: by_axis[k]["indices"]["swept_sine.yaw_rate_gain"] for k in ("a", "b", "c")}
    assert (gain["a"]["verdict"], gain["b"]["verdict"], gain["c"]["verdict"]) == ("either way", "rises", "does not move")
    assert gain["b"]["effect"] == "improves" and gain["b"]["change_percent"] == pytest.approx(100 * 0.002 / np.nanmean(
        SweepTable(results, THREE).grid("swept_sine.yaw_rate_gain")))
    release = by_axis["c"]["indices"]["steer_release.yaw_rate_magnitude_ratio"]
    assert release["verdict"] == "rises" and release["effect"] == "worsens" and release["pairs"] == 6
    assert by_axis["b"]["improves"] == ["swept_sine.yaw_rate_gain"]  # weighted: the gradient worsens as b rises
    assert by_axis["b"]["worsens"] == ["constant_radius.steering_wheel_angle_gradient"] and by_axis["b"]["trades_off"]
    assert not by_axis["c"]["trades_off"] and by_axis["c"]["improves"] == []
    only_gradient = objectives({"yaw_rate_gain": 0, "lateral_acceleration_delay": 0,
                                       "yaw_rate_magnitude_ratio": 0}, known=list(results["indices"]))
    rec = recommendation(SweepTable(results, THREE), only_gradient)
    assert rec["recommended"]["b"] == 2.0 and rec["original"] == {**rec["original"], "a": 1.5, "b": 3.5, "c": 0.5}
    for name in ("lines_a.png", "lines_b.png", "lines_c.png", "map_yaw_rate_gain.png", "pareto.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name
    text = (tmp_path / "findings.md").read_text()
    assert "Grid: 3 x 3 x 2 values" in text and "`p.a < p.b`" in text and "the other parameters at the recommended" in text
    assert "| index | a | b | c | interaction | whole grid | moved most by |" in text


def test_a_space_of_one_axis_draws_its_lines_and_no_map(tmp_path):
    one = DesignSpace(name="one-axis", title="One axis", description="a made-up space of one parameter (no FMU)",
                      axes=(Axis("p.a", "a", "a", "a"),), reference=(1.5,))
    grid = one.make_grid({"a": [1.0, 2.0, 3.0]}, reference=one.reference)
    points = one.points(grid)
    assert [p.design for p in points] == [(1.0,), (2.0,), (3.0,), (1.5,)]
    results = {"description": {**one.describe_grid(grid), "settings_name": "none", "steering_parameters": {}},
               "indices": sweeps.index_table(),
               "points": [{"a": p.design[0], "roles": list(p.roles), "indices": _made_up_indices(p.design[0], 3.0, 0.0)}
                          for p in points],
               "run": {"generated": "now", "points": 4, "computed": 4, "cached": 0, "wall_time_s": 1.0,
                       "executor": {"kind": "none", "workers": 0}, "mean_point_wall_time_s": 1.0,
                       "manoeuvres_per_second_per_worker": 3.0}}
    findings = write_findings(results, tmp_path, space=one, progress=False)
    assert findings["best_and_worst"]["swept_sine.yaw_rate_gain"]["best"]["a"] == 2.0
    assert (tmp_path / "lines_a.png").stat().st_size > 10_000 and not list(tmp_path.glob("map_*.png"))
