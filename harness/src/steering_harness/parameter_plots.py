"""Figures of the parameter studies: ratio curves, index maps and lines, the Pareto set (matplotlib, Agg).

As in :mod:`steering_harness.plots`: the title names what is shown and with which
parameters, every axis has its unit, every line or marker its legend entry. Angles are in
degrees. Maps and lines show one whole period (0 to 180 deg); the value at 180 deg is the
one at 0 deg (the period is checked in the findings), drawn so the map closes.
"""

from __future__ import annotations

import math

import numpy as np

from .plots import _finish, _title, plt  # the Agg backend is chosen there

ORIGINAL_STYLE = dict(marker="*", s=260, color="white", edgecolor="black", linewidth=1.2, zorder=6, clip_on=False)
RECOMMENDED_STYLE = dict(marker="D", s=90, color="gold", edgecolor="black", linewidth=1.0, zorder=6, clip_on=False)


# --- the ratio study ----------------------------------------------------------------------------------

def ratio_curves(curves: dict, neutral, path, *, vary: str, fixed: float, setup: str) -> None:
    """Front-wheel angle, its difference from ideal joints, the overall ratio and T_pinion/T_sw over theta_sw."""
    fig, axes = plt.subplots(4, 1, figsize=(10, 13), sharex=True)
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(curves)))
    other = "initial" if vary == "phase" else "phase"
    for (angle, c), colour in zip(curves.items(), colours):
        sw = np.degrees(c["steeringWheel.angle"])
        label = f"{vary} angle {angle:g} deg"
        axes[0].plot(sw, np.degrees(c["wheel.angleMean"]), color=colour, lw=1.2, label=label)
        reference = np.interp(c["steeringWheel.angle"], neutral["steeringWheel.angle"], neutral["wheel.angleMean"])
        axes[1].plot(sw, np.degrees(c["wheel.angleMean"] - reference), color=colour, lw=1.2, label=label)
        axes[2].plot(sw, c["ratio.overall"], color=colour, lw=1.2, label=label)
        axes[3].plot(sw, 1.0 / c["ratio.shaft"], color=colour, lw=1.2, label=label)
    axes[2].plot(np.degrees(neutral["steeringWheel.angle"]), neutral["ratio.overall"], color="0.5", ls="--", lw=1.0,
                 label="ideal joints (bend angles 0)")
    axes[0].set_ylabel("mean front-wheel angle [deg]")
    axes[1].set_ylabel("front-wheel angle minus\nideal joints' [deg]")
    axes[2].set_ylabel("overall ratio d$\\theta_{sw}$/d$\\delta_m$ [-]")
    axes[3].set_ylabel("T$_{pinion}$/T$_{sw}$ = 1/i$_u$ [-]\n(quasi-static, lossless)")
    axes[3].set_xlabel("steering-wheel angle [deg]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.set_xticks(np.arange(-360, 361, 90))
    axes[0].legend(loc="upper left", fontsize=8, ncol=2)
    axes[2].legend(loc="best", fontsize=8, ncol=2)
    _title(axes[0], f"Steering ratio over the steering-wheel angle for several {vary} angles ({other} angle {fixed:g} deg)",
           setup)
    _finish(fig, path)


def _broken_at_wraps(x, y):
    """A line of an angle in (-90, 90] with NaN where it wraps round, so no line crosses the plot."""
    xs, ys = [x[0]], [y[0]]
    for a, b, ya, yb in zip(x[:-1], x[1:], y[:-1], y[1:]):
        if abs(yb - ya) > 90.0:
            xs.append(0.5 * (a + b))
            ys.append(math.nan)
        xs.append(b)
        ys.append(yb)
    return xs, ys


def ratio_fluctuation(over_phase, over_initial, closed_phase, closed_initial, loaded, path, *,
                      original: tuple[float, float], setup: str, damping: float, moment: float,
                      rate_deg_per_s: float) -> None:
    """Amplitude and location of the i_u fluctuation over the phase and initial angles; the torque check."""
    fig, axes = plt.subplots(3, 1, figsize=(10, 12))
    ax = axes[0]
    for rows, closed, colour, what in ((over_phase, closed_phase, "C0", "phase"),
                                       (over_initial, closed_initial, "C1", "initial")):
        x = [getattr(r, f"{what}_angle") for r in rows]
        fixed = f"initial {original[1]:g} deg" if what == "phase" else f"phase {original[0]:g} deg"
        ax.plot(x, [r.amplitude for r in rows], "o", color=colour, label=f"over the {what} angle ({fixed}): FMU")
        ax.plot(x, [c.amplitude for c in closed], "-", color=colour, lw=1.0, label="closed form (DESIGN.md 2.1)")
        ax.plot(x, [r.second_harmonic for r in rows], "s", color=colour, ms=4, mfc="none",
                label="2nd harmonic / mean, FMU")
    ax.set_xlabel("phase angle or initial angle [deg]")
    ax.set_ylabel("(max - min)/mean of i$_u$ [%]")
    ax.set_title("How much the shaft ratio fluctuates over a half-turn", fontsize=10)
    ax = axes[1]
    for rows, closed, colour, what in ((over_phase, closed_phase, "C0", "phase"),
                                       (over_initial, closed_initial, "C1", "initial")):
        x = [getattr(r, f"{what}_angle") for r in rows]
        ax.plot(x, [r.peak_angle for r in rows], "o", color=colour, label=f"over the {what} angle: FMU")
        ax.plot(*_broken_at_wraps(x, [c.peak_angle for c in closed]), "-", color=colour, lw=1.0, label="closed form")
    ax.set_xlabel("phase angle or initial angle [deg]")
    ax.set_ylabel("steering-wheel angle of the\nmost direct point [deg]")
    ax.set_ylim(-95, 95)
    ax.set_yticks(np.arange(-90, 91, 30))
    ax.set_title("Where it sits: the 2nd harmonic's maximum of i$_u$($\\theta_{sw}$)", fontsize=10)
    ax = axes[2]
    sw = np.degrees(loaded["steeringWheel.angle"])
    ax.plot(sw, loaded["pinion.torque"] / loaded["steeringWheel.torque"], color="k", lw=1.6,
            label="T$_{pinion}$/T$_{sw}$ from the FMU (loaded ramp)")
    ax.plot(sw, 1.0 / loaded["ratio.shaft"], color="C3", lw=1.0, ls="--", label="1/i$_u$ (power balance)")
    drag = damping * loaded["steeringWheel.speed"]
    ax.plot(sw, loaded["pinion.torque"] / (loaded["steeringWheel.torque"] - drag), color="C2", lw=0.8, ls=":",
            label="T$_{pinion}$/(T$_{sw}$ - c$_{sw}\\omega_{sw}$)")
    ax.set_xlabel("steering-wheel angle [deg]")
    ax.set_ylabel("torque ratio [-]")
    ax.set_xticks(np.arange(-360, 361, 90))
    ax.set_title(f"Torque through the joints at the original design ({original[0]:g}, {original[1]:g}) deg, "
                 f"kingpin moment {moment:g} N.m per wheel, ramp {rate_deg_per_s:g} deg/s", fontsize=10)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    fig.suptitle("Universal gearing: the phase angle sets the amplitude, the initial angle the location\n" + setup,
                 fontsize=10)
    _finish(fig, path)


# --- the sweep ----------------------------------------------------------------------------------------

def _closed(angles, z, axis):
    """Angles and values with the period closed: the 0 deg value repeated at 180 deg (if 0 is on the grid)."""
    angles = list(angles)
    if angles and angles[0] == 0.0:
        angles = angles + [180.0]
        z = np.concatenate([z, np.take(z, [0], axis=axis)], axis=axis)
    return np.array(angles), z


def index_map(table, objective, path, *, label: str, marks: dict, best, worst) -> None:
    """Filled contours of one index over initial angle (x) and phase angle (y), designs marked."""
    index = objective.index
    z = table.grid(index)
    phases, z = _closed(table.phases, z, axis=0)
    initials, z = _closed(table.initials, z, axis=1)
    fig, ax = plt.subplots(figsize=(8.5, 7))
    if len(phases) >= 2 and len(initials) >= 2:
        filled = ax.contourf(initials, phases, z, levels=14, cmap="viridis")
        ax.contour(initials, phases, z, levels=filled.levels, colors="k", linewidths=0.4, alpha=0.5)
        bar = fig.colorbar(filled, ax=ax)
        bar.set_label(f"{label} [{table.unit(index)}]")
    grid_i, grid_p = np.meshgrid(table.initials, table.phases)
    ax.plot(grid_i.ravel(), grid_p.ravel(), ".", color="0.8", ms=3, label="grid points")
    pareto = marks.get("pareto") or []
    if pareto:
        ax.scatter([d[1] for d in pareto], [d[0] for d in pareto], marker="o", s=40, facecolor="none",
                   edgecolor="#ff3cff", linewidth=1.2, label="Pareto set (weighted indices)", zorder=5)
    ax.scatter([best[1]], [best[0]], marker="^", s=120, color="C2", edgecolor="k", zorder=6,
               label=f"best of this index ({best[0]:g}, {best[1]:g})")
    ax.scatter([worst[1]], [worst[0]], marker="v", s=120, color="C3", edgecolor="k", zorder=6,
               label=f"worst ({worst[0]:g}, {worst[1]:g})")
    o, r = marks["original"], marks["recommended"]
    ax.scatter([o[1]], [o[0]], label=f"original design ({o[0]:g}, {o[1]:g})", **ORIGINAL_STYLE)
    ax.scatter([r[1]], [r[0]], label=f"recommended ({r[0]:g}, {r[1]:g})", **RECOMMENDED_STYLE)
    ax.set_xlim(0, 180)
    ax.set_ylim(0, 180)
    ax.set_xticks(np.arange(0, 181, 30))
    ax.set_yticks(np.arange(0, 181, 30))
    ax.set_xlabel("initial angle $\\theta_0$ [deg]")
    ax.set_ylabel("phase angle $\\alpha$ [deg]")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8)
    ax.set_title(f"{label} ({objective.wording}, weight {objective.weight:g})\nover the phase and initial angles of "
                 f"the universal gearing (designs as (phase, initial) deg)", fontsize=10)
    _finish(fig, path)


def index_lines(table, chosen, path, *, fixed: str, labels: dict, most: int = 4) -> None:
    """Each index over one angle at a few fixed values of the other; the original design's line bold."""
    original = table.original
    if fixed == "phase":
        fixed_values, along, pick = table.phases, table.initials, (lambda f, a: (f, a))
        fixed_original, along_original = original[0], original[1]
        xlabel, what = "initial angle $\\theta_0$ [deg]", "phase angle"
    else:
        fixed_values, along, pick = table.initials, table.phases, (lambda f, a: (a, f))
        fixed_original, along_original = original[1], original[0]
        xlabel, what = "phase angle $\\alpha$ [deg]", "initial angle"
    step = max(1, len(fixed_values) // most)
    shown = [fixed_original] + [v for v in fixed_values[::step] if v != fixed_original][: most - 1]
    columns = 2
    rows = int(math.ceil(len(chosen) / columns))
    fig, axes = plt.subplots(rows, columns, figsize=(12, 3.4 * rows), squeeze=False)
    colours = ["k"] + [f"C{k}" for k in range(len(shown))]
    for ax, objective in zip(axes.ravel(), chosen):
        index = objective.index
        for value, colour in zip(shown, colours):
            xs = sorted({a for a in along} | ({along_original} if value == fixed_original else set()))
            points = [(x, pick(value, x)) for x in xs if (round(pick(value, x)[0], 9), round(pick(value, x)[1], 9))
                      in table.by_design]
            if not points:
                continue
            x = [p[0] for p in points]
            y = [table.value(*p[1], index) for p in points]
            if x[0] == 0.0:
                x, y = x + [180.0], y + [y[0]]
            bold = value == fixed_original
            ax.plot(x, y, "o-" if bold else ".-", color=colour, lw=1.8 if bold else 0.9, ms=4,
                    label=f"{what} {value:g} deg" + (" (original)" if bold else ""))
        ax.scatter([along_original], [table.value(*original, index)], label="original design", **{**ORIGINAL_STYLE, "s": 160})
        ax.set_title(f"{labels.get(index, index)} ({objective.wording})", fontsize=9)
        ax.set_ylabel(f"[{table.unit(index)}]")
        ax.set_xlabel(xlabel)
        ax.set_xlim(0, 180)
        ax.set_xticks(np.arange(0, 181, 30))
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    for ax in axes.ravel()[len(chosen):]:
        ax.set_visible(False)
    fig.suptitle(f"The study's indices at fixed {what}s (original design: phase {original[0]:g} deg, initial "
                 f"{original[1]:g} deg)", fontsize=11)
    _finish(fig, path)


def pareto_pairs(values: dict, active, mask, recommended: int, original: int, path, *, labels: dict, units: dict) -> None:
    """Every pair of the weighted indices over the designs: all designs, the Pareto set, original, recommended."""
    pairs = [(a, b) for k, a in enumerate(active) for b in active[k + 1:]]
    if not pairs:
        pairs = [(active[0], active[0])]
    columns = min(3, len(pairs))
    rows = int(math.ceil(len(pairs) / columns))
    fig, axes = plt.subplots(rows, columns, figsize=(5.2 * columns, 4.6 * rows), squeeze=False)
    mask = np.asarray(mask, dtype=bool)
    for ax, (a, b) in zip(axes.ravel(), pairs):
        x, y = values[a.index], values[b.index]
        ax.plot(x[~mask], y[~mask], ".", color="0.6", ms=5, label="dominated designs")
        ax.plot(x[mask], y[mask], "o", color="C3", ms=5, mfc="none", label="Pareto set")
        ax.scatter([x[original]], [y[original]], label="original design", **{**ORIGINAL_STYLE, "s": 180})
        ax.scatter([x[recommended]], [y[recommended]], label="recommended", **RECOMMENDED_STYLE)
        ax.set_xlabel(f"{labels.get(a.index, a.index)} [{units[a.index]}]\n({a.wording})", fontsize=8)
        ax.set_ylabel(f"{labels.get(b.index, b.index)} [{units[b.index]}]\n({b.wording})", fontsize=8)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    for ax in axes.ravel()[len(pairs):]:
        ax.set_visible(False)
    fig.suptitle(f"Pareto set over the weighted indices: {int(mask.sum())} of {mask.size} designs", fontsize=11)
    _finish(fig, path)
