"""The reference analysis (:func:`_run`): every system of Algorithm 1 for ``N`` configurations at once.

For each leg: the twist system is spanned by its joint screws at ``q`` (a sub-loop contributes the
intersection of its branches' twist systems), the constraint wrench system is its reciprocal. The
platform constraint system is the span of the leg constraint systems and the platform twist system (its
freedoms) is the reciprocal of that (Algorithm 1, line 22). With the actuated joints locked the same
construction, on the unactuated screws only, gives the actuation wrenches (Fig. 8).

Every step works on stacked arrays ``(N, k, 6)`` (:mod:`storm_core.analysis._recip`), so one
configuration and N configurations run the same code and no Python loop runs over N.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from storm_core._validate import FloatArray, IntArray
from storm_core.analysis._recip import _COUPLES, _pad, _recip, _recip_blocks, _recip_gather, _valid_rows
from storm_core.mechanism._kinematics import closure_error
from storm_core.mechanism._mechanism import Mechanism


@dataclass(frozen=True)
class _Raw:
    """Arrays of one analysis run over N configurations (all leading axes N): the one raw result of every
    path (the reference :func:`_run`, the compiled kernel for one configuration; the batch path reads its
    orders and margins: :meth:`summary`). Systems not computed (the locked ones, a hybrid's end effector,
    when not asked for) are zero rows with orders 0 (locked legs: 6)."""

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
    sub_order: IntArray  # (N, S) order of each sub-loop's twist system
    sub_rows: FloatArray  # (N, S, 6, 6) the sub-loops' twist systems (first sub_order rows)

    @classmethod
    def summary(cls, plat_con_order: IntArray, rotations: IntArray, leg_order: IntArray, leg_idle: IntArray,
                ee_order: IntArray, locked_order: IntArray, plat_kept: FloatArray, plat_dropped: FloatArray,
                leg_kept: FloatArray, leg_dropped: FloatArray, closure: FloatArray) -> _Raw:
        """The orders and margins of a run, its systems left empty (size-0 arrays; ``ee_rotations`` and the
        locked margins not computed): what the batch path computes and :func:`analyze_batch` reads."""
        n, n_legs = leg_order.shape
        empty = np.zeros((n, 0, 6))
        legs = np.zeros((n, n_legs, 0, 6))
        return cls(empty, np.zeros((n, 0, 3)), closure, legs, leg_order, legs, leg_kept, leg_dropped,
                   np.full((n, n_legs), 6, np.int64), legs, leg_idle, plat_con_order, empty, plat_kept,
                   plat_dropped, rotations, locked_order, empty, np.full(n, np.inf), np.zeros(n), empty,
                   ee_order, np.zeros(n, np.int64), np.zeros((n, 0), np.int64), np.zeros((n, 0, 6, 6)))


#: The fields of :meth:`_Raw.summary`: what :func:`analyze_batch` reads of a run.
SUMMARY = ("plat_con_order", "rotations", "leg_order", "leg_idle", "ee_order", "locked_order", "plat_kept",
           "plat_dropped", "leg_kept", "leg_dropped", "closure")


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
    to world coordinates, else they stay in that frame."""
    prog = mech.program
    screws, pts, closure = _screws_at(mech, q, points)
    gp = mech.gather_plan
    n_legs = gp.leg_joints.shape[0]
    m = 2 if locked else 1  # free systems, then (if locked) the same with the actuators locked
    ext, sub_order, branch_rank, sub_rows = _subloops(mech, screws, m, method, tol)
    legs = _legs(mech, ext, screws.shape[1], m, method, tol)
    plat = _platform(mech, legs, m, method, tol, rows)
    end = _end_systems(mech, screws, plat, m, method, tol, rows, ee)

    # idle freedoms per leg: joint-space motions that do not move the platform
    idle = (gp.leg_joints + sub_order @ gp.sub_leg + (gp.branch_len - branch_rank) @ gp.branch_leg
            - legs.order)

    w, wp = (prog.world_screws, prog.world_points) if world else (_same, _same)
    return _Raw(
        w(screws),
        wp(pts),
        closure,
        w(legs.rows[:, :n_legs]),
        legs.order,
        w(legs.con),
        legs.kept,
        legs.dropped,
        legs.locked_order,
        w(legs.act),
        idle,
        plat.order[:, 0],
        w(plat.rows[:, 0]),
        plat.kept[:, 0],
        plat.dropped[:, 0],
        plat.order[:, 1] - plat.order[:, 0],
        end.locked_order,
        w(end.locked_twists),
        end.locked_kept,
        end.locked_dropped,
        w(end.rows),
        end.order,
        end.rotations,
        sub_order,
        w(sub_rows),
    )


def _screws_at(mech: Mechanism, q: FloatArray, points: bool) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The joint screws ``(N, K, 6)``, the joint points ``(N, J, 3)`` (none unless ``points``) and the closure
    error ``(N,)`` at ``q (N, nq)``, in the frame of the program."""
    prog = mech.program
    n = q.shape[0]
    if q.any() and not points:  # batches: poses stored by columns
        gc = prog.poses_by_columns(q)
        return prog.screws_by_columns(gc), np.zeros((n, 0, 3)), closure_error(prog.residual_by_columns(gc))
    if q.any() and n == 1:  # one configuration: Program.single (scalar kinematics)
        one, joint_pts, err = prog.single(q[0])
        return one[None], joint_pts[None], np.array([err])
    if q.any():
        g = prog.poses(q)
        return prog.screws_at(g), prog.joint_points(g), closure_error(prog.residual(g))
    # the reference configuration: the screws as given, the loops closed by construction
    return (np.broadcast_to(prog.screws, (n, *prog.screws.shape)),
            np.broadcast_to(prog.points, (n, *prog.points.shape)), np.zeros(n))


def _subloops(
    mech: Mechanism, screws: FloatArray, m: int, method: str, tol: float
) -> tuple[FloatArray, IntArray, IntArray, FloatArray]:
    """The rows the leg systems gather from: the screws, a zero row, each sub-loop's twist system (the
    intersection of its branch twist systems, ``∩_b T_b = reciprocal of span_b(reciprocal T_b)``) and the
    couplings' allowed combinations; with the order of each sub-loop ``(N, S)`` and branch ``(N, B)`` and
    the sub-loops' twist systems ``(N, S, 6, 6)``."""
    gp = mech.gather_plan
    n = screws.shape[0]
    ext = np.concatenate([screws, np.zeros((n, 1, 6))], axis=1)
    ns, nb = gp.sub_leg.shape[0], gp.branch_len.shape[0]
    sub_order = np.zeros((n, ns), np.int64)
    branch_rank = np.zeros((n, nb), np.int64)
    subs = np.zeros((n, ns, 2, 6, 6))
    if ns:
        rb = _recip(ext[:, gp.branches[: m * nb]].reshape(n * m * nb, -1, 6), method, tol)
        branch_rank = rb.order.reshape(n, m * nb)[:, :nb]
        brows = np.zeros((n, 2 * nb * 6 + 1, 6))
        brows[:, : m * nb * 6] = rb.rows.reshape(n, m * nb * 6, 6)
        rs = _recip(brows[:, gp.subs[:: 2 // m]].reshape(n * m * ns, -1, 6), method, tol, loop=True)
        sub_order = (6 - rs.order).reshape(n, m * ns)[:, ::m]  # order of the intersection
        subs[:, :, :m] = rs.rows.reshape(n, ns, m, 6, 6)
        ext = np.concatenate([ext, subs.reshape(n, ns * 12, 6)], axis=1)
    if gp.mix.shape[0]:  # couplings: the allowed combinations of the coupled screws
        ext = np.concatenate([ext, np.einsum("ek,nkd->ned", gp.mix, screws)], axis=1)
    return ext, sub_order, branch_rank, subs[:, :, 0]


@dataclass(frozen=True)
class _LegSystems:
    """The leg systems of a run: twist generators ``rows (N, m L, k, 6)`` (free, then locked), constraint
    wrenches ``con (N, L, 6, 6)`` with ``order``, margins; wrenches reciprocal to the unactuated screws
    ``act (N, L, 6, 6)`` with ``locked_order``."""

    rows: FloatArray
    order: IntArray
    con: FloatArray
    kept: FloatArray
    dropped: FloatArray
    act: FloatArray
    locked_order: IntArray


def _legs(mech: Mechanism, ext: FloatArray, pad: int, m: int, method: str, tol: float) -> _LegSystems:
    """The leg twist systems -> constraint systems (and, locked, the actuation-reciprocal systems); ``pad``:
    the index of the zero row of ``ext``."""
    gp = mech.gather_plan
    n, n_legs = ext.shape[0], gp.leg_joints.shape[0]
    both_legs = ext[:, gp.legs[: m * n_legs]]
    if method == "cofactor":  # each leg system on its own rows (the structural zero row left out)
        rl = _recip_gather(ext, [r[r != pad] for r in gp.legs[: m * n_legs]], method, tol)
    else:
        rl = _recip(both_legs.reshape(n * m * n_legs, -1, 6), method, tol)
    lrows = rl.rows.reshape(n, m * n_legs, 6, 6)
    lorder = rl.order.reshape(n, m * n_legs)
    locked = m == 2
    return _LegSystems(
        both_legs,
        lorder[:, :n_legs],
        lrows[:, :n_legs],
        rl.kept.reshape(n, -1)[:, :n_legs],
        rl.dropped.reshape(n, -1)[:, :n_legs],
        lrows[:, n_legs:] if locked else np.zeros((n, n_legs, 6, 6)),
        lorder[:, n_legs:] if locked else np.full((n, n_legs), 6, np.int64),
    )


@dataclass(frozen=True)
class _PlatformSystems:
    """The platform systems ``(N, m + 1, ...)``: [0] the reciprocal of the span of the leg constraints (the
    platform twists), [1] the same with the three couples (rotations), [2] if locked the reciprocal of the
    legs' actuation-reciprocal systems."""

    rows: FloatArray
    order: IntArray
    kept: FloatArray
    dropped: FloatArray


def _platform(mech: Mechanism, legs: _LegSystems, m: int, method: str, tol: float, rows: bool
              ) -> _PlatformSystems:
    """The platform systems; each leg gives only as many rows as its largest system in the batch has."""
    n = legs.con.shape[0]
    n_legs = legs.con.shape[1]
    con_rows = legs.con.reshape(n, 6 * n_legs, 6)[:, _valid_rows(6 - legs.order.min(axis=0))]
    act_rows = legs.act.reshape(n, 6 * n_legs, 6)[:, _valid_rows(6 - legs.locked_order.min(axis=0))]
    locked = m == 2
    if method == "cofactor":  # one kernel call per system structure (see _recip_gather)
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
    return _PlatformSystems(rp.rows.reshape(n, m + 1, 6, 6), rp.order.reshape(n, m + 1),
                            rp.kept.reshape(n, m + 1), rp.dropped.reshape(n, m + 1))


@dataclass(frozen=True)
class _EndSystems:
    """The end-effector twist generators ``rows``, ``order``, ``rotations`` and the locked end-effector
    (platform) twist system: ``locked_order``, ``locked_twists (N, 6, 6)``, its margins."""

    rows: FloatArray
    order: IntArray
    rotations: IntArray
    locked_order: IntArray
    locked_twists: FloatArray
    locked_kept: FloatArray
    locked_dropped: FloatArray


def _end_systems(mech: Mechanism, screws: FloatArray, plat: _PlatformSystems, m: int, method: str,
                 tol: float, rows: bool, ee: bool) -> _EndSystems:
    """The end-effector systems: a hybrid's platform twists spanned with the carried chain's screws; else the
    platform's."""
    n = screws.shape[0]
    locked = m == 2
    if not (mech.carried and (ee or locked)):
        if locked:
            return _EndSystems(plat.rows[:, 0], 6 - plat.order[:, 0], plat.order[:, 1] - plat.order[:, 0],
                               6 - plat.order[:, 2], plat.rows[:, 2], plat.kept[:, 2], plat.dropped[:, 2])
        return _EndSystems(plat.rows[:, 0], 6 - plat.order[:, 0], plat.order[:, 1] - plat.order[:, 0],
                           np.zeros(n, np.int64), np.zeros((n, 6, 6)), np.full(n, np.inf), np.zeros(n))
    grouped = method == "cofactor"
    prog = mech.program
    n_car = sum(j.dof for j in mech.carried)
    carried_steps = np.arange(prog.n_steps - n_car, prog.n_steps)
    carried_act = np.array([a for j in mech.carried for a in j.actuated], bool)
    ee_rows = np.concatenate([plat.rows[:, 0], screws[:, carried_steps]], axis=1)
    blocks = [ee_rows]
    if locked:
        blocks.append(np.concatenate([plat.rows[:, 2], screws[:, carried_steps[~carried_act]]], axis=1))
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
    locked_order = np.zeros(n, np.int64)
    lk, ld = np.full(n, np.inf), np.zeros(n)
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
    locked_twists = rf.rows.reshape(n, 2, 6, 6)[:, 1] if locked and m2 == 2 else np.zeros((n, 6, 6))
    return _EndSystems(ee_rows, ee_order, ee_rotations, locked_order, locked_twists, lk, ld)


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


