"""Bad input: a ValueError whose one-line message starts with the argument's name and says what is wrong.

Also BatchReciprocal.uniform() on a batch of mixed orders (a clear message pointing at groups()).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
import sympy

import storm_core as sc

Z = [0.0, 0.0, 1.0]
NAN = math.nan
INF = math.inf
GOOD = np.array([[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]])


def raises_naming(name: str, problem: str, fn: Callable[[], Any]) -> str:
    """``fn()`` raises ValueError with one line ``"<name>: ... <problem> ..."``; returns the message."""
    with pytest.raises(ValueError) as info:
        fn()
    msg = str(info.value)
    assert "\n" not in msg, msg
    assert msg.startswith(f"{name}:"), msg
    assert problem.lower() in msg.lower(), msg
    return msg


# ---- screws ---------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("coords", "problem"),
    [
        (np.zeros(5), "shape"),
        (np.zeros((2, 7)), "shape"),
        (3.0, "shape"),
        ([0, 0, NAN, 0, 0, 0], "NaN"),
        ([0, 0, 1, INF, 0, 0], "infinite"),
        ([[0, 0, 1, 0, 0, 0], [0, -INF, 0, 0, 0, 0]], "infinite"),
        ("abc", "number"),
    ],
)
def test_bad_coords(coords: Any, problem: str) -> None:
    raises_naming("coords", problem, lambda: sc.Screw.from_plucker(coords))
    raises_naming("coords", problem, lambda: sc.Twist(coords))


@pytest.mark.parametrize(
    ("make", "name", "problem"),
    [
        (lambda: sc.Screw.revolute([0, 0, 0], [0, 0, 0]), "direction", "zero"),
        (lambda: sc.Screw.force([1, 2, 3], np.zeros(3)), "direction", "zero"),
        (lambda: sc.Screw.prismatic([0, 0, 0]), "direction", "zero"),
        (lambda: sc.Screw.couple([0.0, 0.0, 0.0]), "direction", "zero"),
        (lambda: sc.Screw.from_axis([0, 0, 0], [0, 0, 0], INF), "direction", "zero"),
        (lambda: sc.Screw.revolute([0, 0, 0], [[0, 0, 1], [0, 0, 0]]), "direction", "zero"),
        (lambda: sc.Screw.revolute([0, 0, 0], [0, 1]), "direction", "shape"),
        (lambda: sc.Screw.revolute([0, 0, 0], [0, NAN, 1]), "direction", "NaN"),
        (lambda: sc.Screw.revolute([NAN, 0, 0], Z), "point", "NaN"),
        (lambda: sc.Screw.revolute([INF, 0, 0], Z), "point", "infinite"),
        (lambda: sc.Screw.force([0, 0], Z), "point", "shape"),
        (lambda: sc.Screw.from_axis([0, 0, 0], Z, NAN), "pitch", "NaN"),
        (lambda: sc.Screw.from_axis([0, 0, 0], Z, "steep"), "pitch", "number"),  # type: ignore[arg-type]
        (lambda: sc.Screw.helical([0, 0, 0], Z, INF), "pitch", "finite"),
        (lambda: sc.Screw.helical([0, 0, 0], Z, NAN), "pitch", "NaN"),
    ],
)
def test_bad_constructor_arguments(make: Callable[[], Any], name: str, problem: str) -> None:
    raises_naming(name, problem, make)


def test_zero_screw_has_no_direction_and_cannot_be_normalized() -> None:
    zero = sc.Screw.from_plucker(np.zeros(6))
    raises_naming("coords", "zero", lambda: zero.direction)
    raises_naming("coords", "zero", lambda: zero.normalized())
    assert zero.is_zero() is True


@pytest.mark.parametrize("tol", [-1e-9, NAN, INF, "loose"])
def test_bad_tolerance_of_is_reciprocal(tol: Any) -> None:
    a = sc.Screw.revolute([0, 0, 0], Z)
    raises_naming("tol", "must be", lambda: sc.is_reciprocal(a, a, tol))
    raises_naming("tol", "must be", lambda: a.is_reciprocal(a, tol))
    raises_naming("tol", "must be", lambda: sc.geometric_reciprocity(a, a, tol))


def test_bad_screw_arrays_in_functions() -> None:
    raises_naming("a", "shape", lambda: sc.reciprocal_product(np.zeros(5), np.zeros(6)))
    raises_naming("b", "NaN", lambda: sc.reciprocal_product(np.zeros(6), [NAN] * 6))
    raises_naming("b", "shape", lambda: sc.is_reciprocal(np.zeros(6), np.zeros((2, 4))))


def test_bad_rigid_motions() -> None:
    s = sc.Screw.revolute([0, 0, 0], Z)
    raises_naming("rotation", "shape", lambda: sc.adjoint(np.eye(2), np.zeros(3)))
    raises_naming("rotation", "rotation", lambda: sc.adjoint(2 * np.eye(3), np.zeros(3)))
    raises_naming("rotation", "rotation", lambda: sc.adjoint(np.diag([1.0, 1.0, -1.0]), np.zeros(3)))
    raises_naming("rotation", "NaN", lambda: sc.adjoint(np.full((3, 3), NAN), np.zeros(3)))
    raises_naming("translation", "shape", lambda: sc.adjoint(np.eye(3), np.zeros(2)))
    raises_naming("translation", "infinite", lambda: s.displaced(np.eye(3), [INF, 0, 0]))
    raises_naming("rotation", "shape", lambda: s.in_frame(np.eye(2), np.zeros(3)))
    raises_naming("rotation", "rotation", lambda: s.in_frame(2 * np.eye(3), np.zeros(3)))
    raises_naming("origin", "shape", lambda: s.in_frame(np.eye(3), np.zeros(4)))


def test_pair_geometry_takes_single_screws() -> None:
    batch = sc.Screw.revolute(np.zeros((2, 3)), Z)
    raises_naming("a, b", "single", lambda: sc.pair_geometry(batch, batch[0]))


# ---- systems --------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("coords", "problem"),
    [
        (np.zeros((3, 5)), "shape"),
        (np.zeros((2, 3, 6)), "shape"),
        (np.zeros(6), "shape"),
        ([[0, 0, 1, 0, NAN, 0]], "NaN"),
        ([[0, 0, 1, 0, 0, -INF]], "infinite"),
    ],
)
def test_bad_system_coords(coords: Any, problem: str) -> None:
    raises_naming("coords", problem, lambda: sc.ScrewSystem(coords))
    raises_naming("screws", problem, lambda: sc.ScrewSystem.from_screws(coords))


@pytest.mark.parametrize("tol", [-1.0, NAN, INF, None])
def test_bad_system_tolerance(tol: Any) -> None:
    raises_naming("tol", "must be", lambda: sc.ScrewSystem(GOOD, tol=tol))
    raises_naming("tol", "must be", lambda: sc.ScrewSystem.from_screws(GOOD, tol=tol))
    raises_naming("tol", "must be", lambda: sc.batch_reciprocal(GOOD[None], tol=tol))


def test_bad_role_and_method() -> None:
    raises_naming("role", "force", lambda: sc.ScrewSystem(GOOD, role="force"))  # type: ignore[arg-type]
    raises_naming("role", "must be one of", lambda: sc.ScrewSystem.empty("joint"))  # type: ignore[arg-type]
    s = sc.ScrewSystem(GOOD)
    raises_naming("method", "qr", lambda: s.reciprocal("qr"))  # type: ignore[arg-type]
    raises_naming("method", "must be one of", lambda: sc.batch_reciprocal(GOOD[None], method="exact"))  # type: ignore[arg-type]
    raises_naming("method", "must be one of", lambda: sc.batch_reciprocal(GOOD[None], method="SVD"))  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("batch", "problem"),
    [
        (np.zeros((4, 6)), "shape"),
        (np.zeros(6), "shape"),
        (np.zeros((2, 3, 4, 6)), "shape"),
        (np.zeros((2, 3, 5)), "shape"),
        (np.full((2, 1, 6), NAN), "NaN"),
        (np.full((2, 1, 6), INF), "infinite"),
    ],
)
def test_bad_batch(batch: np.ndarray, problem: str) -> None:
    raises_naming("screws", problem, lambda: sc.batch_reciprocal(batch))


def test_bad_other_system_in_relations() -> None:
    s = sc.ScrewSystem(GOOD)
    raises_naming("screw", "shape", lambda: s.contains(np.zeros((2, 5))))
    raises_naming("screw", "NaN", lambda: s.span(np.array([[NAN] * 6])))


def test_exact_method_refuses_floats_whose_exact_rank_differs() -> None:
    # 0.1 + 0.2 != 0.3 in binary, but rational() reads simple fractions back: a + b − c is exactly
    # zero for the fractions 1/10, 2/10, 3/10, so this is consistent ...
    rows = np.array([[0.1, 0, 0, 0, 0, 0], [0.2, 0, 0, 0, 0, 0], [0.3, 0, 0, 0, 0, 0]])
    assert sc.ScrewSystem(rows).reciprocal("exact").order == 5
    # ... while a dependency that exists only to rounding is exactly independent: refused, with the
    # numeric decision in the message.
    u = np.array([1.0, 2.0, 3.0]) / math.sqrt(14.0)
    v = np.array([3.0, -1.0, 2.0]) / math.sqrt(14.0)
    w = (u + v) / np.linalg.norm(u + v)
    near = np.array([np.r_[u, 0, 0, 0], np.r_[v, 0, 0, 0], np.r_[w, 0, 0, 0]])
    assert sc.ScrewSystem(near).order == 2
    assert sc.exact_reciprocal(near).order == 3
    raises_naming("method", "exact rank", lambda: sc.ScrewSystem(near).reciprocal("exact"))


def test_exact_reciprocal_bad_rows() -> None:
    raises_naming("rows", "shape", lambda: sc.exact_reciprocal([[1, 2, 3]]))
    raises_naming("rows", "columns", lambda: sc.exact_reciprocal(sympy.Matrix([[1, 2, 3]])))
    a = sympy.Symbol("a")
    symbolic = sc.exact_reciprocal(sympy.Matrix([[0, 0, 1, 0, -a, 0]]))
    assert symbolic.basis.free_symbols == {a}
    raises_naming("basis", "symbols", symbolic.as_float)


# ---- BatchReciprocal: uniform() and groups() -------------------------------------------------------
def mixed_batch() -> sc.BatchReciprocal:
    z_line = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
    x_line = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    zero = [0.0] * 6
    batch = np.array(
        [
            [z_line, x_line, zero],  # order 2 (planar pencil)
            [z_line, zero, zero],  # order 1
            [x_line, z_line, [0.0, 1.0, 0.0, 0.0, 0.0, 0.0]],  # order 3 (bundle)
            [x_line, 2 * np.array(x_line), zero],  # order 1
        ]
    )
    return sc.batch_reciprocal(batch)


def test_uniform_raises_on_mixed_orders() -> None:
    out = mixed_batch()
    np.testing.assert_array_equal(out.orders, [2, 1, 3, 1])
    msg = raises_naming("screws", "different orders", out.uniform)
    assert "groups()" in msg and "system 0 has order 2" in msg and "system 1 has 1" in msg


def test_groups_split_a_mixed_batch() -> None:
    out = mixed_batch()
    groups = {order: (idx.tolist(), rec.shape) for order, idx, rec in out.groups()}
    assert groups == {1: ([1, 3], (2, 5, 6)), 2: ([0], (1, 4, 6)), 3: ([2], (1, 3, 6))}
    for order, idx, rec in out.groups():
        for i, r in zip(idx, rec, strict=True):
            assert out.system(int(i)).same_as(sc.ScrewSystem(r))
            assert r.shape == (6 - order, 6)


def test_uniform_on_one_order() -> None:
    batch = np.array([[[0.0, 0, 1, 0, 0, 0]], [[0.0, 0, 0, 0, 0, 1]]])
    out = sc.batch_reciprocal(batch)
    assert out.uniform().shape == (2, 5, 6)
