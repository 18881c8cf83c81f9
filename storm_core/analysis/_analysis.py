"""Mobility and constraint analysis of mechanisms by reciprocal screw systems (STORM Sec. II-E, III).

For each leg: the twist system is spanned by its joint screws at ``q`` (a sub-loop contributes
the intersection of its branches' twist systems), the constraint wrench system is its
reciprocal. The platform constraint system is the span of the leg constraint systems and the
platform twist system (its freedoms) is the reciprocal of that (Algorithm 1, line 22). With
the actuated joints locked the same construction, on the unactuated screws only, gives the
actuation wrenches (Fig. 8) and decides whether the mechanism is then rigid.

Every step works on stacked arrays ``(N, k, 6)`` with the reciprocal kernels of
:mod:`storm_core.screws._kernels` on scale-normalized coordinates (:mod:`storm_core.screws._rank`), so one
configuration and N configurations run the same code and no Python loop runs over N.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np
import numpy.typing as npt

from storm_core._validate import BoolArray, FloatArray, IntArray, as_float_array, check_coordinates
from storm_core.analysis._fast import fast_batch
from storm_core.analysis._single import Single, SinglePlan, plan_of, single
from storm_core.mechanism._kinematics import closure_error
from storm_core.mechanism._mechanism import Mechanism
from storm_core.screws._convention import cross as _cross
from storm_core.screws._describe import ScrewDescription, describe_quotient, describe_system
from storm_core.screws._exact import exact_reciprocal
from storm_core.screws._kernels import cofactor_columns
from storm_core.screws._rank import (
    DEFAULT_RTOL,
    NEAR_SINGULAR_FACTOR,
    RankDecision,
    canonical_null,
    check_analysis_tolerance,
    check_geometry_scale,
    length_scale,
    normalized_columns,
    restored_columns,
    restored_rows,
    unit_screws,
)
from storm_core.screws._system import Role, ScrewSystem, batch_reciprocal

Method = Literal["svd", "cofactor", "exact"]
Space = Literal["spatial", "planar", "spherical"]
_LAMBDA = {"spatial": 6, "planar": 3, "spherical": 3}

#: Largest closure error (radians / metres) accepted by :func:`analyze` before it refuses ``q``.
CLOSURE_TOL = 1e-7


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


def _recip(rows: FloatArray, method: str, tol: float) -> _Recip:
    """Reciprocal systems of ``rows (M, k, 6)`` (zero rows allowed) by ``method``.

    "svd" and "cofactor" go through :func:`storm_core.batch_reciprocal` (one call for all M
    systems); "exact" through :func:`storm_core.exact_reciprocal`, one system at a time.
    """
    m = rows.shape[0]
    if method == "exact":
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
            ex = exact_reciprocal(r)
            if ex.order != numeric[i]:
                raise ValueError(
                    f"method: the exact rank {ex.order} of a screw system differs from its numeric rank "
                    f"{int(numeric[i])}: the coordinates are not exact (use method='svd' or 'cofactor')"
                )
            order[i] = ex.order
            basis = ex.as_float(orthogonal=True)  # orthogonalized exactly before rounding
            out[i, : basis.shape[0]] = unit_screws(basis) if basis.size else basis
        return _Recip(out, order, np.full(m, np.inf), np.zeros(m))
    if rows.shape[1] == 0:
        rows = np.zeros((m, 1, 6))
    if method == "svd" and rows.shape[0] * rows.shape[1] <= SMALL_ROWS:
        return _svd_small(rows, tol)
    res = batch_reciprocal(rows, method=method, tol=tol)  # type: ignore[arg-type]
    return _Recip(res.coords, res.orders, res.smallest_kept, res.largest_dropped)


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
            restored_columns(group.null, centre, length, out=out[:c])
        else:
            idx = group.index
            out[:c, :, idx] = restored_columns(group.null, centre[:, idx], length[idx])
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
#: operations in row layout); above, :func:`storm_core.batch_reciprocal` (column layout, chunked).
SMALL_ROWS = 4096
_COLS = np.arange(6)[None, :]


def _svd_small(rows: FloatArray, tol: float) -> _Recip:
    """:func:`storm_core.batch_reciprocal` with ``method="svd"``, the same decisions, for small stacks.

    Normalization of :func:`storm_core.screws._rank.normalized_columns` (centre of the axes' points,
    RMS moment length ``L`` unless at rounding level, unit rows), swapped halves, SVD, kept
    when ``σ > tol σ_max``; the null vectors mapped back as in ``restored_columns``.
    """
    s, s0 = rows[..., :3], rows[..., 3:]
    ss = np.einsum("mki,mki->mk", s, s)
    s0s0 = np.einsum("mki,mki->mk", s0, s0)
    finite = (ss > 1e-24 * s0s0) & (ss > 0.0)
    inv = np.divide(1.0, ss, out=np.zeros_like(ss), where=finite)
    denom = 1.0 / np.maximum(finite.sum(axis=1), 1)
    # centre: mean of the points s × s0 / |s|² of the finite-pitch axes (eq. 2)
    centre = np.einsum("mli,ml->mi", _cross(s, s0), inv) * denom[:, None]
    shifted = s0 - _cross(centre[:, None, :], s)
    mm = np.einsum("mki,mki->mk", shifted, shifted)
    length2 = np.einsum("mk,mk->m", mm, inv) * denom
    own2 = np.maximum((s0s0 * inv).max(axis=1), np.einsum("mi,mi->m", centre, centre))
    length = length_scale(length2, own2)
    hat = np.concatenate([shifted / length[:, None, None], s], axis=2)  # swapped: x̂ Δ
    norm = np.sqrt(np.einsum("mki,mki->mk", hat, hat))
    hat /= np.where(norm > 0.0, norm, 1.0)[..., None]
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
    real = restored_rows(canonical_null(null, 6 - order), centre, length)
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


@dataclass(frozen=True)
class _Raw:
    """Arrays of one analysis run over N configurations (all leading axes N)."""

    screws: FloatArray  # (N, K, 6)
    points: FloatArray  # (N, J, 3) joint points
    closure: FloatArray  # (N,)
    leg_rows: FloatArray  # (N, L, k, 6) leg twist generators
    leg_order: IntArray  # (N, L) order of the leg twist systems
    leg_con: FloatArray  # (N, L, 6, 6) leg constraint wrenches (first 6 - order rows)
    leg_kept: FloatArray  # (N, L)
    leg_dropped: FloatArray  # (N, L)
    leg_locked_order: IntArray  # (N, L) order of the leg twist systems with actuators locked
    leg_act: FloatArray  # (N, L, 6, 6) wrenches reciprocal to the unactuated screws
    leg_idle: IntArray  # (N, L)
    plat_con_order: IntArray  # (N,)
    plat_twists: FloatArray  # (N, 6, 6) first 6 - plat_con_order rows
    plat_kept: FloatArray
    plat_dropped: FloatArray
    rotations: IntArray  # (N,)
    locked_order: IntArray  # (N,) order of the locked platform/end-effector twist system
    locked_twists: FloatArray  # (N, 6, 6)
    locked_kept: FloatArray
    locked_dropped: FloatArray
    ee_rows: FloatArray  # (N, k, 6) end-effector twist generators
    ee_order: IntArray  # (N,)
    ee_rotations: IntArray  # (N,)


def _run(
    mech: Mechanism,
    q: FloatArray,
    method: str,
    tol: float,
    points: bool = True,
    locked: bool = True,
    rows: bool = True,
    ee: bool = True,
    world: bool = True,
) -> _Raw:
    """The analysis arrays for configurations ``q (N, nq)``; ``locked`` adds the systems with the
    actuated joints locked (actuation), ``points`` the joint points (for descriptions); without
    ``rows`` (orders and margins only: :func:`analyze_batch`) the platform and end-effector bases
    ``plat_twists``, ``locked_twists`` may be left zero with method "cofactor". Without ``ee`` (and
    not ``locked``) a hybrid's end-effector systems are left out (``ee_*`` hold the platform's; see
    :func:`_end_effector`). The systems are computed in the frame of the program (about its origin, see
    :class:`storm_core.mechanism._kinematics.Program`); ``world`` maps the screws and points of the result
    to world
    coordinates, else they stay in that frame."""
    prog = mech.program
    n = q.shape[0]
    if q.any() and not points:  # batches: poses stored by columns
        gc = prog.poses_by_columns(q)
        screws = prog.screws_by_columns(gc)
        pts = np.zeros((n, 0, 3))
        closure = closure_error(prog.residual_by_columns(gc))
    elif q.any() and n == 1:  # one configuration: the lean path of Program.single
        one, joint_pts, err = prog.single(q[0])
        screws, pts, closure = one[None], joint_pts[None], np.array([err])
    elif q.any():
        g = prog.poses(q)
        screws = prog.screws_at(g)
        pts = prog.joint_points(g)
        closure = closure_error(prog.residual(g))
    else:  # the reference configuration: the screws as given, the loops closed by construction
        screws = np.broadcast_to(prog.screws, (n, *prog.screws.shape))
        pts = np.broadcast_to(prog.points, (n, *prog.points.shape))
        closure = np.zeros(n)
    gp = mech.gather_plan
    n_legs = gp.leg_joints.shape[0]
    ext = np.concatenate([screws, np.zeros((n, 1, 6))], axis=1)
    m = 2 if locked else 1  # free systems, then (if locked) the same with the actuators locked
    grouped = method == "cofactor"  # one kernel call per system structure (see _recip_gather)

    # sub-loops: intersection of the branch twist systems, all at once:
    # ∩_b T_b = reciprocal of span_b(reciprocal T_b)
    ns, nb = gp.sub_leg.shape[0], gp.branch_len.shape[0]
    sub_order = np.zeros((n, ns), np.int64)
    branch_rank = np.zeros((n, nb), np.int64)
    if ns:
        rb = _recip(ext[:, gp.branches[: m * nb]].reshape(n * m * nb, -1, 6), method, tol)
        branch_rank = rb.order.reshape(n, m * nb)[:, :nb]
        brows = np.zeros((n, 2 * nb * 6 + 1, 6))
        brows[:, : m * nb * 6] = rb.rows.reshape(n, m * nb * 6, 6)
        rs = _recip(brows[:, gp.subs[:: 2 // m]].reshape(n * m * ns, -1, 6), method, tol)
        sub_order = (6 - rs.order).reshape(n, m * ns)[:, ::m]  # order of the intersection
        subs = np.zeros((n, ns, 2, 6, 6))
        subs[:, :, :m] = rs.rows.reshape(n, ns, m, 6, 6)
        ext = np.concatenate([ext, subs.reshape(n, ns * 12, 6)], axis=1)
    if gp.mix.shape[0]:  # couplings: the allowed combinations of the coupled screws
        ext = np.concatenate([ext, np.einsum("ek,nkd->ned", gp.mix, screws)], axis=1)

    # legs: twist systems -> constraint systems (and, locked, the actuation-reciprocal systems)
    both_legs = ext[:, gp.legs[: m * n_legs]]
    if grouped:  # each leg system on its own rows (the structural zero row left out)
        pad = screws.shape[1]
        rl = _recip_gather(ext, [r[r != pad] for r in gp.legs[: m * n_legs]], method, tol)
    else:
        rl = _recip(both_legs.reshape(n * m * n_legs, -1, 6), method, tol)
    lrows = rl.rows.reshape(n, m * n_legs, 6, 6)
    lorder = rl.order.reshape(n, m * n_legs)
    leg_con = lrows[:, :n_legs]
    leg_order = lorder[:, :n_legs]
    leg_act = lrows[:, n_legs:] if locked else np.zeros((n, n_legs, 6, 6))
    leg_locked_order = lorder[:, n_legs:] if locked else np.full((n, n_legs), 6, np.int64)

    # platform: reciprocal of the span of the leg constraints, of the constraints with the three
    # couples (rotations) and, locked, of the leg actuation-reciprocal systems; each leg gives only
    # as many rows as its largest system in the batch has
    con_rows = leg_con.reshape(n, 6 * n_legs, 6)[:, _valid_rows(6 - leg_order.min(axis=0))]
    act_rows = leg_act.reshape(n, 6 * n_legs, 6)[:, _valid_rows(6 - leg_locked_order.min(axis=0))]
    if grouped:
        couples = np.broadcast_to(_COUPLES, (n, 3, 6))
        c = con_rows.shape[1]
        index = [np.arange(c), np.arange(c + 3)]
        if locked:
            index.append(np.arange(c + 3, c + 3 + act_rows.shape[1]))
        hybrid = bool(mech.carried)
        need = [rows or hybrid, False, rows or (hybrid and locked)][: m + 1]
        rp = _recip_gather(np.concatenate([con_rows, couples, act_rows], axis=1), index, method, tol, need)
    else:
        k = max(con_rows.shape[1] + 3, act_rows.shape[1], 1)
        plat = np.zeros((n, m + 1, k, 6))
        plat[:, 0, : con_rows.shape[1]] = con_rows
        plat[:, 1, : con_rows.shape[1]] = con_rows
        plat[:, 1, con_rows.shape[1] : con_rows.shape[1] + 3] = _COUPLES
        if locked:
            plat[:, 2, : act_rows.shape[1]] = act_rows
        rp = _recip(plat.reshape((m + 1) * n, k, 6), method, tol)
    prow = rp.rows.reshape(n, m + 1, 6, 6)
    porder = rp.order.reshape(n, m + 1)
    pkept = rp.kept.reshape(n, m + 1)
    pdropped = rp.dropped.reshape(n, m + 1)
    plat_twists = prow[:, 0]
    rotations = porder[:, 1] - porder[:, 0]
    locked_order = np.zeros(n, np.int64)
    locked_twists = np.zeros((n, 6, 6))
    lk, ld = np.full(n, np.inf), np.zeros(n)

    # end effector: the platform twists spanned with the carried chain's screws (hybrid)
    if mech.carried and (ee or locked):
        n_car = sum(j.dof for j in mech.carried)
        carried_steps = np.arange(prog.n_steps - n_car, prog.n_steps)
        carried_act = np.array([a for j in mech.carried for a in j.actuated], bool)
        ee_rows = np.concatenate([plat_twists, screws[:, carried_steps]], axis=1)
        blocks = [ee_rows]
        if locked:
            blocks.append(np.concatenate([prow[:, 2], screws[:, carried_steps[~carried_act]]], axis=1))
        re = (
            _recip_blocks(blocks, method, tol, [True, rows][:m])
            if grouped
            else _recip(_pad(blocks, n).reshape(m * n, -1, 6), method, tol)
        )
        ee_con = re.rows.reshape(n, m, 6, 6)
        ee_order = re.order.reshape(n, m)[:, 0]
        m2 = m if rows or not grouped else 1  # the locked twists are rows only
        second = np.zeros((n, m, 9, 6))
        second[:, 0, :6] = ee_con[:, 0]
        second[:, 0, 6:] = _COUPLES
        if locked:
            locked_order = re.order.reshape(n, 2)[:, 1]
            lk, ld = re.kept.reshape(n, 2)[:, 1], re.dropped.reshape(n, 2)[:, 1]
            second[:, 1, :6] = ee_con[:, 1]
        rf = (
            _recip_gather(
                second.reshape(n, m * 9, 6), [np.arange(9), np.arange(9, 15)][:m2], method, tol, [False, rows]
            )
            if grouped
            else _recip(second.reshape(m * n, 9, 6), method, tol)
        )
        ee_rotations = rf.order.reshape(n, -1)[:, 0] - (6 - ee_order)
        if locked and m2 == 2:
            locked_twists = rf.rows.reshape(n, 2, 6, 6)[:, 1]
    else:
        ee_rows = plat_twists
        ee_order = 6 - porder[:, 0]
        ee_rotations = rotations
        if locked:
            locked_order = 6 - porder[:, 2]
            locked_twists = prow[:, 2]
            lk, ld = pkept[:, 2], pdropped[:, 2]

    # idle freedoms per leg: joint-space motions that do not move the platform
    idle = gp.leg_joints + sub_order @ gp.sub_leg + (gp.branch_len - branch_rank) @ gp.branch_leg - leg_order

    w, wp = (prog.world_screws, prog.world_points) if world else (_same, _same)
    return _Raw(
        w(screws),
        wp(pts),
        closure,
        w(both_legs[:, :n_legs]),
        leg_order,
        w(leg_con),
        rl.kept.reshape(n, -1)[:, :n_legs],
        rl.dropped.reshape(n, -1)[:, :n_legs],
        leg_locked_order,
        w(leg_act),
        idle,
        porder[:, 0],
        w(plat_twists),
        pkept[:, 0],
        pdropped[:, 0],
        rotations,
        locked_order,
        w(locked_twists),
        lk,
        ld,
        w(ee_rows),
        ee_order,
        ee_rotations,
    )


def _same(x: FloatArray) -> FloatArray:
    return x


def _end_effector(
    mech: Mechanism, screws: FloatArray, plat_twists: FloatArray, method: str, tol: float
) -> tuple[FloatArray, IntArray, IntArray]:
    """The end-effector systems of a hybrid as :func:`_run` computes them without the locked systems:
    generators ``(N, k, 6)``, order ``(N,)`` and rotations ``(N,)``, from the screws ``(N, K, 6)`` and
    the platform twists ``(N, 6, 6)`` of a run with ``ee=False``."""
    n = screws.shape[0]
    n_car = sum(j.dof for j in mech.carried)
    k = mech.program.n_steps
    ee_rows = np.concatenate([plat_twists, screws[:, k - n_car : k]], axis=1)
    grouped = method == "cofactor"
    re = _recip_blocks([ee_rows], method, tol, [True]) if grouped else _recip(ee_rows, method, tol)
    ee_order = re.order.reshape(n)
    second = np.zeros((n, 9, 6))
    second[:, :6] = re.rows.reshape(n, 6, 6)
    second[:, 6:] = _COUPLES
    if grouped:
        rf = _recip_gather(second, [np.arange(9)], method, tol, [False])
    else:
        rf = _recip(second, method, tol)
    return ee_rows, ee_order, rf.order.reshape(n) - (6 - ee_order)


def _system_of(descriptions: tuple[ScrewDescription, ...], role: Role, tol: float) -> ScrewSystem:
    """The system spanned by described screws (their readable basis, as given)."""
    return ScrewSystem(np.array([d.coords for d in descriptions]).reshape(-1, 6), role, tol)


def rotation_count(dof: npt.ArrayLike, rotations: npt.ArrayLike) -> IntArray:
    """``rotations`` within what a ``dof``-system of twists can have: the rank of its rotation parts is at
    most ``min(3, dof)`` and at least ``dof − 3`` (at most three independent translations).

    The count is a difference of two rank decisions (with and without the three couples); near a
    singularity the two can disagree by one, which would give a motion type such as "6T" or "-1R". The
    clamp keeps ``translations + rotations = dof`` with both in 0..3; such a configuration is flagged
    near-singular by its margins anyway."""
    d = np.asarray(dof, np.int64)
    out: IntArray = np.clip(np.asarray(rotations, np.int64), np.maximum(d - 3, 0), np.minimum(d, 3))
    return out


def motion_type(translations: int, rotations: int) -> str:
    """``"nTmR"`` with the zero part left out, ``"0"`` when rigid (preamble convention)."""
    parts = (f"{translations}T" if translations else "") + (f"{rotations}R" if rotations else "")
    return parts or "0"


def _check(mech: object, method: str, tol: float, space: str, allowed: tuple[str, ...]) -> float:
    if not isinstance(mech, Mechanism):
        raise ValueError(f"mechanism: expected a Mechanism, got {type(mech).__name__}")
    if method not in allowed:
        raise ValueError(f"method: must be one of {', '.join(allowed)}, got {method!r}")
    if space not in _LAMBDA:
        raise ValueError(f"space: must be one of {', '.join(_LAMBDA)}, got {space!r}")
    # the precision of the mechanism's data (an imported file's rounded numbers) floors the tolerance
    t = max(check_analysis_tolerance(tol), mech.precision)
    extent, distance = mech.program.size
    check_geometry_scale(extent, distance, t, f"mechanism {mech.name!r}" if mech.name else "mechanism")
    return t


def cgk_count(mech: Mechanism, space: str = "spatial") -> int:
    """Chebychev-Grübler-Kutzbach count ``λ (n_links − 1 − n_joints) + Σ f_i − c`` (λ = 6; 3 planar/spherical;
    ``c``: freedoms removed by the joint couplings)."""
    lam = _LAMBDA[space]
    return lam * (mech.n_links - 1 - mech.n_joints) + sum(j.dof for j in mech.joints) - mech.coupling_rank


# ---- results -----------------------------------------------------------------------------------
class _Locked:
    """The systems with the actuated joints locked, for one configuration, computed on first use."""

    def __init__(self, mech: Mechanism, q: FloatArray, method: str, tol: float) -> None:
        self.mech, self.q, self.method, self.tol = mech, q, method, tol

    @cached_property
    def raw(self) -> _Raw:
        with _named_failures(self.mech):  # world coordinates: only reported, nothing is built on them
            return _run(self.mech, self.q, self.method, self.tol, points=False, locked=True)

    def leg_rows(self, i: int) -> FloatArray:
        """Leg ``i``'s wrenches reciprocal to its unactuated screws (world coordinates)."""
        out: FloatArray = self.raw.leg_act[0, i, : 6 - int(self.raw.leg_locked_order[0, i])]
        return out

    def actuation(self) -> ActuationAnalysis:
        raw, mech, t = self.raw, self.mech, self.tol
        n_act = int(mech.actuated_indices.size)
        locked = int(raw.locked_order[0])
        wrench_rows = np.concatenate([self.leg_rows(i) for i in range(len(mech.legs))])
        rank = locked if mech.carried else 6 - locked
        decision = _decision(rank, t, raw.locked_kept[0], raw.locked_dropped[0], self.method)
        return ActuationAnalysis(
            n_act,
            locked,
            locked == 0,
            locked > 0 and n_act >= int(raw.ee_order[0]),
            decision,
            raw.locked_twists[0, :locked],
            wrench_rows,
            t,
        )


@dataclass(frozen=True, repr=False)
class LegAnalysis:
    """One leg at one configuration: its twist system, constraint wrench system and actuation wrenches.

    ``freedoms``: joint-space coordinates of the leg; ``idle``: leg motions not seen by the platform.
    Systems are built on first access; descriptions use the readable basis of
    :mod:`storm_core.screws._describe`.
    """

    index: int
    name: str
    freedoms: int
    idle: int
    twist_rows: FloatArray  # (k, 6) generators
    constraint_rows: FloatArray  # (6 - order, 6)
    decision: RankDecision
    tol: float
    points: FloatArray  # (n_joints_of_leg, 3) at q
    locked: _Locked

    def __repr__(self) -> str:
        return (
            f"LegAnalysis({self.name!r}: {self.twist_rows.shape[0]} generators, "
            f"{self.constraint_rows.shape[0]}-system of constraints)"
        )

    @property
    def actuation_rows(self) -> FloatArray:
        """``(6 − locked order, 6)``: wrenches reciprocal to the unactuated screws (computed on demand)."""
        return self.locked.leg_rows(self.index)

    @property
    def ref(self) -> FloatArray:
        """Reference point of the descriptions: the centroid of the leg's joint points at q (``(3,)``)."""
        out: FloatArray = self.points.mean(axis=0)
        return out

    @cached_property
    def twists(self) -> ScrewSystem:
        """The leg twist system (span of its joint screws; sub-loops by intersection)."""
        return ScrewSystem(self.twist_rows[np.any(self.twist_rows != 0, axis=1)], "twist", self.tol)

    @cached_property
    def constraints(self) -> ScrewSystem:
        """The leg constraint wrench system (reciprocal of :attr:`twists`), in the readable basis."""
        return _system_of(self.constraint_descriptions, "wrench", self.tol)

    @cached_property
    def constraint_descriptions(self) -> tuple[ScrewDescription, ...]:
        """Each constraint wrench in words and numbers ("force through … along …", "couple about …")."""
        return describe_system(self.constraint_rows, "wrench", self.ref)

    @cached_property
    def twist_descriptions(self) -> tuple[ScrewDescription, ...]:
        """A readable basis of the leg twist system, described."""
        return describe_system(self.twist_rows, "twist", self.ref)

    @cached_property
    def actuation_descriptions(self) -> tuple[ScrewDescription, ...]:
        """Actuation wrenches (Fig. 8): reciprocal to the leg's unactuated screws, not to the actuated ones
        (a readable basis of that system modulo the constraint system)."""
        return describe_quotient(self.actuation_rows, self.constraint_rows, "wrench", self.ref)

    @cached_property
    def actuation_wrenches(self) -> ScrewSystem:
        """The actuation wrenches as a system (empty when the leg has no actuated joint)."""
        return _system_of(self.actuation_descriptions, "wrench", self.tol)


@dataclass(frozen=True)
class ActuationAnalysis:
    """The mechanism with its actuated joints locked.

    ``locked_dof``: order of the platform (end-effector) twist system left; ``rigid``: it is 0;
    ``singular``: an actuation singularity — at least as many actuated freedoms as the DOF, yet not
    rigid; ``n_actuated``: actuated coordinates; ``decision``: the rank decision with its margin.
    """

    n_actuated: int
    locked_dof: int
    rigid: bool
    singular: bool
    decision: RankDecision
    locked_rows: FloatArray
    wrench_rows: FloatArray
    tol: float

    @cached_property
    def locked_twists(self) -> ScrewSystem:
        """Platform (end-effector) twists left with the actuators locked."""
        return ScrewSystem(self.locked_rows, "twist", self.tol)

    @cached_property
    def wrenches(self) -> ScrewSystem:
        """All legs' actuation wrenches together."""
        return ScrewSystem(self.wrench_rows, "wrench", self.tol)


@dataclass(frozen=True, repr=False)
class Analysis:
    """Mobility and constraint analysis of a mechanism at one configuration (see :func:`analyze`)."""

    mechanism: Mechanism
    q: FloatArray
    method: str
    tol: float
    space: str
    dof: int
    rotations: int
    translations: int
    motion_type: str
    redundant_constraints: int
    mobility: int
    cgk: int
    cgk_disagrees: bool
    platform_decision: RankDecision
    locked: _Locked
    closure_error: float
    plat_rows: FloatArray  # (dof, 6) platform twists (unit screws)
    plat_con_rows: FloatArray  # (C, 6) the leg constraint wrenches, stacked
    parts: _Parts  # per-leg arrays and joint points, made into objects on first access

    @cached_property
    def legs(self) -> tuple[LegAnalysis, ...]:
        """Each leg's systems (built on first access)."""
        return self.parts.legs(self.mechanism, self.method, self.tol, self.locked, self.points)

    @cached_property
    def points(self) -> FloatArray:
        """``(J, 3)``: the joint points at ``q``."""
        return self.parts.world_points(self.mechanism)

    @cached_property
    def _end_effector(self) -> tuple[FloatArray, int, int]:
        if not self.mechanism.carried:
            return self.plat_rows, self.dof, self.rotations
        screws, plat = self.parts.screws[None], self.parts.plat_twists[None]
        rows, order, rot = _end_effector(self.mechanism, screws, plat, self.method, self.tol)
        return self.mechanism.program.world_screws(rows[0]), int(order[0]), int(rot[0])

    @property
    def ee_rows(self) -> FloatArray:
        """End-effector twist generators ``(k, 6)`` (hybrid: platform twists and carried screws)."""
        return self._end_effector[0]

    @property
    def end_effector_dof(self) -> int:
        """Order of the end-effector twist system (the platform's unless hybrid)."""
        return self._end_effector[1]

    @property
    def end_effector_motion_type(self) -> str:
        """Motion type of the end effector ("3T3R", ...)."""
        dof = self._end_effector[1]
        rot = int(rotation_count(dof, self._end_effector[2]))
        return motion_type(dof - rot, rot)

    @property
    def idle_dof(self) -> int:
        """Joint-space freedoms that do not move the end effector (mobility − end-effector DOF)."""
        return self.mobility - self.end_effector_dof

    @property
    def ref(self) -> FloatArray:
        """Reference point of the platform descriptions: the centroid of all joint points at q (``(3,)``)."""
        out: FloatArray = self.points.mean(axis=0)
        return out

    def __repr__(self) -> str:
        return (
            f"Analysis({self.mechanism.name or self.mechanism.topology!r}: DOF {self.dof} "
            f"({self.motion_type}), cgk {self.cgk}, method {self.method!r})"
        )

    def __str__(self) -> str:
        return self.report()

    @cached_property
    def actuation(self) -> ActuationAnalysis:
        """The mechanism with its actuated joints locked (computed on first access)."""
        return self.locked.actuation()

    @cached_property
    def platform_twists(self) -> ScrewSystem:
        """The platform freedom system (reciprocal of the platform constraints), spanned by :attr:`plat_rows`
        (unit screws; translations as translations). The readable basis is
        :attr:`platform_twist_descriptions`."""
        return ScrewSystem.from_rows(self.plat_rows, "twist", self.tol)

    @cached_property
    def platform_constraints(self) -> ScrewSystem:
        """Span of the leg constraint systems: the leg constraint wrenches stacked (:attr:`plat_con_rows`,
        dependent when constraints are redundant). The readable basis is
        :attr:`platform_constraint_descriptions`."""
        return ScrewSystem.from_rows(self.plat_con_rows, "wrench", self.tol)

    @cached_property
    def platform_twist_descriptions(self) -> tuple[ScrewDescription, ...]:
        """The platform freedoms in words and numbers."""
        return describe_system(self.plat_rows, "twist", self.ref)

    @cached_property
    def platform_constraint_descriptions(self) -> tuple[ScrewDescription, ...]:
        """The platform constraint wrenches in words and numbers."""
        return describe_system(self.plat_con_rows, "wrench", self.ref)

    @cached_property
    def end_effector_twists(self) -> ScrewSystem:
        """Hybrid: platform twists spanned with the carried chain's twists; else the platform twists."""
        if not self.mechanism.carried:
            return self.platform_twists
        return _system_of(describe_system(self.ee_rows, "twist", self.ref), "twist", self.tol)

    @property
    def near_singular(self) -> bool:
        """True when the platform or a leg order decision is within a factor 1000 of ``tol``."""
        return self.platform_decision.near_singular or any(leg.decision.near_singular for leg in self.legs)

    @cached_property
    def nearby(self) -> tuple[Analysis, ...]:
        """Analyses at a few nearby closed configurations: seeded random perturbations of ``q``, closed
        again (:func:`storm_core.analysis._singular.nearby_analyses`, the one sampler of every generic-DOF
        answer)."""
        from storm_core.analysis._singular import nearby_analyses

        return nearby_analyses(self)

    @cached_property
    def generic_dof(self) -> int:
        """DOF at nearby closed configurations (:attr:`nearby`): the value most of them give (ties: the
        larger); this DOF when none closes."""
        from storm_core.analysis._singular import most_common

        return most_common(tuple(a.dof for a in self.nearby), self.dof)

    @property
    def constraint_singular(self) -> bool:
        """A constraint singularity: the DOF here differs from the DOF at nearby configurations."""
        return self.dof != self.generic_dof

    def report(self) -> str:
        """A readable text report (per leg constraints, platform freedoms, counts, actuation)."""
        m = self.mechanism
        lines = [
            f"{m.topology} mechanism {m.name!r}: DOF {self.dof} ({self.motion_type}), "
            f"mobility {self.mobility}, idle {self.idle_dof}, "
            f"redundant constraints {self.redundant_constraints}",
            f"CGK ({self.space}) {self.cgk}"
            + (" — disagrees with the screw analysis" if self.cgk_disagrees else " — agrees"),
            f"platform constraints: {self.platform_decision}",
        ]
        for leg in self.legs:
            lines.append(
                f"leg {leg.name}: {leg.twists.order}-system of twists, "
                f"{len(leg.constraint_descriptions)}-system of constraint wrenches"
            )
            if leg.decision.near_singular:  # the margin of its order is close to tol: say so, with tol
                lines.append(f"  NEAR-SINGULAR leg twist system: {leg.decision}")
            lines.extend(f"  constraint: {d.text}" for d in leg.constraint_descriptions)
            lines.extend(f"  actuation:  {d.text}" for d in leg.actuation_descriptions)
        lines.append(f"platform constraints ({len(self.platform_constraint_descriptions)}):")
        lines.extend(f"  {d.text}" for d in self.platform_constraint_descriptions)
        lines.append(f"platform freedoms ({self.dof}):")
        lines.extend(f"  {d.text}" for d in self.platform_twist_descriptions)
        if m.carried:
            lines.append(f"end effector: DOF {self.end_effector_dof} ({self.end_effector_motion_type})")
        a = self.actuation
        state = (
            "rigid"
            if a.rigid
            else f"{a.locked_dof} DOF left" + (" (ACTUATION SINGULARITY)" if a.singular else "")
        )
        lines.append(f"actuators locked ({a.n_actuated} actuated): {state}")
        return "\n".join(lines)


def _decision(order: int, tol: float, kept: float, dropped: float, method: str) -> RankDecision:
    return RankDecision(int(order), tol, float(kept), float(dropped), 1.0, method)


def _q_batch(mech: Mechanism, q: npt.ArrayLike | None, name: str) -> FloatArray:
    if q is None:
        return np.zeros((1, mech.nq))
    arr = as_float_array(q, name)
    if arr.ndim == 1:
        arr = arr[None] if arr.size or not mech.nq else np.zeros((0, mech.nq))  # []: no configuration
    if arr.ndim != 2 or arr.shape[1] != mech.nq:
        raise ValueError(f"{name}: expected shape ({mech.nq},) or (N, {mech.nq}), got {arr.shape}")
    return check_coordinates(arr, name)  # angles (rad) and lengths: beyond 1e9 nothing is meaningful


def analyze(
    mechanism: Mechanism,
    q: npt.ArrayLike | None = None,
    *,
    method: Method = "svd",
    tol: float = DEFAULT_RTOL,
    space: Space = "spatial",
) -> Analysis:
    """Mobility, constraints and actuation of ``mechanism`` at configuration ``q (nq,)`` (default: reference).

    ``method``: how reciprocal systems are computed ("svd", "cofactor" — Algorithm 1 — or "exact", sympy on
    the rationals the coordinates stand for); ``tol``: relative tolerance of every rank decision; ``space``:
    the CGK variant (λ = 6 spatial, 3 planar or spherical). ``q`` must close the loops (see
    :meth:`Mechanism.close`). The result does not depend on ``method``. Legs, descriptions, the locked
    systems and a hybrid's end effector are computed on first access.
    """
    t = _check(mechanism, method, tol, space, ("svd", "cofactor", "exact"))
    qq = _q_batch(mechanism, q, "q")
    if qq.shape[0] != 1:
        raise ValueError(
            f"q: expected one configuration ({mechanism.nq},), got {qq.shape}; use analyze_batch"
        )
    with _named_failures(mechanism):
        return _analyze_one(mechanism, qq, method, t, space)


@contextmanager
def _named_failures(mech: Mechanism) -> Iterator[None]:
    """A LAPACK / kernel failure ("SVD did not converge": non-finite or pathological numbers) as a one-line
    ``ValueError`` naming the mechanism."""
    try:
        yield
    except np.linalg.LinAlgError as exc:
        label = f"mechanism {mech.name!r}" if mech.name else "mechanism"
        raise ValueError(f"{label}: the screw systems cannot be decomposed ({exc}): its numbers are not "
                         "finite or out of range at this configuration") from None


def _analyze_one(mechanism: Mechanism, qq: FloatArray, method: str, t: float, space: str) -> Analysis:
    """:func:`analyze` of the checked arguments."""
    plan = plan_of(mechanism) if method == "svd" else None
    one = single(mechanism, plan, qq[0], t) if plan is not None else None
    if plan is None or one is None:  # methods "cofactor" and "exact"; without the kernel: sub-loops, a
        # length at noise level
        return _analysis_of_run(mechanism, qq, method, t, space)
    if not one.closure <= CLOSURE_TOL:  # NaN too
        _refuse(mechanism, qq[0], one.closure)
    dof = 6 - one.plat_order
    rotations = one.rotations
    idle = sum(one.leg_idle)
    mobility = dof + idle + plan.carried_dof
    cgk = _cgk_cached(mechanism, space)
    return _assembled(mechanism, qq, method, t, space, dof, rotations,
                      sum(6 - o for o in one.leg_order) - one.plat_order, mobility, cgk,
                      RankDecision(one.plat_order, t, one.plat_kept, one.plat_dropped, 1.0, method),
                      one.closure, one.plat_twists, one.plat_con, _SingleParts(mechanism, plan, one))


def _assembled(mechanism: Mechanism, qq: FloatArray, method: str, t: float, space: str, dof: int,
               rotations: int, redundant: int, mobility: int, cgk: int, decision: RankDecision,
               closure: float, twists: FloatArray, constraints: FloatArray, parts: _Parts) -> Analysis:
    """The :class:`Analysis` of one configuration from its numbers (both paths of :func:`analyze`)."""
    rotations = min(max(rotations, dof - 3, 0), dof, 3)  # rotation_count of one configuration
    w = mechanism.program.world_screws  # computed about the program's origin, reported in world coordinates
    return Analysis(
        mechanism, qq[0], method, t, space, dof, rotations, dof - rotations,
        motion_type(dof - rotations, rotations), redundant, mobility, cgk, cgk != mobility, decision,
        _Locked(mechanism, qq, method, t), closure, w(twists), w(constraints), parts,
    )


def _refuse(mech: Mechanism, q: FloatArray, err: float) -> None:
    worst = max(mech.loop_gaps(q), key=lambda g: max(g.distance, g.angle), default=None)
    gap = f"; {worst}" if worst is not None else ""
    raise ValueError(f"q: the loops do not close (error {err:.3e}{gap}); solve them first with "
                     "mechanism.close(q) (storm analyze --close)")


def _cgk_cached(mech: Mechanism, space: str) -> int:
    """:func:`cgk_count`, remembered on the mechanism's program."""
    memo = mech.program.memo
    key = f"cgk:{space}"
    value = memo.get(key)
    if not isinstance(value, int):
        value = memo[key] = cgk_count(mech, space)
    return value


def _analysis_of_run(mechanism: Mechanism, qq: FloatArray, method: str, t: float, space: str) -> Analysis:
    """:func:`analyze` by the reference path (:func:`_run` on the one configuration)."""
    raw = _run(mechanism, qq, method, t, locked=False, ee=False, world=False)
    err = float(raw.closure[0])
    if not err <= CLOSURE_TOL:  # NaN too
        _refuse(mechanism, qq[0], err)
    dof = 6 - int(raw.plat_con_order[0])
    rotations = int(raw.rotations[0])
    mobility = dof + int(raw.leg_idle[0].sum()) + sum(j.dof for j in mechanism.carried)
    con = raw.leg_con[0].reshape(-1, 6)
    return _assembled(mechanism, qq, method, t, space, dof, rotations,
                      int((6 - raw.leg_order[0]).sum()) - int(raw.plat_con_order[0]), mobility,
                      _cgk_cached(mechanism, space),
                      _decision(int(raw.plat_con_order[0]), t, raw.plat_kept[0], raw.plat_dropped[0], method),
                      err, raw.plat_twists[0, :dof], con[np.any(con != 0, axis=1)], _RunParts(raw))


class _Parts:
    """Per-leg arrays and joint points of one analysed configuration, made into objects on request.

    ``screws (K, 6)`` and ``plat_twists (6, 6)`` (first dof rows valid) feed the end-effector systems; they
    and the arrays of :meth:`leg_arrays` and :meth:`points` are in the frame of the mechanism's program
    (:meth:`legs` and :meth:`world_points` map them to world coordinates).
    """

    screws: FloatArray
    plat_twists: FloatArray

    def points(self) -> FloatArray:
        """``(J, 3)``: the joint points (program frame)."""
        raise NotImplementedError

    def world_points(self, mech: Mechanism) -> FloatArray:
        """``(J, 3)``: the joint points in world coordinates."""
        return mech.program.world_points(self.points())

    def leg_arrays(self, i: int) -> tuple[FloatArray, FloatArray, int, float, float, int]:
        """Leg ``i``: twist generators ``(k, 6)``, constraint wrenches ``(6 − order, 6)``, order, the margins
        of its decision and its idle freedoms."""
        raise NotImplementedError

    def legs(
        self, mech: Mechanism, method: str, tol: float, locked: _Locked, points: FloatArray
    ) -> tuple[LegAnalysis, ...]:
        """The :class:`LegAnalysis` of every leg."""
        out = []
        w = mech.program.world_screws
        for i, (leg, plan) in enumerate(zip(mech.legs, mech.leg_plans, strict=True)):
            rows, con, order, kept, dropped, idle = self.leg_arrays(i)
            rows, con = w(rows), w(con)
            freedoms = len(plan.joints) + sum(len(b) for sub in plan.subloops for b in sub)
            out.append(
                LegAnalysis(
                    i,
                    leg.name,
                    freedoms,
                    idle,
                    rows,
                    con,
                    _decision(order, tol, kept, dropped, method),
                    tol,
                    points[list(plan.joint_ids)],
                    locked,
                )
            )
        return tuple(out)


class _RunParts(_Parts):
    """The parts of a reference run (:func:`_run` on one configuration)."""

    def __init__(self, raw: _Raw) -> None:
        self.raw = raw
        self.screws = raw.screws[0]
        self.plat_twists = raw.plat_twists[0]

    def points(self) -> FloatArray:
        out: FloatArray = self.raw.points[0]
        return out

    def leg_arrays(self, i: int) -> tuple[FloatArray, FloatArray, int, float, float, int]:
        raw = self.raw
        rows = raw.leg_rows[0, i]
        order = int(raw.leg_order[0, i])
        return (
            rows[np.any(rows != 0, axis=1)],
            raw.leg_con[0, i, : 6 - order],
            order,
            float(raw.leg_kept[0, i]),
            float(raw.leg_dropped[0, i]),
            int(raw.leg_idle[0, i]),
        )


class _SingleParts(_Parts):
    """The parts of the lean path (:func:`storm_core.analysis._single.single`)."""

    def __init__(self, mech: Mechanism, plan: SinglePlan, one: Single) -> None:
        self.mech, self.plan, self.one = mech, plan, one
        self.screws = one.screws[:-1]
        self.plat_twists = np.zeros((6, 6))
        self.plat_twists[: one.plat_twists.shape[0]] = one.plat_twists

    def points(self) -> FloatArray:
        prog = self.mech.program
        if self.one.poses is None:  # the reference configuration
            out: FloatArray = prog.points
            return out
        return prog.lean_points(self.one.poses)

    def leg_arrays(self, i: int) -> tuple[FloatArray, FloatArray, int, float, float, int]:
        one, plan = self.one, self.plan
        rows = one.screws[plan.leg_index[i]]
        if one.subs is not None and plan.leg_subs[i]:  # the joints, then each sub-loop's twist system
            rows = np.concatenate([rows, *(one.subs[s, : one.sub_order[s]] for s in plan.leg_subs[i])])
        return (
            rows[np.any(rows != 0, axis=1)],
            one.leg_con[i],
            one.leg_order[i],
            one.leg_kept[i],
            one.leg_dropped[i],
            one.leg_idle[i],
        )


#: Configurations per block of :func:`analyze_batch` (arrays of a block stay in cache).
BATCH_CHUNK = 4096


@dataclass(frozen=True)
class _BatchRaw:
    plat_con_order: IntArray
    rotations: IntArray
    leg_order: IntArray
    leg_idle: IntArray
    ee_order: IntArray
    locked_order: IntArray
    plat_kept: FloatArray
    plat_dropped: FloatArray
    leg_kept: FloatArray
    leg_dropped: FloatArray
    closure: FloatArray


@dataclass(frozen=True)
class BatchAnalysis:
    """:func:`analyze` over N configurations of one mechanism (arrays with leading axis N).

    ``dof``, ``rotations``, ``translations``, ``leg_orders (N, L)`` (leg twist orders),
    ``redundant_constraints``, ``mobility``, ``idle_dof``, ``locked_dof``, ``actuation_singular``,
    ``smallest_kept`` / ``largest_dropped`` (margin of the platform constraint order decision),
    ``near_singular`` (any leg or platform decision within a factor 1000 of ``tol``),
    ``closure_error``, ``end_effector_dof``.
    """

    dof: IntArray
    rotations: IntArray
    translations: IntArray
    leg_orders: IntArray
    redundant_constraints: IntArray
    mobility: IntArray
    idle_dof: IntArray
    locked_dof: IntArray
    actuation_singular: BoolArray
    smallest_kept: FloatArray
    largest_dropped: FloatArray
    near_singular: BoolArray
    closure_error: FloatArray
    end_effector_dof: IntArray
    tol: float

    def __len__(self) -> int:
        return int(self.dof.shape[0])

    @property
    def motion_types(self) -> list[str]:
        """Motion type of each configuration ("1T2R", ...)."""
        return [motion_type(int(t), int(r)) for t, r in zip(self.translations, self.rotations, strict=True)]

    @property
    def motion_type_counts(self) -> dict[str, int]:
        """How many configurations have each motion type."""
        return dict(Counter(self.motion_types))

    @property
    def constraint_singular(self) -> BoolArray:
        """Configurations whose DOF differs from the most common DOF of the batch."""
        if self.dof.size == 0:
            return np.zeros(0, bool)
        values, counts = np.unique(self.dof, return_counts=True)
        out: BoolArray = self.dof != values[int(np.argmax(counts))]
        return out


def analyze_batch(
    mechanism: Mechanism,
    qs: npt.ArrayLike,
    *,
    method: Literal["svd", "cofactor"] = "cofactor",
    tol: float = DEFAULT_RTOL,
    space: Space = "spatial",
    actuation: bool = True,
) -> BatchAnalysis:
    """:func:`analyze` for N configurations ``qs (N, nq)`` at once (stacked ``(N, k, 6)`` screw matrices,
    no Python loop over N; the work runs in blocks of ``BATCH_CHUNK`` configurations that stay in cache).

    ``method`` defaults to "cofactor" (Algorithm 1), whose batched kernel is several times faster than
    batched SVDs; the results do not depend on it. ``actuation=False`` skips the locked systems
    (``locked_dof`` and ``actuation_singular`` are then zero / False). Configurations that do not close
    are analysed as given and reported in ``closure_error``."""
    t = _check(mechanism, method, tol, space, ("svd", "cofactor"))
    qq = _q_batch(mechanism, qs, "qs")
    n = qq.shape[0]
    work = qq if n else np.zeros((1, mechanism.nq))  # no configuration: the arrays of one, cut to none
    parts = []
    for a in range(0, work.shape[0], BATCH_CHUNK):  # blocks that stay in cache, not a loop over N
        block = work[a : a + BATCH_CHUNK]
        with _named_failures(mechanism):
            fast = fast_batch(mechanism, block, t, actuation) if method == "cofactor" else None
            # sub-loops, or method "svd": the reference path (the same fields)
            r = fast or _run(mechanism, block, method, t, points=False, locked=actuation, rows=False,
                             world=False)
        parts.append(
            (
                r.plat_con_order,
                r.rotations,
                r.leg_order,
                r.leg_idle,
                r.ee_order,
                r.locked_order,
                r.plat_kept,
                r.plat_dropped,
                r.leg_kept,
                r.leg_dropped,
                r.closure,
            )
        )
    (
        plat_con_order,
        rotations,
        leg_order,
        leg_idle,
        ee_order,
        locked_order,
        plat_kept,
        plat_dropped,
        leg_kept,
        leg_dropped,
        closure,
    ) = (np.concatenate(x)[:n] for x in zip(*parts, strict=True))
    raw = _BatchRaw(
        plat_con_order,
        rotations,
        leg_order,
        leg_idle,
        ee_order,
        locked_order,
        plat_kept,
        plat_dropped,
        leg_kept,
        leg_dropped,
        closure,
    )
    dof = 6 - raw.plat_con_order
    mobility = dof + raw.leg_idle.sum(axis=1) + sum(j.dof for j in mechanism.carried)
    f = NEAR_SINGULAR_FACTOR
    near = (raw.plat_kept < f * t) | (raw.plat_dropped * f > t)
    near |= np.any((raw.leg_kept < f * t) | (raw.leg_dropped * f > t), axis=1)
    n_act = int(mechanism.actuated_indices.size)
    rotations = rotation_count(dof, raw.rotations)
    return BatchAnalysis(
        dof,
        rotations,
        dof - rotations,
        raw.leg_order,
        (6 - raw.leg_order).sum(axis=1) - raw.plat_con_order,
        mobility,
        mobility - raw.ee_order,
        raw.locked_order,
        (raw.locked_order > 0) & (n_act >= raw.ee_order),
        raw.plat_kept,
        raw.plat_dropped,
        near,
        raw.closure,
        raw.ee_order,
        t,
    )
