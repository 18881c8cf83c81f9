"""Properties of reciprocal screw systems over random and degenerate systems of every order 0..6.

The systems come from ``strategies.systems`` (generic screws, and the line-geometry catalogue of
Hunt ch. 12 / STORM Table III: pencils, bundles, fields, parallel lines, couples, ... with repeated,
scaled, combined and zero rows), in length units from 1e-3 to 1e3 m and up to 1e3 units away from
the origin; each has its order known by construction. The properties (STORM eqs. 6-8, Hunt ch. 12):

* the reciprocal of an n-system is a (6 − n)-system, reciprocal to every screw of the system;
* the reciprocal of the reciprocal is the system itself;
* order and subspace do not depend on the frame (a rigid motion of every screw moves the
  reciprocal the same way, since Adᵀ Δ Ad = Δ) nor on the length unit (moment parts × 1000);
* the SVD, cofactor (Algorithm 1, eqs. 9-14) and exact methods give the same subspace;
* batch_reciprocal equals the one-at-a-time results, for mixed orders too;
* geometric (Table II, eq. 4) and algebraic reciprocity agree.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import SystemCase, exact_systems, move, rigid_motions, scale_moments, systems

import storm_core as sc

pytestmark = pytest.mark.numerics

SETTINGS = settings(max_examples=80, deadline=None)

#: Tolerance for comparing two float computations of one subspace (the order decisions themselves use
#: the default 1e-9): their rounding errors grow with the conditioning and the ratio of the lengths in
#: the system, and a 1e-10 discrepancy between two correct results is not what these tests are about.
COMPARE_TOL = 1e-7


def same(a: sc.ScrewSystem, b: sc.ScrewSystem) -> bool:
    """``a.same_as(b)`` with the comparison tolerance, and equal orders at the default tolerance.

    Screws of near-infinite pitch (``|s0|/|s|`` ~ 1e8 and more, from ill-conditioned systems) sit
    on axes so far away that rounding moves them by metres; for those the subspaces are also
    accepted as equal when their unit-row bases in the raw coordinates span the same space
    (largest principal-angle sine below 1e-6).
    """
    if a.order != b.order:
        return False
    if sc.ScrewSystem(a.coords, tol=COMPARE_TOL).same_as(b):
        return True
    qa = np.linalg.svd(a.basis / np.linalg.norm(a.basis, axis=1, keepdims=True), full_matrices=False)[2]
    qb = np.linalg.svd(b.basis / np.linalg.norm(b.basis, axis=1, keepdims=True), full_matrices=False)[2]
    return bool(np.linalg.norm(qa - (qa @ qb.T) @ qb) < 1e-6)


def system_of(case: SystemCase) -> sc.ScrewSystem:
    return sc.ScrewSystem(case.rows)


@SETTINGS
@given(systems())
def test_order_is_the_constructed_order_and_reciprocal_has_order_6_minus_n(case: SystemCase) -> None:
    s = system_of(case)
    assert s.order == case.order
    # The decision has a margin: kept values well above tol, dropped ones at rounding level. (The
    # near_singular flag itself may be raised by rounding in coordinates ~1e3 units from the origin.)
    assert s.rank_decision.smallest_kept > 1e-6 and s.rank_decision.largest_dropped < 1e-10
    rec = s.reciprocal()
    assert rec.order == 6 - case.order
    assert rec.coords.shape == (6 - case.order, 6)
    assert s.basis.shape == (case.order, 6)
    assert same(s, sc.ScrewSystem(s.basis))


def relative_products(rows: np.ndarray, rec: np.ndarray, length: float) -> np.ndarray:
    """``|a ∘ b| / (|a|_L |b|_L)`` for every pair, in the system's own length unit ``L``
    (``|x|_L = |[s; s0 / L]|``): the reciprocal product relative to the size of the two screws."""
    a = np.hstack([rows[:, :3], rows[:, 3:] / length])
    b = np.hstack([rec[:, :3], rec[:, 3:] / length])
    num = np.abs(sc.reciprocal_product(a[:, None, :], b[None, :, :]))
    den = np.linalg.norm(a, axis=1)[:, None] * np.linalg.norm(b, axis=1)[None, :]
    return np.asarray(num / np.where(den > 0, den, 1.0))


@SETTINGS
@given(systems())
def test_reciprocal_products_vanish(case: SystemCase) -> None:
    rec = system_of(case).reciprocal()
    assert np.all(relative_products(case.rows, rec.coords, case.scale) < 1e-10)


@SETTINGS
@given(systems())
def test_every_pair_across_a_system_and_its_reciprocal_is_reciprocal(case: SystemCase) -> None:
    rec = system_of(case).reciprocal()
    assert np.all(sc.is_reciprocal(case.rows[:, None, :], rec.coords[None, :, :]))


@SETTINGS
@given(systems())
def test_reciprocal_of_the_reciprocal_is_the_original(case: SystemCase) -> None:
    s = system_of(case)
    back = s.reciprocal().reciprocal()
    assert back.order == case.order
    assert same(back, s) and same(s, back)


@SETTINGS
@given(systems(), rigid_motions(size=10.0))
def test_change_of_frame(case: SystemCase, motion: tuple[np.ndarray, np.ndarray]) -> None:
    rot, t = motion
    t = t * case.scale  # the displacement in the system's own length unit
    s = system_of(case)
    moved = sc.ScrewSystem(move(case.rows, rot, t))
    assert moved.order == case.order
    rec_of_moved = moved.reciprocal()
    moved_rec = sc.ScrewSystem(move(s.reciprocal().coords, rot, t))
    assert rec_of_moved.order == moved_rec.order == 6 - case.order
    assert same(rec_of_moved, moved_rec)
    # The API's own displacement agrees with the hand rule.
    via_api = sc.Screw.from_plucker(case.rows).displaced(rot, t).coords if case.rows.size else case.rows
    assert same(sc.ScrewSystem(via_api), moved)


@SETTINGS
@given(systems(), st.sampled_from([1e-3, 1e3]))
def test_change_of_length_unit(case: SystemCase, factor: float) -> None:
    s = system_of(case)
    scaled = sc.ScrewSystem(scale_moments(case.rows, factor))
    assert scaled.order == case.order
    rec_scaled = sc.ScrewSystem(scale_moments(s.reciprocal().coords, factor))
    assert same(scaled.reciprocal(), rec_scaled)


@SETTINGS
@given(systems())
def test_svd_and_cofactor_agree(case: SystemCase) -> None:
    s = system_of(case)
    svd, cof = s.reciprocal("svd"), s.reciprocal("cofactor")
    assert svd.order == cof.order == 6 - case.order
    assert same(svd, cof)
    assert np.all(relative_products(case.rows, cof.coords, case.scale) < 1e-10)


@settings(max_examples=40, deadline=None)
@given(exact_systems())
def test_svd_cofactor_and_exact_agree_on_exactly_representable_systems(case: SystemCase) -> None:
    s = system_of(case)
    assert s.order == case.order
    exact = sc.screws.exact_reciprocal(case.rows)
    assert exact.order == case.order
    assert exact.basis.shape == (6 - case.order, 6)
    # Every exact basis screw is exactly reciprocal to every row (rational arithmetic).
    if case.order < 6:
        rows = sympy.Matrix([[sympy.Rational(float(v)) for v in r] for r in case.rows]).reshape(
            case.rows.shape[0], 6
        )
        assert (rows * sympy.Matrix(sc.screws.DELTA.astype(int)) * exact.basis.T).is_zero_matrix
    results = {m: s.reciprocal(m) for m in ("svd", "cofactor", "exact")}  # type: ignore[arg-type]
    for m, r in results.items():
        assert r.order == 6 - case.order, m
        assert same(r, results["svd"]), m
        assert np.all(relative_products(case.rows, r.coords, case.scale) < 1e-10), m


@settings(max_examples=40, deadline=None)
@given(st.lists(systems(), min_size=1, max_size=8), st.sampled_from(["svd", "cofactor"]))
def test_batch_reciprocal_equals_the_single_results(cases: list[SystemCase], method: str) -> None:
    k = max(1, max(c.rows.shape[0] for c in cases))
    batch = np.zeros((len(cases), k, 6))
    for i, c in enumerate(cases):
        batch[i, : c.rows.shape[0]] = c.rows  # zero rows pad
    out = sc.screws.batch_reciprocal(batch, method=method)  # type: ignore[arg-type]
    orders = np.array([c.order for c in cases])
    np.testing.assert_array_equal(out.orders, orders)
    np.testing.assert_array_equal(out.counts, 6 - orders)
    assert out.coords.shape == (len(cases), 6, 6) and len(out) == len(cases)
    for i, c in enumerate(cases):
        single = system_of(c).reciprocal(method)  # type: ignore[arg-type]
        mine = out.system(i)
        assert mine.order == single.order == 6 - c.order
        assert same(mine, single)
        np.testing.assert_array_equal(out.coords[i, 6 - c.order :], 0.0)  # padding rows are zero
        assert np.all(relative_products(c.rows, out.coords[i, : 6 - c.order], c.scale) < 1e-10)
    # groups() partitions the batch by order; uniform() works exactly when there is one order.
    seen = np.zeros(len(cases), bool)
    for order, idx, rec in out.groups():
        assert np.all(orders[idx] == order) and rec.shape == (len(idx), 6 - order, 6)
        np.testing.assert_array_equal(rec, out.coords[idx, : 6 - order])
        seen[idx] = True
    assert seen.all()
    if len(set(orders.tolist())) == 1:
        assert out.uniform().shape == (len(cases), 6 - orders[0], 6)
    else:
        with pytest.raises(ValueError, match="different orders"):
            out.uniform()


@SETTINGS
@given(systems(zero_rows=False))
def test_geometric_and_algebraic_reciprocity_agree(case: SystemCase) -> None:
    rec = system_of(case).reciprocal()
    rows = [sc.Screw.from_plucker(r) for r in case.rows]
    recs = [sc.Screw.from_plucker(r) for r in rec.coords]
    # Across the system and its reciprocal, the geometric decision (eq. 4 from pitches, common
    # normal and angle) agrees with the algebraic one (eq. 3), pair by pair.
    for a in rows:
        for b in recs:
            geometric = sc.screws.geometric_reciprocity(a, b) is not sc.screws.Reciprocity.NOT_RECIPROCAL
            assert geometric == sc.is_reciprocal(a, b), (a, b)
    # Within the system, the two decisions agree pair by pair (reciprocal or not).
    for i, a in enumerate(rows):
        for b in rows[i + 1 :]:
            geometric = sc.screws.geometric_reciprocity(a, b) is not sc.screws.Reciprocity.NOT_RECIPROCAL
            assert geometric == sc.is_reciprocal(a, b), (a, b)


@settings(max_examples=40, deadline=None)
@given(systems(), systems())
def test_span_and_intersection_dimensions(c1: SystemCase, c2: SystemCase) -> None:
    s1, s2 = system_of(c1), system_of(c2)
    span, common = s1.span(s2), s1.intersection(s2)
    # dim(U + V) + dim(U ∩ V) = dim U + dim V.
    assert span.order + common.order == c1.order + c2.order
    assert span.contains(s1) and span.contains(s2)
    for part in (s1, s2):  # the intersection is computed: compared with the comparison tolerance
        assert sc.ScrewSystem(part.coords, tol=COMPARE_TOL).contains(common)
