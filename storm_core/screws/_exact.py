"""Exact reciprocal screw systems with sympy (rational or symbolic Plücker coordinates).

The reciprocal system of the rows of ``A`` is the null space of ``A Δ`` (eqs. 6-8). sympy
computes it by fraction-free elimination; with symbols in ``A`` the answer holds for
*generic* values of the symbols, and :class:`ExactReciprocal` lists the factors whose
vanishing the elimination divided by (the configurations where the answer may change).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING, Any

import numpy as np

from storm_core._validate import FloatArray
from storm_core.screws._convention import SWAP

# sympy is imported inside each function that uses it: it takes about a second to import, and
# `import storm_core` (and `storm analyze`, the float path) should not pay for it.
if TYPE_CHECKING:
    import sympy


@dataclass(frozen=True)
class ExactReciprocal:
    """Exact reciprocal basis ``basis (6 - order, 6)`` (a sympy Matrix, polynomial rows)."""

    basis: Any
    order: int
    divided_by: tuple[Any, ...] = field(default=())

    def as_float(self, orthogonal: bool = False) -> FloatArray:
        """The basis as floats; only for numeric (symbol-free) results. ``orthogonal``: Gram-Schmidt,
        exactly, before rounding (a row-echelon basis of float data can be badly conditioned: rows that
        differ by a rounding-level multiple of a couple)."""
        import sympy

        if self.basis.free_symbols:
            raise ValueError("basis: has free symbols; substitute values before converting to float")
        basis = self.basis
        if orthogonal and basis.rows > 1:
            basis = sympy.Matrix.vstack(*sympy.GramSchmidt([basis.row(j) for j in range(basis.rows)]))
        out: FloatArray = np.array(basis.tolist(), dtype=float).reshape(-1, 6)
        return out


def rational(value: float) -> sympy.Rational:
    """The float as a rational: the simple fraction it rounds (denominator ≤ 10⁶) if there is one,
    else its exact binary value. So ``0.1`` becomes ``1/10`` and ``1/3`` survives a float round trip."""
    import sympy

    if not math.isfinite(value):
        raise ValueError(f"coords: cannot make a rational of {value!r}")
    exact = Fraction(value)
    simple = exact.limit_denominator(10**6)
    if abs(float(simple) - value) <= 2.0 * np.finfo(float).eps * abs(value):
        exact = simple
    return sympy.Rational(exact.numerator, exact.denominator)


def _entry(x: Any) -> Any:
    import sympy

    return rational(float(x)) if isinstance(x, (float, np.floating)) else sympy.sympify(x)


def as_sympy_rows(rows: Any) -> Any:
    """``rows`` (a sympy Matrix, nested lists or an array of shape ``(k, 6)``) as a sympy Matrix."""
    import sympy

    if isinstance(rows, sympy.MatrixBase):
        mat = sympy.Matrix(rows)
    else:
        arr = np.asarray(rows, dtype=object)
        if arr.ndim != 2 or arr.shape[1] != 6:
            if arr.size == 0:
                return sympy.zeros(0, 6)
            raise ValueError(f"rows: expected shape (k, 6), got {arr.shape}")
        if arr.shape[0] == 0:
            return sympy.zeros(0, 6)
        mat = sympy.Matrix([[_entry(x) for x in r] for r in arr])
    if mat.cols != 6:
        raise ValueError(f"rows: expected 6 columns, got {mat.cols}")
    return mat


def _rank_drops(mat: Any, order: int) -> set[Any]:
    """Factors whose vanishing makes every ``order × order`` minor vanish (the order drops there)."""
    import sympy

    if order == 0 or not mat.free_symbols:
        return set()
    minors = []
    for rows in itertools.combinations(range(mat.rows), order):
        for cols in itertools.combinations(range(mat.cols), order):
            det = sympy.expand(mat.extract(list(rows), list(cols)).det())
            if det != 0:
                minors.append(det)
    common = sympy.gcd_list(minors) if minors else sympy.Integer(1)
    return {fac for fac, _ in sympy.factor_list(common)[1] if fac.free_symbols}


def exact_reciprocal(rows: Any) -> ExactReciprocal:
    """Exact basis of the screws reciprocal to the rows of ``rows`` (shape ``(k, 6)``).

    Each basis row is a screw ``x`` with ``a ∘ x = 0`` for every row ``a`` (eq. 8), with
    denominators cleared and common factors removed.
    """
    import sympy

    mat = as_sympy_rows(rows)
    if mat.rows == 0:
        return ExactReciprocal(sympy.eye(6), 0)
    swapped = mat[:, list(SWAP)]
    reduced, pivots = swapped.rref(simplify=True)
    order = len(pivots)
    divided: set[Any] = set()
    out = []
    for vec in swapped.nullspace(simplify=True):
        vec = sympy.Matrix([sympy.cancel(sympy.together(e)) for e in vec])
        dens = [sympy.fraction(e)[1] for e in vec]
        lcm = sympy.lcm_list(dens) if dens else sympy.Integer(1)
        for fac in sympy.factor_list(lcm)[1]:
            if fac[0].free_symbols:
                divided.add(fac[0])
        vec = sympy.Matrix([sympy.expand(sympy.cancel(e * lcm)) for e in vec])
        content = sympy.gcd_list(list(vec))
        if content not in (0, 1):
            vec = sympy.Matrix([sympy.cancel(e / content) for e in vec])
        out.append(vec.T)
    basis = sympy.Matrix.vstack(*out) if out else sympy.zeros(0, 6)
    del reduced
    divided.update(_rank_drops(swapped, order))
    return ExactReciprocal(basis, order, tuple(sorted(divided, key=sympy.default_sort_key)))
