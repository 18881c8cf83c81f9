"""Loop-closure gaps of a MuJoCo model (the violation of each ``connect`` / ``weld`` equality at a state,
one state or a recorded batch at once) and MuJoCo's warning counters."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from storm_sim.model._settings import FloatArray, IntArray


@dataclass(frozen=True)
class ClosureGaps:
    """Violation of each loop-closing equality at one state: ``names``, ``kinds`` ("connect" /
    "weld"), ``distance (n,)`` between the two anchor points (m) and ``angle (n,)`` between the two
    weld frames (rad; 0 for a connect)."""

    names: tuple[str, ...]
    kinds: tuple[str, ...]
    distance: FloatArray
    angle: FloatArray

    @property
    def max_distance(self) -> float:
        return float(self.distance.max()) if self.distance.size else 0.0

    @property
    def max_angle(self) -> float:
        return float(self.angle.max()) if self.angle.size else 0.0


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise cross products of ``(..., 3)`` arrays (np.cross is slow on small arrays)."""
    out: FloatArray = np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                                a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                                a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], -1)
    return out


def _qmul(a: FloatArray, b: FloatArray) -> FloatArray:
    """Quaternion products ``a ⊗ b`` of ``(..., 4)`` arrays (w, x, y, z)."""
    aw, av = a[..., :1], a[..., 1:]
    bw, bv = b[..., :1], b[..., 1:]
    out: FloatArray = np.concatenate([aw * bw - np.sum(av * bv, -1, keepdims=True),
                                      aw * bv + bw * av + _cross(av, bv)], -1)
    return out


@dataclass(frozen=True)
class _GapProbe:
    """The loop-closing equalities of a model, as body frames and local anchors (vectorized gaps).

    Equality ``k`` holds when body ``b1[k]``'s point ``a1[k]`` meets body ``b2[k]``'s point ``a2[k]``
    and (welds) the frames ``xquat[b1] ⊗ r1`` and ``xquat[b2] ⊗ r2`` agree.
    """

    ids: IntArray
    names: tuple[str, ...]
    kinds: tuple[str, ...]
    weld: npt.NDArray[np.bool_]
    b1: IntArray
    b2: IntArray
    a1: FloatArray
    a2: FloatArray
    r1: FloatArray
    r2: FloatArray

    @classmethod
    def of(cls, model: mujoco.MjModel) -> _GapProbe:
        rows = []
        for i in range(model.neq):
            etype = int(model.eq_type[i])
            if etype not in (int(mujoco.mjtEq.mjEQ_CONNECT), int(mujoco.mjtEq.mjEQ_WELD)):
                continue
            weld = etype == int(mujoco.mjtEq.mjEQ_WELD)
            o1, o2 = int(model.eq_obj1id[i]), int(model.eq_obj2id[i])
            d = np.array(model.eq_data[i])
            ident = np.array([1.0, 0.0, 0.0, 0.0])
            if int(model.eq_objtype[i]) == int(mujoco.mjtObj.mjOBJ_SITE):
                row = (int(model.site_bodyid[o1]), int(model.site_bodyid[o2]),
                       np.array(model.site_pos[o1]), np.array(model.site_pos[o2]),
                       np.array(model.site_quat[o1]), np.array(model.site_quat[o2]))
            elif weld:  # MuJoCo: body1's point eq_data[3:6] on body2's point eq_data[0:3]; q2 = q1 ⊗ relquat
                row = (o1, o2, d[3:6], d[0:3], d[6:10], ident)
            else:  # connect: body1's point eq_data[0:3] on body2's point eq_data[3:6]
                row = (o1, o2, d[0:3], d[3:6], ident, ident)
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_EQUALITY, i) or f"equality{i}"
            rows.append((i, name, "weld" if weld else "connect", weld, *row))
        if not rows:
            z3, z4 = np.zeros((0, 3)), np.zeros((0, 4))
            zi = np.zeros(0, np.int64)
            return cls(zi, (), (), np.zeros(0, bool), zi, zi, z3, z3, z4, z4)
        cols = list(zip(*rows, strict=True))
        return cls(np.array(cols[0], np.int64), tuple(cols[1]), tuple(cols[2]), np.array(cols[3], bool),
                   np.array(cols[4], np.int64), np.array(cols[5], np.int64), np.array(cols[6]),
                   np.array(cols[7]), np.array(cols[8]), np.array(cols[9]))

    def measure(self, xpos: FloatArray, xmat: FloatArray, xquat: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Distances and angles ``(..., n)`` from body frames ``xpos (..., nbody, 3)``,
        ``xmat (..., nbody, 9)``, ``xquat (..., nbody, 4)`` (a batch of recorded states at once)."""
        rot = xmat.reshape(*xmat.shape[:-1], 3, 3)
        p1 = xpos[..., self.b1, :] + np.einsum("...kij,kj->...ki", rot[..., self.b1, :, :], self.a1)
        p2 = xpos[..., self.b2, :] + np.einsum("...kij,kj->...ki", rot[..., self.b2, :, :], self.a2)
        q1 = _qmul(xquat[..., self.b1, :], self.r1)
        q2 = _qmul(xquat[..., self.b2, :], self.r2) * np.array([1.0, -1.0, -1.0, -1.0])
        err = _qmul(q2, q1)
        half = np.arctan2(np.linalg.norm(err[..., 1:], axis=-1), np.abs(err[..., 0]))
        angle = np.where(self.weld, 2.0 * half, 0.0)
        return np.linalg.norm(p1 - p2, axis=-1), angle

    def __call__(self, data: mujoco.MjData) -> ClosureGaps:
        keep = np.flatnonzero(np.asarray(data.eq_active, bool)[self.ids])
        dist, angle = self.measure(np.asarray(data.xpos), np.asarray(data.xmat), np.asarray(data.xquat))
        return ClosureGaps(tuple(self.names[k] for k in keep), tuple(self.kinds[k] for k in keep), dist[keep],
                           angle[keep])


def closure_gaps(model: mujoco.MjModel, data: mujoco.MjData) -> ClosureGaps:
    """Gaps of every active ``connect`` / ``weld`` equality of any model at the current state.

    Uses ``data.xpos``/``xmat``/``xquat`` (after ``mj_kinematics``, ``mj_forward`` or ``mj_step``) and
    the compiled anchors in ``model.eq_data``, as MuJoCo's constraint does: connect anchors at
    ``eq_data[0:3]`` (body1) and ``[3:6]`` (body2); weld anchors at ``[3:6]`` (body1) and ``[0:3]``
    (body2), orientation error ``neg(q2) · q1 · relquat``; site-defined ones from the site frames.
    """
    return _GapProbe.of(model)(data)


def warning_counts(data: mujoco.MjData) -> dict[str, int]:
    """Non-zero MuJoCo warning counters of ``data`` by warning name (empty when all is well)."""
    out = {}
    for wname, w in mujoco.mjtWarning.__members__.items():
        if wname == "mjNWARNING":
            continue
        n = int(data.warning[int(w)].number)
        if n:
            out[wname] = n
    return out
