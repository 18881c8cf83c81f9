"""Exact closed-form solutions of the small linear programs of cable statics, batched.

A linear program over a bounded, pointed polyhedron has an optimal vertex. For the chains this package
is about (a few joints, a few more cables) the candidates are few (tens), so all of them are computed at
once with a handful of numpy operations and the best feasible one kept: microseconds instead of the
milliseconds of a call to HiGHS. The linear programs themselves (:mod:`storm_core.cables._lp`) stay the
reference these are tested against, and take every system these do not solve (too many candidates,
rank-deficient, none feasible).

* :func:`positive_null_direction`: the null vector of the structure matrix with the largest
  min/max entry ratio (force closure, Mustafa & Agrawal 2012), for a null space of dimension ``d ≤ 2``.
  With an orthonormal basis ``N (m, d)`` and ``t = N u``, the ratio ``min_r (n_r · u) / max_r (n_r · u)``
  is, between two changes of the smallest or largest entry, the ratio of two linear functions of
  ``tan θ`` (``u = (cos θ, sin θ)``), hence monotone: its maximum lies where two entries are equal,
  ``u ⊥ n_i − n_k`` for a pair of rows (``d = 2``), or at ``u = ±1`` (``d = 1``).
* :func:`least_tension_vertex`: tensions ``lo ≤ t ≤ hi`` with ``U t = r`` and the least ``Σ t``: a vertex
  has ``n`` basic tensions (independent columns of ``U``; all bases in one batched solve) and the other
  ``m − n`` at a bound; ``C(m, n) 2^(m − n)`` candidates.
"""

from __future__ import annotations

from functools import lru_cache
from itertools import combinations, product

import numpy as np

from storm_core._tolerances import SINGULAR_DET, VERTEX_TOL
from storm_core._validate import BoolArray, FloatArray, IntArray

#: Largest number of candidate vertices per system; beyond it the linear program is solved instead.
MAX_VERTICES = 512


def _solve_square(mats: FloatArray, rhs: FloatArray) -> tuple[FloatArray, BoolArray]:
    """``x (..., k, r)`` with ``mats x = rhs`` for stacked ``mats (..., k, k)``, ``rhs (..., k, r)``, and
    which systems are regular (``SINGULAR_DET`` of :mod:`storm_core._tolerances`; the others get
    ``x = 0``)."""
    det = np.linalg.det(mats)
    regular = np.abs(det) > SINGULAR_DET
    x = np.linalg.solve(np.where(regular[..., None, None], mats, np.eye(mats.shape[-1])), rhs)
    out: FloatArray = np.where(regular[..., None, None], x, 0.0)
    return out, regular


@lru_cache(maxsize=32)
def _pair_differences(m: int) -> FloatArray:
    """``(2 P, m)``: the rows ``e_i − e_k`` for every pair ``i < k`` of ``m`` entries, then their
    negatives."""
    first, second = np.triu_indices(m, 1)
    diff = np.zeros((first.size, m))
    diff[np.arange(first.size), first] = 1.0
    diff[np.arange(first.size), second] = -1.0
    out: FloatArray = np.concatenate([diff, -diff])
    out.setflags(write=False)
    return out


_QUARTER = np.array([[0.0, 1.0], [-1.0, 0.0]])  # (x, y) @ _QUARTER = (−y, x): a quarter turn


def positive_null_direction(null: FloatArray) -> FloatArray:
    """Coefficients ``c (N, d)`` of the null vector ``N c`` with the largest min/max entry ratio, scaled to
    largest entry 1, for orthonormal null-space bases ``null (N, m, d)`` with ``d`` 1 or 2 (see the module
    docstring). Where no null vector has all entries ``≥ 0`` (up to ``VERTEX_TOL``), ``c = 0``, as the
    linear program of :func:`storm_core.cables._lp.positive_null_lp` gives (its optimum ``s = 0`` at
    ``c = 0``).

    ``d = 2``: the candidate for the pair ``(i, k)`` is ``u = ⟂(n_i − n_k)`` (either sign), whose null
    vector is ``N u``; all of them at once are the rows of ``D (N Q Nᵀ)`` with ``D`` the pair differences
    and ``Q`` the quarter turn."""
    n_sys, m, d = null.shape
    if d == 1:
        diff = np.array([[1.0], [-1.0]])
        vals = diff[None] @ np.swapaxes(null, 1, 2)  # (N, 2, m): ±n
    else:
        diff = _pair_differences(m)
        vals = diff @ (null @ (_QUARTER @ np.swapaxes(null, 1, 2)))  # (N, 2P, m): the candidate vectors
    top = vals.max(axis=-1)
    ratio = np.where(top > VERTEX_TOL, vals.min(axis=-1), -np.inf) / np.where(top > VERTEX_TOL, top, 1.0)
    pick = np.argmax(ratio, axis=1)
    rows = np.arange(n_sys)
    best = ratio[rows, pick]
    if d == 1:
        coef = diff[pick]
    else:
        coef = (np.einsum("nk,nkd->nd", diff[pick], null)) @ _QUARTER
    scale = np.where(best >= -VERTEX_TOL, 1.0 / np.where(np.isfinite(best), top[rows, pick], 1.0), 0.0)
    out: FloatArray = coef * scale[:, None]
    return out


@lru_cache(maxsize=32)
def _tension_bases(m: int, n: int) -> tuple[IntArray, IntArray, FloatArray]:
    """For :func:`least_tension_vertex`: basic index sets ``(C, n)``, their nonbasic complements
    ``(C, m − n)`` and the bound choices ``(2^(m−n), m − n)`` (1 at the upper bound, 0 at the lower)."""
    basic = np.array(list(combinations(range(m), n)), dtype=np.int64).reshape(-1, n)
    rest = np.array([[i for i in range(m) if i not in row] for row in basic], dtype=np.int64)
    rest = rest.reshape(-1, m - n)
    upper = np.array(list(product((0.0, 1.0), repeat=m - n)), dtype=float).reshape(-1, m - n)
    return basic, rest, upper


def tension_vertex_count(m: int, n: int) -> int:
    """Number of candidate vertices of the tension program for ``m`` cables and ``n`` joints."""
    from math import comb

    return comb(m, n) * 2 ** (m - n) if m >= n else 0


@lru_cache(maxsize=64)
def _bounded_bases(m: int, n: int, lo: tuple[float, ...], hi: tuple[float, ...]
                   ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """For :func:`least_tension_vertex` with the bounds ``lo``, ``hi``: the nonbasic tensions per basis and
    bound choice ``(C, V, m − n)`` and their transpose ``(C, m − n, V)``, their sums ``(C, V)``, and the
    bounds of the basic tensions with the tolerance ``(C, n, 1)`` (low, high)."""
    basic, rest, upper = _tension_bases(m, n)
    lo_a, hi_a = np.array(lo), np.array(hi)
    fixed = lo_a[rest][:, None, :] + upper[None, :, :] * (hi_a - lo_a)[rest][:, None, :]
    out = (fixed, np.ascontiguousarray(np.swapaxes(fixed, 1, 2)), fixed.sum(axis=2),
           (lo_a[basic] - VERTEX_TOL)[:, :, None], (hi_a[basic] + VERTEX_TOL)[:, :, None])
    for arr in out:
        arr.setflags(write=False)
    return out


def least_tension_vertex(unit: FloatArray, rhs: FloatArray, lo: FloatArray, hi: FloatArray
                         ) -> tuple[FloatArray, BoolArray]:
    """Tensions ``t (N, m)`` with ``unit t = rhs`` (``unit (N, n, m)``, ``rhs (N, n)``), ``lo ≤ t ≤ hi``
    (``(m,)``, up to ``VERTEX_TOL``, then clipped) and the least ``Σ t``, and per system whether a
    feasible vertex exists (never for a rank-deficient ``unit``)."""
    n_sys, n, m = unit.shape
    basic, rest, upper = _tension_bases(m, n)
    fixed, fixed_t, fixed_sum, lo_b, hi_b = _bounded_bases(m, n, tuple(lo.tolist()), tuple(hi.tolist()))
    cols = np.swapaxes(unit[:, :, basic], 1, 2)  # (N, C, n, n): the basic columns per basis
    others = np.swapaxes(unit[:, :, rest], 1, 2)  # (N, C, n, m − n)
    rhs_v = rhs[:, None, :, None] - others @ fixed_t  # (N, C, n, V)
    t_basic, regular = _solve_square(cols, rhs_v)
    ok = np.all((t_basic >= lo_b) & (t_basic <= hi_b), axis=2) & regular[..., None]
    cost = np.where(ok, t_basic.sum(axis=2) + fixed_sum, np.inf).reshape(n_sys, -1)
    pick = np.argmin(cost, axis=1)
    rows = np.arange(n_sys)
    found: BoolArray = np.isfinite(cost[rows, pick])
    c_i, v_i = np.divmod(pick, upper.shape[0])
    t = np.empty((n_sys, m))
    t[rows[:, None], basic[c_i]] = t_basic[rows, c_i, :, v_i]
    t[rows[:, None], rest[c_i]] = fixed[c_i, v_i]
    out: FloatArray = np.clip(t, lo, hi)
    return out, found


__all__ = ["MAX_VERTICES", "least_tension_vertex", "positive_null_direction", "tension_vertex_count"]
