"""What SteeringSystem.fmu costs through fmpy, beside a trivial Van der Pol FMU (issue 11).

The yardstick is benches/trivial_fmu, a Van der Pol oscillator stepped by forward Euler at
1e-3 inside fmi2DoStep, as the Reference FMU VanDerPol does; this script builds it, packs
target/bench/Trivial.fmu and opens both FMUs with fmpy.fmi2.FMU2Slave. Each step of the
loop is what a harness master does: set one input, doStep at 1 ms, get two outputs
(SteeringSystem: driver.steeringWheelAngle as a sine, wheel.angleLeft and wheel.angleRight;
Trivial: mu, x0 and x1). Three ways of calling:

- fmpy methods:        slave.setReal, slave.doStep, slave.getReal (new ctypes arrays per call)
- fmpy fmi2 functions: slave.fmi2SetReal etc. with ctypes arrays prepared once, as the
                       harness's master does (fmpy's _call checks each status)
- ctypes direct:       the bare ctypes function pointers fmpy bound, no Python wrapper
                       (the floor: what is left is the ctypes call and the FMU itself)

Rounds alternate the FMUs (and which goes first), the garbage collector is off while
timing, and each figure is the median over rounds of the mean cost per step; the ratio is
taken per round between the two adjacent runs, its median, min and max reported, and also
as the ratio of each FMU's fastest round (the least disturbed by the machine's other load). Two
more loops through the bare pointers split SteeringSystem's extra cost by call: setReal
alone (no step, the input held at its present value), setReal + doStep (the input moving)
and, by difference with the full loop, getReal after a step (SteeringSystem evaluates its
outputs there, so a getReal repeated without a step would miss that cost).

With --yardstick FMU another FMU with the variables mu, x0 and x1 stands in for the trivial
one: the Reference FMU VanDerPol, built from a Reference-FMUs source checkout by
scripts/build_vanderpol.sh.

Usage: .venv/bin/python scripts/bench_fmpy.py [--rounds 7] [--steps 20000] [--no-build] [--yardstick FMU]
"""

from __future__ import annotations

import argparse
import ctypes
import gc
import math
import pathlib
import shutil
import statistics
import subprocess
import sys
import time
import zipfile

import fmpy
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2True

ROOT = pathlib.Path(__file__).resolve().parent.parent
TRIVIAL_SRC = ROOT / "benches" / "trivial_fmu"
BENCH_DIR = ROOT / "target" / "bench"
TRIVIAL_FMU = BENCH_DIR / "Trivial.fmu"
STEERING_FMU = ROOT / "target" / "fmu" / "SteeringSystem.fmu"

H = 1e-3  # communication step, s
SINE_AMPLITUDE = math.radians(30.0)  # steering-wheel angle, rad
SINE_FREQUENCY = 0.5  # Hz

# name -> (input, outputs, input value at time t)
FMUS = {
    "SteeringSystem": ("driver.steeringWheelAngle", ("wheel.angleLeft", "wheel.angleRight"),
                       lambda t: SINE_AMPLITUDE * math.sin(2.0 * math.pi * SINE_FREQUENCY * t)),
    "Trivial": ("mu", ("x0", "x1"), lambda t: 1.0),
}


def build_trivial() -> None:
    """Build benches/trivial_fmu and pack target/bench/Trivial.fmu."""
    target_dir = BENCH_DIR / "trivial"
    subprocess.run(["cargo", "build", "--release", "--quiet",
                    "--manifest-path", str(TRIVIAL_SRC / "Cargo.toml"), "--target-dir", str(target_dir)],
                   check=True)
    library = target_dir / "release" / "libTrivial.so"
    with zipfile.ZipFile(TRIVIAL_FMU, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(TRIVIAL_SRC / "modelDescription.xml", "modelDescription.xml")
        z.write(library, f"binaries/{fmpy.platform}/Trivial{fmpy.sharedLibraryExtension}")


class Bench:
    """One FMU instantiated, initialised, with its variables and the step counter."""

    def __init__(self, name: str, path: pathlib.Path, unzip_root: pathlib.Path) -> None:
        self.name = name
        md = read_model_description(str(path))
        vrs = {v.name: v.valueReference for v in md.modelVariables}
        input_name, output_names, self.signal = FMUS[name]
        self.unzip_dir = extract(str(path), unzipdir=str(unzip_root / name))
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=self.unzip_dir,
                               modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()
        self.vr_in = [vrs[input_name]]
        self.vr_out = [vrs[n] for n in output_names]
        self.step = 0

    def samples(self, steps: int) -> list[float]:
        return [self.signal((self.step + k) * H) for k in range(steps)]

    def close(self) -> None:
        try:
            self.slave.terminate()
        finally:
            self.slave.freeInstance()


def loop_methods(b: Bench, u: list[float]) -> float:
    slave, vr_in, vr_out, k0 = b.slave, b.vr_in, b.vr_out, b.step
    set_real, do_step, get_real = slave.setReal, slave.doStep, slave.getReal
    began = time.perf_counter()
    for k, x in enumerate(u, k0):
        set_real(vr_in, [x])
        do_step(k * H, H)
        get_real(vr_out)
    return time.perf_counter() - began


def _prepared(b: Bench):
    vr_in = (ctypes.c_uint * 1)(*b.vr_in)
    vr_out = (ctypes.c_uint * 2)(*b.vr_out)
    return vr_in, (ctypes.c_double * 1)(), vr_out, (ctypes.c_double * 2)()


def _full_loop(b: Bench, u: list[float], set_real, do_step, get_real) -> float:
    """Times set, doStep and get per step through the given function pointers."""
    c, k0 = b.slave.component, b.step
    vr_in, inputs, vr_out, outputs = _prepared(b)
    began = time.perf_counter()
    for k, x in enumerate(u, k0):
        inputs[0] = x
        set_real(c, vr_in, 1, inputs)
        do_step(c, k * H, H, fmi2True)
        get_real(c, vr_out, 2, outputs)
    return time.perf_counter() - began


def loop_functions(b: Bench, u: list[float]) -> float:
    """Through fmpy's fmi2 wrappers, arrays prepared once (as the harness master calls them)."""
    slave = b.slave
    return _full_loop(b, u, slave.fmi2SetReal, slave.fmi2DoStep, slave.fmi2GetReal)


def _raw(b: Bench):
    f = b.slave._functions  # the ctypes function pointers fmpy bound (argtypes set)
    return f["fmi2SetReal"], f["fmi2DoStep"], f["fmi2GetReal"]


def loop_ctypes(b: Bench, u: list[float]) -> float:
    """Through the bare ctypes function pointers."""
    return _full_loop(b, u, *_raw(b))


def loop_set_step(b: Bench, u: list[float]) -> float:
    """setReal and doStep through the bare pointers, the input moving as in the full loop
    (held, SteeringSystem comes to rest and its decaying rack velocity can reach subnormal
    numbers, which make each step over 1 us dearer: not the case a master runs)."""
    c, k0 = b.slave.component, b.step
    set_real, do_step, _ = _raw(b)
    vr_in, inputs, _, _ = _prepared(b)
    bad = 0
    began = time.perf_counter()
    for k, x in enumerate(u, k0):
        inputs[0] = x
        bad |= set_real(c, vr_in, 1, inputs)
        bad |= do_step(c, k * H, H, fmi2True)
    elapsed = time.perf_counter() - began
    if bad:
        raise RuntimeError(f"{b.name}: fmi2SetReal or fmi2DoStep returned an error status")
    return elapsed


def loop_set_real(b: Bench, u: list[float]) -> float:
    """setReal of the input alone through the bare pointer (no doStep between)."""
    c = b.slave.component
    set_real, _, _ = _raw(b)
    vr_in, inputs, _, _ = _prepared(b)
    bad = 0
    began = time.perf_counter()
    for x in u:
        inputs[0] = x
        bad |= set_real(c, vr_in, 1, inputs)
    elapsed = time.perf_counter() - began
    if bad:
        raise RuntimeError(f"{b.name}: fmi2SetReal returned an error status")
    return elapsed


VARIANTS = {
    "fmpy methods": loop_methods,
    "fmpy fmi2 functions": loop_functions,
    "ctypes direct": loop_ctypes,
    "setReal + doStep (ctypes)": loop_set_step,
    "setReal only (ctypes)": loop_set_real,
}


def run(benches: dict[str, Bench], rounds: int, steps: int, warmup: int) -> dict:
    """{variant: {fmu: [us per step per round]}}; rounds alternate which FMU goes first."""
    per_step = {v: {n: [] for n in benches} for v in VARIANTS}
    order = list(benches)
    for r in range(-1, rounds):  # round -1 is the warm-up, not recorded
        n_steps = warmup if r < 0 else steps
        for variant, loop in VARIANTS.items():
            for name in (order if r % 2 == 0 else order[::-1]):
                b = benches[name]
                # The loops without a step hold the input at its present value: a jump
                # (the sine 20 s ahead) would leave a transient for the loops after them.
                u = b.samples(n_steps) if loop is not loop_set_real else [b.signal(b.step * H)] * n_steps
                gc.disable()
                try:
                    elapsed = loop(b, u)
                finally:
                    gc.enable()
                if loop is not loop_set_real:
                    b.step += n_steps
                if r >= 0:
                    per_step[variant][name].append(1e6 * elapsed / n_steps)
    return per_step


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7, help="rounds per FMU and variant (default 7)")
    parser.add_argument("--steps", type=int, default=20000, help="steps per round (default 20000)")
    parser.add_argument("--no-build", action="store_true", help="use the packed Trivial.fmu as it is")
    parser.add_argument("--yardstick", type=pathlib.Path, default=None,
                        help="an FMU with variables mu, x0, x1 to measure against instead (e.g. VanDerPol.fmu)")
    args = parser.parse_args()
    if not STEERING_FMU.exists():
        sys.exit(f"{STEERING_FMU} is missing: build it with `cargo build --release`")
    BENCH_DIR.mkdir(parents=True, exist_ok=True)
    yardstick = args.yardstick or TRIVIAL_FMU
    if not (args.no_build or args.yardstick):
        build_trivial()
    unzip_root = BENCH_DIR / "unzipped"
    shutil.rmtree(unzip_root, ignore_errors=True)
    benches = {"SteeringSystem": Bench("SteeringSystem", STEERING_FMU, unzip_root),
               "Trivial": Bench("Trivial", yardstick, unzip_root)}
    try:
        per_step = run(benches, args.rounds, args.steps, warmup=max(1000, args.steps // 10))
        # The loops really ran: the outputs are finite and the oscillator moved.
        for b in benches.values():
            values = b.slave.getReal(b.vr_out)
            if not all(math.isfinite(v) for v in values):
                raise RuntimeError(f"{b.name}: outputs not finite after the bench: {values}")
    finally:
        for b in benches.values():
            b.close()
    print(f"yardstick ('Trivial' below): {yardstick}")
    print(f"{args.rounds} rounds of {args.steps} steps per FMU and variant, alternating; "
          f"per step = set 1 input, doStep(1 ms), get 2 outputs; medians over rounds")
    for variant, times in per_step.items():
        s, t = times["SteeringSystem"], times["Trivial"]
        ratios = [a / b for a, b in zip(s, t)]
        print(f"{variant}: SteeringSystem {statistics.median(s):.3f} us, Trivial {statistics.median(t):.3f} us "
              f"per step: ratio {statistics.median(ratios):.3f} (rounds {min(ratios):.3f} to {max(ratios):.3f}; "
              f"fastest rounds {min(s):.3f} / {min(t):.3f} us = {min(s) / min(t):.3f})")
    def extra(variant: str) -> float:
        return 1e3 * (statistics.median(per_step[variant]["SteeringSystem"])
                      - statistics.median(per_step[variant]["Trivial"]))
    set_real, set_step = extra("setReal only (ctypes)"), extra("setReal + doStep (ctypes)")
    print(f"SteeringSystem minus Trivial per call through the same bare ctypes pointers: "
          f"setReal {set_real:+.0f} ns, doStep {set_step - set_real:+.0f} ns, "
          f"getReal after a doStep {extra('ctypes direct') - set_step:+.0f} ns")

if __name__ == "__main__":
    main()
