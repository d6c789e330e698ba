"""Column hardpoints against an independent 3-D yoke construction (DESIGN.md section 6).

The construction knows nothing of the closed form: yokes are vectors, each shaft turns
about its own axis (Rodrigues), and the cross-pin constraint (the two arms of a cross stay
perpendicular) fixes the intermediate shaft's angle for each input angle, then the output
shaft's, found by root-finding. The ratio is the numerical derivative of the output angle.
"""

import json as _json
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from steering_harness import hardpoints as hp
from steering_harness.cli import main
from steering_harness.ratio_study import ratio_curve


def rotate(v, axis, angle):
    """Rodrigues: v turned by angle about the unit axis."""
    return v * math.cos(angle) + np.cross(axis, v) * math.sin(angle) + axis * np.dot(axis, v) * (1 - math.cos(angle))


def unit(v):
    return np.asarray(v, float) / np.linalg.norm(v)


def follow(previous_angle, step_guess, constraint):
    """The root of constraint(angle) = 0 next to previous_angle + step_guess (roots lie 180 deg apart)."""
    guess = previous_angle + step_guess
    return brentq(constraint, guess - 1.2, guess + 1.2, xtol=1e-14)


def yoke_construction(a1, a2, a3, alpha, thetas, start=None, at=None):
    """Output-shaft angles for input-yoke angles ``thetas`` (from bend plane 1), and the
    intermediate's; ``alpha``: the joint-2 yoke of the intermediate turned by alpha about a2
    from its joint-1 yoke (right-handed)."""
    e1 = unit(a2 - np.dot(a2, a1) * a1)  # input yoke at theta = 0: in bend plane 1
    v0 = unit(np.cross(a2, e1))  # intermediate's arm at joint 1, perpendicular to the input arm and to a2
    w0 = rotate(v0, a2, alpha)  # intermediate's arm at joint 2
    z0 = unit(np.cross(a3, w0))  # output arm, perpendicular to w0 and to a3
    phis, outs = [0.0], [0.0]
    if start is not None:  # continue from a known output angle at input angle ``at``: find phi there first
        u = rotate(e1, a1, at)
        phi = follow(0.0, at, lambda p: np.dot(u, rotate(v0, a2, p)))
        phis, outs = [0.0, phi], [0.0, start]
    for k in range(len(phis), len(thetas)):
        u = rotate(e1, a1, thetas[k])
        phi = follow(phis[-1], thetas[k] - thetas[k - 1], lambda p: np.dot(u, rotate(v0, a2, p)))
        w = rotate(w0, a2, phi)
        out = follow(outs[-1], phi - phis[-1], lambda q: np.dot(w, rotate(z0, a3, q)))
        phis.append(phi)
        outs.append(out)
    return np.array(phis), np.array(outs)


def random_layout(rng):
    """Points of a plausible column: wheel axis, two joints, pinion axis, bends 5..35 deg."""
    a1 = unit(rng.normal(size=3))
    b1, b2 = np.radians(rng.uniform(5, 35, size=2))
    # a2: a1 turned by b1 about a random perpendicular; a3: a2 turned by b2 about another
    p1 = unit(np.cross(a1, rng.normal(size=3)))
    a2 = rotate(a1, p1, b1)
    p2 = unit(np.cross(a2, rng.normal(size=3)))
    a3 = rotate(a2, p2, b2)
    sw_point = rng.normal(size=3)
    j1 = sw_point + rng.uniform(0.2, 0.5) * a1
    j2 = j1 + rng.uniform(0.2, 0.4) * a2
    pinion_point = j2 + rng.uniform(0.05, 0.2) * a3
    # directions given with arbitrary length and, for the pinion, pointing upstream
    return dict(steering_wheel_point=sw_point, steering_wheel_direction=2.5 * a1, joint1=j1, joint2=j2,
                pinion_point=pinion_point, pinion_direction=-0.7 * a3), (a1, a2, a3, b1, b2)


THETAS = np.linspace(0.0, math.pi, 181)
"""Input-yoke angles over one period of the ratio (180 deg)."""
EPS = 1e-6


def construction_ratio(a1, a2, a3, alpha, thetas=THETAS):
    """i_u = d(output)/d(input) of the construction: central differences of +-EPS rad at each
    angle, each side solved from the chain's solution there."""
    _, out = yoke_construction(a1, a2, a3, alpha, thetas)
    ratio = np.empty_like(thetas)
    for k, theta in enumerate(thetas):
        _, plus = yoke_construction(a1, a2, a3, alpha, np.array([0.0, theta, theta + EPS]), start=out[k], at=theta)
        _, minus = yoke_construction(a1, a2, a3, alpha, np.array([0.0, theta, theta - EPS]), start=out[k], at=theta)
        ratio[k] = (plus[-1] - minus[-1]) / (2 * EPS)
    return ratio


@pytest.mark.parametrize("seed", [1, 2, 3, 4])
def test_angles_and_ratio_match_the_yoke_construction(seed):
    rng = np.random.default_rng(seed)
    points, (a1, a2, a3, b1, b2) = random_layout(rng)
    geometry = hp.column_geometry(**points)
    assert geometry.bend_angle_1 == pytest.approx(b1, abs=1e-12)
    assert geometry.bend_angle_2 == pytest.approx(b2, abs=1e-12)
    for alpha in (0.0, rng.uniform(-1.5, 1.5)):
        ratio = hp.shaft_ratio(THETAS, geometry.bend_angle_1, geometry.bend_angle_2, alpha - geometry.plane_angle)
        assert np.max(np.abs(construction_ratio(a1, a2, a3, alpha) - ratio)) < 1e-6, alpha
    # the chosen phase gives the smallest fluctuation the construction finds over a scan of alpha
    best_3d = np.ptp(construction_ratio(a1, a2, a3, geometry.phase_angle))
    coarse = np.linspace(0.0, math.pi, 61)
    for a in np.radians(np.arange(-90, 90, 15.0)):
        assert best_3d <= np.ptp(construction_ratio(a1, a2, a3, a, coarse)) + 1e-6, a
    assert geometry.fluctuation == pytest.approx(best_3d, abs=1e-5)
    assert geometry.fluctuation <= geometry.fluctuation_in_phase + 1e-12


def test_the_plane_angle_matches_the_construction_turn_of_the_second_bend_plane():
    """A layout built with a known plane angle: psi comes back, and alpha = psi cancels equal bends."""
    a1 = np.array([1.0, 0.0, 0.0])
    b, psi = math.radians(22.0), math.radians(35.0)
    a2 = rotate(a1, np.array([0.0, 0.0, 1.0]), b)  # bend plane 1 = xy plane, normal +z
    n2 = rotate(unit(np.cross(a1, a2)), a2, psi)  # normal of bend plane 2
    a3 = rotate(a2, n2, -b)  # bent back by the same angle (Z arrangement): equal bends
    j1 = np.zeros(3)
    j2 = 0.3 * a2
    geometry = hp.column_geometry([-0.4, 0, 0], a1, j1, j2, j2 + 0.1 * a3, a3)
    assert geometry.plane_angle == pytest.approx(psi, abs=1e-12)
    assert geometry.phase_angle == pytest.approx(psi, abs=1e-6)
    assert geometry.fluctuation < 1e-9  # constant velocity
    assert np.ptp(construction_ratio(a1, a2, a3, geometry.phase_angle)) < 1e-6


def test_bad_hardpoints_are_refused():
    with pytest.raises(ValueError, match="joint1 lies"):
        hp.column_geometry([0, 0, 0], [1, 0, 0], [0.3, 0.1, 0], [0.6, 0.2, 0], [0.7, 0.2, 0], [1, 0, 0])
    with pytest.raises(ValueError, match="90 deg"):
        hp.column_geometry([0, 0, 0], [1, 0, 0], [0.3, 0, 0], [0.3, 0.3, 0], [0.3, 0.4, 0], [0, 1, 0.0001] )


def test_phasing_subcommand_prints_json_and_feeds_a_manoeuvre(tmp_path, fmu_path, capsys):
    rng = np.random.default_rng(7)
    points, _ = random_layout(rng)
    data = {"steering_wheel_axis": {"point": list(points["steering_wheel_point"]),
                                    "direction": list(points["steering_wheel_direction"])},
            "joint1": list(points["joint1"]), "joint2": list(points["joint2"]),
            "pinion_axis": {"point": list(points["pinion_point"]), "direction": list(points["pinion_direction"])}}
    path = tmp_path / "column.json"
    path.write_text(_json.dumps(data))
    assert main(["phasing", str(path), "--json"]) == 0
    got = _json.loads(capsys.readouterr().out)
    geometry = hp.column_geometry(**points)
    assert got["parameters"]["cardan.phaseAngle"] == pytest.approx(geometry.phase_angle)
    assert main(["phasing", str(path)]) == 0
    assert "phase angle" in capsys.readouterr().out
    assert main(["released-steering", "--fmu", fmu_path, "--speed", "60", "--duration", "4", "--quiet", "--json",
                 "--hardpoints", str(path)]) == 0


def test_the_fmu_turns_its_output_shaft_as_the_construction_does(fmu_path):
    """The FMU with the angles of a random layout: its ratio.shaft over the steering-wheel angle
    against the 3-D construction at theta = theta_sw + theta0."""
    rng = np.random.default_rng(11)
    points, (a1, a2, a3, _, _) = random_layout(rng)
    geometry = hp.column_geometry(**points)
    alpha, theta0 = 0.4, 0.3
    params = {**geometry.fmu_parameters(), "cardan.phaseAngle": alpha}
    curve = ratio_curve(fmu_path, phase_angle=alpha, initial_angle=theta0, span=(0.0, math.pi),
                        steering_parameters=params)
    thetas = curve["steeringWheel.angle"][::20] + theta0
    expected = construction_ratio(a1, a2, a3, alpha, np.concatenate([[0.0], thetas]))[1:]
    assert np.max(np.abs(curve["ratio.shaft"][::20] - expected)) < 1e-6
