"""Reciprocal systems checked against hand derivations (every derivation is written out in the test).

Sources: STORM paper Fig. 9 (planar 2R and 3R chains), Table III (typical screw systems) and
eqs. 9-14 (cofactor augmentation, after Dai & Jones 2002); K. H. Hunt, Kinematic Geometry of
Mechanisms (Oxford 1978), ch. 12 (screw systems and their reciprocals).

A wrench ``[f; m]`` is reciprocal to the twist ``[ω; v]`` when ``f·v + m·ω = 0`` (eq. 3). For a
revolute joint about the line through ``p`` along ``u`` (``ω = u``, ``v = p × u``) this reads
``f·(p × u) + m·u = 0``, and for a prismatic joint (``ω = 0``, ``v = u``) ``f·u = 0``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy
from strategies import ORIGIN, X, Y, Z, couple, line

import storm_core as sc

pytestmark = pytest.mark.numerics

METHODS = ("svd", "cofactor", "exact")


def twists(*screws: sc.Twist) -> sc.ScrewSystem:
    return sc.ScrewSystem.from_screws(list(screws))


def axis_distance(w: sc.Screw, c: np.ndarray) -> float:
    """Distance from the point ``c`` to the axis of ``w``."""
    return float(np.linalg.norm(np.cross(c - w.point, w.direction)))


# ---- spherical joint (Table III: spatial concurrent pencil) -------------------------------------
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("centre", [(0.3, 0.2, 0.1), (0.0, 0.0, 0.0), (-40.0, 25.0, 120.0)])
def test_spherical_joint(method: str, centre: tuple[float, float, float]) -> None:
    # Twists [e_i; c × e_i]. Reciprocity: f·(c × e_i) + m_i = 0, i.e. m_i = −e_i·(f × c) = (c × f)_i:
    # m = c × f, the forces through c (a bundle, 3-system; Hunt §12.6).
    c = np.array(centre)
    sph = twists(*(sc.Screw.revolute(c, e) for e in np.eye(3)))
    assert sph.order == 3
    rec = sph.reciprocal(method)  # type: ignore[arg-type]
    assert rec.order == 3 and rec.role == "wrench"
    for w in (sc.Wrench(row) for row in rec.basis):
        assert w.kind is sc.ScrewKind.ZERO
        assert axis_distance(w, c) == pytest.approx(0.0, abs=1e-9 * (1 + np.linalg.norm(c)))
        atol = 1e-9 * (1 + np.linalg.norm(c))
        np.testing.assert_allclose(w.coords[3:] / w.magnitude, np.cross(c, w.direction), atol=atol)
    for e in np.eye(3):
        assert rec.contains(sc.Screw.force(c, e))
    assert rec.same_as(sc.ScrewSystem.from_screws([sc.Screw.force(c, e) for e in np.eye(3)]))
    assert not rec.contains(sc.Screw.force(c + [0, 0, 1], X))  # misses the centre by 1
    assert not rec.contains(sc.Screw.couple(Z))


# ---- planar 2R chain (Fig. 9a) ------------------------------------------------------------------
TWO_R = twists(sc.Screw.revolute(ORIGIN, Z), sc.Screw.revolute([1.0, 0.0, 0.0], Z))


@pytest.mark.parametrize("method", METHODS)
def test_planar_2r_chain(method: str) -> None:
    # Joints along z at O and (1, 0, 0). ξ1 = [z; 0] gives m_z = 0; ξ2 = [z; (1, 0, 0) × z] = [z; −y]
    # gives −f_y + m_z = 0, so f_y = 0. The reciprocal {f_y = 0, m_z = 0} is a 4-system.
    rec = TWO_R.reciprocal(method)  # type: ignore[arg-type]
    assert rec.order == 4
    members = {
        "force along the link (through both joint centres)": sc.Screw.force([0.5, 0, 0], X),
        "couple about x (in-plane axis)": sc.Screw.couple(X),
        "couple about y (in-plane axis)": sc.Screw.couple(Y),
        "couple about an in-plane axis (1, 2, 0)": sc.Screw.couple([1, 2, 0]),
        # f = z through p: m = p × z = (p_y, −p_x, 0): f_y = 0 and m_z = 0 for every p.
        "force normal to the plane through O": sc.Screw.force(ORIGIN, Z),
        "force normal to the plane through (0.3, 0.7, 0)": sc.Screw.force([0.3, 0.7, 0], Z),
        "force normal to the plane through (5, -2, 9)": sc.Screw.force([5, -2, 9], Z),
        # f = (1, 0, 1) through (0.5, 0, 0): m = (0.5, 0, 0) × (1, 0, 1) = (0, −0.5, 0).
        "oblique force in the plane y = 0 through the link": sc.Screw.force([0.5, 0, 0], [1, 0, 1]),
    }
    for name, w in members.items():
        assert rec.contains(w), name
    # In-plane forces (direction (cos θ, sin θ, 0) through (p_x, p_y, 0)) need f_y = sin θ = 0 and
    # m_z = −p_y = 0: only those along the link line itself.
    outsiders = {
        "force along y through O": sc.Screw.force(ORIGIN, Y),
        "force along y through the second joint": sc.Screw.force([1, 0, 0], Y),
        "force along x off the link (through (0, 1, 0))": sc.Screw.force([0, 1, 0], X),
        "in-plane oblique force through O": sc.Screw.force(ORIGIN, [1, 1, 0]),
        "couple about z (normal to the plane)": sc.Screw.couple(Z),
    }
    for name, w in outsiders.items():
        assert not rec.contains(w), name


# ---- planar 3R chain (Fig. 9b) ------------------------------------------------------------------
@pytest.mark.parametrize("method", METHODS)
def test_planar_3r_chain(method: str) -> None:
    # Joints along z at three non-collinear points p_i of z = 0: ξ_i = [z; (p_iy, −p_ix, 0)], so
    # f_x p_iy − f_y p_ix + m_z = 0 for i = 1, 2, 3, hence f_x = f_y = m_z = 0: the reciprocal is
    # {[0, 0, f_z; m_x, m_y, 0]}, two in-plane couples and the forces normal to the plane (3-system).
    pts = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.8, 0.5, 0.0]]
    three_r = twists(*(sc.Screw.revolute(p, Z) for p in pts))
    assert three_r.order == 3
    rec = three_r.reciprocal(method)  # type: ignore[arg-type]
    assert rec.order == 3
    expected = sc.ScrewSystem(np.array([couple(X), couple(Y), line(ORIGIN, Z)]))
    assert rec.same_as(expected)
    for p in ([0, 0, 0], [7, -3, 0], [0.2, 0.1, 4]):
        assert rec.contains(sc.Screw.force(p, Z))
    assert rec.contains(sc.Screw.couple([3, -1, 0]))
    assert not rec.contains(sc.Screw.couple(Z))
    assert not rec.contains(sc.Screw.force(ORIGIN, X))
    assert not rec.contains(sc.Screw.force([1, 0, 0], Y))


def test_planar_3r_with_collinear_joints_is_a_2_system() -> None:
    # Three parallel coplanar axes (a planar parallel pencil, Table III) span only a 2-system:
    # [z; (0, −p_x, 0)] for p = (0, 0), (1, 0), (2.5, 0); the reciprocal is the 2R one.
    collinear = twists(*(sc.Screw.revolute([x, 0, 0], Z) for x in (0.0, 1.0, 2.5)))
    assert collinear.order == 2
    assert collinear.reciprocal().same_as(TWO_R.reciprocal())


# ---- three prismatic joints (Table III: three infinite pitches) ---------------------------------
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("dirs", [np.eye(3), np.array([[1.0, 0, 0], [1, 1, 0], [1, 1, 1]])])
def test_three_prismatic_joints(method: str, dirs: np.ndarray) -> None:
    # f·u_i = 0 for three independent u_i gives f = 0: every couple [0; m], and only couples.
    p3 = twists(*(sc.Screw.prismatic(u) for u in dirs))
    rec = p3.reciprocal(method)  # type: ignore[arg-type]
    assert rec.order == 3
    for w in (sc.Wrench(row) for row in rec.basis):
        assert w.kind is sc.ScrewKind.INFINITE
    for e in np.eye(3):
        assert rec.contains(sc.Screw.couple(e))
    assert not rec.contains(sc.Screw.force(ORIGIN, X))


# ---- Table III: planar pencil --------------------------------------------------------------------
def test_reciprocal_of_a_planar_pencil_is_every_line_meeting_both() -> None:
    # Lines x and y through O: [f; m] ∘ [x; 0] = m_x = 0 and m_y = 0: the 4-system {m_x = m_y = 0},
    # the lines through O (m = 0), the lines in the plane z = 0 (m = p × f along z), couples along z.
    rec = sc.ScrewSystem(np.array([line(ORIGIN, X), line(ORIGIN, Y)])).reciprocal()
    assert rec.order == 4
    assert rec.contains(line(ORIGIN, [1, 2, 3]))
    assert rec.contains(line([4, -1, 0], [1, 3, 0]))
    assert rec.contains(couple(Z))
    assert not rec.contains(line([0, 0, 1], X))  # parallel to the plane, off it: misses O
    assert not rec.contains(couple(X))


# ---- eqs. 9-14: cofactors of a 4-system, by hand -------------------------------------------------
FOUR = np.array(
    [
        line(ORIGIN, Z),  # revolute along z through O: [0, 0, 1; 0, 0, 0]
        line([0.5, 0, 0], Y),  # revolute along y through (0.5, 0, 0): [0, 1, 0; 0, 0, 0.5]
        line([0, 0.4, 0.2], X, 0.1),  # helical along x, pitch 0.1: [1, 0, 0; 0.1, 0.2, −0.4]
        couple(np.ones(3) / math.sqrt(3)),  # prismatic along (1, 1, 1)
    ]
)


def cofactor_screws(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The two reciprocal screws of eqs. 10-14 by 4×4 determinants.

    Columns of A are (l, m, n, p, q, r); eq. 8 multiplies them by (p_r, q_r, r_r, l_r, m_r, n_r).
    First partition (eq. 10): delete column r, set n_r = 0; the cofactors of the augmenting row
    (eqs. 11-13) are p_r = |m n p q|, q_r = −|l n p q|, r_r = |l m p q|, l_r = −|l m n q|,
    m_r = |l m n p| (eq. 13 prints q in the last row of that determinant; by the pattern it is p).
    Shifted partition (eq. 14): delete column l, set p_r = 0; the same cofactors of (m, n, p, q, r)
    give q_r, r_r, l_r, m_r, n_r.
    """
    det = np.linalg.det
    l_, m_, n_, p_, q_, r_ = (a[:, [j]] for j in range(6))
    first = {
        "p": det(np.hstack([m_, n_, p_, q_])),
        "q": -det(np.hstack([l_, n_, p_, q_])),
        "r": det(np.hstack([l_, m_, p_, q_])),
        "l": -det(np.hstack([l_, m_, n_, q_])),
        "m": det(np.hstack([l_, m_, n_, p_])),
        "n": 0.0,
    }
    second = {
        "q": det(np.hstack([n_, p_, q_, r_])),
        "r": -det(np.hstack([m_, p_, q_, r_])),
        "l": det(np.hstack([m_, n_, q_, r_])),
        "m": -det(np.hstack([m_, n_, p_, r_])),
        "n": det(np.hstack([m_, n_, p_, q_])),
        "p": 0.0,
    }
    order = ["l", "m", "n", "p", "q", "r"]
    return np.array([first[k] for k in order]), np.array([second[k] for k in order])


def test_four_screw_rows_by_hand() -> None:
    np.testing.assert_allclose(
        FOUR[:3], [[0, 0, 1, 0, 0, 0], [0, 1, 0, 0, 0, 0.5], [1, 0, 0, 0.1, 0.2, -0.4]], atol=1e-15
    )


@pytest.mark.parametrize("method", METHODS)
def test_four_screw_example_cofactors(method: str) -> None:
    s1, s2 = cofactor_screws(FOUR)
    # Each is reciprocal to the four screws (Laplace expansion of a matrix with a repeated row) ...
    products = sc.reciprocal_product(FOUR[:, None, :], np.array([s1, s2])[None])
    np.testing.assert_allclose(products, 0.0, atol=1e-15)
    # ... and they are independent, so they span the reciprocal 2-system.
    assert np.linalg.matrix_rank(np.array([s1, s2])) == 2
    system = sc.ScrewSystem.from_screws(FOUR)
    assert system.order == 4
    rec = system.reciprocal(method)  # type: ignore[arg-type]
    assert rec.order == 2
    assert rec.contains(s1) and rec.contains(s2)
    assert rec.same_as(sc.ScrewSystem(np.array([s1, s2])))


def test_cofactor_vectors_by_hand_numbers() -> None:
    # Rows (k = 1/√3): (0, 0, 1, 0, 0, 0), (0, 1, 0, 0, 0, 0.5), (1, 0, 0, 0.1, 0.2, −0.4),
    # (0, 0, 0, k, k, k).
    # l_r = −|l m n q| = −det[[0,0,1,0],[0,1,0,0],[1,0,0,0.2],[0,0,0,k]] = −(k · (−1)) = k;
    # m_r = |l m n p| = det[[0,0,1,0],[0,1,0,0],[1,0,0,0.1],[0,0,0,k]] = −k;
    # p_r = |m n p q| = det[[0,1],[1,0]] · det[[0.1,0.2],[k,k]] = (−1)(0.1k − 0.2k) = 0.1k;
    # q_r = −|l n p q| = 0 and r_r = |l m p q| = 0 (a zero row); n_r = 0 by the partition.
    s1, _ = cofactor_screws(FOUR)
    k = 1 / math.sqrt(3)
    np.testing.assert_allclose(s1, [k, -k, 0, 0.1 * k, 0, 0], atol=1e-15)
    # Reciprocal to row 3 written out: s1[:3]·(0.1, 0.2, −0.4) + s1[3:]·(1, 0, 0) = 0.1k − 0.2k + 0.1k = 0.
    assert sc.reciprocal_product(s1, FOUR[2]) == pytest.approx(0.0, abs=1e-16)


# ---- 0-systems and 6-systems ---------------------------------------------------------------------
@pytest.mark.parametrize("method", METHODS)
def test_reciprocal_of_nothing_is_everything(method: str) -> None:
    rec = sc.ScrewSystem.empty("twist").reciprocal(method)  # type: ignore[arg-type]
    assert rec.order == 6 and rec.role == "wrench"
    assert rec.same_as(sc.ScrewSystem.everything())
    assert sc.ScrewSystem(np.zeros((2, 6))).reciprocal(method).order == 6  # type: ignore[arg-type]


@pytest.mark.parametrize("method", METHODS)
def test_reciprocal_of_everything_is_empty(method: str) -> None:
    assert sc.ScrewSystem.everything().reciprocal(method).order == 0  # type: ignore[arg-type]
    # The six edges of the tetrahedron O, x, y, z are independent (Hunt §12.9): a 6-system.
    v = [ORIGIN, X, Y, Z]
    edges = np.array([line(v[i], v[j] - v[i]) for i in range(4) for j in range(i + 1, 4)])
    tetra = sc.ScrewSystem(edges)
    assert tetra.order == 6
    rec = tetra.reciprocal(method)  # type: ignore[arg-type]
    assert rec.order == 0 and rec.coords.shape == (0, 6)


def test_exact_reciprocal_of_no_rows() -> None:
    out = sc.screws.exact_reciprocal(np.zeros((0, 6)))
    assert out.order == 0
    assert out.basis == sympy.eye(6)


def test_exact_reciprocal_hand_example() -> None:
    # Two revolutes along z at O and (1, 0, 0) (the 2R chain) in integers: the basis is
    # {f_y = 0, m_z = 0} exactly.
    out = sc.screws.exact_reciprocal([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1, 0]])
    assert out.order == 2 and out.basis.shape == (4, 6)
    assert all(out.basis[i, 1] == 0 and out.basis[i, 5] == 0 for i in range(4))
    assert out.basis.rank() == 4
    np.testing.assert_array_equal(out.as_float()[:, [1, 5]], 0.0)


# ---- exact reciprocal with symbols ---------------------------------------------------------------
def test_exact_reciprocal_symbolic_revolutes() -> None:
    # Revolute along z through (a, 0, 0): [z; (a, 0, 0) × z] = [0, 0, 1; 0, −a, 0]; revolute along z
    # through O: [0, 0, 1; 0, 0, 0]. For a ≠ 0 this is the 2R chain: reciprocal order 4.
    a = sympy.Symbol("a")
    rows = sympy.Matrix([[0, 0, 1, 0, -a, 0], [0, 0, 1, 0, 0, 0]])
    out = sc.screws.exact_reciprocal(rows)
    assert out.order == 2 and out.basis.shape == (4, 6)
    delta = sympy.Matrix(sc.screws.DELTA.astype(int))
    products = rows * delta * out.basis.T
    assert all(sympy.simplify(e) == 0 for e in products)
    assert sympy.simplify(out.basis.rank()) == 4
    # At a = 2 the symbolic basis is in the numeric reciprocal.
    numeric = sc.ScrewSystem(np.array(rows.subs(a, 2).tolist(), dtype=float)).reciprocal()
    assert numeric.contains(np.array(out.basis.subs(a, 2).tolist(), dtype=float))


def test_exact_reciprocal_reports_what_it_divided_by() -> None:
    # At a = 0 the two revolutes coincide and the order drops to 1, so the generic answer (order 2)
    # holds only for a ≠ 0: `divided_by` must name a (documented in storm_core/screws/_exact.py).
    a = sympy.Symbol("a")
    rows = sympy.Matrix([[0, 0, 1, 0, -a, 0], [0, 0, 1, 0, 0, 0]])
    assert sc.screws.exact_reciprocal(rows.subs(a, 0)).order == 1
    out = sc.screws.exact_reciprocal(rows)
    names_a = [f for f in out.divided_by if sympy.simplify(f - a) == 0 or sympy.simplify(f + a) == 0]
    assert names_a, out.divided_by
