"""Spherical joints in MuJoCo: the rotation of an S from its three coordinates and back (STORM Table I:
an S is three rotations about concurrent axes, applied in its elementary order), and small rotation
helpers (Rodrigues, quaternions through MuJoCo's ``mju_*``)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import numpy.typing as npt

from storm_core import Joint
from storm_core.tolerances import DIRECTION_TOL
from storm_sim.model._settings import FloatArray


def _rot(axis: FloatArray, angle: float) -> FloatArray:
    """Rotation matrix about the unit ``axis`` by ``angle`` (Rodrigues)."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    out: FloatArray = np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)
    return out


def _log(rot: FloatArray) -> FloatArray:
    """Rotation vector of ``rot`` (axis times angle)."""
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rot).reshape(9))
    vel = np.zeros(3)
    mujoco.mju_quat2Vel(vel, quat, 1.0)
    return vel


def _quat(rot: FloatArray) -> FloatArray:
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rot, dtype=float).reshape(9))
    return quat


def _mat(quat: npt.ArrayLike) -> FloatArray:
    out = np.zeros(9)
    q = np.asarray(quat, dtype=float)
    mujoco.mju_quat2Mat(out, q / np.linalg.norm(q))
    return out.reshape(3, 3)


def _spherical_steps(joint: Joint) -> tuple[tuple[int, ...], FloatArray]:
    """Freedom index and rotation axis (reference, proximal frame) of each elementary step of an S."""
    idx, screws = joint.elementary()
    return idx, np.array(screws[:, :3])


def spherical_rotation(joint: Joint, angles: npt.ArrayLike) -> FloatArray:
    """Relative rotation ``(3, 3)`` of a spherical joint at its coordinates ``angles (3,)`` (freedom order):
    the product of its elementary rotations in traversal order (reversed and negated when inverted)."""
    a = np.asarray(angles, dtype=float)
    idx, axes = _spherical_steps(joint)
    out = np.eye(3)
    for f, ax in zip(idx, axes, strict=True):
        out = out @ _rot(ax, float(a[f]))
    return out


def spherical_angles(joint: Joint, rot: npt.ArrayLike, hint: npt.ArrayLike | None = None) -> FloatArray:
    """Coordinates ``(3,)`` (freedom order) of a spherical joint whose relative rotation is ``rot``.

    Orthonormal axes: closed form of the Tait-Bryan decomposition ``B^T R B = Rx(a) Ry(b) Rz(c)``
    (``B`` the step axes, made right-handed by flipping the last), of the two solutions the one
    nearer ``hint`` (default: the principal one, ``|b| <= π/2``), each angle unwrapped to the nearest
    turn of ``hint``. Other axes: Gauss-Newton from ``hint`` (default zero).
    """
    r = np.asarray(rot, dtype=float)
    idx, axes = _spherical_steps(joint)
    h = np.zeros(3) if hint is None else np.asarray(hint, dtype=float)
    hs = h[list(idx)]  # hint in step order
    basis = axes.T
    if np.allclose(basis.T @ basis, np.eye(3), atol=DIRECTION_TOL):
        flip = 1.0 if np.linalg.det(basis) > 0 else -1.0
        b = basis.copy()
        b[:, 2] *= flip
        m = b.T @ r @ b
        t1 = math.atan2(-m[1, 2], m[2, 2])
        t2 = math.atan2(m[0, 2], math.hypot(m[1, 2], m[2, 2]))
        t3 = math.atan2(-m[0, 1], m[0, 0])
        sols = [np.array([t1, t2, flip * t3]), np.array([t1 + math.pi, math.pi - t2, flip * (t3 + math.pi)])]
        sols = [hs + (s - hs + math.pi) % (2 * math.pi) - math.pi for s in sols]
        if hint is None:
            steps = sols[0]  # the principal solution
        else:
            steps = min(sols, key=lambda s: float(np.sum((s - hs) ** 2)))
    else:
        steps = hs.copy()
        for _ in range(50):
            cur = np.eye(3)
            cols = []
            for ax, t in zip(axes, steps, strict=True):
                cols.append(cur @ ax)
                cur = cur @ _rot(ax, float(t))
            err = _log(r @ cur.T)
            if float(np.linalg.norm(err)) < 1e-14:
                break
            steps = steps + np.linalg.lstsq(np.array(cols).T, err, rcond=None)[0]
    out = np.zeros(3)
    out[list(idx)] = steps
    return out

