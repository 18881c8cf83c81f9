"""Batched reciprocal-system kernels on normalized coordinates (see :mod:`storm_core.screws._rank`).

Both kernels take ``B = X̂ Δ`` of shape ``(N, k, 6)`` — the normalized screws with their
halves swapped by the elliptic polar operator (eq. 6) — and return, for each of the N
systems, a basis of the null space of ``B`` (the reciprocal screws, eq. 8) in the first
``6 - order`` rows of an ``(N, 6, 6)`` array, the other rows zero. No Python loop runs
over N: the batch is cut into chunks of ``CHUNK`` systems that stay in cache, and inside a
chunk the loops are over the six coordinates and the k screws only.

The cofactor kernel works on systems stored by columns (:func:`cofactor_columns`): ``(k, 6, n)``,
one contiguous array of ``n`` numbers per coordinate of each screw, so that every step of the
exterior-product recursion is a handful of contiguous vector operations.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache

import numpy as np

from storm_core._validate import BoolArray, FloatArray, IntArray

#: Systems per chunk: big enough that a vector operation's fixed cost is small, small enough
#: that a chunk's working set (a few dozen arrays of ``CHUNK`` floats) stays in cache.
CHUNK = 8192

#: Unnormalized exterior products smaller than this are rescaled (no underflow for tiny ``tol``).
_TINY = 1e-150


def svd_kernel(b: FloatArray, tol: float) -> tuple[FloatArray, IntArray, FloatArray, FloatArray]:
    """Null space by singular value decomposition; returns ``(null, order, kept, dropped)``.

    ``order`` counts the singular values above ``tol · σ_max``; ``kept`` and ``dropped`` are
    the smallest kept and the largest dropped relative singular values (``inf`` / ``0``).
    """
    n_sys, k = b.shape[0], b.shape[1]
    if k == 0:
        return _identity_null(n_sys), np.zeros(n_sys, np.int64), np.full(n_sys, np.inf), np.zeros(n_sys)
    null = np.zeros((n_sys, 6, 6))
    order = np.empty(n_sys, np.int64)
    kept = np.empty(n_sys)
    dropped = np.empty(n_sys)
    for a in range(0, n_sys, CHUNK):
        part = slice(a, min(a + CHUNK, n_sys))
        _svd_chunk(b[part], tol, null[part], order[part], kept[part], dropped[part])
    return null, order, kept, dropped


def _svd_chunk(
    b: FloatArray, tol: float, null: FloatArray, order: IntArray, kept: FloatArray, dropped: FloatArray
) -> None:
    """:func:`svd_kernel` on one chunk, written into the given output views."""
    _, sv, vh = np.linalg.svd(b, full_matrices=True)
    smax = sv[:, :1]
    rel = sv / np.where(smax > 0.0, smax, 1.0)
    rel = np.where(smax > 0.0, rel, 0.0)
    order[:] = np.sum(rel > tol, axis=1)
    cols = np.arange(sv.shape[1])
    below = cols[None, :] >= order[:, None]
    kept[:] = np.where(below, np.inf, rel).min(axis=1)
    dropped[:] = np.where(below, rel, 0.0).max(axis=1)
    lo = int(order.min())
    if lo == int(order.max()):  # one order: the null space is a slice of Vᵀ
        null[:, : 6 - lo] = vh[:, lo:]
        return
    rows = np.arange(6)[None, :] + order[:, None]
    valid = rows < 6
    null[:] = np.take_along_axis(vh, np.minimum(rows, 5)[:, :, None], axis=1) * valid[:, :, None]


def _identity_null(n_sys: int) -> FloatArray:
    out: FloatArray = np.broadcast_to(np.eye(6), (n_sys, 6, 6)).copy()
    return out


@cache
def _combos(m: int) -> tuple[tuple[int, ...], ...]:
    return tuple(itertools.combinations(range(6), m))


@cache
def _wedge_tables(m: int) -> tuple[IntArray, IntArray, FloatArray]:
    """Index tables for ``W ∧ v`` from grade ``m`` to ``m + 1``.

    ``(W ∧ v)_S = Σ_i (-1)^(m-i) W_{S∖S_i} v_{S_i}`` over the sorted (m+1)-subsets ``S``:
    moving ``e_{S_i}`` from the last place to place ``i`` passes ``m - i`` factors.
    """
    index = {c: j for j, c in enumerate(_combos(m))}
    targets = _combos(m + 1)
    iw = np.array([[index[s[:i] + s[i + 1 :]] for i in range(m + 1)] for s in targets], np.int64)
    iv = np.array([list(s) for s in targets], np.int64).reshape(len(targets), m + 1)
    sg = np.array([[(-1.0) ** (m - i) for i in range(m + 1)] for _ in targets])
    return iw, iv, sg


@cache
def _wedge_terms(m: int) -> tuple[tuple[tuple[int, int, bool], ...], ...]:
    """:func:`_wedge_tables` as ``(w index, v index, sign > 0)`` per target, a positive term first."""
    iw, iv, sg = _wedge_tables(m)
    out = []
    for s in range(iw.shape[0]):
        terms = [(int(iw[s, i]), int(iv[s, i]), bool(sg[s, i] > 0)) for i in range(m, -1, -1)]
        out.append(tuple(terms))
    return tuple(out)


def _wedge_columns(w: FloatArray, v: FloatArray, m: int) -> FloatArray:
    """``w ∧ v`` by columns: ``w (C(6,m), n)``, ``v (6, n)`` → ``(C(6,m+1), n)``.

    Each of the ``(m+1) C(6,m+1)`` products is one contiguous vector operation.
    """
    if m == 0:
        first: FloatArray = v * w[0]
        return first
    terms = _wedge_terms(m)
    n = w.shape[1]
    out = np.empty((len(terms), n))
    tmp = np.empty(n)
    wr: Sequence[FloatArray] = list(w)
    vr: Sequence[FloatArray] = list(v)
    for target, row in zip(terms, out, strict=True):
        a, j, _ = target[0]
        np.multiply(wr[a], vr[j], out=row)
        for a, j, positive in target[1:]:
            np.multiply(wr[a], vr[j], out=tmp)
            if positive:
                row += tmp
            else:
                row -= tmp
    return out


@cache
def _cofactor_tables(n: int) -> tuple[IntArray, FloatArray]:
    """For every pivot n-subset P: where the null vectors' entries come from (Dai-Jones).

    For each free column ``f ∉ P`` the augmented column set ``J = sorted(P ∪ {f})`` gives
    the null vector ``y_{J_i} = (-1)^i det B[:, J ∖ J_i]`` — the cofactors of an augmenting
    row (eqs. 10-13); shifting ``f`` over the free columns is the shifted partition of
    eq. 14. Entry ``C(6, n)`` in the index table points at a zero.
    """
    combos = _combos(n)
    index = {c: j for j, c in enumerate(combos)}
    zero = len(combos)
    idx = np.full((len(combos), 6 - n, 6), zero, np.int64)
    sgn = np.zeros((len(combos), 6 - n, 6))
    for p, pivot in enumerate(combos):
        free = [c for c in range(6) if c not in pivot]
        for t, f in enumerate(free):
            cols = tuple(sorted((*pivot, f)))
            for i, col in enumerate(cols):
                idx[p, t, col] = index[cols[:i] + cols[i + 1 :]]
                sgn[p, t, col] = (-1.0) ** i
    return idx, sgn


@dataclass(frozen=True)
class NullGroup:
    """Systems of one chunk that share a grade: ``null (6 - grade, 6, len)`` by columns.

    ``index`` lists the systems' places in the chunk (``None``: all of them, in order).
    """

    grade: int
    index: IntArray | None
    null: FloatArray


@dataclass
class _Span:
    """Systems of one grade during the recursion: ``w (C(6,grade), len)`` and its norm ``(len,)``."""

    index: IntArray | None
    w: FloatArray
    norm: FloatArray

    def positions(self, n: int) -> IntArray:
        out: IntArray = np.arange(n) if self.index is None else self.index
        return out


def _merge(spans: dict[int, _Span], grade: int, span: _Span, n: int) -> None:
    old = spans.get(grade)
    if old is None:
        spans[grade] = span
        return
    spans[grade] = _Span(
        np.concatenate([old.positions(n), span.positions(n)]),
        np.concatenate([old.w, span.w], axis=1),
        np.concatenate([old.norm, span.norm]),
    )


@dataclass
class CofactorState:
    """The greedy recursion of :func:`cofactor_columns` part-way through: the spans by grade, the
    margins so far (``kept``, ``dropped`` ``(n,)``) and ``mask`` (which screws were kept, one list entry
    ``(n,)`` per screw fed so far). :func:`cofactor_advance` feeds more screws, :func:`cofactor_finish`
    reads the orders and null vectors."""

    n: int
    spans: dict[int, _Span]
    kept: FloatArray
    dropped: FloatArray
    mask: list[BoolArray]

    @classmethod
    def start(cls, n: int) -> CofactorState:
        """The 0-system for ``n`` systems (nothing fed yet)."""
        return cls(n, {0: _Span(None, np.ones((1, n)), np.ones(n))}, np.full(n, np.inf), np.zeros(n), [])

    @property
    def order(self) -> IntArray:
        """Current order of each system ``(n,)``."""
        out = np.empty(self.n, np.int64)
        for grade, span in self.spans.items():
            out[span.positions(self.n)] = grade
        return out


def _split(after: dict[int, _Span], grade: int, span: _Span, pos: IntArray, keep: BoolArray, cand: FloatArray,
           cnorm: FloatArray, n: int) -> _Span | None:
    """Systems of ``span`` (at positions ``pos``) that drop the candidate stay at ``grade`` in ``after``;
    those that ``keep`` it are returned with their grown span ``cand`` (None if there are none)."""
    if not keep.any():
        _merge(after, grade, span, n)
        return None
    stay = ~keep
    _merge(after, grade, _Span(pos[stay], span.w[:, stay], span.norm[stay]), n)
    return _Span(pos[keep], cand[:, keep], cnorm[keep])


def _promote(after: dict[int, _Span], grade: int, up: _Span, n: int) -> None:
    """Merge the grown spans ``up`` into ``after`` at ``grade + 1`` (renormalized when tiny)."""
    if up.norm.size and float(up.norm.min()) < _TINY:
        up = _Span(up.index, up.w / up.norm, np.ones_like(up.norm))
    _merge(after, grade + 1, up, n)


def cofactor_advance(state: CofactorState, b: FloatArray, tol: float) -> CofactorState:
    """Feed the screws ``b (k, 6, n)`` (by columns, in order) to ``state`` (Algorithm 1, line 4)."""
    n = state.n
    kept, dropped = state.kept, state.dropped
    spans = state.spans
    for i in range(b.shape[0]):
        row = np.zeros(n, bool)
        after: dict[int, _Span] = {}
        for grade, span in spans.items():
            if grade == 6:  # nothing is independent of a 6-system
                _merge(after, grade, span, n)
                continue
            idx = span.index
            v = b[i] if idx is None else b[i][:, idx]
            cand = v if grade == 0 else _wedge_columns(span.w, v, grade)
            cnorm = np.sqrt(np.einsum("ij,ij->j", cand, cand))
            dist = cnorm if grade == 0 else cnorm / span.norm
            keep = dist > tol
            n_keep = int(np.count_nonzero(keep))
            if n_keep == keep.shape[0]:  # the generic case: every system keeps the screw
                if idx is None:
                    row[:] = True
                    np.minimum(kept, dist, out=kept)
                else:
                    row[idx] = True
                    kept[idx] = np.minimum(kept[idx], dist)
                up = _Span(idx, cand, cnorm)
            else:
                pos = span.positions(n)
                row[pos] = keep
                kept[pos] = np.minimum(kept[pos], np.where(keep, dist, np.inf))
                dropped[pos] = np.maximum(dropped[pos], np.where(keep, 0.0, dist))
                split = _split(after, grade, span, pos, keep, cand, cnorm, n)
                if split is None:
                    continue
                up = split
            _promote(after, grade, up, n)
        spans = after
        state.mask.append(row)
    state.spans = spans
    return state


def cofactor_finish(
    state: CofactorState,
) -> tuple[list[NullGroup], IntArray, FloatArray, FloatArray, BoolArray]:
    """Orders, margins, mask ``(k, n)`` and the null vectors of a fed ``state`` (see
    :func:`cofactor_columns`)."""
    n = state.n
    groups = []
    for grade, span in sorted(state.spans.items()):
        null = _null_from_minors(span.w, span.norm, grade)
        groups.append(NullGroup(grade, span.index, null))
    mask = np.array(state.mask, bool).reshape(len(state.mask), n)
    return groups, state.order, state.kept, state.dropped, mask


def cofactor_columns(
    b: FloatArray, tol: float
) -> tuple[list[NullGroup], IntArray, FloatArray, FloatArray, BoolArray]:
    """:func:`cofactor_kernel` on systems stored by columns, ``b (k, 6, n)``.

    Returns ``(groups, order (n,), kept (n,), dropped (n,), kept_mask (k, n))``; the null
    vectors are in ``groups``, one :class:`NullGroup` per grade present. When every system keeps
    every screw (the generic case) there is one group and no masking or gathering.
    """
    state = cofactor_advance(CofactorState.start(b.shape[2]), b, tol)
    return cofactor_finish(state)


def _null_from_minors(w: FloatArray, norm: FloatArray, grade: int) -> FloatArray:
    """Unit null vectors ``(6 - grade, 6, n)`` from the minors ``w (C(6,grade), n)`` (eqs. 10-14).

    The pivot column set ``P`` is the grade-subset with the largest minor; for a 5-system the
    one vector is the six signed 5 × 5 minors (the generalized cross product), whatever ``P``.
    """
    n = w.shape[1]
    if grade == 0:
        eye: FloatArray = np.broadcast_to(np.eye(6)[:, :, None], (6, 6, n)).copy()
        return eye
    if grade == 6:
        return np.zeros((0, 6, n))
    if grade == 5:
        # y_i = (-1)^i W_{J∖i} with J = {0..5}; combination j of five columns leaves out 5 - j.
        vec = w[::-1] * (1.0 / norm)
        vec[1::2] *= -1.0
        return vec[None]
    pivot = np.argmax(np.abs(w), axis=0)
    p0 = int(pivot[0]) if n else 0
    vals: FloatArray
    if n and bool((pivot == p0).all()):  # one pivot for all (the usual case): a gather of rows
        idx, sgn = _cofactor_tables(grade)
        vals = w[np.minimum(idx[p0], w.shape[0] - 1)]
        vals *= sgn[p0][:, :, None]
    else:
        table = _signed_tables(grade) * n
        wext = np.concatenate([w, np.zeros((1, n)), -w]).ravel()
        vals = wext[table[pivot].transpose(1, 2, 0) + np.arange(n)]
    scale = np.einsum("tjn,tjn->tn", vals, vals)
    np.sqrt(scale, out=scale)
    np.divide(1.0, scale, out=scale)
    vals *= scale[:, None, :]
    unit: FloatArray = vals
    return unit


@cache
def _signed_tables(n: int) -> IntArray:
    """:func:`_cofactor_tables` as one index into the rows ``[W; 0; -W]`` (sign folded in)."""
    idx, sgn = _cofactor_tables(n)
    out: IntArray = np.where(sgn < 0.0, idx + len(_combos(n)) + 1, idx)
    return out


def cofactor_kernel(
    b: FloatArray, tol: float
) -> tuple[FloatArray, IntArray, FloatArray, FloatArray, BoolArray]:
    """Null space by cofactor augmentation with partitioning (STORM Algorithm 1, eqs. 9-14).

    1. Keep the independent screws in the given order (Algorithm 1, line 4): a screw is kept
       when its distance from the span of those kept before it, ``|W ∧ v| / |W|`` with ``W``
       the exterior product of the kept ones, exceeds ``tol``. ``W`` then holds every
       ``n × n`` minor of the kept screws.
    2. Partition: the pivot column set ``P`` is the n-subset with the largest minor (the
       recursive partitioning of Algorithm 1 searches for a full-rank sub-matrix; taking the
       largest minor also skips the rank-deficient ones and is the best-conditioned choice).
    3. Augment: one reciprocal screw per free column, from cofactors (:func:`_cofactor_tables`).

    Returns ``(null, order, kept, dropped, kept_mask)``, ``kept_mask`` of shape ``(N, k)``.
    """
    n_sys, k = b.shape[0], b.shape[1]
    null = np.zeros((n_sys, 6, 6))
    order = np.empty(n_sys, np.int64)
    kept = np.empty(n_sys)
    dropped = np.empty(n_sys)
    kept_mask = np.empty((n_sys, k), bool)
    for a in range(0, n_sys, CHUNK):
        stop = min(a + CHUNK, n_sys)
        cols = np.ascontiguousarray(b[a:stop].transpose(1, 2, 0))
        groups, order[a:stop], kept[a:stop], dropped[a:stop], mask = cofactor_columns(cols, tol)
        kept_mask[a:stop] = mask.T
        for group in groups:
            c = 6 - group.grade
            if group.index is None:
                null[a:stop, :c] = group.null.transpose(2, 0, 1)
            else:
                null[a + group.index, :c] = group.null.transpose(2, 0, 1)
    return null, order, kept, dropped, kept_mask
