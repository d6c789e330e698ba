"""Coupling-step study: the released oscillation decays at a short communication step and
not at the master's longest one (DESIGN.md section 4, issue 10)."""

import math

import numpy as np
import pytest

from steering_harness import indices as ix
from steering_harness import theory as th
from steering_harness.coupling_step import coupling_step_study
from steering_harness.manoeuvres import RELEASE_SPEED
from steering_harness.vehicle import Vehicle

SHORT = dict(settle_time=2.0, hold_time=1.0, after_release=4.0)


def test_growth_rate_of_a_known_damped_oscillation():
    t = np.arange(0.0, 6.0, 1e-3)
    sigma, frequency, peaks = ix.oscillation_growth_rate(t, np.exp(-1.5 * t) * np.sin(2 * np.pi * 1.2 * t + 0.3))
    assert sigma == pytest.approx(-1.5, rel=1e-3)
    assert frequency == pytest.approx(1.2, rel=1e-3)
    assert peaks > 10


def test_a_short_step_decays_as_the_linear_theory_says_and_the_longest_does_not(fmu_path, constants):
    """At a short step the released oscillation is the free-control steering mode of the full
    linear model (measured: -2.2165 1/s at 1.174 Hz against -2.2157 1/s at 1.1735 Hz at 0.5 ms)."""
    points, limit = coupling_step_study(fmu_path, (5e-3, 0.1), bisections=0, **SHORT)
    short, long = points
    modes = [e for e in th.free_control_eigenvalues(RELEASE_SPEED, Vehicle(), constants["default"], rigid=False)
             if e.imag > 1e-6]
    mode = max(modes, key=lambda e: e.real)
    assert short.status == "decays"
    assert short.growth_rate == pytest.approx(mode.real, rel=0.01)
    assert short.frequency == pytest.approx(mode.imag / (2 * math.pi), rel=0.01)
    assert long.status in ("grows", "discarded") and not long.growth_rate < 0.0
    assert 5e-3 < limit < 0.1


def test_a_step_above_the_masters_limit_is_refused(fmu_path):
    with pytest.raises(ValueError, match="coupling steps must lie in"):
        coupling_step_study(fmu_path, (0.2,))
