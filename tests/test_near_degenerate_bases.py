"""Reciprocal bases of systems that nearly contain a pure couple (or a pure translation).

A null-space basis from an SVD is any orthonormal basis of the null space: where the system holds a
couple up to rounding (a joint axis tilted by 1e-14, say), the basis may mix that couple with a force by
a coefficient at rounding level, a "wrench" of pitch ~1e10 m. Such a row spoils every later length-scale
normalization built from it. Found on the deployable four-bar at the top of its deployment (closed from
a simulated state): the leg-2 constraint basis came out as two copies of one couple, and the analysis
answered DOF 0 where the mechanism is mobile. The bases must keep couples as couples.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import strategies
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from storm_core import ScrewSystem, analyze, analyze_batch
from storm_core.library import load_mechanism
from storm_core.screws import batch_reciprocal

pytestmark = pytest.mark.numerics

# Crank 1 at π/3 − 5.5e-4 rad (the cranks just short of vertical), closed from a simulated state: the
# joint axes are tilted from their exact directions by rounding-level amounts (1e-14 … 1e-16).
Q_TOP = [1.046650542609388, -1.0466505426093728, 1.0466505426093906, -1.0466505426093755,
         2.566014578532192e-16, -1.564140142209283e-14, 0.17309567904489825, 1.0466505426093595,
         -1.046650542609306, 1.0466505426093518, -1.0466505426093002, 4.300154459704668e-16,
         -5.326002206241642e-14, -0.17309567904490145, 1.046650542609382, -1.0466505426093824,
         1.0466505426093837, -1.046650542609384, -0.04142134384327884]

# Its leg-2 twist system: the vertical R, the bushing's rotation and slide along −x, the crank unit's
# translation (nearly along −y); the first axis is tilted by 5.3e-14 rad.
LEG2 = np.array([
    [0.0, 5.345723863570129e-14, 1.0, 0.4230956790448719, 0.0, 0.0],
    [-1.0, -4.300154459704668e-16, 2.2987438312280758e-29, 1.9350693781986586e-16, -0.4499999700781587,
     0.4230956790448959],
    [0.0, 0.0, 0.0, -1.0, -4.300154459704668e-16, 2.2987438312280758e-29],
    [0.0, 0.0, 0.0, 0.0, -0.9999998503908065, -0.0005470085599633608]])


def _couple_and_force(basis: np.ndarray) -> None:
    """Hand-derived (the deployable four-bar's docstring): wrenches [f; m] reciprocal to LEG2 have
    f_x = 0 (slide along x), f_y = −5.47e-4 f_z (crank translation), m_z = 0 (vertical R through a point
    on the x axis… with f_x = 0), m_x fixed by f (bushing rotation): a couple about y and a force along
    (0, −5.47e-4, 1). A basis must hold one exact couple and one force of bounded pitch."""
    assert basis.shape == (2, 6)
    force = np.linalg.norm(basis[:, :3], axis=1)
    couples = basis[force == 0.0]
    assert couples.shape[0] == 1, basis
    m = couples[0, 3:]
    np.testing.assert_allclose(np.abs(m) / np.linalg.norm(m), [0, 1, 0], atol=1e-12)
    f = basis[force > 0.0][0]
    pitch = float(f[:3] @ f[3:] / (f[:3] @ f[:3]))
    assert abs(pitch) < 1.0  # the force's pitch is 0 up to rounding, nothing like 1e10 m
    np.testing.assert_allclose(np.abs(f[:3]) / np.linalg.norm(f[:3]), [0, 5.47e-4, 1], atol=1e-6)


@pytest.mark.parametrize("method", ["svd", "cofactor"])
def test_leg_constraint_basis_keeps_the_couple(method: str) -> None:
    zero_padded = np.zeros((1, 9, 6))
    zero_padded[0, :4] = LEG2
    for rows in (LEG2[None], zero_padded):
        res = batch_reciprocal(rows, method=method)  # type: ignore[arg-type]
        assert res.orders[0] == 4
        _couple_and_force(res.coords[0, :2])
    _couple_and_force(ScrewSystem(LEG2, role="twist").reciprocal(method=method).basis)  # type: ignore[arg-type]


def test_exact_reciprocal_of_float_data_is_well_conditioned() -> None:
    """sympy's row-echelon basis of the rationalized floats holds rows that differ by a rounding-level
    multiple of the couple; orthogonalized exactly and turned canonical, it is the couple and the force."""
    rec = ScrewSystem(LEG2, role="twist").reciprocal(method="exact")
    assert not rec.near_singular, rec.rank_decision
    _couple_and_force(rec.basis)


@pytest.mark.parametrize("method", ["svd", "cofactor"])
def test_deployable_at_the_top_of_its_deployment_is_mobile(method: str) -> None:
    """Equal elevations (loops closed to 1e-14): DOF 1, the translation (sin φ, sin φ, −cos φ) with
    φ = 150° − q_1 just short of 90°, for every method."""
    mech = load_mechanism("deployable-four-bar")
    q = np.array(Q_TOP)
    assert float(mech.closure_error(q)) < 1e-13
    a = analyze(mech, q, method=method)  # type: ignore[arg-type]
    assert a.dof == 1 and a.motion_type == "1T"
    d = a.platform_decision
    # near the top the two crank forces are 7.7e-4 rad from parallel: a greedy (cofactor) decision keeps
    # the second one by that margin and drops leg 3's force by rounding; far from the tolerance both ways
    assert d.smallest_kept > 1e-5 and d.largest_dropped < 1e-9
    phi = 5 * math.pi / 6 - Q_TOP[0]
    t = a.platform_twists.basis[0, 3:]
    expect = np.array([math.sin(phi), math.sin(phi), -math.cos(phi)])
    cosine = abs(float(t @ expect)) / (np.linalg.norm(t) * np.linalg.norm(expect))
    assert cosine == pytest.approx(1.0, abs=1e-9)


@st.composite
def parallel_axes_with_slides(draw: st.DrawFn) -> tuple[np.ndarray, int]:
    """1-3 revolutes about parallel axes along a random direction ``d`` (through random points, scaled to
    1e-3 … 1e3 m) and 0-1 slides ⊥ ``d``: every wrench [0; m] with m ⊥ d is reciprocal (a couple does no
    work on translations, and m·d = 0 on the rotations), so the reciprocal holds exactly 2 couples."""
    d = draw(strategies.directions())
    scale = draw(strategies.length_scales())
    n_rev = draw(st.integers(1, 3))
    rows = [strategies.line(scale * draw(strategies.points()), d) for _ in range(n_rev)]
    if draw(st.booleans()):
        u = np.cross(d, draw(strategies.directions()))
        assume(np.linalg.norm(u) > 0.1)
        rows.append(strategies.couple(u / np.linalg.norm(u)))  # a twist [0; u]: a slide along u
    return np.array(rows), 2


@settings(max_examples=60, deadline=None)
@given(parallel_axes_with_slides())
def test_svd_bases_keep_exact_couples(case: tuple[np.ndarray, int]) -> None:
    rows, couples = case
    for method in ("svd", "cofactor"):
        basis = ScrewSystem(rows, role="twist").reciprocal(method=method).basis  # type: ignore[arg-type]
        force = np.linalg.norm(basis[:, :3], axis=1)
        assert int(np.sum(force == 0.0)) >= couples, (method, basis)


def test_3upu_stays_3t_at_random_closed_configurations() -> None:
    """Tsai's 3-UPU (away from equal radii) is a pure translator, 3T, everywhere (Tsai 1996; its registry
    entry). Its legs' constraint couples are computed from axes parallel only to the accuracy of the loop
    closure, so they carry rounding-level direction parts (~1e-11, pitch ~1e11 m) unless cleared; one
    such configuration (seed 11, the fourth) came out 1T2R. Every path must say 3T, at 400 random ones in
    the translational mode."""
    m = load_mechanism("3-upu")
    rng = np.random.default_rng(11)
    q0 = np.zeros((400, m.nq))
    q0[:, m.actuated_indices] = 0.05 * rng.standard_normal((400, m.actuated_indices.size))
    closed = m.close(q0)
    qs = closed.q[closed.converged]
    # the translational assembly mode: the platform parallel to the base (a few closures wander off into
    # the 3-UPU's other operation modes, where the platform turns: Zlatanov, Bonev & Gosselin 2002)
    rot = m.end_displacement(qs)[:, :3, :3]
    qs = qs[np.linalg.norm(rot - np.eye(3), axis=(1, 2)) < 1e-9]
    assert qs.shape[0] > 300
    for method in ("svd", "cofactor"):
        batch = analyze_batch(m, qs, method=method)  # type: ignore[arg-type]
        assert set(batch.motion_types) == {"3T"}, method
    for q in qs[:12]:
        for method in ("svd", "cofactor"):
            assert analyze(m, q, method=method).motion_type == "3T"  # type: ignore[arg-type]
