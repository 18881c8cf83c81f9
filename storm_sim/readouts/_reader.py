"""Fast readouts of a simulated mechanism: coordinates, rates and elementary joint screws by index arrays.

:class:`MechanismReader` does what :meth:`SimMechanism.coordinates`, a central difference of it and
:meth:`SimMechanism.leg_screws` do, with the per-joint Python work moved to construction: at a state it
gathers ``qpos``/``qvel`` entries, ``xanchor``/``xaxis`` rows and body rotations with precomputed indices,
so a read costs a few numpy calls whatever the number of joints (an environment step's budget).

Conventions as :mod:`storm_sim.readouts._readouts`: twists ``[ω; v]`` with ``v`` the velocity of the body
point at the world origin (STORM eq. 1: a revolute screw ``[s; p × s]``, a prismatic one ``[0; s]``).
A spherical joint's three screws are read as the rotations about the world axes through its centre:
they span the joint's twist system (what every analysis of spans needs), not its elementary steps one by
one. Needs ``mj_forward`` (or ``mj_step``) to have filled ``data``.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import numpy.typing as npt

from storm_core.analysis import kernel_available, kernel_line_screws
from storm_sim.model._mjcf import SimMechanism
from storm_sim.model._spherical import _spherical_steps, spherical_angles
from storm_sim.readouts._spheres import OrthoSpheres

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

_TWO_PI = 2.0 * math.pi
_KERNEL = kernel_available()
_YZX, _ZXY = np.array([1, 2, 0]), np.array([2, 0, 1])  # a × b = a[YZX] b[ZXY] − a[ZXY] b[YZX]
_CROSS_P, _CROSS_A = np.concatenate([_YZX, _ZXY]), np.concatenate([_ZXY, _YZX])  # both products in one
# [p]×ᵀ = [[0, p_z, −p_y], [−p_z, 0, p_x], [p_y, −p_x, 0]]: components and signs
_SKEW_T = np.array([[0, 2, 1], [2, 0, 0], [1, 0, 0]])
_SKEW_T_SIGN = np.array([[0.0, 1.0, -1.0], [-1.0, 0.0, 1.0], [1.0, -1.0, 0.0]])


class MechanismReader:
    """Index arrays that read a :class:`SimMechanism` state in a few numpy calls.

    :meth:`coordinates` (as :meth:`SimMechanism.coordinates`), :meth:`rates` (the time derivative of
    the coordinates: ``qvel`` entries for hinges and slides, the relative angular velocity of a spherical
    joint's bodies through its angle Jacobian) and :meth:`step_screws` (every elementary screw at the state,
    in the program order of ``mechanism.joint_screws``, from ``xanchor``/``xaxis``).

    Spherical joints with orthonormal step axes whose child bodies are not turned at the reference (the
    library's) are read in closed form (:class:`storm_sim.readouts._spheres.OrthoSpheres`); the others,
    or all with ``closed_form=False``, by the general path (relative rotations, batched Tait-Bryan angles
    or Gauss-Newton for other axes, rates by solving the angle Jacobian).
    """

    def __init__(self, sim: SimMechanism, closed_form: bool = True) -> None:
        self.sim = sim
        self.closed_form = bool(closed_form)
        model = sim.model
        self.model = model
        mech = sim.mechanism
        self.nq = mech.nq
        kinds = np.array(sim.kinds)
        direct = np.flatnonzero((kinds == "hinge") | (kinds == "slide"))
        self._direct = direct
        self._direct_qpos = np.asarray(sim.qpos_address, np.int64)[direct]
        self._direct_qvel = np.asarray(sim.qvel_address, np.int64)[direct]
        # joints of every coordinate's step (step k of the program drives coordinate coord[k])
        coord = np.asarray(mech.program.coord, np.int64)
        step_of = np.empty(self.nq, np.int64)
        step_of[coord] = np.arange(coord.size)
        self.n_steps = int(coord.size)
        jid = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j): j for j in range(model.njnt)}
        hinge_steps, hinge_joints, slide_steps, slide_joints = [], [], [], []
        pitch_steps, pitch_joints, pitches = [], [], []
        self._spheres: list[tuple[int, object, int, int, int, FloatArray]] = []
        for m in sim.maps:
            off = mech.index(m.joint.name, 0)
            if m.kind in ("ball", "connect"):
                parent = int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, m.parent)) if m.parent else -1
                child = int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, m.child)) if m.child else -1
                ball = jid[m.steps[0]] if m.kind == "ball" else -1
                local = m.centre - sim._origin(m.parent)  # frames are world-aligned at the reference
                self._spheres.append((off, m.joint, ball, parent, child, np.array(local, dtype=float)))
                continue
            idx, _ = m.joint.elementary()
            for f, name, slide in zip(idx, m.steps, m.slides, strict=True):
                step = int(step_of[off + f])
                j = jid[name]
                if int(model.jnt_type[j]) == int(mujoco.mjtJoint.mjJNT_SLIDE):
                    slide_steps.append(step)
                    slide_joints.append(j)
                else:
                    hinge_steps.append(step)
                    hinge_joints.append(j)
                if slide:  # a helical joint: the hinge twist plus pitch times the coupled slide's
                    pitch_steps.append(step)
                    pitch_joints.append(jid[slide])
                    pitches.append(float(m.joint.pitch))
        self._hinge = (np.array(hinge_steps, np.int64), np.array(hinge_joints, np.int64))
        self._slide = (np.array(slide_steps, np.int64), np.array(slide_joints, np.int64))
        self._pitch = (np.array(pitch_steps, np.int64), np.array(pitch_joints, np.int64), np.array(pitches))
        self._line_setup()
        self._sphere_setup(step_of)

    def _line_setup(self) -> None:
        """Tables of the hinge and slide steps as one batch: step ``i`` reads joint ``joint[i]``'s axis ``a``
        and anchor ``p`` and joint ``lin[i]``'s axis ``b``: ``[r a; r (p − c) × a + h b]`` with ``r`` 1 for a
        hinge (0 for a slide) and ``h`` 1 for a slide, the pitch for a helical joint's hinge, else 0."""
        hs, hj = self._hinge
        ss, sj = self._slide
        steps = np.concatenate([hs, ss])
        joints = np.concatenate([hj, sj])
        lin = joints.copy()
        coef = np.concatenate([np.zeros(hs.size), np.ones(ss.size)])
        at = {int(st): i for i, st in enumerate(steps)}
        for st, j, h in zip(*self._pitch, strict=True):
            lin[at[int(st)]], coef[at[int(st)]] = j, h
        n = steps.size
        self._line = (steps, joints, lin, np.concatenate([np.ones(hs.size), np.zeros(ss.size)])[:, None],
                      coef[:, None])
        self._line_a, self._line_p, self._line_b = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
        self._line_table = (steps, joints, lin, self._line[3][:, 0].copy(), coef.copy())
        self._line_rows = np.empty((n, 6))
        self._line_cross = np.empty((n, 6))

    def _sphere_setup(self, step_of: IntArray) -> None:
        """Tables of the spherical joints: the orthonormal ones decomposed in closed form, batched."""
        spheres = self._spheres
        n = len(spheres)
        self._s_offset = np.array([s[0] for s in spheres], np.int64).reshape(n)
        self._s_ball = np.array([s[2] for s in spheres], np.int64).reshape(n)
        self._s_parent = np.array([s[3] for s in spheres], np.int64).reshape(n)
        self._s_child = np.array([s[4] for s in spheres], np.int64).reshape(n)
        self._s_local = np.array([s[5] for s in spheres], dtype=float).reshape(n, 3)
        steps = [[step_of[s[0] + f] for f in range(3)] for s in spheres]
        self._s_steps = np.array(steps, np.int64).reshape(n, 3)
        self._s_steps_flat = self._s_steps.reshape(-1)
        self._s_unit_rows = np.tile(np.eye(3), (n, 1))
        self._s_is_ball = self._s_ball >= 0
        self._ball_k = np.flatnonzero(self._s_is_ball)
        self._conn_k = np.flatnonzero(~self._s_is_ball)
        # body 0 is MuJoCo's world body (xpos 0, xmat the identity, cvel 0): "" parents and children
        self._conn_parent = np.maximum(self._s_parent[self._conn_k], 0)
        self._conn_child = np.maximum(self._s_child[self._conn_k], 0)
        self._conn_local = self._s_local[self._conn_k]
        # a ball whose child body is not turned at the reference (body_quat the identity) turns its child
        # by its own rotation: then every S reads as R_pᵀ R_c and R_pᵀ (ω_c − ω_p), one gather for all
        parents, children = np.maximum(self._s_parent, 0), np.maximum(self._s_child, 0)
        quats = np.asarray(self.model.body_quat)[children[self._s_is_ball]]
        self._uniform = bool(n) and bool(np.allclose(quats, [1.0, 0.0, 0.0, 0.0], atol=0.0, rtol=0.0))
        self._all_parents, self._all_children = parents, children
        balls = self._s_ball[self._ball_k]
        self._ball_qpos_rows = np.asarray(self.model.jnt_qposadr, np.int64)[balls, None] + np.arange(4)
        self._ball_qvel_rows = np.asarray(self.model.jnt_dofadr, np.int64)[balls, None] + np.arange(3)
        self._s_coord_rows = self._s_offset[:, None] + np.arange(3)
        idx = np.zeros((n, 3), np.int64)
        axes = np.zeros((n, 3, 3))
        basis = np.zeros((n, 3, 3))
        flip = np.ones(n)
        ortho = np.ones(n, bool)
        for i, s in enumerate(spheres):
            ix, ax = _spherical_steps(s[1])  # type: ignore[arg-type]
            idx[i], axes[i] = ix, ax
            b = ax.T
            ortho[i] = bool(np.allclose(b.T @ b, np.eye(3), atol=1e-9))
            flip[i] = 1.0 if np.linalg.det(b) > 0 else -1.0
            basis[i] = b
            basis[i, :, 2] *= flip[i]
        self._s_idx, self._s_axes, self._s_basis, self._s_flip, self._s_ortho = idx, axes, basis, flip, ortho
        self._s_basis_t = np.ascontiguousarray(np.transpose(basis, (0, 2, 1)))
        self._s_second_sign = np.array([1.0, -1.0, 1.0])
        self._s_second_shift = np.array([math.pi, math.pi, math.pi])
        # step order <-> freedom order of all spherical joints at once (flat indices into (n_S, 3) arrays)
        self._s_perm = (3 * np.arange(n)[:, None] + idx).reshape(-1)
        # the rate Jacobian's second column, Rot(a0, θ0) a1 = a1 cos θ0 + (a0 × a1) sin θ0
        # + a0 (a0·a1)(1 − cos θ0) (Rodrigues)
        self._s_a0xa1 = np.cross(axes[:, 0], axes[:, 1]).reshape(n, 3)
        self._s_a0a1 = np.einsum("ni,ni->n", axes[:, 0], axes[:, 1])[:, None] * axes[:, 0]
        # the library's S joints (orthonormal axes, children unturned): closed form, preallocated buffers
        self._fast = (OrthoSpheres(parents, children, basis, flip, self._s_offset[:, None] + idx)
                      if self.closed_form and self._uniform and bool(ortho.all()) else None)

    # ---- spherical joints ---------------------------------------------------------------------
    def _relative_rotations(self, data: mujoco.MjData) -> FloatArray:
        """``(n_S, 3, 3)``: each spherical joint's relative rotation (child in parent frame)."""
        if self._uniform:  # one gather and one product
            xmat = np.asarray(data.xmat).reshape(-1, 3, 3)
            out: FloatArray = np.transpose(xmat[self._all_parents], (0, 2, 1)) @ xmat[self._all_children]
            return out
        out = np.empty((self._s_offset.size, 3, 3))
        if self._ball_k.size:
            m9 = np.empty(9)
            for k, qt in zip(self._ball_k, np.asarray(data.qpos)[self._ball_qpos_rows], strict=True):
                mujoco.mju_quat2Mat(m9, qt / math.sqrt(float(qt @ qt)))
                out[k] = m9.reshape(3, 3)
        if self._conn_k.size:
            xmat = np.asarray(data.xmat).reshape(-1, 3, 3)
            rp = xmat[self._conn_parent]  # the world body's xmat is the identity
            rc = xmat[self._conn_child]
            out[self._conn_k] = np.transpose(rp, (0, 2, 1)) @ rc
        return out

    def _sphere_angles(self, rot: FloatArray, hint: FloatArray | None) -> FloatArray:
        """``(n_S, 3)`` angles in freedom order (as :func:`storm_sim.model.spherical_angles`, batched)."""
        n = rot.shape[0]
        h = np.zeros((n, 3)) if hint is None else hint[self._s_coord_rows]
        hs = h.reshape(-1)[self._s_perm].reshape(n, 3)  # hint in step order
        m = (self._s_basis_t @ rot @ self._s_basis).reshape(n, 9)
        # Tait-Bryan x-y-z: the two solutions (t1, t2, f t3) and (t1 + π, π − t2, f (t3 + π))
        sols = np.empty((2, n, 3))
        sols[0, :, 0] = np.arctan2(-m[:, 5], m[:, 8])
        sols[0, :, 1] = np.arctan2(m[:, 2], np.hypot(m[:, 5], m[:, 8]))
        sols[0, :, 2] = np.arctan2(-m[:, 1], m[:, 0])
        sols[1] = sols[0] * self._s_second_sign + self._s_second_shift
        sols[:, :, 2] *= self._s_flip
        sols = hs + (sols - hs + math.pi) % _TWO_PI - math.pi
        if hint is None:
            steps = sols[0]
        else:
            far = np.sum((sols - hs) ** 2, axis=2)
            steps = np.where((far[1] < far[0])[:, None], sols[1], sols[0])
        out = np.empty((n, 3))
        out.reshape(-1)[self._s_perm] = steps.reshape(-1)
        for k in np.flatnonzero(~self._s_ortho):  # other axes: storm_sim's Gauss-Newton, joint by joint
            out[k] = spherical_angles(self._spheres[k][1], rot[k], None if hint is None else h[k])  # type: ignore[arg-type]
        return out

    # ---- public reads -------------------------------------------------------------------------
    def read(self, data: mujoco.MjData, hint: npt.ArrayLike | None = None) -> tuple[FloatArray, FloatArray]:
        """Coordinates ``q (nq,)`` and rates ``q̇ (nq,)`` at the state of ``data`` (spherical angles nearest
        ``hint``, as :meth:`SimMechanism.coordinates`).

        Hinges and slides: their ``qpos``/``qvel``. A spherical joint ``R = Π_s Rot(a_s, θ_s)`` (step order):
        its angles in closed form (orthonormal axes), and its relative angular velocity ``ω`` (parent frame;
        a ball's ``R qvel``, a connect's ``R_pᵀ (ω_c − ω_p)`` from ``cvel``) equals
        ``Σ_s (Π_{j<s} Rot_j) a_s θ̇_s``, solved for ``θ̇``."""
        q = np.zeros(self.nq)
        qd = np.zeros(self.nq)
        q[self._direct] = np.asarray(data.qpos)[self._direct_qpos]
        qd[self._direct] = np.asarray(data.qvel)[self._direct_qvel]
        n = self._s_offset.size
        if not n:
            return q, qd
        h = None if hint is None else np.asarray(hint, dtype=float)
        if self._fast is not None:
            self._fast.read(np.asarray(data.xmat), np.asarray(data.cvel), h, q, qd)
            return q, qd
        rot = self._relative_rotations(data)
        angles = self._sphere_angles(rot, h)
        q[self._s_coord_rows] = angles
        omega = np.empty((n, 3))
        if self._uniform:
            cvel = np.asarray(data.cvel)  # [ω; v] per body, ω in world axes (the world body's is zero)
            rp = np.asarray(data.xmat).reshape(-1, 3, 3)[self._all_parents]
            dw = cvel[self._all_children, :3] - cvel[self._all_parents, :3]
            omega = (np.transpose(rp, (0, 2, 1)) @ dw[..., None])[..., 0]
        elif self._ball_k.size:
            w_local = np.asarray(data.qvel)[self._ball_qvel_rows]
            omega[self._ball_k] = (rot[self._ball_k] @ w_local[..., None])[..., 0]
        if self._conn_k.size and not self._uniform:
            cvel = np.asarray(data.cvel)  # [ω; v] per body, ω in world axes (the world body's is zero)
            rp = np.asarray(data.xmat).reshape(-1, 3, 3)[self._conn_parent]
            dw = cvel[self._conn_child, :3] - cvel[self._conn_parent, :3]
            omega[self._conn_k] = (np.transpose(rp, (0, 2, 1)) @ dw[..., None])[..., 0]
        theta0 = angles.reshape(-1)[self._s_perm[0::3]]  # the first step's angle
        ax = self._s_axes
        c, sn = np.cos(theta0)[:, None], np.sin(theta0)[:, None]
        cols = np.empty((n, 3, 3))
        cols[:, :, 0] = ax[:, 0]
        cols[:, :, 1] = ax[:, 1] * c + self._s_a0xa1 * sn + self._s_a0a1 * (1.0 - c)
        cols[:, :, 2] = (rot @ ax[:, 2, :, None])[..., 0]  # Π_{j<2} Rot_j a2 = R a2 (Rot(a2) fixes a2)
        rates = np.empty((n, 3))
        rates.reshape(-1)[self._s_perm] = np.linalg.solve(cols, omega[..., None]).reshape(-1)
        qd[self._s_coord_rows] = rates
        return q, qd

    def coordinates(self, data: mujoco.MjData, hint: npt.ArrayLike | None = None) -> FloatArray:
        """Mechanism coordinates ``(nq,)`` at the state of ``data`` (see :meth:`read`)."""
        return self.read(data, hint)[0]

    def sphere_centres(self, data: mujoco.MjData) -> FloatArray:
        """``(n_S, 3)``: the world centres of the spherical joints at the state of ``data``."""
        if self._uniform:  # every centre is fixed in its parent body (a ball's too)
            par = self._all_parents
            moved: FloatArray = np.asarray(data.xpos)[par] + (
                np.asarray(data.xmat).reshape(-1, 3, 3)[par] @ self._s_local[..., None])[..., 0]
            return moved
        out = np.empty((self._s_offset.size, 3))
        if self._ball_k.size:
            out[self._ball_k] = np.asarray(data.xanchor)[self._s_ball[self._ball_k]]
        if self._conn_k.size:
            par = self._conn_parent  # the world body: xpos 0, xmat the identity
            xmat = np.asarray(data.xmat).reshape(-1, 3, 3)[par]
            out[self._conn_k] = np.asarray(data.xpos)[par] + (xmat @ self._conn_local[..., None])[..., 0]
        return out

    def step_screws(self, data: mujoco.MjData, centre: npt.ArrayLike | None = None,
                    out: FloatArray | None = None, kernel: bool | None = None) -> FloatArray:
        """``(K, 6)``: every elementary screw at the state, program order (``mechanism.joint_screws``).

        Revolute ``[a; (p − c) × a]``, prismatic ``[0; a]``, helical the revolute one plus ``h [0; a]``
        (``a``, ``p``: MuJoCo's ``xaxis``, ``xanchor``); a spherical joint the three rotations about the
        world axes through its centre. Moments about ``centre`` (default: the world origin, STORM eq. 1).
        ``out``: a ``(K, 6)`` float array to write into (and return) instead of a new one. ``kernel``: the
        hinge, slide and helical rows by storm_core's compiled kernel (``kernel_line_screws``; default:
        when installed) or, with False, by numpy."""
        c = np.zeros(3) if centre is None else np.asarray(centre, dtype=float)
        if out is None:
            out = np.zeros((self.n_steps, 6))
        else:
            out.fill(0.0)
        steps, joints, lin, rev, coef = self._line
        use_kernel = _KERNEL if kernel is None else kernel
        if steps.size and use_kernel:  # one compiled call: [r a; r (p − c) × a + h b] row by row
            kernel_line_screws(np.asarray(data.xaxis), np.asarray(data.xanchor), self._line_table, c, out)
        elif steps.size:
            axis, anchor = np.asarray(data.xaxis), np.asarray(data.xanchor)
            a, p, b, rows, cross = self._line_a, self._line_p, self._line_b, self._line_rows, self._line_cross
            np.take(axis, joints, axis=0, out=a, mode="clip")  # valid joint ids: no bounds check
            np.take(anchor, joints, axis=0, out=p, mode="clip")
            np.take(axis, lin, axis=0, out=b, mode="clip")
            p -= c
            np.multiply(p[:, _CROSS_P], a[:, _CROSS_A], out=cross)  # p × a = cross[:3] − cross[3:]
            np.multiply(a, rev, out=rows[:, :3])
            np.subtract(cross[:, :3], cross[:, 3:], out=rows[:, 3:])
            rows[:, 3:] *= rev
            b *= coef
            rows[:, 3:] += b
            out[steps] = rows
        if self._s_offset.size:
            p = self.sphere_centres(data) - c
            # rotation f about world axis f through p: [e_f; p × e_f], p × e_f the row f of [p]×ᵀ
            out[self._s_steps_flat, :3] = self._s_unit_rows
            out[self._s_steps_flat, 3:] = (p[:, _SKEW_T] * _SKEW_T_SIGN).reshape(-1, 3)
        return out


__all__ = ["MechanismReader"]
