"""Weighing the handling indices together: better-directions, the Pareto set, a recommended design.

The study leaves off where the indices disagree: no design is best in all of them. This
module makes the trade explicit. Each index gets a direction (which way is better) and a
weight; both are the user's to change (``--direction INDEX=higher|lower|target:VALUE``,
``--weight INDEX=VALUE`` on the command line, :func:`objectives` here). An index with
weight 0 is left out of the Pareto set and the weighted sum, but its best and worst points
are still reported.

- Cost: every index turned into "lower is better": ``-x`` (higher is better), ``x``
  (lower), ``|x - target|`` (target).
- Pareto set: the designs no other design beats in one index without losing in another
  (non-dominated in the costs of the weighted indices).
- Recommendation: each cost scaled to [0, 1] over the designs swept (0 = the best design
  of the sweep in that index, 1 = the worst), the weighted mean of the scaled costs, and the
  design with the smallest. With every weight above zero it is always in the Pareto set.
  The scaling makes the weights mean "how much of this index's range on the grid is worth
  how much of that one's": a stated choice, and the reason the weights are reported with
  the result.
- Improvement over the original design, in percent of its value, signed so that positive
  is better (for a target: the shrinking of the distance to it, in percent of the target).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Mapping, Sequence

import numpy as np

DIRECTIONS = ("higher", "lower", "target")


@dataclass(frozen=True)
class Objective:
    """An index (qualified ``manoeuvre.index``), which way is better, how much it counts, and why."""

    index: str
    direction: str
    """higher, lower or target."""
    weight: float = 1.0
    target: float | None = None
    """The value aimed at when direction is target."""
    reason: str = ""

    def __post_init__(self) -> None:
        if self.direction not in DIRECTIONS:
            raise ValueError(f"direction of {self.index} = {self.direction!r} is refused: higher, lower or target:VALUE")
        if self.direction == "target" and (self.target is None or not math.isfinite(self.target)):
            raise ValueError(f"direction of {self.index}: target needs a finite value (target:VALUE)")
        if not (isinstance(self.weight, (int, float)) and math.isfinite(self.weight) and self.weight >= 0.0):
            raise ValueError(f"weight of {self.index} = {self.weight!r} is refused: a finite number, 0 or above")

    @property
    def wording(self) -> str:
        """The direction as a reader says it."""
        return f"closest to {self.target:g}" if self.direction == "target" else f"{self.direction} is better"

    def cost(self, values) -> np.ndarray:
        """The index as a cost, lower is better."""
        x = np.asarray(values, dtype=float)
        if self.direction == "higher":
            return -x
        if self.direction == "lower":
            return x
        return np.abs(x - self.target)

    def improvement_percent(self, value: float, reference: float) -> float:
        """How much better ``value`` is than ``reference``, % (negative: worse)."""
        if self.direction == "target":
            scale = abs(self.target) if self.target != 0.0 else abs(reference)
            return 100.0 * (abs(reference - self.target) - abs(value - self.target)) / scale if scale else math.nan
        if reference == 0.0:
            return math.nan
        sign = 1.0 if self.direction == "higher" else -1.0
        return 100.0 * sign * (value - reference) / abs(reference)


DEFAULT_OBJECTIVES = (
    Objective("swept_sine.yaw_rate_gain", "higher", 1.0,
              reason="more yaw rate per degree of steering-wheel angle (0.2 Hz, 25 deg): a more responsive car for "
                     "the same hand movement"),
    Objective("swept_sine.lateral_acceleration_delay", "lower", 1.0,
              reason="the lateral acceleration follows the steering sooner at 1 Hz: a quicker, more precise response"),
    Objective("constant_radius.steering_wheel_angle_gradient", "lower", 1.0,
              reason="less extra steering-wheel angle per m/s^2 on the 100 m circle: less arm work as the cornering "
                     "builds up (the car's understeer is set by its tyres; to hold a gradient instead, give "
                     "target:VALUE)"),
    Objective("steer_release.yaw_rate_magnitude_ratio", "lower", 1.0,
              reason="less yaw-rate overshoot through straight running after the driver lets go (1 = none): a calmer "
                     "return"),
    Objective("swept_sine.yaw_rate_delay", "lower", 0.0,
              reason="the yaw rate follows the steering sooner at 1 Hz; weight 0 by default: it moves with the "
                     "lateral-acceleration delay (their correlation is in the findings)"),
    Objective("constant_radius.steering_wheel_angle_at_low", "lower", 0.0,
              reason="less steering-wheel angle to hold the 100 m circle at 0.05 g; weight 0 by default: it measures "
                     "the on-centre directness that the yaw-rate gain already weighs"),
)
"""The study's indices with their default directions and weights."""


def resolve_index(name: str, known: Sequence[str]) -> str:
    """The qualified name of ``name`` (``manoeuvre.index`` or an index name unique among ``known``)."""
    if name in known:
        return name
    matches = [k for k in known if k.split(".", 1)[-1] == name]
    if len(matches) == 1:
        return matches[0]
    if not matches:
        raise ValueError(f"'{name}' is not an index of the sweep (known: {', '.join(known)})")
    raise ValueError(f"'{name}' is ambiguous: {', '.join(matches)}; write manoeuvre.index")


def parse_direction(text: str) -> tuple[str, float | None]:
    """``higher``, ``lower`` or ``target:VALUE`` -> (direction, target)."""
    text = text.strip()
    if text in ("higher", "lower"):
        return text, None
    head, sep, value = text.partition(":")
    if head == "target" and sep:
        try:
            return "target", float(value)
        except ValueError:
            pass
    raise ValueError(f"direction '{text}' is refused: higher, lower or target:VALUE")


def objectives(weights: Mapping[str, float] | None = None, directions: Mapping[str, str] | None = None, *,
               known: Sequence[str] | None = None,
               defaults: Sequence[Objective] = DEFAULT_OBJECTIVES) -> list[Objective]:
    """The default objectives with ``weights`` and ``directions`` (by index name) changed.

    Names may be short where unique among ``known`` (the sweep's indices; default: those of
    ``defaults``). An index outside the defaults needs a direction; its weight defaults to 1.
    """
    table = {o.index: o for o in defaults}
    names = list(known) if known is not None else list(table)
    for name in table:
        if name not in names:
            names.append(name)
    for name, text in (directions or {}).items():
        index = resolve_index(name, names)
        direction, target = parse_direction(text)
        reason = "set by the user"
        if index in table:
            table[index] = replace(table[index], direction=direction, target=target, reason=reason)
        else:
            table[index] = Objective(index, direction, 1.0, target, reason)
    for name, weight in (weights or {}).items():
        index = resolve_index(name, names)
        if index not in table:
            raise ValueError(f"--weight {name}: {index} has no direction; give --direction {name}=higher|lower|target:VALUE")
        table[index] = replace(table[index], weight=float(weight))
    active = [o for o in table.values() if o.weight > 0.0]
    if not active:
        raise ValueError("every weight is 0: at least one index must count")
    return list(table.values())


def cost_matrix(values: Mapping[str, np.ndarray], chosen: Sequence[Objective]) -> np.ndarray:
    """(designs x objectives) costs, lower is better."""
    return np.column_stack([o.cost(values[o.index]) for o in chosen])


def pareto_mask(costs: np.ndarray) -> np.ndarray:
    """True for the rows of ``costs`` (lower is better) that no other row dominates."""
    costs = np.asarray(costs, dtype=float)
    n = costs.shape[0]
    keep = np.ones(n, dtype=bool)
    for k in range(n):
        no_worse = np.all(costs <= costs[k], axis=1)
        better = np.any(costs < costs[k], axis=1)
        if np.any(no_worse & better):
            keep[k] = False
    return keep


def scaled_costs(costs: np.ndarray) -> np.ndarray:
    """Each column scaled to [0, 1] over the rows: 0 best, 1 worst (a constant column is 0)."""
    costs = np.asarray(costs, dtype=float)
    low, high = costs.min(axis=0), costs.max(axis=0)
    span = np.where(high > low, high - low, 1.0)
    return (costs - low) / span


def recommend(values: Mapping[str, np.ndarray], chosen: Sequence[Objective], *, reference: int) -> dict:
    """Pareto set and weighted recommendation over the designs (rows of ``values``).

    ``values`` maps each index to an array over the designs; ``reference`` is the row of the
    original design. Returns the Pareto mask, the scores (weighted mean of scaled costs,
    lower is better), the recommended row and each objective's improvement there.
    """
    active = [o for o in chosen if o.weight > 0.0]
    costs = cost_matrix(values, active)
    finite = np.all(np.isfinite(costs), axis=1)
    if not np.any(finite):
        raise ValueError("no design has every weighted index")
    mask = np.zeros(len(costs), dtype=bool)
    mask[finite] = pareto_mask(costs[finite])
    weights = np.array([o.weight for o in active])
    scores = np.full(len(costs), math.nan)
    scores[finite] = scaled_costs(costs[finite]) @ weights / weights.sum()
    best = int(np.nanargmin(scores))
    improvement = {o.index: o.improvement_percent(float(values[o.index][best]), float(values[o.index][reference]))
                   for o in chosen}
    return {"pareto": mask, "scores": scores, "recommended": best, "improvement_percent": improvement,
            "objectives": active}
