"""The screw glyphs of STORM Table I (Sec. II-A), drawn for many screws in one batch.

- zero pitch: the axis line with a curved arrow around it (an arc ending in a flat arrowhead);
- finite pitch: the axis with a transparent curved arrow, here a helix of a few turns wound about the
  axis and ending in an arrowhead, its lead per turn ``2π·h`` (clipped to a visible range) and its hand
  following the pitch's sign: a coil at a glance, where a zero-pitch screw has one arc;
- infinite pitch: a line with a pyramid arrowhead (no axis position: drawn at an anchor point);
- the translucent squares of planes, drawn in the same batch.

Every screw row is one template of points placed by one matrix product (see the comment above
:func:`_template_points`); :func:`glyph_primitives` turns the rows of all overlays into one
:class:`Primitives` batch.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, fields

import numpy as np
import numpy.typing as npt

from storm_core.screws import SCREW_RTOL
from storm_sim.render._overlay_style import RGBA, OverlayStyle
from storm_sim.render._primitives import (
    _EYE3,
    _LINE_CODE,
    _PYRAMID_FACES,
    _SQUARE,
    _TINY,
    _TRIANGLE_CODE,
    FloatArray,
    Primitives,
    _cross,
    _frames_into,
    _unit,
)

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


# The square's corners are p ± a ± b counter-clockwise about the normal, drawn as two triangles.
_PLANE_FACES = np.array([[0, 1, 2], [0, 2, 3]])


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


GlyphPart = tuple[FloatArray, list[float]]
"""One overlay's screw rows: ``axes (k, 8)`` and its shared ``table`` row (see :func:`_row_constants`)."""


def glyph_primitives(
    parts: Sequence[GlyphPart], style: OverlayStyle, scale: float, pixel_scale: float = 1.0,
    eye: FloatArray | None = None, plane_corners: Sequence[tuple[float, float, float]] = (),
    plane_rgba: Sequence[RGBA] = (),
) -> Primitives:
    """The shapes of the screw rows of all ``parts`` (Table I glyphs), then of the planes' squares
    (``plane_corners (4 p, 3)`` counter-clockwise about each normal, ``plane_rgba (p, 4)``), in one batch;
    with ``eye``, as :meth:`Primitives.facing` of that.

    A zero- or finite-pitch screw is drawn as its axis segment of ``length`` metres centred at the axis
    point nearest its reference point, plus (``curved``) the curved arrow: an arc (for finite pitch a
    helix of ``helix_turns`` turns advancing ``pitch`` per radian, the lead clipped to ``helix_lead_min``
    .. ``helix_lead_max``) of radius ``arc_radius`` about the axis at ``arc_position`` of the half-length
    towards ``+s``, ending in a flat double arrowhead; an infinite-pitch screw as a segment through its
    reference point ending in a square pyramid. Finite-pitch rows get their alpha multiplied by
    ``style.finite_alpha``. Line widths are multiplied by ``pixel_scale``. All rows in one pass (see the
    template above).
    """
    axes: FloatArray | None = None
    table: FloatArray | None = None
    if len(parts) == 1:
        axes, table = parts[0][0], np.array([parts[0][1]]).repeat(parts[0][0].shape[0], axis=0)
    elif parts:
        axes = np.concatenate([p[0] for p in parts])
        table = np.array([p[1] for p in parts]).repeat([p[0].shape[0] for p in parts], axis=0)
    k = 0 if axes is None else axes.shape[0]
    n_planes = len(plane_rgba)
    if k == 0 and not n_planes:
        return Primitives.empty()
    if axes is not None and table is not None and k:
        idx = _gather(axes[:, 7].tobytes(), table[:, 9].tobytes(), style.arc_segments, n_planes,
                      style.helix_segments)
    else:
        idx = _gather(b"", b"", style.arc_segments, n_planes, style.helix_segments)
    km = k * idx.points
    pool = np.empty((km + 4 * n_planes, 3))
    colours = np.empty((k + n_planes, 4))
    if axes is not None and table is not None and k:
        _glyph_points(axes, table, idx, style, scale, pool[:km])
        colours[:k] = table[:, 5:9]
        if idx.any_finite:  # finite pitch: translucent
            colours[:k, 3] *= np.where(idx.finite, float(style.finite_alpha), 1.0)
    if n_planes:
        pool[km:] = plane_corners
        colours[k:] = plane_rgba
    widths = None if table is None else table[:, 4] * pixel_scale
    return _shapes(pool, colours, widths, idx, style.arc_width * pixel_scale, eye)


def _shapes(pool: FloatArray, colours: FloatArray, widths: FloatArray | None, idx: _Gather, arc_width: float,
            eye: FloatArray | None) -> Primitives:
    """The lines and triangles ``idx`` gathers from the points ``pool`` and the ``colours``, their frames
    computed in one pass: a line's frame is :func:`frames` of its direction, a triangle's its two edges
    and unit normal. The axis lines are ``widths`` pixels wide (one per row), the curved arrows
    ``arc_width``."""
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
        assert widths is not None
        k = widths.shape[0]
        sizes[:k, :2] = widths[:, None]
        sizes[k:nl, :2] = arc_width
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
        _triangle_frames(mats[nl:], edge[nl:], b[nl:], c[nl:], first[nl:], idx, eye)
    rgba = colours.take(idx.colour, 0).astype(np.float32)
    return Primitives(idx.types, sizes, first, mats.reshape(total, 9), rgba, idx.two_sided)


def _triangle_frames(tri: FloatArray, e1: FloatArray, e2: FloatArray, normal: FloatArray, v0: FloatArray,
                     idx: _Gather, eye: FloatArray | None) -> None:
    """Write the triangles' ``mat`` (edges, unit normal) into ``tri (t, 3, 3)``; with ``eye``, the
    two-sided ones lit on the side that looks at it (edges swapped, normal negated: as
    :meth:`Primitives.facing`)."""
    tri[:, :, 0] = e1
    tri[:, :, 1] = e2
    tri[:, :, 2] = normal
    if eye is not None and idx.any_two_sided:
        away = (np.vecdot(normal, eye - v0) < 0.0)[:, None]
        away &= idx.two_sided_column
        if np.count_nonzero(away):
            np.copyto(tri[:, :, 0], e2, where=away)
            np.copyto(tri[:, :, 1], e1, where=away)
            np.negative(normal, out=tri[:, :, 2], where=away)
