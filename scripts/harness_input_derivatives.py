"""How the study's indices depend on what the master tells the FMU about its input inside a step.

Runs the three manoeuvres at the default parameters three ways and prints a table:

- ``derivatives``: the harness as it is (the driver's rate sent as fmi2SetRealInputDerivatives);
- ``hold``: a values-only host (rate 0 sent, so the FMU holds each value over the step);
- ``extrapolate``: the FMU's old semantics, emulated by sending the previous step's rate.

Usage: PYTHONPATH=harness/src python scripts/harness_input_derivatives.py [path/to/SteeringSystem.fmu]
(the emulation wraps CoSimulation.advance; it is for this measurement only).
"""

from __future__ import annotations

import sys

from steering_harness import SteeringModel, constant_radius, default_fmu_path, master, steer_release, swept_sine
from steering_harness.units import DEG

MODES = ("extrapolate", "hold", "derivatives")


class _Rates:
    """Wraps a driver: its values, with the rate replaced as ``mode`` says."""

    def __init__(self, driver, step_size: float, mode: str) -> None:
        self.driver, self.step_size, self.mode, self.last = driver, step_size, mode, None

    def command(self, step, time, yaw_rate, lateral_acceleration):
        value, rate = self.driver.command(step, time, yaw_rate, lateral_acceleration)
        if self.mode == "hold":
            return value, 0.0
        rate = 0.0 if self.last is None else (value - self.last) / self.step_size
        self.last = value
        return value, rate


def indices(model: SteeringModel, mode: str) -> dict[str, float]:
    original = master.CoSimulation.advance
    if mode != "derivatives":
        master.CoSimulation.advance = lambda sim, steps, driver: original(sim, steps, _Rates(driver, sim.step_size, mode))
    try:
        _, sine = swept_sine(model)
        _, circle = constant_radius(model)
        _, release = steer_release(model)
    finally:
        master.CoSimulation.advance = original
    return {"yaw-rate gain at 0.2 Hz, 1/s": sine.yaw_rate_gain,
            "lateral-acceleration delay at 1 Hz, s": sine.lateral_acceleration_delay,
            "steering-wheel angle gradient, deg/(m/s^2)": circle.steering_wheel_angle_gradient / DEG,
            "steering-wheel angle at 0.05 g, deg": circle.steering_wheel_angle_at_low / DEG,
            "release yaw-rate magnitude ratio": release.yaw_rate_magnitude_ratio}


def main() -> None:
    model = SteeringModel(sys.argv[1] if len(sys.argv) > 1 else default_fmu_path())
    table = {mode: indices(model, mode) for mode in MODES}
    print(f"{'index':44s} " + " ".join(f"{m:>12s}" for m in MODES) + "   derivatives vs extrapolate")
    for name in table["derivatives"]:
        values = [table[m][name] for m in MODES]
        change = 100.0 * (values[2] / values[0] - 1.0)
        print(f"{name:44s} " + " ".join(f"{v:12.7g}" for v in values) + f"   {change:+.4f} %")


if __name__ == "__main__":
    main()
