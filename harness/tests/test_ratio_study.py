"""The ratio study against the closed form of DESIGN.md 2.1, written out here independently.

    i_u = c1 c2 / ((1 - s1^2 cos^2 theta) (1 - s2^2 sin^2(phi + alpha - psi))),
    tan phi = tan theta / c1,   theta = theta_sw + theta0

The FMU is driven in angle mode over slow ramps (ratio_study.ratio_curve) and its output
ratio.shaft is compared sample by sample and through the fluctuation measures.
"""

import math

import numpy as np
import pytest

from steering_harness.fmu import SteeringModel
from steering_harness.ratio_study import fluctuation, ratio_curve, ratio_study

BEND_1, BEND_2 = math.radians(20.0), math.radians(30.0)
HALF_TURN = (-0.5 * math.pi, 0.5 * math.pi)


def closed_form(theta_sw, phase, initial, plane=0.0, bend_1=BEND_1, bend_2=BEND_2):
    """DESIGN.md 2.1, rad in, i_u out (sin^2 has period 180 deg, so any branch of phi will do)."""
    theta = np.asarray(theta_sw) + initial
    c1, c2 = math.cos(bend_1), math.cos(bend_2)
    s1, s2 = math.sin(bend_1), math.sin(bend_2)
    with np.errstate(divide="ignore"):
        phi = np.arctan(np.tan(theta) / c1)
    return c1 * c2 / ((1.0 - s1 ** 2 * np.cos(theta) ** 2) * (1.0 - s2 ** 2 * np.sin(phi + phase - plane) ** 2))


def closed_amplitude(phase, initial):
    """(max - min)/mean over a half-turn, % (100,000 points)."""
    theta = np.linspace(0.0, math.pi, 100_001)[:-1]
    i = closed_form(theta, phase, initial)
    return 100.0 * (i.max() - i.min()) / i.mean()


@pytest.fixture(scope="module")
def model(fmu_path):
    return SteeringModel(fmu_path)


@pytest.fixture(scope="module")
def half_turns_over_phase(fmu_path, model):
    """Half-turn ramps at initial angle 60 deg for phase angles 0, 10, ..., 170 deg."""
    return {p: ratio_curve(fmu_path, phase_angle=math.radians(p), initial_angle=math.radians(60.0), span=HALF_TURN,
                           model=model) for p in range(0, 180, 10)}


def test_the_fmu_shaft_ratio_is_the_closed_form_sample_by_sample(fmu_path, model, half_turns_over_phase):
    for phase, curve in half_turns_over_phase.items():
        expected = closed_form(curve["steeringWheel.angle"], math.radians(phase), math.radians(60.0))
        assert np.max(np.abs(curve["ratio.shaft"] - expected)) < 1e-12, phase
    # the whole -360..360 deg ramp too, at a phase and initial angle off the grid
    curve = ratio_curve(fmu_path, phase_angle=math.radians(37.0), initial_angle=math.radians(113.0), model=model)
    assert curve["steeringWheel.angle"][0] == pytest.approx(-2 * math.pi, abs=1e-9)
    assert curve["steeringWheel.angle"][-1] == pytest.approx(2 * math.pi, abs=2e-3)
    expected = closed_form(curve["steeringWheel.angle"], math.radians(37.0), math.radians(113.0))
    assert np.max(np.abs(curve["ratio.shaft"] - expected)) < 1e-12


def test_amplitude_grows_with_the_phase_and_is_smallest_at_zero(half_turns_over_phase):
    amplitude = {p: fluctuation(c["steeringWheel.angle"], c["ratio.shaft"]).amplitude
                 for p, c in half_turns_over_phase.items()}
    for phase, value in amplitude.items():
        # 0.1 deg samples find the extremes to (0.1 deg)^2 of the curvature: 1e-4 relative is ample
        assert value == pytest.approx(closed_amplitude(math.radians(phase), math.radians(60.0)), rel=1e-4), phase
    rising = [amplitude[p] for p in range(0, 100, 10)]
    assert all(b > a for a, b in zip(rising, rising[1:])), rising
    assert min(amplitude, key=amplitude.get) == 0
    assert max(amplitude, key=amplitude.get) == 90
    # in phase the two joints partly cancel: 20 and 30 deg give 16.3 %, at 90 deg they add up to 41.5 %
    assert amplitude[0] == pytest.approx(16.35, abs=0.01) and amplitude[90] == pytest.approx(41.50, abs=0.01)
    # and the closed form's minimum over a fine phase grid is at zero too
    fine = {p: closed_amplitude(math.radians(p), 0.0) for p in np.arange(0.0, 180.0, 2.5)}
    assert min(fine, key=fine.get) == 0.0


def test_the_initial_angle_shifts_the_curve_without_changing_its_amplitude(fmu_path, model):
    base = 60.0
    reference = ratio_curve(fmu_path, phase_angle=0.0, initial_angle=math.radians(base), span=HALF_TURN, model=model)
    f0 = fluctuation(reference["steeringWheel.angle"], reference["ratio.shaft"])
    for initial in (0.0, 17.0, 95.0, 150.0):
        curve = ratio_curve(fmu_path, phase_angle=0.0, initial_angle=math.radians(initial), span=HALF_TURN, model=model)
        theta = curve["steeringWheel.angle"]
        # the curve is the reference curve moved along the steering-wheel angle by the change of initial angle
        shifted = closed_form(theta + math.radians(initial - base), 0.0, math.radians(base))
        assert np.max(np.abs(curve["ratio.shaft"] - shifted)) < 1e-12
        f = fluctuation(theta, curve["ratio.shaft"])
        assert f.amplitude == pytest.approx(f0.amplitude, rel=1e-4)
        assert f.second_harmonic == pytest.approx(f0.second_harmonic, rel=1e-9)
        moved = (f.peak_angle - f0.peak_angle + (initial - base) + 90.0) % 180.0 - 90.0
        assert abs(moved) < 1e-6, (initial, f.peak_angle, f0.peak_angle)


def test_fluctuation_measures_a_known_curve():
    theta = np.linspace(-math.pi, math.pi, 20_001)
    curve = 1.02 + 0.05 * np.cos(2.0 * (theta - math.radians(25.0))) + 0.01 * np.sin(4.0 * theta)
    f = fluctuation(theta, curve)
    assert f.second_harmonic == pytest.approx(100 * 0.05 / 1.02, rel=1e-9)
    assert f.peak_angle == pytest.approx(25.0, abs=1e-9)
    assert f.mean == pytest.approx(1.02, rel=1e-9)
    with pytest.raises(ValueError, match="half-turn"):
        fluctuation(theta[:100], curve[:100])


def test_torque_ratio_is_the_inverse_shaft_ratio(fmu_path, model):
    curve = ratio_curve(fmu_path, phase_angle=math.radians(30.0), initial_angle=math.radians(60.0), span=(-math.pi, math.pi),
                        rate=math.radians(2.0), kingpin_moment=-50.0, model=model)
    torque_ratio = curve["pinion.torque"] / curve["steeringWheel.torque"]
    assert np.all(curve["pinion.torque"] > 1.0)  # the gear carries the load
    # power balance of the lossless joints; c_sw omega (0.3 x 0.035 N.m) is all that is between them
    assert np.max(np.abs(torque_ratio * curve["ratio.shaft"] - 1.0)) < 3e-3
    drag = 0.3 * curve["steeringWheel.speed"]
    assert np.max(np.abs(curve["pinion.torque"] / (curve["steeringWheel.torque"] - drag) * curve["ratio.shaft"] - 1.0)) < 1e-9


def test_ratio_curve_refuses_bad_arguments(fmu_path):
    with pytest.raises(ValueError, match="span"):
        ratio_curve(fmu_path, phase_angle=0.0, initial_angle=0.0, span=(1.0, -1.0))
    with pytest.raises(ValueError, match="rate"):
        ratio_curve(fmu_path, phase_angle=0.0, initial_angle=0.0, rate=0.0)
    with pytest.raises(ValueError, match="kingpin_moment"):
        ratio_curve(fmu_path, phase_angle=0.0, initial_angle=0.0, kingpin_moment=math.nan)


def test_ratio_study_writes_its_figures_and_claims(fmu_path, tmp_path):
    summary = ratio_study(fmu_path, out=tmp_path, curve_angles=(0.0, math.radians(90.0)), summary_step=math.radians(45.0),
                          progress=False)
    for name in ("ratio_phase.png", "ratio_initial.png", "ratio_fluctuation.png", "ratio_fluctuation.csv",
                 "ratio_study.json"):
        assert (tmp_path / name).stat().st_size > 0, name
    claims = summary["claims"]
    assert claims["phase_angle_sets_the_amplitude"]["smallest_at_phase_deg"] == 0.0
    assert claims["phase_angle_sets_the_amplitude"]["largest_at_phase_deg"] == 90.0
    assert claims["initial_angle_sets_the_location"]["amplitude_spread_percent_points"] < 1e-3
    assert claims["initial_angle_sets_the_location"]["location_slope_deg_per_deg"] == pytest.approx(-1.0, abs=1e-6)
    assert claims["fmu_vs_closed_form"]["amplitude_max_difference_percent_points"] < 1e-2
    assert claims["torque_ratio_is_inverse_shaft_ratio"]["max_relative_difference_without_damping_drag"] < 1e-9
