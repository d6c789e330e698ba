"""Cost per communication step of the co-simulation master, beside the bare fmpy calls.

Both loops run in the same process on the same FMU, the study's swept sine at 80 km/h
and 1 ms steps: the bare loop makes exactly the master's calls per step (fmi2SetReal of
driver input and kingpin moments, fmi2SetRealInputDerivatives of the driver input's rate, fmi2GetReal of every Real output into the record row,
fmi2DoStep, fmi2GetReal of the two wheel angles) with the same prepared ctypes arrays,
but no vehicle, no driver and no recording of vehicle columns. Rounds alternate between
the two and the best round of each is reported (the least disturbed by the machine).

Usage: python harness/bench_master.py [path/to/SteeringSystem.fmu] [--steps N] [--rounds N]
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time
from ctypes import byref, c_double, c_size_t

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent / "src"))

import numpy as np  # noqa: E402
from fmpy.fmi2 import fmi2True  # noqa: E402

from steering_harness.drivers import OpenLoop, SweptSine  # noqa: E402
from steering_harness.master import CoSimulation  # noqa: E402


def bare_calls(sim: CoSimulation, samples: list[float], start: int, steps: int) -> float:
    """The master's FMU calls alone over ``steps`` steps (the same ctypes functions, arrays and
    record offsets as its loop); returns seconds."""
    (_, _, _, component, set_real, get_real, do_step, set_derivatives, vr_inputs, inputs, vr_driver, first_order,
     rate, vr_outputs, n_outputs, vr_wheels, wheels, record, row_bytes, outputs_byte, _, _) = sim._loop_constants(sim.mode)
    one, two, three = c_size_t(1), c_size_t(2), c_size_t(3)
    h = sim.step_size
    step = c_double(h)
    began = time.perf_counter()
    for k in range(start, start + steps):
        t = k * h
        inputs[0] = samples[k]
        rate[0] = (samples[k + 1] - samples[k]) / h
        set_real(component, vr_inputs, three, inputs)
        set_derivatives(component, vr_driver, one, first_order, rate)
        get_real(component, vr_outputs, n_outputs, byref(record, k * row_bytes + outputs_byte))
        do_step(component, c_double(t), step, fmi2True)
        get_real(component, vr_wheels, two, wheels)
    elapsed = time.perf_counter() - began
    sim.step = start + steps
    return elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("fmu", nargs="?", default="target/fmu/SteeringSystem.fmu")
    parser.add_argument("--steps", type=int, default=20000, help="steps per round (default 20000)")
    parser.add_argument("--rounds", type=int, default=5, help="rounds of each loop (default 5)")
    args = parser.parse_args()
    steps, rounds = args.steps, args.rounds
    total = steps * rounds
    sweep = SweptSine()
    samples = [float(x) for x in sweep.angle(np.arange(total + 1) * 1e-3 % sweep.duration)]
    driver = OpenLoop(samples, 1e-3)
    with CoSimulation(args.fmu, speed=80 / 3.6, duration=total * 1e-3) as master, \
            CoSimulation(args.fmu, speed=80 / 3.6, duration=total * 1e-3) as bare:
        master_times, bare_times = [], []
        for n in range(rounds):
            bare_times.append(bare_calls(bare, samples, n * steps, steps))
            began = time.perf_counter()
            master.advance(steps, driver)
            master_times.append(time.perf_counter() - began)
    per_bare = 1e6 * min(bare_times) / steps
    per_master = 1e6 * min(master_times) / steps
    print(f"bare fmpy calls (setReal, setRealInputDerivatives, getReal x2, doStep): {per_bare:6.2f} us per step")
    print(f"master loop with the Python vehicle:           {per_master:6.2f} us per step")
    print(f"ratio master / bare:                           {per_master / per_bare:6.3f} (target <= 1.5)")
    print(f"({rounds} rounds of {steps} steps each, best round; medians {1e6 * np.median(bare_times) / steps:.2f} "
          f"and {1e6 * np.median(master_times) / steps:.2f} us)")


if __name__ == "__main__":
    main()
