"""Motion pattern (issue 4): drive a mechanism along a path of its actuated coordinates, kinematically and
in simulation, and report its DOF along the path with the places where it changes (STORM Sec. III-B, Fig. 6).

Kinematics: continuation along the path (:meth:`storm_core.Mechanism.close` from the previous
configuration, holding the actuated coordinates), then one batched analysis
(:func:`storm_core.analyze_batch`) of every configuration reached. A path whose loops stop closing
(the mechanism locks, or is mobile to first order only) ends where the continuation failed.

Simulation: the position servos of the actuated joints follow the path (their control range widened to
the path's; the model is otherwise :func:`storm_sim.build_sim`'s), stepped by ``mujoco.rollout`` from the
assembled keyframe with gravity; at each path point the simulated state is read
(:class:`storm_sim.validation._windows.CoordinateReader`), projected onto the nearest closed configuration
and analysed
in one batch. The mechanism *follows* the path when its actuated coordinates stay within
``follow_tol`` of the commands (a fraction of the path's range) while the loop gaps stay small.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt
from mujoco import rollout

from storm_core import Mechanism, analyze_batch
from storm_core.tolerances import CLOSE_SOLVE_TOL
from storm_sim.model._mjcf import SimMechanism, build_sim
from storm_sim.validation._motion import _CTRL_XFRC, _FULL, mechanism_scale
from storm_sim.validation._windows import CoordinateReader

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

#: The simulated mechanism follows the path when, after holding the last point for ``settle`` seconds,
#: every actuated coordinate is within this fraction of the path's range of its command (and the servo
#: lag never exceeded ``LAG_TOL``).
FOLLOW_TOL = 0.1
LAG_TOL = 0.5
#: Loop gap (fraction of the model size) above which a simulated state no longer counts as assembled.
PATTERN_GAP_TOL = 1e-3


@dataclass(frozen=True)
class MotionPattern:
    """A mechanism driven along ``path (N, n_act)`` (actuated coordinates, in coordinate order).

    Kinematics: ``q (N, nq)`` the closed configurations reached by continuation (NaN beyond ``reached``),
    ``closure (N,)`` their closure error, ``dof (N,)`` and ``motion_types`` (−1 / "" where not reached),
    ``changes``: ``(i, dof before, dof after)`` where the DOF changes between path points ``i − 1`` and
    ``i``; ``near_singular (N,)``: the analysis' rank decisions there are within a factor 1000 of their
    tolerance (a DOF change nearby; singular configurations are met exactly only by luck). Simulation
    (empty arrays when not simulated): ``sim_actuated (N, n_act)`` the actuated coordinates reached,
    ``sim_dof (N,)`` the DOF analysed at the projected simulated states, ``gap (N,)`` the largest loop
    gap (m), ``tracking (N,)`` the largest actuated error as a fraction of the path's range (servo lag
    included), ``final_error`` that error after holding the last point, ``times (N,)`` the simulated
    time of each path point.
    """

    mechanism: Mechanism
    path: FloatArray
    q: FloatArray
    closure: FloatArray
    reached: int
    dof: IntArray
    motion_types: tuple[str, ...]
    changes: tuple[tuple[int, int, int], ...]
    near_singular: npt.NDArray[np.bool_]
    times: FloatArray
    sim_actuated: FloatArray
    sim_dof: IntArray
    gap: FloatArray
    tracking: FloatArray
    final_error: float = math.inf
    follow_tol: float = FOLLOW_TOL
    length: float = 1.0

    @property
    def n_points(self) -> int:
        return int(self.path.shape[0])

    @property
    def follows(self) -> bool:
        """The kinematics closes the loops at every path point."""
        return self.reached == self.n_points

    @property
    def simulated(self) -> bool:
        return bool(self.sim_actuated.shape[0] > 0)

    @property
    def sim_follows(self) -> bool:
        """The simulation tracks the whole path: the actuated coordinates end within ``follow_tol`` of the
        range of the last point, the servo lag stays below ``LAG_TOL`` and the loop gaps below
        ``PATTERN_GAP_TOL · L``."""
        return (self.simulated and self.final_error <= self.follow_tol
                and bool(np.all(self.tracking <= LAG_TOL))
                and bool(np.all(self.gap <= PATTERN_GAP_TOL * self.length)))

    @property
    def sim_changes(self) -> tuple[tuple[int, int, int], ...]:
        """DOF changes along the simulated path (as :attr:`changes`)."""
        return _changes(self.sim_dof)

    def report(self) -> str:
        """The DOF along the path, its changes, and what the simulation did."""
        name = self.mechanism.name or "mechanism"
        n = self.n_points
        lines = [f"{name}: motion pattern over {n} path points"]
        if self.follows:
            lines.append("  kinematics: the loops close along the whole path")
        else:
            lines.append(f"  kinematics: the loops stop closing after point {self.reached} of {n} "
                         f"(closure error {float(np.nanmax(self.closure)):.2e}): the mechanism locks")
        if self.reached:
            values, counts = np.unique(self.dof[: self.reached], return_counts=True)
            lines.append("  DOF along the path: " + ", ".join(f"{int(v)} at {int(c)} points"
                                                              for v, c in zip(values, counts, strict=True)))
        lines.extend(f"  DOF changes {b} -> {a} at point {i}" for i, b, a in self.changes)
        near = np.flatnonzero(self.near_singular)
        if near.size:
            lines.append("  near a singularity (rank decision within 1000x its tolerance) at point(s) "
                         + ", ".join(str(int(i)) for i in near))
        if self.simulated:
            state = "follows the path" if self.sim_follows else "does NOT follow the path"
            lines.append(f"  simulation: {state} (actuated error {self.final_error:.3f} of the range at the "
                         f"end, {float(np.max(self.tracking)):.3f} at most on the way; largest loop gap "
                         f"{float(np.max(self.gap)):.2e} m)")
            values, counts = np.unique(self.sim_dof, return_counts=True)
            lines.append("  DOF at the simulated states: " + ", ".join(
                f"{int(v)} at {int(c)} points" for v, c in zip(values, counts, strict=True)))
        return "\n".join(lines)


def _changes(dof: IntArray) -> tuple[tuple[int, int, int], ...]:
    d = np.asarray(dof)
    where = np.flatnonzero((d[1:] != d[:-1]) & (d[1:] >= 0) & (d[:-1] >= 0)) + 1
    return tuple((int(i), int(d[i - 1]), int(d[i])) for i in where)


def sweep_path(mechanism: Mechanism, q0: npt.ArrayLike, lower: npt.ArrayLike, upper: npt.ArrayLike,
               samples: int = 41) -> FloatArray:
    """``(samples, n_act)``: the actuated coordinates from their values in ``q0`` down to ``lower``, then up
    to ``upper`` (one straight segment each, so a continuation starts at ``q0``)."""
    act = mechanism.actuated_indices
    start = np.asarray(q0, dtype=float)[act]
    lo = np.broadcast_to(np.asarray(lower, dtype=float), start.shape)
    hi = np.broadcast_to(np.asarray(upper, dtype=float), start.shape)
    n1 = max(2, samples // 4)
    n2 = max(2, samples - n1 + 1)
    a = start + np.linspace(0.0, 1.0, n1)[:, None] * (lo - start)
    b = lo + np.linspace(0.0, 1.0, n2)[:, None] * (hi - lo)
    out: FloatArray = np.concatenate([a, b[1:]])
    return out


def follow_path(mechanism: Mechanism, path: npt.ArrayLike, q0: npt.ArrayLike | None = None, *,
                tol: float = CLOSE_SOLVE_TOL) -> tuple[FloatArray, FloatArray, int]:
    """Continuation along ``path (N, n_act)``: ``(q (N, nq) with NaN rows beyond the last point reached,
    closure error (N,), number of points reached)`` (:meth:`storm_core.Mechanism.follow`, stopping instead
    of raising where the loops no longer close)."""
    p = np.asarray(path, dtype=float)
    act = mechanism.actuated_indices
    q = np.zeros(mechanism.nq) if q0 is None else np.array(q0, dtype=float)
    out = np.full((p.shape[0], mechanism.nq), np.nan)
    err = np.full(p.shape[0], np.nan)
    for i in range(p.shape[0]):  # sequential by nature: each point starts from the previous one
        q[act] = p[i]
        res = mechanism.close(q, tol=tol, max_iter=100)
        err[i] = float(res.error)
        if not bool(res.converged):
            return out, err, i
        q = np.array(res.q)
        out[i] = q
    return out, err, p.shape[0]


def motion_pattern(target: Mechanism | SimMechanism, path: npt.ArrayLike | None = None, *, samples: int = 41,
                   seconds: float = 4.0, settle: float = 0.5, simulate: bool = True,
                   follow_tol: float = FOLLOW_TOL) -> MotionPattern:
    """The motion pattern of ``target`` along ``path (N, n_act)`` (default: :func:`sweep_path` through the
    servo ranges of :func:`storm_sim.build_sim`, i.e. the joint limits or the band that closes), with the
    simulation when ``simulate``: the servos follow the path over ``seconds`` after holding its first point
    for ``settle`` seconds."""
    sim = target if isinstance(target, SimMechanism) else build_sim(target)
    mech = sim.mechanism
    act = mech.actuated_indices
    if act.size == 0:
        raise ValueError(f"mechanism {mech.name!r}: no actuated joint to drive along a path")
    model = sim.model
    servo = [i for i, a in enumerate(sim.actuators) if a not in sim.tendons]
    if path is None:
        rng = model.actuator_ctrlrange[servo]
        p = sweep_path(mech, sim.q0, rng[:, 0], rng[:, 1], samples)
    else:
        p = np.asarray(path, dtype=float)
        if p.ndim != 2 or p.shape[1] != act.size:
            raise ValueError(f"path: expected shape (N, {act.size}) (one column per actuated coordinate), "
                             f"got {p.shape}")
    q, err, reached = follow_path(mech, p, sim.q0)
    dof = np.full(p.shape[0], -1, np.int64)
    types = [""] * p.shape[0]
    near = np.zeros(p.shape[0], bool)
    if reached:
        batch = analyze_batch(mech, q[:reached], actuation=False)
        dof[:reached] = batch.dof
        types[:reached] = batch.motion_types
        near[:reached] = batch.near_singular
    scale = mechanism_scale(sim)
    empty = np.zeros((0,))
    times, sim_act, gap, tracking = empty, np.zeros((0, act.size)), empty, empty
    sim_dof, final = np.zeros(0, np.int64), math.inf
    if simulate:
        times, sim_act, sim_dof, gap, tracking, final = _simulate_path(sim, p, servo, seconds, settle)
    return MotionPattern(mech, p, q, err, reached, dof, tuple(types), _changes(dof), near, times, sim_act,
                         sim_dof, gap, tracking, final, follow_tol, scale.length)


def _simulate_path(sim: SimMechanism, path: FloatArray, servo: list[int], seconds: float, settle: float
                   ) -> tuple[FloatArray, FloatArray, IntArray, FloatArray, FloatArray, float]:
    mech = sim.mechanism
    model = mujoco.MjModel.from_xml_string(sim.xml)
    dt = float(model.opt.timestep)
    lo, hi = path.min(axis=0), path.max(axis=0)
    rng = model.actuator_ctrlrange[servo]
    model.actuator_ctrlrange[servo, 0] = np.minimum(rng[:, 0], lo)
    model.actuator_ctrlrange[servo, 1] = np.maximum(rng[:, 1], hi)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    n_hold = int(round(settle / dt))
    n_move = max(path.shape[0], int(round(seconds / dt)))
    steps = n_hold + n_move + n_hold
    s = np.linspace(0.0, path.shape[0] - 1.0, n_move)
    k = np.clip(np.floor(s).astype(np.int64), 0, max(path.shape[0] - 2, 0))
    frac = (s - k)[:, None]
    cmd = path[k] * (1.0 - frac) + path[np.minimum(k + 1, path.shape[0] - 1)] * frac
    ctrl = np.zeros((steps, model.nu + 6 * model.nbody))
    ctrl[:, : model.nu] = data.ctrl
    ctrl[:n_hold, servo] = path[0]
    ctrl[n_hold:n_hold + n_move, servo] = cmd
    ctrl[n_hold + n_move:, servo] = path[-1]
    state0 = np.zeros(mujoco.mj_stateSize(model, _FULL))
    mujoco.mj_getState(model, data, state0, _FULL)
    states, _ = rollout.rollout(model, data, state0[None], ctrl[None], control_spec=_CTRL_XFRC)
    points = np.arange(path.shape[0]) * (n_move - 1) / max(path.shape[0] - 1, 1)
    at = n_hold + np.round(points).astype(np.int64)
    nq = model.nq
    at = np.append(at, steps - 1)  # the end of the final hold
    qpos = states[0, at, 1:1 + nq]
    good = np.all(np.isfinite(qpos), axis=1)
    xpos = np.zeros((at.size, model.nbody, 3))
    xmat = np.zeros((at.size, model.nbody, 9))
    xquat = np.zeros((at.size, model.nbody, 4))
    scratch = mujoco.MjData(model)
    for i in np.flatnonzero(good):
        scratch.qpos[:] = qpos[i]
        mujoco.mj_kinematics(model, scratch)
        xpos[i], xmat[i], xquat[i] = scratch.xpos, scratch.xmat, scratch.xquat
    coords = CoordinateReader(sim)(np.where(good[:, None], qpos, 0.0), xmat)
    act = mech.actuated_indices
    sim_act = np.where(good[:, None], coords[:, act], np.nan)
    span = np.maximum(path.max(axis=0) - path.min(axis=0), 1e-12)
    tracking = np.max(np.abs(sim_act - np.vstack([path, path[-1:]])) / span, axis=1)
    tracking = np.where(np.isfinite(tracking), tracking, math.inf)
    final = float(tracking[-1])
    probe = sim._gaps
    if len(probe.names):
        dist, _ = probe.measure(xpos, xmat, xquat)
        gap = np.where(good, dist.max(axis=1), math.inf)
    else:
        gap = np.where(good, 0.0, math.inf)
    if mech.program.closures.shape[0]:
        closed = mech.close(coords, fixed=[], tol=CLOSE_SOLVE_TOL, max_iter=50)
        qc = np.asarray(closed.q)
    else:
        qc = coords
    sim_dof = np.asarray(analyze_batch(mech, qc, actuation=False).dof, np.int64)
    sim_dof = np.where(good, sim_dof, -1)
    n = path.shape[0]
    times: FloatArray = np.asarray(at[:n] * dt, dtype=np.float64)
    return (times, np.asarray(sim_act[:n], np.float64), sim_dof[:n], np.asarray(gap[:n], np.float64),
            np.asarray(tracking[:n], np.float64), final)


__all__ = ["FOLLOW_TOL", "LAG_TOL", "MotionPattern", "follow_path", "motion_pattern", "sweep_path"]
