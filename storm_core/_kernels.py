"""Batched reciprocal-system kernels on normalized coordinates (see :mod:`storm_core._rank`).

Both kernels take ``B = X̂ Δ`` of shape ``(N, k, 6)`` — the normalized screws with their
halves swapped by the elliptic polar operator (eq. 6) — and return, for each of the N
systems, a basis of the null space of ``B`` (the reciprocal screws, eq. 8) in the first
``6 - order`` rows of an ``(N, 6, 6)`` array, the other rows zero. No Python loop runs
over N: the loops are over the six coordinates and the k screws only.
"""

from __future__ import annotations

import itertools
from functools import lru_cache

import numpy as np
import numpy.typing as npt

from ._validate import FloatArray

IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]


def svd_kernel(b: FloatArray, tol: float) -> tuple[FloatArray, IntArray, FloatArray, FloatArray]:
    """Null space by singular value decomposition; returns ``(null, order, kept, dropped)``.

    ``order`` counts the singular values above ``tol · σ_max``; ``kept`` and ``dropped`` are
    the smallest kept and the largest dropped relative singular values (``inf`` / ``0``).
    """
    n_sys, k = b.shape[0], b.shape[1]
    if k == 0:
        return _identity_null(n_sys), np.zeros(n_sys, np.int64), np.full(n_sys, np.inf), np.zeros(n_sys)
    _, sv, vh = np.linalg.svd(b, full_matrices=True)
    smax = sv[:, :1]
    rel = sv / np.where(smax > 0.0, smax, 1.0)
    rel = np.where(smax > 0.0, rel, 0.0)
    order = np.sum(rel > tol, axis=1).astype(np.int64)
    cols = np.arange(sv.shape[1])
    kept = np.where(cols[None, :] < order[:, None], rel, np.inf).min(axis=1)
    dropped = np.where(cols[None, :] >= order[:, None], rel, 0.0).max(axis=1)
    rows = np.arange(6)[None, :] + order[:, None]
    valid = rows < 6
    null = np.take_along_axis(vh, np.minimum(rows, 5)[:, :, None], axis=1) * valid[:, :, None]
    return null, order, kept, dropped


def _identity_null(n_sys: int) -> FloatArray:
    return np.broadcast_to(np.eye(6), (n_sys, 6, 6)).copy()


@lru_cache(maxsize=None)
def _combos(m: int) -> tuple[tuple[int, ...], ...]:
    return tuple(itertools.combinations(range(6), m))


@lru_cache(maxsize=None)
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


def wedge(w: FloatArray, v: FloatArray, m: int) -> FloatArray:
    """Exterior product of grade-``m`` coordinates ``w (N, C(6,m))`` with vectors ``v (N, 6)``."""
    iw, iv, sg = _wedge_tables(m)
    out: FloatArray = np.einsum("nij,ij->ni", w[:, iw] * v[:, iv], sg)
    return out


@lru_cache(maxsize=None)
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
    grade = np.zeros(n_sys, np.int64)
    blocks: list[FloatArray] = [np.ones((n_sys, 1))] + [np.zeros((n_sys, len(_combos(m)))) for m in range(1, 7)]
    kept_mask = np.zeros((n_sys, k), bool)
    kept = np.full(n_sys, np.inf)
    dropped = np.zeros(n_sys)
    for i in range(k):
        v = b[:, i, :]
        before = grade.copy()
        for m in range(min(i, 5), -1, -1):
            sel = before == m
            if not sel.any():
                continue
            everyone = bool(sel.all())
            wm = blocks[m] if everyone else blocks[m][sel]
            vm = v if everyone else v[sel]
            cand = wedge(wm, vm, m)
            dist = np.linalg.norm(cand, axis=1)
            keep = dist > tol
            safe = np.where(keep, dist, 1.0)[:, None]
            if everyone:
                blocks[m + 1] = np.where(keep[:, None], cand / safe, blocks[m + 1])
                kept = np.where(keep, np.minimum(kept, dist), kept)
                dropped = np.where(keep, dropped, np.maximum(dropped, dist))
                kept_mask[:, i] = keep
                grade = grade + keep
            else:
                where = np.flatnonzero(sel)
                up = where[keep]
                blocks[m + 1][up] = (cand / safe)[keep]
                kept[where] = np.where(keep, np.minimum(kept[where], dist), kept[where])
                dropped[where] = np.where(keep, dropped[where], np.maximum(dropped[where], dist))
                kept_mask[up, i] = True
                grade[up] += 1
    null = np.zeros((n_sys, 6, 6))
    for n in range(7):
        sel = grade == n
        if not sel.any():
            continue
        if n == 6:
            continue
        everyone = bool(sel.all())
        w = blocks[n] if everyone else blocks[n][sel]
        pivot = np.argmax(np.abs(w), axis=1)
        idx, sgn = _cofactor_tables(n)
        wpad = np.concatenate([w, np.zeros((w.shape[0], 1))], axis=1)
        rows = np.take_along_axis(wpad[:, None, :], idx[pivot].reshape(len(pivot), 1, -1), axis=2)
        vec = rows.reshape(len(pivot), 6 - n, 6) * sgn[pivot]
        vec /= np.linalg.norm(vec, axis=2, keepdims=True)
        if everyone:
            null[:, : 6 - n] = vec
        else:
            null[np.flatnonzero(sel), : 6 - n] = vec
    return null, grade, kept, dropped, kept_mask
