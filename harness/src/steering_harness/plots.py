"""Figures of the study, drawn with matplotlib's Agg backend (files only, no display).

Each figure says what it shows without the code: the manoeuvre and its parameters in
the title, units on every axis, a legend for every line, the indices marked where they
are read off. The histories and indices arrive in SI; the figures show km/h and degrees
(:mod:`steering_harness.units`).
"""

from __future__ import annotations

import math
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

from .units import DEG, GRAVITY, to_kmh  # noqa: E402

FIGURE_DPI = 110


def _title(ax, headline: str, setup: str, **kwargs) -> None:
    """Headline over the set-up, wrapped to the figure's width."""
    ax.set_title(headline + "\n" + "\n".join(textwrap.wrap(setup, 120)), fontsize=10, **kwargs)


def _finish(fig, path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=FIGURE_DPI)
    plt.close(fig)


def swept_sine_time(history, indices, path, *, setup: str, sweep=None) -> None:
    """Steering input and the car's responses over time during the swept sine."""
    t = history["time"]
    fig, axes = plt.subplots(4, 1, figsize=(11, 10), sharex=True)
    axes[0].plot(t, np.degrees(history["steeringWheel.angle"]), color="C0", lw=0.8, label="steering-wheel angle")
    axes[0].set_ylabel("steering-wheel angle [deg]")
    twin = axes[0].twinx()
    twin.set_ylabel("input frequency [Hz]", color="C3")
    axes[1].plot(t, np.degrees(history["wheel.angleLeft"]), color="C1", lw=0.8, label="left wheel")
    axes[1].plot(t, np.degrees(history["wheel.angleRight"]), color="C2", lw=0.8, label="right wheel")
    axes[1].set_ylabel("road-wheel angle [deg]")
    axes[2].plot(t, np.degrees(history["vehicle.yawRate"]), color="C4", lw=0.8, label="yaw rate")
    axes[2].set_ylabel("yaw rate [deg/s]")
    axes[3].plot(t, history["vehicle.lateralAcceleration"], color="C5", lw=0.8, label="lateral acceleration")
    axes[3].set_ylabel("lateral acceleration [m/s$^2$]")
    axes[3].set_xlabel("time [s]")
    if sweep is not None:
        twin.plot(t, sweep.frequency(t), color="C3", lw=1.0, ls="--", label="input frequency")
        twin.legend(loc="upper right")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left")
    _title(axes[0], f"Swept sine at {to_kmh(indices.speed):.0f} km/h, steering-wheel amplitude {indices.amplitude / DEG:.0f} deg, "
                    f"{indices.frequency_low:g}-{indices.frequency_high:g} Hz", setup)
    _finish(fig, path)


def swept_sine_frequency_response(indices, path, *, setup: str, theory: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]] | None = None) -> None:
    """Yaw-rate and lateral-acceleration gain and phase over frequency, with coherence and theory."""
    c, coh = indices.curve, indices.coherence
    f = c["frequency"]
    fig, axes = plt.subplots(4, 1, figsize=(10, 12), sharex=True)
    axes[0].plot(f, c["yawRateGain"], color="k", lw=1.6, label="co-simulation (H1 estimate)")
    axes[1].plot(f, c["lateralAccelerationGain"] * DEG, color="k", lw=1.6, label="co-simulation (H1 estimate)")
    axes[2].plot(f, c["yawRatePhase"] / DEG, color="C4", lw=1.6, label="yaw rate, co-simulation")
    axes[2].plot(f, c["lateralAccelerationPhase"] / DEG, color="C5", lw=1.6, label="lateral acceleration, co-simulation")
    styles = {"rigid steering, on-centre ratio": ":", "gear compliance as C_f,eff": "--",
              "full linear steering model": "-."}
    for label, (ft, h_r, h_ay) in (theory or {}).items():
        ls = styles.get(label, "--")
        axes[0].plot(ft, np.abs(h_r), color="C0", ls=ls, lw=1.1, label=f"theory: {label}")
        axes[1].plot(ft, np.abs(h_ay) * DEG, color="C0", ls=ls, lw=1.1, label=f"theory: {label}")
        axes[2].plot(ft, np.degrees(np.unwrap(np.angle(h_r))), color="C4", ls=ls, lw=1.0, alpha=0.8)
        axes[2].plot(ft, np.degrees(np.unwrap(np.angle(h_ay))), color="C5", ls=ls, lw=1.0, alpha=0.8,
                     label=f"theory: {label}")
    axes[0].plot([indices.gain_frequency], [indices.yaw_rate_gain], "o", color="C3",
                 label=f"index: {indices.yaw_rate_gain:.4f} 1/s at {indices.gain_frequency:g} Hz")
    axes[2].plot([indices.delay_frequency], [indices.lateral_acceleration_phase / DEG], "o", color="C3",
                 label=f"index: {indices.lateral_acceleration_phase / DEG:.2f} deg at {indices.delay_frequency:g} Hz "
                       f"(delay {1000 * indices.lateral_acceleration_delay:.1f} ms)")
    axes[3].plot(coh["frequency"], coh["yawRate"], "o-", color="C4", ms=3, label="yaw rate")
    axes[3].plot(coh["frequency"], coh["lateralAcceleration"], "s-", color="C5", ms=3, label="lateral acceleration")
    axes[3].axhline(0.9, color="C3", ls=":", label="0.9")
    axes[3].set_ylim(min(0.85, float(np.nanmin([coh["yawRate"].min(), coh["lateralAcceleration"].min()])) - 0.02), 1.01)
    axes[0].set_ylabel("yaw-rate gain r/$\\theta_{sw}$ [1/s]")
    axes[1].set_ylabel("$a_y/\\theta_{sw}$ gain [(m/s$^2$)/deg]")
    axes[2].set_ylabel("phase [deg]")
    axes[3].set_ylabel("coherence with $\\theta_{sw}$ [-]")
    axes[3].set_xlabel("frequency [Hz]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    _title(axes[0], f"Frequency response, swept sine at {to_kmh(indices.speed):.0f} km/h, amplitude "
                    f"{indices.amplitude / DEG:.0f} deg", setup)
    _finish(fig, path)


def constant_radius(history, indices, path, *, setup: str, ramp_start: float,
                    theory: dict[str, tuple[np.ndarray, np.ndarray]] | None = None) -> None:
    """Steering-wheel angle over lateral acceleration on the circle, and the radius held."""
    ramp = history[history["time"] >= ramp_start]
    ay = ramp["vehicle.lateralAcceleration"]
    sw = np.degrees(ramp["steeringWheel.angle"])
    fig, axes = plt.subplots(2, 1, figsize=(10, 9), gridspec_kw={"height_ratios": [3, 1.4]})
    ax = axes[0]
    ax.plot(ay, sw, color="k", lw=1.6, label="co-simulation")
    lo, hi = indices.gradient_low, indices.gradient_high
    inside = (ay >= lo) & (ay <= hi)
    slope, intercept = np.polyfit(ay[inside], sw[inside], 1)
    xs = np.array([lo, hi])
    ax.plot(xs, slope * xs + intercept, color="C3", lw=2.5, alpha=0.6,
            label=f"fit 0.05-0.4 g: gradient {indices.steering_wheel_angle_gradient / DEG:.3f} deg/(m/s$^2$)")
    ax.plot([lo], [indices.steering_wheel_angle_at_low / DEG], "o", color="C3",
            label=f"{indices.steering_wheel_angle_at_low / DEG:.2f} deg at 0.05 g")
    styles = {"rigid steering, on-centre ratio": ":", "gear compliance as C_f,eff": "--"}
    for label, (a, s) in (theory or {}).items():
        ax.plot(a, np.degrees(s), color="C0", ls=styles.get(label, "--"), lw=1.1, label=f"theory: {label}")
    for x in (lo, hi):
        ax.axvline(x, color="0.6", ls=":", lw=0.8)
    ax.set_xlabel("lateral acceleration [m/s$^2$]")
    ax.set_ylabel("steering-wheel angle [deg]")
    secondary = ax.secondary_xaxis("top", functions=(lambda a: a / GRAVITY, lambda g: g * GRAVITY))
    secondary.set_xlabel("lateral acceleration [g]")
    ax.legend(loc="upper left", fontsize=9)
    ax.grid(True, alpha=0.3)
    _title(ax, f"Constant radius R = {indices.radius:g} m, speed raised slowly from {to_kmh(indices.speed_low):.0f} to "
               f"{to_kmh(indices.speed_high):.0f} km/h", setup, pad=28)
    ax = axes[1]
    ax.plot(ay, 100.0 * (ramp["vehicle.speed"] ** 2 / ay / indices.radius - 1.0), color="C0", label="path radius V$^2$/a$_y$")
    ax.plot(ay, 100.0 * (ramp["vehicle.speed"] / ramp["vehicle.yawRate"] / indices.radius - 1.0), color="C1", label="V/r")
    ax.axhline(1.0, color="C3", ls=":", lw=0.8, label="$\\pm$1 %")
    ax.axhline(-1.0, color="C3", ls=":", lw=0.8)
    ax.set_ylim(-1.5, 1.5)
    ax.set_xlabel("lateral acceleration [m/s$^2$]")
    ax.set_ylabel("radius deviation from R [%]")
    ax.legend(loc="lower right", fontsize=9)
    ax.grid(True, alpha=0.3)
    _finish(fig, path)


def steer_release(history, indices, path, *, setup: str, before: float = 1.0) -> None:
    """Yaw rate and steering-wheel angle around the release."""
    t = history["time"] - indices.release_time
    shown = t >= -before
    fig, axes = plt.subplots(3, 1, figsize=(10, 10), sharex=True)
    axes[0].plot(t[shown], np.degrees(history["vehicle.yawRate"][shown]), color="C4", lw=1.5, label="yaw rate")
    at_release, first_peak, final = (x / DEG for x in (indices.yaw_rate_at_release, indices.yaw_rate_first_peak,
                                                       indices.yaw_rate_final))
    axes[0].plot([0.0], [at_release], "o", color="k", label=f"at release {at_release:.2f} deg/s")
    axes[0].plot([indices.time_to_first_peak], [first_peak], "v", color="C3",
                 label=f"first peak {first_peak:.2f} deg/s after {indices.time_to_first_peak:.3f} s")
    axes[0].axhline(final, color="0.4", ls="--", lw=0.9, label=f"final {final:.2f} deg/s")
    axes[0].set_ylabel("yaw rate [deg/s]")
    axes[0].text(0.98, 0.95, f"yaw-rate magnitude ratio {indices.yaw_rate_magnitude_ratio:.3f}", transform=axes[0].transAxes,
                 ha="right", va="top", fontsize=11, bbox=dict(facecolor="white", alpha=0.8, edgecolor="0.7"))
    axes[1].plot(t[shown], np.degrees(history["steeringWheel.angle"][shown]), color="C0", lw=1.5, label="steering-wheel angle")
    axes[1].plot(t[shown], np.degrees(history["wheel.angleMean"][shown]) * 10.0, color="C2", lw=1.0, ls="--",
                 label="mean road-wheel angle x 10")
    axes[1].set_ylabel("angle [deg]")
    axes[2].plot(t[shown], history["steeringWheel.torque"][shown], color="C1", lw=1.2, label="steering-wheel torque the driver applies (then 0 N.m hands off)")
    axes[2].plot(t[shown], history["vehicle.lateralAcceleration"][shown], color="C5", lw=1.2, label="lateral acceleration [m/s$^2$]")
    axes[2].set_ylabel("torque [N.m] / a$_y$ [m/s$^2$]")
    axes[2].set_xlabel("time from release [s]")
    for ax in axes:
        ax.axvline(0.0, color="k", lw=0.8, ls=":")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right" if ax is not axes[0] else "lower right", fontsize=9)
    _title(axes[0], f"Steer release at {to_kmh(indices.speed):.0f} km/h from a steady "
                    f"{indices.lateral_acceleration_at_release:.2f} m/s$^2$ (angle mode, wheel held at "
                    f"{indices.steering_wheel_angle_at_release / DEG:.1f} deg, then hands off)", setup)
    _finish(fig, path)


def coupling_step(points, limit: float, path, *, setup: str) -> None:
    """Growth rate of the released oscillation over the communication step (log x), zero line, limit marked."""
    fig, ax = plt.subplots(figsize=(9.0, 5.2))
    fitted = [p for p in points if math.isfinite(p.growth_rate)]
    h = np.array([1e3 * p.step_size for p in fitted])
    sigma = np.array([p.growth_rate for p in fitted])
    ax.semilogx(h, sigma, "o-", color="C0", label="yaw-rate oscillation after the release")
    grows = sigma >= 0.0
    if np.any(grows):
        ax.semilogx(h[grows], sigma[grows], "o", color="C3", label="not decaying (sigma >= 0)")
    ax.axhline(0.0, color="k", lw=0.8)
    if math.isfinite(limit):
        ax.axvline(1e3 * limit, color="C3", ls="--", lw=1.0, label=f"stability limit {1e3 * limit:.1f} ms")
    discarded = [1e3 * p.step_size for p in points if p.status == "discarded"]
    for x in discarded:
        ax.axvline(x, color="0.5", ls=":", lw=1.0)
    ax.set_xlabel("communication step h, ms")
    ax.set_ylabel("growth rate sigma, 1/s (positive: growing)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left", fontsize=9)
    ax.set_title("Hands-off release at 100 km/h from 4 m/s^2: growth rate of the released oscillation\n"
                 + "\n".join(textwrap.wrap(setup, 100)), fontsize=10)
    _finish(fig, path)


def weave_cross_plots(runs, path, *, setup: str) -> None:
    """Cross plots of the on-centre weave over its measured cycles: torque over a_y, angle over
    a_y, torque over angle; ``runs`` maps a label (preset) to ``(history, WeaveIndices)``."""
    fig, axes = plt.subplots(1, 3, figsize=(16, 5.8))
    first = next(iter(runs.values()))[1]
    for n, (label, (history, indices)) in enumerate(runs.items()):
        part = history[history["time"] >= indices.measured_from - 1e-9]
        ay, torque, angle = (part["vehicle.lateralAcceleration"], part["steeringWheel.torque"],
                             part["steeringWheel.angle"] / DEG)
        text = (f"{label}: {indices.torque_at_zero_ay:.2f} N.m at 0 g, {indices.torque_gradient_at_zero_ay:.2f} "
                f"N.m/(m/s$^2$), hyst. {indices.angle_hysteresis / DEG:.2f} deg")
        axes[0].plot(ay, torque, color=f"C{n}", lw=1.0, label=text)
        axes[1].plot(ay, angle, color=f"C{n}", lw=1.0, label=f"{label}: sensitivity "
                     f"{indices.steering_sensitivity * 100 * DEG:.2f} (m/s$^2$)/100 deg")
        axes[2].plot(angle, torque, color=f"C{n}", lw=1.0, label=label)
    axes[0].set_xlabel("lateral acceleration [m/s$^2$]")
    axes[0].set_ylabel("steering-wheel torque [N.m]")
    axes[1].set_xlabel("lateral acceleration [m/s$^2$]")
    axes[1].set_ylabel("steering-wheel angle [deg]")
    axes[2].set_xlabel("steering-wheel angle [deg]")
    axes[2].set_ylabel("steering-wheel torque [N.m]")
    for ax in axes:
        ax.axhline(0.0, color="k", lw=0.6)
        ax.axvline(0.0, color="k", lw=0.6)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", fontsize=7)
    fig.suptitle(f"On-centre weave (ISO 13674-1 style) at {to_kmh(first.speed):.0f} km/h, {first.frequency:g} Hz, "
                 f"sized for 2 m/s$^2$ peak lateral acceleration (measured cycles from {first.measured_from:g} s)\n"
                 + "\n".join(textwrap.wrap(setup, 160)), fontsize=10)
    _finish(fig, path)


def rotor_ripple(curves, path, *, setup: str, exclude=()) -> None:
    """The joints' ripple over the steering-wheel angle: steering-wheel torque (top) and the gear's
    force on the rack (bottom), the slow ramp (left) and the fast one (right); ``curves`` maps
    ``(preset, phase deg, motor, rate deg/s)`` to ``(angle rad, wheel ripple N.m, rack ripple N)``
    (:func:`~steering_harness.feel.rotor_ripple`). One colour per preset and phase, the motor's
    variants by line style; those in ``exclude`` are left out."""
    rates = sorted({key[3] for key in curves})
    groups = list(dict.fromkeys(key[:2] for key in curves))
    motors = [m for m in dict.fromkeys(key[2] for key in curves) if m not in exclude]
    styles = ["-", "--", ":", "-."]
    fig, axes = plt.subplots(2, len(rates), figsize=(7 * len(rates), 8.5), sharex=True, squeeze=False)
    for (preset, phase, motor, rate), (angle, wheel, rack) in curves.items():
        if motor in exclude:
            continue
        column = rates.index(rate)
        colour = f"C{groups.index((preset, phase))}"
        style = styles[motors.index(motor) % len(styles)]
        label = f"{preset}, phase {phase:g} deg, {motor}"
        axes[0, column].plot(angle / DEG, wheel, color=colour, ls=style, lw=1.0,
                             label=f"{label}: {np.ptp(wheel):.3g} N.m")
        axes[1, column].plot(angle / DEG, rack, color=colour, ls=style, lw=1.0, label=f"{label}: {np.ptp(rack):.3g} N")
    for column, rate in enumerate(rates):
        axes[0, column].set_title(f"ramp at {rate:g} deg/s", fontsize=10)
        axes[0, column].set_ylabel("steering-wheel torque ripple [N.m]")
        axes[1, column].set_ylabel("ripple of the gear's force on the rack [N]")
        axes[1, column].set_xlabel("steering-wheel angle [deg]")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", fontsize=6)
    fig.suptitle("Torque ripple of the Cardan joints with the assist motor's rotor in the loop (solid) and without "
                 "its inertia (dashed): column against pinion assist, two phase angles\n"
                 + "\n".join(textwrap.wrap(setup, 160)), fontsize=10)
    _finish(fig, path)


def free_control_release(runs, rows, path, *, setup: str) -> None:
    """Released steering: the steering-wheel angle over time, simulated (solid) and the full linear
    model's response from the same start (dashed), one panel per assist location; ``runs`` maps a
    case to ``(time s, simulated angle rad, linear angle rad)``, ``rows`` are
    :func:`~steering_harness.feel.free_control_study`'s."""
    by_case = {r["case"]: r for r in rows}
    panels = list(dict.fromkeys(case.split(",")[0] for case in runs))
    fig, axes = plt.subplots(len(panels), 1, figsize=(11, 3.2 * len(panels) + 1), sharex=True, squeeze=False)
    counters = {}
    for case, (t, simulated, linear) in runs.items():
        panel = panels.index(case.split(",")[0])
        ax = axes[panel, 0]
        n = counters.setdefault(panel, 0)
        counters[panel] += 1
        r = by_case[case]
        ax.plot(t, simulated / DEG, color=f"C{n}", lw=1.2,
                label=f"{case}: simulated {r['simulated_frequency_Hz']:.3f} Hz, zeta {r['simulated_damping_ratio']:.3f}")
        ax.plot(t, linear / DEG, color=f"C{n}", lw=1.0, ls="--",
                label=f"full linear model {r['full_frequency_Hz']:.3f} Hz, zeta {r['full_damping_ratio']:.3f}; "
                      f"rigid {r['rigid_frequency_Hz']:.3f} Hz, zeta {r['rigid_damping_ratio']:.3f}")
    for ax in axes[:, 0]:
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_ylabel("steering-wheel angle [deg]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=7)
    axes[-1, 0].set_xlabel("time from letting go [s]")
    axes[-1, 0].set_xlim(0.0, min(5.0, max(t[-1] for t, _, _ in runs.values())))
    _title(axes[0, 0], "Free control: the released steering wheel, simulated (solid) and the full linear model "
                       "(dashed);\nthe EPS with the assist motor's rotor, without its inertia, without it", setup)
    _finish(fig, path)


def returnability(runs, path, *, setup: str, band: float = 15.0 * DEG, check_time: float = 3.0) -> None:
    """The released steering wheel coming back at low speed: angle and torque over the time from
    the release; ``runs`` maps a label (preset) to ``(history, ReturnabilityIndices)``."""
    fig, axes = plt.subplots(2, 1, figsize=(11, 8), sharex=True, gridspec_kw={"height_ratios": [2.2, 1]})
    first = next(iter(runs.values()))[1]
    for n, (label, (history, indices)) in enumerate(runs.items()):
        t = history["time"] - indices.release_time
        back = ("not within 15 deg" if math.isnan(indices.time_to_band) else
                f"within 15 deg after {indices.time_to_band:.2f} s")
        axes[0].plot(t, np.degrees(history["steeringWheel.angle"]), color=f"C{n}", lw=1.2,
                     label=f"{label}: {indices.angle_after_check_time / DEG:.1f} deg at 3 s, {back}, "
                           f"stops at {indices.residual_angle / DEG:.1f} deg")
        axes[1].plot(t, history["steeringWheel.torque"], color=f"C{n}", lw=1.0, label=label)
    axes[0].axhspan(-band / DEG, band / DEG, color="C2", alpha=0.12, label="within 15 deg of centre")
    axes[0].axvline(check_time, color="k", ls=":", lw=0.8)
    axes[0].axvline(0.0, color="k", lw=0.6)
    axes[0].set_ylabel("steering-wheel angle [deg]")
    axes[1].set_ylabel("steering-wheel torque [N.m]")
    axes[1].set_xlabel("time from the release [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    _title(axes[0], f"Returnability at {to_kmh(first.speed):.0f} km/h: steering wheel held at "
                    f"{first.angle_at_release / DEG:.0f} deg, then let go (0 N.m); target: within 15 deg in 3 s", setup)
    _finish(fig, path)


def parking(runs, path, *, setup: str) -> None:
    """Parking effort at standstill: steering-wheel torque and rack force over the steering-wheel
    angle from centre to full lock; ``runs`` maps a label (preset) to ``(history, ParkingIndices)``."""
    with_motor = any("motor.torque" in history.dtype.names for history, _ in runs.values())
    fig, axes = plt.subplots(3 if with_motor else 2, 1, figsize=(11, 11 if with_motor else 8), sharex=True)
    first = next(iter(runs.values()))[1]
    for n, (label, (history, indices)) in enumerate(runs.items()):
        angle = np.degrees(history["steeringWheel.angle"])
        axes[0].plot(angle, history["steeringWheel.torque"], color=f"C{n}", lw=1.2,
                     label=f"{label}: peak {indices.peak_torque:.1f} N.m, {indices.torque_at_half_lock:.1f} N.m at half lock")
        axes[1].plot(angle, 1e-3 * history["rack.force"], color=f"C{n}", lw=1.2, label=label)
        if with_motor and "motor.torque" in history.dtype.names:
            axes[2].plot(angle, history["motor.torque"], color=f"C{n}", lw=1.2, label=label)
    axes[0].axhline(6.0, color="C3", ls=":", lw=0.9, label="target with EPS: under 6 N.m")
    axes[0].axvline(0.5 * first.full_lock_angle / DEG, color="k", ls=":", lw=0.8)
    axes[0].set_ylabel("steering-wheel torque [N.m]")
    axes[1].set_ylabel("rack force [kN]")
    if with_motor:
        axes[2].set_ylabel("motor torque [N.m]")
    axes[-1].set_xlabel("steering-wheel angle [deg]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", fontsize=8)
    _title(axes[0], f"Parking effort at standstill: centre to full lock ({first.full_lock_angle / DEG:.0f} deg) at "
                    f"{first.steer_rate / DEG:.0f} deg/s", setup)
    _finish(fig, path)


def step_steer(history, indices, path, *, setup: str) -> None:
    """The step steer's input and the car's yaw rate and lateral acceleration over time."""
    t = history["time"] - indices.step_time
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    axes[0].plot(t, np.degrees(history["steeringWheel.angle"]), color="C0", label="steering-wheel angle")
    axes[0].set_ylabel("steering-wheel angle [deg]")
    twin = axes[0].twinx()
    twin.plot(t, history["steeringWheel.torque"], color="C3", lw=0.9, label="steering-wheel torque")
    twin.set_ylabel("steering-wheel torque [N.m]", color="C3")
    twin.legend(loc="lower right", fontsize=8)
    axes[1].plot(t, np.degrees(history["vehicle.yawRate"]), color="C4",
                 label=f"yaw rate: steady {indices.yaw_rate / DEG:.3f} deg/s, rise {indices.yaw_rate_rise_time:.3f} s, "
                       f"overshoot {100 * indices.yaw_rate_overshoot:.1f} %")
    axes[1].axhline(indices.yaw_rate / DEG, color="C4", ls=":", lw=0.8)
    axes[1].set_ylabel("yaw rate [deg/s]")
    axes[2].plot(t, history["vehicle.lateralAcceleration"], color="C5",
                 label=f"lateral acceleration: steady {indices.lateral_acceleration:.4f} m/s$^2$")
    axes[2].set_ylabel("lateral acceleration [m/s$^2$]")
    axes[2].set_xlabel("time from the step [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", fontsize=8)
    _title(axes[0], f"Step steer at {to_kmh(indices.speed):.0f} km/h to {indices.steering_wheel_angle / DEG:.2f} deg "
                    f"(ramp centred on t = 0)", setup)
    _finish(fig, path)


def clutch_closure(runs, path, *, setup: str, before: float = 1.0) -> None:
    """The clutch closing mid-turn in steer-by-wire: yaw rate, steering-wheel torque and angle and
    the mean wheel angle around the closure, one column per driver; ``runs`` maps ``(preset,
    driver)`` to ``(history, ClutchClosureIndices)``."""
    drivers = list(dict.fromkeys(driver for _, driver in runs))
    presets = list(dict.fromkeys(preset for preset, _ in runs))
    fig, axes = plt.subplots(4, len(drivers), figsize=(7 * len(drivers), 12), sharex=True, squeeze=False)
    for column, driver in enumerate(drivers):
        for n, preset in enumerate(presets):
            if (preset, driver) not in runs:
                continue
            history, ind = runs[(preset, driver)]
            t = history["time"] - ind.closing_time
            shown = t >= -before
            t = t[shown]
            h = history[shown]
            axes[0, column].plot(t, np.degrees(h["vehicle.yawRate"] - ind.yaw_rate_before), color=f"C{n}", lw=1.1,
                                 label=f"{preset}: peak {ind.yaw_rate_peak_change / DEG:+.3f} deg/s "
                                       f"({100 * ind.yaw_rate_peak_change_relative:+.1f} %), settled {ind.settle_time:.2f} s")
            axes[1, column].plot(t, h["steeringWheel.torque"], color=f"C{n}", lw=1.1,
                                 label=f"{preset}: {ind.steering_wheel_torque_before:.2f} N.m before, peak "
                                       f"{ind.steering_wheel_torque_peak:.2f} N.m")
            axes[2, column].plot(t, np.degrees(h["steeringWheel.angle"]), color=f"C{n}", lw=1.1, label=preset)
            axes[3, column].plot(t, np.degrees(h["wheel.angleMean"]), color=f"C{n}", lw=1.1,
                                 label=f"{preset}: {np.degrees(ind.wheel_angle_step_at_closing):.2g} deg in the closing step")
        axes[0, column].set_ylabel("yaw rate less its value before [deg/s]")
        axes[1, column].set_ylabel("steering-wheel torque [N.m]")
        axes[2, column].set_ylabel("steering-wheel angle [deg]")
        axes[3, column].set_ylabel("mean wheel angle [deg]")
        axes[3, column].set_xlabel("time from the clutch's closing [s]")
        for ax in axes[:, column]:
            ax.axvline(0.0, color="k", lw=0.6)
            ax.grid(True, alpha=0.3)
            ax.legend(loc="best", fontsize=7)
        _title(axes[0, column], f"Clutch closing mid-turn, the driver: {driver}", setup)
    _finish(fig, path)
