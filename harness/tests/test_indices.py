"""Index functions on signals with known answers."""

import math

import numpy as np
import pytest
from scipy import signal

from steering_harness import indices as ix


def _second_order_response(x, rate, wn=8.0, zeta=0.4, delay_steps=0):
    system = signal.cont2discrete(([wn ** 2], [1.0, 2 * zeta * wn, wn ** 2]), 1.0 / rate, method="bilinear")
    b, a = np.squeeze(system[0]), system[1]
    y = signal.lfilter(b, a, x)
    return np.concatenate([np.zeros(delay_steps), y[:y.size - delay_steps]]), (b, a)


def test_whole_record_h1_is_exact_for_a_linear_system():
    rate = 200.0
    t = np.arange(0, 60.0, 1 / rate)
    sweep = np.where(t < 50, np.sin(2 * np.pi * (0.2 * t + 0.018 * t ** 2)), 0.0)
    y, (b, a) = _second_order_response(sweep, rate)
    f, h = ix.transfer_function_estimate(sweep, y, rate)
    _, expected = signal.freqz(b, a, worN=f, fs=rate)
    band = (f >= 0.2) & (f <= 2.0)
    np.testing.assert_allclose(h[band], expected[band], rtol=1e-6)
    assert f[1] - f[0] == pytest.approx(ix.GRID_RESOLUTION)


def test_delay_time_of_a_pure_delay():
    rate = 1000.0
    t = np.arange(0, 40.0, 1 / rate)
    x = np.where(t < 35, np.sin(2 * np.pi * (0.3 * t + 0.02 * t ** 2)), 0.0)
    steps = 50
    y = np.concatenate([np.zeros(steps), x[:-steps]])
    f, h = ix.transfer_function_estimate(x, y, rate)
    fb, phase = ix.phase(f, h, (0.3, 1.5))
    assert ix.delay_time(ix.at_frequency(fb, phase, 1.0), 1.0) == pytest.approx(steps / rate, rel=1e-6)


def test_coherence_of_a_linear_and_of_a_distorting_system():
    rate = 100.0
    t = np.arange(0, 90.0, 1 / rate)
    x = np.sin(2 * np.pi * (0.2 * t + 0.01 * t ** 2))
    linear, _ = _second_order_response(x, rate)
    f, gamma = ix.coherence_estimate(x, linear, rate, 0.2)
    band = (f >= 0.3) & (f <= 1.5)
    assert gamma[band].min() > 0.98
    f, gamma = ix.coherence_estimate(x, linear + 0.5 * linear ** 2, rate, 0.2)
    assert gamma[band].min() < 0.9  # the square makes harmonics that the input does not explain


def test_band_checks():
    ix.check_band((0.2, 2.0), 60.0, 1000.0)
    with pytest.raises(ValueError, match="frequency_band"):
        ix.check_band((0.2, 2.0), 40.0, 1000.0)  # needs 50 s
    with pytest.raises(ValueError, match="frequency_band"):
        ix.check_band((2.0, 0.2), 100.0, 1000.0)
    with pytest.raises(ValueError, match="frequency_band"):
        ix.check_band((0.2, 80.0), 100.0, 1000.0)


def test_first_peak_and_magnitude_ratio_of_a_damped_return():
    t = np.linspace(0, 10, 10001)
    sigma, w = 1.5, 6.0
    released = t >= 2.0
    tau = np.where(released, t - 2.0, 0.0)
    r = np.where(released, 8.0 * np.exp(-sigma * tau) * (np.cos(w * tau) + sigma / w * np.sin(w * tau)), 8.0)
    peak_time, peak = ix.first_peak(t, r, 2.0, 0.0)
    assert peak_time - 2.0 == pytest.approx(math.pi / w, abs=2e-3)
    expected = -8.0 * math.exp(-sigma * math.pi / w)
    assert peak == pytest.approx(expected, rel=1e-4)
    assert ix.magnitude_ratio(8.0, peak, 0.0) == pytest.approx(1 + math.exp(-sigma * math.pi / w), rel=1e-4)


def test_first_peak_of_a_monotonic_return_is_the_final_value():
    t = np.linspace(0, 5, 501)
    r = np.where(t < 1, 4.0, 4.0 * np.exp(-3 * (t - 1)))
    assert ix.first_peak(t, r, 1.0, 0.0) == (5.0, 0.0)


def test_envelope_growth_rate():
    t = np.linspace(0, 8, 8001)
    for sigma in (-0.7, 0.3):
        assert ix.envelope_growth_rate(t, np.exp(sigma * t) * np.sin(9 * t)) == pytest.approx(sigma, abs=1e-3)


def test_slope_and_local_value():
    x = np.linspace(0, 5, 501)
    y = 3.0 * x + 1.0
    assert ix.slope_between(x, y, 1.0, 4.0) == pytest.approx((3.0, 1.0))
    assert ix.local_value(x, y, 2.0, 0.1) == pytest.approx(7.0)


# --- on-centre weave ----------------------------------------------------------------------

def _synthetic_weave(cycles=4, samples_per_cycle=2000, peak=2.0, k=1.5, c=0.4, sensitivity=0.9, h=0.05):
    """A loop with known widths: torque = k a_y + c sign(da_y/dt), angle = a_y/S + (h/2) sign(da_y/dt)."""
    t = np.arange(cycles * samples_per_cycle) / samples_per_cycle  # cycles of 1 s
    ay = peak * np.sin(2 * np.pi * t + 0.1)  # phase off the samples so no sample sits on a peak
    direction = np.sign(np.cos(2 * np.pi * t + 0.1))
    return ay, k * ay + c * direction, ay / sensitivity + 0.5 * h * direction


def test_weave_indices_of_a_hand_computed_loop():
    from steering_harness.indices import weave_indices
    ay, torque, angle = _synthetic_weave()
    got = weave_indices(ay, torque, angle)
    # at a_y = 0 the torque is +c rising, -c falling: width 2c, half c
    assert got["torque_at_zero_ay"] == pytest.approx(0.4, abs=1e-9)
    assert got["torque_gradient_at_zero_ay"] == pytest.approx(1.5, rel=1e-9)
    # torque 0 at a_y = -c/k rising, +c/k falling: half width c/k
    assert got["ay_at_zero_torque"] == pytest.approx(0.4 / 1.5, rel=1e-6)
    assert got["steering_sensitivity"] == pytest.approx(0.9, rel=1e-9)
    assert got["angle_hysteresis"] == pytest.approx(0.05, abs=1e-9)
    assert got["cycles"] == 4
    assert got["peak_lateral_acceleration"] == pytest.approx(2.0, rel=1e-5)


def test_weave_indices_of_an_ellipse():
    """angle = B sin(wt + phi) over a_y = A sin(wt): width at a_y = 0 is 2 B sin(phi)."""
    from steering_harness.indices import weave_indices
    t = np.linspace(0.0, 3.0, 30001)[:-1] + 1e-4
    ay = 2.0 * np.sin(2 * np.pi * t)
    angle = 0.3 * np.sin(2 * np.pi * t + 0.2)
    got = weave_indices(ay, ay, angle)
    assert got["angle_hysteresis"] == pytest.approx(2 * 0.3 * np.sin(0.2), rel=1e-6)
    assert got["torque_at_zero_ay"] == pytest.approx(0.0, abs=1e-12)
    assert np.isnan(weave_indices(ay, ay + 5.0, angle)["ay_at_zero_torque"])  # torque never changes sign


def test_ripple_takes_out_the_trend_and_keeps_the_180_deg_ripple():
    angle = np.linspace(-np.pi, np.pi, 3601)
    trend = 3.0 + 0.8 * angle - 0.2 * angle ** 3
    wave = 0.15 * np.cos(2 * angle - 0.4)
    got, ptp = ix.ripple(angle, trend + wave)
    assert ptp == pytest.approx(0.3, rel=1e-5)  # 0.3 between the samples nearest the extremes
    assert np.max(np.abs(got - wave)) < 1e-9
