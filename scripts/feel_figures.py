"""The figures of issue 9's closing note, measured with the harness car: the column-EPS preset
against the manual default (the FMU's defaults).

Usage (from the repository root, after `cargo build --release`):
    PYTHONPATH=harness/src .venv/bin/python scripts/feel_figures.py [target/fmu/SteeringSystem.fmu] [--json]

Prints, each for manual and column-eps:
- steering-wheel torque in a steady turn at 0.3 g and 80 km/h (angle mode, held), and the torque
  gradient between steady turns at 0.1 g and 0.3 g (N.m/g);
- hands-off release at 100 km/h from a steady turn held at 20 deg: the first swing of the
  steering wheel through centre (deg) and the overshoot; at 160 km/h the ratios of successive
  half-cycle peaks of the steering-wheel angle (first, and the median of the rest);
- a 5 N.m hand-torque step (torque mode) from straight running at 100 km/h: overshoot of the
  steering-wheel angle over its final value;
then the hysteresis width (N.m) of a slow sweep (+-20 deg, 60 s period, FMU alone) against the
friction level, the on-centre weave indices, and the joints' torque ripple with column and
pinion assist at phase 0 and 90 deg. About half a minute on one core.
"""

import json
import statistics
import sys

from steering_harness import SteeringModel
from steering_harness import feel
from steering_harness.fmu import default_fmu_path
from steering_harness.manoeuvres import weave
from steering_harness.units import DEG, GRAVITY, from_kmh, to_display

SYSTEMS = (("manual", None), ("column-eps", "column-eps"))


def measure(model: SteeringModel) -> dict:
    out = {"systems": {}}
    for label, preset in SYSTEMS:
        turn = feel.torque_gradient(model, speed=from_kmh(80.0), preset=preset)
        release_100 = feel.release_from_angle(model, speed=from_kmh(100.0), preset=preset)
        release_160 = feel.release_from_angle(model, speed=from_kmh(160.0), preset=preset)
        step = feel.torque_step(model, speed=from_kmh(100.0), torque=5.0, preset=preset)
        ratios = release_160["half_cycle_ratios"]
        out["systems"][label] = {
            "torque_at_0.3g_80kmh_Nm": turn["high"]["torque"],
            "torque_gradient_0.1_0.3g_Nm_per_g": turn["gradient"] * GRAVITY,
            "release_100kmh_angle_at_release_deg": release_100["angle_at_release"] / DEG,
            "release_100kmh_first_swing_deg": release_100["first_peak"] / DEG,
            "release_100kmh_overshoot_percent": 100.0 * release_100["overshoot"],
            "release_160kmh_first_half_cycle_ratio": ratios[0] if ratios else float("nan"),
            "release_160kmh_median_later_half_cycle_ratio": statistics.median(ratios[1:]) if len(ratios) > 1 else float("nan"),
            "release_160kmh_half_cycles": len(ratios) + 1 if ratios else 1,
            "torque_step_5Nm_100kmh_overshoot_percent": 100.0 * step["overshoot"],
            "torque_step_5Nm_100kmh_final_angle_deg": step["final"] / DEG,
        }
    levels = []
    for factor in (0.0, 0.5, 1.0, 2.0):
        col, rack = 0.5 * factor, 250.0 * factor
        levels.append({"system": "manual, column friction only", "column_friction_Nm": col, "rack_friction_N": 0.0,
                       "width_Nm": feel.friction_hysteresis(model, steering_parameters={"column.frictionTorque": col})})
        levels.append({"system": "manual, rack friction only", "column_friction_Nm": 0.0, "rack_friction_N": rack,
                       "width_Nm": feel.friction_hysteresis(model, steering_parameters={"rack.frictionForce": rack})})
        levels.append({"system": "column-eps (standstill, full boost)", "column_friction_Nm": col, "rack_friction_N": rack,
                       "width_Nm": feel.friction_hysteresis(model, preset="column-eps", steering_parameters={
                           "column.frictionTorque": col, "rack.frictionForce": rack})})
    out["hysteresis"] = levels
    out["weave"] = {label: weave(model, preset=preset)[1].as_dict() for label, preset in SYSTEMS}
    out["torque_ripple"] = [{"preset": preset, "phase_angle_deg": phase / DEG,
                             "peak_to_peak_Nm": feel.torque_ripple(model, preset=preset, phase_angle=phase)["peak_to_peak"]}
                            for preset, phase in feel.RIPPLE_CASES]
    return out


def show(out: dict) -> None:
    systems = out["systems"]
    print(f"{'figure':52s} {'manual':>12s} {'column-eps':>12s}")
    for key in systems["manual"]:
        print(f"{key:52s} {systems['manual'][key]:12.4g} {systems['column-eps'][key]:12.4g}")
    print("\nhysteresis width of a slow sweep (+-20 deg, 60 s period, FMU alone, standstill):")
    print(f"{'system':38s} {'column N.m':>10s} {'rack N':>8s} {'width N.m':>10s}")
    for row in out["hysteresis"]:
        print(f"{row['system']:38s} {row['column_friction_Nm']:10.3g} {row['rack_friction_N']:8.4g} {row['width_Nm']:10.4f}")
    print("\non-centre weave (100 km/h, 0.2 Hz, 2 m/s^2):")
    print(f"{'index':32s} {'unit':16s} {'manual':>10s} {'column-eps':>10s}")
    units = {"torque_at_zero_ay": "N.m", "torque_gradient_at_zero_ay": "N.m/(m/s^2)", "ay_at_zero_torque": "m/s^2",
             "steering_sensitivity": "(m/s^2)/rad", "angle_hysteresis": "rad", "amplitude": "rad",
             "peak_lateral_acceleration": "m/s^2", "peak_torque": "N.m"}
    for index, unit in units.items():
        (a, shown), (b, _) = to_display(out["weave"]["manual"][index], unit), to_display(out["weave"]["column-eps"][index], unit)
        print(f"{index:32s} {shown:16s} {a:10.4g} {b:10.4g}")
    print("\ntorque ripple of the joints (ramp -180..180 deg at 10 deg/s, standstill, 100 N.m per kingpin):")
    for row in out["torque_ripple"]:
        print(f"{row['preset']:12s} phase {row['phase_angle_deg']:4.0f} deg: {row['peak_to_peak_Nm']:.3f} N.m peak to peak")


def main(argv) -> int:
    args = [a for a in argv if a != "--json"]
    model = SteeringModel(args[0] if args else default_fmu_path())
    out = measure(model)
    if "--json" in argv:
        print(json.dumps(out, indent=2))
    else:
        show(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
