"""Geometric reciprocity: the virtual coefficient (STORM eq. 4), eq. 5 and the conditions of Table II.

For unit screws of finite pitches ``h, h'`` whose axes make the angle ``λ`` and have the common
normal ``r`` (signed along ``u × u'``, from the first axis to the second),

    ζ ∘ ξ = (h + h') cos λ − r sin λ                                     (eq. 4; Hunt, §11.7)

since ``[u; p × u + h u] ∘ [u'; p' × u' + h' u'] = (h + h') u·u' − (p' − p)·(u × u')``. The pair is
reciprocal when this vanishes (first line of eq. 5), i.e. ``h' = r tan λ − h``. (The second line of
eq. 5 as printed in the paper, ``h' = h − r tan λ``, has the sign of ``h`` flipped — no sign convention
for ``r`` or ``λ`` reconciles it with the first line when ``h ≠ 0`` — so the tests construct pairs from
the first line; see ``test_printed_second_line_of_eq5_is_a_sign_typo``.)
With one infinite pitch ``[0; u]`` the product is ``cos λ``; two infinite pitches give zero.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import couple, line, move, reals, rigid_motions, unit_screws

import storm_core as sc
from storm_core.screws import Reciprocity as R

pytestmark = pytest.mark.numerics


def screw(row: np.ndarray) -> sc.Screw:
    return sc.Screw.from_plucker(row)


def eq5_pair(h: float, r: float, lam: float) -> tuple[np.ndarray, np.ndarray, float]:
    """A reciprocal pair by eq. 5: pitch h on the z axis; pitch h' = r tan λ − h on the axis through
    (r, 0, 0) along (0, −sin λ, cos λ). Then u × u' = (sin λ, 0, 0): the common normal is +x, length r."""
    u2 = np.array([0.0, -math.sin(lam), math.cos(lam)])
    h2 = r * math.tan(lam) - h
    return line([0, 0, 0], [0, 0, 1], h), line([r, 0, 0], u2, h2), h2


# ---- eq. 4: the virtual coefficient is the reciprocal product of the unit screws ---------------------
@settings(max_examples=150, deadline=None)
@given(unit_screws(bound=3.0), unit_screws(bound=3.0))
def test_virtual_coefficient_equals_reciprocal_product(
    s1: tuple[np.ndarray, np.ndarray, float], s2: tuple[np.ndarray, np.ndarray, float]
) -> None:
    a = sc.Screw.from_axis(*s1)
    b = sc.Screw.from_axis(*s2)
    g = sc.screws.pair_geometry(a, b)
    bound = 3.0 * math.sqrt(3.0) + 3.0  # |p| + |h| of the drawn screws
    assert g.virtual_coefficient == pytest.approx(sc.reciprocal_product(a, b), abs=1e-9 * bound)
    assert 0.0 <= g.angle <= math.pi
    assert g.angle == pytest.approx(math.acos(np.clip(a.direction @ b.direction, -1, 1)), abs=1e-6)


def test_pair_geometry_by_hand() -> None:
    # Pitch 0.2 about x through O; pitch 0.5 about y through (0, 0, 3). λ = 90°, u × u' = z, r = +3.
    a = sc.Screw.helical([0, 0, 0], [1, 0, 0], 0.2)
    b = sc.Screw.helical([0, 0, 3], [0, 1, 0], 0.5)
    np.testing.assert_allclose(b.coords, [0, 1, 0, -3, 0.5, 0])  # (0, 0, 3) × y = (−3, 0, 0)
    g = sc.screws.pair_geometry(a, b)
    assert (g.pitch_a, g.pitch_b) == (pytest.approx(0.2), pytest.approx(0.5))
    assert g.distance == pytest.approx(3.0) and g.angle == pytest.approx(math.pi / 2)
    # (0.2 + 0.5) cos 90° − 3 sin 90° = −3 = a ∘ b = a_s · b_s0 = (1, 0, 0)·(−3, 0.5, 0).
    assert g.virtual_coefficient == pytest.approx(-3.0)
    assert sc.reciprocal_product(a, b) == pytest.approx(-3.0)
    # Swapped: the normal flips (u' × u = −z) and so does the way from one axis to the other
    # ((0, 0, 0) − (0, 0, 3)), so r = (−3 z)·(−z) = +3 again; λ and the coefficient are symmetric.
    g2 = sc.screws.pair_geometry(b, a)
    assert g2.distance == pytest.approx(3.0) and g2.angle == pytest.approx(math.pi / 2)
    assert g2.virtual_coefficient == pytest.approx(-3.0)


def test_pair_geometry_of_parallel_and_infinite_pitch_screws() -> None:
    # Parallel axes 5 apart (anti-parallel): λ = π, distance 5, coefficient (h + h') cos π.
    a = sc.Screw.helical([0, 0, 0], [0, 0, 1], 0.3)
    b = sc.Screw.helical([3, 4, 9], [0, 0, -1], 0.1)
    g = sc.screws.pair_geometry(a, b)
    assert g.angle == pytest.approx(math.pi) and abs(g.distance) == pytest.approx(5.0)
    assert g.virtual_coefficient == pytest.approx(-0.4) == sc.reciprocal_product(a, b)
    # Infinite pitch: the coefficient is cos λ = (1, 0, 1)/√2 · z.
    c = sc.Screw.couple([1, 0, 1])
    g = sc.screws.pair_geometry(c, a)
    assert math.isinf(g.pitch_a) and g.angle == pytest.approx(math.pi / 4)
    assert g.virtual_coefficient == pytest.approx(1 / math.sqrt(2)) == sc.reciprocal_product(c, a)
    assert sc.screws.pair_geometry(c, sc.Screw.couple([0, 1, 0])).virtual_coefficient == 0.0


# ---- Table II, one hand case per condition -----------------------------------------------------------
def test_coplanar_zero_pitch_lines_intersecting() -> None:
    a = sc.Screw.revolute([1, 2, 3], [1, 0, 0])
    b = sc.Screw.force([1, 2, 3], [0, 1, 1])  # through the same point
    c = sc.Screw.force([5, 2, 3], [0, 0, 1])  # meets a at (5, 2, 3)
    for x, y in ((a, b), (a, c), (b, a)):
        assert sc.screws.geometric_reciprocity(x, y) is R.COPLANAR_ZERO_PITCH
        assert sc.is_reciprocal(x, y)
        assert sc.screws.pair_geometry(x, y).distance == pytest.approx(0.0, abs=1e-12)


def test_coplanar_zero_pitch_lines_parallel() -> None:
    a = sc.Screw.revolute([0, 0, 0], [0, 0, 1])
    b = sc.Screw.force([5, -2, 7], [0, 0, -3])
    assert sc.screws.geometric_reciprocity(a, b) is R.COPLANAR_ZERO_PITCH
    assert sc.screws.geometric_reciprocity(b, a) is R.COPLANAR_ZERO_PITCH
    assert sc.reciprocal_product(a, b) == pytest.approx(0.0, abs=1e-15)


def test_zero_pitch_perpendicular_to_infinite_pitch() -> None:
    line_ = sc.Screw.revolute([1, 1, 1], [1, 0, 0])
    perp = sc.Screw.couple([0, 1, 0])
    oblique = sc.Screw.couple([1, 1, 0])
    assert sc.screws.geometric_reciprocity(line_, perp) is R.ZERO_PERPENDICULAR_INFINITE
    assert sc.screws.geometric_reciprocity(perp, line_) is R.ZERO_PERPENDICULAR_INFINITE
    assert sc.screws.geometric_reciprocity(line_, oblique) is R.NOT_RECIPROCAL
    assert sc.reciprocal_product(line_, oblique) == pytest.approx(1 / math.sqrt(2))


def test_finite_pitch_perpendicular_to_infinite_pitch() -> None:
    helix = sc.Screw.helical([0, 2, 0], [0, 0, 1], 0.05)
    infinite = sc.Screw.prismatic([1, -1, 0])
    assert sc.screws.geometric_reciprocity(helix, infinite) is R.FINITE_PERPENDICULAR_INFINITE
    assert sc.screws.geometric_reciprocity(helix, sc.Screw.prismatic([0, 0, 1])) is R.NOT_RECIPROCAL


@pytest.mark.parametrize("u2", [[1, 0, 0], [0, 1, 0], [1, 2, 3], [-1, 0, 0]])
def test_two_infinite_pitches_always(u2: list[float]) -> None:
    a = sc.Screw.couple([1, 0, 0])
    b = sc.Screw.prismatic(u2)
    assert sc.screws.geometric_reciprocity(a, b) is R.BOTH_INFINITE
    assert sc.screws.pair_geometry(a, b).virtual_coefficient == 0.0
    assert sc.reciprocal_product(a, b) == 0.0


def test_skew_zero_pitch_lines_are_not_reciprocal() -> None:
    a = sc.Screw.revolute([0, 0, 0], [1, 0, 0])
    b = sc.Screw.force([0, 0, 2], [0, 1, 0])
    assert sc.screws.geometric_reciprocity(a, b) is R.NOT_RECIPROCAL
    assert not sc.is_reciprocal(a, b)
    # −r sin λ = −2 for λ = 90°, r = 2.
    assert sc.screws.pair_geometry(a, b).virtual_coefficient == pytest.approx(-2.0)


@pytest.mark.parametrize(
    ("h", "r", "lam"),
    [(0.1, 0.5, math.pi / 6), (-0.3, 2.0, 1.0), (0.7, -0.4, 2.5), (0.0, 1.0, math.pi / 4), (2.0, 0.0, 0.3)],
)
def test_helical_pair_satisfying_eq5(h: float, r: float, lam: float) -> None:
    a, b, h2 = eq5_pair(h, r, lam)
    g = sc.screws.pair_geometry(screw(a), screw(b))
    assert g.pitch_a == pytest.approx(h) and g.pitch_b == pytest.approx(h2)
    assert g.distance == pytest.approx(r) and g.angle == pytest.approx(lam)
    assert (h + h2) * math.cos(lam) - r * math.sin(lam) == pytest.approx(0.0, abs=1e-14)
    assert g.virtual_coefficient == pytest.approx(0.0, abs=1e-12)
    assert sc.reciprocal_product(a, b) == pytest.approx(0.0, abs=1e-12)
    expected = R.COPLANAR_ZERO_PITCH if h == 0 and h2 == 0 else R.PITCH_DISTANCE_ANGLE
    assert sc.screws.geometric_reciprocity(screw(a), screw(b)) is expected
    assert sc.is_reciprocal(a, b)
    # Changing h' by 1e-6 breaks it: the coefficient becomes 1e-6 cos λ.
    a_, b_off, _ = eq5_pair(h, r, lam)
    b_off = b_off + np.r_[0, 0, 0, 1e-6 * b_off[:3]]
    assert sc.screws.geometric_reciprocity(screw(a_), screw(b_off)) is R.NOT_RECIPROCAL
    assert not sc.is_reciprocal(a_, b_off)


def test_printed_second_line_of_eq5_is_a_sign_typo() -> None:
    # (h + h') cos λ − r sin λ = 0  <=>  h' = r tan λ − h. The printed h' = h − r tan λ gives
    # (2h − r tan λ) cos λ − r sin λ = 2 (h cos λ − r sin λ), zero only in special cases.
    h, r, lam = 0.3, 0.5, 0.6
    a = line([0, 0, 0], [0, 0, 1], h)
    u2 = [0.0, -math.sin(lam), math.cos(lam)]
    printed = line([r, 0, 0], u2, h - r * math.tan(lam))
    assert sc.reciprocal_product(a, printed) == pytest.approx(2 * (h * math.cos(lam) - r * math.sin(lam)))
    assert sc.screws.geometric_reciprocity(screw(a), screw(printed)) is R.NOT_RECIPROCAL
    # The first line with the same numbers: h' = r tan λ − h is reciprocal.
    a1, b1, _ = eq5_pair(h, r, lam)
    assert sc.screws.geometric_reciprocity(screw(a1), screw(b1)) is R.PITCH_DISTANCE_ANGLE


def test_perpendicular_intersecting_screws_of_any_pitch() -> None:
    # λ = 90°, r = 0: (h + h')·0 − 0·1 = 0 whatever the pitches.
    a = sc.Screw.helical([1, 1, 1], [1, 0, 0], 0.4)
    b = sc.Screw.helical([1, 1, 1], [0, 0, 1], -1.7)
    assert sc.screws.geometric_reciprocity(a, b) is R.PITCH_DISTANCE_ANGLE
    assert sc.is_reciprocal(a, b)


def test_parallel_screws_with_opposite_pitches() -> None:
    # λ = 0: reciprocal iff h + h' = 0, at any distance.
    a = sc.Screw.helical([0, 0, 0], [0, 0, 1], 0.25)
    opposite = sc.Screw.helical([3, 1, 0], [0, 0, 1], -0.25)
    assert sc.screws.geometric_reciprocity(a, opposite) is R.PITCH_DISTANCE_ANGLE
    same_sign = sc.Screw.helical([3, 1, 0], [0, 0, 1], 0.25)
    assert sc.screws.geometric_reciprocity(a, same_sign) is R.NOT_RECIPROCAL
    assert sc.screws.geometric_reciprocity(a, sc.Screw.helical([0, 0, 5], [0, 0, 1], 0.0)) is R.NOT_RECIPROCAL


# ---- geometric and algebraic reciprocity agree ----------------------------------------------------
@settings(max_examples=150, deadline=None)
@given(unit_screws(bound=2.0), unit_screws(bound=2.0), reals(-1.0, 1.0))
def test_geometric_agrees_with_is_reciprocal_on_random_pairs(
    s1: tuple[np.ndarray, np.ndarray, float], s2: tuple[np.ndarray, np.ndarray, float], amp: float
) -> None:
    a = sc.Screw.from_axis(*s1)
    b = sc.Wrench(10.0**amp * sc.Screw.from_axis(*s2).coords)
    geometric = sc.screws.geometric_reciprocity(a, b) is not R.NOT_RECIPROCAL
    assert geometric == sc.is_reciprocal(a, b)


def lengths() -> st.SearchStrategy[float]:
    """0, or a signed length between 1e-3 and 2 (not 1e-184: squares underflow in any norm)."""
    signed = st.tuples(reals(1e-3, 2.0), st.sampled_from([1.0, -1.0])).map(lambda t: t[0] * t[1])
    return st.one_of(st.just(0.0), signed)


@settings(max_examples=100, deadline=None)
@given(
    lengths(),
    lengths(),
    st.one_of(reals(0.05, 1.45), reals(1.70, 3.09)),
    rigid_motions(size=1.0),
    reals(-3.0, 3.0),
)
def test_geometric_agrees_with_is_reciprocal_on_constructed_pairs(
    h: float, r: float, lam: float, motion: tuple[np.ndarray, np.ndarray], unit_exp: float
) -> None:
    rot, t = motion
    a, b, h2 = eq5_pair(h, r, lam)
    unit = 10.0**unit_exp  # any length unit
    a, b = (move(np.r_[x[:3], unit * x[3:]], rot, unit * t) for x in (a, b))
    sa, sb = screw(a), screw(b)
    g = sc.screws.pair_geometry(sa, sb)
    assert g.angle == pytest.approx(lam, abs=1e-9)
    assert g.distance == pytest.approx(unit * r, abs=1e-9 * unit * (1 + np.linalg.norm(t)))
    assert sc.is_reciprocal(a, b)
    assert sc.screws.geometric_reciprocity(sa, sb) is not R.NOT_RECIPROCAL
    # Off by 1e-5 in h': both say not reciprocal.
    off = b + np.r_[0, 0, 0, 1e-5 * unit * b[:3]]
    assert not sc.is_reciprocal(a, off)
    assert sc.screws.geometric_reciprocity(sa, screw(off)) is R.NOT_RECIPROCAL


@settings(max_examples=60, deadline=None)
@given(rigid_motions(size=1.0), reals(0.1, 3.0), st.sampled_from(["couple", "line"]))
def test_table2_conditions_survive_a_change_of_frame(
    motion: tuple[np.ndarray, np.ndarray], d: float, other: str
) -> None:
    rot, t = motion
    z_line = line([0, 0, 0], [0, 0, 1])
    cases = {
        "couple": (couple([1, 0, 0]), R.ZERO_PERPENDICULAR_INFINITE),
        "line": (line([d, 0, 0], [0, 0, 1]), R.COPLANAR_ZERO_PITCH),
    }
    x, expected = cases[other]
    assert sc.screws.geometric_reciprocity(screw(move(z_line, rot, t)), screw(move(x, rot, t))) is expected
    skew_line = line([0, d, 0], [1, 0, 0])  # perpendicular to z, at distance d from it
    z_moved = screw(move(z_line, rot, t))
    assert sc.screws.geometric_reciprocity(z_moved, screw(move(skew_line, rot, t))) is R.NOT_RECIPROCAL
    couple_z = screw(move(couple([0, 0, 1]), rot, t))
    expected_z = R.BOTH_INFINITE if other == "couple" else R.NOT_RECIPROCAL
    assert sc.screws.geometric_reciprocity(couple_z, screw(move(x, rot, t))) is expected_z


def test_near_infinite_pitch_screws_are_reciprocal_to_couples() -> None:
    # [1e-12 x-line; couple z]: its direction part is below SCREW_RTOL of its moment, so `pitch` and
    # `kind` call it infinite pitch, and so does geometric_reciprocity (two infinite pitches, Table II).
    # is_reciprocal documents the same rule ("two infinite-pitch screws are always reciprocal").
    a = sc.Screw.couple([0, 0, 1])
    b = sc.Screw.from_plucker([0, 0, 1e-12, 0, -1e-12, 1])
    assert math.isinf(b.pitch) and b.kind is sc.ScrewKind.INFINITE
    assert sc.screws.geometric_reciprocity(a, b) is R.BOTH_INFINITE
    assert sc.is_reciprocal(a, b)

