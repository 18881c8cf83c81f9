"""Screw overlays: what to draw (STORM Table I primitives) as batches of lines and triangles.

Table I of the STORM paper (Sec. II-A) fixes the visual language:

- zero pitch: the axis line with a curved arrow around it;
- infinite pitch: a line with a pyramid arrowhead (no axis position: drawn at an anchor point);
- finite pitch: the axis with a transparent curved arrow (here a short helix whose sense and
  advance follow the pitch's sign);
- red for constraints (wrenches), black (dark grey) for freedoms (twists);
- translucent planes for the planes of joints; pencils and bundles as fans of member lines.

This module is plain NumPy: the overlays turn into one :class:`Primitives` batch of MuJoCo
``mjGEOM_LINE`` and ``mjGEOM_TRIANGLE`` shapes (size, position, orientation, colour), which
:mod:`storm_sim._render` copies into a ``mujoco.MjvScene``. Only these two cheap shapes are used:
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
from dataclasses import dataclass, fields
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
_COUNTS = ("arc_segments", "pencil_count", "bundle_count")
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
    arc advances along the axis by ``pitch · arc_angle``, clipped to ``helix_advance``; the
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
    helix_advance: float = 0.06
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
                ok = v >= 0.0 if f.name in (*_UNIT_RANGE, "helix_advance", "arc_position") else v > 0.0
                if not ok or (f.name in _UNIT_RANGE and v > 1.0):
                    raise ValueError(f"style.{f.name}: out of range, got {value!r}")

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
_LEVI_CIVITA = np.zeros((3, 3, 3))
_LEVI_CIVITA[[0, 1, 2], [1, 2, 0], [2, 0, 1]] = 1.0
_LEVI_CIVITA[[0, 2, 1], [2, 1, 0], [1, 0, 2]] = -1.0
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
        tm[:, :, 2] = _unit(_cross(e1, e2))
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
    out: FloatArray = v / np.maximum(np.sqrt(np.vecdot(v, v)), _TINY)[..., None]
    return out


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a × b`` over the last axis (broadcasting): one contraction with the Levi-Civita symbol
    (``np.cross``'s axis bookkeeping dominates on 3-vectors)."""
    out: FloatArray = np.einsum("ijk,...j,...k->...i", _LEVI_CIVITA, a, b)
    return out


def _frames_into(z: FloatArray, out: FloatArray) -> None:
    """Write :func:`frames` of ``z (n, 3)`` into ``out (n, 3, 3)``."""
    x = _unit(_cross(_EYE3[np.argmin(np.abs(z), axis=-1)], z))
    out[..., 0] = x
    out[..., 1] = _cross(z, x)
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
@dataclass(frozen=True)
class GlyphRows:
    """Screws to draw, one row each: ``coords (k, 6)``, ``rgba (k, 4)``, ``reference (k, 3)`` (the
    anchor), ``lengths (k,)`` metres, ``curved (k,)`` whether to add curved arrows, ``widths (k,)``
    line widths in pixels at 480 rows. The rows of all overlays are drawn in one batch."""

    coords: FloatArray
    rgba: FloatArray
    reference: FloatArray
    lengths: FloatArray
    curved: npt.NDArray[np.bool_]
    widths: FloatArray

    @classmethod
    def concatenate(cls, parts: Sequence[GlyphRows]) -> GlyphRows:
        return cls(*(np.concatenate([getattr(p, f.name) for p in parts]) for f in fields(cls)))


def _rows_of(value: npt.ArrayLike, k: int) -> FloatArray:
    """``k`` copies of the vector ``value`` as rows ``(k, m)``."""
    out: FloatArray = np.array(value, dtype=float)[None].repeat(k, axis=0)
    return out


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


_Parts = tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray,
               FloatArray, npt.NDArray[np.bool_]]
"""Lines ``(a, b, width, rgba)`` and triangles ``(v0, v1, v2, rgba, two_sided)`` for :func:`_assemble`."""


def _glyph_parts(rows: GlyphRows, style: OverlayStyle, scale: float, pixel_scale: float) -> _Parts:
    """The lines and triangles of :func:`screw_glyphs`, not yet assembled."""
    direction, point, pitch, code = _classify(rows.coords)
    colours = np.array(rows.rgba, dtype=float)
    finite = code == 1
    if finite.any():
        colours[finite, 3] *= style.finite_alpha
    widths = rows.widths * pixel_scale
    seg: list[tuple[FloatArray, FloatArray, FloatArray, FloatArray]] = []  # a, b, width, rgba
    tri: list[tuple[FloatArray, FloatArray, FloatArray, FloatArray, bool]] = []  # v0, v1, v2, rgba, 2-sided

    axial = code < 2
    n_axial = int(np.count_nonzero(axial))
    rot = frames(direction)  # one batch for the arcs and the pyramids
    if n_axial:
        if n_axial == axial.shape[0]:
            u, r, half, col = direction, point, rows.lengths / 2.0, colours
            ref, curved, w, h = rows.reference, rows.curved, widths, pitch
        else:
            u, r, half, col = direction[axial], point[axial], rows.lengths[axial] / 2.0, colours[axial]
            ref, curved, w, h = rows.reference[axial], rows.curved[axial], widths[axial], pitch[axial]
        centre = r + np.vecdot(ref - r, u)[:, None] * u
        hu = half[:, None] * u
        seg.append((centre - hu, centre + hu, w, col))
        if curved.any():
            at = (centre + style.arc_position * hu)[curved]
            arc_rot = rot[axial & rows.curved]
            arc_a, arc_b, arc_rgba, head = _curved_arrows(at, u[curved], h[curved], col[curved], style, scale,
                                                          arc_rot)
            seg.append((arc_a, arc_b, np.full(arc_a.shape[0], style.arc_width * pixel_scale), arc_rgba))
            tri.append((*head, True))

    if n_axial < axial.shape[0]:
        inf = ~axial
        anchor, u, length, col = rows.reference[inf], direction[inf], rows.lengths[inf], colours[inf]
        tall = np.minimum(style.pyramid_length * scale, length)
        base = anchor + (length / 2.0 - tall)[:, None] * u
        seg.append((anchor - (length / 2.0)[:, None] * u, base, widths[inf], col))
        tri.append((*_pyramids(base, u, tall, style.pyramid_width * scale, col, rot[inf]), False))

    la, lb, lw, lc = (np.concatenate([piece[i] for piece in seg]) for i in range(4))
    if not tri:
        return la, lb, lw, lc, _NONE3, _NONE3, _NONE3, _NONE4, np.zeros(0, bool)
    if len(tri) == 1:
        v0, v1, v2, tc, flag = tri[0]
        return la, lb, lw, lc, v0, v1, v2, tc, np.full(v0.shape[0], flag)
    v0, v1, v2, tc = (np.concatenate([t[i] for t in tri]) for i in range(4))
    two = np.concatenate([np.full(t[0].shape[0], t[4]) for t in tri])
    return la, lb, lw, lc, v0, v1, v2, tc, two


def screw_glyphs(rows: GlyphRows, style: OverlayStyle, scale: float, pixel_scale: float = 1.0) -> Primitives:
    """Table I glyphs of the screws in ``rows``, as one batch of lines and one of triangles.

    A zero- or finite-pitch screw is drawn as its axis segment of ``lengths[i]`` metres centred at
    the axis point nearest ``reference[i]``, plus (``curved[i]``) the curved arrow; an
    infinite-pitch screw as a segment through ``reference[i]`` ending in a square pyramid.
    Finite-pitch rows get their alpha multiplied by ``style.finite_alpha``. Line widths are
    multiplied by ``pixel_scale``.
    """
    if rows.coords.shape[0] == 0:
        return Primitives.empty()
    return _assemble(*_glyph_parts(rows, style, scale, pixel_scale))


def _curved_arrows(
    centre: FloatArray, u: FloatArray, pitch: FloatArray, rgba: FloatArray, style: OverlayStyle, scale: float,
    rot: FloatArray | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray, tuple[FloatArray, FloatArray, FloatArray, FloatArray]]:
    """Arcs (helices for finite pitch) around the axes ``u`` at ``centre``, ending in a flat
    double arrowhead (one triangle in the arc's plane, one through the axis direction).

    Each arc point is ``centre + ρ (cos φ e1 + sin φ e2) + (advance / angle) φ u``: the glyph is a
    fixed template in the axis frame (:func:`_arc_glyph_template`) plus the pitch's advance, turned
    into place by one matrix product per screw.
    ``rot``: ``frames(u)`` if already known (it is not modified).
    Returns the arc segments ``(a, b, rgba)`` and the arrowhead triangles ``(v0, v1, v2, rgba)``.
    """
    n = style.arc_segments
    rho, head_len = style.arc_radius * scale, style.head_length * scale
    const, along = _arc_glyph_template(float(style.arc_angle), n, rho, style.head_width * scale / 2.0)
    hadv = style.helix_advance * scale
    rate = np.minimum(np.maximum(pitch * style.arc_angle, -hadv), hadv) / style.arc_angle  # advance / radian
    local = const + rate[:, None, None] * along  # (k, n + 6, 3) in the frames (e1, e2, u)
    # The arrow's tip: the end point plus head_len along the unit tangent (-ρ sin, ρ cos, rate) / norm.
    tangent = np.array([-rho * math.sin(style.arc_angle), rho * math.cos(style.arc_angle), 0.0]) \
        + rate[:, None] * _EYE3[2]
    local[:, n + 1] += (head_len / np.sqrt(rho * rho + rate * rate))[:, None] * tangent
    rot = frames(u) if rot is None else rot
    pts = centre[:, None, :] + local @ rot.transpose(0, 2, 1)
    tri = pts[:, _arrowhead_rows(n)].transpose(1, 2, 0, 3).reshape(3, -1, 3)  # (vertex, triangle, 3)
    head = (tri[0], tri[1], tri[2], np.concatenate([rgba, rgba]))
    return pts[:, :n].reshape(-1, 3), pts[:, 1:n + 1].reshape(-1, 3), np.repeat(rgba, n, axis=0), head


@functools.lru_cache(maxsize=32)
def _arrowhead_rows(n: int) -> npt.NDArray[np.intp]:
    """Rows of :func:`_arc_glyph_template` (``n`` segments) making the two arrowhead triangles,
    ``(end + hw side, end - hw side, tip)`` and ``(end + hw u, end - hw u, tip)``, as ``(3, 2)``."""
    out = np.array([[n + 2, n + 4], [n + 3, n + 5], [n + 1, n + 1]])
    out.setflags(write=False)
    return out


@functools.lru_cache(maxsize=32)
def _arc_glyph_template(angle: float, n: int, rho: float, hw: float) -> tuple[FloatArray, FloatArray]:
    """The curved arrow in the frame ``(e1, e2, u)`` of its axis, as ``const + rate · along``:
    rows ``0..n`` the arc points ``(ρ cos φ, ρ sin φ, rate φ)``, ``φ`` evenly over ``[0, angle]``;
    row ``n + 1`` the end point (the tip before its tangent offset); rows ``n + 2..n + 5`` the end
    point plus and minus ``hw`` times the radial direction (``u × tangent`` up to sign) and ``u``."""
    phi = np.linspace(0.0, angle, n + 1)
    radial = np.array([math.cos(angle), math.sin(angle), 0.0])
    const = np.zeros((n + 6, 3))
    const[:n + 1, 0] = rho * np.cos(phi)
    const[:n + 1, 1] = rho * np.sin(phi)
    const[n + 1:] = const[n]
    const[n + 2] += hw * radial
    const[n + 3] -= hw * radial
    const[n + 4, 2] += hw
    const[n + 5, 2] -= hw
    along = np.zeros((n + 6, 3))
    along[:n + 1, 2] = phi
    along[n + 1:, 2] = angle
    const.setflags(write=False)
    along.setflags(write=False)
    return const, along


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
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be 4 numbers (r, g, b, a), got {value!r}") from None
    if arr.shape != (4,) or not np.all(np.isfinite(arr)) or np.any(arr < 0.0) or np.any(arr > 1.0):
        raise ValueError(f"{name}: must be 4 numbers in [0, 1] (r, g, b, a), got {value!r}")
    return (float(arr[0]), float(arr[1]), float(arr[2]), float(arr[3]))


def _point(value: object, name: str) -> FloatArray:
    try:
        out = np.array(value, dtype=float)  # a copy
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be 3 numbers, got {value!r}") from None
    if out.shape != (3,) or not np.isfinite(out).all():
        raise ValueError(f"{name}: must be 3 finite numbers, got {value!r}")
    out.setflags(write=False)
    return out


def _direction(value: object, name: str) -> FloatArray:
    arr = _point(value, name)
    n = math.sqrt(float(arr @ arr))
    if n == 0.0:
        raise ValueError(f"{name}: zero-length direction")
    out = arr / n
    out.setflags(write=False)
    return out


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

    def __post_init__(self) -> None:
        rows, role = _screw_rows(self.screws, self.role, "screws")
        object.__setattr__(self, "screws", rows)
        object.__setattr__(self, "role", role)
        if self.anchor is not None:
            object.__setattr__(self, "anchor", _point(self.anchor, "anchor"))
        if self.length is not None:
            object.__setattr__(self, "length", _positive(self.length, "length"))
        if self.rgba is not None:
            object.__setattr__(self, "rgba", _rgba(self.rgba, "rgba"))

    def glyph_rows(self, style: OverlayStyle, scale: float, centre: FloatArray) -> GlyphRows:
        """The rows to draw at scene ``scale`` (metres) around the model ``centre``."""
        k = self.screws.shape[0]
        length = self.length if self.length is not None else style.axis_length * scale
        reference = self.anchor if self.anchor is not None else np.asarray(centre, dtype=float)
        return GlyphRows(
            self.screws,
            _rows_of(self.rgba or style.role_rgba(str(self.role)), k),
            _rows_of(reference, k),
            np.full(k, length),
            np.ones(k, bool),
            np.full(k, style.line_width),
        )

    def primitives(
        self, style: OverlayStyle, scale: float, centre: FloatArray, pixel_scale: float = 1.0
    ) -> Primitives:
        """The shapes of this overlay at scene ``scale`` (metres) around the model ``centre``."""
        return screw_glyphs(self.glyph_rows(style, scale, centre), style, scale, pixel_scale)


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

    def __post_init__(self) -> None:
        object.__setattr__(self, "point", _point(self.point, "point"))
        object.__setattr__(self, "normal", _direction(self.normal, "normal"))
        if self.size is not None:
            object.__setattr__(self, "size", _positive(self.size, "size"))
        if self.rgba is not None:
            object.__setattr__(self, "rgba", _rgba(self.rgba, "rgba"))
        if self.u is not None:
            u = _point(self.u, "u")
            u = u - float(u @ self.normal) * self.normal
            if np.linalg.norm(u) <= 1e-9 * max(1.0, float(np.linalg.norm(self.u))):
                raise ValueError("u: must not be parallel to normal")
            object.__setattr__(self, "u", _direction(u, "u"))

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
        e1 = frames(self.normal[None])[0, :, 0] if self.u is None else self.u
        e2 = _cross(self.normal, e1)
        half = self.size if self.size is not None else style.plane_size * scale
        a, b, p = half * e1, half * e2, self.point
        return np.stack([p - a - b, p + a - b, p + a + b, p - a + b])

    def primitives(
        self, style: OverlayStyle, scale: float, centre: FloatArray, pixel_scale: float = 1.0
    ) -> Primitives:
        """Two two-sided triangles (a square)."""
        del centre, pixel_scale
        return _planes([self], style, scale)


def _planes(planes: Sequence[PlaneOverlay], style: OverlayStyle, scale: float) -> Primitives:
    """The squares of ``planes`` as two-sided triangles, two per plane, in one batch."""
    return triangles(*_plane_triangles(planes, style, scale), two_sided=True)


def _plane_triangles(
    planes: Sequence[PlaneOverlay], style: OverlayStyle, scale: float
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Vertices ``(v0, v1, v2)`` and colours of the two triangles of each plane's square."""
    normals = np.stack([p.normal for p in planes])
    if all(p.u is None for p in planes):
        e1 = frames(normals)[:, :, 0]
    else:
        rot = frames(normals)
        e1 = np.stack([rot[i, :, 0] if p.u is None else p.u for i, p in enumerate(planes)])
    half = np.array([style.plane_size * scale if p.size is None else p.size for p in planes])
    sides = np.empty((len(planes), 2, 3))  # half e1, half e2
    sides[:, 0] = e1
    sides[:, 1] = _cross(normals, e1)
    sides *= half[:, None, None]
    centre = np.stack([p.point for p in planes])
    corners = centre[:, None, :] + _PLANE_CORNERS @ sides  # (n, 4, 3)
    tri = corners[:, _PLANE_FACES].transpose(2, 1, 0, 3).reshape(3, -1, 3)  # (vertex, triangle, 3)
    rgba = np.array([p.rgba or style.plane_rgba for p in planes])
    return tri[0], tri[1], tri[2], np.concatenate([rgba, rgba])


# The square p ± a ± b counter-clockwise about the normal, as two triangles (0, 1, 2), (0, 2, 3).
_PLANE_CORNERS = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
_PLANE_FACES = np.array([[0, 1, 2], [0, 2, 3]])


class _CheckedBasis:
    """Basis rows ``(k, 6)`` built by :class:`PencilOverlay`'s constructors: finite, independent and
    read-only by construction, so ``__post_init__`` takes them without checking them again."""

    __slots__ = ("rows",)

    def __init__(self, rows: FloatArray) -> None:
        self.rows = rows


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

    def __post_init__(self) -> None:
        if isinstance(self.screws, _CheckedBasis):  # built by planar/bundle: valid by construction
            rows, role = self.screws.rows, self.role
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
        if self.count is not None and (not isinstance(self.count, int) or isinstance(self.count, bool)
                                       or self.count < 1):
            raise ValueError(f"count: must be a positive integer, got {self.count!r}")
        if self.anchor is not None:
            object.__setattr__(self, "anchor", _point(self.anchor, "anchor"))
        if self.length is not None:
            object.__setattr__(self, "length", _positive(self.length, "length"))
        if self.rgba is not None:
            object.__setattr__(self, "rgba", _rgba(self.rgba, "rgba"))

    @classmethod
    def planar(cls, point: npt.ArrayLike, normal: npt.ArrayLike, role: Role = "wrench",
               **kwargs: object) -> PencilOverlay:
        """The planar pencil of zero-pitch lines through ``point`` in the plane normal to ``normal``."""
        p = _point(point, "point")
        n = _direction(normal, "normal")
        d = frames(n[None])[0, :, :2].T  # two orthonormal directions in the plane
        basis = np.empty((2, 6))  # [d; p × d] (eq. 1, zero pitch), as Screw.from_axis(p, d, 0)
        basis[:, :3] = d
        basis[:, 3:] = _cross(p, d)
        basis.setflags(write=False)
        return cls(_CheckedBasis(basis), role, anchor=p, **kwargs)  # type: ignore[arg-type]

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
        ``θ = iπ/count``; a bundle uses ``count`` near-uniform points of a hemisphere.
        """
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

    def glyph_rows(self, style: OverlayStyle, scale: float, centre: FloatArray) -> GlyphRows:
        """The member rows to draw (axes only, thinner lines)."""
        anchor = self.anchor if self.anchor is not None else self.common_point(centre)
        members = self.members(style, scale, centre)
        n = members.shape[0]
        length = self.length if self.length is not None else style.axis_length * scale
        return GlyphRows(
            members,
            _rows_of(self.rgba or style.role_rgba(str(self.role)), n),
            _rows_of(anchor, n),
            np.full(n, length),
            np.zeros(n, bool),
            np.full(n, style.pencil_width),
        )

    def primitives(
        self, style: OverlayStyle, scale: float, centre: FloatArray, pixel_scale: float = 1.0
    ) -> Primitives:
        """The shapes of this overlay at scene ``scale`` (metres) around the model ``centre``."""
        return screw_glyphs(self.glyph_rows(style, scale, centre), style, scale, pixel_scale)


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
) -> Primitives:
    """All shapes of ``overlays`` at scene ``scale`` (metres) around ``centre``: the screws of every
    overlay in one batch, then the planes. Line widths are multiplied by ``pixel_scale`` (image
    height / 480). Turn the flat shapes to the camera with :meth:`Primitives.facing`."""
    items = [overlays] if isinstance(overlays, OVERLAY_TYPES) else list(overlays)
    c = np.asarray(centre, dtype=float)
    rows: list[GlyphRows] = []
    planes: list[PlaneOverlay] = []
    for i, item in enumerate(items):
        if isinstance(item, (ScrewOverlay, PencilOverlay)):
            rows.append(item.glyph_rows(style, scale, c))
        elif isinstance(item, PlaneOverlay):
            planes.append(item)
        else:
            raise ValueError(f"overlays[{i}]: expected ScrewOverlay, PlaneOverlay or PencilOverlay, "
                             f"got {type(item).__name__}")
    if not rows and not planes:
        return Primitives.empty()
    glyph_rows = rows[0] if len(rows) == 1 else GlyphRows.concatenate(rows) if rows else None
    if glyph_rows is None or glyph_rows.coords.shape[0] == 0:
        la, lb, lw, lc = _NONE3, _NONE3, np.zeros(0), _NONE4
        v0, v1, v2, tc, two = _NONE3, _NONE3, _NONE3, _NONE4, np.zeros(0, bool)
    else:
        la, lb, lw, lc, v0, v1, v2, tc, two = _glyph_parts(glyph_rows, style, scale, pixel_scale)
    if planes:  # after the screws' triangles, two-sided
        p0, p1, p2, pc = _plane_triangles(planes, style, scale)
        v0, v1, v2, tc = np.concatenate([v0, p0]), np.concatenate([v1, p1]), np.concatenate([v2, p2]), \
            np.concatenate([tc, pc])
        two = np.concatenate([two, np.ones(p0.shape[0], bool)])
    return _assemble(la, lb, lw, lc, v0, v1, v2, tc, two)
