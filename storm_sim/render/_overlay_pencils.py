"""Pencils and bundles of screws drawn as fans of member lines (:class:`PencilOverlay`)."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from storm_core import Screw
from storm_core.tolerances import DEFAULT_RTOL
from storm_sim.render._glyphs import _AXES_COLUMNS, _classify, _pack_axes, _row_constants, glyph_primitives
from storm_sim.render._overlay_style import (
    RGBA,
    ROLES,
    OverlayStyle,
    Role,
    _check_glyph_options,
    _CheckedBasis,
    _cross3,
    _frame3,
    _frozen,
    _point,
    _screw_rows,
    _unit3,
    _vec3,
)
from storm_sim.render._primitives import FloatArray, Primitives, _cross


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
            if np.linalg.matrix_rank(unit, tol=DEFAULT_RTOL) < rows.shape[0]:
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
        """``axes (count, 8)`` and the shared ``table`` row of the member lines (:data:`GlyphPart`)."""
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
        part = self._glyph_part(style, scale, np.asarray(centre, dtype=float))
        return glyph_primitives([part], style, scale, pixel_scale)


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
