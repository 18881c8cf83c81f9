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

from storm_sim.model._numbers import _f
from storm_sim.model._plan import _Plan
from storm_sim.model._settings import (
    DAMPING_TIME,
    SERVO_BAND_ANGLE,
    SERVO_BAND_LENGTH,
    SERVO_HZ,
    FloatArray,
)
from storm_sim.model._sim import _jid

_ANGLE_ELEMENTS = ("R", "H")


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


def _measure_gains(model: mujoco.MjModel, data: mujoco.MjData, actuated: Sequence[str]) -> _Gains:
    """Joint damping from each joint's own inertia; for each actuated joint the inertia and the gravity
    load it sees through the closed loops with the other actuators locked.

    Closed-loop motions are the null space ``N`` of the equality Jacobian and the locked actuators;
    with ``g`` the row of ``N`` of the actuated dof, the least kinetic-energy motion of unit speed has
    inertia ``1 / (g K⁻¹ gᵀ)`` (``K = Nᵀ M N``) and feels the generalized gravity force along it.
    """
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    diag = np.diag(full)
    damping: dict[str, float] = {}
    own: dict[str, float] = {}
    for jid in range(model.njnt):
        jname = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, jid)
        dof = int(model.jnt_dofadr[jid])
        ndof = 3 if int(model.jnt_type[jid]) == int(mujoco.mjtJoint.mjJNT_BALL) else 1
        own[jname] = float(diag[dof:dof + ndof].mean())
        damping[jname] = own[jname] / DAMPING_TIME
    jeq = _equality_jacobian(model, data)
    dofs = {n: int(model.jnt_dofadr[_jid(model, n)]) for n in actuated}
    kp: dict[str, float] = {}
    inertia: dict[str, float] = {}
    load: dict[str, float] = {}
    omega = 2 * math.pi * SERVO_HZ
    for n, v in dofs.items():
        lock = np.zeros((len(dofs) - 1, model.nv))
        for r, w in enumerate(w for o, w in dofs.items() if o != n):
            lock[r, w] = 1.0
        a = np.vstack([jeq, lock])
        if a.shape[0]:
            _, sv, vt = np.linalg.svd(a)
            rank = int(np.sum(sv > 1e-9 * max(float(sv[0]), 1e-300))) if sv.size else 0
            basis = vt[rank:].T
        else:
            basis = np.eye(model.nv)
        g = basis[v]
        i_eff, tau = own[n], 0.0
        if basis.shape[1] and float(np.linalg.norm(g)) > 1e-12:
            k = basis.T @ full @ basis
            c = np.linalg.solve(k, g)
            i_eff = 1.0 / float(g @ c)
            motion = basis @ (c * i_eff)  # unit speed of dof v
            tau = abs(float(motion @ data.qfrc_bias))
        inertia[n] = i_eff
        kp[n] = i_eff * omega**2
        load[n] = tau
    mass = float(model.body_mass.sum())
    return _Gains(damping, kp, inertia, load, {}, 2.0 * mass * 9.81)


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


def _servo_ranges(plan: _Plan, q0: FloatArray, size: float) -> dict[str, tuple[float, float]]:
    """Control range per actuated MuJoCo joint: the joint's limits when finite, else the widest band
    ``value ± band / 2**k`` (``k`` = 0 … 6; band ``SERVO_BAND_ANGLE`` rad or ``SERVO_BAND_LENGTH · size``)
    whose two ends close the loops with the other actuated coordinates held (``mechanism.close``, one
    batched solve), so that random set points stay reachable; a mechanism that only moves
    infinitesimally gets the narrowest band."""
    mech = plan.mech
    rows: list[tuple[str, int, float, float, float]] = []  # name, coordinate, value, lo, hi (limits)
    for m in plan.maps:
        j = m.joint
        if m.kind in ("ball", "connect") or not any(j.actuated):
            continue
        idx, _ = j.elementary()
        for f, n in zip(idx, m.steps, strict=True):
            if j.actuated[f]:
                lo, hi = (float(x) for x in j.limits[f])
                c = mech.index(j.name, f)
                band = SERVO_BAND_ANGLE if j.freedoms[f] in _ANGLE_ELEMENTS else SERVO_BAND_LENGTH * size
                rows.append((n, c, band, lo, hi))
    out: dict[str, tuple[float, float]] = {}
    free = [r for r in rows if not (math.isfinite(r[3]) and math.isfinite(r[4]))]
    for n, _, _, lo, hi in rows:
        if math.isfinite(lo) and math.isfinite(hi):
            out[n] = (lo, hi)
    if not free:
        return out
    scales = 0.5 ** np.arange(7)
    trial = np.tile(q0, (len(free), scales.size, 2, 1))
    for i, (_, c, band, _, _) in enumerate(free):
        trial[i, :, 0, c] -= band * scales
        trial[i, :, 1, c] += band * scales
    converged: npt.NDArray[np.bool_] = np.asarray(mech.close(trial, tol=1e-10, max_iter=50).converged)
    ok: npt.NDArray[np.bool_] = np.all(converged, axis=2)
    for i, (n, c, band, _, _) in enumerate(free):
        good = np.flatnonzero(ok[i])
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


