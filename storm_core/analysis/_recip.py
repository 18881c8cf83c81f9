"""Stacked reciprocal systems: the reciprocal of ``M`` screw systems ``(M, k, 6)`` in one call, by SVD,
cofactor (Algorithm 1) or exact arithmetic, on the scale-normalized coordinates of
:mod:`storm_core.screws._rank` (the systems of one size gathered into one kernel call)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from storm_core._validate import FloatArray, IntArray
from storm_core.screws._exact import as_sympy_rows, exact_reciprocal
from storm_core.screws._kernels import cofactor_columns
from storm_core.screws._rank import (
    canonical_null,
    canonical_rows,
    normalization,
    normalized_columns,
    restored_columns,
    restored_rows,
)
from storm_core.screws._system import batch_reciprocal


# ---- stacked reciprocal systems ---------------------------------------------------------------
@dataclass(frozen=True)
class _Recip:
    rows: FloatArray  # (M, 6, 6) reciprocal screws (unit), first 6 - order rows valid, rest zero
    order: IntArray  # (M,) order of the input systems
    kept: FloatArray  # (M,)
    dropped: FloatArray  # (M,)


#: Pure couples (wrenches [0; m]): stacked onto a constraint system C, the order of the span
#: grows by the rank of the rotation parts of C's reciprocal twist system T, because
#: T ∩ {pure translations} is the reciprocal of span(C, couples).
_COUPLES: FloatArray = np.concatenate([np.zeros((3, 3)), np.eye(3)], axis=1)


def _recip(rows: FloatArray, method: str, tol: float, loop: bool = False) -> _Recip:
    """Reciprocal systems of ``rows (M, k, 6)`` (zero rows allowed) by ``method``.

    "svd" and "cofactor" go through :func:`storm_core.screws.batch_reciprocal` (one call for all M
    systems); "exact" through :func:`storm_core.screws.exact_reciprocal`, one system at a time (``loop``: the
    systems are sub-loop intersections, see :func:`_exact_recip`).
    """
    m = rows.shape[0]
    if method == "exact":
        return _exact_recip(rows, tol, loop)
    if rows.shape[1] == 0:
        rows = np.zeros((m, 1, 6))
    if method == "svd" and rows.shape[0] * rows.shape[1] <= SMALL_ROWS:
        return _svd_small(rows, tol)
    res = batch_reciprocal(rows, method=method, tol=tol)  # type: ignore[arg-type]
    return _Recip(res.coords, res.orders, res.smallest_kept, res.largest_dropped)


def _exact_recip(rows: FloatArray, tol: float, loop: bool = False) -> _Recip:
    """:func:`_recip` with method "exact": sympy on the rationals the coordinates stand for, one system at a
    time; refused when the exact rank differs from the numeric one (the coordinates do not stand for the
    exact numbers). Except for a sub-loop's intersection (``loop``: the span of its branches' reciprocal
    systems): a loop closes only to rounding (the corners of the Delta's parallelograms, computed in
    floating point, are a parallelogram only to rounding; at other configurations the closure is solved
    numerically), so there the numerically independent rows decide. The exact basis is given as the
    canonical basis of the numeric paths (:func:`storm_core.screws._rank.canonical_rows`: unit screws,
    entries at noise level of ``tol`` cleared), so the methods give the same rows."""
    m = rows.shape[0]
    numeric = _recip(rows, "svd", tol).order if rows.shape[1] else np.zeros(m, np.int64)
    out = np.zeros((m, 6, 6))
    order = np.zeros(m, np.int64)
    for i in range(m):
        r = rows[i]
        big = np.max(np.abs(r), axis=-1, keepdims=True) if r.size else np.zeros((0, 1))
        r = np.where(np.abs(r) <= 64 * np.finfo(float).eps * np.maximum(big, 1.0), 0.0, r)
        r = r[np.any(r != 0.0, axis=1)]
        if r.shape[0] == 0:  # the 0-system: its reciprocal is everything
            out[i] = np.eye(6)
            continue
        system = as_sympy_rows(r)
        ex = exact_reciprocal(system)
        if loop and ex.order > numeric[i]:  # a loop closed to rounding: the numeric decision
            ex = exact_reciprocal(_independent(system, r, int(numeric[i])))
        if ex.order != numeric[i]:
            raise ValueError(
                f"method: the exact rank {ex.order} of a screw system differs from its numeric rank "
                f"{int(numeric[i])}: the coordinates are not exact (use method='svd' or 'cofactor')"
            )
        order[i] = ex.order
        basis = _float_basis(ex.basis)
        if basis.shape[0]:
            centre, length = normalization(r[None])
            out[i, : basis.shape[0]] = canonical_rows(basis, centre, length, tol=tol)
    return _Recip(out, order, np.full(m, np.inf), np.zeros(m))


def _independent(system: Any, rows: FloatArray, rank: int) -> Any:
    """``rank`` rows of the sympy rows ``system`` (``rows`` as floats) that are independent in floating
    point: the first pivots of a column-pivoted QR of the unit rows, transposed."""
    from scipy.linalg import qr

    unit = rows / np.linalg.norm(rows, axis=1, keepdims=True)
    _, _, piv = qr(unit.T, mode="economic", pivoting=True)
    return system.extract(sorted(int(j) for j in piv[:rank]), list(range(6)))


def _float_basis(basis: Any) -> FloatArray:
    """An exact basis (sympy rows) as floats: orthogonalized exactly (Gram-Schmidt, no square roots), each
    row divided by its largest entry exactly (the rationals of rounded data are huge: the floats neither
    overflow nor vanish)."""
    import sympy

    if basis.rows > 1:
        basis = sympy.Matrix.vstack(*sympy.GramSchmidt([basis.row(j) for j in range(basis.rows)]))
    rows = [basis.row(j) / max(abs(e) for e in basis.row(j)) for j in range(basis.rows)]
    out: FloatArray = np.array([list(row) for row in rows], dtype=float).reshape(-1, 6)
    return out


def _recip_gather(
    src: FloatArray, index: list[IntArray], method: str, tol: float, need: list[bool] | None = None
) -> _Recip:
    """Reciprocal systems of ``src[:, index[b]]`` for each ``b``: ``rows (N, B, 6, 6)``, ``order (N, B)``, ...

    ``need[b]`` False: only the order and margins of system ``b`` are used (with "cofactor" its rows
    may be left zero).

    The systems with the same number of rows go through one :func:`_recip` call each, so every call
    holds systems of one structure (no zero padding between them, which would split the cofactor
    kernel's spans into gathered groups); each system's decision is its own, so the results are those
    of one padded call.
    """
    n, nb = src.shape[0], len(index)
    rows = np.zeros((n, nb, 6, 6))
    order = np.zeros((n, nb), np.int64)
    kept, dropped = np.zeros((n, nb)), np.zeros((n, nb))
    sizes = np.array([i.size for i in index], np.int64)
    cols = np.ascontiguousarray(src.transpose(1, 2, 0)) if method == "cofactor" else src
    for k in np.unique(sizes):  # one call per system size (a handful), not a loop over N
        sel = np.flatnonzero(sizes == k)
        idx = np.array([index[b] for b in sel], np.int64).reshape(sel.size, int(k))
        if method == "cofactor" and k:  # systems by columns, ordered (b, N): no transposes in between
            g = sel.size
            sub = cols[idx.T].transpose(0, 2, 1, 3).reshape(int(k), 6, g * n)
            restore = need is None or any(need[b] for b in sel)
            c, o, kp, dr = _cofactor_by_columns(sub, tol, restore)
            if restore:
                rows[:, sel] = c.reshape(6, 6, g, n).transpose(3, 2, 0, 1)
            order[:, sel] = o.reshape(g, n).T
            kept[:, sel] = kp.reshape(g, n).T
            dropped[:, sel] = dr.reshape(g, n).T
            continue
        r = _recip(src[:, idx].reshape(n * sel.size, int(k), 6), method, tol)
        rows[:, sel] = r.rows.reshape(n, sel.size, 6, 6)
        order[:, sel] = r.order.reshape(n, sel.size)
        kept[:, sel] = r.kept.reshape(n, sel.size)
        dropped[:, sel] = r.dropped.reshape(n, sel.size)
    return _Recip(rows, order, kept, dropped)


def _cofactor_by_columns(
    cols: FloatArray, tol: float, restore: bool = True
) -> tuple[FloatArray, IntArray, FloatArray, FloatArray]:
    """:func:`storm_core.batch_reciprocal` with ``method="cofactor"`` on ``M`` systems stored by columns,
    ``cols (k, 6, M)``: the reciprocal screws ``(6, 6, M)`` by columns (first ``6 − order`` valid, rest
    zero; all zero unless ``restore``), ``order``, ``kept``, ``dropped`` (the same normalization, kernel and
    restoration)."""
    m = cols.shape[2]
    out = np.zeros((6, 6, m))
    centre, length, hat = normalized_columns(cols, swap=True)
    groups, order, kept, dropped, _ = cofactor_columns(hat, tol)
    for group in groups if restore else []:
        c = 6 - group.grade
        if group.index is None:
            restored_columns(group.null, centre, length, out=out[:c], tol=tol)
        else:
            idx = group.index
            out[:c, :, idx] = restored_columns(group.null, centre[:, idx], length[idx], tol=tol)
    return out, order, kept, dropped


def _recip_blocks(
    blocks: list[FloatArray], method: str, tol: float, need: list[bool] | None = None
) -> _Recip:
    """:func:`_recip_gather` of systems given as blocks ``(N, k_b, 6)``."""
    starts = np.cumsum([0] + [b.shape[1] for b in blocks])
    src = np.concatenate(blocks, axis=1)
    return _recip_gather(src, [np.arange(a, b) for a, b in zip(starts[:-1], starts[1:], strict=True)],
                         method, tol, need)


#: Up to this many stacked rows the "svd" method runs :func:`_svd_small` (fewer, larger numpy
#: operations in row layout); above, :func:`storm_core.screws.batch_reciprocal` (column layout, chunked).
SMALL_ROWS = 4096
_COLS = np.arange(6)[None, :]


def _svd_small(rows: FloatArray, tol: float) -> _Recip:
    """:func:`storm_core.screws.batch_reciprocal` with ``method="svd"``, the same decisions, for small stacks.

    The normalization of :func:`storm_core.screws._rank.normalized_columns` (centre of the axes' points,
    RMS moment length ``L`` unless at rounding level, unit rows, swapped halves), SVD, kept when
    ``σ > tol σ_max``; the null vectors turned by ``canonical_null`` and mapped back by ``restored_rows``.
    """
    # the one normalization rule (storm_core.screws._rank.normalized_columns), on the rows as columns
    centre_c, length, hat_c = normalized_columns(np.ascontiguousarray(rows.transpose(1, 2, 0)), swap=True)
    centre, hat = centre_c.T, hat_c.transpose(2, 0, 1)  # hat: swapped halves, x̂ Δ
    _, sv, vh = np.linalg.svd(hat, full_matrices=True)
    smax = sv[:, :1]
    rel = np.divide(sv, smax, out=np.zeros_like(sv), where=smax > 0.0)
    order = np.sum(rel > tol, axis=1)
    below = _COLS[:, : sv.shape[1]] >= order[:, None]
    kept = np.where(below, np.inf, rel).min(axis=1)
    dropped = np.where(below, rel, 0.0).max(axis=1, initial=0.0)
    lo, hi = int(order.min()), int(order.max())
    if lo == hi:  # one order for all: the null spaces are a slice of Vᵀ
        null = np.zeros((rows.shape[0], 6, 6))
        null[:, : 6 - lo] = vh[:, lo:]
    else:
        idx = _COLS + order[:, None]
        null = np.take_along_axis(vh, np.minimum(idx, 5)[:, :, None], axis=1) * (idx < 6)[:, :, None]
    real = restored_rows(canonical_null(null, 6 - order), centre, length, tol=tol)
    return _Recip(real, order.astype(np.int64), kept, dropped)


def _valid_rows(counts: IntArray) -> IntArray:
    """Row indices ``6 l + j`` for ``j < counts[l]``: the valid rows of stacked ``(L, 6)`` systems."""
    out: IntArray = np.array([6 * leg + j for leg, c in enumerate(counts) for j in range(int(c))], np.int64)
    return out


def _pad(blocks: list[FloatArray], n: int) -> FloatArray:
    """Stack systems ``(N, k_i, 6)`` into ``(N, len(blocks), max k, 6)`` padded with zero rows."""
    kmax = max([b.shape[1] for b in blocks] + [1])
    out = np.zeros((n, len(blocks), kmax, 6))
    for i, b in enumerate(blocks):
        out[:, i, : b.shape[1]] = b
    return out


