"""Design spaces: which FMU parameters a sweep varies, how a design is keyed, its grid and its special designs.

A sweep (:mod:`steering_harness.sweeps`) and its findings (:mod:`steering_harness.findings`)
run over a :class:`DesignSpace`:

- its **axes** (:class:`Axis`): the swept FMU parameters, each with the unit its designs are
  keyed and shown in (the joints' angles in deg for the FMU's rad, the steer-by-wire speeds in
  m/s), a short tag for file names, a label for tables and figures, and whether it is periodic;
- how a **design is keyed**: the tuple of its axis values in those units, each rounded to 1e-9
  (:meth:`DesignSpace.key`), so that 0.1 + 0.2 and 0.3 name the same design; the cache files,
  ``results.json`` and the findings use these keys;
- its **grid**: each axis's values (from a step over the period for a periodic axis, from the
  space's defaults, or given), their product less the designs that break a **constraint**
  (:class:`Constraint`, e.g. ``sbw.speedLow < sbw.speedHigh``);
- its **special designs** and their roles: the reference design (``original`` for the joints,
  ``baseline`` for the others, either given or the values of a preset) and, if the space asks,
  the lines through it (each axis over its grid values, the others at the reference); for a
  periodic space a few designs and their shifts by a period, to check the period;
- its **fixed parameters**, set at every point (steer-by-wire: ``steering.architecture`` = 1),
  on top of its **preset** (resources/presets.json) if it has one;
- the **figures' choice**: which two axes the index maps are drawn over (for more than two
  axes: with the other axes at the recommended design).

:data:`JOINTS` is the study's space (``cardan.phaseAngle`` x ``cardan.initialAngle``, the
results layout of every sweep before design spaces, which is why a ``results.json`` without a
``space`` entry is the joints'); :data:`RACK_RATIO` the variable-ratio rack's blend on the
column-eps preset (parameters today's FMU has); :data:`SBW_SPEED_LAW` the speed-dependent
steer-by-wire law (DESIGN.md section 11; :meth:`DesignSpace.check` refuses an FMU built without
steer-by-wire, naming the missing variables). :data:`SPACES` names them all.
"""

from __future__ import annotations

import abc
import itertools
import math
import re
from dataclasses import dataclass, field
from typing import Iterable, Mapping, Sequence

from . import pareto
from .fmu import SteeringModel
from .ratio_study import ORIGINAL_DESIGN
from .units import DEG

KEY_DIGITS = 9
"""A design's values are rounded to 1e-9 of their key unit (the joints' to 1e-9 deg)."""


def round_key(value: float) -> float:
    """A design value (in its key unit) rounded to 1e-9, -0.0 as 0.0 (as ``units.round_degrees``)."""
    return round(float(value), KEY_DIGITS) + 0.0


@dataclass(frozen=True)
class Axis:
    """One swept FMU parameter."""

    parameter: str
    """The FMU variable, e.g. ``cardan.phaseAngle``."""
    key: str
    """Its name in the rows of ``results.json`` and the findings, e.g. ``phase_angle``."""
    tag: str
    """Short name in cache file names and messages, e.g. ``phase``."""
    label: str
    """How tables and figures name it, e.g. ``phase angle``."""
    unit: str = "1"
    """The unit its designs are keyed and shown in (``deg``; ``1`` for a ratio)."""
    scale: float = 1.0
    """SI value per key unit: the FMU gets ``value * scale`` (``DEG`` for deg, 1e-3 for mm)."""
    symbol: str = ""
    """Its symbol on figure axes (matplotlib mathtext), e.g. ``$\\alpha$``."""
    period: float | None = None
    """The period in the key unit (180 for the joints' angles); None: not periodic."""
    default_values: tuple[float, ...] = ()
    """The grid's values unless given (a periodic axis: from the step instead)."""
    minimum: float | None = None
    """Smallest allowed value (key unit), inclusive unless ``exclusive_minimum``."""
    exclusive_minimum: bool = False

    @property
    def column(self) -> str:
        """Its column in ``results.csv`` and field in a task: key and unit, e.g. ``phase_angle_deg``."""
        return self.key if self.unit == "1" else f"{self.key}_{re.sub(r'[^A-Za-z0-9]+', '_', self.unit).strip('_')}"

    @property
    def axis_label(self) -> str:
        """A figure's axis label: ``initial angle $\\theta_0$ [deg]``."""
        return f"{self.label}{' ' + self.symbol if self.symbol else ''} [{'-' if self.unit == '1' else self.unit}]"

    def to_si(self, value: float) -> float:
        """Key unit -> the FMU's SI value (deg -> rad exactly as ``math.radians``)."""
        return value * self.scale

    def from_si(self, value: float) -> float:
        """The FMU's SI value -> key unit."""
        return value / self.scale

    def text(self, value: float) -> str:
        """``phase 90 deg``, ``ratioLow 14``: the tag, the value and its unit (messages)."""
        return f"{self.tag} {value:g}" + ("" if self.unit == "1" else f" {self.unit}")

    def long_text(self, value: float) -> str:
        """``phase angle 90 deg``: the label, the value and its unit (sentences)."""
        return f"{self.label} {value:g}" + ("" if self.unit == "1" else f" {self.unit}")

    def check_values(self, values: Sequence[float], name: str) -> list[float]:
        """The values as keys, refused (ValueError naming ``name``) if empty, not finite, outside
        one period or below the minimum."""
        keys = [round_key(v) for v in values]
        if not keys:
            raise ValueError(f"{name} needs at least one value")
        unit = "" if self.unit == "1" else f" {self.unit}"
        if any(not math.isfinite(v) for v in keys):
            raise ValueError(f"{name} = {keys!r}{unit} is refused: every value must be finite")
        if self.period is not None and any(not (0.0 <= v < self.period) for v in keys):
            raise ValueError(f"{name} = {keys!r}{unit} is refused: the grid covers one period, "
                             f"0 <= {self.label} < {self.period:g}")
        if self.minimum is not None:
            low = [v for v in keys if v < self.minimum or (self.exclusive_minimum and v == self.minimum)]
            if low:
                relation = ">" if self.exclusive_minimum else ">="
                raise ValueError(f"{name} = {keys!r}{unit} is refused: {self.parameter} must be {relation} "
                                 f"{self.minimum:g}{unit}")
        return keys


class Constraint(abc.ABC):
    """A condition every design of a space must meet, on the FMU's SI values by parameter name.

    Subclasses are plain picklable classes (the findings' figures are drawn in worker processes)."""

    @property
    @abc.abstractmethod
    def text(self) -> str:
        """What it says, e.g. ``sbw.speedLow < sbw.speedHigh`` (results.json and findings)."""

    @abc.abstractmethod
    def holds(self, values: Mapping[str, float]) -> bool:
        """True if the design with these SI values meets it."""


@dataclass(frozen=True)
class LessThan(Constraint):
    """``lower < upper`` between two swept parameters."""

    lower: str
    upper: str

    @property
    def text(self) -> str:
        return f"{self.lower} < {self.upper}"

    def holds(self, values: Mapping[str, float]) -> bool:
        return values[self.lower] < values[self.upper]


@dataclass(frozen=True)
class SweepPoint:
    """One design of a sweep (its key) and why it is there."""

    design: tuple[float, ...]
    roles: tuple[str, ...]
    """Any of grid, the reference role (original, baseline), line (through the reference),
    periodicity (a base design), shifted."""


@dataclass(frozen=True)
class Grid:
    """What a sweep covers, in key units: each axis's values, the reference design, the period designs."""

    values: tuple[tuple[float, ...], ...]
    reference: tuple[float, ...]
    step: float | None = None
    """The step over the period that made the periodic axes' values (None: values given or defaults)."""
    periodicity_points: tuple[tuple[float, ...], ...] = ()
    periodicity_shifts: tuple[tuple[float, ...], ...] = ()


@dataclass(frozen=True)
class DesignSpace:
    """The swept parameters, their grid, constraints, special designs and fixed parameters (module docstring)."""

    name: str
    """How the command line (``--space NAME``) and ``results.json`` name it."""
    title: str
    """The findings' heading, e.g. ``Phase angle and initial angle``."""
    description: str
    """One sentence for the findings and ``--help``."""
    axes: tuple[Axis, ...]
    constraints: tuple[Constraint, ...] = ()
    fixed: Mapping[str, float] = field(default_factory=dict)
    """FMU parameters set at every point (after the preset, before the swept ones)."""
    preset: str | None = None
    """The .fmu's parameter set every point starts from; its values of the axes are the baseline."""
    reference: tuple[float, ...] | None = None
    """The reference design in key units; None: the preset's values (or the FMU's start values)."""
    reference_role: str = "baseline"
    """What the findings call the reference design: ``original`` (the joints) or ``baseline``."""
    lines: bool = True
    """Also run the lines through the reference design (each axis over its grid values)."""
    periodicity_points: tuple[tuple[float, ...], ...] = ()
    """Designs (key units) whose shifts by a period are run to check the period."""
    periodicity_shifts: tuple[tuple[float, ...], ...] = ()
    default_step: float | None = None
    """Step over the period of the periodic axes (key unit), unless values are given."""
    map_axes: tuple[str, str] | None = None
    """Keys of the (x, y) axes of the index maps; default the last two axes, x the last (a space of
    one axis has no maps)."""
    map_caption: str = ""
    """The maps' captions say "over <map_caption>"; default "the <x label> and the <y label>"."""
    map_title: str = ""
    """The maps' titles say "over <map_title>"; default the caption's words."""
    needs: str = ""
    """What an FMU must have to run the space, for the refusal's message (e.g. steer-by-wire)."""
    note: str = ""
    """What the indices can and cannot say over this space: the findings print it under their header."""
    objectives: tuple[pareto.Objective, ...] = ()
    """The space's own default objectives, each replacing the study's of its index
    (:data:`~steering_harness.pareto.DEFAULT_OBJECTIVES`); empty: the study's."""

    def __post_init__(self) -> None:
        keys = [a.key for a in self.axes]
        if len(set(keys)) != len(keys) or len({a.parameter for a in self.axes}) != len(keys):
            raise ValueError(f"space {self.name}: every axis needs its own key and parameter")
        for points, what in ((self.periodicity_points, "periodicity_points"), (self.periodicity_shifts, "periodicity_shifts")):
            if any(len(p) != len(self.axes) for p in points):
                raise ValueError(f"space {self.name}: {what} need one value per axis")
        if (self.periodicity_points or self.default_step is not None) and not self.periodic_axes:
            raise ValueError(f"space {self.name}: periodicity designs and a step need a periodic axis")
        if self.map_axes is not None and any(k not in keys for k in self.map_axes):
            raise ValueError(f"space {self.name}: map_axes {self.map_axes} are not axes ({', '.join(keys)})")
        if not self.axes:
            raise ValueError(f"space {self.name}: a space needs at least one axis")
        if len(self.axes) < 2 and self.map_axes is not None:
            raise ValueError(f"space {self.name}: a map needs two axes (a space of one axis draws lines only)")

    # --- keys and designs ---------------------------------------------------------------------------

    def default_objectives(self) -> tuple[pareto.Objective, ...]:
        """The study's default objectives with this space's own in place of theirs."""
        own = {o.index: o for o in self.objectives}
        unknown = set(own) - {o.index for o in pareto.DEFAULT_OBJECTIVES}
        if unknown:
            raise ValueError(f"space {self.name}: objectives for {', '.join(sorted(unknown))}, which the study does not weigh")
        return tuple(own.get(o.index, o) for o in pareto.DEFAULT_OBJECTIVES)

    @property
    def parameters(self) -> tuple[str, ...]:
        """The swept FMU parameters, in axis order."""
        return tuple(a.parameter for a in self.axes)

    @property
    def periodic_axes(self) -> tuple[int, ...]:
        return tuple(k for k, a in enumerate(self.axes) if a.period is not None)

    def axis(self, name: str) -> Axis:
        """The axis of key, tag or parameter ``name``."""
        for a in self.axes:
            if name in (a.key, a.tag, a.parameter):
                return a
        raise ValueError(f"'{name}' is not an axis of the space {self.name} "
                         f"(its parameters: {', '.join(self.parameters)})")

    def key(self, design: Sequence[float]) -> tuple[float, ...]:
        """The design's key: its values (key units) rounded to 1e-9."""
        if len(design) != len(self.axes):
            raise ValueError(f"a design of the space {self.name} has {len(self.axes)} values "
                             f"({', '.join(a.key for a in self.axes)}), not {len(design)}")
        return tuple(round_key(v) for v in design)

    def steering_values(self, design: Sequence[float]) -> dict[str, float]:
        """The swept FMU parameters of a design (key units in, SI out)."""
        return {a.parameter: a.to_si(v) for a, v in zip(self.axes, design)}

    def as_dict(self, design: Sequence[float]) -> dict[str, float]:
        """``{axis key: value}``: how rows and findings write a design."""
        return {a.key: v for a, v in zip(self.axes, design)}

    def from_dict(self, entry: Mapping) -> tuple[float, ...]:
        """The key of a design written as :meth:`as_dict` (a row, a finding)."""
        return self.key([entry[a.key] for a in self.axes])

    def in_domain(self, design: Sequence[float]) -> bool:
        """Inside one period of every periodic axis (a shifted design is not)."""
        return all(0.0 <= design[k] < self.axes[k].period for k in self.periodic_axes)

    def satisfies(self, design: Sequence[float]) -> list[str]:
        """The constraints ``design`` breaks (empty: none)."""
        values = self.steering_values(design)
        return [c.text for c in self.constraints if not c.holds(values)]

    def short(self, design: Sequence[float]) -> str:
        """``(0, 60)``: the values in axis order."""
        return "(" + ", ".join(f"{v:g}" for v in design) + ")"

    def text(self, design: Sequence[float]) -> str:
        """``phase 0 deg, initial 60 deg``: for messages."""
        return ", ".join(a.text(v) for a, v in zip(self.axes, design))

    def long_text(self, design: Sequence[float]) -> str:
        """``phase angle 90 deg, initial angle 170 deg``: for sentences."""
        return ", ".join(a.long_text(v) for a, v in zip(self.axes, design))

    def with_unit(self, design: Sequence[float]) -> str:
        """``(0, 60) deg`` when the axes share a unit, else ``(14, 8, 5 m/s, 25 m/s)``."""
        units = {a.unit for a in self.axes}
        if len(units) == 1:
            unit = units.pop()
            return self.short(design) + ("" if unit == "1" else f" {unit}")
        return "(" + ", ".join(f"{v:g}" + ("" if a.unit == "1" else f" {a.unit}") for a, v in zip(self.axes, design)) + ")"

    @property
    def notation(self) -> str:
        """How the findings write a design: ``(phase angle, initial angle) in deg``."""
        units = {a.unit for a in self.axes}
        if len(units) == 1 and "1" not in units:
            return "(" + ", ".join(a.label for a in self.axes) + f") in {units.pop()}"
        return "(" + ", ".join(a.label + ("" if a.unit == "1" else f" [{a.unit}]") for a in self.axes) + ")"

    @property
    def tag_notation(self) -> str:
        """How figures write a design: ``(phase, initial) deg``, ``(ratioLow, ..., speedLow [m/s], ...)``."""
        units = {a.unit for a in self.axes}
        if len(units) == 1:
            unit = units.pop()
            return "(" + ", ".join(a.tag for a in self.axes) + ")" + ("" if unit == "1" else f" {unit}")
        return "(" + ", ".join(a.tag + ("" if a.unit == "1" else f" [{a.unit}]") for a in self.axes) + ")"

    @property
    def map_words(self) -> tuple[str, str]:
        """(caption, title) words of the index maps: what they are drawn over."""
        x, y = (self.axes[k] for k in self.map_pair)
        caption = self.map_caption or f"the {x.label} and the {y.label}"
        return caption, self.map_title or caption

    @property
    def map_pair(self) -> tuple[int, int]:
        """Axis positions (x, y) of the index maps."""
        if self.map_axes is None:
            return len(self.axes) - 1, len(self.axes) - 2
        keys = [a.key for a in self.axes]
        return keys.index(self.map_axes[0]), keys.index(self.map_axes[1])

    # --- against an FMU -----------------------------------------------------------------------------

    def check(self, model: SteeringModel) -> None:
        """ValueError naming every variable (and the preset) the space needs that the FMU lacks."""
        needed = [*self.parameters, *self.fixed]
        known = {*model.parameters, *model.integer_parameters, *model.string_parameters}
        missing = [n for n in needed if n not in known]
        why = f" ({self.needs})" if self.needs else ""
        if missing:
            raise ValueError(f"space {self.name!r} needs the FMU parameter{'s' if len(missing) > 1 else ''} "
                             f"{', '.join(missing)}, which fmu_path = '{model.path}' does not have in its "
                             f"modelDescription.xml{why}")
        if self.preset is not None and self.preset not in model.presets:
            raise ValueError(f"space {self.name!r} starts from the preset {self.preset!r}, which fmu_path = "
                             f"'{model.path}' does not carry in resources/presets.json (it has "
                             f"{', '.join(sorted(model.presets)) or 'none'}){why}")

    def base_parameters(self, model: SteeringModel, overrides: Mapping[str, float | str] | None) -> dict[str, float | str]:
        """Every FMU parameter of the points but the swept ones' design values: the FMU's start
        values, the preset's, the fixed ones, then ``overrides`` (checked; the swept and the fixed
        parameters are refused there, they are the space's)."""
        self.check(model)
        checked = model.check_parameters(overrides)
        for name in checked:
            if name in self.parameters:
                raise ValueError(f"steering_parameters: {name} is what the sweep varies; give its grid values instead")
            if name in self.fixed:
                raise ValueError(f"steering_parameters: {name} is fixed at {self.fixed[name]!r} by the space {self.name}")
        parameters = dict(model.parameters)
        if self.preset is not None:
            parameters.update(model.parameter_set(self.preset))
        parameters.update(model.check_parameters(dict(self.fixed)))
        parameters.update(checked)
        return parameters

    def reference_design(self, model: SteeringModel) -> tuple[float, ...]:
        """The reference design: the given one, else the preset's (or the FMU's start) values of the axes."""
        if self.reference is not None:
            return self.key(self.reference)
        self.check(model)
        values = model.parameter_set(self.preset) if self.preset is not None else {}
        starts = {**model.parameters, **model.integer_parameters}
        return self.key([a.from_si(float(values.get(a.parameter, starts[a.parameter]))) for a in self.axes])

    # --- the grid and the points --------------------------------------------------------------------

    def periodic_values(self, axis: Axis, step: float) -> list[float]:
        """0, step, 2 step, ... below the period (key unit)."""
        if not (isinstance(step, (int, float)) and math.isfinite(step) and 0.0 < step <= axis.period / 2.0):
            raise ValueError(f"step = {step!r} {axis.unit} is refused: it must lie in (0, {axis.period / 2.0:g}]")
        count = int(math.ceil(axis.period / step - 1e-9))
        return [round_key(k * step) for k in range(count)]

    def make_grid(self, values: Mapping[str, Sequence[float]] | None = None, *, step: float | None = None,
                  reference: Sequence[float] | None = None,
                  periodicity_points: Iterable[Sequence[float]] | None = None,
                  names: Mapping[str, str] | None = None) -> Grid:
        """The grid in key units: ``values`` by axis (key, tag or parameter; key units) where
        given, else a periodic axis's values from ``step`` (default the space's) and another's
        defaults. ``reference`` is the reference design's key (see :meth:`reference_design`);
        ``periodicity_points`` default to the space's. ``names`` says how to name an axis's
        values in an error (default ``grid['<parameter>']``)."""
        given = {self.axis(name).key: list(v) for name, v in (values or {}).items()}
        if step is not None and not self.periodic_axes:
            raise ValueError(f"step is refused: the space {self.name} has no periodic axis; give the values of its axes")
        step = self.default_step if step is None else step
        axes_values = []
        for a in self.axes:
            name = (names or {}).get(a.key, f"grid['{a.parameter}']")
            if a.key in given:
                axes_values.append(tuple(a.check_values(given[a.key], name)))
            elif a.period is not None:
                axes_values.append(tuple(self.periodic_values(a, step)))
            elif a.default_values:
                axes_values.append(tuple(a.check_values(a.default_values, name)))
            else:
                raise ValueError(f"{name}: the space {self.name} has no default values for {a.parameter}; give them")
        if reference is None:
            raise ValueError(f"space {self.name}: the grid needs the reference design")
        reference = self.key(reference)
        broken = self.satisfies(reference)
        if broken:
            raise ValueError(f"the {self.reference_role} design {self.with_unit(reference)} of the space {self.name} "
                             f"breaks {', '.join(broken)}")
        points = tuple(self.key(p) for p in (self.periodicity_points if periodicity_points is None else periodicity_points))
        if points and not self.periodic_axes:
            raise ValueError(f"periodicity_points are refused: the space {self.name} has no periodic axis")
        for p in points:
            if self.satisfies(p):
                raise ValueError(f"periodicity design {self.with_unit(p)} breaks {', '.join(self.satisfies(p))}")
        return Grid(values=tuple(axes_values), reference=reference,
                    step=round_key(step) if step is not None and any(a.key not in given for a in self.axes
                                                                     if a.period is not None) else None,
                    periodicity_points=points, periodicity_shifts=tuple(self.periodicity_shifts))

    def points(self, grid: Grid) -> list[SweepPoint]:
        """The grid's designs that meet the constraints, the reference design, the lines through
        it (the last axis first), the periodicity designs and their shifts."""
        roles: dict[tuple[float, ...], list[str]] = {}

        def add(design, role):
            key = self.key(design)
            if self.satisfies(key):
                return
            roles.setdefault(key, [])
            if role not in roles[key]:
                roles[key].append(role)

        for design in itertools.product(*grid.values):
            add(design, "grid")
        add(grid.reference, self.reference_role)
        if self.lines:
            for k in reversed(range(len(self.axes))):
                for v in grid.values[k]:
                    add(grid.reference[:k] + (v,) + grid.reference[k + 1:], "line")
        for p in grid.periodicity_points:
            add(p, "periodicity")
            for shift in grid.periodicity_shifts:
                add(tuple(a + b for a, b in zip(p, shift)), "shifted")
        return [SweepPoint(d, tuple(r)) for d, r in roles.items()]

    # --- results.json ---------------------------------------------------------------------------------

    def describe_grid(self, grid: Grid) -> dict:
        """The grid's entries of ``results.json``'s description (read back by :meth:`read_grid`)."""
        return {
            "space": self.name,
            "space_description": self.description,
            "axes": [{"parameter": a.parameter, "key": a.key, "label": a.label, "unit": a.unit, "si_per_unit": a.scale,
                      "values": list(v)} for a, v in zip(self.axes, grid.values)],
            "constraints": [c.text for c in self.constraints],
            "grid_designs": sum(1 for d in itertools.product(*grid.values) if not self.satisfies(d)),
            "preset": self.preset,
            "fixed_parameters": dict(self.fixed),
            "step": grid.step,
            f"{self.reference_role}_design": self.as_dict(grid.reference),
            "periodicity_points": [list(p) for p in grid.periodicity_points],
            "periodicity_shifts": [list(s) for s in grid.periodicity_shifts],
        }

    def read_grid(self, description: Mapping) -> Grid:
        """The :class:`Grid` of a ``results.json`` description written by :meth:`describe_grid`."""
        if description.get("space") != self.name:
            raise ValueError(f"these results are of the space {description.get('space')!r}, not {self.name!r}")
        by_key = {entry["key"]: entry["values"] for entry in description["axes"]}
        return Grid(values=tuple(tuple(float(v) for v in by_key[a.key]) for a in self.axes),
                    reference=self.from_dict(description[f"{self.reference_role}_design"]),
                    step=description.get("step"),
                    periodicity_points=tuple(self.key(p) for p in description.get("periodicity_points", [])),
                    periodicity_shifts=tuple(tuple(s) for s in description.get("periodicity_shifts", [])))


@dataclass(frozen=True)
class JointSpace(DesignSpace):
    """The joints' space, with the ``results.json`` layout every sweep had before design spaces
    (``phase_angles_deg``, ``original_design_deg``, ...; no ``space`` entry), so that old results
    and new ones read the same."""

    def describe_grid(self, grid: Grid) -> dict:
        phase, initial = self.axes
        return {
            "phase_angles_deg": list(grid.values[0]), "initial_angles_deg": list(grid.values[1]),
            "step_deg": grid.step,
            "original_design_deg": self.as_dict(grid.reference),
            "periodicity_points_deg": [list(p) for p in grid.periodicity_points],
            "periodicity_shifts_deg": [list(s) for s in grid.periodicity_shifts],
        }

    def read_grid(self, description: Mapping) -> Grid:
        if description.get("space", self.name) != self.name:
            raise ValueError(f"these results are of the space {description.get('space')!r}, not {self.name!r}")
        return Grid(values=(tuple(float(a) for a in description["phase_angles_deg"]),
                            tuple(float(a) for a in description["initial_angles_deg"])),
                    reference=self.from_dict(description["original_design_deg"]),
                    step=description.get("step_deg"),
                    periodicity_points=tuple(self.key(p) for p in description.get("periodicity_points_deg", [])),
                    periodicity_shifts=tuple(tuple(s) for s in description.get("periodicity_shifts_deg", [])))


JOINTS = JointSpace(
    name="joints",
    title="Phase angle and initial angle",
    description="the universal gearing's phase angle and initial angle across their 180 deg period",
    axes=(Axis("cardan.phaseAngle", "phase_angle", "phase", "phase angle", "deg", DEG, "$\\alpha$", period=180.0),
          Axis("cardan.initialAngle", "initial_angle", "initial", "initial angle", "deg", DEG, "$\\theta_0$",
               period=180.0)),
    reference=(ORIGINAL_DESIGN[0] / DEG, ORIGINAL_DESIGN[1] / DEG),
    reference_role="original",
    lines=True,
    periodicity_points=((0.0, 60.0), (30.0, 150.0), (110.0, 20.0)),
    periodicity_shifts=((180.0, 0.0), (0.0, 180.0), (180.0, 180.0)),
    default_step=10.0,
    map_axes=("initial_angle", "phase_angle"),
    map_caption="the phase and initial angles",
    map_title="the phase and initial angles of the universal gearing",
)
"""The study's space: 18 x 18 at 10 deg by default, the original design (0, 60) deg, the lines
through it and three designs shifted by 180 deg in either angle and both."""

RACK_RATIO = DesignSpace(
    name="rack-ratio",
    title="Where the variable-ratio rack changes its ratio",
    description="the column-eps car with a variable-ratio rack 20 % more direct towards lock "
                "(gear.pinionRadiusEnd 10.5 mm): where its ratio starts and ends changing",
    axes=(Axis("gear.variableRatioStart", "ratio_start", "start", "ratio change start", "mm", 1e-3, "$s_1$",
               default_values=(0.0, 2.5, 5.0, 7.5, 10.0), minimum=0.0),
          Axis("gear.variableRatioEnd", "ratio_end", "end", "ratio change end", "mm", 1e-3, "$s_2$",
               default_values=(2.5, 5.0, 10.0, 15.0, 25.0), exclusive_minimum=True, minimum=0.0)),
    constraints=(LessThan("gear.variableRatioStart", "gear.variableRatioEnd"),),
    fixed={"gear.pinionRadiusEnd": 0.0105},
    preset="column-eps",
    reference_role="baseline",
    lines=True,
    map_axes=("ratio_start", "ratio_end"),
    map_caption="where the variable-ratio rack's ratio starts and ends changing",
)
"""Parameters today's FMU has (docs/model.md 10.4): the FMU itself refuses s_2 <= s_1 when the
ratio varies, which the constraint keeps out of the grid. Baseline: the preset's blend (its
start values, 20 and 50 mm: beyond the manoeuvres' rack travel, so in effect a constant ratio)."""

SBW_YAW_RATE_GAIN_TARGET = 0.33
"""The law sweep's yaw-rate gain target, 1/s: `sbw.yawRateGain`'s default (DESIGN.md 11)."""

SBW_SPEED_LAW = DesignSpace(
    name="sbw-speed-law",
    title="The speed-dependent steer-by-wire ratio law",
    description="steer-by-wire with the speed-dependent ratio law (DESIGN.md section 11): the ratio at low "
                "speed, the ratio at high speed and the speeds the blend between them starts and ends",
    axes=(Axis("sbw.ratioLow", "ratio_low", "ratioLow", "ratio at low speed", symbol="$i_{low}$",
               default_values=(8.0, 10.0, 12.0, 14.0), minimum=0.0, exclusive_minimum=True),
          Axis("sbw.ratioHigh", "ratio_high", "ratioHigh", "ratio at high speed", symbol="$i_{high}$",
               default_values=(12.0, 14.0, 16.0, 18.0), minimum=0.0, exclusive_minimum=True),
          Axis("sbw.speedLow", "speed_low", "speedLow", "blend start speed", "m/s", 1.0, "$V_{low}$",
               default_values=(5.0, 10.0, 15.0, 20.0), minimum=0.0),
          Axis("sbw.speedHigh", "speed_high", "speedHigh", "blend end speed", "m/s", 1.0, "$V_{high}$",
               default_values=(15.0, 20.0, 25.0, 30.0), minimum=0.0, exclusive_minimum=True)),
    constraints=(LessThan("sbw.speedLow", "sbw.speedHigh"),),
    fixed={"steering.architecture": 1, "sbw.ratioLaw": 1},
    preset="sbw-speed",
    reference_role="baseline",
    lines=True,
    map_axes=("ratio_low", "ratio_high"),
    map_caption="the law's two ratios",
    needs="steer-by-wire, DESIGN.md section 11",
    note="The indices are measured at three speeds: the swept sine at 80 km/h (22.2 m/s), the release at "
         "100 km/h (27.8 m/s), the steering-wheel angle gradient on the 100 m circle between 25 and 71 km/h "
         "(0.05 g to 0.4 g). A speed-dependent law gives each its own ratio: a blend that ends between 22.2 "
         "and 27.8 m/s gives the swept sine a quick ratio and the release a slow one, and on the circle the "
         "gradient takes the law's change of ratio with speed on top of the car's understeer (a ratio that rises "
         "with speed raises it, one that falls lowers it). The recommendation is what these three manoeuvres "
         "reward under the weights, not a law for every speed; `law-comparison` draws each law's ratio over "
         "speed with the manoeuvres' speeds marked.",
    objectives=(
        pareto.Objective("swept_sine.yaw_rate_gain", "target", 1.0, SBW_YAW_RATE_GAIN_TARGET,
                         reason="a law can make the car as quick as it likes (the gain goes as one over the "
                                "ratio), so 'higher is better' only finds the grid's lowest ratio: aim instead at "
                                "the constant yaw-rate gain of DESIGN.md 11's law 2 (`sbw.yawRateGain`, the "
                                "sbw-yaw-gain preset), 0.33 1/s"),
        pareto.Objective("swept_sine.lateral_acceleration_delay", "lower", 0.0,
                         reason="weight 0 here: the law moves it by about 0.02 % over the grid (the rack position "
                                "loop's lag sets it), so weighing it would weigh noise"),
    ),
)
"""The study's question asked of the law (issue 17): 4 x 4 x 4 x 4 values less the 48 designs
whose blend does not start below where it ends (208 designs), the baseline preset sbw-speed and
the lines through it. The manoeuvres run at 22.2 m/s (swept sine), 27.8 m/s (release) and
5.4 to 21 m/s (the circle), so the blend speeds are swept across them."""

SBW_SPEED_LAW_COARSE = {"ratio_low": (8.0, 12.0), "ratio_high": (12.0, 16.0), "speed_low": (5.0, 15.0),
                        "speed_high": (20.0, 30.0)}
"""The law's coarse grid for ``make study`` (key units, as ``--values``): 2 x 2 x 2 x 2 from the full
grid's values, each pair spanning it, no design broken by the constraint; with the baseline and
the lines through it 24 designs."""

SPACES = {space.name: space for space in (JOINTS, RACK_RATIO, SBW_SPEED_LAW)}
"""The design spaces by name (``--space NAME``)."""

DEFAULT_SPACE = JOINTS.name


def space_named(name: str) -> DesignSpace:
    """The space called ``name`` (ValueError listing the known ones)."""
    if name not in SPACES:
        raise ValueError(f"space = {name!r} is refused: known spaces are {', '.join(SPACES)}")
    return SPACES[name]


def space_of(results: Mapping) -> DesignSpace:
    """The space of a sweep's results (``results.json`` without ``space``: the joints')."""
    return space_named(results["description"].get("space", JOINTS.name))
