"""The batched analysis with the cofactor kernel, by columns end to end (the default of ``analyze_batch``).

The same systems and decisions as :func:`storm_core.analysis._run._run` with ``method="cofactor"`` and
``rows=False``, computed with less work:

* the screws come from :meth:`Program.column_screws` as ``(K, 6, N)``: every system is a gather of
  rows, every kernel step a contiguous vector operation, and there is no transpose anywhere;
* only the systems whose numbers the batch result reads are computed, and reciprocal screws are
  mapped back to world coordinates only where a later system is built from them (the leg constraint
  and actuation systems; the platform twists of a hybrid);
* the rotation count continues the greedy recursion of the platform constraint system with the three
  couples (adding couples changes neither the centre nor the length scale of the normalization, so the
  first rows take the same decisions as in the constraint system alone);
* with no unactuated joint in the carried chain, the locked end-effector twist system is the locked
  platform twist system, whose order is known from its reciprocal.

Mechanisms with sub-loops go through the reference path.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from storm_core._tolerances import hat_zero
from storm_core._validate import FloatArray, IntArray
from storm_core.analysis._run import _Raw
from storm_core.mechanism._mechanism import Mechanism
from storm_core.screws._kernels import (
    CofactorState,
    NullGroup,
    cofactor_advance,
    cofactor_advance_units,
    cofactor_finish,
)
from storm_core.screws._rank import cross_columns, normalized_columns


@dataclass(frozen=True)
class FastPlan:
    """Row indices (depth order of :class:`storm_core.mechanism._kinematics.ColumnPlan`) of the systems.

    ``legs[l]``, ``locked[l]``: rows of leg ``l``'s screws, all / unactuated only; ``actuated[l]``:
    which of ``legs[l]`` are actuated; ``shared[l]``: all of those are prismatic, so the locked system
    has the normalization of the free one (a screw of infinite pitch adds nothing to the centre or the
    length scale) and shares its kernel steps up to the first actuated screw; ``carried``,
    ``carried_locked``: rows of the carried chain's screws, all / unactuated only.
    """

    legs: tuple[IntArray, ...]
    locked: tuple[IntArray, ...]
    actuated: tuple[tuple[bool, ...], ...]
    shared: tuple[bool, ...]
    carried: IntArray
    carried_locked: IntArray
    leg_joints: IntArray


def batch_plan(mech: Mechanism) -> FastPlan | None:
    """The plan of ``mech`` (remembered on its program: :func:`fast_batch` runs once per block), or None
    when it has sub-loops or couplings (the reference path handles those)."""
    memo = mech.program.memo
    if "fast" not in memo:
        memo["fast"] = _build_plan(mech)
    out = memo["fast"]
    return out if isinstance(out, FastPlan) else None


def _build_plan(mech: Mechanism) -> FastPlan | None:
    if mech.couplings or any(p.subloops for p in mech.leg_plans):  # the reference path takes those
        return None
    row = mech.program.column_plan.row
    legs = tuple(row[np.array(p.joints, np.int64)] for p in mech.leg_plans)
    locked = tuple(
        row[np.array([s for s, a in zip(p.joints, p.joints_actuated, strict=True) if not a], np.int64)]
        for p in mech.leg_plans
    )
    actuated = tuple(tuple(p.joints_actuated) for p in mech.leg_plans)
    ref = mech.program.screws
    shared = tuple(
        bool(np.all(ref[[s for s, a in zip(p.joints, p.joints_actuated, strict=True) if a], :3] == 0.0))
        for p in mech.leg_plans
    )
    k = mech.program.n_steps
    n_car = sum(j.dof for j in mech.carried)
    steps = np.arange(k - n_car, k)
    act = np.array([a for j in mech.carried for a in j.actuated], bool)
    return FastPlan(
        legs, locked, actuated, shared, row[steps], row[steps[~act]], mech.gather_plan.leg_joints
    )


@dataclass
class _Solved:
    """Reciprocal systems of ``M`` systems by columns: ``order``, margins, the kernel's null vectors
    (normalized coordinates, by grade), the normalization and the kernel state (for continuations)."""

    order: IntArray
    kept: FloatArray
    dropped: FloatArray
    groups: list[NullGroup]
    centre: FloatArray
    length: FloatArray
    state: CofactorState
    zero: float  # hat_zero(tol): normalized entries below it are noise

    def count(self) -> int:
        """Rows the system gives to a stack: as many as its largest reciprocal in the batch."""
        return 6 - int(self.order.min()) if self.order.size else 0

    def world(self, out: FloatArray, part: slice | None = None) -> None:
        """The first :meth:`count` reciprocal screws in world coordinates, written by coordinates into
        ``out (6, count, M)`` (``part``: the slice of the kernel's systems that ``out`` holds).

        ``[ŝ; L m̂ + c × ŝ]`` with the normalized entries at noise level zeroed (as
        :func:`storm_core.screws._rank.restored_columns`), not scaled: they only feed further rank decisions,
        which normalize every screw anyway.
        """
        c = out.shape[1]
        if c == 0:
            return
        whole = slice(None) if part is None else part
        m = out.shape[2]
        for group in self.groups:
            g = min(6 - group.grade, c)
            if group.index is None:
                _world_rows(group.null[:g, :, whole], self.centre[:, whole], self.length[whole], out[:, :g],
                            self.zero)
                out[:, g:] = 0.0
                continue
            pos = group.index
            lo, hi = (0, m) if part is None else (part.start, part.stop)
            sel = (pos >= lo) & (pos < hi)
            if not sel.any():
                continue
            idx = pos[sel]
            tmp = np.zeros((6, c, idx.size))
            _world_rows(group.null[:g][:, :, sel], self.centre[:, idx], self.length[idx], tmp[:, :g],
                        self.zero)
            out[:, :, idx - lo] = tmp


def _world_rows(
    null: FloatArray, centre: FloatArray, length: FloatArray, out: FloatArray, zero: float
) -> None:
    """``out (6, c, M) = [ŝ; L m̂ + c × ŝ]`` of the normalized screws ``null (c, 6, M)`` (entries below
    ``zero`` cleared first)."""
    hat = np.where(np.abs(null) < zero, 0.0, null)
    for j in range(3):
        out[j] = hat[:, j]
    for j, m in enumerate(cross_columns(centre, [hat[:, 0], hat[:, 1], hat[:, 2]])):
        np.multiply(hat[:, 3 + j], length, out=out[3 + j])
        out[3 + j] += m


def _solve(cols: FloatArray, tol: float, nulls: bool, track: bool = True, blocks: int = 1) -> _Solved:
    """The cofactor reciprocal of the systems ``cols (6, k, M)`` (by coordinates; normalized, then
    Algorithm 1): the decisions of :func:`storm_core.screws.batch_reciprocal` with ``method="cofactor"``."""
    m = cols.shape[2]
    if cols.shape[1] == 0:  # the 0-system: its reciprocal is everything
        eye = np.broadcast_to(np.eye(6)[:, :, None], (6, 6, m))
        state = CofactorState.start(m)
        zero = np.zeros((3, m))
        return _Solved(
            np.zeros(m, np.int64), np.full(m, np.inf), np.zeros(m), [NullGroup(0, None, eye)], zero,
            np.ones(m), state, hat_zero(tol),
        )
    centre, length, hat = normalized_columns(cols.transpose(1, 0, 2), swap=True)
    state = cofactor_advance(CofactorState.start(m), hat, tol, track)
    groups, order, kept, dropped, _ = cofactor_finish(state, nulls, blocks)
    return _Solved(order, kept, dropped, groups, centre, length, state, hat_zero(tol))


def _solve_legs(
    screws: FloatArray, plan: FastPlan, tol: float, locked: bool
) -> tuple[list[_Part], list[_Part]]:
    """The leg systems (free and, if ``locked``, locked) of ``screws (6, K, N)``.

    Legs of one structure (rows, actuated rows, sharing) go through the kernel side by side
    (``(6, k, g N)``); a shared leg's locked system continues the free system's kernel state from
    before its first actuated screw (see :class:`FastPlan`).
    """
    n = screws.shape[2]
    free: list[_Part | None] = [None] * len(plan.legs)
    lock: list[_Part | None] = [None] * len(plan.legs)
    keys = [
        (rows.size, act, shared and locked and any(act))
        for rows, act, shared in zip(plan.legs, plan.actuated, plan.shared, strict=True)
    ]
    loose: list[tuple[int, IntArray]] = []  # locked systems solved on their own
    for key in dict.fromkeys(keys):
        sel = [i for i, k in enumerate(keys) if k == key]
        g = len(sel)
        k, act, share = key
        idx = np.array([plan.legs[i] for i in sel], np.int64).reshape(g, k)
        cols = screws[:, idx.T].reshape(6, k, g * n)
        if k == 0:
            r = _solve(cols, tol, True)
            rl = r
        else:
            centre, length, hat = normalized_columns(cols.transpose(1, 0, 2), swap=True)
            first = act.index(True) if share else k
            state = cofactor_advance(CofactorState.start(g * n), hat[:first], tol)
            if share:
                branch = cofactor_advance(state.copy(), hat[first:][~np.array(act[first:])], tol, False)
                groups, order, _, _, _ = cofactor_finish(branch, True, g)
                rl = _Solved(order, np.full(g * n, np.inf), np.zeros(g * n), groups, centre, length, branch,
                            hat_zero(tol))
            state = cofactor_advance(state, hat[first:], tol)
            groups, order, kept, dropped, _ = cofactor_finish(state, True, g)
            r = _Solved(order, kept, dropped, groups, centre, length, state, hat_zero(tol))
        for b, i in enumerate(sel):
            part = slice(b * n, (b + 1) * n)
            free[i] = _Part(r, part)
            if share:
                lock[i] = _Part(rl, part)
            elif locked:
                loose.append((i, plan.locked[i]))
    for size in sorted({rows.size for _, rows in loose}):
        same = [(i, rows) for i, rows in loose if rows.size == size]
        g = len(same)
        idx = np.array([rows for _, rows in same], np.int64).reshape(g, size)
        r = _solve(screws[:, idx.T].reshape(6, size, g * n), tol, True, False, g)
        for b, (i, _) in enumerate(same):
            lock[i] = _Part(r, slice(b * n, (b + 1) * n))
    return [f for f in free if f is not None], [x for x in lock if x is not None] if locked else []


@dataclass
class _Part:
    """One system's slice of a shared kernel call."""

    whole: _Solved
    part: slice

    @property
    def order(self) -> IntArray:
        out: IntArray = self.whole.order[self.part]
        return out

    @property
    def kept(self) -> FloatArray:
        out: FloatArray = self.whole.kept[self.part]
        return out

    @property
    def dropped(self) -> FloatArray:
        out: FloatArray = self.whole.dropped[self.part]
        return out

    def count(self) -> int:
        return 6 - int(self.order.min()) if self.order.size else 0

    def world(self, out: FloatArray) -> None:
        self.whole.world(out, self.part)


def _stack(solved: Sequence[_Part | _Solved], n: int, extra: FloatArray | None = None) -> FloatArray:
    """The reciprocal screws of each system (:meth:`_Solved.count` rows each) in world coordinates,
    then the screws ``extra (6, e, N)``, stacked by coordinates ``(6, Σ c + e, N)``."""
    counts = [s.count() for s in solved]
    e = 0 if extra is None else extra.shape[1]
    out = np.empty((6, sum(counts) + e, n))
    at = 0
    for s, c in zip(solved, counts, strict=True):
        s.world(out[:, at : at + c])
        at += c
    if extra is not None:
        out[:, at:] = extra
    return out


def fast_batch(mech: Mechanism, q: FloatArray, tol: float, locked: bool) -> _Raw | None:
    """The orders and margins of ``q (N, nq)`` (cofactor method), as
    :meth:`storm_core.analysis._run._Raw.summary`; None when ``mech`` needs the reference path (sub-loops)."""
    plan = batch_plan(mech)
    if plan is None:
        return None
    n = q.shape[0]
    cs = mech.program.column_screws(q)
    scr = cs.screws
    legs, locked_legs = _solve_legs(scr, plan, tol, locked)
    leg_order = np.stack([s.order for s in legs], axis=1)
    leg_kept = np.stack([s.kept for s in legs], axis=1)
    leg_dropped = np.stack([s.dropped for s in legs], axis=1)

    hybrid = bool(mech.carried)
    plat = _solve(_stack(legs, n), tol, nulls=hybrid)
    plat_order = plat.order
    rotations = cofactor_advance_units(plat.state, (0, 1, 2), tol).order - plat_order
    if hybrid:
        ee_order = _solve(_stack([plat], n, scr[:, plan.carried]), tol, nulls=False, track=False).order
    else:
        ee_order = 6 - plat_order
    locked_order = np.zeros(n, np.int64)
    if locked:
        need = hybrid and plan.carried_locked.size > 0
        act = _solve(_stack(locked_legs, n), tol, nulls=need, track=False)
        if need:
            lrows = _stack([act], n, scr[:, plan.carried_locked])
            locked_order = _solve(lrows, tol, nulls=False, track=False).order
        else:  # the locked (end-effector) twist system is the reciprocal of the actuation stack
            locked_order = 6 - act.order
    return _Raw.summary(
        plat_order,
        rotations,
        leg_order,
        plan.leg_joints - leg_order,
        ee_order,
        locked_order,
        plat.kept,
        plat.dropped,
        leg_kept,
        leg_dropped,
        cs.closure,
    )
