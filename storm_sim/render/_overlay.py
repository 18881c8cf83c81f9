"""Screw overlays: what to draw (STORM Table I primitives) as batches of lines and triangles.

Table I of the STORM paper (Sec. II-A) fixes the visual language:

- zero pitch: the axis line with a curved arrow around it;
- infinite pitch: a line with a pyramid arrowhead (no axis position: drawn at an anchor point);
- finite pitch: the axis with a transparent curved arrow, here a helix of a few turns wound about
  the axis and ending in an arrowhead, its lead per turn ``2π·h`` (clipped to a visible range) and
  its hand following the pitch's sign: a coil at a glance, where a zero-pitch screw has one arc;
- red for constraints (wrenches), black (dark grey) for freedoms (twists);
- translucent planes for the planes of joints; pencils and bundles as fans of member lines.

This module is plain NumPy: the overlays turn into one :class:`Primitives` batch of MuJoCo
``mjGEOM_LINE`` and ``mjGEOM_TRIANGLE`` shapes (size, position, orientation, colour), which
:mod:`storm_sim.render._render` copies into a ``mujoco.MjvScene``. Only these two cheap shapes are used:
on a CPU renderer (Mesa llvmpipe) with multisampling, every scene geom costs a draw call, and a
MuJoCo capsule or box costs several times a line or a triangle. Lengths in :class:`OverlayStyle`
are fractions of a scene scale (by default the model's ``stat.extent``), line widths are pixels
of a 480-row image; lengths given on an overlay are metres.
"""

from __future__ import annotations

import enum
import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from typing import Literal

import numpy as np
import numpy.typing as npt

from storm_core import SCREW_RTOL, Screw, ScrewSystem, Twist, Wrench

FloatArray = npt.NDArray[np.float64]
RGBA = tuple[float, float, float, float]
Role = Literal["twist", "wrench", "screw"]
ROLES: tuple[str, ...] = ("twist", "wrench", "screw")


class GeomType(enum.IntEnum):
    """The ``mujoco.mjtGeom`` codes used here (pinned against MuJoCo by tests/test_overlay.py)."""

    LINE = 103
    TRIANGLE = 108


# ---- settings -----------------------------------------------------------------------------------
_COUNTS = ("arc_segments", "helix_segments", "pencil_count", "bundle_count")
_UNIT_RANGE = ("finite_alpha", "emission", "specular")


@dataclass(frozen=True)
class OverlayStyle:
    """Colours and sizes of the overlays.

    Colours are RGBA in [0, 1]; ``finite_alpha`` multiplies the alpha of finite-pitch screws
    (Table I: transparent). Lengths are fractions of the scene scale: the axis segment
    ``axis_length``; the curved arrow, an arc of ``arc_segments`` lines of radius ``arc_radius``
    spanning ``arc_angle`` radians counter-clockwise about the screw direction (right-hand rule),
    centred on the axis at ``arc_position`` of the half-length towards ``+s``, ending in a flat
    double arrowhead (two crossed triangles) of ``head_length`` and ``head_width``; a finite-pitch
    screw has instead a helix of ``helix_turns`` turns in ``helix_segments`` lines, of the same radius,
    centred at the same place, whose lead per turn is ``2π·pitch`` clipped to ``helix_lead_min`` ..
    ``helix_lead_max`` (right-handed for a positive pitch), ending in the same arrowhead; the
    infinite-pitch pyramid ``pyramid_length`` by ``pyramid_width``; planes of half-side
    ``plane_size``. Line widths (``line_width``, ``arc_width``, ``pencil_width``) are pixels at an
    image height of 480 and scale with the image height.
    """

    twist_rgba: RGBA = (0.10, 0.10, 0.10, 1.0)
    wrench_rgba: RGBA = (0.86, 0.06, 0.06, 1.0)
    screw_rgba: RGBA = (0.10, 0.35, 0.85, 1.0)
    plane_rgba: RGBA = (0.55, 0.55, 0.62, 0.30)
    finite_alpha: float = 0.4
    axis_length: float = 0.7
    line_width: float = 3.0
    arc_width: float = 2.5
    pencil_width: float = 2.0
    arc_radius: float = 0.05
    arc_angle: float = 1.5 * math.pi
    arc_segments: int = 6
    arc_position: float = 0.6
    helix_turns: float = 2.5
    helix_segments: int = 20
    helix_lead_min: float = 0.025
    helix_lead_max: float = 0.08
    head_length: float = 0.04
    head_width: float = 0.035
    pyramid_length: float = 0.07
    pyramid_width: float = 0.05
    plane_size: float = 0.35
    pencil_count: int = 7
    bundle_count: int = 12
    emission: float = 0.3
    specular: float = 0.2

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name.endswith("_rgba"):
                object.__setattr__(self, f.name, _rgba(value, f"style.{f.name}"))
            elif f.name in _COUNTS:
                if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                    raise ValueError(f"style.{f.name}: must be a positive integer, got {value!r}")
            else:
                v = _number(value, f"style.{f.name}")
                ok = v >= 0.0 if f.name in (*_UNIT_RANGE, "arc_position") else v > 0.0
                if not ok or (f.name in _UNIT_RANGE and v > 1.0):
                    raise ValueError(f"style.{f.name}: out of range, got {value!r}")
        if self.helix_lead_min > self.helix_lead_max:
            raise ValueError(f"style.helix_lead_min: must not exceed helix_lead_max "
                             f"({self.helix_lead_max!r}), got {self.helix_lead_min!r}")

    def role_rgba(self, role: str) -> RGBA:
        """The colour of a role: red for wrenches, dark grey for twists, blue for plain screws."""
        return {"twist": self.twist_rgba, "wrench": self.wrench_rgba, "screw": self.screw_rgba}[role]


# ---- primitive batches --------------------------------------------------------------------------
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


# ---- screw glyphs -------------------------------------------------------------------------------
_Axes = tuple[FloatArray, FloatArray, FloatArray, npt.NDArray[np.int64]]


def _classify(coords: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, npt.NDArray[np.int64]]:
    """Unit directions, axis points (NaN for infinite pitch), pitches and kind codes (0 zero,
    1 finite, 2 infinite pitch) of the rows ``coords (k, 6)``, batched.

    The decisions are :class:`storm_core.Screw`'s (``kind``, ``pitch``, ``point``, eq. 2) with
    its tolerance ``SCREW_RTOL``, computed in one pass (tests/test_overlay.py checks they agree).
    """
    s, s0 = coords[:, :3], coords[:, 3:]
    ss = np.vecdot(s, s)
    inf = np.sqrt(ss) <= SCREW_RTOL * np.sqrt(np.vecdot(s0, s0))
    any_inf = bool(inf.any())
    safe = np.where(inf, 1.0, ss) if any_inf else ss
    pitch = np.vecdot(s, s0) / safe
    point = _cross(s, s0) / safe[:, None]
    zero = np.abs(pitch) <= SCREW_RTOL * (1.0 + np.sqrt(np.vecdot(point, point)))
    if any_inf:
        zero &= ~inf
        pitch[inf] = np.inf
        point[inf] = np.nan
        direction = _unit(np.where(inf[:, None], s0, s))
    else:
        direction = _unit(s)
    code: npt.NDArray[np.int64] = np.where(inf, 2, 1 - zero.astype(np.int64))
    return direction, point, pitch, code


# ---- the glyph engine ---------------------------------------------------------------------------
# Every screw row is drawn from one template of M = n + 13 points (n = style.arc_segments; M = n + h + 19
# when some row has a finite pitch, h = style.helix_segments) in its axis frame (e1, e2, u) =
# frames(direction), with origin c the axis point nearest the row's reference (the reference itself for
# infinite pitch):
#   0, 1             the axis segment (0, 0, -half) -> (0, 0, end); end = half, or the pyramid's base
#                    half - tall for infinite pitch
#   2 .. n + 2       the curved arrow (ρ cos φ, ρ sin φ, a·half + rate·φ), φ evenly over [0, angle],
#                    a = style.arc_position, rate = the advance per radian (0 for zero pitch)
#   n + 3            the arrow's tip: the arc's end + g (-ρ sin angle, ρ cos angle, rate), g = head
#                    length / |tangent|
#   n + 4 .. n + 7   the arc's end ± hw along the radius and ± hw along u (the arrowhead bases)
#   n + 8 .. n + 11  the pyramid's base corners (± w/2, ± w/2, end), counter-clockwise about u
#   n + 12           the pyramid's apex (0, 0, half)
#   H = n + 13 ..    the finite-pitch helix: h + 1 points (ρ cos φ, ρ sin φ, a·half + rate·(φ - Φ/2)),
#                    φ evenly over [0, Φ], Φ = 2π·turns (centred where the arc is), then its tip and
#                    arrowhead bases as for the arc (H + h + 1 .. H + h + 5)
# Each point is linear in the row's coefficients (1, half, end, rate, g, g·rate): the points of all
# rows are one matrix product with a cached basis and one batched rotation into place. The lines and
# triangles are then gathered from the points with index arrays that depend only on which rows are
# of which kind (cached on that), never on coordinates.
_N_COEFF = 6
_EXTRA_POINTS = 13
_HELIX_EXTRA = 6


def _template_points(n: int, nh: int) -> int:
    """M, the template's point count, for ``n`` arc segments and ``nh`` helix segments (0: no helix)."""
    return n + _EXTRA_POINTS + (nh + _HELIX_EXTRA if nh else 0)


def _curve_into(b: FloatArray, start: int, n: int, angle: float, rho: float, hw: float, arc_position: float,
                shift: float) -> None:
    """Write the template rows of a curved arrow (``n + 6`` points from ``start``: ``n + 1`` on the curve
    ``(ρ cos φ, ρ sin φ, a·half + rate·(φ - shift))``, φ over [0, angle], the tip, the 4 arrowhead bases)."""
    one, half, _, rate, g, g_rate = range(_N_COEFF)
    phi = np.linspace(0.0, angle, n + 1)
    curve, tail = slice(start, start + n + 1), slice(start + n + 1, start + n + 6)
    end, tip = start + n, start + n + 1
    b[one, curve, 0] = rho * np.cos(phi)
    b[one, curve, 1] = rho * np.sin(phi)
    b[half, curve, 2] = arc_position
    b[rate, curve, 2] = phi - shift
    b[one, tail, :2] = b[one, end, :2]  # tip and arrowhead corners start from the curve's end
    b[half, tail, 2] = arc_position
    b[rate, tail, 2] = angle - shift
    b[g, tip, :2] = (-rho * math.sin(angle), rho * math.cos(angle))
    b[g_rate, tip, 2] = 1.0
    radial = hw * np.array([math.cos(angle), math.sin(angle)])
    b[one, tip + 1, :2] += radial
    b[one, tip + 2, :2] -= radial
    b[one, tip + 3, 2] += hw
    b[one, tip + 4, 2] -= hw


@functools.lru_cache(maxsize=32)
def _point_basis(n: int, angle: float, rho: float, hw: float, half_width: float, arc_position: float,
                 nh: int = 0, helix_angle: float = 5.0 * math.pi) -> FloatArray:
    """The template above as ``(6, M · 3)``: row ``j`` multiplies the ``j``-th coefficient (read-only);
    with the helix of ``nh`` segments over ``helix_angle`` radians if ``nh`` > 0."""
    one, half, end = 0, 1, 2
    b = np.zeros((_N_COEFF, _template_points(n, nh), 3))
    b[half, 0, 2] = -1.0
    b[end, 1, 2] = 1.0
    _curve_into(b, 2, n, angle, rho, hw, arc_position, 0.0)
    b[one, n + 8:n + 12, :2] = half_width * _SQUARE
    b[end, n + 8:n + 12, 2] = 1.0
    b[half, n + 12, 2] = 1.0
    if nh:
        _curve_into(b, n + _EXTRA_POINTS, nh, helix_angle, rho, hw, arc_position, helix_angle / 2.0)
    out = b.reshape(_N_COEFF, -1)
    out.setflags(write=False)
    return out


@functools.lru_cache(maxsize=32)
def _point_basis_homogeneous(n: int, angle: float, rho: float, hw: float, half_width: float,
                             arc_position: float, nh: int = 0, helix_angle: float = 5.0 * math.pi
                             ) -> FloatArray:
    """:func:`_point_basis` with a fourth coordinate, 1 (from the constant coefficient), per point:
    ``(6, M · 4)``, so that one matrix product with ``[Rᵀ; origin]`` places the points (read-only)."""
    b = np.zeros((_N_COEFF, _template_points(n, nh), 4))
    b[:, :, :3] = _point_basis(n, angle, rho, hw, half_width, arc_position, nh, helix_angle).reshape(
        _N_COEFF, -1, 3)
    b[0, :, 3] = 1.0
    out = b.reshape(_N_COEFF, -1)
    out.setflags(write=False)
    return out


@dataclass(frozen=True)
class _Gather:
    """Which template points make which shapes, for one pattern of row kinds (all read-only).

    Shapes ``p`` run lines first (``lines`` of them), then triangles; ``first[p]``, ``second[p]``
    index the point pool (line start/end; triangle ``v0``/``v1``), ``third[t]`` the triangles'
    ``v2``; ``colour[p]`` indexes the colour pool; ``arc_lines`` lines after the rows' axes are arcs.
    ``infinite``/``finite`` mark the rows of infinite/finite pitch (``infinite_column`` as ``(k, 1)``),
    ``two_sided_column`` the two-sided triangles as ``(triangles, 1)``; ``points``: the template's
    points per row (M), ``helix_segments``: the helix segments in it (0: no helix).
    """

    lines: int
    points: int
    helix_segments: int
    first: npt.NDArray[np.intp]
    second: npt.NDArray[np.intp]
    third: npt.NDArray[np.intp]
    colour: npt.NDArray[np.intp]
    types: npt.NDArray[np.int32]
    two_sided: npt.NDArray[np.bool_]
    sizes: FloatArray
    any_two_sided: bool
    two_sided_column: npt.NDArray[np.bool_]
    infinite: npt.NDArray[np.bool_]
    infinite_column: npt.NDArray[np.bool_]
    finite: npt.NDArray[np.bool_]
    any_infinite: bool
    any_finite: bool


@functools.lru_cache(maxsize=256)
def _gather(codes: bytes, curved: bytes, n: int, planes: int, nh: int = 20) -> _Gather:
    """:class:`_Gather` for rows whose kind codes (0 zero, 1 finite, 2 infinite pitch) and curved-arrow
    flags (1.0 or 0.0) are the bytes of float arrays ``codes`` and ``curved``, ``n`` arc segments (``nh``
    helix segments for the curved finite-pitch rows), then ``planes`` squares."""
    code = np.frombuffer(codes, dtype=np.float64)
    inf = code == 2.0
    finite = code == 1.0
    curved_rows = (np.frombuffer(curved, dtype=np.float64) != 0.0) & ~inf
    arcs = np.flatnonzero(curved_rows & ~finite)
    helices = np.flatnonzero(curved_rows & finite)
    pyr = np.flatnonzero(inf)
    k, m = inf.shape[0], _template_points(n, nh if finite.any() else 0)
    rows = np.arange(k)
    start = rows * m
    arc_a = (arcs[:, None] * m + 2 + np.arange(n)).ravel()
    hb = n + _EXTRA_POINTS  # the helix's first point
    helix_a = (helices[:, None] * m + hb + np.arange(nh)).ravel()
    heads = np.array([[n + 4, n + 5, n + 3], [n + 6, n + 7, n + 3]])  # (head, vertex), face-major below
    head_v = (heads.T[:, :, None] + arcs * m).reshape(3, -1)
    tip = hb + nh + 1
    helix_heads = np.array([[tip + 1, tip + 2, tip], [tip + 3, tip + 4, tip]])
    helix_v = (helix_heads.T[:, :, None] + helices * m).reshape(3, -1)
    pyr_v = ((_PYRAMID_FACES + n + 8)[:, :, None] + pyr * m).reshape(3, -1)
    plane_base = k * m + 4 * np.arange(planes)
    plane_v = (_PLANE_FACES.T[:, :, None] + plane_base).reshape(3, -1)
    tri_v = np.concatenate([head_v, helix_v, pyr_v, plane_v], axis=1)
    lines = k + arc_a.shape[0] + helix_a.shape[0]
    two_sided = np.concatenate([np.zeros(lines, bool), np.ones(head_v.shape[1] + helix_v.shape[1], bool),
                                np.zeros(pyr_v.shape[1], bool), np.ones(plane_v.shape[1], bool)])
    out = _Gather(
        lines=lines,
        points=m,
        helix_segments=nh if finite.any() else 0,
        first=np.concatenate([start, arc_a, helix_a, tri_v[0]]),
        second=np.concatenate([start + 1, arc_a + 1, helix_a + 1, tri_v[1]]),
        third=tri_v[2].copy(),
        colour=np.concatenate([rows, np.repeat(arcs, n), np.repeat(helices, nh), np.tile(arcs, 2),
                               np.tile(helices, 2), np.tile(pyr, 6), np.tile(k + np.arange(planes), 2)]),
        types=np.repeat(np.array([_LINE_CODE, _TRIANGLE_CODE], np.int32), [lines, tri_v.shape[1]]),
        two_sided=two_sided,
        sizes=np.repeat(np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]]), [lines, tri_v.shape[1]], axis=0),
        any_two_sided=bool(arcs.size or helices.size or planes),
        two_sided_column=two_sided[lines:, None].copy(),
        infinite=inf,
        infinite_column=inf[:, None].copy(),
        finite=finite,
        any_infinite=bool(inf.any()),
        any_finite=bool(finite.any()),
    )
    for f in fields(out):
        value = getattr(out, f.name)
        if isinstance(value, np.ndarray):
            value.setflags(write=False)
    return out


# The rows of all screw overlays as two arrays (one row per screw; see :func:`_glyph_points`):
# ``axes (k, 8)`` unit direction, axis point, pitch, kind code (0 zero, 1 finite, 2 infinite pitch,
# as a float); ``table (k, 17)`` reference point, length (m), line width (px), rgba, curved (1.0/0.0),
# then the template coefficients (1, half, end, rate, g, g·rate) with end = half and rate, g, g·rate
# still to fill, and the end of an infinite-pitch row (half - the pyramid's length).
_AXES_COLUMNS = 8
_TABLE_COLUMNS = 17
_COEF = slice(10, 10 + _N_COEFF)


def _pack_axes(axes: _Axes) -> FloatArray:
    """``axes (k, 8)`` from the tuple (directions, points, pitches, codes)."""
    direction, point, pitch, code = axes
    out = np.empty((code.shape[0], _AXES_COLUMNS))
    out[:, 0:3] = direction
    out[:, 3:6] = point
    out[:, 6] = pitch
    out[:, 7] = code
    return out


def _row_constants(reference: FloatArray, length: float, width: float, rgba: RGBA, curved: bool,
                   style: OverlayStyle, scale: float) -> list[float]:
    """One overlay's row of ``table`` (shared by all its screws)."""
    x, y, z = reference.tolist()
    half = length * 0.5
    return [x, y, z, length, width, *rgba, 1.0 if curved else 0.0, 1.0, half, half, 0.0, 0.0, 0.0,
            half - min(style.pyramid_length * scale, length)]


def _glyph_points(axes: FloatArray, table: FloatArray, idx: _Gather, style: OverlayStyle, scale: float,
                  out: FloatArray) -> None:
    """Write the template points of every row in world coordinates into ``out (k · M, 3)``."""
    k = axes.shape[0]
    direction, point, ref = axes[:, 0:3], axes[:, 3:6], table[:, 0:3]
    angle = float(style.arc_angle)
    rho, head = style.arc_radius * scale, style.head_length * scale
    coef = table[:, _COEF]  # 1, half, end (= half) from the overlays; the rest per screw
    rate = coef[:, 3]  # 0 from the overlays: zero pitch
    helix_angle = 2.0 * math.pi * float(style.helix_turns)
    if idx.any_finite:  # the helix advances by the pitch per radian, clipped to the visible leads
        per_radian = scale / (2.0 * math.pi)
        lo, hi = style.helix_lead_min * per_radian, style.helix_lead_max * per_radian
        pitch = np.where(idx.finite, axes[:, 6], 0.0)
        np.copysign(np.minimum(np.maximum(np.abs(pitch), lo), hi), pitch, out=rate, where=idx.finite)
    g = coef[:, 4]
    np.divide(head, np.sqrt(rho * rho + rate * rate), out=g)
    np.multiply(g, rate, out=coef[:, 5])
    if idx.any_infinite:
        r = np.where(idx.infinite_column, ref, point)  # infinite pitch: drawn through the reference
        np.copyto(coef[:, 2], table[:, 16], where=idx.infinite)  # ... ending in the pyramid's base
    else:
        r = point
    origin = r + np.vecdot(ref - r, direction)[:, None] * direction
    basis = _point_basis_homogeneous(style.arc_segments, angle, rho, style.head_width * scale / 2.0,
                                     style.pyramid_width * scale / 2.0, float(style.arc_position),
                                     idx.helix_segments, helix_angle)
    local = (coef @ basis).reshape(k, -1, 4)  # (x, y, z, 1) in each row's axis frame
    place = np.empty((k, 4, 3))  # [Rᵀ; origin]: world = local @ place
    _frames_into(direction, place[:, :3, :].transpose(0, 2, 1))
    place[:, 3, :] = origin
    np.matmul(local, place, out=out.reshape(k, -1, 3))


def _build(axes: FloatArray | None, table: FloatArray | None, planes: Sequence[PlaneOverlay],
           style: OverlayStyle, scale: float, pixel_scale: float, eye: FloatArray | None = None
           ) -> Primitives:
    """The shapes of the screw rows ``axes``, ``table`` (Table I glyphs) then of ``planes``; with
    ``eye``, as :meth:`Primitives.facing` of that.

    A zero- or finite-pitch screw is drawn as its axis segment of ``length`` metres centred at the axis
    point nearest its reference point, plus (``curved``) the curved arrow: an arc (for finite pitch a
    helix of ``helix_turns`` turns advancing ``pitch`` per radian, the lead clipped to ``helix_lead_min``
    .. ``helix_lead_max``) of radius ``arc_radius`` about the axis at ``arc_position`` of the half-length
    towards ``+s``, ending in a flat double arrowhead; an
    infinite-pitch screw as a segment through its reference point ending in a square pyramid.
    Finite-pitch rows get their alpha multiplied by ``style.finite_alpha``. Line widths are multiplied
    by ``pixel_scale``. All rows in one pass (see the template above).
    """
    n = style.arc_segments
    k = 0 if axes is None else axes.shape[0]
    n_planes = len(planes)
    if k == 0 and not n_planes:
        return Primitives.empty()
    if k:
        assert axes is not None and table is not None
        idx = _gather(axes[:, 7].tobytes(), table[:, 9].tobytes(), n, n_planes, style.helix_segments)
    else:
        idx = _gather(b"", b"", n, n_planes, style.helix_segments)
    km = k * idx.points
    pool = np.empty((km + 4 * n_planes, 3))
    colours = np.empty((k + n_planes, 4))
    if k:
        assert axes is not None and table is not None
        _glyph_points(axes, table, idx, style, scale, pool[:km])
        colours[:k] = table[:, 5:9]
        if idx.any_finite:  # finite pitch: translucent
            colours[:k, 3] *= np.where(idx.finite, float(style.finite_alpha), 1.0)
    if n_planes:
        _plane_corners_into(planes, style, scale, pool[km:], colours[k:])
    nl = idx.lines
    first = pool.take(idx.first, 0)
    edge = pool.take(idx.second, 0)
    edge -= first  # lines: start -> end; triangles: v1 - v0
    total = first.shape[0]
    mats = np.empty((total, 3, 3))
    sizes = idx.sizes.copy()
    a = np.empty((total, 3))  # crossed with b: the lines' first frame axis, the triangles' normal
    b = np.empty((total, 3))
    if nl:
        d = edge[:nl]
        length = np.sqrt(np.vecdot(d, d), out=sizes[:nl, 2])
        z = b[:nl]
        if np.count_nonzero(length) == nl:
            np.divide(d, length[:, None], out=z)
        else:
            flat = length == 0.0
            np.divide(d, np.where(flat, 1.0, length)[:, None], out=z)
            z[flat] = (0.0, 0.0, 1.0)
        _EYE3.take(np.argmin(np.abs(z), axis=-1), 0, out=a[:nl])  # frames(z): the least aligned axis
        assert table is not None
        sizes[:k, :2] = (table[:, 4] * pixel_scale)[:, None]
        sizes[k:nl, :2] = style.arc_width * pixel_scale
    if nl < total:
        np.subtract(pool.take(idx.third, 0), first[nl:], out=b[nl:])
        a[nl:] = edge[nl:]
    c = _cross(a, b)
    norm = np.sqrt(np.vecdot(c, c))
    np.maximum(norm, _TINY, out=norm)
    np.divide(c, norm[:, None], out=c)  # unit: the lines' first frame axis, the triangles' normal
    if nl:
        mats[:nl, :, 0] = c[:nl]
        # z × unit(e × z) = (e - (z · e) z) / |e × z| for the unit z and the world axis e (frames)
        ea = a[:nl]
        np.divide(ea - np.vecdot(z, ea)[:, None] * z, norm[:nl, None], out=mats[:nl, :, 1])
        mats[:nl, :, 2] = z
    if nl < total:
        e1, e2, normal = edge[nl:], b[nl:], c[nl:]
        tri = mats[nl:]
        tri[:, :, 0] = e1
        tri[:, :, 1] = e2
        tri[:, :, 2] = normal
        if eye is not None and idx.any_two_sided:  # turn two-sided triangles to the eye (facing)
            away = (np.vecdot(normal, eye - first[nl:]) < 0.0)[:, None]
            away &= idx.two_sided_column
            if np.count_nonzero(away):
                np.copyto(tri[:, :, 0], e2, where=away)
                np.copyto(tri[:, :, 1], e1, where=away)
                np.negative(normal, out=tri[:, :, 2], where=away)
    rgba = colours.take(idx.colour, 0).astype(np.float32)
    return Primitives(idx.types, sizes, first, mats.reshape(total, 9), rgba, idx.two_sided)


# ---- overlay descriptions -----------------------------------------------------------------------
def _number(value: object, name: str) -> float:
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name}: must be finite, got {value!r}")
    return v


def _rgba(value: object, name: str) -> RGBA:
    if isinstance(value, tuple) and len(value) == 4 and all(  # the common case, without NumPy
            isinstance(v, (int, float)) and not isinstance(v, bool) and 0.0 <= v <= 1.0 for v in value):
        return (float(value[0]), float(value[1]), float(value[2]), float(value[3]))
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be 4 numbers (r, g, b, a), got {value!r}") from None
    if arr.shape != (4,) or not np.all(np.isfinite(arr)) or np.any(arr < 0.0) or np.any(arr > 1.0):
        raise ValueError(f"{name}: must be 4 numbers in [0, 1] (r, g, b, a), got {value!r}")
    return (float(arr[0]), float(arr[1]), float(arr[2]), float(arr[3]))


def _vec3(value: object, name: str) -> tuple[float, float, float]:
    """The 3-vector ``value`` as plain floats, checked finite (one pass, no NumPy for an array)."""
    if type(value) is np.ndarray and value.dtype == np.float64 and value.shape == (3,):
        x, y, z = value.tolist()
    else:
        try:
            arr = np.array(value, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"{name}: must be 3 numbers, got {value!r}") from None
        if arr.shape != (3,):
            raise ValueError(f"{name}: must be 3 finite numbers, got {value!r}")
        x, y, z = arr.tolist()
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
        raise ValueError(f"{name}: must be 3 finite numbers, got {value!r}")
    return x, y, z


def _unit3(v: tuple[float, float, float], name: str) -> tuple[float, float, float]:
    """``v`` divided by its length; ``name``: zero-length direction if it is zero."""
    x, y, z = v
    n = math.sqrt(x * x + y * y + z * z)
    if n == 0.0:
        raise ValueError(f"{name}: zero-length direction")
    return x / n, y / n, z / n


def _frozen(v: Sequence[float] | FloatArray) -> FloatArray:
    """A read-only array of the floats ``v``."""
    out = np.array(v)
    out.setflags(write=False)
    return out


def _point(value: object, name: str) -> FloatArray:
    """A read-only copy of the 3-vector ``value``, checked finite."""
    return _frozen(_vec3(value, name))


def _frame3(z: tuple[float, float, float]) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """The first two columns of :func:`frames` for one unit vector ``z``, in plain floats
    (a NumPy batch of one costs tens of microseconds)."""
    z0, z1, z2 = z
    a0, a1, a2 = abs(z0), abs(z1), abs(z2)
    if a0 <= a1 and a0 <= a2:  # np.argmin: the first of equal minima
        x = (0.0, -z2, z1)  # e_x × z
    elif a1 <= a2:
        x = (z2, 0.0, -z0)  # e_y × z
    else:
        x = (-z1, z0, 0.0)  # e_z × z
    n = math.sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
    x0, x1, x2 = x[0] / n, x[1] / n, x[2] / n
    return (x0, x1, x2), (z1 * x2 - z2 * x1, z2 * x0 - z0 * x2, z0 * x1 - z1 * x0)


def _cross3(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float]:
    """``a × b`` of two 3-vectors in plain floats (as :func:`_cross`)."""
    return a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]


def _positive(value: object, name: str) -> float:
    v = _number(value, name)
    if v <= 0.0:
        raise ValueError(f"{name}: must be positive, got {value!r}")
    return v


def _screw_rows(screws: object, role: str | None, name: str) -> tuple[FloatArray, Role]:
    """Rows ``(k, 6)`` and the role: ScrewSystem (its basis, its role), Screw batch, or an array."""
    implied: str = "screw"
    if isinstance(screws, ScrewSystem):
        rows, implied = screws.basis, screws.role
    elif isinstance(screws, Screw):
        rows = np.atleast_2d(screws.coords)
        if isinstance(screws, (Twist, Wrench)):
            implied = "twist" if isinstance(screws, Twist) else "wrench"
    else:
        try:
            rows = np.asarray(screws, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(
                f"{name}: must be a ScrewSystem, a Screw or a (k, 6) array, got {screws!r}"
            ) from None
        if rows.ndim == 1:
            rows = rows[None]
        if rows.ndim != 2 or rows.shape[1] != 6:
            raise ValueError(f"{name}: expected shape (k, 6), got {rows.shape}")
    if not np.isfinite(rows).all():
        raise ValueError(f"{name}: contains NaN or infinite coordinates")
    nonzero = (rows != 0.0).any(axis=1)
    if not nonzero.all():
        raise ValueError(f"{name}: row {int(np.flatnonzero(~nonzero)[0])} is the zero 6-vector (not a screw)")
    chosen = implied if role is None else role
    if chosen not in ROLES:
        raise ValueError(f"role: must be one of {', '.join(ROLES)}, got {role!r}")
    out = np.array(rows, dtype=float)
    out.setflags(write=False)
    return out, chosen  # type: ignore[return-value]


def _check_glyph_options(overlay: ScrewOverlay | PencilOverlay) -> None:
    """Check and store the optional ``anchor`` (point), ``length`` (positive) and ``rgba`` of an overlay."""
    if overlay.anchor is not None:
        object.__setattr__(overlay, "anchor", _point(overlay.anchor, "anchor"))
    if overlay.length is not None:
        object.__setattr__(overlay, "length", _positive(overlay.length, "length"))
    if overlay.rgba is not None:
        object.__setattr__(overlay, "rgba", _rgba(overlay.rgba, "rgba"))


@dataclass(frozen=True)
class ScrewOverlay:
    """Screws drawn with the Table I primitives.

    ``screws``: a :class:`storm_core.ScrewSystem` (its basis is drawn, its role is the default),
    a ``Screw``/``Twist``/``Wrench`` (batch) or a ``(k, 6)`` array. ``role`` picks the colour:
    "wrench" red (constraints), "twist" dark grey (freedoms), "screw" blue. ``anchor (3,)``:
    where infinite-pitch screws are drawn and which point the axis segments are centred near
    (default: the model centre). ``length``: axis segment length in metres (default
    ``style.axis_length × scale``). ``rgba`` overrides the role colour.
    """

    screws: FloatArray
    role: Role | None = None
    anchor: FloatArray | None = None
    length: float | None = None
    rgba: RGBA | None = None
    _axes: FloatArray | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if isinstance(self.screws, _CheckedBasis):  # built by from_axes: valid by construction
            rows, role = self.screws.rows, self.role if self.role is not None else "screw"
            if role not in ROLES:
                raise ValueError(f"role: must be one of {', '.join(ROLES)}, got {role!r}")
        else:
            rows, role = _screw_rows(self.screws, self.role, "screws")
        object.__setattr__(self, "screws", rows)
        object.__setattr__(self, "role", role)
        _check_glyph_options(self)

    @classmethod
    def from_axes(
        cls, points: npt.ArrayLike, directions: npt.ArrayLike, pitches: npt.ArrayLike,
        role: Role | None = None, **kwargs: object,
    ) -> ScrewOverlay:
        """Unit screws on the axes through ``points (k, 3)`` along ``directions (k, 3)`` with
        ``pitches`` (``(k,)`` or one number; ``math.inf``: ``[0; u]``), in one batch: ``[u; r × u + h u]``
        with ``u`` the unit direction (eq. 1), as ``Screw.from_axis`` row by row. For screws
        recomputed at every frame, e.g. the joint axes of a simulation state
        (``data.xanchor``, ``data.xaxis``), without a validated ``Screw`` per frame.
        """
        r = np.asarray(points, dtype=float)
        d = np.asarray(directions, dtype=float)
        if d.ndim != 2 or d.shape[1] != 3:
            raise ValueError(f"directions: expected shape (k, 3), got {d.shape}")
        if r.shape != d.shape:
            raise ValueError(f"points: expected shape {d.shape} (one per direction), got {r.shape}")
        h = np.asarray(pitches, dtype=float)
        if h.ndim > 1 or (h.ndim == 1 and h.shape[0] != d.shape[0]):
            raise ValueError(f"pitches: expected one number or shape ({d.shape[0]},), got {h.shape}")
        # np.count_nonzero: the cheapest all/any test of a small array (a third of ndarray.all's cost)
        if np.count_nonzero(np.isfinite(r)) + np.count_nonzero(np.isfinite(d)) != 2 * d.size:
            raise ValueError("points, directions: must be finite")
        if (math.isnan(float(h)) if h.ndim == 0 else np.count_nonzero(np.isnan(h))):
            raise ValueError("pitches: must be numbers (NaN given)")
        norm = np.sqrt(np.vecdot(d, d))
        k = d.shape[0]
        if np.count_nonzero(norm) != k:
            raise ValueError(f"directions: row {int(np.flatnonzero(norm == 0.0)[0])} is zero-length")
        u = d / norm[:, None]
        pitch = h if h.ndim else np.full(k, float(h))
        inf = np.isinf(pitch)
        keep = np.subtract(1.0, inf)[:, None]  # 1 for finite pitch, 0 for infinite: no masks needed
        sign = np.copysign(inf, pitch)  # ±1 for infinite pitch, 0 otherwise
        finite = np.where(inf, 0.0, pitch)
        rows = np.empty((k, 6))
        np.multiply(u, keep, out=rows[:, :3])
        axis_moment = _cross(r, u)  # r × u: its norm is the axis' distance from the origin
        np.add(axis_moment * keep, (finite + sign)[:, None] * u, out=rows[:, 3:])
        axes = np.empty((k, _AXES_COLUMNS))  # direction, point, pitch, code (see _pack_axes)
        np.multiply(u, (np.subtract(1.0, inf) + sign)[:, None], out=axes[:, 0:3])  # s0 / |s0| if h = ∞
        axes[:, 3:6] = r
        axes[:, 6] = pitch
        code = axes[:, 7]
        np.multiply(inf, 2.0, out=code)
        nonzero = finite != 0.0
        if np.count_nonzero(nonzero):  # the zero-pitch test of _classify: |h| against the axis' distance + 1
            distance = np.sqrt(np.vecdot(axis_moment, axis_moment))
            code[nonzero & (np.abs(finite) > SCREW_RTOL * (1.0 + distance))] = 1.0
        rows.setflags(write=False)
        axes.setflags(write=False)
        out = cls(_CheckedBasis(rows), role, **kwargs)  # type: ignore[arg-type]
        object.__setattr__(out, "_axes", axes)
        return out

    def _glyph_part(self, style: OverlayStyle, scale: float, centre: FloatArray
                    ) -> tuple[FloatArray, list[float]]:
        """``axes (k, 8)`` and the shared ``table`` row of this overlay's screws (see :func:`_build`)."""
        length = self.length if self.length is not None else style.axis_length * scale
        reference = self.anchor if self.anchor is not None else centre
        axes = self._axes if self._axes is not None else _pack_axes(_classify(self.screws))
        return axes, _row_constants(reference, length, style.line_width,
                                    self.rgba or style.role_rgba(str(self.role)), True, style, scale)

    def primitives(
        self, style: OverlayStyle, scale: float, centre: FloatArray, pixel_scale: float = 1.0
    ) -> Primitives:
        """The shapes of this overlay at scene ``scale`` (metres) around the model ``centre``."""
        return build_primitives(self, style, scale, centre, pixel_scale)


@dataclass(frozen=True)
class PlaneOverlay:
    """A translucent square (a thin box) of half-side ``size`` metres in the plane through
    ``point`` with ``normal``; ``u`` orients its sides (default: :func:`frames`). Default size
    ``style.plane_size × scale``, default colour ``style.plane_rgba``."""

    point: FloatArray
    normal: FloatArray
    size: float | None = None
    rgba: RGBA | None = None
    u: FloatArray | None = None
    _sides: tuple[tuple[float, float, float], tuple[float, float, float]] = field(
        init=False, repr=False, compare=False)
    _at: tuple[float, float, float] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        point = _vec3(self.point, "point")
        normal = _unit3(_vec3(self.normal, "normal"), "normal")
        object.__setattr__(self, "point", _frozen(point))
        object.__setattr__(self, "normal", _frozen(normal))
        if self.size is not None:
            object.__setattr__(self, "size", _positive(self.size, "size"))
        if self.rgba is not None:
            object.__setattr__(self, "rgba", _rgba(self.rgba, "rgba"))
        # The unit sides (e1, e2) of the square, e2 = normal × e1, in plain floats: once per plane.
        if self.u is None:
            sides = _frame3(normal)
        else:
            u = _point(self.u, "u")
            u = u - float(u @ self.normal) * self.normal
            if np.linalg.norm(u) <= 1e-9 * max(1.0, float(np.linalg.norm(self.u))):
                raise ValueError("u: must not be parallel to normal")
            unit = _unit3(_vec3(u, "u"), "u")
            object.__setattr__(self, "u", _frozen(unit))
            sides = (unit, _cross3(normal, unit))
        object.__setattr__(self, "_sides", sides)
        object.__setattr__(self, "_at", point)

    @classmethod
    def through_points(
        cls, a: npt.ArrayLike, b: npt.ArrayLike, c: npt.ArrayLike, **kwargs: object
    ) -> PlaneOverlay:
        """The plane through three points, centred at their centroid, sides along ``b - a``."""
        pa, pb, pc = _point(a, "a"), _point(b, "b"), _point(c, "c")
        n = _cross(pb - pa, pc - pa)
        if np.linalg.norm(n) <= 1e-12 * max(1.0, float(np.linalg.norm(pb - pa) * np.linalg.norm(pc - pa))):
            raise ValueError("a, b, c: the three points are collinear (no unique plane)")
        return cls((pa + pb + pc) / 3.0, n, u=pb - pa, **kwargs)  # type: ignore[arg-type]

    def corners(self, style: OverlayStyle, scale: float) -> FloatArray:
        """The square's corners ``(4, 3)``, counter-clockwise about the normal."""
        half = self.size if self.size is not None else style.plane_size * scale
        a, b, p = half * np.array(self._sides[0]), half * np.array(self._sides[1]), self.point
        return np.stack([p - a - b, p + a - b, p + a + b, p - a + b])

    def primitives(
        self, style: OverlayStyle, scale: float, centre: FloatArray, pixel_scale: float = 1.0
    ) -> Primitives:
        """Two two-sided triangles (a square)."""
        del centre, pixel_scale
        return _planes([self], style, scale)


def _planes(planes: Sequence[PlaneOverlay], style: OverlayStyle, scale: float) -> Primitives:
    """The squares of ``planes`` as two-sided triangles, two per plane, in one batch."""
    return _build(None, None, planes, style, scale, 1.0)


def _plane_corners_into(planes: Sequence[PlaneOverlay], style: OverlayStyle, scale: float,
                        corners: FloatArray, rgba: FloatArray) -> None:
    """Write the corners ``(4 n, 3)`` of each plane's square, counter-clockwise about its normal (drawn
    as the triangles (0, 1, 2), (0, 2, 3)), and the colours ``(n, 4)``: p ± a ± b with a, b the half
    sides, in plain floats (a handful of 3-vectors)."""
    default = style.plane_size * scale
    out: list[tuple[float, float, float]] = []
    for p in planes:
        half = default if p.size is None else p.size
        (e0, e1, e2), (f0, f1, f2) = p._sides
        a0, a1, a2, b0, b1, b2 = half * e0, half * e1, half * e2, half * f0, half * f1, half * f2
        s0, s1, s2, d0, d1, d2 = a0 + b0, a1 + b1, a2 + b2, a0 - b0, a1 - b1, a2 - b2
        x, y, z = p._at
        out += [(x - s0, y - s1, z - s2), (x + d0, y + d1, z + d2), (x + s0, y + s1, z + s2),
                (x - d0, y - d1, z - d2)]
    corners[...] = out
    rgba[...] = [p.rgba or style.plane_rgba for p in planes]


# The square's corners are p ± a ± b counter-clockwise about the normal, drawn as two triangles.
_PLANE_FACES = np.array([[0, 1, 2], [0, 2, 3]])


class _CheckedBasis:
    """Rows ``(k, 6)`` built by :meth:`ScrewOverlay.from_axes` or :class:`PencilOverlay`'s constructors:
    finite, nonzero (independent for a pencil) and read-only by construction, so ``__post_init__``
    takes them without checking them again."""

    __slots__ = ("orthonormal", "rows")

    def __init__(self, rows: FloatArray, orthonormal: bool = False) -> None:
        self.rows = rows
        self.orthonormal = orthonormal  # unit, orthogonal direction parts


@dataclass(frozen=True)
class PencilOverlay:
    """A pencil (2-system) or bundle (3-system) drawn as ``count`` member lines.

    ``screws``: the basis ``(2, 6)`` or ``(3, 6)`` (array, ``Screw`` batch or ``ScrewSystem``).
    Members are unit combinations of an orthonormalized basis (:meth:`members`), so a planar pencil
    of lines through a point becomes an even fan in its plane. Each member is drawn as its axis
    (infinite-pitch members as pyramid arrows at the anchor), without curved arrows. ``anchor``
    defaults to the point nearest all the basis axes (the common point of a planar pencil).
    """

    screws: FloatArray
    role: Role | None = None
    count: int | None = None
    anchor: FloatArray | None = None
    length: float | None = None
    rgba: RGBA | None = None
    _orthonormal: bool = field(default=False, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        orthonormal = False
        if isinstance(self.screws, _CheckedBasis):  # built by planar/bundle: valid by construction
            rows, role, orthonormal = self.screws.rows, self.role, self.screws.orthonormal
            if role not in ROLES:
                raise ValueError(f"role: must be one of {', '.join(ROLES)}, got {role!r}")
        else:
            rows, role = _screw_rows(self.screws, self.role, "screws")
            if rows.shape[0] not in (2, 3):
                raise ValueError(f"screws: a pencil needs 2 screws and a bundle 3, got {rows.shape[0]}")
            unit = rows / np.linalg.norm(rows, axis=1, keepdims=True)
            if np.linalg.matrix_rank(unit, tol=1e-9) < rows.shape[0]:
                raise ValueError("screws: the basis rows are linearly dependent")
        object.__setattr__(self, "screws", rows)
        object.__setattr__(self, "role", role)
        object.__setattr__(self, "_orthonormal", orthonormal)
        if self.count is not None and (not isinstance(self.count, int) or isinstance(self.count, bool)
                                       or self.count < 1):
            raise ValueError(f"count: must be a positive integer, got {self.count!r}")
        _check_glyph_options(self)

    @classmethod
    def planar(cls, point: npt.ArrayLike, normal: npt.ArrayLike, role: Role = "wrench",
               **kwargs: object) -> PencilOverlay:
        """The planar pencil of zero-pitch lines through ``point`` in the plane normal to ``normal``."""
        p = _vec3(point, "point")
        x, y = _frame3(_unit3(_vec3(normal, "normal"), "normal"))  # orthonormal directions in the plane
        # [d; p × d] (eq. 1, zero pitch), as Screw.from_axis(p, d, 0)
        basis = _frozen(np.array([[*x, *_cross3(p, x)], [*y, *_cross3(p, y)]]))
        return cls(_CheckedBasis(basis, orthonormal=True), role, anchor=_frozen(p),  # type: ignore[arg-type]
                   **kwargs)  # type: ignore[arg-type]

    @classmethod
    def bundle(cls, point: npt.ArrayLike, role: Role = "wrench", **kwargs: object) -> PencilOverlay:
        """The bundle (star) of zero-pitch lines through ``point``: all directions."""
        p = _point(point, "point")
        basis = Screw.from_axis(np.stack([p, p, p]), np.eye(3), 0.0).coords
        return cls(basis, role, anchor=p, **kwargs)  # type: ignore[arg-type]

    def member_count(self, style: OverlayStyle) -> int:
        if self.count is not None:
            return self.count
        return style.pencil_count if self.screws.shape[0] == 2 else style.bundle_count

    def common_point(self, centre: FloatArray) -> FloatArray:
        """The point nearest (least squares) all finite-pitch basis axes, pulled slightly towards
        ``centre`` so that parallel axes still give one point; ``centre`` if all are infinite pitch."""
        direction, point, _, code = _classify(self.screws)
        c = np.asarray(centre, dtype=float)
        finite = code < 2
        if not np.any(finite):
            return c
        u, r = direction[finite], point[finite]
        proj = np.eye(3)[None] - u[:, :, None] * u[:, None, :]
        eps = 1e-6 * u.shape[0]
        lhs = proj.sum(0) + eps * np.eye(3)
        rhs = np.einsum("kij,kj->i", proj, r) + eps * c
        out: FloatArray = np.linalg.solve(lhs, rhs)
        return out

    def members(self, style: OverlayStyle, scale: float, centre: FloatArray) -> FloatArray:
        """Member screws ``(count, 6)``: ``c · T B`` for unit coefficient vectors ``c``.

        ``T`` makes the rows of ``T B`` orthonormal in their direction parts when those are
        independent (so the member directions are evenly spread), otherwise in the 6-vector metric
        with moments about the anchor divided by ``scale``. A pencil uses ``c = (cos θ, sin θ)``,
        ``θ = iπ/count``; a bundle uses ``count`` near-uniform points of a hemisphere. A pencil made
        by :meth:`planar` has orthonormal direction parts already (``T`` = identity): its fan starts
        at its first basis line.
        """
        if self._orthonormal:
            coeff = _member_coefficients(self.screws.shape[0], self.member_count(style))
            fan: FloatArray = coeff @ self.screws
            return fan
        b = self.screws / np.sqrt(np.vecdot(self.screws, self.screws))[:, None]
        d = b[:, :3]
        uu, s, _ = np.linalg.svd(d, full_matrices=False)
        if not s[-1] > 1e-6 * max(s[0], 1e-300):
            a = self.anchor if self.anchor is not None else self.common_point(centre)
            metric = np.concatenate([d, (b[:, 3:] - _cross(a, d)) / scale], axis=1)
            uu, s, _ = np.linalg.svd(metric, full_matrices=False)
        t = (uu / s[None, :]).T  # rows of t @ metric are orthonormal
        out: FloatArray = _member_coefficients(b.shape[0], self.member_count(style)) @ t @ b
        return out

    def _glyph_part(self, style: OverlayStyle, scale: float, centre: FloatArray
                    ) -> tuple[FloatArray, list[float]]:
        """``axes (count, 8)`` and the shared ``table`` row of the member lines (see :func:`_build`)."""
        anchor = self.anchor if self.anchor is not None else self.common_point(centre)
        length = self.length if self.length is not None else style.axis_length * scale
        constants = _row_constants(anchor, length, style.pencil_width,
                                   self.rgba or style.role_rgba(str(self.role)), False, style, scale)
        if not self._orthonormal:
            return _pack_axes(_classify(self.members(style, scale, centre))), constants
        # planar: unit zero-pitch lines through the anchor by construction
        coeff = _member_coefficients(self.screws.shape[0], self.member_count(style))
        axes = np.zeros((coeff.shape[0], _AXES_COLUMNS))
        np.matmul(coeff, self.screws[:, :3], out=axes[:, 0:3])
        axes[:, 3:6] = anchor
        return axes, constants

    def primitives(
        self, style: OverlayStyle, scale: float, centre: FloatArray, pixel_scale: float = 1.0
    ) -> Primitives:
        """The shapes of this overlay at scene ``scale`` (metres) around the model ``centre``."""
        return build_primitives(self, style, scale, centre, pixel_scale)


@functools.lru_cache(maxsize=64)
def _member_coefficients(k: int, count: int) -> FloatArray:
    """Unit coefficient vectors ``(count, k)`` of :meth:`PencilOverlay.members` (read-only)."""
    if k == 2:
        theta = np.pi * np.arange(count) / count
        coeff = np.stack([np.cos(theta), np.sin(theta)], axis=1)
    else:
        i = np.arange(count) + 0.5
        z = 1.0 - i / count  # upper hemisphere, equal-area rings
        ang = np.pi * (3.0 - math.sqrt(5.0)) * i
        rr = np.sqrt(1.0 - z * z)
        coeff = np.stack([rr * np.cos(ang), rr * np.sin(ang), z], axis=1)
    coeff.setflags(write=False)
    return coeff


Overlay = ScrewOverlay | PlaneOverlay | PencilOverlay
OVERLAY_TYPES = (ScrewOverlay, PlaneOverlay, PencilOverlay)


def build_primitives(
    overlays: Overlay | Sequence[Overlay],
    style: OverlayStyle,
    scale: float,
    centre: npt.ArrayLike,
    pixel_scale: float = 1.0,
    eye: npt.ArrayLike | None = None,
) -> Primitives:
    """All shapes of ``overlays`` at scene ``scale`` (metres) around ``centre``: the screws of every
    overlay in one batch, then the planes. Line widths are multiplied by ``pixel_scale`` (image
    height / 480). The flat shapes are turned to the point ``eye`` if given (as
    :meth:`Primitives.facing` does, in the same pass)."""
    items = [overlays] if isinstance(overlays, OVERLAY_TYPES) else list(overlays)
    c = np.asarray(centre, dtype=float)
    parts: list[FloatArray] = []
    constants: list[list[float]] = []
    planes: list[PlaneOverlay] = []
    for i, item in enumerate(items):
        if isinstance(item, (ScrewOverlay, PencilOverlay)):
            axes, row = item._glyph_part(style, scale, c)
            parts.append(axes)
            constants.append(row)
        elif isinstance(item, PlaneOverlay):
            planes.append(item)
        else:
            raise ValueError(f"overlays[{i}]: expected ScrewOverlay, PlaneOverlay or PencilOverlay, "
                             f"got {type(item).__name__}")
    all_axes: FloatArray | None = None
    table: FloatArray | None = None
    if len(parts) == 1:
        all_axes, table = parts[0], np.array(constants).repeat(parts[0].shape[0], axis=0)
    elif parts:
        all_axes = np.concatenate(parts)
        table = np.array(constants).repeat([p.shape[0] for p in parts], axis=0)
    return _build(all_axes, table, planes, style, scale, pixel_scale,
                  None if eye is None else np.asarray(eye, dtype=float))
