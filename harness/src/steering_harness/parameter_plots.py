"""Figures of the parameter studies: ratio curves, index maps and lines, the Pareto set (matplotlib, Agg).

As in :mod:`steering_harness.plots`: the title names what is shown and with which
parameters, every axis has its unit, every line or marker its legend entry. The sweep's
figures draw a design space's axes in their key units (the joints' angles in degrees; see
:mod:`steering_harness.design_spaces`). Over a periodic axis maps and lines show one whole
period (the joints: 0 to 180 deg); the value at the period is the one at 0 (the period is
checked in the findings), drawn so the map closes. With more than two axes a map is a slice
through the recommended design and the lines run through the reference and the recommended
design.
"""

from __future__ import annotations

import math
from typing import Sequence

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

def _closed(angles, z, axis, period=180.0):
    """Values and map with the period closed: the value at 0 repeated at the period (if 0 is on the grid)."""
    angles = list(angles)
    if angles and angles[0] == 0.0:
        angles = angles + [period]
        z = np.concatenate([z, np.take(z, [0], axis=axis)], axis=axis)
    return np.array(angles), z


def _periodic_axis(ax, which: str, axis) -> None:
    """One whole period on ``which`` (x or y) of ``ax``, ticks at sixths (the joints: every 30 deg)."""
    limits, ticks = (ax.set_xlim, ax.set_xticks) if which == "x" else (ax.set_ylim, ax.set_yticks)
    limits(0, axis.period)
    ticks(np.arange(0, axis.period + 1, axis.period / 6.0))


def _slice_at(table, design, keep: Sequence[int]) -> tuple[tuple, str]:
    """The grid position of ``design`` on every axis but ``keep`` (its own value, else the grid's
    nearest), and a sentence saying where that is ("" for a space of two axes)."""
    space = table.space
    index, words = [], []
    for k, axis in enumerate(space.axes):
        if k in keep:
            index.append(slice(None))
            continue
        values = table.values[k]
        position = int(np.argmin([abs(v - design[k]) for v in values]))
        index.append(position)
        words.append(axis.long_text(values[position]))
    return tuple(index), ", ".join(words)


def _extent(values) -> tuple[float, float]:
    return min(values), max(values)


def _in_slice(space, design, reference, keep: Sequence[int]) -> bool:
    return all(design[k] == reference[k] for k in range(len(space.axes)) if k not in keep)


def index_map(table, objective, path, *, label: str, marks: dict, best, worst) -> None:
    """Filled contours of one index over the space's two map axes (the joints: initial angle x, phase
    angle y), designs marked; with more axes, the others at the recommended design."""
    space = table.space
    index = objective.index
    xi, yi = space.map_pair
    x_axis, y_axis = space.axes[xi], space.axes[yi]
    recommended = marks["recommended"]
    position, elsewhere = _slice_at(table, recommended, (xi, yi))
    z = table.grid(index)[position]
    if yi > xi:
        z = z.T
    here = tuple(table.values[k][p] if isinstance(p, int) else recommended[k] for k, p in enumerate(position))
    xs, ys = table.values[xi], table.values[yi]
    present = np.array([[space.key(tuple(x if k == xi else y if k == yi else here[k] for k in range(len(space.axes))))
                         in table.by_design for x in xs] for y in ys])
    if y_axis.period is not None:
        ys_drawn, z = _closed(ys, z, axis=0, period=y_axis.period)
    else:
        ys_drawn = np.array(ys)
    if x_axis.period is not None:
        xs_drawn, z = _closed(xs, z, axis=1, period=x_axis.period)
    else:
        xs_drawn = np.array(xs)
    fig, ax = plt.subplots(figsize=(8.5, 7))
    if len(ys_drawn) >= 2 and len(xs_drawn) >= 2:
        filled = ax.contourf(xs_drawn, ys_drawn, z, levels=14, cmap="viridis")
        ax.contour(xs_drawn, ys_drawn, z, levels=filled.levels, colors="k", linewidths=0.4, alpha=0.5)
        bar = fig.colorbar(filled, ax=ax)
        bar.set_label(f"{label} [{table.unit(index)}]")
    grid_x, grid_y = np.meshgrid(xs, ys)
    ax.plot(grid_x[present], grid_y[present], ".", color="0.8", ms=3, label="grid points")
    keep = (xi, yi)
    off = "" if len(space.axes) == 2 else " (off this slice)"
    bounds = [_extent(table.values[k]) if space.axes[k].period is None else (0.0, space.axes[k].period) for k in keep]

    def inside(design) -> bool:
        return all(low <= design[k] <= high for k, (low, high) in zip(keep, bounds))

    def mark(design, text, **style):
        """A design marked where it lies on the map, else only named in the legend."""
        where = ([design[xi]], [design[yi]]) if inside(design) else ([], [])
        ax.scatter(*where, label=text + ("" if inside(design) else " (outside the map)"), **style)

    pareto = [d for d in (marks.get("pareto") or []) if _in_slice(space, d, here, keep) and inside(d)]
    if pareto:
        ax.scatter([d[xi] for d in pareto], [d[yi] for d in pareto], marker="o", s=40, facecolor="none",
                   edgecolor="#ff3cff", linewidth=1.2, label="Pareto set (weighted indices)", zorder=5)
    for design, what, style in ((best, "best of this index", dict(marker="^", color="C2")),
                                (worst, "worst", dict(marker="v", color="C3"))):
        mark(design, f"{what} {space.short(design)}" + ("" if _in_slice(space, design, here, keep) else off),
             s=120, edgecolor="k", zorder=6, **style)
    o, r = marks["original"], recommended
    mark(o, f"{space.reference_role} design {space.short(o)}" + ("" if _in_slice(space, o, here, keep) else off),
         **ORIGINAL_STYLE)
    mark(r, f"recommended {space.short(r)}", **RECOMMENDED_STYLE)
    for which, axis, (low, high) in (("x", x_axis, bounds[0]), ("y", y_axis, bounds[1])):
        if axis.period is not None:
            _periodic_axis(ax, which, axis)
        else:
            pad = 0.06 * (high - low) if high > low else 0.5
            (ax.set_xlim if which == "x" else ax.set_ylim)(low - pad, high + pad)
    ax.set_xlabel(x_axis.axis_label)
    ax.set_ylabel(y_axis.axis_label)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8)
    _, title = space.map_words
    ax.set_title(f"{label} ({objective.wording}, weight {objective.weight:g})\nover {title} "
                 f"(designs as {space.tag_notation})" + (f"\nat {elsewhere} (the recommended design's)" if elsewhere else ""),
                 fontsize=10)
    _finish(fig, path)


def _line(table, template, along: int, extra=None):
    """The designs of ``template`` with axis ``along`` over its grid values (and ``extra``) that the sweep ran."""
    space = table.space
    xs = sorted(set(table.values[along]) | ({extra} if extra is not None else set()))
    designs = [tuple(x if k == along else template[k] for k in range(len(space.axes))) for x in xs]
    return [(d[along], d) for d in designs if space.key(d) in table.by_design]


def index_lines(table, chosen, path, *, along: int, labels: dict, recommended=None, most: int = 4) -> None:
    """Each index over axis ``along``. Two axes: at a few fixed values of the other, the reference's
    line bold. More axes: with the others at the reference design (bold) and at the recommended one."""
    space = table.space
    axis = space.axes[along]
    reference = table.reference
    role = space.reference_role
    if len(space.axes) == 2:
        fixed = 1 - along
        fixed_axis = space.axes[fixed]
        fixed_values = table.values[fixed]
        step = max(1, len(fixed_values) // most)
        shown = [reference[fixed]] + [v for v in fixed_values[::step] if v != reference[fixed]][: most - 1]
        families = [(tuple(v if k == fixed else reference[k] for k in range(2)),
                     f"{fixed_axis.long_text(v)}" + (f" ({role})" if v == reference[fixed] else ""), v == reference[fixed])
                    for v in shown]
        title = f"The study's indices at fixed {fixed_axis.label}s ({role} design: {space.text(reference)})"
    else:
        families = [(reference, f"the others at the {role} design", True)]
        if recommended is not None and recommended != reference:
            families.append((recommended, "the others at the recommended design", False))
        title = (f"The study's indices over the {axis.label} ({role} design {space.with_unit(reference)}"
                 + (f", recommended {space.with_unit(recommended)}" if recommended is not None else "") + ")")
    columns = 2
    rows = int(math.ceil(len(chosen) / columns))
    fig, axes = plt.subplots(rows, columns, figsize=(12, 3.4 * rows), squeeze=False)
    colours = ["k"] + [f"C{k}" for k in range(len(families))]
    for ax, objective in zip(axes.ravel(), chosen):
        index = objective.index
        for (template, text, bold), colour in zip(families, colours):
            points = _line(table, template, along, template[along] if bold else None)
            if not points:
                continue
            x = [p[0] for p in points]
            y = [table.value(p[1], index) for p in points]
            if axis.period is not None and x[0] == 0.0:
                x, y = x + [axis.period], y + [y[0]]
            ax.plot(x, y, "o-" if bold else ".-", color=colour, lw=1.8 if bold else 0.9, ms=4, label=text)
        ax.scatter([reference[along]], [table.value(reference, index)], label=f"{role} design",
                   **{**ORIGINAL_STYLE, "s": 160})
        if len(space.axes) > 2 and recommended is not None:
            ax.scatter([recommended[along]], [table.value(recommended, index)], label="recommended",
                       **{**RECOMMENDED_STYLE, "s": 70})
        ax.set_title(f"{labels.get(index, index)} ({objective.wording})", fontsize=9)
        ax.set_ylabel(f"[{table.unit(index)}]")
        ax.set_xlabel(axis.axis_label)
        if axis.period is not None:
            _periodic_axis(ax, "x", axis)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    for ax in axes.ravel()[len(chosen):]:
        ax.set_visible(False)
    fig.suptitle(title, fontsize=11)
    _finish(fig, path)


def pareto_pairs(values: dict, active, mask, recommended: int, original: int, path, *, labels: dict, units: dict,
                 reference_label: str = "original design") -> None:
    """Every pair of the weighted indices over the designs: all designs, the Pareto set, the reference
    (``original``, named ``reference_label``) and the recommended design."""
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
        ax.scatter([x[original]], [y[original]], label=reference_label, **{**ORIGINAL_STYLE, "s": 180})
        ax.scatter([x[recommended]], [y[recommended]], label="recommended", **RECOMMENDED_STYLE)
        ax.set_xlabel(f"{labels.get(a.index, a.index)} [{units[a.index]}]\n({a.wording})", fontsize=8)
        ax.set_ylabel(f"{labels.get(b.index, b.index)} [{units[b.index]}]\n({b.wording})", fontsize=8)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    for ax in axes.ravel()[len(pairs):]:
        ax.set_visible(False)
    fig.suptitle(f"Pareto set over the weighted indices: {int(mask.sum())} of {mask.size} designs", fontsize=11)
    _finish(fig, path)


# --- the ratio law beside the joints ---------------------------------------------------------------

def law_against_joints(comparison: dict, curves: dict, path, *, labels: dict) -> None:
    """Left: the ratio over speed of every compared design (a law's ratio; the manual system's
    effective ratio, its on-centre ratio dotted) with each design's yaw-gain-equivalent ratio
    measured at the swept sine's speed, and the speeds where the manoeuvres measure. Right: the
    study's indices of every design as improvement over the manual system (% of its value,
    positive = better)."""
    rows = comparison["rows"]
    colours = {row["name"]: f"C{k}" for k, row in enumerate(rows)}
    fig, (left, right) = plt.subplots(1, 2, figsize=(15, 7.6), gridspec_kw={"width_ratios": [1.0, 1.15]})
    kmh = 3.6
    for name, c in curves.items():
        style = "-" if c["by_wire"] else "--"
        what = "law ratio" if c["by_wire"] else "effective ratio (gear compliance)"
        left.plot(np.asarray(c["speed"]) * kmh, c["ratio"], style, color=colours[name], lw=2.0 if name == rows[0]["name"] else 1.3,
                  label=f"{name}: {what}")
        if not c["by_wire"]:
            left.axhline(c["on_centre"], color=colours[name], ls=":", lw=1.0, label=f"{name}: on-centre ratio")
    at = comparison["manoeuvre_speeds"]
    left.axvspan(at["circle from"] * kmh, at["circle to"] * kmh, color="0.92", zorder=0,
                 label="constant radius: the gradient's speeds")
    left.axvline(at["release"] * kmh, color="0.5", lw=0.8, ls="-.", label="steer release")
    v_sine = comparison["swept_sine_speed"] * kmh
    for row in rows:
        if math.isfinite(row["equivalent_ratio"]):
            left.plot([v_sine], [row["equivalent_ratio"]], "o", color=colours[row["name"]], mfc="none", ms=8, mew=1.5)
    left.plot([], [], "o", color="0.3", mfc="none", ms=8, mew=1.5, label=f"yaw-gain-equivalent ratio measured at {v_sine:.0f} km/h")
    left.axvline(v_sine, color="0.5", lw=0.8, label="swept sine")
    left.set_xlabel("vehicle speed [km/h]")
    left.set_ylabel("steering ratio: steering-wheel angle / mean road-wheel angle [-]")
    left.set_title("Ratio over speed: the laws against the mechanical system", fontsize=10)
    left.grid(True, alpha=0.3)
    left.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=2)
    indices = list(rows[0]["improvement_percent"])
    y = np.arange(len(indices))
    height = 0.8 / len(rows)
    for k, row in enumerate(rows):
        values = [row["improvement_percent"][i] for i in indices]
        right.barh(y + (k - (len(rows) - 1) / 2) * height, values, height=height, color=colours[row["name"]],
                   label=row["name"])
    right.set_yticks(y)
    right.set_yticklabels([f"{labels.get(i, i)}\n({comparison['directions'][i]})" for i in indices], fontsize=8)
    right.invert_yaxis()
    right.axvline(0.0, color="black", lw=0.8)
    right.set_xlabel("improvement over the manual system [%] (positive = better)")
    right.set_title("The study's indices side by side", fontsize=10)
    right.grid(True, axis="x", alpha=0.3)
    right.legend(fontsize=7, loc="best")
    fig.suptitle(f"The recommended ratio law beside the best joint phasing and the presets (settings "
                 f"{comparison['settings_name']})", fontsize=11)
    _finish(fig, path)
