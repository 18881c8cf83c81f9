"""Windows of recorded runs read out (:func:`sample_windows`), and the mechanism coordinates of many
recorded MuJoCo states at once (:class:`CoordinateReader`).

A window is a stretch of consecutive steps of a run (:class:`storm_sim.validation._motion.Runs`): the
platform twist at every step from the frame sensors, and at the window's centre step the mechanism
coordinates and the loop-closure gaps (``mj_kinematics``).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from storm_core.tolerances import DIRECTION_TOL
from storm_sim.model._mjcf import SimMechanism
from storm_sim.validation._motion import Excitation, Runs, _body

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]


@dataclass(frozen=True)
class Samples:
    """Windows of recorded runs and the readouts at their centre steps.

    ``K`` windows of ``W`` steps: ``run (K,)`` the run of each, ``start (K,)`` its first step,
    ``times (K,)`` the time of its centre step; ``twists (K, W, 6)`` the platform twist ``[ω; v_O]`` at
    every step of the window, ``ee_twists (K, W, 6)`` the end body's (hybrid; else the platform's);
    at the centre step ``q (K, nq)`` the mechanism coordinates read from the state
    (:meth:`SimMechanism.coordinates`), ``gap (K,)`` the largest loop-closure distance (m) and
    ``gap_angle (K,)`` the largest weld angle (rad).
    """

    run: IntArray
    start: IntArray
    times: FloatArray
    twists: FloatArray
    ee_twists: FloatArray
    q: FloatArray
    gap: FloatArray
    gap_angle: FloatArray

    @property
    def centre_twists(self) -> FloatArray:
        """``(K, 6)``: the platform twist at each window's centre step."""
        out: FloatArray = self.twists[:, self.twists.shape[1] // 2]
        return out

    @property
    def centre_ee_twists(self) -> FloatArray:
        """``(K, 6)``: the end body's twist at each window's centre step."""
        out: FloatArray = self.ee_twists[:, self.ee_twists.shape[1] // 2]
        return out


def sample_windows(sim: SimMechanism, runs: Runs, excitation: Excitation) -> Samples:
    """Windows of ``excitation.window`` seconds every ``excitation.every`` seconds (the first after one
    spacing) of every run; the centre states are replayed (``mj_kinematics``) for the mechanism
    coordinates and the loop-closure gaps."""
    model = sim.model
    dt = runs.timestep
    w = max(3, int(round(excitation.window / dt)))
    every = max(w, int(round(excitation.every / dt)))
    w = min(w, runs.steps)
    starts = np.arange(every, runs.steps - w + 1, every, dtype=np.int64)
    if starts.size == 0:
        starts = np.array([runs.steps - w], np.int64)
    n_runs = runs.qpos.shape[0]
    run_of = np.repeat(np.arange(n_runs, dtype=np.int64), starts.size)
    start_of = np.tile(starts, n_runs)
    idx = start_of[:, None] + np.arange(w)[None, :]
    twists = runs.twists[run_of[:, None], idx]
    ee = runs.ee_twists[run_of[:, None], idx]
    mid = w // 2
    centre = start_of + mid
    k = centre.size
    qpos = runs.qpos[run_of, centre]
    xpos = np.zeros((k, model.nbody, 3))
    xmat = np.zeros((k, model.nbody, 9))
    xquat = np.zeros((k, model.nbody, 4))
    data = mujoco.MjData(model)
    good = np.all(np.isfinite(qpos), axis=1)
    for i in np.flatnonzero(good):
        data.qpos[:] = qpos[i]
        mujoco.mj_kinematics(model, data)
        xpos[i], xmat[i], xquat[i] = data.xpos, data.xmat, data.xquat
    qs = CoordinateReader(sim)(np.where(good[:, None], qpos, 0.0), xmat)
    qs[~good] = np.nan
    probe = sim._gaps
    if len(probe.names):
        dist, ang = probe.measure(xpos, xmat, xquat)
        gap, gap_angle = dist.max(axis=1), ang.max(axis=1)
    else:
        gap, gap_angle = np.zeros(k), np.zeros(k)
    return Samples(run_of, start_of, (centre * dt).astype(float), twists, ee, qs, gap, gap_angle)



# ---- mechanism coordinates of many recorded states at once ---------------------------------------

@dataclass(frozen=True)
class _Spherical:
    offset: int  # first coordinate of the joint
    idx: tuple[int, ...]  # freedom index of each elementary step (traversal order)
    basis: FloatArray  # (3, 3) step axes as columns, last flipped to a right-handed frame
    flip: float
    ball: int  # qpos address of the ball's quaternion, −1 for a connect
    parent: int  # body ids (0 = world) for a connect
    child: int
    joint: object  # the storm_core Joint (fallback decomposition)


class CoordinateReader:
    """Mechanism coordinates of recorded MuJoCo states, many at once (what :meth:`SimMechanism.coordinates`
    gives one state at a time): hinges and slides read ``qpos`` directly; spherical joints (balls, and
    the S joints closed by a connect) decompose their relative rotation in closed form (the principal
    Tait-Bryan solution of :func:`storm_sim.model._mjcf.spherical_angles`, angles in ``(−π, π]``)."""

    def __init__(self, sim: SimMechanism) -> None:
        from storm_sim.model._spherical import _spherical_steps

        self.sim = sim
        model = sim.model
        kinds = np.array(sim.kinds)
        direct = np.flatnonzero((kinds == "hinge") | (kinds == "slide"))
        self.direct = direct
        self.direct_adr = np.asarray(sim.qpos_address)[direct]
        self.spherical: list[_Spherical] = []
        self.general: list[_Spherical] = []
        for m in sim.maps:
            if m.kind not in ("ball", "connect"):
                continue
            j = m.joint
            idx, axes = _spherical_steps(j)
            basis = np.array(axes).T
            ortho = np.allclose(basis.T @ basis, np.eye(3), atol=DIRECTION_TOL)
            flip = 1.0 if np.linalg.det(basis) > 0 else -1.0
            b = basis.copy()
            b[:, 2] *= flip
            ball = -1
            if m.kind == "ball":
                jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, m.steps[0])
                ball = int(model.jnt_qposadr[jid])
            parent = _body(model, m.parent) if m.parent else 0
            child = _body(model, m.child) if m.child else 0
            entry = _Spherical(sim.mechanism.index(j.name, 0), tuple(idx), b, flip, ball, parent, child, j)
            (self.spherical if ortho else self.general).append(entry)
        self.needs_frames = any(s.ball < 0 for s in self.spherical + self.general)

    def __call__(self, qpos: FloatArray, xmat: FloatArray | None = None) -> FloatArray:
        """Coordinates ``(K, nq)`` of states ``qpos (K, nq_mj)``; ``xmat (K, nbody, 9)`` (from
        ``mj_kinematics``) is needed when an S joint is closed by a connect (:attr:`needs_frames`)."""
        from storm_sim.model._mjcf import spherical_angles

        k = qpos.shape[0]
        out = np.zeros((k, self.sim.mechanism.nq))
        out[:, self.direct] = qpos[:, self.direct_adr]
        for s in self.spherical + self.general:
            rot = self._rotation(s, qpos, xmat)
            if s in self.general:
                for i in range(k):
                    out[i, s.offset:s.offset + 3] = spherical_angles(s.joint, rot[i])  # type: ignore[arg-type]
                continue
            m = np.einsum("ji,kjl,lm->kim", s.basis, rot, s.basis)
            t1 = np.arctan2(-m[:, 1, 2], m[:, 2, 2])
            t2 = np.arctan2(m[:, 0, 2], np.hypot(m[:, 1, 2], m[:, 2, 2]))
            t3 = s.flip * np.arctan2(-m[:, 0, 1], m[:, 0, 0])
            steps = np.stack([t1, t2, t3], axis=1)
            out[:, [s.offset + f for f in s.idx]] = steps
        return out

    @staticmethod
    def _rotation(s: _Spherical, qpos: FloatArray, xmat: FloatArray | None) -> FloatArray:
        if s.ball >= 0:
            q = qpos[:, s.ball:s.ball + 4]
            q = q / np.linalg.norm(q, axis=1, keepdims=True)
            w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
            out: FloatArray = np.stack([
                np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
                np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
                np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)
            return out
        if xmat is None:
            raise ValueError("xmat: needed for a spherical joint closed by a connect equality")
        rp = xmat[:, s.parent].reshape(-1, 3, 3)
        rc = xmat[:, s.child].reshape(-1, 3, 3)
        rel: FloatArray = np.einsum("kji,kjl->kil", rp, rc)
        return rel


__all__ = ["CoordinateReader", "Samples", "sample_windows"]
