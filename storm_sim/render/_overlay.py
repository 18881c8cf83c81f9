"""Screw overlays: what to draw (STORM Table I) as one batch of lines and triangles.

Table I of the STORM paper (Sec. II-A) fixes the visual language: zero pitch, the axis line with a
curved arrow around it; infinite pitch, a line with a pyramid arrowhead; finite pitch, the axis with a
transparent curved arrow (here a helix); red for constraints (wrenches), black (dark grey) for freedoms
(twists); translucent planes for the planes of joints; pencils and bundles as fans of member lines.

The overlays, each in its module: :class:`ScrewOverlay` (:mod:`._overlay_screws`), :class:`PlaneOverlay`
(:mod:`._overlay_planes`), :class:`PencilOverlay` (:mod:`._overlay_pencils`), with the settings
:class:`OverlayStyle` (:mod:`._overlay_style`). :func:`build_primitives` turns any list of them into one
:class:`Primitives` batch (:mod:`._primitives`) of MuJoCo ``mjGEOM_LINE`` and ``mjGEOM_TRIANGLE``
shapes, the glyphs of all screws drawn in one pass (:mod:`._glyphs`), which the one scene callback
(:mod:`storm_sim.render._render`) copies into a ``mujoco.MjvScene``. Plain NumPy.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from storm_sim.render._glyphs import GlyphPart, glyph_primitives
from storm_sim.render._overlay_pencils import PencilOverlay as PencilOverlay
from storm_sim.render._overlay_planes import PlaneOverlay as PlaneOverlay
from storm_sim.render._overlay_planes import plane_corners
from storm_sim.render._overlay_screws import ScrewOverlay as ScrewOverlay
from storm_sim.render._overlay_style import OverlayStyle as OverlayStyle
from storm_sim.render._primitives import GeomType as GeomType
from storm_sim.render._primitives import Primitives as Primitives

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
    parts: list[GlyphPart] = []
    planes: list[PlaneOverlay] = []
    for i, item in enumerate(items):
        if isinstance(item, (ScrewOverlay, PencilOverlay)):
            parts.append(item._glyph_part(style, scale, c))
        elif isinstance(item, PlaneOverlay):
            planes.append(item)
        else:
            raise ValueError(f"overlays[{i}]: expected ScrewOverlay, PlaneOverlay or PencilOverlay, "
                             f"got {type(item).__name__}")
    corners, rgba = plane_corners(planes, style, scale) if planes else ([], [])
    at = None if eye is None else np.asarray(eye, dtype=float)
    return glyph_primitives(parts, style, scale, pixel_scale, at, corners, rgba)
