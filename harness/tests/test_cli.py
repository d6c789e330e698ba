"""The command line mirrors the functions; the study writes its directory."""

import json

from steering_harness.cli import main


def test_theory_subcommand(fmu_path, capsys):
    assert main(["theory", "--fmu", fmu_path]) == 0
    out = capsys.readouterr().out
    assert "effective front cornering stiffness" in out and "critical speed" in out


def test_released_steering_subcommand_prints_json(fmu_path, capsys):
    assert main(["released-steering", "--fmu", fmu_path, "--speed", "60", "--duration", "4", "--quiet", "--json"]) == 0
    indices = json.loads(capsys.readouterr().out)
    assert indices["growth_rate"]["value"] < 0 and indices["growth_rate"]["unit"] == "1/s"


def test_bad_arguments_exit_2_with_the_argument_named(fmu_path, capsys):
    assert main(["swept-sine", "--fmu", fmu_path, "--speed", "-20"]) == 2
    assert "speed" in capsys.readouterr().err
    assert main(["constant-radius", "--fmu", fmu_path, "--radius", "0"]) == 2
    assert "radius" in capsys.readouterr().err
    assert main(["steer-release", "--fmu", fmu_path, "--param", "gear.stiffness"]) == 2
    assert "--param" in capsys.readouterr().err


def test_study_writes_figures_tables_and_readme(fmu_path, tmp_path):
    out = tmp_path / "study"
    assert main(["study", "--fmu", fmu_path, "--out", str(out), "--quiet"]) == 0
    for name in ("README.md", "indices.csv", "indices.json", "theory_check.csv", "frequency_response.csv",
                 "swept_sine_time.png", "swept_sine_frequency_response.png", "constant_radius.png", "steer_release.png"):
        assert (out / name).stat().st_size > 0, name
    summary = json.loads((out / "indices.json").read_text())
    assert set(summary["indices"]) == {"swept_sine", "constant_radius", "steer_release"}
    readme = (out / "README.md").read_text()
    assert "![" in readme and "yaw_rate_magnitude_ratio" in readme
    with open(out / "indices.csv") as f:
        assert f.readline().strip() == "manoeuvre,index,value,unit,description"
    for name in ("weave_indices.csv", "weave_indices.json", "weave_cross_plots.png", "torque_ripple.csv",
                 "torque_ripple.json", "torque_ripple.png", "free_control.csv", "free_control.json", "free_control.png"):
        assert (out / "feel" / name).stat().st_size > 0, name
    assert "## Steering feel" in readme and "feel/weave_cross_plots.png" in readme and "feel/free_control.png" in readme
    feel = summary["steering_feel"]
    assert set(feel["weave"]) == {"manual", "column-eps", "pinion-eps", "rack-eps"}
    ripple = {(r["preset"], round(r["phase_angle_deg"])): r["steering_wheel_ripple_Nm"] for r in feel["torque_ripple"]
              if r["motor"] == "rotor" and round(r["rate_deg_per_s"]) == 10}
    # the assist above the joints passes their ratio's fluctuation on; on the pinion it mostly cancels
    assert ripple[("column-eps", 0)] > 2 * ripple[("pinion-eps", 0)]
    assert ripple[("column-eps", 90)] > 2 * ripple[("pinion-eps", 90)]
    cases = {r["case"] for r in feel["free_control"]}
    assert "manual" in cases and "pinion-eps, no rotor" in cases
    for name in ("comparison.csv", "comparison.md", "comparison.json", "indices.csv", "clutch_closure.csv",
                 "clutch_closure.json", "clutch_closure.png"):
        assert (out / "by_wire" / name).stat().st_size > 0, name
    assert "## Steer-by-wire beside the mechanical systems" in readme and "by_wire/clutch_closure.png" in readme
    by_wire = summary["steer_by_wire"]
    table = by_wire["comparison"]
    assert list(table) == ["manual", "column-eps", "pinion-eps", "rack-eps", "sbw-constant", "sbw-speed", "sbw-yaw-gain"]
    lock = {name: table[name]["parking"]["full_lock_angle"]["value"] for name in table}
    # the quick parking ratio 9.5 against the manual system's: full lock within one turn
    assert lock["sbw-speed"] < 6.3 < lock["manual"]
    # the study's manual run and the comparison's manual preset are the same system
    assert table["manual"]["steer_release"]["yaw_rate_magnitude_ratio"]["value"] == \
        summary["indices"]["steer_release"]["yaw_rate_magnitude_ratio"]["value"]
    closures = by_wire["clutch_closure"]
    assert set(closures) == {f"{p}, {d}" for p in ("sbw-constant", "sbw-speed", "sbw-yaw-gain")
                             for d in ("hold angle", "hold torque")}
    with open(out / "by_wire" / "comparison.csv") as f:
        assert f.readline().strip() == ("manoeuvre,index,unit,manual,column-eps,pinion-eps,rack-eps,sbw-constant,"
                                        "sbw-speed,sbw-yaw-gain")


def test_coupling_step_subcommand_writes_the_plot_and_the_table(fmu_path, tmp_path, capsys):
    plot = tmp_path / "coupling.png"
    assert main(["coupling-step", "--fmu", fmu_path, "--steps", "5", "100", "--plot", str(plot), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert plot.stat().st_size > 10_000
    rows = (tmp_path / "coupling.csv").read_text().splitlines()
    assert rows[0].startswith("step_size,growth_rate,log_decrement,frequency")
    assert len(rows) == 1 + len(result["points"]) and 0.005 < result["stability_limit_s"] < 0.1
