"""ScrewSystem: order, basis, contains, same_as, span, intersection, empty/everything, roles, tolerances.

Hand examples use the line geometry of Hunt (Kinematic Geometry of Mechanisms, ch. 12) and STORM
Table III: a planar pencil (lines through a point in a plane) is a 2-system; two planar pencils whose
planes meet in the line joining their centres have exactly that line in common; a bundle (all lines
through a point) is a 3-system; dim(U + V) = dim U + dim V − dim(U ∩ V).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from strategies import ORIGIN, X, Y, Z, couple, line, move, rodrigues

import storm_core as sc

pytestmark = pytest.mark.numerics

A = line(ORIGIN, X)  # the x axis
B = line(ORIGIN, Y)  # the y axis
C = line([0, 0, 1], X)  # parallel to A through (0, 0, 1)


def pencil(centre: np.ndarray, u: np.ndarray, v: np.ndarray) -> sc.ScrewSystem:
    """Planar pencil: the lines through ``centre`` in the plane spanned by ``u`` and ``v``."""
    return sc.ScrewSystem(np.array([line(centre, u), line(centre, v)]))


# ---- order and basis ----------------------------------------------------------------------------
def test_order_of_small_systems() -> None:
    assert sc.ScrewSystem(np.array([A])).order == 1
    assert sc.ScrewSystem(np.array([A, 2 * A])).order == 1
    assert sc.ScrewSystem(np.array([A, B])).order == 2
    assert sc.ScrewSystem(np.array([A, B, A + B])).order == 2
    assert sc.ScrewSystem(np.array([A, B, C])).order == 3
    assert len(sc.ScrewSystem(np.array([A, B, C]))) == 3
    assert sc.ScrewSystem(np.zeros((3, 6))).order == 0  # zero rows are no screws


def test_basis_keeps_the_given_independent_screws_in_order() -> None:
    np.testing.assert_array_equal(sc.ScrewSystem(np.array([A, 2 * A, B])).basis, [A, B])
    np.testing.assert_array_equal(sc.ScrewSystem(np.array([B, A, A + B, C])).basis, [B, A, C])
    np.testing.assert_array_equal(sc.ScrewSystem(np.array([np.zeros(6), A, -A, B])).basis, [A, B])
    s = sc.ScrewSystem(np.array([A, 2 * A, B]))
    assert s.basis.shape == (s.order, 6)


def test_basis_of_a_twist_system_and_screws() -> None:
    twists = [sc.Screw.revolute([0, 0, 0], Z), sc.Screw.revolute([0, 0, 5], Z), sc.Screw.prismatic(X)]
    s = sc.ScrewSystem.from_screws(twists)
    assert s.role == "twist" and s.order == 2
    np.testing.assert_array_equal(s.basis, [twists[0].coords, twists[2].coords])
    out = s.screws()
    assert isinstance(out, sc.Twist) and out.shape == (2,)


def test_rank_decision_reports_its_margin() -> None:
    # Unit rows x, y through O: normalized singular values 1, 1 (nothing dropped).
    d = sc.ScrewSystem(np.array([A, B])).rank_decision
    assert d.rank == 2 and d.tol == sc.DEFAULT_RTOL
    assert d.smallest_kept == pytest.approx(1.0) and d.largest_dropped == 0.0
    assert not d.near_singular
    # A repeated row: singular values √2, 0 -> kept 1 (relative), dropped at rounding level.
    d = sc.ScrewSystem(np.array([A, A])).rank_decision
    assert d.rank == 1 and d.smallest_kept == pytest.approx(1.0) and d.largest_dropped < 1e-15
    assert "rank 1" in str(d)


# ---- contains, same_as, span --------------------------------------------------------------------
def test_contains() -> None:
    s = pencil(ORIGIN, X, Y)
    assert s.contains(line(ORIGIN, X + 2 * Y))  # another line of the pencil
    assert s.contains(sc.Screw.force([0, 0, 0], [1, -1, 0]))
    assert not s.contains(line(ORIGIN, Z))  # through the centre, out of the plane
    assert not s.contains(line([0, 1, 0], X))  # in the plane, not through the centre
    assert not s.contains(couple(Z))
    assert s.contains(sc.ScrewSystem(np.array([line(ORIGIN, X - Y)])))
    assert s.contains(np.zeros(6))  # the zero vector lies in every subspace


def test_contains_accepts_a_plain_list() -> None:
    s = pencil(ORIGIN, X, Y)
    assert s.contains([1.0, 1.0, 0.0, 0.0, 0.0, 0.0])
    assert s.contains([[1.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 2.0, 0.0, 0.0, 0.0, 0.0]])
    assert not s.contains([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])


def test_same_as() -> None:
    s = pencil(ORIGIN, X, Y)
    assert s.same_as(sc.ScrewSystem(np.array([line(ORIGIN, X + Y), line(ORIGIN, X - Y), 3 * A])))
    assert not s.same_as(sc.ScrewSystem(np.array([A])))  # a subspace of it
    assert not s.same_as(sc.ScrewSystem(np.array([A, B, C])))  # containing it
    assert not s.same_as(pencil(ORIGIN, X, Z))  # same order, other plane
    assert sc.ScrewSystem.empty().same_as(sc.ScrewSystem(np.zeros((2, 6))))


def test_span() -> None:
    s = sc.ScrewSystem(np.array([A]))
    both = s.span(sc.ScrewSystem(np.array([B])))
    assert both.order == 2 and both.same_as(pencil(ORIGIN, X, Y))
    assert s.span(2 * A).order == 1
    assert s.span(sc.Screw.revolute([0, 0, 1], X)).order == 2
    # Two planar pencils sharing the x axis: 2 + 2 − 1 = 3.
    assert pencil(ORIGIN, X, Y).span(pencil(np.array([1.0, 0, 0]), X, Z)).order == 3


# ---- intersection -------------------------------------------------------------------------------
def test_intersection_of_two_planar_pencils_is_the_line_joining_their_centres() -> None:
    # Pencil 1: through O in z = 0. Pencil 2: through (1, 0, 0) in y = 0. The planes meet in the x axis,
    # which passes through both centres: the only common line.
    p1 = pencil(ORIGIN, X, Y)
    p2 = pencil(np.array([1.0, 0.0, 0.0]), X, Z)
    common = p1.intersection(p2)
    assert common.order == 1
    assert common.contains(A) and common.same_as(sc.ScrewSystem(np.array([A])))
    w = sc.Screw.from_plucker(common.basis[0])
    assert w.kind is sc.ScrewKind.ZERO
    np.testing.assert_allclose(abs(w.direction @ X), 1.0)
    np.testing.assert_allclose(w.point, [0, 0, 0], atol=1e-12)


def test_intersection_hand_cases() -> None:
    bundle = sc.ScrewSystem(np.array([line(ORIGIN, X), line(ORIGIN, Y), line(ORIGIN, Z)]))
    field = sc.ScrewSystem(np.array([line(ORIGIN, X), line(ORIGIN, Y), line([0, 1, 0], X)]))  # z = 0
    # Bundle at O ∩ planar field z = 0: the planar pencil at O in z = 0.
    assert bundle.intersection(field).same_as(pencil(ORIGIN, X, Y))
    # Two bundles (at O and at (0, 0, 2)): the line joining the centres.
    far = sc.ScrewSystem(np.array([line([0, 0, 2], X), line([0, 0, 2], Y), line([0, 0, 2], Z)]))
    assert bundle.intersection(far).same_as(sc.ScrewSystem(np.array([line(ORIGIN, Z)])))
    # Bundle ∩ three couples: nothing. Anything ∩ everything: itself.
    couples = sc.ScrewSystem(np.array([couple(X), couple(Y), couple(Z)]))
    assert bundle.intersection(couples).order == 0
    assert bundle.intersection(sc.ScrewSystem.everything()).same_as(bundle)
    assert bundle.intersection(sc.ScrewSystem.empty()).order == 0
    # dim(U + V) + dim(U ∩ V) = dim U + dim V.
    assert bundle.span(field).order + bundle.intersection(field).order == 3 + 3


# ---- empty and everything ----------------------------------------------------------------------
def test_empty_and_everything() -> None:
    e, a = sc.ScrewSystem.empty(), sc.ScrewSystem.everything()
    assert e.order == 0 and a.order == 6
    assert e.basis.shape == (0, 6) and a.basis.shape == (6, 6)
    assert e.reciprocal().same_as(a) and a.reciprocal().order == 0
    assert a.contains(line([3, -1, 2], [1, 2, 3], 0.7)) and a.contains(couple(Y))
    assert not e.contains(A) and e.contains(np.zeros(6))
    assert e.span(A).order == 1
    assert a.same_as(sc.ScrewSystem(np.array([line(ORIGIN, X), line(ORIGIN, Y), line(ORIGIN, Z),
                                              couple(X), couple(Y), couple(Z)])))


# ---- roles --------------------------------------------------------------------------------------
def test_role_duality() -> None:
    twists = sc.ScrewSystem.from_screws([sc.Screw.revolute([0, 0, 0], Z)])
    assert twists.role == "twist"
    wrenches = twists.reciprocal()
    assert wrenches.role == "wrench" and isinstance(wrenches.screws(), sc.Wrench)
    assert wrenches.reciprocal().role == "twist"
    for method in ("svd", "cofactor"):
        assert twists.reciprocal(method).role == "wrench"  # type: ignore[arg-type]
    plain = sc.ScrewSystem(np.array([A]))
    assert plain.role == "screw" and plain.reciprocal().role == "screw"
    assert type(plain.screws()) is sc.Screw
    assert sc.ScrewSystem.from_screws([sc.Screw.force([0, 0, 0], Z)]).role == "wrench"
    mixed = sc.ScrewSystem.from_screws([sc.Screw.force([0, 0, 0], Z), sc.Screw.revolute([0, 0, 0], Z)])
    assert mixed.role == "screw"
    assert sc.ScrewSystem.from_screws([sc.Screw.force([0, 0, 0], Z)], role="twist").role == "twist"
    assert sc.ScrewSystem.empty("wrench").reciprocal().role == "twist"
    # The intersection keeps the role of the system it is called on.
    assert twists.intersection(twists).role == "twist"


def test_span_of_twists_with_wrenches_is_refused() -> None:
    twists = sc.ScrewSystem.from_screws([sc.Screw.revolute([0, 0, 0], Z)])
    wrenches = sc.ScrewSystem.from_screws([sc.Screw.force([0, 0, 0], Z)])
    with pytest.raises(ValueError, match="other"):
        twists.span(wrenches)
    assert twists.span(sc.ScrewSystem(np.array([A]))).role == "twist"  # plain screws mix with anything


def test_str_names_order_and_role() -> None:
    s = sc.ScrewSystem.from_screws([sc.Screw.revolute([0, 0, 0], Z), sc.Screw.prismatic(X)])
    assert str(s).startswith("2-system of twists")
    assert str(s.reciprocal()).startswith("4-system of wrenches")  # not "wrenchs"
    from storm_core.library._examples import worked_examples_report

    report = worked_examples_report()
    assert "wrenches" in report and "wrenchs" not in report and "twistes" not in report


# ---- tolerances and near-singular systems -------------------------------------------------------
def near_singular_rows(eps: float) -> np.ndarray:
    """Lines x and y through O and the line through O along (1, 1, ε): off the pencil by ~ε.

    Normalized (all points at O, L = 1) the unit rows are x, y and (1, 1, ε)/√(2 + ε²); the Gram
    matrix [[1, 0, α], [0, 1, α], [α, α, 1]] with α = 1/√(2 + ε²) has eigenvalues 1 and 1 ± √2 α,
    so σ_max ≈ √2 and σ_min ≈ ε/2: the relative singular value is ε / (2√2).
    """
    return np.array([A, B, line(ORIGIN, [1.0, 1.0, eps])])


def test_a_screw_1e_11_off_the_span_is_dropped_and_flagged() -> None:
    eps = 1e-11
    s = sc.ScrewSystem(near_singular_rows(eps))
    d = s.rank_decision
    assert s.order == 2 and d.rank == 2
    assert d.largest_dropped == pytest.approx(eps / (2 * math.sqrt(2)), rel=1e-3)
    assert d.smallest_kept == pytest.approx(1.0 / math.sqrt(2), rel=1e-6)  # the middle value 1 / √2
    assert s.near_singular and d.near_singular
    assert "NEAR-SINGULAR" in str(d)
    # A smaller tolerance keeps it (and is flagged as close to that tolerance too).
    fine = sc.ScrewSystem(near_singular_rows(eps), tol=1e-13)
    assert fine.order == 3 and fine.near_singular
    assert fine.rank_decision.smallest_kept == pytest.approx(eps / (2 * math.sqrt(2)), rel=1e-3)
    assert fine.rank_decision.tol == 1e-13


@pytest.mark.parametrize("eps", [1e-7, 1e-5, 1e-3])
@pytest.mark.parametrize("factor", [0.01, 100.0])
def test_tolerance_is_respected(eps: float, factor: float) -> None:
    margin = eps / (2 * math.sqrt(2))
    tol = margin * factor
    s = sc.ScrewSystem(near_singular_rows(eps), tol=tol)
    assert s.order == (3 if factor < 1 else 2)
    assert s.near_singular  # within a factor 1000 of tol either way
    assert s.reciprocal().order == 6 - s.order
    assert s.reciprocal("cofactor").order == 6 - s.order


def test_default_tolerance_changes_the_order_of_a_1e_7_perturbation() -> None:
    rows = near_singular_rows(1e-7)
    assert sc.ScrewSystem(rows).order == 3  # 3.5e-8 > 1e-9: kept
    assert sc.ScrewSystem(rows).near_singular  # but within a factor 1000
    assert sc.ScrewSystem(rows, tol=1e-6).order == 2  # a larger tolerance drops it
    assert not sc.ScrewSystem(near_singular_rows(0.5)).near_singular


@pytest.mark.parametrize("unit", [1e-3, 1.0, 1e3])
def test_near_singular_decision_is_unit_and_frame_free(unit: float) -> None:
    # The same near-singular pencil, with lines of length scale `unit`, moved 100 units away.
    eps = 1e-11
    rows = np.vstack([near_singular_rows(eps), line(ORIGIN, X)])  # plus a repeat, to be dropped as well
    rot = rodrigues(np.array([1.0, 2.0, 2.0]) / 3.0, 0.7)
    moved = move(np.hstack([rows[:, :3], unit * rows[:, 3:]]), rot, unit * np.array([60.0, -80.0, 0.0]))
    s = sc.ScrewSystem(moved)
    assert s.order == 2 and s.near_singular
    assert 1e-13 < s.rank_decision.largest_dropped < 1e-9
    assert s.rank_decision.smallest_kept > 1e-3
    assert sc.ScrewSystem(moved, tol=1e-14).order == 3


# ---- rounding noise and badly scaled bases (regressions found by the property tests) -------------
def body_frame_round_trip(u: list[float]) -> tuple[sc.Twist, sc.Twist]:
    """A joint axis through the world origin, and the same axis expressed in a body frame (R, p) and
    mapped back to the world: equal up to rounding (moment parts ~1e-17 instead of 0)."""
    rot = rodrigues(np.array([1.0, 2.0, 2.0]) / 3.0, 0.7)
    p = np.array([0.3, -0.2, 0.5])
    a = sc.Screw.revolute(ORIGIN, u)
    return a, a.in_frame(rot, p).displaced(rot, p)


@pytest.mark.parametrize("u", [[1.0, 2.0, 3.0], [0.0, 0.0, 1.0], [-0.485, 0.871, 0.0728]])
def test_rounding_noise_on_an_axis_through_the_origin_is_not_geometry(u: list[float]) -> None:
    a, b = body_frame_round_trip(u)
    np.testing.assert_allclose(b.coords, a.coords, atol=1e-15)  # the same joint, to rounding
    assert sc.ScrewSystem.from_screws([a, b]).order == 1
    rec = sc.ScrewSystem.from_screws([b]).reciprocal()
    assert rec.order == 5
    assert np.linalg.matrix_rank(rec.coords) == 5  # the returned basis really spans five screws


def test_two_copies_of_the_x_axis_with_rounding_noise_span_one_line() -> None:
    rows = np.array([[1.0, 0, 0, 0, 1e-16, 0], [1.0, 0, 0, 0, 0, 1e-16]])
    assert sc.ScrewSystem(rows).order == 1


def test_reciprocal_of_a_single_line_with_noise_in_its_moment() -> None:
    # A revolute through the origin as it comes out of a frame change (moment parts at 1e-17).
    row = np.array([-4.85096298e-01, 8.71426233e-01, 7.27866915e-02, 0.0, -5.55111512e-17, 5.55111512e-17])
    rec = sc.ScrewSystem(row[None]).reciprocal()
    assert rec.order == 5 and np.linalg.matrix_rank(rec.coords) == 5
    assert np.all(sc.is_reciprocal(row, rec.coords))


@pytest.mark.parametrize("tilt", [1e-3, 1e-5, 1e-7, 1e-9, 1e-12])
def test_reciprocal_of_reciprocal_of_a_slightly_tilted_revolute(tilt: float) -> None:
    # An SVD basis of the reciprocal may mix a couple with a force by a coefficient ~tilt (a wrench of
    # pitch ~1/tilt, which would dominate the next length scale); storm_core.screws._rank.canonical_null turns
    # the basis so that the couples stay couples, and reciprocal-of-reciprocal gives the revolute back.
    s = sc.ScrewSystem.from_screws([sc.Screw.revolute([0, 1, 0], [1, 0, tilt])])
    rec = s.reciprocal()
    assert rec.order == 5 and not rec.near_singular
    assert rec.reciprocal().same_as(s)


@pytest.mark.parametrize("method", ["svd", "cofactor"])
def test_noise_clearing_follows_the_tolerance(method: str) -> None:
    # a force along z with a 1e-8 direction part along y: at tol 1e-9 that part is real and the reciprocal
    # screws show it; at tol 1e-6 it is noise, cleared (storm_core._tolerances.hat_zero: a tenth of tol),
    # and the reciprocal is that of the force along z through the origin: [a; b] ∘ [0, 0, 1; 0] = b_z = 0
    rows = np.array([[[0.0, 1e-8, 1.0, 0.0, 0.0, 0.0]]])
    fine = sc.screws.batch_reciprocal(rows, method=method, tol=1e-9)
    coarse = sc.screws.batch_reciprocal(rows, method=method, tol=1e-6)
    assert int(fine.counts[0]) == int(coarse.counts[0]) == 5
    def small(c: np.ndarray) -> np.ndarray:
        return (np.abs(c) > 0.0) & (np.abs(c) < 1e-6)

    assert small(fine.coords[0, :5]).any()
    assert not small(coarse.coords[0, :5]).any()
    np.testing.assert_array_equal(coarse.coords[0, :5, 5], 0.0)
