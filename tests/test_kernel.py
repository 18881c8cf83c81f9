"""The compiled kernel's own SVD (one-sided Jacobi, storm_core/analysis/_kernel.c) against numpy's LAPACK SVD.

The kernel decides every rank of the single-configuration analysis from these singular values and takes
every null space from these vectors, so they are checked as an SVD: singular values equal to LAPACK's to
rounding (relative to the largest), ``V`` orthogonal, ``|A v_j| = σ_j``, on random matrices of every shape
the analysis uses (up to 12 rows here, 6 columns) and on degenerate ones: rank-deficient products, repeated
rows, repeated singular values (orthogonal matrices), rows at the scale of rounding, zero matrices.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from storm_core._tolerances import kernel_rules
from storm_core.analysis._single import kernel_available, kernel_rotation_log, kernel_svd

pytestmark = [pytest.mark.skipif(not kernel_available(), reason="storm_core.analysis._kernel not built"),
              pytest.mark.numerics]

_ENTRIES = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False)


def _check(a: np.ndarray) -> None:
    m, n = a.shape
    s, vh = kernel_svd(a)
    ref = np.linalg.svd(a, compute_uv=False)
    scale = max(float(ref.max(initial=0.0)), 1e-300)
    k = min(m, n)
    assert np.all(np.diff(s) <= 0.0), s  # descending
    np.testing.assert_allclose(s[:k], ref, rtol=0, atol=1e-13 * scale)
    assert np.all(s[k:] <= 1e-13 * scale)  # m < n: the rest is zero to rounding
    np.testing.assert_allclose(vh @ vh.T, np.eye(n), rtol=0, atol=1e-13)
    # |A v_j| = σ_j (A scaled to σ_max = 1 first: numpy's norm squares, which underflows for tiny A)
    np.testing.assert_allclose(np.linalg.norm((a / scale) @ vh.T, axis=0), s / scale, rtol=0, atol=1e-13)


@settings(max_examples=300, deadline=None)
@given(st.integers(1, 12).flatmap(lambda m: st.integers(1, 6).flatmap(
    lambda n: hnp.arrays(np.float64, (m, n), elements=_ENTRIES))))
def test_random_matrices(a: np.ndarray) -> None:
    _check(a)


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 12), st.integers(1, 6), st.integers(0, 6), st.integers(0, 2**32 - 1))
def test_rank_deficient_products(m: int, n: int, r: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    r = min(r, m, n)
    a = rng.standard_normal((m, r)) @ rng.standard_normal((r, n))
    _check(a)
    s, vh = kernel_svd(a)
    # the null space: n - r vectors (rows of vh past the rank) that a maps to zero
    np.testing.assert_allclose(a @ vh[r:].T, 0.0, atol=1e-12 * max(1.0, float(s[0])))


def test_degenerate_matrices() -> None:
    rng = np.random.default_rng(7)
    q, _ = np.linalg.qr(rng.standard_normal((6, 6)))
    row = rng.standard_normal(6)
    cases = [
        np.zeros((3, 6)),
        np.eye(6),
        q,  # six equal singular values
        np.tile(row, (5, 1)),  # five copies of one row: rank 1
        np.vstack([q[:4], 1e-17 * rng.standard_normal((2, 6))]),  # rows at the scale of rounding
        np.vstack([q[:3], np.zeros((3, 6))]),
        np.array([[1.0, 0, 0, 0, 0, 0], [1.0, 1e-9, 0, 0, 0, 0]]),  # nearly parallel rows
        1e-8 * rng.standard_normal((5, 6)),
        np.zeros((1, 1)),
    ]
    for a in cases:
        _check(a)


def test_nearly_parallel_rows_keep_the_small_singular_value() -> None:
    # [1, 0; 1, d]: σ₁σ₂ = |det| = d, σ₁ ≈ √2, so σ₂ ≈ d/√2: kept to relative accuracy, not to rounding of σ₁
    d = 1e-9
    s, _ = kernel_svd(np.array([[1.0, 0.0], [1.0, d]]))
    assert abs(s[0] * s[1] - d) <= 1e-15 * d * 10
    assert abs(s[1] - d / np.sqrt(2.0)) <= 1e-6 * d


def test_non_finite_entries_raise() -> None:
    for bad in (np.nan, np.inf):
        a = np.eye(3)
        a[1, 2] = bad
        with pytest.raises(np.linalg.LinAlgError, match="SVD did not converge"):
            kernel_svd(a)


def test_tables_out_of_range_are_refused_not_read() -> None:
    # the kernel checks the plan's indices before it reads through them (no read outside the buffers)
    from storm_core.analysis._single import _kernel, plan_of
    from storm_core.library import load_mechanism

    m = load_mechanism("3-rps")
    plan = plan_of(m)
    assert plan is not None
    sizes, ints, reals = plan.kernel_tables
    k1, n_legs = m.program.n_steps + 1, plan.leg_index.shape[0]
    out = (np.empty((k1, 6)), np.empty((k1, 4, 4)), np.empty((6 * n_legs, 6)), np.empty((6, 6)),
           np.empty((1, 6, 6)), np.empty(4 + 2 * n_legs, np.int64), np.empty(3 + 2 * n_legs),
           np.empty((6 + 6 * n_legs, 6)))
    q = np.zeros(m.nq)
    rules = np.array(kernel_rules(1e-9))
    assert _kernel().run(sizes, ints, reals, q, 1e-9, rules, *out) == 0
    broken = ints.copy()
    # the last leg row (after it: the branch offsets, the sub-loop offsets, the leg offsets)
    broken[-(n_legs + 1) - 2 - 1] = 10_000
    with pytest.raises(ValueError, match="out of range"):
        _kernel().run(sizes, broken, reals, q, 1e-9, rules, *out)
    with pytest.raises(ValueError, match="ints: expected at least .* int64 items"):
        _kernel().run(sizes, ints[:5], reals, q, 1e-9, rules, *out)
    with pytest.raises(ValueError, match="reals: expected at least .* float64 items"):
        _kernel().run(sizes, ints, reals.astype(np.float32), q, 1e-9, rules, *out)
    with pytest.raises(ValueError, match="ints: expected at least .* int64 items"):
        _kernel().run(sizes, ints.astype(float), reals, q, 1e-9, rules, *out)


@pytest.mark.parametrize(
    ("rot", "expected"),
    [
        (np.diag([1.0, -1.0, -1.0]), [math.pi, 0.0, 0.0]),  # a half turn about x
        (np.diag([-1.0, 1.0, -1.0]), [0.0, math.pi, 0.0]),  # about y
        (np.diag([-1.0, -1.0, 1.0]), [0.0, 0.0, math.pi]),  # about z
        # a half turn about (1, 1, 0)/√2: R = 2 n nᵀ − I
        (np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]),
         [math.pi / math.sqrt(2), math.pi / math.sqrt(2), 0.0]),
        (np.eye(3), [0.0, 0.0, 0.0]),
        # a quarter turn about z: cos 0, sin 1
        (np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]), [0.0, 0.0, math.pi / 2]),
        # 3π/4 about -x: cos = -1/√2, sin = 1/√2
        (np.array([[1.0, 0.0, 0.0], [0.0, -math.sqrt(0.5), math.sqrt(0.5)],
                   [0.0, -math.sqrt(0.5), -math.sqrt(0.5)]]),
         [-3 * math.pi / 4, 0.0, 0.0]),
    ],
)
def test_rotation_log_of_hand_rotations(rot: np.ndarray, expected: list[float]) -> None:
    # the rotation vector (axis times angle) the closure residual reads; a half turn is π about its axis,
    # not zero (its antisymmetric part vanishes: the axis comes from the symmetric part)
    np.testing.assert_allclose(kernel_rotation_log(rot), expected, atol=1e-12)


@pytest.mark.parametrize("angle", [0.5, math.pi - 1e-9, math.pi])
def test_kernel_closure_residual_of_a_turned_loop(angle: float) -> None:
    # two revolute legs about the same z axis through the origin: turning one by θ and not the other
    # leaves the loop open by the rotation θ about z (moved centre 0 on the axis): the closure residual is
    # θ, a half turn included (it read 0 there)
    from storm_core import Joint, Mechanism
    from storm_core.analysis._single import plan_of, single_compiled

    z = (0.0, 0.0, 1.0)
    m = Mechanism.parallel(legs=[[Joint.revolute((0.0, 0.0, 0.0), z)], [Joint.revolute((0.0, 0.0, 0.0), z)]])
    plan = plan_of(m)
    assert plan is not None
    out = single_compiled(m, plan, np.array([angle, 0.0]), 1e-9)
    assert out is not None
    assert abs(float(out[0].closure[0]) - angle) <= 1e-12


def test_null_stack_of_unit_row_systems() -> None:
    """``kernel_null_stack``: rows scaled to unit length (zero rows stay zero), the order, the null space.

    System 0: 3 e1, e2, −e3 and three zero rows: unit rows e1, e2, −e3, singular values 1, 1, 1, 0, 0, 0,
    order 3, null space span(e4, e5, e6). System 1: e1 + e2 (length √2) twice and 5 e6: unit rows
    (e1 + e2)/√2 twice and e6, singular values √2, 1, 0, ...: order 2, null space ⟂ {e1 + e2, e6}."""
    from storm_core.analysis import kernel_null_stack

    rows = np.zeros((2, 6, 6))
    rows[0, 0, 0], rows[0, 1, 1], rows[0, 2, 2] = 3.0, 1.0, -1.0
    rows[1, 0, :2] = rows[1, 1, :2] = 1.0
    rows[1, 2, 5] = 5.0
    vh, order, s = np.empty((2, 6, 6)), np.empty(2, np.int64), np.empty((2, 6))
    kernel_null_stack(rows, 1e-3, vh, order, s)
    assert order.tolist() == [3, 2]
    np.testing.assert_allclose(s[0], [1, 1, 1, 0, 0, 0], atol=1e-14)
    np.testing.assert_allclose(s[1, :3], [math.sqrt(2.0), 1.0, 0.0], atol=1e-14)
    np.testing.assert_allclose(vh[0, :3], 0.0, atol=0)  # the kept rows zeroed
    np.testing.assert_allclose(vh[1, :2], 0.0, atol=0)
    null0, null1 = vh[0, 3:], vh[1, 2:]
    np.testing.assert_allclose(null0[:, :3], 0.0, atol=1e-14)  # span(e4, e5, e6)
    np.testing.assert_allclose(null0 @ null0.T, np.eye(3), atol=1e-14)
    np.testing.assert_allclose(null1 @ rows[1, [0, 2]].T, 0.0, atol=1e-13)  # ⟂ e1 + e2 and e6
    np.testing.assert_allclose(null1 @ null1.T, np.eye(4), atol=1e-14)


def test_line_screws_of_a_hinge_a_slide_and_a_helical_joint() -> None:
    """``kernel_line_screws``: a hinge along z through (1, 0, 0): ``[e3; (1, 0, 0) × e3] = [e3; −e2]``; a
    slide along x: ``[0; e1]``; a helical joint of pitch 0.5 along z through the origin: ``[e3; 0.5 e3]``;
    moments about the centre (0, 0, 0) and, for the hinge, about (1, 0, 0) (then zero); an index past the
    axes is a ValueError."""
    from storm_core.analysis import kernel_line_screws

    axis = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    anchor = np.array([[1.0, 0.0, 0.0], [5.0, 5.0, 5.0], [0.0, 0.0, 0.0]])
    table = (np.array([2, 0, 1]), np.array([0, 1, 2]), np.array([0, 1, 2]), np.array([1.0, 0.0, 1.0]),
             np.array([0.0, 1.0, 0.5]))
    out = np.full((3, 6), np.nan)
    kernel_line_screws(axis, anchor, table, np.zeros(3), out)
    np.testing.assert_allclose(out, [[0, 0, 0, 1, 0, 0], [0, 0, 1, 0, 0, 0.5], [0, 0, 1, 0, -1, 0]], atol=0)
    kernel_line_screws(axis, anchor, table, np.array([1.0, 0.0, 0.0]), out)
    np.testing.assert_allclose(out[2], [0, 0, 1, 0, 0, 0], atol=0)
    with pytest.raises(ValueError, match="out of range"):
        bad = (np.array([0]), np.array([3]), np.array([0]), np.ones(1), np.zeros(1))
        kernel_line_screws(axis, anchor, bad, np.zeros(3), out)
