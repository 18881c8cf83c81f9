"""Principal screws and pitches (storm_core.screws.principal_screws): hand-computed cylindroids and
3-systems, Hunt's pitch quadric, and properties over random systems (the pitches are the extreme values
of h = s·s0 / s·s over the system, the principal screws are members, mutually perpendicular and
reciprocal, and they move with a rigid motion and scale with the length unit)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import (
    couple,
    directions,
    length_scales,
    line,
    move,
    points,
    reals,
    rigid_motions,
    rodrigues,
    scale_moments,
)

from storm_core.screws import ScrewSystem, principal_screws

X, Y, Z = np.eye(3)
ORIGIN = np.zeros(3)


def _pitch(x: np.ndarray) -> float:
    return float(x[:3] @ x[3:] / (x[:3] @ x[:3]))


def test_cylindroid_of_two_perpendicular_lines() -> None:
    # x = α[x; 0] + β[y; a z × y] = [α, β, 0; -aβ, 0, 0]: h = -a αβ / (α² + β²), extreme at α = ±β.
    a = 0.4
    p = principal_screws(np.array([line(ORIGIN, X), line(a * Z, Y)]))
    np.testing.assert_allclose(p.pitches, [-a / 2, a / 2], atol=1e-12)
    np.testing.assert_allclose(p.centre, [0.0, 0.0, a / 2], atol=1e-12)
    np.testing.assert_allclose(np.abs(p.nodal_axis), Z, atol=1e-12)
    np.testing.assert_allclose(np.abs(p.directions), np.full((2, 3), [1, 1, 0]) / math.sqrt(2), atol=1e-12)
    assert p.directions[0] @ (X - Y) == pytest.approx(0.0, abs=1e-12)  # -a/2 on the bisector x + y
    np.testing.assert_allclose(p.points, np.tile([0.0, 0.0, a / 2], (2, 1)), atol=1e-12)


@pytest.mark.parametrize("theta", [0.3, 1.1, 2.5])
def test_cylindroid_of_two_lines_at_an_angle(theta: float) -> None:
    # line x at O and line u = (cos θ, sin θ, 0) at a z: h = -a sin θ αβ / (α² + 2αβ cos θ + β²), extreme on
    # the bisectors α = ±β: -(a/2) tan(θ/2) and (a/2) cot(θ/2); both axes cross the z axis at a/2.
    a = 0.3
    u = np.array([math.cos(theta), math.sin(theta), 0.0])
    p = principal_screws(np.array([line(ORIGIN, X), line(a * Z, u)]))
    np.testing.assert_allclose(p.pitches, [-a / 2 * math.tan(theta / 2), a / 2 / math.tan(theta / 2)],
                               atol=1e-12)
    np.testing.assert_allclose(p.centre, [0.0, 0.0, a / 2], atol=1e-12)
    bisector = (X + u) / np.linalg.norm(X + u)
    assert abs(p.directions[0] @ bisector) == pytest.approx(1.0, abs=1e-12)


def test_three_system_from_its_principal_screws_in_another_basis() -> None:
    centre = np.array([0.2, -0.1, 0.5])
    frame = rodrigues(np.array([2.0, -1.0, 2.0]) / 3.0, 0.9)
    hs = (-0.3, 0.1, 0.4)
    principal = np.array([line(centre, frame[:, i], hs[i]) for i in range(3)])
    mix = np.array([[1.0, 2.0, -1.0], [0.5, -1.0, 3.0], [2.0, 0.0, 1.0]])
    p = principal_screws(mix @ principal)
    np.testing.assert_allclose(p.pitches, hs, atol=1e-12)
    np.testing.assert_allclose(p.centre, centre, atol=1e-12)
    np.testing.assert_allclose(np.abs(p.directions @ frame), np.eye(3), atol=1e-12)


def test_three_system_of_three_lines_two_meeting() -> None:
    # Lines x and y through O, and z through a x: x = [α, β, γ; 0, -aγ, 0] (a x × z = -a y): the pitch form
    # s·s0 = -aβγ, so the pitches are 0 (along x) and ∓a/2 on (y ± z)/√2; the centre is where they meet.
    a = 0.2
    p = principal_screws(np.array([line(ORIGIN, X), line(ORIGIN, Y), line(a * X, Z)]))
    np.testing.assert_allclose(p.pitches, [-a / 2, 0.0, a / 2], atol=1e-12)
    np.testing.assert_allclose(np.abs(p.directions[1]), X, atol=1e-12)
    # the x axis and the axes of [0, 1, ±1; 0, ∓a, 0] ... meet on the x axis: centre (a/2, 0, 0)
    np.testing.assert_allclose(p.centre, [a / 2, 0.0, 0.0], atol=1e-12)


def test_pitch_quadric_holds_the_axes_of_each_pitch() -> None:
    centre = np.array([0.3, 0.1, -0.2])
    hs = (-0.2, 0.1, 0.3)
    frame = rodrigues(np.array([0.0, 0.6, 0.8]), 0.5)
    principal = np.array([line(centre, frame[:, i], hs[i]) for i in range(3)])
    p = principal_screws(principal)
    rng = np.random.default_rng(0)
    for h in (0.0, 0.05, 0.2):
        q = p.pitch_quadric(h)
        for _ in range(4):
            # Σ (h_i - h) λ_i² = 0: choose λ_2, λ_3 and solve for λ_1 (h_1 - h < 0 < h_3 - h)
            l2, l3 = rng.uniform(-1, 1), rng.uniform(0.2, 1)
            l1 = math.sqrt(((hs[1] - h) * l2**2 + (hs[2] - h) * l3**2) / (h - hs[0])) if (
                (hs[1] - h) * l2**2 + (hs[2] - h) * l3**2) > 0 else None
            if l1 is None:
                continue
            x = np.array([l1, l2, l3]) @ principal
            assert _pitch(x) == pytest.approx(h, abs=1e-12)
            foot = np.cross(x[:3], x[3:]) / (x[:3] @ x[:3])
            for t in (0.0, 0.7, -1.3):
                r = np.append(foot + t * x[:3], 1.0)
                assert abs(r @ q @ r) < 1e-12


def test_four_and_five_systems_take_their_reciprocals_principal_screws_negated() -> None:
    a = 0.4
    two = ScrewSystem(np.array([line(ORIGIN, X), line(a * Z, Y)]), "wrench")
    four = principal_screws(two.reciprocal())
    np.testing.assert_allclose(four.pitches, [-a / 2, a / 2], atol=1e-12)  # +a/2 on x + y, -a/2 on x - y
    assert abs(four.directions[1] @ (X + Y)) == pytest.approx(math.sqrt(2), abs=1e-12)
    np.testing.assert_allclose(four.centre, [0.0, 0.0, a / 2], atol=1e-12)
    five = principal_screws(ScrewSystem(np.array([line(ORIGIN, X, 0.3)])).reciprocal())
    np.testing.assert_allclose(five.pitches, [-0.3], atol=1e-12)


def test_couples_and_free_directions() -> None:
    p = principal_screws(np.array([line(ORIGIN, Z), couple(X + Z)]))  # the couple is not normal to z
    assert p.screws.shape == (0, 6) and p.free_directions == 1
    np.testing.assert_allclose(np.abs(p.couples), [np.array([1, 0, 1]) / math.sqrt(2)], atol=1e-12)
    q = principal_screws(np.array([line(ORIGIN, Z, 0.2), couple(X)]))  # normal: a plane of parallel screws
    np.testing.assert_allclose(q.pitches, [0.2], atol=1e-12)
    with pytest.raises(ValueError, match="pitch_quadric"):
        q.pitch_quadric()


# ---- properties over random systems -------------------------------------------------------------------
@st.composite
def finite_systems(draw: st.DrawFn) -> tuple[np.ndarray, float]:
    n = draw(st.sampled_from([2, 3]))
    rows = np.array([line(draw(points()), draw(directions()), draw(reals(-1.0, 1.0))) for _ in range(n)])
    sv = np.linalg.svd(rows, compute_uv=False)
    if sv[-1] < 1e-2 * sv[0] or np.linalg.svd(rows[:, :3], compute_uv=False)[-1] < 1e-2:
        rows = np.array([line(ORIGIN, X, 0.3), line(0.5 * Z, Y, -0.1), line(0.2 * X, Z, 0.2)])[:n]
    return rows, draw(length_scales())


@settings(max_examples=40)
@given(finite_systems(), rigid_motions(), st.lists(reals(-1.0, 1.0), min_size=3, max_size=3))
def test_principal_pitches_bound_every_pitch_and_move_with_the_frame(case, motion, coef) -> None:
    rows, unit = case
    p = principal_screws(rows)
    n = rows.shape[0]
    x = np.array(coef[:n]) @ rows
    if x[:3] @ x[:3] > 1e-6:
        assert p.pitches[0] - 1e-9 <= _pitch(x) <= p.pitches[-1] + 1e-9
    # the principal screws are members, of their pitch, perpendicular and reciprocal to each other
    system = ScrewSystem(rows)
    for screw, h in zip(p.screws, p.pitches, strict=True):
        assert system.contains(screw)
        assert _pitch(screw) == pytest.approx(h, abs=1e-9)
    gram = p.directions @ p.directions.T
    np.testing.assert_allclose(gram, np.eye(n), atol=1e-9)
    recip = p.screws[:, :3] @ p.screws[:, 3:].T + p.screws[:, 3:] @ p.screws[:, :3].T
    np.testing.assert_allclose(recip - np.diag(recip.diagonal()), 0.0, atol=1e-9)
    # in another frame and unit: pitches scale with the unit, the centre moves with the frame
    rot, shift = motion
    moved = principal_screws(move(scale_moments(rows, unit), rot, shift * unit))
    np.testing.assert_allclose(moved.pitches, p.pitches * unit, atol=1e-8 * unit)
    if n == 3 or p.screws.shape[0] == 2:
        np.testing.assert_allclose(moved.centre, rot @ (p.centre * unit) + shift * unit,
                                   atol=1e-7 * unit * (1 + np.linalg.norm(shift)))
