"""Coupling-step study: which communication step keeps the released steering stable.

The harness car at 100 km/h corners steadily at 4 m/s^2 in angle mode, then lets go of the
wheel (torque mode, zero torque): the set-up of the steer release
(:func:`~steering_harness.manoeuvres.steer_release_history`), run entirely at the
communication step under test. After the release the car and the steering wheel oscillate
back to straight running (yaw rate and steering-wheel angle both return to zero); the
growth rate sigma (1/s, positive = growing) of that oscillation is fitted from successive
peaks of the yaw rate (:func:`~steering_harness.indices.oscillation_growth_rate`), with the
log decrement per cycle ``-sigma / f`` beside it. The co-simulation adds a lag of up to one
step to the loop (kingpin moments held over a step), and the lag eats the damping of the
released steering as the step grows, until the oscillation no longer decays.

The step where sigma crosses zero is found by bisection on a log scale between the two
grid steps around the crossing.
"""

from __future__ import annotations

import csv
import math
import pathlib
from dataclasses import asdict, dataclass
from typing import Sequence

import numpy as np

from . import indices as ix
from .fmu import FmuError, SteeringModel
from .manoeuvres import RELEASE_LATERAL_ACCELERATION, RELEASE_SPEED, steer_release_history
from .master import MAX_STEP_SIZE
from .vehicle import Vehicle

COUPLING_STEPS = tuple(float(h) for h in np.geomspace(5e-4, MAX_STEP_SIZE, 12))
"""Default communication steps, s: 0.5 ms to the master's limit, log-spaced."""
AFTER_RELEASE = 6.0
"""Simulated time after the release, s."""
BISECTIONS = 6
"""Halvings of the log-interval around the stability limit (6: within 1.1 % on a factor of 2)."""


@dataclass(frozen=True)
class CouplingStepPoint:
    """The released oscillation at one communication step."""

    step_size: float
    """Communication step, s."""
    growth_rate: float
    """sigma of the yaw-rate oscillation after the release, 1/s (positive: growing; NaN: no fit)."""
    log_decrement: float
    """Logarithmic decrement per cycle, -sigma / f, 1 (negative: growing)."""
    frequency: float
    """Frequency of the oscillation, Hz."""
    peaks: int
    """Peaks in the fit."""
    status: str
    """'decays', 'grows' (sigma >= 0) or 'discarded' (the FMU refused a step: it diverged)."""

    @property
    def stable(self) -> bool:
        return self.status == "decays"


def coupling_step_point(fmu_path, step_size: float, *, speed: float = RELEASE_SPEED,
                        lateral_acceleration: float = RELEASE_LATERAL_ACCELERATION,
                        after_release: float = AFTER_RELEASE, settle_time: float = 5.0,
                        hold_time: float = 2.0, steering_parameters=None, vehicle: Vehicle = Vehicle()) -> CouplingStepPoint:
    """Runs the release at ``step_size`` (s) and fits the growth rate of its oscillation."""
    try:
        history, release_time = steer_release_history(
            fmu_path, speed=speed, lateral_acceleration=lateral_acceleration, settle_time=settle_time,
            hold_time=hold_time, after_release=after_release, step_size=step_size,
            steering_parameters=steering_parameters, vehicle=vehicle)
    except FmuError:
        return CouplingStepPoint(step_size, math.inf, -math.inf, math.nan, 0, "discarded")
    free = history[history["time"] >= release_time - 1e-9]
    sigma, frequency, peaks = ix.oscillation_growth_rate(free["time"], free["vehicle.yawRate"])
    return CouplingStepPoint(step_size, sigma, -sigma / frequency, frequency, peaks,
                             "decays" if sigma < 0.0 else "grows")


def stability_limit(fmu_path, points: Sequence[CouplingStepPoint], *, bisections: int = BISECTIONS,
                    **keywords) -> tuple[float, list[CouplingStepPoint]]:
    """The step (s) where the released oscillation stops decaying, and the extra points run.

    Bisects (geometric means) between the last stable grid step and the first unstable one
    after it; NaN when the grid has no such pair.
    """
    ordered = sorted(points, key=lambda p: p.step_size)
    for below, above in zip(ordered[:-1], ordered[1:]):
        if below.stable and not above.stable:
            break
    else:
        return math.nan, []
    low, high, extra = below.step_size, above.step_size, []
    for _ in range(bisections):
        middle = math.sqrt(low * high)
        point = coupling_step_point(fmu_path, middle, **keywords)
        extra.append(point)
        low, high = (middle, high) if point.stable else (low, middle)
    return math.sqrt(low * high), extra


def coupling_step_study(fmu_path, steps: Sequence[float] = COUPLING_STEPS, *, bisections: int = BISECTIONS,
                        **keywords) -> tuple[list[CouplingStepPoint], float]:
    """The released oscillation over ``steps`` (s): ``(points sorted by step, stability limit s)``."""
    for h in steps:
        if not (isinstance(h, (int, float)) and 0.0 < h <= MAX_STEP_SIZE):
            raise ValueError(f"step {h!r} s is refused: the coupling steps must lie in (0, {MAX_STEP_SIZE}] s")
    model = SteeringModel.of(fmu_path)  # opened once for every step
    points = [coupling_step_point(model, float(h), **keywords) for h in steps]
    limit, extra = stability_limit(model, points, bisections=bisections, **keywords)
    return sorted(points + extra, key=lambda p: p.step_size), limit


def write_csv(points: Sequence[CouplingStepPoint], path) -> None:
    """One row per step: step_size (s), growth_rate (1/s), log_decrement, frequency (Hz), peaks, status."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(asdict(points[0])) if points else ["step_size"]
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=names)
        writer.writeheader()
        for point in points:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in asdict(point).items()})
