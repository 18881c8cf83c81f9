"""The renderer's overlay shapes (:class:`storm_sim.render.Primitives`: MuJoCo lines and triangles, the
Table I glyphs) as what a browser scene draws: line segments grouped by width, triangle meshes grouped by
colour. Plain NumPy."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from storm_sim.render import GeomType, Primitives

FloatArray = npt.NDArray[np.float64]

#: The page's background, which a translucent line (finite pitch, Table I) is blended towards: the
#: browser draws lines opaque.
BACKGROUND = np.array([1.0, 1.0, 1.0])


@dataclass(frozen=True)
class Lines:
    """``points (n, 2, 3)`` segment ends, ``colors (n, 2, 3)`` uint8, ``width`` pixels."""

    points: FloatArray
    colors: npt.NDArray[np.uint8]
    width: float


@dataclass(frozen=True)
class Triangles:
    """``vertices (3n, 3)``, ``faces (n, 3)``, one ``color`` (uint8 RGB) and ``opacity``."""

    vertices: FloatArray
    faces: npt.NDArray[np.int64]
    color: tuple[int, int, int]
    opacity: float


@dataclass(frozen=True)
class Drawing:
    """One screw system's shapes."""

    lines: tuple[Lines, ...]
    triangles: tuple[Triangles, ...]

    @property
    def count(self) -> int:
        return sum(x.points.shape[0] for x in self.lines) + sum(x.faces.shape[0] for x in self.triangles)


def _srgb_to_linear(c: FloatArray) -> FloatArray:
    """The sRGB transfer function undone (IEC 61966-2-1), ``c`` in [0, 1]."""
    out: FloatArray = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    return out


#: uint8 sRGB -> the uint8 linear value a WebGL vertex colour needs to show it (three.js takes vertex
#: colours as linear and encodes its output as sRGB: sent as they are, black 26 shows as 88, grey).
_LINEAR8: npt.NDArray[np.uint8] = np.clip(np.rint(255.0 * _srgb_to_linear(np.arange(256) / 255.0)), 0,
                                          255).astype(np.uint8)


def vertex_colors(colors: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]:
    """The vertex colours to send to the browser for sRGB ``colors`` (uint8): their linear values, which
    the browser's sRGB output turns back into ``colors`` (a mesh's single colour is converted by viser)."""
    out: npt.NDArray[np.uint8] = _LINEAR8[colors]
    return out


def _rgb8(rgba: FloatArray) -> npt.NDArray[np.uint8]:
    """Colours ``(n, 4)`` in [0, 1] as opaque uint8 RGB, blended towards :data:`BACKGROUND` by alpha."""
    a = rgba[:, 3:4]
    rgb = a * rgba[:, :3] + (1.0 - a) * BACKGROUND
    out: npt.NDArray[np.uint8] = np.clip(np.rint(255.0 * rgb), 0, 255).astype(np.uint8)
    return out


def drawing(prims: Primitives, pixel_scale: float = 1.0) -> Drawing:
    """The shapes of ``prims``: a line runs from ``position`` along its frame's z axis (the third column
    of the row-major ``mat``) for ``size[2]``; a triangle is ``position``, ``position + mat[:, 0]``,
    ``position + mat[:, 1]`` (sizes 1, 1; :func:`storm_sim.render.Primitives`)."""
    mats = prims.mats.reshape(-1, 3, 3)
    is_line = prims.types == int(GeomType.LINE)
    is_tri = prims.types == int(GeomType.TRIANGLE)
    lines = []
    if np.any(is_line):
        start = prims.positions[is_line]
        end = start + mats[is_line][:, :, 2] * prims.sizes[is_line][:, 2:3]
        colors = _rgb8(prims.rgba[is_line].astype(float))
        widths = prims.sizes[is_line][:, 0]
        for w in np.unique(widths):
            pick = widths == w
            lines.append(Lines(np.stack([start[pick], end[pick]], axis=1),
                               np.repeat(colors[pick][:, None, :], 2, axis=1), float(w) * pixel_scale))
    triangles = []
    if np.any(is_tri):
        v0 = prims.positions[is_tri]
        v1 = v0 + mats[is_tri][:, :, 0] * prims.sizes[is_tri][:, 0:1]
        v2 = v0 + mats[is_tri][:, :, 1] * prims.sizes[is_tri][:, 1:2]
        rgba = prims.rgba[is_tri].astype(float)
        keys, inverse = np.unique(np.round(rgba, 4), axis=0, return_inverse=True)
        for k, key in enumerate(keys):
            pick = inverse.reshape(-1) == k
            n = int(np.count_nonzero(pick))
            verts = np.stack([v0[pick], v1[pick], v2[pick]], axis=1).reshape(-1, 3)
            rgb = tuple(int(c) for c in np.clip(np.rint(255.0 * key[:3]), 0, 255))
            triangles.append(Triangles(verts, np.arange(3 * n, dtype=np.int64).reshape(n, 3),
                                       (rgb[0], rgb[1], rgb[2]), float(key[3])))
    return Drawing(tuple(lines), tuple(triangles))
