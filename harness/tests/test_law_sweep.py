"""The speed-dependent steer-by-wire law's sweep (issue 17) against the built FMU: a tiny grid on
the local pool and on a Dask cluster, its findings, the comparison with the joints, and physics
checked against truth that does not come from the sweep.

The grid (TINY settings, 2 ms steps, short manoeuvres): the ratios at low and high speed
(10, 14) x (12, 14) and the blend's start (5, 15) m/s, its end at 20 m/s, with the reference
design (14, 14, 5, 20) on the grid so that the lines add nothing: 8 points. The swept sine and
the release run at 22.2 and 27.8 m/s, above the blend's end, so there the law's ratio is
``sbw.ratioHigh`` exactly; with ``ratioLow == ratioHigh`` it is that ratio at every speed.
"""

import importlib
import json
import math

import pytest
from conftest import TINY

from steering_harness import law_comparison as lc
from steering_harness import sweeps
from steering_harness import theory as th
from steering_harness.cli import main
from steering_harness.design_spaces import SBW_SPEED_LAW
from steering_harness.findings import STUDY_INDICES
from steering_harness.fmu import SteeringInstance, SteeringModel
from steering_harness.sweeps import run_sweep
from steering_harness.units import DEG
from steering_harness.vehicle import Vehicle

LAW_GRID = {"ratio_low": [10.0, 14.0], "ratio_high": [12.0, 14.0], "speed_low": [5.0, 15.0], "speed_high": [20.0]}
"""Key units (ratios, m/s; here also SI)."""
REFERENCE = (14.0, 14.0, 5.0, 20.0)
YAW_GAIN = "swept_sine.yaw_rate_gain"
STUDY = importlib.import_module("steering_harness.study")
"""The module (the package's ``study`` is its function)."""
SWEPT_AND_RELEASE = [i for i in STUDY_INDICES if not i.startswith("constant_radius.")]


def _by_design(results):
    return {SBW_SPEED_LAW.from_dict(r): r for r in results["points"]}


@pytest.fixture(scope="module")
def law_sweep(fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("law")
    findings = sweeps.sweep(fmu_path, space=SBW_SPEED_LAW, out=out, grid=LAW_GRID, reference=REFERENCE, settings=TINY,
                            workers=2, progress=False)
    return out, sweeps.load_results(out), findings


def test_the_law_sweep_runs_its_grid_on_the_built_fmu(law_sweep):
    out, results, _ = law_sweep
    d = results["description"]
    assert d["space"] == "sbw-speed-law" and d["preset"] == "sbw-speed" and d["grid_designs"] == 8
    assert d["steering_parameters"]["steering.architecture"] == 1 and d["steering_parameters"]["sbw.ratioLaw"] == 1
    assert results["run"]["computed"] == 8 and len(results["points"]) == 8
    for path in (out / "points").glob("*.json"):
        task = json.loads(path.read_text())["task"]
        p = task["steering_parameters"]
        assert (p["sbw.ratioLow"], p["sbw.ratioHigh"], p["sbw.speedLow"], p["sbw.speedHigh"]) == \
            (task["ratio_low"], task["ratio_high"], task["speed_low_m_s"], task["speed_high_m_s"])
    for row in results["points"]:
        assert all(math.isfinite(row["indices"][i]) for i in STUDY_INDICES), row


def test_the_law_sweep_on_a_dask_cluster_gives_the_pool_s_indices_bit_for_bit(law_sweep, fmu_path, tmp_path):
    from distributed import LocalCluster

    _, local, _ = law_sweep
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None) as cluster:
        remote = run_sweep(fmu_path, space=SBW_SPEED_LAW, out=tmp_path, grid=LAW_GRID, reference=REFERENCE,
                           settings=TINY, scheduler=cluster.scheduler_address, progress=False)
    assert remote["run"]["executor"]["kind"] == "dask distributed" and remote["run"]["computed"] == 8
    on_pool = _by_design(local)
    assert set(_by_design(remote)) == set(on_pool)
    for row in remote["points"]:
        design = SBW_SPEED_LAW.from_dict(row)
        assert row["key"] == on_pool[design]["key"]
        assert row["indices"] == on_pool[design]["indices"], design


def test_equal_ratios_give_the_constant_ratio_s_indices_whatever_the_blend_speeds(law_sweep):
    """ratioLow == ratioHigh: the law is a constant ratio, so where the blend starts changes nothing,
    and the swept sine's yaw-rate gain is the linear single track's at that ratio (rigid steering:
    the rack actuator holds the rack where the law puts it)."""
    _, results, _ = law_sweep
    rows = _by_design(results)
    a, b = rows[(14.0, 14.0, 5.0, 20.0)]["indices"], rows[(14.0, 14.0, 15.0, 20.0)]["indices"]
    assert a == b
    sine = results["description"]["settings"]["swept_sine"]
    theory = abs(th.yaw_rate_transfer_function(sine["speed"], Vehicle(), 14.0).frequency_response(sine["gain_frequency"]))
    assert a[YAW_GAIN] == pytest.approx(theory, rel=0.01)


def test_a_lower_high_speed_ratio_raises_the_yaw_rate_gain_as_one_over_the_ratio(law_sweep):
    """Above the blend's end the swept sine sees ratioHigh only: the ratio at low speed changes none
    of its indices (nor the release's), and the gain goes as 1 / ratioHigh (linear theory)."""
    _, results, _ = law_sweep
    rows = _by_design(results)
    for low in (10.0, 14.0):
        for start in (5.0, 15.0):
            quick, slow = rows[(low, 12.0, start, 20.0)]["indices"], rows[(low, 14.0, start, 20.0)]["indices"]
            assert quick[YAW_GAIN] > slow[YAW_GAIN]
            assert quick[YAW_GAIN] / slow[YAW_GAIN] == pytest.approx(14.0 / 12.0, rel=2e-3)
    for high in (12.0, 14.0):
        for start in (5.0, 15.0):
            x, y = rows[(10.0, high, start, 20.0)]["indices"], rows[(14.0, high, start, 20.0)]["indices"]
            assert {i: x[i] for i in SWEPT_AND_RELEASE} == {i: y[i] for i in SWEPT_AND_RELEASE}
            # the circle (5.4 to 21 m/s) does see the low-speed ratio: a quicker one needs less angle at 0.05 g
            assert x["constant_radius.steering_wheel_angle_at_low"] < y["constant_radius.steering_wheel_angle_at_low"]


def test_the_law_s_findings_say_how_each_parameter_moves_each_index(law_sweep):
    out, results, findings = law_sweep
    assert "periodicity" not in findings and "swing" not in findings
    directions = findings["directions"]["by_axis"]
    assert set(directions) == {"ratio_low", "ratio_high", "speed_low", "speed_high"}
    gain_high = directions["ratio_high"]["indices"][YAW_GAIN]
    assert gain_high["verdict"] == "falls" and gain_high["rising_share"] == 0.0
    assert gain_high["pairs"] == 4 and gain_high["change_percent"] < -10.0
    # Better is nearest the space's target, 0.33 1/s (a law can make the car as quick as it
    # likes): from 12 to 14 every pair's gain comes down toward it, so raising ratioHigh improves.
    target = SBW_SPEED_LAW.default_objectives()[0]
    assert target.index == YAW_GAIN and target.direction == "target" and target.target == 0.33
    rows = _by_design(results)
    pairs = [(rows[k]["indices"][YAW_GAIN], rows[(k[0], 14.0, k[2], k[3])]["indices"][YAW_GAIN])
             for k in rows if k[1] == 12.0 and (k[0], 14.0, k[2], k[3]) in rows]
    assert len(pairs) == 4 and all(abs(slow - 0.33) < abs(quick - 0.33) for quick, slow in pairs)
    assert gain_high["effect"] == "improves"
    assert directions["ratio_low"]["indices"][YAW_GAIN]["verdict"] == "does not move"
    assert directions["speed_high"]["indices"][YAW_GAIN]["verdict"] == "not swept"  # one value
    assert YAW_GAIN in directions["ratio_high"]["improves"]
    text = (out / "findings.md").read_text()
    for absent in ("repeats every 180 deg", "phase angle sets how much", "shaft ratio"):
        assert absent not in text, absent
    for present in ("# The speed-dependent steer-by-wire ratio law: the sweep's findings",
                    "`sbw.speedLow < sbw.speedHigh`", "**How each parameter moves each index, the others held.**",
                    "- ratio at high speed up (12, 14): improves", "Do the yaw-rate gain and the release magnitude ratio run "
                    "opposite here", "The study's pair here: the yaw-rate gain and the release magnitude ratio",
                    "**What these indices can say here.** The indices are measured at three speeds",
                    "**Recommended design: ratio at low speed"):
        assert present in text, present
    for name in ("lines_ratioLow.png", "lines_ratioHigh.png", "lines_speedLow.png", "lines_speedHigh.png",
                 "map_yaw_rate_gain.png", "pareto.png"):
        assert (out / name).stat().st_size > 10_000, name


def test_the_law_follows_the_fmu_s_own_ratio_output(fmu_path):
    """law_ratio (the harness's copy of DESIGN.md 11's laws, drawn in the comparison) against the
    FMU's output ``sbw.ratioActual`` (DESIGN.md 11's ``sbw.ratio``) at steady state, at speeds
    below, inside and above the blend."""
    model = SteeringModel(fmu_path)
    law = {**model.parameter_set("sbw-speed"), "sbw.ratioLow": 9.0, "sbw.ratioHigh": 16.0, "sbw.speedLow": 6.0,
           "sbw.speedHigh": 24.0}
    for speed in (3.0, 9.0, 15.0, 21.0, 30.0):
        with SteeringInstance(model, steering_parameters=law, vehicle_speed=speed,
                              steering_wheel_angle=20.0 * DEG) as fmu:
            for k in range(500):
                fmu.slave.doStep(currentCommunicationPoint=k * 1e-3, communicationStepSize=1e-3)
            measured = fmu.get("sbw.ratioActual")[0]
        assert measured == pytest.approx(float(lc.law_ratio(law, speed)), rel=1e-6), speed
    assert lc.law_ratio(law, [0.0, 6.0, 15.0, 24.0, 40.0]).tolist() == pytest.approx([9.0, 9.0, 12.5, 16.0, 16.0])


@pytest.fixture(scope="module")
def joint_sweep(fmu_path, tmp_path_factory):
    """The joints' phase 0 and 90 deg at the original initial angle, with the law sweep's settings."""
    out = tmp_path_factory.mktemp("joints")
    sweeps.sweep(fmu_path, out=out, phase_angles=[0.0, 90.0 * DEG], initial_angles=[60.0 * DEG],
                 periodicity_points=(), settings=TINY, workers=2, progress=False)
    return out


@pytest.fixture(scope="module")
def comparison(law_sweep, joint_sweep, fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("comparison")
    return out, lc.compare(law_sweep[0], joint_sweep, out, fmu_path=fmu_path, workers=2, progress=False)


def test_the_comparison_sets_the_recommended_law_beside_the_joints_and_the_presets(comparison, law_sweep, joint_sweep):
    out, result = comparison
    rows = {r["name"]: r for r in result["rows"]}
    # the law sweep's baseline here is the grid's (14, 14, 5, 20), not the preset's law, and named so
    assert list(rows) == ["recommended law", "law baseline", "best joint phasing", "manual", *lc.PRESETS]
    law_findings = json.loads((law_sweep[0] / "findings.json").read_text())
    joint_findings = json.loads((joint_sweep / "findings.json").read_text())
    recommended = SBW_SPEED_LAW.from_dict(law_findings["recommendation"]["recommended"])
    assert SBW_SPEED_LAW.from_dict(rows["recommended law"]["design"]) == recommended
    assert rows["recommended law"]["indices"] == _by_design(law_sweep[1])[recommended]["indices"]
    assert rows["best joint phasing"]["design"]["phase_angle"] == joint_findings["recommendation"]["recommended"]["phase_angle"]
    assert rows["manual"]["change_percent"][YAW_GAIN] == 0.0
    assert rows["law baseline"]["design"] == {"ratio_low": 14.0, "ratio_high": 14.0, "speed_low": 5.0, "speed_high": 20.0}
    for name in ("comparison.json", "comparison.csv", "comparison.md"):
        assert (out / name).stat().st_size > 500, name
    assert (out / "law_against_joints.png").stat().st_size > 30_000
    with open(out / "comparison.csv") as f:
        assert len(f.readlines()) == 1 + len(rows)
    text = (out / "comparison.md").read_text()
    assert text.count("\n| ") == 1 + len(rows) and "| recommended law | the law sweep's recommendation: ratio at low" in text
    assert sorted(p.name.split("_")[0] for p in (out / "points").glob("*.json")) == sorted(f"preset-{p}" for p in lc.PRESETS)


def test_the_measured_ratios_are_the_laws_and_the_compliant_mechanical_system_s(comparison, fmu_path):
    """Against the truth of each row: by wire the yaw-gain-equivalent ratio is the law's ratio at the
    swept sine's speed (the rack held where the law puts it), and the manual system's is its
    on-centre ratio made larger by the gear compliance's understeer, as the linear theory says."""
    _, result = comparison
    rows = {r["name"]: r for r in result["rows"]}
    for name in ("recommended law", "law baseline", "sbw-constant", "sbw-yaw-gain"):
        row = rows[name]
        assert row["kind"] == "steer-by-wire"
        assert row["equivalent_ratio"] == pytest.approx(row["ratio_at_sine_speed"], rel=0.01), name
    assert rows["sbw-constant"]["ratio_at_sine_speed"] == 14.85
    manual = rows["manual"]
    assert manual["kind"] == "mechanical" and manual["ratio_at_sine_speed"] > 1.05 * manual["on_centre_ratio"]
    assert manual["equivalent_ratio"] == pytest.approx(manual["ratio_at_sine_speed"], rel=0.03)
    assert rows["sbw-constant"]["indices"][YAW_GAIN] > manual["indices"][YAW_GAIN]  # no compliance steer by wire


def test_the_comparison_refuses_sweeps_that_ran_differently(law_sweep, fmu_path, tmp_path):
    other = tmp_path / "joints"
    sweeps.sweep(fmu_path, out=other, phase_angles=[0.0], initial_angles=[60.0 * DEG], periodicity_points=(),
                 settings={**TINY, "steer_release": {**TINY["steer_release"], "after_release": 2.5}}, workers=1,
                 progress=False)
    with pytest.raises(ValueError, match="differ in their settings"):
        lc.compare(law_sweep[0], other, tmp_path / "out", fmu_path=fmu_path, progress=False)
    with pytest.raises(ValueError, match="needs a sweep over sbw-speed-law"):
        lc.compare(other, law_sweep[0], tmp_path / "out", fmu_path=fmu_path, progress=False)
    assert main(["law-comparison", "--fmu", fmu_path, "--law-sweep", str(law_sweep[0]), "--joint-sweep", str(other),
                 "--out", str(tmp_path / "cli")]) == 2


def test_the_study_s_parameter_studies_add_the_law_sweep_and_its_comparison(fmu_path, tmp_path, monkeypatch):
    """make study's part, on one law design (with the baseline and its lines, 5 points) and a 90 deg
    joint grid, TINY settings: the README section, the coarse law sweep and the comparison are written."""
    monkeypatch.setattr(STUDY, "SBW_SPEED_LAW_COARSE", {"ratio_low": (10.0,), "ratio_high": (14.0,), "speed_low": (5.0,),
                                                     "speed_high": (20.0,)})
    STUDY._parameter_studies(fmu_path, tmp_path, vehicle=Vehicle(), steering_parameters=None, step=90.0 * DEG,
                             settings=TINY, workers=2, scheduler=None, progress=False)
    text = (tmp_path / "README.md").read_text()
    assert "## Parameter studies: phase angle and initial angle" in text
    assert "## Parameter studies: the speed-dependent steer-by-wire law" in text
    assert "a coarse sweep over ratio at low speed {10}, ratio at high speed {14}, blend start speed {5}, blend end " \
           "speed {20} (m/s for the speeds; 5 designs" in text
    assert "![The recommended law beside the best joint phasing and the presets](law_comparison/law_against_joints.png)" \
        in text and "| sbw-speed (ratio at low speed 9.5" in text
    results = sweeps.load_results(tmp_path / "law_sweep")
    assert results["description"]["space"] == "sbw-speed-law" and len(results["points"]) == 5
    comparison = json.loads((tmp_path / "law_comparison" / "comparison.json").read_text())
    assert comparison["joint_sweep"] == str(tmp_path / "coarse_sweep")
    assert (tmp_path / "law_comparison" / "law_against_joints.png").stat().st_size > 30_000
