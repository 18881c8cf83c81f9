"""The kinematics of many configurations stored by columns: every step screw ``ξ_k(q) = Ad(G_parent(k)) ξ_k``
(STORM eq. 4) of ``N`` configurations as ``(6, K, N)``, in depth order, one contiguous vector operation per
product over a depth level, with the terms that vanish for a whole level left out
(:meth:`storm_core.mechanism._kinematics.Program.column_screws`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from storm_core._tolerances import ROTATION_SINE
from storm_core._validate import FloatArray, IntArray
from storm_core.mechanism._poses import rotation_log
from storm_core.screws._screw import skew


def _combine(
    rp: FloatArray, coef: tuple[tuple[int, FloatArray], ...], out: FloatArray, tmp: FloatArray
) -> None:
    """``out = Σ_a rp[a] · c_a`` over the non-vanishing terms ``(a, c_a (L, 1))`` (zero when none)."""
    if not coef:
        out[...] = 0.0
        return
    a, c = coef[0]
    np.multiply(rp[a], c, out=out)
    for a, c in coef[1:]:
        np.multiply(rp[a], c, out=tmp)
        out += tmp


def _nonzero(c: FloatArray) -> FloatArray | None:
    """The column ``c (L,)`` as ``(L, 1)``, or None when it vanishes for every step of the level."""
    return c[:, None].copy() if np.any(c != 0.0) else None


@dataclass(frozen=True)
class _ColumnLevel:
    """One depth level of :meth:`Program.column_screws`: rows ``lo:hi`` (depth order), the parents'
    rows (``None``: the base; a slice when contiguous), and the non-vanishing coefficients."""

    lo: int
    hi: int
    parent: slice | IntArray | None
    er_coef: dict[tuple[int, int], tuple[FloatArray | None, FloatArray | None, bool]]
    ep_coef: dict[int, tuple[FloatArray | None, FloatArray | None, FloatArray | None]]
    er_cols: tuple[tuple[int, ...], ...]  # per column j of exp(ξθ), the rows a with a non-vanishing entry
    ep_rows: tuple[int, ...]
    w_coef: tuple[tuple[int, FloatArray], ...]
    v_coef: tuple[tuple[int, FloatArray], ...]
    screws: FloatArray  # (L, 6) reference screws (for parents at the base)


@dataclass(frozen=True)
class ColumnPlan:
    """Steps in depth order for :meth:`Program.column_screws`: ``coord (K,)`` driving coordinate of each
    row, ``row (K,)`` the row of each step (program order → depth order), ``levels`` and ``closures``
    (rows of the closure pairs; the base is row ``K``)."""

    coord: IntArray
    row: IntArray
    levels: tuple[_ColumnLevel, ...]
    closures: tuple[tuple[int, int], ...]
    widest: int

    @classmethod
    def of(cls, screws: FloatArray, coord: IntArray, closures: IntArray, order: IntArray,
           new_parent: IntArray, bounds: list[tuple[int, int]]) -> ColumnPlan:
        """From a program's step ``screws (K, 6)``, ``coord (K,)`` and ``closures (P, 2)``, and its depth
        order: the steps ``order``, their parents' rows in that order (base: K) and the level bounds."""
        k = coord.shape[0]
        screws = screws[order]
        w, v = screws[:, :3], screws[:, 3:]
        kk = np.moveaxis(skew(w), 0, -1)  # (3, 3, K)
        k2 = np.einsum("ijk,jlk->ilk", kk, kk)
        kv = np.einsum("ijk,kj->ik", kk, v)  # (3, K)
        k2v = np.einsum("ijk,kj->ik", k2, v)
        levels = []
        for lo, hi in bounds:
            par = new_parent[lo:hi]
            parent: slice | IntArray | None
            if np.all(par == k):
                parent = None
            elif np.all(np.diff(par) == 1):
                parent = slice(int(par[0]), int(par[-1]) + 1)
            else:
                parent = par.copy()
            er_coef: dict[tuple[int, int], tuple[FloatArray | None, FloatArray | None, bool]] = {}
            for a in range(3):
                for b in range(3):
                    ck, c2 = _nonzero(kk[a, b, lo:hi]), _nonzero(k2[a, b, lo:hi])
                    if ck is not None or c2 is not None or a == b:
                        er_coef[a, b] = (ck, c2, a == b)
            ep_coef = {}
            for a in range(3):
                cv, ckv, ck2v = _nonzero(v[lo:hi, a]), _nonzero(kv[a, lo:hi]), _nonzero(k2v[a, lo:hi])
                if cv is not None or ckv is not None or ck2v is not None:
                    ep_coef[a] = (cv, ckv, ck2v)
            er_cols = tuple(tuple(a for a in range(3) if (a, b) in er_coef) for b in range(3))
            w_coef = tuple((a, c) for a in range(3) if (c := _nonzero(w[lo:hi, a])) is not None)
            v_coef = tuple((a, c) for a in range(3) if (c := _nonzero(v[lo:hi, a])) is not None)
            levels.append(
                _ColumnLevel(
                    lo, hi, parent, er_coef, ep_coef, er_cols, tuple(ep_coef), w_coef, v_coef,
                    screws[lo:hi].copy(),
                )
            )
        row = np.empty(k, np.int64)
        row[order] = np.arange(k)
        ends = [tuple(int(k if e < 0 else row[e]) for e in pair) for pair in closures]
        widest = max([hi - lo for lo, hi in bounds] + [1])
        return cls(
            coord[order].copy(), row, tuple(levels), tuple((a, b) for a, b in ends), widest
        )


@dataclass(frozen=True)
class ColumnScrews:
    """Output of :meth:`Program.column_screws`: ``screws (6, K, N)`` in depth order (``row[step]`` is a
    step's row), the poses ``rot (3, 3, K + 1, N)``, ``pos (3, K + 1, N)`` (row ``K``: the base) and
    ``closure (N,)``, the largest closure residual entry."""

    screws: FloatArray
    row: IntArray
    rot: FloatArray
    pos: FloatArray
    closure: FloatArray


def column_screws(plan: ColumnPlan, q: FloatArray, centre: FloatArray) -> ColumnScrews:
    """Screws ``ξ_k(q)`` of every step for ``q (N, nq)``, stored by columns in depth order, with the
    largest closure residual entry per configuration (as
:func:`~storm_core.mechanism._kinematics.closure_error` of the program's residual about ``centre``).

    One pass over the depth levels; each product is a contiguous vector operation over the level's
    steps and the N configurations, and terms that vanish for the whole level (axis-aligned joint
    axes, prismatic joints) are left out. No transposes: the screws come out as ``(6, K, N)``.
    """
    k, n = plan.coord.shape[0], q.shape[0]
    th = np.ascontiguousarray(q[:, plan.coord].T)  # (K, N) in depth order
    sn = np.sin(th)
    c1 = np.cos(th)
    np.subtract(1.0, c1, out=c1)
    rot = np.empty((3, 3, k + 1, n))
    pos = np.empty((3, k + 1, n))
    rot[:, :, k] = np.eye(3)[:, :, None]
    pos[:, k] = 0.0
    scr = np.empty((6, k, n))
    tmp = np.empty(plan.widest * n)
    for lvl in plan.levels:
        lo, hi = lvl.lo, lvl.hi
        s_, c_ = sn[lo:hi], c1[lo:hi]
        t_ = th[lo:hi]
        # exp(ξ θ): R = I + sin θ K + (1 − cos θ) K², p = θ v + (1 − cos θ) K v + (θ − sin θ) K² v
        er: dict[tuple[int, int], FloatArray] = {}
        for (a, b), (ck, c2, one) in lvl.er_coef.items():
            e = np.multiply(s_, ck) if ck is not None else np.zeros_like(s_)
            if c2 is not None:
                e += c_ * c2
            if one:
                e += 1.0
            er[a, b] = e
        ep: dict[int, FloatArray] = {}
        for a, (cv, ckv, ck2v) in lvl.ep_coef.items():
            e = np.multiply(t_, cv) if cv is not None else np.zeros_like(t_)
            if ckv is not None:
                e += c_ * ckv
            if ck2v is not None:
                e += (t_ - s_) * ck2v
            ep[a] = e
        out_r, out_p = rot[:, :, lo:hi], pos[:, lo:hi]
        if lvl.parent is None:  # parents: the base
            for i in range(3):
                for j in range(3):
                    out_r[i, j] = er[i, j] if (i, j) in er else 0.0
                out_p[i] = ep[i] if i in ep else 0.0
            scr[:, lo:hi] = lvl.screws.T[:, :, None]
            continue
        rp, pp = rot[:, :, lvl.parent], pos[:, lvl.parent]
        m = (hi - lo) * n
        t = tmp[:m].reshape(hi - lo, n)
        for i in range(3):
            for j in range(3):
                o = out_r[i, j]
                terms = lvl.er_cols[j]
                np.multiply(rp[i, terms[0]], er[terms[0], j], out=o)
                for a in terms[1:]:
                    np.multiply(rp[i, a], er[a, j], out=t)
                    o += t
            o = out_p[i]
            np.copyto(o, pp[i])
            for a in lvl.ep_rows:
                np.multiply(rp[i, a], ep[a], out=t)
                o += t
        # ξ_k(q) = Ad(G_parent) ξ_k: w = R ω, v = R v0 + p × w
        w, v = scr[:3, lo:hi], scr[3:, lo:hi]
        for i in range(3):
            _combine(rp[i], lvl.w_coef, w[i], t)
            _combine(rp[i], lvl.v_coef, v[i], t)
        for i, (a, b) in enumerate(((1, 2), (2, 0), (0, 1))):
            np.multiply(pp[a], w[b], out=t)
            v[i] += t
            np.multiply(pp[b], w[a], out=t)
            v[i] -= t
    return ColumnScrews(scr, plan.row, rot, pos, _column_closure(plan, rot, pos, centre))


def _column_closure(plan: ColumnPlan, rot: FloatArray, pos: FloatArray, centre: FloatArray) -> FloatArray:
    """Largest residual entry per configuration ``(N,)`` from the column poses (see :meth:`residual`)."""
    n = pos.shape[-1]
    err = np.zeros(n)
    c = centre
    for a, b in plan.closures:
        ra, rb = rot[:, :, a], rot[:, :, b]
        d = [[ra[i, 0] * rb[j, 0] + ra[i, 1] * rb[j, 1] + ra[i, 2] * rb[j, 2] for j in range(3)]
             for i in range(3)]
        for i in range(3):  # D c + (p_a − R_D p_b) − c
            moved = pos[i, a] - d[i][0] * pos[0, b] - d[i][1] * pos[1, b] - d[i][2] * pos[2, b]
            moved += d[i][0] * c[0] + d[i][1] * c[1] + d[i][2] * c[2] - c[i]
            np.maximum(err, np.abs(moved), out=err)
        vee = [0.5 * (d[2][1] - d[1][2]), 0.5 * (d[0][2] - d[2][0]), 0.5 * (d[1][0] - d[0][1])]
        sv = np.sqrt(vee[0] * vee[0] + vee[1] * vee[1] + vee[2] * vee[2])
        cv = 0.5 * (d[0][0] + d[1][1] + d[2][2] - 1.0)
        angle = np.arctan2(sv, cv)
        factor = np.where(sv > ROTATION_SINE, angle / np.where(sv > ROTATION_SINE, sv, 1.0), 1.0)
        turn = np.maximum(np.maximum(np.abs(vee[0]), np.abs(vee[1])), np.abs(vee[2])) * factor
        wide = np.flatnonzero(cv < 0.0)  # beyond a quarter turn: rotation_log's axis, from R_D itself
        if wide.size:
            rd = np.stack([np.stack([d[i][j][wide] for j in range(3)], -1) for i in range(3)], -2)
            turn[wide] = np.max(np.abs(rotation_log(rd)), axis=-1)
        np.maximum(err, turn, out=err)
    return err
