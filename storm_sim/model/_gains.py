"""Joint damping and servo gains of a model, measured on the compiled model at the assembled configuration.

Damping: each joint's own inertia over :data:`DAMPING_TIME`. Servos: the inertia each actuated joint drives
through the closed loops (the other actuators locked) sets ``kp`` for a :data:`SERVO_HZ` natural frequency,
critically damped, stiff enough against the gravity load it holds. A servo's range is the joint's limits,
else the widest band around the assembled value whose ends still close the loops.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np
import numpy.typing as npt

from storm_core import Mechanism
from storm_core.tolerances import CLOSE_SOLVE_TOL, DEFAULT_RTOL
from storm_sim.model._blocks import Arrow, Entries
from storm_sim.model._numbers import _f
from storm_sim.model._plan import _Plan
from storm_sim.model._settings import (
    DAMPING_TIME,
    SERVO_BAND_ANGLE,
    SERVO_BAND_LENGTH,
    SERVO_HZ,
    FloatArray,
    IntArray,
)
from storm_sim.model._sim import _jid

_ANGLE_ELEMENTS = ("R", "H")
#: Relative singular value below which a direction counts as free (the constraint rank decisions).
RANK_TOL = DEFAULT_RTOL
#: An actuated coordinate is rigid (others held) when this fraction of its closure-Jacobian column lies
#: outside the span of the passive columns.
RIGID_TOL = 1e-6
#: An actuated dof counts as held by the others when its unit vector lies this far outside the column
#: space of the actuated rows of the loop motions (squared norm of its projection below 1 − LOCK_TOL).
LOCK_TOL = DEFAULT_RTOL


@dataclass(frozen=True)
class _Gains:
    damping: dict[str, float]
    kp: dict[str, float]
    inertia: dict[str, float]
    load: dict[str, float]
    ranges: dict[str, tuple[float, float]]
    t_max: float
    #: per joint, a damping the servo must overcome (a file's, N m s/rad or N s/m)
    resisted: dict[str, float] = field(default_factory=dict)


def _actuated_joint_names(plan: _Plan) -> list[str]:
    out: list[str] = []
    for m in plan.maps:
        j = m.joint
        if m.kind in ("ball", "connect") or not any(j.actuated):
            continue
        idx, _ = j.elementary()
        out.extend(n for f, n in zip(idx, m.steps, strict=True) if j.actuated[f])
    return out


def _equality_jacobian(model: mujoco.MjModel, data: mujoco.MjData) -> FloatArray:
    """Rows of the constraint Jacobian ``(n_eq_rows, nv)`` of the equality constraints at ``data``."""
    n = int(data.nefc)
    if mujoco.mj_isSparse(model):
        jac = np.zeros((n, model.nv))
        mujoco.mju_sparse2dense(jac, data.efc_J, data.efc_J_rownnz[:n], data.efc_J_rowadr[:n],
                                data.efc_J_colind)
    else:
        jac = np.array(data.efc_J[: n * model.nv]).reshape(n, model.nv)
    keep = np.asarray(data.efc_type[:n]) == int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)
    out: FloatArray = jac[keep]
    return out


def _equality_entries(model: mujoco.MjModel, data: mujoco.MjData) -> Entries:
    """The equality rows of the constraint Jacobian at ``data`` as entries (:func:`_equality_jacobian`
    without its dense ``(rows, nv)`` array: MuJoCo's sparse rows when the model has them)."""
    n = int(data.nefc)
    keep = np.asarray(data.efc_type[:n]) == int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)
    renumber = np.cumsum(keep) - 1
    if mujoco.mj_isSparse(model):
        nnz = np.asarray(data.efc_J_rownnz[:n], np.int64)
        adr = np.asarray(data.efc_J_rowadr[:n], np.int64)
        row = np.repeat(np.arange(n), nnz)
        at = np.repeat(adr - np.concatenate([[0], np.cumsum(nnz)[:-1]]), nnz) + np.arange(int(nnz.sum()))
        col = np.asarray(data.efc_J_colind, np.int64)[at]
        val = np.asarray(data.efc_J, float)[at]
    else:
        dense = np.asarray(data.efc_J[: n * model.nv]).reshape(n, model.nv)
        row, col = np.nonzero(dense)
        val = dense[row, col]
    sel = keep[row]
    return Entries(renumber[row[sel]], col[sel], val[sel], int(keep.sum()), int(model.nv))


def _mass_diagonal(model: mujoco.MjModel, data: mujoco.MjData) -> FloatArray:
    """The diagonal of the joint-space inertia: the last entry of each row of MuJoCo's lower-triangular
    sparse ``M`` (``mj_fullM`` would fill an ``(nv, nv)`` array)."""
    last = np.asarray(model.M_rowadr, np.int64) + np.asarray(model.M_rownnz, np.int64) - 1
    out: FloatArray = np.asarray(data.M, float)[last]
    return out


def _loop_motions(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[FloatArray, float]:
    """Orthonormal closed-loop motions ``(nv, r)`` (the null space of the equality Jacobian, leg by leg:
    :class:`storm_sim.model._blocks.Arrow`, each dof's leg the root body under the world), and the rank
    tolerance used (:data:`RANK_TOL` times ``max(|J|₂, 1)``)."""
    jeq = _equality_entries(model, data)
    tol = RANK_TOL * max(jeq.spectral_norm(), 1.0)
    if not jeq.n_rows:
        return np.eye(model.nv), tol
    roots = np.asarray(model.body_rootid, np.int64)[np.asarray(model.dof_bodyid, np.int64)]
    return Arrow.of(jeq, roots).null_space(tol), tol


def _unit_motions(rows: FloatArray, mass: FloatArray, tol: float) -> list[FloatArray | None]:
    """Per actuated dof ``n`` (row ``n`` of ``rows (n_act, r)``: its speed in each loop motion), the loop
    motion of least kinetic energy (``mass (r, r)``) at unit speed of ``n`` with the others held, or
    ``None`` when holding the others holds ``n`` too (its row depends on theirs: redundant actuation).

    One decomposition for all: ``rows = U S Vᵀ``; row ``n`` is independent when ``e_n`` lies in the
    column space (``|U[n, :rank]| = 1``), and then ``d = pinv(rows) e_n`` moves ``n`` alone; the null space
    ``Z`` of ``rows`` moves none, so the least-energy motion is ``d − Z (Zᵀ M Z)⁻¹ Zᵀ M d``.
    """
    n_act, r = rows.shape
    if n_act == 0 or r == 0:
        return [None] * n_act
    # thin U (an (n_act, n_act) one would grow with the square of the legs); V whole: n_act >= r gives it
    u, sv, vt = np.linalg.svd(rows, full_matrices=n_act < r)
    rank = int(np.sum(sv > tol))
    z = vt[rank:].T
    to_null = np.linalg.solve(z.T @ mass @ z, z.T @ mass) if z.shape[1] else np.zeros((0, r))
    out: list[FloatArray | None] = []
    for k in range(n_act):
        un = u[k, :rank]
        if float(un @ un) < 1.0 - LOCK_TOL:
            out.append(None)
            continue
        d = vt[:rank].T @ (un / sv[:rank])
        out.append(d - z @ (to_null @ d))
    return out


def _measure_gains(model: mujoco.MjModel, data: mujoco.MjData, actuated: Sequence[str]) -> _Gains:
    """Joint damping from each joint's own inertia; for each actuated joint the inertia and the gravity
    load it sees through the closed loops with the other actuators locked.

    Closed-loop motions are the null space ``L`` of the equality Jacobian (:func:`_loop_motions`); of those
    with the other actuators held, the least kinetic-energy motion at unit speed of the actuated dof
    (:func:`_unit_motions`, one decomposition for all actuators) has the inertia the servo drives, and
    feels the generalized gravity force along it. A dof the others hold gets its own inertia, no load.
    """
    diag = _mass_diagonal(model, data)
    damping: dict[str, float] = {}
    own: dict[str, float] = {}
    for jid in range(model.njnt):
        jname = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, jid)
        dof = int(model.jnt_dofadr[jid])
        ndof = 3 if int(model.jnt_type[jid]) == int(mujoco.mjtJoint.mjJNT_BALL) else 1
        own[jname] = float(diag[dof:dof + ndof].mean())
        damping[jname] = own[jname] / DAMPING_TIME
    loops, tol = _loop_motions(model, data)  # (nv, r)
    columns = np.ascontiguousarray(loops.T)
    moved = np.zeros_like(columns)
    for k in range(columns.shape[0]):  # M L, a column at a time through MuJoCo's sparse M
        mujoco.mj_mulM(model, data, moved[k], columns[k])
    mass = columns @ moved.T
    bias = loops.T @ np.asarray(data.qfrc_bias)
    dofs = [int(model.jnt_dofadr[_jid(model, n)]) for n in actuated]
    kp: dict[str, float] = {}
    inertia: dict[str, float] = {}
    load: dict[str, float] = {}
    omega = 2 * math.pi * SERVO_HZ
    for n, motion in zip(actuated, _unit_motions(loops[dofs], mass, tol), strict=True):
        i_eff, tau = own[n], 0.0
        if motion is not None:
            i_eff = float(motion @ mass @ motion)
            tau = abs(float(motion @ bias))
        inertia[n] = i_eff
        kp[n] = i_eff * omega**2
        load[n] = tau
    total = float(model.body_mass.sum())
    return _Gains(damping, kp, inertia, load, {}, 2.0 * total * 9.81)


def _servo_gains(gains: _Gains, name: str, timestep: float) -> tuple[float, float, float]:
    """``kp``, critically damped ``kv`` and the force limit of the position servo of joint ``name``."""
    lo, hi = gains.ranges[name]
    # stiff enough that the gravity load sags the servo by at most a twentieth of its range, and that a
    # heavily damped joint (a file's damping) still follows at SERVO_HZ (the slow pole kp / damping),
    # soft enough to stay well inside the explicit stability limit of the time step
    kp = max(gains.kp[name], 20.0 * gains.load[name] / max(hi - lo, 1e-9),
             2 * math.pi * SERVO_HZ * gains.resisted.get(name, 0.0))
    kp = min(kp, gains.inertia[name] * (0.25 / timestep) ** 2)
    fmax = max(2.0 * kp * (hi - lo), 3.0 * gains.load[name])
    return kp, 2.0 * math.sqrt(kp * gains.inertia[name]), fmax


def servo_attributes(gains: _Gains, name: str, timestep: float) -> dict[str, str]:
    """The MJCF ``<position>`` attributes of the servo of joint ``name`` (:func:`_servo_gains`)."""
    lo, hi = gains.ranges[name]
    kp, kv, fmax = _servo_gains(gains, name, timestep)
    return {"name": name, "joint": name, "kp": _f(kp, 4), "kv": _f(kv, 4), "ctrlrange": f"{_f(lo)} {_f(hi)}",
            "forcerange": f"{_f(-fmax, 4)} {_f(fmax, 4)}"}


def _coordinate_legs(mech: Mechanism) -> IntArray:
    """The leg of each coordinate (the carried chain: the first leg's, which carries the platform)."""
    leg = {j.name: i for i, lg in enumerate(mech.legs) for j in lg.joints}
    return np.array([leg.get(c.joint, 0) for c in mech.coordinates], np.int64)


def _closure_entries(mech: Mechanism, q0: FloatArray) -> Entries:
    """The closure Jacobian at ``q0`` as entries (``Program.linearize_terms``: rows ``6 p + i`` of closure
    ``p``, no dense ``(rows, nq)`` array)."""
    prog = mech.program
    _, vals = prog.linearize_terms(prog.poses(q0[None, :]))
    p, k, _ = prog.closure_terms.T
    row = (6 * p[:, None] + np.arange(6)[None, :]).ravel()
    col = np.repeat(prog.coord[k], 6)
    return Entries(row, col, np.asarray(vals[0], float).ravel(), 6 * prog.closures.shape[0], mech.nq)


def _rigid_coordinates(mech: Mechanism, q0: FloatArray) -> set[int]:
    """Actuated coordinates that cannot move even to first order with the other actuated ones held: their
    column of the closure Jacobian at ``q0`` is not in the span of the passive columns (by more than
    :data:`RIGID_TOL` of its norm; singular values up to :data:`RANK_TOL` times the passive columns' norm
    count as zero). Infinitesimal rigidity implies rigidity, so no band around ``q0`` closes for them (a
    redundantly actuated mechanism: every actuator). Leg by leg (:meth:`Arrow.outside_span`): linear in
    the legs."""
    act = np.asarray(mech.actuated_indices, np.int64)
    if mech.program.closures.shape[0] == 0 or act.size == 0:
        return set()
    jac = _closure_entries(mech, q0)
    passive = ~np.isin(jac.col, act)
    scale = Entries(jac.row[passive], jac.col[passive], jac.value[passive], jac.n_rows, jac.n_cols)
    off, norm = Arrow.of(jac, _coordinate_legs(mech)).outside_span(act, RANK_TOL * scale.spectral_norm())
    rigid = off > RIGID_TOL * np.maximum(norm, 1e-300)
    return {int(c) for c, r in zip(act, rigid, strict=True) if r}


def _servo_ranges(plan: _Plan, q0: FloatArray, size: float) -> dict[str, tuple[float, float]]:
    """Control range per actuated MuJoCo joint: the joint's limits when finite, else the widest band
    ``value ± band / 2**k`` (``k`` = 0 … 6; band ``SERVO_BAND_ANGLE`` rad or ``SERVO_BAND_LENGTH · size``)
    whose two ends close the loops with the other actuated coordinates held (``mechanism.close``, one
    batched solve), so that random set points stay reachable; a mechanism that only moves
    infinitesimally gets the narrowest band, and so does an actuator that cannot move with the others
    held (:func:`_rigid_coordinates`: no solve, so a redundantly actuated mechanism of many legs costs
    one decomposition, not a solve per actuator)."""
    mech = plan.mech
    rows: list[tuple[str, int, float, float, float]] = []  # name, coordinate, band, lo, hi (limits)
    for m in plan.maps:
        j = m.joint
        if m.kind in ("ball", "connect") or not any(j.actuated):
            continue
        idx, _ = j.elementary()
        for f, n in zip(idx, m.steps, strict=True):
            if j.actuated[f]:
                lo, hi = (float(x) for x in j.limits[f])
                band = SERVO_BAND_ANGLE if j.freedoms[f] in _ANGLE_ELEMENTS else SERVO_BAND_LENGTH * size
                rows.append((n, mech.index(j.name, f), band, lo, hi))
    out = {n: (lo, hi) for n, _, _, lo, hi in rows if math.isfinite(lo) and math.isfinite(hi)}
    free = [r for r in rows if r[0] not in out]
    scales = 0.5 ** np.arange(7)
    rigid = _rigid_coordinates(mech, q0) if free else set()
    tried = [r for r in free if r[1] not in rigid]
    ok: npt.NDArray[np.bool_] = np.zeros((len(tried), scales.size), bool)
    if tried:
        trial = np.tile(q0, (len(tried), scales.size, 2, 1))
        for i, (_, c, band, _, _) in enumerate(tried):
            trial[i, :, 0, c] -= band * scales
            trial[i, :, 1, c] += band * scales
        ok = np.all(np.asarray(mech.close(trial, tol=CLOSE_SOLVE_TOL, max_iter=50).converged), axis=2)
    closes = {r[0]: np.flatnonzero(ok[i]) for i, r in enumerate(tried)}
    for n, c, band, _, _ in free:
        good = closes.get(n, np.zeros(0, np.int64))
        half = band * float(scales[good[0]] if good.size else scales[-1])
        out[n] = (float(q0[c]) - half, float(q0[c]) + half)
    return out


def _per_mj_joint(plan: _Plan, values: dict[str, float]) -> dict[str, float]:
    """A file's value per mechanism joint (damping, armature) on every MuJoCo joint that carries it."""
    out: dict[str, float] = {}
    for m in plan.maps:
        d = values.get(m.joint.name)
        if d is None:
            continue
        for name in (*m.steps, *(n for n in m.slides if n)):
            out[name] = float(d)
    return out


