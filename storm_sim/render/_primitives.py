"""Batches of MuJoCo shapes: the lines and triangles every overlay is drawn with.

A :class:`Primitives` batch holds ``mjGEOM_LINE`` and ``mjGEOM_TRIANGLE`` shapes (size, position,
orientation, colour) in the form ``mujoco.mjv_initGeom`` takes; :mod:`storm_sim.render._overlay_geoms`
copies them into a ``mujoco.MjvScene``. Only these two cheap shapes are used: on a CPU renderer (Mesa
llvmpipe) with multisampling every scene geom costs a draw call, and a MuJoCo capsule or box costs several
times a line or a triangle. Plain NumPy, batched over the last axis.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass, fields

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


class GeomType(enum.IntEnum):
    """The ``mujoco.mjtGeom`` codes used here (pinned against MuJoCo by tests/test_overlay.py)."""

    LINE = 103
    TRIANGLE = 108


@dataclass(frozen=True)
class Primitives:
    """A batch of ``n`` shapes in the form ``mujoco.mjv_initGeom`` takes.

    ``types (n,)`` :class:`GeomType` codes; ``sizes (n, 3)`` (line: width in pixels twice, length;
    triangle: 1, 1, 0 with the edge vectors in ``mats``); ``positions (n, 3)`` (line: its start;
    triangle: its first vertex); ``mats (n, 9)`` row-major, world = mat @ local; ``rgba (n, 4)``
    float32; ``two_sided (n,)`` flat triangles that :meth:`facing` turns to the camera.
    """

    types: npt.NDArray[np.int32]
    sizes: FloatArray
    positions: FloatArray
    mats: FloatArray
    rgba: npt.NDArray[np.float32]
    two_sided: npt.NDArray[np.bool_]

    @property
    def count(self) -> int:
        return int(self.types.shape[0])

    @classmethod
    def empty(cls) -> Primitives:
        return cls(np.zeros(0, np.int32), np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 9)),
                   np.zeros((0, 4), np.float32), np.zeros(0, bool))

    def facing(self, eye: npt.ArrayLike | None) -> Primitives:
        """A copy whose two-sided triangles are lit on the side that looks at the point ``eye``.

        MuJoCo draws both sides of a triangle but lights only the side its normal (the third
        column of ``mat``) points to; swapping the two edge columns flips it.
        """
        if eye is None or not np.any(self.two_sided):
            return self
        mats = self.mats.reshape(-1, 3, 3)
        to_eye = np.asarray(eye, dtype=float) - self.positions
        away = self.two_sided & (np.vecdot(mats[:, :, 2], to_eye) < 0.0)
        if not np.any(away):
            return self
        flipped = np.array(mats)
        flipped[away] = mats[away][:, :, [1, 0, 2]] * np.array([1.0, 1.0, -1.0])
        return Primitives(self.types, self.sizes, self.positions, flipped.reshape(-1, 9), self.rgba,
                          self.two_sided)

    @classmethod
    def concatenate(cls, parts: Sequence[Primitives]) -> Primitives:
        parts = [p for p in parts if p.count]
        if not parts:
            return cls.empty()
        if len(parts) == 1:
            return parts[0]
        return cls(*(np.concatenate([getattr(p, f.name) for p in parts]) for f in fields(cls)))


_EYE3 = np.eye(3)
_LINE_CODE, _TRIANGLE_CODE = int(GeomType.LINE), int(GeomType.TRIANGLE)


def _assemble(
    line_a: FloatArray, line_b: FloatArray, line_w: FloatArray, line_rgba: FloatArray,
    v0: FloatArray, v1: FloatArray, v2: FloatArray, tri_rgba: FloatArray, two_sided: npt.ArrayLike,
) -> Primitives:
    """Lines ``line_a -> line_b`` then triangles ``(v0, v1, v2)``, written into one batch (see
    :func:`lines` and :func:`triangles`); any part may have zero rows."""
    nl, nt = line_a.shape[0], v0.shape[0]
    n = nl + nt
    types = np.empty(n, np.int32)
    types[:nl] = _LINE_CODE
    types[nl:] = _TRIANGLE_CODE
    sizes = np.empty((n, 3))
    positions = np.empty((n, 3))
    mats = np.empty((n, 3, 3))
    rgba = np.empty((n, 4), np.float32)
    two = np.zeros(n, bool)
    if nl:
        d = line_b - line_a
        length = np.sqrt(np.vecdot(d, d))
        flat = length == 0.0
        z = d / np.where(flat, 1.0, length)[:, None]
        if flat.any():
            z[flat] = (0.0, 0.0, 1.0)
        _frames_into(z, mats[:nl])
        sizes[:nl, 0] = line_w
        sizes[:nl, 1] = line_w
        sizes[:nl, 2] = length
        positions[:nl] = line_a
        rgba[:nl] = line_rgba
    if nt:
        e1, e2 = v1 - v0, v2 - v0
        tm = mats[nl:]
        tm[:, :, 0] = e1
        tm[:, :, 1] = e2
        tm[:, :, 2] = _unit_in_place(_cross(e1, e2))
        sizes[nl:] = (1.0, 1.0, 0.0)
        positions[nl:] = v0
        rgba[nl:] = tri_rgba
        two[nl:] = two_sided
    return Primitives(types, sizes, positions, mats.reshape(n, 9), rgba, two)


_NONE3 = np.zeros((0, 3))
_TINY = float(np.finfo(float).tiny)
_NONE4 = np.zeros((0, 4))


def _unit(v: FloatArray) -> FloatArray:
    # A nonzero norm is at least ~1e-162 (v · v underflows only to zero below that), so the floor
    # only replaces an exact zero: the zero vector stays zero.
    norm = np.sqrt(np.vecdot(v, v))
    out: FloatArray = v / np.maximum(norm, _TINY, out=norm)[..., None]
    return out


def _unit_in_place(v: FloatArray) -> FloatArray:
    """:func:`_unit` of ``v``, written over ``v`` (a temporary)."""
    norm = np.sqrt(np.vecdot(v, v))
    out: FloatArray = np.divide(v, np.maximum(norm, _TINY, out=norm)[..., None], out=v)
    return out


_NEXT, _AFTER = np.array([1, 2, 0]), np.array([2, 0, 1])


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a × b`` over the last axis (broadcasting), as ``a₁b₂ - a₂b₁`` and its cyclic shifts
    (``np.cross``'s axis bookkeeping, or an einsum, costs several times more on 3-vectors)."""
    out: FloatArray = a.take(_NEXT, -1) * b.take(_AFTER, -1) - a.take(_AFTER, -1) * b.take(_NEXT, -1)
    return out


def _cross_into(a: FloatArray, b: FloatArray, out: FloatArray) -> None:
    """:func:`_cross` of ``a, b (n, 3)`` written into ``out (n, 3)`` (which may be a strided view)."""
    np.subtract(a.take(_NEXT, -1) * b.take(_AFTER, -1), a.take(_AFTER, -1) * b.take(_NEXT, -1), out=out)


def _frames_into(z: FloatArray, out: FloatArray) -> None:
    """Write :func:`frames` of ``z (n, 3)`` into ``out (n, 3, 3)``."""
    x = _unit_in_place(_cross(_EYE3.take(np.argmin(np.abs(z), axis=-1), 0), z))
    out[..., 0] = x
    _cross_into(z, x, out[..., 1])
    out[..., 2] = z


def frames(z: FloatArray) -> FloatArray:
    """Rotation matrices ``(n, 3, 3)`` whose third column is the unit vector ``z (n, 3)``.

    The first column is ``unit(a × z)`` with ``a`` the world axis least aligned with ``z``, so
    the frame is a deterministic function of ``z``.
    """
    out = np.empty((*z.shape, 3))
    _frames_into(z, out)
    return out


def lines(a: FloatArray, b: FloatArray, width: npt.ArrayLike, rgba: FloatArray) -> Primitives:
    """Lines from ``a (n, 3)`` to ``b (n, 3)``, ``width`` pixels (scalar or ``(n,)``).

    ``mjGEOM_LINE`` runs from ``pos`` along the frame's z axis for ``size[2]``.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return _assemble(a, b, np.asarray(width, dtype=float), np.asarray(rgba, dtype=float),
                     _NONE3, _NONE3, _NONE3, _NONE4, False)


def triangles(
    v0: FloatArray, v1: FloatArray, v2: FloatArray, rgba: FloatArray, two_sided: npt.ArrayLike = False
) -> Primitives:
    """Triangles ``(v0, v1, v2)`` (each ``(n, 3)``), lit on the side of ``(v1 - v0) × (v2 - v0)``;
    ``two_sided`` ones are turned to the camera by :meth:`Primitives.facing`.

    ``mjGEOM_TRIANGLE`` draws ``(0,0,0), (size0,0,0), (0,size1,0)`` in its frame; with size 1, 1
    and the edges as the first two columns of ``mat`` it lands exactly on the given vertices.
    """
    v0, v1, v2 = (np.asarray(v, dtype=float) for v in (v0, v1, v2))
    return _assemble(_NONE3, _NONE3, np.zeros(0), _NONE4, v0, v1, v2, np.asarray(rgba, dtype=float),
                     two_sided)


# Corners (counter-clockwise about the axis) of a unit square, and the 6 triangles of a closed
# pyramid over it (vertex 4 the apex): side faces lit outwards, the base backwards.
_SQUARE = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
_PYRAMID_FACES = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4], [0, 2, 1], [0, 3, 2]]).T


def _pyramids(
    base: FloatArray, axis: FloatArray, length: FloatArray, width: float, rgba: FloatArray,
    rot: FloatArray | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Vertices ``(v0, v1, v2)`` and colours of closed square pyramids, 6 triangles each: base
    centre ``base (n, 3)``, unit ``axis (n, 3)`` towards the apex at ``length (n,)``, base side
    ``width``; side faces ordered to be lit outwards, the base backwards. Face-major order
    (all first faces, then all second faces, ...). ``rot``: ``frames(axis)`` if already known."""
    n = base.shape[0]
    if rot is None:
        rot = frames(axis)
    verts = np.empty((5, n, 3))
    # corners: base + h (±e1 ±e2), one matmul of the square template with the frames' first columns
    verts[:4] = base + (rot[:, :, :2] @ ((width / 2.0) * _SQUARE.T)).transpose(2, 0, 1)
    verts[4] = base + length[:, None] * axis
    tri = verts[_PYRAMID_FACES].reshape(3, 6 * n, 3)
    return tri[0], tri[1], tri[2], np.concatenate([rgba] * 6)


def pyramids(
    base: FloatArray, axis: FloatArray, length: FloatArray, width: float, rgba: FloatArray
) -> Primitives:
    """Closed square pyramids as triangles (see :func:`_pyramids`)."""
    return triangles(*_pyramids(base, axis, length, width, rgba))
