"""Small geometry helpers of the library's builders: unit axes, vectors in the ``z = 0`` plane, rotations
(Rodrigues) and the intersection of two circles. World frame: ``z`` up.
"""

from __future__ import annotations

import math

import numpy as np

from storm_core._validate import FloatArray

X = np.array([1.0, 0.0, 0.0])
Y = np.array([0.0, 1.0, 0.0])
Z = np.array([0.0, 0.0, 1.0])


def unit_vector(v: FloatArray) -> FloatArray:
    """``v / |v|`` (a 3-vector on plain floats, the roundings of ``v / np.linalg.norm(v)``)."""
    x, y, z = v.tolist()
    n = math.sqrt(x * x + y * y + z * z)
    if not 0.0 < n < math.inf:  # zero, overflowing or not finite: as numpy says it
        out: FloatArray = v / np.linalg.norm(v)
        return out
    return np.array([x / n, y / n, z / n])


def cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a × b`` of two 3-vectors on plain floats (the roundings of ``np.cross``: each entry a difference of
    two products), where a numpy call costs more than the arithmetic."""
    ax, ay, az = a.tolist()
    bx, by, bz = b.tolist()
    return np.array([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx])


def vec(*xs: float) -> FloatArray:
    """The numbers ``xs`` as a float vector."""
    return np.array(xs, dtype=float)


def radial(t: float) -> FloatArray:
    """The unit vector of the ``z = 0`` plane at the angle ``t`` from ``x``."""
    return vec(math.cos(t), math.sin(t), 0.0)


def tangent(t: float) -> FloatArray:
    """``z × radial(t)``: the unit tangent of the circle about ``z`` at the angle ``t``."""
    return vec(-math.sin(t), math.cos(t), 0.0)


def rotation(axis: FloatArray, angle: float) -> FloatArray:
    """Rotation matrix about the unit ``axis`` by ``angle`` (Rodrigues)."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    out: FloatArray = np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)
    return out


def positive(value: float, name: str) -> float:
    """``value`` as a float; a length that is not positive and finite raises a ``ValueError`` naming it."""
    v = float(value)
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name}: must be a positive length in metres, got {value!r}")
    return v


def circle_point(a: FloatArray, ra: float, b: FloatArray, rb: float, left: bool, what: str) -> FloatArray:
    """The point of the plane ``z = a_z`` at distance ``ra`` from ``a`` and ``rb`` from ``b`` (``a_z = b_z``),
    on the left of ``a → b`` (or the right). Tangent circles give their single common point."""
    d = b - a
    dist = float(np.linalg.norm(d))
    if dist == 0.0 or dist > ra + rb + 1e-12 or dist < abs(ra - rb) - 1e-12:
        raise ValueError(f"{what}: links cannot close (distance {dist:.4g}, lengths {ra:.4g}, {rb:.4g} m)")
    e = d / dist
    along = (ra * ra - rb * rb + dist * dist) / (2.0 * dist)
    h = math.sqrt(max(ra * ra - along * along, 0.0))
    side = cross(Z, e)
    out: FloatArray = a + along * e + (h if left else -h) * side
    return out
