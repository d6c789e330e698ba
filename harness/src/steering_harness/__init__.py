"""steering_harness: the manoeuvre harness of the steering-system FMU, driven through fmpy.

A 2-DOF single-track car closes the loop around ``SteeringSystem.fmu``; three manoeuvres
(swept sine, constant radius, steer release) give the study's handling indices; the
linear theory cross-checks them; parameter studies sweep the universal gearing. SI units
throughout (km/h and degrees only at the edges, :mod:`~steering_harness.units`). Modules,
top down (each imports only from below it; ``tests/test_layering.py`` checks that):

- :mod:`~steering_harness.cli`            ``python -m steering_harness ...``
- :mod:`~steering_harness.study`          the study directory (figures, tables, README)
- :mod:`~steering_harness.sweeps`         the grid over a design space (default phase and initial angle), cache,
                                          local pool or Dask cluster
- :mod:`~steering_harness.findings`       the sweep's findings and recommendation
- :mod:`~steering_harness.worker`         what a sweep's worker runs (the FMU as bytes, opened once per process)
- :mod:`~steering_harness.design_spaces`  what a sweep varies: parameters, keys, grid, constraints, special designs
- :mod:`~steering_harness.ratio_study`, :mod:`~steering_harness.coupling_step`, :mod:`~steering_harness.pareto`
                                          the ratio study, the coupling-step study, Pareto set and weights
- :mod:`~steering_harness.plots`, :mod:`~steering_harness.parameter_plots`   matplotlib (Agg) figures
- :mod:`~steering_harness.low_speed`      returnability at 20 km/h and parking effort at standstill
- :mod:`~steering_harness.manoeuvres`     the manoeuvres, each returning (history, indices)
- :mod:`~steering_harness.master`         the co-simulation loop (the FMU's C functions, ctypes arrays prepared once)
- :mod:`~steering_harness.drivers`        open-loop sweep, constant-radius and hold-then-release drivers, with rates
- :mod:`~steering_harness.fmu`            opening and checking the .fmu, value references by name
- :mod:`~steering_harness.indices`        H1 estimate, coherence, gradients, peaks, growth rates
- :mod:`~steering_harness.theory`         the linear theory (stability factor, compliance, transfer functions, free control)
- :mod:`~steering_harness.vehicle`        the single-track car, its tyre model and its exact discretisation
- :mod:`~steering_harness.low_speed_moments`   the weight's aligning moment and the tyre's bore torque
- :mod:`~steering_harness.units`, :mod:`~steering_harness.output`   units and number formatting at the edges
"""

from .coupling_step import CouplingStepPoint, coupling_step_study
from .fmu import ANGLE_MODE, TORQUE_MODE, FmuError, SteeringInstance, SteeringModel, default_fmu_path, read_steering_constants
from .low_speed import ParkingIndices, ReturnabilityIndices, parking, returnability
from .manoeuvres import (ConstantRadiusIndices, ReleasedSteeringIndices, SteerReleaseIndices, StepSteerIndices,
                         SweptSineIndices, WeaveIndices, constant_radius, released_steering, steer_release, step_steer,
                         swept_sine, weave)
from .master import CoSimulation
from .study import study
from .theory import SteeringConstants
from .vehicle import LOW_SPEED_CAR, Vehicle

__version__ = "0.1.0"

__all__ = [
    "ANGLE_MODE", "TORQUE_MODE", "CoSimulation", "ConstantRadiusIndices", "CouplingStepPoint", "FmuError",
    "ReleasedSteeringIndices", "coupling_step_study", "default_fmu_path",
    "SteerReleaseIndices", "SteeringConstants", "SteeringInstance", "SteeringModel", "SweptSineIndices", "Vehicle",
    "constant_radius", "read_steering_constants", "released_steering", "steer_release", "study", "swept_sine",
    "WeaveIndices", "weave", "StepSteerIndices", "step_steer", "ReturnabilityIndices", "returnability",
    "ParkingIndices", "parking", "LOW_SPEED_CAR",
]
