"""Rigid displacements of screws (STORM eq. 4): the exponential of a unit twist, the adjoint map, the
rotation vector of a rotation, batched over configurations; and the point a mechanism is computed about.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from storm_core._tolerances import ROTATION_SINE
from storm_core._validate import FloatArray
from storm_core.screws._convention import cross
from storm_core.screws._screw import skew


def matvec3(m: FloatArray, v: FloatArray) -> FloatArray:
    """``m @ v`` for stacks of 3x3 matrices and 3-vectors (broadcasting), by columns."""
    out: FloatArray = m[..., 0] * v[..., 0, None] + m[..., 1] * v[..., 1, None] + m[..., 2] * v[..., 2, None]
    return out


def matmul3(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a @ b`` for stacks of 3x3 matrices (broadcasting), as three broadcast products."""
    out: FloatArray = (
        a[..., :, 0, None] * b[..., None, 0, :]
        + a[..., :, 1, None] * b[..., None, 1, :]
        + a[..., :, 2, None] * b[..., None, 2, :]
    )
    return out


class Poses(NamedTuple):
    """Rigid displacements as rotations ``rot (..., 3, 3)`` and translations ``pos (..., 3)``."""

    rot: FloatArray
    pos: FloatArray

    def matrices(self) -> FloatArray:
        """The displacements as 4x4 homogeneous matrices ``(..., 4, 4)``."""
        out = np.zeros((*self.pos.shape[:-1], 4, 4))
        out[..., :3, :3] = self.rot
        out[..., :3, 3] = self.pos
        out[..., 3, 3] = 1.0
        return out


def exp_poses(screws: FloatArray, theta: FloatArray) -> Poses:
    """``exp(ξ_k θ_k)`` for unit twists ``screws (K, 6)`` and angles ``theta (..., K)``.

    Each twist has ``|ω| = 1`` (revolute, helical) or ``ω = 0, |v| = 1`` (prismatic); Modern
    Robotics eq. 3.88: ``R = I + sin θ [ω] + (1 − cos θ) [ω]²``,
    ``p = (I θ + (1 − cos θ) [ω] + (θ − sin θ) [ω]²) v`` (also right for ``ω = 0``).
    """
    w, v = screws[:, :3], screws[:, 3:]
    k = skew(w)
    k2 = k @ k
    kv = np.einsum("kij,kj->ki", k, v)
    k2v = np.einsum("kij,kj->ki", k2, v)
    s = np.sin(theta)[..., None]
    c1 = 1.0 - np.cos(theta)[..., None]
    rot = s[..., None] * k
    rot += c1[..., None] * k2
    rot += np.eye(3)
    pos = theta[..., None] * v
    pos += c1 * kv
    pos += (theta[..., None] - s) * k2v
    return Poses(rot, pos)


def exp_twists(screws: FloatArray, theta: FloatArray) -> FloatArray:
    """``exp(ξ_k θ_k)`` as 4x4 matrices ``(..., K, 4, 4)`` (see :func:`exp_poses`)."""
    return exp_poses(screws, theta).matrices()


def displace_screws(g: FloatArray | Poses, screws: FloatArray) -> FloatArray:
    """``Ad(g) ξ``: screws ``(..., 6)`` displaced by ``g`` (4x4 ``(..., 4, 4)`` or :class:`Poses`):
    ``[R ω; p × R ω + R v]``."""
    rot, p = (g.rot, g.pos) if isinstance(g, Poses) else (g[..., :3, :3], g[..., :3, 3])
    w = matvec3(rot, screws[..., :3])
    v = matvec3(rot, screws[..., 3:]) + cross(p, w)
    out: FloatArray = np.concatenate([w, v], axis=-1)
    return out


def chain_screws(screws: FloatArray, q: FloatArray) -> FloatArray:
    """Screws ``(..., K, 6)`` of a serial chain at ``q (..., K)`` (one coordinate per screw), by POE."""
    e = exp_twists(screws, q)
    out = np.empty((*q.shape, 6))
    g = np.broadcast_to(np.eye(4), (*q.shape[:-1], 4, 4))
    for i in range(screws.shape[0]):
        out[..., i, :] = displace_screws(g, np.broadcast_to(screws[i], (*q.shape[:-1], 6)))
        g = g @ e[..., i, :, :]
    return out


def rotation_log(rot: FloatArray) -> FloatArray:
    """Rotation vectors ``(..., 3)`` (axis times angle, the angle in ``[0, π]``) of rotations ``(..., 3, 3)``.

    ``R = I + sin θ [u] + (1 − cos θ) [u]²`` (Rodrigues): up to a quarter turn the axis comes from the
    skew part, ``(R − Rᵀ)/2 = sin θ [u]``; beyond, where ``sin θ`` vanishes towards a half turn, from the
    symmetric part, ``(R + Rᵀ)/2 − cos θ I = (1 − cos θ) u uᵀ`` (its largest column), signed as the skew
    part (at a half turn, where the skew part vanishes, ``u`` and ``−u`` give the same rotation).
    """
    vee = 0.5 * np.stack(
        [rot[..., 2, 1] - rot[..., 1, 2], rot[..., 0, 2] - rot[..., 2, 0], rot[..., 1, 0] - rot[..., 0, 1]],
        -1,
    )
    s = np.linalg.norm(vee, axis=-1)
    c = 0.5 * (np.trace(rot, axis1=-2, axis2=-1) - 1.0)
    angle = np.arctan2(s, c)
    factor = np.where(s > ROTATION_SINE, angle / np.where(s > ROTATION_SINE, s, 1.0), 1.0)
    out: FloatArray = vee * factor[..., None]
    wide = c < 0.0
    if np.any(wide):
        r, cw = rot[wide], c[wide]
        m = 0.5 * (r + np.swapaxes(r, -1, -2)) - cw[:, None, None] * np.eye(3)
        k = np.argmax(np.diagonal(m, axis1=-2, axis2=-1), axis=-1)
        rows = np.arange(k.size)
        u = m[rows, :, k] / np.sqrt((1.0 - cw) * m[rows, k, k])[:, None]
        flip = np.einsum("ni,ni->n", u, vee[wide]) < 0.0
        u[flip] *= -1.0
        out[wide] = angle[wide][:, None] * u
    return out


def reference_point(points: FloatArray) -> FloatArray:
    """The point a mechanism is computed about (the origin of its :class:`Program`), from its joint points
    ``points (J, 3)`` in world coordinates.

    The centroid ``c`` of the points, rounded to a multiple of ``g``, the smallest power of two at least
    four times the mechanism's extent ``e`` (the largest distance of a point from ``c``): within ``g/2``
    (per axis) of the centroid, so every computation runs on coordinates of the mechanism's own size
    wherever the mechanism is (a rigid motion does not change any answer: a mechanism 3 km away is not
    a mechanism whose moments are 3 km long); exact in binary; and the world origin itself for a
    mechanism within about ``2 e`` of it, whose computation is then the one in world coordinates, bit
    for bit. A mechanism of one point (all joints at one point: a spherical chain) is computed about
    that point.
    """
    if not points.size:
        return np.zeros(3)
    rows = points.tolist()  # a few dozen points: the centroid on plain floats (numpy's row-by-row sums)
    first = rows[0]
    if all(r == first for r in rows):  # one point: computed about it (its moments are then exact zeros)
        one: FloatArray = np.array(first) + 0.0
        return one
    sx = sy = sz = 0.0
    for x, y, z in rows:
        sx += x
        sy += y
        sz += z
    n = len(rows)
    c = np.array([sx / n, sy / n, sz / n])  # points.mean(axis=0)
    d = points - c
    extent = math.sqrt(float(np.max(np.einsum("ij,ij->i", d, d))))
    g = 2.0 ** math.ceil(math.log2(4.0 * extent))
    # np.round(c / g) * g + 0.0 (+ 0.0: no negative zeros); round() rounds half to even as np.round does
    return np.array([round(sx / n / g) * g + 0.0, round(sy / n / g) * g + 0.0, round(sz / n / g) * g + 0.0])
