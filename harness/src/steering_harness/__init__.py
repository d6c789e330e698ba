"""steering_harness: the manoeuvre harness of the steering-system FMU, driven through fmpy.

A 2-DOF single-track car closes the loop around ``SteeringSystem.fmu``; three manoeuvres
(swept sine, constant radius, steer release) give the study's handling indices; the
linear theory cross-checks them. Modules, top down:

- :mod:`~steering_harness.study`       the study directory (figures, tables, README)
- :mod:`~steering_harness.manoeuvres`  the manoeuvres, each returning (history, indices)
- :mod:`~steering_harness.drivers`     open-loop sweep, constant-radius and hold-then-release drivers
- :mod:`~steering_harness.master`      the co-simulation loop (fmpy FMU2Slave, ctypes arrays prepared once)
- :mod:`~steering_harness.vehicle`     the single-track car and its exact discretisation
- :mod:`~steering_harness.fmu`         opening and checking the .fmu, value references by name
- :mod:`~steering_harness.indices`     H1 estimate, coherence, gradients, peaks
- :mod:`~steering_harness.theory`      the linear theory (stability factor, compliance, transfer functions, free control)
- :mod:`~steering_harness.plots`       matplotlib (Agg) figures
- :mod:`~steering_harness.cli`         ``python -m steering_harness ...``
"""

from .fmu import ANGLE_MODE, TORQUE_MODE, FmuError, SteeringInstance, SteeringModel, read_steering_constants
from .manoeuvres import (ConstantRadiusIndices, ReleasedSteeringIndices, SteerReleaseIndices, SweptSineIndices,
                         constant_radius, released_steering, steer_release, swept_sine)
from .master import CoSimulation
from .study import study
from .theory import SteeringConstants
from .vehicle import Vehicle

__version__ = "0.1.0"

__all__ = [
    "ANGLE_MODE", "TORQUE_MODE", "CoSimulation", "ConstantRadiusIndices", "FmuError", "ReleasedSteeringIndices",
    "SteerReleaseIndices", "SteeringConstants", "SteeringInstance", "SteeringModel", "SweptSineIndices", "Vehicle",
    "constant_radius", "read_steering_constants", "released_steering", "steer_release", "study", "swept_sine",
]
