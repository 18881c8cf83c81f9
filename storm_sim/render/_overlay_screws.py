"""Screws drawn with the Table I glyphs (:class:`ScrewOverlay`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from storm_core.screws import SCREW_RTOL
from storm_sim.render._glyphs import _AXES_COLUMNS, _classify, _pack_axes, _row_constants, glyph_primitives
from storm_sim.render._overlay_style import (
    RGBA,
    ROLES,
    OverlayStyle,
    Role,
    _check_glyph_options,
    _CheckedBasis,
    _screw_rows,
)
from storm_sim.render._primitives import FloatArray, Primitives, _cross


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
        """``axes (k, 8)`` and the shared ``table`` row of this overlay's screws (:data:`GlyphPart`)."""
        length = self.length if self.length is not None else style.axis_length * scale
        reference = self.anchor if self.anchor is not None else centre
        axes = self._axes if self._axes is not None else _pack_axes(_classify(self.screws))
        return axes, _row_constants(reference, length, style.line_width,
                                    self.rgba or style.role_rgba(str(self.role)), True, style, scale)

    def primitives(
        self, style: OverlayStyle, scale: float, centre: FloatArray, pixel_scale: float = 1.0
    ) -> Primitives:
        """The shapes of this overlay at scene ``scale`` (metres) around the model ``centre``."""
        part = self._glyph_part(style, scale, np.asarray(centre, dtype=float))
        return glyph_primitives([part], style, scale, pixel_scale)
