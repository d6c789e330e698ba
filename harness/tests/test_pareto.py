"""Directions, the Pareto set and the weighted recommendation, on small hand-made data (no FMU)."""

import math

import numpy as np
import pytest

from steering_harness.pareto import (DEFAULT_OBJECTIVES, Objective, objectives, parse_direction, pareto_mask, recommend,
                                     resolve_index, scaled_costs)

KNOWN = [o.index for o in DEFAULT_OBJECTIVES] + ["swept_sine.speed", "steer_release.speed"]


def test_pareto_mask_keeps_exactly_the_non_dominated_rows():
    costs = np.array([[1.0, 5.0],   # best in the first
                      [5.0, 1.0],   # best in the second
                      [2.0, 2.0],   # a compromise nobody beats
                      [3.0, 3.0],   # beaten by the compromise
                      [2.0, 2.0],   # a tie is not domination
                      [1.0, 6.0]])  # beaten by the first in the second, equal in the first
    assert pareto_mask(costs).tolist() == [True, True, True, False, True, False]
    assert pareto_mask(np.array([[1.0, 1.0, 1.0]])).tolist() == [True]


def test_costs_and_improvements_follow_the_direction():
    higher = Objective("a.x", "higher")
    lower = Objective("a.y", "lower")
    target = Objective("a.z", "target", target=4.0)
    assert higher.cost([1.0, 2.0]).tolist() == [-1.0, -2.0]
    assert lower.cost([1.0, 2.0]).tolist() == [1.0, 2.0]
    assert target.cost([3.0, 5.0, 4.5]).tolist() == [1.0, 1.0, 0.5]
    assert higher.improvement_percent(1.1, 1.0) == pytest.approx(10.0)
    assert lower.improvement_percent(0.9, 1.0) == pytest.approx(10.0)
    assert lower.improvement_percent(1.2, 1.0) == pytest.approx(-20.0)
    assert target.improvement_percent(4.2, 5.0) == pytest.approx(100 * (1.0 - 0.2) / 4.0)
    assert higher.wording == "higher is better" and target.wording == "closest to 4"


def test_objectives_take_short_names_weights_and_directions():
    chosen = {o.index: o for o in objectives({"yaw_rate_gain": 2.0}, {"steering_wheel_angle_gradient": "target:4.5"},
                                             known=KNOWN)}
    assert chosen["swept_sine.yaw_rate_gain"].weight == 2.0
    gradient = chosen["constant_radius.steering_wheel_angle_gradient"]
    assert gradient.direction == "target" and gradient.target == 4.5
    assert chosen["swept_sine.yaw_rate_delay"].weight == 0.0  # left out by default
    assert parse_direction("lower") == ("lower", None) and parse_direction("target:-1.5") == ("target", -1.5)
    with pytest.raises(ValueError, match="ambiguous"):
        resolve_index("speed", KNOWN)
    with pytest.raises(ValueError, match="not an index"):
        objectives({"yaw_gain": 1.0}, known=KNOWN)
    with pytest.raises(ValueError, match="direction"):
        objectives(directions={"yaw_rate_gain": "sideways"}, known=KNOWN)
    with pytest.raises(ValueError, match="has no direction"):
        objectives({"swept_sine.speed": 1.0}, known=KNOWN)
    with pytest.raises(ValueError, match="every weight is 0"):
        objectives({o.index: 0.0 for o in DEFAULT_OBJECTIVES}, known=KNOWN)
    with pytest.raises(ValueError, match="weight"):
        objectives({"yaw_rate_gain": -1.0}, known=KNOWN)
    extra = {o.index: o for o in objectives({"swept_sine.speed": 1.0}, {"swept_sine.speed": "higher"}, known=KNOWN)}
    assert extra["swept_sine.speed"].direction == "higher"


def test_scaled_costs_run_from_best_to_worst():
    scaled = scaled_costs(np.array([[1.0, 7.0], [3.0, 7.0], [2.0, 7.0]]))
    assert scaled[:, 0].tolist() == [0.0, 1.0, 0.5]
    assert scaled[:, 1].tolist() == [0.0, 0.0, 0.0]  # a constant index counts for nothing


def test_recommendation_follows_the_weights_and_lies_in_the_pareto_set():
    rng = np.random.default_rng(4)
    values = {"a.gain": rng.uniform(0.2, 0.3, 200), "a.delay": rng.uniform(0.1, 0.2, 200),
              "a.ratio": rng.uniform(1.5, 2.5, 200)}
    chosen = [Objective("a.gain", "higher"), Objective("a.delay", "lower"), Objective("a.ratio", "lower")]
    result = recommend(values, chosen, reference=0)
    best = result["recommended"]
    assert result["pareto"][best]
    assert result["scores"][best] == np.nanmin(result["scores"])
    # only the gain counts: the recommendation is the highest gain
    only_gain = [Objective("a.gain", "higher", 1.0), Objective("a.delay", "lower", 0.0), Objective("a.ratio", "lower", 0.0)]
    assert recommend(values, only_gain, reference=0)["recommended"] == int(np.argmax(values["a.gain"]))
    # improvements are against the reference row, positive = better
    k = result["recommended"]
    assert result["improvement_percent"]["a.gain"] == pytest.approx(100 * (values["a.gain"][k] / values["a.gain"][0] - 1))
    assert result["improvement_percent"]["a.delay"] == pytest.approx(100 * (1 - values["a.delay"][k] / values["a.delay"][0]))


def test_a_design_without_a_value_is_left_out():
    values = {"a.gain": np.array([0.2, math.nan, 0.3]), "a.delay": np.array([0.1, 0.05, 0.2])}
    chosen = [Objective("a.gain", "higher"), Objective("a.delay", "lower")]
    result = recommend(values, chosen, reference=0)
    assert not result["pareto"][1] and math.isnan(result["scores"][1])
