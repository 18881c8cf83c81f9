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
        away = self.two_sided & (np.einsum("ij,ij->i", mats[:, :, 2], to_eye) < 0.0)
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


def _batch(kind: GeomType, sizes: FloatArray, pos: FloatArray, mats: FloatArray, rgba: FloatArray,
           two_sided: npt.ArrayLike = False) -> Primitives:
    n = pos.shape[0]
    return Primitives(
        np.full(n, int(kind), np.int32),
        np.ascontiguousarray(sizes, dtype=float).reshape(n, 3),
        np.ascontiguousarray(pos, dtype=float).reshape(n, 3),
        np.ascontiguousarray(mats, dtype=float).reshape(n, 9),
        np.ascontiguousarray(np.broadcast_to(rgba, (n, 4)), dtype=np.float32),
        np.array(np.broadcast_to(two_sided, (n,)), dtype=bool),
    )


def _unit(v: FloatArray) -> FloatArray:
    n = np.sqrt(np.einsum("...i,...i->...", v, v))[..., None]
    out: FloatArray = v / np.where(n == 0.0, 1.0, n)
    return out


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a × b`` for ``(n, 3)`` arrays (``np.cross`` without its axis bookkeeping, which dominates here)."""
    a, b = np.broadcast_arrays(a, b)
    out = np.empty(a.shape)
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def frames(z: FloatArray) -> FloatArray:
    """Rotation matrices ``(n, 3, 3)`` whose third column is the unit vector ``z (n, 3)``.

    The first column is ``unit(a × z)`` with ``a`` the world axis least aligned with ``z``, so
    the frame is a deterministic function of ``z``.
    """
    helper = np.eye(3)[np.argmin(np.abs(z), axis=-1)]
    out = np.empty((*z.shape, 3))
    out[..., 0] = x = _unit(_cross(helper, z))
    out[..., 1] = _cross(z, x)
    out[..., 2] = z
    return out


def lines(a: FloatArray, b: FloatArray, width: npt.ArrayLike, rgba: FloatArray) -> Primitives:
    """Lines from ``a (n, 3)`` to ``b (n, 3)``, ``width`` pixels (scalar or ``(n,)``).

    ``mjGEOM_LINE`` runs from ``pos`` along the frame's z axis for ``size[2]``.
    """
    d = b - a
    length = np.sqrt(np.einsum("ij,ij->i", d, d))
    z = np.where(length[:, None] > 0.0, d / np.where(length == 0.0, 1.0, length)[:, None], [0.0, 0.0, 1.0])
    w = np.broadcast_to(width, length.shape)
    return _batch(GeomType.LINE, np.stack([w, w, length], -1), a, frames(z), rgba)


def triangles(
    v0: FloatArray, v1: FloatArray, v2: FloatArray, rgba: FloatArray, two_sided: npt.ArrayLike = False
) -> Primitives:
    """Triangles ``(v0, v1, v2)`` (each ``(n, 3)``), lit on the side of ``(v1 - v0) × (v2 - v0)``;
    ``two_sided`` ones are turned to the camera by :meth:`Primitives.facing`.

    ``mjGEOM_TRIANGLE`` draws ``(0,0,0), (size0,0,0), (0,size1,0)`` in its frame; with size 1, 1
    and the edges as the first two columns of ``mat`` it lands exactly on the given vertices.
    """
    e1, e2 = v1 - v0, v2 - v0
    normal = _unit(_cross(e1, e2))
    n = v0.shape[0]
    sizes = np.tile([1.0, 1.0, 0.0], (n, 1))
    return _batch(GeomType.TRIANGLE, sizes, v0, np.stack([e1, e2, normal], axis=-1), rgba, two_sided)


def _pyramids(
    base: FloatArray, axis: FloatArray, length: FloatArray, width: float, rgba: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Vertices ``(v0, v1, v2)`` and colours of closed square pyramids, 6 triangles each: base
    centre ``base (n, 3)``, unit ``axis (n, 3)`` towards the apex at ``length (n,)``, base side
    ``width``; side faces ordered to be lit outwards, the base backwards."""
    rot = frames(axis)
    h = width / 2.0
    e1, e2 = h * rot[:, :, 0], h * rot[:, :, 1]
    c = [base + e1 + e2, base - e1 + e2, base - e1 - e2, base + e1 - e2]  # counter-clockwise about axis
    apex = base + length[:, None] * axis
    v0 = np.concatenate([c[0], c[1], c[2], c[3], c[0], c[0]])
    v1 = np.concatenate([c[1], c[2], c[3], c[0], c[2], c[3]])
    v2 = np.concatenate([apex, apex, apex, apex, c[1], c[2]])
    return v0, v1, v2, np.tile(rgba, (6, 1))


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


def _classify(coords: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, npt.NDArray[np.int64]]:
    """Unit directions, axis points (NaN for infinite pitch), pitches and kind codes (0 zero,
    1 finite, 2 infinite pitch) of the rows ``coords (k, 6)``, batched.

    The decisions are :class:`storm_core.Screw`'s (``kind``, ``pitch``, ``point``, eq. 2) with
    its tolerance ``SCREW_RTOL``, computed in one pass (tests/test_overlay.py checks they agree).
    """
    s, s0 = coords[:, :3], coords[:, 3:]
    ss = np.einsum("ij,ij->i", s, s)
    inf = np.sqrt(ss) <= SCREW_RTOL * np.sqrt(np.einsum("ij,ij->i", s0, s0))
    safe = np.where(inf, 1.0, ss)
    pitch = np.where(inf, np.inf, np.einsum("ij,ij->i", s, s0) / safe)
    point = np.where(inf[:, None], np.nan, _cross(s, s0) / safe[:, None])
    direction = _unit(np.where(inf[:, None], s0, s))
    zero = ~inf & (np.abs(np.where(inf, 0.0, pitch)) <= SCREW_RTOL * (1.0 + np.linalg.norm(
        np.nan_to_num(point), axis=1)))
    code = np.where(inf, 2, np.where(zero, 0, 1))
    return direction, point, pitch, code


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
    direction, point, pitch, code = _classify(rows.coords)
    colours = np.array(rows.rgba, dtype=float)
    colours[code == 1, 3] *= style.finite_alpha
    widths = rows.widths * pixel_scale
    seg: list[tuple[FloatArray, FloatArray, FloatArray, FloatArray]] = []  # a, b, width, rgba
    tri: list[tuple[FloatArray, FloatArray, FloatArray, FloatArray, bool]] = []  # v0, v1, v2, rgba, 2-sided

    axial = code < 2
    if np.any(axial):
        u, r, half = direction[axial], point[axial], rows.lengths[axial] / 2.0
        col = colours[axial]
        centre = r + np.einsum("ij,ij->i", rows.reference[axial] - r, u)[:, None] * u
        seg.append((centre - half[:, None] * u, centre + half[:, None] * u, widths[axial], col))
        arc = rows.curved[axial]
        if np.any(arc):
            at = centre[arc] + (style.arc_position * half[arc])[:, None] * u[arc]
            arc_seg, head = _curved_arrows(at, u[arc], pitch[axial][arc], col[arc], style, scale)
            arc_width = np.full(arc_seg[0].shape[0], style.arc_width * pixel_scale)
            seg.append((arc_seg[0], arc_seg[1], arc_width, arc_seg[2]))
            tri.append((*head, True))

    inf = ~axial
    if np.any(inf):
        anchor, u, length = rows.reference[inf], direction[inf], rows.lengths[inf]
        tall = np.minimum(style.pyramid_length * scale, length)
        base = anchor + (length / 2.0 - tall)[:, None] * u
        seg.append((anchor - (length / 2.0)[:, None] * u, base, widths[inf], colours[inf]))
        tri.append((*_pyramids(base, u, tall, style.pyramid_width * scale, colours[inf]), False))

    parts = [lines(*(np.concatenate([piece[i] for piece in seg]) for i in range(4)))]
    if tri:
        v0, v1, v2, rgba = (np.concatenate([t[i] for t in tri]) for i in range(4))
        two = np.concatenate([np.full(t[0].shape[0], t[4]) for t in tri])
        parts.append(triangles(v0, v1, v2, rgba, two))
    return Primitives.concatenate(parts)


def _curved_arrows(
    centre: FloatArray, u: FloatArray, pitch: FloatArray, rgba: FloatArray, style: OverlayStyle, scale: float
) -> tuple[tuple[FloatArray, FloatArray, FloatArray], tuple[FloatArray, FloatArray, FloatArray, FloatArray]]:
    """Arcs (helices for finite pitch) around the axes ``u`` at ``centre``, ending in a flat
    double arrowhead (one triangle in the arc's plane, one through the axis direction).

    Returns the arc segments ``(a, b, rgba)`` and the arrowhead triangles ``(v0, v1, v2, rgba)``.
    """
    n = style.arc_segments
    rot = frames(u)
    e1, e2 = rot[:, :, 0], rot[:, :, 1]
    phi = np.linspace(0.0, style.arc_angle, n + 1)
    advance = np.sign(pitch) * np.minimum(np.abs(pitch) * style.arc_angle, style.helix_advance * scale)
    rho = style.arc_radius * scale
    rate = advance / style.arc_angle  # axial advance per radian
    pts = (
        centre[:, None, :]
        + rho * (np.cos(phi)[None, :, None] * e1[:, None, :] + np.sin(phi)[None, :, None] * e2[:, None, :])
        + (rate[:, None] * phi[None, :])[:, :, None] * u[:, None, :]
    )
    arc = (pts[:, :-1].reshape(-1, 3), pts[:, 1:].reshape(-1, 3), np.repeat(rgba, n, axis=0))
    end = style.arc_angle
    radial = math.cos(end) * e1 + math.sin(end) * e2
    tangent = _unit(rho * (-math.sin(end) * e1 + math.cos(end) * e2) + rate[:, None] * u)
    side = _unit(_cross(u, tangent))  # in the arc's plane (radial for a flat arc)
    side = np.where(np.einsum("ij,ij->i", side, radial)[:, None] < 0.0, -side, side)
    base = pts[:, -1]
    tip = base + style.head_length * scale * tangent
    hw = style.head_width * scale / 2.0
    head = (np.concatenate([base + hw * side, base + hw * u]),
            np.concatenate([base - hw * side, base - hw * u]),
            np.concatenate([tip, tip]),
            np.tile(rgba, (2, 1)))
    return arc, head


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
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be 3 numbers, got {value!r}") from None
    if arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: must be 3 finite numbers, got {value!r}")
    out = np.array(arr)
    out.setflags(write=False)
    return out


def _direction(value: object, name: str) -> FloatArray:
    arr = _point(value, name)
    n = float(np.linalg.norm(arr))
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
    if not np.all(np.isfinite(rows)):
        raise ValueError(f"{name}: contains NaN or infinite coordinates")
    zero = np.flatnonzero(~np.any(rows != 0.0, axis=1))
    if zero.size:
        raise ValueError(f"{name}: row {int(zero[0])} is the zero 6-vector (not a screw)")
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
            np.tile(self.rgba or style.role_rgba(str(self.role)), (k, 1)),
            np.tile(reference, (k, 1)),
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
    normals = np.stack([p.normal for p in planes])
    rot = frames(normals)
    e1 = np.stack([rot[i, :, 0] if p.u is None else p.u for i, p in enumerate(planes)])
    e2 = _cross(normals, e1)
    half = np.array([style.plane_size * scale if p.size is None else p.size for p in planes])[:, None]
    centre = np.stack([p.point for p in planes])
    a, b = half * e1, half * e2
    rgba = np.array([p.rgba or style.plane_rgba for p in planes])
    v0 = np.concatenate([centre - a - b, centre - a - b])
    v1 = np.concatenate([centre + a - b, centre + a + b])
    v2 = np.concatenate([centre + a + b, centre - a + b])
    return triangles(v0, v1, v2, np.tile(rgba, (2, 1)), two_sided=True)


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
        rot = frames(n[None])[0]
        basis = Screw.from_axis(np.stack([p, p]), rot[:, :2].T, 0.0).coords
        return cls(basis, role, anchor=p, **kwargs)  # type: ignore[arg-type]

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
        b = self.screws / np.linalg.norm(self.screws, axis=1, keepdims=True)
        k = b.shape[0]
        d = b[:, :3]
        sv = np.linalg.svd(d, compute_uv=False)
        if sv[-1] > 1e-6 * max(sv[0], 1e-300):
            metric = d
        else:
            a = self.anchor if self.anchor is not None else self.common_point(centre)
            metric = np.concatenate([d, (b[:, 3:] - _cross(a, d)) / scale], axis=1)
        uu, s, _ = np.linalg.svd(metric, full_matrices=False)
        t = (uu / s[None, :]).T  # rows of t @ metric are orthonormal
        count = self.member_count(style)
        if k == 2:
            theta = np.pi * np.arange(count) / count
            coeff = np.stack([np.cos(theta), np.sin(theta)], axis=1)
        else:
            i = np.arange(count) + 0.5
            z = 1.0 - i / count  # upper hemisphere, equal-area rings
            ang = np.pi * (3.0 - math.sqrt(5.0)) * i
            rr = np.sqrt(1.0 - z * z)
            coeff = np.stack([rr * np.cos(ang), rr * np.sin(ang), z], axis=1)
        out: FloatArray = coeff @ t @ b
        return out

    def glyph_rows(self, style: OverlayStyle, scale: float, centre: FloatArray) -> GlyphRows:
        """The member rows to draw (axes only, thinner lines)."""
        anchor = self.anchor if self.anchor is not None else self.common_point(centre)
        members = self.members(style, scale, centre)
        n = members.shape[0]
        length = self.length if self.length is not None else style.axis_length * scale
        return GlyphRows(
            members,
            np.tile(self.rgba or style.role_rgba(str(self.role)), (n, 1)),
            np.tile(anchor, (n, 1)),
            np.full(n, length),
            np.zeros(n, bool),
            np.full(n, style.pencil_width),
        )

    def primitives(
        self, style: OverlayStyle, scale: float, centre: FloatArray, pixel_scale: float = 1.0
    ) -> Primitives:
        """The shapes of this overlay at scene ``scale`` (metres) around the model ``centre``."""
        return screw_glyphs(self.glyph_rows(style, scale, centre), style, scale, pixel_scale)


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
    parts = []
    if rows:
        parts.append(screw_glyphs(GlyphRows.concatenate(rows), style, scale, pixel_scale))
    if planes:
        parts.append(_planes(planes, style, scale))
    return Primitives.concatenate(parts)
