"""Planes drawn as translucent squares (:class:`PlaneOverlay`)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from storm_core.tolerances import DIRECTION_TOL
from storm_sim.render._glyphs import glyph_primitives
from storm_sim.render._overlay_style import (
    RGBA,
    OverlayStyle,
    _cross3,
    _frame3,
    _frozen,
    _point,
    _positive,
    _rgba,
    _unit3,
    _vec3,
)
from storm_sim.render._primitives import FloatArray, Primitives, _cross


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
            if np.linalg.norm(u) <= DIRECTION_TOL * max(1.0, float(np.linalg.norm(self.u))):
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
        corners, rgba = plane_corners([self], style, scale)
        return glyph_primitives((), style, scale, plane_corners=corners, plane_rgba=rgba)


def plane_corners(planes: Sequence[PlaneOverlay], style: OverlayStyle, scale: float
                  ) -> tuple[list[tuple[float, float, float]], list[RGBA]]:
    """The corners ``(4 n, 3)`` of each plane's square, counter-clockwise about its normal (drawn as the
    triangles (0, 1, 2), (0, 2, 3)), and the colours ``(n, 4)``: p ± a ± b with a, b the half sides, in
    plain floats (a handful of 3-vectors)."""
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
    return out, [p.rgba or style.plane_rgba for p in planes]
